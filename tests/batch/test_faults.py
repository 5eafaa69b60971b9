"""A lost worker costs its own pair only; a stopped batch writes out the pairs that finished."""

import csv
import io
import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from typer.testing import CliRunner

from tests.batch.tasks import DEADLINE_S, killed_pair
from tsreg_cli.batch import jobs
from tsreg_cli.cli import app

REPO = Path(__file__).resolve().parents[2]


def _manifest(root: Path, names: tuple[str, ...]) -> Path:
    (root / "rec").mkdir()
    (root / "rec" / "t.json").write_text(json.dumps({"length": 0.5, "stretch": 0.0}))
    path = root / "m.yaml"
    path.write_text(
        "pairs:\n"
        + "".join(f"  - {{name: {n}, train: rec/t.json, test: rec/t.json}}\n" for n in names)
    )
    return path


def _rows(out: Path) -> dict[str, set[str]]:
    rows = csv.DictReader(io.StringIO((out / "batch.csv").read_text()))
    found: dict[str, set[str]] = {}
    for row in rows:
        found.setdefault(row["pair"], set()).add(row["status"])
    return found


def test_a_killed_worker_costs_only_its_own_pair(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(jobs, "run_pair_task", killed_pair)
    out = tmp_path / "out"
    manifest = _manifest(tmp_path, ("ok", "flaky", "doomed"))
    result = CliRunner().invoke(app, ["batch", str(manifest), "--out", str(out), "--workers", "2"])
    assert result.exit_code == 1, result.stderr
    assert _rows(out) == {"ok": {"ok"}, "flaky": {"ok"}, "doomed": {"error"}}
    assert (
        "doomed: FAILED: its worker process was killed by SIGKILL (out of memory, or stopped); "
        "2 times, not run again"
    ) in result.stderr
    assert (out / "flaky" / "summary.json").is_file()  # run again after its first loss
    assert "Traceback" not in result.stderr


def _gone(pid: int) -> bool:
    return not Path(f"/proc/{pid}").exists()


@pytest.mark.parametrize(("stop", "code", "line"), [
    (signal.SIGINT, 130, "tsreg batch: error: interrupted"),
    (signal.SIGTERM, 143, "tsreg batch: error: terminated (SIGTERM)"),
])  # fmt: skip
def test_a_stopped_batch_writes_out_what_finished(
    tmp_path: Path, stop: signal.Signals, code: int, line: str
) -> None:
    manifest = _manifest(tmp_path, ("slow", "quick"))
    out = tmp_path / "out"
    # `tsreg batch` in a process of its own, with the test's pair function in place of run_pair
    script = (
        "import sys; from tests.batch import tasks; from tsreg_cli.batch import jobs; "
        "jobs.run_pair_task = tasks.stalled_pair; from tsreg_cli.cli import main; main()"
    )
    args = [sys.executable, "-c", script, "batch", str(manifest), "--out", str(out)]
    batch = subprocess.Popen([*args, "--workers", "2"], cwd=REPO, stderr=subprocess.PIPE, text=True)
    pid_file = out / ".quick.pid"
    deadline = time.monotonic() + DEADLINE_S
    # until quick's process has ended (it sent its result first) and slow is writing its folder
    while not (
        pid_file.is_file()
        and pid_file.read_text()
        and _gone(int(pid_file.read_text()))
        and list(out.glob(".slow.*.tmp"))
    ):
        assert batch.poll() is None and time.monotonic() < deadline
        time.sleep(0.02)
    os.kill(batch.pid, stop)
    _, stderr = batch.communicate(timeout=DEADLINE_S)
    assert batch.returncode == code, stderr
    assert stderr.splitlines()[-1] == line
    assert "Traceback" not in stderr
    assert _rows(out) == {"quick": {"ok"}, "slow": {"interrupted"}}
    assert (
        "2 pair(s): 1 ran, 0 failed, 1 not run (the batch was interrupted)."
        in (out / "batch.md").read_text()
    )
    # the stopped pair removed its temporary folder on SIGTERM
    assert sorted(p.name for p in out.iterdir()) == [".quick.pid", "batch.csv", "batch.md", "quick"]
