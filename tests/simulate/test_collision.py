"""The collision model: segment distances, the arm's capsules, arm-arm and link-table checks."""

import numpy as np
import pytest

from tests.kinematics.chain import chain_frames, chain_tool0
from tests.kinematics.hulls import hulls_at
from tsreg_cli.arrays import FloatArray
from tsreg_cli.fanuc.frames import base_in_world, tool_matrix
from tsreg_cli.kinematics.hull_distance import hull_distance, link_hulls
from tsreg_cli.kinematics.link_envelopes import LINK_CAPSULES
from tsreg_cli.kinematics.links import Gripper, arm_capsules, arm_points
from tsreg_cli.kinematics.lrmate import LIMITS_DEG
from tsreg_cli.models.cell import Arm, Cell
from tsreg_cli.simulate.collision import (
    EXACT_MARGIN,
    Envelope,
    arm_clearance,
    arm_gaps,
    body_gaps,
    body_index,
    collisions,
    envelope,
    segment_distance,
    table_gaps,
)
from tsreg_cli.simulate.motion import ArmSamples

CELL = Cell()
GRIPPER = Gripper(0.035, 0.06, 0.012)


def brute_force(p0: np.ndarray, p1: np.ndarray, q0: np.ndarray, q1: np.ndarray) -> float:
    s = np.linspace(0.0, 1.0, 401)
    a = p0 + s[:, None] * (p1 - p0)
    b = q0 + s[:, None] * (q1 - q0)
    return float(np.min(np.linalg.norm(a[:, None] - b[None], axis=2)))


def test_segment_distance_matches_a_dense_search() -> None:
    rng = np.random.default_rng(41)
    ends = rng.uniform(-1.0, 1.0, size=(60, 4, 3))
    # parallel, crossing, touching and degenerate (point) segments among the random ones
    ends[0, 2:] = ends[0, :2] + [0.0, 0.3, 0.0]
    ends[1, 3] = ends[1, 2]
    ends[2, 1] = ends[2, 0]
    ends[3, 2] = ends[3, 0]
    got = segment_distance(ends[:, 0], ends[:, 1], ends[:, 2], ends[:, 3])
    expected = [brute_force(*e) for e in ends]
    np.testing.assert_allclose(got, expected, atol=5e-3)  # the search samples every 8.5 mm or less
    assert got[3] == pytest.approx(0.0, abs=1e-12)
    assert np.all(got <= np.array(expected) + 1e-12)  # the exact distance never exceeds a sample


def test_arm_points_follow_the_chain_of_the_facts_table() -> None:
    rng = np.random.default_rng(5)
    q = rng.uniform([-170, -100, -70, -190, -125, -360], [170, 145, 213, 190, 125, 360], (30, 6))
    points = arm_points(q)
    for k in range(len(q)):
        frames = chain_frames(q[k])
        np.testing.assert_allclose(points[k, 0], frames[1][:3, 3], atol=1e-12)  # J2 axis
        np.testing.assert_allclose(points[k, 1], frames[2][:3, 3], atol=1e-12)  # J3 axis
        np.testing.assert_allclose(points[k, 2], frames[4][:3, 3], atol=1e-12)  # J5: wrist
        np.testing.assert_allclose(points[k, 3], chain_tool0(q[k])[:3, 3], atol=1e-12)


def test_the_gripper_capsules_end_at_the_tcp() -> None:
    q = np.array([[10.0, 20.0, 5.0, 30.0, -70.0, 40.0]])
    tool = tool_matrix(CELL)
    caps = arm_capsules(q, tool, GRIPPER)
    links = ("base", "turret", "upper arm", "upper arm", "elbow", "forearm", "wrist", "flange")
    assert caps.names == (*links, "gripper", "fingers")
    tcp = (chain_tool0(q[0]) @ tool)[:3, 3]
    np.testing.assert_allclose(caps.end[0, -1], tcp, atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(caps.end[0, -1] - caps.start[0, -1]), 0.06)
    np.testing.assert_allclose(caps.start[0, -2], chain_tool0(q[0])[:3, 3], atol=1e-12)


def test_gaps_are_surface_distances() -> None:
    two = arm_capsules(np.zeros((1, 6)), tool_matrix(CELL), GRIPPER)
    shift = np.array([0.0, 1.0, 0.0])
    moved = two._replace(start=two.start + shift, end=two.end + shift)
    gaps = arm_gaps(two, moved)
    # the two bases, the widest capsules, are the nearest pair: 1 m apart axis to axis
    base, turret = LINK_CAPSULES[0], LINK_CAPSULES[1]
    assert gaps.distance[0] == pytest.approx(1.0 - 2 * base.radius, abs=1e-4)  # nearly upright
    assert (two.names[gaps.first[0]], two.names[gaps.second[0]]) == ("base", "base")
    table = table_gaps(two, 0.0)
    # at the zero pose the J1 turret (link_1, 0.330 m up, not turned) hangs lowest over the base
    assert two.names[table.first[0]] == "turret"
    lowest = 0.330 + min(turret.start[2], turret.end[2]) - turret.radius
    assert table.distance[0] == pytest.approx(lowest)


def _still(q: list[float], seconds: float, program: str) -> ArmSamples:
    joints = np.array([q, q], dtype=float)
    programs = np.array([program, "GRIP"])  # the second sample: line 5 of a called program
    return ArmSamples(
        np.array([0.0, seconds]), np.zeros((2, 3)), joints, np.array([0, 5]), programs
    )


def test_two_arms_reaching_into_each_other_are_reported_for_both() -> None:
    # the left arm (base y = +0.42) and the right (y = -0.42) both swing to the middle
    samples: dict[Arm, ArmSamples] = {
        "left": _still([-60.0, 40.0, 10.0, 0.0, -60.0, 0.0], 1.0, "TSREG_L"),
        "right": _still([60.0, 40.0, 10.0, 0.0, -60.0, 0.0], 1.0, "TSREG_R"),
    }
    found = collisions(CELL, samples, 0.02)
    assert found.arms is not None and found.arms.distance < 0.0
    hits = {(v.arm, v.program, v.line) for v in found.violations if v.kind == "collision"}
    assert hits == {
        ("left", "TSREG_L", 0),
        ("right", "TSREG_R", 0),
        ("left", "GRIP", 5),
        ("right", "GRIP", 5),
    }
    apart: dict[Arm, ArmSamples] = {
        "left": _still([40.0, 0.0, 0.0, 0.0, -90.0, 0.0], 1.0, "TSREG_L"),
        "right": _still([-40.0, 0.0, 0.0, 0.0, -90.0, 0.0], 1.0, "TSREG_R"),
    }
    clear = collisions(CELL, apart, 0.02)
    assert clear.arms is not None and clear.arms.distance > CELL.clearances.arms
    assert not clear.violations


def test_a_wrist_below_the_table_is_found_though_the_tcp_is_above() -> None:
    # upper arm leaning 100 deg forward, forearm 60 deg down, the gripper turned 60 deg up: the
    # wrist centre is 92 mm below the table top, the TCP 133 mm above it
    q = [0.0, 100.0, 40.0, 0.0, 120.0, 0.0]
    samples: dict[Arm, ArmSamples] = {"right": _still(q, 0.5, "TSREG_R")}
    found = collisions(CELL, samples, 0.02)
    assert found.table is not None and found.table.distance < 0.0
    tcp = arm_capsules(np.array([q]), tool_matrix(CELL), GRIPPER).end[0, -1]
    assert tcp[2] > 0.0
    assert {v.kind for v in found.violations} == {"link_table"}


def _facing(rng: np.random.Generator, n: int) -> tuple[FloatArray, FloatArray]:
    """(n, 6) joints of the left and right arm, J1 turned towards the other arm, J2 and J3 about
    reaching forward: the links come close, often within the clearance."""
    low, high = LIMITS_DEG[:, 0], LIMITS_DEG[:, 1]
    left, right = rng.uniform(low, high, (n, 6)), rng.uniform(low, high, (n, 6))
    left[:, 0], right[:, 0] = rng.uniform(-120.0, -10.0, n), rng.uniform(10.0, 120.0, n)
    left[:, 1:3] = rng.uniform([-30, -30], [100, 120], (n, 2))
    right[:, 1:3] = rng.uniform([-30, -30], [100, 120], (n, 2))
    return left, right


def _true_gap(envs: list[Envelope], joints: list[FloatArray], t: int, far: float) -> float:
    """The distance of the two arms at sample t, independently: every body pair whose capsules are
    nearer than ``far`` (the rest are farther by the capsules, which enclose the meshes), the
    links as their hulls moved by the tabulated chain, the gripper as its capsules."""
    bases = [base_in_world(CELL.left), base_in_world(CELL.right)]
    hulls = [hulls_at(link_hulls(), joints[k][t], bases[k]) for k in range(2)]
    capsule = body_gaps(envs[0].capsules, envs[1].capsules)[t]
    segments = []
    for env in envs:
        owner = body_index(env.capsules.names)
        segments.append(
            {
                b: (env.capsules.start[t, owner == b][0], env.capsules.end[t, owner == b][0])
                for b in (7, 8)
            }
        )
    radius = {7: CELL.tool_shape.body_radius, 8: CELL.tool_shape.finger_radius}
    best = far
    for i, j in zip(*np.nonzero(capsule < far), strict=True):
        if i < 7 and j < 7:
            d = max(hull_distance(hulls[0][i], hulls[1][j]).upper, 0.0)
        elif i < 7:
            d = hull_distance(hulls[0][i], np.array(segments[1][j])).upper - radius[j]
        elif j < 7:
            d = hull_distance(np.array(segments[0][i]), hulls[1][j]).upper - radius[i]
        else:
            d = float(capsule[i, j])
        best = min(best, d)
    return best


def test_the_arm_clearance_is_the_meshes_distance_where_it_is_near_the_limit() -> None:
    rng = np.random.default_rng(2026)
    left, right = _facing(rng, 60)
    times = np.arange(len(left), dtype=float)

    def env(arm: Arm, q: FloatArray) -> Envelope:
        lines, programs = np.zeros(len(q), dtype=int), np.array(["P"] * len(q))
        return envelope(
            CELL, arm, ArmSamples(times, np.zeros((len(q), 3)), q, lines, programs), times
        )

    envs = [env("left", left), env("right", right)]
    within = CELL.clearances.arms + EXACT_MARGIN
    gaps = arm_clearance(envs[0], envs[1], within)
    capsules = body_gaps(envs[0].capsules, envs[1].capsules).reshape(len(times), -1).min(axis=1)
    near = refined = 0
    for t in range(len(times)):
        truth = _true_gap(envs, [left, right], t, far=0.2)
        if truth >= 0.2:
            assert gaps.distance[t] == capsules[t]  # far: the capsules' distance stands
            continue
        assert gaps.distance[t] <= max(truth, 0.0) + 1e-9  # never larger than the meshes'
        if gaps.distance[t] < within and truth > 0.0:
            assert gaps.distance[t] == pytest.approx(truth, abs=1e-9)  # equal where it decides
            near += 1
            refined += truth - capsules[t] > 0.005
        if gaps.distance[t] >= within:
            assert gaps.distance[t] == capsules[t]
    assert near >= 5 and refined >= 2  # the draw comes near, and the meshes are farther there
