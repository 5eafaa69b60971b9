import numpy as np
import pycpd
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from tests.cpd.shapes import (
    curve_cloud,
    exponent_rtol,
    mean_error,
    naive_posterior,
    outliers,
    shuffled,
    smooth_warp,
)
from tsreg_cli.cpd import EmOptions, NonRigidOptions, em, estep, register_nonrigid
from tsreg_cli.cpd.estep import expectation, prepare_target
from tsreg_cli.cpd.frame import working_frame

DENSE = NonRigidOptions(lam=2.0, beta=2.0, low_rank="dense")


def sheet(n: int, rng: np.random.Generator) -> np.ndarray:
    uv = rng.uniform(-1.0, 1.0, (n, 2))
    return np.column_stack([uv, 0.2 * np.sin(2.0 * uv[:, 0])])


@pytest.mark.parametrize("D", [2, 3])
def test_recovers_a_smooth_deformation_of_a_shuffled_noisy_target(D: int) -> None:
    rng = np.random.default_rng(30 + D)
    Y = curve_cloud(120, D, rng)
    truth = smooth_warp(Y, 0.08)
    X = shuffled(truth + 0.002 * rng.standard_normal(truth.shape), rng)
    result = register_nonrigid(
        X, Y, options=EmOptions(normalize=True), nonrigid=NonRigidOptions(lam=1.0, beta=1.0)
    )
    before = mean_error(Y, truth)
    after = mean_error(result.transformed, truth)
    assert after < 0.1 * before


def test_a_3d_sheet_with_outliers_is_registered_with_w() -> None:
    rng = np.random.default_rng(40)
    Y = sheet(300, rng)
    truth = smooth_warp(Y, 0.1)
    X = shuffled(np.vstack([truth, outliers(60, truth, rng)]), rng)
    options = NonRigidOptions(lam=2.0, beta=1.0)
    robust = register_nonrigid(X, Y, options=EmOptions(w=0.4, normalize=True), nonrigid=options)
    plain = register_nonrigid(X, Y, options=EmOptions(normalize=True), nonrigid=options)
    assert mean_error(robust.transformed, truth) < 1e-6
    assert mean_error(plain.transformed, truth) > mean_error(Y, truth)  # outliers pull it off


def test_matches_pycpd_for_the_same_number_of_iterations() -> None:
    rng = np.random.default_rng(41)
    Y = curve_cloud(150, 2, rng) * 3.0
    X = shuffled(smooth_warp(Y, 0.2) + 0.01 * rng.standard_normal(Y.shape), rng)
    X = np.vstack([X, outliers(15, X, rng)])
    options = EmOptions(w=0.05, max_iter=40, tol=0.0, keep_posterior=True)
    ours = register_nonrigid(X, Y, options=options, nonrigid=DENSE)
    reg = pycpd.DeformableRegistration(
        X=X, Y=Y, alpha=2.0, beta=2.0, w=0.05, max_iterations=40, tolerance=0.0
    )
    moved, _ = reg.register()
    assert ours.iterations == reg.iteration == 40
    np.testing.assert_allclose(ours.transformed, moved, atol=1e-9)
    assert ours.sigma2 == pytest.approx(reg.sigma2, rel=1e-8)
    assert ours.posterior is not None
    np.testing.assert_allclose(
        ours.posterior,
        naive_posterior(X, ours.transformed, ours.sigma2, 0.05),
        rtol=exponent_rtol(X, ours.transformed, ours.sigma2),
        atol=1e-12,
    )


@pytest.mark.parametrize("low_rank", ["dense", "low-rank"])
def test_the_field_moves_the_training_points_onto_transformed_and_any_points_smoothly(
    low_rank: str,
) -> None:
    rng = np.random.default_rng(42)
    Y = curve_cloud(200, 3, rng)
    X = shuffled(smooth_warp(Y, 0.05), rng)
    options = NonRigidOptions(lam=1.0, beta=1.0, low_rank=low_rank)  # type: ignore[arg-type]
    result = register_nonrigid(X, Y, options=EmOptions(normalize=True), nonrigid=options)
    assert (result.low_rank > 0) == (low_rank == "low-rank")
    np.testing.assert_allclose(result.transform.apply(Y), result.transformed, atol=1e-9)
    # other points (a trajectory near the rope) move like their neighbours on it: with the
    # displacement's gradient below 3, an offset d changes the displacement by < 3 |d|
    offset = np.full(3, 0.001)
    nearby = Y[::10] + offset
    moved = result.transform.apply(nearby)
    change = np.linalg.norm((moved - nearby) - (result.transformed[::10] - Y[::10]), axis=1)
    assert change.max() < 3.0 * np.linalg.norm(offset)


@pytest.mark.parametrize("unit", [10.0, 1000.0])
def test_normalize_makes_the_registration_unit_invariant(unit: float) -> None:
    rng = np.random.default_rng(43)
    Y = curve_cloud(100, 2, rng)
    X = shuffled(smooth_warp(Y, 0.1) + 0.003 * rng.standard_normal(Y.shape), rng)
    options = EmOptions(normalize=True, w=0.05, keep_posterior=True)
    ref = register_nonrigid(X, Y, options=options)
    scaled = register_nonrigid(X * unit, Y * unit, options=options)
    assert scaled.iterations == ref.iterations
    np.testing.assert_allclose(scaled.transformed / unit, ref.transformed, atol=1e-9)
    assert scaled.sigma2 / unit**2 == pytest.approx(ref.sigma2, rel=1e-8)
    assert ref.posterior is not None and scaled.posterior is not None
    np.testing.assert_allclose(scaled.posterior, ref.posterior, atol=1e-9)
    probe = Y[::7] + 0.01
    np.testing.assert_allclose(
        scaled.transform.apply(probe * unit) / unit, ref.transform.apply(probe), atol=1e-9
    )


def test_without_normalize_the_result_depends_on_units() -> None:
    rng = np.random.default_rng(44)
    Y = curve_cloud(80, 2, rng)
    X = shuffled(smooth_warp(Y, 0.1), rng)
    ref = register_nonrigid(X, Y)
    scaled = register_nonrigid(X * 10.0, Y * 10.0)
    assert np.abs(scaled.transformed / 10.0 - ref.transformed).max() > 1e-3


@pytest.mark.parametrize("low_rank", ["dense", "low-rank"])
def test_keep_posterior_false_gives_identical_results(low_rank: str) -> None:
    rng = np.random.default_rng(45)
    Y = sheet(400, rng)
    X = shuffled(np.vstack([smooth_warp(Y, 0.1), outliers(40, Y, rng)]), rng)
    nonrigid = NonRigidOptions(beta=1.0, low_rank=low_rank)  # type: ignore[arg-type]
    kept = register_nonrigid(X, Y, options=EmOptions(w=0.1, keep_posterior=True), nonrigid=nonrigid)
    dropped = register_nonrigid(X, Y, options=EmOptions(w=0.1), nonrigid=nonrigid)
    assert dropped.posterior is None
    np.testing.assert_array_equal(dropped.transformed, kept.transformed)
    assert dropped.sigma2 == kept.sigma2
    assert dropped.iterations == kept.iterations
    assert dropped.objective == kept.objective


def test_annealing_follows_its_schedule_down_to_the_floor() -> None:
    rng = np.random.default_rng(46)
    Y = curve_cloud(60, 2, rng)
    X = shuffled(smooth_warp(Y, 0.1), rng)
    options = EmOptions(anneal_rate=0.5, sigma2_init=1.0, sigma2_floor=1e-3, max_iter=30, tol=0.0)
    result = register_nonrigid(X, Y, options=options)
    assert result.sigma2 == pytest.approx(1e-3)
    short = register_nonrigid(X, Y, options=EmOptions(anneal_rate=0.5, sigma2_init=1.0, max_iter=3))
    assert short.sigma2 == pytest.approx(0.125)


def test_converged_means_the_tolerance_was_met() -> None:
    rng = np.random.default_rng(47)
    Y = curve_cloud(60, 2, rng)
    X = shuffled(smooth_warp(Y, 0.1), rng)
    done = register_nonrigid(X, Y, options=EmOptions(tol=1e-4))
    assert done.converged and done.iterations < 100
    last, previous = done.objective[-1], done.objective[-2]
    assert abs(last - previous) <= 1e-4 * abs(last)
    calls: list[tuple[int, int]] = []
    capped = register_nonrigid(
        X, Y, options=EmOptions(tol=1e-12, max_iter=5), progress=lambda i, n: calls.append((i, n))
    )
    assert not capped.converged and capped.iterations == 5 and len(capped.objective) == 6
    assert calls == [(1, 5), (2, 5), (3, 5), (4, 5), (5, 5)]


@settings(max_examples=25, deadline=None, derandomize=True)
@given(
    seed=st.integers(0, 10_000),
    D=st.integers(1, 3),
    M=st.integers(3, 30),
    N=st.integers(3, 30),
    w=st.sampled_from([0.0, 0.1, 0.5]),
    normalize=st.booleans(),
    low_rank=st.sampled_from(["dense", "low-rank"]),
)
def test_posterior_field_and_objective_are_consistent_for_any_input(
    *, seed: int, D: int, M: int, N: int, w: float, normalize: bool, low_rank: str
) -> None:
    rng = np.random.default_rng(seed)
    Y = rng.standard_normal((M, D))
    X = rng.standard_normal((N, D)) * 0.5 + 0.3
    nonrigid = NonRigidOptions(beta=1.0, lam=1.0, low_rank=low_rank)  # type: ignore[arg-type]
    result = register_nonrigid(
        X,
        Y,
        options=EmOptions(w=w, max_iter=20, normalize=normalize, keep_posterior=True),
        nonrigid=nonrigid,
    )
    assert result.posterior is not None and result.posterior.shape == (M, N)
    k = working_frame(X, Y, normalize).normalization.scale
    x, z, s2 = X / k, result.transformed / k, result.sigma2 / k**2
    sq = np.sum((x[None, :, :] - z[:, None, :]) ** 2, axis=2)
    inliers = np.exp(-sq / (2.0 * s2)).sum(axis=0)
    c = (2.0 * np.pi * s2) ** (D / 2.0) * w / (1.0 - w) * M / N
    outlier_share = c / (inliers + c)
    rtol = exponent_rtol(x, z, s2)
    np.testing.assert_allclose(
        result.posterior.sum(axis=0), 1.0 - outlier_share, rtol=rtol, atol=1e-12
    )  # atol: a target ~35 sigma from every centroid has clamped exponents (estep.MIN_EXPONENT)
    np.testing.assert_allclose(result.transform.apply(Y), result.transformed, atol=1e-8)
    assume(result.sigma2 > 1e-9 * float(np.var(X)))  # not collapsed onto the sigma2 floor
    objective = np.array(result.objective)
    assert np.all(np.diff(objective) <= 1e-9 * np.maximum(1.0, np.abs(objective[1:])))


def test_matches_pycpd_where_late_e_steps_skip_pairs_and_use_both_threads(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    # a rope-like set long against its noise: once sigma is small the E-step windows skip most
    # pairs (asserted below), and the blocks are shared among two threads (even this small set)
    monkeypatch.setattr(em, "PARALLEL_MIN_PAIRS", 0)
    monkeypatch.setattr(estep, "PARALLEL_MIN_PAIRS", 0)
    rng = np.random.default_rng(46)
    t = np.sort(rng.uniform(0.0, 1.0, 400))
    Y = np.column_stack([t, 0.15 * np.sin(5.0 * t), 0.05 * np.cos(3.0 * t)])
    X = shuffled(smooth_warp(Y, 0.02) + 0.002 * rng.standard_normal(Y.shape), rng)
    options = EmOptions(max_iter=20, tol=0.0, threads=2)
    ours = register_nonrigid(X, Y, options=options, nonrigid=DENSE)
    reg = pycpd.DeformableRegistration(
        X=X, Y=Y, alpha=2.0, beta=2.0, w=0.0, max_iterations=20, tolerance=0.0
    )
    moved, _ = reg.register()
    np.testing.assert_allclose(ours.transformed, moved, atol=1e-9)
    assert ours.sigma2 == pytest.approx(reg.sigma2, rel=1e-8)
    frame = working_frame(X, Y, False)
    final = expectation(
        prepare_target(frame.X), ours.transformed - X.mean(axis=0), ours.sigma2, 0.0
    )
    assert final.pairs < 0.5 * 400 * 400
