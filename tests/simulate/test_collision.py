"""The collision model: segment distances, the arm's capsules, arm-arm and link-table checks."""

import numpy as np
import pytest

from tests.kinematics.chain import chain_frames, chain_tool0
from tsreg_cli.fanuc.frames import tool_matrix
from tsreg_cli.kinematics.link_envelopes import LINK_CAPSULES
from tsreg_cli.kinematics.links import Gripper, arm_capsules, arm_points
from tsreg_cli.models.cell import Arm, Cell
from tsreg_cli.simulate.collision import arm_gaps, collisions, segment_distance, table_gaps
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
