import numpy as np
import pycpd
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from tests.cpd.shapes import (
    blob,
    exponent_rtol,
    mean_error,
    naive_posterior,
    outliers,
    rotation,
    rotation_2d,
    shuffled,
)
from tsreg_cli.cpd import EmOptions, register_rigid
from tsreg_cli.cpd.frame import working_frame


@pytest.mark.parametrize("D", [2, 3])
def test_recovers_rotation_translation_scale_of_a_shuffled_noisy_target(D: int) -> None:
    rng = np.random.default_rng(10 + D)
    Y = blob(150, D, rng)
    R = rotation(D, rng)
    t = rng.uniform(-1.0, 1.0, D)
    truth = 1.4 * Y @ R.T + t
    X = shuffled(truth + 0.01 * rng.standard_normal(truth.shape), rng)
    result = register_rigid(X, Y)
    assert result.converged
    np.testing.assert_allclose(result.transform.rotation, R, atol=2e-3)
    np.testing.assert_allclose(result.transform.translation, t, atol=5e-3)
    assert result.transform.scale == pytest.approx(1.4, abs=2e-3)
    assert mean_error(result.transformed, truth) < 0.01
    assert np.linalg.det(result.transform.rotation) == pytest.approx(1.0)


def test_recovers_the_transform_despite_outliers_with_w() -> None:
    rng = np.random.default_rng(3)
    Y = blob(120, 2, rng)
    R = rotation_2d(0.7)
    truth = 0.8 * Y @ R.T + np.array([0.5, -0.3])
    noisy = truth + 0.01 * rng.standard_normal(truth.shape)
    X = shuffled(np.vstack([noisy, outliers(60, truth, rng)]), rng)
    plain = register_rigid(X, Y)
    robust = register_rigid(X, Y, options=EmOptions(w=0.3))
    np.testing.assert_allclose(robust.transform.rotation, R, atol=5e-3)
    assert robust.transform.scale == pytest.approx(0.8, abs=5e-3)
    assert mean_error(robust.transformed, truth) < 0.01
    # the uniform component is what makes the fit robust: without it the outliers inflate it
    assert mean_error(plain.transformed, truth) > 3.0 * mean_error(robust.transformed, truth)


def test_scale_false_keeps_unit_scale() -> None:
    rng = np.random.default_rng(4)
    Y = blob(100, 3, rng)
    R = rotation(3, rng)
    truth = Y @ R.T + 0.2
    result = register_rigid(shuffled(truth, rng), Y, options=EmOptions(), scale=False)
    assert result.transform.scale == 1.0
    np.testing.assert_allclose(result.transform.rotation, R, atol=1e-4)


def test_matches_pycpd_for_the_same_number_of_iterations() -> None:
    rng = np.random.default_rng(5)
    Y = blob(80, 3, rng)
    X = shuffled(1.2 * Y @ rotation(3, rng).T + 0.3 + 0.05 * rng.standard_normal(Y.shape), rng)
    X = np.vstack([X, outliers(10, X, rng)])
    iterations = 25
    ours = register_rigid(X, Y, options=EmOptions(w=0.1, max_iter=iterations, tol=0.0))
    reg = pycpd.RigidRegistration(X=X, Y=Y, w=0.1, max_iterations=iterations, tolerance=0.0)
    moved, (s, R_pycpd, _) = reg.register()
    assert ours.iterations == reg.iteration == iterations
    np.testing.assert_allclose(ours.transformed, moved, atol=1e-10)
    assert ours.transform.scale == pytest.approx(s, rel=1e-10)
    np.testing.assert_allclose(ours.transform.rotation, R_pycpd.T, atol=1e-10)  # pycpd: Y @ R
    assert ours.sigma2 == pytest.approx(reg.sigma2, rel=1e-9)


@settings(max_examples=25, deadline=None, derandomize=True)
@given(
    seed=st.integers(0, 10_000),
    D=st.integers(1, 4),
    M=st.integers(5, 40),
    N=st.integers(5, 40),
    w=st.sampled_from([0.0, 0.05, 0.4]),
    normalize=st.booleans(),
)
def test_em_never_increases_the_objective_and_posterior_is_that_of_the_result(
    *, seed: int, D: int, M: int, N: int, w: float, normalize: bool
) -> None:
    rng = np.random.default_rng(seed)
    X = rng.standard_normal((N, D)) * rng.uniform(0.1, 10.0)
    Y = rng.standard_normal((M, D)) + rng.uniform(-2.0, 2.0, D)
    options = EmOptions(w=w, max_iter=40, normalize=normalize, keep_posterior=True)
    result = register_rigid(X, Y, options=options)
    # a mixture may collapse onto single points (sigma2 -> 0, the likelihood is unbounded);
    # at the sigma2 floor the update is no longer EM's, so such runs are not evidence here
    assume(result.sigma2 > 1e-9 * float(np.var(X)))
    objective = np.array(result.objective)
    assert len(objective) == result.iterations + 1
    assert np.all(np.diff(objective) <= 1e-9 * np.maximum(1.0, np.abs(objective[1:])))
    assert result.posterior is not None
    # the uniform density is 1/N in the units the EM ran in (reference CPD), so compare there
    k = working_frame(X, Y, normalize).normalization.scale
    x, z, s2 = X / k, result.transformed / k, result.sigma2 / k**2
    expected = naive_posterior(x, z, s2, w)
    np.testing.assert_allclose(result.posterior, expected, rtol=exponent_rtol(x, z, s2), atol=1e-12)
    np.testing.assert_allclose(result.transform.apply(Y), result.transformed, atol=1e-12)
