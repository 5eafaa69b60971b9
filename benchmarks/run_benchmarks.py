"""`make bench`: every benchmarks/bench_*.py, then docs/results/benchmarks.md from what they print.

    python benchmarks/run_benchmarks.py [--only NAME] [--out docs/results/benchmarks.md] [-- ARGS]

Each benchmark runs in a process of its own (its own cores and threads, which it sets and says)
and prints Markdown: ratios against a baseline it measures in the same run, never a bare time
alone. Its output is shown as it comes and put on the page under its name, with the load while
it ran; the page's header says which commit, machine and load it was measured on. A goal
verdict measured while other work shared the machine reads "loaded: verdict not valid"
(benchmarks/results.py), so re-measure on an idle machine before quoting one. ``--only``
runs the benchmarks whose file name contains NAME and writes no page unless ``--out`` is given;
ARGS after ``--`` go to every benchmark (``-- --quick`` for bench_cpd.py's short set).
"""

from __future__ import annotations

import argparse
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from benchmarks.results import RESULTS, Page, window

HERE = Path(__file__).resolve().parent


def run(script: Path, args: Sequence[str]) -> str:
    """Run one benchmark, echoing its output; what it printed on stdout."""
    child = subprocess.Popen(
        [sys.executable, str(script), *args], stdout=subprocess.PIPE, text=True, bufsize=1
    )
    assert child.stdout is not None
    lines = []
    for text in child.stdout:
        sys.stdout.write(text)
        sys.stdout.flush()
        lines.append(text)
    if child.wait() != 0:
        raise SystemExit(f"{script.name} failed (exit {child.returncode}); no page written")
    return "".join(lines)


def main(argv: Sequence[str] | None = None) -> None:
    argv = list(sys.argv[1:] if argv is None else argv)
    extra: list[str] = []
    if "--" in argv:
        cut = argv.index("--")
        argv, extra = argv[:cut], argv[cut + 1 :]
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--only", default="", help="the benchmarks whose file name has this")
    parser.add_argument("--out", type=Path, help="the page (default: docs/results/benchmarks.md)")
    args = parser.parse_args(argv)
    scripts = [p for p in sorted(HERE.glob("bench_*.py")) if args.only in p.name]
    if not scripts:
        raise SystemExit(f"no benchmarks/bench_*.py has {args.only!r} in its name")
    command = (
        "make bench"
        if not args.only and not extra
        else (
            "python benchmarks/run_benchmarks.py "
            + " ".join([*argv, *(["--", *extra] if extra else [])])
        )
    )
    page = Page(command.strip(), "Results: benchmarks")
    sections = []
    for script in scripts:
        print(f"== {script.name}", flush=True)
        with window() as load:
            printed = run(script, extra)
        busy = "loaded" if load[0].loaded() else "not loaded"
        sections.append(
            f"## `{script.name}`\n\n{printed.strip()}\n\nWhile it ran ({load[0].seconds:.0f} s, "
            f"{busy}): {load[0].text()}.\n"
        )
    out = args.out or (RESULTS / "benchmarks.md" if not args.only else None)
    if out is None:
        return
    intro = (
        "Each benchmark prints ratios against a baseline it measures in the same run, on the "
        "cores and with the threads its rows name. Absolute times depend on the machine in the "
        "header and on its load; a goal verdict measured while other work shared the machine "
        "says `loaded: verdict not valid`. `make bench` measures everything again.\n"
    )
    page.write(out, intro + "\n" + "\n".join(sections))


if __name__ == "__main__":
    main()
