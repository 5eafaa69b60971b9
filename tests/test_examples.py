"""Every shell example of README.md and docs/**/*.md runs as written, from a fresh clone.

Per page, in the order they appear, in a temporary folder laid out like a clone (the shipped
`sample_data/` and `schemas/` linked in, `tsreg` of this environment first on PATH, no
terminal): each ``$ `` line of a ```console block and each line of a ```sh block is run by
bash and must exit 0, or the code a trailing ``# exit N`` comment gives (the error examples).
Lines a console block shows after a command are its output (stdout and stderr as they were
written) and must be what it prints, durations (``1.2 s``) aside; a line ``...`` stands for any
lines, and the progress lines a slow command prints every 10 s are not output. A block whose
fence names a file (```yaml title="my-extract.yaml") is written to that file first, so that the
commands after it can use it.

Not run here:

- ``make ...``: `make test` and `make demo` are what CI runs; the other targets take minutes
  (experiments, bench) or rewrite tracked files (lock, schema, sample, demo-figure);
- ``pip ...``: it installs into the environment (make setup installs the lock);
- ``tsreg batch ...``: tests/batch/test_docs.py runs those lines on the page's manifest with
  a stand-in for each pair's run (four real pairs take a minute; tests/pipeline runs one);
- the pages of docs/results/: the measuring scripts write them, and what they ran is
  `make experiments` and `make bench`.

To keep the cost small, a `tsreg run` or `tsreg extract` of shipped recordings only (its
output folder byte-identical for the same inputs) runs once per session; the other pages that
show the same command line get a copy of its folder, exit code and output.
"""

import fcntl
import hashlib
import os
import re
import shutil
import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.pages import ROOT, Command, File, examples, pages

LINKED = ("sample_data", "schemas")  # read-only: no example may write into them
NOT_RUN = {"make", "pip"}
DELEGATED = [["tsreg", "batch"]]
MEMO = re.compile(r"^tsreg (run|extract) ")
DURATION = re.compile(r"\b\d+(?:\.\d+)? s\b")
PROGRESS = re.compile(r"^.+: \d+/\d+ \(\d+ s\)$")  # every 10 s without a terminal: not output


def runnable(item: Command | File) -> bool:
    if isinstance(item, File):
        return True
    words = item.words
    return words[0] not in NOT_RUN and not any(words[: len(d)] == d for d in DELEGATED)


MEASURED = "docs/results/"  # written by the measuring scripts (make experiments, make bench)
PAGES = {
    name: items
    for path in pages()
    if not (name := path.relative_to(ROOT).as_posix()).startswith(MEASURED)
    and (items := [i for i in examples(path.read_text(encoding="utf-8")) if runnable(i)])
}


def clone(folder: Path) -> Path:
    folder.mkdir()
    for name in LINKED:
        (folder / name).symlink_to(ROOT / name, target_is_directory=True)
    return folder


def environment() -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith(("PYTEST", "TSREG"))}
    env["PATH"] = f"{Path(sys.executable).parent}{os.pathsep}{env.get('PATH', '')}"
    env |= {"PYTHONUNBUFFERED": "1", "TERM": "dumb", "COLUMNS": "100"}
    return env


def writes(command: Command) -> list[str]:
    """The paths a command's --out and --plot options name."""
    words = command.words
    return [words[i + 1] for i, w in enumerate(words[:-1]) if w in ("--out", "--plot")]


class Memo:
    """Outputs of `tsreg run` / `tsreg extract` of shipped recordings, shared by the workers."""

    def __init__(self, root: Path) -> None:
        self.root = root
        root.mkdir(parents=True, exist_ok=True)

    def applies(self, command: Command, folder: Path) -> bool:
        if not MEMO.match(command.line) or "--inspect" in command.words:
            return False
        out = writes(command)
        inputs = [w for w in command.words[2:] if not w.startswith("-") and w not in out]
        shipped = all(w.startswith("sample_data/") for w in inputs)
        return shipped and len(out) == 1 and not (folder / out[0]).exists()

    def run(self, command: Command, folder: Path) -> tuple[int, str]:
        key = self.root / hashlib.sha256(command.line.encode()).hexdigest()[:16]
        with (self.root / "lock").open("w") as lock:
            fcntl.flock(lock, fcntl.LOCK_EX)
            if not (key / "done").exists():
                code, output = execute(command, folder)
                shutil.copytree(folder / writes(command)[0], key / "out", symlinks=True)
                (key / "output").write_text(output, encoding="utf-8")
                (key / "done").write_text(str(code))
                return code, output
        shutil.copytree(key / "out", folder / writes(command)[0], symlinks=True)
        return int((key / "done").read_text()), (key / "output").read_text(encoding="utf-8")


def execute(command: Command, folder: Path) -> tuple[int, str]:
    done = subprocess.run(
        ["bash", "-o", "pipefail", "-c", command.line],
        cwd=folder,
        env=environment(),
        stdin=subprocess.DEVNULL,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
        timeout=300,
        check=False,
    )
    return done.returncode, done.stdout


def shown(expected: list[str], printed: str) -> bool:
    """Whether ``printed`` is the output a page shows, durations aside, ``...`` any lines."""
    lines = [DURATION.sub("<t> s", s) for s in printed.splitlines() if not PROGRESS.match(s)]
    parts = [
        r"(?:[^\n]*\n)*?" if line == "..." else re.escape(DURATION.sub("<t> s", line)) + r"\n"
        for line in expected
    ]
    return re.fullmatch("".join(parts), "".join(f"{line}\n" for line in lines)) is not None


@pytest.fixture(scope="session")
def memo(tmp_path_factory: pytest.TempPathFactory) -> Iterator[Memo]:
    base = tmp_path_factory.getbasetemp()
    shared = base.parent if os.environ.get("PYTEST_XDIST_WORKER") else base
    yield Memo(shared / "examples-memo")


@pytest.mark.parametrize("name", sorted(PAGES))
def test_the_page_runs_as_written(name: str, tmp_path: Path, memo: Memo) -> None:
    folder = clone(tmp_path / "clone")
    for item in PAGES[name]:
        if isinstance(item, File):
            (folder / item.name).write_text(item.text, encoding="utf-8")
            continue
        into = [w for w in writes(item) if w.split("/")[0] in LINKED]
        assert not into, f"{name}: `{item.line}` writes into the shipped {into}"
        if memo.applies(item, folder):
            code, output = memo.run(item, folder)
        else:
            code, output = execute(item, folder)
        assert code == item.exit, f"{name}: `{item.line}` exited {code}\n{output}"
        if item.output:
            assert shown(item.output, output), f"{name}: `{item.line}` printed\n{output}"


def test_the_pages_have_examples_and_the_matcher_matches() -> None:
    assert {"README.md", "docs/stages/index.md", "docs/errors.md"} <= set(PAGES)
    assert sum(isinstance(i, Command) for items in PAGES.values() for i in items) > 25
    assert shown(["a 1.0 s", "...", "z"], "a 2.5 s\nb\nc\nz\n")
    assert shown(["a", "...", "z"], "a\nz\n")
    assert shown(["wrote x"], "frames: 3/3 (14 s)\nwrote x\n")
    assert not shown(["a", "z"], "a\nb\nz\n")
    assert not shown(["a 1.0 m"], "a 2.0 m\n")
