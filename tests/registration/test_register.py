"""Registration in tangent and Cartesian space: correspondences, wrap-around, kernel choice."""

import numpy as np
import pytest

from tsreg_cli.models import RegistrationParams
from tsreg_cli.registration import (
    aligned_turns,
    register_cartesian,
    register_tangent,
    soft_correspondence,
)
from tsreg_cli.studies.straightening import arc_rope
from tsreg_cli.tangent import integrate, to_tangent


def rotated(nodes: np.ndarray, degrees: float) -> np.ndarray:
    a = np.radians(degrees)
    r = np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1]])
    out: np.ndarray = nodes @ r.T
    return out


def test_correspondence_rows_sum_to_one_even_far_from_every_point() -> None:
    target = np.array([[0.0, 0.0], [1e6, 1e6]])
    moved = np.array([[0.0, 0.1], [0.2, 0.0], [5.0, 5.0]])
    c = soft_correspondence(target, moved, 1e-4).dense()
    np.testing.assert_allclose(c.sum(axis=1), 1.0)
    assert np.all(np.isfinite(c))
    # the far target goes to its nearest training point, not uniformly to all of them
    np.testing.assert_allclose(c[1], [0.0, 0.0, 1.0], atol=1e-12)


def test_ropes_either_side_of_180_degrees_register_as_the_same_direction() -> None:
    base = arc_rope(40.0)
    straight = to_tangent(rotated(base, 179.5)).angles
    other = to_tangent(rotated(base, 180.5)).angles
    assert abs(np.mean(straight) - np.mean(other)) > np.pi  # unwrapped 2 pi apart
    assert abs(np.mean(aligned_turns(other, straight)) - np.mean(straight)) < np.radians(2)

    outcome = register_tangent(rotated(base, 179.5), rotated(base, 180.5), RegistrationParams())
    assert outcome.sigma2 < 100.0
    assert np.all(np.abs(np.argmax(outcome.correspondence, axis=1) - np.arange(50)) <= 1)


@pytest.mark.parametrize(
    "params",
    [
        RegistrationParams(normalize=False),
        RegistrationParams(correspondence="annealed"),
    ],
    ids=["text", "annealed"],
)
def test_identical_states_correspond_node_to_node(params: RegistrationParams) -> None:
    rope = arc_rope(120.0)
    c = register_tangent(rope, rope, params).correspondence
    assert np.array_equal(np.argmax(c, axis=1), np.arange(50))


def test_authors_settings_slide_identical_states_by_at_most_a_node() -> None:
    # normalised, beta = 1 is about the rope's whole extent: EM shrinks the moving set at the
    # first, wide sigma2 and settles with stretches of it one node along (a local optimum the
    # reference CPD shares; tests/registration/test_pairs.py)
    rope = arc_rope(120.0)
    c = register_tangent(rope, rope, RegistrationParams()).correspondence
    slide = np.abs(np.argmax(c, axis=1) - np.arange(50))
    assert slide.max() == 1
    assert np.mean(np.max(c, axis=1)) > 0.95


def test_cartesian_correspondence_of_identical_states_slides_at_most_one_node() -> None:
    # Cartesian CPD of two identical curves may settle with the centroids slid along the curve
    # (a smooth, cheap displacement the coherence prior does not penalise): TSM-RPM inherits it.
    rope = arc_rope(120.0)
    c = register_tangent(rope, rope, RegistrationParams(correspondence="tsm-rpm")).correspondence
    assert np.max(np.abs(np.argmax(c, axis=1) - np.arange(50))) <= 1


def test_low_rank_kernel_matches_dense_on_a_cartesian_registration() -> None:
    train = arc_rope(150.0, n=60)
    test = integrate(
        np.linspace(0, np.radians(90), 60),
        np.full(59, 0.5 / 59),
        np.full(60, 0.005),
        0,
        np.array([0.3, -0.1]),
    )
    dense = register_cartesian(train, test, RegistrationParams(low_rank="dense"))
    low = register_cartesian(train, test, RegistrationParams(low_rank="low-rank"))
    np.testing.assert_allclose(low.transformed, dense.transformed, atol=2e-4)
    assert low.iterations == pytest.approx(dense.iterations, abs=3)
