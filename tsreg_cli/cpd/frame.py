"""The coordinates the EM runs in, and the way back to input units.

Without normalisation both sets are only shifted by the target's mean (distances, and so every
CPD model, are unchanged; the shift keeps ``|x|^2 + |y|^2 - 2 x.y`` well conditioned). With it,
each set is centred on its own mean and both are divided by one common scale.
"""

from typing import NamedTuple

import numpy as np

from tsreg_cli.arrays import FloatArray
from tsreg_cli.cpd.result import Normalization


class Frame(NamedTuple):
    X: FloatArray  # (N, D) target, working units
    Y: FloatArray  # (M, D) moving set, working units
    normalization: Normalization


def working_frame(X: FloatArray, Y: FloatArray, normalize: bool) -> Frame:
    """Working copies of X (N, D) and Y (M, D) and the map back (see module docstring)."""
    x_mean = X.mean(axis=0)
    if not normalize:
        norm = Normalization(
            source_mean=x_mean, target_mean=x_mean.copy(), scale=1.0, target_scale=1.0
        )
        return Frame(X - x_mean, Y - x_mean, norm)
    y_mean = Y.mean(axis=0)
    xc = X - x_mean
    yc = Y - y_mean
    scale = float(np.sqrt((np.sum(xc * xc) + np.sum(yc * yc)) / (X.shape[0] + Y.shape[0])))
    if scale == 0.0:
        scale = 1.0
    norm = Normalization(source_mean=y_mean, target_mean=x_mean, scale=scale, target_scale=scale)
    return Frame(xc / scale, yc / scale, norm)


def to_input(points: FloatArray, norm: Normalization) -> FloatArray:
    """Working-unit points of the target side (N or M, D) back in input units."""
    out: FloatArray = points * norm.target_scale + norm.target_mean
    return out
