"""The correspondence between a test state and a training state (what `register` writes)."""

from typing import Literal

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
            "auto (low rank from 1000 training points on)"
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
    basis: list[list[float]] = Field(description="(M, D) kernel centres, normalised units")
    coefficients: list[list[float]] = Field(description="(M, D) W")
    source_mean: list[float] = Field(description="(D,) subtracted before the field")
    target_mean: list[float] = Field(description="(D,) added after the field")
    scale: float = Field(gt=0, description="normalisation scale (1 when not normalised)")

    @model_validator(mode="after")
    def _shapes_agree(self) -> "NonRigidField":
        d = len(self.source_mean)
        rows = {len(r) for r in self.basis} | {len(r) for r in self.coefficients}
        if len(self.basis) != len(self.coefficients) or rows != {d} or len(self.target_mean) != d:
            raise ValueError(
                f"basis and coefficients must both be (M, {d}) with M equal, and target_mean "
                f"({len(self.target_mean)},) must match source_mean ({d},)"
            )
        return self


class Registration(TsregModel):
    """CPD of a training state (moving, M nodes) onto a test state (target, N nodes)."""

    space: Space
    params: RegistrationParams
    iterations: int = Field(ge=0)
    converged: bool
    sigma2: float = Field(ge=0)
    correspondence: list[list[float]] = Field(description="N_test x M_train, each row sums to 1")
    transformed: list[list[float]] = Field(description="(M, D) training points moved by f")
    field: NonRigidField | None = Field(None, description="the fitted field (cartesian space)")

    @model_validator(mode="after")
    def _rows_stochastic(self) -> "Registration":
        widths = {len(r) for r in self.correspondence}
        if len(widths) != 1:
            raise ValueError(f"correspondence rows have different lengths {sorted(widths)}")
        for i, row in enumerate(self.correspondence):
            if any(v < 0 for v in row) or abs(sum(row) - 1.0) > 1e-6:
                raise ValueError(f"correspondence row {i} must be non-negative and sum to 1")
        return self
