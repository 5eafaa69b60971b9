"""The camera model: lens distortion undone per pixel, rectified images left as they are."""

from types import SimpleNamespace

import numpy as np
import pytest

from tsreg_cli.errors import ExtractError
from tsreg_cli.extract.cloud import back_project
from tsreg_cli.extract.geometry import Intrinsics, distort, intrinsics, pixel_rays, project
from tsreg_cli.sample.camera import Camera
from tsreg_cli.sample.variations import KINECT_D, WIDE_D


def _info(d: list[float], model: str) -> SimpleNamespace:
    k = [525.0, 0.0, 319.5, 0.0, 525.0, 239.5, 0.0, 0.0, 1.0]
    p = [520.0, 0.0, 318.0, 0.0, 0.0, 521.0, 241.0, 0.0, 0.0, 0.0, 1.0, 0.0]
    return SimpleNamespace(width=640, height=480, k=k, d=d, distortion_model=model, p=p)


@pytest.mark.parametrize(("d", "model"), [(KINECT_D, "plumb_bob"), (WIDE_D, "rational_polynomial")])
def test_every_pixel_ray_lands_on_its_pixel(d: tuple[float, ...], model: str) -> None:
    cam = intrinsics(_info(list(d), model), "info")
    rays = pixel_rays(cam)
    xd, yd = distort(cam, rays[..., 0], rays[..., 1])
    v, u = np.mgrid[0:480, 0:640]
    assert np.max(np.hypot(xd * cam.fx + cam.cx - u, yd * cam.fy + cam.cy - v)) < 1e-6
    # The generator finds the rays its own way (Newton's method): the two agree.
    assert np.max(np.abs(Camera(d=d).ray_grid() - rays)) < 1e-9
    corner = np.hypot(*((rays[0, 0] * 525.0) - (-319.5, -239.5)))
    assert corner > 3.0  # the lens moves the corners by pixels: undoing it matters


def test_zero_distortion_is_the_pinhole_unchanged() -> None:
    cam = intrinsics(_info([0.0] * 5, "plumb_bob"), "info")
    assert cam.distortion == ()
    mask = np.ones((480, 640), bool)
    depth = np.full((480, 640), 0.9, np.float32)
    pts = back_project(mask, depth, cam, np.eye(4), (0.4, 4.0))
    _, u = np.nonzero(mask)
    z = np.float64(np.float32(0.9))
    assert np.array_equal(pts[:, 0], (u - cam.cx) * z / cam.fx)  # the same arithmetic as ever


def test_rectified_images_use_the_projection_and_no_distortion() -> None:
    cam = intrinsics(_info(list(KINECT_D), "plumb_bob"), "info", rectified=True)
    assert cam == Intrinsics(640, 480, 520.0, 521.0, 318.0, 241.0)


def test_projection_and_back_projection_agree_through_the_lens() -> None:
    cam = intrinsics(_info(list(WIDE_D), "rational_polynomial"), "info")
    pts = np.array([[0.2, -0.15, 0.9], [-0.3, 0.2, 1.1], [0.0, 0.0, 0.8]])
    uv = project(cam, pts)
    mask = np.zeros((480, 640), bool)
    depth = np.zeros((480, 640), np.float32)
    cols, rows = np.round(uv).astype(int).T
    mask[rows, cols] = True
    depth[rows, cols] = pts[:, 2]
    back = back_project(mask, depth, cam, np.eye(4), (0.4, 4.0))
    order = np.argsort(rows * 640 + cols)
    # within the rounding to whole pixels (under 1.5 mm at this depth)
    assert np.max(np.linalg.norm(back - pts[order], axis=1)) < 0.0015


def test_an_unknown_lens_model_is_one_line() -> None:
    with pytest.raises(ExtractError, match=r"^info: distortion model 'equidistant' with 4 values"):
        intrinsics(_info([0.1, 0.01, 0.0, 0.0], "equidistant"), "info")
