"""Programs as controllers write them back, played back: registers, position registers and their
offsets, IF, CALL and END. A controller-formatted program with a register loop, offsets and a
CALL moves the arm along the same TCP path as the tsreg-written program with those positions
spelled out; every motion, wherever its position came from, is checked the same way."""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from tsreg_cli.fanuc.parser import parse_ls
from tsreg_cli.fanuc.program import (
    Abort,
    Call,
    CartesianPos,
    End,
    FrameSelect,
    If,
    Instruction,
    JointPos,
    Jump,
    Label,
    Motion,
    Program,
    Remark,
    SetOutput,
    SetTimeout,
    UserAlarm,
    WaitInput,
    WaitTime,
)
from tsreg_cli.fanuc.registers import (
    Condition,
    Constant,
    Element,
    PosRegister,
    Register,
    SetPosition,
    SetRegister,
    Taught,
)
from tsreg_cli.fanuc.writer import write_ls
from tsreg_cli.kinematics.config import Config
from tsreg_cli.models.cell import Cell
from tsreg_cli.models.report import Violation
from tsreg_cli.simulate.interpreter import MAX_CALL_DEPTH, ArmTrace, run_programs
from tsreg_cli.simulate.motion import sample_arm
from tsreg_cli.simulate.safeguards import abort_findings, stale_start_findings

CELL = Cell()
CONTROLLER = Path(__file__).resolve().parents[1] / "fanuc" / "controller"
HOME = JointPos(1, 1, 1, CELL.left.home_deg, "HOME")
START = CartesianPos(
    2,
    1,
    1,
    Config(False, True, True, (0, 0, 0)),
    (650.0, 250.0, 5.0),
    (180.0, 0.0, -0.5),
    "row start",
)  # P[2] of TSREG_L.LS


def controller_programs() -> tuple[Program, dict[str, Program]]:
    main = parse_ls((CONTROLLER / "TSREG_L.LS").read_text())[0]
    grip = parse_ls((CONTROLLER / "GRIP_PULSE.LS").read_text())[0]
    return main, {grip.name: grip}


def spelled_out() -> Program:
    """The controller program's path written as tsreg writes programs: every position a P[],
    the called gripper pulse inline, no registers."""
    grip: list[Instruction] = [
        SetOutput("RO", 2, False),
        SetOutput("RO", 1, True),
        WaitTime(0.5),
        SetOutput("RO", 1, False),
        SetOutput("RO", 2, True),
        WaitTime(0.5),
    ]
    instructions: list[Instruction] = [
        FrameSelect("UFRAME_NUM", 1),
        FrameSelect("UTOOL_NUM", 1),
        Motion("J", 1, 30.0, "FINE"),
    ]
    positions: list[JointPos | CartesianPos] = [HOME]
    for k in range(3):
        y = 250.0 - 50.0 * k
        above = replace(START, index=2 * k + 2, xyz_mm=(650.0, y, 65.0), comment="")
        down = replace(START, index=2 * k + 3, xyz_mm=(650.0, y, 5.0), comment="")
        positions += [above, down]
        instructions += [
            Motion("J", above.index, 30.0, "FINE"),
            Motion("L", down.index, 80.0, "FINE"),
            *grip,
            Motion("L", above.index, 80.0, "FINE"),
        ]
    instructions.append(Motion("J", 1, 30.0, "FINE"))
    program = Program("TSREG_L", "spelled out", tuple(instructions), tuple(positions))
    return parse_ls(write_ls(program))[0]


def left(program: Program, called: dict[str, Program] | None = None) -> ArmTrace:
    return run_programs({"left": program}, CELL, called or {})["left"]


def where(trace: ArmTrace) -> list[tuple[str, str, int]]:
    return [(v.kind, v.program, v.line) for v in trace.violations]


def test_the_controller_program_moves_along_the_spelled_out_path() -> None:
    main, called = controller_programs()
    assert main.positions[1] == START
    ours = left(main, called)
    theirs = left(spelled_out())
    assert ours.violations == [] and theirs.violations == []
    assert len(ours.segments) == len(theirs.segments) == 3 * 3 + 2
    mine, other = sample_arm(ours, CELL, 0.02), sample_arm(theirs, CELL, 0.02)
    assert mine.violations == [] and other.violations == []
    np.testing.assert_allclose(mine.samples.times, other.samples.times, atol=1e-9)
    np.testing.assert_allclose(mine.samples.tcp, other.samples.tcp, atol=1e-9)
    np.testing.assert_allclose(mine.samples.joints, other.samples.joints, atol=1e-9)
    assert [(g.time, g.closed) for g in ours.grips] == [(g.time, g.closed) for g in theirs.grips]
    # the gripper acts in the called program, at its lines; the motions are the main program's
    assert {(g.program, g.line) for g in ours.grips} == {("GRIP_PULSE", 3), ("GRIP_PULSE", 6)}
    assert {s.program for s in ours.segments} == {"TSREG_L"}
    assert ours.end_time == pytest.approx(theirs.end_time)


def test_tool_offset_and_user_offset_reach_the_same_point_above_a_tool_pointing_down() -> None:
    main, called = controller_programs()
    trace = left(main, called)
    approach, grasp, lift = trace.segments[1:4]
    np.testing.assert_allclose(approach.pose1, lift.pose1, atol=1e-12)
    np.testing.assert_allclose(
        approach.pose1[:3, 3] - grasp.pose1[:3, 3], [0, 0, 0.060], atol=1e-12
    )
    # the next grasp is 50 mm along -Y: PR[1,2] was lowered by the program
    np.testing.assert_allclose(trace.segments[5].pose1[:3, 3] - grasp.pose1[:3, 3], [0, -0.05, 0])


def program(*instructions: Instruction, name: str = "TSREG_L") -> Program:
    return Program(name, "", (FrameSelect("UFRAME_NUM", 1), FrameSelect("UTOOL_NUM", 1),
                               *instructions), (HOME, START))  # fmt: skip


def test_a_position_register_used_before_it_is_set_stops_the_arm_at_its_line() -> None:
    trace = left(program(Motion("J", 1, 30.0, "FINE"), Motion("L", 5, 80.0, "FINE", register=True)))
    assert where(trace) == [("register", "TSREG_L", 4)]
    assert trace.violations[0].message.startswith("PR[5] is used before the program sets it")
    assert len(trace.segments) == 1


@pytest.mark.parametrize(
    ("instruction", "message"),
    [
        (
            Motion("L", 2, 80.0, "FINE", offset=PosRegister(7)),
            "PR[7] is used before the program sets it",
        ),
        (SetRegister(Element(7, 3), Constant(5.0)), "PR[7] is used before the program sets it"),
        (SetPosition(PosRegister(1), PosRegister(7)), "PR[7] is used before the program sets it"),
        (SetRegister(Register(1), Register(9), "+", Constant(1.0)), "R[9] is used before"),
        (If((Condition(Register(9), "=", Constant(1.0)),), Jump(1)), "R[9] is used before"),
        (SetRegister(Register(1), Constant(1.0), "/", Constant(0.0)), "division by zero (/)"),
        (SetRegister(Register(1), Constant(7.0), "MOD", Constant(0.0)), "division by zero (MOD)"),
        (
            SetPosition(PosRegister(1), Taught(1), "+", Taught(2)),
            "a joint and a Cartesian position cannot be added",
        ),
    ],
)
def test_register_data_the_program_does_not_have_stops_it_at_its_line(
    instruction: Instruction, message: str
) -> None:
    trace = left(program(Label(1), instruction, Remark("never")))
    assert where(trace) == [("register", "TSREG_L", 4)]
    assert message in trace.violations[0].message


def test_an_offset_that_turns_or_a_joint_offset_is_refused() -> None:
    turned = SetRegister(Element(4, 6), Constant(10.0))
    offset = Motion("L", 2, 80.0, "FINE", offset=PosRegister(4))
    base = [
        SetPosition(PosRegister(4), Taught(2)),
        SetPosition(PosRegister(4), PosRegister(4), "-", PosRegister(4)),
    ]
    trace = left(program(*base, turned, offset))
    assert where(trace) == [("register", "TSREG_L", 6)]
    assert "only offsets along X, Y, Z are played back" in trace.violations[0].message
    joint = left(program(SetPosition(PosRegister(4), Taught(1)), offset))
    assert "PR[4] is a joint position" in joint.violations[0].message
    on_joint = left(program(*base, Motion("J", 1, 30.0, "FINE", offset=PosRegister(4))))
    assert "P[1] is a joint position: offsets move X, Y, Z" in on_joint.violations[0].message


def test_a_position_register_moves_in_the_frames_selected_when_it_runs() -> None:
    set_first = SetPosition(PosRegister(1), Taught(2))
    unset = Program(
        "T", "", (set_first, Motion("L", 1, 80.0, "FINE", register=True)), (HOME, START)
    )
    assert [(v.kind, v.line) for v in left(unset).violations] == [("frame", 2)]
    assert left(unset).violations[0].message == (
        "PR[1]: UFRAME_NUM is not set before the first Cartesian motion"
    )


def test_register_arithmetic_follows_the_controller() -> None:
    """7 DIV 2 = 3, -7 DIV 2 = -3, -7 MOD 2 = -1, 1/4 = .25: the loop runs once per count."""
    r = Register
    steps: list[Instruction] = [
        SetRegister(r(1), Constant(-7.0), "DIV", Constant(2.0)),
        SetRegister(r(2), Constant(-7.0), "MOD", Constant(2.0)),
        SetRegister(r(3), Constant(1.0), "/", Constant(4.0)),
        SetRegister(r(4), r(1), "*", r(2)),  # 3
        SetRegister(r(5), Constant(0.0)),
        Label(1),
        Motion("J", 1, 30.0, "FINE"),
        SetRegister(r(5), r(5), "+", r(3)),
        If((Condition(r(5), "<", r(4)), Condition(r(5), "<>", Constant(99.0))), Jump(1)),
    ]
    trace = left(program(*steps))
    assert trace.violations == []
    assert len(trace.segments) == 12  # 0, .25, ... 2.75 < 3


def test_or_conditions_and_a_conditional_call() -> None:
    sub = Program(
        "SUB", "", (Motion("J", 1, 30.0, "FINE"), End(), Motion("J", 1, 30.0, "FINE")), (HOME,)
    )
    then = Call("SUB")
    steps: list[Instruction] = [
        SetRegister(Register(1), Constant(2.0)),
        If(
            (
                Condition(Register(1), "=", Constant(1.0)),
                Condition(Register(1), ">=", Constant(2.0)),
            ),
            then,
            "OR",
        ),
        If(
            (
                Condition(Register(1), "=", Constant(1.0)),
                Condition(Register(1), ">=", Constant(2.0)),
            ),
            then,
            "AND",
        ),
    ]
    trace = left(program(*steps), {"SUB": sub})
    assert trace.violations == []
    assert [(s.program, s.line) for s in trace.segments] == [("SUB", 1)]  # END returned


def test_a_motion_of_a_called_program_is_checked_and_reported_there() -> None:
    far = replace(START, xyz_mm=(1500.0, 250.0, 5.0))
    sub = Program("REACH", "", (Remark("too far"), Motion("L", 2, 80.0, "FINE")), (HOME, far))
    trace = left(
        program(Motion("J", 1, 30.0, "FINE"), Call("REACH"), Remark("after")), {"REACH": sub}
    )
    assert where(trace) == [("reach", "REACH", 2)]


def test_a_called_program_with_its_own_positions_and_labels_returns_after_its_call() -> None:
    aside = JointPos(1, 1, 1, (20.0, 0.0, 0.0, 0.0, -90.0, 0.0), "ASIDE")
    jumps = (Jump(5), Label(4), Motion("J", 1, 30.0, "FINE"), Jump(6))
    sub = Program(
        "SUB", "", (*jumps, Label(5), Motion("J", 1, 30.0, "FINE"), Jump(4), Label(6)), (aside,)
    )
    trace = left(program(Call("SUB"), Motion("L", 2, 80.0, "FINE")), {"SUB": sub})
    assert trace.violations == []
    assert [(s.program, s.line) for s in trace.segments] == [("SUB", 6), ("SUB", 3), ("TSREG_L", 4)]
    assert trace.segments[0].q1[0] == pytest.approx(20.0)  # the called program's own P[1]


def test_a_call_of_a_program_not_loaded_and_an_endless_recursion_stop_at_their_line() -> None:
    missing = left(program(Call("NOWHERE"), Remark("never")))
    assert where(missing) == [("call", "TSREG_L", 3)]
    assert missing.violations[0].message.startswith("CALL NOWHERE: no program NOWHERE was loaded")
    recursive = Program("DEEP", "", (Remark("again"), Call("DEEP")), ())
    deep = left(program(Call("DEEP")), {"DEEP": recursive})
    assert where(deep) == [("call", "DEEP", 2)]
    assert f"more than {MAX_CALL_DEPTH} calls deep" in deep.violations[0].message


def test_the_endless_loop_guard_holds_across_calls() -> None:
    sub = Program("SUB", "", (Motion("J", 1, 30.0, "FINE"),), (HOME,))
    trace = left(program(Label(1), Call("SUB"), Jump(1)), {"SUB": sub})
    assert [v.message for v in trace.violations] == ["endless loop"]


def test_end_stops_the_main_program() -> None:
    trace = left(program(End(), Motion("J", 1, 30.0, "FINE")))
    assert trace.segments == [] and trace.violations == []


def test_every_violation_names_a_program_the_arm_ran() -> None:
    def names(violations: list[Violation]) -> set[str]:
        return {v.program for v in violations}

    far = replace(START, xyz_mm=(1500.0, 250.0, 5.0))
    sub = Program("REACH", "", (Motion("L", 2, 80.0, "FINE"),), (HOME, far))
    trace = left(program(Call("REACH")), {"REACH": sub})
    assert names(trace.violations) == {"REACH"}


def test_a_position_register_motion_is_checked_like_any_other() -> None:
    """PR[1] lowered 50 mm under the table top by element arithmetic, moved to by a called
    program: the sampled motion is refused there, at the called program's line."""
    sub = Program("DOWN", "", (Remark("down"), Motion("L", 1, 80.0, "FINE", register=True)), ())
    steps = (
        SetPosition(PosRegister(1), Taught(2)),
        SetRegister(Element(1, 3), Constant(-50.0)),
        Motion("J", 1, 30.0, "FINE"),
        Call("DOWN"),
    )
    trace = left(program(*steps), {"DOWN": sub})
    assert trace.violations == []
    found = sample_arm(trace, CELL, 0.02).violations
    assert ("table", "DOWN", 2) in [(v.kind, v.program, v.line) for v in found]


def test_the_hand_shake_safeguards_look_into_called_programs() -> None:
    hand = CELL.left.handshake
    raised, reset = SetOutput("DO", hand.out_do, True), SetOutput("DO", hand.out_do, False)
    main = program(raised, Call("FAIL"), reset)
    fail = Program("FAIL", "", (UserAlarm(1), Abort()), ())
    found = abort_findings({"left": main}, CELL, {"FAIL": fail})
    assert [(v.kind, v.program, v.line) for v in found] == [("io", "FAIL", 2)]
    safe = replace(fail, instructions=(reset, UserAlarm(1), Abort()))
    assert abort_findings({"left": main}, CELL, {"FAIL": safe}) == []
    # the start check moved into a called program still keeps the arm at HOME
    check = (SetTimeout(300), WaitInput("DI", hand.in_di, False, 1), End(), Label(1), Abort())
    starts = program(Call("START"), Motion("J", 1, 30.0, "FINE"), WaitInput("DI", hand.in_di, True))
    checked = Program("START", "", check, ())
    assert stale_start_findings({"left": starts}, CELL, {"START": checked}) == []
    unchecked = replace(checked, instructions=(End(),))
    (moved,) = stale_start_findings({"left": starts}, CELL, {"START": unchecked})
    assert (moved.program, moved.line) == ("TSREG_L", 4)
