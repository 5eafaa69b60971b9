"""One /MN statement (the text between ``n:`` and `` ;``) -> an instruction.

Reads the statements of :mod:`tsreg_cli.fanuc.program` as tsreg and the controller write them:
numbers with or without a leading digit (``.5``, ``-.500``), negative constants in parentheses
(``(-2)``), register comments (``R[1:count]``). :func:`parse_statement` returns None for anything
else and :func:`unreadable` says why, naming the instruction.
"""

import re
from collections.abc import Callable
from typing import Final

from tsreg_cli.fanuc.program import (
    Abort,
    Blank,
    Call,
    End,
    FrameSelect,
    If,
    Instruction,
    Jump,
    Label,
    Motion,
    Payload,
    Remark,
    SetOutput,
    SetTimeout,
    UserAlarm,
    WaitInput,
    WaitTime,
)
from tsreg_cli.fanuc.registers import (
    ARITHMETIC,
    COMPARISONS,
    Condition,
    Constant,
    Element,
    Operand,
    PosOperand,
    PosRegister,
    Register,
    SetPosition,
    SetRegister,
    Taught,
)

UNSIGNED = r"(?:\d+(?:\.\d*)?|\.\d+)"
NUM = rf"(-?{UNSIGNED})"
"""A number as .LS text has it: ``12``, ``12.5``, ``.500``, ``-.500`` (no exponent)."""

NAME = r"[A-Z][A-Z0-9_]{0,35}"
"""A program name: upper case, starts with a letter, letters, digits and _, at most 36."""

EXPECTED: Final = {
    "J": "'J P[n]|PR[n] <1-100>% FINE|CNT<0-100>' with optional ' Offset,PR[n]', "
    "' Tool_Offset,PR[n]'",
    "L": "'L P[n]|PR[n] <1-2000>mm/sec FINE|CNT<0-100>' with optional ' Offset,PR[n]', "
    "' Tool_Offset,PR[n]'",
    "WAIT": "'WAIT <0-3600>(sec)' or 'WAIT DI[n]=ON|OFF' with an optional ' TIMEOUT,LBL[n]'",
    "RO": "'RO[n]=ON|OFF'",
    "DO": "'DO[n]=ON|OFF'",
    "$WAITTMOUT": "'$WAITTMOUT=<1-360000>' (1/100 s)",
    "UFRAME_NUM": "'UFRAME_NUM=<0-9>'",
    "UTOOL_NUM": "'UTOOL_NUM=<1-10>'",
    "LBL": "'LBL[n]' or 'LBL[n:comment]'",
    "JMP": "'JMP LBL[n]'",
    "UALM": "'UALM[n]'",
    "R": "'R[n]=<value>' or 'R[n]=<value><op><value>', a value a number, R[n] or PR[n,j], "
    "op one of + - * / DIV MOD",
    "PR": "'PR[n]=P[m]|PR[m]' with an optional '+PR[k]' or '-PR[k]', or 'PR[n,j]=' as for R[n]",
    "IF": "'IF R[n]<op><value>,JMP LBL[n]' or ',CALL NAME' (conditions on R[] and PR[n,j], "
    "joined by AND or by OR; op one of = <> < > <= >=)",
    "CALL": "'CALL NAME' (a program without arguments)",
    "PAYLOAD": "'PAYLOAD[<1-99>]'",
    "END": "'END'",
}
"""What each instruction tsreg reads looks like, by its first word."""

_OPTIONS: Final = {"OFFSET": "offset", "TOOL_OFFSET": "tool_offset"}
"""Motion options tsreg plays back (the controller writes Offset and Tool_Offset)."""

_MOTION = re.compile(
    rf"^(J|L)\s+(P|PR)\[(\d+)(?::([^\]]*))?\]\s+{NUM}(%|mm/sec)\s+(FINE|CNT(\d+))(.*)$"
)
_OPTION = re.compile(r"^\s+(Offset|OFFSET|Tool_Offset|TOOL_OFFSET),PR\[(\d+)(?::([^\]]*))?\]")
_REGISTER = re.compile(r"R\[(\d+)(?::([^\]]*))?\]")
_ELEMENT = re.compile(r"PR\[(\d+)\s*,\s*(\d+)(?::([^\]]*))?\]")
_POS_REGISTER = re.compile(r"PR\[(\d+)(?::([^\]]*))?\]")
_TAUGHT = re.compile(r"P\[(\d+)(?::[^\]]*)?\]")
_CONSTANT = re.compile(rf"\(\s*-\s*({UNSIGNED})\s*\)|{NUM}")
_ARITHMETIC = re.compile(r"\s*([-+*/])\s*|\s+(DIV|MOD)\s+")
_COMPARISON = re.compile(r"\s*(<>|<=|>=|=|<|>)\s*")
_JOIN = re.compile(r"\s+(AND|OR)\s+")
_THEN = re.compile(rf"\s*,\s*(?:JMP\s+LBL\[(\d+)\]|CALL\s+({NAME}))$")


def _on(text: str) -> bool:
    return text == "ON"


def _options(text: str) -> dict[str, PosRegister] | None:
    """``Offset,PR[n]`` and ``Tool_Offset,PR[n]`` after a motion, each once; None: anything else."""
    found: dict[str, PosRegister] = {}
    rest = text
    while rest.strip():
        match = _OPTION.match(rest)
        if match is None:
            return None
        key = _OPTIONS[match[1].upper()]
        if key in found:
            return None
        found[key] = PosRegister(int(match[2]), match[3] or "")
        rest = rest[match.end() :]
    return found


def _motion(text: str) -> Motion | None:
    match = _MOTION.match(text)
    if match is None or (match[1] == "J") != (match[6] == "%"):
        return None
    options = _options(match[9])
    if options is None:
        return None
    return Motion(
        "J" if match[1] == "J" else "L",
        int(match[3]),
        float(match[5]),
        "FINE" if match[7] == "FINE" else "CNT",
        int(match[8] or 0),
        register=match[2] == "PR",
        comment=(match[4] or "") if match[2] == "PR" else "",
        offset=options.get("offset"),
        tool_offset=options.get("tool_offset"),
    )


def _operand(text: str) -> tuple[Operand, str] | None:
    """The number, ``R[n]`` or ``PR[n,j]`` ``text`` starts with, and the rest."""
    if (match := _ELEMENT.match(text)) is not None:
        return Element(int(match[1]), int(match[2]), match[3] or ""), text[match.end() :]
    if (match := _REGISTER.match(text)) is not None:
        return Register(int(match[1]), match[2] or ""), text[match.end() :]
    if (match := _CONSTANT.match(text)) is not None:
        value = -float(match[1]) if match[1] is not None else float(match[2])
        return Constant(value), text[match.end() :]
    return None


def _expression(target: Register | Element, text: str) -> SetRegister | None:
    """``text`` after ``=``: a value or ``value op value``."""
    left = _operand(text)
    if left is None:
        return None
    first, rest = left
    if not rest:
        return SetRegister(target, first)
    op = _ARITHMETIC.match(rest)
    right = _operand(rest[op.end() :]) if op is not None else None
    if op is None or right is None or right[1]:
        return None
    symbol = op[1] or op[2]
    return SetRegister(target, first, next(a for a in ARITHMETIC if a == symbol), right[0])


def _position_operand(text: str) -> tuple[PosOperand, str] | None:
    if (match := _POS_REGISTER.match(text)) is not None:
        return PosRegister(int(match[1]), match[2] or ""), text[match.end() :]
    if (match := _TAUGHT.match(text)) is not None:
        return Taught(int(match[1])), text[match.end() :]
    return None


def _set_position(target: PosRegister, text: str) -> SetPosition | None:
    """``text`` after ``PR[n]=``: a position, or the sum or difference of two."""
    left = _position_operand(text)
    if left is None:
        return None
    first, rest = left
    if not rest:
        return SetPosition(target, first)
    op = re.match(r"\s*([-+])\s*", rest)
    right = _position_operand(rest[op.end() :]) if op is not None else None
    if op is None or right is None or right[1]:
        return None
    return SetPosition(target, first, "+" if op[1] == "+" else "-", right[0])


def _assignment(text: str) -> SetRegister | SetPosition | None:
    """``R[n]=...``, ``PR[n,j]=...`` or ``PR[n]=...``."""
    target: Register | Element
    if (element := _ELEMENT.match(text)) is not None:
        target, end = Element(int(element[1]), int(element[2]), element[3] or ""), element.end()
    elif (whole := _POS_REGISTER.match(text)) is not None:
        equals = re.match(r"\s*=\s*", text[whole.end() :])
        if equals is None:
            return None
        pr = PosRegister(int(whole[1]), whole[2] or "")
        return _set_position(pr, text[whole.end() + equals.end() :])
    elif (register := _REGISTER.match(text)) is not None:
        target, end = Register(int(register[1]), register[2] or ""), register.end()
    else:
        return None
    equals = re.match(r"\s*=\s*", text[end:])
    if equals is None:
        return None
    return _expression(target, text[end + equals.end() :])


def _condition(text: str) -> tuple[Condition, str] | None:
    left = _operand(text)
    if left is None or isinstance(left[0], Constant):
        return None
    op = _COMPARISON.match(left[1])
    right = _operand(left[1][op.end() :]) if op is not None else None
    if op is None or right is None:
        return None
    comparison = next(c for c in COMPARISONS if c == op[1])
    return Condition(left[0], comparison, right[0]), right[1]


def _if(text: str) -> If | None:
    """``IF <condition>[ AND|OR <condition>...],JMP LBL[n]`` or ``,CALL NAME``."""
    if not text.startswith("IF "):
        return None
    rest = text[3:].lstrip()
    conditions: list[Condition] = []
    joins: set[str] = set()
    while True:
        parsed = _condition(rest)
        if parsed is None:
            return None
        conditions.append(parsed[0])
        rest = parsed[1]
        join = _JOIN.match(rest)
        if join is None:
            break
        joins.add(join[1])
        rest = rest[join.end() :]
    then = _THEN.match(rest)
    if then is None or len(joins) > 1:
        return None
    action = Jump(int(then[1])) if then[1] is not None else Call(then[2])
    return If(tuple(conditions), action, "OR" if joins == {"OR"} else "AND")


_RULES: list[tuple[re.Pattern[str], Callable[[re.Match[str]], Instruction]]] = [
    (
        re.compile(r"^(RO|DO)\[(\d+)\]\s*=\s*(ON|OFF)$"),
        lambda m: SetOutput("RO" if m[1] == "RO" else "DO", int(m[2]), _on(m[3])),
    ),
    (re.compile(rf"^WAIT\s+{NUM}\s*\(sec\)$"), lambda m: WaitTime(float(m[1]))),
    (
        re.compile(r"^WAIT\s+(RI|DI)\[(\d+)\]\s*=\s*(ON|OFF)(?:\s+TIMEOUT\s*,\s*LBL\[(\d+)\])?$"),
        lambda m: WaitInput("RI" if m[1] == "RI" else "DI", int(m[2]), _on(m[3]), int(m[4] or 0)),
    ),
    (re.compile(r"^\$WAITTMOUT\s*=\s*(\d+)$"), lambda m: SetTimeout(int(m[1]))),
    (
        re.compile(r"^(UFRAME_NUM|UTOOL_NUM)\s*=\s*(\d+)$"),
        lambda m: FrameSelect("UFRAME_NUM" if m[1] == "UFRAME_NUM" else "UTOOL_NUM", int(m[2])),
    ),
    (re.compile(r"^LBL\[(\d+)(?::([^\]]*))?\]$"), lambda m: Label(int(m[1]), m[2] or "")),
    (re.compile(r"^JMP\s+LBL\[(\d+)\]$"), lambda m: Jump(int(m[1]))),
    (re.compile(r"^UALM\[(\d+)\]$"), lambda m: UserAlarm(int(m[1]))),
    (re.compile(r"^ABORT$"), lambda m: Abort()),
    (re.compile(r"^END$"), lambda m: End()),
    (re.compile(rf"^CALL\s+({NAME})$"), lambda m: Call(m[1])),
    (
        re.compile(r"^PAYLOAD\[(\d+)(?::([^\]]*))?\]$"),
        lambda m: Payload(int(m[1]), m[2] or ""),
    ),
    (re.compile(r"^!(.*)$"), lambda m: Remark(m[1])),
    (re.compile(r"^$"), lambda m: Blank()),
]

_PARSERS: tuple[Callable[[str], Instruction | None], ...] = (_motion, _if, _assignment)


def parse_statement(text: str) -> Instruction | None:
    """One /MN statement (without number and `` ;``) -> instruction, None if unreadable."""
    for parser in _PARSERS:
        parsed = parser(text)
        if parsed is not None:
            return parsed
    for pattern, build in _RULES:
        match = pattern.match(text)
        if match is not None:
            return build(match)
    return None


def _motion_option(text: str) -> str:
    """The first motion option of ``text`` (a motion with its term) tsreg does not play back."""
    match = _MOTION.match(text)
    if match is None or not match[9].strip():
        return ""
    rest = match[9]
    while (option := _OPTION.match(rest)) is not None:
        rest = rest[option.end() :]
    words = rest.split()
    return words[0] if words else ""


def unreadable(text: str) -> str:
    """Why ``text`` is not an instruction tsreg reads, naming it and, where tsreg reads that
    instruction, the form it expects."""
    option = _motion_option(text)
    if option:
        return (
            f"cannot read {text!r}: the motion option {option!r} is not played back (tsreg reads "
            "Offset,PR[n] and Tool_Offset,PR[n], each once)"
        )
    word = re.split(r"[\s\[=]", text, maxsplit=1)[0]
    if word in EXPECTED:
        return f"cannot read {text!r}: expected {EXPECTED[word]}"
    return f"unknown instruction {text!r}"
