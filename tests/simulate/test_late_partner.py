"""A hand-shake wait deleted from a two-arm program: the nominal playback cannot see it when the
timing happens to work, the run against a late partner does. The warps are not the samples': a
0.40 m cloth edge of 19 nodes lying off-centre with its jaws at 70 deg, and a two-step relay of a
23-node rope."""

import dataclasses
import re

import numpy as np
import pytest

from tests.plan.samples import HEIGHT, line_nodes, pick_place
from tsreg_cli.fanuc.parser import parse_ls
from tsreg_cli.fanuc.program import (
    Abort,
    Call,
    End,
    Label,
    Program,
    Remark,
    SetOutput,
    UserAlarm,
    WaitInput,
    WaitTime,
)
from tsreg_cli.models.cell import Arm, Cell, Handshake
from tsreg_cli.models.nodes import NodeSet
from tsreg_cli.models.warp import Warp, WarpStep
from tsreg_cli.plan.gate import gate, warp_goal
from tsreg_cli.simulate.interpreter import run_with_outputs
from tsreg_cli.simulate.playback import play_back
from tsreg_cli.simulate.safeguards import _late_run, late_partner, late_partner_findings, rises

CELL = Cell()
LATE = "late at each hand-shake"


def cloth_warp(n: int = 19, edge: float = 0.40, centre: tuple[float, float] = (0.55, 0.03)) -> Warp:
    """A cloth edge folded into a U about ``centre``; the arms pull its corners apart until the
    edge is just short of straight."""
    radius = edge / np.pi
    phi = np.linspace(-np.pi / 2, np.pi / 2, n)
    cx, cy = centre
    nodes = [(cx + radius * float(np.cos(a)), cy + radius * float(np.sin(a)), HEIGHT) for a in phi]
    spread = 0.998 * edge
    target = line_nodes((cx, cy - spread / 2), (cx, cy + spread / 2), n)
    ends = np.array(nodes)[[0, -1], :2]
    keyframes = pick_place("right", tuple(ends[0]), (cx, cy - spread / 2), 70.0) + pick_place(
        "left", tuple(ends[1]), (cx, cy + spread / 2), 70.0
    )
    step = WarpStep(
        before=NodeSet(kind="cloth_edge", nodes=nodes),
        target=target.model_copy(update={"kind": "cloth_edge"}),
        grasp_nodes={"right": 0, "left": n - 1},
        train_grasp_nodes={"right": 0, "left": n - 1},
        anchor=0,
        keyframes=keyframes,
        iterations=0,
        converged=True,
    )
    return Warp(space="tangent", steps=[step])


def relay(n: int = 23) -> Warp:
    """A 0.26 m rope pinned at (0.42, 0.02): the right arm swings its end to y = 0.06, then the
    left arm takes it there and swings it on to y = 0.11."""
    pin = (0.42, 0.02)
    states = [
        line_nodes(pin, end, n).model_copy(update={"pinned": [0]})
        for end in ((0.68, 0.02), (0.675, 0.06), (0.66, 0.11))
    ]
    moves: list[tuple[Arm, NodeSet, NodeSet]] = [
        ("right", states[0], states[1]),
        ("left", states[1], states[2]),
    ]
    steps = [
        WarpStep(
            before=before,
            target=after,
            grasp_nodes={arm: n - 1},
            train_grasp_nodes={arm: n - 1},
            anchor=0,
            keyframes=pick_place(arm, before.nodes[-1][:2], after.nodes[-1][:2]),
            iterations=0,
            converged=True,
        )
        for arm, before, after in moves
    ]
    return Warp(space="tangent", steps=steps)


WARPS = {"cloth edge": cloth_warp, "relay": relay}


def planned(warp: Warp) -> dict[Arm, str]:
    result = gate(warp, CELL, force=False)
    assert result.problems == []
    return {e.arm: result.files[e.file] for e in result.manifest.programs}


def programs(texts: dict[Arm, str]) -> dict[Arm, Program]:
    return {arm: parse_ls(text)[0] for arm, text in texts.items()}


def handshake_waits(text: str) -> list[int]:
    """The /MN numbers of the hand-shake WAITs after the start check."""
    return [int(n) for n in re.findall(r"(?m)^\s*(\d+):  WAIT DI\[11\]=O", text)][1:]


def deleted(text: str, line: int) -> str:
    return re.sub(rf"(?m)^(\s*{line}:  ).*;$", r"\g<1>!deleted ;", text, count=1)


def test_the_late_partner_pauses_before_each_change_of_its_output_only() -> None:
    program = programs(planned(cloth_warp()))["left"]
    late = late_partner(program, 11, 3.0)
    changes = sum(
        1
        for ins in program.instructions
        if isinstance(ins, SetOutput) and ins.index == 11 and ins.port == "DO"
    )
    pauses = [
        k
        for k, ins in enumerate(late.instructions)
        if ins == WaitTime(3.0) and isinstance(late.instructions[k + 1], SetOutput)
    ]
    raised = program.instructions.count(SetOutput("DO", 11, True))
    assert len(pauses) == 2 * raised  # every ON and the OFF after it; no reset of an OFF output
    assert len(pauses) < changes


@pytest.mark.parametrize("name", sorted(WARPS))
def test_complete_programs_keep_their_order_against_a_late_partner(name: str) -> None:
    warp = WARPS[name]()
    texts = planned(warp)
    parsed = programs(texts)
    assert late_partner_findings(parsed, CELL) == []
    # and the late partner really is late: the first sync point comes late_s after the arm's
    late = late_partner(parsed["right"], 11, 10.0)
    run = run_with_outputs({"left": parsed["left"], "right": late}, CELL)
    left, right = rises(run.outputs["left"]), rises(run.outputs["right"])
    assert len(left) == len(right) == texts["left"].count("DO[11]=ON")
    assert right[0] - left[0] == pytest.approx(10.0, abs=1e-9)


@pytest.mark.parametrize("name", sorted(WARPS))
def test_every_deleted_hand_shake_wait_but_the_last_is_found(name: str) -> None:
    """Each WAIT DI[11]=ON or OFF deleted in turn, in either program: the arm then moves or works
    its gripper past a sync point before the late partner reached it. The last OFF wait orders
    nothing (the arm only goes HOME after it), so its deletion is harmless."""
    warp = WARPS[name]()
    texts = planned(warp)
    parsed = programs(texts)
    arms: tuple[Arm, Arm] = ("left", "right")
    for arm in arms:
        waits = handshake_waits(texts[arm])
        for line in waits[:-1]:
            edited = {**parsed, arm: parse_ls(deleted(texts[arm], line))[0]}
            found = late_partner_findings(edited, CELL)
            assert [v.arm for v in found] == [arm], (arm, line)
            assert found[0].line > line
            assert LATE in found[0].message
        assert late_partner_findings({**parsed, arm: parse_ls(deleted(texts[arm], waits[-1]))[0]},
                                     CELL) == []  # fmt: skip


def test_a_wait_deleted_where_the_timing_works_fails_the_playback_at_the_grip() -> None:
    """The left arm no longer waits for the right at the grasp: both arrive together, so nothing
    else in the playback objects; against a right arm late by 10 s the left closes alone."""
    warp = cloth_warp()
    texts = planned(warp)
    body = texts["left"]
    at_grasp = int(re.search(r"(?m)^\s*(\d+):  !sync \d+: both at grasp", body).group(1))  # type: ignore[union-attr]
    wait = next(n for n in handshake_waits(body) if n > at_grasp)
    edited = deleted(body, wait)
    report = play_back(programs({**texts, "left": edited}), CELL, warp.steps[0].before,
                       warp_goal(warp)).report  # fmt: skip
    assert report.verdict == "fail"
    assert [v.kind for v in report.violations] == ["io"]
    (v,) = report.violations
    close = int(re.search(r"(?m)^\s*(\d+):  RO\[1\]=ON", edited.split(f"{wait}:", 1)[1]).group(1))  # type: ignore[union-attr]
    assert (v.arm, v.line) == ("left", close)
    assert v.message.startswith(f"with the partner 10 s {LATE}, the arm closes its gripper here,")
    raised = int(re.search(r"\(DO\[11\]=ON at line (\d+)\)", v.message).group(1))  # type: ignore[union-attr]
    assert raised < wait and "DO[11]=ON" in edited.split(f"{raised}:", 1)[1].split(";", 1)[0]


def test_a_partner_later_than_the_cell_allows_is_refused() -> None:
    with pytest.raises(ValueError, match="late_s 40 s must be below timeout_s 30 s"):
        Handshake(late_s=40.0)
    relaxed = Handshake(timeout_s=60.0, late_s=40.0)
    assert relaxed.late_s == 40.0


def _called_sync(program: Program, name: str) -> tuple[Program, Program]:
    """``program`` with its sync point "both at grasp" moved into a program ``name`` it CALLs
    (with its own alarm branch for the timeouts)."""
    ins = list(program.instructions)
    start = next(k for k, i in enumerate(ins) if isinstance(i, Remark) and "at grasp" in i.text)
    pulse = ins[start : start + 9]  # remark, ON, timeout, wait, dwell, OFF, timeout, wait, dwell
    assert isinstance(pulse[1], SetOutput) and pulse[1].on and isinstance(pulse[8], WaitTime)
    reset = SetOutput("DO", 11, False)
    branch = (End(), Label(93, "PARTNER TIMEOUT"), reset, UserAlarm(3), Abort())
    sync = Program(name, "sync", (*pulse, *branch), ())
    caller = dataclasses.replace(
        program, instructions=(*ins[:start], Call(name), *ins[start + 9 :])
    )
    return caller, sync


def test_a_late_partner_is_late_in_the_programs_it_calls_too() -> None:
    """Both arms run their "both at grasp" sync point in a program they CALL; the left arm's copy
    lost its WAIT DI[11]=ON. The right arm, late inside its own copy, shows it."""
    warp = cloth_warp(n=15, edge=0.36)
    parsed = programs(planned(warp))
    left, left_sync = _called_sync(parsed["left"], "LSYNC")
    right, right_sync = _called_sync(parsed["right"], "RSYNC")
    called = {"LSYNC": left_sync, "RSYNC": right_sync}
    assert late_partner_findings({"left": left, "right": right}, CELL, called) == []
    _, own, partner = _late_run("left", {"left": left, "right": right}, CELL, called)
    gaps = [b - a for a, b in zip(rises(own), rises(partner), strict=True)]
    assert min(gaps) >= 10.0 - 1e-9  # late at every sync point, the one it calls among them
    on = WaitInput("DI", 11, True, 93)
    wait = next(k for k, i in enumerate(left_sync.instructions) if i == on)
    broken = dataclasses.replace(
        left_sync, instructions=tuple(i for k, i in enumerate(left_sync.instructions) if k != wait)
    )
    found = late_partner_findings({"left": left, "right": right}, CELL, {**called, "LSYNC": broken})
    assert [(v.arm, v.program) for v in found] == [("left", "TSREG_L")]
    assert "closes its gripper here" in found[0].message
