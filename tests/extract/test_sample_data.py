"""Every shipped recording against its ground-truth sidecar."""

import numpy as np
import pytest

from benchmarks.extract_accuracy import shipped_line, shipped_row
from tests.extract.shipped import SAMPLE_DATA, shipped_extraction
from tests.results.pages import assert_on_extraction_page
from tests.shared import Shared
from tsreg_cli.fileio import load_model
from tsreg_cli.models.recording import RecordingTruth
from tsreg_cli.sample import SAMPLES

# the tests extracting one recording go to one worker, which extracts it once (tests/shared.py)
KNOT_TRAIN = pytest.mark.xdist_group("shipped/rope_knot/train.bag")
STRAIGHTEN_TRAIN = pytest.mark.xdist_group("shipped/rope_straighten/train.bag")


LOOP_FAILS = pytest.mark.xfail(
    strict=True,
    reason="the playback's knot states: the extractor numbers some from the other end and orders "
    "state 2's end into the loop (tests/pipeline/test_loop.py measures how far)",
)


def _marks(name: str) -> tuple[pytest.MarkDecorator, ...]:
    groups = {"rope_knot/train": (KNOT_TRAIN,), "rope_straighten/train": (STRAIGHTEN_TRAIN,)}
    return (LOOP_FAILS,) if name == "rope_knot/test_loop" else groups.get(name, ())


@pytest.mark.parametrize(
    "name", [pytest.param(n, marks=_marks(n)) for n in (f"{s.group}/{s.name}" for s in SAMPLES)]
)
def test_nodes_match_ground_truth(shared: Shared, name: str) -> None:
    sample = next(s for s in SAMPLES if f"{s.group}/{s.name}" == name)
    folder = SAMPLE_DATA / sample.group
    truth = load_model(folder / f"{sample.name}.truth.json", RecordingTruth)
    result = shipped_extraction(shared, f"{sample.group}/{sample.filename}")
    assert len(result.states) == len(truth.states)
    loop = result.demonstration is None and len(truth.states) > 1
    if not loop:  # the closed-loop one's line is checked by tests/pipeline/test_loop.py (no xfail)
        row = shipped_row(sample.group, sample.name, result.states, truth.states, loop)
        assert_on_extraction_page(shipped_line(row), "python benchmarks/extract_accuracy.py")
    for got, want in zip(result.states, truth.states, strict=True):
        a, b = np.array(got.nodes), np.array(want.nodes)
        assert np.mean(np.linalg.norm(a - b, axis=1)) < 0.005
        la = np.sum(np.linalg.norm(np.diff(a, axis=0), axis=1))
        lb = np.sum(np.linalg.norm(np.diff(b, axis=0), axis=1))
        assert abs(la - lb) / lb < 0.02
        assert got.pinned == want.pinned


@STRAIGHTEN_TRAIN
def test_demonstration_key_frames(shared: Shared) -> None:
    demo = shipped_extraction(shared, "rope_straighten/train.bag").demonstration
    assert demo is not None and len(demo.steps) == 1
    keys = demo.steps[0].keyframes
    assert [k.label for k in keys] == ["approach", "grasp", "lift", "place", "release", "retreat"]
    assert {k.arm for k in keys} == {"right"}
    assert [k.gripper for k in keys] == ["open", "closed", "closed", "closed", "open", "open"]
    for k in keys:
        assert k.wpr_deg[0] == pytest.approx(180.0) and k.wpr_deg[1] == pytest.approx(0.0, abs=1e-6)
    grasp, place = keys[1], keys[3]
    free_end = np.array(demo.steps[0].before.nodes[-1])
    assert np.linalg.norm(np.array(grasp.position) - free_end) < 0.02
    assert place.position[1] == pytest.approx(0.27 - 0.55 * 0.99, abs=0.02)


@KNOT_TRAIN
def test_knot_order_survives_the_crossings(shared: Shared) -> None:
    """Every knot state (up to 3 self-crossings, tracked in between) is in order."""
    truth = load_model(SAMPLE_DATA / "rope_knot" / "train.truth.json", RecordingTruth)
    result = shipped_extraction(shared, "rope_knot/train.bag")
    assert result.tracked_frames > 30
    for got, want in zip(result.states, truth.states, strict=True):
        a, b = np.array(got.nodes), np.array(want.nodes)
        assert np.mean(np.linalg.norm(a - b, axis=1)) < 0.005
        # In order: every node is nearer its own true node than the true nodes 5 places away.
        own = np.linalg.norm(a - b, axis=1)
        assert np.all(own[5:] < np.linalg.norm(a[5:] - b[:-5], axis=1))
