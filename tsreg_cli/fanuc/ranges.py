"""The ranges every number of a program must be within, checked where the parser reads it (a speed
of 0, a wait of 1e12 s, a comment longer than the pendant keeps are refused with their line).

:func:`instruction_range` and :func:`position_range` say what is out of range ('' when nothing
is); the parser adds the line.
"""

from collections.abc import Callable
from typing import Any, Final

from tsreg_cli.fanuc.program import (
    COMMENT_CHARS,
    REMARK_CHARS,
    CartesianPos,
    FrameSelect,
    If,
    Instruction,
    Jump,
    Label,
    Motion,
    Payload,
    Position,
    Remark,
    SetOutput,
    SetTimeout,
    UserAlarm,
    WaitInput,
    WaitTime,
)
from tsreg_cli.fanuc.registers import (
    ELEMENTS,
    Condition,
    Element,
    Operand,
    PosOperand,
    PosRegister,
    Register,
    SetPosition,
    SetRegister,
)

MAX_JOINT_PERCENT: Final = 100.0
MAX_LINEAR_MM_S: Final = 2000.0
"""The controller's limits on J (percent of the joints' top speed) and L (mm/sec) speeds."""
MAX_WAIT_S: Final = 3600.0
MAX_TIMEOUT_CS: Final = 360000
"""Longest WAIT and $WAITTMOUT (1/100 s) accepted: an hour."""
MAX_PORT: Final = 4096
MAX_LABEL: Final = 32766
MAX_ALARM: Final = 100
MAX_REGISTER: Final = 9999
"""Largest R[] and PR[] index accepted (a controller has 200 R[] and 100 PR[] unless it is set
up with more)."""
MAX_PAYLOAD: Final = 99
"""Largest PAYLOAD[] schedule accepted (a controller has 10 unless it is set up with more; public
backups select up to PAYLOAD[15]): the playback does not model the payload, this only refuses a
typo."""
MAX_MM: Final = 10000.0
"""Largest |X|, |Y|, |Z| of a position (10 m: far beyond any reach, so a typo is refused here)."""
MAX_JOINT_DEG: Final = 360.0
MAX_TURN: Final = 1
"""Wrist turn numbers of the LR Mate (J4 +/-190, J6 +/-360 deg) are -1, 0 or 1."""


def outside(name: str, value: float, lo: float, hi: float) -> str:
    """Why ``value`` is not within lo..hi ('' when it is)."""
    return "" if lo <= value <= hi else f"{name} {value:g} is outside {lo:g}..{hi:g}"


def too_long(what: str, text: str, limit: int) -> str:
    """Why ``text`` is longer than the pendant keeps ('' when it is not)."""
    if len(text) <= limit:
        return ""
    return f"{what} {text!r} has {len(text)} characters, the pendant keeps {limit}"


def _first(*problems: str) -> str:
    return next((p for p in problems if p), "")


def _register(ref: Register | Element | PosRegister) -> str:
    """The index, element and comment of one register reference."""
    if isinstance(ref, Register):
        return _first(
            outside("R[]", ref.index, 1, MAX_REGISTER),
            too_long(f"R[{ref.index}] comment", ref.comment, COMMENT_CHARS),
        )
    if isinstance(ref, Element):
        return _first(
            outside("PR[]", ref.register, 1, MAX_REGISTER),
            outside(f"PR[{ref.register},] element", ref.element, 1, len(ELEMENTS)),
            too_long(f"PR[{ref.register}] comment", ref.comment, COMMENT_CHARS),
        )
    return _first(
        outside("PR[]", ref.index, 1, MAX_REGISTER),
        too_long(f"PR[{ref.index}] comment", ref.comment, COMMENT_CHARS),
    )


def _operands(*operands: Operand | PosOperand | None) -> str:
    return _first(
        *(_register(op) for op in operands if isinstance(op, Register | Element | PosRegister))
    )


def _motion_range(ins: Motion) -> str:
    if ins.kind == "J":
        speed = outside("speed (%)", ins.speed, 1.0, MAX_JOINT_PERCENT)
    else:
        speed = outside("speed (mm/sec)", ins.speed, 1.0, MAX_LINEAR_MM_S)
    target = _register(PosRegister(ins.pos, ins.comment)) if ins.register else ""
    offsets = _operands(ins.offset, ins.tool_offset)
    return _first(speed, outside("CNT", ins.cnt, 0, 100), target, offsets)


def _frame_range(ins: FrameSelect) -> str:
    lowest = 0 if ins.kind == "UFRAME_NUM" else 1
    return outside(ins.kind, ins.number, lowest, 9 if ins.kind == "UFRAME_NUM" else 10)


def _label_range(ins: Label) -> str:
    number = outside("LBL[]", ins.number, 1, MAX_LABEL)
    return number or too_long("label comment", ins.comment, COMMENT_CHARS)


def _condition_range(ins: If) -> str:
    jump = outside("LBL[]", ins.then.label, 1, MAX_LABEL) if isinstance(ins.then, Jump) else ""
    conditions: list[Condition] = list(ins.conditions)
    return _first(*(_operands(c.left, c.right) for c in conditions), jump)


_RANGES: Final[dict[type, Callable[[Any], str]]] = {
    Motion: _motion_range,
    WaitTime: lambda ins: outside("WAIT (sec)", ins.seconds, 0.0, MAX_WAIT_S),
    SetTimeout: lambda ins: outside("$WAITTMOUT", ins.centiseconds, 1, MAX_TIMEOUT_CS),
    SetOutput: lambda ins: outside(f"{ins.port}[]", ins.index, 1, MAX_PORT),
    WaitInput: lambda ins: outside(f"{ins.port}[]", ins.index, 1, MAX_PORT),
    FrameSelect: _frame_range,
    Label: _label_range,
    Jump: lambda ins: outside("LBL[]", ins.label, 1, MAX_LABEL),
    UserAlarm: lambda ins: outside("UALM[]", ins.number, 1, MAX_ALARM),
    Remark: lambda ins: too_long("remark", ins.text, REMARK_CHARS),
    Payload: lambda ins: _first(
        outside("PAYLOAD[]", ins.number, 1, MAX_PAYLOAD),
        too_long("PAYLOAD comment", ins.comment, COMMENT_CHARS),
    ),
    SetRegister: lambda ins: _operands(ins.target, ins.left, ins.right),
    SetPosition: lambda ins: _operands(ins.target, ins.left, ins.right),
    If: _condition_range,
}


def instruction_range(ins: Instruction) -> str:
    """What is out of range in ``ins`` ('' when nothing is)."""
    check = _RANGES.get(type(ins))
    return check(ins) if check is not None else ""


def _cartesian_range(pos: CartesianPos) -> str:
    for name, value in zip("XYZ", pos.xyz_mm, strict=True):
        problem = outside(f"{name} (mm)", value, -MAX_MM, MAX_MM)
        if problem:
            return problem
    for name, value in zip("WPR", pos.wpr_deg, strict=True):
        problem = outside(f"{name} (deg)", value, -180.0, 180.0)
        if problem:
            return problem
    turns = [t for t in pos.config.turns if abs(t) > MAX_TURN]
    return f"CONFIG turn number {turns[0]} is outside -1..1" if turns else ""


def position_range(pos: Position) -> str:
    """What is out of range in ``pos`` ('' when nothing is)."""
    frames = outside("UF", pos.uf, 0, 9) or outside("UT", pos.ut, 1, 10)
    comment = too_long("comment", pos.comment, COMMENT_CHARS)
    if frames or comment:
        return frames or comment
    if isinstance(pos, CartesianPos):
        return _cartesian_range(pos)
    for k, value in enumerate(pos.joints_deg, start=1):
        problem = outside(f"J{k} (deg)", value, -MAX_JOINT_DEG, MAX_JOINT_DEG)
        if problem:
            return problem
    return ""
