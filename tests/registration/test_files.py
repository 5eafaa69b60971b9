"""The Registration file: exact round trip, refused when inconsistent, sparse where it can be."""

import json
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from pydantic import ValidationError

from tsreg_cli.errors import InputFileError, RegistrationError
from tsreg_cli.fileio import load_model, save_model
from tsreg_cli.models import Registration, RegistrationParams
from tsreg_cli.registration import (
    check_states,
    from_model,
    register_states,
    soft_correspondence,
    to_model,
)
from tsreg_cli.registration.register import MIN_WEIGHT
from tsreg_cli.studies.straightening import arc_rope


def sheet(n: int, bend: float, rng: np.random.Generator) -> np.ndarray:
    uv = rng.uniform(-1.0, 1.0, (n, 2))
    return np.column_stack(
        [0.5 + 0.2 * uv[:, 0], 0.2 * uv[:, 1], 0.01 + bend * np.sin(np.pi * uv[:, 0])]
    )


def round_trip(outcome_params: tuple[object, RegistrationParams], tmp: Path) -> Registration:
    outcome, params = outcome_params
    path = tmp / "r.json"
    save_model(path, to_model(outcome, params))  # type: ignore[arg-type]
    return load_model(path, Registration)


@settings(max_examples=12, deadline=None)
@given(
    seed=st.integers(0, 2**31 - 1),
    n=st.integers(6, 40),
    shrink=st.floats(0.7, 1.0),
    space=st.sampled_from(["tangent", "cartesian"]),
)
def test_a_registration_file_round_trips_exactly(
    tmp_path_factory: pytest.TempPathFactory, seed: int, n: int, shrink: float, space: str
) -> None:
    rng = np.random.default_rng(seed)
    m = max(4, round(n * shrink))  # node counts within 30 % (far apart, tangent x misaligns)
    train = arc_rope(rng.uniform(20, 200), n=m)
    test = arc_rope(rng.uniform(20, 200), n=n) + rng.normal(0, 0.002, (n, 3)) * [1, 1, 0]
    params = RegistrationParams()
    outcome = register_states(space, train, test, params)  # type: ignore[arg-type]
    loaded = round_trip((outcome, params), tmp_path_factory.mktemp("r"))
    back = from_model(loaded)
    for name in ("indptr", "indices", "weights"):
        np.testing.assert_array_equal(getattr(back.matches, name), getattr(outcome.matches, name))
    assert back.matches.shape == outcome.matches.shape == (n, m)
    np.testing.assert_array_equal(back.transformed, outcome.transformed)
    np.testing.assert_array_equal(back.moving, outcome.moving)
    np.testing.assert_array_equal(back.field.coefficients, outcome.field.coefficients)
    np.testing.assert_array_equal(back.field.basis, outcome.field.basis)
    assert back.sigma2 == outcome.sigma2 and back.kernel == outcome.kernel
    assert back.states == outcome.states
    probe = outcome.moving + 0.01
    np.testing.assert_array_equal(back.field.apply(probe), outcome.field.apply(probe))
    check_states("r.json", loaded, train, test)  # the states it was fitted to pass


def test_the_correspondence_is_the_final_e_step_sparse_and_lossless_where_it_matters() -> None:
    rng = np.random.default_rng(60)
    train = sheet(600, 0.03, rng)
    test = sheet(600, 0.05, rng)
    params = RegistrationParams(cartesian="3d")  # the sheets' heights take part
    outcome = register_states("cartesian", train, test, params)
    C = outcome.matches
    # the same blocked E-step at the final alignment gives the same entries (in input units
    # rather than the registration's working frame: the exponents' rounding, eps |x|^2 / sigma2)
    again = soft_correspondence(test, outcome.transformed, outcome.sigma2)
    np.testing.assert_array_equal(again.indices, C.indices)
    np.testing.assert_allclose(again.weights, C.weights, rtol=1e-9)
    assert C.weights.size < 0.05 * 600 * 600
    # against the exact dense softmax: every entry within the dropped share, argmaxes equal
    d2 = np.sum((test[:, None, :] - outcome.transformed[None, :, :]) ** 2, axis=2)
    e = -d2 / (2.0 * outcome.sigma2)
    full = np.exp(e - e.max(axis=1, keepdims=True))
    full /= full.sum(axis=1, keepdims=True)
    assert C.dropped <= 600 * MIN_WEIGHT
    np.testing.assert_allclose(C.dense(), full, atol=2 * 600 * MIN_WEIGHT)
    np.testing.assert_array_equal(np.argmax(C.dense(), axis=1), np.argmax(full, axis=1))
    np.testing.assert_array_equal(np.argmax(C.dense(), axis=0), np.argmax(full, axis=0))
    angles = rng.normal(size=600)
    np.testing.assert_allclose(C.times(angles), full @ angles, atol=1e-9)


@pytest.fixture
def saved(tmp_path: Path) -> tuple[Path, dict[str, object], np.ndarray, np.ndarray]:
    train, test = arc_rope(120.0), arc_rope(60.0)
    outcome = register_states("cartesian", train, test, RegistrationParams())
    path = tmp_path / "r.json"
    save_model(path, to_model(outcome, RegistrationParams()))
    return path, json.loads(path.read_text()), train, test


def test_a_field_that_does_not_reproduce_transformed_is_refused(
    saved: tuple[Path, dict[str, object], np.ndarray, np.ndarray],
) -> None:
    path, data, _, _ = saved
    transformed = data["transformed"]
    assert isinstance(transformed, list)
    transformed[7] = [v + 11.0 for v in transformed[7]]  # the "11 m target"
    path.write_text(json.dumps(data))
    with pytest.raises(InputFileError) as err:
        from_model(load_model(path, Registration), str(path))
    message = str(err.value)
    assert message.startswith(f"{path}: field: it moves training point 7 ")
    assert "\n" not in message


def test_a_registration_of_other_states_is_refused_by_warp(
    saved: tuple[Path, dict[str, object], np.ndarray, np.ndarray],
) -> None:
    path, _, train, test = saved
    model = load_model(path, Registration)
    moved = test.copy()
    moved[3, 0] += 1e-9
    with pytest.raises(InputFileError, match=r"states: it registered a test state with nodes"):
        check_states(str(path), model, train, moved)
    with pytest.raises(InputFileError, match=r"correspondence: it is 50 x 50 .* 49 training"):
        check_states(str(path), model, train[:-1], test)


@pytest.mark.parametrize(
    ("edit", "problem"),
    [
        (lambda c: c["indptr"].pop(), r"indptr must hold N \+ 1 = 51 offsets"),
        (lambda c: c["indices"].__setitem__(0, 50), "indices must be training nodes 0 .. 49"),
        (lambda c: c["weights"].__setitem__(0, 0.0), r"weights must be in \(0, 1\]"),
        (lambda c: c["weights"].__setitem__(0, c["weights"][0] * 0.5), "row 0 sums to"),
    ],
)
def test_a_broken_correspondence_is_refused_naming_the_problem(
    saved: tuple[Path, dict[str, object], np.ndarray, np.ndarray], edit: object, problem: str
) -> None:
    _, data, _, _ = saved
    c = data["correspondence"]
    assert isinstance(c, dict) and len(c["indices"]) > 1
    edit(c)  # type: ignore[operator]
    with pytest.raises(ValidationError, match=problem):
        Registration.model_validate(data)


def test_a_registration_that_never_tightens_is_an_error_not_a_quiet_result() -> None:
    """Sets of very different extent, not normalised: a test rope 1,000 times the training's."""
    s = np.linspace(0, 1, 50)
    train = np.column_stack([0.3 + 0.5 * s, 0.1 * np.sin(2 * np.pi * s), np.full(50, 0.005)])
    t = np.linspace(0, 1, 2000)
    test = 1000.0 * np.column_stack(
        [0.3 + 0.5 * t, 0.12 * np.sin(2 * np.pi * t), np.full(2000, 0.005)]
    )
    params = RegistrationParams(normalize=False, cartesian="3d")
    with pytest.raises(RegistrationError) as err:
        register_states("cartesian", train, test, params)
    message = str(err.value)
    assert "stalled: it stopped after" in message and "\n" not in message
    assert "the training points span 0.5 and the test points 500 units" in message
    # normalised (the default), the same pair registers: every moved point lies on the test
    moved = register_states("cartesian", train, test, RegistrationParams(cartesian="3d"))
    gaps = np.min(np.linalg.norm(moved.transformed[:, None] - test[None], axis=2), axis=1)
    assert gaps.max() < 0.01 * 500


@pytest.mark.parametrize("low_rank", ["low-rank", "dense"])
def test_the_kernel_and_its_rank_are_recorded(tmp_path: Path, low_rank: str) -> None:
    """The file says which kernel ran, and for a low-rank one its rank (the field's K pivots),
    so that a result can be told apart from one of another kernel."""
    params = RegistrationParams(low_rank=low_rank)
    outcome = register_states("cartesian", arc_rope(120.0), arc_rope(60.0), params)
    loaded = round_trip((outcome, params), tmp_path)
    data = json.loads((tmp_path / "r.json").read_text())
    assert loaded.kernel == data["kernel"] == low_rank
    if low_rank == "low-rank":
        assert 1 <= loaded.rank == outcome.rank == len(loaded.field.basis) <= 50 // 4  # type: ignore[operator]
    else:
        assert data["rank"] is None and outcome.rank == 0 and len(loaded.field.basis) == 50
    assert from_model(loaded).rank == outcome.rank
    assert data["params"]["memory_budget"] == 2.0


def test_a_file_written_before_the_rank_and_budget_were_recorded_is_read(tmp_path: Path) -> None:
    params = RegistrationParams(low_rank="low-rank")
    outcome = register_states("cartesian", arc_rope(120.0), arc_rope(60.0), params)
    data = json.loads(to_model(outcome, params).model_dump_json())
    del data["rank"], data["params"]["memory_budget"]
    (tmp_path / "old.json").write_text(json.dumps(data))
    old = load_model(tmp_path / "old.json", Registration)
    assert old.rank is None and old.params.memory_budget == 2.0
    assert from_model(old).rank == outcome.rank  # its basis is the factor's pivots


@pytest.mark.parametrize(
    ("kernel", "rank", "problem"),
    [
        ("dense", 3, r"rank 3 is given for a dense kernel \(low-rank only\)"),
        ("low-rank", 7, r"a rank-7 kernel's field has 7 pivots as its basis, this one \d+"),
    ],
)
def test_a_rank_that_does_not_fit_the_kernel_is_refused(
    saved: tuple[Path, dict[str, object], np.ndarray, np.ndarray],
    kernel: str,
    rank: int,
    problem: str,
) -> None:
    _, data, _, _ = saved
    with pytest.raises(ValidationError, match=problem):
        Registration.model_validate({**data, "kernel": kernel, "rank": rank})
