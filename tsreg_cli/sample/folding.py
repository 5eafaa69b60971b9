"""Cloth folding (the paper's Fig. 1): the hemmed far edge folded in half onto itself.

The cloth lies flat; the right arm holds the -y far corner, the left arm takes the +y far corner,
turns it up about a fold line across the cloth (the flap stands vertical at the ``lift`` key
frame) and lays it on the -y half, one cloth thickness up. The fold line lies ``setback`` / 2
past the middle, so the laid corner stops ``setback`` short of the held one: the two grippers
stay apart (laid onto the held corner itself, the left gripper would come down on the right
one). Test scenes hold flat cloths of other sizes and angles.
"""

from dataclasses import dataclass

import numpy as np

from tsreg_cli.arrays import FloatArray
from tsreg_cli.sample.camera import Camera
from tsreg_cli.sample.meshes import Fold
from tsreg_cli.sample.objects import ClothLayout
from tsreg_cli.sample.scenes import NODES, ScenePlan, table_and_clutter
from tsreg_cli.sample.timeline import HOVER, ArmName, ArmState, FramePlan, jaw_yaw, rest_frames


@dataclass(frozen=True)
class HalfFold(ClothLayout):
    """A cloth whose +y part turns about a line parallel to x, ``setback`` / 2 past its middle:
    the +y far corner lands ``setback`` short of the -y one (a fold in half when 0)."""

    setback: float = 0.12  # m, as a fraction of the width in the scenes below

    def fold(self, angle: float) -> Fold:
        return Fold(np.array([0.0, 1.0]), self.centre_y + self.setback / 2, angle)


# near_x, centre_y, depth (x), width (y, the hemmed edge); fold_a and fold_b are unused
FOLD_CLOTHS = {
    "train": HalfFold(0.38, 0.10, 0.30, 0.36, 0.0, 0.0, setback=0.20),
    "test_small": HalfFold(0.40, 0.10, 0.24, 0.32, 0.0, 0.0, yaw_deg=8.0),
    "test_large": HalfFold(0.34, 0.06, 0.32, 0.42, 0.0, 0.0, yaw_deg=-6.0),
    "test_turned": HalfFold(0.37, 0.08, 0.28, 0.34, 0.0, 0.0, yaw_deg=15.0),
}

TRANSPORT = 8  # frames while the flap turns, besides the lift key frame


def _corner_path(layout: HalfFold, alpha: float) -> FloatArray:
    """(3,) the +y far corner's hem point with the flap turned by alpha * pi."""
    corner: FloatArray = layout.edge_nodes(alpha * np.pi, NODES)[0]
    return corner


def _frame(
    layout: HalfFold, alpha: float, left: ArmState, right: ArmState, markers: tuple[str, ...]
) -> FramePlan:
    arms: dict[ArmName, ArmState] = {"left": left, "right": right}
    return FramePlan(layout.mesh(alpha * np.pi), arms, markers)


def fold_frames(layout: HalfFold) -> list[FramePlan]:
    """Approach, grasp, lift (flap vertical), place (flap on the other half), release, retreat."""
    edge = layout.edge_nodes(0.0, NODES)
    heading = float(np.arctan2(*(edge[-1] - edge[0])[1::-1]))
    yaw = jaw_yaw(heading)
    hold = edge[-1]
    up = np.array([0.0, 0.0, HOVER])
    phases: list[tuple[str | None, float, bool, float]] = [
        ("approach", 0.0, False, HOVER),
        ("grasp", 0.0, True, 0.0),
        ("lift", 0.5, True, 0.0),
    ]
    phases[2:2] = [(None, 0.5 * (k + 1) / (TRANSPORT + 1), True, 0.0) for k in range(TRANSPORT)]
    phases += [(None, 0.5 + 0.5 * (k + 1) / (TRANSPORT + 1), True, 0.0) for k in range(TRANSPORT)]
    phases += [
        ("place", 1.0, True, 0.0),
        ("release", 1.0, False, 0.0),
        ("retreat", 1.0, False, HOVER),
    ]
    frames = []
    for label, alpha, closed, hover in phases:
        corner = _corner_path(layout, alpha) + hover * up / HOVER
        left = ArmState(corner, yaw, closed)
        right = ArmState(hold + hover * up / HOVER, yaw, closed)
        markers = (f"left/{label}", f"right/{label}") if label else ()
        frames.append(_frame(layout, alpha, left, right, markers))
    return frames


def fold(name: str, rest: int = 2) -> ScenePlan:
    """Cloth folding: the training demonstration (``train``) or a flat test cloth."""
    layout = FOLD_CLOTHS[name]
    flat = layout.edge_nodes(0.0, NODES)
    if name != "train":
        return ScenePlan(
            "cloth_edge", f"cloth folding, test scene {name}", table_and_clutter([]),
            tuple(rest_frames(layout.mesh(0.0), 3)), (flat,), (), layout.width, Camera(),
        )  # fmt: skip
    return folding_training(
        layout,
        "cloth folding, training: the right arm holds the far edge at its middle, the left arm "
        "lays the +y far corner onto the -y one",
        rest,
    )


def folding_training(layout: HalfFold, description: str, rest: int = 2) -> ScenePlan:
    """The folding demonstration on ``layout``: flat, folded, and the frames between."""
    frames = rest_frames(layout.mesh(0.0), rest)
    frames += fold_frames(layout)
    frames += rest_frames(layout.mesh(np.pi), rest)
    return ScenePlan(
        "cloth_edge",
        description,
        table_and_clutter([]),
        tuple(frames),
        (layout.edge_nodes(0.0, NODES), layout.edge_nodes(np.pi, NODES)),
        (),
        layout.width,
        Camera(),
    )
