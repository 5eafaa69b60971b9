"""Registers as a program uses them: numeric registers ``R[i]``, position registers ``PR[i]``,
one element of a position register ``PR[i,j]``, and the assignments and comparisons on them.

A register reference keeps the comment the controller shows with it (``R[1:count]``): the
controller writes each register's comment into every line that names the register.
"""

from dataclasses import dataclass
from typing import Final, Literal

ELEMENTS: Final = ("X", "Y", "Z", "W", "P", "R")
"""``PR[i,j]``: j = 1..6 is X, Y, Z (mm), W, P, R (deg) of a Cartesian position register, or
J1..J6 (deg) of a joint one."""


@dataclass(frozen=True)
class Register:
    """``R[index]`` or ``R[index:comment]``."""

    index: int
    comment: str = ""


@dataclass(frozen=True)
class Element:
    """``PR[register,element]``: one value of a position register (see :data:`ELEMENTS`)."""

    register: int
    element: int
    comment: str = ""


@dataclass(frozen=True)
class Constant:
    """A number in an expression (the controller writes a negative one as ``(-2)``)."""

    value: float


Operand = Constant | Register | Element
ArithmeticOp = Literal["+", "-", "*", "/", "DIV", "MOD"]
ARITHMETIC: Final[tuple[ArithmeticOp, ...]] = ("+", "-", "*", "/", "DIV", "MOD")


@dataclass(frozen=True)
class SetRegister:
    """``R[1]=R[1]+1 ;``, ``R[2]=.5 ;``, ``PR[3,3]=R[4]*2 ;``: the target gets ``left`` or
    ``left op right`` (one operator, as the pendant's register instruction has it)."""

    target: Register | Element
    left: Operand
    op: ArithmeticOp | None = None
    right: Operand | None = None


@dataclass(frozen=True)
class PosRegister:
    """``PR[index]`` or ``PR[index:comment]``, a whole position register."""

    index: int
    comment: str = ""


@dataclass(frozen=True)
class Taught:
    """``P[index]``, a position of the program's /POS, as a value."""

    index: int


PosOperand = PosRegister | Taught


@dataclass(frozen=True)
class SetPosition:
    """``PR[1]=P[2] ;``, ``PR[1]=PR[2] ;``, ``PR[1]=PR[2]+PR[3] ;``: element by element sums and
    differences of positions of one kind (Cartesian or joint)."""

    target: PosRegister
    left: PosOperand
    op: Literal["+", "-"] | None = None
    right: PosOperand | None = None


Comparison = Literal["=", "<>", "<=", ">=", "<", ">"]
COMPARISONS: Final[tuple[Comparison, ...]] = ("=", "<>", "<=", ">=", "<", ">")


@dataclass(frozen=True)
class Condition:
    """``R[1]<3`` in an IF: a register (or position element) against a number or register."""

    left: Register | Element
    op: Comparison
    right: Operand
