from concurrent.futures import ThreadPoolExecutor

import numpy as np
import pytest

from tests.cpd.shapes import naive_posterior
from tsreg_cli.cpd import estep
from tsreg_cli.cpd.estep import Capture, EStats, Workers, expectation, prepare_target

KEEP = Capture(posterior=True)


def softmax_rows(X: np.ndarray, Z: np.ndarray, sigma2: float) -> np.ndarray:
    """p(m | x_n) over the centroids alone (N, M), in the log domain."""
    e = -np.sum((X[:, None, :] - Z[None, :, :]) ** 2, axis=2) / (2.0 * sigma2)
    e -= e.max(axis=1, keepdims=True)
    p = np.exp(e)
    out: np.ndarray = p / p.sum(axis=1, keepdims=True)
    return out


def assert_stats_match(stats: EStats, P: np.ndarray, X: np.ndarray, rtol: float) -> None:
    np.testing.assert_allclose(stats.P1, P.sum(axis=1), rtol=rtol, atol=1e-300)
    np.testing.assert_allclose(stats.Pt1, P.sum(axis=0), rtol=rtol, atol=1e-300)
    np.testing.assert_allclose(stats.PX, P @ X, rtol=rtol, atol=rtol * np.abs(P @ X).max())
    assert stats.Np == pytest.approx(P.sum(), rel=rtol)


@pytest.mark.parametrize("w", [0.0, 0.3])
@pytest.mark.parametrize("block", [1 << 4, 1 << 16])
def test_blocked_statistics_equal_the_direct_formula(
    w: float, block: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(estep, "BLOCK_ELEMENTS", block)  # 16: blocks of one target row
    rng = np.random.default_rng(70)
    X = rng.standard_normal((37, 3))
    Z = rng.standard_normal((11, 3))
    sigma2 = 0.7
    P = naive_posterior(X, Z, sigma2, w)
    kept = expectation(prepare_target(X), Z, sigma2, w, KEEP)
    dropped = expectation(prepare_target(X), Z, sigma2, w)
    assert dropped.posterior is None and kept.posterior is not None
    np.testing.assert_allclose(kept.posterior, P, rtol=1e-12)
    for stats in (kept, dropped):
        assert_stats_match(stats, P, X, 1e-12)
    # the reference objective: -sum log(sum exp + c) + N D / 2 log sigma2
    sq = np.sum((X[None] - Z[:, None]) ** 2, axis=2)
    c = estep.outlier_constant(sigma2, w, 11, 37, 3)
    nll = -np.log(np.exp(-sq / (2 * sigma2)).sum(axis=0) + c).sum() + 0.5 * 37 * 3 * np.log(sigma2)
    assert kept.nll == pytest.approx(nll, rel=1e-12)


def test_a_target_far_from_every_centroid_gets_its_exact_softmax_row() -> None:
    # exponents of -1e6 and below: the clamp alone would make this row uniform over the centroids
    X = np.array([[0.0, 0.0], [1e3, 1e3], [0.05, 0.05]])
    Z = np.array([[0.0, 0.1], [0.1, 0.0], [3.0, 3.0]])
    stats = expectation(prepare_target(X), Z, 1e-2, 0.0, Capture(posterior=True, min_weight=1e-12))
    assert stats.posterior is not None and stats.correspondence is not None
    expected = softmax_rows(X, Z, 1e-2).T
    np.testing.assert_allclose(stats.posterior, expected, rtol=1e-12, atol=1e-200)  # clamped
    assert np.argmax(stats.posterior[:, 1]) == 2  # the nearest centroid takes the far target
    np.testing.assert_allclose(stats.correspondence.dense(), expected.T, rtol=1e-12, atol=1e-12)
    # no subnormal numbers reach the products of the M-step
    tiny = np.finfo(np.float64).tiny
    assert np.all((stats.posterior == 0) | (np.abs(stats.posterior) >= tiny))


@pytest.mark.parametrize("w", [0.0, 0.1])
def test_many_far_targets_are_recomputed_a_block_at_a_time(
    w: float, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(estep, "BLOCK_ELEMENTS", 16)  # chunks of 5 far rows against 3 centroids
    rng = np.random.default_rng(74)
    far = 1e3 + rng.uniform(0.0, 50.0, (23, 2))
    X = np.vstack([far, rng.normal(0.0, 0.1, (9, 2))])
    Z = np.array([[0.0, 0.1], [0.1, 0.0], [3.0, 3.0]])
    stats = expectation(prepare_target(X), Z, 1e-2, w, Capture(posterior=True, min_weight=1e-12))
    assert stats.posterior is not None and stats.correspondence is not None
    np.testing.assert_allclose(stats.correspondence.dense(), softmax_rows(X, Z, 1e-2), atol=1e-12)
    if w == 0.0:  # every target is explained by the centroids alone
        np.testing.assert_allclose(stats.posterior.sum(axis=0), 1.0, rtol=1e-12)
        np.testing.assert_allclose(stats.Pt1, 1.0, rtol=1e-12)
    else:  # the far ones are all outlier
        assert np.all(stats.Pt1[:23] < 1e-12)


@pytest.mark.parametrize("w", [0.0, 0.2])
@pytest.mark.parametrize("sigma2", [1e-4, 1e-5])
def test_windows_skip_pairs_within_the_stated_error(w: float, sigma2: float) -> None:
    rng = np.random.default_rng(71)
    t = rng.uniform(0.0, 1.0, 1500)  # a rope-like set: windows along its axis cut most pairs
    X = np.column_stack([t, 0.1 * np.sin(6 * t), 0.02 * rng.standard_normal(1500)])
    Z = X[::2] + 0.01 * rng.standard_normal((750, 3))
    target = prepare_target(X)
    stats = expectation(target, Z, sigma2, w, KEEP)
    assert stats.pairs < 0.4 * X.shape[0] * Z.shape[0]
    P = naive_posterior(X, Z, sigma2, w)
    # product-form rounding of the exponents (|x|^2 + |z|^2 ~ 1 here) dominates 1e-13
    rtol = 1e-13 + 20 * np.finfo(float).eps * 2.0 / sigma2
    assert_stats_match(stats, P, X, rtol)
    assert stats.posterior is not None
    np.testing.assert_allclose(stats.posterior, P, rtol=rtol, atol=1e-13 * P.max())


def test_threads_give_the_statistics_of_one_thread() -> None:
    rng = np.random.default_rng(72)
    X = rng.standard_normal((900, 3))
    Z = rng.standard_normal((700, 3))
    target = prepare_target(X)
    one = expectation(target, Z, 0.5, 0.1, Capture(min_weight=1e-12))
    with ThreadPoolExecutor(2) as pool:
        two = expectation(target, Z, 0.5, 0.1, Capture(min_weight=1e-12), Workers(pool, 2))
    for a, b in ((one.P1, two.P1), (one.Pt1, two.Pt1), (one.PX, two.PX)):
        np.testing.assert_allclose(a, b, rtol=1e-13)
    assert one.nll == pytest.approx(two.nll, rel=1e-14)
    assert one.correspondence is not None and two.correspondence is not None
    np.testing.assert_array_equal(one.correspondence.indices, two.correspondence.indices)
    np.testing.assert_allclose(one.correspondence.weights, two.correspondence.weights, rtol=1e-14)


@pytest.mark.parametrize("min_weight", [1e-12, 1e-3])
def test_the_sparse_correspondence_is_the_renormalised_posterior_and_drops_what_it_says(
    min_weight: float,
) -> None:
    rng = np.random.default_rng(73)
    X = rng.standard_normal((120, 2))
    Z = rng.standard_normal((90, 2))
    stats = expectation(prepare_target(X), Z, 0.05, 0.3, Capture(min_weight=min_weight))
    C = stats.correspondence
    assert C is not None and C.shape == (120, 90)
    full = softmax_rows(X, Z, 0.05)  # the outlier share drops out
    kept = full >= min_weight
    kept[np.argmax(full, axis=0), np.arange(90)] = True  # each column's best stays
    rows, cols = np.nonzero(kept)
    assert np.array_equal(C.rows, rows) and np.array_equal(C.indices, cols)
    renormalised = full * kept / (full * kept).sum(axis=1, keepdims=True)
    np.testing.assert_allclose(C.dense(), renormalised, rtol=1e-12, atol=1e-15)
    np.testing.assert_allclose(C.dense().sum(axis=1), 1.0, rtol=1e-14)
    assert C.dropped == pytest.approx(float((full * ~kept).sum(axis=1).max()), rel=1e-9, abs=1e-16)
    assert C.dropped < 90 * min_weight
    assert (~kept).any()  # something was dropped
    few = Capture(min_weight=min_weight, max_per_row=3)
    capped = expectation(prepare_target(X), Z, 0.05, 0.3, few)
    assert capped.correspondence is not None
    column_bests = np.bincount(np.argmax(full, axis=0), minlength=120)
    assert np.all(np.diff(capped.correspondence.indptr) <= 3 + column_bests)
    np.testing.assert_array_equal(
        np.argmax(capped.correspondence.dense(), axis=1), np.argmax(full, axis=1)
    )
    np.testing.assert_array_equal(np.argmax(C.dense(), axis=0), np.argmax(full, axis=0))


def test_a_centroid_no_window_reaches_keeps_its_best_target_in_the_correspondence() -> None:
    # a training rope longer than the test rope: its last nodes are far beyond every target
    # along the axis, so no window holds them, yet warp's grasp node is their column's argmax
    # (sizes above one block: a problem one block holds is not windowed)
    t = np.linspace(0.0, 1.0, 800)
    X = np.column_stack([t, 0.05 * np.sin(4 * t)])
    u = np.linspace(0.0, 1.3, 600)
    Z = np.column_stack([u, 0.05 * np.sin(4 * u)])
    sigma2 = 1e-5
    stats = expectation(prepare_target(X), Z, sigma2, 0.0, Capture(min_weight=1e-12))
    assert stats.pairs < 0.2 * 800 * 600 and stats.correspondence is not None
    C = stats.correspondence
    beyond = Z[:, 0] > 1.0 + 1e-9
    assert beyond.sum() > 60
    d2 = np.sum((X[:, None, :] - Z[None, :, :]) ** 2, axis=2)
    log_share = -d2 / (2 * sigma2)
    log_share -= np.logaddexp.reduce(log_share, axis=1, keepdims=True)
    np.testing.assert_array_equal(np.argmax(C.dense(), axis=0), np.argmax(log_share, axis=0))
    assert np.all(C.dense()[:, beyond].max(axis=0) > 0.0)
