"""ROS messages of one recorded frame, for ROS 1 or ROS 2 typestores (rosbags).

Topics are the ones ``tsreg extract`` reads by default (see ``tsreg_cli.models.extract_config``);
a second camera's are under its own namespace. :class:`ImageOptions` says how images are encoded
(raw in several encodings, or compressed as image_transport does) and :class:`Streams` when each
message is logged and stamped, and where the camera's transform goes.
"""

import io
import struct
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from tsreg_cli.sample.camera import CAMERA_FRAME, Camera
from tsreg_cli.sample.frames import SensorFrame
from tsreg_cli.sample.sensor import SensorImages

__all__ = ["CAMERA_FRAME", "TOPICS", "Builder", "ImageOptions", "Streams", "frame_messages"]

TOPICS = {
    "colour": ("/camera/rgb/image_color", "sensor_msgs/msg/Image"),
    "depth": ("/camera/depth_registered/image_raw", "sensor_msgs/msg/Image"),
    "camera_info": ("/camera/rgb/camera_info", "sensor_msgs/msg/CameraInfo"),
    "tf_static": ("/tf_static", "tf2_msgs/msg/TFMessage"),
    "marker": ("/operator/marker", "std_msgs/msg/String"),
    "left_pose": ("/left/tool_pose", "geometry_msgs/msg/PoseStamped"),
    "right_pose": ("/right/tool_pose", "geometry_msgs/msg/PoseStamped"),
    "left_gripper": ("/left/gripper_closed", "std_msgs/msg/Bool"),
    "right_gripper": ("/right/gripper_closed", "std_msgs/msg/Bool"),
}
_IMAGE, _COMPRESSED = "sensor_msgs/msg/Image", "sensor_msgs/msg/CompressedImage"
_INV_DEPTH = (100.0, 10.0)  # compressedDepth's depth_quantization and depth_max defaults


@dataclass(frozen=True)
class ImageOptions:
    """How the images are encoded (the reader must cope with all of these).

    Colour ``jpeg`` and ``png`` are CompressedImage messages as compressed_image_transport
    writes them; depth ``compressedDepth`` is compressed_depth_image_transport's 16UC1 PNG and
    ``compressedDepth32`` its 32FC1 inverse-depth PNG.
    """

    depth: Literal["16UC1", "32FC1", "compressedDepth", "compressedDepth32"] = "16UC1"
    colour: Literal["rgb8", "bgr8", "rgba8", "bgra8", "mono8", "jpeg", "png"] = "rgb8"
    row_padding: int = 0  # bytes appended to every row (step > width * pixel size)
    big_endian: bool = False
    jpeg_quality: int = 90


@dataclass(frozen=True)
class Streams:
    """When each message is logged and stamped, and how the camera's pose is published.

    By default every message of a frame is logged at the frame's time and stamped with it, and
    the camera hangs off ``world`` on /tf_static. ``transforms``: ``tf_once`` publishes the chain
    world -> <namespace>_link -> optical frame once on /tf (latched), ``tf`` with every frame.
    """

    depth_delay_ms: float = 0.0  # depth images logged this much after their colour image
    jitter_ms: float = 0.0  # each image logged up to this much early or late (seeded)
    depth_stamp_ms: float = 0.0  # depth header stamps this much after the colour's
    transforms: Literal["tf_static", "tf_once", "tf"] = "tf_static"
    seed: int = 0


def camera_keys(index: int) -> tuple[str, str, str]:
    """The topic keys of camera ``index``: colour, depth, camera_info."""
    suffix = "" if index == 0 else f"@{index}"
    return f"colour{suffix}", f"depth{suffix}", f"camera_info{suffix}"


def topics(
    cameras: tuple[Camera, ...], opts: ImageOptions, streams: Streams
) -> dict[str, tuple[str, str]]:
    """Topic key -> (topic, message type) of a recording of these cameras."""
    out = dict(TOPICS)
    if streams.transforms != "tf_static":
        del out["tf_static"]
        out["tf"] = ("/tf", "tf2_msgs/msg/TFMessage")
    for index, cam in enumerate(cameras):
        colour_key, depth_key, info_key = camera_keys(index)
        colour = f"{cam.namespace}/rgb/image_color"
        depth = f"{cam.namespace}/depth_registered/image_raw"
        if opts.colour in {"jpeg", "png"}:
            colour += "/compressed"
        if opts.depth.startswith("compressed"):
            depth += "/compressedDepth"
        compressed_colour = opts.colour in {"jpeg", "png"}
        out[colour_key] = (colour, _COMPRESSED if compressed_colour else _IMAGE)
        out[depth_key] = (depth, _COMPRESSED if opts.depth.startswith("compressed") else _IMAGE)
        out[info_key] = (f"{cam.namespace}/rgb/camera_info", "sensor_msgs/msg/CameraInfo")
    return out


def _png(pixels: NDArray[Any]) -> bytes:
    from PIL import Image

    buffer = io.BytesIO()
    Image.fromarray(pixels).save(buffer, format="PNG", compress_level=1)
    return buffer.getvalue()


def _jpeg(pixels: NDArray[np.uint8], quality: int) -> bytes:
    from PIL import Image

    buffer = io.BytesIO()
    Image.fromarray(pixels).save(buffer, format="JPEG", quality=quality)
    return buffer.getvalue()


class Builder:
    """Makes typestore message objects; ``ros1`` selects header seq and upper-case CameraInfo."""

    def __init__(self, typestore: Any, ros1: bool) -> None:
        self.ts, self.ros1 = typestore, ros1
        self.seq = 0

    def _t(self, name: str) -> Any:
        return self.ts.types[name]

    def header(self, stamp_ns: int, frame_id: str) -> Any:
        stamp = self._t("builtin_interfaces/msg/Time")(
            sec=stamp_ns // 10**9, nanosec=stamp_ns % 10**9
        )
        if self.ros1:
            self.seq += 1
            return self._t("std_msgs/msg/Header")(seq=self.seq, stamp=stamp, frame_id=frame_id)
        return self._t("std_msgs/msg/Header")(stamp=stamp, frame_id=frame_id)

    def image(
        self,
        stamp_ns: int,
        pixels: NDArray[Any],
        encoding: str,
        opts: ImageOptions,
        frame_id: str = CAMERA_FRAME,
    ) -> Any:
        height, width = pixels.shape[:2]
        dtype = pixels.dtype.newbyteorder(">" if opts.big_endian else "<")
        raw = np.ascontiguousarray(pixels.astype(dtype)).view(np.uint8).reshape(height, -1)
        if opts.row_padding:
            raw = np.hstack([raw, np.zeros((height, opts.row_padding), np.uint8)])
        return self._t("sensor_msgs/msg/Image")(
            header=self.header(stamp_ns, frame_id),
            height=height,
            width=width,
            encoding=encoding,
            is_bigendian=int(opts.big_endian),
            step=raw.shape[1],
            data=raw.ravel(),
        )

    def compressed(self, stamp_ns: int, fmt: str, data: bytes, frame_id: str) -> Any:
        return self._t("sensor_msgs/msg/CompressedImage")(
            header=self.header(stamp_ns, frame_id),
            format=fmt,
            data=np.frombuffer(data, dtype=np.uint8),
        )

    def camera_info(self, stamp_ns: int, camera: Camera) -> Any:
        k = camera.k.ravel()
        p = np.hstack([camera.k, np.zeros((3, 1))]).ravel()
        d = np.array(camera.d, dtype=np.float64) if camera.d else np.zeros(5)
        fields = {"d": d, "k": k, "r": np.eye(3).ravel(), "p": p}
        if self.ros1:
            fields = {key.upper(): value for key, value in fields.items()}
        roi = self._t("sensor_msgs/msg/RegionOfInterest")(
            x_offset=0, y_offset=0, height=0, width=0, do_rectify=False
        )
        return self._t("sensor_msgs/msg/CameraInfo")(
            header=self.header(stamp_ns, camera.frame_id),
            height=camera.height,
            width=camera.width,
            distortion_model=camera.distortion_model,
            binning_x=0,
            binning_y=0,
            roi=roi,
            **fields,
        )

    def transform(self, stamp_ns: int, parent: str, child: str, pose: NDArray[np.float64]) -> Any:
        from scipy.spatial.transform import Rotation

        q = Rotation.from_matrix(pose[:3, :3]).as_quat()  # x, y, z, w
        t = pose[:3, 3]
        transform = self._t("geometry_msgs/msg/Transform")(
            translation=self._t("geometry_msgs/msg/Vector3")(x=t[0], y=t[1], z=t[2]),
            rotation=self._t("geometry_msgs/msg/Quaternion")(x=q[0], y=q[1], z=q[2], w=q[3]),
        )
        return self._t("geometry_msgs/msg/TransformStamped")(
            header=self.header(stamp_ns, parent), child_frame_id=child, transform=transform
        )

    def tf_static(self, stamp_ns: int, cameras: tuple[Camera, ...]) -> Any:
        """world -> each camera's optical frame."""
        stamped = [self.transform(stamp_ns, "world", c.frame_id, c.world_from_camera)
                   for c in cameras]  # fmt: skip
        return self._t("tf2_msgs/msg/TFMessage")(transforms=stamped)

    def tf_chain(self, stamp_ns: int, cameras: tuple[Camera, ...]) -> Any:
        """world -> <namespace>_link -> optical frame of every camera, as a driver's tree."""
        # The optical frame is the link turned so that z looks ahead and x to the right.
        link_from_optical = np.eye(4)
        link_from_optical[:3, :3] = [[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]]
        chain = []
        for cam in cameras:
            link = cam.namespace.strip("/") + "_link"
            world_from_link = cam.world_from_camera @ np.linalg.inv(link_from_optical)
            chain.append(self.transform(stamp_ns, "world", link, world_from_link))
            chain.append(self.transform(stamp_ns, link, cam.frame_id, link_from_optical))
        return self._t("tf2_msgs/msg/TFMessage")(transforms=chain)

    def tool_pose(self, stamp_ns: int, tcp: NDArray[np.float64], yaw_deg: float) -> Any:
        from scipy.spatial.transform import Rotation

        # FANUC W, P, R = 180, 0, yaw: fixed-axis rotations about X, then Y, then Z.
        q = Rotation.from_euler("xyz", [180.0, 0.0, yaw_deg], degrees=True).as_quat()
        pose = self._t("geometry_msgs/msg/Pose")(
            position=self._t("geometry_msgs/msg/Point")(x=tcp[0], y=tcp[1], z=tcp[2]),
            orientation=self._t("geometry_msgs/msg/Quaternion")(x=q[0], y=q[1], z=q[2], w=q[3]),
        )
        return self._t("geometry_msgs/msg/PoseStamped")(
            header=self.header(stamp_ns, "world"), pose=pose
        )

    def bool_(self, value: bool) -> Any:
        return self._t("std_msgs/msg/Bool")(data=value)

    def string(self, value: str) -> Any:
        return self._t("std_msgs/msg/String")(data=value)

    def colour(
        self, stamp_ns: int, rgb: NDArray[np.uint8], opts: ImageOptions, frame_id: str
    ) -> Any:
        """The colour image in ``opts.colour``."""
        if opts.colour == "jpeg":
            return self.compressed(stamp_ns, "rgb8; jpeg compressed bgr8",
                                   _jpeg(rgb, opts.jpeg_quality), frame_id)  # fmt: skip
        if opts.colour == "png":
            return self.compressed(stamp_ns, "rgb8; png compressed bgr8", _png(rgb), frame_id)
        if opts.colour == "mono8":
            grey = np.round(rgb.astype(np.float64) @ [0.299, 0.587, 0.114]).astype(np.uint8)
            return self.image(stamp_ns, grey, "mono8", opts, frame_id)
        pixels = rgb[..., ::-1] if opts.colour.startswith("bgr") else rgb
        if opts.colour.endswith("a8"):
            pixels = np.dstack([pixels, np.full(rgb.shape[:2], 255, np.uint8)])
        return self.image(stamp_ns, np.ascontiguousarray(pixels), opts.colour, opts, frame_id)

    def depth(
        self, stamp_ns: int, metres: NDArray[np.float32], opts: ImageOptions, frame_id: str
    ) -> Any:
        """The depth image (metres, 0 = no reading) in ``opts.depth``."""
        if opts.depth == "compressedDepth":
            header = struct.pack("<iff", 0, 0.0, 0.0)
            mm = np.round(metres * 1000.0).astype(np.uint16)
            return self.compressed(stamp_ns, "16UC1; compressedDepth png", header + _png(mm),
                                   frame_id)  # fmt: skip
        if opts.depth == "compressedDepth32":
            z0, depth_max = _INV_DEPTH
            a = np.float32(z0 * (z0 + 1.0))
            b = np.float32(1.0 - a / depth_max)
            with np.errstate(divide="ignore"):
                inverse = np.where(metres > 0, a / metres + b, 0.0)
            quantised = np.clip(inverse, 0, 65535).astype(np.uint16)  # truncates, as C++ does
            header = struct.pack("<iff", 0, float(a), float(b))
            return self.compressed(stamp_ns, "32FC1; compressedDepth png",
                                   header + _png(quantised), frame_id)  # fmt: skip
        if opts.depth == "16UC1":
            pixels: NDArray[Any] = np.round(metres * 1000.0).astype(np.uint16)
        else:
            pixels = np.where(metres > 0, metres, np.nan).astype(np.float32)
        return self.image(stamp_ns, pixels, opts.depth, opts, frame_id)


def _late(streams: Streams, index: int, key: str) -> int:
    """Nanoseconds an image is logged after its frame's time."""
    delay = streams.depth_delay_ms if key.startswith("depth") else 0.0
    if streams.jitter_ms:
        salt = sum(ord(c) for c in key)  # str hashes change between runs; this does not
        rng = np.random.default_rng([streams.seed, index, salt])
        delay += rng.uniform(-streams.jitter_ms, streams.jitter_ms)
    return round(delay * 1e6)


def frame_messages(
    builder: Builder,
    frame: SensorFrame,
    cameras: tuple[Camera, ...],
    opts: ImageOptions,
    index: int,
    streams: Streams = Streams(),
) -> list[tuple[str, int, Any]]:
    """(topic key, log time ns, message) of frame ``index``, in the order they are written."""
    t = frame.stamp_ns
    out: list[tuple[str, int, Any]] = []
    if index == 0 and streams.transforms == "tf_static":
        out.append(("tf_static", t, builder.tf_static(t, cameras)))
    elif streams.transforms == "tf" or (index == 0 and streams.transforms == "tf_once"):
        out.append(("tf", t, builder.tf_chain(t, cameras)))
    views = (SensorImages(frame.depth, frame.colour), *frame.more)
    for k, (cam, view) in enumerate(zip(cameras, views, strict=True)):
        colour_key, depth_key, info_key = camera_keys(k)
        depth_t = t + round(streams.depth_stamp_ms * 1e6)
        out.append((info_key, t, builder.camera_info(t, cam)))
        out.append((colour_key, t + _late(streams, index, colour_key),
                    builder.colour(t, view.colour, opts, cam.frame_id)))  # fmt: skip
        out.append((depth_key, t + _late(streams, index, depth_key),
                    builder.depth(depth_t, view.depth, opts, cam.frame_id)))  # fmt: skip
    for arm, state in frame.plan.arms.items():
        out.append((f"{arm}_pose", t, builder.tool_pose(t, state.tcp, state.yaw_deg)))
        out.append((f"{arm}_gripper", t, builder.bool_(state.closed)))
    # The operator presses the key a moment after the frame the marker refers to.
    out.extend(("marker", t + 1_000_000, builder.string(m)) for m in frame.plan.markers)
    return out
