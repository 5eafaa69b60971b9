"""One CPD E-step at 5,000 x 5,000 against its floor, the exponentials alone, in the same run.

Run: ``.venv/bin/python benchmarks/bench_estep.py`` (``make bench`` runs it on one BLAS thread).

The floor is numpy's ``exp`` over the 25 M exponents of one E-step, in cache-sized blocks
(every E-step must evaluate them). The E-step (tsreg_cli.cpd.estep.expectation) is timed on
one thread and on two, at three sigma2 of a registration of a cloth-like sheet: the first
(every pair counts), a middle one and a late one (pairs below exp(-100) skipped). float32 exp
is timed as well: it would be worth its rounding only if it were faster. Each case is repeated,
alternating with the floor, and the table gives min and median.
"""

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor

import numpy as np

from tsreg_cli.cpd.em import initial_sigma2
from tsreg_cli.cpd.estep import BLOCK_ELEMENTS, Workers, expectation, prepare_target

N = M = 5000
REPEATS = 9


def timed(cases: dict[str, Callable[[], object]]) -> dict[str, tuple[float, float]]:
    """min and median wall time (ms) of each case, the cases alternating."""
    times: dict[str, list[float]] = {name: [] for name in cases}
    for _ in range(REPEATS):
        for name, case in cases.items():
            start = time.perf_counter()
            case()
            times[name].append(1e3 * (time.perf_counter() - start))
    return {name: (min(t), float(np.median(t))) for name, t in times.items()}


def main() -> None:
    rng = np.random.default_rng(5)
    uv = rng.uniform(-1.0, 1.0, (N, 2))
    X = np.column_stack([uv, 0.3 * np.sin(2.0 * uv[:, 0])])
    Y = X[rng.permutation(N)[:M]] + rng.normal(0.0, 0.02, (M, 3)) + 0.05
    Y -= X.mean(axis=0)
    X -= X.mean(axis=0)
    target = prepare_target(X)
    rows = BLOCK_ELEMENTS // M
    block = np.full((rows, M), -3.0)
    block32 = block.astype(np.float32)
    out, out32 = np.empty_like(block), np.empty_like(block32)

    def floor() -> None:
        for _ in range(0, N, rows):
            np.exp(block, out=out)

    def floor32() -> None:
        for _ in range(0, N, rows):
            np.exp(block32, out=out32)

    start = initial_sigma2(X, Y)
    goal: list[str] = []
    print(f"E-step {N} x {M}, D=3, w=0; load {os.getloadavg()[0]:.1f}; times in ms, min / median")
    with ThreadPoolExecutor(2) as pool:
        two = Workers(pool, 2)
        for label, sigma2 in (("first", start), ("middle", 1e-2), ("late", 1e-4)):
            pairs = expectation(target, Y, sigma2, 0.0).pairs
            result = timed(
                {
                    "floor": floor,
                    "floor32": floor32,
                    "one": lambda s=sigma2: expectation(target, Y, s, 0.0),
                    "two": lambda s=sigma2: expectation(target, Y, s, 0.0, workers=two),
                }
            )
            f = result["floor"]
            print(
                f"sigma2 {sigma2:8.3g} ({label}, {pairs / (N * M):4.0%} of pairs): floor "
                f"{f[0]:5.1f} / {f[1]:5.1f} (float32 exp {result['floor32'][0]:5.1f}) | one thread "
                f"{result['one'][0]:5.1f} / {result['one'][1]:5.1f} = {result['one'][0] / f[0]:.2f}"
                f"x floor | two threads {result['two'][0]:5.1f} / {result['two'][1]:5.1f} = "
                f"{result['two'][0] / f[0]:.2f}x floor",
                flush=True,
            )
            if label == "first":
                for name, key in (("one thread", "one"), ("two threads", "two")):
                    ratio = result[key][0] / f[0]
                    verdict = "met" if ratio <= 2.0 else "NOT met"
                    goal.append(f"{name} {ratio:.2f}x the floor -> {verdict}")
    print(f"goal of issue 14, an E-step within 2x of its floor (every pair): {'; '.join(goal)}")


if __name__ == "__main__":
    main()
