"""The hand-shake safeguards a nominal playback never exercises, checked on the programs.

A playback runs both programs as planned, so a program whose start check, hand-shake wait or
alarm-branch reset was edited away still passes it when the timing happens to work. Three checks
make those edits fail:

- a stale partner: each program that synchronises with its partner is run once more against a
  partner whose hand-shake output is left ON by an aborted run and which does nothing else; the
  arm must not move (its start check waits for the partner's input to be OFF and aborts);
- a late partner: each program that synchronises with its partner is run once more against the
  partner's program pausing the cell's ``handshake.late_s`` before each change of its hand-shake
  output; the arm must not move or work its gripper past its k-th sync point (its output's k-th
  rise) before the partner reached its own k-th (a WAIT DI ON, or the OFF before the next sync
  point, was deleted). Only the order is judged there: a complete program that times out against
  so late a partner stops safely (the nominal run judges the timeouts);
- every ABORT of a program that raises its hand-shake output comes after that output is reset
  in its branch, so an aborting arm never leaves the partner an ON that releases it alone.

Both look at the programs the arm's program CALLs as well: a start check or an ABORT moved into a
called program is checked there (an ABORT of a called program needs the reset in that program,
since it may run while the output is ON).
"""

import bisect
import dataclasses
from collections.abc import Mapping
from types import MappingProxyType
from typing import NamedTuple

from tsreg_cli.fanuc.program import (
    Abort,
    Call,
    If,
    Instruction,
    JointPos,
    Label,
    Program,
    SetOutput,
    WaitInput,
    WaitTime,
)
from tsreg_cli.models.cell import Arm, Cell
from tsreg_cli.models.report import Violation
from tsreg_cli.simulate.interpreter import ArmTrace, History, run_programs, run_with_outputs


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


def late_partner(program: Program, out_do: int, delay: float) -> Program:
    """``program`` pausing ``delay`` seconds before each change of its hand-shake output DO[out_do]
    (ON, and OFF after ON, in the order of its lines): a partner late at every sync point. A reset
    of an output already OFF (at the start, the end, in an alarm branch) is not delayed: a partner
    started late is the start window's concern."""
    instructions: list[Instruction] = []
    level = False
    for ins in program.instructions:
        if isinstance(ins, SetOutput) and ins.port == "DO" and ins.index == out_do:
            if ins.on or level:
                instructions.append(WaitTime(delay))
            level = ins.on
        instructions.append(ins)
    return dataclasses.replace(program, instructions=tuple(instructions))


def rises(history: History) -> list[float]:
    """The times, seconds, at which a hand-shake output went from OFF to ON (it starts OFF)."""
    out, level = [], False
    for t, on in history:
        if on and not level:
            out.append(t)
        level = on
    return out


GRIP_WORDS = {True: "closes", False: "opens"}


class Act(NamedTuple):
    """Something an arm does that a hand-shake orders: a motion or a gripper action."""

    time: float  # seconds, when it starts
    line: int
    program: str  # the program ``line`` is in ('': the arm's main program)
    what: str


def acts(trace: ArmTrace, cell: Cell) -> list[Act]:
    """The arm's motions and gripper actions in time order."""
    actuation = cell.arm(trace.arm).gripper.actuation_s
    moves = [Act(s.t0, s.line, s.program, "moves") for s in trace.segments]
    grips = [
        Act(
            g.time - actuation,
            g.line,
            g.program,
            f"{'closes' if g.closed else 'opens'} its gripper",
        )
        for g in trace.grips
    ]
    return sorted(moves + grips)


def first_out_of_order(
    trace: ArmTrace, own: History, partner: History, cell: Cell
) -> tuple[Act, int] | None:
    """The arm's first act after its k-th sync point (k-th rise of its output, strictly earlier)
    that starts before the partner reached its k-th sync point (raised its output the k-th
    time), and k."""
    mine, theirs = rises(own), rises(partner)
    for act in acts(trace, cell):
        k = bisect.bisect_left(mine, act.time)
        if k == 0:
            continue
        if k > len(theirs) or theirs[k - 1] > act.time + 1e-9:
            return act, k
    return None


def _calling(program: Program, names: Mapping[str, str]) -> Program:
    """``program`` with each CALL (plain or in an IF) of a program in ``names`` renamed."""

    def renamed(ins: Instruction) -> Instruction:
        if isinstance(ins, Call) and ins.name in names:
            return Call(names[ins.name])
        if isinstance(ins, If) and isinstance(ins.then, Call) and ins.then.name in names:
            return dataclasses.replace(ins, then=Call(names[ins.then.name]))
        return ins

    return dataclasses.replace(program, instructions=tuple(map(renamed, program.instructions)))


LATE_COPY = "~LATE"
"""Appended to the name of the late partner's copy of a program it CALLs (the arm under test
runs the program itself, on time)."""


def _late_run(
    arm: Arm, programs: dict[Arm, Program], cell: Cell, called: Mapping[str, Program]
) -> tuple[ArmTrace, History, History]:
    """``arm``'s program run against its partner late at every sync point, in its own program
    and in every program it CALLs (a late copy of each), and both programs' hand-shake outputs."""
    other = _partner(arm)
    out, delay = cell.arm(other).handshake.out_do, cell.arm(arm).handshake.late_s
    partner = programs[other]
    copies = {p.name: p.name + LATE_COPY for p in reached(partner, called) if p is not partner}
    late_called = {
        **called,
        **{copy: late_partner(_calling(called[name], copies), out, delay)
           for name, copy in copies.items()},
    }  # fmt: skip
    late = late_partner(_calling(partner, copies), out, delay)
    run = run_with_outputs({arm: programs[arm], other: late}, cell, late_called)
    return run.traces[arm], run.outputs[arm], run.outputs[other]


def late_partner_findings(
    programs: dict[Arm, Program], cell: Cell, called: Mapping[str, Program] = NONE_CALLED
) -> list[Violation]:
    """A violation at the first act of each synchronising program that, run against its partner
    late by its cell's ``handshake.late_s`` at each sync point, goes on past a sync point before
    the partner reached it (a hand-shake WAIT missing before it)."""
    found = []
    for arm, program in programs.items():
        other = _partner(arm)
        hand = cell.arm(arm).handshake
        if other not in programs or not all(
            _synchronises(reached(programs[a], called), cell.arm(a).handshake.in_di)
            for a in (arm, other)
        ):
            continue
        trace, own, partner = _late_run(arm, programs, cell, called)
        ahead = first_out_of_order(trace, own, partner, cell)
        if ahead is None:
            continue
        act, k = ahead
        lines = _rise_lines(program, hand.out_do)
        at = (
            f" (DO[{hand.out_do}]=ON at line {lines[k - 1]})"
            if len(lines) == len(rises(own))
            else ""
        )
        message = (
            f"with the partner {hand.late_s:g} s late at each hand-shake, the arm {act.what} here, "
            f"past its sync point {k}{at} before the partner reached it: wait (bounded) for "
            f"DI[{hand.in_di}]=ON, then OFF, at every sync point"
        )
        found.append(
            Violation(
                arm=arm,
                program=act.program or program.name,
                line=act.line,
                time_s=act.time,
                kind="io",
                message=message,
            )
        )
    return found


def _rise_lines(program: Program, out_do: int) -> list[int]:
    """The /MN line of each instruction raising DO[out_do], in order."""
    raised = SetOutput("DO", out_do, True)
    return [k + 1 for k, ins in enumerate(program.instructions) if ins == raised]
