"""What a registration will allocate, estimated before it allocates it, and the budget it plans in.

A dense non-rigid registration holds three M x M float64 arrays at once (the kernel G, the
M-step's system and LAPACK's factor of it); a low-rank one an M x K factor and its pivots'
K x K block; every E-step its blocks, one per thread. An M x N posterior only when asked for.

The kernel is chosen within a fixed memory budget (:data:`DEFAULT_BUDGET_GIB`, or the one the
registration is given), never within what the machine has free at the time: one input and one
set of options choose the same kernel, and so give the same result, on every machine. What the
machine has is only asked when the chosen kernel is about to be allocated
(:func:`ensure_available`): a machine that cannot give it refuses, it never changes the choice.
"""

import os

from tsreg_cli.errors import CpdError

FLOAT = 8  # bytes of a float64
DENSE_ARRAYS = 3  # G, the system, its Cholesky factor (M x M each)
GIB = 1 << 30

DEFAULT_BUDGET_GIB = 2.0
"""The memory budget of a CPD kernel, GiB, unless given (`--memory-budget`): within it the dense
kernel fits up to 9,459 moving points, and the automatic rank of a low-rank one is never capped
below ``MAX_AUTO_RANK`` under 134,000 points."""

DEFAULT_BUDGET = int(DEFAULT_BUDGET_GIB * GIB)
""":data:`DEFAULT_BUDGET_GIB` in bytes."""

HEADROOM = 0.8  # a machine can give this share of the memory it has available, not all of it


def budget_of(gib: float) -> int:
    """A budget of ``gib`` GiB, in bytes."""
    return int(gib * GIB)


def available_bytes() -> int:
    """Memory the system can give this process now (Linux MemAvailable), in bytes."""
    try:
        with open("/proc/meminfo", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("MemAvailable:"):
                    return int(line.split()[1]) * 1024
    except OSError:
        pass
    pages = os.sysconf("SC_AVPHYS_PAGES") if hasattr(os, "sysconf") else 0
    return int(pages * os.sysconf("SC_PAGE_SIZE")) if pages > 0 else 1 << 62


def ensure_available(need: int, what: str, budget: int) -> None:
    """Refuse (:class:`CpdError`) when this machine cannot give the ``need`` bytes of ``what``,
    which the ``budget`` allowed: the choice stays the budget's, only the machine says no."""
    available = available_bytes()
    if need > HEADROOM * available:
        raise CpdError(
            f"{what} needs {mib(need)} (within the memory budget of {mib(budget)}), but this "
            f"machine can give {mib(int(HEADROOM * available))} now ({HEADROOM:.0%} of the "
            f"{mib(available)} available): free memory, or give a smaller --memory-budget "
            "(it may choose another kernel, and so give another result)"
        )


def dense_bytes(M: int) -> int:
    """The dense non-rigid path's kernel and systems for M moving points."""
    return DENSE_ARRAYS * FLOAT * M * M


def low_rank_bytes(M: int, K: int) -> int:
    """The low-rank path's factor (M, K), its scaled copy and the K x K systems."""
    return FLOAT * (2 * M * K + 3 * K * K)


def largest_dense(budget: int) -> int:
    """The most moving points whose dense path fits in ``budget`` bytes."""
    return int((budget / (DENSE_ARRAYS * FLOAT)) ** 0.5)


def mib(n: int) -> str:
    """Bytes as a short human-readable size."""
    if n >= 1 << 30:
        return f"{n / (1 << 30):.1f} GiB"
    if n >= 1 << 20:
        return f"{n / (1 << 20):.0f} MiB"
    return f"{n / 1024:.0f} KiB" if n >= 1024 else f"{n} bytes"
