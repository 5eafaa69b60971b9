"""Rendering a scene plan into sensor images, frame by frame (seeded per frame)."""

from collections.abc import Iterator, Sequence
from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from tsreg_cli.sample.meshes import Mesh, gripper, merge
from tsreg_cli.sample.render import render
from tsreg_cli.sample.scenes import ScenePlan
from tsreg_cli.sample.sensor import SensorImages, SensorModel, kinect
from tsreg_cli.sample.timeline import FramePlan

PERIOD_NS = 100_000_000  # 10 Hz
START_NS = 1_700_000_000_000_000_000  # fixed, so that recordings are reproducible


class SensorFrame(NamedTuple):
    stamp_ns: int
    plan: FramePlan
    depth: NDArray[np.float32]  # (H, W) metres, 0 = no reading
    colour: NDArray[np.uint8]  # (H, W, 3) rgb8
    more: tuple[SensorImages, ...] = ()  # what the scene's other cameras saw


def frame_mesh(scene: ScenePlan, frame: FramePlan) -> Mesh:
    arms = [gripper(a.tcp, np.radians(a.yaw_deg), a.closed) for a in frame.arms.values()]
    return merge([scene.static, frame.mesh, *arms])


def sensor_frames(
    scene: ScenePlan,
    seed: int,
    sensor: SensorModel = SensorModel(),  # noqa: B008
) -> Iterator[SensorFrame]:
    """Render and add sensor noise to every frame of ``scene``, for each of its cameras."""
    for (frame,) in seeded_frames(scene, (seed,), sensor):
        yield frame


def seeded_frames(
    scene: ScenePlan,
    seeds: Sequence[int],
    sensor: SensorModel = SensorModel(),  # noqa: B008
) -> Iterator[tuple[SensorFrame, ...]]:
    """:func:`sensor_frames` for several noise seeds at once, each frame rendered only once:
    item i is frame i as each seed gives it, in the order of ``seeds``."""
    for index, frame in enumerate(scene.frames):
        mesh = frame_mesh(scene, frame)
        clean = [render(camera, mesh) for camera in scene.cameras]
        seeded = []
        for seed in seeds:
            images = [
                kinect(view.depth, view.colour, np.random.default_rng(rng), sensor)
                for view, rng in zip(clean, _streams(seed, index, len(clean)), strict=True)
            ]
            stamp = START_NS + index * PERIOD_NS
            seeded.append(
                SensorFrame(stamp, frame, images[0].depth, images[0].colour, tuple(images[1:]))
            )
        yield tuple(seeded)


def _streams(seed: int, index: int, cameras: int) -> list[list[int]]:
    """The random streams of frame ``index``'s cameras: camera 0's is (seed, index), camera k's
    (seed, index, k)."""
    return [[seed, index], *([seed, index, k] for k in range(1, cameras))]
