""".LS text -> :class:`Program`, rejecting anything malformed with its line number.

Reads the programs tsreg writes and the same programs as a controller writes them back after a
pendant edit and a backup: a sub-type on the /PROG line (``Macro``), an /APPL heading written
twice, numbers with a leading dot (``.000``), blank lines, statements wrapped onto ``    :  ``
lines, the instructions of :mod:`tsreg_cli.fanuc.statements`. One motion group, Cartesian or
joint positions. Every number is range-checked where it is read (:mod:`tsreg_cli.fanuc.ranges`).
"""

import re

from tsreg_cli.errors import InputFileError, TsregError
from tsreg_cli.fanuc.config import parse_config
from tsreg_cli.fanuc.program import (
    COMMENT_CHARS,
    MOTION_GROUP,
    NO_GROUP,
    SUBTYPES,
    CartesianPos,
    If,
    Instruction,
    JointPos,
    Jump,
    Label,
    Motion,
    Position,
    Program,
    Subtype,
)
from tsreg_cli.fanuc.ranges import instruction_range, position_range, too_long
from tsreg_cli.fanuc.registers import SetPosition, Taught
from tsreg_cli.fanuc.statements import NAME, NUM, parse_statement, unreadable


class LsSyntaxError(InputFileError):
    """A .LS program is malformed; ``line`` is the 1-based line of the file."""

    def __init__(self, line: int, message: str) -> None:
        super().__init__(f"line {line}: {message}")
        self.line = line


_SECTIONS = ("/PROG", "/ATTR", "/APPL", "/MN", "/POS", "/END")
_PROG = re.compile(r"^/PROG\s+(\S+)(?:\s+(\S+))?\s*$")
_ATTR = re.compile(r"^\s*(?:TCD:\s*)?([A-Z_]+)\s*=\s*(.*?)\s*[;,]\s*$")
_MN_LINE = re.compile(r"^\s*(\d+):\s*(.*?)\s*;\s*$")
_CONTINUED = re.compile(r"^\s*:(?: {1,2})?(.*)$")
"""A line the controller wrapped: ``    :  rest of the statement``."""
_CART = re.compile(
    rf"X\s*=\s*{NUM}\s*mm,\s*Y\s*=\s*{NUM}\s*mm,\s*Z\s*=\s*{NUM}\s*mm,\s*"
    rf"W\s*=\s*{NUM}\s*deg,\s*P\s*=\s*{NUM}\s*deg,\s*R\s*=\s*{NUM}\s*deg\s*$"
)
_JOINT = re.compile(
    "".join(rf"J{k}\s*=\s*{NUM}\s*deg" + (r",\s*" if k < 6 else r"\s*$") for k in range(1, 7))
)
_POS_HEAD = re.compile(
    r"^P\[(\d+)(?::\"([^\"]*)\")?\]\{\s*GP1:\s*UF\s*:\s*(\d+)\s*,\s*UT\s*:\s*(\d+)\s*,\s*"
    r"(?:CONFIG\s*:\s*'([^']*)'\s*,)?\s*(.*?)\s*\};$"
)


Numbered = list[tuple[int, str]]
"""Lines of the file with their 1-based numbers."""

Sections = dict[str, tuple[int, Numbered]]
"""Section name -> the line it starts at and its lines (the heading first)."""

Attributes = dict[str, tuple[int, str]]
"""/ATTR name -> its line and value."""


def _split_sections(lines: list[str]) -> Sections:
    """The sections of the file; an /APPL heading straight after /APPL (as controllers write it)
    goes on with the same section."""
    sections: Sections = {}
    order: list[str] = []
    current: Numbered = []
    for number, raw in enumerate(lines, start=1):
        line = raw.rstrip("\r")
        head = line.split()[0] if line.strip() else ""
        if head == "/APPL" and order and order[-1] == "/APPL":
            continue
        if head in _SECTIONS:
            if head in sections:
                raise LsSyntaxError(number, f"section {head} appears twice")
            if order and _SECTIONS.index(head) < _SECTIONS.index(order[-1]):
                raise LsSyntaxError(number, f"section {head} after {order[-1]}")
            current = [(number, line)]
            sections[head] = (number, current)
            order.append(head)
        elif line.startswith("/"):
            raise LsSyntaxError(number, f"unknown section {head}")
        elif not order:
            if line.strip():
                raise LsSyntaxError(number, "text before /PROG")
        else:
            current.append((number, line))
    _check_sections(sections, len(lines))
    return sections


def _check_sections(sections: Sections, last: int) -> None:
    for needed in ("/PROG", "/ATTR", "/MN", "/POS", "/END"):
        if needed not in sections:
            raise LsSyntaxError(last, f"missing section {needed}")


def _attributes(body: Numbered) -> Attributes:
    attrs: Attributes = {}
    for number, line in body[1:]:
        if not line.strip():
            continue
        match = _ATTR.match(line)
        if match is None:
            raise LsSyntaxError(number, f"cannot read attribute {line.strip()!r}")
        attrs[match[1]] = (number, match[2])
    return attrs


def _statements(body: Numbered) -> Numbered:
    """The /MN lines with each wrapped statement joined back (numbered by its first line)."""
    joined: Numbered = []
    for number, line in body[1:]:
        more = _CONTINUED.match(line)
        if more is not None and joined:
            first, text = joined[-1]
            joined[-1] = (first, text + more[1])
        elif more is not None:
            raise LsSyntaxError(number, f"continued line {line.strip()!r} continues nothing")
        elif line.strip():
            joined.append((number, line))
    return joined


def _instructions(body: Numbered) -> tuple[list[Instruction], list[int]]:
    out: list[Instruction] = []
    lines: list[int] = []
    for number, line in _statements(body):
        match = _MN_LINE.match(line)
        if match is None:
            raise LsSyntaxError(number, f"expected '  n:  instruction ;', got {line.strip()!r}")
        if int(match[1]) != len(out) + 1:
            raise LsSyntaxError(number, f"instruction numbered {match[1]}, expected {len(out) + 1}")
        ins = parse_statement(match[2])
        if ins is None:
            raise LsSyntaxError(number, f"/MN {match[1]}: {unreadable(match[2])}")
        problem = instruction_range(ins)
        if problem:
            raise LsSyntaxError(number, f"/MN {match[1]}: {problem}")
        out.append(ins)
        lines.append(number)
    return out, lines


def _position(number: int, block: str) -> Position:
    match = _POS_HEAD.match(block)
    if match is None:
        raise LsSyntaxError(number, "position is not 'P[n]{ GP1: UF : u, UT : t, ... };'")
    index, comment, uf, ut, config, values = match.groups()
    if config is not None:
        cart = _CART.match(values)
        if cart is None:
            raise LsSyntaxError(number, f"P[{index}]: expected X, Y, Z mm and W, P, R deg")
        try:
            parsed = parse_config(config)
        except TsregError as exc:
            raise LsSyntaxError(number, f"P[{index}]: {exc}") from None
        v = [float(g) for g in cart.groups()]
        return CartesianPos(
            int(index),
            int(uf),
            int(ut),
            parsed,
            (v[0], v[1], v[2]),
            (v[3], v[4], v[5]),
            comment or "",
        )
    joints = _JOINT.match(values)
    if joints is None:
        raise LsSyntaxError(number, f"P[{index}]: expected CONFIG and X..R, or J1..J6 deg")
    j = [float(g) for g in joints.groups()]
    return JointPos(
        int(index), int(uf), int(ut), (j[0], j[1], j[2], j[3], j[4], j[5]), comment or ""
    )


def _positions(body: Numbered) -> list[Position]:
    out: list[Position] = []
    start, parts = 0, list[str]()
    for number, line in body[1:]:
        text = line.strip()
        if not text:
            continue
        if not parts:
            if not text.startswith("P["):
                raise LsSyntaxError(number, f"expected a position 'P[n]{{', got {text!r}")
            start = number
        if text.startswith("GP2"):
            raise LsSyntaxError(number, "only one motion group (GP1) is supported")
        parts.append(text)
        if text.endswith("};"):
            pos = _position(start, " ".join(parts))
            problem = position_range(pos)
            if problem:
                raise LsSyntaxError(start, f"P[{pos.index}]: {problem}")
            out.append(pos)
            parts = []
    if parts:
        raise LsSyntaxError(start, "position not closed by '};'")
    return out


def _heading(sections: Sections) -> tuple[str, Subtype]:
    """The program name and sub-type of ``/PROG  NAME`` or ``/PROG  NAME\t  Macro``."""
    prog_line, prog_body = sections["/PROG"]
    text = prog_body[0][1].strip()
    match = _PROG.match(text)
    if match is None:
        raise LsSyntaxError(
            prog_line, f"expected '/PROG  NAME' or '/PROG  NAME  Macro', got {text!r}"
        )
    name, subtype = match[1], match[2] or ""
    if re.fullmatch(NAME, name) is None:
        raise LsSyntaxError(
            prog_line,
            f"program name {name!r}: expected upper case letters, digits and _, starting with a "
            "letter, at most 36 characters",
        )
    for known in ("", *SUBTYPES):
        if subtype == known:
            return name, known
    raise LsSyntaxError(
        prog_line,
        f"/PROG {name}: unknown program sub-type {subtype!r}: expected none or one of "
        f"{', '.join(SUBTYPES)}",
    )


def _check_group(attrs: Attributes, attr_line: int, moves: bool) -> None:
    """/ATTR has LINE_COUNT and DEFAULT_GROUP: the single motion group, or none for a program
    that neither moves nor has positions."""
    for needed in ("LINE_COUNT", "DEFAULT_GROUP"):
        if needed not in attrs:
            raise LsSyntaxError(attr_line, f"/ATTR has no {needed}")
    group_line, group = attrs["DEFAULT_GROUP"]
    compact = group.replace(" ", "")
    if compact == NO_GROUP and moves:
        raise LsSyntaxError(
            group_line,
            f"DEFAULT_GROUP {group} is no motion group but the program has motions or positions: "
            f"expected {MOTION_GROUP}",
        )
    if compact not in (MOTION_GROUP, NO_GROUP):
        raise LsSyntaxError(
            group_line, f"DEFAULT_GROUP {group} is not the single group {MOTION_GROUP}"
        )


def _check_line_count(attrs: Attributes, instructions: int) -> None:
    count_line, count = attrs["LINE_COUNT"]
    if not count.isdigit() or int(count) != instructions:
        raise LsSyntaxError(count_line, f"LINE_COUNT {count} but /MN has {instructions} lines")


def _check_unique(positions: list[Position], pos_line: int) -> set[int]:
    """The indices of ``positions``, each defined once."""
    seen: set[int] = set()
    for pos in positions:
        if pos.index in seen:
            raise LsSyntaxError(pos_line, f"P[{pos.index}] defined twice")
        seen.add(pos.index)
    return seen


def _taught(ins: Instruction) -> list[int]:
    """The P[] indices ``ins`` names."""
    if isinstance(ins, Motion) and not ins.register:
        return [ins.pos]
    if isinstance(ins, SetPosition):
        return [op.index for op in (ins.left, ins.right) if isinstance(op, Taught)]
    return []


def _label(ins: Instruction) -> int:
    """The label ``ins`` may jump to (0: none)."""
    if isinstance(ins, Jump):
        return ins.label
    if isinstance(ins, If) and isinstance(ins.then, Jump):
        return ins.then.label
    timeout: int = getattr(ins, "timeout_label", 0)
    return timeout


def _check_references(
    instructions: list[Instruction], lines: list[int], positions: set[int]
) -> None:
    """Every position a motion or PR[] assignment names and every label a jump, IF or timeout
    names exists."""
    labels = {ins.number for ins in instructions if isinstance(ins, Label)}
    for ins, number in zip(instructions, lines, strict=True):
        for index in _taught(ins):
            if index not in positions:
                raise LsSyntaxError(number, f"P[{index}] is not defined in /POS")
        target = _label(ins)
        if target and target not in labels:
            raise LsSyntaxError(number, f"LBL[{target}] is not defined")


def _created(attrs: Attributes) -> tuple[str, str]:
    """Date and time of CREATE (1970 when absent or unreadable)."""
    created = attrs.get("CREATE", (0, "DATE 70-01-01  TIME 00:00:00"))[1].split()
    if len(created) < 4:
        return "70-01-01", "00:00:00"
    return created[1], created[3]


def parse_ls(text: str) -> tuple[Program, list[int]]:
    """Parse .LS ``text``; returns the program and, per instruction, its line in the file."""
    lines = text.split("\n")
    if lines and lines[-1] == "":
        lines.pop()
    sections = _split_sections(lines)
    name, subtype = _heading(sections)
    attrs = _attributes(sections["/ATTR"][1])
    instructions, ins_lines = _instructions(sections["/MN"][1])
    positions = _positions(sections["/POS"][1])
    comment_line, quoted = attrs.get("COMMENT", (0, '""'))
    comment = quoted.strip('"')
    date, time = _created(attrs)
    program = Program(name, comment, tuple(instructions), tuple(positions), date, time, subtype)
    _check_group(attrs, sections["/ATTR"][0], program.moves())
    _check_line_count(attrs, len(instructions))
    _check_references(instructions, ins_lines, _check_unique(positions, sections["/POS"][0]))
    long = too_long("COMMENT", comment, COMMENT_CHARS)
    if long:
        raise LsSyntaxError(comment_line, long)
    return program, ins_lines
