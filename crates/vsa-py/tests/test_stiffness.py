"""best_joint_stiffness against the independent scipy optimum of fixtures/reference/stiffness_scipy.json."""

import numpy as np
import pytest

import vsa_stiffness as vsa
from conftest import reference


def cases():
    ref = reference("stiffness_scipy")
    return [(ref, c) for c in ref["cases"]]


@pytest.mark.parametrize("ref,case", cases())
def test_best_joint_stiffness_matches_scipy(ref, case):
    r = vsa.best_joint_stiffness(
        case["jacobian"], case["target"], ref["k_min"], ref["k_max"], weights=ref["weights"]
    )
    rel = (r.objective - case["objective"]) / case["objective"]
    assert rel < 1e-9, (r.objective, case["objective"])
    if rel > -1e-6:
        np.testing.assert_allclose(r.k, case["k"], rtol=1e-5)
    n = len(case["k"])
    assert r.k.shape == (n,) and r.cartesian_stiffness.shape == (6, 6)
    assert len(r.active_bounds) == n and set(r.active_bounds) <= {"free", "k_min", "k_max"}
    assert set(r.errors) == {
        "axis_t_deg", "axis_r_deg", "axis_t_defined", "axis_r_defined", "rel_t", "rel_r", "coupling"
    }


def test_default_weights_are_eq17():
    ref = reference("stiffness_scipy")
    assert np.array(ref["weights"])[0, 1] == 30.0  # the file states eq. (17)
    case = ref["cases"][0]
    a = vsa.best_joint_stiffness(case["jacobian"], case["target"], ref["k_min"], ref["k_max"])
    b = vsa.best_joint_stiffness(
        case["jacobian"], case["target"], ref["k_min"], ref["k_max"], weights=ref["weights"]
    )
    assert a.objective == b.objective
    c = vsa.best_joint_stiffness(
        case["jacobian"], case["target"], ref["k_min"], ref["k_max"], weights=np.ones((6, 6))
    )
    assert c.objective != a.objective


def test_exact_square_case_and_bounds():
    # n = m = 6, J = I: K_C = diag(k) exactly when the bounds allow it.
    k_d = np.diag([100.0, 200.0, 300.0, 4.0, 5.0, 6.0])
    r = vsa.best_joint_stiffness(np.eye(6), k_d, 1.0, 1e4)
    np.testing.assert_allclose(r.k, np.diag(k_d), rtol=1e-10)
    assert r.objective < 1e-8
    np.testing.assert_allclose(r.cartesian_stiffness, k_d, rtol=1e-10)
    # Per-joint bounds clip: joint 2 may not exceed 250.
    hi = np.full(6, 1e4)
    hi[2] = 250.0
    r2 = vsa.best_joint_stiffness(np.eye(6), k_d, 1.0, hi)
    assert r2.k[2] == pytest.approx(250.0) and r2.active_bounds[2] == "k_max"
    assert r2.objective > r.objective


def test_planar_task_has_no_error_vector():
    j = np.array([[1.0, 0.5, 0.2], [0.0, 1.0, 0.4]])
    r = vsa.best_joint_stiffness(j, np.diag([50.0, 80.0]), 1.0, 1e4)
    assert r.errors is None and r.cartesian_stiffness.shape == (2, 2)
    assert r.k.shape == (3,)


def test_seed_and_starts_are_used():
    ref = reference("stiffness_scipy")
    case = next(c for c in ref["cases"] if len(c["k"]) > 6)
    args = (case["jacobian"], case["target"], ref["k_min"], ref["k_max"])
    a = vsa.best_joint_stiffness(*args, starts=12, seed=1)
    b = vsa.best_joint_stiffness(*args, starts=12, seed=1)
    np.testing.assert_array_equal(a.k, b.k)
    assert a.starts == 12
    assert vsa.best_joint_stiffness(*args, starts=1).starts == 1
