"""The interpreter one instruction at a time: gripper I/O, waits, timeouts, hand-shakes, motions."""

import numpy as np
import pytest

from tsreg_cli.fanuc.program import (
    CartesianPos,
    FrameSelect,
    Instruction,
    JointPos,
    Jump,
    Label,
    Motion,
    Program,
    Remark,
    SetOutput,
    SetTimeout,
    WaitInput,
    WaitTime,
)
from tsreg_cli.kinematics.config import Config
from tsreg_cli.kinematics.lrmate import MAX_SPEED_DEG_S, from_fanuc
from tsreg_cli.models.cell import Arm, Cell
from tsreg_cli.simulate.interpreter import (
    MAX_MOTIONS,
    PROFILE_PEAK,
    ArmContext,
    ArmState,
    History,
    Step,
    WaitSync,
    arm_context,
    arm_process,
    execute,
    handshake_answered,
    next_answer,
    run_programs,
    start_state,
)

CELL = Cell()
GRIPPER = CELL.right.gripper
HAND = CELL.right.handshake
HOME = JointPos(1, 1, 1, CELL.right.home_deg, "HOME")


def context(
    *instructions: Instruction, positions: tuple[JointPos | CartesianPos, ...] = ()
) -> ArmContext:
    program = Program("T", "", tuple(instructions), (HOME, *positions))
    return arm_context(program, "right", CELL.right, CELL)


def run(ctx: ArmContext, state: ArmState | None = None, until: int | None = None) -> list[Step]:
    """Execute instructions from ``state`` (default: the start) up to index ``until``."""
    state = start_state(ctx) if state is None else state
    steps = []
    end = len(ctx.program.instructions) if until is None else until
    while state.pc < end and not state.halted:
        steps.append(execute(ctx, state))
        state = steps[-1].state
    return steps


def test_close_output_starts_the_jaws_once() -> None:
    ctx = context(
        WaitTime(1.5),
        SetOutput("RO", GRIPPER.open_ro, False),
        SetOutput("RO", GRIPPER.close_ro, True),
        SetOutput("RO", GRIPPER.close_ro, True),
    )
    steps = run(ctx)
    grips = [s.grip for s in steps if s.grip is not None]
    assert len(grips) == 1
    assert grips[0].closed and grips[0].line == 3
    assert grips[0].time == pytest.approx(1.5 + GRIPPER.actuation_s)
    assert steps[-1].state.jaws_closed


def test_both_gripper_outputs_on_move_nothing() -> None:
    ctx = context(SetOutput("RO", GRIPPER.close_ro, True), SetOutput("RO", GRIPPER.open_ro, True))
    steps = run(ctx)
    assert steps[0].grip is not None and steps[1].grip is None
    assert steps[1].state.jaws_closed  # open and close both ON: the valve keeps its position


def close_then_wait(centiseconds: int, label: int) -> ArmContext:
    return context(
        SetOutput("RO", GRIPPER.open_ro, False),
        SetOutput("RO", GRIPPER.close_ro, True),
        SetTimeout(centiseconds),
        WaitInput("DI", GRIPPER.closed_di, True, label),
        Remark("after"),
        Label(91, "GRIP NOT CLOSED"),
    )


def test_gripper_wait_ends_when_the_jaws_are_closed() -> None:
    steps = run(close_then_wait(300, 91), until=4)
    assert steps[-1].state.clock == pytest.approx(GRIPPER.actuation_s)
    assert steps[-1].state.pc == 4
    assert steps[-1].violations == ()


def test_gripper_wait_longer_than_the_timeout_jumps_to_its_label() -> None:
    ctx = close_then_wait(10, 91)
    steps = run(ctx, until=4)
    (timeout,) = steps[-1].violations
    assert timeout.kind == "gripper_timeout" and timeout.line == 4
    assert timeout.time_s == pytest.approx(0.10)
    assert steps[-1].state.pc == 5  # the index of LBL[91]


def test_wait_without_timeout_label_halts_the_program() -> None:
    ctx = context(WaitInput("DI", GRIPPER.closed_di, True, 0), Remark("never"))
    (step,) = run(ctx)
    assert step.state.halted
    assert [v.kind for v in step.violations] == ["gripper_timeout"]


def test_unwired_input_is_one_io_violation() -> None:
    ctx = context(SetTimeout(50), WaitInput("RI", 4, True, 91), Label(91))
    steps = run(ctx)
    assert [(v.kind, v.line) for v in steps[1].violations] == [("io", 2)]
    assert steps[1].state.clock == pytest.approx(0.5)


def test_hand_shake_wait_asks_the_scheduler_and_stays_at_the_wait() -> None:
    ctx = context(WaitTime(2.0), WaitInput("DI", HAND.in_di, True, 93), Remark("on"), Label(93))
    before = run(ctx, until=1)[-1].state
    step = execute(ctx, before)
    assert step.request == WaitSync(2.0, True, 30.0)
    assert step.state == before
    met = handshake_answered(ctx, before, 7.5)
    assert met.state.pc == 2 and met.state.clock == 7.5 and met.violations == ()
    timed_out = handshake_answered(ctx, before, None)
    assert timed_out.state.pc == 3 and timed_out.state.clock == pytest.approx(32.0)
    assert [v.kind for v in timed_out.violations] == ["handshake_timeout"]


def test_joint_move_lasts_as_long_as_its_slowest_joint() -> None:
    target = (30.0, 10.0, -5.0, 0.0, -90.0, 0.0)
    ctx = context(Motion("J", 2, 50, "FINE"), positions=(JointPos(2, 1, 1, target),))
    (step,) = run(ctx)
    assert step.segment is not None
    travel = np.abs(from_fanuc(np.array(target)) - from_fanuc(np.array(CELL.right.home_deg)))
    expected = PROFILE_PEAK * float(np.max(travel / (MAX_SPEED_DEG_S * 0.5)))
    assert step.segment.t1 - step.segment.t0 == pytest.approx(expected)
    assert step.state.clock == pytest.approx(expected)
    np.testing.assert_allclose(step.state.q, from_fanuc(np.array(target)))


def test_unreachable_position_halts_with_a_reach_violation() -> None:
    far = CartesianPos(
        2, 1, 1, Config(False, True, True, (0, 0, 0)), (2000.0, 0.0, 100.0), (180.0, 0.0, 0.0)
    )
    frames = (FrameSelect("UFRAME_NUM", 1), FrameSelect("UTOOL_NUM", 1))
    ctx = context(*frames, Motion("L", 2, 100, "FINE"), Remark("never"), positions=(far,))
    *_, step = run(ctx)
    assert step.state.halted and step.segment is None
    assert [v.kind for v in step.violations] == ["reach"]
    assert "P[2]" in step.violations[0].message


def test_endless_loop_is_stopped_and_reported() -> None:
    program = Program("LOOP", "", (Label(1), Jump(1)), (HOME,))
    process = arm_process(program, "right", CELL.right, CELL)
    with pytest.raises(StopIteration) as stop:
        next(process)
    trace = stop.value.value
    assert [(v.kind, v.message) for v in trace.violations] == [("io", "endless loop")]


def test_a_loop_of_motions_is_stopped_after_max_motions() -> None:
    """A JMP back over motions (a hand edit) ends as an endless loop at the jump after
    MAX_MOTIONS motions; before, it solved and sampled 25,000 motions per arm (hours)."""
    away = JointPos(2, 1, 1, (10.0, *CELL.right.home_deg[1:]), "away")
    loop = (Label(1), Motion("J", 2, 100, "FINE"), Motion("J", 1, 100, "FINE"), Jump(1))
    program = Program("LOOP", "", loop, (HOME, away))
    with pytest.raises(StopIteration) as stop:
        next(arm_process(program, "right", CELL.right, CELL))
    trace = stop.value.value
    assert len(trace.segments) == MAX_MOTIONS
    assert [(v.kind, v.line, v.message) for v in trace.violations] == [("io", 4, "endless loop")]


def test_next_answer_prefers_a_partner_that_reached_the_level() -> None:
    waiting: dict[Arm, WaitSync] = {
        "left": WaitSync(1.0, True, 30.0),
        "right": WaitSync(0.5, True, 30.0),
    }
    histories: dict[Arm, History] = {"left": [], "right": [(3.0, True)]}
    assert next_answer(waiting, histories, {"left", "right"}) == ("left", 3.0)


def test_next_answer_times_out_a_wait_whose_partner_answered_too_late_or_ended() -> None:
    late: dict[Arm, WaitSync] = {"left": WaitSync(1.0, True, 2.0)}
    assert next_answer(late, {"left": [], "right": [(5.0, True)]}, {"left", "right"}) == (
        "left",
        None,
    )
    ended: dict[Arm, WaitSync] = {"left": WaitSync(1.0, True, 30.0)}
    assert next_answer(ended, {"left": [], "right": []}, {"left"}) == ("left", None)


def test_next_answer_times_out_the_earliest_deadline_when_both_wait() -> None:
    waiting: dict[Arm, WaitSync] = {
        "left": WaitSync(1.0, True, 30.0),
        "right": WaitSync(0.0, True, 10.0),
    }
    assert next_answer(waiting, {"left": [], "right": []}, {"left", "right"}) == ("right", None)


def test_hand_shake_between_two_programs_releases_the_early_arm() -> None:
    def program(name: str, delay: float) -> Program:
        return Program(
            name,
            "",
            (
                WaitTime(delay),
                SetOutput("DO", HAND.out_do, True),
                WaitInput("DI", HAND.in_di, True, 93),
                Jump(99),
                Label(93),
                Label(99),
            ),
            (HOME,),
        )

    traces = run_programs({"left": program("L", 1.0), "right": program("R", 4.0)}, CELL)
    assert traces["left"].end_time == pytest.approx(4.0)
    assert traces["right"].end_time == pytest.approx(4.0)
    assert not traces["left"].violations and not traces["right"].violations
