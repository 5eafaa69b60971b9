"""The run folder's layout as docs/stages/run.md and `pipeline/folder.py` draw it, against
RunFolder."""

import re
from pathlib import Path

from typer.testing import CliRunner

import tsreg_cli.pipeline.folder
from tests.pages import indented_blocks, page, section
from tsreg_cli.cli import app
from tsreg_cli.pipeline import SPACE_ORDER, RunFolder

RUN_PAGE = section(page("stages/run.md"), "The run folder")
FILE = re.compile(r"[\w<>.-]+\.(?:json|png|LS)\b")


def drawn_files(block: str) -> set[Path]:
    """The files a layout drawing names: ``DIR/sub/  a.json, b.png  (made by)`` per line."""
    files: set[Path] = set()
    for line in block.splitlines():
        where, _, rest = re.sub(r"\(tsreg [^)]*\)\s*$", "", line).strip().partition(" ")
        if FILE.fullmatch(where.rsplit("/", 1)[-1]):
            files.add(Path(where))
        files |= {Path(where) / name for name in FILE.findall(rest)}
    return files


def placeholder_layout() -> set[Path]:
    """RunFolder's files with the drawings' placeholders for states, space, steps, programs."""
    run = RunFolder(Path("DIR"))
    one_step = run.files(
        train_states=["<state>"],
        test_states=["<state>"],
        spaces=["<space>"],  # type: ignore[list-item]
        steps=1,
        programs=["<program>.LS"],
        demo_states=[["<state>"]],
    )
    several = run.space("<space>").warp_pngs(2)  # type: ignore[arg-type]
    demos = {Path(str(p).replace("/demos/1/", "/demos/<k>/")) for p in one_step}
    return demos | {Path(re.sub(r"step\d+", "step<K>", str(p))) for p in several}


def _layout_block(text: str) -> str:
    blocks = [b for b in indented_blocks(text) if b.startswith("DIR/")]
    assert len(blocks) == 1, f"expected one layout drawing, found {len(blocks)}"
    return blocks[0]


def test_the_docs_draw_the_run_folder_of_runfolder() -> None:
    block = _layout_block(RUN_PAGE)
    assert drawn_files(block) == placeholder_layout()


def test_folder_module_draws_the_same_layout_as_the_docs() -> None:
    doc = tsreg_cli.pipeline.folder.__doc__
    assert doc is not None
    assert _layout_block(doc) == _layout_block(RUN_PAGE)


def test_several_steps_name_one_figure_per_step_and_one_step_one() -> None:
    space = RunFolder(Path("run")).space("tangent")
    assert [p.name for p in space.warp_pngs(1)] == ["warp.png"]
    assert [p.name for p in space.warp_pngs(3)] == [
        "warp.step1.png",
        "warp.step2.png",
        "warp.step3.png",
    ]


def test_relative_paths_are_what_the_summary_records() -> None:
    relative = RunFolder(Path())
    assert relative.space("cartesian").root.as_posix() == "cartesian"
    assert relative.space("cartesian").program("TSREG_L.LS").as_posix() == (
        "cartesian/plan/TSREG_L.LS"
    )


def test_summarize_without_a_playback_report_names_both_and_writes_nothing(tmp_path: Path) -> None:
    result = CliRunner().invoke(
        app, ["summarize", str(tmp_path), "--experiment", "x", "--train", "t", "--test", "u"]
    )
    assert result.exit_code == 2
    folder = RunFolder(tmp_path)
    reports = [folder.space(s).report for s in SPACE_ORDER]
    assert result.stderr.splitlines() == [
        f"tsreg summarize: error: {tmp_path}: neither {reports[0]} nor {reports[1]} exists; "
        "run `tsreg simulate`"
    ]
    assert not folder.summary.exists()


def test_every_space_gets_every_program_of_the_layout() -> None:
    files = RunFolder(Path()).files(
        train_states=iter(["state_0", "state_1"]),
        test_states=iter(["state_0"]),
        spaces=iter(SPACE_ORDER),
        steps=2,
        programs=iter(["A.LS", "B.LS"]),
    )
    for space in SPACE_ORDER:
        plan = RunFolder(Path()).space(space).plan
        assert {p for p in files if p.parent == plan} == {
            plan / "manifest.json",
            plan / "A.LS",
            plan / "B.LS",
        }
    # train: 2 states x 2 + demo; test: 2; each space: 5 + 2 figures + 2 programs; summary
    assert len(files) == 5 + 2 + 2 * (5 + 2 + 2) + 1
