"""Several demonstrations: `tsreg run TRAIN1 TRAIN2 TEST` ranks them against the test state,
warps from the best, and says which (the second straightening demonstration, curled like
test_3, is chosen for test_3; the first for test_1)."""

import json
from pathlib import Path

import pytest
from typer.testing import CliRunner

from tests.extract.shipped import shipped_extraction
from tests.results.pages import assert_on_results_pages
from tests.shared import Shared
from tsreg_cli.cli import app
from tsreg_cli.errors import PipelineError
from tsreg_cli.fileio import load_model
from tsreg_cli.models import NodeSet, RegistrationParams
from tsreg_cli.models.nodes import Demonstration
from tsreg_cli.models.run import DemoSelection, RunSummary
from tsreg_cli.pipeline import RunFolder
from tsreg_cli.pipeline.select import rank_demonstrations

SCENE = Path(__file__).resolve().parents[2] / "sample_data" / "rope_straighten"
TRAINS = [SCENE / "train.bag", SCENE / "train_2.bag"]


@pytest.fixture(scope="module")
def extracted(shared: Shared) -> tuple[list[Demonstration], dict[str, NodeSet]]:
    demos = [shipped_extraction(shared, f"rope_straighten/{p.name}").demonstration for p in TRAINS]
    tests = {t: shipped_extraction(shared, f"rope_straighten/{t}").states[0]
             for t in ("test_1", "test_3")}  # fmt: skip
    return [d for d in demos if d is not None], tests


@pytest.mark.parametrize(("test", "best"), [("test_1", 0), ("test_3", 1)])
def test_the_demonstration_lying_most_like_the_test_is_ranked_first(
    extracted: tuple[list[Demonstration], dict[str, NodeSet]], test: str, best: int
) -> None:
    demos, tests = extracted
    names = [str(p) for p in TRAINS]
    chosen, selection = rank_demonstrations(demos, names, tests[test], test, RegistrationParams())
    assert chosen == best
    assert [d.rank for d in selection.ranking] == [1, 2]
    assert selection.chosen.recording == names[best]
    first, second = selection.ranking
    assert first.direction_mismatch_deg < second.direction_mismatch_deg


def test_ranking_needs_two_demonstrations(
    extracted: tuple[list[Demonstration], dict[str, NodeSet]],
) -> None:
    demos, tests = extracted
    with pytest.raises(PipelineError, match="two or more demonstrations"):
        rank_demonstrations(demos[:1], ["a"], tests["test_1"], "t", RegistrationParams())


def test_run_with_two_demonstrations_warps_from_the_chosen_one(tmp_path: Path) -> None:
    out = tmp_path / "run"
    args = ["run", *map(str, TRAINS), str(SCENE / "test_3"), "--space", "tangent"]
    result = CliRunner().invoke(app, [*args, "--out", str(out)])
    assert result.exit_code == 0, result.stderr
    assert "2 demonstrations ranked by direction mismatch" in result.stderr
    assert f"1. {TRAINS[1]}: " in result.stderr and "<- chosen" in result.stderr
    assert_on_results_pages(out)
    folder = RunFolder(out)
    selection = load_model(folder.selection, DemoSelection)
    assert selection.chosen.recording == str(TRAINS[1])
    summary = load_model(folder.summary, RunSummary)
    assert summary.train == str(TRAINS[1])
    assert summary.demonstrations == selection.ranking
    # train/ is the chosen demonstration, demos/<k>/ every one in the order given
    chosen = json.loads(folder.train.demonstration.read_text())
    assert chosen == json.loads(folder.demo(2).demonstration.read_text())
    assert chosen != json.loads(folder.demo(1).demonstration.read_text())
    warp = json.loads(folder.space("tangent").warp.read_text())
    assert warp["steps"][0]["keyframes"][0]["arm"] == "right"


def test_run_needs_a_training_and_a_test_recording(tmp_path: Path) -> None:
    result = CliRunner().invoke(app, ["run", str(TRAINS[0]), "--out", str(tmp_path / "o")])
    assert result.exit_code == 2
    assert "expected TRAIN... TEST: at least a training and a test recording, got 1" in (
        result.stderr
    )
    assert not (tmp_path / "o").exists()
