"""A low-rank factor of the Gaussian kernel, ``G ~ L L^T``, by greedy pivoted Cholesky.

Pivoted Cholesky needs only the K chosen columns of G, so it costs O(M K^2) time and O(M K)
memory (a truncated eigendecomposition needs products with all of G, O(M^2 K)). Its
approximation is the Nystrom one on the pivots, ``G[:, S] G[S, S]^-1 G[S, :]``: exact on the
pivot rows and columns, and for a smooth kernel its error falls as fast as the spectrum does.
The residual ``G - L L^T`` is positive semi-definite and its diagonal is tracked, so
``trace(G - L L^T)`` (an upper bound of its spectral norm) is known exactly.
"""

from typing import NamedTuple

import numpy as np
from numpy.typing import NDArray

from tsreg_cli.arrays import FloatArray
from tsreg_cli.cpd.kernel import kernel_column
from tsreg_cli.cpd.linalg import lower_transposed_solve

NDArrayInt = NDArray[np.intp]


class KernelFactor(NamedTuple):
    L: FloatArray  # (M, K)
    pivots: NDArrayInt  # (K,) indices into Y, in order of selection
    residual_trace: float  # trace(G - L L^T) >= its largest eigenvalue

    def reached(self, rank_tol: float) -> bool:
        """Whether the mean residual diagonal is within rank_tol."""
        return bool(self.residual_trace <= rank_tol * self.L.shape[0])


def _out_of_reach(residuals: list[float], k: int, cap: int, goal: float) -> bool:
    """Whether the residual's decay so far says the goal is not met within cap columns.

    Called at k = 32, 64, 128, ...: the decay over the last k/2 columns, continued
    geometrically, predicts how many more are needed.
    """
    now, before = residuals[k], residuals[k // 2]
    if now <= goal or before <= now:
        return before <= now
    per_column = np.log(before / now) / (k - k // 2)
    return bool(k + np.log(now / goal) / per_column > 1.5 * cap)


def pivoted_cholesky(
    Y: FloatArray, beta: float, max_rank: int, rank_tol: float, *, give_up: bool = False
) -> KernelFactor:
    """Factor of the kernel of Y (M, D), rank <= max_rank, stopping at rank_tol (see options).

    give_up : stop early when the residual's measured decay says rank_tol is out of reach
        within max_rank (the caller then takes the dense path); the factor returned is partial.
    """
    M = Y.shape[0]
    cap = min(max_rank, M)
    goal = rank_tol * M
    L = np.zeros((M, cap))
    residual = np.ones(M)  # diag(G - L L^T); G has a unit diagonal
    traces = [float(M)]
    pivots: list[int] = []
    for k in range(cap):
        if traces[-1] <= goal:
            break
        if give_up and k >= 32 and k & (k - 1) == 0 and _out_of_reach(traces, k, cap, goal):
            break
        p = int(np.argmax(residual))
        column = kernel_column(Y, p, beta)
        column -= L[:, :k] @ L[p, :k]
        column /= np.sqrt(residual[p])
        L[:, k] = column
        residual -= column * column
        residual[p] = 0.0
        np.maximum(residual, 0.0, out=residual)
        pivots.append(p)
        traces.append(float(residual.sum()))
    K = len(pivots)
    return KernelFactor(L[:, :K].copy(), np.asarray(pivots, dtype=np.intp), traces[-1])


def pivot_coefficients(factor: KernelFactor, a: FloatArray) -> FloatArray:
    """Coefficients c (K, D) with ``G(Y, Y[pivots]) c = L a``: the field on the pivot points.

    L = G[:, S] L[S]^-T with L[S] lower triangular, so c = L[S]^-T a.
    """
    lower = factor.L[factor.pivots]
    return lower_transposed_solve(lower, a)
