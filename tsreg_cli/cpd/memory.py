"""What a registration will allocate, estimated before it allocates it.

A dense non-rigid registration holds three M x M float64 arrays at once (the kernel G, the
M-step's system and LAPACK's factor of it); a low-rank one an M x K factor and its pivots'
K x K block; every E-step its blocks, one per thread. An M x N posterior only when asked for.
"""

import os

FLOAT = 8  # bytes of a float64
DENSE_ARRAYS = 3  # G, the system, its Cholesky factor (M x M each)
HEADROOM = 0.8  # plan for this share of the memory available, not all of it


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


def budget_bytes() -> int:
    """The share of the available memory a registration plans to use."""
    return int(HEADROOM * available_bytes())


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
    return f"{n / (1 << 20):.0f} MiB"
