"""Recordings unlike the shipped ones (tsreg_cli.sample.variations), each with several noise
seeds: every state within 5 mm mean node error and 2 % of its length."""

from dataclasses import replace
from functools import cache
from pathlib import Path

import numpy as np
import pytest

from tsreg_cli.extract import Extraction, extract
from tsreg_cli.models.extract_config import CameraTopics, Topics
from tsreg_cli.polyline import arc_length
from tsreg_cli.sample.variations import SEEDS, VARIATIONS, Variation, variation

# Short of the bounds, as README's accuracy table says: single frames of tight knots and of
# three crossings close together (not yet ordered right from one frame), and one seed of the
# knot training started crossed (its third state 6.7 mm). The occluded-one recording is the
# comparison for occluded-two, meant to fail. The closed-loop knot recording's middle states are
# the playback's own knot (tests/extract/test_sample_data.py says why they miss).
KNOWN = {"crossing/three", "crossing/knot-2", "crossing/knot-4", "cameras/occluded-one",
         "shipped/rope_knot.test_loop"}  # fmt: skip
KNOWN_SEEDS = {("crossing/train-crossed", 13)}
CHECKED = [(v.key, seed) for v in VARIATIONS for seed in SEEDS
           if v.key not in KNOWN and (v.key, seed) not in KNOWN_SEEDS]  # fmt: skip


@cache
def _extracted(folder: Path, key: str, seed: int) -> tuple[Extraction, list[np.ndarray]]:
    path, plan = variation(key).write(folder, seed)
    return extract(path, variation(key).config), list(plan.states)


def _errors(result: Extraction, truth: list[np.ndarray]) -> list[tuple[float, float]]:
    out = []
    for got, want in zip(result.states, truth, strict=True):
        nodes = np.array(got.nodes)
        out.append((float(np.mean(np.linalg.norm(nodes - want, axis=1))),
                    arc_length(nodes) / arc_length(want) - 1.0))  # fmt: skip
    return out


@pytest.fixture(scope="module")
def folder(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return tmp_path_factory.mktemp("variations")


@pytest.mark.parametrize(("key", "seed"), CHECKED)
def test_every_state_within_5_mm_and_2_percent(folder: Path, key: str, seed: int) -> None:
    result, truth = _extracted(folder, key, seed)
    assert len(result.states) == len(truth)
    for k, (mean, length) in enumerate(_errors(result, truth)):
        assert mean <= 0.005, f"{key} seed {seed} state {k}: {mean * 1000:.1f} mm"
        assert abs(length) <= 0.02, f"{key} seed {seed} state {k}: {length:+.2%}"


@pytest.mark.parametrize("key", ["timing/depth-late", "timing/jittered"])
def test_streams_out_of_step_pair_and_track_every_frame(folder: Path, key: str) -> None:
    result, _ = _extracted(folder, key, SEEDS[0])
    assert result.paired == result.frames
    assert result.tracked_frames >= result.frames // 2


def test_a_part_one_camera_cannot_see_comes_from_the_other(folder: Path) -> None:
    """The rope's far end lies under a hovering gripper: one camera loses it, two do not."""
    one, truth = _extracted(folder, "cameras/occluded-one", SEEDS[0])
    two, _ = _extracted(folder, "cameras/occluded-two", SEEDS[0])
    ((one_mean, one_length),) = _errors(one, truth)
    ((two_mean, two_length),) = _errors(two, truth)
    assert one_length < -0.05 and one_mean > 0.01  # the hidden end is missing
    assert two_mean < 0.005 and abs(two_length) < 0.02
    assert two.frames == 2 * one.frames  # both cameras' frames were read


def test_undoing_the_lens_is_what_makes_it_accurate(folder: Path, tmp_path: Path) -> None:
    """The same distorted recording read as if rectified (D ignored) is worse."""
    key = "lens/rational"
    lens = variation(key)
    path, plan = lens.write(tmp_path, SEEDS[0])
    ignored = lens.config.model_copy(
        update={"topics": Topics(cameras=[CameraTopics(rectified=True)])}
    )
    undone = _errors(extract(path, lens.config), list(plan.states))[0]
    left = _errors(extract(path, ignored), list(plan.states))[0]
    assert undone[0] < 0.5 * left[0] and abs(undone[1]) < abs(left[1])


def test_header_and_log_time_give_the_same_nodes_when_the_stamps_agree(folder: Path) -> None:
    base: Variation = variation("timing/stamp-offset")
    logged = replace(base, config=base.config.model_copy(update={"sync_stamps": "log"}))
    path, _ = base.write(folder / "log", SEEDS[0])
    by_header = extract(path, base.config).states
    by_log = extract(path, logged.config).states
    assert by_header == by_log  # 21 ms and 37 ms apart: both pair within 50 ms
