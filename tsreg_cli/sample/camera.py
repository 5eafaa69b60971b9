"""The simulated Kinect: pinhole intrinsics, optional lens distortion and its pose in the world."""

from dataclasses import dataclass, field

import numpy as np

from tsreg_cli.arrays import FloatArray

CAMERA_FRAME = "camera_rgb_optical_frame"


@dataclass(frozen=True)
class Camera:
    """A first-generation Kinect, colour and registered depth on one 640 x 480 pixel grid.

    ``d`` is the lens distortion its images carry: (k1, k2, p1, p2, k3) ``plumb_bob`` or eight
    values ``rational_polynomial``; empty for none. ``namespace`` prefixes its topics and
    ``frame_id`` names its optical frame.
    """

    width: int = 640
    height: int = 480
    fx: float = 525.0
    fy: float = 525.0
    cx: float = 319.5
    cy: float = 239.5
    world_from_camera: FloatArray = field(default_factory=lambda: looking_down(0.55, 0.0, 0.9))
    d: tuple[float, ...] = ()
    namespace: str = "/camera"
    frame_id: str = CAMERA_FRAME

    @property
    def k(self) -> FloatArray:
        """(3, 3) intrinsic matrix."""
        return np.array([[self.fx, 0.0, self.cx], [0.0, self.fy, self.cy], [0.0, 0.0, 1.0]])

    @property
    def distortion_model(self) -> str:
        return "rational_polynomial" if len(self.d) == 8 else "plumb_bob"

    def lens(self, x: FloatArray, y: FloatArray) -> tuple[FloatArray, FloatArray]:
        """Where ideal normalised image coordinates land through the lens (distorted)."""
        if not self.d:
            return x, y
        k1, k2, p1, p2, k3, k4, k5, k6 = (*self.d, 0.0, 0.0, 0.0)[:8]
        rr = x**2 + y**2
        gain = (1.0 + k1 * rr + k2 * rr**2 + k3 * rr**3) / (1.0 + k4 * rr + k5 * rr**2 + k6 * rr**3)
        return (
            gain * x + 2.0 * p1 * x * y + p2 * (rr + 2.0 * x**2),
            gain * y + p1 * (rr + 2.0 * y**2) + 2.0 * p2 * x * y,
        )

    def ray_grid(self) -> FloatArray:
        """(H, W, 2) ideal normalised coordinates whose image through the lens is each pixel.

        Found by Newton's method on the lens model with a numerical Jacobian (the extractor
        undoes the lens another way, so the two check each other).
        """
        v, u = np.mgrid[0 : self.height, 0 : self.width].astype(np.float64)
        target = np.stack([(u - self.cx) / self.fx, (v - self.cy) / self.fy])
        guess = target.copy()
        step = 1e-7
        for _ in range(12):
            here = np.stack(self.lens(guess[0], guess[1]))
            dx = (np.stack(self.lens(guess[0] + step, guess[1])) - here) / step
            dy = (np.stack(self.lens(guess[0], guess[1] + step)) - here) / step
            r = here - target
            det = dx[0] * dy[1] - dy[0] * dx[1]
            guess = guess - np.stack(
                [(dy[1] * r[0] - dy[0] * r[1]) / det, (dx[0] * r[1] - dx[1] * r[0]) / det]
            )
        out: FloatArray = np.moveaxis(guess, 0, -1)
        return out


def looking_down(x: float, y: float, height: float, tilt_deg: float = 0.0) -> FloatArray:
    """(4, 4) world_from_camera of an optical frame above (x, y) looking at the table.

    Image right is world -y and image up is world +x (the far side of the table from the robots);
    ``tilt_deg`` turns the camera about its x axis so that it looks back towards the robots.
    """
    rot = np.array([[0.0, -1.0, 0.0], [-1.0, 0.0, 0.0], [0.0, 0.0, -1.0]]).T
    t = np.radians(tilt_deg)
    tilt = np.array([[1.0, 0.0, 0.0], [0.0, np.cos(t), -np.sin(t)], [0.0, np.sin(t), np.cos(t)]])
    pose = np.eye(4)
    pose[:3, :3] = rot @ tilt
    pose[:3, 3] = [x, y, height]
    return pose


def looking_at(eye: FloatArray, target: FloatArray) -> FloatArray:
    """(4, 4) world_from_camera of an optical frame at ``eye`` (3,) looking at ``target`` (3,),
    image up towards world +x as far as the view allows."""
    z = np.asarray(target, float) - np.asarray(eye, float)
    z /= np.linalg.norm(z)
    up = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(z, up)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    pose = np.eye(4)
    pose[:3, :3] = np.column_stack([x, y, z])
    pose[:3, 3] = eye
    return pose


def project(camera: Camera, points: FloatArray) -> FloatArray:
    """Pixel coordinates (K, 2) of world points (K, 3)."""
    inv = np.linalg.inv(camera.world_from_camera)
    pc = points @ inv[:3, :3].T + inv[:3, 3]
    x, y = camera.lens(pc[:, 0] / pc[:, 2], pc[:, 1] / pc[:, 2])
    return np.column_stack([camera.fx * x + camera.cx, camera.fy * y + camera.cy])
