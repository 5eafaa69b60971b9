"""`tsreg register` against a bare pycpd process: whole processes, measured in the same run.

Run: ``.venv/bin/python benchmarks/bench_cpd.py [--quick] [--runs R]`` (``make bench`` runs it).

What is compared, for each problem and for one BLAS thread and two (OPENBLAS_NUM_THREADS and
OMP_NUM_THREADS exported to both processes):

- the whole process a user waits for: ``tsreg register TRAIN TEST --space S --out F`` against
  ``python benchmarks/pycpd_process.py`` (json, numpy and pycpd 2.0.0 only, the same point sets
  and lam / beta / w), started the same way;
- at a fixed iteration count: tsreg first runs to its own convergence, then both run exactly
  that many iterations (tsreg ``--max-iter K --tol 1e-300``, pycpd ``tolerance=0``); at 5,000
  nodes both run 10 iterations (pycpd needs 5-10 s per iteration there), unless ``--full``;
- at equal ground-truth error: the mean distance of each process's moved training points to
  where they truly belong is printed for both (Cartesian problems), and for the tangent
  problem, whose truth is not known, the largest difference between the two results;
- wall and CPU time (user + system of the child, ``os.wait4``) and peak RSS of each whole
  process; runs alternate tsreg, pycpd, tsreg, ... and the table gives the min and the median.

The machine's load average is printed with every problem: other work on the same cores slows
both processes, so compare the ratios, which are measured side by side.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path
from typing import NamedTuple

import numpy as np

HERE = Path(__file__).resolve().parent
TSREG = Path(sys.executable).parent / "tsreg"
PYCPD = HERE / "pycpd_process.py"
LAM, BETA, W = 10.0, 1.0, 0.0  # tsreg's defaults (the paper's), given to pycpd as well
# pycpd's problem as the baseline process builds it: the sets as they are (no per-set
# normalisation), all three coordinates, the test's node order as given (tsreg's default
# also registers the reversed order in tangent space).
SAME_PROBLEM = ("--no-normalize", "--orientation", "given")
SLOW = 20.0  # s: a baseline run slower than this is run twice, not --runs times


class Problem(NamedTuple):
    name: str
    space: str
    train: np.ndarray  # (M, 3) metres
    test: np.ndarray  # (N, 3) metres
    truth: np.ndarray | None  # (M, 3) where each training node belongs; None: unknown
    fixed: int  # iterations for both at a fixed count; 0: tsreg's own count
    pycpd: bool  # whether the baseline is run at all


class Run(NamedTuple):
    wall: float  # s
    cpu: float  # s, user + system
    rss: float  # MiB, peak resident set


def run(args: Sequence[str | Path], threads: int) -> Run:
    env = dict(os.environ, OPENBLAS_NUM_THREADS=str(threads), OMP_NUM_THREADS=str(threads))
    start = time.perf_counter()
    child = subprocess.Popen(
        [str(a) for a in args], env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE
    )
    assert child.stderr is not None
    err = child.stderr.read()
    _, status, usage = os.wait4(child.pid, 0)
    wall = time.perf_counter() - start
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit(f"failed: {' '.join(map(str, args))}\n{err.decode()}")
    return Run(wall, usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024.0)


def save_nodes(path: Path, nodes: np.ndarray) -> None:
    state = {"kind": "rope", "frame_id": "world", "stamp_ns": 0, "nodes": nodes.tolist()}
    path.write_text(json.dumps(state), encoding="utf-8")


def rope(s: np.ndarray, phase: float, amplitude: float) -> np.ndarray:
    return np.column_stack(
        [0.3 + 0.5 * s, amplitude * np.sin(2 * np.pi * s + phase), np.full(s.size, 0.005)]
    )


def bend(points: np.ndarray) -> np.ndarray:
    """A smooth non-rigid motion of about 2 cm (the ground truth of the Cartesian problems)."""
    x, y, _ = points.T
    return points + np.column_stack(
        [0.02 * np.sin(6 * y) + 0.01, 0.015 * np.cos(5 * x) + 0.005, 0.01 * np.sin(4 * x)]
    )


def sheet(n: int, rng: np.random.Generator) -> np.ndarray:
    uv = rng.uniform(-1.0, 1.0, (n, 2))
    return np.column_stack(
        [0.55 + 0.2 * uv[:, 0], 0.2 * uv[:, 1], 0.01 + 0.03 * np.sin(np.pi * uv[:, 0])]
    )


def cartesian(name: str, train: np.ndarray, rng: np.random.Generator, **kw: int) -> Problem:
    truth = bend(train)
    test = (truth + rng.normal(0.0, 0.001, truth.shape))[rng.permutation(len(truth))]
    fixed, baseline = kw.get("fixed", 0), kw.get("pycpd", 1) > 0
    return Problem(name, "cartesian", train, test, truth, fixed, baseline)


def problems(quick: bool, full: bool) -> list[Problem]:
    rng = np.random.default_rng(20261215)
    s = np.linspace(0.0, 1.0, 200)
    train, test = rope(s, 0.0, 0.1), rope(s, 0.6, 0.07)
    out = [Problem("rope 200, tangent", "tangent", train, test, None, 0, True)]
    long_rope = rope(np.linspace(0.0, 1.0, 1500), 0.0, 0.1)
    out.append(cartesian("rope 1,500, cartesian, test permuted", long_rope, rng))
    if quick:
        return out
    volume = rng.uniform(-1.0, 1.0, (2000, 3)) * [0.1, 0.07, 0.04] + [0.55, 0.0, 0.05]
    out.append(cartesian("volume 2,000, cartesian", volume, rng))
    out.append(cartesian("cloth 5,000, cartesian", sheet(5000, rng), rng, fixed=0 if full else 10))
    out.append(cartesian("cloth 10,000, cartesian", sheet(10000, rng), rng, pycpd=0))
    return out


def registered(path: Path) -> tuple[np.ndarray, int]:
    data = json.loads(path.read_text(encoding="utf-8"))
    return np.asarray(data["transformed"], dtype=np.float64), int(data["iterations"])


def error(moved: np.ndarray, truth: np.ndarray) -> float:
    return float(np.linalg.norm(moved - truth, axis=1).mean())


def stats(values: list[float]) -> tuple[float, float]:
    return min(values), float(np.median(values))


class Row(NamedTuple):
    problem: Problem
    threads: int
    iterations: int
    ours: list[Run]
    theirs: list[Run]
    note: str


def measure(p: Problem, threads: int, runs: int, folder: Path) -> Row:
    train, test, out = folder / "train.json", folder / "test.json", folder / "reg.json"
    save_nodes(train, p.train)
    save_nodes(test, p.test)
    base = [TSREG, "register", train, test, "--space", p.space, "--out", out, *SAME_PROBLEM]
    if p.space == "cartesian":
        base += ["--cartesian", "3d"]
    run(base, threads)
    iterations = p.fixed or registered(out)[1]
    fixed = [*base, "--max-iter", str(iterations), "--tol", "1e-300"]
    baseline = [
        sys.executable,
        PYCPD,
        train,
        test,
        p.space,
        iterations,
        LAM,
        BETA,
        W,
        folder / "p.npy",
    ]
    ours: list[Run] = []
    theirs: list[Run] = []
    for k in range(runs):
        if k >= 2 and theirs and theirs[0].wall > SLOW:
            break  # two alternating runs of a baseline this slow are enough for min and median
        ours.append(run(fixed, threads))
        if p.pycpd:
            theirs.append(run(baseline, threads))
    moved, done = registered(out)
    assert done == iterations, (done, iterations)
    note = ""
    if p.pycpd:
        other = np.load(folder / "p.npy")
        if p.truth is not None:
            ours_mm, theirs_mm = 1e3 * error(moved, p.truth), 1e3 * error(other, p.truth)
            note = f"error tsreg {ours_mm:.3f} mm, pycpd {theirs_mm:.3f} mm"
        else:
            note = f"results differ by {float(np.abs(moved - other).max()):.2g} (tangent units)"
    elif p.truth is not None:
        ours_mm = 1e3 * error(moved, p.truth)
        note = f"error tsreg {ours_mm:.3f} mm (pycpd not run: ~2.5 GB and ~40 s per iteration)"
    return Row(p, threads, iterations, ours, theirs, note)


def print_row(r: Row) -> None:
    (ow, ow_med), (oc, _), (orss, _) = (stats([x[i] for x in r.ours]) for i in range(3))
    line = (
        f"{r.problem.name:<38} BLAS {r.threads} | {r.iterations:3d} it | tsreg wall "
        f"{ow:7.3f} / {ow_med:7.3f} s, cpu {oc:6.2f} s, {orss:6.0f} MiB"
    )
    if r.theirs:
        (tw, tw_med), (tc, _), (trss, _) = (stats([x[i] for x in r.theirs]) for i in range(3))
        line += (
            f" | pycpd {tw:7.2f} / {tw_med:7.2f} s, cpu {tc:6.2f} s, {trss:6.0f} MiB"
            f" | x{tw / ow:6.1f} (min) x{tw_med / ow_med:6.1f} (median), memory 1/{trss / orss:.1f}"
        )
    print(f"{line}\n    {r.note}; load {os.getloadavg()[0]:.1f}", flush=True)


def ratio(r: Row) -> tuple[float, float]:
    """Speed-up from the minima and from the medians of the alternating runs."""
    return (
        min(x.wall for x in r.theirs) / min(x.wall for x in r.ours),
        float(np.median([x.wall for x in r.theirs]) / np.median([x.wall for x in r.ours])),
    )


def verdict(goal: str, r: Row, measured: str, met: bool) -> None:
    print(
        f"  {goal:<32} {r.problem.name:<38} BLAS {r.threads}: {measured} -> "
        f"{'met' if met else 'NOT met'}"
    )


def goals(rows: list[Row]) -> None:
    print("\ngoals of issue 14 (whole process, same iterations; ratio = pycpd wall / tsreg wall):")

    def speed(prefix: str, target: float, label: str) -> None:
        for r in (r for r in rows if r.problem.name.startswith(prefix) and r.theirs):
            lo, med = ratio(r)
            verdict(label, r, f"x{lo:.1f} min, x{med:.1f} median", med >= target)

    speed("rope 200", 1.0, ">= 1x pycpd at 200 nodes")
    speed("rope 1,500", 10.0, ">= 10x at 1,000-2,000")
    speed("volume 2,000", 10.0, ">= 10x at 1,000-2,000")
    speed("cloth 5,000", 50.0, ">= 50x at 5,000")
    for r in (r for r in rows if r.problem.name.startswith("cloth 5,000") and r.theirs):
        share = min(x.rss for x in r.ours) / min(x.rss for x in r.theirs)
        verdict("<= 1/10 of pycpd peak memory", r, f"1/{1 / share:.1f}", share <= 0.1)
    for r in (r for r in rows if r.problem.name.startswith("cloth 10,000")):
        peak = max(x.rss for x in r.ours)
        verdict("10,000 x 10,000 in under 1 GB", r, f"{peak:.0f} MiB peak", peak < 1024)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="200 and 1,500 nodes only")
    parser.add_argument("--full", action="store_true", help="pycpd to tsreg's count at 5,000 too")
    parser.add_argument("--runs", type=int, default=3, help="alternating runs of each process")
    parser.add_argument("--only", default="", help="only the problems whose name starts so")
    args = parser.parse_args()
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    print(f"tsreg register vs a pycpd 2.0.0 process; {os.cpu_count()} cores, load {load}")
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        for p in problems(args.quick, args.full):
            if not p.name.startswith(args.only):
                continue
            runs = args.runs if p.fixed == 0 or not p.pycpd else max(1, args.runs - 1)
            for threads in (1, 2):
                rows.append(measure(p, threads, runs, Path(tmp)))
                print_row(rows[-1])
    goals(rows)


if __name__ == "__main__":
    main()
