"""`tsreg plan` and `tsreg simulate` end to end: the gate, --force, reports, error paths."""

import json
from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from tests.plan.samples import rope_drag_warp
from tsreg_cli.cli import app
from tsreg_cli.fileio import load_model, save_model
from tsreg_cli.models import PlaybackReport

runner = CliRunner()


def run(*args: str | Path) -> tuple[int, str]:
    result = runner.invoke(app, [str(a) for a in args])
    return result.exit_code, result.stderr


@pytest.fixture
def files(tmp_path: Path) -> Path:
    save_model(tmp_path / "ok.warp.json", rope_drag_warp(0.62))
    save_model(tmp_path / "far.warp.json", rope_drag_warp(0.72))
    save_model(tmp_path / "test.nodes.json", rope_drag_warp(0.62).steps[0].before)
    return tmp_path


def test_plan_writes_programs_and_manifest(files: Path) -> None:
    code, err = run("plan", files / "ok.warp.json", "--out", files / "plan")
    assert code == 0, err
    assert sorted(p.name for p in (files / "plan").iterdir()) == [
        ".tsreg-output",  # the plan folder is tsreg's: the next plan into it replaces it whole
        "TSREG_L.LS",
        "TSREG_R.LS",
        "manifest.json",
    ]
    assert "playback: pass" in err


def test_plan_refuses_an_over_stretching_warp_and_writes_nothing(files: Path) -> None:
    code, err = run("plan", files / "far.warp.json", "--out", files / "plan")
    assert code == 1
    lines = err.strip().splitlines()
    assert all(line.startswith("tsreg plan: error: ") for line in lines)
    assert any("stretch of the rope, tolerance 1.00%" in line for line in lines)
    assert not (files / "plan").exists()
    assert not list(files.glob(".plan.*"))


def test_plan_force_writes_and_says_what_is_wrong(files: Path) -> None:
    code, err = run("plan", files / "far.warp.json", "--out", files / "plan", "--force")
    assert code == 0
    assert "warning: written with --force despite:" in err
    manifest = json.loads((files / "plan" / "manifest.json").read_text())
    assert manifest["forced"] is True
    assert any("stretch" in p for p in manifest["problems"])


def test_simulate_reports_pass_and_fail(files: Path) -> None:
    run("plan", files / "ok.warp.json", "--out", files / "ok")
    run("plan", files / "far.warp.json", "--out", files / "far", "--force")
    code, err = run(
        "simulate", files / "ok", "--test", files / "test.nodes.json", "--out", files / "ok.json",
        "--plot", files / "ok.png",
    )  # fmt: skip
    assert code == 0, err
    report = load_model(files / "ok.json", PlaybackReport)
    assert report.verdict == "pass" and report.feasible
    assert (files / "ok.png").read_bytes()[:4] == b"\x89PNG"
    code, err = run(
        "simulate", files / "far", "--test", files / "test.nodes.json", "--out", files / "far.json"
    )
    assert code == 1
    report = load_model(files / "far.json", PlaybackReport)
    assert report.verdict == "fail"
    assert report.max_stretch == pytest.approx(0.07 / 0.30, rel=1e-3)
    assert "TSREG_R line" in err


def test_simulate_rejects_a_malformed_program_with_its_line(files: Path) -> None:
    run("plan", files / "ok.warp.json", "--out", files / "plan")
    program = files / "plan" / "TSREG_R.LS"
    program.write_text(program.read_text().replace("UTOOL_NUM=1 ;", "UTOOL_NUM=1", 1))
    code, err = run(
        "simulate", files / "plan", "--test", files / "test.nodes.json", "--out", files / "r.json"
    )
    assert code == 2
    assert err.startswith(f"tsreg simulate: error: {program}: line 24: expected")
    assert not (files / "r.json").exists()


def test_plan_reads_a_cell_file(files: Path) -> None:
    (files / "cell.yaml").write_text(
        yaml.safe_dump({"workspace": {"lower": [0.0, -0.8, 0.0], "upper": [0.5, 0.8, 0.65]}})
    )
    code, err = run(
        "plan", files / "ok.warp.json", "--cell", files / "cell.yaml", "--out", files / "p"
    )
    assert code == 1
    assert "outside the workspace box" in err
    (files / "cell.yaml").write_text("speeds: {joint_percent: 300}\n")
    code, err = run(
        "plan", files / "ok.warp.json", "--cell", files / "cell.yaml", "--out", files / "p"
    )
    assert code == 2
    assert "cell.yaml: speeds.joint_percent:" in err


def test_simulate_rejects_a_test_object_of_another_size(files: Path) -> None:
    run("plan", files / "ok.warp.json", "--out", files / "plan")
    save_model(files / "other.json", rope_drag_warp(0.62, n=11).steps[0].before)
    code, err = run(
        "simulate", files / "plan", "--test", files / "other.json", "--out", files / "r.json"
    )
    assert code == 2
    assert (
        f"{files / 'other.json'}: the test object has 11 nodes but the plan's targets have 31"
        in err
    )


@pytest.mark.parametrize("name", ["ok", "far"])
def test_plan_and_simulate_reach_the_verdict_by_the_same_playback(files: Path, name: str) -> None:
    from tsreg_cli.models import Cell, Warp
    from tsreg_cli.plan import gate, read_plan

    run("plan", files / f"{name}.warp.json", "--out", files / name, "--force")
    out = files / f"{name}.report.json"
    run("simulate", files / name, "--test", files / "test.nodes.json", "--out", out)
    gated = gate(load_model(files / f"{name}.warp.json", Warp), Cell(), force=True)
    assert read_plan(files / name).programs == gated.programs
    assert load_model(out, PlaybackReport) == gated.report


def _simulate(files: Path, plan: str = "plan", cell: Path | None = None) -> tuple[int, str]:
    extra: list[str | Path] = ["--cell", cell] if cell is not None else []
    return run(
        "simulate", files / plan, "--test", files / "test.nodes.json", "--out", files / "r.json",
        *extra,
    )  # fmt: skip


def test_simulate_refuses_a_program_that_is_not_utf8_in_one_line(files: Path) -> None:
    run("plan", files / "ok.warp.json", "--out", files / "plan")
    program = files / "plan" / "TSREG_R.LS"
    text = program.read_text()
    program.write_bytes(text.replace("!step 1 ;", "!\xe9tape 1 ;").encode("latin-1"))
    code, err = _simulate(files)
    assert code == 2
    line = next(n for n, ln in enumerate(text.splitlines(), 1) if "!step 1 ;" in ln)
    assert err == (
        f"tsreg simulate: error: {program}: line {line}: byte 0xe9 is not UTF-8 text "
        "(a .LS program is ASCII text)\n"
    )
    assert not (files / "r.json").exists()


def test_simulate_refuses_a_zero_speed_with_the_file_and_the_mn_line(files: Path) -> None:
    run("plan", files / "ok.warp.json", "--out", files / "plan")
    program = files / "plan" / "TSREG_R.LS"
    text = program.read_text().replace("L P[3:grasp] 80mm/sec", "L P[3:grasp] 0mm/sec", 1)
    program.write_text(text)
    code, err = _simulate(files)
    assert code == 2
    (only,) = err.splitlines()
    line = next(n for n, ln in enumerate(text.splitlines(), 1) if "0mm/sec" in ln)
    mn = text.splitlines()[line - 1].split(":")[0].strip()
    assert only == (
        f"tsreg simulate: error: {program}: line {line}: /MN {mn}: speed (mm/sec) 0 is outside "
        "1..2000"
    )


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (lambda m: m.update(programs=[]), "programs: List should have at least 1 item"),
        (
            lambda m: m.update(programs=[m["programs"][1], {**m["programs"][1], "file": "X.LS"}]),
            "one program per arm, got arms ['right', 'right']",
        ),
        (lambda m: m.update(grasp_nodes=[]), "grasp_nodes has 0 steps, targets 1"),
        (
            lambda m: m["programs"][0].update(file="../../etc/passwd"),
            "programs[0].file: String should match pattern",
        ),
    ],
)
def test_simulate_refuses_a_manifest_without_one_program_per_arm(
    files: Path, edit: object, message: str
) -> None:
    run("plan", files / "ok.warp.json", "--out", files / "plan")
    path = files / "plan" / "manifest.json"
    manifest = json.loads(path.read_text())
    edit(manifest)  # type: ignore[operator]
    path.write_text(json.dumps(manifest))
    code, err = _simulate(files)
    assert code == 2
    assert message in err
    assert not (files / "r.json").exists()


@pytest.mark.parametrize(
    ("cell", "field"),
    [
        ("speeds: {linear_mm_s: 1e-9}\n", "speeds.linear_mm_s: Input should be greater than"),
        ("left: {program: TSREG_L, base_xyz: [0, 0.42, 0], world_height: -1e308}\n",
         "left.world_height: Input should be greater than or equal to 0"),
        ("right: {program: TSREG_R, base_xyz: [0, -0.42, 1e9]}\n",
         "right.base_xyz[2]: Input should be less than or equal to 5"),
        ("tolerances: {final_shape: 0}\n",
         "tolerances.final_shape: Input should be greater than 0"),
        ("right: {program: TSREG_R, base_xyz: [0, -0.42, 0], home_deg: [0, 0, 0, 0, -170, 0]}\n",
         "right: Value error, home_deg J5 is -170.0 deg"),
    ],
)  # fmt: skip
def test_cell_values_out_of_physical_range_are_refused_at_load(
    files: Path, cell: str, field: str
) -> None:
    (files / "cell.yaml").write_text(cell)
    code, err = run(
        "plan", files / "ok.warp.json", "--cell", files / "cell.yaml", "--out", files / "p"
    )
    assert code == 2
    assert f"cell.yaml: {field}" in err
    assert not (files / "p").exists()


def test_simulate_refuses_a_cell_the_plan_was_not_made_for(files: Path) -> None:
    run("plan", files / "ok.warp.json", "--out", files / "plan")
    (files / "cell.yaml").write_text(
        yaml.safe_dump({"right": {"program": "TSREG_R", "base_xyz": [0.0, -0.40, 0.0]}})
    )
    code, err = _simulate(files, cell=files / "cell.yaml")
    assert code == 2
    assert "programs[1] (right arm) was planned for UFRAME 1 (0.0, 420.0, -330.0" in err
    assert "the cell has UFRAME 1 (0.0, 400.0, -330.0" in err


def test_a_forced_program_says_so_at_the_top_of_its_mn_and_fails_its_playback(
    files: Path,
) -> None:
    from tsreg_cli.fanuc.program import REMARK_CHARS

    code, _ = run("plan", files / "far.warp.json", "--out", files / "plan", "--force")
    assert code == 0
    manifest = json.loads((files / "plan" / "manifest.json").read_text())
    text = (files / "plan" / "TSREG_R.LS").read_text()
    mn = text.split("/MN\n")[1].split("/POS")[0].splitlines()
    remarks = [ln.split(":  !", 1)[1].removesuffix(" ;") for ln in mn if ":  !" in ln]
    n = len(manifest["problems"])
    assert remarks[0] == f"FORCED: {n} PROBLEM{'S' if n > 1 else ''}, NOT SAFE"
    assert all(len(r) <= REMARK_CHARS for r in remarks)
    header = " ".join(remarks[1 : remarks.index("tsreg tangent warp, right arm")])
    for k, problem in enumerate(manifest["problems"], start=1):
        assert f"{k}. {problem}" in header
    code, err = _simulate(files)
    assert code == 1
    assert "TSREG_R line 1: the program was written with --force" in err
    # the line numbers the header cites are those of the written program
    stretch = next(p for p in manifest["problems"] if "stretch" in p)
    cited = int(stretch.split(" line ")[1].split(":")[0])
    assert "release" in mn[cited - 1] or "place" in mn[cited - 1]
