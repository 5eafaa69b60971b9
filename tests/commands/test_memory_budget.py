"""`--memory-budget`: the kernel is the options' choice on every machine, recorded in the file;
a machine that cannot give what it needs refuses in one line (exit 1)."""

from pathlib import Path

import pytest
from typer.testing import CliRunner

from tsreg_cli.cli import app
from tsreg_cli.fileio import load_model, save_model
from tsreg_cli.models import NodeSet, Registration
from tsreg_cli.studies.straightening import arc_rope, rope_straightening

runner = CliRunner()


@pytest.fixture
def states(tmp_path: Path) -> Path:
    case = rope_straightening()
    save_model(tmp_path / "train.json", case.demonstration.steps[0].before)
    save_model(tmp_path / "test.json", case.test)
    return tmp_path


def _register(folder: Path, out: str, *options: str) -> tuple[int, str]:
    argv = ["register", str(folder / "train.json"), str(folder / "test.json"), "--space",
            "cartesian", *options, "--out", str(folder / out)]  # fmt: skip
    result = runner.invoke(app, argv)
    return result.exit_code, result.stderr


def test_one_input_gives_one_file_whatever_memory_is_free(
    states: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Byte-identical Registration files with 1 GiB and 1 TiB free (MemAvailable as read)."""
    from tsreg_cli.cpd import memory

    files = []
    for k, free in enumerate((1 << 30, 1 << 40)):
        monkeypatch.setattr(memory, "available_bytes", lambda free=free: free)
        code, err = _register(states, f"r{k}.json", "--low-rank", "low-rank")
        assert code == 0, err
        files.append((states / f"r{k}.json").read_bytes())
    assert files[0] == files[1]
    model = load_model(states / "r0.json", Registration)
    assert model.kernel == "low-rank" and model.rank == len(model.field.basis)
    assert f"rank-{model.rank} low-rank kernel" in err


def test_the_budget_is_an_option_recorded_with_the_params(states: Path) -> None:
    code, err = _register(states, "r.json", "--memory-budget", "0.5")
    assert code == 0, err
    model = load_model(states / "r.json", Registration)
    assert model.params.memory_budget == 0.5 and model.kernel == "dense" and model.rank is None
    code, err = _register(states, "bad.json", "--memory-budget", "0")
    assert code == 2
    assert "--memory-budget: Input should be greater than or equal to 0.0009765625" in err


def test_a_budget_too_small_for_the_dense_kernel_is_refused_naming_what_would_fit(
    tmp_path: Path,
) -> None:
    """400 training nodes: 3.7 MiB dense, more than a 2 MiB budget (exit 1: the work cannot
    be done as asked; the inputs and options are valid)."""
    save_model(tmp_path / "train.json", _rope(400))
    save_model(tmp_path / "test.json", _rope(400, bend=40.0))
    code, err = _register(tmp_path, "r.json", "--memory-budget", "0.001953125", "--low-rank",
                          "dense")  # fmt: skip
    assert code == 1
    assert err.splitlines() == [
        "tsreg register: error: cartesian-space registration: the dense kernel for M=400 moving "
        "points needs 4 MiB (3 M x M float64 arrays) and the memory budget is 2 MiB: use the "
        "low-rank kernel (about 859 KiB), a larger budget, or at most M=295 points for the dense "
        "one"
    ]


def test_a_machine_that_cannot_give_the_chosen_kernel_refuses_in_one_line(
    states: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from tsreg_cli.cpd import memory

    monkeypatch.setattr(memory, "available_bytes", lambda: 1000)
    code, err = _register(states, "r.json", "--low-rank", "dense")
    assert code == 1
    assert err.splitlines() == [
        "tsreg register: error: cartesian-space registration: the dense kernel for M=50 moving "
        "points needs 59 KiB (within the memory budget of 2.0 GiB), but this machine can give "
        "800 bytes now (80% of the 1000 bytes available): free memory, or give a smaller "
        "--memory-budget (it may choose another kernel, and so give another result)"
    ]
    assert not (states / "r.json").exists()


def _rope(n: int, bend: float = 120.0) -> NodeSet:
    return NodeSet(kind="rope", nodes=arc_rope(bend, n=n).tolist(), pinned=[0])
