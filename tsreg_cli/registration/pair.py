"""A training state registered onto a test state as `register` and `warp` do it.

Three things come before or around the CPD of :mod:`~tsreg_cli.registration.register`:

- the optional rigid in-plane pre-alignment (:mod:`~tsreg_cli.registration.prealign`);
- the test state's node order. Extraction numbers a test object from whichever end is nearer a
  reference point, so its node 0 may be the physical end the training calls node M-1. With
  ``orientation: auto``, tangent space registers both node orders and keeps the one whose
  corresponding nodes point most nearly the same way (:func:`direction_mismatch`): the CPD
  objective cannot tell, since normalising subtracts the mean angle and a rope's mirror image
  then fits as well as the rope. Cartesian CPD does not see the order at all; there the
  correspondence's trend tells (:func:`runs_backwards`). Where both states mark pinned nodes,
  those fix the order instead (:func:`pinned_order`): the pin is the same material point in
  both, and a curled test rope can point its nodes more nearly the training's way numbered
  from its free end, which would then be grasped at the pin;
- how well the registration fits, to rank demonstrations (:func:`fit_cost`, the CPD objective
  per test node, and the direction mismatch).

The correspondence is always returned with rows in the test state's given node order.
"""

from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

from tsreg_cli.arrays import FloatArray
from tsreg_cli.cpd import Progress
from tsreg_cli.cpd.em import no_progress
from tsreg_cli.cpd.sparse import RowSparse
from tsreg_cli.errors import RegistrationError
from tsreg_cli.models.registration import RegistrationParams, Space
from tsreg_cli.registration.prealign import IDENTITY, PlanarRigid, planar_alignment
from tsreg_cli.registration.register import (
    RegistrationOutcome,
    aligned_turns,
    register_in_space,
    state_digests,
)
from tsreg_cli.tangent.curve import arc_fractions, check_nodes, to_tangent


class PairRegistration(NamedTuple):
    outcome: RegistrationOutcome  # correspondence rows in the test state's given node order
    reversed: bool  # the test nodes run the other way along the object than the training's
    alignment: PlanarRigid  # the rigid pre-alignment applied to the training (identity if off)
    mismatch_deg: float  # direction mismatch of the chosen node order
    other_mismatch_deg: float | None  # of the other order, when both were registered
    by_pins: bool = False  # the pinned nodes fixed the node order (see :func:`pinned_order`)


class Pins(NamedTuple):
    """The pinned node indices of the training and the test state."""

    train: Sequence[int] = ()
    test: Sequence[int] = ()


NO_PINS = Pins()

PIN_TIE = 1e-6
"""Arc-length fractions the two node orders must differ by for the pins to fix one."""


def pinned_order(train_nodes: FloatArray, test_nodes: FloatArray, pins: Pins) -> bool | None:
    """The test's node order the pinned nodes fix: True reversed, False as given, None when
    either state marks none or the pins lie as near in both orders (a pin at the middle).

    Each test pin is taken for the training pin nearest it in arc-length fraction along the
    object; the order whose summed distances are smaller wins (the pinned end is the pinned
    end, whatever the nodes' directions say).
    """
    if not pins.train or not pins.test:
        return None
    train = arc_fractions(train_nodes)[list(pins.train)]
    test = arc_fractions(test_nodes)[list(pins.test)]
    given = float(np.abs(test[:, None] - train[None, :]).min(axis=1).sum())
    other = float(np.abs((1.0 - test)[:, None] - train[None, :]).min(axis=1).sum())
    if abs(given - other) <= PIN_TIE:
        return None
    return other < given


def expected_fractions(correspondence: RowSparse, train_nodes: FloatArray) -> FloatArray:
    """(N,) the arc-length fraction along the training that each test node corresponds to."""
    return correspondence.times(arc_fractions(train_nodes))


def runs_backwards(
    correspondence: RowSparse, train_nodes: FloatArray, test_nodes: FloatArray
) -> bool:
    """Whether the correspondence (N, M) takes the test's node 0 towards the training's far end:
    the covariance of each test node's fraction with its expected training fraction is < 0."""
    t = arc_fractions(test_nodes)
    e = expected_fractions(correspondence, train_nodes)
    return float(np.sum((t - t.mean()) * (e - e.mean()))) < 0.0


def direction_mismatch(
    train_nodes: FloatArray, test_nodes: FloatArray, correspondence: RowSparse
) -> float:
    """Mean |angle of test node n - (C @ training angles)[n]|, degrees, each wrapped to 180.

    How differently the test object lies from the training nodes it was matched to; 0 when each
    test node points the way its training nodes point.
    """
    train_angles = to_tangent(check_nodes(train_nodes)).angles
    test_angles = aligned_turns(to_tangent(check_nodes(test_nodes)).angles, train_angles)
    diff = test_angles - correspondence.times(train_angles)
    wrapped = (diff + np.pi) % (2.0 * np.pi) - np.pi
    return float(np.degrees(np.mean(np.abs(wrapped))))


def fit_cost(outcome: RegistrationOutcome, train_nodes: int) -> float:
    """The final CPD objective per test node with the mixture's 1/M weight: comparable between
    registrations of one test state onto demonstrations with different node counts (nan when
    the objective was not kept, as in a registration read from a file)."""
    if not outcome.objective:
        return float("nan")
    n = outcome.matches.shape[0]
    return float(outcome.objective[-1] / n + np.log(train_nodes))


def _in_order(
    space: Space,
    train: FloatArray,
    test: FloatArray,
    params: RegistrationParams,
    reverse: bool,
    progress: Progress,
) -> PairRegistration:
    if not reverse:
        outcome = register_in_space(space, train, test, params, progress)
        mismatch = direction_mismatch(train, test, outcome.matches)
        return PairRegistration(outcome, False, IDENTITY, mismatch, None)
    outcome = register_in_space(space, train, test[::-1], params, progress)
    mismatch = direction_mismatch(train, test[::-1], outcome.matches)
    flipped = outcome._replace(matches=outcome.matches.reversed_rows())
    return PairRegistration(flipped, True, IDENTITY, mismatch, None)


def register_aligned(
    space: Space,
    train_nodes: FloatArray,
    test_nodes: FloatArray,
    params: RegistrationParams,
    progress: Progress = no_progress,
    *,
    reverse: bool | None = None,
    pins: Pins = NO_PINS,
) -> PairRegistration:
    """Register training (M, 3) onto test (N, 3) nodes as they lie, choosing the node order.

    reverse : None chooses as ``params.orientation`` says; True or False takes the test nodes
    the other way or as given without choosing (a later step of a warp keeps the first's).
    pins : with ``orientation: auto``, pinned nodes marked in both states fix the order
    (:func:`pinned_order`) before any registration is compared.
    """
    train = check_nodes(train_nodes, "training nodes")
    test = check_nodes(test_nodes, "test nodes")
    if reverse is None and params.orientation == "given":
        reverse = False
    if reverse is not None:
        return _in_order(space, train, test, params, reverse, progress)
    fixed = pinned_order(train, test, pins)
    if fixed is not None:
        return _in_order(space, train, test, params, fixed, progress)._replace(by_pins=True)
    return _better_order(space, train, test, params, progress)


def _better_order(
    space: Space,
    train: FloatArray,
    test: FloatArray,
    params: RegistrationParams,
    progress: Progress,
) -> PairRegistration:
    """The node order the registration prefers: the correspondence's trend (order-blind
    registrations), else the smaller direction mismatch of the two orders registered."""
    given = _in_order(space, train, test, params, False, progress)
    c = given.outcome.matches
    if not _order_aware(space, params):
        if not runs_backwards(c, train, test):
            return given
        mismatch = direction_mismatch(train, test[::-1], c.reversed_rows())
        return given._replace(reversed=True, mismatch_deg=mismatch)
    other = _in_order(space, train, test, params, True, progress)
    if other.mismatch_deg < given.mismatch_deg:
        return other._replace(other_mismatch_deg=given.mismatch_deg)
    return given._replace(other_mismatch_deg=other.mismatch_deg)


def register_pair(
    space: Space,
    train_nodes: FloatArray,
    test_nodes: FloatArray,
    params: RegistrationParams,
    progress: Progress = no_progress,
    *,
    pins: Pins = NO_PINS,
) -> PairRegistration:
    """`tsreg register`: pre-align (when ``params.prealign``), then :func:`register_aligned`.

    train_nodes : (M, 3), test_nodes : (N, 3), metres. progress : called as
    ``progress(iteration, max_iter)`` after every EM iteration. pins : the states' pinned nodes.
    """
    train = check_nodes(train_nodes, "training nodes")
    test = check_nodes(test_nodes, "test nodes")
    alignment = planar_alignment(train, test) if params.prealign else IDENTITY
    moved = alignment.apply(train) if params.prealign else train
    pair = register_aligned(space, moved, test, params, progress, pins=pins)
    digests = state_digests(train, test)
    return pair._replace(alignment=alignment, outcome=pair.outcome._replace(states=digests))


def read_pair(
    outcome: RegistrationOutcome,
    train_nodes: FloatArray,
    test_nodes: FloatArray,
    params: RegistrationParams,
    alignment: PlanarRigid = IDENTITY,
    *,
    pins: Pins = NO_PINS,
) -> PairRegistration:
    """The pair registration a reused outcome (read from a Registration file) stands for: its
    node order is read from the correspondence's trend (``orientation: auto``), or is the one
    the pinned nodes fix. A tangent-space CPD registers the nodes in one order, so a trend
    against the pins means the file was registered the other way round: refused."""
    train = check_nodes(train_nodes, "training nodes")
    test = check_nodes(test_nodes, "test nodes")
    c = outcome.matches
    auto = params.orientation == "auto"
    backwards = auto and runs_backwards(c, train, test)
    fixed = pinned_order(train, test, pins) if auto else None
    if fixed is not None and fixed != backwards and _order_aware(outcome.space, params):
        trend = "the training's last" if backwards else "the training's first"
        raise RegistrationError(
            f"the registration takes test node 0 to {trend} node, against the pinned nodes "
            f"(training {list(pins.train)}, test {list(pins.test)}): register the states again"
        )
    order = backwards if fixed is None else fixed
    view, c_view = (test[::-1], c.reversed_rows()) if order else (test, c)
    mismatch = direction_mismatch(train, view, c_view)
    return PairRegistration(outcome, order, alignment, mismatch, None, fixed is not None)


def _order_aware(space: Space, params: RegistrationParams) -> bool:
    """Whether the registration depends on the test's node order (tangent-space CPD)."""
    return space == "tangent" and params.correspondence != "tsm-rpm"
