"""`tsreg tangent`, `register`, `warp` and `demo` end to end: golden files and error paths."""

import itertools
import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from tests.goldens import assert_golden_json
from tsreg_cli.cli import app
from tsreg_cli.fileio import save_model
from tsreg_cli.studies.straightening import rope_straightening

runner = CliRunner()


@pytest.fixture
def inputs(tmp_path: Path) -> Path:
    case = rope_straightening()
    save_model(tmp_path / "demo.json", case.demonstration)
    save_model(tmp_path / "train.nodes.json", case.demonstration.steps[0].before)
    save_model(tmp_path / "test.nodes.json", case.test)
    return tmp_path


def run(*args: str | Path) -> tuple[int, str, str]:
    result = runner.invoke(app, [str(a) for a in args])
    return result.exit_code, result.stdout, result.stderr


def test_tangent_matches_golden(inputs: Path) -> None:
    code, _, err = run("tangent", inputs / "test.nodes.json", "--out", inputs / "t.json")
    assert code == 0, err
    assert "length 0.5000 m" in err
    assert_golden_json("core/test.tangent.json", (inputs / "t.json").read_text())


@pytest.mark.parametrize("space", ["tangent", "cartesian"])
def test_register_and_warp_match_golden(inputs: Path, space: str) -> None:
    reg = inputs / f"{space}.registration.json"
    code, _, err = run(
        "register",
        inputs / "train.nodes.json",
        inputs / "test.nodes.json",
        "--space",
        space,
        "--out",
        reg,
    )
    assert code == 0, err
    assert_golden_json(f"core/{space}.registration.json", reg.read_text())
    c = json.loads(reg.read_text())["correspondence"]
    ptr, weights = c["indptr"], c["weights"]
    assert len(ptr) == c["shape"][0] + 1
    assert all(abs(sum(weights[a:b]) - 1.0) < 1e-9 for a, b in itertools.pairwise(ptr))

    out = inputs / f"{space}.warp.json"
    code, _, err = run(
        "warp",
        inputs / "demo.json",
        inputs / "test.nodes.json",
        "--space",
        space,
        "--registration",
        reg,
        "--plot",
        inputs / f"{space}.png",
        "--out",
        out,
    )
    assert code == 0, err
    assert_golden_json(f"core/{space}.warp.json", out.read_text())
    assert (inputs / f"{space}.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    expected = "reachable" if space == "tangent" else "OVER-STRETCH"
    assert expected in err


def test_warp_with_and_without_a_registration_file_agree(inputs: Path) -> None:
    reg = inputs / "r.json"
    run(
        "register",
        inputs / "train.nodes.json",
        inputs / "test.nodes.json",
        "--space",
        "cartesian",
        "--out",
        reg,
    )
    run(
        "warp",
        inputs / "demo.json",
        inputs / "test.nodes.json",
        "--space",
        "cartesian",
        "--registration",
        reg,
        "--out",
        inputs / "a.json",
    )
    run(
        "warp",
        inputs / "demo.json",
        inputs / "test.nodes.json",
        "--space",
        "cartesian",
        "--out",
        inputs / "b.json",
    )
    a = json.loads((inputs / "a.json").read_text())
    b = json.loads((inputs / "b.json").read_text())
    assert a == b


def test_missing_file_is_named(inputs: Path) -> None:
    code, _, err = run("tangent", inputs / "nope.json", "--out", inputs / "t.json")
    assert code == 2
    assert err.strip() == f"tsreg tangent: error: {inputs / 'nope.json'}: no such file"
    assert not (inputs / "t.json").exists()


def test_invalid_json_names_line_and_column(inputs: Path) -> None:
    bad = inputs / "bad.json"
    bad.write_text('{"nodes": [[0, 0, 0],\n  [1, 0 0]]}')
    code, _, err = run("tangent", bad, "--out", inputs / "t.json")
    assert code == 2
    assert f"{bad}: not valid JSON" in err and "line 2" in err


def test_each_bad_field_gets_its_own_line(inputs: Path) -> None:
    bad = inputs / "bad.nodes.json"
    bad.write_text(json.dumps({"kind": "string", "nodes": [[0, 0], [1, 0, 0], [2, 0, 0]]}))
    code, _, err = run("tangent", bad, "--out", inputs / "t.json")
    assert code == 2
    lines = err.strip().splitlines()
    assert any(f"{bad}: kind:" in line and "'rope' or 'cloth_edge'" in line for line in lines)
    assert any(f"{bad}: nodes[0][2]: Field required" in line for line in lines)
    assert all(line.startswith("tsreg tangent: error: ") for line in lines)


def test_registration_space_mismatch_is_refused(inputs: Path) -> None:
    reg = inputs / "r.json"
    run(
        "register",
        inputs / "train.nodes.json",
        inputs / "test.nodes.json",
        "--space",
        "tangent",
        "--out",
        reg,
    )
    code, _, err = run(
        "warp",
        inputs / "demo.json",
        inputs / "test.nodes.json",
        "--space",
        "cartesian",
        "--registration",
        reg,
        "--out",
        inputs / "w.json",
    )
    assert code == 2
    assert err == (
        f"tsreg warp: error: --space cartesian conflicts with --registration {reg}, a "
        "tangent-space registration: give one or the other\n"
    )
    assert not (inputs / "w.json").exists()


def test_bad_option_value_is_named(inputs: Path) -> None:
    code, _, err = run(
        "register",
        inputs / "train.nodes.json",
        inputs / "test.nodes.json",
        "--w",
        "1.5",
        "--out",
        inputs / "r.json",
    )
    assert code == 2
    assert "--w: Input should be less than 1" in err


def test_demo_writes_every_file(tmp_path: Path) -> None:
    code, _, err = run("demo", "--out", tmp_path)
    assert code == 0, err
    names = {p.name for p in tmp_path.iterdir()}
    for space in ("tangent", "cartesian"):
        assert {f"{space}.warp.json", f"{space}.registration.json", f"{space}.warp.png"} <= names
    assert "OVER-STRETCH" in err
