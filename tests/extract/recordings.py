"""Small recordings written in tmp_path for the extract tests (optionally tampered with)."""

import dataclasses
from collections.abc import Callable
from functools import cache
from pathlib import Path
from typing import Any

from tsreg_cli.sample import ImageOptions, ScenePlan, sensor_frames, straighten, write_recording
from tsreg_cli.sample.frames import SensorFrame
from tsreg_cli.sample.writers import Format

Mutate = Callable[[str, Any], Any | None]  # (topic key, message) -> message, or None to drop
Retime = Callable[[str, int, int], int | None]  # (topic key, frame index, log time ns) -> new


@cache
def scene(name: str) -> tuple[ScenePlan, tuple[SensorFrame, ...]]:
    plan = straighten(name, transport=2, rest=1) if name == "train" else straighten(name)
    return plan, tuple(sensor_frames(plan, 7))


def write(
    path: Path,
    fmt: Format,
    name: str = "test_2",
    images: ImageOptions = ImageOptions(),  # noqa: B008
) -> Path:
    plan, frames = scene(name)
    write_recording(path, fmt, frames, plan.camera, images)
    return path


def _same_time(key: str, index: int, stamp_ns: int) -> int:
    return stamp_ns


def write_tampered(
    path: Path, mutate: Mutate, name: str = "test_2", retime: Retime = _same_time
) -> Path:
    """A ROS 2 mcap bag whose messages pass through ``mutate`` first, logged at the times
    ``retime`` gives (None drops the message).
    """
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.typesys import Stores, get_typestore

    from tsreg_cli.sample.messages import TOPICS, Builder, frame_messages

    plan, frames = scene(name)
    ts = get_typestore(Stores.ROS2_HUMBLE)
    builder = Builder(ts, ros1=False)
    logged: list[tuple[int, str, Any]] = []
    for i, frame in enumerate(frames):
        for key, t, msg in frame_messages(builder, frame, (plan.camera,), ImageOptions(), i):
            changed, when = mutate(key, msg), retime(key, i, t)
            if changed is not None and when is not None:
                logged.append((when, key, changed))
    with Writer(path, version=8, storage_plugin=StoragePlugin.MCAP) as writer:
        conns: dict[str, Any] = {}
        for t, key, msg in sorted(logged, key=lambda m: m[0]):
            if key not in conns:
                conns[key] = writer.add_connection(TOPICS[key][0], TOPICS[key][1], typestore=ts)
            writer.write(conns[key], t, ts.serialize_cdr(msg, TOPICS[key][1]))
    return path


def replace(msg: Any, **fields: Any) -> Any:
    return dataclasses.replace(msg, **fields)


def write_json_mcap(path: Path, name: str = "test_2", png: bool = False) -> Path:
    """A non-ROS MCAP of the scene: JSON messages shaped like Foxglove's schemas (colour as a
    PNG ``foxglove.CompressedImage`` with ``png``)."""
    import base64
    import json

    import numpy as np
    from mcap.writer import Writer
    from scipy.spatial.transform import Rotation

    from tsreg_cli.sample.messages import CAMERA_FRAME, TOPICS

    plan, frames = scene(name)
    cam = plan.camera
    pose = cam.world_from_camera
    q = Rotation.from_matrix(pose[:3, :3]).as_quat()
    with path.open("wb") as stream:
        writer = Writer(stream)
        writer.start(profile="", library="tsreg tests")
        schemas = {
            key: writer.register_schema(name=kind, encoding="jsonschema", data=b"{}")
            for key, kind in {
                "colour": "foxglove.CompressedImage" if png else "foxglove.RawImage",
                "depth": "foxglove.RawImage",
                "camera_info": "foxglove.CameraCalibration", "tf_static": "foxglove.FrameTransform",
                "marker": "tsreg.Marker",
            }.items()
        }  # fmt: skip
        channels = {
            key: writer.register_channel(TOPICS[key][0], message_encoding="json", schema_id=sid)
            for key, sid in schemas.items()
        }

        def put(key: str, t: int, body: dict[str, Any]) -> None:
            writer.add_message(channels[key], log_time=t, publish_time=t,
                               data=json.dumps(body).encode())  # fmt: skip

        def image(pixels: Any, encoding: str, t: int) -> dict[str, Any]:
            raw = np.ascontiguousarray(pixels).tobytes()
            return {"timestamp": {"sec": t // 10**9, "nsec": t % 10**9},
                    "frame_id": CAMERA_FRAME, "width": pixels.shape[1], "height": pixels.shape[0],
                    "encoding": encoding, "step": len(raw) // pixels.shape[0],
                    "data": base64.b64encode(raw).decode()}  # fmt: skip

        t0 = frames[0].stamp_ns
        put("tf_static", t0, {
            "parent_frame_id": "world", "child_frame_id": CAMERA_FRAME,
            "translation": dict(zip("xyz", pose[:3, 3].tolist(), strict=True)),
            "rotation": dict(zip("xyzw", q.tolist(), strict=True)),
        })  # fmt: skip
        for f in frames:
            t = f.stamp_ns
            put("camera_info", t, {"width": cam.width, "height": cam.height,
                                   "K": cam.k.ravel().tolist()})  # fmt: skip
            if png:
                import io

                from PIL import Image

                buffer = io.BytesIO()
                Image.fromarray(f.colour).save(buffer, format="PNG")
                stamp = {"sec": t // 10**9, "nsec": t % 10**9}
                encoded = base64.b64encode(buffer.getvalue()).decode()
                body = {"timestamp": stamp, "frame_id": CAMERA_FRAME, "format": "png"}
                put("colour", t, {**body, "data": encoded})
            else:
                put("colour", t, image(f.colour, "rgb8", t))
            put("depth", t, image(np.round(f.depth * 1000).astype("<u2"), "16UC1", t))
            for m in f.plan.markers:
                put("marker", t + 1_000_000, {"data": m})
        writer.finish()  # type: ignore[no-untyped-call]
    return path
