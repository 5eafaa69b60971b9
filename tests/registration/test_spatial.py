"""The 3-D tangent space in registration and warp: flat pairs as before, lifted shapes kept."""

import numpy as np
import pytest

from tsreg_cli.models import Demonstration, KeyFrame, NodeSet, RegistrationParams, Step
from tsreg_cli.polyline import arc_length
from tsreg_cli.registration import register_tangent, tangent_pair
from tsreg_cli.registration.spatial import spatial_pair, uses_height
from tsreg_cli.studies.straightening import arc_rope
from tsreg_cli.warp import warp_demonstration


def test_a_flat_pair_registers_exactly_as_in_the_planar_space() -> None:
    train, test = arc_rope(-40.0, 0.5, 40), arc_rope(25.0, 0.6, 47)
    auto = register_tangent(train, test, RegistrationParams())
    planar = register_tangent(train, test, RegistrationParams(tangent="planar"))
    assert not uses_height(RegistrationParams(), train, test)
    np.testing.assert_array_equal(auto.correspondence, planar.correspondence)
    assert auto.transformed.shape == (40, 2)


def test_the_spatial_sets_of_a_flat_pair_are_the_planar_ones_with_zero_pitch() -> None:
    train, test = arc_rope(-40.0, 0.5, 30), arc_rope(25.0, 0.6, 33)
    params = RegistrationParams()
    planar = tangent_pair(train, test, params.scaling)
    spatial = spatial_pair(train, test, params.scaling)
    for p, s in zip(planar, spatial, strict=True):
        np.testing.assert_allclose(s[:, :2], p, atol=1e-12)
        np.testing.assert_array_equal(s[:, 2], 0.0)


def _lift(nodes: np.ndarray, height: float, start: int) -> np.ndarray:
    """The rope with nodes from ``start`` on raised along a ramp, same 3-D segment lengths."""
    out = nodes.copy()
    d = np.diff(nodes, axis=0)
    n = len(nodes)
    pitch = np.zeros(n - 1)
    pitch[start:] = np.arcsin(min(height / arc_length(nodes[start:]), 1.0))
    for i in range(n - 1):
        length = np.linalg.norm(d[i])
        heading = d[i, :2] / np.linalg.norm(d[i, :2])
        out[i + 1, :2] = out[i, :2] + length * np.cos(pitch[i]) * heading
        out[i + 1, 2] = out[i, 2] + length * np.sin(pitch[i])
    return out


def _step(before: np.ndarray, after: np.ndarray) -> Step:
    end = after[-1]
    frames = [
        KeyFrame(arm="right", label=label, position=tuple(p), wpr_deg=(180.0, 0.0, 0.0), gripper=g)
        for label, p, g in (
            ("approach", before[-1] + (0, 0, 0.08), "open"),
            ("grasp", before[-1], "closed"),
            ("place", end, "closed"),
            ("release", end, "open"),
        )
    ]
    return Step(before=_state(before), after=_state(after), keyframes=frames)


def _state(nodes: np.ndarray) -> NodeSet:
    return NodeSet(nodes=[(float(x), float(y), float(z)) for x, y, z in nodes], pinned=[0])


@pytest.mark.parametrize("n_test", [40, 57])
def test_a_lifted_end_is_warped_lifted_at_the_test_length(n_test: int) -> None:
    train_before = arc_rope(0.0, 0.5, 40)
    train_after = _lift(train_before, 0.12, 25)
    test = arc_rope(30.0, 0.62, n_test)
    demo = Demonstration(steps=[_step(train_before, train_after)])
    start = _state(test)
    params = RegistrationParams()
    spatial = warp_demonstration(demo, start, "tangent", params=params)[0].steps[0]
    planar = warp_demonstration(
        demo, start, "tangent", params=RegistrationParams(tangent="planar")
    )[0].steps[0]
    target = np.array(spatial.target.nodes)
    flat = np.array(planar.target.nodes)
    assert arc_length(target) == pytest.approx(arc_length(test), rel=1e-9)
    assert arc_length(flat) == pytest.approx(arc_length(test), rel=1e-9)
    # the planar target keeps the test's heights; the spatial one rises as the training did
    assert np.ptp(flat[:, 2]) == pytest.approx(0.0, abs=1e-12)
    assert target[-1, 2] == pytest.approx(0.12 * 0.62 / 0.5, rel=0.1)
    place = next(k for k in spatial.keyframes if k.label == "place")
    assert place.position[2] == pytest.approx(target[spatial.grasp_nodes["right"], 2], abs=1e-9)
