"""The frozen record of one grasp episode."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

STATUSES = ("ok", "diverged", "timeout")


def _readonly(a: Any) -> NDArray[Any]:
    arr = np.array(a)
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, slots=True)
class GraspOutcome:
    """What one blind grasp ended with.

    Attributes
    ----------
    encoders : (N,) float, rad
        Finger encoder readings after the withdraw settled (resolution and noise of
        the hand spec applied).
    object_poses : (n, 7) float
        Each object's final pose in the hand frame, ``[x, y, z, qw, qx, qy, qz]``, m.
    held : (n,) bool
        Lifted with the hand and touching it, not resting on the floor or bin.
    status : str
        ``ok``, ``diverged`` (NaN, a MuJoCo warning or interpenetration past the
        tolerance) or ``timeout`` (a settle phase hit its time limit).
    steps : int
        MuJoCo steps taken.
    sim_time : float, s
    wall_time : float, s
    detail : str
        Why the status is not ``ok`` (empty when it is).
    object_names : tuple of str
    actuator : float, rad
        The actuator coordinate (motor shaft) at the end; NaN for ``three-spring``.
    contacts : (k, 3) float, m
        Hand-object contact points at the end, in the hand frame.
    wrist_load : float, N
        The wrist's vertical load after the withdraw settled (``Physics.wrist_load``:
        the weight of what is held); NaN after a divergence.
    """

    encoders: NDArray[np.float64]
    object_poses: NDArray[np.float64]
    held: NDArray[np.bool_]
    status: str
    steps: int
    sim_time: float
    wall_time: float
    detail: str = ""
    object_names: tuple[str, ...] = field(default=())
    actuator: float = float("nan")
    contacts: NDArray[np.float64] = field(default_factory=lambda: np.zeros((0, 3)))
    wrist_load: float = float("nan")

    def __post_init__(self) -> None:
        object.__setattr__(self, "encoders", _readonly(np.asarray(self.encoders, np.float64)))
        object.__setattr__(
            self,
            "object_poses",
            _readonly(np.asarray(self.object_poses, np.float64).reshape(-1, 7)),
        )
        object.__setattr__(self, "held", _readonly(np.asarray(self.held, bool)))
        object.__setattr__(
            self, "contacts", _readonly(np.asarray(self.contacts, np.float64).reshape(-1, 3))
        )
        if self.status not in STATUSES:
            raise ValueError(f"status {self.status!r} not in {STATUSES}")

    @property
    def n_held(self) -> int:
        """How many objects are held."""
        return int(np.count_nonzero(self.held))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dict (lists of floats; non-finite values become None in JSON)."""
        return {
            "encoders": self.encoders.tolist(),
            "object_poses": self.object_poses.tolist(),
            "held": self.held.tolist(),
            "n_held": self.n_held,
            "status": self.status,
            "detail": self.detail,
            "steps": self.steps,
            "sim_time": self.sim_time,
            "wall_time": self.wall_time,
            "object_names": list(self.object_names),
            "actuator": self.actuator,
            "contacts": self.contacts.tolist(),
            "wrist_load": self.wrist_load,
        }

    def same_physics(self, other: GraspOutcome) -> bool:
        """Equal in everything but wall time (determinism checks)."""
        return (
            np.array_equal(self.encoders, other.encoders, equal_nan=True)
            and np.array_equal(self.object_poses, other.object_poses, equal_nan=True)
            and np.array_equal(self.held, other.held)
            and (self.status, self.steps, self.sim_time)
            == (other.status, other.steps, other.sim_time)
        )
