"""The stiffness atlas of one height of the LWR4's workspace, and a heat map if matplotlib is installed.

    python examples/python/atlas.py [atlas.png]
"""

import pathlib
import sys

import numpy as np

import vsa_stiffness as vsa

ROOT = pathlib.Path(__file__).resolve().parents[2]
robot = vsa.Robot.from_urdf(str(ROOT / "fixtures" / "robots" / "lwr4.urdf"), tip="lwr_flange")
task = vsa.Task.from_toml(str(ROOT / "fixtures" / "tasks" / "lwr4_paper_like.toml"))  # orientation, stiffness

nx, ny = 12, 10
points = vsa.grid((0.2, 0.7, nx), (-0.4, 0.4, ny), 0.5)  # x fastest, m
result = vsa.atlas(robot, task, points, representatives=6)
rel = result.relative_objective  # B / ||K_CD||_G, NaN where the pose is unreachable
print(f"{result.reachable.sum()} of {len(result)} points reachable; best B / ||K_CD||_G = {np.nanmin(rel):.4f} "
      f"at {points[np.nanargmin(rel)]} m; {int((result.minima > 1).sum())} points with several local minima")

try:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    print("matplotlib is not installed: no heat map")
else:
    fig, ax = plt.subplots(figsize=(5, 4))
    image = ax.imshow(rel.reshape(ny, nx), origin="lower", extent=(0.2, 0.7, -0.4, 0.4), cmap="viridis")
    fig.colorbar(image, label="B / ||K_CD||_G")
    ax.set_xlabel("x (m, base frame)")
    ax.set_ylabel("y (m, base frame)")
    ax.set_title("LWR4 stiffness atlas at z = 0.5 m")
    out = sys.argv[1] if len(sys.argv) > 1 else "atlas.png"
    fig.savefig(out, dpi=120, bbox_inches="tight")
    print(f"wrote {out}")
