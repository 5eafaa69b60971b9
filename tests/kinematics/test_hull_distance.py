"""The GJK distance between convex hulls (tsreg_cli.kinematics.hull_distance) against the hull of
the Minkowski difference (tests/kinematics/hulls.py, Qhull): random convex point sets, seeded,
separated, touching and intersecting."""

import numpy as np
import pytest

from tests.kinematics.hulls import minkowski_distance
from tsreg_cli.arrays import FloatArray
from tsreg_cli.kinematics.hull_distance import LINKS, hull_distance, link_hulls


def _blob(rng: np.random.Generator, n: int) -> FloatArray:
    """n points of a random ellipsoid's surface and inside, tens of centimetres across."""
    turn = np.linalg.qr(rng.normal(size=(3, 3)))[0]
    axes = rng.uniform(0.02, 0.2, 3)
    points = rng.normal(size=(n, 3))
    points *= rng.uniform(0.6, 1.0, (n, 1)) / np.linalg.norm(points, axis=1, keepdims=True)
    out: FloatArray = (points * axes) @ turn.T
    return out


def _unit(rng: np.random.Generator) -> FloatArray:
    u = rng.normal(size=3)
    out: FloatArray = u / np.linalg.norm(u)
    return out


def test_gjk_agrees_with_the_minkowski_hull_on_separated_sets() -> None:
    rng = np.random.default_rng(2020)
    separated = 0
    for _ in range(80):
        a, b = _blob(rng, int(rng.integers(4, 25))), _blob(rng, int(rng.integers(4, 25)))
        b = b + _unit(rng) * rng.uniform(0.05, 0.6)
        truth = minkowski_distance(a, b)
        if truth == 0.0:
            continue  # the draw overlaps: the intersecting case is below
        separated += 1
        got = hull_distance(a, b)
        assert got.lower <= got.upper
        assert got.upper == pytest.approx(truth, abs=1e-9)
        assert got.lower == pytest.approx(truth, abs=1e-9)
        assert got.lower <= truth + 1e-12  # the lower end is a bound: never above the truth
    assert separated >= 50


def test_gjk_is_zero_for_touching_sets() -> None:
    # b moved so that its lowest vertex along u is a's highest: they share that point and the
    # plane through it separates them
    rng = np.random.default_rng(7)
    for _ in range(40):
        a, b = _blob(rng, 15), _blob(rng, 15)
        u = _unit(rng)
        b = b - b[np.argmin(b @ u)] + a[np.argmax(a @ u)]
        assert minkowski_distance(a, b) == pytest.approx(0.0, abs=1e-12)
        got = hull_distance(a, b)
        assert got.upper == pytest.approx(0.0, abs=1e-9) and got.lower <= 1e-9


def test_gjk_is_zero_for_intersecting_sets() -> None:
    rng = np.random.default_rng(11)
    for _ in range(40):
        a, b = _blob(rng, 20), _blob(rng, 20)
        b = b + _unit(rng) * rng.uniform(0.0, 0.01)  # both hold the origin's neighbourhood
        assert minkowski_distance(a, b) == 0.0
        got = hull_distance(a, b)
        assert got.upper == 0.0 and got.lower <= 0.0


def test_a_carried_simplex_gives_the_same_distance() -> None:
    # the playback starts each sample of a pair from the last sample's simplex
    rng = np.random.default_rng(5)
    a, b = _blob(rng, 30), _blob(rng, 30) + np.array([0.4, 0.0, 0.0])
    start = hull_distance(a, b).simplex
    for step in range(20):
        moved = b + np.array([-0.01 * step, 0.002 * step, 0.0])
        cold, warm = hull_distance(a, moved), hull_distance(a, moved, start)
        assert warm.upper == pytest.approx(cold.upper, abs=1e-9)
        assert warm.upper == pytest.approx(minkowski_distance(a, moved), abs=1e-9)
        start = warm.simplex


def test_a_segment_is_a_hull_of_two_points() -> None:
    # the gripper's capsule against a link: the hull's distance from the capsule's segment
    corners = np.array(np.meshgrid([0, 1], [0, 1], [0, 1])).reshape(3, -1).T.astype(float)
    segment = np.array([[2.0, -1.0, 0.5], [2.0, 3.0, 0.5]])
    assert hull_distance(corners, segment).upper == pytest.approx(1.0)


def test_the_package_holds_every_links_hull_vertices() -> None:
    hulls = link_hulls()
    assert len(hulls) == len(LINKS) == 7
    assert sum(len(h) for h in hulls) == 11065
    for h in hulls:
        assert h.shape[1] == 3 and h.dtype == np.float64
        np.testing.assert_array_equal(h, h.astype(np.float32))  # the STL's values, exactly
