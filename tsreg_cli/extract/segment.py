"""Object pixels by colour (HSV thresholds, computed only where the colour is saturated enough)."""

import numpy as np
from numpy.typing import NDArray

from tsreg_cli.models.extract_config import ColourThresholds


def colour_mask(rgb: NDArray[np.uint8], t: ColourThresholds) -> NDArray[np.bool_]:
    """(H, W) pixels whose hue lies in the range, saturation above its minimum and value within
    its bounds. A grey image (H, W) (mono8) has no hue: only its value is tested.
    """
    if rgb.ndim == 2:
        return (rgb >= t.value_min * 255.0) & (rgb <= t.value_max * 255.0)
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    mx = np.maximum(np.maximum(r, g), b)
    chroma = mx - np.minimum(np.minimum(r, g), b)  # uint8: mx >= min, no wrap
    # A loose saturation test in integers over the whole image (256 chroma >= floor(256 s) mx
    # keeps every pixel with chroma / mx >= s), the exact one on the few that pass.
    loose = np.uint16(np.floor(256 * t.saturation_min))
    candidate = (mx >= t.value_min * 255.0) & (chroma > 0)
    if t.value_max < 1.0:
        candidate &= mx <= t.value_max * 255.0
    candidate &= chroma.astype(np.uint16) * np.uint16(256) >= loose * mx
    ys, xs = np.nonzero(candidate)
    mask = np.zeros(rgb.shape[:2], dtype=bool)
    m, c = mx[ys, xs].astype(np.float64), chroma[ys, xs].astype(np.float64)
    exact = c / m >= t.saturation_min
    ys, xs, m, c = ys[exact], xs[exact], m[exact], c[exact]
    if ys.size == 0:
        return mask
    rr, gg, bb = (ch[ys, xs].astype(np.float64) for ch in (r, g, b))
    hue = (
        np.where(
            m == rr,
            ((gg - bb) / c) % 6.0,
            np.where(m == gg, (bb - rr) / c + 2.0, (rr - gg) / c + 4.0),
        )
        * 60.0
    )
    lo, hi = t.hue_deg
    inside = (hue >= lo) & (hue <= hi) if lo <= hi else (hue >= lo) | (hue <= hi)
    mask[ys[inside], xs[inside]] = True
    return mask
