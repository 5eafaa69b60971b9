"""`tsreg extract` and `tsreg sample` on the command line."""

import json
from pathlib import Path

from typer.testing import CliRunner

from tsreg_cli.cli import app
from tsreg_cli.fileio import load_model
from tsreg_cli.models.extract_config import ExtractConfig
from tsreg_cli.models.nodes import Demonstration, NodeSet
from tsreg_cli.models.recording import RecordingTruth

SAMPLE_DATA = Path(__file__).resolve().parents[2] / "sample_data"


def test_extract_writes_states_demo_and_plots(tmp_path: Path) -> None:
    folder = SAMPLE_DATA / "rope_straighten"
    out = tmp_path / "out"
    args = ["extract", str(folder / "train.bag"), "--config", str(folder / "extract.yaml")]
    result = CliRunner().invoke(app, [*args, "--out", str(out), "--plot"])
    assert result.exit_code == 0, result.stderr
    assert sorted(p.name for p in out.iterdir()) == [
        ".tsreg-output", "demo.json", "state_0.nodes.json", "state_0.png", "state_1.nodes.json",
        "state_1.png",
    ]  # fmt: skip
    demo = load_model(out / "demo.json", Demonstration)
    assert demo.steps[0].after == load_model(out / "state_1.nodes.json", NodeSet)
    assert demo.steps[0].before.pinned == [0]
    assert (out / "state_0.png").read_bytes()[:4] == b"\x89PNG"
    assert "extracted 2 states (1 steps)" in result.stderr


def test_sample_writes_recording_sidecar_and_config(tmp_path: Path) -> None:
    result = CliRunner().invoke(
        app, ["sample", "--out", str(tmp_path), "--only", "rope_straighten/test_2"]
    )
    assert result.exit_code == 0, result.stderr
    group = tmp_path / "rope_straighten"
    assert (group / "test_2.mcap").stat().st_size > 100_000
    truth = load_model(group / "test_2.truth.json", RecordingTruth)
    assert truth.format == "mcap" and len(truth.states) == 1 and truth.length_m == 0.55
    config = load_model(group / "extract.yaml", ExtractConfig)
    assert config.kind == "rope" and config.curve.pinned == [0]
    assert json.loads(truth.model_dump_json())["states"][0]["pinned"] == [0]


def test_sample_rejects_unknown_names(tmp_path: Path) -> None:
    result = CliRunner().invoke(app, ["sample", "--out", str(tmp_path), "--only", "nope/x"])
    assert result.exit_code == 2
    assert "unknown recording(s) ['nope/x']" in result.stderr
    assert not any(tmp_path.iterdir())
