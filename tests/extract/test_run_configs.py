"""`tsreg run` with a config for each recording."""

from pathlib import Path

import pytest
import yaml
from typer.testing import CliRunner

from tests.extract.recordings import write
from tsreg_cli.cli import app
from tsreg_cli.commands.run import config_paths
from tsreg_cli.errors import UsageError
from tsreg_cli.fileio import load_model
from tsreg_cli.models.nodes import NodeSet
from tsreg_cli.models.run import RunSummary
from tsreg_cli.sample.scenes import PIN


def _yaml(path: Path, pinned: list[int]) -> Path:
    curve = {"reference_point": list(PIN), "direction": "reference", "pinned": pinned}
    path.write_text(yaml.safe_dump({"curve": curve}))
    return path


def test_each_recording_takes_the_config_beside_it(tmp_path: Path) -> None:
    train, test = tmp_path / "a" / "train.bag", tmp_path / "b" / "test.bag"
    train.parent.mkdir()
    test.parent.mkdir()
    mine = _yaml(train.parent / "extract.yaml", [0])
    assert config_paths(train, test, None, None, None) == (mine, mine)  # the test: the train's
    theirs = _yaml(test.parent / "extract.yaml", [])
    assert config_paths(train, test, None, None, None) == (mine, theirs)
    assert config_paths(train, test, theirs, None, None) == (theirs, theirs)
    assert config_paths(train, test, theirs, mine, None) == (mine, theirs)
    with pytest.raises(UsageError, match="--config would be used for neither recording"):
        config_paths(train, test, theirs, mine, theirs)


def test_run_extracts_each_recording_with_its_config(tmp_path: Path) -> None:
    train = write(tmp_path / "train", "ros2-mcap", name="train")
    test = write(tmp_path / "test", "ros2-mcap")
    out = tmp_path / "out"
    args = ["run", str(train), str(test), "--out", str(out), "--space", "tangent",
            "--train-config", str(_yaml(tmp_path / "train.yaml", [0])),
            "--test-config", str(_yaml(tmp_path / "test.yaml", [0, -1]))]  # fmt: skip
    result = CliRunner().invoke(app, args)
    # both ends of the test rope pinned: the plan that pulls its end out fails, and says so
    summary = load_model(out / "summary.json", RunSummary)
    assert result.exit_code == (1 if summary.spaces[0].verdict == "fail" else 0), result.stderr
    assert load_model(out / "train" / "state_0.nodes.json", NodeSet).pinned == [0]
    assert load_model(out / "test" / "state_0.nodes.json", NodeSet).pinned == [0, 49]
