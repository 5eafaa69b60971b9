"""The Makefile pipeline (pipelines.mk) builds the run folder `tsreg run` writes, byte for byte.

Both build the straightening pair test_2 from the repository's root with the same relative
recording paths (summary.json records them); `tsreg run` also shows its progress lines here.
"""

import filecmp
import re
import subprocess
from pathlib import Path

from tests.pages import commands, page
from tests.pipeline.runs import REPO, STRAIGHTEN_TEST_2, TEST, TRAIN, TSREG, straighten_test_2
from tests.shared import Shared
from tsreg_cli.fileio import MARKER, load_model
from tsreg_cli.models.report import PlanManifest
from tsreg_cli.models.run import RunSummary
from tsreg_cli.pipeline import SPACE_ORDER, RunFolder, stage_names


def build_both(root: Path, shared: Shared) -> tuple[Path, Path, str]:
    """The run folders of the Makefile and of `tsreg run` (shared with test_run.py's report
    test), and what `tsreg run` printed."""
    made = root / "make" / "rope_straighten" / "test_2"
    command = ["make", "-f", "pipelines.mk", f"OUT={root / 'make'}", f"TSREG={TSREG}"]
    # the tsreg executable stands for the setup stamp: the pipeline needs it to exist only
    command += [f"STAMP={TSREG}", str(RunFolder(made).summary)]
    make = subprocess.run(command, cwd=REPO, capture_output=True, text=True, check=False)
    assert make.returncode == 0, make.stdout + make.stderr
    ran = straighten_test_2(shared)
    summary = load_model(RunFolder(ran.out).summary, RunSummary)
    verdicts = [space.verdict for space in summary.spaces]
    assert ran.exit_code == (0 if set(verdicts) == {"pass"} else 1), ran.stderr
    return made, ran.out, ran.stderr


def files(root: Path) -> set[Path]:
    """The run's files; not the markers of the folders tsreg replaces whole (the Makefile's
    stages mark test/ and each plan/, `tsreg run` the run folder)."""
    return {p.relative_to(root) for p in root.rglob("*") if p.is_file() and p.name != MARKER}


def assert_complete_layout(folder: Path) -> None:
    run = RunFolder(folder)
    states = sorted(p.name.removesuffix(".nodes.json") for p in run.train.root.glob("*.nodes.json"))
    programs = [e.file for e in load_model(run.space("tangent").manifest, PlanManifest).programs]
    assert len(states) == 2 and len(programs) == 2
    assert files(folder) == RunFolder(Path()).files(
        train_states=states, test_states=["state_0"], spaces=SPACE_ORDER, steps=1, programs=programs
    )


def assert_progress_lines(stderr: str) -> None:
    """A start line per stage counted over all 8, then an end line with its duration."""
    lines = [line for line in stderr.splitlines() if line.startswith("[")]
    names = stage_names(SPACE_ORDER)
    details = {"extract train": f" {TRAIN}", "extract test": f" {TEST}"}
    assert len(names) == 8
    assert lines[0::2] == [
        f"[{k}/8] {name}{details.get(name, '')} ..." for k, name in enumerate(names, start=1)
    ]
    ends = [re.fullmatch(r"(\[\d/8\] [a-z ]+): \d+\.\d s", line) for line in lines[1::2]]
    assert [m.group(1) if m else None for m in ends] == [
        f"[{k}/8] {name}" for k, name in enumerate(names, start=1)
    ]


def assert_docs_show(stderr: str, out: Path) -> None:
    """docs/stages/run.md's example of `tsreg run`'s output is what it printed, durations aside."""
    (example,) = [c for c in commands(page("stages/run.md")) if "[1/8]" in "".join(c.output)]
    assert example.words[1:] == ["run", TRAIN, TEST, "--out", "out/test_2"]
    printed = [re.sub(r"\d+\.\d s\b", "<t> s", line) for line in stderr.splitlines()]
    shown = [
        re.sub(r"\d+\.\d s\b", "<t> s", line).replace("out/test_2", str(out))
        for line in example.output
    ]
    cut = shown.index("...")
    assert shown[:cut] == printed[:cut]
    assert shown[cut + 1 :] == printed[len(printed) - len(shown) + cut + 1 :]


@STRAIGHTEN_TEST_2
def test_make_builds_the_run_folder_tsreg_run_writes(tmp_path: Path, shared: Shared) -> None:
    made, ran, stderr = build_both(tmp_path, shared)
    assert_complete_layout(ran)
    assert files(made) == files(ran)
    assert (ran / MARKER).is_file() and (made / "test" / MARKER).is_file()
    names = sorted(str(p) for p in files(ran))
    _, mismatch, errors = filecmp.cmpfiles(made, ran, names, shallow=False)
    assert mismatch == [] and errors == []
    assert_progress_lines(stderr)
    assert_docs_show(stderr, ran)
