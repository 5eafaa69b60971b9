"""Closed loop: a test recording that observed the rope after each step (rope_knot/test_loop)
is run with every step planned on the state observed before it; `--open-loop` plans them on the
previous step's prediction. Both are summarised and said on stderr."""

from pathlib import Path

import pytest
from typer.testing import CliRunner

from tests.extract.shipped import shipped_extraction
from tests.results.pages import assert_on_results_pages
from tests.shared import Shared
from tsreg_cli.cli import app
from tsreg_cli.errors import RecordingError
from tsreg_cli.fileio import load_model
from tsreg_cli.models import NodeSet
from tsreg_cli.models.run import RunSummary
from tsreg_cli.models.warp import Warp
from tsreg_cli.pipeline import RunFolder
from tsreg_cli.pipeline.run import observations
from tsreg_cli.warp import flipped

SCENE = Path(__file__).resolve().parents[2] / "sample_data" / "rope_knot"


def _state(y: float) -> NodeSet:
    return NodeSet(nodes=[(0.5, y, 0.0), (0.6, y, 0.0), (0.7, y, 0.0)])


def test_observations_are_the_states_before_steps_two_on() -> None:
    states = [_state(0.1 * k) for k in range(4)]
    assert observations(states, 4, "closed", Path("t")) == (None, *states[1:4])
    assert observations(states[:2], 4, "closed", Path("t")) == (None, states[1])
    assert observations(states, 3, "closed", Path("t")) == (None, *states[1:3])
    assert observations(states, 4, "open", Path("t")) == ()
    with pytest.raises(RecordingError, match=r"^t: 4 states, but the demonstration has 2 step"):
        observations(states, 2, "closed", Path("t"))


@pytest.mark.parametrize("loop", ["closed", "open"])
def test_knot_test_recording_run_closed_and_open_loop(tmp_path: Path, loop: str) -> None:
    out = tmp_path / loop
    args = ["run", str(SCENE / "train.bag"), str(SCENE / "test_loop.bag"), "--space", "tangent"]
    flags = ["--open-loop"] if loop == "open" else []
    result = CliRunner().invoke(app, [*args, *flags, "--out", str(out)])
    folder = RunFolder(out)
    summary = load_model(folder.summary, RunSummary)
    failed = any(s.verdict == "fail" for s in summary.spaces)
    assert result.exit_code == (1 if failed else 0), result.stderr
    assert_on_results_pages(out)
    states = folder.test_states()
    assert len(states) == 4  # the rope before each of the 4 steps
    warp = load_model(folder.space("tangent").warp, Warp)
    if loop == "closed":
        assert summary.loop == "closed" and summary.observed_steps == [1, 2, 3, 4]
        for step, seen in zip(warp.steps, states, strict=True):
            assert step.before in (seen, flipped(seen))
        assert "closed loop: step(s) 1, 2, 3, 4 of 4 planned on a state" in result.stderr
    else:
        assert summary.loop == "open" and summary.observed_steps == [1]
        for before, step in zip(warp.steps, warp.steps[1:], strict=False):
            assert step.before == before.target
        assert "open loop: step(s) 1 of 4" in result.stderr


def test_the_closed_loop_states_extracted_against_the_recorded_ones(shared: Shared) -> None:
    """The extractor finds the playback's knot states, some numbered from the other end, except
    state 2, whose end lies along the loop within a centimetre (README: the closed loop)."""
    import numpy as np

    from benchmarks.extract_accuracy import shipped_line, shipped_row
    from tests.results.pages import assert_on_extraction_page
    from tsreg_cli.models.recording import RecordingTruth

    truth = load_model(SCENE / "test_loop.truth.json", RecordingTruth)
    got = shipped_extraction(shared, "rope_knot/test_loop.bag")
    row = shipped_row("rope_knot", "test_loop", got.states, truth.states, loop=True)
    assert_on_extraction_page(shipped_line(row), "python benchmarks/extract_accuracy.py")
    errors = []
    for state, want in zip(got.states, truth.states, strict=True):
        a, b = np.asarray(state.nodes), np.asarray(want.nodes)
        errors.append(min(np.linalg.norm(a - o, axis=1).mean() for o in (b, b[::-1])))
    assert errors[0] < 0.002
    assert max(errors[1], errors[3]) < 0.02
    assert errors[2] > 0.05
