"""Posture and joint stiffness for a tool pose: the nullspace search of the paper's section IV.

    python examples/python/optimize.py           # from the repository root
"""

import pathlib

import numpy as np

import vsa_stiffness as vsa

ROOT = pathlib.Path(__file__).resolve().parents[2]
robot = vsa.Robot.from_urdf(str(ROOT / "fixtures" / "robots" / "lwr4.urdf"), tip="lwr_flange")

pose = np.eye(4)
pose[:3, :3] = np.diag([1.0, -1.0, -1.0])  # tool z pointing down
pose[:3, 3] = [0.45, 0.1, 0.55]            # m
task = vsa.Task(
    pose=pose,
    translational=[500.0, 1500.0, 3000.0],  # N/m along the principal axes
    rotational=[20.0, 60.0, 150.0],         # Nm/rad
    axes_rpy_deg=[0.0, 0.0, 30.0],          # principal axes in the tool frame
    k_min=10.0,
    k_max=1e4,
)
result = vsa.optimize(robot, task, representatives=50, seed=0)
print("q (rad):", np.round(result.q, 4))
print("k (Nm/rad):", np.round(result.k, 1))
print("B = ||K_C - K_CD||_G =", result.objective)
print("errors:", result.errors, "pose error:", result.pose_error)
print(f"{result.representatives} representatives, {result.evaluations} evaluations, {result.elapsed_s:.3f} s")
