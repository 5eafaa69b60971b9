"""Which M-step the non-rigid registration runs: the kernel measured, memory estimated first.

The kernel's structure decides, not M alone: a kernel that is the identity to 1e-16 (points
many beta apart) needs no system at all; one whose pivoted-Cholesky residual (an upper bound of
its spectrum's tail) reaches rank_tol at a rank where the factor is cheaper than the dense solve
takes the low-rank path; the rest are dense, when they fit in the memory budget.

The choice is a function of the moving points and the options alone (the budget is one of them,
``NonRigidOptions.memory_budget``), never of the memory free when it runs; the machine is asked
only whether it can give what the choice allocates (memory.ensure_available), and refuses if not.
"""

import math
from typing import NamedTuple

import numpy as np

from tsreg_cli.arrays import FloatArray
from tsreg_cli.cpd.lowrank import KernelFactor, pivoted_cholesky
from tsreg_cli.cpd.memory import (
    dense_bytes,
    ensure_available,
    largest_dense,
    low_rank_bytes,
    mib,
)
from tsreg_cli.cpd.options import LOW_RANK_MIN_POINTS, MAX_AUTO_RANK, KernelPath, NonRigidOptions
from tsreg_cli.errors import CpdError

IDENTITY_BOUND = 1e-16
"""The kernel counts as the identity when every row's off-diagonal sum is provably below this."""
_REACH_EXPONENT = 60.0  # pairs farther apart than beta sqrt(2 * 60) have G < exp(-60) ~ 9e-27
_MAX_NEAR_PAIRS = 8  # per point; more near pairs than this and the kernel is not the identity


class KernelChoice(NamedTuple):
    path: KernelPath
    factor: KernelFactor | None  # the low-rank factor, for that path
    bound: float  # upper bound of |G - the kernel used|_2 (0 for dense)


def identity_bound(Y: FloatArray, beta: float) -> float:
    """An upper bound of ``|G - I|_2`` for the kernel of Y (M, D), or inf when it is not small.

    Gershgorin: |G - I|_2 <= max_i sum_{j != i} G_ij. Pairs closer than ``beta sqrt(120)`` along
    the principal axis are summed exactly; every other pair has G_ij < exp(-60).
    """
    M = Y.shape[0]
    centred = Y - Y.mean(axis=0)
    _, vectors = np.linalg.eigh(centred.T @ centred)
    u = np.sort(Y @ vectors[:, -1])
    order = np.argsort(Y @ vectors[:, -1], kind="stable")
    reach = beta * math.sqrt(2.0 * _REACH_EXPONENT)
    hi = np.searchsorted(u, u + reach, side="right")
    counts = hi - np.arange(M) - 1  # later neighbours within reach along the axis
    if int(counts.sum()) > _MAX_NEAR_PAIRS * M:
        return math.inf
    first = np.repeat(np.arange(M), counts)
    second = first + 1 + (np.arange(first.size) - np.repeat(np.cumsum(counts) - counts, counts))
    a, b = Y[order[first]], Y[order[second]]
    g = np.exp(-np.sum((a - b) ** 2, axis=1) / (2.0 * beta * beta))
    rows = np.bincount(first, weights=g, minlength=M) + np.bincount(second, weights=g, minlength=M)
    return float(rows.max(initial=0.0) + M * math.exp(-_REACH_EXPONENT))


def auto_rank(M: int, budget: int) -> int:
    """The automatic rank cap: M / 4, MAX_AUTO_RANK, and what fits in ``budget`` bytes."""
    fits = int(budget / (8 * 2 * M)) if M else 0
    return max(1, min(M // 4, MAX_AUTO_RANK, fits))


def _refuse_dense(M: int, budget: int) -> CpdError:
    return CpdError(
        f"the dense kernel for M={M} moving points needs {mib(dense_bytes(M))} "
        f"(3 M x M float64 arrays) and the memory budget is {mib(budget)}: use the low-rank "
        f"kernel (about {mib(low_rank_bytes(M, auto_rank(M, budget)))}), a larger budget, or "
        f"at most M={largest_dense(budget)} points for the dense one"
    )


def _dense(M: int, budget: int) -> KernelChoice:
    ensure_available(dense_bytes(M), f"the dense kernel for M={M} moving points", budget)
    return KernelChoice("dense", None, 0.0)


def choose_kernel(Y: FloatArray, nonrigid: NonRigidOptions) -> KernelChoice:
    """The M-step for moving set Y (M, D), working units (see NonRigidOptions.low_rank), within
    ``nonrigid.memory_budget``: the same for the same Y and options on any machine, or a
    :class:`CpdError` when this machine cannot give the memory the choice needs."""
    M = Y.shape[0]
    budget = nonrigid.memory_budget
    dense_fits = dense_bytes(M) <= budget
    if nonrigid.low_rank == "dense":
        if not dense_fits:
            raise _refuse_dense(M, budget)
        return _dense(M, budget)
    cap = nonrigid.rank or auto_rank(M, budget)
    if low_rank_bytes(M, cap) > budget:
        raise CpdError(
            f"a rank-{cap} kernel factor for M={M} moving points needs "
            f"{mib(low_rank_bytes(M, cap))} and the memory budget is {mib(budget)}: choose a "
            "lower rank or a larger budget"
        )
    factor_of = f"a rank-{cap} kernel factor for M={M} moving points"
    if nonrigid.low_rank == "low-rank":
        ensure_available(low_rank_bytes(M, cap), factor_of, budget)
        factor = pivoted_cholesky(Y, nonrigid.beta, cap, nonrigid.rank_tol)
        return KernelChoice("low-rank", factor, factor.residual_trace)
    bound = identity_bound(Y, nonrigid.beta)
    if bound <= IDENTITY_BOUND:
        return KernelChoice("identity", None, bound)
    if M >= LOW_RANK_MIN_POINTS or not dense_fits:
        ensure_available(low_rank_bytes(M, cap), factor_of, budget)
        factor = pivoted_cholesky(Y, nonrigid.beta, cap, nonrigid.rank_tol, give_up=dense_fits)
        if factor.reached(nonrigid.rank_tol) or not dense_fits:
            return KernelChoice("low-rank", factor, factor.residual_trace)
    return _dense(M, budget)
