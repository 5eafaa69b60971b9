"""Registering a training state onto a test state, in tangent or Cartesian space.

The training state is the moving set (M nodes), the test state the fixed one (N nodes). The
correspondence ``C`` (N, M) says how much test node n corresponds to training node m; each row
sums to 1. It is the CPD posterior p(m | x_n) of the final E-step, renormalised over the
training nodes (the outlier share drops out), kept sparse: entries below MIN_WEIGHT of their row
are dropped (a row loses at most M * MIN_WEIGHT, 1e-8 at 10,000 nodes), except each column's
largest, and at most ``max_per_row(N)`` (the largest) are kept per row: the whole matrix holds
about ENTRY_BUDGET entries at most (12 MiB in memory, ~25 MB of JSON), a cap only a blurred
correspondence of a large registration reaches (5,000 x 5,000 after 5 iterations: 280 nodes
per row carry weight); ``matches.dropped`` says the most a row lost. A test node far from
every training node still gets its exact row (the E-step recomputes such rows shifted by
their largest exponent).
"""

import hashlib
from typing import NamedTuple

import numpy as np

from tsreg_cli.arrays import FloatArray
from tsreg_cli.cpd import EmOptions, NonRigidOptions, Progress, register_nonrigid
from tsreg_cli.cpd.em import no_progress
from tsreg_cli.cpd.estep import Capture, expectation, prepare_target
from tsreg_cli.cpd.result import DisplacementField, NonRigidResult
from tsreg_cli.cpd.sparse import RowSparse
from tsreg_cli.errors import CpdError, RegistrationError
from tsreg_cli.models.registration import Kernel, RegistrationParams, Space
from tsreg_cli.tangent.curve import check_nodes, tangent_points, to_tangent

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
"""A registration that stops by its tolerance after one iteration with sigma2 still above this
share of its start never tightened: the objective moved too little to measure (sets of very
different extent, or hardly overlapping), and its correspondence is the initial, blurred one."""


def _refuse_stalled(
    space: Space,
    result: NonRigidResult,
    target: FloatArray,
    moving: FloatArray,
    params: RegistrationParams,
) -> None:
    share = result.sigma2 / result.sigma2_start if result.sigma2_start > 0 else 0.0
    if not (result.converged and result.iterations == 1 and share > STALLED_SHARE):
        return
    objective = result.objective
    change = abs(objective[-1] - objective[-2]) / max(abs(objective[-1]), 1e-300)
    raise RegistrationError(
        f"{space}-space registration stalled: it stopped after one iteration because the "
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
            nonrigid=NonRigidOptions(lam=params.lam, beta=params.beta, low_rank=params.low_rank),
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
    )


def register_cartesian(
    train_nodes: FloatArray,
    test_nodes: FloatArray,
    params: RegistrationParams,
    progress: Progress = no_progress,
) -> RegistrationOutcome:
    """CPD of training nodes (M, 3) onto test nodes (N, 3), metres (the baseline, section III)."""
    train = check_nodes(train_nodes, "training nodes")
    test = check_nodes(test_nodes, "test nodes")
    return _cpd("cartesian", test, train, params, anneal=False, progress=progress)


def register_tangent(
    train_nodes: FloatArray,
    test_nodes: FloatArray,
    params: RegistrationParams,
    progress: Progress = no_progress,
) -> RegistrationOutcome:
    """Correspondence of test nodes (N, 3) to training nodes (M, 3), metres, in tangent space.

    ``params.correspondence`` picks how: the paper's CPD posterior of the tangent point sets,
    the same with sigma2 annealed to a floor, or (TSM-RPM) the Cartesian registration's
    correspondence, of which only the angles are then used.
    """
    if params.correspondence == "tsm-rpm":
        cart = register_cartesian(train_nodes, test_nodes, params, progress)
        return cart._replace(space="tangent")
    scale = params.scaling
    train_angles = to_tangent(train_nodes).angles
    test_angles = aligned_turns(to_tangent(test_nodes).angles, train_angles)
    train = tangent_points(train_angles, scale.index_scale, scale.angle_scale)
    test = tangent_points(test_angles, scale.index_scale, scale.angle_scale)
    anneal = params.correspondence == "annealed"
    return _cpd("tangent", test, train, params, anneal=anneal, progress=progress)


def register_states(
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
        outcome = register_tangent(train_nodes, test_nodes, params, progress)
    else:
        outcome = register_cartesian(train_nodes, test_nodes, params, progress)
    return outcome._replace(states=state_digests(train_nodes, test_nodes))
