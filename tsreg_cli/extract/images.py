"""Decoding image messages into pixel arrays.

``sensor_msgs/Image`` (padded rows, either endianness): colour rgb8, bgr8, rgba8, bgra8, mono8;
depth 16UC1 / mono16 (millimetres) and 32FC1 (metres). ``sensor_msgs/CompressedImage`` as
image_transport records it: colour JPEG or PNG (``format`` "jpeg", "png" or "bgr8; jpeg
compressed bgr8"), depth "compressedDepth" (a 12-byte header - int32 format, float32 quantisation
A, B - then a 16-bit PNG: millimetres for 16UC1, inverse depth q = A / z + B for 32FC1). The
compressed formats are decoded by Pillow, imported only when such a message is read.
"""

import io
import struct
from typing import Any

import numpy as np
from numpy.typing import NDArray

from tsreg_cli.errors import RecordingError

COLOUR = {"rgb8": (3, False), "bgr8": (3, True), "rgba8": (4, False), "bgra8": (4, True),
          "mono8": (1, False)}  # fmt: skip  # encoding -> channels, stored blue first
DEPTH: dict[str, tuple[np.dtype[Any], float]] = {
    "16UC1": (np.dtype("u2"), 0.001),
    "mono16": (np.dtype("u2"), 0.001),
    "32FC1": (np.dtype("f4"), 1.0),
}  # dtype, to metres
_DEPTH_HEADER = struct.Struct("<iff")  # compressed_depth_image_transport's ConfigHeader


def header_stamp(msg: Any) -> int:
    """The image's header stamp in ns (Foxglove messages: ``timestamp``); 0 when it has none."""
    stamp = getattr(getattr(msg, "header", None), "stamp", None) or getattr(msg, "timestamp", None)
    sec = int(getattr(stamp, "sec", 0))
    return sec * 1_000_000_000 + int(getattr(stamp, "nanosec", getattr(stamp, "nsec", 0)))


def frame_id(msg: Any) -> str:
    """The image's frame (``header.frame_id``, Foxglove's ``frame_id``); '' when it has none."""
    header = getattr(msg, "header", None)
    return str(getattr(header, "frame_id", "") or getattr(msg, "frame_id", "") or "")


def is_compressed(msg: Any) -> bool:
    """A CompressedImage (it has ``format`` and no ``encoding``)."""
    return hasattr(msg, "format") and not hasattr(msg, "encoding")


def _pixels(msg: Any, dtype: np.dtype[Any], channels: int, where: str, stride: int) -> NDArray[Any]:
    height, width, step = int(msg.height), int(msg.width), int(msg.step)
    row = width * channels * dtype.itemsize
    data = np.frombuffer(memoryview(msg.data), dtype=np.uint8)
    if height <= 0 or width <= 0:
        raise RecordingError(f"{where}: image is {width} x {height} pixels")
    if step < row:
        raise RecordingError(f"{where}: row step {step} bytes is less than width x pixel = {row}")
    if data.size < height * step:
        raise RecordingError(
            f"{where}: {data.size} bytes of data, expected height x step = {height * step}"
        )
    big = int(msg.is_bigendian if hasattr(msg, "is_bigendian") else 0)
    rows = data[: height * step].reshape(height, step)[::stride, :row]
    flat = np.ascontiguousarray(rows).view(dtype.newbyteorder(">" if big else "<"))
    shape = (len(rows), width, channels) if channels > 1 else (len(rows), width)
    return flat.reshape(shape)[:, ::stride]


def decode_colour(msg: Any, where: str, stride: int = 1) -> NDArray[np.uint8]:
    """(H, W, 3) rgb uint8, or (H, W) grey for mono8, at every ``stride``-th pixel."""
    if is_compressed(msg):
        return _compressed_colour(msg, where)[::stride, ::stride]
    encoding = str(msg.encoding)
    if encoding not in COLOUR:
        raise RecordingError(
            f"{where}: unknown colour encoding {encoding!r}, expected one of {sorted(COLOUR)}"
        )
    channels, blue_first = COLOUR[encoding]
    img = _pixels(msg, np.dtype("u1"), channels, where, stride)
    if channels == 1:
        return img
    return img[..., 2::-1] if blue_first else img[..., :3]


def decode_depth(msg: Any, where: str, stride: int = 1) -> NDArray[np.float32]:
    """(H, W) metres, NaN where the sensor gave no reading (0 or NaN); every ``stride``-th."""
    if is_compressed(msg):
        depth = _compressed_depth(msg, where)[::stride, ::stride]
    else:
        encoding = str(msg.encoding)
        if encoding not in DEPTH:
            raise RecordingError(
                f"{where}: unknown depth encoding {encoding!r}, expected one of {sorted(DEPTH)}"
            )
        dtype, to_m = DEPTH[encoding]
        depth = _pixels(msg, dtype, 1, where, stride).astype(np.float32) * np.float32(to_m)
    depth[~(depth > 0)] = np.nan
    return depth


def image_size(msg: Any, where: str) -> tuple[int, int]:
    """(width, height) of an Image, or of a CompressedImage (read from its data)."""
    if not is_compressed(msg):
        return int(msg.width), int(msg.height)
    data = bytes(msg.data)
    if "compressedDepth" in str(msg.format):
        data = data[_DEPTH_HEADER.size :]
    width, height = _open(data, where, load=False).size
    return int(width), int(height)


def _open(data: bytes, where: str, load: bool = True) -> Any:
    from PIL import Image, UnidentifiedImageError

    try:
        image = Image.open(io.BytesIO(data))
        if load:
            image.load()
    except (UnidentifiedImageError, OSError, ValueError) as exc:
        raise RecordingError(f"{where}: cannot decode the compressed image: {exc}") from None
    return image


def _compressed_colour(msg: Any, where: str) -> NDArray[np.uint8]:
    fmt = str(msg.format)
    if "compressedDepth" in fmt:
        raise RecordingError(f"{where}: format {fmt!r} is a depth image, expected a colour one")
    image = _open(bytes(msg.data), where)
    if image.mode == "L":
        return np.asarray(image, dtype=np.uint8)
    if image.mode not in {"RGB", "RGBA", "P", "CMYK", "YCbCr"}:
        raise RecordingError(
            f"{where}: compressed colour image of mode {image.mode!r}, expected 8-bit colour "
            "or grey (format " + repr(fmt) + ")"
        )
    return np.asarray(image.convert("RGB"), dtype=np.uint8)


def _compressed_depth(msg: Any, where: str) -> NDArray[np.float32]:
    fmt = str(msg.format)
    encoding = fmt.split(";", maxsplit=1)[0].strip()
    data = bytes(msg.data)
    quant = (0.0, 0.0)
    if "compressedDepth" in fmt:
        if "rvl" in fmt:
            raise RecordingError(
                f"{where}: format {fmt!r}: RVL depth is not supported; record compressedDepth "
                "with png"
            )
        if len(data) <= _DEPTH_HEADER.size:
            raise RecordingError(f"{where}: compressedDepth message of {len(data)} bytes")
        _, a, b = _DEPTH_HEADER.unpack_from(data)
        quant, data = (a, b), data[_DEPTH_HEADER.size :]
    image = _open(data, where)
    if image.mode not in {"I;16", "I;16B", "I"}:
        raise RecordingError(
            f"{where}: depth image of mode {image.mode!r} (format {fmt!r}), expected 16-bit grey"
        )
    raw = np.asarray(image).astype(np.float32)
    if encoding != "32FC1":
        return raw * np.float32(0.001)
    a, b = quant
    with np.errstate(divide="ignore", invalid="ignore"):
        depth = np.float32(a) / (raw - np.float32(b))
    depth[raw == 0] = np.nan
    return depth.astype(np.float32)
