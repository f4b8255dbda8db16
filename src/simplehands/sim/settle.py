"""The quasi-static detector: "let the gripper and object(s) settle" (Sec. 1.1).

Frictionless objects never come to rest (a sphere squeezed out of the hand slides on a
frictionless floor for ever, measured), so settling is judged on the hand and on what
it touches: every finger and actuator speed, the wrist speed, and the speed of every
object in contact with the hand must stay under their thresholds for a dwell time.

A part held in a still hand can keep spinning about its axis, or one touching the
fingers from outside can keep rolling, for longer than the timeout; what a grasp
reports (the encoders, the palm pose, what the still hand holds) no longer changes.
So the hand alone being still for the longer ``hand_dwell`` also ends the wait.
The detector is sampled once per control chunk; it never looks at MuJoCo itself.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
from numpy.typing import NDArray

from simplehands.errors import ParameterError, check_positive

#: ``fill(angles, xyz, touch)``: writes a settle sample (``Physics.settle_fill``).
SampleFill = Callable[[NDArray[np.float64], NDArray[np.float64], NDArray[np.bool_]], None]


@dataclass(frozen=True, slots=True)
class SettleCriteria:
    """Thresholds of the quasi-static detector.

    Parameters
    ----------
    joint_speed : float, rad/s
        Largest finger, shaft and wrist-yaw speed counted as still.
    linear_speed : float, m/s
        Largest wrist speed and touching-object speed counted as still.
    dwell : float, s
        How long everything must stay still.
    hand_dwell : float, s
        How long the hand alone (joints and wrist) must stay still when a touching
        object still moves; one above ``timeout`` waits for the objects as well.
    timeout : float, s
        Give up after this long (the episode's status becomes ``timeout``).
    """

    joint_speed: float = 0.02  # (tuned) ~1 degree/s: the encoders no longer change
    linear_speed: float = 0.002  # (tuned) 2 mm/s
    dwell: float = 0.12  # (tuned) three 40 ms control chunks
    timeout: float = 2.0  # (tuned) a grasp settles in well under a second
    # (tuned) ten 40 ms chunks: at 0.02 rad/s the encoders move < 8 mrad over it, and
    # the measured creep of a still hand is far less (docs/guide/performance.md)
    hand_dwell: float = 0.4

    def __post_init__(self) -> None:
        for name in ("joint_speed", "linear_speed", "dwell", "timeout", "hand_dwell"):
            object.__setattr__(self, name, check_positive(name, getattr(self, name)))
        if self.hand_dwell < self.dwell:
            raise ParameterError("hand_dwell", self.hand_dwell, f"at least dwell={self.dwell!r}")


@dataclass(slots=True)
class SettleDetector:
    """Feed it speeds at increasing times; it says when the system has settled.

    Parameters
    ----------
    criteria : SettleCriteria
    start : float, s
        Simulated time at which the detection window opens (e.g. the end of the
        actuator ramp).
    """

    criteria: SettleCriteria
    start: float
    _still_since: float | None = field(default=None, init=False)
    _hand_still_since: float | None = field(default=None, init=False)

    def update(
        self,
        time: float,
        joint_speed: float,
        linear_speed: float,
        hand_linear_speed: float | None = None,
    ) -> bool:
        """Record the maximum speeds at ``time``; True once settled.

        ``linear_speed`` covers the wrist and the touching objects;
        ``hand_linear_speed`` the wrist alone (default: ``linear_speed``). Settled:
        everything still for ``dwell``, or the hand still for ``hand_dwell``.
        """
        c = self.criteria
        if time < self.start:
            return False
        hand = linear_speed if hand_linear_speed is None else hand_linear_speed
        if joint_speed <= c.joint_speed and hand <= c.linear_speed:
            if self._hand_still_since is None:
                self._hand_still_since = time
        else:
            self._hand_still_since = None
        if joint_speed <= c.joint_speed and linear_speed <= c.linear_speed:
            if self._still_since is None:
                self._still_since = time
        else:
            self._still_since = None
        eps = 1e-12
        if self._still_since is not None and time - self._still_since >= c.dwell - eps:
            return True
        since = self._hand_still_since
        return since is not None and time - since >= c.hand_dwell - eps

    def timed_out(self, time: float) -> bool:
        """True once the window has been open for longer than the timeout."""
        return time - self.start > self.criteria.timeout


class ChunkSpeeds:
    """Mean speeds over a chunk from two settle samples, in preallocated arrays.

    Speeds are displacements between two samples divided by the time between them:
    mean speeds, which frictional stick-slip chatter (instantaneous spikes of 0.1
    rad/s while the encoders creep by microradians) does not keep above the
    thresholds. An object counts only if it touches the hand at both samples. The
    two samples alternate between two buffers, so that a control chunk costs a few
    numpy calls on small arrays and allocates nothing (the lean loop of issue 14).

    Parameters
    ----------
    n_angles, n_objects : int
        Hinges of the hand and objects of the scene.
    fill : callable
        ``fill(angles, xyz, touch)`` writes the current sample (``Physics.settle_fill``).
    """

    __slots__ = ("_abs", "_cur", "_diff", "_fill", "_r2", "_sq", "_touch", "_valid", "_x")

    def __init__(self, n_angles: int, n_objects: int, fill: SampleFill) -> None:
        self._fill = fill
        size = n_angles + 3 * (n_objects + 1)
        self._x = (np.empty(size), np.empty(size))
        self._touch = (np.empty(n_objects + 2, bool), np.empty(n_objects + 2, bool))
        self._diff = np.empty(size)
        self._abs = self._diff[:n_angles].copy()
        self._sq = np.empty((n_objects + 1, 3))
        self._r2 = np.empty(n_objects + 1)
        self._valid = np.empty(n_objects + 1, bool)
        self._cur = 0
        self.sample()

    def sample(self) -> None:
        """Take a sample; it becomes the later of the two."""
        self._cur ^= 1
        x, n_a = self._x[self._cur], len(self._abs)
        self._fill(x[:n_a], x[n_a:].reshape(-1, 3), self._touch[self._cur])

    def speeds(self, dt: float, joint_still: float) -> tuple[float, float, float]:
        """Sample, and the largest speeds since the previous sample.

        Parameters
        ----------
        dt : float, s
            Time since the previous sample.
        joint_still : float, rad/s
            Above this joint speed the linear speeds are not computed (``inf``): a
            moving hand has not settled, whatever the objects do.

        Returns
        -------
        joint, linear, hand_linear : float
            The largest hinge speed (rad/s), the largest of the palm's and the
            touching objects' speeds, and the palm's (m/s).
        """
        self.sample()
        new, n_a = self._cur, len(self._abs)
        diff = self._diff
        np.subtract(self._x[new], self._x[new ^ 1], out=diff)
        np.abs(diff[:n_a], out=self._abs)
        joint = float(self._abs.max()) / dt
        if joint > joint_still:
            return joint, math.inf, math.inf
        sq, r2, valid = self._sq, self._r2, self._valid
        step = diff[n_a:].reshape(-1, 3)
        np.multiply(step, step, out=sq)
        sq.sum(axis=1, out=r2)  # row 0: the palm, then the objects
        n1 = len(r2)
        np.logical_and(self._touch[new][:n1], self._touch[new ^ 1][:n1], out=valid)
        np.multiply(r2, valid, out=r2)
        return joint, math.sqrt(float(r2.max())) / dt, math.sqrt(float(r2[0])) / dt
