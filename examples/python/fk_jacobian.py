"""Forward kinematics and Jacobians of the Panda, beside Pinocchio's when it is installed (pip install pin).

    python examples/python/fk_jacobian.py        # from the repository root
"""

import pathlib

import numpy as np

import vsa_stiffness as vsa

ROOT = pathlib.Path(__file__).resolve().parents[2]
URDF = ROOT / "fixtures" / "robots" / "panda.urdf"

robot = vsa.Robot.from_urdf(str(URDF), tip="panda_flange")
print(robot, robot.joint_names)
q = np.array([0.0, -0.5, 0.0, -2.0, 0.0, 1.5, 0.8])  # rad
pose = robot.fk(q)  # (4, 4), base coordinates, m
print("tool position (m):", pose[:3, 3])
for frame in ("world", "world-aligned", "tool"):
    print(f"Jacobian ({frame}), rows [v; w]:\n{np.array2string(robot.jacobian(q, frame), precision=4)}")

# Many configurations at once: (N, 6, n), in parallel, no Python loop.
Q = np.random.default_rng(0).uniform(robot.lower, robot.upper, size=(10_000, robot.dof))
J = robot.jacobians(Q)
print("jacobians:", J.shape, "largest |J| entry", np.abs(J).max())

# Inverse kinematics back to the pose from another seed.
q_ik = robot.ik(pose, np.clip(q + 0.2, robot.lower, robot.upper))
print("IK error (m):", np.linalg.norm(robot.fk(q_ik)[:3, 3] - pose[:3, 3]))

try:
    import pinocchio as pin
except ImportError:
    print("pinocchio not installed: no comparison")
else:
    model = pin.buildModelFromUrdf(str(URDF))
    data = model.createData()
    fid = model.getFrameId("panda_flange")
    frames = {"world": pin.WORLD, "world-aligned": pin.LOCAL_WORLD_ALIGNED, "tool": pin.LOCAL}
    for name, f in frames.items():
        j_pin = pin.computeFrameJacobian(model, data, q, fid, f)
        print(f"pinocchio {name}: max |difference| = {np.abs(j_pin - robot.jacobian(q, name)).max():.1e}")
