"""The frame source: one pass over a recording, yielding its colour frames and the operator's
markers in the order they were logged.

Each frame is one camera's colour image with its depth partner (paired by
:mod:`tsreg_cli.extract.sync` within the tolerance, by header stamps or log times), that
camera's intrinsics and pose as the recording gave them so far, and the arms' last pose and
gripper reading logged at or before the colour image. A frame is yielded once its depth partner
is known (or that there is none), and once every message logged at its time has been read. Only
those few images are held, and a frame's pixels are decoded only when asked for (at every n-th
pixel if wanted).
"""

import math
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from functools import partial
from typing import Any, Literal, NamedTuple

import numpy as np
from numpy.typing import NDArray

from tsreg_cli.arrays import FloatArray
from tsreg_cli.errors import RecordingError
from tsreg_cli.extract.arms import Arms, pose_of
from tsreg_cli.extract.geometry import (
    Intrinsics,
    check_image_size,
    intrinsics,
    transforms,
    world_from,
)
from tsreg_cli.extract.images import (
    decode_colour,
    decode_depth,
    frame_id,
    header_stamp,
    image_size,
)
from tsreg_cli.extract.markers import Marker
from tsreg_cli.extract.reader import RawMessage, Recording
from tsreg_cli.extract.sync import Heads, settle
from tsreg_cli.models.extract_config import Topics

Edges = Mapping[str, tuple[str, FloatArray]]  # child frame -> (parent, parent_from_child 4x4)
Stamps = Literal["header", "log"]
LATE_NS = 1_000_000_000  # a stream silent for this long (log time) has no partner coming

IMAGE_TYPES = {"sensor_msgs/msg/Image", "sensor_msgs/msg/CompressedImage", "foxglove.RawImage",
               "foxglove.CompressedImage"}  # fmt: skip
TYPES = {
    "colour": IMAGE_TYPES,
    "depth": IMAGE_TYPES,
    "camera_info": {"sensor_msgs/msg/CameraInfo", "foxglove.CameraCalibration"},
    "tf": {"tf2_msgs/msg/TFMessage", "foxglove.FrameTransform", "foxglove.FrameTransforms"},
    "marker": {"std_msgs/msg/String"},
    "pose": {"geometry_msgs/msg/PoseStamped"},
    "gripper": {"std_msgs/msg/Bool"},
}


class Images(NamedTuple):
    """A frame's images at every ``stride``-th pixel, and the camera that took them."""

    colour: NDArray[np.uint8]  # (H', W', 3) rgb, or (H', W') grey (mono8)
    depth: NDArray[np.float32]  # (H', W') metres, NaN = no reading
    stride: int
    camera: Intrinsics  # of the full-size image
    world_from_camera: FloatArray  # (4, 4)


class Frame(NamedTuple):
    stamp_ns: int  # the colour image's time (header stamp or log time, as ``sync_stamps``)
    paired: bool  # False: no depth image within the tolerance (``images`` then raises)
    arms: Arms  # logged at or before the colour image
    decode: Callable[[int], Images]  # stride -> images
    camera: int = 0  # index into ``topics.cameras``
    log_ns: int = 0  # the colour image's log time

    def images(self, stride: int = 1) -> Images:
        return self.decode(stride)


class Mark(NamedTuple):
    """An operator's marker, with the arms logged at or before it."""

    marker: Marker
    arms: Arms


class Sensors(NamedTuple):
    cameras: tuple[Intrinsics | None, ...]  # each camera's first camera info
    static: Edges | None = None  # None: no message on the tf_static topic yet
    dynamic: Edges | None = None  # the latest transform per child frame on the tf topic


class _Context(NamedTuple):
    sensors: Sensors
    arms: Arms = Arms()


class _Source(NamedTuple):
    rec: Recording
    topics: Topics
    tolerance_ms: float
    stamps: Stamps

    @property
    def where(self) -> str:
        return str(self.rec.path)


class _Image(NamedTuple):
    raw: RawMessage
    time_ns: int  # for pairing: header stamp or log time
    msg: Any  # the decoded message, or None until it is needed


class _RawFrame(NamedTuple):
    camera: int
    colour: _Image
    depth: _Image | None
    sensors: Sensors


def frame_label(stamp_ns: int) -> str:
    return f"frame at {stamp_ns * 1e-9:.3f} s"


def read_frames(
    rec: Recording, topics: Topics, tolerance_ms: float, stamps: Stamps = "header"
) -> Iterator[Frame | Mark]:
    """Every camera's colour frames and the markers of ``rec``, in the order they were logged.

    Raises :class:`RecordingError` if a needed topic is missing or of another type.
    """
    source = _Source(rec, topics, tolerance_ms, stamps)
    roles = _roles(source)
    window = _Window(int(tolerance_ms * 1e6), stamps, len(topics.cameras))
    context = _Context(Sensors((None,) * len(topics.cameras)))
    for raw in rec.messages(list(roles)):
        yield from _events(source, window.advance(raw.stamp_ns, context))
        context = _take(source, window, context, roles[raw.topic], raw)
    yield from _events(source, window.advance(math.inf, context))


class _Role(NamedTuple):
    kind: str  # colour, depth, camera_info, tf_static, tf, marker, <arm>_pose, <arm>_gripper
    camera: int = -1


def _roles(source: _Source) -> dict[str, _Role]:
    """Topic -> its role, for every topic read; checks that the needed ones are there."""
    t, present = source.topics, source.rec.topics
    needed: dict[str, _Role] = {}
    for k, cam in enumerate(t.cameras):
        for kind in ("colour", "depth", "camera_info"):
            needed[getattr(cam, kind)] = _Role(kind, k)
    needed[t.marker] = _Role("marker")
    for topic, role in needed.items():
        _check_topic(source, topic, role.kind, required=True)
    optional = {t.tf_static: "tf_static", t.tf: "tf", t.left_pose: "left_pose",
                t.right_pose: "right_pose", t.left_gripper: "left_gripper",
                t.right_gripper: "right_gripper"}  # fmt: skip
    found = {topic: _Role(kind) for topic, kind in optional.items()
             if _check_topic(source, topic, kind, required=False)}  # fmt: skip
    if t.tf_static not in found and t.tf not in found:
        raise RecordingError(
            f"{source.where}: neither {t.tf_static} (tf_static) nor {t.tf} (tf) is in the "
            f"recording, so the camera pose is unknown; it has: {_listing(present)}"
        )
    return {**needed, **found}


def _listing(topics: Mapping[str, str]) -> str:
    return ", ".join(sorted(topics)) or "no topics"


def _check_topic(source: _Source, topic: str, kind: str, *, required: bool) -> bool:
    """Whether ``topic`` is there; raises if it is needed but missing, or of a wrong type."""
    present = source.rec.topics
    if topic not in present:
        if required:
            raise RecordingError(
                f"{source.where}: topic {topic} ({kind}) is not in the recording; it has: "
                f"{_listing(present)}"
            )
        return False
    allowed = TYPES[kind.removeprefix("left_").removeprefix("right_").removesuffix("_static")]
    msgtype = present[topic]
    if "/msg/" in msgtype and msgtype not in allowed:  # non-ROS (JSON) schemas are not checked
        raise RecordingError(
            f"{source.where}: topic {topic} ({kind}) is a {msgtype}, expected "
            f"{' or '.join(sorted(a for a in allowed if '/msg/' in a))}"
        )
    return True


def _take(
    source: _Source, window: "_Window", context: _Context, role: _Role, raw: RawMessage
) -> _Context:
    """File one message: images and markers in the window, the rest into the context."""
    if role.kind in {"colour", "depth"}:
        window.add_image(role.kind, role.camera, _image(source, raw))
    elif role.kind == "marker":
        text = str(_decoded(source, raw, "data").data)
        window.add_marker(Marker(raw.stamp_ns, text))
    elif role.kind == "camera_info":
        if context.sensors.cameras[role.camera] is None:  # the first one; the rest repeat it
            return context._replace(sensors=_with_camera(source, context.sensors, role, raw))
    elif role.kind in {"tf_static", "tf"}:
        return context._replace(sensors=_with_transforms(source, context.sensors, role, raw))
    else:
        return context._replace(arms=_arm_update(source, context.arms, role.kind, raw))
    return context


def _decoded(source: _Source, raw: RawMessage, needs: str) -> Any:
    msg = source.rec.decode(raw)
    if not hasattr(msg, needs):
        raise RecordingError(
            f"{source.where}: {raw.topic}: message logged at {raw.stamp_ns * 1e-9:.3f} s has no "
            f"field {needs!r}"
        )
    return msg


def _image(source: _Source, raw: RawMessage) -> _Image:
    """An image message with its time for pairing (decoded now for its header stamp)."""
    if source.stamps == "log":
        return _Image(raw, raw.stamp_ns, None)
    msg = source.rec.decode(raw)
    time_ns = header_stamp(msg)
    if time_ns <= 0:
        raise RecordingError(
            f"{source.where}: {raw.topic}: the image logged at {raw.stamp_ns * 1e-9:.3f} s has "
            "no header stamp; pair by log time instead (sync_stamps: log)"
        )
    return _Image(raw, time_ns, msg)


def _with_camera(source: _Source, sensors: Sensors, role: _Role, raw: RawMessage) -> Sensors:
    cam = source.topics.cameras[role.camera]
    where = f"{source.where}: {raw.topic}"
    camera = intrinsics(source.rec.decode(raw), where, rectified=cam.rectified)
    cameras = list(sensors.cameras)
    cameras[role.camera] = camera
    return sensors._replace(cameras=tuple(cameras))


def _with_transforms(source: _Source, sensors: Sensors, role: _Role, raw: RawMessage) -> Sensors:
    try:
        new = transforms(source.rec.decode(raw))
    except (ValueError, AttributeError) as exc:
        raise RecordingError(f"{source.where}: {raw.topic}: {exc}") from None
    if role.kind == "tf_static":
        return sensors._replace(static={**(sensors.static or {}), **new})
    return sensors._replace(dynamic={**(sensors.dynamic or {}), **new})


def _arm_update(source: _Source, arms: Arms, kind: str, raw: RawMessage) -> Arms:
    arm, _, part = kind.partition("_")
    state = arms.of(arm)
    where = f"{source.where}: {raw.topic}: message logged at {raw.stamp_ns * 1e-9:.3f} s"
    if part == "pose":
        try:
            state = state._replace(pose=pose_of(_decoded(source, raw, "pose")))
        except ValueError as exc:
            raise RecordingError(f"{where}: {exc}") from None
    else:
        state = state._replace(closed=bool(_decoded(source, raw, "data").data))
    return arms._replace(**{arm: state})


def _events(source: _Source, entries: list["_Entry"]) -> Iterator[Frame | Mark]:
    for e in entries:
        assert e.context is not None
        if isinstance(e.item, Marker):
            yield Mark(e.item, e.context.arms)
        else:
            raw = _RawFrame(e.camera, e.item, e.depth, e.context.sensors)
            decode = partial(_decode, source, raw)
            yield Frame(e.item.time_ns, e.depth is not None, e.context.arms, decode, e.camera,
                        e.log_ns)  # fmt: skip


def _message(source: _Source, image: _Image) -> Any:
    return image.msg if image.msg is not None else source.rec.decode(image.raw)


def _decode(source: _Source, frame: _RawFrame, stride: int) -> Images:
    """A frame's images, checked against the camera info and each other."""
    cam = source.topics.cameras[frame.camera]
    where, at = source.where, frame_label(frame.colour.time_ns)
    if frame.depth is None:
        raise RecordingError(
            f"{where}: no depth image on {cam.depth} within {source.tolerance_ms} ms of the "
            f"colour {at}"
        )
    colour_msg, depth_msg = _message(source, frame.colour), _message(source, frame.depth)
    camera, world_from_camera = _camera(source, frame, colour_msg)
    try:
        for msg, topic in ((colour_msg, cam.colour), (depth_msg, cam.depth)):
            size = image_size(msg, f"{where}: {topic}: {at}")
            check_image_size(camera, *size, f"{where}: {topic}: {at}")
        colour = decode_colour(colour_msg, f"{where}: {cam.colour}: {at}", stride)
        depth = decode_depth(depth_msg, f"{where}: {cam.depth}: {at}", stride)
    except (AttributeError, TypeError) as exc:
        raise RecordingError(f"{where}: {cam.colour} / {cam.depth}: {at}: not an image: {exc}"
                           ) from None  # fmt: skip
    if not np.any(np.isfinite(depth)):
        raise RecordingError(f"{where}: {cam.depth}: {at}: no depth readings (all zero or NaN)")
    return Images(colour, depth, stride, camera, world_from_camera)


def _camera(source: _Source, frame: _RawFrame, colour_msg: Any) -> tuple[Intrinsics, FloatArray]:
    t, where, sensors = source.topics, source.where, frame.sensors
    cam = t.cameras[frame.camera]
    camera = sensors.cameras[frame.camera]
    at = frame_label(frame.colour.time_ns)
    if camera is None:
        raise RecordingError(f"{where}: no camera info on {cam.camera_info} before the {at}")
    if sensors.static is None and sensors.dynamic is None:
        raise RecordingError(f"{where}: no transforms on {t.tf_static} or {t.tf} before the {at}")
    name = cam.frame_id or frame_id(colour_msg)
    if not name:
        raise RecordingError(
            f"{where}: {cam.colour}: {at}: the image has no header.frame_id; name the camera's "
            "frame in the config (topics.cameras[*].frame_id)"
        )
    edges = {**(sensors.static or {}), **(sensors.dynamic or {})}
    return camera, world_from(name, edges, f"{where}: {t.tf_static} + {t.tf}")


class _Entry(NamedTuple):
    """A colour image or a marker read but not yet yielded."""

    log_ns: int
    item: _Image | Marker
    camera: int = -1
    context: _Context | None = None  # the sensors and arms at its log time, once known
    depth: _Image | None = None
    settled: bool = False  # colour: its depth partner (or that there is none) is known


def _ready(entry: _Entry) -> bool:
    return entry.settled and entry.context is not None


@dataclass
class _Stream:
    """One image stream of a camera: how far it has been read."""

    time_ns: float = -math.inf  # the latest image's time
    log_ns: float = -math.inf  # ... and its log time

    def head(self, now: float, start: float, stamps: Stamps) -> float:
        """No later image of this stream is timed before the head."""
        if stamps == "log":
            return now
        silent_since = self.log_ns if self.log_ns > -math.inf else start
        return math.inf if now - silent_since > LATE_NS else self.time_ns


@dataclass
class _Window:
    """The images and markers between the last yielded frame and the message being read."""

    tolerance_ns: int
    stamps: Stamps
    cameras: int
    queue: list[_Entry] = field(default_factory=list)  # colours and markers, as read
    depths: list[list[_Image]] = field(default_factory=list)  # per camera, not paired yet
    streams: list[tuple[_Stream, _Stream]] = field(default_factory=list)  # colour, depth
    start: float = math.inf  # log time of the first message

    def __post_init__(self) -> None:
        self.depths = [[] for _ in range(self.cameras)]
        self.streams = [(_Stream(), _Stream()) for _ in range(self.cameras)]

    def add_image(self, kind: str, camera: int, image: _Image) -> None:
        stream = self.streams[camera][kind == "depth"]
        stream.time_ns, stream.log_ns = image.time_ns, image.raw.stamp_ns
        if kind == "depth":
            self.depths[camera].append(image)
        else:
            self.queue.append(_Entry(image.raw.stamp_ns, image, camera))

    def add_marker(self, marker: Marker) -> None:
        self.queue.append(_Entry(marker.stamp_ns, marker, settled=True))

    def advance(self, now: float, context: _Context) -> list[_Entry]:
        """The entries ready before a message logged at ``now`` is filed, in reading order.

        ``context`` is what the messages read so far say; the entries logged before ``now``
        that have none yet take it: every message logged at or before them has been read.
        """
        self.start = min(self.start, now)
        self.queue = [e._replace(context=context) if e.context is None and e.log_ns < now
                      else e for e in self.queue]  # fmt: skip
        for camera in range(self.cameras):
            self._pair(camera, now)
        ready = 0
        while ready < len(self.queue) and _ready(self.queue[ready]):
            ready += 1
        out, self.queue = self.queue[:ready], self.queue[ready:]
        return out

    def _pair(self, camera: int, now: float) -> None:
        colours = [k for k, e in enumerate(self.queue) if not e.settled and e.camera == camera]
        depths = self.depths[camera]
        if not colours and not depths:
            return
        colour_stream, depth_stream = self.streams[camera]
        heads = Heads(colour_stream.head(now, self.start, self.stamps),
                      depth_stream.head(now, self.start, self.stamps))  # fmt: skip
        times = [self._colour(k).time_ns for k in colours]
        found = settle(times, [d.time_ns for d in depths], heads, self.tolerance_ns)
        for i, j in found.pairs:
            k = colours[i]
            self.queue[k] = self.queue[k]._replace(depth=depths[j], settled=True)
        for i in found.lone_colours:
            self.queue[colours[i]] = self.queue[colours[i]]._replace(settled=True)
        gone = {j for _, j in found.pairs} | set(found.lone_depths)
        self.depths[camera] = [d for j, d in enumerate(depths) if j not in gone]

    def _colour(self, k: int) -> _Image:
        item = self.queue[k].item
        assert isinstance(item, _Image)
        return item
