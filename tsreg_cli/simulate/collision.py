"""Collisions in the playback: both arms' links and grippers, from the joint samples the playback
solved, against each other and against the table.

Each link is a body of two shapes: its capsules (:mod:`tsreg_cli.kinematics.link_envelopes`),
which enclose the collision mesh of the arm's description (ROS-Industrial
fanuc_lrmate200id_support), and the mesh itself, convex, as its hull vertices
(:mod:`tsreg_cli.kinematics.hull_distance`). The gripper's body and fingers are the cell's
``tool_shape``, capsules only. The capsules are the broad phase: their distance is never larger
than the meshes', but near a flat face of a casting it is smaller (~18 mm at the forearm's).
Wherever two
bodies' capsules come within the cell's arm clearance plus :data:`EXACT_MARGIN`, the distance is
measured again exactly: between the two meshes' hulls (GJK), or between a mesh's hull and a
gripper capsule. The arm-arm clearance reported is therefore never larger than the distance
between the meshes and equal to it (to :data:`~tsreg_cli.kinematics.hull_distance.TOLERANCE`)
wherever it is within the margin of the clearance, where the verdict is decided.

Both arms are brought onto one time grid (joints interpolated between their 20 ms samples; an arm
whose program has ended stays where it stopped). The smallest distance between any body of one
arm and any of the other, and between the table and any capsule but the base (which stands on it)
and the fingers (their tips are the TCP, held to the workspace's table clearance), is measured at
every sample and compared with the cell's clearances (the table against the capsules alone).
"""

from collections.abc import Callable
from typing import NamedTuple

import numpy as np

from tsreg_cli.arrays import BoolArray, FloatArray, IntArray, StrArray
from tsreg_cli.fanuc.frames import base_in_world, tool_matrix
from tsreg_cli.kinematics.hull_distance import hull_distance, link_hulls, moved
from tsreg_cli.kinematics.link_envelopes import LINK_CAPSULES
from tsreg_cli.kinematics.links import Capsules, Gripper, arm_capsules, link_frames
from tsreg_cli.models.cell import Arm, Cell
from tsreg_cli.models.report import Clearance, Violation, ViolationKind
from tsreg_cli.simulate.motion import ArmSamples

TABLE_FREE = ("base", "fingers")
"""Capsules the table check leaves out: the base stands on the table (its capsule, round, reaches
below it), the fingertips are the TCP."""

BODIES = (
    *(next(c.name for c in LINK_CAPSULES if c.link == k) for k in range(7)),
    "gripper",
    "fingers",
)
"""The bodies of an arm the arm-arm check measures: base_link, link_1 .. link_6 (by their capsules'
names, each also its mesh's hull), then the gripper's two capsules."""

LINK_BODIES = 7
"""Bodies 0 .. 6 are links with a hull; the rest are capsules only."""

EXACT_MARGIN = 0.025
"""Above the cell's arm clearance, metres: bodies whose capsules come within clearance plus this
are measured exactly (the forearm's capsule reaches ~18 mm beyond its mesh's flat faces)."""


def segment_distance(p0: FloatArray, p1: FloatArray, q0: FloatArray, q1: FloatArray) -> FloatArray:
    """Distances between segments p0-p1 and q0-q1, all (..., 3) broadcast together, metres.

    The closest points of two segments (Ericson, Real-Time Collision Detection, 5.1.9): the
    parameters of the closest points of the two lines, clamped to the segments in turn.
    """
    d1, d2, r = p1 - p0, q1 - q0, p0 - q0
    a = np.einsum("...k,...k", d1, d1)
    e = np.einsum("...k,...k", d2, d2)
    b = np.einsum("...k,...k", d1, d2)
    c = np.einsum("...k,...k", d1, r)
    f = np.einsum("...k,...k", d2, r)
    tiny = 1e-12
    safe_a, safe_e = np.where(a > tiny, a, 1.0), np.where(e > tiny, e, 1.0)
    denom = a * e - b * b
    s = np.where(
        denom > tiny, np.clip((b * f - c * e) / np.where(denom > tiny, denom, 1.0), 0, 1), 0
    )
    t = (b * s + f) / safe_e
    s_low, s_high = np.clip(-c / safe_a, 0.0, 1.0), np.clip((b - c) / safe_a, 0.0, 1.0)
    s = np.where(t < 0.0, s_low, np.where(t > 1.0, s_high, s))
    t = np.clip(t, 0.0, 1.0)
    # a point for the second segment: the first's point nearest it; for the first: the reverse
    s, t = np.where(e > tiny, s, s_low), np.where(e > tiny, t, 0.0)
    t = np.where(a > tiny, t, np.where(e > tiny, np.clip(f / safe_e, 0.0, 1.0), 0.0))
    s = np.where(a > tiny, s, 0.0)
    gap = (p0 + s[..., None] * d1) - (q0 + t[..., None] * d2)
    distance: FloatArray = np.linalg.norm(gap, axis=-1)
    return distance


class Envelope(NamedTuple):
    """One arm on the common time grid: its capsules in world, the (m, 7, 4, 4) world frames of
    base_link and link_1 .. link_6 (the hulls' frames) and its /MN line at each time, with the
    program the line is in."""

    capsules: Capsules
    frames: FloatArray
    lines: IntArray
    programs: StrArray


def _on_grid(samples: ArmSamples, times: FloatArray) -> tuple[FloatArray, IntArray, StrArray]:
    joints = np.column_stack(
        [np.interp(times, samples.times, samples.joints[:, k]) for k in range(6)]
    )
    index = np.clip(np.searchsorted(samples.times, times, side="right") - 1, 0, None)
    return joints, samples.lines[index], samples.programs[index]


def envelope(cell: Cell, arm: Arm, samples: ArmSamples, times: FloatArray) -> Envelope:
    """``arm``'s capsules (in world) at ``times`` (m,) seconds."""
    joints, lines, programs = _on_grid(samples, times)
    shape = cell.tool_shape
    gripper = Gripper(shape.body_radius, shape.finger_length, shape.finger_radius)
    local = arm_capsules(joints, tool_matrix(cell), gripper)
    base = base_in_world(cell.arm(arm))

    world = Capsules(moved(local.start, base), moved(local.end, base), local.radius, local.names)
    frames: FloatArray = base @ link_frames(joints)
    return Envelope(world, frames, lines, programs)


class Gaps(NamedTuple):
    """The smallest gap at each time (m,) metres and which two capsules (m,) it is between."""

    distance: FloatArray
    first: IntArray
    second: IntArray


def arm_gaps(a: Capsules, b: Capsules) -> Gaps:
    """Smallest surface distance between any capsule of ``a`` and any of ``b`` at each time."""
    d = segment_distance(
        a.start[:, :, None], a.end[:, :, None], b.start[:, None, :], b.end[:, None, :]
    )
    d = d - a.radius[None, :, None] - b.radius[None, None, :]
    flat = d.reshape(len(d), -1)
    best = np.argmin(flat, axis=1)
    k = len(b.radius)
    return Gaps(flat[np.arange(len(flat)), best], best // k, best % k)


def body_index(names: tuple[str, ...]) -> IntArray:
    """The body (:data:`BODIES`) each capsule of :func:`~tsreg_cli.kinematics.links.arm_capsules`
    belongs to: its link for the link capsules, then the gripper and the fingers."""
    links = [c.link for c in LINK_CAPSULES]
    if len(names) != len(links) + 2:
        raise ValueError(f"expected {len(links)} link capsules and the gripper's two: {names}")
    return np.array([*links, LINK_BODIES, LINK_BODIES + 1])


def body_gaps(a: Capsules, b: Capsules) -> FloatArray:
    """(m, 9, 9) the smallest capsule surface distance between each body of arm ``a`` and each
    of ``b`` at each of the m times, metres (negative: the capsules overlap)."""
    d = segment_distance(
        a.start[:, :, None], a.end[:, :, None], b.start[:, None, :], b.end[:, None, :]
    )
    d = d - a.radius[None, :, None] - b.radius[None, None, :]
    first, second = body_index(a.names), body_index(b.names)
    out = np.full((len(d), len(BODIES), len(BODIES)), np.inf)
    for i, bi in enumerate(first.tolist()):
        for j, bj in enumerate(second.tolist()):
            out[:, bi, bj] = np.minimum(out[:, bi, bj], d[:, i, j])
    return out


def _relative(first: FloatArray, second: FloatArray) -> FloatArray:
    """(n, 4, 4) rigid poses -> (n, 4, 4) each ``second`` in its ``first``'s frame."""
    out = np.zeros_like(second)
    turn = np.swapaxes(first[:, :3, :3], 1, 2)
    out[:, :3, :3] = turn @ second[:, :3, :3]
    out[:, :3, 3] = np.einsum("nij,nj->ni", turn, second[:, :3, 3] - first[:, :3, 3])
    out[:, 3, 3] = 1.0
    return out


def _capsule_of(env: Envelope, body: int, t: int) -> tuple[FloatArray, float]:
    """The (2, 3) segment ends in world and the radius of a gripper body at sample t."""
    k = int(np.flatnonzero(body_index(env.capsules.names) == body)[0])
    ends = np.stack([env.capsules.start[t, k], env.capsules.end[t, k]])
    return ends, float(env.capsules.radius[k])


def exact_gaps(a: Envelope, b: Envelope, gaps: FloatArray, within: float) -> FloatArray:
    """The (m, 9, 9) body ``gaps`` of :func:`body_gaps`, every one below ``within`` metres
    measured again exactly: between the two links' hulls (GJK, the lower end of its bracket),
    or between a link's hull and a gripper capsule (the hull's distance from the capsule's
    segment less its radius); gripper against gripper stays the capsules'. Where the hulls (or a
    hull and a segment) touch or overlap, the capsules' gap stays if negative (it says how deep),
    else 0.

    Each exact distance is at least the capsules' (they enclose the hulls) and at most the
    meshes' (the hulls are the meshes). Consecutive samples of a pair start GJK from the last.
    """
    hulls = link_hulls()
    out = gaps.copy()
    for i, j in zip(*np.nonzero(np.any(gaps < within, axis=0)), strict=True):
        if i >= LINK_BODIES and j >= LINK_BODIES:
            continue
        samples = np.flatnonzero(gaps[:, i, j] < within)
        world = np.broadcast_to(np.eye(4), (len(samples), 4, 4))  # a gripper: in world
        first = a.frames[samples, i] if i < LINK_BODIES else world
        second = b.frames[samples, j] if j < LINK_BODIES else world
        # measured in a link's frame, the other body moved into it (the smaller hull of two)
        if i < LINK_BODIES and (j >= LINK_BODIES or len(hulls[i]) >= len(hulls[j])):
            fixed, poses, other, other_env = hulls[i], _relative(first, second), j, b
        else:
            fixed, poses, other, other_env = hulls[j], _relative(second, first), i, a
        start = None
        for pose, t in zip(poses, samples.tolist(), strict=True):
            radius = 0.0
            if other < LINK_BODIES:
                points = moved(hulls[other], pose)
            else:  # a gripper capsule's segment, in world: pose is the world in the link's frame
                ends, radius = _capsule_of(other_env, other, t)
                points = moved(ends, pose)
            separation = hull_distance(fixed, points, start)
            start = separation.simplex
            if separation.lower > 0.0:
                out[t, i, j] = separation.lower - radius
            else:  # touching or overlapping: the capsules' overlap says how deep
                out[t, i, j] = min(gaps[t, i, j], 0.0)
    return out


def arm_clearance(a: Envelope, b: Envelope, within: float) -> Gaps:
    """The smallest distance between any body (:data:`BODIES`) of arm ``a`` and any of ``b`` at
    each time, and which two: the capsules' where they are ``within`` metres or farther apart,
    else the exact distance of :func:`exact_gaps`. Never larger than the distance between the
    arms' meshes (and the gripper capsules), and equal to it wherever it is below ``within``."""
    bodies = exact_gaps(a, b, body_gaps(a.capsules, b.capsules), within)
    flat = bodies.reshape(len(bodies), -1)
    best = np.argmin(flat, axis=1)
    return Gaps(flat[np.arange(len(flat)), best], best // len(BODIES), best % len(BODIES))


def table_gaps(a: Capsules, table_z: float) -> Gaps:
    """Smallest height of any checked capsule's surface above the table at each time."""
    checked = np.array([name not in TABLE_FREE for name in a.names])
    low = np.minimum(a.start[:, :, 2], a.end[:, :, 2]) - a.radius[None, :] - table_z
    low = np.where(checked[None, :], low, np.inf)
    best = np.argmin(low, axis=1)
    return Gaps(low[np.arange(len(low)), best], best, best)


def _mm(distance: float) -> str:
    return f"{distance * 1000:.0f} mm"


def _first_per_line(env: Envelope, below: BoolArray) -> list[int]:
    """The first sample below the clearance on each /MN line, in time order."""
    seen: set[tuple[str, int]] = set()
    out = []
    for i in np.flatnonzero(below).tolist():
        site = (str(env.programs[i]), int(env.lines[i]))
        if site not in seen:
            seen.add(site)
            out.append(i)
    return out


class Check(NamedTuple):
    """The smallest clearance found (None: nothing to measure) and the violations."""

    smallest: Clearance | None
    violations: list[Violation]


class Too(NamedTuple):
    """What a check reports of one arm: the kind of violation, a message per sample."""

    kind: ViolationKind
    message: Callable[[int], str]


def _too_close(
    arm: Arm, env: Envelope, below: BoolArray, times: FloatArray, too: Too
) -> list[Violation]:
    """A violation at the first sample below the clearance on each of the arm's /MN lines."""
    return [
        Violation(
            arm=arm,
            program=str(env.programs[k]),
            line=int(env.lines[k]),
            time_s=float(times[k]),
            kind=too.kind,
            message=too.message(k),
        )
        for k in _first_per_line(env, below)
    ]


def check_arms(cell: Cell, envelopes: dict[Arm, Envelope], times: FloatArray) -> Check:
    """The two arms against each other: the smallest gap and every line that comes closer than
    the cell's clearance (reported for both arms, each at its own line)."""
    if len(envelopes) < 2:
        return Check(None, [])
    left, right = envelopes["left"], envelopes["right"]
    limit = cell.clearances.arms
    gaps = arm_clearance(left, right, limit + EXACT_MARGIN)

    def between(k: int) -> str:
        return f"left {BODIES[gaps.first[k]]} and right {BODIES[gaps.second[k]]}"

    def message(k: int) -> str:
        apart = _mm(float(gaps.distance[k]))
        return f"{between(k)} {apart} apart, the cell's clearance is {_mm(limit)}"

    i = int(np.argmin(gaps.distance))
    smallest = Clearance(
        distance=float(gaps.distance[i]), time_s=float(times[i]), between=between(i)
    )
    below = gaps.distance < limit
    found = [
        v
        for arm, env in envelopes.items()
        for v in _too_close(arm, env, below, times, Too("collision", message))
    ]
    return Check(smallest, found)


def check_table(cell: Cell, envelopes: dict[Arm, Envelope], times: FloatArray) -> Check:
    """Each arm's links, wrist and gripper body against the table top."""
    limit, table_z = cell.clearances.table, cell.workspace.table_z
    smallest: Clearance | None = None
    found: list[Violation] = []
    for arm, env in envelopes.items():
        gaps = table_gaps(env.capsules, table_z)
        names = [env.capsules.names[k] for k in gaps.first]
        i = int(np.argmin(gaps.distance))
        if smallest is None or gaps.distance[i] < smallest.distance:
            where = f"{arm} {names[i]}"
            smallest = Clearance(
                distance=float(gaps.distance[i]), time_s=float(times[i]), between=where
            )

        def message(k: int, names: list[str] = names, gaps: Gaps = gaps) -> str:
            height = _mm(float(gaps.distance[k]))
            return f"{names[k]} {height} above the table top, the cell's clearance is {_mm(limit)}"

        too = Too("link_table", message)
        found += _too_close(arm, env, gaps.distance < limit, times, too)
    return Check(smallest, found)


class Collisions(NamedTuple):
    """The smallest arm-arm and link-table clearances of a playback and what came too close."""

    arms: Clearance | None
    table: Clearance | None
    violations: list[Violation]


def collisions(cell: Cell, samples: dict[Arm, ArmSamples], dt: float) -> Collisions:
    """Check both arms every ``dt`` seconds from 0 until the last sample of either."""
    if not samples:
        return Collisions(None, None, [])
    end = max(float(s.times[-1]) for s in samples.values())
    times = np.arange(0.0, end + dt, dt)
    envelopes = {arm: envelope(cell, arm, s, times) for arm, s in samples.items()}
    arms = check_arms(cell, envelopes, times)
    table = check_table(cell, envelopes, times)
    return Collisions(arms.smallest, table.smallest, arms.violations + table.violations)
