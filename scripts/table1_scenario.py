"""The task of a Table I row rebuilt from its scenario file, so that recompute_table1.py takes nothing of the
task from the project's output: K_CD from the principal axes and eigenvalues, the joint stiffness bounds, the
target pose and G of eq. (17) of the paper (the scenario files name no other weights).

Needs Python 3.11 or later (tomllib); with an older Python, `rebuild` returns None and the rows' own values
are used (the script says so).
"""

import math

import numpy as np

try:
    import tomllib
except ImportError:  # Python < 3.11
    tomllib = None


def paper_eq17():
    """G of eq. (17): 3 on the translational diagonal, 30 off it; 10 on the rotational diagonal, 100 off it;
    3 on the coupling blocks."""
    g = np.full((6, 6), 3.0)
    g[:3, :3], g[3:, 3:] = 30.0, 100.0
    g[range(3), range(3)], g[range(3, 6), range(3, 6)] = 3.0, 10.0
    return g


def rebuild(root, row, rpy_matrix):
    """(K_CD, k_min, k_max, target position, target rotation, G) of the row's scenario file, or None without
    tomllib. `rpy_matrix(r, p, y)` is the caller's URDF roll-pitch-yaw rotation (Rz Ry Rx)."""
    if tomllib is None:
        return None
    with open(root / row["scenario"], "rb") as f:
        s = tomllib.load(f)
    st, pose = s["stiffness"], s["pose"]
    if st.get("frame", "tool") != row["frame"]:
        raise ValueError(f"{row['scenario']}: stiffness frame {st.get('frame')!r}, the row says {row['frame']!r}")
    if "weights" in s:
        raise ValueError(f"{row['scenario']}: [weights] is not rebuilt here; only G of eq. (17) is")
    r = rpy_matrix(*(math.radians(x) for x in st["axes_rpy_deg"]))
    kd = np.zeros((6, 6))
    kd[:3, :3] = r @ np.diag(st["translational"]) @ r.T
    kd[3:, 3:] = r @ np.diag(st["rotational"]) @ r.T
    n = len(row["q"])
    k_min, k_max = np.full(n, float(s["joints"]["k_min"])), np.full(n, float(s["joints"]["k_max"]))
    rotation = rpy_matrix(*(math.radians(x) for x in pose["rotation_rpy_deg"]))
    return kd, k_min, k_max, np.asarray(pose["position"], float), rotation, paper_eq17()
