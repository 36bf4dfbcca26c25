"""Cartesian stiffness of robots with passively compliant, uncoupled (variable-stiffness) joints.

A thin Python layer over the Rust crates of vsa-stiffness: numpy ``float64`` arrays in and out, SI units
(m, rad, N/m, Nm/rad), twists and wrenches translation first (rows ``[v; w]``), poses as (4, 4) homogeneous
transforms in base coordinates. Bad input raises :class:`VsaError` (a ``ValueError``) with the same one-line
message as the ``vsa`` command; an argument of the wrong type (or a misspelt keyword) raises ``TypeError``.
"""

from typing import Literal, Optional, TypedDict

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


class Errors(TypedDict):
    """The error vector of eq. (11), the ``errors`` of the results (and of ``best_joint_stiffness``): axis
    angles in degrees (``None`` where undefined) and how well each is defined, relative eigenvalue errors as
    fractions, the largest coupling entry."""

    axis_t_deg: Optional[float]
    axis_r_deg: Optional[float]
    axis_t_defined: str
    axis_r_defined: str
    rel_t: float
    rel_r: float
    coupling: float


class PoseError(TypedDict):
    """``OptimizeResult.pose_error``: how far the posture's tool is from the pose (m, rad)."""

    position_m: float
    rotation_rad: float


class Confidence(TypedDict):
    """``OptimizeResult.confidence``: why the posture search stopped and how many of its converged searches
    reached the best."""

    stop: Literal["stalled", "confirmed", "cap"]
    representatives: int
    converged_searches: int
    distinct_optima: int
    best_hits: int


__all__ = [
    "AtlasResult",
    "BestStiffness",
    "Confidence",
    "Errors",
    "OptimizeResult",
    "PlacementResult",
    "PoseError",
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
