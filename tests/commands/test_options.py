"""Options the user gives are applied or refused (exit 2, a line naming both), never ignored."""

import json
import sys
from pathlib import Path

import pytest
from typer.testing import CliRunner

from tsreg_cli.cli import app
from tsreg_cli.fileio import save_model
from tsreg_cli.studies.straightening import rope_straightening

runner = CliRunner()


def run(*args: str | Path) -> tuple[int, str]:
    result = runner.invoke(app, [str(a) for a in args])
    return result.exit_code, result.stderr


@pytest.fixture(scope="module")
def files(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A curled test rope (60 deg), its demonstration, and a registration in each space."""
    root = tmp_path_factory.mktemp("options")
    case = rope_straightening(60.0)
    save_model(root / "demo.json", case.demonstration)
    save_model(root / "train.nodes.json", case.demonstration.steps[0].before)
    save_model(root / "test.nodes.json", case.test)
    save_model(root / "free.nodes.json", case.test.model_copy(update={"pinned": []}))
    for space, extra in (("tangent", ["--beta", "2", "--lam", "5"]), ("cartesian", [])):
        code, err = run(
            "register",
            root / "train.nodes.json",
            root / "test.nodes.json",
            "--space",
            space,
            *extra,
            "--out",
            root / f"{space}.registration.json",
        )
        assert code == 0, err
    return root


def warp(files: Path, *args: str | Path) -> tuple[int, str, Path]:
    out = files / f"w{abs(hash(args))}.json"
    code, err = run("warp", files / "demo.json", files / "test.nodes.json", *args, "--out", out)
    return code, err, out


def test_an_option_differing_from_the_registration_file_is_refused(files: Path) -> None:
    reg = files / "tangent.registration.json"
    code, err, out = warp(files, "--registration", reg, "--beta", "5", "--max-iter", "30")
    assert code == 2
    assert err.splitlines() == [
        f"tsreg warp: error: --beta 5 conflicts with --registration {reg}, registered with "
        "--beta 2: give one or the other",
        f"tsreg warp: error: --max-iter 30 conflicts with --registration {reg}, registered with "
        "--max-iter 100: give one or the other",
    ]
    assert not out.exists()


def test_an_option_agreeing_with_the_registration_file_is_applied(files: Path) -> None:
    reg = files / "tangent.registration.json"
    code, err, agreeing = warp(files, "--registration", reg, "--beta", "2", "--lam", "5")
    assert code == 0, err
    code, err, plain = warp(files, "--registration", reg)
    assert code == 0, err
    code, err, fresh = warp(files, "--beta", "2", "--lam", "5")
    assert code == 0, err
    assert agreeing.read_text() == plain.read_text() == fresh.read_text()


def test_the_registration_files_space_is_used_unless_space_is_given(files: Path) -> None:
    reg = files / "cartesian.registration.json"
    code, err, implied = warp(files, "--registration", reg)
    assert code == 0, err
    assert json.loads(implied.read_text())["space"] == "cartesian"
    code, err, explicit = warp(files, "--registration", reg, "--space", "cartesian")
    assert code == 0, err
    assert implied.read_text() == explicit.read_text()
    code, err, _ = warp(files, "--registration", reg, "--space", "tangent")
    assert code == 2
    assert "--space tangent conflicts with --registration" in err
    assert "a cartesian-space registration" in err


@pytest.mark.parametrize(
    ("args", "line"),
    [
        (
            ["--space", "cartesian", "--correspondence", "annealed"],
            "--correspondence annealed applies to tangent-space registration only, and --space "
            "is cartesian",
        ),
        (
            ["--space", "cartesian", "--index-scale", "4"],
            "--index-scale 4 applies to tangent-space registration only, and --space is cartesian",
        ),
        (
            ["--correspondence", "tsm-rpm", "--angle-scale", "2"],
            "--angle-scale 2 is not used by --correspondence tsm-rpm (its correspondence comes "
            "from a Cartesian registration)",
        ),
        (
            ["--correspondence", "annealed", "--no-normalize"],
            "--no-normalize conflicts with --correspondence annealed, which always registers "
            "normalised copies",
        ),
    ],
)
def test_register_refuses_options_its_space_does_not_use(
    files: Path, args: list[str], line: str
) -> None:
    out = files / "refused.json"
    code, err = run(
        "register", files / "train.nodes.json", files / "test.nodes.json", *args, "--out", out
    )
    assert code == 2
    assert err == f"tsreg register: error: {line}\n"
    assert not out.exists()


@pytest.mark.parametrize(
    "args",
    [
        ["--space", "cartesian", "--correspondence", "posterior"],
        ["--correspondence", "annealed", "--normalize"],
        ["--space", "tangent", "--correspondence", "annealed", "--index-scale", "5"],
    ],
)
def test_register_applies_options_that_fit(files: Path, args: list[str]) -> None:
    out = files / "applied.json"
    code, err = run(
        "register", files / "train.nodes.json", files / "test.nodes.json", *args, "--out", out
    )
    assert code == 0, err
    params = json.loads(out.read_text())["params"]
    if "--index-scale" in args:
        assert params["scaling"]["index_scale"] == 5
    if "--normalize" in args:
        assert params["normalize"] is True


def test_run_checks_options_against_its_spaces_before_reading_anything(tmp_path: Path) -> None:
    missing = tmp_path / "nothing.bag"
    out = tmp_path / "out"
    code, err = run(
        "run", missing, missing, "--space", "cartesian", "--correspondence", "tsm-rpm", "--out", out
    )
    assert code == 2
    assert err == (
        "tsreg run: error: --correspondence tsm-rpm applies to tangent-space registration "
        "only, and --space is cartesian\n"
    )
    code, err = run("run", missing, missing, "--correspondence", "tsm-rpm", "--out", out)
    assert "--correspondence" not in err  # both spaces: the tangent one uses it
    assert str(missing) in err
    assert not out.exists()


def test_warp_refuses_an_anchor_in_cartesian_space(files: Path) -> None:
    code, err, out = warp(files, "--space", "cartesian", "--anchor", "3")
    assert code == 2
    assert err == (
        "tsreg warp: error: --anchor 3 applies to tangent space only, and the warp is in "
        "cartesian space (the fitted map moves every node)\n"
    )
    assert not out.exists()
    code, err, _ = warp(files, "--space", "cartesian", "--anchor", "auto")
    assert code == 2  # given is given, even when it is the default's value


def test_warp_refuses_more_observed_states_than_steps(files: Path) -> None:
    code, err, out = warp(files, "--observed", files / "test.nodes.json")
    assert code == 2
    assert f"--observed given 1 time(s), but {files / 'demo.json'} has 1 step(s)" in err
    assert not out.exists()


def test_tangent_takes_only_the_anchors_it_can_resolve(files: Path, tmp_path: Path) -> None:
    out = tmp_path / "t.json"
    code, err = run("tangent", files / "test.nodes.json", "--anchor", "far-end", "--out", out)
    assert code == 2
    assert err == (
        "tsreg tangent: error: --anchor far-end needs a warp's grasp nodes; here give auto or "
        "pinned or a node index\n"
    )
    code, err = run("tangent", files / "free.nodes.json", "--anchor", "pinned", "--out", out)
    assert code == 2  # the option does not fit the input
    assert (
        err == f"tsreg tangent: error: --anchor pinned: {files / 'free.nodes.json'} has no "
        "pinned nodes\n"
    )
    assert not out.exists()
    code, err = run("tangent", files / "test.nodes.json", "--anchor", "pinned", "--out", out)
    assert code == 0, err
    assert json.loads(out.read_text())["anchor"] == 0


@pytest.fixture
def manifest(tmp_path: Path) -> Path:
    (tmp_path / "a.bag").write_bytes(b"")
    path = tmp_path / "batch.yaml"
    path.write_text("pairs:\n  - {name: p, train: a.bag, test: a.bag}\n")
    return path


@pytest.mark.parametrize(
    ("args", "line"),
    [
        (
            ["--scheduler", "tcp://127.0.0.1:1", "--workers", "2"],
            "--workers 2 conflicts with --scheduler: the cluster's workers run the pairs",
        ),
        (["--connect-timeout", "3"], "--connect-timeout 3 applies to --scheduler only"),
    ],
)
def test_batch_refuses_options_that_do_not_go_together(
    manifest: Path, args: list[str], line: str
) -> None:
    out = manifest.parent / "out"
    code, err = run("batch", manifest, "--out", out, *args)
    assert code == 2
    assert err == f"tsreg batch: error: {line}\n"
    assert not out.exists()


def test_batch_scheduler_without_distributed_names_the_extra(
    manifest: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(sys.modules, "distributed", None)  # import distributed -> ImportError
    out = manifest.parent / "out"
    code, err = run("batch", manifest, "--out", out, "--scheduler", "tcp://127.0.0.1:1")
    assert code == 1
    assert err == (
        "tsreg batch: error: --scheduler needs Dask distributed, which is not installed: "
        "pip install 'tsreg[cluster]'\n"
    )
    assert not out.exists()
