"""Affine CPD (any linear map plus translation), any dimension D."""

from typing import Any, NamedTuple

import numpy as np

from tsreg_cli.arrays import FloatArray
from tsreg_cli.cpd.em import MStep, Progress, Update, no_progress, run_em, start_sigma2
from tsreg_cli.cpd.estep import EStats
from tsreg_cli.cpd.frame import working_frame
from tsreg_cli.cpd.options import DEFAULT_EM_OPTIONS, EmOptions
from tsreg_cli.cpd.result import AffineResult, AffineTransform
from tsreg_cli.cpd.rigid import cross_covariance, weighted_means
from tsreg_cli.cpd.validate import check_pair, check_spans


class _Affine(NamedTuple):
    matrix: FloatArray  # (D, D)
    translation: FloatArray  # (D,)


def _affine_step(X: FloatArray, Y: FloatArray) -> MStep[_Affine]:
    def step(stats: EStats, sigma2: float) -> Update[_Affine]:
        mu_x, mu_y = weighted_means(X, Y, stats)
        A = cross_covariance(Y, stats, mu_x, mu_y)
        yc = Y - mu_y
        ypy = (yc * stats.P1[:, None]).T @ yc  # (D, D), symmetric positive definite
        B = np.asarray(np.linalg.solve(ypy, A.T).T, dtype=np.float64)  # B = A ypy^-1
        t = mu_x - B @ mu_y
        return Update(_Affine(B, t), Y @ B.T + t, 0.0)

    return step


def register_affine(
    X: Any, Y: Any, *, options: EmOptions = DEFAULT_EM_OPTIONS, progress: Progress = no_progress
) -> AffineResult:
    """Affine CPD of moving set Y (M, D) onto target X (N, D), any units.

    Y must span all D dimensions (at least D + 1 points, not all on one hyperplane).
    """
    x, y = check_pair(X, Y, "affine", lambda d: d + 1)
    check_spans(y, "Y (moving set)", "affine")
    frame = working_frame(x, y, options.normalize)
    norm = frame.normalization
    D = x.shape[1]
    run = run_em(
        frame.X,
        frame.Y,
        sigma2=start_sigma2(frame.X, frame.Y, options, norm.scale),
        sigma2_floor=options.sigma2_floor / norm.scale**2,
        options=options,
        initial=_Affine(np.eye(D), np.zeros(D)),
        step=_affine_step(frame.X, frame.Y),
        progress=progress,
    )
    B, t = run.params
    translation = norm.scale * t + norm.target_mean - B @ norm.source_mean
    transform = AffineTransform(matrix=B, translation=translation)
    return AffineResult(
        transformed=transform.apply(y),
        posterior=run.posterior,
        correspondence=run.correspondence,
        sigma2=run.sigma2 * norm.scale**2,
        iterations=run.iterations,
        converged=run.converged,
        objective=run.objective,
        transform=transform,
    )
