"""A flat strip's creases and ends: recovered from synthetic hems of known shape."""

import numpy as np
import pytest
from scipy.signal import savgol_filter

from tsreg_cli.extract.strip import sharpen_creases, square_end
from tsreg_cli.polyline import arc_length


def _folded_edge() -> tuple[np.ndarray, np.ndarray]:
    """An edge folded over by 113 degrees, 1 cm apart like the bins (B, 3), and its crease (3,)."""
    crease = np.array([0.75, 0.045, 0.003])
    turn = np.radians(113.0)
    before = crease + np.outer(np.arange(-18, 0) * 0.01, [0.0, 1.0, 0.0])
    beyond = crease + np.outer(np.arange(1, 10) * 0.01, [-np.sin(turn), np.cos(turn), 0.0])
    return np.vstack([before, crease, beyond]), crease


def test_a_smoothed_crease_gets_its_corner_back() -> None:
    edge, crease = _folded_edge()
    rounded = savgol_filter(edge, 7, 3, axis=0, mode="interp")
    assert arc_length(rounded) < arc_length(edge) - 0.004  # the smoothing cuts the corner
    sharp = sharpen_creases(rounded, 4, 0.01)
    assert np.min(np.linalg.norm(sharp - crease, axis=1)) < 1e-3
    assert arc_length(sharp) == pytest.approx(arc_length(edge), rel=0.002)


def test_a_circular_bend_is_no_crease() -> None:
    for radius in np.arange(0.03, 0.5, 0.01):  # points 1 cm apart, as the bins are
        a = np.linspace(0.0, np.pi, int(np.pi * radius / 0.01) + 1)
        arc = np.column_stack([radius * np.cos(a), radius * np.sin(a), np.zeros_like(a)])
        assert np.array_equal(sharpen_creases(arc, 4, 0.01), arc)


def test_a_hooked_end_is_cut_square() -> None:
    line = np.column_stack([np.linspace(0.0, 0.1, 11), np.zeros(11), np.zeros(11)])
    line[0] = [0.005, 0.006, 0.0]  # the last median hooked sideways
    end_points = np.array([[-0.003, 0.002, 0.0], [0.0, -0.003, 0.0], [0.004, 0.001, 0.0]])
    out = square_end(line, end_points, 0.01, 0.002)
    assert np.allclose(out[0], [-0.0035, 0.0, 0.0], atol=1e-9)  # a quarter voxel out
    assert np.allclose(out[1:], line[1:])
