"""The 3-D tangent representation: exact inversion, length kept, flat = planar, when it is used."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tsreg_cli.errors import TangentError
from tsreg_cli.polyline import arc_length, segment_lengths
from tsreg_cli.tangent import to_tangent
from tsreg_cli.tangent.spatial import (
    integrate_spatial,
    layered_length,
    needs_height,
    spatial_points,
    to_spatial,
)


def random_space_curve(seed: int, n: int, vertical: float) -> np.ndarray:
    """A random 3-D polyline; a share ``vertical`` of its segments straight up or down, and a
    few of no length at all."""
    rng = np.random.default_rng(seed)
    d = rng.normal(0.0, 1.0, (n - 1, 3)) * rng.uniform(0.001, 0.05, (n - 1, 1))
    up = rng.random(n - 1) < vertical
    d[up, :2] = 0.0
    d[rng.random(n - 1) < 0.05] = 0.0
    d[0] = (0.01, 0.0, 0.002)  # never all vertical, never of no length
    return np.vstack((np.zeros(3), np.cumsum(d, axis=0))) + rng.uniform(-1, 1, 3)


@settings(max_examples=80, deadline=None)
@given(
    seed=st.integers(0, 2**32 - 1),
    n=st.integers(3, 120),
    vertical=st.sampled_from([0.0, 0.2, 0.6]),
    anchor_frac=st.floats(0, 1),
)
def test_integrate_spatial_inverts_to_spatial(
    seed: int, n: int, vertical: float, anchor_frac: float
) -> None:
    nodes = random_space_curve(seed, n, vertical)
    anchor = min(int(anchor_frac * n), n - 1)
    curve = to_spatial(nodes)
    assert np.all(np.abs(curve.pitch) <= np.pi / 2)
    back = integrate_spatial(curve.yaw, curve.pitch, curve.segment_lengths, anchor, nodes[anchor])
    np.testing.assert_allclose(back, nodes, atol=1e-12)


@settings(max_examples=80, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(3, 100))
def test_any_yaws_and_pitches_keep_the_length(seed: int, n: int) -> None:
    rng = np.random.default_rng(seed)
    yaw = rng.uniform(-20.0, 20.0, n)
    pitch = rng.uniform(-np.pi / 2, np.pi / 2, n)
    lengths = rng.uniform(0.0, 0.05, n - 1)
    anchor = int(rng.integers(0, n))
    at = rng.uniform(-1, 1, 3)
    nodes = integrate_spatial(yaw, pitch, lengths, anchor, at)
    np.testing.assert_allclose(segment_lengths(nodes), lengths, atol=1e-12)
    np.testing.assert_allclose(nodes[anchor], at, atol=1e-15)


@settings(max_examples=40, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), n=st.integers(3, 80), z=st.floats(-0.5, 0.5))
def test_a_flat_curve_has_no_pitch_and_the_planar_yaws(seed: int, n: int, z: float) -> None:
    rng = np.random.default_rng(seed)
    xy = np.cumsum(rng.normal(0, 0.02, (n, 2)), axis=0)
    nodes = np.column_stack((xy, np.full(n, z)))
    curve = to_spatial(nodes)
    np.testing.assert_array_equal(curve.pitch, 0.0)
    np.testing.assert_allclose(curve.yaw, to_tangent(nodes).angles, atol=1e-12)
    np.testing.assert_allclose(curve.segment_lengths, to_tangent(nodes).segment_lengths)


def test_points_weigh_a_degree_of_pitch_as_a_degree_of_yaw() -> None:
    nodes = np.array([[0, 0, 0], [0.01, 0, 0], [0.02, 0, 0.01], [0.02, 0.01, 0.02]], float)
    points = spatial_points(to_spatial(nodes), np.linspace(0, 1, 4), 4, 10.0, 1.0, 1.0)
    np.testing.assert_allclose(points[:, 0], [0, 10, 20, 30])
    np.testing.assert_allclose(points[:, 1], [0, 0, 90, 90])
    np.testing.assert_allclose(points[:, 2], [0, 45, np.degrees(np.arctan2(0.01, 0.01)), 45])


def test_a_vertical_drop_is_kept_and_adds_nothing_horizontally() -> None:
    nodes = np.array([[0, 0, 0.1], [0.01, 0, 0.1], [0.01, 0, 0.05], [0.01, 0, 0.0], [0.02, 0, 0]])
    curve = to_spatial(nodes)
    np.testing.assert_allclose(np.degrees(curve.pitch), [0, -90, -90, 0, 0])
    back = integrate_spatial(curve.yaw, curve.pitch, curve.segment_lengths, 0, nodes[0])
    np.testing.assert_allclose(back, nodes, atol=1e-12)
    assert arc_length(back) == pytest.approx(0.12)


def test_a_fold_is_layered_a_crossing_is_not() -> None:
    s = np.linspace(0.0, 0.3, 41)
    flat = np.column_stack((s, np.zeros_like(s), np.zeros_like(s)))
    assert not needs_height(flat)
    # folded in half: the second half back over the first, one layer (6 mm) up
    half = np.column_stack((s[:21], np.zeros(21), np.zeros(21)))
    top = np.column_stack((s[19::-1], np.full(20, 0.002), np.full(20, 0.006)))
    folded = np.vstack((half, top))
    assert layered_length(folded) > 0.1
    assert needs_height(folded)
    # a rope crossing itself once, one diameter (1 cm) over itself
    t = np.linspace(-0.15, 0.15, 31)
    first = np.column_stack((t, np.zeros_like(t), np.zeros_like(t)))
    turn = np.array([[0.16, 0.05, 0.0], [0.1, 0.15, 0.0]])
    second = np.column_stack((np.full_like(t, 0.001), t[::-1], 0.01 * np.exp(-((t / 0.01) ** 2))))
    crossing = np.vstack((first, turn, second))
    assert layered_length(crossing) < 0.03
    assert not needs_height(crossing)
    lifted = flat.copy()
    lifted[-10:, 2] = np.linspace(0.0, 0.08, 10)
    assert needs_height(lifted)


def test_errors_name_the_mismatch() -> None:
    with pytest.raises(TangentError, match="3 yaws need 3 pitches and 2 segment lengths"):
        integrate_spatial(np.zeros(3), np.zeros(3), np.zeros(3), 0, np.zeros(3))
    with pytest.raises(TangentError, match="anchor node 5 out of range for 3 nodes"):
        integrate_spatial(np.zeros(3), np.zeros(3), np.zeros(2), 5, np.zeros(3))
