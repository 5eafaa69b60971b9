"""Image messages as drivers and image_transport record them decode to the same pixels."""

import io
import struct
from types import SimpleNamespace

import numpy as np
import pytest
from PIL import Image

from tsreg_cli.errors import ExtractError
from tsreg_cli.extract.images import decode_colour, decode_depth, image_size

RGB = np.random.default_rng(0).integers(0, 256, (6, 8, 3), dtype=np.uint8)
MM = np.random.default_rng(1).integers(0, 4000, (6, 8)).astype(np.uint16)


def _raw(pixels: np.ndarray, encoding: str) -> SimpleNamespace:
    data = np.ascontiguousarray(pixels).tobytes()
    height, width = pixels.shape[:2]
    return SimpleNamespace(height=height, width=width, encoding=encoding,
                           step=len(data) // height, is_bigendian=0, data=data)  # fmt: skip


def _png(pixels: np.ndarray) -> bytes:
    out = io.BytesIO()
    Image.fromarray(pixels).save(out, format="PNG")
    return out.getvalue()


def _compressed(fmt: str, data: bytes) -> SimpleNamespace:
    return SimpleNamespace(format=fmt, data=np.frombuffer(data, np.uint8))


@pytest.mark.parametrize(
    ("pixels", "encoding"),
    [
        (RGB[..., ::-1], "bgr8"),
        (np.dstack([RGB, np.full(RGB.shape[:2], 255, np.uint8)]), "rgba8"),
        (np.dstack([RGB[..., ::-1], np.zeros(RGB.shape[:2], np.uint8)]), "bgra8"),
    ],
)
def test_colour_encodings_give_rgb(pixels: np.ndarray, encoding: str) -> None:
    assert np.array_equal(decode_colour(_raw(pixels, encoding), "x"), RGB)


def test_mono8_is_grey() -> None:
    grey = RGB[..., 0]
    out = decode_colour(_raw(grey, "mono8"), "x", stride=2)
    assert out.shape == (3, 4) and np.array_equal(out, grey[::2, ::2])


@pytest.mark.parametrize("fmt", ["png", "rgb8; png compressed bgr8"])
def test_png_colour_is_lossless(fmt: str) -> None:
    msg = _compressed(fmt, _png(RGB))
    assert np.array_equal(decode_colour(msg, "x"), RGB)
    assert image_size(msg, "x") == (8, 6)


def test_jpeg_colour_is_close() -> None:
    smooth = np.repeat(np.repeat(RGB[:1, :1], 32, 0), 32, 1)  # one colour: JPEG keeps it
    out = io.BytesIO()
    Image.fromarray(smooth).save(out, format="JPEG", quality=95)
    got = decode_colour(_compressed("bgr8; jpeg compressed bgr8", out.getvalue()), "x")
    assert np.max(np.abs(got.astype(int) - smooth.astype(int))) <= 3


def test_compressed_depth_16uc1_is_millimetres() -> None:
    header = struct.pack("<iff", 0, 0.0, 0.0)
    msg = _compressed("16UC1; compressedDepth png", header + _png(MM))
    depth = decode_depth(msg, "x")
    want = MM.astype(np.float32) * np.float32(0.001)
    assert np.array_equal(np.isnan(depth), MM == 0)
    assert np.array_equal(depth[MM > 0], want[MM > 0])


def test_compressed_depth_32fc1_inverts_the_quantisation() -> None:
    """image_transport's inverse-depth coding: q = A / z + B, A = z0 (z0 + 1), B = 1 - A / max."""
    z0, depth_max = 100.0, 10.0
    a = np.float32(z0 * (z0 + 1.0))
    b = np.float32(1.0 - a / depth_max)
    metres = np.linspace(0.5, 4.0, 48, dtype=np.float32).reshape(6, 8)
    metres[0, 0] = 0.0  # no reading
    q = np.where(metres > 0, a / np.maximum(metres, 1e-6) + b, 0).astype(np.uint16)
    msg = _compressed("32FC1; compressedDepth png", struct.pack("<iff", 0, a, b) + _png(q))
    depth = decode_depth(msg, "x")
    assert np.isnan(depth[0, 0])
    step = metres**2 / a  # the coding's resolution at each depth
    assert np.all(np.abs(depth - metres)[1:] <= step[1:] * 1.01)


def test_rvl_and_broken_data_are_one_line() -> None:
    with pytest.raises(ExtractError, match=r"^x: format '16UC1; compressedDepth rvl': RVL"):
        decode_depth(_compressed("16UC1; compressedDepth rvl", b"\0" * 40), "x")
    with pytest.raises(ExtractError, match=r"^x: cannot decode the compressed image"):
        decode_colour(_compressed("jpeg", b"not a jpeg"), "x")
    with pytest.raises(ExtractError, match=r"^x: format .* is a depth image"):
        decode_colour(_compressed("16UC1; compressedDepth png", b"\0" * 40), "x")
