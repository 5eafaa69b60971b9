"""One CPD E-step at 5,000 x 5,000 against its floor, the exponentials alone, in the same run.

Run: ``.venv/bin/python benchmarks/bench_estep.py`` (``make bench`` runs it). BLAS runs one
thread (the environment before numpy loads, and threadpoolctl), in each E-step thread.

The floor is numpy's ``exp`` over the 25 M exponents of one E-step, in cache-sized blocks
(every E-step must evaluate them). The E-step (tsreg_cli.cpd.estep.expectation) is timed on
one thread and on two, at three sigma2 of a registration of a cloth-like sheet: the first
(every pair counts), a middle one and a late one (pairs below exp(-100) skipped). float32 exp
is timed as well: it would be worth its rounding only if it were faster. Each case is repeated,
alternating with the floor, and the table gives min and median.
"""

import os

# BLAS: one thread in each E-step thread, set before numpy loads (and by threadpoolctl below)
os.environ["OMP_NUM_THREADS"] = "1"
os.environ["OPENBLAS_NUM_THREADS"] = "1"
os.environ["MKL_NUM_THREADS"] = "1"

import sys
import time
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from functools import partial
from pathlib import Path

import numpy as np
from threadpoolctl import threadpool_limits

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.results import blas_threads, cores, verdict, window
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


Case = Callable[[], object]


def row(
    label: str, sigma2: float, cases: dict[str, Case], pairs: int
) -> tuple[list[str], dict[str, float]]:
    """One table line's cells, and the ratio of each E-step to the floor (min against min)."""
    result = timed(cases)
    f = result["floor"]
    cells = [f"{sigma2:.3g} ({label})", f"{100 * pairs / (N * M):.0f}",
             f"{f[0]:.1f} / {f[1]:.1f}", f"{result['floor32'][0]:.1f}"]  # fmt: skip
    for key in ("one", "two"):
        if key in result:
            t = result[key]
            cells += [f"{t[0]:.1f} / {t[1]:.1f}", f"{t[0] / f[0]:.2f}"]
        else:
            cells += ["not run (1 core)", "-"]
    return cells, {k: result[k][0] / f[0] for k in ("one", "two") if k in result}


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
    two_cores = cores() >= 2
    goal: dict[str, float] = {}
    with (
        window() as load,
        threadpool_limits(limits=1, user_api="blas"),
        ThreadPoolExecutor(2) as pool,
    ):
        print(
            f"One E-step of {N} x {M} points, D = 3, w = 0 (`benchmarks/bench_estep.py`), against "
            "its floor: numpy's exp over the same exponents, in the same run; times in ms, min / "
            f"median of {REPEATS} alternating repeats. E-step threads: 1 (no pool) and 2 (a pool "
            f"of 2, `cpd.estep.Workers`); BLAS threads: {blas_threads()} (threadpoolctl).\n"
        )
        print(
            "| sigma2 | pairs counted (%) | floor (ms) | float32 exp (ms) | E-step, 1 thread (ms) "
            "| against the floor (x) | E-step, 2 threads (ms) | against the floor (x) |"
        )
        print("| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
        two = Workers(pool, 2)
        for label, sigma2 in (("first", start), ("middle", 1e-2), ("late", 1e-4)):
            cases: dict[str, Case] = {
                "floor": floor,
                "floor32": floor32,
                "one": partial(expectation, target, Y, sigma2, 0.0),
            }
            if two_cores:
                cases["two"] = partial(expectation, target, Y, sigma2, 0.0, workers=two)
            pairs = expectation(target, Y, sigma2, 0.0).pairs
            cells, ratios = row(label, sigma2, cases, pairs)
            print("| " + " | ".join(cells) + " |", flush=True)
            if label == "first":
                goal = ratios
    print("\nGoal of issue 14, an E-step within 2x of its floor (every pair counted):\n")
    print("| E-step threads | measured | verdict |")
    print("| :--- | :--- | :--- |")
    for key, ratio in goal.items():
        name = {"one": "1", "two": "2"}[key]
        print(f"| {name} | {ratio:.2f}x the floor | {verdict(ratio <= 2.0, load[0])} |")


if __name__ == "__main__":
    main()
