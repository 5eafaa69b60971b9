"""Least twist: each key frame's half turn chosen so the jaws turn least from the one before, and
the cell's twist limit enforced on a held object in the playback.

The U-turned rope is unlike the samples': 33 nodes, 0.36 m, pinned at (0.40, -0.15) and leaving
the pin at 182 deg, turning back on itself to 2 deg. The built-in straightening pulls it out
straight: its end turns 2 deg, but the demonstration (taught with the least wrist turn while its
own end turned 180 deg) flips the jaws against the rope, so the warp asks R 97.6 deg at the grasp
and -90 deg at the place, 172.4 deg apart.
"""

import itertools
import re

import numpy as np
import pytest

from tests.plan.samples import pick_place, rope_drag_warp
from tsreg_cli.fanuc.parser import parse_ls
from tsreg_cli.fanuc.program import CartesianPos, Program
from tsreg_cli.kinematics.poses import wrap_deg
from tsreg_cli.models import NodeSet, RegistrationParams
from tsreg_cli.models.cell import Cell, Tolerances
from tsreg_cli.models.warp import Warp
from tsreg_cli.plan.gate import gate, warp_goal
from tsreg_cli.simulate.interpreter import run_programs
from tsreg_cli.simulate.motion import mount, sample_segment
from tsreg_cli.simulate.playback import play_back
from tsreg_cli.studies.straightening import rope_straightening
from tsreg_cli.tangent.curve import integrate
from tsreg_cli.warp import warp_demonstration

CELL = Cell()
HALF_TURNS = (pytest.approx(0.0, abs=1e-6), pytest.approx(180.0, abs=1e-6))


def turn(angle: float) -> float:
    return float(wrap_deg(np.array(angle)))


def u_turned_warp() -> Warp:
    n = 33
    angles = np.radians(182.0 - 180.0 * np.linspace(0.0, 1.0, n))
    nodes = integrate(
        angles, np.full(n - 1, 0.36 / (n - 1)), np.full(n, 0.005), 0, np.array([0.40, -0.15])
    )
    test = NodeSet(nodes=[tuple(map(float, p)) for p in nodes], pinned=[0])
    demo = rope_straightening().demonstration
    warp, _ = warp_demonstration(demo, test, "tangent", params=RegistrationParams())
    return warp


def written_r(program: Program) -> list[tuple[str, float]]:
    return [(p.comment, p.wpr_deg[2]) for p in program.positions if isinstance(p, CartesianPos)]


def held_turns(programs: dict[str, Program], cell: Cell = CELL) -> list[float]:
    """Each held motion's turn of the jaws about the tool axis, degrees, as the playback sees it."""
    traces = run_programs(programs, cell)  # type: ignore[arg-type]
    at = mount(cell, "right")
    return [sample_segment(s, at, 0.02).turn for s in traces["right"].segments if s.holding]


def test_a_u_turned_rope_is_placed_with_the_least_wrist_turn() -> None:
    warp = u_turned_warp()
    asked = {k.label: k.wpr_deg[2] for k in warp.steps[0].keyframes}
    assert turn(asked["place"] - asked["grasp"]) == pytest.approx(172.4, abs=0.1)
    result = gate(warp, CELL, force=False)
    assert result.problems == []
    written = dict(written_r(result.programs["right"]))
    for label, r in written.items():  # each key frame at the warp's R or a half turn from it
        assert abs(turn(r - asked[label])) in HALF_TURNS
    assert turn(written["place"] - written["grasp"]) == pytest.approx(-7.6, abs=0.1)
    turns = held_turns(result.programs)  # type: ignore[arg-type]
    assert max(abs(t) for t in turns) == pytest.approx(7.6, abs=0.1)
    assert sum(abs(t) for t in turns) == pytest.approx(7.6, abs=0.1)  # the least total
    assert result.report.verdict == "pass"


def test_the_half_turns_of_one_held_object_are_chosen_together() -> None:
    """Five held key frames whose R the warp gives 100 to 170 deg apart: each written one is the
    warp's or a half turn from it, and each held move turns the jaws at most 90 deg."""
    warp = rope_drag_warp(0.62, n=27)
    frames = pick_place("right", (0.65, -0.20), (0.62, -0.20), 20.0)
    asked = [20.0, 20.0, 130.0, -60.0, 110.0, 110.0]  # approach .. retreat
    frames = [
        kf.model_copy(update={"wpr_deg": (180.0, 0.0, r), "label": f"{kf.label}{k}"})
        for k, (kf, r) in enumerate(zip(frames, asked, strict=True))
    ]
    step = warp.steps[0].model_copy(update={"keyframes": frames})
    warp = warp.model_copy(update={"steps": [step]})
    result = gate(warp, CELL, force=False)
    assert result.problems == []
    written = [r for _, r in written_r(result.programs["right"])]
    for r, a in zip(written, asked, strict=True):
        assert abs(turn(r - a)) in HALF_TURNS
    steps = [abs(turn(b - a)) for a, b in itertools.pairwise(written)]
    assert max(steps) <= 90.0
    assert steps == pytest.approx([0.0, 70.0, 10.0, 10.0, 0.0], abs=1e-6)
    assert all(abs(t) <= 90.0 + 1e-6 for t in held_turns(result.programs))  # type: ignore[arg-type]


def _held_twisted(texts: dict[str, str], degrees: float) -> str:
    """The right program with its place and release key frames turned ``degrees`` further."""
    right = texts["right"]
    for label in ("place", "release", "retreat"):
        block = re.search(rf'P\[\d+:"{label}"\].*?\}};', right, re.S)
        assert block is not None
        r = float(re.search(r"R =\s+(-?[\d.]+)", block.group(0)).group(1))  # type: ignore[union-attr]
        new = re.sub(r"R =\s+-?[\d.]+", f"R = {turn(r + degrees):9.3f}", block.group(0))
        right = right.replace(block.group(0), new, 1)
    return right


@pytest.mark.parametrize(("degrees", "limit"), [(130.0, 120.0), (100.0, 95.0)])
def test_a_held_twist_beyond_the_cells_limit_fails_the_playback_at_its_motion(
    degrees: float, limit: float
) -> None:
    warp = rope_drag_warp(0.61, n=21)
    cell = Cell(tolerances=Tolerances(wrist_twist_deg=limit))
    result = gate(warp, cell, force=False)
    assert result.problems == []
    texts: dict[str, str] = {e.arm: result.files[e.file] for e in result.manifest.programs}
    edited = _held_twisted(texts, degrees)
    programs = {"left": parse_ls(texts["left"])[0], "right": parse_ls(edited)[0]}
    report = play_back(programs, cell, warp.steps[0].before, warp_goal(warp)).report  # type: ignore[arg-type]
    twists = [v for v in report.violations if v.kind == "wrist_twist"]
    place = int(re.search(r"(?m)^\s*(\d+):  L P\[\d+:place\]", edited).group(1))  # type: ignore[union-attr]
    assert [(v.arm, v.line) for v in twists] == [("right", place)]
    assert twists[0].message == (
        f"turns the held object {degrees:.0f} deg about the tool axis, more than the cell's "
        f"{limit:.0f} deg: a half turn less ({180 - degrees:.0f} deg) holds it along the same line"
    )
    assert report.verdict == "fail"
    wider = Cell(tolerances=Tolerances(wrist_twist_deg=degrees + 5.0))
    again = play_back(programs, wider, warp.steps[0].before, warp_goal(warp)).report  # type: ignore[arg-type]
    assert not [v for v in again.violations if v.kind == "wrist_twist"]
