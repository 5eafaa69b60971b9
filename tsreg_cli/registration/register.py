"""Registering a training state onto a test state, in tangent or Cartesian space.

The training state is the moving set (M nodes), the test state the fixed one (N nodes); M and N
may differ. The correspondence ``C`` (N, M) says how much test node n corresponds to training
node m; each row sums to 1. It is the CPD posterior p(m | x_n) of the final E-step,
renormalised over the training nodes (the outlier share drops out), kept sparse: entries below
MIN_WEIGHT of their row are dropped (a row loses at most M * MIN_WEIGHT, 1e-8 at 10,000 nodes),
except each column's largest, and at most ``max_per_row(N)`` (the largest) are kept per row:
the whole matrix holds about ENTRY_BUDGET entries at most (12 MiB in memory, ~25 MB of JSON), a
cap only a blurred correspondence of a large registration reaches (5,000 x 5,000 after 5
iterations: 280 nodes per row carry weight); ``matches.dropped`` says the most a row lost. A
test node far from every training node still gets its exact row (the E-step recomputes such
rows shifted by their largest exponent).

With ``params.normalize`` each set is registered as a copy normalised on its own
(:mod:`~tsreg_cli.registration.frame`); ``moving`` stays in the registered space's own units,
``transformed`` and ``sigma2`` are given back in the test state's units, and ``field`` carries
both sets' normalisations, so that it maps any training-side point to the test's units.
"""

import hashlib
from collections.abc import Callable
from dataclasses import replace
from typing import NamedTuple

import numpy as np

from tsreg_cli.arrays import FloatArray
from tsreg_cli.cpd import EmOptions, NonRigidOptions, Progress, register_nonrigid
from tsreg_cli.cpd.em import no_progress
from tsreg_cli.cpd.estep import Capture, expectation, prepare_target
from tsreg_cli.cpd.memory import budget_of
from tsreg_cli.cpd.result import DisplacementField, NonRigidResult, Normalization
from tsreg_cli.cpd.sparse import RowSparse
from tsreg_cli.errors import CpdError, RegistrationError
from tsreg_cli.models.registration import Kernel, RegistrationParams, Space
from tsreg_cli.models.tangent import TangentScaling
from tsreg_cli.registration.frame import PairFrame, pair_frame
from tsreg_cli.registration.spatial import spatial_pair, uses_height
from tsreg_cli.tangent.curve import arc_fractions, check_nodes, tangent_points, to_tangent

MIN_WEIGHT = 1e-12
ENTRY_BUDGET = 1 << 19
MIN_PER_ROW = 32


def max_per_row(N: int) -> int:
    """Entries kept per row of an N-row correspondence: ENTRY_BUDGET in all, at least 32."""
    return max(MIN_PER_ROW, ENTRY_BUDGET // max(N, 1))


class NodeDigests(NamedTuple):
    train: str  # SHA-256 hex of the training nodes (float64, row-major)
    test: str


class RegistrationOutcome(NamedTuple):
    space: Space
    matches: RowSparse  # (N, M) the correspondence, sparse; see ``correspondence``
    moving: FloatArray  # (M, D) training points as registered, the space's units
    transformed: FloatArray  # (M, D) training points moved onto the test state
    sigma2: float
    iterations: int
    converged: bool
    objective: tuple[float, ...]
    field: DisplacementField  # the fitted map, in the registered space's units
    kernel: Kernel = "dense"  # the CPD M-step's kernel: dense, low-rank or identity
    rank: int = 0  # the low-rank kernel's rank K; 0 for a dense or identity kernel
    states: NodeDigests | None = None  # the nodes registered, when known

    @property
    def correspondence(self) -> FloatArray:
        """The (N, M) correspondence as a dense array (built on each access: O(N M) memory)."""
        return self.matches.dense()


def state_digests(train_nodes: FloatArray, test_nodes: FloatArray) -> NodeDigests:
    """SHA-256 of both states' nodes as float64 little-endian row-major bytes."""

    def digest(nodes: FloatArray) -> str:
        data = np.ascontiguousarray(nodes, dtype="<f8")
        return hashlib.sha256(data.tobytes()).hexdigest()

    return NodeDigests(digest(train_nodes), digest(test_nodes))


def soft_correspondence(
    target: FloatArray, moved: FloatArray, sigma2: float, min_weight: float = MIN_WEIGHT
) -> RowSparse:
    """Row-stochastic (N, M) correspondence of target (N, D) to moved (M, D) at variance sigma2.

    The same blocked E-step as CPD's, so a registration's correspondence equals this of its
    result; entries below ``min_weight`` of their row are dropped and the rows renormalised.
    """
    stats = expectation(
        prepare_target(target),
        moved,
        max(sigma2, 1e-300),
        0.0,
        Capture(min_weight=min_weight, max_per_row=max_per_row(target.shape[0])),
    )
    assert stats.correspondence is not None
    return stats.correspondence


def aligned_turns(angles: FloatArray, reference: FloatArray) -> FloatArray:
    """``angles`` (n,) rad shifted by the whole turns that bring their mean nearest ``reference``'s.

    Each curve is unwrapped from its own first segment, so two ropes lying along -x can differ
    by 2 pi (one starting at 179.5 deg, the other at -179.5 deg): the same direction, 360
    tangent-space units apart.
    """
    turns = np.round((np.mean(reference) - np.mean(angles)) / (2.0 * np.pi))
    shifted: FloatArray = angles + 2.0 * np.pi * turns
    return shifted


def _em_options(params: RegistrationParams, anneal: bool, targets: int) -> EmOptions:
    # Annealing from a wide sigma2 only sharpens the right assignment when the two sets are
    # registered on a common scale: measured in the bend study (README).
    return EmOptions(
        w=params.w,
        max_iter=params.max_iter,
        tol=params.tol,
        normalize=True if anneal else params.normalize,
        anneal_rate=params.anneal_rate if anneal else 1.0,
        sigma2_floor=params.sigma2_floor if anneal else 0.0,
        correspondence_min_weight=MIN_WEIGHT,
        correspondence_max_per_row=max_per_row(targets),
    )


STALLED_SHARE = 0.9
"""A registration that stops by its tolerance with sigma2 still above this share of its start
never tightened: the objective moved too little to measure (sets of very different extent, or
hardly overlapping), and its correspondence is the initial, blurred one. (One that fits ends
with sigma2 orders of magnitude below its start, the mean squared distance of all pairs.)"""


def _refuse_stalled(
    space: Space,
    result: NonRigidResult,
    target: FloatArray,
    moving: FloatArray,
    params: RegistrationParams,
) -> None:
    share = result.sigma2 / result.sigma2_start if result.sigma2_start > 0 else 0.0
    if not (result.converged and share > STALLED_SHARE):
        return
    objective = result.objective
    change = abs(objective[-1] - objective[-2]) / max(abs(objective[-1]), 1e-300)
    raise RegistrationError(
        f"{space}-space registration stalled: it stopped after {result.iterations} "
        "iteration(s) because the "
        f"objective changed by only {change:.1e} (tol {params.tol:g}) "
        f"while sigma2 is still {share:.0%} of its start ({result.sigma2:.3g}); the training "
        f"points span {float(np.ptp(moving, axis=0).max()):.4g} and the test points "
        f"{float(np.ptp(target, axis=0).max()):.4g} units, so they hardly overlap"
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
            options=_em_options(params, anneal, target.shape[0]),
            nonrigid=NonRigidOptions(
                lam=params.lam,
                beta=params.beta,
                low_rank=params.low_rank,
                memory_budget=budget_of(params.memory_budget),
            ),
            progress=progress,
        )
    except CpdError as exc:
        raise RegistrationError(f"{space}-space registration: {exc}") from None
    assert result.correspondence is not None  # asked for by _em_options
    _refuse_stalled(space, result, target, moving, params)
    return RegistrationOutcome(
        space=space,
        matches=result.correspondence,
        moving=np.asarray(moving, dtype=np.float64),
        transformed=result.transformed,
        sigma2=result.sigma2,
        iterations=result.iterations,
        converged=result.converged,
        objective=result.objective,
        field=result.transform,
        kernel=result.kernel,
        rank=result.low_rank,
    )


def _working_params(params: RegistrationParams, frame: PairFrame) -> RegistrationParams:
    """``params`` for sets already in the frame's units: no second normalisation, the annealing
    floor (test units squared) in working units."""
    floor = params.sigma2_floor / frame.test_scale**2
    return params.model_copy(update={"normalize": False, "sigma2_floor": floor})


def _field_in_input_units(field: DisplacementField, frame: PairFrame) -> DisplacementField:
    """The working-unit field composed with the frame: training input units -> test units."""
    inner = field.normalization
    outer = Normalization(
        source_mean=frame.train_mean + inner.source_mean * frame.train_scale,
        target_mean=frame.test_mean + inner.target_mean * frame.test_scale,
        scale=inner.scale * frame.train_scale,
        target_scale=inner.target_scale * frame.test_scale,
    )
    return replace(field, normalization=outer)


def _in_test_units(
    outcome: RegistrationOutcome, frame: PairFrame, train: FloatArray
) -> RegistrationOutcome:
    return outcome._replace(
        moving=np.asarray(train, dtype=np.float64),
        transformed=frame.test_out(outcome.transformed),
        sigma2=outcome.sigma2 * frame.test_scale**2,
        field=_field_in_input_units(outcome.field, frame),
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
    return _in_test_units(outcome, frame, train)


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
    params: RegistrationParams, field: DisplacementField
) -> Callable[[FloatArray], FloatArray]:
    """f: the fitted Cartesian map of a registration, on any (K, 3) metres.

    In ``2d`` the table-plane position moves and every height is kept.
    """
    dims = 2 if params.cartesian == "2d" else 3

    def move(points: FloatArray) -> FloatArray:
        moved = field.apply(points[:, :dims])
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


def register_in_space(
    space: Space,
    train_nodes: FloatArray,
    test_nodes: FloatArray,
    params: RegistrationParams,
    progress: Progress = no_progress,
) -> RegistrationOutcome:
    """Register in the named space; see :func:`register_tangent` and :func:`register_cartesian`.

    progress : called as ``progress(iteration, max_iter)`` after every EM iteration.
    """
    if space == "tangent":
        return register_tangent(train_nodes, test_nodes, params, progress)
    return register_cartesian(train_nodes, test_nodes, params, progress)


def register_states(
    space: Space,
    train_nodes: FloatArray,
    test_nodes: FloatArray,
    params: RegistrationParams,
    progress: Progress = no_progress,
) -> RegistrationOutcome:
    """:func:`register_in_space`, recording the SHA-256 of both states registered."""
    outcome = register_in_space(space, train_nodes, test_nodes, params, progress)
    return outcome._replace(states=state_digests(train_nodes, test_nodes))
