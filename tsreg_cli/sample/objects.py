"""The manipulated objects: a rope given by tangent angles and a cloth with a folded corner.

Both give their shape part way through an operation (alpha 0 -> 1) with the held point lifted,
the material point an arm holds, and the true nodes of a state (what the sidecar records).
"""

from dataclasses import dataclass

import numpy as np

from tsreg_cli.arrays import FloatArray
from tsreg_cli.polyline import resample
from tsreg_cli.sample.curves import integrate_angles, lift_crossings
from tsreg_cli.sample.meshes import Fold, Mesh, cloth, fold_point, tube

ROPE_RADIUS = 0.005
ROPE_COLOUR = (0.78, 0.10, 0.07)
CLOTH_COLOUR = (0.30, 0.45, 0.75)
HEM_COLOUR = (0.85, 0.08, 0.50)  # magenta: unlike the rope, the robots and the table
HEM_WIDTH = 0.014
CLOTH_THICKNESS = 0.003
_SAMPLES = 240  # centreline samples of the rope mesh
_LIFT_SPREAD = 0.05  # m: how far along the rope a lifted grasp raises it


@dataclass(frozen=True)
class RopeState:
    """A rope at rest: its start point and the heading of its centreline along its length."""

    start: FloatArray  # (2,) metres
    angles: FloatArray  # (_SAMPLES,) radians, unwrapped
    length: float

    def xy(self) -> FloatArray:
        return integrate_angles(self.start, self.angles, self.length)


def rope_from_xy(xy: FloatArray, length: float) -> RopeState:
    """The rope state through a planar curve already of ``length`` (K, 2)."""
    from tsreg_cli.sample.curves import headings

    pts = resample(xy, _SAMPLES)
    return RopeState(pts[0], headings(pts), length)


def rope_from_angles(start: tuple[float, float], angles: FloatArray, length: float) -> RopeState:
    """A rope state from headings sampled at any count along the rope (radians)."""
    s = np.linspace(0.0, 1.0, len(angles))
    return RopeState(
        np.asarray(start, float), np.interp(np.linspace(0, 1, _SAMPLES), s, angles), length
    )


def rope_between(a: RopeState, b: RopeState, alpha: float, anchor_end: bool) -> FloatArray:
    """The rope part way from ``a`` to ``b``, headings blended and length kept, (K, 2).

    ``anchor_end`` keeps the last point on the straight line between its two positions (the end
    far from the gripper), otherwise the first.
    """
    turns = np.round(np.mean(b.angles - a.angles) / (2 * np.pi)) * 2 * np.pi
    angles = (1 - alpha) * a.angles + alpha * (b.angles - turns)
    if not anchor_end:
        start = (1 - alpha) * a.start + alpha * b.start
        return integrate_angles(start, angles, a.length)
    end = (1 - alpha) * a.xy()[-1] + alpha * b.xy()[-1]
    rev = integrate_angles(end, angles[::-1] + np.pi, a.length)
    return rev[::-1]


def rope_centreline(xy: FloatArray, held_s: float, lift: float) -> FloatArray:
    """(K, 3): resting on the table, over itself at crossings, raised around ``held_s``."""
    from tsreg_cli.polyline import cumulative_length

    z = lift_crossings(xy, ROPE_RADIUS)
    s = cumulative_length(xy)
    # The rope hangs from the gripper: only a part of the gripper's lift reaches the rope's axis.
    z = z + 0.4 * lift * np.exp(-0.5 * ((s - held_s) / _LIFT_SPREAD) ** 2)
    return np.column_stack([xy, z])


def rope_mesh(centreline: FloatArray) -> Mesh:
    return tube(centreline, ROPE_RADIUS, ROPE_COLOUR)


def rope_nodes(xy: FloatArray, count: int) -> FloatArray:
    """True nodes of a resting rope (count, 3): uniform along the axis, at the axis height."""
    dense = rope_centreline(xy, 0.0, 0.0)
    return resample(dense, count)


@dataclass(frozen=True)
class ClothLayout:
    """A rectangular cloth on the table, its hemmed far edge partly folded over.

    The far edge runs along y at x = near_x + depth; the flap holding the +y far corner is turned
    about the line through ``fold_a`` (on the far edge) and ``fold_b`` (on the +y side edge).
    """

    near_x: float
    centre_y: float
    depth: float  # m along x
    width: float  # m along y: the length of the hemmed edge
    fold_a: float  # m from the +y far corner along the far edge
    fold_b: float  # m from the +y far corner along the +y side edge
    yaw_deg: float = 0.0  # the whole cloth turned about its centre (z), after folding
    hem: float = HEM_WIDTH  # m, width of the hemmed strip

    def _turned(self, points: FloatArray) -> FloatArray:
        """(K, 3) points of the unturned cloth where the turned cloth has them."""
        if self.yaw_deg == 0.0:
            return points
        c, s = np.cos(np.radians(self.yaw_deg)), np.sin(np.radians(self.yaw_deg))
        centre = np.array([self.near_x + self.depth / 2, self.centre_y])
        out = points.copy()
        rel = points[:, :2] - centre
        out[:, :2] = centre + rel @ np.array([[c, s], [-s, c]])
        return out

    def fold(self, angle: float) -> Fold:
        corner = np.array([self.near_x + self.depth, self.centre_y + self.width / 2])
        a = corner + np.array([0.0, -self.fold_a])
        b = corner + np.array([-self.fold_b, 0.0])
        direction = (b - a) / np.linalg.norm(b - a)
        normal = np.array([-direction[1], direction[0]])
        if (corner - a) @ normal < 0:
            normal = -normal
        return Fold(normal, float(a @ normal), angle)

    def mesh(self, angle: float) -> Mesh:
        sheet = cloth(
            depth_x=self.depth,
            width_y=self.width,
            origin=np.array([self.near_x, self.centre_y]),
            fold=self.fold(angle),
            hem=self.hem,
            thickness=CLOTH_THICKNESS,
            body=CLOTH_COLOUR,
            hem_colour=HEM_COLOUR,
        )
        return sheet._replace(vertices=self._turned(sheet.vertices))

    def corner(self, side: int, angle: float) -> FloatArray:
        """(3,) the far corner on the +y (side=+1) or -y (side=-1) end, as folded."""
        p = np.array([[self.near_x + self.depth, self.centre_y + side * self.width / 2]])
        out: FloatArray = self._turned(fold_point(p, self.fold(angle), CLOTH_THICKNESS))[0]
        return out

    def edge_nodes(self, angle: float, count: int) -> FloatArray:
        """True nodes of the hem centreline (count, 3), from the +y end to the -y end."""
        y = np.linspace(self.centre_y + self.width / 2, self.centre_y - self.width / 2, 400)
        x = np.full_like(y, self.near_x + self.depth - self.hem / 2)
        folded = fold_point(np.column_stack([x, y]), self.fold(angle), CLOTH_THICKNESS)
        return resample(self._turned(folded), count)
