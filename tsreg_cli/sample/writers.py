"""Writing a recording as a ROS 1 bag, a ROS 2 bag folder (sqlite3 or mcap) or a bare MCAP file."""

from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any, Literal

from tsreg_cli.sample.camera import Camera
from tsreg_cli.sample.frames import SensorFrame
from tsreg_cli.sample.messages import Builder, ImageOptions, Streams, frame_messages, topics

Format = Literal["ros1", "ros2-sqlite3", "ros2-mcap", "mcap"]
SUFFIX: dict[str, str] = {"ros1": ".bag", "ros2-sqlite3": "", "ros2-mcap": "", "mcap": ".mcap"}
Cameras = Camera | tuple[Camera, ...]


def _ordered(builder: Builder, frames: Iterable[SensorFrame], cameras: tuple[Camera, ...],
             opts: ImageOptions, streams: Streams) -> Iterable[tuple[str, int, Any]]:  # fmt: skip
    """Every message in log-time order; a message is held until no later frame can come
    before it (the messages of one frame are logged within one frame period of its time)."""
    pending: list[tuple[str, int, Any]] = []
    for i, frame in enumerate(frames):
        msgs = frame_messages(builder, frame, cameras, opts, i, streams)
        pending = sorted(pending + msgs, key=lambda m: m[1])
        due = [m for m in pending if m[1] < frame.stamp_ns]
        now = [m for m in pending if m[1] >= frame.stamp_ns]
        if not streams.depth_delay_ms and not streams.jitter_ms:
            # Markers are stamped 1 ms after their frame: hold them until the next frame.
            due, now = (
                [*due, *(m for m in now if m[0] != "marker")],
                [m for m in now if m[0] == "marker"],
            )
        yield from due
        pending = now
    yield from pending


def write_recording(
    path: Path,
    fmt: Format,
    frames: Iterable[SensorFrame],
    camera: Cameras,
    opts: ImageOptions,
    progress: Callable[[], None] = lambda: None,
    streams: Streams = Streams(),  # noqa: B008
) -> None:
    """Write every frame's messages to ``path`` (a new file, or folder for ROS 2 bags).

    ``camera`` is the scene's camera, or all its cameras (``ScenePlan.cameras``).
    """
    from rosbags.typesys import Stores, get_typestore

    cameras = camera if isinstance(camera, tuple) else (camera,)
    layout = topics(cameras, opts, streams)
    if fmt == "ros1":
        from rosbags.typesys import get_types_from_msg

        ts1 = get_typestore(Stores.ROS1_NOETIC)
        # Noetic's store lacks tf2_msgs; its TFMessage is one field.
        ts1.register(
            get_types_from_msg(
                "geometry_msgs/TransformStamped[] transforms", "tf2_msgs/msg/TFMessage"
            )
        )
        messages = _ordered(Builder(ts1, ros1=True), frames, cameras, opts, streams)
        _write_ros1(path, layout, messages, ts1, progress)
    else:
        ts = get_typestore(Stores.ROS2_HUMBLE)
        messages = _ordered(Builder(ts, ros1=False), frames, cameras, opts, streams)
        if fmt == "mcap":
            _write_mcap(path, layout, messages, ts, progress)
        else:
            _write_ros2(path, fmt, layout, messages, ts, progress)


Layout = dict[str, tuple[str, str]]
Messages = Iterable[tuple[str, int, Any]]


def _write_ros1(
    path: Path, layout: Layout, messages: Messages, ts: Any, progress: Callable[[], None]
) -> None:
    from rosbags.rosbag1 import Writer

    writer = Writer(path)
    writer.set_compression(Writer.CompressionFormat.BZ2)
    with writer:
        conns = {
            key: writer.add_connection(
                topic, kind, typestore=ts, latching=1 if key in {"tf_static", "tf"} else None
            )
            for key, (topic, kind) in layout.items()
        }
        for key, t, msg in messages:
            writer.write(conns[key], t, ts.serialize_ros1(msg, layout[key][1]))
            if key == "colour":
                progress()


def _write_ros2(
    path: Path,
    fmt: Format,
    layout: Layout,
    messages: Messages,
    ts: Any,
    progress: Callable[[], None],
) -> None:
    from rosbags.rosbag2 import StoragePlugin, Writer
    from rosbags.rosbag2.enums import CompressionFormat, CompressionMode

    storage = StoragePlugin.SQLITE3 if fmt == "ros2-sqlite3" else StoragePlugin.MCAP
    writer = Writer(path, version=8, storage_plugin=storage)
    mode = CompressionMode.MESSAGE if fmt == "ros2-sqlite3" else CompressionMode.STORAGE
    writer.set_compression(mode, CompressionFormat.ZSTD)
    with writer:
        conns = {
            key: writer.add_connection(topic, kind, typestore=ts)
            for key, (topic, kind) in layout.items()
        }
        for key, t, msg in messages:
            writer.write(conns[key], t, ts.serialize_cdr(msg, layout[key][1]))
            if key == "colour":
                progress()


def _write_mcap(
    path: Path, layout: Layout, messages: Messages, ts: Any, progress: Callable[[], None]
) -> None:
    from mcap.writer import CompressionType, Writer

    with path.open("wb") as stream:
        writer = Writer(stream, compression=CompressionType.ZSTD, chunk_size=4 * 1024 * 1024)
        writer.start(profile="ros2", library="tsreg sample")
        channels = {}
        for key, (topic, kind) in layout.items():
            schema = writer.register_schema(
                name=kind,
                encoding="ros2msg",
                data=ts.generate_msgdef(kind, ros_version=2)[0].encode(),
            )
            channels[key] = writer.register_channel(
                topic=topic, message_encoding="cdr", schema_id=schema
            )
        for seq, (key, t, msg) in enumerate(messages):
            data = bytes(ts.serialize_cdr(msg, layout[key][1]))
            writer.add_message(channels[key], log_time=t, data=data, publish_time=t, sequence=seq)
            if key == "colour":
                progress()
        writer.finish()  # type: ignore[no-untyped-call]
