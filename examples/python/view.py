"""A 3-D view of the best posture for a task: robot, desired and obtained stiffness, the numbers.

    python examples/python/view.py [view.html]      # then open the file in a browser (works offline)

In Jupyter, `vsa.view(robot, task)` as the last line of a cell shows the view inline.
"""

import pathlib
import sys

import vsa_stiffness as vsa

ROOT = pathlib.Path(__file__).resolve().parents[2]
robot = vsa.Robot.from_urdf(str(ROOT / "fixtures" / "robots" / "lwr4.urdf"), tip="lwr_flange")
task = vsa.Task.from_toml(str(ROOT / "fixtures" / "tasks" / "lwr4_paper_like.toml"))

result = vsa.optimize(robot, task, representatives=20)
view = vsa.view(robot, task, result)  # sliders over the local optima and along the self-motion
out = pathlib.Path(sys.argv[1] if len(sys.argv) > 1 else "view.html")
view.save(out)
best = view.scene["states"][view.scene["initial"]]
print(f"wrote {out}: B = {best['b']:.3f}, B / ||K_CD||_G = {best['b_relative']:.4f}, "
      f"{len(view.scene['states'])} postures")
