"""Converting registration outcomes to and from the Registration file model.

Writing builds the model without validating what was just computed (``model_construct``: for
a 5,000-node cloth the correspondence has about a million entries); reading validates the
file's structure (the model) and then its meaning here: the fitted field must move ``moving``
onto ``transformed``, and, when the caller knows the states it will warp, they must be the
states registered.
"""

import numpy as np

from tsreg_cli.arrays import FloatArray
from tsreg_cli.cpd.result import DisplacementField, Normalization
from tsreg_cli.cpd.sparse import RowSparse
from tsreg_cli.errors import InputFileError
from tsreg_cli.models.registration import (
    NonRigidField,
    Registration,
    RegistrationParams,
    SparseCorrespondence,
    StateDigests,
)
from tsreg_cli.registration.prealign import planar_alignment
from tsreg_cli.registration.register import (
    NodeDigests,
    RegistrationOutcome,
    cartesian_points,
    state_digests,
    tangent_pair,
)

FIELD_TOLERANCE = 1e-6
"""How far (relative to the training points' extent, at least 1 unit) the field may move a
training point from its ``transformed`` position before the file is refused; a consistent file
is within 1e-9."""


def _rows(a: FloatArray) -> list[list[float]]:
    rows: list[list[float]] = np.atleast_2d(a).tolist()
    return rows


def _field_model(f: DisplacementField) -> NonRigidField:
    norm = f.normalization
    return NonRigidField.model_construct(
        beta=float(f.beta),
        basis=_rows(f.basis),
        coefficients=_rows(f.coefficients),
        source_mean=norm.source_mean.tolist(),
        target_mean=norm.target_mean.tolist(),
        scale=float(norm.scale),
        target_scale=float(norm.target_scale),
    )


def _correspondence_model(c: RowSparse) -> SparseCorrespondence:
    return SparseCorrespondence.model_construct(
        shape=c.shape,
        min_weight=c.min_weight,
        dropped=c.dropped,
        indptr=c.indptr.tolist(),
        indices=c.indices.tolist(),
        weights=c.weights.tolist(),
    )


def to_model(outcome: RegistrationOutcome, params: RegistrationParams) -> Registration:
    """The Registration file of an outcome (the field is kept so `warp` can reuse it)."""
    states = None
    if outcome.states is not None:
        states = StateDigests.model_construct(
            train_sha256=outcome.states.train, test_sha256=outcome.states.test
        )
    return Registration.model_construct(
        space=outcome.space,
        params=params,
        iterations=outcome.iterations,
        converged=outcome.converged,
        sigma2=float(outcome.sigma2),
        kernel=outcome.kernel,
        rank=outcome.rank if outcome.kernel == "low-rank" else None,
        correspondence=_correspondence_model(outcome.matches),
        moving=_rows(outcome.moving),
        transformed=_rows(outcome.transformed),
        field=_field_model(outcome.field),
        states=states,
    )


def _matches(c: SparseCorrespondence) -> RowSparse:
    return RowSparse(
        shape=c.shape,
        indptr=np.asarray(c.indptr, dtype=np.int64),
        indices=np.asarray(c.indices, dtype=np.int64),
        weights=np.asarray(c.weights, dtype=np.float64),
        min_weight=c.min_weight,
        dropped=c.dropped,
    )


def _field(f: NonRigidField) -> DisplacementField:
    return DisplacementField(
        beta=f.beta,
        basis=np.asarray(f.basis, dtype=np.float64),
        coefficients=np.asarray(f.coefficients, dtype=np.float64),
        normalization=Normalization(
            source_mean=np.asarray(f.source_mean, dtype=np.float64),
            target_mean=np.asarray(f.target_mean, dtype=np.float64),
            scale=f.scale,
            target_scale=f.target_scale,
        ),
    )


def _check_field(
    source: str, field: DisplacementField, moving: FloatArray, moved: FloatArray
) -> None:
    extent = max(1.0, float(np.ptp(moving, axis=0).max()))
    miss = np.linalg.norm(field.apply(moving) - moved, axis=1)
    worst = int(np.argmax(miss))
    if miss[worst] > FIELD_TOLERANCE * extent:
        raise InputFileError(
            f"{source}: field: it moves training point {worst} {miss[worst]:.4g} units away "
            f"from its transformed position (tolerance {FIELD_TOLERANCE * extent:.2g}): the "
            "field, moving and transformed do not belong together"
        )


def registered_training(
    model: Registration, train_nodes: FloatArray, test_nodes: FloatArray
) -> FloatArray:
    """The (M, D) training points a registration of these states moves, in its space's units:
    what its ``moving`` must be (pre-aligned when its params say so)."""
    params = model.params
    train = train_nodes
    if params.prealign:
        train = planar_alignment(train_nodes, test_nodes).apply(train_nodes)
    if model.space == "tangent" and params.correspondence != "tsm-rpm":
        return tangent_pair(train, test_nodes, params.scaling)[0]
    return cartesian_points(train, params)


def _check_moving(
    source: str, model: Registration, train_nodes: FloatArray, test_nodes: FloatArray
) -> None:
    expected = registered_training(model, train_nodes, test_nodes)
    moving = np.asarray(model.moving, dtype=np.float64)
    if moving.shape != expected.shape:
        raise InputFileError(
            f"{source}: moving: it holds {moving.shape[0]} x {moving.shape[1]} values, a "
            f"{model.space}-space registration of these states moves "
            f"{expected.shape[0]} x {expected.shape[1]}"
        )
    extent = max(1.0, float(np.ptp(expected, axis=0).max()))
    miss = np.linalg.norm(moving - expected, axis=1)
    worst = int(np.argmax(miss))
    if miss[worst] > FIELD_TOLERANCE * extent:
        raise InputFileError(
            f"{source}: moving: training point {worst} is {miss[worst]:.4g} units from where a "
            f"{model.space}-space registration with its params puts it (tolerance "
            f"{FIELD_TOLERANCE * extent:.2g}): space, params and moving do not belong together"
        )


def check_states(
    source: str, model: Registration, train_nodes: FloatArray, test_nodes: FloatArray
) -> None:
    """InputFileError unless the registration was fitted to these states (when it records them)
    and its ``moving`` is these training nodes as its space and params register them.

    train_nodes : (M, 3) and test_nodes : (N, 3), metres.
    """
    n, m = model.correspondence.shape
    if (len(test_nodes), len(train_nodes)) != (n, m):
        raise InputFileError(
            f"{source}: correspondence: it is {n} x {m} (test x training nodes), the states "
            f"have {len(test_nodes)} test and {len(train_nodes)} training nodes"
        )
    _check_moving(source, model, train_nodes, test_nodes)
    if model.states is None:
        return
    given = state_digests(train_nodes, test_nodes)
    for name, recorded, now in (
        ("training", model.states.train_sha256, given.train),
        ("test", model.states.test_sha256, given.test),
    ):
        if recorded != now:
            raise InputFileError(
                f"{source}: states: it registered a {name} state with nodes sha256 "
                f"{recorded[:12]}..., the {name} state given is {now[:12]}...: register these "
                "states, or give the registration of them"
            )


def from_model(model: Registration, source: str = "registration") -> RegistrationOutcome:
    """The outcome a Registration file describes (for warping without registering again).

    source : the file's name, for the message when its field does not reproduce transformed.
    """
    field = _field(model.field)
    moving = np.asarray(model.moving, dtype=np.float64)
    transformed = np.asarray(model.transformed, dtype=np.float64)
    _check_field(source, field, moving, transformed)
    states = None
    if model.states is not None:
        states = NodeDigests(model.states.train_sha256, model.states.test_sha256)
    return RegistrationOutcome(
        space=model.space,
        matches=_matches(model.correspondence),
        moving=moving,
        transformed=transformed,
        sigma2=model.sigma2,
        iterations=model.iterations,
        converged=model.converged,
        objective=(),
        field=field,
        kernel=model.kernel,
        # a file from before the rank was recorded: a low-rank field's basis is its K pivots
        rank=model.rank or (len(model.field.basis) if model.kernel == "low-rank" else 0),
        states=states,
    )
