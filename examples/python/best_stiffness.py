"""The best joint stiffness for a desired Cartesian stiffness at a fixed posture (eq. 12 of the paper).

    python examples/python/best_stiffness.py     # from the repository root
"""

import pathlib

import numpy as np

import vsa_stiffness as vsa

ROOT = pathlib.Path(__file__).resolve().parents[2]
robot = vsa.Robot.from_urdf(str(ROOT / "fixtures" / "robots" / "lwr4.urdf"), tip="lwr_flange")
q = np.array([0.1, 0.5, -0.2, -1.2, 0.3, 0.8, 0.0])

# Library level: a Jacobian and a desired stiffness in the same frame (here the tool frame).
J = robot.jacobian(q, frame="tool")
K_desired = np.diag([500.0, 1500.0, 3000.0, 20.0, 60.0, 150.0])  # N/m, Nm/rad
best = vsa.best_joint_stiffness(J, K_desired, k_min=10.0, k_max=1e4)  # weights of eq. (17)
print("k (Nm/rad):", np.round(best.k, 2))
print("||K_C - K_CD||_G =", best.objective, "bounds:", best.active_bounds)
print("errors of eq. (11):", best.errors)

# Task level: the same as `vsa stiffness --task fixtures/tasks/lwr4_paper_like.toml`.
task = vsa.Task.from_toml(str(ROOT / "fixtures" / "tasks" / "lwr4_paper_like.toml"))
r = vsa.stiffness(robot, q, task)
print("task file:", r.objective, r.method, r.to_dict()["errors"])
