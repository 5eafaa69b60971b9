"""A hem folded onto itself, from the strip the camera sees (tsreg_cli.extract.fold)."""

import numpy as np
import pytest

from tsreg_cli.extract.fold import fold_over, folded_nodes
from tsreg_cli.polyline import arc_length, resample

NODES = 50
BLUR = 0.01  # m, the smoothed step's half width in the strips below
TABLE_Z = 0.003
THICK = 0.003


def _hem(u: np.ndarray, radius: float, yaw: float) -> np.ndarray:
    """Points (K, 3) at arc lengths ``u`` along a hem curved with ``radius`` in the plane."""
    angle = u / radius
    x, y = radius * np.sin(angle), radius * (1.0 - np.cos(angle))
    c, s = np.cos(yaw), np.sin(yaw)
    return np.column_stack([0.6 + c * x - s * y, 0.1 + s * x + c * y, np.full(len(u), TABLE_Z)])


def _folded(length: float, overlap: float, radius: float, yaw: float) -> tuple[np.ndarray, ...]:
    """The seen strip (n, 3) and the folded hem's nodes (n, 3), free end of the top first: the
    hem's material ``length`` m, the top layer ``overlap`` m of it, a thickness up."""
    seen = length - overlap
    u = np.linspace(0.0, seen, 400)
    strip = _hem(u, radius, yaw)
    strip[:, 2] += THICK * np.clip((u - seen + overlap) / BLUR / 2 + 0.5, 0.0, 1.0)  # smoothed
    top = _hem(np.linspace(seen - overlap, seen, 100), radius, yaw) + np.array([0.0, 0.0, THICK])
    bottom = _hem(np.linspace(seen, 0.0, 400), radius, yaw)
    return resample(strip, NODES), resample(np.vstack([top, bottom]), NODES)


@pytest.mark.parametrize(
    ("length", "overlap", "radius", "yaw"),
    [(0.36, 0.08, 50.0, 0.3), (0.42, 0.15, 0.6, -1.0), (0.30, 0.04, 0.4, 2.0)],
)
def test_the_hidden_layer_is_laid_under_the_top_one(
    length: float, overlap: float, radius: float, yaw: float
) -> None:
    strip, want = _folded(length, overlap, radius, yaw)
    got = fold_over(strip, length, BLUR)
    assert got is not None
    assert np.mean(np.linalg.norm(got.nodes - want, axis=1)) < 0.001
    assert abs(arc_length(got.nodes) / arc_length(want) - 1.0) < 0.01
    assert got.overlap == pytest.approx(overlap, abs=0.001)
    assert got.step == pytest.approx(THICK, abs=0.0005)
    top = got.nodes[: int(NODES * overlap / length) - 1, 2]
    assert np.allclose(top, TABLE_Z + THICK, atol=0.0005)
    assert np.allclose(got.nodes[int(NODES * overlap / length) + 2 :, 2], TABLE_Z, atol=0.0005)


def test_a_strip_as_long_as_the_hem_or_under_half_of_it_is_no_fold() -> None:
    strip = _hem(np.linspace(0.0, 0.36, NODES), 50.0, 0.0)
    assert fold_over(strip, 0.36, BLUR) is None
    assert fold_over(strip, 0.80, BLUR) is None


def test_the_tracked_nodes_tell_which_end_is_folded_and_which_is_node_0() -> None:
    strip, want = _folded(0.36, 0.08, 50.0, 0.3)
    tracked = want + np.random.default_rng(0).normal(0.0, 0.02, want.shape)
    for seen, nodes in ((strip, want), (strip[::-1], want), (strip, want[::-1])):
        got = folded_nodes(seen, 0.36, nodes + (tracked - want), BLUR)
        assert got is not None
        assert np.mean(np.linalg.norm(got - nodes, axis=1)) < 0.001
