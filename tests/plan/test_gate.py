"""The safety gate and the paper's rope straightening: tangent passes, Cartesian over-stretches."""

import pytest

from tests.plan.samples import cloth_edge_warp, pick_place, rope_drag_warp
from tsreg_cli.models.cell import Cell, Workspace
from tsreg_cli.models.registration import RegistrationParams
from tsreg_cli.plan.gate import GatedPlan, gate, keyframe_stretch
from tsreg_cli.studies.straightening import rope_straightening
from tsreg_cli.warp import warp_demonstration


@pytest.fixture(scope="module")
def straightening() -> dict[str, GatedPlan]:
    case = rope_straightening()
    return {
        space: gate(
            warp_demonstration(case.demonstration, case.test, space, params=RegistrationParams())[
                0
            ],
            Cell(),
            force=False,
        )
        for space in ("tangent", "cartesian")
    }


def test_tangent_straightening_passes_within_one_percent(
    straightening: dict[str, GatedPlan],
) -> None:
    result = straightening["tangent"]
    assert result.problems == []
    assert result.report.verdict == "pass"
    assert result.report.max_stretch <= 0.01
    assert abs(result.report.target_length_change) < 1e-9
    assert result.report.final_mean_distance < 0.005


def test_cartesian_straightening_fails_with_the_stretch_reported(
    straightening: dict[str, GatedPlan],
) -> None:
    result = straightening["cartesian"]
    stretch = [p for p in result.problems if "stretch" in p]
    assert stretch, result.problems
    demanded = float(stretch[0].split("demand ")[1].split("%")[0]) / 100.0
    assert demanded > 0.10  # the paper's over-stretch: the warped place point is beyond the rope
    assert result.report.target_length_change > 0.10


def test_over_stretch_of_a_reachable_plan_is_found_by_playback() -> None:
    result = gate(rope_drag_warp(0.70), Cell(), force=False)
    assert result.report.max_stretch == pytest.approx(0.05 / 0.30, rel=1e-3)
    assert result.report.max_stretch_at is not None
    violation = next(v for v in result.report.violations if v.kind == "stretch")
    assert violation.arm == "right"
    program = result.files["TSREG_R.LS"]
    line = next(ln for ln in program.splitlines() if ln.strip().startswith(f"{violation.line}:"))
    assert "place" in line or "release" in line
    assert any("16.67% stretch" in p for p in result.problems)


def test_a_pull_within_the_rope_length_passes() -> None:
    result = gate(rope_drag_warp(0.64), Cell(), force=False)
    assert result.problems == []
    assert result.report.max_stretch < 0.01


def test_keyframe_stretch_of_a_rope_pulled_too_far() -> None:
    (found,) = keyframe_stretch(rope_drag_warp(0.71))
    assert found.label == "place"
    assert found.stretch == pytest.approx(0.06 / 0.30, rel=1e-6)


def test_target_below_the_table_is_refused() -> None:
    warp = rope_drag_warp(0.62)
    frames = list(warp.steps[0].keyframes)
    frames[3] = frames[3].model_copy(update={"position": (0.62, -0.20, -0.010)})
    bad = warp.model_copy(
        update={"steps": [warp.steps[0].model_copy(update={"keyframes": frames})]}
    )
    problems = gate(bad, Cell(), force=False).problems
    assert any("step 1 place: TCP at z = -10.0 mm is below the table" in p for p in problems)


def test_target_outside_the_workspace_box_is_refused() -> None:
    cell = Cell(workspace=Workspace(lower=(0.0, -0.8, 0.0), upper=(0.60, 0.8, 0.65)))
    problems = gate(rope_drag_warp(0.62), cell, force=False).problems
    assert any("outside the workspace box" in p and "grasp" in p for p in problems)


def test_out_of_reach_target_is_refused() -> None:
    warp = rope_drag_warp(0.62)
    step = warp.steps[0]
    frames = pick_place("right", (0.65, -0.20), (0.62, 0.60))
    bad = warp.model_copy(update={"steps": [step.model_copy(update={"keyframes": frames})]})
    problems = gate(bad, Cell(), force=False).problems
    assert any("right arm, step 1 place" in p and "out of reach" in p for p in problems)


def test_cloth_edges_pulled_too_wide_or_too_narrow_fail() -> None:
    wide = gate(cloth_edge_warp(0.50), Cell(), force=False)
    narrow = gate(cloth_edge_warp(0.40), Cell(), force=False)
    exact = gate(cloth_edge_warp(0.4594), Cell(), force=False)
    assert wide.report.max_stretch > 0.05
    assert any(v.kind == "stretch" for v in wide.report.violations)
    assert narrow.report.max_compression > 0.10
    assert any(v.kind == "compression" for v in narrow.report.violations)
    assert exact.problems == []
    assert exact.report.max_stretch < 0.01
    assert exact.report.max_compression < 0.01
    assert exact.report.final_mean_distance < 0.002
    assert {g.node for g in exact.report.grasps} == {0, 23}


def test_an_arm_that_never_closes_is_a_problem() -> None:
    from tsreg_cli.models import Cell, RegistrationParams
    from tsreg_cli.plan.gate import gate
    from tsreg_cli.studies.straightening import rope_straightening
    from tsreg_cli.warp import warp_demonstration

    case = rope_straightening()
    warp, _ = warp_demonstration(
        case.demonstration, case.test, "tangent", params=RegistrationParams()
    )
    step = warp.steps[0]
    opened = [k.model_copy(update={"gripper": "open"}) for k in step.keyframes]
    broken = warp.model_copy(update={"steps": [step.model_copy(update={"keyframes": opened})]})
    problems = gate(broken, Cell(), force=False).problems
    assert "step 1: the right arm's key frames never close its gripper" in problems


def test_a_plan_whose_arms_come_too_close_is_refused() -> None:
    from tsreg_cli.models.cell import Clearances

    # both corners placed 16 cm apart: the forearms' envelopes come within 26 mm (at 12 cm, the
    # envelopes, which enclose the castings, overlap)
    narrow = cloth_edge_warp(0.16)
    result = gate(narrow, Cell(), force=False)
    close = [p for p in result.problems if "apart, the cell's clearance is 50 mm" in p]
    assert {p.split(" arm ")[0] for p in close} == {"left", "right"}
    assert result.report.arm_clearance is not None
    assert result.report.arm_clearance.distance < 0.05
    allowed = gate(narrow, Cell(clearances=Clearances(arms=0.005)), force=False)
    assert not [p for p in allowed.problems if "apart" in p]


def test_the_default_table_clearance_refuses_fingertips_on_the_table() -> None:
    warp = rope_drag_warp(0.62)
    frames = list(warp.steps[0].keyframes)
    frames[1] = frames[1].model_copy(update={"position": (0.65, -0.20, 0.001)})  # 1 mm up
    bad = warp.model_copy(
        update={"steps": [warp.steps[0].model_copy(update={"keyframes": frames})]}
    )
    problems = gate(bad, Cell(), force=False).problems
    assert any(
        "step 1 grasp: TCP at z = 1.0 mm is below the table's clearance (2.0 mm)" in p
        for p in problems
    )
