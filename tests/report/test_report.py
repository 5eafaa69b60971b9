"""`tsreg report`: golden tables, the paper check on known numbers, figures and error paths."""

import re
from pathlib import Path

import pytest
from typer.testing import CliRunner

from tests.goldens import assert_golden_text
from tests.report.fixtures import write_cloth_run, write_rope_run
from tsreg_cli.cli import app
from tsreg_cli.errors import InputFileError
from tsreg_cli.pipeline import RunFolder
from tsreg_cli.report.document import compose_report, figure_names, overview_name
from tsreg_cli.report.paper import paper_check
from tsreg_cli.report.tables import space_rows

runner = CliRunner()


@pytest.fixture(scope="module")
def runs(tmp_path_factory: pytest.TempPathFactory) -> Path:
    root = tmp_path_factory.mktemp("runs")
    write_rope_run(root / "straighten-test_2")
    write_cloth_run(root / "unfold-narrow")
    return root


def test_report_matches_golden(runs: Path) -> None:
    data = [
        RunFolder(runs / "straighten-test_2").load_run(),
        RunFolder(runs / "unfold-narrow").load_run(),
    ]
    text = compose_report(data, figure_names(data, "REPORT.md"), overview_name("REPORT.md"))
    assert_golden_text("report/REPORT.md", text)


def test_rows_carry_the_cartesian_failures(runs: Path) -> None:
    rope = {r.space: r for r in space_rows(RunFolder(runs / "straighten-test_2").load_run())}
    assert rope["tangent"].verdict == "pass"
    assert abs(rope["tangent"].length_target / rope["tangent"].length_before - 1) < 1e-9
    assert rope["cartesian"].verdict == "fail"
    assert rope["cartesian"].max_stretch > 0.05
    cloth = {r.space: r for r in space_rows(RunFolder(runs / "unfold-narrow").load_run())}
    assert cloth["cartesian"].target.along_change == pytest.approx(-0.04, abs=1e-3)
    assert cloth["cartesian"].target.cross_shift == pytest.approx(0.05, abs=1e-9)
    assert cloth["tangent"].target.along_change == pytest.approx(0.0, abs=1e-3)


def test_paper_check_only_for_cloth_and_says_compressed(runs: Path) -> None:
    rope = RunFolder(runs / "straighten-test_2").load_run()
    assert paper_check(rope, space_rows(rope)) == []
    cloth = RunFolder(runs / "unfold-narrow").load_run()
    text = " ".join(paper_check(cloth, space_rows(cloth)))
    assert "-4.0 cm against the test edge (is compressed)" in text
    assert "+5.0 cm across it" in text
    assert "keeps the cloth's length" in text


def test_a_tangent_target_integrated_from_the_moving_end_is_called_misplaced(
    tmp_path: Path,
) -> None:
    run = RunFolder(write_cloth_run(tmp_path / "corner", tangent_anchor=0)).load_run()
    rows = {r.space: r for r in space_rows(run)}
    tangent = rows["tangent"]
    assert tangent.held == 28 and tangent.anchor == 0
    assert tangent.target.held_moved > 0.05
    assert tangent.target.length == pytest.approx(tangent.length_before)
    text = " ".join(paper_check(run, list(rows.values())))
    assert "integrated from node 0, not from the node the training leaves in place" in text
    assert rows["cartesian"].target.held_moved == pytest.approx(0.05, abs=1e-9)


def test_command_writes_report_and_figures(runs: Path, tmp_path: Path) -> None:
    out = tmp_path / "out" / "REPORT.md"
    result = runner.invoke(
        app,
        ["report", str(runs / "straighten-test_2"), str(runs / "unfold-narrow"), "--out", str(out)],
    )
    assert result.exit_code == 0, result.stderr
    text = out.read_text()
    figures = ["REPORT.overview.png", "REPORT.straighten-test_2.png", "REPORT.unfold-narrow.png"]
    for name in figures:
        assert f"]({name})" in text
        assert (out.parent / name).read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.name for p in out.parent.iterdir()) == sorted(["REPORT.md", *figures])


def _linked(report: Path) -> set[str]:
    return set(re.findall(r"!\[[^\]]*\]\(([^)]+)\)", report.read_text()))


def test_two_reports_in_one_folder_keep_their_own_figures(runs: Path, tmp_path: Path) -> None:
    """`make experiments` writes straighten.md, unfold.md, ... and REPORT.md into one folder: a
    later report must not overwrite (or link to) an earlier one's figures."""
    folder = tmp_path / "out"
    rope, cloth = str(runs / "straighten-test_2"), str(runs / "unfold-narrow")
    assert runner.invoke(app, ["report", rope, "--out", str(folder / "rope.md")]).exit_code == 0
    first = {p.name: p.read_bytes() for p in folder.iterdir()}
    result = runner.invoke(app, ["report", cloth, rope, "--out", str(folder / "all.md")])
    assert result.exit_code == 0, result.stderr
    assert {name: (folder / name).read_bytes() for name in first} == first
    rope_figures, all_figures = _linked(folder / "rope.md"), _linked(folder / "all.md")
    assert rope_figures == {"rope.overview.png", "rope.straighten-test_2.png"}
    assert all_figures == {
        "all.overview.png", "all.unfold-narrow.png", "all.straighten-test_2.png"
    }  # fmt: skip
    assert {p.name for p in folder.iterdir()} == {"rope.md", "all.md"} | rope_figures | all_figures


def test_not_a_run_folder_is_one_line_and_writes_nothing(tmp_path: Path) -> None:
    (tmp_path / "empty").mkdir()
    out = tmp_path / "out" / "REPORT.md"
    result = runner.invoke(app, ["report", str(tmp_path / "empty"), "--out", str(out)])
    assert result.exit_code == 2
    assert result.stderr.strip().splitlines() == [
        f"tsreg report: error: {tmp_path / 'empty'}: not a run folder: no summary.json "
        "(run `tsreg run` first)"
    ]
    assert not out.parent.exists()


def test_missing_warp_names_the_file(runs: Path, tmp_path: Path) -> None:
    broken = write_cloth_run(tmp_path / "broken")
    RunFolder(broken).space("cartesian").warp.unlink()
    with pytest.raises(InputFileError, match=r"cartesian/warp.json: missing \(cartesian space"):
        RunFolder(broken).load_run()


def test_figure_names_are_distinct() -> None:
    class Named:
        def __init__(self, name: str) -> None:
            self.name = name

    runs = [Named("a b"), Named("a b"), Named("c"), Named("overview")]
    names = figure_names(runs, "my report.md")  # type: ignore[arg-type]
    assert names == [
        "my-report.a-b.png", "my-report.a-b-2.png", "my-report.c.png", "my-report.overview-2.png"
    ]  # fmt: skip
    assert overview_name("my report.md") == "my-report.overview.png"  # a run's never takes it
