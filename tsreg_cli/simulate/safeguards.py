"""The hand-shake safeguards a nominal playback never exercises, checked on the programs.

A playback runs both programs as planned, so a program whose start check or alarm-branch reset
was edited away still passes it. Two checks make those edits fail:

- a stale partner: each program that synchronises with its partner is run once more against a
  partner whose hand-shake output is left ON by an aborted run and which does nothing else; the
  arm must not move (its start check waits for the partner's input to be OFF and aborts);
- every ABORT of a program that raises its hand-shake output comes after that output is reset
  in its branch, so an aborting arm never leaves the partner an ON that releases it alone.
"""

from tsreg_cli.fanuc.program import Abort, JointPos, Label, Program, SetOutput, WaitInput
from tsreg_cli.models.cell import Arm, Cell
from tsreg_cli.models.report import Violation
from tsreg_cli.simulate.interpreter import run_programs


def _partner(arm: Arm) -> Arm:
    return "right" if arm == "left" else "left"


def _synchronises(program: Program, in_di: int) -> bool:
    return any(
        isinstance(ins, WaitInput) and ins.port == "DI" and ins.index == in_di
        for ins in program.instructions
    )


def stale_partner(arm: Arm, cell: Cell) -> Program:
    """The partner of ``arm`` as an aborted run leaves it: its hand-shake output ON, nothing
    else."""
    partner = cell.arm(_partner(arm))
    home = JointPos(1, partner.uframe, partner.utool, partner.home_deg, "HOME")
    raised = SetOutput("DO", partner.handshake.out_do, True)
    return Program(partner.program, "stale partner", (raised, Abort()), (home,))


def stale_start_findings(programs: dict[Arm, Program], cell: Cell) -> list[Violation]:
    """A violation at the first motion of each synchronising program that moves while its
    partner's output is stale."""
    found = []
    for arm, program in programs.items():
        if not _synchronises(program, cell.arm(arm).handshake.in_di):
            continue
        trace = run_programs({arm: program, _partner(arm): stale_partner(arm, cell)}, cell)[arm]
        if trace.segments:
            first = trace.segments[0]
            found.append(
                Violation(
                    arm=arm,
                    program=program.name,
                    line=first.line,
                    time_s=first.t0,
                    kind="io",
                    message=(
                        "with the partner's hand-shake output left ON by an aborted run, the arm "
                        f"moves here: wait (bounded) for DI[{cell.arm(arm).handshake.in_di}] OFF "
                        "before the first motion"
                    ),
                )
            )
    return found


def abort_findings(programs: dict[Arm, Program], cell: Cell) -> list[Violation]:
    """A violation at each ABORT reached, since its branch's label, without the hand-shake
    output reset, in a program that raises that output."""
    found = []
    for arm, program in programs.items():
        out = cell.arm(arm).handshake.out_do
        raised = SetOutput("DO", out, True)
        if raised not in program.instructions:
            continue
        reset = True  # before the first label the output has been set OFF at the start
        for k, ins in enumerate(program.instructions):
            if isinstance(ins, Label):
                reset = False
            elif isinstance(ins, SetOutput) and ins.port == "DO" and ins.index == out:
                reset = not ins.on
            elif isinstance(ins, Abort) and not reset:
                message = (
                    f"ABORT without DO[{out}]=OFF in its branch: the partner waiting for this "
                    "arm could see the output ON and go on alone; reset it before ABORT"
                )
                found.append(Violation(arm=arm, program=program.name, line=k + 1, time_s=0.0,
                                       kind="io", message=message))  # fmt: skip
    return found
