"""What the Kinect makes of a perfect rendering: depth noise, disparity steps, holes, colour noise.

Numbers from the sensing facts: depth noise about 1.5 mm at 1 m growing with distance squared,
quantised by disparity (1/8 pixel steps, 7.5 cm baseline, 580 px infrared focal length), no
reading at object edges and outside 0.5-4 m.
"""

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

_BASELINE_FOCAL = 0.075 * 580.0 * 8.0  # metres * (1/8 pixel)


class SensorImages(NamedTuple):
    depth: NDArray[np.float32]  # (H, W) metres, 0 = no reading
    colour: NDArray[np.uint8]  # (H, W, 3) rgb8


@dataclass(frozen=True)
class SensorModel:
    """How noisy the sensor is: depth noise (m standard deviation at 1 m, growing with the
    square of distance) and colour noise (standard deviation in 8-bit levels)."""

    noise_at_1m: float = 0.0015
    colour_noise: float = 1.0


def kinect(
    depth: NDArray[np.float32],
    colour: NDArray[np.float64],
    rng: np.random.Generator,
    sensor: SensorModel = SensorModel(),
) -> SensorImages:
    """Apply the sensor model to one rendered frame (seeded by ``rng``)."""
    noise_at_1m, colour_noise = sensor.noise_at_1m, sensor.colour_noise
    z = depth.astype(np.float64)
    valid = np.isfinite(z) & (z > 0.5) & (z < 4.0)
    z = np.where(valid, z, 1.0)
    z = z + rng.standard_normal(z.shape) * noise_at_1m * z**2
    disparity = np.round(_BASELINE_FOCAL / z)
    z = _BASELINE_FOCAL / disparity
    # Holes where the depth jumps (shadowed or mixed pixels), and a few at random along them.
    seen = np.where(np.isfinite(depth), depth, 10.0)  # nothing hit: far beyond the table
    gy = np.abs(np.diff(seen, axis=0, prepend=seen[:1]))
    gx = np.abs(np.diff(seen, axis=1, prepend=seen[:, :1]))
    edge = np.maximum(gx, gy) > 0.004
    drop = edge & (rng.random(z.shape) < 0.6)
    valid &= ~drop
    out_depth = np.where(valid, z, 0.0).astype(np.float32)
    srgb = np.clip(colour, 0.0, 1.0) ** (1 / 2.2) * 255.0
    noisy = srgb + rng.standard_normal(srgb.shape[:2])[..., None] * colour_noise
    return SensorImages(out_depth, np.clip(np.round(noisy), 0, 255).astype(np.uint8))
