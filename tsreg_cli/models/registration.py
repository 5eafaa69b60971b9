"""The correspondence between a test state and a training state (what `register` writes)."""

from typing import Literal

import numpy as np
from pydantic import Field, model_validator

from tsreg_cli.models.base import TsregModel
from tsreg_cli.models.tangent import TangentScaling

Space = Literal["tangent", "cartesian"]
Correspondence = Literal["posterior", "annealed", "tsm-rpm"]
CartesianDims = Literal["2d", "3d"]
Orientation = Literal["auto", "given"]
TangentDims = Literal["auto", "planar", "spatial"]

MAX_ITERATIONS = 1_000_000
# Kernel widths, weights and scales beyond these break the arithmetic (beta**2 under- or
# overflows near 1e-154 / 1e154) long before they mean anything for a rope or a cloth.
SCALE_RANGE = (1e-9, 1e9)
Kernel = Literal["dense", "low-rank", "identity"]
MEMORY_BUDGET_RANGE = (1 / 1024, 1024.0)  # GiB: 1 MiB to 1 TiB
DEFAULT_BUDGET_GIB = 2.0  # tsreg_cli.cpd.memory's (equal, tests/models; not imported: no numerics)


class RegistrationParams(TsregModel):
    """CPD and tangent-space parameters; the defaults are what the paper's authors ran.

    The paper's parameters (lambda 10, beta 1, w 0, 100 iterations, x = node index * 10, y =
    degrees) with the settings of the authors' code (kpaonaut/MSC_robot_manipulation), which the
    text does not mention: the reference CPD's ``cpd_register`` normalises both sets (each to zero
    mean and unit variance) unless told otherwise, the Cartesian baseline registers the table
    plane (x, y), and EM stops at a relative change of 1e-9. The text read literally is
    ``normalize=False, cartesian="3d"`` (tsreg's earlier defaults, with tol 1e-5).
    """

    lam: float = Field(
        10.0, ge=SCALE_RANGE[0], le=SCALE_RANGE[1], description="CPD regularisation weight lambda"
    )
    beta: float = Field(
        1.0,
        ge=SCALE_RANGE[0],
        le=SCALE_RANGE[1],
        description="width of the Gaussian kernel: normalised units, point-set units when not "
        "normalising",
    )
    w: float = Field(0.0, ge=0, lt=1, description="uniform outlier weight")
    max_iter: int = Field(100, ge=1, le=MAX_ITERATIONS, description="EM iteration cap")
    tol: float = Field(
        1e-9,
        gt=0,
        le=1,
        description="stop when the objective changes by less (relative; the authors' 1e-9, the "
        "reference CPD's default is 1e-5)",
    )
    normalize: bool = Field(
        True,
        description=(
            "register copies of both sets, each moved to zero mean and divided by its own RMS "
            "radius (the reference CPD's cpd_normalize, on by default in the authors' code); "
            "lam and beta are then in those units. False: the paper's text, raw point-set units"
        ),
    )
    correspondence: Correspondence = Field(
        "posterior",
        description=(
            "posterior: the paper's CPD posterior; annealed: CPD of normalised copies with sigma2 "
            "annealed geometrically down to a floor, so the posterior stays sharp for large "
            "bends; tsm-rpm: correspondence of a Cartesian registration, only angles mapped"
        ),
    )
    anneal_rate: float = Field(
        0.8, gt=0, le=1, description="annealed: sigma2 is multiplied by this each iteration"
    )
    sigma2_floor: float = Field(
        1.0,
        ge=0,
        le=SCALE_RANGE[1],
        description="annealed: sigma2 stops shrinking here (point-set units squared)",
    )
    low_rank: Literal["auto", "dense", "low-rank"] = Field(
        "auto",
        description=(
            "kernel of the CPD field: dense, a low-rank approximation (pivoted Cholesky), or "
            "auto: chosen by the kernel measured (identity to 1e-16: a diagonal M-step; low rank "
            "from 300 training points when the factor reaches its error bound at a rank cheaper "
            "than dense; else dense, if it fits in memory_budget)"
        ),
    )
    memory_budget: float = Field(
        DEFAULT_BUDGET_GIB,
        ge=MEMORY_BUDGET_RANGE[0],
        le=MEMORY_BUDGET_RANGE[1],
        description=(
            "GiB the CPD kernel may use: with the number of training points it decides dense or "
            "low rank and the automatic rank, the same on every machine (never the memory free "
            "at the time); a machine that cannot give what the chosen kernel needs refuses"
        ),
    )
    scaling: TangentScaling = TangentScaling()
    tangent: TangentDims = Field(
        "auto",
        description=(
            "tangent space: planar registers (index, yaw) and copies the test's heights (the "
            "paper); spatial registers (index, yaw, pitch) and integrates 3-D segment lengths, so "
            "lifted, draped and folded shapes keep their heights; auto is spatial only where a "
            "state is layered or leaves the table plane (tsreg_cli.tangent.spatial.needs_height)"
        ),
    )
    cartesian: CartesianDims = Field(
        "2d",
        description=(
            "Cartesian registration: 2d registers the nodes' (x, y) on the table plane and keeps "
            "every height (the authors' baseline); 3d registers (x, y, z) in metres"
        ),
    )
    orientation: Orientation = Field(
        "auto",
        description=(
            "auto: the test nodes may run the other way along the object; register both node "
            "orders (tangent space) or read the correspondence's ends (Cartesian) and keep the "
            "better; given: take the test nodes in the order they come"
        ),
    )
    prealign: bool = Field(
        False,
        description=(
            "first turn and shift the demonstration in the table plane by a rigid CPD of its "
            "state onto the test state (rotation and translation, no scaling: the authors' "
            "rigidCompensate, off in their runs)"
        ),
    )


class NonRigidField(TsregModel):
    """A fitted CPD displacement field f(p) = p + G(p, basis) W, in the registration's units."""

    beta: float = Field(gt=0)
    basis: list[list[float]] = Field(
        description="(B, D) kernel centres, normalised units: every training point for a dense "
        "or identity kernel, the pivots of the low-rank factor otherwise"
    )
    coefficients: list[list[float]] = Field(description="(B, D) W")
    source_mean: list[float] = Field(description="(D,) subtracted before the field")
    target_mean: list[float] = Field(description="(D,) added after the field")
    scale: float = Field(
        gt=0,
        description="training-side scale: u = (p - source_mean) / scale (1 when not normalised)",
    )
    target_scale: float = Field(
        gt=0,
        description="test-side scale: f(p) = v * target_scale + target_mean (the test set's own "
        "when each set is normalised on its own)",
    )

    @model_validator(mode="after")
    def _shapes_agree(self) -> "NonRigidField":
        d = len(self.source_mean)
        rows = {len(r) for r in self.basis} | {len(r) for r in self.coefficients}
        if len(self.basis) != len(self.coefficients) or rows != {d} or len(self.target_mean) != d:
            raise ValueError(
                f"basis and coefficients must both be (B, {d}) with B equal, and target_mean "
                f"({len(self.target_mean)},) must match source_mean ({d},)"
            )
        return self


ROW_SUM_TOLERANCE = 1e-9


class SparseCorrespondence(TsregModel):
    """The N_test x M_train correspondence C, row by row (CSR), only entries that carry weight.

    Row n (a test node) holds the training nodes ``indices[indptr[n]:indptr[n + 1]]`` with
    ``weights`` at the same positions: the CPD posterior p(m | x_n) of the final registration,
    renormalised over the training nodes (the outlier share drops out); entries below
    ``min_weight`` of their row were dropped and the rest renormalised, so each row sums to 1.
    Every other entry of C is 0.
    """

    shape: tuple[int, int] = Field(description="(N_test, M_train)")
    min_weight: float = Field(ge=0, lt=1, description="entries below this share were dropped")
    dropped: float = Field(
        ge=0, le=1, description="the largest share of one row dropped (before renormalising)"
    )
    indptr: list[int] = Field(description="(N + 1,) start of each row in indices and weights")
    indices: list[int] = Field(description="(nnz,) training node of each entry, ascending per row")
    weights: list[float] = Field(description="(nnz,) C[n, m], in (0, 1]")

    @model_validator(mode="after")
    def _csr_consistent(self) -> "SparseCorrespondence":
        n, m = self.shape
        ptr = np.asarray(self.indptr, dtype=np.int64)
        if n < 1 or m < 1 or ptr.shape != (n + 1,) or ptr[0] != 0:
            raise ValueError(f"indptr must hold N + 1 = {n + 1} offsets starting at 0")
        counts = np.diff(ptr)
        if np.any(counts < 1) or ptr[-1] != len(self.indices) or len(self.weights) != ptr[-1]:
            raise ValueError(
                "every row needs at least one entry and indptr must end at the number of "
                f"indices ({len(self.indices)}) and weights ({len(self.weights)})"
            )
        idx = np.asarray(self.indices, dtype=np.int64)
        if idx.size and (idx.min() < 0 or idx.max() >= m):
            raise ValueError(f"indices must be training nodes 0 .. {m - 1}")
        weights = np.asarray(self.weights, dtype=np.float64)
        if np.any(weights <= 0.0) or np.any(weights > 1.0):
            raise ValueError("weights must be in (0, 1]")
        sums = np.add.reduceat(weights, ptr[:-1])
        worst = int(np.argmax(np.abs(sums - 1.0)))
        if abs(sums[worst] - 1.0) > ROW_SUM_TOLERANCE:
            raise ValueError(f"row {worst} sums to {sums[worst]!r}, not 1")
        return self


class StateDigests(TsregModel):
    """SHA-256 of the nodes registered (float64, little-endian, row-major), to recognise them."""

    train_sha256: str = Field(pattern=r"^[0-9a-f]{64}$", description="the training state's nodes")
    test_sha256: str = Field(pattern=r"^[0-9a-f]{64}$", description="the test state's nodes")


class Registration(TsregModel):
    """CPD of a training state (moving, M nodes) onto a test state (target, N nodes)."""

    space: Space
    params: RegistrationParams
    iterations: int = Field(ge=0)
    converged: bool
    sigma2: float = Field(ge=0)
    kernel: Kernel = Field(
        "dense",
        description="the M-step's kernel, chosen by params.low_rank and params.memory_budget "
        "from the number of training points",
    )
    rank: int | None = Field(
        None,
        ge=1,
        description="the rank K of the low-rank kernel's factor (the field's basis holds its K "
        "pivots); null for a dense or identity kernel, and in files written before it was "
        "recorded",
    )
    correspondence: SparseCorrespondence
    moving: list[list[float]] = Field(
        description="(M, D) training points as registered (tangent points or nodes)"
    )
    transformed: list[list[float]] = Field(description="(M, D) the training points moved by f")
    field: NonRigidField = Field(description="the fitted map f, in the registered space's units")
    states: StateDigests | None = Field(
        None, description="the states registered, when known: warp refuses other states"
    )

    @model_validator(mode="after")
    def _shapes_agree(self) -> "Registration":
        m = len(self.moving)
        d = len(self.field.source_mean)
        if len(self.transformed) != m or {len(r) for r in (*self.moving, *self.transformed)} != {d}:
            raise ValueError(f"moving and transformed must both be (M, {d}), with M equal")
        if self.correspondence.shape[1] != m:
            raise ValueError(
                f"correspondence has {self.correspondence.shape[1]} training columns, "
                f"moving has {m} points"
            )
        if self.rank is not None and self.kernel != "low-rank":
            raise ValueError(
                f"rank {self.rank} is given for a {self.kernel} kernel (low-rank only)"
            )
        if self.rank is not None and len(self.field.basis) != self.rank:
            raise ValueError(
                f"a rank-{self.rank} kernel's field has {self.rank} pivots as its basis, this one "
                f"{len(self.field.basis)}"
            )
        return self
