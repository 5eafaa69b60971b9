"""The figures of a warp a person checks first: lengths kept, place points within reach.

A gripper holding node n of a rope pinned at node p can take it at most the arc length between
p and n (measured along the test rope) away from the pin; farther means the plan would stretch
the rope. ``tether_ratio`` is the place key frame's horizontal distance from the pin over that
arc length: above 1 is over-stretch.
"""

from typing import NamedTuple

import numpy as np

from tsreg_cli.models.nodes import Arm
from tsreg_cli.models.warp import RigidAlignment, Warp, WarpStep
from tsreg_cli.polyline import arc_length
from tsreg_cli.registration.wording import alignment_words, order_words


class ArmReach(NamedTuple):
    arm: Arm
    grasp_node: int
    pinned_node: int
    place_xy: tuple[float, float]  # metres, the place key frame in the table plane
    place_distance: float  # metres, horizontal, place key frame to the pinned node
    tether_length: float  # metres, along the test rope from the pinned node to the grasp node
    tether_ratio: float  # place_distance / tether_length; > 1 is over-stretch


class StepFigures(NamedTuple):
    length_before: float  # metres
    length_target: float  # metres
    reaches: tuple[ArmReach, ...]  # one per arm that grasps, when the state has a pinned node


def _place_frame_position(step: WarpStep, arm: Arm) -> np.ndarray:
    frames = [k for k in step.keyframes if k.arm == arm]
    closed = [i for i, k in enumerate(frames) if k.gripper == "closed"]
    return np.asarray(frames[closed[-1]].position, dtype=np.float64)


def step_figures(step: WarpStep) -> StepFigures:
    before = np.asarray(step.before.nodes, dtype=np.float64)
    target = np.asarray(step.target.nodes, dtype=np.float64)
    reaches = []
    if step.before.pinned:
        p = step.before.pinned[0]
        for arm, n in sorted(step.grasp_nodes.items()):
            lo, hi = sorted((p, n))
            tether = arc_length(before[lo : hi + 1]) if hi > lo else 0.0
            place = _place_frame_position(step, arm)
            distance = float(np.linalg.norm(place[:2] - before[p, :2]))
            ratio = distance / tether if tether > 0 else float("inf")
            xy = (float(place[0]), float(place[1]))
            reaches.append(ArmReach(arm, n, p, xy, distance, tether, ratio))
    return StepFigures(arc_length(before), arc_length(target), tuple(reaches))


def _alignment_words(alignment: RigidAlignment | None) -> str:
    if alignment is None:
        return ""
    x, y = alignment.translation
    return alignment_words(alignment.rotation_deg, x, y)


def warp_summary(warp: Warp) -> list[str]:
    """Human-readable lines, one per step and arm."""
    lines = []
    for k, step in enumerate(warp.steps, start=1):
        fig = step_figures(step)
        change = (fig.length_target / max(fig.length_before, 1e-12) - 1.0) * 100.0
        lines.append(
            f"step {k} ({warp.space}): test length {fig.length_before:.4f} m, target length "
            f"{fig.length_target:.4f} m ({change:+.2f}%), grasp nodes {dict(step.grasp_nodes)}, "
            f"{step.iterations} CPD iterations{'' if step.converged else ' (not converged)'}"
        )
        lines.append(
            "  "
            + order_words(step.reversed, step.direction_mismatch_deg, None)
            + _alignment_words(step.alignment)
        )
        for r in fig.reaches:
            verdict = "OVER-STRETCH" if r.tether_ratio > 1.0 + 1e-9 else "reachable"
            lines.append(
                f"  {r.arm} arm: place point {r.place_distance:.4f} m from pinned node "
                f"{r.pinned_node}, rope between them {r.tether_length:.4f} m "
                f"(ratio {r.tether_ratio:.3f}): {verdict}"
            )
    return lines
