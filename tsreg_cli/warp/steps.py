"""Warping a demonstration onto a test object (section IV): target shapes and key frames.

Tangent space: the test target's angles are ``C @ train_after_angles`` integrated from an anchor
node of the test state with the test state's own segment lengths and heights, so the target is
exactly as long as the test object; where a state is layered or leaves the table plane
(``params.tangent``), yaws and pitches are integrated with the 3-D segment lengths instead and the
target takes the training's heights. A gripper grasps at its grasp node on the test state and
places at the same node on the target; its other key frames keep their offsets from those two,
turned by the change of the rope angle at the node.

Cartesian space (the baseline): the fitted CPD map f moves the training after-state and every
key-frame position, T' = f(T); the target is f(training after-state) resampled at the test's
node count (material points evenly along the training's nodes).

Test and training may have different node counts. A test state numbered from the other end
(``reversed``, found by the registration, or fixed by the pinned nodes when both states mark
some) is warped numbered from the training's end and given back in its own order.

A gripper never holds a pinned node: its training node is the nearest node to its grasp key
frame that is not pinned, its test node the one of the test nodes not pinned that corresponds
to that training node most (the paper's argmax, over the nodes a gripper can take).

With ``params.prealign`` the whole training step is first turned and shifted in the table plane
onto the test state.
"""

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from tsreg_cli.arrays import FloatArray, nodes_array
from tsreg_cli.errors import RegistrationError, WarpError
from tsreg_cli.models.nodes import Arm, Demonstration, KeyFrame, NodeSet, Step
from tsreg_cli.models.registration import RegistrationParams, Space
from tsreg_cli.models.warp import RigidAlignment, Warp, WarpStep
from tsreg_cli.registration.pair import PairRegistration, Pins, read_pair, register_aligned
from tsreg_cli.registration.prealign import IDENTITY, PlanarRigid, planar_alignment
from tsreg_cli.registration.register import RegistrationOutcome, cartesian_map, state_digests
from tsreg_cli.registration.spatial import uses_height
from tsreg_cli.warp.keyframes import (
    ArmMotion,
    arm_motions,
    cartesian_keyframes,
    moved_step,
    tangent_keyframes,
)
from tsreg_cli.warp.target import (
    AnchorRule,
    anchor_position,
    choose_anchor,
    spatial_target,
    tangent_target,
)


def _free(count: int, pinned: Sequence[int]) -> FloatArray:
    """(count,) bool: the nodes that are not pinned."""
    free: FloatArray = np.ones(count, dtype=bool)
    free[list(pinned)] = False
    return free


def nearest_node(nodes: FloatArray, point: FloatArray, pinned: Sequence[int] = ()) -> int:
    """Index of the node (of (n, 3) nodes) nearest to ``point`` (3,), of those not ``pinned``
    (an error when every node is)."""
    free = _free(len(nodes), pinned)
    if not free.any():
        raise WarpError(f"every one of the {len(nodes)} nodes is pinned: no node to grasp")
    distance = np.where(free, np.linalg.norm(nodes - point, axis=1), np.inf)
    return int(np.argmin(distance))


def test_grasp_node(correspondence: FloatArray, train_node: int, pinned: Sequence[int] = ()) -> int:
    """n = argmax of C[n, m] for the training grasp node m, over the test nodes not ``pinned``
    (a pinned node is held by the scene, not a gripper); an error when none of those corresponds
    to m at all."""
    column = correspondence[:, train_node]
    weights = np.where(_free(len(column), pinned), column, -np.inf)
    n = int(np.argmax(weights))
    if not weights[n] > 0.0:
        raise WarpError(
            f"no test node that is not pinned (pinned: {sorted(pinned)}) corresponds to "
            f"training node {train_node}: no node to grasp"
        )
    return n


class StepWarp(NamedTuple):
    step: WarpStep
    registration: RegistrationOutcome
    pair: PairRegistration


class _Shape(NamedTuple):
    """What a space makes of a step, in the test state's given node order."""

    target: FloatArray  # (N, 3)
    grasp: dict[Arm, tuple[int, int]]  # arm -> (training node, test node)
    anchor: int
    keyframes: list[KeyFrame]


def flipped(state: NodeSet) -> NodeSet:
    """The same state numbered from the other end."""
    n = len(state.nodes)
    return state.model_copy(
        update={"nodes": state.nodes[::-1], "pinned": [n - 1 - p for p in state.pinned]}
    )


def _grasps(
    step: Step, motions: Sequence[ArmMotion], c: FloatArray, test_pinned: Sequence[int], where: str
) -> dict[Arm, tuple[int, int]]:
    """Each arm's (training node, test node), neither of them pinned."""
    train_before = nodes_array(step.before)
    grasp: dict[Arm, tuple[int, int]] = {}
    for motion in motions:
        frame = step.keyframes[motion.frames[motion.grasp]]
        try:
            m = nearest_node(train_before, np.asarray(frame.position), step.before.pinned)
            grasp[motion.arm] = (m, test_grasp_node(c, m, test_pinned))
        except WarpError as err:
            raise WarpError(f"{where}: the {motion.arm} arm's grasp: {err}") from None
    return grasp


def _tangent_shape(
    step: Step,
    motions: Sequence[ArmMotion],
    test_before: NodeSet,
    pair: PairRegistration,
    anchor_rule: AnchorRule,
    params: RegistrationParams,
    where: str,
) -> _Shape:
    """Target, grasps, anchor and key frames in tangent space; a reversed test is worked on
    numbered from the training's end and the indices are given back in its own order."""
    n = len(test_before.nodes)
    c = pair.outcome.correspondence
    view, rule = test_before, anchor_rule
    if pair.reversed:
        view, c = flipped(test_before), c[::-1]
        rule = n - 1 - anchor_rule if isinstance(anchor_rule, int) else anchor_rule
    train_before, train_after = nodes_array(step.before), nodes_array(step.after)
    test = nodes_array(view)
    grasp = _grasps(step, motions, c, view.pinned, where)
    travel = np.linalg.norm(train_after - train_before, axis=1)
    anchor = choose_anchor(rule, view, grasp, travel)
    if uses_height(params, train_before, train_after, test):
        at = anchor_position(view, anchor, c, train_before, train_after, dims=3)
        target = spatial_target(test, c, train_after, anchor, at)
    else:
        at = anchor_position(view, anchor, c, train_before, train_after)
        target = tangent_target(test, c, train_after, anchor, at)
    keyframes = tangent_keyframes(step, motions, grasp, test, target)
    if not pair.reversed:
        return _Shape(target, grasp, anchor, keyframes)
    back = {arm: (m, n - 1 - t) for arm, (m, t) in grasp.items()}
    return _Shape(target[::-1].copy(), back, n - 1 - anchor, keyframes)


def cartesian_target(moved_after: FloatArray, test_nodes: int, reverse: bool) -> FloatArray:
    """(N, 3): f(training after-state) (M, 3) resampled at N evenly spaced material points
    (node i at fraction i / (N - 1) of the training's nodes, from its far end when the test runs
    ``reverse``), so the target has the test's node count and order and is f(after) itself when
    N = M. Fractions of the node index, not of arc length: a step after the first starts from
    the previous target, whose nodes f spaced unevenly but which are still the same material
    points."""
    m = moved_after.shape[0]
    s = np.linspace(0.0, 1.0, m)
    t = np.linspace(0.0, 1.0, test_nodes)
    at = 1.0 - t if reverse else t
    return np.column_stack([np.interp(at, s, moved_after[:, d]) for d in range(3)])


def _cartesian_shape(
    step: Step,
    motions: Sequence[ArmMotion],
    test_before: NodeSet,
    pair: PairRegistration,
    params: RegistrationParams,
    where: str,
) -> _Shape:
    train_after = nodes_array(step.after)
    c = pair.outcome.correspondence
    f = cartesian_map(params, pair.outcome.field)
    target = cartesian_target(f(train_after), len(test_before.nodes), pair.reversed)
    grasp = _grasps(step, motions, c, test_before.pinned, where)
    return _Shape(target, grasp, 0, cartesian_keyframes(step, f))


def _alignment_record(alignment: PlanarRigid) -> RigidAlignment:
    x, y = (float(v) for v in alignment.translation)
    return RigidAlignment(rotation_deg=float(np.degrees(alignment.angle)), translation=(x, y))


class _Reuse(NamedTuple):
    registration: RegistrationOutcome | None  # a registration read from a file, or None
    reverse: bool | None  # the test's node order when already known (later steps), else None


def _pair(
    space: Space,
    step: Step,
    state: NodeSet,
    params: RegistrationParams,
    reuse: _Reuse,
    where: str,
) -> tuple[Step, PairRegistration]:
    """The step as registered (pre-aligned when asked) and its registration onto ``state``."""
    test = nodes_array(state)
    original = nodes_array(step.before)
    alignment = planar_alignment(original, test) if params.prealign else IDENTITY
    aligned = moved_step(step, alignment) if params.prealign else step
    train_before = nodes_array(aligned.before)
    pins = Pins(step.before.pinned, state.pinned)
    registration = reuse.registration
    if registration is None:
        pair = register_aligned(space, train_before, test, params, reverse=reuse.reverse, pins=pins)
        outcome = pair.outcome._replace(states=state_digests(original, test))
        return aligned, pair._replace(alignment=alignment, outcome=outcome)
    expected = (test.shape[0], train_before.shape[0])
    if registration.matches.shape != expected:
        raise WarpError(
            f"{where}: the registration's correspondence is {registration.matches.shape}, "
            f"the states need {expected} (test nodes x training nodes)"
        )
    try:
        pair = read_pair(registration, train_before, test, params, alignment, pins=pins)
    except RegistrationError as err:
        raise WarpError(f"{where}: {err}") from None
    return aligned, pair


def warp_step(
    space: Space,
    step: Step,
    test_before: NodeSet,
    *,
    params: RegistrationParams,
    anchor_rule: AnchorRule,
    where: str,
    registration: RegistrationOutcome | None = None,
    reverse: bool | None = None,
) -> StepWarp:
    """Warp one demonstration step onto the test state ``test_before`` (any node count).

    reverse : the test's node order against the training's when it is already known (None:
    the registration chooses, as ``params.orientation`` says).
    """
    motions = arm_motions(step, where)
    reuse = _Reuse(registration, reverse)
    aligned, pair = _pair(space, step, test_before, params, reuse, where)
    if space == "tangent":
        shape = _tangent_shape(aligned, motions, test_before, pair, anchor_rule, params, where)
    else:
        shape = _cartesian_shape(aligned, motions, test_before, pair, params, where)
    reg = pair.outcome
    warped = WarpStep(
        before=test_before,
        target=NodeSet(
            kind=test_before.kind,
            stamp_ns=test_before.stamp_ns,
            nodes=[(float(x), float(y), float(z)) for x, y, z in shape.target],
            pinned=test_before.pinned,
        ),
        grasp_nodes={arm: n for arm, (_, n) in shape.grasp.items()},
        train_grasp_nodes={arm: m for arm, (m, _) in shape.grasp.items()},
        anchor=shape.anchor,
        keyframes=shape.keyframes,
        iterations=reg.iterations,
        converged=reg.converged,
        reversed=pair.reversed,
        direction_mismatch_deg=pair.mismatch_deg,
        alignment=_alignment_record(pair.alignment) if params.prealign else None,
    )
    return StepWarp(warped, reg, pair)


def warp_demonstration(
    demo: Demonstration,
    test: NodeSet,
    space: Space,
    *,
    params: RegistrationParams,
    anchor_rule: AnchorRule = "auto",
    observed: Sequence[NodeSet | None] = (),
    registration: RegistrationOutcome | None = None,
) -> tuple[Warp, list[RegistrationOutcome]]:
    """Warp every step; step k+1 starts from step k's target unless ``observed[k+1]`` is given.

    The first step finds the test's node order against the training's; the later ones keep it.
    An observed state is numbered like the target it follows (its ends matched to the target's:
    extraction may number a state from the other end than the one before it), and the warp's
    step holds it so numbered. ``registration`` (of the first step only) replaces the
    registration the warp would run.
    """
    steps: list[WarpStep] = []
    outcomes: list[RegistrationOutcome] = []
    before, reverse = test, None
    for k, step in enumerate(demo.steps):
        seen = observed[k] if k < len(observed) else None
        if seen is not None:
            before = seen if k == 0 else numbered_like(seen, before)
        result = warp_step(
            space,
            step,
            before,
            params=params,
            anchor_rule=anchor_rule,
            where=f"step {k + 1}",
            registration=registration if k == 0 else None,
            reverse=reverse,
        )
        steps.append(result.step)
        outcomes.append(result.registration)
        before, reverse = result.step.target, result.step.reversed
    return Warp(space=space, steps=steps), outcomes


def numbered_like(state: NodeSet, reference: NodeSet) -> NodeSet:
    """``state``, or ``state`` numbered from its other end when that brings its two ends nearer
    ``reference``'s two ends (the same object seen again, any node counts)."""
    nodes, ref = nodes_array(state), nodes_array(reference)
    same = np.linalg.norm(nodes[0] - ref[0]) + np.linalg.norm(nodes[-1] - ref[-1])
    crossed = np.linalg.norm(nodes[0] - ref[-1]) + np.linalg.norm(nodes[-1] - ref[0])
    return flipped(state) if crossed < same else state
