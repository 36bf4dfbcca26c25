"""Robots survive pickle (what multiprocessing and Dask use) and give identical results afterwards."""

import pickle
from concurrent.futures import ThreadPoolExecutor

import numpy as np

import vsa_stiffness as vsa
from conftest import ROBOTS


def test_robot_round_trip(panda):
    clone = pickle.loads(pickle.dumps(panda))
    assert isinstance(clone, vsa.Robot) and clone is not panda
    assert clone.joint_names == panda.joint_names and clone.tip == panda.tip
    rng = np.random.default_rng(3)
    qs = rng.uniform(panda.lower, panda.upper, size=(20, 7))
    for frame in ("world", "world-aligned", "tool"):
        np.testing.assert_array_equal(clone.jacobians(qs, frame), panda.jacobians(qs, frame))
    np.testing.assert_array_equal(clone.fk(qs[0]), panda.fk(qs[0]))
    np.testing.assert_array_equal(clone.lower, panda.lower)


def test_round_trip_keeps_the_base_link():
    part = vsa.Robot.from_urdf(str(ROBOTS / "panda.urdf"), tip="panda_flange", base="panda_link3")
    clone = pickle.loads(pickle.dumps(part, protocol=pickle.HIGHEST_PROTOCOL))
    assert clone.dof == 4 and clone.base == "panda_link3"
    q = np.array([0.1, -1.0, 0.3, 1.2])
    np.testing.assert_array_equal(clone.jacobian(q), part.jacobian(q))


def test_robot_from_string_round_trip():
    xml = (ROBOTS / "planar2.urdf").read_text()
    r = vsa.Robot.from_urdf_string(xml, tip="tip")
    clone = pickle.loads(pickle.dumps(r))
    np.testing.assert_array_equal(clone.fk([0.3, 0.4]), r.fk([0.3, 0.4]))


def test_one_robot_from_many_python_threads(panda):
    # The robot's buffers are shared; a busy robot uses fresh ones, so results never mix.
    rng = np.random.default_rng(11)
    qs = rng.uniform(panda.lower, panda.upper, size=(400, 7))
    expected = panda.jacobians(qs, threads=1)
    with ThreadPoolExecutor(4) as ex:
        got = list(ex.map(panda.jacobian, qs))
    np.testing.assert_array_equal(np.array(got), expected)
