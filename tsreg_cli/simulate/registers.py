"""Register arithmetic as a controller does it, on one arm's registers.

``R[]`` hold numbers and ``PR[]`` positions (:data:`Position` values: a position register's X..R
or J1..J6 as the program set them). A register the program has not set holds whatever the last
program left on the controller: reading one is a :class:`Problem`, as are a division by zero and
the sum of a joint and a Cartesian position. Every function is pure: it returns the new
registers (read-only mappings) or the problem.
"""

import math
import operator
from collections.abc import Callable, Mapping
from dataclasses import dataclass, replace
from types import MappingProxyType
from typing import Final

from tsreg_cli.fanuc.program import CartesianPos, Position, Program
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

Numbers = Mapping[int, float]
"""R[index] -> value, for the registers the program has set."""

Positions = Mapping[int, Position]
"""PR[index] -> position, for the position registers the program has set."""


@dataclass(frozen=True)
class Problem:
    """Why an instruction cannot be evaluated (the message of its violation)."""

    message: str


def unset(name: str) -> Problem:
    """A register read before the program sets it."""
    return Problem(
        f"{name} is used before the program sets it (the controller keeps whatever the last "
        "program left there)"
    )


def _values(pos: Position) -> tuple[float, ...]:
    if isinstance(pos, CartesianPos):
        return (*pos.xyz_mm, *pos.wpr_deg)
    return pos.joints_deg


def _with_values(pos: Position, v: tuple[float, ...]) -> Position:
    if isinstance(pos, CartesianPos):
        return replace(pos, xyz_mm=(v[0], v[1], v[2]), wpr_deg=(v[3], v[4], v[5]))
    return replace(pos, joints_deg=(v[0], v[1], v[2], v[3], v[4], v[5]))


def position_register(index: int, positions: Positions) -> Position | Problem:
    """PR[index], or the problem that it is not set."""
    found = positions.get(index)
    return found if found is not None else unset(f"PR[{index}]")


def operand(op: Operand, numbers: Numbers, positions: Positions) -> float | Problem:
    """The value of a number, ``R[n]`` or ``PR[n,j]``."""
    if isinstance(op, Constant):
        return op.value
    if isinstance(op, Register):
        value = numbers.get(op.index)
        return value if value is not None else unset(f"R[{op.index}]")
    pos = position_register(op.register, positions)
    return pos if isinstance(pos, Problem) else _values(pos)[op.element - 1]


def arithmetic(left: float, op: str, right: float) -> float | Problem:
    """``left op right``; DIV is the quotient truncated toward zero and MOD its remainder."""
    if op in ("/", "DIV", "MOD") and right == 0.0:
        return Problem(f"division by zero ({op})")
    match op:
        case "+":
            return left + right
        case "-":
            return left - right
        case "*":
            return left * right
        case "/":
            return left / right
    quotient = float(math.trunc(left / right))
    return quotient if op == "DIV" else left - right * quotient


def _value(ins: SetRegister, numbers: Numbers, positions: Positions) -> float | Problem:
    left = operand(ins.left, numbers, positions)
    if isinstance(left, Problem) or ins.op is None or ins.right is None:
        return left
    right = operand(ins.right, numbers, positions)
    return right if isinstance(right, Problem) else arithmetic(left, ins.op, right)


def set_register(
    ins: SetRegister, numbers: Numbers, positions: Positions
) -> tuple[Numbers, Positions] | Problem:
    """The registers after ``R[n]=...`` or ``PR[n,j]=...``."""
    value = _value(ins, numbers, positions)
    if isinstance(value, Problem):
        return value
    target = ins.target
    if isinstance(target, Register):
        return MappingProxyType({**numbers, target.index: value}), positions
    pos = position_register(target.register, positions)
    if isinstance(pos, Problem):
        return pos
    values = list(_values(pos))
    values[target.element - 1] = value
    changed = _with_values(pos, tuple(values))
    return numbers, MappingProxyType({**positions, target.register: changed})


def _position(op: PosOperand, program: Program, positions: Positions) -> Position | Problem:
    if isinstance(op, Taught):
        return program.position(op.index)
    return position_register(op.index, positions)


def _combined(left: Position, op: str, right: Position) -> Position | Problem:
    """``left + right`` or ``left - right``, element by element (the left one's CONFIG)."""
    if isinstance(left, CartesianPos) != isinstance(right, CartesianPos):
        return Problem("a joint and a Cartesian position cannot be added or subtracted")
    sign = 1.0 if op == "+" else -1.0
    return _with_values(
        left, tuple(a + sign * b for a, b in zip(_values(left), _values(right), strict=True))
    )


def set_position(ins: SetPosition, program: Program, positions: Positions) -> Positions | Problem:
    """The position registers after ``PR[n]=P[m]``, ``PR[n]=PR[m]`` or ``PR[n]=PR[m]+PR[k]``
    (``P[m]`` of ``program``)."""
    value = _position(ins.left, program, positions)
    if not isinstance(value, Problem) and ins.op is not None and ins.right is not None:
        right = _position(ins.right, program, positions)
        value = right if isinstance(right, Problem) else _combined(value, ins.op, right)
    if isinstance(value, Problem):
        return value
    return MappingProxyType({**positions, ins.target.index: replace(value, index=ins.target.index)})


_COMPARE: Final[dict[str, Callable[[float, float], bool]]] = {
    "=": operator.eq,
    "<>": operator.ne,
    "<": operator.lt,
    ">": operator.gt,
    "<=": operator.le,
    ">=": operator.ge,
}


def _holds(condition: Condition, numbers: Numbers, positions: Positions) -> bool | Problem:
    left = operand(condition.left, numbers, positions)
    right = operand(condition.right, numbers, positions)
    if isinstance(left, Problem):
        return left
    if isinstance(right, Problem):
        return right
    return _COMPARE[condition.op](left, right)


def conditions_hold(
    conditions: tuple[Condition, ...], join: str, numbers: Numbers, positions: Positions
) -> bool | Problem:
    """Whether all (AND) or any (OR) of ``conditions`` hold."""
    results: list[bool] = []
    for condition in conditions:
        holds = _holds(condition, numbers, positions)
        if isinstance(holds, Problem):
            return holds
        results.append(holds)
    return all(results) if join == "AND" else any(results)


def offset_vector(ref: PosRegister, positions: Positions) -> tuple[float, float, float] | Problem:
    """The X, Y, Z mm of an offset position register: a Cartesian one that does not turn (an
    offset with W, P or R is not played back)."""
    pos = position_register(ref.index, positions)
    if isinstance(pos, Problem):
        return pos
    if not isinstance(pos, CartesianPos):
        return Problem(f"PR[{ref.index}] is a joint position: an offset must be X, Y, Z")
    if any(pos.wpr_deg):
        return Problem(
            f"PR[{ref.index}] turns (W, P, R {pos.wpr_deg}): only offsets along X, Y, Z are "
            "played back"
        )
    return pos.xyz_mm
