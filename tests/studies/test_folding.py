"""Cloth folding end to end on every shipped test cloth, and the rope draped over a box.

The demonstration and the test states are the scenes' ground truth (what a perfect extraction
gives; `make fold` extracts the test cloths from their recordings). The 3-D tangent space must
fold every test cloth: length kept, the top layer on the bottom one, the final shape within the
cell's tolerance (on the smaller cloth the arms' collision meshes then come closer than the cell's
clearance, which fails that plan; on the turned one only their capsules do); the Cartesian warp's
failures are measured.
"""

import numpy as np
import pytest

from tsreg_cli.models import RegistrationParams
from tsreg_cli.models.cell import Cell
from tsreg_cli.models.nodes import Demonstration, NodeSet
from tsreg_cli.models.report import PlaybackReport
from tsreg_cli.models.warp import Warp
from tsreg_cli.plan.folder import plan_goal
from tsreg_cli.plan.gate import gate
from tsreg_cli.polyline import arc_length
from tsreg_cli.sample.catalog import perfect_extraction
from tsreg_cli.sample.folding import FOLD_CLOTHS, fold
from tsreg_cli.simulate.playback import play_back
from tsreg_cli.studies.drape import BOX_HEIGHT, rope_drape
from tsreg_cli.tangent.spatial import LAYER_LENGTH, layered_length

TESTS = sorted(name for name in FOLD_CLOTHS if name != "train")
CLOSE_FOLDS = ("test_small",)
"""Test cloths whose fold brings the two forearms' collision meshes within the cell's arm
clearance (the turned cloth's brings their capsules within it, not the meshes)."""


@pytest.fixture(scope="module")
def demonstration() -> Demonstration:
    demo, _ = perfect_extraction(fold("train"))
    assert demo is not None
    return demo


def _run(
    demo: Demonstration, test: NodeSet, space: str, params: RegistrationParams
) -> tuple[Warp, PlaybackReport]:
    from tsreg_cli.warp import warp_demonstration

    warp, _ = warp_demonstration(demo, test, space, params=params)  # type: ignore[arg-type]
    plan = gate(warp, Cell(), force=True)
    return warp, play_back(plan.programs, Cell(), test, plan_goal(plan.manifest)).report


def test_the_demonstration_folds_the_edge_onto_itself(demonstration: Demonstration) -> None:
    (step,) = demonstration.steps
    before, after = np.array(step.before.nodes), np.array(step.after.nodes)
    # resampling the sharp crease at 50 nodes cuts its corner: 0.4 mm of 0.36 m
    assert arc_length(after) == pytest.approx(arc_length(before), rel=2e-3)
    assert layered_length(before) == 0.0
    assert layered_length(after) > 0.07  # the 8 cm flap lies on the bottom layer
    assert {k.arm for k in step.keyframes} == {"left", "right"}
    held = [k for k in step.keyframes if k.arm == "right"]
    np.testing.assert_allclose(held[1].position, held[3].position)  # the right arm holds still


@pytest.mark.parametrize("name", TESTS)
def test_tangent_space_folds_every_test_cloth(demonstration: Demonstration, name: str) -> None:
    _, (test,) = perfect_extraction(fold(name))
    warp, report = _run(demonstration, test, "tangent", RegistrationParams(prealign=True))
    target = np.array(warp.steps[0].target.nodes)
    assert arc_length(target) == pytest.approx(arc_length(np.array(test.nodes)), rel=1e-9)
    if name in CLOSE_FOLDS:
        # the folding arm's forearm passes over the holding arm's: their collision meshes come
        # closer than the cell's 50 mm, and the plan, written despite it, fails by that alone
        assert report.verdict == "fail"
        assert {v.kind for v in report.violations} == {"collision", "forced"}
    else:
        assert report.verdict == "pass", [v.message for v in report.violations]
    assert report.arm_clearance is not None
    close = report.arm_clearance.distance < Cell().clearances.arms
    assert close == (name in CLOSE_FOLDS), report.arm_clearance
    assert report.target_layered_length > LAYER_LENGTH
    assert report.final_layered_length > LAYER_LENGTH  # layer on layer in the playback too
    assert report.final_mean_distance < Cell().tolerances.final_shape
    assert abs(report.final_length_change) < 0.01
    # the corner the right arm holds stays put
    held = warp.steps[0].grasp_nodes["right"]
    moved = np.linalg.norm(np.array(report.final.nodes[held]) - np.array(test.nodes[held]))
    assert moved < 0.005


@pytest.mark.parametrize("name", TESTS)
def test_the_planar_and_cartesian_warps_lose_the_layers_or_the_length(
    demonstration: Demonstration, name: str
) -> None:
    _, (test,) = perfect_extraction(fold(name))
    planar, _ = _run(
        demonstration, test, "tangent", RegistrationParams(prealign=True, tangent="planar")
    )
    flat = np.array(planar.steps[0].target.nodes)
    assert np.ptp(flat[:, 2]) == pytest.approx(0.0, abs=1e-9)  # the test's heights, no layer
    assert layered_length(flat) == 0.0
    _, report = _run(demonstration, test, "cartesian", RegistrationParams())
    assert report.verdict == "fail"
    assert report.target_length_change < -0.03  # f shortens the edge by 4-6 %
    assert "stretch" in {v.kind for v in report.violations}


def test_a_rope_draped_over_a_box_keeps_its_height_and_says_what_the_playback_lacks() -> None:
    from tsreg_cli.warp import warp_demonstration

    case = rope_drape()
    after = np.array(case.demonstration.steps[0].after.nodes)
    reach = float(np.linalg.norm(after[-1, :2] - after[0, :2]))
    flat, _ = warp_demonstration(
        case.demonstration, case.test, "tangent", params=RegistrationParams(tangent="planar")
    )
    planar = np.array(flat.steps[0].target.nodes)
    assert np.linalg.norm(planar[-1, :2] - planar[0, :2]) == pytest.approx(0.55, abs=0.005)
    warp, report = _run(case.demonstration, case.test, "tangent", RegistrationParams())
    target = np.array(warp.steps[0].target.nodes)
    assert arc_length(target) == pytest.approx(0.55, rel=1e-9)
    assert np.linalg.norm(target[-1, :2] - target[0, :2]) == pytest.approx(reach, abs=0.02)
    assert target[:, 2].max() > BOX_HEIGHT
    # no obstacle in the playback: it names the limitation and does not pass
    assert report.verdict == "fail"
    assert "unmodelled" in {v.kind for v in report.violations}
    assert any(text.startswith("obstacles:") for text in report.limitations)
