"""The verdict of a playback: what the object went through and what the plan was for.

A playback fails on any violation. Besides those of the motions (reach, limits, speed, table,
box, frames, collisions, blends, twists) and the programs (timeouts, alarms, a forced program),
this judges the object: the stretch and compression the grippers demand beyond the cell's
tolerances, every grasp the plan's steps need (made, in order, on the warp's node), and the final
shape against the last target.
"""

from typing import NamedTuple

import numpy as np

from tsreg_cli.models.cell import Arm, Cell
from tsreg_cli.models.nodes import NodeSet
from tsreg_cli.models.report import Grasp, PlaybackReport, Violation, ViolationKind
from tsreg_cli.simulate.interpreter import ArmTrace
from tsreg_cli.simulate.limits import unsupported
from tsreg_cli.simulate.motion import ArmSamples
from tsreg_cli.simulate.scene import ObjectModel, Scene, Worst

INFEASIBLE: frozenset[ViolationKind] = frozenset(
    {
        "reach",
        "joint_limit",
        "joint_speed",
        "config_change",
        "table",
        "workspace",
        "collision",
        "link_table",
        "frame",
    }
)
"""Violations that make the motion itself impossible (``PlaybackReport.feasible`` False)."""


class Goal(NamedTuple):
    """What the programs are for: each step's target shape and the node each grasping arm must
    take in it (the plan manifest's ``targets`` and ``grasp_nodes``)."""

    targets: list[NodeSet]
    grasps: list[dict[Arm, int]]


def _site_at(samples: ArmSamples, t: float) -> tuple[str, int]:
    """The program and /MN line of the motion at ``t`` seconds."""
    i = max(int(np.searchsorted(samples.times, t, side="right")) - 1, 0)
    return str(samples.programs[i]), int(samples.lines[i])


def _blame(
    worst: Worst,
    traces: dict[Arm, ArmTrace],
    samples: dict[Arm, ArmSamples],
    kind: ViolationKind,
    message: str,
) -> Violation:
    arm = worst.arm
    program, line = _site_at(samples[arm], worst.time) if arm in samples else ("", 0)
    return Violation(
        arm=arm,
        program=program or (traces[arm].program if arm in traces else ""),
        line=line,
        time_s=worst.time,
        kind=kind,
        message=message,
    )


def beyond_tolerance(
    cell: Cell, kind: str, scene: Scene, traces: dict[Arm, ArmTrace], samples: dict[Arm, ArmSamples]
) -> tuple[Violation | None, list[Violation]]:
    """Where the largest stretch was demanded (None: never), and the stretch and compression
    beyond the cell's tolerances."""
    tolerances = cell.tolerances
    stretch = scene.stretch.value - 1.0
    at: Violation | None = None
    beyond: list[Violation] = []
    if scene.stretch.value > 1.0:
        at = _blame(
            scene.stretch, traces, samples, "stretch", f"grippers demand {stretch:.2%} stretch"
        )
        if stretch > tolerances.stretch:
            message = (
                f"grippers demand {stretch:.2%} stretch of the {kind.replace('_', ' ')}, "
                f"tolerance {tolerances.stretch:.2%}"
            )
            beyond.append(at.model_copy(update={"message": message}))
    if scene.compression.value > tolerances.compression:
        message = (
            f"cloth edge released {scene.compression.value:.2%} compressed, "
            f"tolerance {tolerances.compression:.2%}"
        )
        beyond.append(_blame(scene.compression, traces, samples, "compression", message))
    return at, beyond


def _arm_violation(
    trace: ArmTrace, kind: ViolationKind, message: str, line: int = 0, program: str = ""
) -> Violation:
    return Violation(
        arm=trace.arm,
        program=program or trace.program,
        line=line,
        time_s=trace.end_time,
        kind=kind,
        message=message,
    )


def grasp_findings(
    goal: Goal, grasps: list[Grasp], traces: dict[Arm, ArmTrace], model: ObjectModel
) -> list[Violation]:
    """Every grasp the plan's steps need, matched in order with each arm's closings: one that
    never happened, or that took a node farther along the object than the capture radius from
    the node the warp grasps (one that took nothing is already a ``grasp_missed``)."""
    found: list[Violation] = []
    for arm, trace in traces.items():
        needed = [(k, step[arm]) for k, step in enumerate(goal.grasps, start=1) if arm in step]
        closed = [g for g in grasps if g.arm == arm]
        for (k, node), grasp in zip(needed, closed, strict=False):
            along = abs(float(model.cumulative[grasp.node] - model.cumulative[node]))
            if grasp.node >= 0 and along > model.capture_radius:
                message = (
                    f"step {k}: took node {grasp.node}, {along * 1000:.0f} mm along the object "
                    f"from node {node}, which the warp grasps"
                )
                found.append(
                    _arm_violation(trace, "grasp_missed", message, grasp.line, grasp.program)
                )
        for k, node in needed[len(closed) :]:
            message = (
                f"step {k}: the gripper never closed on the object (the warp grasps node {node})"
            )
            found.append(_arm_violation(trace, "grasp_missing", message))
    return found


def shape_finding(
    report: PlaybackReport, cell: Cell, goal: Goal, traces: dict[Arm, ArmTrace]
) -> list[Violation]:
    """The played-back object farther from the last target than the cell's tolerance (blamed on
    the last arm to grasp)."""
    tolerance = cell.tolerances.final_shape
    if report.final_mean_distance <= tolerance or not traces:
        return []
    last = [arm for step in goal.grasps for arm in step if arm in traces]
    trace = traces[last[-1]] if last else next(iter(traces.values()))
    message = (
        f"the object ends {report.final_mean_distance * 1000:.0f} mm (mean over its nodes) from "
        f"the last warp target, tolerance {tolerance * 1000:.0f} mm"
    )
    return [_arm_violation(trace, "final_shape", message)]


def unmodelled_finding(
    goal: Goal, model: ObjectModel, traces: dict[Arm, ArmTrace]
) -> list[Violation]:
    """The last target resting on something the playback does not model (an obstacle): no
    playback of it can pass (:func:`~tsreg_cli.simulate.limits.unsupported`)."""
    target = np.array(goal.targets[-1].nodes, dtype=float)
    lifted = unsupported(target, model.params)
    if not lifted.size or not traces:
        return []
    trace = next(iter(traces.values()))
    message = (
        f"the last target rests {lifted.size} node(s) on nothing the playback models (an "
        f"obstacle?), up to {float(np.max(target[lifted, 2])) * 100:.1f} cm above the table: the "
        "playback cannot show that it is reached"
    )
    return [_arm_violation(trace, "unmodelled", message)]


def judged(report: PlaybackReport, violations: list[Violation]) -> PlaybackReport:
    """``report`` with its violations in time order and the verdict: fail on any."""
    return report.model_copy(
        update={
            "verdict": "fail" if violations else "pass",
            "feasible": not any(v.kind in INFEASIBLE for v in violations),
            "violations": sorted(violations, key=lambda v: (v.time_s, v.arm, v.line)),
        }
    )
