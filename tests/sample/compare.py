"""Comparing two recordings message by message, to within what a library's rounding changes.

Topics, message types, log times, header stamps, strings and integers must be equal; floats
(poses, transforms, camera calibration) within :data:`ABS_TOL` + :data:`REL_TOL` of their
magnitude; raw images pixel by pixel, within one step of the sensor's quantisation at no more
than :data:`PIXEL_SHARE` of their pixels; compressed images byte for byte.
"""

import dataclasses
import math
from collections.abc import Iterator
from itertools import zip_longest
from pathlib import Path
from types import SimpleNamespace
from typing import Any

import numpy as np

from tsreg_cli.extract.reader import open_recording

ABS_TOL = 1e-9
"""1 nm for a position, 1e-9 for a unit quaternion's component or a distortion coefficient."""
REL_TOL = 1e-12
"""For the large values (a focal length of 500 px is allowed 5e-10 px more): 4500 float64
units in the last place, far above any library's rounding and far below any real change."""
PIXEL_SHARE = 1e-4
"""At most this share of an image's pixels may differ (30 of 640 x 480): a rounding turned the
other way at a pixel whose value lay on the boundary between two steps."""
DEPTH_TOL_M = 0.004
"""How far a depth pixel that differs may differ: one disparity step at 0.91 m, the farthest a
shipped recording sees (2.4 mm, sample.sensor), and the millimetre 16UC1 rounds to. A pixel
with no reading in one image has none in the other."""
COLOUR_TOL = 1
"""How far a colour pixel that differs may differ: one 8-bit level, in each channel."""
_PIXELS = {"rgb8": ("u1", 3), "bgr8": ("u1", 3), "rgba8": ("u1", 4), "bgra8": ("u1", 4),
           "mono8": ("u1", 1), "16UC1": ("u2", 1), "32FC1": ("f4", 1)}  # fmt: skip


def _close(got: float, want: float) -> bool:
    return math.isclose(got, want, rel_tol=REL_TOL, abs_tol=ABS_TOL)


def _rows(image: Any) -> np.ndarray:
    return np.asarray(image.data, np.uint8).reshape(image.height, image.step)


def _padding(image: Any) -> int:
    """The bytes at the end of each row of a raw image that are not pixels."""
    kind, channels = _PIXELS[image.encoding]
    return int(image.step - image.width * channels * np.dtype(kind).itemsize)


def pixels(image: Any) -> np.ndarray:
    """A raw sensor_msgs/Image's pixels, (H, W, channels) in their own type: 8-bit levels,
    millimetres (16UC1) or metres (32FC1)."""
    kind, channels = _PIXELS[image.encoding]
    dtype = np.dtype(kind).newbyteorder(">" if image.is_bigendian else "<")
    pixels = np.ascontiguousarray(_rows(image)[:, : image.step - _padding(image)])
    return pixels.view(dtype).reshape(image.height, image.width, channels)


def image_differences(got: Any, want: Any, where: str) -> Iterator[str]:
    """Two raw images: their header, size and encoding exactly, their pixels within a step of
    the sensor's quantisation at no more than :data:`PIXEL_SHARE` of them."""
    fields = ("height", "width", "encoding", "is_bigendian", "step")
    shape = [(f, getattr(got, f), getattr(want, f)) for f in fields]
    if any(a != b for _, a, b in shape):
        yield from (f"{where}.{f}: {a!r} != {b!r}" for f, a, b in shape if a != b)
        return
    yield from differences(got.header, want.header, f"{where}.header")
    used = want.step - _padding(want)
    if not np.array_equal(_rows(got)[:, used:], _rows(want)[:, used:]):
        yield f"{where}: the padding at the rows' ends differs"
    a, b = pixels(got).astype(np.float64), pixels(want).astype(np.float64)
    depth = want.encoding in {"16UC1", "32FC1"}
    if depth:
        empty_a, empty_b = ~(np.isfinite(a) & (a > 0)), ~(np.isfinite(b) & (b > 0))
        if (empty_a != empty_b).any():
            yield f"{where}: {int(np.sum(empty_a != empty_b))} pixel(s) have a reading in one only"
            return
        a, b = np.where(empty_a, 0.0, a), np.where(empty_b, 0.0, b)
    step = (DEPTH_TOL_M * (1000.0 if want.encoding == "16UC1" else 1.0)) if depth else COLOUR_TOL
    changed = np.any(a != b, axis=-1)
    largest = float(np.max(np.abs(a - b)))
    if changed.sum() > PIXEL_SHARE * changed.size or largest > step:
        yield (
            f"{where}: {int(changed.sum())} of {changed.size} pixels differ, by up to {largest:g}"
            f" (allowed: {int(PIXEL_SHARE * changed.size)}, by {step:g})"
        )


def _fields(message: Any) -> dict[str, Any] | None:
    """A decoded message's fields (rosbags' dataclasses, the JSON reader's namespaces)."""
    if dataclasses.is_dataclass(message):
        return {f.name: getattr(message, f.name) for f in dataclasses.fields(message)}
    return vars(message) if isinstance(message, SimpleNamespace) else None


def differences(got: Any, want: Any, where: str = "") -> Iterator[str]:
    """Where two decoded messages differ, one line per difference (nothing when they agree)."""
    if _fields(want) is not None:
        yield from _message_differences(got, want, where)
    elif type(got) is not type(want):
        yield f"{where}: {type(got).__name__} != {type(want).__name__}"
    elif isinstance(want, np.ndarray):
        yield from _array_differences(got, want, where)
    elif isinstance(want, list | tuple):
        if len(got) != len(want):
            yield f"{where}: {len(got)} items != {len(want)}"
        else:
            for k, (a, b) in enumerate(zip(got, want, strict=True)):
                yield from differences(a, b, f"{where}[{k}]")
    elif isinstance(want, float):
        if not _close(got, want) and not (math.isnan(got) and math.isnan(want)):
            yield f"{where}: {got!r} != {want!r} (by {abs(got - want):.3g})"
    elif got != want:  # str, int, bool, bytes: exactly
        yield f"{where}: {got!r} != {want!r}"


def _message_differences(got: Any, want: Any, where: str) -> Iterator[str]:
    got_fields, want_fields = _fields(got), _fields(want)
    assert want_fields is not None
    # each reader makes its own classes of a ROS 1 bag's types: compare the type names
    kinds = [getattr(m, "__msgtype__", type(m).__name__) for m in (got, want)]
    if got_fields is None or kinds[0] != kinds[1]:
        yield f"{where}: {kinds[0]} != {kinds[1]}"
    elif got_fields.keys() != want_fields.keys():
        yield f"{where}: fields {sorted(got_fields)} != {sorted(want_fields)}"
    elif kinds[1] == "sensor_msgs/msg/Image" and want.encoding in _PIXELS:
        yield from image_differences(got, want, where)
    else:
        for name, value in want_fields.items():
            yield from differences(got_fields[name], value, f"{where}.{name}")


def _array_differences(got: np.ndarray, want: np.ndarray, where: str) -> Iterator[str]:
    if got.dtype != want.dtype or got.shape != want.shape:
        yield f"{where}: {got.dtype}{got.shape} != {want.dtype}{want.shape}"
    elif want.dtype.kind == "f":
        bad = ~np.isclose(got, want, rtol=REL_TOL, atol=ABS_TOL, equal_nan=True)
        if bad.any():
            worst = float(np.max(np.abs(got[bad] - want[bad])))
            yield f"{where}: {int(bad.sum())} value(s) differ, by up to {worst:.3g}"
    elif not np.array_equal(got, want):  # compressed images, integer arrays: exactly
        yield f"{where}: {int(np.sum(got != want))} of {want.size} elements differ"


def recording_differences(got: Path, want: Path) -> list[str]:
    """Where two recordings differ: topics and types, then each message in log-time order."""
    with open_recording(got) as a, open_recording(want) as b:
        if a.topics != b.topics:
            return [f"topics: {a.topics} != {b.topics}"]
        out: list[str] = []
        pairs = zip_longest(a.messages(list(a.topics)), b.messages(list(b.topics)))
        for k, (x, y) in enumerate(pairs):
            if x is None or y is None:
                return [*out, f"message {k}: only in {want if x is None else got}"]
            where = f"message {k} ({y.topic} at {y.stamp_ns})"
            if (x.topic, x.stamp_ns) != (y.topic, y.stamp_ns):
                out.append(f"{where}: is {x.topic} at {x.stamp_ns}")
            else:
                out += differences(a.decode(x), b.decode(y), where)
        return out
