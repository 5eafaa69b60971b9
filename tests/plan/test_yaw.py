"""The grasp yaw: R or R + 180 with half-turn symmetric jaws, whichever turns the wrist less."""

import numpy as np
import pytest

from tests.plan.samples import pick_place, rope_drag_warp
from tsreg_cli.fanuc.frames import base_to_world, tool_matrix
from tsreg_cli.fanuc.program import CartesianPos, Program
from tsreg_cli.kinematics.lrmate import from_fanuc
from tsreg_cli.kinematics.poses import matrix_wpr, wrap_deg
from tsreg_cli.kinematics.solver import forward
from tsreg_cli.models.cell import Cell, ToolShape
from tsreg_cli.models.warp import Warp
from tsreg_cli.plan.build import plan_programs
from tsreg_cli.plan.gate import gate

CELL = Cell()


def turn(angle: float) -> float:
    """``angle`` wrapped into (-180, 180], degrees."""
    return float(wrap_deg(np.array(angle)))


def home_yaw() -> float:
    home = from_fanuc(np.array(CELL.right.home_deg))
    pose = base_to_world(CELL.right, forward(home[None], tool_matrix(CELL))[0])
    return float(matrix_wpr(pose)[1][2])


def drag(yaw: float, turn: float = 0.0) -> Warp:
    """The rope drag with the jaws at ``yaw`` to grasp and ``yaw + turn`` from the place on."""
    warp = rope_drag_warp(0.64)
    frames = pick_place("right", (0.65, -0.20), (0.64, -0.20), yaw)
    frames = frames[:3] + [
        kf.model_copy(update={"wpr_deg": (180.0, 0.0, yaw + turn)}) for kf in frames[3:]
    ]
    step = warp.steps[0].model_copy(update={"keyframes": frames})
    return warp.model_copy(update={"steps": [step]})


def rs(program: Program) -> dict[str, float]:
    return {p.comment: p.wpr_deg[2] for p in program.positions if isinstance(p, CartesianPos)}


@pytest.mark.parametrize("away", [150.0, -130.0])
def test_a_grasp_yaw_that_would_turn_the_open_jaws_far_is_taken_a_half_turn_round(
    away: float,
) -> None:
    warp = drag(home_yaw() + away)
    written = rs(plan_programs(warp, CELL).programs["right"])
    wanted = home_yaw() + away
    assert turn(written["approach"] - wanted - 180.0) == pytest.approx(0.0, abs=1e-3)
    report = gate(warp, CELL, force=False).report
    assert report.verdict == "pass"
    assert report.max_wrist_twist_deg == pytest.approx(180.0 - abs(away), abs=0.5)


def test_a_grasp_yaw_near_home_is_kept() -> None:
    warp = drag(home_yaw() + 30.0)
    written = rs(plan_programs(warp, CELL).programs["right"])
    assert turn(written["approach"] - home_yaw() - 30.0) == pytest.approx(0.0, abs=1e-3)


@pytest.mark.parametrize(("asked", "held"), [(60.0, 60.0), (100.0, -80.0), (-135.0, 45.0)])
def test_the_held_turn_is_the_warps_up_to_a_half_turn_whatever_the_grasp_yaw(
    asked: float, held: float
) -> None:
    warp = drag(home_yaw() + 150.0, turn=asked)
    written = rs(plan_programs(warp, CELL).programs["right"])
    assert turn(written["place"] - written["grasp"]) == pytest.approx(held, abs=1e-3)
    assert written["retreat"] == written["release"] == written["place"]


def test_jaws_that_are_not_symmetric_keep_the_warps_yaw_and_the_twist_is_refused() -> None:
    cell = Cell(tool_shape=ToolShape(symmetric=False))
    warp = drag(home_yaw() + 150.0)
    written = rs(plan_programs(warp, cell).programs["right"])
    assert turn(written["approach"] - home_yaw() - 150.0) == pytest.approx(0.0, abs=1e-3)
    problems = gate(warp, cell, force=False).problems
    assert any("turns the open jaws 150 deg about the tool axis" in p for p in problems)
