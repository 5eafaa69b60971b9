"""Recordings unlike the shipped ones (tsreg_cli.sample.variations), each with several noise
seeds: every state within 5 mm mean node error and 2 % of its length.

The recordings the extractor cannot read that well yet (:data:`SHORT`) are expected to miss that
bound, strictly: one that starts to meet it fails (XPASS), so that the table is brought up to
date. Until then each of their states is held to what it measured, so that a regression fails.
Every recording is rendered once for all its seeds and shared by the run's tests and workers
(tests/extract/seeded.py); a variation's tests go to one worker (xdist_group), which makes it.
"""

import math
from dataclasses import replace

import numpy as np
import pytest

from tests.extract.seeded import extracted, recording
from tests.shared import Shared
from tsreg_cli.extract import Extraction, extract
from tsreg_cli.models.extract_config import CameraTopics, Topics
from tsreg_cli.polyline import arc_length
from tsreg_cli.sample.variations import SEEDS, VARIATIONS, Variation, variation

MEAN_MM, LENGTH_PERCENT = 5.0, 2.0  # the bound every state is held to

# Why each is short of the bound, as README's accuracy table says.
WHY = {
    "crossing/three": "three crossings close together: not yet ordered right from one frame",
    "crossing/knot-2": "a tight knot: not yet ordered right from one frame",
    "crossing/knot-4": "a tight knot: not yet ordered right from one frame",
    "cameras/occluded-one": "one camera cannot see the end under the gripper: the comparison "
    "for cameras/occluded-two, meant to fail",
    "shipped/rope_knot.test_loop": "the middle states are the playback's own knot "
    "(tests/extract/test_sample_data.py says why they miss)",
    "crossing/train-crossed": "this seed's knot training starts crossed",
}

# What each state of those recordings measured (mean node error in mm, length error in %), with
# the lock of issue 18 (numpy 2.4, OPENBLAS_NUM_THREADS=1; the same with numpy's AVX2 kernels
# disabled). Each state is held to the larger of the bound and :func:`allowed` of its own.
SHORT: dict[tuple[str, int], tuple[tuple[float, float], ...]] = {
    ("crossing/three", 11): ((35.88, -3.73),),
    ("crossing/three", 12): ((43.78, -9.47),),
    ("crossing/three", 13): ((33.56, -11.45),),
    ("crossing/knot-2", 11): ((10.18, -3.83),),
    ("crossing/knot-2", 12): ((16.46, -5.02),),
    ("crossing/knot-2", 13): ((12.78, -3.41),),
    ("crossing/knot-4", 11): ((35.74, -18.34),),
    ("crossing/knot-4", 12): ((44.23, -18.72),),
    ("crossing/knot-4", 13): ((44.40, -18.68),),
    ("cameras/occluded-one", 11): ((20.15, -6.80),),
    ("cameras/occluded-one", 12): ((20.78, -6.81),),
    ("cameras/occluded-one", 13): ((20.86, -7.12),),
    ("shipped/rope_knot.test_loop", 11): (
        (1.29, 0.73), (104.86, -5.16), (81.41, -11.06), (83.10, 18.87),
    ),
    ("shipped/rope_knot.test_loop", 12): (
        (1.12, 0.59), (132.99, 39.98), (22.82, -4.67), (81.21, 44.10),
    ),
    ("shipped/rope_knot.test_loop", 13): (
        (1.27, 0.28), (104.47, -5.56), (96.68, -8.26), (45.74, 37.18),
    ),
    ("crossing/train-crossed", 13): ((1.57, -0.25), (2.42, -0.48), (6.70, -1.97), (5.12, -0.93)),
}  # fmt: skip


def allowed(mean_mm: float, length_percent: float) -> tuple[float, float]:
    """The bound of a state short of :data:`MEAN_MM` and :data:`LENGTH_PERCENT`: what it measured
    and 10 % more, rounded up to a millimetre and half a per cent (no less than the bound)."""
    return (
        max(MEAN_MM, math.ceil(1.1 * mean_mm)),
        max(LENGTH_PERCENT, math.ceil(2.2 * abs(length_percent)) / 2),
    )


def _errors(result: Extraction, truth: list[np.ndarray]) -> list[tuple[float, float]]:
    """Each state's mean node error (mm) and length error (%)."""
    out = []
    for got, want in zip(result.states, truth, strict=True):
        nodes = np.array(got.nodes)
        out.append((float(np.mean(np.linalg.norm(nodes - want, axis=1))) * 1000,
                    (arc_length(nodes) / arc_length(want) - 1.0) * 100))  # fmt: skip
    return out


def _case(key: str, seed: int) -> object:
    marks = [pytest.mark.xdist_group(key)]
    if (key, seed) in SHORT:
        reason = f"{WHY[key]} (measured: tests/extract/test_variations.py SHORT)"
        marks.append(pytest.mark.xfail(strict=True, raises=AssertionError, reason=reason))
    return pytest.param(key, seed, marks=marks, id=f"{key}-{seed}")


@pytest.mark.parametrize(("key", "seed"), [_case(v.key, s) for v in VARIATIONS for s in SEEDS])
def test_every_state_within_5_mm_and_2_percent(shared: Shared, key: str, seed: int) -> None:
    result, truth = extracted(shared, key, seed)
    assert len(result.states) == len(truth)
    for k, (mean, length) in enumerate(_errors(result, truth)):
        assert mean <= MEAN_MM, f"{key} seed {seed} state {k}: {mean:.1f} mm"
        assert abs(length) <= LENGTH_PERCENT, f"{key} seed {seed} state {k}: {length:+.2f} %"


@pytest.mark.parametrize(
    ("key", "seed"),
    [pytest.param(k, s, marks=pytest.mark.xdist_group(k), id=f"{k}-{s}") for k, s in SHORT],
)
def test_a_recording_short_of_the_bound_is_no_worse_than_it_measured(
    shared: Shared, key: str, seed: int
) -> None:
    result, truth = extracted(shared, key, seed)
    measured = SHORT[key, seed]
    assert len(result.states) == len(truth) == len(measured)
    for k, ((mean, length), today) in enumerate(zip(_errors(result, truth), measured, strict=True)):
        mean_bound, length_bound = allowed(*today)
        assert mean <= mean_bound, f"{key} seed {seed} state {k}: {mean:.2f} mm (was {today[0]})"
        assert abs(length) <= length_bound, (
            f"{key} seed {seed} state {k}: {length:+.2f} % (was {today[1]:+.2f})"
        )


def test_the_short_recordings_are_variations_with_their_seeds() -> None:
    keys = {v.key for v in VARIATIONS}
    assert {key for key, _ in SHORT} == set(WHY) <= keys
    assert all(seed in SEEDS for _, seed in SHORT)
    assert allowed(6.70, -1.97) == (8, 2.5) and allowed(83.10, 18.87) == (92, 21.0)
    assert allowed(1.29, 0.73) == (MEAN_MM, LENGTH_PERCENT)


@pytest.mark.parametrize(
    "key", [pytest.param(k, marks=pytest.mark.xdist_group(k)) for k in ("timing/depth-late",
                                                                        "timing/jittered")]
)  # fmt: skip
def test_streams_out_of_step_pair_and_track_every_frame(shared: Shared, key: str) -> None:
    result, _ = extracted(shared, key, SEEDS[0])
    assert result.paired == result.frames
    assert result.tracked_frames >= result.frames // 2


@pytest.mark.xdist_group("cameras/occluded-two")
def test_a_part_one_camera_cannot_see_comes_from_the_other(shared: Shared) -> None:
    """The rope's far end lies under a hovering gripper: one camera loses it, two do not."""
    one, truth = extracted(shared, "cameras/occluded-one", SEEDS[0])
    two, _ = extracted(shared, "cameras/occluded-two", SEEDS[0])
    ((one_mean, one_length),) = _errors(one, truth)
    ((two_mean, two_length),) = _errors(two, truth)
    assert one_length < -5 and one_mean > 10  # the hidden end is missing
    assert two_mean < MEAN_MM and abs(two_length) < LENGTH_PERCENT
    assert two.frames == 2 * one.frames  # both cameras' frames were read


@pytest.mark.xdist_group("lens/rational")
def test_undoing_the_lens_is_what_makes_it_accurate(shared: Shared) -> None:
    """The same distorted recording read as if rectified (D ignored) is worse."""
    key = "lens/rational"
    lens = variation(key)
    path, truth = recording(shared, key, SEEDS[0])
    ignored = lens.config.model_copy(
        update={"topics": Topics(cameras=[CameraTopics(rectified=True)])}
    )
    undone = _errors(extracted(shared, key, SEEDS[0])[0], truth)[0]
    left = _errors(extract(path, ignored), truth)[0]
    assert undone[0] < 0.5 * left[0] and abs(undone[1]) < abs(left[1])


@pytest.mark.xdist_group("timing/stamp-offset")
def test_header_and_log_time_give_the_same_nodes_when_the_stamps_agree(shared: Shared) -> None:
    key = "timing/stamp-offset"
    base: Variation = variation(key)
    logged = replace(base, config=base.config.model_copy(update={"sync_stamps": "log"}))
    path, _ = recording(shared, key, SEEDS[0])
    by_header = extracted(shared, key, SEEDS[0])[0].states
    by_log = extract(path, logged.config).states
    assert by_header == by_log  # 21 ms and 37 ms apart: both pair within 50 ms
