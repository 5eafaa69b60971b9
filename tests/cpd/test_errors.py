import numpy as np
import pytest

from tsreg_cli.cpd import (
    EmOptions,
    NonRigidOptions,
    register_affine,
    register_nonrigid,
    register_rigid,
)
from tsreg_cli.errors import CpdError

GOOD = np.random.default_rng(60).standard_normal((20, 3))


@pytest.mark.parametrize(
    ("X", "Y", "message"),
    [
        (GOOD, GOOD[:, :2], r"same dimension D, got X \(20, 3\) and Y \(20, 2\)"),
        (GOOD[0], GOOD, r"X \(target\) must be a \(K, D\) array of points, got shape \(3,\)"),
        (GOOD, np.zeros((4, 0)), r"Y \(moving set\) must have at least one coordinate"),
        (GOOD, [["a", "b", "c"]], r"Y \(moving set\) must be a numeric \(K, D\) array"),
        (
            np.vstack([GOOD, [[0.0, np.nan, 1.0]]]),
            GOOD,
            r"X \(target\) has a NaN or infinite coordinate \(point 20",
        ),
        (GOOD, np.vstack([GOOD, [[np.inf, 0.0, 1.0]]]), r"Y \(moving set\) has a NaN or inf"),
        (GOOD, GOOD[:1], r"needs at least \d points in Y \(moving set\), got 1"),
    ],
)
def test_bad_point_sets_are_refused_with_a_message_naming_the_problem(
    X: object, Y: object, message: str
) -> None:
    for register in (register_rigid, register_affine, register_nonrigid):
        with pytest.raises(CpdError, match=message):
            register(X, Y)


def test_identical_points_are_refused() -> None:
    for register in (register_rigid, register_nonrigid):
        with pytest.raises(CpdError, match=r"one and the same point repeated"):
            register(np.ones((5, 3)), np.ones((5, 3)))
    with pytest.raises(CpdError, match=r"Y \(moving set\) to span all 3 dimensions"):
        register_affine(np.ones((5, 3)), np.ones((5, 3)))


def test_rigid_and_affine_need_enough_points_for_the_dimension() -> None:
    with pytest.raises(CpdError, match=r"rigid registration in D=3 needs at least 3 points"):
        register_rigid(GOOD, GOOD[:2])
    with pytest.raises(CpdError, match=r"affine registration in D=3 needs at least 4 points in X"):
        register_affine(GOOD[:3], GOOD)
    register_nonrigid(GOOD[:2], GOOD[:2])  # non-rigid needs only two points in any D


@pytest.mark.parametrize(
    ("make", "message"),
    [
        (lambda: EmOptions(w=1.0), r"w \(outlier weight\) must be in \[0, 1\), got 1.0"),
        (lambda: EmOptions(w=-0.1), r"w \(outlier weight\) must be in \[0, 1\), got -0.1"),
        (lambda: EmOptions(w=float("nan")), r"w must be a finite number, got nan"),
        (lambda: EmOptions(tol=-1e-5), r"tol must be >= 0, got -1e-05"),
        (lambda: EmOptions(max_iter=-1), r"max_iter must be >= 0, got -1"),
        (
            lambda: EmOptions(max_iter=2.5),  # type: ignore[arg-type]
            r"max_iter must be an integer, got 2.5",
        ),
        (lambda: EmOptions(anneal_rate=0.0), r"anneal_rate must be in \(0, 1\], got 0.0"),
        (lambda: EmOptions(anneal_rate=1.5), r"anneal_rate must be in \(0, 1\], got 1.5"),
        (lambda: EmOptions(sigma2_floor=-1.0), r"sigma2_floor must be >= 0, got -1.0"),
        (lambda: EmOptions(sigma2_init=-1.0), r"sigma2_init must be >= 0 \(0: estimate"),
        (lambda: NonRigidOptions(lam=0.0), r"lam \(regularisation weight\) must be > 0, got 0.0"),
        (lambda: NonRigidOptions(beta=-2.0), r"beta \(kernel width\) must be > 0, got -2.0"),
        (lambda: NonRigidOptions(beta=float("inf")), r"beta must be a finite number, got inf"),
        (lambda: NonRigidOptions(low_rank="fast"), r"low_rank must be 'auto', 'dense' or"),  # type: ignore[arg-type]
        (lambda: NonRigidOptions(rank=-1), r"rank must be an integer >= 0 \(0: automatic\)"),
        (lambda: NonRigidOptions(rank_tol=0.0), r"rank_tol must be > 0, got 0.0"),
    ],
)
def test_bad_options_are_refused_when_made(make: object, message: str) -> None:
    with pytest.raises(CpdError, match=message):
        make()  # type: ignore[operator]


def test_transforms_refuse_points_of_another_dimension() -> None:
    result = register_nonrigid(GOOD, GOOD + 0.1, options=EmOptions(max_iter=2))
    with pytest.raises(CpdError, match=r"points to transform must have D=3 coordinates"):
        result.transform.apply(GOOD[:, :2])
    rigid = register_rigid(GOOD, GOOD + 0.1, options=EmOptions(max_iter=2))
    with pytest.raises(CpdError, match=r"points to transform has a NaN"):
        rigid.transform.apply(np.full((1, 3), np.nan))


def test_zero_iterations_return_the_initial_alignment() -> None:
    result = register_nonrigid(GOOD, GOOD + 0.1, options=EmOptions(max_iter=0))
    assert result.iterations == 0 and not result.converged and len(result.objective) == 1
    np.testing.assert_allclose(result.transformed, GOOD + 0.1)
