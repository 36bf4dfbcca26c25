"""Forward kinematics, Jacobians in three frames, dJ/dq and IK against Pinocchio's values and each other."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import vsa_stiffness as vsa
from conftest import REFERENCE_ROBOTS, ROBOTS, reference_robot

FRAMES = {"world": "world", "world-aligned": "world_aligned", "tool": "tool"}


@pytest.mark.parametrize("name", REFERENCE_ROBOTS)
def test_fk_and_jacobians_match_pinocchio(name):
    robot, ref = reference_robot(name)
    assert robot.joint_names == ref["joint_names"]
    assert robot.dof == len(ref["joint_names"])
    for case in ref["cases"]:
        q = np.array(case["q"])
        pose = robot.fk(q)
        assert pose.shape == (4, 4)
        np.testing.assert_allclose(pose[:3, 3], case["position"], atol=1e-12)
        np.testing.assert_allclose(pose[:3, :3], case["rotation"], atol=1e-12)
        np.testing.assert_array_equal(pose[3], [0, 0, 0, 1])
        for frame, key in FRAMES.items():
            j = robot.jacobian(q, frame=frame)
            assert j.shape == (6, robot.dof) and j.dtype == np.float64
            np.testing.assert_allclose(j, case["jacobian"][key], atol=1e-12)


@pytest.mark.parametrize("name", REFERENCE_ROBOTS)
def test_jacobian_derivative_gives_pinocchios_jdot(name):
    robot, ref = reference_robot(name)
    for case in ref["cases"]:
        q, qdot = np.array(case["q"]), np.array(case["qdot"])
        for frame, key in FRAMES.items():
            d = robot.jacobian_derivative(q, frame=frame)
            assert d.shape == (robot.dof, 6, robot.dof)
            jdot = np.einsum("krj,k->rj", d, qdot)
            np.testing.assert_allclose(jdot, case["jacobian_dot"][key], atol=1e-11)


@settings(max_examples=25, deadline=None)
@given(
    q=st.lists(st.floats(-2.5, 2.5), min_size=7, max_size=7),
    k=st.integers(0, 6),
    frame=st.sampled_from(list(FRAMES)),
)
def test_jacobian_derivative_is_the_finite_difference_of_the_jacobian(panda, q, k, frame):
    q = np.array(q)
    h = 1e-6
    e = np.zeros(7)
    e[k] = h
    fd = (panda.jacobian(q + e, frame) - panda.jacobian(q - e, frame)) / (2 * h)
    np.testing.assert_allclose(panda.jacobian_derivative(q, frame)[k], fd, atol=1e-8)


@settings(max_examples=25, deadline=None)
@given(q=st.lists(st.floats(-2.5, 2.5), min_size=7, max_size=7))
def test_world_aligned_jacobian_is_the_tool_point_velocity(panda, q):
    # Column i of the translational rows is d p / d q_i (finite differences of fk).
    q = np.array(q)
    h = 1e-6
    j = panda.jacobian(q, "world-aligned")
    for i in range(7):
        e = np.zeros(7)
        e[i] = h
        dp = (panda.fk(q + e)[:3, 3] - panda.fk(q - e)[:3, 3]) / (2 * h)
        np.testing.assert_allclose(j[:3, i], dp, atol=1e-8)


# 257 runs on the calling thread; 3001 is above the size from which the batch is split over threads,
# in blocks that do not divide it.
@pytest.mark.parametrize("count", [1, 257, 3001])
@pytest.mark.parametrize("frame", list(FRAMES))
def test_jacobians_equal_single_calls_for_any_thread_count(panda, frame, count):
    rng = np.random.default_rng(7)
    qs = rng.uniform(panda.lower, panda.upper, size=(count, 7))
    many = panda.jacobians(qs, frame=frame)
    assert many.shape == (count, 6, 7) and many.dtype == np.float64 and many.flags.c_contiguous
    for i in list(range(0, count, 97)) + [count - 1]:
        np.testing.assert_array_equal(many[i], panda.jacobian(qs[i], frame))
    for threads in (1, 2, 3):
        np.testing.assert_array_equal(panda.jacobians(qs, frame=frame, threads=threads), many)


def test_jacobians_of_non_contiguous_and_integer_batches(panda):
    rng = np.random.default_rng(3)
    wide = rng.uniform(-1, 1, size=(2000, 14))
    view = wide[:, ::2]  # every other column: not C-contiguous
    np.testing.assert_array_equal(panda.jacobians(view), panda.jacobians(np.ascontiguousarray(view)))
    ints = np.array([[0, 1, 0, -1, 0, 1, 0]] * 3)
    np.testing.assert_array_equal(panda.jacobians(ints)[2], panda.jacobian(ints[2].astype(float)))
    np.testing.assert_array_equal(panda.jacobians(ints.tolist()), panda.jacobians(ints))


@pytest.mark.parametrize("count", [5, 3001])
def test_jacobians_into_out_overwrite_it_and_return_it(panda, count):
    rng = np.random.default_rng(11)
    qs = rng.uniform(panda.lower, panda.upper, size=(count, 7))
    out = np.full((count, 6, 7), np.nan)
    returned = panda.jacobians(qs, frame="tool", out=out)
    assert returned is out
    np.testing.assert_array_equal(out, panda.jacobians(qs, frame="tool"))
    # Reusing the buffer for other configurations overwrites every entry.
    again = panda.jacobians(qs[::-1].copy(), frame="tool", out=out, threads=2)
    assert again is out
    np.testing.assert_array_equal(out, panda.jacobians(qs, frame="tool")[::-1])


def test_frames_differ(panda):
    q = np.linspace(-1, 1, 7)
    js = [panda.jacobian(q, f) for f in FRAMES]
    assert not np.allclose(js[0], js[1]) and not np.allclose(js[1], js[2])


def test_array_likes_give_the_same_result(panda):
    q = np.array([0.0, -0.5, 0.0, -2.0, 0.0, 1.5, 1.0])
    ref = panda.jacobian(q)
    wide = np.zeros((7, 2))
    wide[:, 0] = q
    for like in (list(q), tuple(q), q.astype(np.float32).astype(np.float64), wide[:, 0], q[::-1][::-1]):
        np.testing.assert_array_equal(panda.jacobian(like), ref)
    ints = np.array([0, -1, 0, -2, 0, 2, 1])
    np.testing.assert_array_equal(panda.jacobian(ints), panda.jacobian(ints.astype(float)))
    np.testing.assert_array_equal(panda.fk(list(q)), panda.fk(q))


def test_limits_and_names(panda):
    assert panda.dof == 7 and panda.tip == "panda_flange" and panda.base == "panda_link0"
    assert panda.lower.shape == (7,) and np.all(panda.lower < panda.upper)
    np.testing.assert_allclose(panda.lower[3], -3.0718, atol=1e-4)
    assert "panda" in repr(panda)


def test_base_link_shortens_the_chain():
    full = vsa.Robot.from_urdf(str(ROBOTS / "panda.urdf"), tip="panda_flange")
    part = vsa.Robot.from_urdf(str(ROBOTS / "panda.urdf"), tip="panda_flange", base="panda_link3")
    assert part.dof == 4 and part.joint_names == full.joint_names[3:]


@settings(max_examples=10, deadline=None)
@given(seed=st.integers(0, 2**32 - 1))
def test_ik_reaches_a_reachable_pose(panda, seed):
    rng = np.random.default_rng(seed)
    lo, hi = panda.lower, panda.upper
    q_true = rng.uniform(lo + 0.2 * (hi - lo), hi - 0.2 * (hi - lo))
    target = panda.fk(q_true)
    seed_q = np.clip(q_true + rng.normal(0, 0.2, 7), lo, hi)
    q = panda.ik(target, seed_q)
    assert q.shape == (7,)
    np.testing.assert_allclose(panda.fk(q), target, atol=1e-9)
    assert np.all(q >= lo - 1e-12) and np.all(q <= hi + 1e-12)
