"""Rendering a scene plan into sensor images, frame by frame (seeded per frame)."""

from collections.abc import Iterator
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
    for index, frame in enumerate(scene.frames):
        mesh = frame_mesh(scene, frame)
        clean = render(scene.camera, mesh)
        images = kinect(clean.depth, clean.colour, np.random.default_rng([seed, index]), sensor)
        more = []
        for k, camera in enumerate(scene.more_cameras, start=1):
            view = render(camera, mesh)
            more.append(kinect(view.depth, view.colour, np.random.default_rng([seed, index, k]),
                               sensor))  # fmt: skip
        yield SensorFrame(
            START_NS + index * PERIOD_NS, frame, images.depth, images.colour, tuple(more)
        )
