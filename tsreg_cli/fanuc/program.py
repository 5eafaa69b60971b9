"""A teach-pendant program as data: the instructions of /MN and the positions of /POS.

The writer turns a :class:`Program` into .LS text and the parser turns .LS text back into one, so
``parse(write(p)) == p`` for every program tsreg writes, and for every program the parser read
(from a controller's backup, say) the text tsreg writes of it reads back the same.
"""

from dataclasses import dataclass
from typing import Final, Literal

from tsreg_cli.fanuc.registers import Condition, PosRegister, SetPosition, SetRegister
from tsreg_cli.kinematics.config import Config

REMARK_CHARS: Final = 32
"""Longest remark text, between ``!`` and `` ;``: what the controller keeps and writes back. In
public controller backups (1,575 .LS files of github.com/JuniorNatalin/GM_FANUC_POLIMEROS and
github.com/mitchtown98/FANUC_LS_Examples) 6,990 remarks have exactly 32 characters and none that
the controller wrote has more; tp_plus (github.com/kobbled/tp_plus,
lib/tp_plus/nodes/comment_node.rb) writes ``! `` and at most 31 characters, 32 with the space.
The writer wraps and cuts remarks to it and the parser refuses a longer one."""

COMMENT_CHARS: Final = 16
"""Longest program (/ATTR COMMENT), position (P[n:"..."]) and label (LBL[n:...]) comment: the
pendant's comment fields hold 16 characters."""

SUBTYPES: Final = ("Macro", "Cond", "Collection")
"""The sub-types a controller writes after the name on the /PROG line (``/PROG  NAME\t  Macro``):
a macro, a condition-monitor program and a monitor collection; a plain program has none."""

MOTION_GROUP: Final = "1,*,*,*,*"
NO_GROUP: Final = "*,*,*,*,*"
"""DEFAULT_GROUP of a program that moves group 1 (or has positions), and of one that has no
motion group (a macro that only sets registers or I/O)."""

FORCED_MARK: Final = "FORCED"
"""The first remark of a program written with --force starts with this; the playback fails it."""

Term = Literal["FINE", "CNT"]
Subtype = Literal["", "Macro", "Cond", "Collection"]
OutPort = Literal["RO", "DO"]
InPort = Literal["RI", "DI"]


@dataclass(frozen=True)
class CartesianPos:
    """P[index] as X, Y, Z mm and W, P, R deg in user frame ``uf`` with tool ``ut``."""

    index: int
    uf: int
    ut: int
    config: Config
    xyz_mm: tuple[float, float, float]
    wpr_deg: tuple[float, float, float]
    comment: str = ""


@dataclass(frozen=True)
class JointPos:
    """P[index] as J1..J6 deg, controller convention (J3 against the horizontal)."""

    index: int
    uf: int
    ut: int
    joints_deg: tuple[float, float, float, float, float, float]
    comment: str = ""


Position = CartesianPos | JointPos


@dataclass(frozen=True)
class Motion:
    """``J P[i] 30% FINE ;`` or ``L P[i] 200mm/sec CNT50 ;``; to a position register with
    ``register`` (``J PR[i:comment] ...``), moved by ``Offset,PR[n]`` (in the user frame) and
    ``Tool_Offset,PR[n]`` (in the tool frame) when those are given."""

    kind: Literal["J", "L"]
    pos: int
    speed: float
    term: Term
    cnt: int = 0
    register: bool = False
    comment: str = ""  # of PR[pos]; a P[pos] is written with its /POS comment
    offset: PosRegister | None = None
    tool_offset: PosRegister | None = None


@dataclass(frozen=True)
class SetOutput:
    """``RO[1]=ON ;``"""

    port: OutPort
    index: int
    on: bool


@dataclass(frozen=True)
class WaitTime:
    """``WAIT   0.50(sec) ;``"""

    seconds: float


@dataclass(frozen=True)
class WaitInput:
    """``WAIT DI[101]=ON TIMEOUT,LBL[91] ;`` (``timeout_label`` 0: wait forever)."""

    port: InPort
    index: int
    on: bool
    timeout_label: int = 0


@dataclass(frozen=True)
class SetTimeout:
    """``$WAITTMOUT=300 ;`` in hundredths of a second."""

    centiseconds: int


@dataclass(frozen=True)
class FrameSelect:
    """``UFRAME_NUM=1 ;`` / ``UTOOL_NUM=1 ;``"""

    kind: Literal["UFRAME_NUM", "UTOOL_NUM"]
    number: int


@dataclass(frozen=True)
class Label:
    """``LBL[91:GRIP TIMEOUT] ;``"""

    number: int
    comment: str = ""


@dataclass(frozen=True)
class Jump:
    """``JMP LBL[99] ;``"""

    label: int


@dataclass(frozen=True)
class UserAlarm:
    """``UALM[1] ;``: raise user alarm 1 (its text is $UALM_MSG[1] on the controller)."""

    number: int


@dataclass(frozen=True)
class Abort:
    """``ABORT ;``"""


@dataclass(frozen=True)
class Remark:
    """``! step 1: grasp ;``"""

    text: str


@dataclass(frozen=True)
class Blank:
    """An empty line, `` ;``, as the pendant inserts them."""


@dataclass(frozen=True)
class End:
    """``END ;``: back to the calling program, or the end of the main one."""


@dataclass(frozen=True)
class Payload:
    """``PAYLOAD[1] ;``: select payload schedule 1 (mass and centre of the tool and what it
    holds, set on the controller)."""

    number: int
    comment: str = ""


@dataclass(frozen=True)
class Call:
    """``CALL NAME ;``: run program NAME, then go on with the next line."""

    name: str


@dataclass(frozen=True)
class If:
    """``IF R[1]<3,JMP LBL[1] ;`` or ``IF R[1]=1 AND R[2]>0,CALL NAME ;``: ``then`` when the
    conditions hold (all of them for AND, any for OR)."""

    conditions: tuple[Condition, ...]
    then: Jump | Call
    join: Literal["AND", "OR"] = "AND"


Instruction = (
    Motion
    | SetOutput
    | WaitTime
    | WaitInput
    | SetTimeout
    | FrameSelect
    | Label
    | Jump
    | UserAlarm
    | Abort
    | Remark
    | Blank
    | End
    | Payload
    | Call
    | If
    | SetRegister
    | SetPosition
)


@dataclass(frozen=True)
class Program:
    """One .LS program for one motion group."""

    name: str
    comment: str
    instructions: tuple[Instruction, ...]
    positions: tuple[Position, ...]
    date: str = "70-01-01"
    time: str = "00:00:00"
    subtype: Subtype = ""

    def calls(self) -> list[tuple[int, str]]:
        """(instruction index, program name) of every CALL, plain or in an IF."""
        found = []
        for k, ins in enumerate(self.instructions):
            target = ins.then if isinstance(ins, If) else ins
            if isinstance(target, Call):
                found.append((k, target.name))
        return found

    def moves(self) -> bool:
        """Whether the program needs the motion group: it moves or has positions."""
        return bool(self.positions) or any(isinstance(i, Motion) for i in self.instructions)

    def position(self, index: int) -> Position:
        """P[index]; KeyError when the program has none."""
        for p in self.positions:
            if p.index == index:
                return p
        raise KeyError(index)
