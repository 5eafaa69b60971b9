"""docs/batch-export.md's `tsreg batch` section: its manifest validates and means what its
comments say, and its commands run it, as written but for the cluster's address (with the
stand-in pair task: tests/pipeline runs the real one). tests/test_examples.py leaves these
command lines to this test."""

import csv
import io
from pathlib import Path

import pytest
from typer.testing import CliRunner

from tests.batch.tasks import existing_recordings_pair
from tests.pages import commands, fenced_blocks, page, section
from tsreg_cli.batch import jobs
from tsreg_cli.cli import app
from tsreg_cli.fileio import load_model
from tsreg_cli.models.batch import BatchManifest
from tsreg_cli.models.cell import Cell
from tsreg_cli.models.extract_config import ExtractConfig
from tsreg_cli.models.registration import RegistrationParams

SAMPLE = Path(__file__).resolve().parents[2] / "sample_data"
TEXT = section(page("batch-export.md"), "Many pairs")


def docs_manifest(folder: Path) -> Path:
    """The page's manifest as ``experiments.yaml`` in a folder that has ``sample_data/``."""
    (block,) = fenced_blocks(TEXT, "yaml")
    assert 'title="experiments.yaml"' in TEXT
    (folder / "sample_data").symlink_to(SAMPLE, target_is_directory=True)
    path = folder / "experiments.yaml"
    path.write_text(block, encoding="utf-8")
    return path


def test_the_manifest_validates_and_means_what_its_comments_say(tmp_path: Path) -> None:
    path = docs_manifest(tmp_path)
    straighten, unfold, best, loop = jobs.pair_jobs(
        load_model(path, BatchManifest), path.parent, tmp_path / "out", load_model, str(path)
    )
    assert (straighten.name, unfold.name) == ("straighten-2", "unfold-narrow")
    every = (straighten, unfold, best, loop)
    assert all(p.exists() for j in every for p in (*j.train, j.test))
    assert [t.name for t in best.train] == ["train.bag", "train_2.bag"]
    assert (loop.loop, straighten.loop) == ("open", "closed")
    beside_train = load_model(SAMPLE / "rope_straighten" / "extract.yaml", ExtractConfig)
    assert straighten.config == beside_train
    assert unfold.config == load_model(SAMPLE / "cloth_unfold" / "extract.yaml", ExtractConfig)
    assert straighten.cell == unfold.cell == Cell()
    assert straighten.params == RegistrationParams(lam=10.0, beta=1.0, correspondence="posterior")
    assert unfold.params == straighten.params.model_copy(update={"max_iter": 200})
    assert straighten.spaces == unfold.spaces == ("tangent", "cartesian")
    assert unfold.out == (tmp_path / "out" / "unfold-narrow").resolve()


def docs_commands() -> list[list[str]]:
    return [c.words[1:] for c in commands(TEXT) if c.words[1] == "batch" and c.exit == 0]


def test_the_commands_run_the_manifest(
    cluster: str, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    docs_manifest(tmp_path)
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(jobs, "run_pair_task", existing_recordings_pair)
    shown = docs_commands()
    assert len(shown) == 3 and shown[2][-2:] == ["--scheduler", "tcp://head-node:8786"]
    shown[2][-1] = cluster  # the one thing a test cannot have: the page's cluster
    for args in shown:
        result = CliRunner().invoke(app, args)
        assert result.exit_code == 0, (args, result.stderr)
        rows = list(csv.DictReader(io.StringIO(Path("out/batch/batch.csv").read_text())))
        assert [(r["pair"], r["space"], r["status"]) for r in rows] == [
            ("straighten-2", "tangent", "ok"),
            ("straighten-2", "cartesian", "ok"),
            ("unfold-narrow", "tangent", "ok"),
            ("unfold-narrow", "cartesian", "ok"),
            ("straighten-3-best", "tangent", "ok"),
            ("straighten-3-best", "cartesian", "ok"),
            ("knot-loop-open", "tangent", "ok"),
            ("knot-loop-open", "cartesian", "ok"),
        ]
        Path("out/batch/batch.csv").unlink()
