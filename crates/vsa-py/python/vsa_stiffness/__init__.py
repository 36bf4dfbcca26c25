"""Cartesian stiffness of robots with passively compliant, uncoupled (variable-stiffness) joints.

A thin Python layer over the Rust crates of vsa-stiffness: numpy ``float64`` arrays in and out, SI units
(m, rad, N/m, Nm/rad), twists and wrenches translation first (rows ``[v; w]``), poses as (4, 4) homogeneous
transforms in base coordinates. Bad input raises :class:`VsaError` (a ``ValueError``) with the same one-line
message as the ``vsa`` command.
"""

from ._vsa_stiffness import (
    AtlasResult,
    BestStiffness,
    OptimizeResult,
    PlacementResult,
    Robot,
    StiffnessResult,
    Task,
    View,
    VsaError,
    __version__,
    atlas,
    best_joint_stiffness,
    grid,
    optimize,
    place,
    shard,
    stiffness,
    view,
)

__all__ = [
    "AtlasResult",
    "BestStiffness",
    "OptimizeResult",
    "PlacementResult",
    "Robot",
    "StiffnessResult",
    "Task",
    "View",
    "VsaError",
    "__version__",
    "atlas",
    "best_joint_stiffness",
    "grid",
    "optimize",
    "place",
    "shard",
    "stiffness",
    "view",
]
