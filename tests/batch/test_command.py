"""`tsreg batch` end to end: on a Dask cluster the test starts, and on local processes."""

import csv
import io
from pathlib import Path

import pytest
from typer.testing import CliRunner

from tests.batch.tasks import DEADLINE_S, fake_run_pair
from tsreg_cli.batch import jobs
from tsreg_cli.cli import app
from tsreg_cli.pipeline import RunFolder

runner = CliRunner()


def _check_outputs(out: Path, stderr: str) -> None:
    rows = list(csv.DictReader(io.StringIO((out / "batch.csv").read_text())))
    assert [(r["pair"], r["space"], r["verdict"]) for r in rows] == [
        ("gentle", "tangent", "pass"),
        ("gentle", "cartesian", "pass"),
        ("curled", "tangent", "pass"),
        ("curled", "cartesian", "fail"),
        ("missing", "", ""),
    ]
    assert rows[-1]["status"] == "error"
    assert rows[-1]["error"].endswith("nothing.json: no such file")
    assert float(rows[3]["max_stretch"]) == 0.25
    assert "| curled | ok | pass |" in (out / "batch.md").read_text()
    assert "missing: FAILED: " in stderr
    assert stderr.splitlines()[-2:] == [
        f"tsreg batch: error: 1 of 3 pair(s) failed (see {out / 'batch.md'})",
        f"tsreg batch: error: 1 of 3 pair(s) have a space whose playback failed: curled (see "
        f"{out / 'batch.md'})",
    ]


@pytest.mark.parametrize(("pairs", "code"), [(("gentle",), 0), (("gentle", "curled"), 1)])
def test_a_failing_space_of_any_pair_is_exit_1_as_in_run(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, pairs: tuple[str, ...], code: int
) -> None:
    """Every pair ran: exit 0 only when every space of every pair passed, else 1 (as `tsreg
    run` on the failing pair), the tables and run folders written whole all the same."""
    import json

    monkeypatch.setattr(jobs, "run_pair_task", fake_run_pair)
    stretch = {"gentle": 0.0, "curled": 0.25}
    lines = ["pairs:"]
    for name in pairs:
        (tmp_path / f"{name}.json").write_text(
            json.dumps({"length": 0.5, "stretch": stretch[name]})
        )
        lines.append(f"  - {{name: {name}, train: gentle.json, test: {name}.json}}")
    (tmp_path / "batch.yaml").write_text("\n".join(lines) + "\n")
    out = tmp_path / "out"
    result = runner.invoke(
        app, ["batch", str(tmp_path / "batch.yaml"), "--out", str(out), "--workers", "1"]
    )
    assert result.exit_code == code, result.stderr
    errors = [line for line in result.stderr.splitlines() if " error: " in line]
    if code:
        assert errors == [
            f"tsreg batch: error: 1 of 2 pair(s) have a space whose playback failed: curled "
            f"(see {out / 'batch.md'})"
        ]
    else:
        assert errors == []
    for name in pairs:
        assert (out / name / "summary.json").is_file()
    assert {p.name for p in out.iterdir()} >= {"batch.csv", "batch.md"}


def test_batch_on_a_dask_cluster(
    cluster: str, manifest: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(jobs, "run_pair_task", fake_run_pair)
    out = tmp_path / "out"
    result = runner.invoke(app, ["batch", str(manifest), "--out", str(out), "--scheduler", cluster])
    assert result.exit_code == 1, result.stderr
    _check_outputs(out, result.stderr)


def test_batch_on_local_processes(
    manifest: Path, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(jobs, "run_pair_task", fake_run_pair)
    out = tmp_path / "out"
    result = runner.invoke(app, ["batch", str(manifest), "--out", str(out), "--workers", "2"])
    assert result.exit_code == 1, result.stderr
    _check_outputs(out, result.stderr)


def test_unreachable_scheduler_is_one_line(manifest: Path, tmp_path: Path) -> None:
    result = runner.invoke(
        app,
        [
            "batch",
            str(manifest),
            "--out",
            str(tmp_path / "out"),
            "--scheduler",
            "tcp://127.0.0.1:1",
            "--connect-timeout",
            "0.5",
        ],
    )
    assert result.exit_code == 1
    assert "tsreg batch: error: --scheduler tcp://127.0.0.1:1: cannot connect" in result.stderr
    assert not (tmp_path / "out" / "batch.csv").exists()


SAMPLES = Path(__file__).resolve().parents[2] / "sample_data" / "rope_straighten"


@pytest.mark.slow  # extracts two recordings and runs both spaces: about 6 s
def test_real_pairs_on_the_dask_cluster(cluster: str, tmp_path: Path) -> None:
    """`tsreg run`'s own pair function on a shipped recording pair, next to a broken pair."""
    manifest = tmp_path / "batch.yaml"
    manifest.write_text(
        "pairs:\n"
        f"  - {{name: straighten-1, experiment: straighten, train: {SAMPLES / 'train.bag'},\n"
        f"     test: {SAMPLES / 'test_1'}}}\n"
        f"  - {{name: broken, train: {SAMPLES / 'train.bag'}, test: {tmp_path / 'none.bag'}}}\n"
    )
    out = tmp_path / "out"
    # the in-process cluster answers at once; a loaded machine may take longer than the default
    argv = ["batch", str(manifest), "--out", str(out), "--scheduler", cluster, "--report"]
    result = runner.invoke(app, [*argv, "--connect-timeout", str(DEADLINE_S)])
    assert result.exit_code == 1, result.stderr
    text = (out / "REPORT.md").read_text()
    assert "## straighten: straighten-1" in text and "broken" not in text
    assert (out / "REPORT.straighten-1.png").is_file() and "](REPORT.straighten-1.png)" in text
    table = csv.DictReader(io.StringIO((out / "batch.csv").read_text()))
    rows = {(r["pair"], r["space"]): r for r in table}
    assert rows["straighten-1", "tangent"]["verdict"] == "pass"
    assert rows["straighten-1", "cartesian"]["verdict"] == "fail"
    assert float(rows["straighten-1", "cartesian"]["max_stretch"]) > 0.01
    assert rows["broken", ""]["error"] == f"{tmp_path / 'none.bag'}: no such recording"
    folder = RunFolder(out / "straighten-1")
    for path in (folder.summary, folder.space("tangent").warp, folder.space("cartesian").report):
        assert path.is_file()
    assert not (out / "broken").exists()
