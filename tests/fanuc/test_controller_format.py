"""Programs as controllers write them back: a program loaded on a controller, edited on the
pendant and backed up comes back in the controller's own formatting. tsreg reads it (and writes
it back the way it reads it), and refuses what it cannot play back at its line, naming it."""

import re
from pathlib import Path

import pytest

from tests.goldens import assert_golden_text
from tsreg_cli.fanuc.parser import LsSyntaxError, parse_ls
from tsreg_cli.fanuc.program import (
    REMARK_CHARS,
    Blank,
    Call,
    CartesianPos,
    End,
    If,
    Instruction,
    JointPos,
    Jump,
    Label,
    Motion,
    Payload,
    Program,
    Remark,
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
from tsreg_cli.fanuc.writer import number_text, write_ls
from tsreg_cli.kinematics.config import Config
from tsreg_cli.plan.blocks import remark, wrapped

CONTROLLER = Path(__file__).parent / "controller"
NAMES = ("TSREG_L", "GRIP_PULSE")


def controller_text(name: str) -> str:
    return (CONTROLLER / f"{name}.LS").read_text()


@pytest.mark.parametrize("name", NAMES)
def test_a_controller_formatted_program_reads_back_and_writes_back_as_its_golden(
    name: str,
) -> None:
    program, lines = parse_ls(controller_text(name))
    written = write_ls(program)
    assert_golden_text(f"fanuc/controller/{name}.LS", written)
    again, _ = parse_ls(written)
    assert again == program
    # each instruction's line is the file line of its number
    numbered = [
        k
        for k, line in enumerate(controller_text(name).splitlines(), 1)
        if re.match(r"^\s*\d+:", line)
    ]
    assert lines == numbered


def test_what_the_controller_formatting_reads_as() -> None:
    program, _ = parse_ls(controller_text("TSREG_L"))
    assert (program.name, program.subtype, program.comment) == ("TSREG_L", "Macro", "edited on TP")
    assert (program.date, program.time) == ("24-05-02", "10:11:12")
    remarks = [i.text for i in program.instructions if isinstance(i, Remark)]
    assert [len(r) for r in remarks] == [REMARK_CHARS] * 3
    assert program.instructions.count(Blank()) == 2
    home, start = program.positions
    assert isinstance(home, JointPos) and home.joints_deg == (0.0, 0.0, 0.0, 0.0, -90.0, 0.0)
    assert isinstance(start, CartesianPos) and start.wpr_deg == (180.0, 0.0, -0.5)
    assert program.instructions[21] == If(
        (Condition(Register(1, "count"), "<", Constant(3.0)),), Jump(1)
    )
    assert Call("GRIP_PULSE") in program.instructions
    grip, _ = parse_ls(controller_text("GRIP_PULSE"))
    assert grip.instructions[3] == WaitTime(0.5)
    assert not grip.moves() and "DEFAULT_GROUP\t= *,*,*,*,*;" in write_ls(grip)


def test_line_ends_of_a_windows_backup_read_the_same() -> None:
    text = controller_text("TSREG_L")
    assert parse_ls(text.replace("\n", "\r\n")) == parse_ls(text)


def replace_line(text: str, number: int, statement: str) -> str:
    """/MN line ``number`` replaced by ``statement``."""
    out = re.sub(rf"(?m)^(\s*{number}:).*;$", lambda m: f"{m[1]}  {statement} ;", text, count=1)
    assert out != text
    return out


def line_of(text: str, number: int) -> int:
    return next(
        k for k, line in enumerate(text.splitlines(), 1) if re.match(rf"^\s*{number}:", line)
    )


def test_a_remark_of_the_limit_is_read_and_one_over_it_refused_at_its_line() -> None:
    text = controller_text("TSREG_L")
    longest = replace_line(text, 2, "!" + "x" * REMARK_CHARS)
    assert parse_ls(longest)[0].instructions[1] == Remark("x" * REMARK_CHARS)
    over = replace_line(text, 2, "!" + "x" * (REMARK_CHARS + 1))
    with pytest.raises(LsSyntaxError) as err:
        parse_ls(over)
    assert err.value.line == line_of(over, 2)
    assert str(err.value) == (
        f"line {err.value.line}: /MN 2: remark '{'x' * 33}' has 33 characters, the pendant keeps 32"
    )


def test_the_writer_keeps_remarks_within_the_limit_the_parser_reads() -> None:
    text = "forced: " + "a very long explanation of a problem " * 3 + "y" * 40
    lines = wrapped(text)
    assert max(len(line) for line in lines) == REMARK_CHARS
    assert lines[-2:] == ["y" * REMARK_CHARS, "y" * 8]
    assert len(remark(text).text) == REMARK_CHARS
    program = Program("T", "", tuple(Remark(line) for line in lines), ())
    assert parse_ls(write_ls(program))[0] == program


@pytest.mark.parametrize(
    ("heading", "subtype"),
    [
        ("/PROG  TSREG_L\t  Macro", "Macro"),
        ("/PROG  TSREG_L\t  Cond", "Cond"),
        ("/PROG  TSREG_L\t  Collection", "Collection"),
        ("/PROG  TSREG_L", ""),
    ],
)
def test_program_sub_types_are_read_and_written_back(heading: str, subtype: str) -> None:
    text = controller_text("GRIP_PULSE").replace("/PROG  GRIP_PULSE\t  Macro", heading)
    program, _ = parse_ls(text)
    assert (program.name, program.subtype) == ("TSREG_L", subtype)
    assert write_ls(program).splitlines()[0] == heading
    assert parse_ls(write_ls(program))[0] == program


@pytest.mark.parametrize(
    ("heading", "message"),
    [
        (
            "/PROG  TSREG_L\t  State",
            "/PROG TSREG_L: unknown program sub-type 'State': expected none or one of Macro, "
            "Cond, Collection",
        ),
        (
            "/PROG  tsreg_l",
            "program name 'tsreg_l': expected upper case letters, digits and _, starting with a "
            "letter, at most 36 characters",
        ),
        ("/PROG  1ST\t  Macro", "program name '1ST': expected upper case"),
        ("/PROG", "expected '/PROG  NAME' or '/PROG  NAME  Macro', got '/PROG'"),
        ("/PROG  A B C", "expected '/PROG  NAME' or '/PROG  NAME  Macro', got '/PROG  A B C'"),
    ],
)
def test_a_heading_error_names_the_real_problem(heading: str, message: str) -> None:
    text = controller_text("GRIP_PULSE").replace("/PROG  GRIP_PULSE\t  Macro", heading)
    with pytest.raises(LsSyntaxError) as err:
        parse_ls(text)
    assert err.value.line == 1
    assert message in str(err.value)


@pytest.mark.parametrize(
    ("fragment", "value"),
    [
        ("X =   650.000", "X =    .250"),
        ("Y =   250.000", "Y =   -.500"),
        ("Z =     5.000", "Z = 5."),
    ],
)
def test_numbers_with_a_leading_dot_or_a_trailing_one_are_read(fragment: str, value: str) -> None:
    text = controller_text("TSREG_L").replace(fragment, value)
    start = parse_ls(text)[0].positions[1]
    assert isinstance(start, CartesianPos)
    expected = {"X": 0.25, "Y": -0.5, "Z": 5.0}[value[0]]
    assert start.xyz_mm["XYZ".index(value[0])] == expected


def test_a_wrapped_statement_is_joined_and_numbered_by_its_first_line() -> None:
    text = controller_text("TSREG_L").replace(
        "  22:  IF R[1:count]<3,JMP LBL[1] ;", "  22:  IF R[1:count]<3,JMP \n    :  LBL[1] ;"
    )
    program, lines = parse_ls(text)
    assert program == parse_ls(controller_text("TSREG_L"))[0]
    assert lines[21] == line_of(text, 22)
    stray = controller_text("TSREG_L").replace("/MN\n", "/MN\n    :  LBL[1] ;\n")
    with pytest.raises(LsSyntaxError, match="continues nothing") as err:
        parse_ls(stray)
    assert err.value.line == line_of(stray, 1) - 1


def test_no_motion_group_is_refused_for_a_program_that_moves() -> None:
    text = controller_text("TSREG_L").replace(
        "DEFAULT_GROUP\t= 1,*,*,*,*;", "DEFAULT_GROUP\t= *,*,*,*,*;"
    )
    with pytest.raises(
        LsSyntaxError, match=re.escape("is no motion group but the program has")
    ) as err:
        parse_ls(text)
    assert err.value.line == next(
        k for k, ln in enumerate(text.splitlines(), 1) if "DEFAULT_GROUP" in ln
    )


def test_an_appl_heading_written_once_or_twice_reads_the_same() -> None:
    text = controller_text("TSREG_L")
    once = text.replace("/APPL\n/APPL\n", "/APPL\n", 1)
    assert parse_ls(once)[0] == parse_ls(text)[0]
    apart = text.replace("/APPL\n/APPL\n", "/APPL\n/MN\n/APPL\n", 1)
    with pytest.raises(LsSyntaxError, match="section /APPL appears twice"):
        parse_ls(apart)


EVERY_KIND: tuple[Instruction, ...] = (
    Blank(),
    Payload(2, "FULL"),
    SetRegister(Register(1, "count"), Constant(0.5)),
    SetRegister(Register(2), Constant(-2.0)),
    SetRegister(Register(3), Register(1, "count"), "*", Constant(2.0)),
    SetRegister(Register(4), Register(3), "DIV", Register(2)),
    SetRegister(Register(5), Element(1, 3, "ROW"), "MOD", Constant(-0.25)),
    SetRegister(Element(1, 6), Element(1, 6), "-", Constant(1234.5678)),
    SetPosition(PosRegister(1, "ROW"), Taught(2)),
    SetPosition(PosRegister(2), PosRegister(1, "ROW"), "-", Taught(2)),
    SetPosition(PosRegister(3), PosRegister(1), "+", PosRegister(2)),
    Label(1),
    If((Condition(Register(1, "count"), "<>", Register(2)),), Jump(1)),
    If(
        (
            Condition(Register(1), ">=", Constant(-1.0)),
            Condition(Element(1, 3), "<", Constant(0.125)),
        ),
        Call("GRIP_PULSE"),
        "OR",
    ),
    Motion("J", 1, 30.0, "FINE", register=True, comment="ROW"),
    Motion("L", 2, 80.0, "CNT", 20, offset=PosRegister(2, "UP")),
    Motion("L", 1, 80.0, "FINE", register=True, offset=PosRegister(2), tool_offset=PosRegister(3)),
    Call("GRIP_PULSE"),
    End(),
)


def every_kind() -> Program:
    start = CartesianPos(
        2, 1, 1, Config(False, True, True, (0, 0, 0)), (600.0, 200.0, 5.0), (180.0, 0.0, 0.0), "row"
    )
    home = JointPos(1, 1, 1, (0.0, 0.0, 0.0, 0.0, -90.0, 0.0), "HOME")
    return Program("T", "", EVERY_KIND, (home, start), subtype="Macro")


def test_every_instruction_round_trips_in_the_controller_form() -> None:
    program = every_kind()
    text = write_ls(program)
    assert parse_ls(text)[0] == program
    mn = [
        line.split(":", 1)[1].strip()
        for line in text.split("/MN\n")[1].split("/POS")[0].splitlines()
    ]
    assert mn == [
        ";",
        "PAYLOAD[2:FULL] ;",
        "R[1:count]=.5 ;",
        "R[2]=(-2) ;",
        "R[3]=R[1:count]*2 ;",
        "R[4]=R[3] DIV R[2] ;",
        "R[5]=PR[1,3:ROW] MOD (-.25) ;",
        "PR[1,6]=PR[1,6]-1234.5678 ;",
        "PR[1:ROW]=P[2:row] ;",
        "PR[2]=PR[1:ROW]-P[2:row] ;",
        "PR[3]=PR[1]+PR[2] ;",
        "LBL[1] ;",
        "IF R[1:count]<>R[2],JMP LBL[1] ;",
        "IF R[1]>=(-1) OR PR[1,3]<.125,CALL GRIP_PULSE ;",
        "J PR[1:ROW] 30% FINE ;",
        "L P[2:row] 80mm/sec CNT20 Offset,PR[2:UP] ;",
        "L PR[1] 80mm/sec FINE Offset,PR[2] Tool_Offset,PR[3] ;",
        "CALL GRIP_PULSE ;",
        "END ;",
    ]


@pytest.mark.parametrize(
    ("typed", "read"),
    [
        ("R[1]=-2", SetRegister(Register(1), Constant(-2.0))),
        ("R[1] = R[2] + 1", SetRegister(Register(1), Register(2), "+", Constant(1.0))),
        ("R[1]=R[2]-(-1.5)", SetRegister(Register(1), Register(2), "-", Constant(-1.5))),
        ("R[1]=R[2]--1.5", SetRegister(Register(1), Register(2), "-", Constant(-1.5))),
        ("PR[1,2]=R[3]/4", SetRegister(Element(1, 2), Register(3), "/", Constant(4.0))),
        ("PR[1, 2]=0", SetRegister(Element(1, 2), Constant(0.0))),
        (
            "L PR[1] 80mm/sec FINE OFFSET,PR[2]",
            Motion("L", 1, 80.0, "FINE", register=True, offset=PosRegister(2)),
        ),
        (
            "L PR[1] 80mm/sec FINE TOOL_OFFSET,PR[2]",
            Motion("L", 1, 80.0, "FINE", register=True, tool_offset=PosRegister(2)),
        ),
        (
            "IF R[1]=1,CALL GRIP_PULSE",
            If((Condition(Register(1), "=", Constant(1.0)),), Call("GRIP_PULSE")),
        ),
        ("PAYLOAD[3]", Payload(3)),
    ],
)
def test_hand_typed_forms_read_as_the_controller_forms(typed: str, read: Instruction) -> None:
    text = replace_line(controller_text("TSREG_L"), 23, typed)
    assert parse_ls(text)[0].instructions[22] == read


UNSUPPORTED = [
    ("SELECT R[1]=1,JMP LBL[1]", "unknown instruction 'SELECT R[1]=1,JMP LBL[1]'"),
    (
        "CALL GRIP(1)",
        "cannot read 'CALL GRIP(1)': expected 'CALL NAME' (a program without arguments)",
    ),
    ("CALL _GRIP", "cannot read 'CALL _GRIP': expected 'CALL NAME'"),
    (
        "IF DI[1]=ON,JMP LBL[1]",
        "cannot read 'IF DI[1]=ON,JMP LBL[1]': expected 'IF R[n]<op><value>",
    ),
    ("IF (R[1]=1),JMP LBL[1]", "cannot read 'IF (R[1]=1),JMP LBL[1]': expected 'IF"),
    ("IF R[1]=1 AND R[2]=1 OR R[3]=1,JMP LBL[1]", "cannot read 'IF R[1]=1 AND R[2]=1 OR R[3]=1"),
    ("IF R[1]=1,R[2]=(1)", "cannot read 'IF R[1]=1,R[2]=(1)'"),
    ("PR[1]=LPOS", "cannot read 'PR[1]=LPOS': expected 'PR[n]=P[m]|PR[m]'"),
    ("PR[1]=JPOS", "cannot read 'PR[1]=JPOS'"),
    ("R[1]=GI[1]", "cannot read 'R[1]=GI[1]': expected 'R[n]=<value>'"),
    ("R[1]=R[2]+R[3]+R[4]", "cannot read 'R[1]=R[2]+R[3]+R[4]'"),
    ("R[1]=(R[2]+1)", "cannot read 'R[1]=(R[2]+1)'"),
    ("WAIT R[1]", "cannot read 'WAIT R[1]': expected 'WAIT <0-3600>(sec)'"),
    ("PAYLOAD[R[1]]", "cannot read 'PAYLOAD[R[1]]': expected 'PAYLOAD[<1-99>]'"),
    ("J P[1:HOME] R[1]% FINE", "cannot read 'J P[1:HOME] R[1]% FINE': expected 'J P[n]|PR[n]"),
    ("J PR[R[1]] 30% FINE", "cannot read 'J PR[R[1]] 30% FINE'"),
    ("L P[2] 80mm/sec FINE ACC50", "the motion option 'ACC50' is not played back"),
    ("L P[2] 80mm/sec FINE Skip,LBL[1]", "the motion option 'Skip,LBL[1]' is not played back"),
    ("L P[2] 80mm/sec FINE Offset", "the motion option 'Offset' is not played back"),
    (
        "L P[2] 80mm/sec FINE Offset,PR[1] Offset,PR[2]",
        "cannot read 'L P[2] 80mm/sec FINE Offset,PR[1]",
    ),
    ("L P[2] 80% FINE", "cannot read 'L P[2] 80% FINE': expected 'L P[n]|PR[n] <1-2000>mm/sec"),
    ("OFFSET CONDITION PR[1]", "unknown instruction 'OFFSET CONDITION PR[1]'"),
    ("//L P[2] 80mm/sec FINE", "unknown instruction '//L P[2] 80mm/sec FINE'"),
    ("MESSAGE[HELLO]", "unknown instruction 'MESSAGE[HELLO]'"),
    ("OVERRIDE=100%", "unknown instruction 'OVERRIDE=100%'"),
    ("TIMER[1]=START", "unknown instruction 'TIMER[1]=START'"),
    ("END PROGRAM", "cannot read 'END PROGRAM': expected 'END'"),
]


@pytest.mark.parametrize(("statement", "message"), UNSUPPORTED)
def test_each_unsupported_instruction_is_refused_at_its_line_naming_it(
    statement: str, message: str
) -> None:
    text = replace_line(controller_text("TSREG_L"), 23, statement)
    with pytest.raises(LsSyntaxError) as err:
        parse_ls(text)
    assert err.value.line == line_of(text, 23)
    assert str(err.value).startswith(f"line {err.value.line}: /MN 23: ")
    assert message in str(err.value)
    assert err.value.exit_code == 2


@pytest.mark.parametrize(
    ("statement", "message"),
    [
        ("R[0]=1", "R[] 0 is outside 1..9999"),
        ("PR[1,7]=1", "PR[1,] element 7 is outside 1..6"),
        (
            "R[1:a comment too long]=1",
            "R[1] comment 'a comment too long' has 18 characters, the pendant keeps 16",
        ),
        ("PAYLOAD[100]", "PAYLOAD[] 100 is outside 1..99"),
        ("J PR[10000] 30% FINE", "PR[] 10000 is outside 1..9999"),
        ("L PR[1] 80mm/sec FINE Tool_Offset,PR[0]", "PR[] 0 is outside 1..9999"),
        ("IF R[1]=1,JMP LBL[0]", "LBL[] 0 is outside 1..32766"),
        ("IF R[1]=1,JMP LBL[7]", "LBL[7] is not defined"),
        ("PR[1]=P[9]", "P[9] is not defined in /POS"),
    ],
)
def test_register_numbers_out_of_range_are_refused_at_their_line(
    statement: str, message: str
) -> None:
    text = replace_line(controller_text("TSREG_L"), 23, statement)
    with pytest.raises(LsSyntaxError) as err:
        parse_ls(text)
    assert err.value.line == line_of(text, 23)
    assert message in str(err.value)


@pytest.mark.parametrize(
    ("value", "text"),
    [
        (5.0, "5"),
        (0.5, ".5"),
        (12.25, "12.25"),
        (-2.0, "(-2)"),
        (-0.5, "(-.5)"),
        (1e-7, ".0000001"),
    ],
)
def test_constants_are_written_as_the_controller_writes_them(value: float, text: str) -> None:
    assert number_text(value) == text
