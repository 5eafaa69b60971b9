"""Warping onto pairs the samples never show (tests/registration/pairs.py), in both spaces: the
tangent target keeps the test rope's length, the grasp lands on the node that truly corresponds,
a reversed test is found and said, and a Cartesian warp of another node count is planned."""

from pathlib import Path

import numpy as np
import pytest

from tests.registration.pairs import Pair, pairs, s_rope
from tsreg_cli.models import Demonstration, NodeSet, RegistrationParams, Step
from tsreg_cli.models.cell import Cell
from tsreg_cli.models.registration import Space
from tsreg_cli.plan.gate import gate
from tsreg_cli.polyline import arc_length
from tsreg_cli.studies.straightening import straightening_keyframes
from tsreg_cli.warp import warp_demonstration, warp_summary

PAIRS = pairs()
IDS = [p.name for p in PAIRS]


def _state(nodes: np.ndarray, pinned: list[int]) -> NodeSet:
    return NodeSet(nodes=[tuple(map(float, p)) for p in nodes], pinned=pinned)


def demonstration(train: np.ndarray) -> Demonstration:
    """The training rope pinned at node 0; the right arm pulls its free end out straight."""
    after = s_rope(train.shape[0], 0.0)
    return Demonstration(
        steps=[
            Step(
                before=_state(train, [0]),
                after=_state(after, [0]),
                keyframes=straightening_keyframes(train, after),
            )
        ]
    )


def _test_state(pair: Pair) -> NodeSet:
    return _state(pair.test, [pair.test.shape[0] - 1 if pair.reversed else 0])


@pytest.mark.parametrize("space", ["tangent", "cartesian"])
@pytest.mark.parametrize("pair", PAIRS, ids=IDS)
def test_warp_of_an_unlike_pair(pair: Pair, space: Space) -> None:
    warp, _ = warp_demonstration(
        demonstration(pair.train), _test_state(pair), space, params=RegistrationParams()
    )
    step = warp.steps[0]
    n = pair.test.shape[0]
    free_end = 0 if pair.reversed else n - 1
    assert step.reversed == pair.reversed
    assert abs(step.grasp_nodes["right"] - free_end) <= 1
    assert len(step.target.nodes) == n  # the test's node count in both spaces
    target = np.asarray(step.target.nodes)
    if space == "tangent":
        assert arc_length(target) == pytest.approx(arc_length(pair.test), rel=0.005)
        pin = step.before.pinned[0]
        np.testing.assert_allclose(target[pin], pair.test[pin], atol=1e-12)
    # the plan and its playback accept the warp whatever the node counts
    report = gate(warp, Cell(), force=True).report
    assert report.object_length == pytest.approx(arc_length(pair.test), rel=1e-9)


def test_a_reversed_test_is_said_on_the_summary_lines() -> None:
    pair = next(p for p in PAIRS if p.reversed)
    warp, _ = warp_demonstration(
        demonstration(pair.train), _test_state(pair), "tangent", params=RegistrationParams()
    )
    lines = warp_summary(warp)
    assert "test node order REVERSED" in lines[1]
    assert "direction mismatch" in lines[1]


def test_without_detection_a_reversed_test_is_grasped_at_its_pinned_end() -> None:
    pair = next(p for p in PAIRS if p.reversed)
    params = RegistrationParams(orientation="given")
    warp, _ = warp_demonstration(demonstration(pair.train), _test_state(pair), "tangent",
                                 params=params)  # fmt: skip
    step = warp.steps[0]
    assert not step.reversed
    assert step.grasp_nodes["right"] >= pair.test.shape[0] - 3  # the pinned end: wrong
    assert step.grasp_nodes["right"] not in step.before.pinned  # but never the pin itself


@pytest.mark.parametrize("space", ["tangent", "cartesian"])
def test_a_registration_file_of_a_reversed_test_warps_as_registering_again(space: Space) -> None:
    from tsreg_cli.registration import from_model, register_pair, to_model

    pair = next(p for p in PAIRS if p.reversed)
    params = RegistrationParams()
    demo, test = demonstration(pair.train), _test_state(pair)
    fresh, _ = warp_demonstration(demo, test, space, params=params)
    registered = register_pair(space, pair.train, pair.test, params)
    assert registered.reversed
    reused = from_model(to_model(registered.outcome, params))
    again, _ = warp_demonstration(demo, test, space, params=params, registration=reused)
    assert again.steps[0].reversed
    assert again.steps[0].grasp_nodes == fresh.steps[0].grasp_nodes
    np.testing.assert_allclose(
        np.asarray(again.steps[0].target.nodes), np.asarray(fresh.steps[0].target.nodes), atol=1e-9
    )


def test_plan_writes_a_cartesian_warp_onto_another_node_count(tmp_path: Path) -> None:
    from typer.testing import CliRunner

    from tsreg_cli.cli import app
    from tsreg_cli.fileio import load_model, save_model
    from tsreg_cli.models.report import PlanManifest

    pair = PAIRS[0]  # 80 test nodes onto 50 training nodes
    warp, _ = warp_demonstration(
        demonstration(pair.train), _test_state(pair), "cartesian", params=RegistrationParams()
    )
    save_model(tmp_path / "w.json", warp)
    result = CliRunner().invoke(
        app, ["plan", str(tmp_path / "w.json"), "--force", "--out", str(tmp_path / "plan")]
    )
    assert result.exit_code == 0, result.stderr
    manifest = load_model(tmp_path / "plan" / "manifest.json", PlanManifest)
    assert [len(t.nodes) for t in manifest.targets] == [80]
