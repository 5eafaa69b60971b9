"""The EM loop shared by rigid, affine and non-rigid CPD."""

import os
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Generic, NamedTuple, TypeVar

import numpy as np

from tsreg_cli.arrays import FloatArray
from tsreg_cli.cpd.estep import (
    NO_CAPTURE,
    PARALLEL_MIN_PAIRS,
    Capture,
    EStats,
    Target,
    Workers,
    expectation,
    prepare_target,
)
from tsreg_cli.cpd.options import EmOptions
from tsreg_cli.cpd.sparse import RowSparse
from tsreg_cli.errors import CpdError

ParamsT = TypeVar("ParamsT")

SIGMA2_MIN_RELATIVE = 1e-12
"""sigma2 never falls below this fraction of its initial value (an exact fit would reach 0)."""


class Update(NamedTuple, Generic[ParamsT]):
    """What an M-step returns: the model's parameters, the moved set and the prior's penalty."""

    params: ParamsT
    Z: FloatArray  # (M, D) moved set, working units
    penalty: float  # regulariser added to the objective (0 for rigid and affine)


MStep = Callable[[EStats, float], Update[ParamsT]]
Progress = Callable[[int, int], None]
"""Called as ``progress(iterations_done, max_iter)`` after each EM iteration."""


def no_progress(done: int, total: int) -> None:
    """The default progress callback: nothing to report to."""


class EmRun(NamedTuple, Generic[ParamsT]):
    params: ParamsT
    Z: FloatArray  # (M, D), working units
    sigma2: float  # working units
    posterior: FloatArray | None  # (M, N) of the final Z and sigma2, when asked for
    correspondence: RowSparse | None  # (N, M) of the final Z and sigma2, when asked for
    iterations: int
    converged: bool
    objective: tuple[float, ...]  # before the first M-step, then after each one


def initial_sigma2(X: FloatArray, Y: FloatArray) -> float:
    """The reference estimate ``sum_mn |x_n - y_m|^2 / (D M N)``, in O((M + N) D)."""
    N, D = X.shape
    M = Y.shape[0]
    cross = float(X.sum(axis=0) @ Y.sum(axis=0))
    total = M * float(np.sum(X * X)) + N * float(np.sum(Y * Y)) - 2.0 * cross
    return float(total / (D * M * N))


def start_sigma2(X: FloatArray, Y: FloatArray, options: EmOptions, scale: float) -> float:
    """Initial sigma2 in working units: options' value (input units) or the reference estimate."""
    if options.sigma2_init > 0.0:
        return options.sigma2_init / scale**2
    sigma2 = initial_sigma2(X, Y)
    if sigma2 <= 0.0:
        raise CpdError("X and Y are one and the same point repeated; there is nothing to register")
    return sigma2


def ml_sigma2(target: Target, Z: FloatArray, stats: EStats) -> float:
    """Maximum-likelihood variance of moved set Z (M, D) under the posterior summarised by stats."""
    xx = float(stats.Pt1 @ target.xx)
    zz = float(stats.P1 @ np.einsum("md,md->m", Z, Z))
    cross = float(np.vdot(Z, stats.PX))
    return float((xx - 2.0 * cross + zz) / (stats.Np * Z.shape[1]))


def available_cores() -> int:
    """CPU cores this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


@contextmanager
def workers_for(pairs: int, threads: int) -> Iterator[Workers | None]:
    """A thread pool for E-steps of ``pairs`` exponents, or None when one thread is better."""
    count = threads or available_cores()
    if count < 2 or pairs < PARALLEL_MIN_PAIRS:
        yield None
        return
    from concurrent.futures import ThreadPoolExecutor

    with ThreadPoolExecutor(count, thread_name_prefix="cpd-estep") as pool:
        yield Workers(pool, count)


def _capture(options: EmOptions) -> Capture:
    return Capture(
        posterior=options.keep_posterior,
        min_weight=options.correspondence_min_weight,
        max_per_row=options.correspondence_max_per_row,
    )


def _wants(capture: Capture) -> bool:
    return capture.posterior or capture.min_weight > 0.0


def run_em(
    X: FloatArray,
    Y: FloatArray,
    *,
    sigma2: float,
    sigma2_floor: float,
    options: EmOptions,
    initial: ParamsT,
    step: MStep[ParamsT],
    progress: Progress,
) -> EmRun[ParamsT]:
    """EM from Z = Y at ``sigma2`` (working units) until options' tolerance or iteration cap.

    What options ask to keep (posterior, correspondence) comes from the E-step of the final Z
    and sigma2: captured in it when it is known to be the last (the iteration cap), else
    computed once more with the same inputs after the loop.
    """
    floor = max(sigma2_floor, SIGMA2_MIN_RELATIVE * sigma2)
    target = prepare_target(X)
    wanted = _capture(options)
    with workers_for(X.shape[0] * Y.shape[0], options.threads) as workers:
        first = wanted if options.max_iter == 0 else NO_CAPTURE
        stats = expectation(target, Y, sigma2, options.w, first, workers)
        objective = [stats.nll]
        params, Z = initial, Y
        converged = False
        iterations = 0
        while iterations < options.max_iter:
            update = step(stats, sigma2)
            params, Z = update.params, update.Z
            if options.anneal_rate < 1.0:
                sigma2 = sigma2 * options.anneal_rate
            else:
                sigma2 = ml_sigma2(target, Z, stats)
            sigma2 = max(sigma2, floor)
            keep = wanted if iterations + 1 == options.max_iter else NO_CAPTURE
            stats = expectation(target, Z, sigma2, options.w, keep, workers)
            iterations += 1
            objective.append(stats.nll + update.penalty)
            progress(iterations, options.max_iter)
            if abs(objective[-1] - objective[-2]) <= options.tol * abs(objective[-1]):
                converged = True
                break
        if _wants(wanted) and not last_captured(stats, wanted):
            stats = expectation(target, Z, sigma2, options.w, wanted, workers)
    return EmRun(
        params,
        Z,
        sigma2,
        stats.posterior,
        stats.correspondence,
        iterations,
        converged,
        tuple(objective),
    )


def last_captured(stats: EStats, wanted: Capture) -> bool:
    """Whether stats already hold what was wanted."""
    has_posterior = stats.posterior is not None or not wanted.posterior
    has_matches = stats.correspondence is not None or wanted.min_weight == 0.0
    return has_posterior and has_matches
