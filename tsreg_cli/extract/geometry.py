"""The camera model from CameraInfo (pinhole, plumb_bob and rational_polynomial distortion),
camera poses from tf, poses as FANUC W, P, R.
"""

from collections.abc import Mapping
from functools import lru_cache
from typing import Any, NamedTuple

import numpy as np

from tsreg_cli.arrays import FloatArray
from tsreg_cli.errors import RecordingError

DISTORTION_MODELS = {"plumb_bob": (4, 5), "rational_polynomial": (8,)}  # model -> sizes of D
_UNDISTORT_STEPS = 40  # fixed-point iterations; converges to < 1e-9 px on real lenses


class Intrinsics(NamedTuple):
    """A pinhole camera with optional lens distortion (hashable: models are cached per camera)."""

    width: int
    height: int
    fx: float
    fy: float
    cx: float
    cy: float
    distortion: tuple[float, ...] = ()  # (k1, k2, p1, p2, k3, k4, k5, k6); () = none


def _values(msg: Any, *names: str) -> FloatArray:
    for name in names:
        value = getattr(msg, name, None)
        if value is not None:
            return np.asarray(value, dtype=np.float64).ravel()
    return np.zeros(0)


def intrinsics(msg: Any, where: str, rectified: bool = False) -> Intrinsics:
    """The camera of a CameraInfo (``K``/``D``/``P`` in ROS 1, ``k``/``d``/``p`` in ROS 2).

    ``rectified``: the images were rectified, so the projection P is their camera and D does
    not apply. Otherwise K is the camera and a non-zero D (plumb_bob or rational_polynomial)
    is the distortion to undo.
    """
    try:
        width, height = int(msg.width), int(msg.height)
    except (AttributeError, TypeError, ValueError):
        raise RecordingError(f"{where}: camera info without width and height") from None
    if rectified:
        p = _values(msg, "p", "P")
        if p.size != 12 or not np.all(np.isfinite(p)) or p[0] <= 0 or p[5] <= 0:
            raise RecordingError(f"{where}: projection P must be 12 finite numbers with fx, fy > 0")
        return Intrinsics(width, height, p[0], p[5], p[2], p[6])
    k = _values(msg, "k", "K")
    if k.size != 9 or not np.all(np.isfinite(k)) or k[0] <= 0 or k[4] <= 0:
        raise RecordingError(f"{where}: camera matrix K must be 9 finite numbers with fx, fy > 0")
    distortion = _distortion(msg, where)
    return Intrinsics(width, height, k[0], k[4], k[2], k[5], distortion)


def _distortion(msg: Any, where: str) -> tuple[float, ...]:
    d = _values(msg, "d", "D")
    if not np.all(np.isfinite(d)):
        raise RecordingError(f"{where}: distortion D has values that are not finite")
    if not np.any(d):
        return ()
    model = str(getattr(msg, "distortion_model", "") or "")
    sizes = DISTORTION_MODELS.get(model)
    if sizes is None or d.size not in sizes:
        expected = ", ".join(f"{m} ({' or '.join(map(str, s))} values)"
                             for m, s in DISTORTION_MODELS.items())  # fmt: skip
        raise RecordingError(
            f"{where}: distortion model {model!r} with {d.size} values in D is not supported; "
            f"expected {expected}, or an all-zero D (rectified images)"
        )
    full = np.zeros(8)
    full[: d.size] = d
    return tuple(float(c) for c in full)


def check_image_size(cam: Intrinsics, width: int, height: int, where: str) -> None:
    if (cam.width, cam.height) != (width, height):
        raise RecordingError(
            f"{where}: image is {width} x {height} but the camera info says "
            f"{cam.width} x {cam.height}"
        )


def distort(cam: Intrinsics, x: FloatArray, y: FloatArray) -> tuple[FloatArray, FloatArray]:
    """Distorted normalised coordinates of ideal ones (the OpenCV / ROS lens model)."""
    if not cam.distortion:
        return x, y
    k1, k2, p1, p2, k3, k4, k5, k6 = cam.distortion
    r2 = x * x + y * y
    radial = (1 + r2 * (k1 + r2 * (k2 + r2 * k3))) / (1 + r2 * (k4 + r2 * (k5 + r2 * k6)))
    xd = x * radial + 2 * p1 * x * y + p2 * (r2 + 2 * x * x)
    yd = y * radial + p1 * (r2 + 2 * y * y) + 2 * p2 * x * y
    return xd, yd


@lru_cache(maxsize=8)
def pixel_rays(cam: Intrinsics) -> FloatArray:
    """(H, W, 2) ideal normalised coordinates (x / z, y / z) of every pixel's centre.

    The lens model is inverted by fixed-point iteration (as OpenCV's undistortPoints does):
    x = (x_d - tangential(x)) / radial(x), starting from the distorted coordinates. A pixel the
    iteration does not bring within 0.01 px of (a model that folds over near the image's
    corners) gets NaN: it is not back-projected.
    """
    v, u = np.mgrid[0 : cam.height, 0 : cam.width].astype(np.float64)
    xd, yd = (u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy
    x, y = xd.copy(), yd.copy()
    if cam.distortion:
        k1, k2, p1, p2, k3, k4, k5, k6 = cam.distortion
        for _ in range(_UNDISTORT_STEPS):
            r2 = x * x + y * y
            inverse = (1 + r2 * (k4 + r2 * (k5 + r2 * k6))) / (1 + r2 * (k1 + r2 * (k2 + r2 * k3)))
            dx = 2 * p1 * x * y + p2 * (r2 + 2 * x * x)
            dy = p1 * (r2 + 2 * y * y) + 2 * p2 * x * y
            x, y = (xd - dx) * inverse, (yd - dy) * inverse
        back_x, back_y = distort(cam, x, y)
        off = np.hypot((back_x - xd) * cam.fx, (back_y - yd) * cam.fy)
        x[~(off < 0.01)] = np.nan
    rays = np.stack([x, y], axis=-1)
    rays.flags.writeable = False
    return rays


def project(cam: Intrinsics, points: FloatArray) -> FloatArray:
    """Pixel coordinates (K, 2) of camera-frame points (K, 3), lens distortion included."""
    x, y = distort(cam, points[:, 0] / points[:, 2], points[:, 1] / points[:, 2])
    return np.column_stack([cam.fx * x + cam.cx, cam.fy * y + cam.cy])


def _matrix(translation: Any, rotation: Any, name: str) -> FloatArray:
    from scipy.spatial.transform import Rotation

    q = np.array([rotation.x, rotation.y, rotation.z, rotation.w], dtype=np.float64)
    t = np.array([translation.x, translation.y, translation.z], dtype=np.float64)
    if not np.all(np.isfinite(q)) or np.linalg.norm(q) < 1e-9:
        shown = ", ".join(f"{c:g}" for c in q)
        raise ValueError(f"transform {name}: quaternion ({shown}) is not a rotation")
    if not np.all(np.isfinite(t)) or np.max(np.abs(t)) > 1e3:
        raise ValueError(f"transform {name}: translation {t.tolist()} is not within 1 km")
    out = np.eye(4)
    out[:3, :3] = Rotation.from_quat(q).as_matrix()
    out[:3, 3] = t
    return out


def transforms(msg: Any) -> dict[str, tuple[str, FloatArray]]:
    """child frame -> (parent frame, parent_from_child 4x4) of a TFMessage (or Foxglove's
    FrameTransform(s)). Raises ValueError naming the transform that is not a rigid motion.
    """
    edges: dict[str, tuple[str, FloatArray]] = {}
    for tf in getattr(msg, "transforms", [msg]):
        if hasattr(tf, "transform"):
            parent, child = str(tf.header.frame_id), str(tf.child_frame_id)
            pose = tf.transform
        else:
            parent, child = str(tf.parent_frame_id), str(tf.child_frame_id)
            pose = tf
        parent, child = parent.lstrip("/"), child.lstrip("/")
        edges[child] = (parent, _matrix(pose.translation, pose.rotation, f"{parent} -> {child}"))
    return edges


def world_from(frame: str, edges: Mapping[str, tuple[str, FloatArray]], where: str) -> FloatArray:
    """Compose transforms from ``frame`` up to ``world``."""
    pose, current, seen = np.eye(4), frame.lstrip("/"), set()
    while current != "world":
        if current not in edges or current in seen:
            known = ", ".join(sorted(f"{p}->{c}" for c, (p, _) in edges.items())) or "none"
            raise RecordingError(
                f"{where}: no transform chain from 'world' to {frame!r} (have: {known})"
            )
        seen.add(current)
        parent, m = edges[current]
        pose = m @ pose
        current = parent
    return pose


def wpr_deg(orientation: Any) -> tuple[float, float, float]:
    """FANUC W, P, R (fixed-axis X, Y, Z rotations, degrees) of a quaternion; W in (-180, 180]."""
    from scipy.spatial.transform import Rotation

    q = [orientation.x, orientation.y, orientation.z, orientation.w]
    w, p, r = Rotation.from_quat(q).as_euler("xyz", degrees=True)
    w = 180.0 if w <= -180.0 + 1e-6 else w
    return (round(float(w), 6) + 0.0, round(float(p), 6) + 0.0, round(float(r), 6) + 0.0)
