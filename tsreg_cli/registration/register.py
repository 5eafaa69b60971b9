"""Registering a training state onto a test state, in tangent or Cartesian space.

The training state is the moving set (M nodes), the test state the fixed one (N nodes); M and N
may differ. The correspondence ``C`` (N, M) says how much test node n corresponds to training
node m; each row sums to 1. It is the CPD posterior p(m | x_n) of the final registration,
renormalised over the training nodes (the outlier share drops out), computed in the log domain
so that a test node far from every training node still gets a well-defined row.

With ``params.normalize`` each set is registered as a copy normalised on its own
(:mod:`~tsreg_cli.registration.frame`); ``transformed`` and ``sigma2`` are given back in the
test state's units, while ``field`` stays in the working units (:func:`cartesian_map` rebuilds
the whole map from the two states).
"""

from collections.abc import Callable
from typing import NamedTuple

import numpy as np
from scipy.special import softmax

from tsreg_cli.arrays import FloatArray
from tsreg_cli.cpd import EmOptions, NonRigidOptions, Progress, register_nonrigid
from tsreg_cli.cpd.em import no_progress
from tsreg_cli.cpd.result import DisplacementField
from tsreg_cli.errors import CpdError, RegistrationError
from tsreg_cli.models.registration import RegistrationParams, Space
from tsreg_cli.models.tangent import TangentScaling
from tsreg_cli.registration.frame import PairFrame, pair_frame
from tsreg_cli.registration.spatial import spatial_pair, uses_height
from tsreg_cli.tangent.curve import arc_fractions, check_nodes, tangent_points, to_tangent


class RegistrationOutcome(NamedTuple):
    space: Space
    correspondence: FloatArray  # (N, M), rows sum to 1
    transformed: FloatArray  # (M, D) training points moved onto the test state
    sigma2: float
    iterations: int
    converged: bool
    objective: tuple[float, ...]
    field: DisplacementField  # the fitted map, in the registered space's units


def soft_correspondence(target: FloatArray, moved: FloatArray, sigma2: float) -> FloatArray:
    """Row-stochastic (N, M) correspondence of target (N, D) to moved (M, D) at variance sigma2."""
    sq = (
        np.sum(target * target, axis=1)[:, None]
        + np.sum(moved * moved, axis=1)[None, :]
        - 2.0 * target @ moved.T
    )  # (N, M), without the (N, M, D) difference tensor
    np.maximum(sq, 0.0, out=sq)
    return np.asarray(softmax(-sq / (2.0 * max(sigma2, 1e-300)), axis=1), dtype=np.float64)


def aligned_turns(angles: FloatArray, reference: FloatArray) -> FloatArray:
    """``angles`` (n,) rad shifted by the whole turns that bring their mean nearest ``reference``'s.

    Each curve is unwrapped from its own first segment, so two ropes lying along -x can differ
    by 2 pi (one starting at 179.5 deg, the other at -179.5 deg): the same direction, 360
    tangent-space units apart.
    """
    turns = np.round((np.mean(reference) - np.mean(angles)) / (2.0 * np.pi))
    shifted: FloatArray = angles + 2.0 * np.pi * turns
    return shifted


def _em_options(params: RegistrationParams, anneal: bool) -> EmOptions:
    if anneal:
        # Annealing from a wide sigma2 only sharpens the right assignment when the two sets
        # are registered on a common scale: measured in the bend study (README).
        return EmOptions(
            w=params.w,
            max_iter=params.max_iter,
            tol=params.tol,
            normalize=True,
            anneal_rate=params.anneal_rate,
            sigma2_floor=params.sigma2_floor,
        )
    return EmOptions(
        w=params.w, max_iter=params.max_iter, tol=params.tol, normalize=params.normalize
    )


def _cpd(
    space: Space,
    target: FloatArray,
    moving: FloatArray,
    params: RegistrationParams,
    *,
    anneal: bool,
    progress: Progress,
) -> RegistrationOutcome:
    try:
        result = register_nonrigid(
            target,
            moving,
            options=_em_options(params, anneal),
            nonrigid=NonRigidOptions(lam=params.lam, beta=params.beta, low_rank=params.low_rank),
            progress=progress,
        )
    except CpdError as exc:
        raise RegistrationError(f"{space}-space registration: {exc}") from None
    return RegistrationOutcome(
        space=space,
        correspondence=soft_correspondence(target, result.transformed, result.sigma2),
        transformed=result.transformed,
        sigma2=result.sigma2,
        iterations=result.iterations,
        converged=result.converged,
        objective=result.objective,
        field=result.transform,
    )


def _working_params(params: RegistrationParams, frame: PairFrame) -> RegistrationParams:
    """``params`` for sets already in the frame's units: no second normalisation, the annealing
    floor (test units squared) in working units."""
    floor = params.sigma2_floor / frame.test_scale**2
    return params.model_copy(update={"normalize": False, "sigma2_floor": floor})


def _in_test_units(outcome: RegistrationOutcome, frame: PairFrame) -> RegistrationOutcome:
    return outcome._replace(
        transformed=frame.test_out(outcome.transformed),
        sigma2=outcome.sigma2 * frame.test_scale**2,
    )


def _register_in_frame(
    space: Space,
    test: FloatArray,
    train: FloatArray,
    params: RegistrationParams,
    *,
    normalize: bool,
    anneal: bool,
    progress: Progress,
) -> RegistrationOutcome:
    frame = pair_frame(test, train, normalize)
    outcome = _cpd(
        space,
        frame.test_in(test),
        frame.train_in(train),
        _working_params(params, frame),
        anneal=anneal,
        progress=progress,
    )
    return _in_test_units(outcome, frame)


def cartesian_points(nodes: FloatArray, params: RegistrationParams) -> FloatArray:
    """What Cartesian CPD registers of nodes (n, 3): (x, y) for ``2d``, (x, y, z) for ``3d``."""
    return nodes[:, :2] if params.cartesian == "2d" else nodes


def register_cartesian(
    train_nodes: FloatArray,
    test_nodes: FloatArray,
    params: RegistrationParams,
    progress: Progress = no_progress,
) -> RegistrationOutcome:
    """CPD of training nodes (M, 3) onto test nodes (N, 3), metres (the baseline, section III).

    ``params.cartesian`` ``2d`` registers the table plane (the authors' baseline), ``3d`` all
    three coordinates.
    """
    train = cartesian_points(check_nodes(train_nodes, "training nodes"), params)
    test = cartesian_points(check_nodes(test_nodes, "test nodes"), params)
    return _register_in_frame(
        "cartesian", test, train, params, normalize=params.normalize, anneal=False,
        progress=progress,
    )  # fmt: skip


def cartesian_map(
    train_nodes: FloatArray,
    test_nodes: FloatArray,
    params: RegistrationParams,
    field: DisplacementField,
) -> Callable[[FloatArray], FloatArray]:
    """f: the fitted Cartesian map of a registration of these states, on any (K, 3) metres.

    In ``2d`` the table-plane position moves and every height is kept.
    """
    train = cartesian_points(check_nodes(train_nodes, "training nodes"), params)
    test = cartesian_points(check_nodes(test_nodes, "test nodes"), params)
    frame = pair_frame(test, train, params.normalize)
    dims = train.shape[1]

    def move(points: FloatArray) -> FloatArray:
        moved = frame.test_out(field.apply(frame.train_in(points[:, :dims])))
        return moved if dims == points.shape[1] else np.column_stack((moved, points[:, dims:]))

    return move


def tangent_pair(
    train_nodes: FloatArray, test_nodes: FloatArray, scaling: TangentScaling
) -> tuple[FloatArray, FloatArray]:
    """The training (M, 2) and test (N, 2) tangent point sets CPD registers.

    Both x ranges are the training's ((M - 1) * index_scale): each node sits at its arc-length
    fraction, so a test state of another node count or length is matched along its length, not
    by node index. The test angles are shifted by the whole turns that bring them nearest the
    training's (see :func:`aligned_turns`).
    """
    train, test = check_nodes(train_nodes, "training nodes"), check_nodes(test_nodes, "test nodes")
    m = train.shape[0]
    train_angles = to_tangent(train).angles
    test_angles = aligned_turns(to_tangent(test).angles, train_angles)
    i, a = scaling.index_scale, scaling.angle_scale
    return (
        tangent_points(train_angles, arc_fractions(train), m, i, a),
        tangent_points(test_angles, arc_fractions(test), m, i, a),
    )


def register_tangent(
    train_nodes: FloatArray,
    test_nodes: FloatArray,
    params: RegistrationParams,
    progress: Progress = no_progress,
) -> RegistrationOutcome:
    """Correspondence of test nodes (N, 3) to training nodes (M, 3), metres, in tangent space.

    ``params.correspondence`` picks how: the paper's CPD posterior of the tangent point sets,
    the same with sigma2 annealed to a floor (always of normalised copies), or (TSM-RPM) the
    Cartesian registration's correspondence, of which only the angles are then used. The
    point sets are (index, yaw), or (index, yaw, pitch) where ``params.tangent`` asks for height
    (:func:`~tsreg_cli.registration.spatial.uses_height`).
    """
    if params.correspondence == "tsm-rpm":
        cart = register_cartesian(train_nodes, test_nodes, params, progress)
        return cart._replace(space="tangent")
    if uses_height(params, train_nodes, test_nodes):
        train, test = spatial_pair(train_nodes, test_nodes, params.scaling)
    else:
        train, test = tangent_pair(train_nodes, test_nodes, params.scaling)
    anneal = params.correspondence == "annealed"
    return _register_in_frame(
        "tangent", test, train, params, normalize=params.normalize or anneal, anneal=anneal,
        progress=progress,
    )  # fmt: skip
