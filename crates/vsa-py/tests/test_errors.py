"""Every bad input raises VsaError (a ValueError) with a message naming what is wrong; never a crash."""

import numpy as np
import pytest

import vsa_stiffness as vsa
from conftest import ROBOTS

Q0 = np.zeros(7)


def raises(match):
    return pytest.raises(vsa.VsaError, match=match)


def test_vsa_error_is_a_value_error():
    assert issubclass(vsa.VsaError, ValueError)


def test_without_numpy_the_import_fails_with_an_import_error():
    import subprocess
    import sys

    code = (
        "import sys; sys.modules['numpy'] = None\n"
        "try:\n    import vsa_stiffness\nexcept ImportError as e:\n    print('ImportError:', e)\n"
    )
    run = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=60)
    assert run.returncode == 0, run.stderr
    assert "ImportError: vsa_stiffness needs numpy (pip install numpy)" in run.stdout, run.stdout


@pytest.mark.parametrize("method", ["fk", "jacobian", "jacobian_derivative"])
def test_bad_joint_vectors(panda, method):
    f = getattr(panda, method)
    with raises(r"q has 6 values but the chain has 7 joints \(panda_joint1"):
        f(np.zeros(6))
    with raises(r"q must be a 1-D array, got shape \(1, 7\)"):
        f(np.zeros((1, 7)))
    with raises(r"q must be a 1-D array, got shape \(\)"):
        f(1.0)
    q = Q0.copy()
    q[3] = np.nan
    with raises(r"q\[3\] is NaN, not a finite number"):
        f(q)
    q[3] = np.inf
    with raises(r"q\[3\] is inf"):
        f(q)
    with raises("q is not an array of numbers"):
        f(["a"] * 7)
    with raises("q is not an array of numbers"):
        f([[0.0], [0.0, 1.0]])
    with raises(r"q must be a 1-D array, got shape \(\)"):
        f(None)


def test_unknown_frame(panda):
    for call in (
        lambda: panda.jacobian(Q0, "base"),
        lambda: panda.jacobian_derivative(Q0, frame="World"),
        lambda: panda.jacobians(np.zeros((3, 7)), frame="local"),
    ):
        with raises("is not one of world, world-aligned, tool"):
            call()


def test_bad_configuration_batches(panda):
    with raises(r"Q has no configurations \(N = 0\)"):
        panda.jacobians(np.zeros((0, 7)))
    with raises(r"Q has 6 columns but the chain has 7 joints"):
        panda.jacobians(np.zeros((4, 6)))
    with raises(r"Q must be a 2-D array, got shape \(7,\)"):
        panda.jacobians(Q0)
    qs = np.zeros((5, 7))
    qs[4, 2] = np.nan
    with raises(r"Q\[4, 2\] is NaN"):
        panda.jacobians(qs)
    with raises("threads must be at least 1"):
        panda.jacobians(np.zeros((2, 7)), threads=0)


def unaligned(shape):
    """A C-contiguous, writeable float64 array whose data is not 8-byte aligned."""
    raw = np.zeros(8 * int(np.prod(shape)) + 1, dtype=np.uint8)
    a = raw[1:].view(np.float64).reshape(shape)
    assert a.flags.c_contiguous and not a.flags.aligned
    return a


def test_bad_output_buffers(panda):
    qs = np.zeros((4, 7))
    with raises(r"out has shape \(4, 6, 6\) but the result needs \(4, 6, 7\)"):
        panda.jacobians(qs, out=np.empty((4, 6, 6)))
    with raises(r"out must be a float64 numpy array of shape \(4, 6, 7\)"):
        panda.jacobians(qs, out=np.empty((4, 6, 7), dtype=np.float32))
    with raises(r"out must be a float64 numpy array of shape \(4, 6, 7\)"):
        panda.jacobians(qs, out=[[0.0] * 7] * 4)
    with raises("out must be C-contiguous and aligned"):
        panda.jacobians(qs, out=np.empty((4, 7, 6)).transpose(0, 2, 1))
    with raises("out must be C-contiguous and aligned"):
        panda.jacobians(qs, out=unaligned((4, 6, 7)))
    frozen = np.empty((4, 6, 7))
    frozen.flags.writeable = False
    with raises("out cannot be written"):
        panda.jacobians(qs, out=frozen)


def test_output_that_shares_memory_with_the_configurations_is_refused(panda):
    # Overlapping views of the same array: numpy's borrow check sees it.
    buf = np.zeros(4 * 42 + 4 * 7)
    with raises("out cannot be written .*Q itself or a view of Q"):
        panda.jacobians(buf[140:168].reshape(4, 7), out=buf[:168].reshape(4, 6, 7))
    # Disjoint parts of one array are fine.
    q = buf[-28:].reshape(4, 7)
    np.testing.assert_array_equal(panda.jacobians(q, out=buf[:168].reshape(4, 6, 7)), panda.jacobians(q.copy()))
    # Two arrays over one buffer with different bases: the address ranges are compared.
    raw = bytearray(8 * (4 * 42))
    out = np.frombuffer(raw, dtype=np.float64).reshape(4, 6, 7)
    q = np.frombuffer(raw, dtype=np.float64)[140:168].reshape(4, 7)
    with raises("out shares memory with Q"):
        panda.jacobians(q, out=out)


def test_unaligned_configurations_are_read_correctly(panda):
    rng = np.random.default_rng(5)
    qs = rng.uniform(panda.lower, panda.upper, size=(6, 7))
    odd = unaligned((6, 7))
    odd[:] = qs
    np.testing.assert_array_equal(panda.jacobians(odd), panda.jacobians(qs))
    np.testing.assert_array_equal(panda.jacobian(unaligned((7,)) + qs[0]), panda.jacobian(qs[0]))


def test_bad_urdf_files(tmp_path):
    missing = tmp_path / "missing.urdf"
    with raises(f"cannot read URDF {missing}"):
        vsa.Robot.from_urdf(str(missing), tip="x")
    broken = tmp_path / "broken.urdf"
    broken.write_text("<robot name='r'><link name='a'></robot>")
    with raises(str(broken)):
        vsa.Robot.from_urdf(str(broken), tip="a")
    with raises(r"unknown tip link 'nope'.*panda_link0"):
        vsa.Robot.from_urdf(str(ROBOTS / "panda.urdf"), tip="nope")
    with raises("unknown base link 'nope'"):
        vsa.Robot.from_urdf(str(ROBOTS / "panda.urdf"), tip="panda_flange", base="nope")
    with raises("no kinematic path"):
        vsa.Robot.from_urdf(str(ROBOTS / "panda.urdf"), tip="panda_link0", base="panda_flange")
    with raises("cannot read URDF"):
        vsa.Robot.from_urdf_string("not xml at all", tip="a")
    with pytest.raises(TypeError, match=r"xml must be the URDF text \(str or UTF-8 bytes\), got int"):
        vsa.Robot.from_urdf_string(3, tip="a")
    with raises("the bytes are not UTF-8 text"):
        vsa.Robot.from_urdf_string(b"<robot \xff", tip="a")
    # Bytes (a file read in binary mode) are the same robot as the text.
    raw = (ROBOTS / "panda.urdf").read_bytes()
    as_bytes = vsa.Robot.from_urdf_string(raw, tip="panda_flange")
    as_text = vsa.Robot.from_urdf_string(raw.decode(), tip="panda_flange")
    np.testing.assert_array_equal(as_bytes.fk(Q0), as_text.fk(Q0))


def test_bad_ik_inputs(panda):
    target = panda.fk(Q0 + 0.3)
    with raises("inverse kinematics did not converge"):
        far = target.copy()
        far[:3, 3] = [3.0, 0.0, 0.5]
        panda.ik(far, Q0)
    with raises(r"pose must have shape \(4, 4\), got \(3, 4\)"):
        panda.ik(target[:3], Q0)
    bad = target.copy()
    bad[3, 0] = 1.0
    with raises("bottom row"):
        panda.ik(bad, Q0)
    bad = target.copy()
    bad[:3, :3] *= 2.0
    with raises("not a rotation"):
        panda.ik(bad, Q0)
    mirrored = target.copy()
    mirrored[:3, 0] *= -1.0
    with raises("not a rotation"):
        panda.ik(mirrored, Q0)
    with raises("q has 3 values"):
        panda.ik(target, np.zeros(3))


J6 = np.vstack([np.eye(6), np.ones((0, 6))])
K6 = np.diag([1000.0, 1000.0, 1000.0, 50.0, 50.0, 50.0])


def test_bad_stiffness_inputs():
    f = vsa.best_joint_stiffness
    asym = K6.copy()
    asym[0, 1] = 5.0
    with raises("k_desired"):
        f(J6, asym, 1.0, 1e5)
    with raises("k_desired"):
        f(J6, -K6, 1.0, 1e5)
    with raises(r"k_desired must have shape \(6, 6\), got \(5, 5\)"):
        f(J6, K6[:5, :5], 1.0, 1e5)
    with raises("k_min > k_max"):
        f(J6, K6, 10.0, 1.0)
    with raises("k_min must be positive"):
        f(J6, K6, 0.0, 1.0)
    with raises("NaN"):
        f(J6, K6, np.nan, 1.0)
    with raises(r"k_min must be a number or an array of 6 values"):
        f(J6, K6, [1.0, 2.0], 1e5)
    with raises("weights"):
        f(J6, K6, 1.0, 1e5, weights=-np.ones((6, 6)))
    with raises(r"weights must have shape \(6, 6\)"):
        f(J6, K6, 1.0, 1e5, weights=np.ones((3, 3)))
    with raises("jacobian must have 1 to 6 rows"):
        f(np.ones((7, 7)), K6, 1.0, 1e5)
    with raises("starts must be a non-negative integer, got -1"):
        f(J6, K6, 1.0, 1e5, starts=-1)
    with raises(r"seed must be an integer from 0 to 2\*\*64 - 1, got -7"):
        f(J6, K6, 1.0, 1e5, seed=-7)
    with raises(r"jacobian\[0, 0\] is NaN"):
        f(np.full((6, 6), np.nan), K6, 1.0, 1e5)
    with raises("jacobian must be a 2-D array"):
        f(np.ones(6), K6, 1.0, 1e5)
