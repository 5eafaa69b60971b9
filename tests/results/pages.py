"""The generated pages of docs/results/, checked against runs the test suite makes anyway.

`make experiments` writes docs/results/experiments.md and fold.md from its run folders
(benchmarks/experiments.py); a test that has just run a shipped pair through `tsreg run` calls
:func:`assert_on_results_pages` on its folder, so a page that no longer says what the code
measures fails the suite (it costs milliseconds: the run is the test's own).
"""

from pathlib import Path

from benchmarks.experiments import run_lines
from benchmarks.results import RESULTS

REGENERATE = {"experiments.md": "make experiments", "fold.md": "make fold"}


def page_lines(name: str) -> set[str]:
    return set((RESULTS / name).read_text(encoding="utf-8").splitlines())


def assert_on_results_pages(run_dir: Path) -> None:
    """Every line the results pages give for the run in ``run_dir`` is on them, as this run
    measured it (verdicts, lengths, stretch, shape errors, grasps, clearances, rankings)."""
    for name, lines in run_lines(run_dir).items():
        found = page_lines(name)
        missing = [line for line in lines if line not in found]
        assert not missing, (
            f"docs/results/{name} does not say what this run measured (run `{REGENERATE[name]}` "
            "and commit the page):\n" + "\n".join(missing)
        )


def assert_on_extraction_page(line: str, regenerate: str) -> None:
    """``line`` (a row of benchmarks/extract_accuracy.py's tables) is on extraction.md."""
    assert line in page_lines("extraction.md"), (
        f"docs/results/extraction.md does not have this measurement (run `{regenerate}` and "
        f"commit the page):\n{line}"
    )
