"""Initial object poses relative to the hand, drawn for each grasp-table sample.

Three samplers (``SamplerSpec.kind``):

- ``resting``: one of the object's resting faces on the palm/table, chosen with its
  quasi-static probability (:func:`simplehands.geometry.resting.resting_poses`), a
  uniformly random yaw, and a position uniform in a disk about the palm axis;
- ``disk``: the same (the name stresses the positions);
- ``uniform``: a uniformly random orientation (Haar measure), for drops and for
  kinematic tables that must cover every orientation; the object is then lifted so
  its lowest point touches the plane.

All randomness comes from the ``rng`` of the sample.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from simplehands.geometry.resting import resting_poses
from simplehands.geometry.rotations import quat_from_axis_angle, quat_multiply, random_quat
from simplehands.tables.spec import SamplerSpec


@dataclass(frozen=True, slots=True)
class InitialPose:
    """Where a sample starts.

    Attributes
    ----------
    offset_xy : (2,) float, m
        Position in the palm plane relative to the palm axis.
    quat : (4,) float
        Orientation (w, x, y, z) relative to the hand's palm-up frame / the table.
    face : str
        The resting face (``"uniform"`` for random orientations).
    """

    offset_xy: tuple[float, float]
    quat: tuple[float, float, float, float]
    face: str

    def as_pose(self, height: float) -> list[float]:
        """``[x, y, z, qw, qx, qy, qz]`` with the origin ``height`` above the plane."""
        return [*self.offset_xy, float(height), *self.quat]


def draw_initial_pose(
    obj: object, sampler: SamplerSpec, *, rng: np.random.Generator
) -> InitialPose:
    """Draw one initial pose of ``obj`` according to ``sampler``."""
    # Uniform in the disk: radius ~ R sqrt(u) gives equal density per unit area.
    r = sampler.position_radius * math.sqrt(rng.uniform())
    phi = rng.uniform(0.0, 2.0 * math.pi)
    offset = (r * math.cos(phi), r * math.sin(phi))
    if sampler.kind == "uniform":
        q = random_quat(rng=rng)
        face = "uniform"
    else:
        poses = resting_poses(obj)  # type: ignore[arg-type]
        probs = np.array([p.probability for p in poses], dtype=np.float64)
        if not np.all(np.isfinite(probs)) or probs.sum() <= 0:
            probs = np.ones(len(poses))
        choice = poses[int(rng.choice(len(poses), p=probs / probs.sum()))]
        q = np.asarray(choice.quat, dtype=np.float64)
        face = choice.label
        if sampler.yaw:
            yaw = quat_from_axis_angle(np.array([0.0, 0.0, 1.0]), rng.uniform(0, 2 * math.pi))
            q = quat_multiply(yaw, q)
    qn: NDArray[np.float64] = np.asarray(q, dtype=np.float64) / np.linalg.norm(q)
    return InitialPose(offset, (float(qn[0]), float(qn[1]), float(qn[2]), float(qn[3])), face)
