"""The generated pages under docs/results/: one header, one atomic write, the machine and its load.

Every measured number the documentation shows comes from a script that writes its page here
(`make experiments`, `make fold`, `make bench`, ``benchmarks/extract_accuracy.py``); nobody
copies a number by hand. A page starts with what wrote it, from which commit, when, on which
machine and under which load::

    page = Page("make bench", "Benchmarks")   # at the start: the load, the clock
    ...                                        # measure
    page.write(RESULTS / "benchmarks.md", body)  # header + body, atomically

Load. ``os.getloadavg()`` counts this run's own work (a benchmark that keeps one core busy for a
minute lifts the 1-minute average of an idle machine to about 0.6), so whether *other* work
shared the machine is judged from what is not ours: the runnable tasks of other processes at
the start and at the end (``/proc/loadavg``, sampled for half a second, less the sampler) and
the CPU time the machine spent on other processes in between (``/proc/stat`` less this process
and its children). A measurement during which other work used more than
:data:`LOADED_PER_CORE` of the cores is *loaded*, and a goal verdict taken on it says so
instead of "met" or "NOT met".
"""

from __future__ import annotations

import datetime as dt
import os
import platform
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "docs" / "results"
LOADED_PER_CORE = 0.5
"""Other work above this many runnable tasks (or busy cores) per core makes a measurement loaded."""

_SAMPLES, _INTERVAL = 10, 0.05  # /proc/loadavg samples for one reading of the runnable tasks


def commit(root: Path = ROOT) -> str:
    """``git rev-parse HEAD`` of the checkout at ``root``, ``+dirty`` when a tracked file
    differs from it (the pages of docs/results/ aside: writing them is not a change of code)."""
    try:
        head = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True, check=True
        ).stdout.strip()
        changed = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no", "--", ".", ":!docs/results"],
            cwd=root,
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown (not a git checkout)"
    return head + ("+dirty" if changed else "")


def cores() -> int:
    """Cores this process may run on (its affinity), as tsreg's E-step counts them."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


def _cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text(encoding="utf-8").splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or platform.machine()


def _memory_gib() -> float | None:
    try:
        for line in Path("/proc/meminfo").read_text(encoding="utf-8").splitlines():
            if line.startswith("MemTotal:"):
                return int(line.split()[1]) / 2**20
    except OSError:
        pass
    return None


def blas() -> str:
    """The BLAS libraries loaded in this process and their thread counts (threadpoolctl)."""
    import numpy as np
    from threadpoolctl import threadpool_info

    libraries = [
        f"{i.get('internal_api', '?')} {i.get('version', '?')} ({i.get('num_threads', '?')} "
        f"threads, {Path(str(i.get('filepath', ''))).name})"
        for i in threadpool_info()
        if i.get("user_api") == "blas"
    ]
    return f"numpy {np.__version__}; BLAS " + ("; ".join(libraries) or "none found")


def blas_threads() -> str:
    """Each loaded BLAS library's thread count now, as threadpoolctl reads it."""
    from threadpoolctl import threadpool_info

    found = [
        f"{i.get('internal_api', '?')} {i.get('num_threads', '?')}"
        for i in threadpool_info()
        if i.get("user_api") == "blas"
    ]
    return ", ".join(found) or "no BLAS loaded"


@contextmanager
def single_core() -> Iterator[str]:
    """The block on one core with one BLAS thread: what "on one core" means on the page.

    The affinity sets tsreg's E-step pool (one thread per available core) and keeps every other
    pool (open3d's, say) on the one core; threadpoolctl limits each loaded BLAS to one thread.
    Yields the label to print: the threads each pool really has.
    """
    from threadpoolctl import threadpool_limits

    from tsreg_cli.cpd.em import available_cores

    with pinned(1), threadpool_limits(limits=1, user_api="blas"):
        yield (
            f"1 core (affinity); tsreg E-step pool {available_cores()} thread; BLAS threads: "
            f"{blas_threads()}"
        )


def machine() -> str:
    """CPU model, cores (and how many this process may use), memory, Python, numpy and BLAS."""
    memory = _memory_gib()
    total = os.cpu_count() or 1
    mine = cores()
    return (
        f"{_cpu_model()}, {total} cores{'' if mine == total else f' ({mine} available)'}, "
        f"{f'{memory:.1f} GiB' if memory is not None else 'memory unknown'} memory; "
        f"Python {platform.python_version()} ({sys.platform}); {blas()}"
    )


def _runnable_others() -> float | None:
    """Mean runnable tasks of other processes (``/proc/loadavg`` field 4 less this sampler)."""
    counts = []
    for _ in range(_SAMPLES):
        try:
            fields = Path("/proc/loadavg").read_text(encoding="ascii").split()
        except OSError:
            return None
        counts.append(max(int(fields[3].split("/")[0]) - 1, 0))
        time.sleep(_INTERVAL)
    return sum(counts) / len(counts)


def _busy_seconds() -> float | None:
    """CPU seconds the whole machine has spent busy since boot (``/proc/stat``), or None."""
    try:
        first = Path("/proc/stat").read_text(encoding="ascii").split("\n", 1)[0].split()
    except OSError:
        return None
    user, nice, system, _idle, _iowait, irq, softirq, steal = (int(x) for x in first[1:9])
    return (user + nice + system + irq + softirq + steal) / os.sysconf("SC_CLK_TCK")


def _own_seconds() -> float:
    """CPU seconds of this process and of its children that have been waited for."""
    t = os.times()
    return t.user + t.system + t.children_user + t.children_system


@dataclass(frozen=True)
class Reading:
    """The machine's load at one moment."""

    average: tuple[float, float, float]  # os.getloadavg(): this run's own work included
    others: float | None  # runnable tasks of other processes
    clock: float  # time.perf_counter()
    busy: float | None  # machine CPU seconds since boot
    own: float  # CPU seconds of this process and its waited-for children

    @classmethod
    def now(cls) -> Reading:
        others = _runnable_others()
        return cls(os.getloadavg(), others, time.perf_counter(), _busy_seconds(), _own_seconds())

    def text(self) -> str:
        avg = ", ".join(f"{x:.2f}" for x in self.average)
        runnable = (
            "" if self.others is None else f", other processes' runnable tasks {self.others:.1f}"
        )
        return f"load average {avg}{runnable}"


@dataclass(frozen=True)
class Window:
    """A measurement from ``start`` to ``end``: was the machine shared with other work?"""

    start: Reading
    end: Reading
    cores: int

    @property
    def seconds(self) -> float:
        return self.end.clock - self.start.clock

    @property
    def others_busy(self) -> float | None:
        """Mean cores other processes kept busy in between (None where /proc/stat is missing)."""
        if self.start.busy is None or self.end.busy is None or self.seconds <= 0:
            return None
        other = (self.end.busy - self.start.busy) - (self.end.own - self.start.own)
        return max(other, 0.0) / self.seconds

    def loaded(self) -> str:
        """Why the measurement was loaded ('' when it was not): other work above
        :data:`LOADED_PER_CORE` per core at the start, at the end or in between."""
        limit = LOADED_PER_CORE * self.cores
        reasons = []
        for when, reading in (("start", self.start), ("end", self.end)):
            others = reading.others
            if others is None:  # no /proc: the load average is all there is
                if reading.average[0] > limit:
                    reasons.append(f"load average {reading.average[0]:.2f} at the {when}")
            elif others > limit:
                reasons.append(f"{others:.1f} other runnable tasks at the {when}")
        busy = self.others_busy
        if busy is not None and busy > limit:
            reasons.append(f"other processes kept {busy:.1f} cores busy")
        return "; ".join(reasons)

    def text(self) -> str:
        busy = self.others_busy
        during = "" if busy is None else f"; other processes kept {busy:.2f} cores busy in between"
        return f"at the start {self.start.text()}; at the end {self.end.text()}{during}"


@contextmanager
def window() -> Iterator[list[Window]]:
    """``with window() as w: ...`` measures the load around the block; ``w[0]`` afterwards."""
    found: list[Window] = []
    start = Reading.now()
    yield found
    found.append(Window(start, Reading.now(), cores()))


def verdict(met: bool, during: Window | Sequence[Window]) -> str:
    """'met' or 'NOT met', or 'loaded: verdict not valid (...)' when any window was loaded."""
    windows = [during] if isinstance(during, Window) else list(during)
    reasons = [w.loaded() for w in windows if w.loaded()]
    if reasons:
        return (
            f"loaded: verdict not valid ({'met' if met else 'NOT met'} as measured; "
            f"{'; '.join(dict.fromkeys(reasons))})"
        )
    return "met" if met else "NOT met"


@contextmanager
def pinned(threads: int) -> Iterator[list[int]]:
    """Run the block (and every process it starts) on ``threads`` of this process's cores.

    tsreg's E-step pool is one thread per available core (``cpd.em.available_cores``: the
    affinity), so this is what sets it for a ``tsreg`` process; BLAS pools are set by the
    caller. Yields the cores; raises ValueError when fewer are available.
    """
    allowed = sorted(os.sched_getaffinity(0))
    if threads > len(allowed):
        raise ValueError(f"{threads} cores asked for, {len(allowed)} available")
    chosen = allowed[:threads]
    os.sched_setaffinity(0, chosen)
    try:
        yield chosen
    finally:
        os.sched_setaffinity(0, allowed)


def atomic_write(path: Path, text: str) -> None:
    """Write ``text`` to ``path`` through a temporary file in its folder and one rename."""
    path.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
    try:
        with os.fdopen(fd, "w", encoding="utf-8", newline="\n") as fh:
            fh.write(text)
        os.replace(tmp, path)
    except BaseException:
        Path(tmp).unlink(missing_ok=True)
        raise


GENERATED = "<!-- generated by {command}: do not edit; run it again to update this page -->"


class Page:
    """A page under docs/results/: made at the start of a measurement, written at its end."""

    def __init__(self, command: str, title: str, *, deterministic: bool = False) -> None:
        """``deterministic``: the page's numbers do not depend on the machine's load (the
        header still gives it, but flags nothing)."""
        self.command = command
        self.title = title
        self.deterministic = deterministic
        self.commit = commit()
        self.date = dt.datetime.now(dt.UTC).replace(microsecond=0)
        self.start = Reading.now()

    def header(self, end: Reading) -> str:
        took = end.clock - self.start.clock
        span = Window(self.start, end, cores())
        date = self.date.isoformat().replace("+00:00", " UTC")
        rows = [
            ("written by", f"`{self.command}`"),
            ("commit", f"`{self.commit}`"),
            ("date", f"{date}; the script took {took:.0f} s"),
            ("machine", machine()),
            ("load", span.text()),
        ]
        loaded = span.loaded()
        if self.deterministic:
            rows[-1] = ("load", span.text() + " (the numbers on this page do not depend on it)")
        elif loaded:
            rows.append(("loaded", f"yes ({loaded}): a goal verdict measured loaded says so"))
        return "\n".join(
            [
                GENERATED.format(command=self.command),
                "",
                f"# {self.title}",
                "",
                "| | |",
                "| :--- | :--- |",
                *(f"| {k} | {v} |" for k, v in rows),
                "",
            ]
        )

    def write(self, path: Path, body: str) -> None:
        """The header (measured now, at the end) and ``body``, to ``path`` atomically."""
        atomic_write(path, self.header(Reading.now()) + "\n" + body.rstrip("\n") + "\n")
        print(f"-> {path}", file=sys.stderr)
