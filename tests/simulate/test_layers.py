"""The playback's 3-D object model: layers rest on layers, friction holds what rests, and the
limitations it names."""

import numpy as np
import pytest

from tsreg_cli.simulate.limits import CLOTH_EDGE, crossings, limitations, unsupported
from tsreg_cli.simulate.rope import RopeParams, rest_lengths, rope_state, settle, step, supports

RADIUS = 0.005


def _straight(n: int = 41, length: float = 0.4) -> np.ndarray:
    x = np.linspace(0.0, length, n)
    return np.column_stack((x, np.zeros(n), np.full(n, RADIUS)))


def _params(nodes: np.ndarray, layers: bool) -> RopeParams:
    return RopeParams(rest_lengths(nodes), RADIUS, 0.0, layers=layers)


def _folded() -> np.ndarray:
    """A rope whose second half lies back over its first, one diameter up."""
    bottom = _straight(21, 0.2)
    top = bottom[::-1][1:].copy()
    top[:, 1] = 0.001
    top[:, 2] += 2 * RADIUS
    return np.vstack((bottom, top))


def test_a_layer_laid_on_another_stays_on_it() -> None:
    nodes = _folded()
    layered = settle(rope_state(nodes), _params(nodes, True), {}).array()
    np.testing.assert_allclose(layered[25:38, 2], 3 * RADIUS, atol=1e-9)
    flat = settle(rope_state(nodes), _params(nodes, False), {}).array()
    np.testing.assert_allclose(flat[:, 2], RADIUS, atol=1e-9)  # the flat model: through it


def test_supports_ignore_neighbours_along_the_object() -> None:
    nodes = _straight()
    np.testing.assert_array_equal(supports(rope_state(nodes), _params(nodes, True)), RADIUS)
    floors = supports(rope_state(_folded()), _params(_folded(), True))
    assert floors[30] == pytest.approx(3 * RADIUS)
    assert floors[10] == pytest.approx(RADIUS)  # the bottom layer rests on the table


def _lifted(nodes: np.ndarray, to: np.ndarray, layers: bool) -> np.ndarray:
    """The rope after node 0 is carried in 40 steps from where it lies to ``to`` (3,)."""
    state = rope_state(nodes)
    for k in range(1, 41):
        at = nodes[0] + k / 40 * (to - nodes[0])
        state = step(state, _params(nodes, layers), {0: (float(at[0]), float(at[1]), float(at[2]))})
    return state.array()


@pytest.mark.parametrize("height", [0.05, 0.12])
def test_friction_keeps_what_rests_when_a_corner_is_turned_up(height: float) -> None:
    """Node 0 carried up and inwards, as a folding arm carries a corner: the rope peels off the
    table up to where the hanging part reaches it; the rest stays where it lies."""
    nodes = _straight()
    to = np.array([0.1, 0.0, RADIUS + height])
    lifted = _lifted(nodes, to, True)
    np.testing.assert_allclose(lifted[0], to, atol=1e-12)
    far = nodes[:, 0] > 0.1 + height + 0.02
    np.testing.assert_allclose(lifted[far], nodes[far], atol=1e-12)  # not dragged at all
    hanging = lifted[~far & (nodes[:, 0] < 0.1)]
    assert hanging[:, 2].max() > 0.5 * height


def test_a_straight_rope_lifted_straight_up_slides_as_it_must() -> None:
    """No resting node is within reach of an end lifted straight up from a straight rope: the
    lifted length can only come from the rope sliding towards it, in either model."""
    nodes = _straight()
    to = np.array([0.0, 0.0, RADIUS + 0.05])
    for layers in (True, False):
        lifted = _lifted(nodes, to, layers)
        assert lifted[-1, 0] < nodes[-1, 0] - 0.005


def test_crossings_are_counted_in_the_table_plane() -> None:
    t = np.linspace(0.3, 2.0 * np.pi + 0.3, 200)
    eight = np.column_stack((np.sin(t), np.sin(t) * np.cos(t), np.zeros_like(t))) * 0.1
    assert crossings(eight[:-1]) == 1
    assert crossings(_straight()) == 0
    assert crossings(_folded()) == 0  # lying along itself is no crossing


def test_limitations_name_crossings_on_a_flat_goal_and_a_cloth_edge() -> None:
    t = np.linspace(0.3, 2.0 * np.pi + 0.3, 120)[:-1]
    eight = np.column_stack((np.sin(t), np.sin(t) * np.cos(t), np.full_like(t, RADIUS))) * 0.1
    eight[:, 2] = RADIUS
    found = limitations("rope", eight, eight, _params(eight, False))
    assert [text.split(":")[0] for text in found] == ["crossings"]
    assert limitations("cloth_edge", _straight(), _straight(), _params(_straight(), True)) == [
        CLOTH_EDGE
    ]


def test_a_target_resting_on_nothing_is_unsupported() -> None:
    nodes = _straight()
    over = nodes.copy()
    over[15:25, 2] = 0.1
    assert unsupported(over, _params(nodes, False)).tolist() == list(range(15, 25))
    assert unsupported(_folded(), _params(_folded(), False)).size == 0
