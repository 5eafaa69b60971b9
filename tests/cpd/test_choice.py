"""The M-step chosen from the kernel measured, and memory estimated before allocating."""

import numpy as np
import pytest

from tests.cpd.shapes import shuffled, smooth_warp
from tsreg_cli.cpd import EmOptions, NonRigidOptions, register_nonrigid
from tsreg_cli.cpd.choice import IDENTITY_BOUND, choose_kernel, identity_bound
from tsreg_cli.cpd.kernel import gaussian_kernel
from tsreg_cli.cpd.memory import DEFAULT_BUDGET, dense_bytes, largest_dense
from tsreg_cli.errors import CpdError


def tangent_points(n: int, rng: np.random.Generator) -> np.ndarray:
    """The paper's tangent set: node index * 10, angle in degrees (a random smooth bend)."""
    s = np.linspace(0.0, 1.0, n)
    angles = 60.0 * np.sin(2.0 * np.pi * s + rng.uniform(0, np.pi)) + rng.normal(0, 1.0, n)
    return np.column_stack([10.0 * np.arange(n), angles])


def test_identity_bound_bounds_the_kernel_off_diagonal_and_flags_close_points() -> None:
    rng = np.random.default_rng(90)
    Y = tangent_points(80, rng)
    G = gaussian_kernel(Y, Y, 1.0)
    np.fill_diagonal(G, 0.0)
    off = G.sum(axis=1).max()
    bound = identity_bound(Y, 1.0)
    assert off <= bound <= IDENTITY_BOUND
    close = Y.copy()
    close[10] = close[11] + 0.5  # two points half a beta apart
    assert identity_bound(close, 1.0) > 0.5
    assert identity_bound(rng.uniform(0, 1, (500, 3)), 1.0) == np.inf  # dense cloud


@pytest.mark.parametrize("w", [0.0, 0.2])
def test_the_identity_path_is_the_dense_path_where_the_kernel_is_the_identity(w: float) -> None:
    rng = np.random.default_rng(91)
    Y = tangent_points(120, rng)
    X = tangent_points(120, rng)
    options = EmOptions(w=w, max_iter=30, tol=0.0)
    auto = register_nonrigid(X, Y, options=options, nonrigid=NonRigidOptions(lam=10, beta=1))
    dense_options = NonRigidOptions(lam=10, beta=1, low_rank="dense")
    dense = register_nonrigid(X, Y, options=options, nonrigid=dense_options)
    assert (auto.kernel, dense.kernel) == ("identity", "dense")
    assert auto.kernel_bound <= IDENTITY_BOUND
    np.testing.assert_allclose(auto.transformed, dense.transformed, rtol=0, atol=1e-9)
    assert auto.sigma2 == pytest.approx(dense.sigma2, rel=1e-12)
    np.testing.assert_allclose(auto.transform.apply(Y), auto.transformed, atol=1e-9)


def volume(n: int, rng: np.random.Generator) -> np.ndarray:
    """Points filling a box of about unit size (volume-like: no low-dimensional structure)."""
    out: np.ndarray = rng.uniform(-1.0, 1.0, (n, 3)) * np.array([1.0, 0.8, 0.6])
    return out


def test_auto_takes_the_low_rank_path_on_volume_data_where_its_error_bound_holds() -> None:
    rng = np.random.default_rng(92)
    Y = volume(900, rng)
    X = shuffled(smooth_warp(Y, 0.05), rng)
    nonrigid = NonRigidOptions(lam=2.0, beta=1.0, rank_tol=1e-9)
    choice = choose_kernel(Y - X.mean(axis=0), nonrigid)
    assert choice.path == "low-rank" and choice.factor is not None
    K = choice.factor.L.shape[1]
    assert 150 < K <= 900 // 4  # needs more columns than M / 4 of a smaller set would allow
    options = EmOptions(max_iter=15, tol=0.0)
    auto = register_nonrigid(X, Y, options=options, nonrigid=nonrigid)
    dense = register_nonrigid(
        X, Y, options=options, nonrigid=NonRigidOptions(lam=2.0, beta=1.0, low_rank="dense")
    )
    assert auto.kernel == "low-rank"
    # the documented bound: the points move about linearly in trace(G - L L^T)
    difference = float(np.abs(auto.transformed - dense.transformed).max())
    assert difference < 20.0 * auto.kernel_bound + 1e-12


def test_auto_gives_up_on_a_factor_that_cannot_reach_rank_tol_and_solves_dense() -> None:
    rng = np.random.default_rng(93)
    Y = volume(800, rng)
    narrow = NonRigidOptions(beta=0.05)  # many beta across: the spectrum decays slowly
    choice = choose_kernel(Y, narrow)
    assert choice.path == "dense" and choice.bound == 0.0


def test_a_dense_kernel_that_cannot_fit_is_refused_with_what_would() -> None:
    Y = np.random.default_rng(94).uniform(0, 1, (2000, 3))
    budget = dense_bytes(1000)
    with pytest.raises(CpdError) as err:
        choose_kernel(Y, NonRigidOptions(low_rank="dense", memory_budget=budget))
    message = str(err.value)
    assert "M=2000" in message and f"at most M={largest_dense(budget)}" in message
    assert "the memory budget is 23 MiB" in message and "\n" not in message
    assert largest_dense(budget) == 1000
    # auto never takes a dense path that does not fit: it factors the kernel instead
    narrow = NonRigidOptions(beta=0.05, memory_budget=budget)
    assert choose_kernel(Y, narrow).path == "low-rank"


GIB = 1 << 30


@pytest.mark.parametrize("budget", [dense_bytes(1000), DEFAULT_BUDGET])
def test_the_kernel_is_the_options_choice_whatever_memory_is_free(
    monkeypatch: pytest.MonkeyPatch, budget: int
) -> None:
    """One input and one set of options choose one kernel (and rank) on every machine: the memory
    free at the time (MemAvailable) never enters the choice, only the budget does. 2000 points
    with a narrow kernel: dense within the default 2 GiB, low rank within a 23 MiB budget."""
    from tsreg_cli.cpd import memory

    Y = np.random.default_rng(94).uniform(0, 1, (2000, 3))
    nonrigid = NonRigidOptions(beta=0.05, memory_budget=budget)
    chosen = []
    for free in (dense_bytes(2000) * 2, 16 * GIB, 1 << 40):
        monkeypatch.setattr(memory, "available_bytes", lambda free=free: free)
        choice = choose_kernel(Y, nonrigid)
        chosen.append((choice.path, None if choice.factor is None else choice.factor.L.shape[1]))
    assert len(set(chosen)) == 1
    assert chosen[0][0] == ("dense" if budget == DEFAULT_BUDGET else "low-rank")


def test_a_machine_that_cannot_give_the_chosen_kernel_refuses(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The budget allows the dense kernel; this machine has 10 MiB free: refused, naming both
    sizes and what to do, rather than another kernel chosen (another result) or an OOM kill."""
    from tsreg_cli.cpd import memory

    monkeypatch.setattr(memory, "available_bytes", lambda: 10 << 20)
    Y = np.random.default_rng(95).uniform(0, 1, (2000, 3))
    with pytest.raises(CpdError) as err:
        choose_kernel(Y, NonRigidOptions(beta=0.05, low_rank="dense"))
    assert str(err.value) == (
        "the dense kernel for M=2000 moving points needs 92 MiB (within the memory budget of "
        "2.0 GiB), but this machine can give 8 MiB now (80% of the 10 MiB available): free "
        "memory, or give a smaller --memory-budget (it may choose another kernel, and so give "
        "another result)"
    )
    for low_rank in ("auto", "low-rank"):  # auto tries the factor first, before allocating it
        with pytest.raises(
            CpdError,
            match=r"^a rank-500 kernel factor for M=2000 moving points "
            r"needs 21 MiB \(within the memory budget of 2\.0 GiB\), but this ",
        ):
            choose_kernel(Y, NonRigidOptions(beta=0.05, low_rank=low_rank))
    # what the machine can give is enough for a smaller problem: chosen as ever
    assert choose_kernel(Y[:200], NonRigidOptions(beta=0.05)).path == "dense"


def test_a_budget_is_a_positive_number_of_bytes() -> None:
    for bad in (0, -1, 1.5, True):
        with pytest.raises(CpdError, match=r"memory_budget must be a number of bytes > 0"):
            NonRigidOptions(memory_budget=bad)  # type: ignore[arg-type]
