"""A plan folder read back with the programs its programs CALL: each called program is NAME.LS
beside them, read and checked the same way; a CALL of a program the folder lacks is refused at its
line."""

import re
from pathlib import Path

import pytest

from tests.plan.samples import rope_drag_warp
from tsreg_cli.errors import InputFileError
from tsreg_cli.fanuc.program import Call, Instruction, Program, Remark, WaitTime
from tsreg_cli.fanuc.writer import write_ls
from tsreg_cli.models.cell import Cell
from tsreg_cli.plan.folder import plan_goal, read_plan
from tsreg_cli.plan.gate import GatedPlan, gate
from tsreg_cli.simulate.playback import play_back

CELL = Cell()


def macro(name: str, *then: str) -> str:
    """A program without motion that waits a little, then CALLs ``then``."""
    body: tuple[Instruction, ...] = (Remark(f"{name.lower()} macro"), WaitTime(0.1))
    body += tuple(Call(t) for t in then)
    return write_ls(Program(name, "", body, (), subtype="Macro"))


@pytest.fixture
def planned() -> GatedPlan:
    result = gate(rope_drag_warp(0.62), CELL, force=False)
    assert result.problems == []
    return result


@pytest.fixture
def folder(tmp_path: Path, planned: GatedPlan) -> Path:
    """The rope drag's plan, its right arm calling WAVE where it said 'done'."""
    result = planned
    for name, text in result.files.items():
        (tmp_path / name).write_text(text)
    right = tmp_path / "TSREG_R.LS"
    right.write_text(right.read_text().replace("!done ;", "CALL WAVE ;"))
    (tmp_path / "WAVE.LS").write_text(macro("WAVE", "HELLO"))
    (tmp_path / "hello.ls").write_text(macro("HELLO"))
    return tmp_path


def call_line(path: Path, name: str) -> int:
    return next(
        k for k, line in enumerate(path.read_text().splitlines(), 1) if f"CALL {name}" in line
    )


def test_called_programs_are_read_from_the_folder_and_played_back(
    folder: Path, planned: GatedPlan
) -> None:
    plan = read_plan(folder)
    assert sorted(plan.called) == ["HELLO", "TSREG_L", "TSREG_R", "WAVE"]
    assert plan.called["WAVE"].subtype == "Macro"
    start = rope_drag_warp(0.62).steps[0].before
    report = play_back(
        plan.programs, CELL, start, plan_goal(plan.manifest), called=plan.called
    ).report
    assert report.verdict == "pass", report.violations
    assert report.duration_s == pytest.approx(planned.report.duration_s + 0.2)  # WAVE's and HELLO's
    unloaded = play_back(plan.programs, CELL, start, plan_goal(plan.manifest)).report
    calling = re.search(r"(\d+):  CALL WAVE", (folder / "TSREG_R.LS").read_text())
    assert calling is not None
    assert [(v.kind, v.program, v.line) for v in unloaded.violations] == [
        ("call", "TSREG_R", int(calling[1]))
    ]


def test_a_call_of_a_program_the_folder_lacks_is_refused_at_its_line(folder: Path) -> None:
    (folder / "hello.ls").unlink()
    with pytest.raises(InputFileError) as err:
        read_plan(folder)
    line = call_line(folder / "WAVE.LS", "HELLO")
    assert str(err.value) == (
        f"{folder / 'WAVE.LS'}: line {line}: CALL HELLO: expected the program in "
        f"{folder / 'HELLO.LS'}, there is no such file"
    )


def test_a_called_file_of_another_program_is_refused(folder: Path) -> None:
    (folder / "hello.ls").write_text(macro("OTHER"))
    with pytest.raises(InputFileError, match=re.escape("hello.ls: /PROG OTHER, but ")) as err:
        read_plan(folder)
    assert f"WAVE.LS line {call_line(folder / 'WAVE.LS', 'HELLO')} calls it as HELLO" in str(
        err.value
    )


def test_a_malformed_called_program_is_refused_naming_its_file_and_line(folder: Path) -> None:
    wave = folder / "WAVE.LS"
    wave.write_text(wave.read_text().replace("WAIT   0.10(sec)", "WAIT 0.10 sec"))
    with pytest.raises(InputFileError) as err:
        read_plan(folder)
    line = next(k for k, text in enumerate(wave.read_text().splitlines(), 1) if "WAIT" in text)
    assert str(err.value).startswith(f"{wave}: line {line}: /MN 2: cannot read 'WAIT 0.10 sec'")
