"""`tsreg register` against a bare pycpd process: whole processes, measured in the same run.

Run: ``.venv/bin/python benchmarks/bench_cpd.py [--quick] [--runs R]`` (``make bench`` runs it
and puts what it prints, Markdown, on docs/results/benchmarks.md).

What is compared, for each problem, on one core and on two:

- the whole process a user waits for: ``tsreg register TRAIN TEST --space S --out F`` against
  ``python benchmarks/pycpd_process.py`` (json, numpy and pycpd 2.0.0 only, the same point sets
  and lam / beta / w), started the same way;
- with the threads each side runs set, not assumed: both processes run on N cores (their CPU
  affinity, which is also what sets tsreg's E-step pool: one thread per available core,
  ``cpd.em.available_cores``) with N BLAS threads (OPENBLAS_NUM_THREADS, OMP_NUM_THREADS and
  MKL_NUM_THREADS exported to both). A probe started the same way reads what each side's
  libraries really got (threadpoolctl) and the E-step pool; the bench stops if any differs
  from N. Each row says the threads each side used: tsreg's E-step runs its pool only from
  ``PARALLEL_MIN_PAIRS`` exponents on (one thread below), and the CPU / wall column shows how
  many cores each process kept busy;
- at a fixed iteration count: tsreg first runs to its own convergence, then both run exactly
  that many iterations (tsreg ``--max-iter K --tol 1e-300``, pycpd ``tolerance=0``); at 5,000
  nodes both run 10 iterations (pycpd needs 5-10 s per iteration there), unless ``--full``;
- at equal ground-truth error: the mean distance of each process's moved training points to
  where they truly belong is printed for both (Cartesian problems), and for the tangent
  problem, whose truth is not known, the largest difference between the two results;
- wall and CPU time (user + system of the child, ``os.wait4``) and peak RSS of each whole
  process; runs alternate tsreg, pycpd, tsreg, ... and the table gives the min and the median.

Other work on the same cores slows both processes, so compare the ratios, which are measured
side by side; a goal verdict measured while other work shared the machine (benchmarks/results.py:
more than half a runnable task or busy core per core) says "loaded: verdict not valid".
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

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.results import Window, pinned, verdict, window

HERE = Path(__file__).resolve().parent
TSREG = Path(sys.executable).parent / "tsreg"
PYCPD = HERE / "pycpd_process.py"
LAM, BETA, W = 10.0, 1.0, 0.0  # tsreg's defaults (the paper's), given to pycpd as well
# pycpd's problem as the baseline process builds it: the sets as they are (no per-set
# normalisation), all three coordinates, the test's node order as given (tsreg's default
# also registers the reversed order in tangent space).
SAME_PROBLEM = ("--no-normalize", "--orientation", "given")
SLOW = 20.0  # s: a baseline run slower than this is run twice, not --runs times
THREADS = (1, 2)  # cores, E-step pool and BLAS threads of each side, per row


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


BLAS_ENV = ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS")


def environment(threads: int) -> dict[str, str]:
    return dict(os.environ, **dict.fromkeys(BLAS_ENV, str(threads)))


def run(args: Sequence[str | Path], threads: int) -> Run:
    """One whole process with ``threads`` BLAS threads (on the cores the caller pinned)."""
    start = time.perf_counter()
    child = subprocess.Popen(
        [str(a) for a in args],
        env=environment(threads),
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )
    assert child.stderr is not None
    err = child.stderr.read()
    _, status, usage = os.wait4(child.pid, 0)
    wall = time.perf_counter() - start
    if os.waitstatus_to_exitcode(status) != 0:
        raise SystemExit(f"failed: {' '.join(map(str, args))}\n{err.decode()}")
    return Run(wall, usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024.0)


# What each side's process really gets: its BLAS libraries' thread counts (threadpoolctl) and,
# for tsreg, the E-step pool (one thread per available core) and the size it is used from.
PROBE = """
import json
import numpy
{imports}
from threadpoolctl import threadpool_info
out = {{"blas": [[i["internal_api"], i["num_threads"]] for i in threadpool_info()
                if i["user_api"] == "blas"]}}
{extra}
print(json.dumps(out))
"""
TSREG_PROBE = PROBE.format(
    imports="import scipy.linalg\nfrom tsreg_cli.cpd.em import available_cores\n"
    "from tsreg_cli.cpd.estep import PARALLEL_MIN_PAIRS",
    extra='out["pool"] = available_cores()\nout["min_pairs"] = PARALLEL_MIN_PAIRS',
)
PYCPD_PROBE = PROBE.format(imports="import pycpd", extra="")


class Threads(NamedTuple):
    """The threads each side of a row really runs."""

    cores: list[int]  # the CPU affinity of both processes
    pool: int  # tsreg's E-step pool
    estep: int  # the threads tsreg's E-step runs this problem on (the pool, or 1 below its size)
    tsreg_blas: str  # each BLAS library tsreg's process loads, and its threads
    pycpd_blas: str

    def text(self) -> str:
        return (
            f"tsreg: E-step {self.estep} (pool {self.pool}), BLAS {self.tsreg_blas}; "
            f"pycpd: BLAS {self.pycpd_blas}"
        )


def _probe(code: str, threads: int) -> dict[str, object]:
    done = subprocess.run(
        [sys.executable, "-c", code],
        env=environment(threads),
        capture_output=True,
        text=True,
        check=True,
    )
    found: dict[str, object] = json.loads(done.stdout)
    return found


def _blas(found: dict[str, object], threads: int, side: str) -> str:
    libraries = found["blas"]
    assert isinstance(libraries, list)
    counts = {int(n) for _, n in libraries}
    if counts != {threads}:
        raise SystemExit(
            f"{side}: asked for {threads} BLAS threads, its libraries have {libraries}"
        )
    return " / ".join(f"{name} {n}" for name, n in libraries)


def probe(threads: int, cores: list[int], pairs: int) -> Threads:
    """The threads each side gets on ``cores`` with ``threads`` BLAS threads; stops the bench
    when any is not ``threads`` (the E-step pool included)."""
    ours, theirs = _probe(TSREG_PROBE, threads), _probe(PYCPD_PROBE, threads)
    pool, min_pairs = ours["pool"], ours["min_pairs"]
    assert isinstance(pool, int) and isinstance(min_pairs, int)
    if pool != threads:
        raise SystemExit(f"tsreg: asked for an E-step pool of {threads}, it has {pool}")
    estep = pool if pairs >= min_pairs else 1
    return Threads(
        cores, pool, estep, _blas(ours, threads, "tsreg"), _blas(theirs, threads, "pycpd")
    )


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
    moved: np.ndarray = points + np.column_stack(
        [0.02 * np.sin(6 * y) + 0.01, 0.015 * np.cos(5 * x) + 0.005, 0.01 * np.sin(4 * x)]
    )
    return moved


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
    used: Threads
    iterations: int
    ours: list[Run]
    theirs: list[Run]
    note: str
    load: Window


def measure(p: Problem, threads: int, runs: int, folder: Path) -> Row:
    train, test, out = folder / "train.json", folder / "test.json", folder / "reg.json"
    save_nodes(train, p.train)
    save_nodes(test, p.test)
    base: list[str | Path] = [TSREG, "register", train, test, "--space", p.space, "--out", out]
    base += SAME_PROBLEM
    if p.space == "cartesian":
        base += ["--cartesian", "3d"]
    with pinned(threads) as cores, window() as load:
        used = probe(threads, cores, len(p.train) * len(p.test))
        run(base, threads)
        iterations = p.fixed or registered(out)[1]
        fixed = [*base, "--max-iter", str(iterations), "--tol", "1e-300"]
        numbers = [str(x) for x in (iterations, LAM, BETA, W)]
        baseline: list[str | Path] = [sys.executable, PYCPD, train, test, p.space, *numbers]
        baseline.append(folder / "p.npy")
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
            note = f"{ours_mm:.3f} / {theirs_mm:.3f} mm"
        else:
            note = f"results differ by {float(np.abs(moved - other).max()):.2g} (tangent units)"
    elif p.truth is not None:
        note = f"{1e3 * error(moved, p.truth):.3f} mm (pycpd not run: ~2.5 GB, ~40 s per iteration)"
    return Row(p, threads, used, iterations, ours, theirs, note, load[0])


HEADER = ["problem: `tsreg register --space ...`", "iterations (n)", "cores (n)",
          "threads each side used", "tsreg wall, min / median (s)",
          "pycpd wall, min / median (s)", "ratio pycpd / tsreg, min / median (x)",
          "CPU / wall, tsreg / pycpd (cores)", "peak RSS, tsreg / pycpd (MiB)",
          "ground-truth error, tsreg / pycpd", "other work on the machine"]  # fmt: skip


def print_header() -> None:
    print("| " + " | ".join(HEADER) + " |")
    print("| " + " | ".join("---:" if h.endswith(")") else ":---" for h in HEADER) + " |")


def print_row(r: Row) -> None:
    (ow, ow_med), (oc, _), (orss, _) = (stats([x[i] for x in r.ours]) for i in range(3))
    cells = [r.problem.name + (f" ({r.problem.fixed} fixed)" if r.problem.fixed else ""),
             str(r.iterations), str(len(r.used.cores)), r.used.text(),
             f"{ow:.3f} / {ow_med:.3f}"]  # fmt: skip
    if r.theirs:
        (tw, tw_med), (tc, _), (trss, _) = (stats([x[i] for x in r.theirs]) for i in range(3))
        lo, med = ratio(r)
        cells += [
            f"{tw:.2f} / {tw_med:.2f}",
            f"{lo:.1f} / {med:.1f}",
            f"{oc / ow:.2f} / {tc / tw:.2f}",
            f"{orss:.0f} / {trss:.0f} (1/{trss / orss:.1f})",
        ]
    else:
        cells += ["not run", "-", f"{oc / ow:.2f} / -", f"{orss:.0f} / -"]
    loaded = r.load.loaded()
    cells += [r.note, f"loaded: {loaded}" if loaded else "none"]
    print("| " + " | ".join(cells) + " |", flush=True)


def ratio(r: Row) -> tuple[float, float]:
    """Speed-up from the minima and from the medians of the alternating runs."""
    return (
        min(x.wall for x in r.theirs) / min(x.wall for x in r.ours),
        float(np.median([x.wall for x in r.theirs]) / np.median([x.wall for x in r.ours])),
    )


def goal(label: str, r: Row, measured: str, met: bool) -> None:
    print(
        f"| {label} | {r.problem.name} | {len(r.used.cores)} | {r.used.text()} | {measured} | "
        f"{verdict(met, r.load)} |"
    )


def goals(rows: list[Row]) -> None:
    print("\nGoals of issue 14 (whole process, same iterations; ratio = pycpd wall / tsreg wall, "
          "from the medians):\n")  # fmt: skip
    print("| goal | problem | cores | threads each side used | measured | verdict |")
    print("| :--- | :--- | ---: | :--- | :--- | :--- |")

    def speed(prefix: str, target: float, label: str) -> None:
        for r in (r for r in rows if r.problem.name.startswith(prefix) and r.theirs):
            lo, med = ratio(r)
            goal(label, r, f"x{lo:.1f} min, x{med:.1f} median", med >= target)

    speed("rope 200", 1.0, ">= 1x pycpd at 200 nodes")
    speed("rope 1,500", 10.0, ">= 10x at 1,000-2,000")
    speed("volume 2,000", 10.0, ">= 10x at 1,000-2,000")
    speed("cloth 5,000", 50.0, ">= 50x at 5,000")
    for r in (r for r in rows if r.problem.name.startswith("cloth 5,000") and r.theirs):
        share = min(x.rss for x in r.ours) / min(x.rss for x in r.theirs)
        goal("<= 1/10 of pycpd peak memory", r, f"1/{1 / share:.1f}", share <= 0.1)
    for r in (r for r in rows if r.problem.name.startswith("cloth 10,000")):
        peak = max(x.rss for x in r.ours)
        goal("10,000 x 10,000 in under 1 GB", r, f"{peak:.0f} MiB peak", peak < 1024)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="200 and 1,500 nodes only")
    parser.add_argument("--full", action="store_true", help="pycpd to tsreg's count at 5,000 too")
    parser.add_argument("--runs", type=int, default=3, help="alternating runs of each process")
    parser.add_argument("--only", default="", help="only the problems whose name starts so")
    args = parser.parse_args()
    available = len(os.sched_getaffinity(0))
    print("`tsreg register` against a pycpd 2.0.0 process (`benchmarks/bench_cpd.py`): whole "
          "processes, wall time min / median of alternating runs, each side on the cores and "
          "with the threads its row gives.\n")  # fmt: skip
    print_header()
    rows, skipped = [], []
    with tempfile.TemporaryDirectory() as tmp:
        for p in problems(args.quick, args.full):
            if not p.name.startswith(args.only):
                continue
            runs = args.runs if p.fixed == 0 or not p.pycpd else max(1, args.runs - 1)
            for threads in THREADS:
                if threads > available:
                    skipped.append(f"{p.name} on {threads} cores")
                    continue
                rows.append(measure(p, threads, runs, Path(tmp)))
                print_row(rows[-1])
    if skipped:
        print(f"\nNot run ({available} core(s) available): {'; '.join(skipped)}.")
    goals(rows)


if __name__ == "__main__":
    main()
