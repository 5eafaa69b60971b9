"""Running the two programs the way the two controllers would, I/O hand-shakes included.

One program's progress is a small frozen :class:`ArmState`; :func:`execute` runs one instruction
on it and says what that did (a motion, a gripper event, problems, a hand-shake request). The
state holds the arm's registers (R[], PR[]) and the programs CALL entered; a called program runs
from the programs the playback loaded, by name, and returns to the line after its CALL.
:func:`arm_process` drives one program as a generator that yields whenever it sets a hand-shake
output or waits for its partner's; :func:`run_programs` interleaves the two by their clocks.
Motions become timed segments (their feasibility is checked later, by
:mod:`tsreg_cli.simulate.motion`).
"""

from collections.abc import Callable, Generator, Mapping
from dataclasses import replace
from types import MappingProxyType
from typing import Any, Final, NamedTuple

import numpy as np

from tsreg_cli.arrays import FloatArray
from tsreg_cli.fanuc.frames import base_to_world, robot_world_in_world, tool_matrix, world_to_base
from tsreg_cli.fanuc.program import (
    FORCED_MARK,
    Abort,
    Call,
    CartesianPos,
    End,
    FrameSelect,
    If,
    Jump,
    Label,
    Motion,
    Position,
    Program,
    Remark,
    SetOutput,
    SetTimeout,
    UserAlarm,
    WaitInput,
    WaitTime,
)
from tsreg_cli.fanuc.registers import SetPosition, SetRegister
from tsreg_cli.kinematics.config import Config
from tsreg_cli.kinematics.lrmate import MAX_SPEED_DEG_S, from_fanuc
from tsreg_cli.kinematics.poses import pose_matrix
from tsreg_cli.kinematics.solver import forward, solve_config
from tsreg_cli.models.cell import Arm, ArmCell, Cell
from tsreg_cli.models.report import Violation, ViolationKind
from tsreg_cli.simulate.registers import (
    Numbers,
    Positions,
    Problem,
    conditions_hold,
    offset_vector,
    position_register,
    set_position,
    set_register,
)

PROFILE_PEAK = 1.5
"""Peak / mean speed of the smooth-step profile s(u) = 3u^2 - 2u^3 every motion follows."""

ROTATION_DEG_S = 180.0
"""Orientation speed of linear moves, degrees per second (their duration covers both)."""

MAX_INSTRUCTIONS = 100_000
"""Instructions one program may execute before it is stopped as an endless loop."""

MAX_MOTIONS = 1_000
"""Motions one program may execute before it is stopped as an endless loop (a plan's program
makes about eight per step; each motion is solved and sampled, so a loop of motions would
run for hours before MAX_INSTRUCTIONS stopped it)."""

MAX_CALL_DEPTH: Final = 16
"""Programs one CALL may be nested in (the main program calls one, which calls another, ...): a
recursion that never ends is stopped there."""

FOREVER = 1e9
"""The bound, seconds, of a WAIT without TIMEOUT."""

UNSET = -1
"""UFRAME_NUM / UTOOL_NUM before the program selects one (the controller keeps whichever the
last program left: a Cartesian motion before the selection moves in an unknown frame)."""

ROBOT_WORLD = 0
"""UFRAME 0: positions in the robot's own world frame (the J2 axis height above its base)."""


class Segment(NamedTuple):
    """One motion: joints q0 -> q1 (degrees, description convention) from t0 to t1 seconds."""

    t0: float
    t1: float
    kind: str  # "J" or "L"
    q0: FloatArray
    q1: FloatArray
    pose0: FloatArray  # (4, 4) TCP in world at t0
    pose1: FloatArray  # (4, 4) TCP in world at t1
    line: int
    config: Config | None  # the target's CONFIG; None: a joint position
    blended: bool = False  # ends CNT > 0: the controller rounds the corner into the next motion
    holding: bool = False  # the jaws were closed when it started
    program: str = ""  # the program ``line`` is in ('': the arm's main program)


class GripEvent(NamedTuple):
    """The jaws finished closing (closed=True) or opening at ``time``; commanded at ``line``."""

    time: float
    closed: bool
    line: int
    program: str = ""  # the program ``line`` is in ('': the arm's main program)


class ArmTrace(NamedTuple):
    """Everything one program did."""

    arm: Arm
    program: str
    home: FloatArray
    segments: list[Segment]
    grips: list[GripEvent]
    violations: list[Violation]
    end_time: float


class SetSync(NamedTuple):
    """The program set its hand-shake output to ``level`` at ``time`` seconds."""

    time: float
    level: bool


class WaitSync(NamedTuple):
    """The program waits from ``time`` for its hand-shake input to show ``level``, at most
    ``timeout`` seconds; it is answered with the time that happened, or None (timed out)."""

    time: float
    level: bool
    timeout: float


SyncRequest = SetSync | WaitSync


class ArmContext(NamedTuple):
    """What one program runs with: the program, its arm in the cell, the tool, the programs it
    may call (itself among them) and their labels."""

    program: Program
    arm: Arm
    arm_cell: ArmCell
    tool: FloatArray  # (4, 4) TCP on the flange
    home: FloatArray  # (6,) deg, description convention
    labels: dict[str, dict[int, int]]  # program -> LBL number -> index of its instruction
    programs: Mapping[str, Program]  # by name


NO_NUMBERS: Final[Numbers] = MappingProxyType({})
NO_POSITIONS: Final[Positions] = MappingProxyType({})
Return = tuple[str, int]
"""Where a called program returns to: the caller's name and the index of its next instruction."""


class ArmState(NamedTuple):
    """A program between two instructions."""

    pc: int  # index of the next instruction
    clock: float  # seconds
    timeout: float  # $WAITTMOUT, seconds
    q: FloatArray  # (6,) joints, deg, description convention
    pose: FloatArray  # (4, 4) TCP in world
    outputs_on: frozenset[tuple[str, int]]  # (port, index) of the outputs that are ON
    jaws_closed: bool
    jaws_ready: float  # when the jaws finish their last movement, seconds
    halted: bool = False  # ABORT, an unreachable position or a timeout without a label
    uframe: int = UNSET  # UFRAME_NUM selected
    utool: int = UNSET  # UTOOL_NUM selected
    program: str = ""  # the program running ('': the main one)
    calls: tuple[Return, ...] = ()  # the CALLs it is in, innermost last
    numbers: Numbers = NO_NUMBERS  # R[] the programs set
    registers: Positions = NO_POSITIONS  # PR[] the programs set


class Step(NamedTuple):
    """What one instruction did: the state after it and what it produced."""

    state: ArmState
    segment: Segment | None = None
    grip: GripEvent | None = None
    violations: tuple[Violation, ...] = ()
    request: SyncRequest | None = None


def _labels(program: Program) -> dict[int, int]:
    return {ins.number: k for k, ins in enumerate(program.instructions) if isinstance(ins, Label)}


def arm_context(
    program: Program,
    arm: Arm,
    arm_cell: ArmCell,
    cell: Cell,
    called: Mapping[str, Program] = MappingProxyType({}),
) -> ArmContext:
    """The fixed part of running ``program`` on ``arm``; ``called``: the programs a CALL may run,
    by name."""
    programs = {**called, program.name: program}
    labels = {name: _labels(p) for name, p in programs.items()}
    home = from_fanuc(np.array(arm_cell.home_deg))
    return ArmContext(program, arm, arm_cell, tool_matrix(cell), home, labels, programs)


def start_state(ctx: ArmContext) -> ArmState:
    """At HOME, time 0, all outputs OFF, jaws open, $WAITTMOUT 30 s, no register set."""
    pose = base_to_world(ctx.arm_cell, forward(ctx.home[None], ctx.tool)[0])
    return ArmState(0, 0.0, 30.0, ctx.home, pose, frozenset(), False, 0.0, program=ctx.program.name)


def current(ctx: ArmContext, state: ArmState) -> Program:
    """The program ``state`` is running."""
    return ctx.programs[state.program] if state.program else ctx.program


def running(ctx: ArmContext, state: ArmState) -> bool:
    """Whether the program has an instruction left to execute (or a CALL to return from)."""
    return not state.halted and (
        state.pc < len(current(ctx, state).instructions) or bool(state.calls)
    )


def _violation(
    ctx: ArmContext, state: ArmState, line: int, kind: ViolationKind, message: str
) -> Violation:
    """A violation at ``line`` of the program ``state`` runs, at its clock."""
    return Violation(
        arm=ctx.arm,
        program=current(ctx, state).name,
        line=line,
        time_s=state.clock,
        kind=kind,
        message=message,
    )


def _duration(
    motion: Motion, q0: FloatArray, q1: FloatArray, p0: FloatArray, p1: FloatArray
) -> float:
    speed = motion.speed
    if motion.kind == "J":
        rates = MAX_SPEED_DEG_S * (speed / 100.0)
        return PROFILE_PEAK * float(np.max(np.abs(q1 - q0) / rates))
    distance = float(np.linalg.norm(p1[:3, 3] - p0[:3, 3])) * 1000.0
    cos = (np.trace(p0[:3, :3].T @ p1[:3, :3]) - 1.0) / 2.0
    angle = float(np.degrees(np.arccos(np.clip(cos, -1.0, 1.0))))
    return PROFILE_PEAK * max(distance / speed, angle / ROTATION_DEG_S)


def _frame_problem(state: ArmState, target: CartesianPos, name: str) -> str:
    """Why the controller would refuse to move to ``target`` (called ``name``) in the selected
    frames, or ''."""
    for frame, short, selected, taught in (
        ("UFRAME_NUM", "UF", state.uframe, target.uf),
        ("UTOOL_NUM", "UT", state.utool, target.ut),
    ):
        if selected == UNSET:
            return f"{name}: {frame} is not set before the first Cartesian motion"
        if selected != taught:
            return f"{name} is taught in {short} {taught} but {frame} is {selected}"
    return ""


def _translation(xyz_mm: tuple[float, float, float]) -> FloatArray:
    moved = np.eye(4)
    moved[:3, 3] = np.array(xyz_mm) / 1000.0
    return moved


class Offsets(NamedTuple):
    """The X, Y, Z mm a motion's ``Offset,PR[n]`` (user frame) and ``Tool_Offset,PR[n]`` (tool
    frame) move its target by (None: no such option)."""

    user: tuple[float, float, float] | None
    tool: tuple[float, float, float] | None


def _cartesian_world(ctx: ArmContext, target: CartesianPos, offsets: Offsets) -> FloatArray:
    """(4, 4) the TCP pose ``target`` asks for, in world: its offsets and user frame applied."""
    local = pose_matrix(np.array(target.xyz_mm) / 1000.0, np.array(target.wpr_deg))
    if offsets.user is not None:
        local = _translation(offsets.user) @ local
    if offsets.tool is not None:
        local = local @ _translation(offsets.tool)
    if target.uf == ROBOT_WORLD:
        moved: FloatArray = robot_world_in_world(ctx.arm_cell) @ local
        return moved
    return local


def _halt(ctx: ArmContext, state: ArmState, line: int, kind: ViolationKind, message: str) -> Step:
    found = _violation(ctx, state, line, kind, message)
    return Step(state._replace(pc=line, halted=True), violations=(found,))


def _target(ctx: ArmContext, state: ArmState, ins: Motion) -> tuple[Position, str] | Problem:
    """The position a motion goes to and its name; a position register is in the frames
    selected when the motion runs."""
    if not ins.register:
        return current(ctx, state).position(ins.pos), f"P[{ins.pos}]"
    pos = position_register(ins.pos, state.registers)
    if isinstance(pos, Problem):
        return pos
    if isinstance(pos, CartesianPos):
        pos = replace(pos, uf=state.uframe, ut=state.utool)
    return pos, f"PR[{ins.pos}]"


def _offsets(state: ArmState, ins: Motion) -> Offsets | Problem:
    found: list[tuple[float, float, float] | None] = []
    for ref in (ins.offset, ins.tool_offset):
        vector = offset_vector(ref, state.registers) if ref is not None else None
        if isinstance(vector, Problem):
            return vector
        found.append(vector)
    return Offsets(found[0], found[1])


class Refused(NamedTuple):
    """Why a motion cannot run: the violation's kind and message."""

    kind: ViolationKind
    message: str


class Reached(NamedTuple):
    """Where a motion ends: joints (6,) deg, the world TCP pose (4, 4), the CONFIG (None: a
    joint position)."""

    q: FloatArray
    pose: FloatArray
    config: Config | None


def _cartesian_goal(
    ctx: ArmContext, state: ArmState, target: CartesianPos, name: str, offsets: Offsets
) -> Reached | Refused:
    problem = _frame_problem(state, target, name)
    if problem:
        return Refused("frame", problem)
    world = _cartesian_world(ctx, target, offsets)
    solved = solve_config(world_to_base(ctx.arm_cell, world), ctx.tool, target.config)
    if solved is None:
        by = " moved by its offsets" if offsets != Offsets(None, None) else ""
        return Refused("reach", f"{name}{by} has no solution with CONFIG '{target.config.text()}'")
    return Reached(solved, world, target.config)


def _goal(ctx: ArmContext, state: ArmState, ins: Motion) -> Reached | Refused:
    """Where the motion ends, or why it cannot move."""
    resolved, offsets = _target(ctx, state, ins), _offsets(state, ins)
    if isinstance(resolved, Problem):
        return Refused("register", resolved.message)
    if isinstance(offsets, Problem):
        return Refused("register", offsets.message)
    target, name = resolved
    if isinstance(target, CartesianPos):
        return _cartesian_goal(ctx, state, target, name, offsets)
    if offsets != Offsets(None, None):
        return Refused("register", f"{name} is a joint position: offsets move X, Y, Z")
    q1 = from_fanuc(np.array(target.joints_deg))
    return Reached(q1, base_to_world(ctx.arm_cell, forward(q1[None], ctx.tool)[0]), None)


def _move(ctx: ArmContext, state: ArmState, ins: Motion, line: int) -> Step:
    goal = _goal(ctx, state, ins)
    if isinstance(goal, Refused):
        return _halt(ctx, state, line, goal.kind, goal.message)
    t1 = state.clock + _duration(ins, state.q, goal.q, state.pose, goal.pose)
    segment = Segment(
        state.clock,
        t1,
        ins.kind,
        state.q,
        goal.q,
        state.pose,
        goal.pose,
        line,
        goal.config,
        blended=ins.term == "CNT" and ins.cnt > 0,
        holding=state.jaws_closed,
        program=state.program,
    )
    return Step(state._replace(pc=line, clock=t1, q=goal.q, pose=goal.pose), segment=segment)


def _select_frame(ctx: ArmContext, state: ArmState, ins: FrameSelect, line: int) -> Step:
    """UFRAME_NUM / UTOOL_NUM: only the frames the cell defines (its user frame, the robot world
    as UFRAME 0, its tool)."""
    if ins.kind == "UFRAME_NUM":
        defined = {ROBOT_WORLD, ctx.arm_cell.uframe}
        if ins.number not in defined:
            message = (
                f"UFRAME_NUM={ins.number}: the cell defines UFRAME {ctx.arm_cell.uframe} (the "
                f"cell world) and 0 (the robot world)"
            )
            return _halt(ctx, state, line, "frame", message)
        return Step(state._replace(pc=line, uframe=ins.number))
    if ins.number != ctx.arm_cell.utool:
        tool = ctx.arm_cell.utool
        message = f"UTOOL_NUM={ins.number}: the cell defines UTOOL {tool} (the gripper)"
        return _halt(ctx, state, line, "frame", message)
    return Step(state._replace(pc=line, utool=ins.number))


def _remark(ctx: ArmContext, state: ArmState, ins: Remark, line: int) -> Step:
    """A remark does nothing, except that the one a forced plan opens with fails the playback."""
    state = state._replace(pc=line)
    if not ins.text.startswith(FORCED_MARK):
        return Step(state)
    message = "the program was written with --force despite the problems it lists at its top"
    return Step(state, violations=(_violation(ctx, state, line, "forced", message),))


def _jaws(ctx: ArmContext, state: ArmState, line: int) -> Step:
    """The gripper outputs changed: the jaws start moving if they now say close (or open)."""
    gripper = ctx.arm_cell.gripper
    close_on = ("RO", gripper.close_ro) in state.outputs_on
    open_on = ("RO", gripper.open_ro) in state.outputs_on
    close = close_on and not open_on
    opened = open_on and not close_on
    if (close and not state.jaws_closed) or (opened and state.jaws_closed):
        ready = state.clock + gripper.actuation_s
        moved = state._replace(jaws_closed=close, jaws_ready=ready)
        return Step(moved, grip=GripEvent(ready, close, line, state.program))
    return Step(state)


def _set_output(ctx: ArmContext, state: ArmState, ins: SetOutput, line: int) -> Step:
    key = (ins.port, ins.index)
    on = state.outputs_on | {key} if ins.on else state.outputs_on - {key}
    state = state._replace(pc=line, outputs_on=on)
    gripper, hand = ctx.arm_cell.gripper, ctx.arm_cell.handshake
    if ins.port == "RO" and ins.index in (gripper.close_ro, gripper.open_ro):
        return _jaws(ctx, state, line)
    if ins.port == "DO" and ins.index == hand.out_do:
        return Step(state, request=SetSync(state.clock, ins.on))
    return Step(state)


def _limit(state: ArmState, ins: WaitInput) -> float:
    return state.timeout if ins.timeout_label else FOREVER


def _label_index(ctx: ArmContext, state: ArmState, label: int) -> int:
    """The index of LBL[label] in the program ``state`` runs."""
    return ctx.labels[current(ctx, state).name][label]


def waited(
    ctx: ArmContext,
    state: ArmState,
    ins: WaitInput,
    line: int,
    *,
    met: float | None,
    kind: ViolationKind,
) -> Step:
    """The WAIT ``ins`` at ``line`` ended: at ``met`` seconds, or (None) timed out into its label.

    A timeout without a TIMEOUT label halts the program; ``kind`` "io" reports no timeout (the
    unwired input was reported already).
    """
    if met is not None:
        return Step(state._replace(pc=line, clock=max(state.clock, met)))
    limit = _limit(state, ins)
    state = state._replace(clock=state.clock + (limit if limit < FOREVER else 0.0))
    found: tuple[Violation, ...] = ()
    if kind != "io":
        level = "ON" if ins.on else "OFF"
        message = f"WAIT {ins.port}[{ins.index}]={level} timed out"
        found = (_violation(ctx, state, line, kind, message),)
    if not ins.timeout_label:
        return Step(state._replace(pc=line, halted=True), violations=found)
    return Step(state._replace(pc=_label_index(ctx, state, ins.timeout_label)), violations=found)


def _wait_jaws(ctx: ArmContext, state: ArmState, ins: WaitInput, line: int) -> Step:
    """WAIT on a gripper confirmation: met once the jaws are where it asks, within the bound."""
    wanted_closed = (ins.index == ctx.arm_cell.gripper.closed_di) == ins.on
    met = max(state.clock, state.jaws_ready) if wanted_closed == state.jaws_closed else None
    if met is not None and met - state.clock > _limit(state, ins):
        met = None
    return waited(ctx, state, ins, line, met=met, kind="gripper_timeout")


def _wait_input(ctx: ArmContext, state: ArmState, ins: WaitInput, line: int) -> Step:
    """A hand-shake WAIT stays where it is until its partner answers."""
    gripper, hand = ctx.arm_cell.gripper, ctx.arm_cell.handshake
    if ins.port == "DI" and ins.index == hand.in_di:
        return Step(state, request=WaitSync(state.clock, ins.on, _limit(state, ins)))
    if ins.port == "DI" and ins.index in (gripper.closed_di, gripper.opened_di):
        return _wait_jaws(ctx, state, ins, line)
    message = f"{ins.port}[{ins.index}] is not wired in the cell"
    unwired = _violation(ctx, state, line, "io", message)
    return waited(ctx, state, ins, line, met=None, kind="io")._replace(violations=(unwired,))


def _returned(state: ArmState) -> ArmState:
    """Back in the caller, at the line after its CALL."""
    caller, pc = state.calls[-1]
    return state._replace(program=caller, pc=pc, calls=state.calls[:-1])


def _call(ctx: ArmContext, state: ArmState, ins: Call, line: int) -> Step:
    """CALL: the called program from its first line, as loaded from the plan folder."""
    if ins.name not in ctx.programs:
        message = f"CALL {ins.name}: no program {ins.name} was loaded (its file {ins.name}.LS)"
        return _halt(ctx, state, line, "call", message)
    if len(state.calls) >= MAX_CALL_DEPTH:
        message = (
            f"CALL {ins.name}: more than {MAX_CALL_DEPTH} calls deep (a recursion that never ends?)"
        )
        return _halt(ctx, state, line, "call", message)
    back = (state.program, line)
    return Step(state._replace(program=ins.name, pc=0, calls=(*state.calls, back)))


def _end(ctx: ArmContext, state: ArmState) -> Step:
    """END: back to the caller, or the main program is over."""
    if state.calls:
        return Step(_returned(state))
    return Step(state._replace(pc=len(current(ctx, state).instructions)))


def _if(ctx: ArmContext, state: ArmState, ins: If, line: int) -> Step:
    holds = conditions_hold(ins.conditions, ins.join, state.numbers, state.registers)
    if isinstance(holds, Problem):
        return _halt(ctx, state, line, "register", holds.message)
    if not holds:
        return Step(state._replace(pc=line))
    if isinstance(ins.then, Jump):
        return Step(state._replace(pc=_label_index(ctx, state, ins.then.label)))
    return _call(ctx, state, ins.then, line)


def _set_register(ctx: ArmContext, state: ArmState, ins: SetRegister, line: int) -> Step:
    done = set_register(ins, state.numbers, state.registers)
    if isinstance(done, Problem):
        return _halt(ctx, state, line, "register", done.message)
    return Step(state._replace(pc=line, numbers=done[0], registers=done[1]))


def _set_position(ctx: ArmContext, state: ArmState, ins: SetPosition, line: int) -> Step:
    positions = set_position(ins, current(ctx, state), state.registers)
    if isinstance(positions, Problem):
        return _halt(ctx, state, line, "register", positions.message)
    return Step(state._replace(pc=line, registers=positions))


def _alarm(ctx: ArmContext, state: ArmState, ins: UserAlarm, line: int) -> Step:
    alarm = _violation(ctx, state, line, "alarm", f"UALM[{ins.number}] raised")
    return Step(state._replace(pc=line), violations=(alarm,))


def _jump(ctx: ArmContext, state: ArmState, ins: Jump, line: int) -> Step:
    return Step(state._replace(pc=_label_index(ctx, state, ins.label)))


Handler = Callable[[ArmContext, ArmState, Any, int], Step]

_HANDLERS: Final[dict[type, Handler]] = {
    Motion: _move,
    SetOutput: _set_output,
    WaitInput: _wait_input,
    FrameSelect: _select_frame,
    Remark: _remark,
    WaitTime: lambda ctx, state, ins, line: Step(
        state._replace(pc=line, clock=state.clock + ins.seconds)
    ),
    SetTimeout: lambda ctx, state, ins, line: Step(
        state._replace(pc=line, timeout=ins.centiseconds / 100.0)
    ),
    Jump: _jump,
    UserAlarm: _alarm,
    Abort: lambda ctx, state, ins, line: Step(state._replace(pc=line, halted=True)),
    End: lambda ctx, state, ins, line: _end(ctx, state),
    Call: _call,
    If: _if,
    SetRegister: _set_register,
    SetPosition: _set_position,
}
"""What each instruction does; any other (a label, a blank line, PAYLOAD) only moves on."""


def execute(ctx: ArmContext, state: ArmState) -> Step:
    """Run the instruction at ``state.pc`` (past the end of a called program: return from it).

    A hand-shake WAIT returns a :class:`WaitSync` request and the state still before it; the
    partner's answer goes to :func:`handshake_answered`.
    """
    program = current(ctx, state)
    if state.pc >= len(program.instructions):
        return Step(_returned(state))
    ins, line = program.instructions[state.pc], state.pc + 1
    handler = _HANDLERS.get(type(ins))
    return handler(ctx, state, ins, line) if handler is not None else Step(state._replace(pc=line))


def handshake_answered(ctx: ArmContext, state: ArmState, met: float | None) -> Step:
    """The hand-shake WAIT at ``state.pc`` was answered: satisfied at ``met``, or timed out."""
    ins, line = current(ctx, state).instructions[state.pc], state.pc + 1
    if not isinstance(ins, WaitInput):
        raise TypeError(f"line {line} is not a WAIT but {ins!r}")
    return waited(ctx, state, ins, line, met=met, kind="handshake_timeout")


def _early_grip(ctx: ArmContext, segments: list[Segment], grip: GripEvent) -> list[Violation]:
    """A gripper output straight after a CNT motion: the controller sets it as the arm starts
    rounding that point, before the arm arrives, so the jaws do not act where modelled."""
    if not segments or not segments[-1].blended:
        return []
    seg = segments[-1]
    action = "close" if grip.closed else "open"
    message = (
        f"the gripper is told to {action} right after the CNT move of line {seg.line}: the "
        f"controller sets the output before the arm arrives there; end that move FINE"
    )
    return [
        Violation(
            arm=ctx.arm,
            program=grip.program or ctx.program.name,
            line=grip.line,
            time_s=seg.t1,
            kind="blend",
            message=message,
        )
    ]


def arm_process(
    program: Program,
    arm: Arm,
    arm_cell: ArmCell,
    cell: Cell,
    called: Mapping[str, Program] = MappingProxyType({}),
) -> Generator[SyncRequest, float | None, ArmTrace]:
    """Interpret ``program`` for one arm, yielding at every hand-shake output and wait;
    ``called``: the programs its CALLs may run, by name."""
    ctx = arm_context(program, arm, arm_cell, cell, called)
    state = start_state(ctx)
    segments: list[Segment] = []
    grips: list[GripEvent] = []
    violations: list[Violation] = []
    for _ in range(MAX_INSTRUCTIONS):
        if not running(ctx, state) or len(segments) >= MAX_MOTIONS:
            break
        step = execute(ctx, state)
        if isinstance(step.request, WaitSync):
            step = handshake_answered(ctx, state, (yield step.request))
        elif step.request is not None:
            yield step.request
        state = step.state
        if step.segment is not None:
            segments.append(step.segment)
        if step.grip is not None:
            grips.append(step.grip)
            violations += _early_grip(ctx, segments, step.grip)
        violations += step.violations
    if running(ctx, state):
        violations.append(_violation(ctx, state, state.pc + 1, "io", "endless loop"))
    return ArmTrace(arm, program.name, ctx.home, segments, grips, violations, state.clock)


History = list[tuple[float, bool]]
"""A program's hand-shake output levels in time order: (time, seconds; level)."""


def _level_reached(history: History, since: float, level: bool) -> float | None:
    """Earliest time >= since at which the recorded output has ``level`` (start: OFF)."""
    current = False
    for t, value in history:
        if t > since:
            break
        current = value
    if current == level:
        return since
    for t, value in history:
        if t > since and value == level:
            return t
    return None


def _advance(
    process: Generator[SyncRequest, float | None, ArmTrace], answer: float | None, history: History
) -> WaitSync | ArmTrace:
    """Run a program on from its last wait until it waits for its partner again or ends,
    appending the hand-shake outputs it sets to ``history``."""
    try:
        request = process.send(answer)
        while isinstance(request, SetSync):
            history.append((request.time, request.level))
            request = process.send(None)
    except StopIteration as stop:
        trace: ArmTrace = stop.value
        return trace
    return request


def _partner(arm: Arm) -> Arm:
    return "right" if arm == "left" else "left"


def next_answer(
    waiting: dict[Arm, WaitSync], histories: dict[Arm, History], live: set[Arm]
) -> tuple[Arm, float | None]:
    """Which waiting arm goes on next and what its wait returns (None: it times out).

    In order of waiting: the first whose partner's output reached the level in time, or whose
    partner reached it too late or has no program left to run; when every partner may still
    answer, the wait that ends first times out.
    """
    for arm, wait in waiting.items():
        partner = _partner(arm)
        met = _level_reached(histories.get(partner, []), wait.time, wait.level)
        if met is not None and met - wait.time <= wait.timeout:
            return arm, met
        if met is not None or partner not in live:
            return arm, None
    return min(waiting, key=lambda a: waiting[a].time + waiting[a].timeout), None


class Run(NamedTuple):
    """Both programs run together: what each did and its hand-shake output levels in time."""

    traces: dict[Arm, ArmTrace]
    outputs: dict[Arm, History]


def run_programs(
    programs: dict[Arm, Program],
    cell: Cell,
    called: Mapping[str, Program] = MappingProxyType({}),
) -> dict[Arm, ArmTrace]:
    """Run both arms' programs together; hand-shake outputs of one are the other's inputs.
    ``called``: the programs a CALL may run, by name (each controller runs its own copy, with
    its own registers)."""
    return run_with_outputs(programs, cell, called).traces


def run_with_outputs(
    programs: dict[Arm, Program],
    cell: Cell,
    called: Mapping[str, Program] = MappingProxyType({}),
) -> Run:
    """:func:`run_programs`, keeping each program's hand-shake output levels in time."""
    processes = {
        arm: arm_process(p, arm, cell.arm(arm), cell, called) for arm, p in programs.items()
    }
    histories: dict[Arm, History] = {arm: [] for arm in processes}
    waiting: dict[Arm, WaitSync] = {}
    traces: dict[Arm, ArmTrace] = {}
    due: list[tuple[Arm, float | None]] = [(arm, None) for arm in processes]
    while due:
        arm, answer = due.pop(0)
        outcome = _advance(processes[arm], answer, histories[arm])
        if isinstance(outcome, WaitSync):
            waiting[arm] = outcome
        else:
            traces[arm] = outcome
        if not due and waiting:
            arm, answer = next_answer(waiting, histories, set(processes) - set(traces))
            del waiting[arm]
            due.append((arm, answer))
    return Run(traces, histories)
