"""Non-rigid CPD with the Gaussian coherence prior, dense or with a low-rank kernel.

Dense M-step: ``(diag(P1) G + lam sigma2 I) W = P X - diag(P1) Y`` is solved in its symmetric
form: with ``s = sqrt(P1)``, ``(diag(s) G diag(s) + lam sigma2 I) V = diag(1/s) (P X - diag(P1) Y)``
and ``W = diag(s) V``, a positive definite system for Cholesky that stays defined when some P1
are tiny. Identity M-step (a kernel that is I to 1e-16, choice.py): the system is diagonal,
``W = (P X - diag(P1) Y) / (P1 + lam sigma2)``. Low-rank M-step: with ``G ~ L L^T``
(lowrank.py) the displacement is ``L a`` and the prior ``|a|^2``, so each iteration solves the
K x K system
``(L^T diag(P1) L + lam sigma2 I) a = L^T (P X - diag(P1) Y)`` (the Woodbury reduction).
"""

from typing import Any

import numpy as np

from tsreg_cli.arrays import FloatArray
from tsreg_cli.cpd.choice import KernelChoice, choose_kernel
from tsreg_cli.cpd.em import MStep, Progress, Update, no_progress, run_em, start_sigma2
from tsreg_cli.cpd.estep import EStats
from tsreg_cli.cpd.frame import to_input, working_frame
from tsreg_cli.cpd.kernel import gaussian_kernel
from tsreg_cli.cpd.linalg import spd_solve
from tsreg_cli.cpd.lowrank import pivot_coefficients
from tsreg_cli.cpd.memory import FLOAT, ensure_available, mib
from tsreg_cli.cpd.options import (
    DEFAULT_EM_OPTIONS,
    DEFAULT_NONRIGID_OPTIONS,
    EmOptions,
    NonRigidOptions,
)
from tsreg_cli.cpd.result import DisplacementField, NonRigidResult
from tsreg_cli.cpd.validate import check_pair
from tsreg_cli.errors import CpdError


def _dense_step(Y: FloatArray, G: FloatArray, lam: float) -> MStep[FloatArray]:
    M = Y.shape[0]
    diag = np.arange(M)
    tiny = np.finfo(np.float64).tiny

    def step(stats: EStats, sigma2: float) -> Update[FloatArray]:
        s = np.sqrt(np.maximum(stats.P1, tiny))
        rhs = (stats.PX - stats.P1[:, None] * Y) / s[:, None]
        system = G * s[:, None]
        system *= s[None, :]
        system[diag, diag] += lam * sigma2
        W: FloatArray = s[:, None] * spd_solve(system, rhs)
        GW = G @ W
        return Update(W, Y + GW, 0.5 * lam * float(np.einsum("md,md->", W, GW)))

    return step


def _low_rank_step(Y: FloatArray, L: FloatArray, lam: float) -> MStep[FloatArray]:
    K = L.shape[1]
    diag = np.arange(K)

    def step(stats: EStats, sigma2: float) -> Update[FloatArray]:
        rhs = L.T @ (stats.PX - stats.P1[:, None] * Y)
        system = L.T @ (stats.P1[:, None] * L)
        system[diag, diag] += lam * sigma2
        a = spd_solve(system, rhs)
        return Update(a, Y + L @ a, 0.5 * lam * float(np.einsum("kd,kd->", a, a)))

    return step


def _identity_step(Y: FloatArray, lam: float) -> MStep[FloatArray]:
    def step(stats: EStats, sigma2: float) -> Update[FloatArray]:
        W = (stats.PX - stats.P1[:, None] * Y) / (stats.P1 + lam * sigma2)[:, None]
        return Update(W, Y + W, 0.5 * lam * float(np.einsum("md,md->", W, W)))

    return step


def _m_step(
    kernel: KernelChoice, Y: FloatArray, nonrigid: NonRigidOptions
) -> tuple[MStep[FloatArray], FloatArray]:
    """The M-step of the chosen kernel and its initial (zero) coefficients."""
    M, D = Y.shape
    if kernel.path == "identity":
        return _identity_step(Y, nonrigid.lam), np.zeros((M, D))
    if kernel.factor is None:
        G = gaussian_kernel(Y, Y, nonrigid.beta)
        return _dense_step(Y, G, nonrigid.lam), np.zeros((M, D))
    L = kernel.factor.L
    return _low_rank_step(Y, L, nonrigid.lam), np.zeros((L.shape[1], D))


def _check_posterior_fits(N: int, M: int, options: EmOptions, budget: int) -> None:
    if not options.keep_posterior:
        return
    need = 2 * FLOAT * N * M  # the posterior and its sorted working copy
    if need > budget:
        raise CpdError(
            f"keeping the {M} x {N} posterior needs {mib(need)} and the memory budget is "
            f"{mib(budget)}: do not keep it (the sparse correspondence holds what carries weight)"
        )
    ensure_available(need, f"keeping the {M} x {N} posterior", budget)


def register_nonrigid(
    X: Any,
    Y: Any,
    *,
    options: EmOptions = DEFAULT_EM_OPTIONS,
    nonrigid: NonRigidOptions = DEFAULT_NONRIGID_OPTIONS,
    progress: Progress = no_progress,
) -> NonRigidResult:
    """Non-rigid CPD of moving set Y (M, D) onto target X (N, D), any units, any D.

    ``transform.apply(points)`` moves any (K, D) points with the fitted field, in input units;
    on Y it gives ``transformed``. ``low_rank`` of the result is the kernel rank used, 0 if dense.
    """
    x, y = check_pair(X, Y, "non-rigid", lambda d: 2)
    frame = working_frame(x, y, options.normalize)
    norm = frame.normalization
    Yw = frame.Y
    _check_posterior_fits(x.shape[0], y.shape[0], options, nonrigid.memory_budget)
    kernel = choose_kernel(Yw, nonrigid)
    factor = kernel.factor
    step, initial = _m_step(kernel, Yw, nonrigid)
    sigma2 = start_sigma2(frame.X, Yw, options, norm.scale)
    run = run_em(
        frame.X,
        Yw,
        sigma2=sigma2,
        sigma2_floor=options.sigma2_floor / norm.scale**2,
        options=options,
        initial=initial,
        step=step,
        progress=progress,
    )
    if factor is None:
        basis, coefficients, rank = Yw, run.params, 0
    else:
        basis = Yw[factor.pivots]
        coefficients = pivot_coefficients(factor, run.params)
        rank = factor.L.shape[1]
    field = DisplacementField(
        beta=nonrigid.beta, basis=basis, coefficients=coefficients, normalization=norm
    )
    return NonRigidResult(
        transformed=to_input(run.Z, norm),
        posterior=run.posterior,
        correspondence=run.correspondence,
        sigma2=run.sigma2 * norm.scale**2,
        iterations=run.iterations,
        converged=run.converged,
        objective=run.objective,
        transform=field,
        sigma2_start=sigma2 * norm.scale**2,
        low_rank=rank,
        kernel=kernel.path,
        kernel_bound=kernel.bound,
    )
