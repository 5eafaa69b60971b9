"""Every shipped recording against its ground-truth sidecar."""

from pathlib import Path

import numpy as np
import pytest

from benchmarks.extract_accuracy import shipped_line, shipped_row
from tests.results.pages import assert_on_extraction_page
from tsreg_cli.extract import extract
from tsreg_cli.fileio import load_model
from tsreg_cli.models.extract_config import ExtractConfig
from tsreg_cli.models.recording import RecordingTruth
from tsreg_cli.sample import SAMPLES

SAMPLE_DATA = Path(__file__).resolve().parents[2] / "sample_data"


LOOP_FAILS = pytest.mark.xfail(
    strict=True,
    reason="the playback's knot states: the extractor numbers some from the other end and orders "
    "state 2's end into the loop (tests/pipeline/test_loop.py measures how far)",
)


@pytest.mark.parametrize(
    "name",
    [pytest.param(f"{s.group}/{s.name}", marks=(LOOP_FAILS,) if s.name == "test_loop" else ())
     for s in SAMPLES],
)  # fmt: skip
def test_nodes_match_ground_truth(name: str) -> None:
    sample = next(s for s in SAMPLES if f"{s.group}/{s.name}" == name)
    folder = SAMPLE_DATA / sample.group
    truth = load_model(folder / f"{sample.name}.truth.json", RecordingTruth)
    cfg = load_model(folder / "extract.yaml", ExtractConfig)
    result = extract(folder / sample.filename, cfg)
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


def test_demonstration_key_frames() -> None:
    folder = SAMPLE_DATA / "rope_straighten"
    cfg = load_model(folder / "extract.yaml", ExtractConfig)
    demo = extract(folder / "train.bag", cfg).demonstration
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


def test_knot_order_survives_the_crossings() -> None:
    """Every knot state (up to 3 self-crossings, tracked in between) is in order."""
    folder = SAMPLE_DATA / "rope_knot"
    truth = load_model(folder / "train.truth.json", RecordingTruth)
    cfg = load_model(folder / "extract.yaml", ExtractConfig)
    result = extract(folder / "train.bag", cfg)
    assert result.tracked_frames > 30
    for got, want in zip(result.states, truth.states, strict=True):
        a, b = np.array(got.nodes), np.array(want.nodes)
        assert np.mean(np.linalg.norm(a - b, axis=1)) < 0.005
        # In order: every node is nearer its own true node than the true nodes 5 places away.
        own = np.linalg.norm(a - b, axis=1)
        assert np.all(own[5:] < np.linalg.norm(a[5:] - b[:-5], axis=1))
