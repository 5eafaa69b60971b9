import numpy as np
import pytest

from tests.cpd.shapes import outliers, shuffled, smooth_warp
from tsreg_cli.cpd import LOW_RANK_MIN_POINTS, EmOptions, NonRigidOptions, register_nonrigid
from tsreg_cli.cpd.kernel import gaussian_kernel
from tsreg_cli.cpd.lowrank import pivoted_cholesky


def sheet(n: int, rng: np.random.Generator) -> np.ndarray:
    uv = rng.uniform(-1.0, 1.0, (n, 2))
    return np.column_stack([uv, 0.3 * np.sin(2.0 * uv[:, 0]) * uv[:, 1]])


def test_pivoted_cholesky_tracks_its_error_and_is_near_the_best_rank_k() -> None:
    rng = np.random.default_rng(50)
    Y = sheet(400, rng)
    G = gaussian_kernel(Y, Y, 1.0)
    factor = pivoted_cholesky(Y, 1.0, max_rank=400, rank_tol=1e-8)
    K = factor.L.shape[1]
    residual = G - factor.L @ factor.L.T
    assert factor.reached(1e-8) and 0 < K < 150
    assert factor.residual_trace == pytest.approx(np.trace(residual), abs=1e-9)
    eig = np.linalg.eigvalsh(residual)
    assert eig.min() > -1e-9  # positive semi-definite, so trace bounds the spectral norm
    assert eig.max() <= factor.residual_trace + 1e-12
    spectrum = np.linalg.eigvalsh(G)[::-1]
    # greedy Nystrom is not the truncated eigendecomposition, but close to it for this kernel:
    # its error is below the best rank-K/2 one
    assert eig.max() < spectrum[K // 2]
    # exact on the pivot columns (the field built on the pivots interpolates there)
    np.testing.assert_allclose(
        factor.L @ factor.L[factor.pivots].T, G[:, factor.pivots], atol=1e-12
    )


def test_low_rank_registration_converges_to_dense_as_the_kernel_error_vanishes() -> None:
    rng = np.random.default_rng(51)
    Y = sheet(300, rng)  # about unit size
    X = shuffled(smooth_warp(Y, 0.1) + 0.005 * rng.standard_normal(Y.shape), rng)
    options = EmOptions(max_iter=30, tol=0.0)
    dense_options = NonRigidOptions(beta=1.0, low_rank="dense")
    dense = register_nonrigid(X, Y, options=options, nonrigid=dense_options)
    differences = []
    for rank_tol in (1e-6, 1e-10):
        nonrigid = NonRigidOptions(beta=1.0, low_rank="low-rank", rank=300, rank_tol=rank_tol)
        low = register_nonrigid(X, Y, options=options, nonrigid=nonrigid)
        assert 0 < low.low_rank < 150
        # |G - L L^T|_2 <= trace(G - L L^T) =: e (the tail of the spectrum the factor left
        # out). The points move linearly in e: measured |dZ| = 4 e to 7 e on this unit-size set.
        e = pivoted_cholesky(Y, 1.0, 300, rank_tol).residual_trace
        difference = float(np.abs(low.transformed - dense.transformed).max())
        assert difference < 20.0 * e
        differences.append(difference)
    assert differences[1] < 1e-3 * differences[0]


def test_auto_uses_low_rank_from_the_documented_size_and_only_if_the_kernel_allows() -> None:
    rng = np.random.default_rng(52)
    Y = sheet(LOW_RANK_MIN_POINTS, rng)
    X = shuffled(smooth_warp(Y, 0.05), rng)
    options = EmOptions(max_iter=1)
    assert register_nonrigid(X, Y, options=options).low_rank > 0
    assert register_nonrigid(X[:-1], Y[:-1], options=options).low_rank == 0
    # a narrow kernel is not low rank: auto falls back to the exact dense solve
    narrow = NonRigidOptions(beta=0.01, rank=50)
    assert register_nonrigid(X, Y, options=options, nonrigid=narrow).low_rank == 0
    forced = NonRigidOptions(beta=0.01, rank=50, low_rank="low-rank")
    assert register_nonrigid(X, Y, options=options, nonrigid=forced).low_rank == 50


def test_low_rank_with_outliers_and_many_targets_keeps_the_field_consistent() -> None:
    rng = np.random.default_rng(53)
    Y = sheet(300, rng)
    X = np.vstack([smooth_warp(sheet(2000, rng), 0.1), outliers(200, Y, rng)])
    nonrigid = NonRigidOptions(beta=1.0, low_rank="low-rank")
    result = register_nonrigid(X, Y, options=EmOptions(w=0.1, max_iter=30), nonrigid=nonrigid)
    assert result.transform.basis.shape == (result.low_rank, 3)
    np.testing.assert_allclose(result.transform.apply(Y), result.transformed, atol=1e-9)
