"""Frozen results of a CPD registration and the transformations they carry.

Convention (Myronenko and Song): ``X`` (N, D) is the fixed target, ``Y`` (M, D) the moving set
whose points are the centroids of the Gaussian mixture; ``posterior[m, n] = p(m | x_n)``.
"""

from dataclasses import dataclass
from typing import NamedTuple

import numpy as np

from tsreg_cli.arrays import FloatArray
from tsreg_cli.cpd.kernel import gaussian_kernel
from tsreg_cli.cpd.options import KernelPath
from tsreg_cli.cpd.sparse import RowSparse
from tsreg_cli.cpd.validate import as_points
from tsreg_cli.errors import CpdError

_APPLY_BLOCK = 1 << 18  # kernel entries evaluated at once by DisplacementField.apply


def _checked(points: FloatArray, dim: int) -> FloatArray:
    arr = as_points(points, "points to transform")
    if arr.shape[1] != dim:
        raise CpdError(f"points to transform must have D={dim} coordinates, got shape {arr.shape}")
    return arr


@dataclass(frozen=True)
class Normalization:
    """Affine map between input units and the units the EM ran in.

    Moving-side points map as ``u = (p - source_mean) / scale``, working results come back as
    ``v * target_scale + target_mean``. Without normalisation both means are the target's mean
    (a shift only) and both scales are 1.0; with CPD's own, each mean is its own set's and the
    scale is common; a registration of sets normalised each on its own (the reference CPD's
    ``cpd_normalize``) composes to two scales.
    """

    source_mean: FloatArray  # (D,) mean of Y (or of X when not normalising)
    target_mean: FloatArray  # (D,) mean of X
    scale: float  # 1.0 when the registration did not normalise
    target_scale: float  # equal to scale unless the sets were normalised each on its own


@dataclass(frozen=True)
class RigidTransform:
    """``p -> scale * p @ rotation.T + translation`` in input units."""

    rotation: FloatArray  # (D, D), det +1
    translation: FloatArray  # (D,)
    scale: float

    def apply(self, points: FloatArray) -> FloatArray:
        """points : (K, D) float, input units -> (K, D)."""
        p = _checked(points, self.rotation.shape[0])
        moved: FloatArray = self.scale * p @ self.rotation.T + self.translation
        return moved


@dataclass(frozen=True)
class AffineTransform:
    """``p -> p @ matrix.T + translation`` in input units."""

    matrix: FloatArray  # (D, D)
    translation: FloatArray  # (D,)

    def apply(self, points: FloatArray) -> FloatArray:
        """points : (K, D) float, input units -> (K, D)."""
        p = _checked(points, self.matrix.shape[0])
        moved: FloatArray = p @ self.matrix.T + self.translation
        return moved


@dataclass(frozen=True)
class DisplacementField:
    """The non-rigid CPD map ``f(p) = p + G(p, basis) @ coefficients``, in normalised units.

    basis holds the kernel centres: all of the normalised Y for a dense registration, the
    pivot points of the kernel factor for a low-rank one.
    """

    beta: float  # kernel width, normalised units
    basis: FloatArray  # (B, D) kernel centres, normalised units
    coefficients: FloatArray  # (B, D) W
    normalization: Normalization

    def apply(self, points: FloatArray) -> FloatArray:
        """Move any points with the fitted field. points : (K, D) float, input units -> (K, D).

        Memory O(K D + block): the (K, B) kernel is evaluated a block of rows at a time.
        """
        norm = self.normalization
        u = (_checked(points, self.basis.shape[1]) - norm.source_mean) / norm.scale
        rows = max(1, _APPLY_BLOCK // max(1, self.basis.shape[0]))
        moved = np.empty_like(u)
        for start in range(0, u.shape[0], rows):
            block = u[start : start + rows]
            g = gaussian_kernel(block, self.basis, self.beta)
            moved[start : start + rows] = block + g @ self.coefficients
        out: FloatArray = moved * norm.target_scale + norm.target_mean
        return out


class RigidResult(NamedTuple):
    transformed: FloatArray  # (M, D) Y moved, input units
    posterior: FloatArray | None  # (M, N), None unless EmOptions.keep_posterior
    correspondence: RowSparse | None  # (N, M), None unless EmOptions asks for it
    sigma2: float  # input units squared
    iterations: int  # M-steps run
    converged: bool  # the tol criterion was met before max_iter
    objective: tuple[float, ...]  # iterations + 1 values: initial, then after each M-step
    transform: RigidTransform


class AffineResult(NamedTuple):
    transformed: FloatArray  # (M, D)
    posterior: FloatArray | None  # (M, N)
    correspondence: RowSparse | None  # (N, M)
    sigma2: float
    iterations: int
    converged: bool
    objective: tuple[float, ...]
    transform: AffineTransform


class NonRigidResult(NamedTuple):
    transformed: FloatArray  # (M, D)
    posterior: FloatArray | None  # (M, N)
    correspondence: RowSparse | None  # (N, M)
    sigma2: float
    iterations: int
    converged: bool
    objective: tuple[float, ...]
    transform: DisplacementField
    sigma2_start: float  # the initial sigma2, input units squared
    low_rank: int  # rank of the kernel approximation used, 0 when dense or identity
    kernel: KernelPath  # the M-step's kernel: "dense", "low-rank" or "identity" (NonRigidOptions)
    kernel_bound: float  # upper bound of |G - the kernel used|_2, working units (0: dense)
