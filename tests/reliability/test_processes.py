"""The cases that need a process of their own: SIGTERM and SIGKILL in the middle of a run, two
commands writing one output, a read-only file system and a full disk (each in a private mount
namespace, with a tmpfs mounted read-only or 16 kB small)."""

import os
import select
import shutil
import signal
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager, suppress
from pathlib import Path
from typing import Any

import pytest
from typer.testing import CliRunner

from tests.reliability.files import REPO
from tsreg_cli.cli import app

TSREG = Path(sys.executable).with_name("tsreg")
SAMPLES = REPO / "sample_data" / "rope_straighten"


DEADLINE_S = 600
"""How long a wait for a process's state may take before the test fails: far more than any
step takes on a loaded machine, as nothing here waits for a time to pass."""


def _until(condition: Callable[[], object], process: subprocess.Popen[Any]) -> None:
    """Until ``condition()`` holds; fails at once if ``process`` ends first."""
    deadline = time.monotonic() + DEADLINE_S
    while not condition():
        assert process.poll() is None, process.communicate()[1] or f"exit {process.returncode}"
        assert time.monotonic() < deadline, f"still waiting after {DEADLINE_S} s"
        time.sleep(0.02)


def _full_pipe() -> tuple[int, int, int]:
    """A pipe (read end, write end) whose buffer is full, and how many bytes fill it: a process
    writing to it waits until the test reads."""
    read, write = os.pipe()
    os.set_blocking(write, False)
    filled = 0
    with suppress(BlockingIOError):
        while True:  # PIPE_BUF-sized writes, each written whole or not at all
            filled += os.write(write, bytes(select.PIPE_BUF))
    with suppress(BlockingIOError):
        while True:
            filled += os.write(write, b"\0")
    os.set_blocking(write, True)
    return read, write, filled


@contextmanager
def _held_run(out: Path) -> Iterator[tuple[subprocess.Popen[bytes], Callable[[], str]]]:
    """`tsreg run` with a full pipe for stderr: it makes its temporary folder, then waits in
    writing its first line (its first stage's) until the test reads stderr, so it is still
    running when the test signals it, however loaded the machine. Yields the process and what
    reads its stderr to the end (the filling left out); the process is killed on leaving.

    The extract config is given, so that no line comes before the temporary folder.
    """
    read, write, filled = _full_pipe()
    args = [str(TSREG), "run", str(SAMPLES / "train.bag"), str(SAMPLES / "test_2.mcap")]
    args += ["--config", str(SAMPLES / "extract.yaml"), "--out", str(out)]
    try:
        run = subprocess.Popen(args, stderr=write)
    finally:
        os.close(write)
    with os.fdopen(read, "rb") as stderr:

        def rest() -> str:
            return stderr.read()[filled:].decode()

        try:
            yield run, rest
        finally:
            if run.poll() is None:
                run.kill()
            run.wait()


def test_sigterm_mid_run_removes_the_temporary_and_writes_nothing(tmp_path: Path) -> None:
    with _held_run(tmp_path / "out") as (run, stderr):
        _until(lambda: list(tmp_path.glob(".out.*.tmp")), run)
        run.send_signal(signal.SIGTERM)
        text = stderr()
        assert run.wait(timeout=DEADLINE_S) == 143, text
    assert text.splitlines()[-1] == "tsreg run: error: terminated (SIGTERM)"
    assert "Traceback" not in text
    assert list(tmp_path.iterdir()) == []  # no output, no temporary, no lock


def test_the_next_writer_removes_what_a_killed_run_left(tmp_path: Path, workspace: Path) -> None:
    root = tmp_path / "runs"
    root.mkdir()
    with _held_run(root / "out") as (run, _):
        _until(lambda: list(root.glob(".out.*.tmp")), run)
        run.send_signal(signal.SIGKILL)
        assert run.wait(timeout=DEADLINE_S) == -signal.SIGKILL
    left = sorted(p.name for p in root.iterdir())
    assert len(left) == 2 and left[0].startswith(f".out.{run.pid}.") and left[1] == ".out.lock"
    argv = ["plan", str(workspace / "tangent.warp.json"), "--out", str(root / "out")]
    result = CliRunner().invoke(app, argv)
    assert result.exit_code == 0, result.stderr
    assert sorted(p.name for p in root.iterdir()) == ["out"]


def test_a_second_writer_of_one_output_fails_at_once(workspace: Path) -> None:
    out, pipe = workspace / "t.json", workspace / "pipe.json"
    os.mkfifo(pipe)
    # the first command holds the lock while it waits for its input to arrive through the FIFO
    first = subprocess.Popen(
        [str(TSREG), "tangent", str(pipe), "--out", str(out)], stderr=subprocess.PIPE, text=True
    )
    lock = workspace / ".t.json.lock"
    _until(lambda: lock.is_file() and lock.read_text().strip().isdigit(), first)
    second = CliRunner().invoke(
        app, ["tangent", str(workspace / "test.nodes.json"), "--out", str(out)]
    )
    assert second.exit_code == 1
    assert second.stderr.splitlines() == [
        f"tsreg tangent: error: {out}: another tsreg command (process {first.pid}) is writing "
        "it; wait for it to finish or give another --out"
    ]
    assert not out.exists()
    pipe.write_text((workspace / "test.nodes.json").read_text())  # the first one goes on
    _, stderr = first.communicate(timeout=DEADLINE_S)
    assert first.returncode == 0, stderr
    assert out.is_file() and not lock.exists()


def _private_mount(mount: Path, options: str, argv: list[str]) -> subprocess.CompletedProcess[str]:
    """``tsreg ARGV`` with a tmpfs mounted (``options``) at ``mount`` in a mount namespace of its
    own; stdout is what the tmpfs holds afterwards (``ls -A``)."""
    script = (
        'mount -t tmpfs -o "$2" tmpfs "$1" || exit 99; m=$1; shift 2; "$@" 2>&2 >/dev/null; '
        'rc=$?; ls -A "$m"; exit $rc'
    )
    return subprocess.run(
        ["unshare", "-m", "sh", "-c", script, "sh", str(mount), options, str(TSREG), *argv],
        capture_output=True,
        text=True,
        check=False,
    )


@pytest.fixture
def mount_point(tmp_path: Path) -> Path:
    mount = tmp_path / "mnt"
    mount.mkdir()
    probe = (
        subprocess.run(
            ["unshare", "-m", "sh", "-c", f"mount -t tmpfs tmpfs {mount}"],
            capture_output=True,
            check=False,
        )
        if shutil.which("unshare")
        else None
    )
    if probe is None or probe.returncode != 0:
        pytest.skip("needs unshare and mount (root) for a private tmpfs")
    return mount


def test_a_read_only_file_system_is_one_line(workspace: Path, mount_point: Path) -> None:
    out = mount_point / "t.json"
    argv = ["tangent", str(workspace / "test.nodes.json"), "--out", str(out)]
    done = _private_mount(mount_point, "ro", argv)
    assert done.returncode == 1, done.stderr
    assert done.stderr.splitlines() == [
        f"tsreg tangent: error: {out}: cannot write: Read-only file system"
    ]


@pytest.mark.parametrize(("command", "shown"), [
    (["register", "train.nodes.json", "test.nodes.json"], "r"),
    (["plan", "tangent.warp.json"], "r/manifest.json"),
])  # fmt: skip
def test_a_full_disk_names_the_output_not_its_temporary(
    workspace: Path, mount_point: Path, command: list[str], shown: str
) -> None:
    argv = [command[0], *(str(workspace / a) for a in command[1:])]
    done = _private_mount(mount_point, "size=16k", [*argv, "--out", str(mount_point / "r")])
    assert done.returncode == 1, done.stderr
    assert done.stderr.splitlines() == [
        f"tsreg {command[0]}: error: {mount_point / shown}: cannot write: no space left on the "
        "device"
    ]
    assert done.stdout == ""  # nothing left on the file system: no temporary, no lock
