"""Where a tangent-space target lies: its anchor node, where that goes, and the integration.

The target's angles are ``C @ train_after_angles``, integrated from an anchor node of the test
state with the test state's own segment lengths and heights, so the target is exactly as long as
the test object. Where the states need height (3-D tangent space, ``spatial_target``) the
yaws and pitches are integrated with the test's 3-D segment lengths instead.
"""

from typing import Literal

import numpy as np

from tsreg_cli.arrays import FloatArray
from tsreg_cli.errors import WarpError
from tsreg_cli.models.nodes import Arm, NodeSet
from tsreg_cli.tangent.curve import integrate, to_tangent
from tsreg_cli.tangent.spatial import integrate_spatial, to_spatial

AnchorRule = Literal["auto", "pinned", "far-end", "least-travel"] | int
"""Integration anchor: ``pinned`` = the first pinned node (an error when none is); ``far-end`` =
the end of the curve farther (in node index) from the grasp nodes; ``least-travel`` = the grasp
node whose training node moves least in the step (the arm that holds while the other pulls);
``auto`` = pinned when a node is pinned, else least-travel when several arms grasp, else far-end;
an int = that node. A pinned anchor stays where it is; any other anchor moves as its training
node moved in the step (its argmax correspondence)."""


def choose_anchor(
    rule: AnchorRule, state: NodeSet, grasp: dict[Arm, tuple[int, int]], travel: FloatArray
) -> int:
    """The node a tangent target is integrated from (see :data:`AnchorRule`).

    grasp : each arm's (training node, test node); travel : (M,) metres each training node moves
    in the step.
    """
    n = len(state.nodes)
    if isinstance(rule, int):
        if not 0 <= rule < n:
            raise WarpError(f"anchor node {rule} out of range for {n} nodes")
        return rule
    if rule in ("auto", "pinned") and state.pinned:
        return state.pinned[0]
    if rule == "pinned":
        raise WarpError("anchor 'pinned' asked for, but the test state has no pinned nodes")
    if rule == "least-travel" or (rule == "auto" and len(grasp) > 1):
        if not grasp:
            raise WarpError("anchor 'least-travel' asked for, but no arm grasps in this step")
        return min(grasp.values(), key=lambda mn: (travel[mn[0]], mn[1]))[1]
    test_nodes = [t for _, t in grasp.values()]
    if not test_nodes:
        return 0
    return 0 if min(test_nodes) >= n - 1 - max(test_nodes) else n - 1


def tangent_target(
    test_before: FloatArray,
    correspondence: FloatArray,
    train_after: FloatArray,
    anchor: int,
    anchor_xy: FloatArray,
) -> FloatArray:
    """Target nodes (N, 3), metres: angles C @ theta_train_after integrated from ``anchor``.

    test_before : (N, 3) test state; correspondence : (N, M); train_after : (M, 3);
    anchor_xy : (2,) where the anchor node goes, metres.
    """
    test = to_tangent(test_before)
    after_angles = to_tangent(train_after).angles  # (M,)
    angles = correspondence @ after_angles  # (N,)
    return integrate(angles, test.segment_lengths, test.heights, anchor, anchor_xy)


def anchor_position(
    state: NodeSet,
    anchor: int,
    correspondence: FloatArray,
    train_before: FloatArray,
    train_after: FloatArray,
    dims: int = 2,
) -> FloatArray:
    """(dims,) metres: a pinned anchor stays; any other moves as its training node moved (in
    the table plane, or with ``dims`` 3 in height too, for the 3-D target)."""
    here = np.asarray(state.nodes[anchor][:dims], dtype=np.float64)
    if anchor in state.pinned:
        return here
    m = int(np.argmax(correspondence[anchor]))
    shift: FloatArray = train_after[m, :dims] - train_before[m, :dims]
    return here + shift


def spatial_target(
    test_before: FloatArray,
    correspondence: FloatArray,
    train_after: FloatArray,
    anchor: int,
    anchor_at: FloatArray,
) -> FloatArray:
    """Target nodes (N, 3), metres, in 3-D tangent space: yaws and pitches C @ those of the
    training after-state, integrated from ``anchor`` (placed at ``anchor_at`` (3,)) with the test
    state's 3-D segment lengths.

    The target is exactly as long as the test object and takes the training's height profile (a
    layer laid on another, a lifted end, a rope over a box). As in the planar space the angles
    are the after-state's own, not its change: a test object lying turned against the training
    is brought to the training's heading (turn the demonstration onto it first, ``prealign``,
    where its own heading is to be kept).
    """
    after, test = to_spatial(train_after), to_spatial(test_before)
    yaw, pitch = correspondence @ after.yaw, correspondence @ after.pitch
    return integrate_spatial(yaw, pitch, test.segment_lengths, anchor, anchor_at)
