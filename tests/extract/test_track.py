"""The tracker's step: still frames skipped, moved rope followed, grasps carry the held node."""

import numpy as np
import pytest

from tsreg_cli.arrays import FloatArray
from tsreg_cli.extract.arms import Arms, ArmState, Pose, Quaternion
from tsreg_cli.extract.track import Grasp, Tracker, inextensible, restart_tracker, track_frame
from tsreg_cli.models.extract_config import Tracking
from tsreg_cli.polyline import arc_length, resample

CFG = Tracking()
DOWN = Quaternion(1.0, 0.0, 0.0, 0.0)


def _rope(bend: FloatArray | None = None) -> FloatArray:
    """50 nodes of a 0.5 m straight rope along y at x = 0.55, optionally bent by (50, 3)."""
    nodes = np.column_stack([np.full(50, 0.55), np.linspace(-0.25, 0.25, 50), np.full(50, 0.005)])
    return nodes if bend is None else nodes + bend


def _seen(
    nodes: FloatArray, seed: int, hide_xy: FloatArray | None = None, hide_m: float = 0.0
) -> FloatArray:
    """The points a camera would give (6 mm voxels, 1 mm noise), less those within ``hide_m``
    of ``hide_xy``.
    """
    dense = resample(nodes, 90)
    dense = dense + np.random.default_rng(seed).normal(0.0, 0.001, dense.shape)
    if hide_xy is not None:
        dense = dense[np.linalg.norm(dense[:, :2] - hide_xy, axis=1) > hide_m]
    return dense


def _off_rope(nodes: FloatArray, rope: FloatArray) -> FloatArray:
    """Each node's distance (n,) to the polyline ``rope``, metres."""
    from scipy.spatial import cKDTree

    return np.asarray(cKDTree(resample(rope, 2000)).query(nodes)[0])


def _right(x: float, y: float, closed: bool) -> Arms:
    return Arms(right=ArmState(Pose((x, y, 0.01), DOWN), closed))


def test_a_still_frame_is_not_registered() -> None:
    nodes = _rope()
    points = _seen(nodes, seed=1)
    first = track_frame(Tracker(nodes), points, Arms(), CFG)
    assert first.registered == 1 and first.last_points is points
    again = track_frame(first, _seen(nodes, seed=1), Arms(), CFG)
    assert again.nodes is first.nodes and again.registered == 1


def test_a_moved_rope_is_followed_and_the_state_is_not_changed() -> None:
    nodes = _rope()
    tracker = Tracker(nodes.copy())
    moved = nodes + np.array([0.012, 0.0, 0.0])
    after = track_frame(tracker, _seen(moved, seed=2), Arms(), CFG)
    assert np.max(_off_rope(after.nodes, moved)) < 0.002
    assert after.registered == 1
    np.testing.assert_array_equal(tracker.nodes, nodes)  # the old state is left as it was


def test_a_closed_gripper_carries_the_node_it_holds() -> None:
    nodes = _rope()
    grasped = track_frame(Tracker(nodes), _seen(nodes, seed=3), _right(0.551, 0.0, True), CFG)
    assert [(g.arm, g.node) for g in grasped.held] == [("right", 24)]  # node 24: y = -0.005
    # The gripper drags the held node 6 cm in +x, the rope following less the farther it is; the
    # gripper and the lifted rope hide 16 cm of it from the camera.
    s = np.abs(nodes[:, 1] - nodes[24, 1])
    bent = _rope(np.column_stack([0.06 * np.exp(-0.5 * (s / 0.08) ** 2), np.zeros((50, 2))]))
    tcp = nodes[24, :2] + np.array([0.06, 0.0])
    seen = _seen(bent, seed=4, hide_xy=tcp, hide_m=0.08)
    carried = track_frame(grasped, seen, _right(tcp[0], tcp[1], closed=True), CFG)
    assert np.linalg.norm(carried.nodes[24, :2] - tcp) < 0.003
    assert np.max(_off_rope(carried.nodes, bent)) < 0.003
    # CPD alone bridges the hidden part straight.
    blind = track_frame(Tracker(nodes), seen, Arms(), CFG)
    assert np.max(_off_rope(blind.nodes, bent)) > 0.008


def test_an_opened_gripper_lets_go_and_restart_keeps_holding() -> None:
    nodes = _rope()
    held = Tracker(nodes, (Grasp("right", 24, nodes[24, :2]),), _seen(nodes, seed=5), 3)
    assert track_frame(held, _seen(nodes, seed=6), _right(0.55, 0.0, False), CFG).held == ()
    again = restart_tracker(held, nodes + 0.001)
    assert again.held == held.held and again.last_points is None and again.registered == 3
    fresh = restart_tracker(None, nodes)
    assert fresh.held == () and fresh.last_points is None and fresh.registered == 0
    assert fresh.spacing == pytest.approx(0.5 / 49)


def test_tracked_nodes_do_not_stretch() -> None:
    nodes = _rope()
    t = np.linspace(0.0, 1.0, 50)
    pulled = nodes + np.column_stack([0.05 * np.sin(np.pi * t), np.zeros(50), np.zeros(50)])
    pulled[:, 1] *= 1.06  # CPD bowed the rope 5 cm sideways and stretched it 6 %
    before = arc_length(pulled) / arc_length(nodes) - 1.0
    kept = inextensible(pulled, 0.5 / 49)
    after = arc_length(kept) / arc_length(nodes) - 1.0
    assert before > 0.07 and 0.0 < after < 0.8 * before  # a frame takes a share out ...
    assert np.max(np.linalg.norm(kept - pulled, axis=1)) < 0.01  # ... and keeps the bow
    again = pulled
    for _ in range(20):  # frame after frame, the rest goes
        again = inextensible(again, 0.5 / 49)
    assert arc_length(again) / arc_length(nodes) - 1.0 < 0.25 * before
    np.testing.assert_allclose(inextensible(nodes, 0.5 / 49), nodes, atol=1e-12)
