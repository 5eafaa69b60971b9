"""Options of a CPD registration, checked when they are made."""

import math
from dataclasses import dataclass
from typing import Literal

from tsreg_cli.cpd.memory import DEFAULT_BUDGET
from tsreg_cli.errors import CpdError

LowRankChoice = Literal["auto", "dense", "low-rank"]
KernelPath = Literal["dense", "low-rank", "identity"]

LOW_RANK_MIN_POINTS = 300
"""``low_rank="auto"`` tries the low-rank kernel from this many moving points (M) on."""

MAX_AUTO_RANK = 1000
"""The automatic rank cap: pivoted Cholesky reads its M x K factor once per column."""


def _finite(name: str, value: float) -> None:
    if not math.isfinite(value):
        raise CpdError(f"{name} must be a finite number, got {value!r}")


def _check_counts(max_per_row: int, threads: int) -> None:
    for name, value in (("correspondence_max_per_row", max_per_row), ("threads", threads)):
        if isinstance(value, bool) or not isinstance(value, int) or value < 0:
            raise CpdError(f"{name} must be an integer >= 0, got {value!r}")


@dataclass(frozen=True)
class EmOptions:
    """How the EM iterations of every CPD variant run.

    w : weight of the uniform outlier component, 0 <= w < 1.
    max_iter : cap on M-steps (0 returns the initial alignment).
    tol : stop when the relative change of the objective, ``|L - L_prev| / |L|``, is <= tol
        (the reference CPD rule); 0 runs all ``max_iter`` iterations.
    normalize : register zero-mean copies divided by one common scale (the RMS distance of all
        points to their own set's mean), so lam/beta/tol mean the same in any units; every result
        is mapped back to input units. One scale for both sets (reference CPD uses one per set)
        keeps the sets' relative size, which is physical for ropes and cloth.
    keep_posterior : True also returns the dense (M, N) posterior of the final alignment
        (memory O(M N)); False (the default) never forms it (memory O((M + N) D + blocks)).
    correspondence_min_weight : > 0 also returns the sparse correspondence p(m | x_n)
        renormalised over m (N, M) of the final alignment, entries >= this share of their row.
    correspondence_max_per_row : > 0 keeps at most this many (the largest) entries per row.
    threads : threads sharing the E-step's blocks; 0 means one per available core.
    anneal_rate : 1 is the maximum-likelihood sigma2 update; in (0, 1) is deterministic
        annealing, ``sigma2 <- max(sigma2 * anneal_rate, sigma2_floor)`` at each iteration.
    sigma2_floor : lower bound of sigma2, input units squared (0: none but a tiny positive one).
    sigma2_init : initial sigma2, input units squared; 0 means the reference estimate
        ``sum_mn |x_n - y_m|^2 / (D M N)``.
    """

    w: float = 0.0
    max_iter: int = 100
    tol: float = 1e-5
    normalize: bool = False
    keep_posterior: bool = False
    correspondence_min_weight: float = 0.0
    correspondence_max_per_row: int = 0
    threads: int = 0
    anneal_rate: float = 1.0
    sigma2_floor: float = 0.0
    sigma2_init: float = 0.0

    def __post_init__(self) -> None:
        for name in ("w", "tol", "anneal_rate", "sigma2_floor", "sigma2_init"):
            _finite(name, getattr(self, name))
        _finite("correspondence_min_weight", self.correspondence_min_weight)
        if not 0.0 <= self.correspondence_min_weight < 1.0:
            raise CpdError(
                "correspondence_min_weight must be in [0, 1) (0: no correspondence), got "
                f"{self.correspondence_min_weight}"
            )
        _check_counts(self.correspondence_max_per_row, self.threads)
        if not 0.0 <= self.w < 1.0:
            raise CpdError(f"w (outlier weight) must be in [0, 1), got {self.w}")
        if isinstance(self.max_iter, bool) or not isinstance(self.max_iter, int):
            raise CpdError(f"max_iter must be an integer, got {self.max_iter!r}")
        if self.max_iter < 0:
            raise CpdError(f"max_iter must be >= 0, got {self.max_iter}")
        if self.tol < 0.0:
            raise CpdError(f"tol must be >= 0, got {self.tol}")
        if not 0.0 < self.anneal_rate <= 1.0:
            raise CpdError(f"anneal_rate must be in (0, 1], got {self.anneal_rate}")
        if self.sigma2_floor < 0.0:
            raise CpdError(f"sigma2_floor must be >= 0, got {self.sigma2_floor}")
        if self.sigma2_init < 0.0:
            raise CpdError(
                f"sigma2_init must be >= 0 (0: estimate from the data), got {self.sigma2_init}"
            )


@dataclass(frozen=True)
class NonRigidOptions:
    """The coherence prior of non-rigid CPD.

    lam : regularisation weight lambda > 0 (larger: smoother, stiffer motion).
    beta : Gaussian kernel width > 0, in the units the EM runs in (normalised ones when
        ``EmOptions.normalize``).
    low_rank : "dense" solves the exact M x M system each iteration (O(M^3)); "low-rank" uses a
        rank-K factor ``G ~ L L^T`` of the kernel from pivoted Cholesky (O(M K^2) once, O(M K^2)
        per iteration); "auto" measures the kernel first: when its off-diagonal entries are
        provably below 1e-16 of the diagonal (points many beta apart, as in tangent space) the
        M-step is the exact diagonal one (O(M)); else, from LOW_RANK_MIN_POINTS (300) on, the
        low-rank path when the factor reaches ``rank_tol`` within the rank at which it stays
        cheaper than dense (it stops early when the residual's measured decay says it will
        not); else dense. A dense path that would not fit in ``memory_budget`` is never taken
        by auto, and refused with the sizes that would fit when asked for.
    rank : largest rank K of the low-rank factor; 0 means min(M // 4, MAX_AUTO_RANK) (beyond
        M / 4 the factor costs about as much as the dense solve), within ``memory_budget``.
    rank_tol : the factor stops growing once ``trace(G - L L^T) <= rank_tol * M``; since the
        residual is positive semi-definite this also bounds its spectral norm. The registered
        points move about linearly in that error (about 10 * rank_tol * M times the size of
        the data, measured; tests/cpd/test_lowrank.py).
    memory_budget : bytes the kernel may use. With M and the options it decides the kernel and
        the automatic rank, so that the choice (and the result) is the same on every machine;
        the memory free at the time is asked only before the chosen kernel is allocated, and a
        machine that cannot give it refuses (memory.ensure_available).
    """

    lam: float = 2.0
    beta: float = 2.0
    low_rank: LowRankChoice = "auto"
    rank: int = 0
    rank_tol: float = 1e-9
    memory_budget: int = DEFAULT_BUDGET

    def __post_init__(self) -> None:
        for name in ("lam", "beta", "rank_tol"):
            _finite(name, getattr(self, name))
        if self.lam <= 0.0:
            raise CpdError(f"lam (regularisation weight) must be > 0, got {self.lam}")
        if self.beta <= 0.0:
            raise CpdError(f"beta (kernel width) must be > 0, got {self.beta}")
        if self.low_rank not in ("auto", "dense", "low-rank"):
            raise CpdError(f"low_rank must be 'auto', 'dense' or 'low-rank', got {self.low_rank!r}")
        if isinstance(self.rank, bool) or not isinstance(self.rank, int) or self.rank < 0:
            raise CpdError(f"rank must be an integer >= 0 (0: automatic), got {self.rank!r}")
        if self.rank_tol <= 0.0:
            raise CpdError(f"rank_tol must be > 0, got {self.rank_tol}")
        budget = self.memory_budget
        if isinstance(budget, bool) or not isinstance(budget, int) or budget <= 0:
            raise CpdError(f"memory_budget must be a number of bytes > 0, got {budget!r}")


DEFAULT_EM_OPTIONS = EmOptions()
DEFAULT_NONRIGID_OPTIONS = NonRigidOptions()
