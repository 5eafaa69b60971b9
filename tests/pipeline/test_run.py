"""`tsreg run` on the shipped recordings: the paper's qualitative claims, and reproducibility.

Each test runs a reduced version of one experiment of the paper (one test object) end to end:
extract, warp, plan and play back, in both spaces.
"""

import filecmp
from contextlib import AbstractContextManager, nullcontext
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from tests.goldens import assert_golden_text
from tests.pipeline.runs import STRAIGHTEN_TEST_2, straighten_test_2
from tests.results.pages import assert_on_results_pages
from tests.shared import Shared
from tsreg_cli.cli import app
from tsreg_cli.fileio import load_model
from tsreg_cli.models.cell import Cell
from tsreg_cli.models.extract_config import ExtractConfig
from tsreg_cli.models.registration import RegistrationParams, Space
from tsreg_cli.models.report import PlaybackReport
from tsreg_cli.models.run import RunSummary, SpaceSummary
from tsreg_cli.models.warp import Warp
from tsreg_cli.pipeline import RunFolder, RunSettings, Stage, StageReporter, run_pair, stage_names
from tsreg_cli.polyline import arc_length

SAMPLE = Path(__file__).resolve().parents[2] / "sample_data"


def quiet(stage: Stage) -> AbstractContextManager[None]:
    return nullcontext()


TEXT = RegistrationParams(normalize=False, cartesian="3d", tol=1e-5)
"""The paper's text read literally (tsreg's earlier defaults)."""


def run(
    scene: str,
    train: str,
    test: str,
    out: Path,
    on_stage: StageReporter = quiet,
    params: RegistrationParams = RegistrationParams(),  # noqa: B008
) -> dict[str, SpaceSummary]:
    summary = run_pair(
        SAMPLE / scene / train,
        SAMPLE / scene / test,
        out,
        ["tangent", "cartesian"],
        RunSettings(load_model(SAMPLE / scene / "extract.yaml", ExtractConfig), Cell(), params),
        on_stage=on_stage,
    )
    assert RunFolder(out).load_summary() == summary
    assert_on_results_pages(out)  # docs/results/ says what this run measured
    return {s.space: s for s in summary.spaces}


WIDE = pytest.mark.xdist_group("run/cloth_unfold/test_wide")


def shared_run_folder(shared: Shared, scene: str, train: str, test: str) -> RunFolder:
    """The run folder of :func:`run` with the default parameters, made once per test run for
    every test that reads it (tests/shared.py); those tests are in one xdist_group."""

    def make(folder: Path) -> None:
        run(scene, train, test, folder / "run")

    return RunFolder(shared.folder(f"run/{scene}/{train}/{test}", make) / "run")


def shared_run(shared: Shared, scene: str, train: str, test: str) -> dict[str, SpaceSummary]:
    """The spaces' summaries of :func:`shared_run_folder`."""
    return {s.space: s for s in shared_run_folder(shared, scene, train, test).load_summary().spaces}


def assert_tangent_keeps_length(s: SpaceSummary) -> None:
    assert abs(s.target_length_change) < 1e-9
    assert s.max_stretch <= Cell().tolerances.stretch
    assert s.max_compression <= Cell().tolerances.compression


def assert_tangent_keeps_length_and_passes(s: SpaceSummary) -> None:
    assert_tangent_keeps_length(s)
    assert s.verdict == "pass"
    assert abs(s.final_length_change) <= Cell().tolerances.compression


class Recorder(list[Stage]):
    def __call__(self, stage: Stage) -> AbstractContextManager[None]:
        self.append(stage)
        return nullcontext()


def assert_stages_reported_in_order(stages: list[Stage], train: Path, test: Path) -> None:
    names = stage_names(["tangent", "cartesian"])
    details = [str(train), str(test), *[""] * 6]
    assert stages == [
        Stage(k, 8, name, detail)
        for k, (name, detail) in enumerate(zip(names, details, strict=True), start=1)
    ]


def assert_simulate_reaches_the_same_report(run_dir: Path, space: Space, tmp: Path) -> None:
    """`tsreg simulate` on the run's plan folder and test state writes the run's report.json."""
    folder = RunFolder(run_dir)
    written = folder.space(space)
    report, png = tmp / f"{space}.report.json", tmp / f"{space}.playback.png"
    args = ["simulate", str(written.plan), "--test", str(folder.test_state), "--out", str(report)]
    title = load_model(folder.summary, RunSummary).experiment
    result = CliRunner().invoke(app, [*args, "--plot", str(png), "--title", title])
    verdict = load_model(written.report, PlaybackReport).verdict
    assert result.exit_code == (1 if verdict == "fail" else 0), result.stderr
    assert report.read_bytes() == written.report.read_bytes()
    assert png.read_bytes() == written.playback_png.read_bytes()


def test_straightening_tangent_passes_cartesian_over_stretches(tmp_path: Path) -> None:
    stages = Recorder()
    first = tmp_path / "a"
    spaces = run("rope_straighten", "train.bag", "test_1", first, stages)
    assert_tangent_keeps_length_and_passes(spaces["tangent"])
    cartesian = spaces["cartesian"]
    assert cartesian.verdict == "fail"
    assert cartesian.max_stretch > 0.05
    assert cartesian.target_length_change > 0.05
    recordings = SAMPLE / "rope_straighten"
    assert_stages_reported_in_order(stages, recordings / "train.bag", recordings / "test_1")
    for space in ("tangent", "cartesian"):
        assert_simulate_reaches_the_same_report(first, space, tmp_path)

    again = tmp_path / "b"
    run("rope_straighten", "train.bag", "test_1", again)
    files = sorted(p.relative_to(first) for p in first.rglob("*") if p.is_file())
    assert files == sorted(p.relative_to(again) for p in again.rglob("*") if p.is_file())
    _, mismatch, errors = filecmp.cmpfiles(first, again, [str(f) for f in files], shallow=False)
    assert mismatch == [] and errors == [], "re-running the same inputs changed these files"


def assert_warp_recipe_writes_what_run_wrote(run_dir: Path, space: Space, tmp: Path) -> None:
    """pipelines.mk's `tsreg warp DEMO TEST --registration R --plot warp.png`, several steps."""
    folder, again = RunFolder(run_dir), RunFolder(tmp).space(space)
    ran = folder.space(space)
    args = ["warp", str(folder.train.demonstration), str(folder.test_state), "--space", space]
    args += ["--registration", str(ran.registration), "--plot", str(again.warp_pngs(1)[0])]
    args += ["--title", load_model(folder.summary, RunSummary).experiment]
    result = CliRunner().invoke(app, [*args, "--out", str(again.warp)])
    assert result.exit_code == 0, result.stderr
    steps = len(load_model(ran.warp, Warp).steps)
    made = sorted(p.name for p in again.root.iterdir())
    assert made == sorted(p.name for p in [again.warp, *again.warp_pngs(steps)])
    for name in made:
        assert (again.root / name).read_bytes() == (ran.root / name).read_bytes(), name


def test_knotting_tangent_keeps_length_every_step(tmp_path: Path) -> None:
    # Open loop: each step starts from the previous step's predicted target.
    spaces = run("rope_knot", "train.bag", "test", tmp_path / "run")
    assert_tangent_keeps_length(spaces["tangent"])
    # safe (reachable, in limits, no collision) but the playback's rope does not tie the
    # demonstrated loop: it ends far from the target, and the rope is not where a later step
    # reaches for its grasp node
    report = load_model(RunFolder(tmp_path / "run").space("tangent").report, PlaybackReport)
    assert report.feasible
    kinds = {v.kind for v in report.violations}
    assert {"final_shape", "forced"} <= kinds <= {"final_shape", "forced", "grasp_missed"}
    assert spaces["tangent"].verdict == "fail" and spaces["tangent"].forced
    assert len(spaces["tangent"].grasp_nodes) == 4
    warp = load_model(RunFolder(tmp_path / "run").space("tangent").warp, Warp)
    lengths = [arc_length(np.asarray(s.target.nodes)) for s in warp.steps]
    assert np.ptp(lengths) < 1e-9
    assert_warp_recipe_writes_what_run_wrote(tmp_path / "run", "tangent", tmp_path / "warp")


@pytest.mark.parametrize(
    "test", ["test_narrow", pytest.param("test_wide", marks=WIDE), "test_rotated.bag"]
)
def test_unfolding_tangent_neither_stretches_nor_compresses(shared: Shared, test: str) -> None:
    spaces = shared_run(shared, "cloth_unfold", "train.mcap", test)
    assert_tangent_keeps_length_and_passes(spaces["tangent"])
    if test == "test_narrow":
        # the narrower cloth's corners end near each other: the forearms' capsules come within
        # the cell's 50 mm, their collision meshes do not
        folder = shared_run_folder(shared, "cloth_unfold", "train.mcap", test)
        report = load_model(folder.space("tangent").report, PlaybackReport)
        assert report.arm_clearance is not None
        assert report.arm_clearance.distance >= Cell().clearances.arms


def test_text_cartesian_compresses_the_rotated_cloth(tmp_path: Path) -> None:
    cartesian = run("cloth_unfold", "train.mcap", "test_rotated.bag", tmp_path, params=TEXT)
    assert cartesian["cartesian"].verdict == "fail"
    assert cartesian["cartesian"].max_compression > 0.05
    assert cartesian["cartesian"].target_length_change < 0.0


def test_text_cartesian_misses_the_length_of_the_narrower_cloth(tmp_path: Path) -> None:
    # Whether the text's Cartesian target of the narrower cloth comes out long or short depends
    # on a few millimetres of its extracted edge (README); that it misses the edge's length by
    # more than the tolerance does not.
    cartesian = run("cloth_unfold", "train.mcap", "test_narrow", tmp_path, params=TEXT)
    assert cartesian["cartesian"].verdict == "fail"
    assert abs(cartesian["cartesian"].target_length_change) > Cell().tolerances.compression


@WIDE
def test_authors_cartesian_over_stretches_the_wider_cloth(shared: Shared) -> None:
    # the paper's Fig. 7(b): normalised, f rescales the training edge by the folded edges' sizes
    cartesian = shared_run(shared, "cloth_unfold", "train.mcap", "test_wide")["cartesian"]
    assert cartesian.verdict == "fail"
    assert cartesian.max_stretch > Cell().tolerances.stretch
    assert cartesian.target_length_change > Cell().tolerances.stretch


@STRAIGHTEN_TEST_2
def test_report_tables_on_the_sample_straightening(tmp_path: Path, shared: Shared) -> None:
    """On `tsreg run`'s folder of test_2 (run from the repository's root: it records the
    recordings as sample_data/...), which test_makefile.py compares with pipelines.mk's."""
    out = straighten_test_2(shared).out
    result = CliRunner().invoke(
        app, ["report", str(out), "--no-figures", "--out", str(tmp_path / "REPORT.md")]
    )
    assert result.exit_code == 0, result.stderr
    assert_golden_text("pipeline/straighten_test_2.REPORT.md", (tmp_path / "REPORT.md").read_text())
