"""Play the programs back against the object and judge them: the core of `tsreg simulate`.

:func:`play_back` is the one route from programs to a verdict; `tsreg plan`'s gate, `tsreg
simulate` and `tsreg run` all call it. It runs both programs (:mod:`.interpreter`), samples and
checks every motion (:mod:`.motion`), then walks the samples in time with the object
(:mod:`.scene`), handling each gripper event where it happens, and judges what it saw, with
the hand-shake safeguards the nominal run never exercises (:mod:`.safeguards`).
"""

from collections.abc import Callable, Mapping
from types import MappingProxyType
from typing import NamedTuple

import numpy as np

from tsreg_cli.arrays import FloatArray
from tsreg_cli.errors import SimulateError
from tsreg_cli.fanuc.program import Program
from tsreg_cli.models.cell import Arm, Cell
from tsreg_cli.models.nodes import NodeSet
from tsreg_cli.models.report import Grasp, PlaybackReport, Violation
from tsreg_cli.polyline import arc_length
from tsreg_cli.simulate.collision import Collisions, collisions
from tsreg_cli.simulate.interpreter import ArmTrace, GripEvent, run_programs
from tsreg_cli.simulate.limits import limitations
from tsreg_cli.simulate.motion import ArmSamples, sample_arm
from tsreg_cli.simulate.rope import settle
from tsreg_cli.simulate.safeguards import (
    abort_findings,
    late_partner_findings,
    stale_start_findings,
)
from tsreg_cli.simulate.scene import (
    ObjectModel,
    Scene,
    close_gripper,
    follow,
    object_model,
    open_gripper,
    start_scene,
)
from tsreg_cli.simulate.verdict import (
    Goal,
    beyond_tolerance,
    grasp_findings,
    judged,
    shape_finding,
    unmodelled_finding,
)
from tsreg_cli.tangent.spatial import layered_length

FRAME_EVERY = 0.1
"""Seconds between the frames kept for the plot."""


class Frame(NamedTuple):
    """The scene at one time, for plots: nodes (n, 3) and each arm's TCP (3,), metres."""

    time: float
    nodes: FloatArray
    tcp: dict[Arm, FloatArray]
    held: dict[Arm, int]


class Playback(NamedTuple):
    """The report and what a plot needs."""

    report: PlaybackReport
    frames: list[Frame]
    samples: dict[Arm, ArmSamples]


class Due(NamedTuple):
    """A gripper event in time order (ties: by arm)."""

    time: float
    arm: Arm
    event: GripEvent


class Walk(NamedTuple):
    """The walk through the samples: the last scene and what happened on the way."""

    scene: Scene
    frames: list[Frame]
    grasps: list[Grasp]
    missed: list[Violation]


def tcp_at(samples: ArmSamples, t: float) -> FloatArray:
    """The TCP (3,) m at ``t`` seconds, linear between samples."""
    return np.array([np.interp(t, samples.times, samples.tcp[:, k]) for k in range(3)])


def _tcp_at_start(samples: dict[Arm, ArmSamples]) -> dict[Arm, FloatArray]:
    return {arm: tcp_at(s, 0.0) for arm, s in samples.items()}


def _grip(
    model: ObjectModel,
    scene: Scene,
    due: Due,
    tcp: dict[Arm, FloatArray],
    t: float,
    *,
    program: str,
) -> tuple[Scene, Grasp | None, Violation | None]:
    """A gripper event handled at sample ``t``: a grasp (and a violation if it took nothing)."""
    arm, event = due.arm, due.event
    if not event.closed:
        opened = open_gripper(model, scene, arm, tcp, t) if arm in scene.holding else scene
        return opened, None, None
    scene, node, distance = close_gripper(model, scene, arm, tcp[arm])
    where = event.program or program
    grasp = Grasp(arm=arm, line=event.line, time_s=t, node=node, program=where)
    if node >= 0:
        return scene, grasp, None
    message = f"gripper closed {distance * 1000:.0f} mm from the nearest node"
    missed = Violation(
        arm=arm, program=where, line=event.line, time_s=t, kind="grasp_missed", message=message
    )
    return scene, grasp, missed


def grip_events(traces: dict[Arm, ArmTrace]) -> list[Due]:
    """Every arm's gripper events in time order."""
    return sorted(Due(g.time, arm, g) for arm, trace in traces.items() for g in trace.grips)


def sample_times(end: float, dt: float, events: list[Due]) -> FloatArray:
    """Every ``dt`` seconds from 0 to ``end`` and at every gripper event, sorted, once each."""
    return np.unique(np.concatenate([np.arange(0.0, end + dt, dt), [e.time for e in events]]))


def end_time(traces: dict[Arm, ArmTrace]) -> float:
    """When the last program ended, seconds."""
    return max((t.end_time for t in traces.values()), default=0.0)


def walk(
    model: ObjectModel,
    scene: Scene,
    samples: dict[Arm, ArmSamples],
    traces: dict[Arm, ArmTrace],
    *,
    dt: float,
    progress: Callable[[int, int], None],
) -> Walk:
    """Move the object with the grippers every ``dt`` seconds and at every gripper event until
    the last program ended; an event is handled at the first time not before it. A frame every
    :data:`FRAME_EVERY` seconds and at the end."""
    events = grip_events(traces)
    times = sample_times(end_time(traces), dt, events)
    handled = np.searchsorted([e.time for e in events], times + 1e-12, side="right").tolist()
    frames: list[Frame] = []
    grasps: list[Grasp] = []
    missed: list[Violation] = []
    next_frame, last = 0.0, len(times) - 1
    for k, t in enumerate(times.tolist()):
        tcp = {arm: tcp_at(s, t) for arm, s in samples.items()}
        due = events[handled[k - 1] if k else 0 : handled[k]]
        scene = follow(model, scene, tcp, t, now=bool(due) or k == last)
        for d in due:
            scene, grasp, miss = _grip(model, scene, d, tcp, t, program=traces[d.arm].program)
            grasps += [grasp] if grasp is not None else []
            missed += [miss] if miss is not None else []
        if t >= next_frame or k == last:
            frames.append(Frame(t, scene.rope.array(), tcp, dict(scene.holding)))
            next_frame = t + FRAME_EVERY
        progress(k + 1, len(times))
    return Walk(scene, frames, grasps, missed)


def _check_goal(start: NodeSet, goal: Goal) -> None:
    if not goal.targets or len(goal.grasps) != len(goal.targets):
        raise SimulateError(
            f"the plan has {len(goal.targets)} targets and {len(goal.grasps)} steps of grasps: "
            "expected one of each per step, at least one step"
        )
    for target in goal.targets:
        if len(target.nodes) != len(start.nodes):
            raise SimulateError(
                f"the test object has {len(start.nodes)} nodes but the plan's targets have "
                f"{len(target.nodes)}: is it the test state the plan was made for?"
            )


class Motions(NamedTuple):
    """Both arms sampled, what their programs and motions broke, the largest jaw turn."""

    samples: dict[Arm, ArmSamples]
    violations: list[Violation]
    max_turn: float


def _sample(traces: dict[Arm, ArmTrace], cell: Cell, dt: float) -> Motions:
    """Each arm sampled every ``dt`` seconds, and what its program and motions broke."""
    samples: dict[Arm, ArmSamples] = {}
    violations: list[Violation] = []
    turn = 0.0
    for arm, trace in traces.items():
        sampled = sample_arm(trace, cell, dt)
        samples[arm] = sampled.samples
        violations += trace.violations + sampled.violations
        turn = max(turn, sampled.max_turn)
    return Motions(samples, violations, turn)


class Measured(NamedTuple):
    """What the playback measured besides the object."""

    duration: float
    clearances: Collisions
    max_turn: float
    stretch_at: Violation | None


def _report(
    start: NodeSet,
    goal: Goal,
    model: ObjectModel,
    walked: Walk,
    cell: Cell,
    measured: Measured,
) -> PlaybackReport:
    """The measures of the object, settled at the end, against the last target (the verdict is
    set by :func:`judged`)."""
    final = settle(walked.scene.rope, model.params, dict(model.pinned)).array()
    target = np.array(goal.targets[-1].nodes, dtype=float)
    length = float(model.cumulative[-1])
    return PlaybackReport(
        verdict="pass",
        kind=start.kind,
        duration_s=measured.duration,
        feasible=True,
        max_stretch=max(walked.scene.stretch.value - 1.0, 0.0),
        max_stretch_at=measured.stretch_at,
        max_compression=walked.scene.compression.value,
        object_length=length,
        target_length_change=arc_length(target) / length - 1.0,
        final_length_change=arc_length(final) / length - 1.0,
        final_mean_distance=float(np.linalg.norm(final - target, axis=1).mean()),
        final_shape_tolerance=cell.tolerances.final_shape,
        arm_clearance=measured.clearances.arms,
        table_clearance=measured.clearances.table,
        max_wrist_twist_deg=measured.max_turn,
        grasps=walked.grasps,
        violations=[],
        final=start.model_copy(update={"nodes": [tuple(map(float, p)) for p in final]}),
        target_layered_length=layered_length(target),
        final_layered_length=layered_length(final),
        limitations=limitations(start.kind, np.array(start.nodes), target, model.params),
    )


def play_back(
    programs: dict[Arm, Program],
    cell: Cell,
    start: NodeSet,
    goal: Goal,
    *,
    called: Mapping[str, Program] = MappingProxyType({}),
    dt: float = 0.02,
    lazy: bool = True,
    progress: Callable[[int, int], None] = lambda done, total: None,
) -> Playback:
    """Run ``programs`` on ``start``; judge reach, limits, speed, frames, collisions, the wrist,
    the grasps each step needs, stretch and the final shape against ``goal``.

    The one route from programs to a :class:`PlaybackReport` and its verdict.
    called : the programs a CALL may run, by name (every motion of theirs is checked as well).
    dt : seconds between kinematic samples.
    lazy : step the object only once the grippers have moved a fraction of a segment (or are
        about to act); False steps it at every sample, as a fixed-step simulator would (the
        benchmark's baseline).
    progress : called with (samples done, samples in all) as the object is played back.
    """
    _check_goal(start, goal)
    if not programs:
        raise SimulateError("the plan has no programs to play back")
    traces = run_programs(programs, cell, called)
    motions = _sample(traces, cell, dt)
    clearances = collisions(cell, motions.samples, dt)
    model = object_model(start, cell, lazy=lazy, target=goal.targets[-1])
    scene = start_scene(start, _tcp_at_start(motions.samples))
    walked = walk(model, scene, motions.samples, traces, dt=dt, progress=progress)
    stretch_at, beyond = beyond_tolerance(cell, start.kind, walked.scene, traces, motions.samples)
    measured = Measured(end_time(traces), clearances, motions.max_turn, stretch_at)
    report = _report(start, goal, model, walked, cell, measured)
    violations = [
        *motions.violations,
        *clearances.violations,
        *walked.missed,
        *grasp_findings(goal, walked.grasps, traces, model),
        *beyond,
        *shape_finding(report, cell, goal, traces),
        *unmodelled_finding(goal, model, traces),
        *stale_start_findings(programs, cell, called),
        *late_partner_findings(programs, cell, called),
        *abort_findings(programs, cell, called),
    ]
    return Playback(judged(report, violations), walked.frames, motions.samples)
