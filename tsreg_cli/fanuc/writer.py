"""Program -> .LS text (the ASCII format the ASCII Program Loader and MakeTP read).

Register instructions are written as the controller writes them: a register's comment with it
(``R[1:count]``), a negative constant in parentheses (``(-2)``), a fraction without its leading
zero (``.5``).
"""

from functools import singledispatch

import numpy as np

from tsreg_cli.fanuc.program import (
    MOTION_GROUP,
    NO_GROUP,
    Abort,
    Blank,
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
    Payload,
    Position,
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
    Operand,
    PosOperand,
    PosRegister,
    Register,
    SetPosition,
    SetRegister,
    Taught,
)


def _onoff(on: bool) -> str:
    return "ON" if on else "OFF"


def _pos_ref(program: Program, index: int) -> str:
    comment = program.position(index).comment
    return f"P[{index}:{comment}]" if comment else f"P[{index}]"


def _commented(head: str, comment: str) -> str:
    """``R[1]`` or ``R[1:count]`` from ``R[1`` and the comment."""
    return f"{head}:{comment}]" if comment else f"{head}]"


def _pr(ref: PosRegister) -> str:
    return _commented(f"PR[{ref.index}", ref.comment)


def _motion_text(program: Program, ins: Motion) -> str:
    speed = f"{ins.speed:.0f}%" if ins.kind == "J" else f"{ins.speed:.0f}mm/sec"
    term = "FINE" if ins.term == "FINE" else f"CNT{ins.cnt}"
    target = _pr(PosRegister(ins.pos, ins.comment)) if ins.register else _pos_ref(program, ins.pos)
    options = [f" Offset,{_pr(ins.offset)}"] if ins.offset is not None else []
    options += [f" Tool_Offset,{_pr(ins.tool_offset)}"] if ins.tool_offset is not None else []
    return f"{ins.kind} {target} {speed} {term}{''.join(options)}"


def number_text(value: float) -> str:
    """A constant as the controller writes it: ``5``, ``.5``, ``12.25``, ``(-2)``."""
    if value < 0:
        return f"(-{number_text(-value)})"
    text = np.format_float_positional(value, trim="-")
    return text[1:] if text.startswith("0.") else text


def _operand_text(op: Operand) -> str:
    if isinstance(op, Constant):
        return number_text(op.value)
    if isinstance(op, Register):
        return _commented(f"R[{op.index}", op.comment)
    return _commented(f"PR[{op.register},{op.element}", op.comment)


def _binary(op: str | None, right: str) -> str:
    if op is None:
        return ""
    return f" {op} {right}" if op in ("DIV", "MOD") else f"{op}{right}"


def _set_register_text(ins: SetRegister) -> str:
    right = _operand_text(ins.right) if ins.right is not None else ""
    return f"{_operand_text(ins.target)}={_operand_text(ins.left)}{_binary(ins.op, right)}"


def _position_operand_text(program: Program, op: PosOperand | None) -> str:
    if op is None:
        return ""
    return _pos_ref(program, op.index) if isinstance(op, Taught) else _pr(op)


def _set_position_text(program: Program, ins: SetPosition) -> str:
    right = _position_operand_text(program, ins.right)
    left = _position_operand_text(program, ins.left)
    return f"{_pr(ins.target)}={left}{_binary(ins.op, right)}"


def _condition_text(condition: Condition) -> str:
    return f"{_operand_text(condition.left)}{condition.op}{_operand_text(condition.right)}"


def _if_text(ins: If) -> str:
    conditions = f" {ins.join} ".join(_condition_text(c) for c in ins.conditions)
    return f"IF {conditions},{_statement_text(ins.then)}"


@singledispatch
def _statement_text(ins: object) -> str:
    """The text of a /MN statement other than a motion (which names its position)."""
    raise TypeError(f"not an instruction: {ins!r}")


@_statement_text.register
def _set_output(ins: SetOutput) -> str:
    return f"{ins.port}[{ins.index}]={_onoff(ins.on)}"


@_statement_text.register
def _wait_time(ins: WaitTime) -> str:
    return f"WAIT {ins.seconds:6.2f}(sec)"


@_statement_text.register
def _wait_input(ins: WaitInput) -> str:
    tail = f" TIMEOUT,LBL[{ins.timeout_label}]" if ins.timeout_label else ""
    return f"WAIT {ins.port}[{ins.index}]={_onoff(ins.on)}{tail}"


@_statement_text.register
def _set_timeout(ins: SetTimeout) -> str:
    return f"$WAITTMOUT={ins.centiseconds}"


@_statement_text.register
def _frame_select(ins: FrameSelect) -> str:
    return f"{ins.kind}={ins.number}"


@_statement_text.register
def _label(ins: Label) -> str:
    return f"LBL[{ins.number}:{ins.comment}]" if ins.comment else f"LBL[{ins.number}]"


@_statement_text.register
def _jump(ins: Jump) -> str:
    return f"JMP LBL[{ins.label}]"


@_statement_text.register
def _user_alarm(ins: UserAlarm) -> str:
    return f"UALM[{ins.number}]"


@_statement_text.register
def _abort(ins: Abort) -> str:
    return "ABORT"


@_statement_text.register
def _remark(ins: Remark) -> str:
    return f"!{ins.text}"


@_statement_text.register
def _blank(ins: Blank) -> str:
    return ""


@_statement_text.register
def _end(ins: End) -> str:
    return "END"


@_statement_text.register
def _payload(ins: Payload) -> str:
    return _commented(f"PAYLOAD[{ins.number}", ins.comment)


@_statement_text.register
def _call(ins: Call) -> str:
    return f"CALL {ins.name}"


_statement_text.register(If, _if_text)
_statement_text.register(SetRegister, _set_register_text)


def instruction_text(program: Program, ins: Instruction) -> str:
    """The text of one /MN line after its number, without the closing `` ;``."""
    if isinstance(ins, Motion):
        return _motion_text(program, ins)
    if isinstance(ins, SetPosition):
        return _set_position_text(program, ins)
    return _statement_text(ins)


def _position_text(pos: Position) -> list[str]:
    head = f'P[{pos.index}:"{pos.comment}"]{{' if pos.comment else f"P[{pos.index}]{{"
    lines = [head, "   GP1:"]
    if isinstance(pos, CartesianPos):
        x, y, z = pos.xyz_mm
        w, p, r = pos.wpr_deg
        lines += [
            f"\tUF : {pos.uf}, UT : {pos.ut},\t\tCONFIG : '{pos.config.text()}',",
            f"\tX = {x:9.3f}  mm,\tY = {y:9.3f}  mm,\tZ = {z:9.3f}  mm,",
            f"\tW = {w:9.3f} deg,\tP = {p:9.3f} deg,\tR = {r:9.3f} deg",
        ]
    elif isinstance(pos, JointPos):
        j = pos.joints_deg
        lines += [
            f"\tUF : {pos.uf}, UT : {pos.ut},",
            f"\tJ1= {j[0]:9.3f} deg,\tJ2= {j[1]:9.3f} deg,\tJ3= {j[2]:9.3f} deg,",
            f"\tJ4= {j[3]:9.3f} deg,\tJ5= {j[4]:9.3f} deg,\tJ6= {j[5]:9.3f} deg",
        ]
    lines.append("};")
    return lines


def write_ls(program: Program) -> str:
    """The complete .LS text of ``program`` (LF line ends, trailing newline)."""
    mn = [
        f"{n:4d}:  {instruction_text(program, ins)} ;"
        for n, ins in enumerate(program.instructions, start=1)
    ]
    stamp = f"DATE {program.date}  TIME {program.time}"
    heading = f"{program.name}\t  {program.subtype}" if program.subtype else program.name
    lines = [
        f"/PROG  {heading}",
        "/ATTR",
        "OWNER\t\t= MNEDITOR;",
        f'COMMENT\t\t= "{program.comment}";',
        "PROG_SIZE\t= 0;",
        f"CREATE\t\t= {stamp};",
        f"MODIFIED\t= {stamp};",
        "FILE_NAME\t= ;",
        "VERSION\t\t= 0;",
        f"LINE_COUNT\t= {len(mn)};",
        "MEMORY_SIZE\t= 0;",
        "PROTECT\t\t= READ_WRITE;",
        "TCD:  STACK_SIZE\t= 0,",
        "      TASK_PRIORITY\t= 50,",
        "      TIME_SLICE\t= 0,",
        "      BUSY_LAMP_OFF\t= 0,",
        "      ABORT_REQUEST\t= 0,",
        "      PAUSE_REQUEST\t= 0;",
        f"DEFAULT_GROUP\t= {MOTION_GROUP if program.moves() else NO_GROUP};",
        "CONTROL_CODE\t= 00000000 00000000;",
        "/MN",
        *mn,
        "/POS",
        *[line for pos in program.positions for line in _position_text(pos)],
        "/END",
    ]
    return "\n".join(lines) + "\n"
