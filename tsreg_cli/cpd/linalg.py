"""Solving the symmetric positive definite systems of the M-steps."""

import numpy as np

from tsreg_cli.arrays import FloatArray

LAPACK_FROM = 400
"""Systems from this size on are solved by Cholesky (scipy's LAPACK ``posv``); smaller ones by
numpy's LU solve, which costs less than importing scipy.linalg (~0.2 s) for the 50-200 node
systems of tangent-space registration."""


def spd_solve(system: FloatArray, rhs: FloatArray) -> FloatArray:
    """x (K, D) with ``system @ x = rhs``, system (K, K) symmetric positive definite.

    A large system that is not numerically positive definite (lam * sigma2 lost against the
    kernel's rounding) falls back to an LU solve.
    """
    if system.shape[0] >= LAPACK_FROM:
        from scipy.linalg import lapack

        _, x, info = lapack.dposv(system, rhs, lower=1, overwrite_a=0, overwrite_b=0)
        if info == 0:
            out: FloatArray = x
            return out
    return np.asarray(np.linalg.solve(system, rhs), dtype=np.float64)


def lower_transposed_solve(lower: FloatArray, rhs: FloatArray) -> FloatArray:
    """x with ``lower.T @ x = rhs``, lower (K, K) lower triangular and invertible."""
    return np.asarray(np.linalg.solve(lower.T, rhs), dtype=np.float64)
