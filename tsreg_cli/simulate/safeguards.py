"""The hand-shake safeguards a nominal playback never exercises, checked on the programs.

A playback runs both programs as planned, so a program whose start check or alarm-branch reset
was edited away still passes it. Two checks make those edits fail:

- a stale partner: each program that synchronises with its partner is run once more against a
  partner whose hand-shake output is left ON by an aborted run and which does nothing else; the
  arm must not move (its start check waits for the partner's input to be OFF and aborts);
- every ABORT of a program that raises its hand-shake output comes after that output is reset
  in its branch, so an aborting arm never leaves the partner an ON that releases it alone.

Both look at the programs the arm's program CALLs as well: a start check or an ABORT moved into a
called program is checked there (an ABORT of a called program needs the reset in that program,
since it may run while the output is ON).
"""

from collections.abc import Mapping
from types import MappingProxyType

from tsreg_cli.fanuc.program import Abort, JointPos, Label, Program, SetOutput, WaitInput
from tsreg_cli.models.cell import Arm, Cell
from tsreg_cli.models.report import Violation
from tsreg_cli.simulate.interpreter import run_programs


def _partner(arm: Arm) -> Arm:
    return "right" if arm == "left" else "left"


NONE_CALLED: Mapping[str, Program] = MappingProxyType({})


def reached(program: Program, called: Mapping[str, Program]) -> list[Program]:
    """``program`` and every program of ``called`` its CALLs reach, directly or not, once each."""
    found = {program.name: program}
    pending = [program]
    while pending:
        for _, name in pending.pop().calls():
            if name in called and name not in found:
                found[name] = called[name]
                pending.append(called[name])
    return list(found.values())


def _synchronises(programs: list[Program], in_di: int) -> bool:
    return any(
        isinstance(ins, WaitInput) and ins.port == "DI" and ins.index == in_di
        for program in programs
        for ins in program.instructions
    )


def stale_partner(arm: Arm, cell: Cell) -> Program:
    """The partner of ``arm`` as an aborted run leaves it: its hand-shake output ON, nothing
    else."""
    partner = cell.arm(_partner(arm))
    home = JointPos(1, partner.uframe, partner.utool, partner.home_deg, "HOME")
    raised = SetOutput("DO", partner.handshake.out_do, True)
    return Program(partner.program, "stale partner", (raised, Abort()), (home,))


def stale_start_findings(
    programs: dict[Arm, Program],
    cell: Cell,
    called: Mapping[str, Program] = NONE_CALLED,
) -> list[Violation]:
    """A violation at the first motion of each synchronising program that moves while its
    partner's output is stale (``called``: the programs its CALLs run)."""
    found = []
    for arm, program in programs.items():
        if not _synchronises(reached(program, called), cell.arm(arm).handshake.in_di):
            continue
        partnered = {arm: program, _partner(arm): stale_partner(arm, cell)}
        trace = run_programs(partnered, cell, called)[arm]
        if trace.segments:
            first = trace.segments[0]
            found.append(
                Violation(
                    arm=arm,
                    program=first.program or program.name,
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


def _unreset_aborts(program: Program, out: int, *, main: bool) -> list[int]:
    """The lines of ``program``'s ABORTs reached, since their branch's label, without DO[out]
    reset; in a called program, also those before its first reset."""
    lines = []
    reset = main  # before the first label the main program has set the output OFF at its start
    for k, ins in enumerate(program.instructions):
        if isinstance(ins, Label):
            reset = False
        elif isinstance(ins, SetOutput) and ins.port == "DO" and ins.index == out:
            reset = not ins.on
        elif isinstance(ins, Abort) and not reset:
            lines.append(k + 1)
    return lines


def abort_findings(
    programs: dict[Arm, Program], cell: Cell, called: Mapping[str, Program] = NONE_CALLED
) -> list[Violation]:
    """A violation at each ABORT reached, since its branch's label, without the hand-shake
    output reset, in a program that raises that output (or in a program it calls)."""
    found = []
    for arm, program in programs.items():
        out = cell.arm(arm).handshake.out_do
        runs = reached(program, called)
        if not any(SetOutput("DO", out, True) in p.instructions for p in runs):
            continue
        message = (
            f"ABORT without DO[{out}]=OFF in its branch: the partner waiting for this "
            "arm could see the output ON and go on alone; reset it before ABORT"
        )
        found += [
            Violation(arm=arm, program=p.name, line=line, time_s=0.0, kind="io", message=message)
            for p in runs
            for line in _unreset_aborts(p, out, main=p is program)
        ]
    return found
