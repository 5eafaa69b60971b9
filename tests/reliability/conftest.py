"""One `tsreg demo` output per test run, for every xdist worker (tests/shared.py): the good
inputs every case starts from (copied into each case's workspace)."""

from pathlib import Path

import pytest
from typer.testing import CliRunner

from tests.reliability.files import populate
from tests.shared import Shared
from tsreg_cli.cli import app


@pytest.fixture(scope="session")
def demo_output(shared: Shared) -> Path:
    def make(folder: Path) -> None:
        result = CliRunner().invoke(app, ["demo", "--out", str(folder / "demo")])
        assert result.exit_code == 0, result.stderr

    return shared.folder("reliability/demo", make) / "demo"


@pytest.fixture
def workspace(tmp_path: Path, demo_output: Path) -> Path:
    root = tmp_path / "ws"
    root.mkdir()
    populate(root, demo_output)
    return root
