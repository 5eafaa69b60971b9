"""Pinned nodes in the warp: they fix the test's node order when both states mark one, and a
gripper never takes one.

The test rope is unlike the samples': 41 nodes, 0.44 m, curled 345 deg back on itself from a pin
at (0.42, 0.05) heading 35 deg. Numbered from its pinned end, its nodes point more nearly the
training's way read from the free end (direction mismatch 96 deg against 115 deg), so the
registration alone turns it round and the warp would grasp the pin.
"""

from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from tsreg_cli.arrays import FloatArray, nodes_array
from tsreg_cli.cli import app
from tsreg_cli.errors import WarpError
from tsreg_cli.fileio import load_model, save_model
from tsreg_cli.models import Demonstration, NodeSet, RegistrationParams
from tsreg_cli.models.warp import Warp
from tsreg_cli.registration import Pins, from_model, pinned_order, register_pair, to_model
from tsreg_cli.studies.straightening import rope_straightening
from tsreg_cli.tangent.curve import integrate
from tsreg_cli.warp import steps, warp_demonstration, warp_summary
from tsreg_cli.warp.reach import step_figures

N = 41
LENGTH = 0.44


def curled(n: int = N, turn_deg: float = 345.0, heading_deg: float = 35.0) -> FloatArray:
    """(n, 3) metres: a rope turning uniformly by ``turn_deg`` from (0.42, 0.05)."""
    angles = np.radians(heading_deg + turn_deg * np.linspace(0.0, 1.0, n))
    lengths = np.full(n - 1, LENGTH / (n - 1))
    return integrate(angles, lengths, np.full(n, 0.005), 0, np.array([0.42, 0.05]))


def state(nodes: FloatArray, pinned: list[int]) -> NodeSet:
    return NodeSet(nodes=[tuple(map(float, p)) for p in nodes], pinned=pinned)


def demonstration() -> Demonstration:
    """The built-in straightening: a U-curled rope pinned at node 0, its free end pulled out."""
    return rope_straightening().demonstration


def test_the_registration_alone_turns_the_curled_rope_round() -> None:
    demo = demonstration()
    train = nodes_array(demo.steps[0].before)
    pair = register_pair("tangent", train, curled(), RegistrationParams())
    assert pair.reversed and not pair.by_pins
    assert pair.other_mismatch_deg is not None and pair.mismatch_deg < pair.other_mismatch_deg


@pytest.mark.parametrize("numbered_from_pin", [True, False])
def test_the_pins_fix_the_order_and_the_free_end_is_grasped(numbered_from_pin: bool) -> None:
    nodes = curled() if numbered_from_pin else curled()[::-1].copy()
    pin = 0 if numbered_from_pin else N - 1
    warp, _ = warp_demonstration(
        demonstration(), state(nodes, [pin]), "tangent", params=RegistrationParams()
    )
    step = warp.steps[0]
    assert step.reversed is not numbered_from_pin
    free_end = N - 1 - pin
    assert abs(step.grasp_nodes["right"] - free_end) <= 1
    (reach,) = step_figures(step).reaches
    assert reach.pinned_node == pin
    assert 0.9 < reach.tether_ratio <= 1.0 + 1e-9  # pulled out straight, not stretched
    target = np.asarray(step.target.nodes)
    np.testing.assert_allclose(target[pin], nodes[pin], atol=1e-12)  # the pin stays
    lines = warp_summary(warp)
    assert "OVER-STRETCH" not in "\n".join(lines)
    assert "reachable" in lines[2]


def test_a_registration_file_against_the_pins_is_refused() -> None:
    demo = demonstration()
    train = nodes_array(demo.steps[0].before)
    params = RegistrationParams()
    unpinned = register_pair("tangent", train, curled(), params)  # turned round, as above
    reused = from_model(to_model(unpinned.outcome, params))
    with pytest.raises(WarpError, match=r"^step 1: the registration takes test node 0 to the "):
        warp_demonstration(demo, state(curled(), [0]), "tangent", params=params,
                           registration=reused)  # fmt: skip
    pinned = register_pair("tangent", train, curled(), params, pins=Pins([0], [0]))
    assert pinned.by_pins and not pinned.reversed
    again = from_model(to_model(pinned.outcome, params))
    warp, _ = warp_demonstration(demo, state(curled(), [0]), "tangent", params=params,
                                 registration=again)  # fmt: skip
    assert not warp.steps[0].reversed


def test_pinned_order_reads_the_pins_along_the_object() -> None:
    line = np.column_stack([np.linspace(0.0, 0.3, 13), np.zeros(13), np.zeros(13)])
    other = np.column_stack([np.zeros(29), np.linspace(0.0, 0.5, 29), np.zeros(29)])
    assert pinned_order(line, other, Pins([0], [0])) is False
    assert pinned_order(line, other, Pins([0], [28])) is True
    assert pinned_order(line, other, Pins([12], [3])) is True  # near opposite ends
    assert pinned_order(line, other, Pins([0, 12], [0, 28])) is None  # both ends: either way
    assert pinned_order(line, other, Pins([6], [14])) is None  # the middle tells nothing
    assert pinned_order(line, other, Pins([], [0])) is None
    assert pinned_order(line, other, Pins([0], [])) is None


def test_orientation_given_takes_the_order_and_still_never_grasps_the_pin() -> None:
    nodes = curled()[::-1].copy()  # numbered from the free end, pinned at its last node
    params = RegistrationParams(orientation="given")
    warp, _ = warp_demonstration(demonstration(), state(nodes, [N - 1]), "tangent", params=params)
    step = warp.steps[0]
    assert not step.reversed
    assert step.grasp_nodes["right"] != N - 1


def test_a_grasp_node_is_the_most_corresponding_node_not_pinned() -> None:
    c = np.array([[0.1, 0.7], [0.6, 0.2], [0.3, 0.1], [0.0, 0.0]])
    assert steps.test_grasp_node(c, 1) == 0
    assert steps.test_grasp_node(c, 1, [0]) == 1
    assert steps.test_grasp_node(c, 0, [1]) == 2
    with pytest.raises(WarpError, match=r"no test node that is not pinned \(pinned: \[0, 1, 2\]\)"):
        steps.test_grasp_node(c, 1, [2, 0, 1])
    nodes = np.column_stack([np.arange(5.0), np.zeros(5), np.zeros(5)])
    assert steps.nearest_node(nodes, np.array([0.1, 0.0, 0.0])) == 0
    assert steps.nearest_node(nodes, np.array([0.1, 0.0, 0.0]), [0]) == 1
    with pytest.raises(WarpError, match="every one of the 5 nodes is pinned"):
        steps.nearest_node(nodes, np.zeros(3), range(5))


def test_warp_and_register_say_the_pins_fixed_the_order(tmp_path: Path) -> None:
    demo = demonstration()
    save_model(tmp_path / "demo.json", demo)
    save_model(tmp_path / "test.json", state(curled(), [0]))
    save_model(tmp_path / "train.json", demo.steps[0].before)
    runner = CliRunner()
    warped = runner.invoke(
        app,
        ["warp", str(tmp_path / "demo.json"), str(tmp_path / "test.json"),
         "--out", str(tmp_path / "w.json")],
    )  # fmt: skip
    assert warped.exit_code == 0, warped.stderr
    assert "test node order as given" in warped.stderr
    assert "reachable" in warped.stderr and "OVER-STRETCH" not in warped.stderr
    step = load_model(tmp_path / "w.json", Warp).steps[0]
    assert step.grasp_nodes["right"] not in step.before.pinned
    registered = runner.invoke(
        app,
        ["register", str(tmp_path / "train.json"), str(tmp_path / "test.json"),
         "--out", str(tmp_path / "r.json")],
    )  # fmt: skip
    assert registered.exit_code == 0, registered.stderr
    assert "test node order as given: direction mismatch" in registered.stderr
    assert "(fixed by the pinned nodes)" in registered.stderr
