"""Sampling each arm's motions in time and checking them: reach, limits, speed, table, box, the
wrist's twist, and the corners the controller blends."""

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from tsreg_cli.arrays import FloatArray, IntArray, StrArray
from tsreg_cli.fanuc.frames import base_to_world, tool_matrix, world_to_base
from tsreg_cli.kinematics.lrmate import LIMITS_DEG, MAX_SPEED_DEG_S, to_fanuc
from tsreg_cli.kinematics.poses import wrap_deg
from tsreg_cli.kinematics.solver import forward, inverse, within_limits
from tsreg_cli.models.cell import Arm, ArmCell, Cell, Workspace
from tsreg_cli.models.report import Violation, ViolationKind
from tsreg_cli.simulate.interpreter import ArmTrace, Segment


class ArmSamples(NamedTuple):
    """One arm sampled in time: times (m,) s, TCP (m, 3) world m, joints (m, 6) deg, and the
    /MN line (m,) of the motion at each sample with the program (m,) that line is in."""

    times: FloatArray
    tcp: FloatArray
    joints: FloatArray
    lines: IntArray
    programs: StrArray


def smooth_step(u: FloatArray) -> FloatArray:
    """The motion profile: position fraction at time fraction ``u`` in [0, 1]."""
    return u * u * (3.0 - 2.0 * u)


def _times(seg: Segment, dt: float) -> FloatArray:
    n = max(2, int(np.ceil((seg.t1 - seg.t0) / dt)) + 1)
    return np.linspace(seg.t0, seg.t1, n)


class Mount(NamedTuple):
    """One arm in the cell: its base and frames, the tool (4, 4) on its flange, its workspace and
    the largest turn of the jaws in one move (open: to a Cartesian position), degrees."""

    arm_cell: ArmCell
    tool: FloatArray
    workspace: Workspace
    twist_limit: float


def mount(cell: Cell, arm: Arm) -> Mount:
    """``arm`` as mounted in ``cell``."""
    return Mount(cell.arm(arm), tool_matrix(cell), cell.workspace, cell.tolerances.wrist_twist_deg)


DESCENT_M = 0.005
"""A move that goes down by more than this, and at least as far down as sideways, is a vertical
descent (onto the object); a blended corner before it would cut the descent short."""

HALF_TURN = 180.0
"""A held object is never turned further than this in one move: the other way round is shorter."""


def _linear_poses(seg: Segment, s: FloatArray) -> FloatArray:
    """(m, 4, 4) world TCP poses at path fractions ``s``: position linear, orientation slerp."""
    rotations = Rotation.from_matrix(np.stack([seg.pose0[:3, :3], seg.pose1[:3, :3]]))
    poses = np.repeat(np.eye(4)[None], len(s), axis=0)
    poses[:, :3, :3] = Slerp([0.0, 1.0], rotations)(s).as_matrix()
    poses[:, :3, 3] = seg.pose0[:3, 3] + s[:, None] * (seg.pose1[:3, 3] - seg.pose0[:3, 3])
    return poses


def _continue_turns(q0: FloatArray, q: FloatArray) -> FloatArray:
    """(m, 6) joints with J1, J3, J4, J6 continued from ``q0`` without jumps of 360 deg (the
    controller keeps turns continuous)."""
    unwrapped = np.vstack([q0, q])
    for j in (0, 2, 3, 5):
        unwrapped[1:, j] = q0[j] + np.cumsum(wrap_deg(np.diff(unwrapped[:, j])))
    return unwrapped[1:]


def _linear_joints(seg: Segment, s: FloatArray, at: Mount) -> tuple[FloatArray, FloatArray, str]:
    """Joints along a linear move and the world TCP poses; message when a branch is lost."""
    poses = _linear_poses(seg, s)
    branches = inverse(world_to_base(at.arm_cell, poses), at.tool)
    if seg.config is None:
        wanted = branches.config[
            0, int(np.nanargmin(np.nansum(np.abs(branches.joints[0] - seg.q0), axis=1)))
        ]
    else:
        wanted = np.array([seg.config.flip, seg.config.up, seg.config.front])
    match = np.all(branches.config == wanted, axis=2) & ~np.isnan(branches.joints).any(axis=2)
    found = match.any(axis=1)
    message = ""
    if not found.all():
        first = int(np.argmin(found))
        message = f"linear move leaves the reach of its CONFIG at {first / (len(s) - 1):.0%}"
    q = branches.joints[np.arange(len(s)), np.argmax(match, axis=1)]
    q[~found] = seg.q0 if not found[0] else q[found][-1]
    return _continue_turns(seg.q0, q), poses, message


class Finding(NamedTuple):
    """A problem of one motion: when (seconds), which rule and what the user reads."""

    time: float
    kind: ViolationKind
    message: str


def _joint_limit(ts: FloatArray, q: FloatArray) -> Finding | None:
    inside = within_limits(q)
    if inside.all():
        return None
    i = int(np.argmin(inside))
    bad = np.flatnonzero((q[i] < LIMITS_DEG[:, 0]) | (q[i] > LIMITS_DEG[:, 1]))
    joint = int(bad[0]) if len(bad) else 0
    return Finding(
        float(ts[i]),
        "joint_limit",
        f"J{joint + 1} = {q[i, joint]:.1f} deg outside {LIMITS_DEG[joint, 0]:.0f}.."
        f"{LIMITS_DEG[joint, 1]:.0f} (description convention; controller J3 = "
        f"{to_fanuc(q[i])[2]:.1f})",
    )


def _joint_speed(ts: FloatArray, q: FloatArray) -> Finding | None:
    if len(ts) < 2:
        return None
    rate = np.abs(np.diff(q, axis=0)) / np.maximum(np.diff(ts), 1e-9)[:, None]
    over = rate > MAX_SPEED_DEG_S * 1.02
    if not over.any():
        return None
    i, joint = np.argwhere(over)[0]
    return Finding(
        float(ts[i]),
        "joint_speed",
        f"J{joint + 1} at {rate[i, joint]:.0f} deg/s, limit {MAX_SPEED_DEG_S[joint]:.0f}",
    )


def _table(ts: FloatArray, tcp: FloatArray, ws: Workspace) -> Finding | None:
    low = tcp[:, 2] < ws.table_z + ws.table_clearance - 1e-6
    if not low.any():
        return None
    i = int(np.argmax(low))
    return Finding(
        float(ts[i]),
        "table",
        f"TCP {tcp[i, 2] * 1000:.1f} mm, below the table at {ws.table_z * 1000:.1f} mm",
    )


def _box(ts: FloatArray, tcp: FloatArray, ws: Workspace) -> Finding | None:
    lower, upper = np.array(ws.lower), np.array(ws.upper)
    outside = np.any((tcp < lower - 1e-6) | (tcp > upper + 1e-6), axis=1)
    if not outside.any():
        return None
    i = int(np.argmax(outside))
    where = ", ".join(f"{v:.3f}" for v in tcp[i])
    return Finding(float(ts[i]), "workspace", f"TCP ({where}) m outside the workspace box")


def jaw_turn(poses: FloatArray) -> float:
    """Signed turn of the jaws about the tool axis along (m, 4, 4) TCP poses, degrees (the sum of
    each step's rotation about the tool's z axis, so several turns add up)."""
    if len(poses) < 2:
        return 0.0
    steps = np.einsum("mji,mjk->mik", poses[:-1, :3, :3], poses[1:, :3, :3])
    return float(np.degrees(Rotation.from_matrix(steps).as_rotvec()[:, 2].sum()))


def _twist(seg: Segment, ts: FloatArray, turn: float, limit: float) -> Finding | None:
    """A move turning the jaws more than they need: a held object beyond a half turn or beyond
    the limit, open jaws towards a Cartesian position beyond the limit (half-turn symmetric jaws
    need at most 90 deg, open or holding: they hold the object along the same line)."""
    size = abs(turn)
    if seg.holding and size > HALF_TURN + 1e-6:
        message = (
            f"turns the held object {size:.0f} deg about the tool axis, the other way round is "
            f"{360.0 - size:.0f} deg"
        )
        return Finding(float(ts[0]), "wrist_twist", message)
    if seg.holding and size > limit:
        message = (
            f"turns the held object {size:.0f} deg about the tool axis, more than the cell's "
            f"{limit:.0f} deg: a half turn less ({abs(HALF_TURN - size):.0f} deg) holds it along "
            "the same line"
        )
        return Finding(float(ts[0]), "wrist_twist", message)
    if not seg.holding and seg.config is not None and size > limit:
        message = (
            f"turns the open jaws {size:.0f} deg about the tool axis, more than the cell's "
            f"{limit:.0f} deg: a half turn less ({abs(HALF_TURN - size):.0f} deg) gives the "
            "same grasp"
        )
        return Finding(float(ts[0]), "wrist_twist", message)
    return None


def vertical_descent(start: Sequence[float], end: Sequence[float]) -> bool:
    """Whether a move from ``start`` to ``end`` (3,) m goes down more than :data:`DESCENT_M` and
    at least as far down as sideways."""
    drop = float(start[2]) - float(end[2])
    sideways = math.hypot(float(end[0]) - float(start[0]), float(end[1]) - float(start[1]))
    return drop > DESCENT_M and drop >= sideways


def blend_finding(seg: Segment, following: Segment) -> Finding | None:
    """A blended (CNT) corner into a vertical descent: the controller rounds it, so the modelled
    path (through the corner) is not the real one, which comes down at a slant."""
    start, end = following.pose0[:3, 3], following.pose1[:3, 3]
    if not seg.blended or not vertical_descent(start.tolist(), end.tolist()):
        return None
    drop = float(start[2] - end[2])
    message = (
        f"CNT corner before a {drop * 1000:.0f} mm vertical descent: the controller rounds it and "
        "the gripper comes down at a slant; end this move FINE"
    )
    return Finding(seg.t1, "blend", message)


def _linear_findings(seg: Segment, t0: float, q: FloatArray, lost: str) -> list[Finding]:
    found = [Finding(t0, "reach", lost)] if lost else []
    if np.max(np.abs(q[0] - seg.q0)) > 1.0:
        message = "linear move starts in another arm configuration than the previous point"
        found.append(Finding(t0, "config_change", message))
    return found


class SegmentSamples(NamedTuple):
    """One motion sampled, what it breaks and how far it turns the jaws (degrees, signed)."""

    samples: ArmSamples
    findings: list[Finding]
    turn: float


def sample_segment(seg: Segment, at: Mount, dt: float) -> SegmentSamples:
    """One motion sampled every ``dt`` seconds (both ends included) and what it breaks, in the
    order reach, configuration, joint limit, joint speed, table, box, twist."""
    ts = _times(seg, dt)
    s = smooth_step((ts - seg.t0) / max(seg.t1 - seg.t0, 1e-12))
    found: list[Finding] = []
    if seg.kind == "J":
        q = seg.q0 + s[:, None] * (seg.q1 - seg.q0)
        poses = base_to_world(at.arm_cell, forward(q, at.tool))
    else:
        q, poses, lost = _linear_joints(seg, s, at)
        found += _linear_findings(seg, float(ts[0]), q, lost)
    tcp = poses[:, :3, 3]
    turn = jaw_turn(poses)
    checks = (
        _joint_limit(ts, q),
        _joint_speed(ts, q),
        _table(ts, tcp, at.workspace),
        _box(ts, tcp, at.workspace),
        _twist(seg, ts, turn, at.twist_limit),
    )
    found += [f for f in checks if f is not None]
    lines, programs = np.full(len(ts), seg.line), np.full(len(ts), seg.program)
    return SegmentSamples(ArmSamples(ts, tcp, q, lines, programs), found, turn)


def _home(trace: ArmTrace, at: Mount) -> ArmSamples:
    """The sample at time 0: the arm at HOME, line 0."""
    tcp = base_to_world(at.arm_cell, forward(trace.home[None], at.tool))[0, :3, 3]
    where = np.array([trace.program])
    return ArmSamples(np.array([0.0]), tcp[None], trace.home[None], np.array([0]), where)


Site = tuple[str, int]
"""A program and a /MN line of it."""


def _first_of_each(trace: ArmTrace, found: list[tuple[Site, Finding]]) -> list[Violation]:
    """The first finding of each kind on each /MN line, as violations."""
    seen: set[tuple[Site, str]] = set()
    out: list[Violation] = []
    for (program, line), f in found:
        if ((program, line), f.kind) in seen:
            continue
        seen.add(((program, line), f.kind))
        out.append(
            Violation(
                arm=trace.arm,
                program=program,
                line=line,
                time_s=f.time,
                kind=f.kind,
                message=f.message,
            )
        )
    return out


class Sampled(NamedTuple):
    """One arm's motions sampled, the violations found and the largest jaw turn of one move."""

    samples: ArmSamples
    violations: list[Violation]
    max_turn: float


def sample_arm(trace: ArmTrace, cell: Cell, dt: float) -> Sampled:
    """Sample every motion of ``trace`` every ``dt`` seconds and check what the arm must obey."""
    at = mount(cell, trace.arm)
    pieces = [_home(trace, at)]
    found: list[tuple[Site, Finding]] = []
    turns = [0.0]
    segments = [s._replace(program=s.program or trace.program) for s in trace.segments]
    for k, seg in enumerate(segments):
        piece = sample_segment(seg, at, dt)
        pieces.append(piece.samples)
        turns.append(abs(piece.turn))
        found += [((seg.program, seg.line), f) for f in piece.findings]
        following = segments[k + 1] if k + 1 < len(segments) else None
        blend = blend_finding(seg, following) if following is not None else None
        found += [((seg.program, seg.line), blend)] if blend is not None else []
    samples = ArmSamples(
        np.concatenate([p.times for p in pieces]),
        np.vstack([p.tcp for p in pieces]),
        np.vstack([p.joints for p in pieces]),
        np.concatenate([p.lines for p in pieces]),
        np.concatenate([p.programs for p in pieces]),
    )
    return Sampled(samples, _first_of_each(trace, found), max(turns))
