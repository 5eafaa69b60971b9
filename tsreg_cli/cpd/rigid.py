"""Rigid CPD (rotation, translation, optional isotropic scale), any dimension D."""

from typing import Any, NamedTuple

import numpy as np

from tsreg_cli.arrays import FloatArray
from tsreg_cli.cpd.em import MStep, Progress, Update, no_progress, run_em, start_sigma2
from tsreg_cli.cpd.estep import EStats
from tsreg_cli.cpd.frame import working_frame
from tsreg_cli.cpd.options import DEFAULT_EM_OPTIONS, EmOptions
from tsreg_cli.cpd.result import RigidResult, RigidTransform
from tsreg_cli.cpd.validate import check_pair


class _Rigid(NamedTuple):
    rotation: FloatArray  # (D, D)
    translation: FloatArray  # (D,)
    scale: float


def weighted_means(X: FloatArray, Y: FloatArray, stats: EStats) -> tuple[FloatArray, FloatArray]:
    """Posterior-weighted means of X (N, D) and Y (M, D)."""
    return (stats.Pt1 @ X) / stats.Np, (stats.P1 @ Y) / stats.Np


def cross_covariance(
    Y: FloatArray, stats: EStats, mu_x: FloatArray, mu_y: FloatArray
) -> FloatArray:
    """``sum_mn P_mn (x_n - mu_x)(y_m - mu_y)^T`` (D, D), from the E-step summary."""
    a: FloatArray = stats.PX.T @ Y - stats.Np * np.outer(mu_x, mu_y)
    return a


def _rigid_step(X: FloatArray, Y: FloatArray, with_scale: bool) -> MStep[_Rigid]:
    D = X.shape[1]

    def step(stats: EStats, sigma2: float) -> Update[_Rigid]:
        mu_x, mu_y = weighted_means(X, Y, stats)
        A = cross_covariance(Y, stats, mu_x, mu_y)
        U, S, Vt = np.linalg.svd(A)
        C = np.ones(D)
        C[-1] = np.sign(np.linalg.det(U @ Vt)) or 1.0
        R = (U * C) @ Vt
        s = 1.0
        if with_scale:
            yc = Y - mu_y
            ypy = float(stats.P1 @ np.einsum("md,md->m", yc, yc))
            s = float(S @ C) / ypy
        t = mu_x - s * (R @ mu_y)
        return Update(_Rigid(R, t, s), s * Y @ R.T + t, 0.0)

    return step


def register_rigid(
    X: Any,
    Y: Any,
    *,
    options: EmOptions = DEFAULT_EM_OPTIONS,
    scale: bool = True,
    progress: Progress = no_progress,
) -> RigidResult:
    """Rigid CPD of moving set Y (M, D) onto target X (N, D), any units.

    Returns ``transformed = transform.apply(Y)`` (M, D), the posterior (M, N) of the final
    alignment, and sigma2 in input units squared; ``scale=False`` fixes the scale at 1.
    """
    x, y = check_pair(X, Y, "rigid", lambda d: max(2, d))
    frame = working_frame(x, y, options.normalize)
    norm = frame.normalization
    sq = norm.scale**2
    sigma2 = start_sigma2(frame.X, frame.Y, options, norm.scale)
    D = x.shape[1]
    run = run_em(
        frame.X,
        frame.Y,
        sigma2=sigma2,
        sigma2_floor=options.sigma2_floor / sq,
        options=options,
        initial=_Rigid(np.eye(D), np.zeros(D), 1.0),
        step=_rigid_step(frame.X, frame.Y, scale),
        progress=progress,
    )
    # p -> u = (p - ym) / k, u -> s R u + t (working), back: v * k + xm; the k cancel in s.
    R, t, s = run.params
    translation = norm.scale * t + norm.target_mean - s * (R @ norm.source_mean)
    transform = RigidTransform(rotation=R, translation=translation, scale=s)
    return RigidResult(
        transformed=transform.apply(y),
        posterior=run.posterior,
        correspondence=run.correspondence,
        sigma2=run.sigma2 * sq,
        iterations=run.iterations,
        converged=run.converged,
        objective=run.objective,
        transform=transform,
    )
