"""The tracker: following the nodes through the frames between two states with non-rigid CPD.

Its state is small and immutable (:class:`Tracker`); :func:`track_frame` turns it and one frame's
points and arms into the next. A closed gripper near a node holds it: the gripper's motion
predicts the nodes before CPD corrects them, and the held rope the gripper hides is stood in
for. A frame in which nothing holds the object and nothing moved is not registered again.
"""

from typing import NamedTuple

import numpy as np

from tsreg_cli.arrays import FloatArray
from tsreg_cli.extract.arms import ARMS, Arms
from tsreg_cli.models.extract_config import Tracking
from tsreg_cli.polyline import cumulative_length

_MIN_POINTS = 10


class Grasp(NamedTuple):
    arm: str
    node: int  # index of the held node
    tcp_xy: FloatArray  # (2,) the gripper's world x, y when last seen, metres


class Tracker(NamedTuple):
    nodes: FloatArray  # (n, 3) tracked nodes, world, metres
    held: tuple[Grasp, ...] = ()
    last_points: FloatArray | None = None  # (K, 3) the points last registered
    registered: int = 0  # frames registered so far
    spacing: float = 0.0  # m between nodes: the rope does not stretch


def restart_tracker(tracker: Tracker | None, nodes: FloatArray) -> Tracker:
    """Track on from a state's nodes (n, 3); grasps carry over, the still-frame test restarts."""
    spacing = float(np.mean(np.linalg.norm(np.diff(nodes, axis=0), axis=1)))
    if tracker is None:
        return Tracker(nodes, spacing=spacing)
    return Tracker(nodes, tracker.held, None, tracker.registered, spacing)


def track_frame(tracker: Tracker, points: FloatArray, arms: Arms, cfg: Tracking) -> Tracker:
    """The tracker after one frame: its object points (K, 3) and the arms at that time."""
    nodes, held, hidden = _predict(tracker, arms, cfg)
    if not held and _unmoved(points, tracker.last_points, cfg.still_m):
        return tracker._replace(held=held)  # CPD would not move the nodes
    seen = np.vstack([points, *hidden]) if hidden else points
    moved = inextensible(register_frame(nodes, seen, cfg), tracker.spacing)
    return Tracker(moved, held, points, tracker.registered + 1, tracker.spacing)


def inextensible(nodes: FloatArray, spacing: float, rounds: int = 20) -> FloatArray:
    """Nodes (n, 3) pulled towards lying ``spacing`` apart: ``rounds`` rounds of constraint
    projection (each segment's two nodes moved equally, even then odd segments). CPD alone
    lets a tracked rope stretch where it follows points of two strands; a few rounds per frame
    take most of a frame's stretch out and leave the shape, over the frames the rest."""
    if spacing <= 0.0:
        return nodes
    out = nodes.copy()
    for _ in range(rounds):
        for start in (0, 1):
            a, b = out[start:-1:2], out[start + 1 :: 2]
            count = min(len(a), len(b))
            d = b[:count] - a[:count]
            length = np.maximum(np.linalg.norm(d, axis=1, keepdims=True), 1e-12)
            fix = 0.5 * (length - spacing) * d / length
            out[start : start + 2 * count : 2] += fix
            out[start + 1 : start + 2 * count + 1 : 2] -= fix
    return out


def _predict(
    tracker: Tracker, arms: Arms, cfg: Tracking
) -> tuple[FloatArray, tuple[Grasp, ...], list[FloatArray]]:
    """Nodes moved with the holding grippers, the grasps now, stand-ins for the hidden rope."""
    nodes, held, hidden = tracker.nodes, [], []
    for arm in ARMS:
        state = arms.of(arm)
        if not state.closed or state.pose is None:
            continue
        tcp = np.array(state.pose.position[:2])
        grasp = next((g for g in tracker.held if g.arm == arm), None)
        if grasp is not None:
            nodes = follow_gripper(nodes, grasp.node, tcp - grasp.tcp_xy, cfg.spread_m)
            held.append(Grasp(arm, grasp.node, tcp))
            hidden.append(under_gripper(nodes, tcp, cfg.grasp_radius_m))
            continue
        gap = np.linalg.norm(nodes[:, :2] - tcp, axis=1)
        if gap.min() < cfg.grasp_radius_m:
            held.append(Grasp(arm, int(np.argmin(gap)), tcp))
    return nodes, tuple(held), hidden


def _unmoved(points: FloatArray, before: FloatArray | None, still: float) -> bool:
    """True when nine in ten of the points lie within ``still`` metres of the earlier ones."""
    from scipy.spatial import cKDTree

    if before is None or len(points) == 0 or len(before) == 0:
        return False
    gap, _ = cKDTree(before).query(points)
    return bool(np.percentile(gap, 90) < still)


def follow_gripper(nodes: FloatArray, held: int, shift_xy: FloatArray, spread: float) -> FloatArray:
    """Predict the nodes of the next frame from the gripper that holds node ``held``.

    Nodes move with the gripper's shift (2,) in the table plane, less the farther they are along
    the rope from the held node (Gaussian in arc length, ``spread`` metres); CPD then corrects.
    """
    s = cumulative_length(nodes)
    weight = np.exp(-0.5 * ((s - s[held]) / spread) ** 2)
    moved = nodes.copy()
    moved[:, :2] += weight[:, None] * shift_xy
    return moved


def under_gripper(nodes: FloatArray, tcp_xy: FloatArray, radius: float) -> FloatArray:
    """Stand-in observations for the rope the holding gripper hides from the camera.

    The predicted nodes within ``radius`` of the gripper (x, y), three times each: CPD keeps the
    held part with the gripper instead of pulling it onto the nearest rope it can see.
    """
    near = nodes[np.linalg.norm(nodes[:, :2] - tcp_xy, axis=1) < radius]
    return np.repeat(near, 3, axis=0)


def register_frame(nodes: FloatArray, points: FloatArray, cfg: Tracking) -> FloatArray:
    """Nodes (n, 3) moved onto this frame's object points (K, 3); unchanged if too few are seen."""
    from tsreg_cli.cpd import EmOptions, NonRigidOptions, register_nonrigid

    if len(points) < _MIN_POINTS:
        return nodes
    result = register_nonrigid(
        points,
        nodes,
        options=EmOptions(
            w=cfg.w, max_iter=cfg.max_iter, tol=cfg.tol, normalize=True, keep_posterior=False,
            sigma2_init=cfg.sigma_init_m**2,
        ),
        nonrigid=NonRigidOptions(lam=cfg.lam, beta=cfg.beta),
    )  # fmt: skip
    moved: FloatArray = result.transformed
    return moved
