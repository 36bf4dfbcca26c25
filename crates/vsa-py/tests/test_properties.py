"""Identities that hold for every input (hypothesis): frames, batches, scaling of eq. (12), eq. (4), pickling."""

import pickle

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import vsa_stiffness as vsa
from conftest import TASKS

PANDA_Q = st.lists(st.floats(-2.5, 2.5), min_size=7, max_size=7).map(np.array)
SEEDS = st.integers(0, 2**32 - 1)


def cross_columns(p, w):
    """p x w[:, i] for every column i."""
    return np.cross(p, w.T).T


@settings(max_examples=30, deadline=None)
@given(q=PANDA_Q)
def test_the_three_frames_are_one_twist_seen_three_ways(panda, q):
    # docs/CONVENTIONS.md: tool = blockdiag(R^T, R^T) world-aligned; world moves the reference point from
    # the tool point p to the base origin: v_world = v_wa + p x w, w unchanged.
    pose = panda.fk(q)
    r, p = pose[:3, :3], pose[:3, 3]
    wa = panda.jacobian(q, "world-aligned")
    tool = panda.jacobian(q, "tool")
    world = panda.jacobian(q, "world")
    np.testing.assert_allclose(tool[:3], r.T @ wa[:3], atol=1e-12)
    np.testing.assert_allclose(tool[3:], r.T @ wa[3:], atol=1e-12)
    np.testing.assert_allclose(world[3:], wa[3:], atol=1e-15)
    np.testing.assert_allclose(world[:3], wa[:3] + cross_columns(p, wa[3:]), atol=1e-12)


@settings(max_examples=20, deadline=None)
@given(seed=SEEDS, count=st.integers(1, 40), frame=st.sampled_from(["world", "world-aligned", "tool"]))
def test_a_batch_is_its_rows(panda, seed, count, frame):
    qs = np.random.default_rng(seed).uniform(-3, 3, size=(count, 7))
    many = panda.jacobians(qs, frame=frame)
    for i in range(count):
        np.testing.assert_array_equal(many[i], panda.jacobian(qs[i], frame))


def random_rotation(rng):
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q @ np.diag(np.sign(np.diag(r)))
    return q if np.linalg.det(q) > 0 else -q


def random_spd(rng, m):
    a = rng.normal(size=(m, m))
    return a @ a.T + m * np.eye(m)


@settings(max_examples=25, deadline=None)
@given(seed=SEEDS, scale=st.floats(1e-2, 1e2))
def test_eq12_is_homogeneous_in_the_stiffness(seed, scale):
    # Scaling the desired stiffness and both bounds by c scales the best k, K_C and B by c.
    rng = np.random.default_rng(seed)
    j = rng.normal(size=(6, 6)) + 3 * np.eye(6)
    k_d = random_spd(rng, 6) * 100
    a = vsa.best_joint_stiffness(j, k_d, 1.0, 1e4)
    b = vsa.best_joint_stiffness(j, scale * k_d, scale * 1.0, scale * 1e4)
    np.testing.assert_allclose(b.k, scale * a.k, rtol=1e-7)
    np.testing.assert_allclose(b.cartesian_stiffness, scale * a.cartesian_stiffness, rtol=1e-7, atol=1e-9 * scale)
    assert b.objective == pytest.approx(scale * a.objective, rel=1e-7, abs=1e-9 * scale)
    assert a.active_bounds == b.active_bounds


@settings(max_examples=25, deadline=None)
@given(seed=SEEDS)
def test_a_reachable_stiffness_is_found_exactly(seed):
    # Eq. (4) with a square, invertible J: K_D = J^-T diag(k0) J^-1 is reached by k0 itself (B = 0).
    rng = np.random.default_rng(seed)
    j = rng.normal(size=(6, 6)) + 3 * np.eye(6)
    k0 = rng.uniform(20.0, 5e3, size=6)
    j_inv = np.linalg.inv(j)
    k_d = j_inv.T @ np.diag(k0) @ j_inv
    k_d = (k_d + k_d.T) / 2
    r = vsa.best_joint_stiffness(j, k_d, 1.0, 1e4)
    np.testing.assert_allclose(r.k, k0, rtol=1e-6)
    assert r.objective <= 1e-6 * np.linalg.norm(k_d)
    assert r.active_bounds == ["free"] * 6


@settings(max_examples=15, deadline=None)
@given(seed=SEEDS)
def test_the_obtained_stiffness_is_eq4_of_the_jacobian(seed):
    # K_C(k) = (J diag(1/k) J^T)^-1 for the k the solver returns (a redundant 6 x 7 Jacobian).
    rng = np.random.default_rng(seed)
    j = rng.normal(size=(6, 7))
    r = vsa.best_joint_stiffness(j, random_spd(rng, 6) * 50, 1.0, 1e4)
    expected = np.linalg.inv(j @ np.diag(1.0 / r.k) @ j.T)
    np.testing.assert_allclose(r.cartesian_stiffness, expected, rtol=1e-8, atol=1e-8 * np.abs(expected).max())


@settings(max_examples=10, deadline=None)
@given(seed=SEEDS)
def test_pickled_robots_and_tasks_give_the_same_numbers(lwr4, seed):
    rng = np.random.default_rng(seed)
    rot = random_rotation(rng)
    task = vsa.Task(
        translational=rng.uniform(100, 3000, 3),
        rotational=rng.uniform(5, 200, 3),
        axes_rpy_deg=rng.uniform(-90, 90, 3),
        k_min=10.0,
        k_max=1e4,
    )
    robot, task2 = pickle.loads(pickle.dumps((lwr4, task)))
    q = rng.uniform(lwr4.lower * 0.8, lwr4.upper * 0.8)
    assert robot.fk(q).tolist() == lwr4.fk(q).tolist()
    assert task2.to_toml() == task.to_toml()
    a, b = vsa.stiffness(lwr4, q, task, starts=2), vsa.stiffness(robot, q, task2, starts=2)
    assert a.to_dict() == b.to_dict()
    pose = np.eye(4)
    pose[:3, :3] = rot
    assert pickle.loads(pickle.dumps(vsa.Task(np.eye(6) * 100, pose=pose))).to_toml() == vsa.Task(
        np.eye(6) * 100, pose=pose
    ).to_toml()


@settings(max_examples=8, deadline=None)
@given(seed=SEEDS)
def test_a_view_carries_the_numbers_of_stiffness(lwr4, seed):
    task = vsa.Task.from_toml(str(TASKS / "lwr4_paper_like.toml"))
    q = np.random.default_rng(seed).uniform(lwr4.lower * 0.8, lwr4.upper * 0.8)
    r = vsa.stiffness(lwr4, q, task)
    scene = vsa.view(lwr4, task, q).scene
    state = scene["states"][scene["initial"]]
    assert state["k"] == r.to_dict()["k"]
    # The page recomputes K_C = (J K^-1 J^T)^-1 from q and k: near a singular posture that inverse loses
    # about cond(J)^2 ulps (seed 12434: cond 1.8e4, a relative difference of 2.5e-10 in B).
    s = np.linalg.svd(lwr4.jacobian(q, frame="tool"), compute_uv=False)
    rel = max(1e-10, 4 * np.finfo(float).eps * (s[0] / s[-1]) ** 2)
    assert state["b"] == pytest.approx(r.objective, rel=rel)
    assert state["b_relative"] == pytest.approx(state["b"] / scene["desired_norm"], rel=1e-14)
    np.testing.assert_allclose(state["tool"]["position"], lwr4.fk(q)[:3, 3], atol=1e-15)


@settings(max_examples=6, deadline=None)
@given(
    cuts=st.lists(st.integers(1, 3), min_size=1, max_size=3, unique=True),
    threads=st.sampled_from([None, 1, 2]),
)
def test_an_atlas_is_the_same_for_any_block_aligned_split(lwr4, cuts, threads):
    # vsa-atlas: a point's result depends only on the points of its block, so any split at multiples of
    # the block size, computed on any number of threads, concatenates to the whole atlas.
    task = vsa.Task.from_toml(str(TASKS / "lwr4_paper_like.toml"))
    points = vsa.grid((0.35, 0.55, 4), (-0.1, 0.1, 2), (0.45, 0.55, 2))  # 16 points, 4 blocks of 4
    whole = vsa.atlas(lwr4, task, points, representatives=2, block=4)
    edges = [0] + [4 * c for c in sorted(cuts)] + [16]
    parts = [vsa.atlas(lwr4, task, points[a:b], representatives=2, block=4, threads=threads)
             for a, b in zip(edges, edges[1:])]
    joined = vsa.AtlasResult.concatenate(parts)
    for key, value in whole.to_dict().items():
        if isinstance(value, np.ndarray):
            np.testing.assert_array_equal(getattr(joined, key), value, err_msg=key)
