"""The per-state function on synthetic frames: a rope of known axis seen from above."""

import numpy as np
import pytest

from tests.extract.synthetic import RADIUS, looking_down, rope_images
from tsreg_cli.arrays import FloatArray
from tsreg_cli.errors import ExtractError
from tsreg_cli.extract.curve import spanning_path
from tsreg_cli.extract.points import Seeing, object_points
from tsreg_cli.extract.source import Images
from tsreg_cli.extract.state import Previous, state_nodes
from tsreg_cli.models.extract_config import Curve, ExtractConfig, Region
from tsreg_cli.polyline import arc_length, resample

CFG = ExtractConfig()


def _nodes(
    images: Images, previous: Previous | None = None, cfg: ExtractConfig = CFG
) -> FloatArray:
    return state_nodes(
        [images], Seeing.of(cfg), min_points=cfg.min_pixels, cleanup=cfg.cleanup, curve=cfg.curve,
        flat=False, previous=previous, label="r.bag: state 1",
    )  # fmt: skip


def _wavy(n: int = 400) -> FloatArray:
    """A 0.52 m rope lying on the table, from (0.40, -0.20) to (0.70, 0.20)."""
    t = np.linspace(0.0, 1.0, n)
    return np.column_stack([0.40 + 0.30 * t, -0.2 + 0.4 * t + 0.05 * np.sin(2 * np.pi * t),
                            np.full(n, RADIUS)])  # fmt: skip


def _loop(n: int = 800) -> tuple[FloatArray, list[FloatArray]]:
    """A rope crossing itself once at right angles, the later strand lifted over the earlier."""
    s = np.linspace(-1.5, 1.5, n)
    lift = 2.2 * RADIUS * np.exp(-(((s - 1.0) / 0.25) ** 2))
    axis = np.column_stack([0.55 + 0.12 * (s**2 - 1), 0.1 * s * (s**2 - 1), RADIUS + lift])
    return axis, [axis[s < 0], axis[s >= 0]]


@pytest.mark.parametrize(("camera_xy", "nodes"), [((0.55, 0.0), 50), ((0.50, 0.08), 33)])
def test_a_state_is_its_axis_from_the_end_nearest_the_reference(
    camera_xy: tuple[float, float], nodes: int
) -> None:
    cfg = CFG.model_copy(update={"curve": Curve(nodes=nodes)})
    axis = _wavy()
    got = _nodes(rope_images([axis], seed=1, world_from_camera=looking_down(*camera_xy)), cfg=cfg)
    truth = resample(axis, nodes)[::-1]  # (0.70, 0.20) is the end nearer (0.62, 0.30)
    assert got.shape == (nodes, 3)
    assert np.mean(np.linalg.norm(got - truth, axis=1)) < 0.002
    assert abs(arc_length(got) / arc_length(axis) - 1.0) < 0.01


def test_later_states_run_as_the_previous_one() -> None:
    axis = _wavy()
    images = rope_images([axis], seed=2)
    previous = resample(axis, 50) + np.array([0.01, 0.0, 0.0])  # nearby, running from (0.40, -0.20)
    got = _nodes(images, Previous(previous))
    assert np.linalg.norm(got[0, :2] - axis[0, :2]) < 0.005
    reference = CFG.model_copy(update={"curve": Curve(direction="reference")})
    got = _nodes(images, Previous(previous), cfg=reference)
    assert np.linalg.norm(got[0, :2] - axis[-1, :2]) < 0.005


def _in_order(got: FloatArray, truth: FloatArray) -> None:
    own = np.linalg.norm(got - truth, axis=1)
    assert own.mean() < 0.002
    assert np.all(own[5:] < np.linalg.norm(got[5:] - truth[:-5], axis=1))  # in order
    assert abs(arc_length(got) / arc_length(truth) - 1.0) < 0.01


def test_a_crossing_is_ordered_from_one_frame() -> None:
    axis, strands = _loop()
    images = rope_images(strands, seed=3)
    truth = resample(axis, 50)
    cloud = object_points(images, Seeing.of(CFG)).points
    spanning = spanning_path(cloud, 0.01)
    assert arc_length(spanning) < 0.9 * arc_length(axis)  # the spanning tree takes a short cut
    start = CFG.model_copy(update={"curve": Curve(reference_point=tuple(axis[0, :2]))})
    _in_order(_nodes(images, cfg=start), truth)  # node 0 is the end nearest the reference


def test_a_crossing_is_ordered_with_the_tracked_nodes() -> None:
    axis, strands = _loop()
    images = rope_images(strands, seed=3)
    truth = resample(axis, 50)
    tracked = truth + np.random.default_rng(4).normal(0.0, 0.002, truth.shape)
    _in_order(_nodes(images, Previous(truth, tracked)), truth)


def test_too_few_object_points_names_the_state_and_region() -> None:
    images = rope_images([_wavy()], seed=5)
    before = images.colour.copy(), images.depth.copy()
    cfg = CFG.model_copy(update={"region": Region(x=(0.0, 0.2))})
    want = r"^r\.bag: state 1: 0 object points in the region \(\d+ pixels by colour\), need 60; "
    with pytest.raises(ExtractError, match=want + r".* region x \(0\.0, 0\.2\)"):
        _nodes(images, cfg=cfg)
    assert np.array_equal(images.colour, before[0]) and np.array_equal(images.depth, before[1])
