"""The quasi-static detector: "let the gripper and object(s) settle" (Sec. 1.1).

Frictionless objects never come to rest (a sphere squeezed out of the hand slides on a
frictionless floor for ever, FACTS.md), so settling is judged on the hand and on what
it touches: every finger and actuator speed, the wrist speed, and the speed of every
object in contact with the hand must stay under their thresholds for a dwell time.
The detector is sampled once per control chunk; it never looks at MuJoCo itself.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from simplehands.errors import check_positive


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
    timeout : float, s
        Give up after this long (the episode's status becomes ``timeout``).
    """

    joint_speed: float = 0.02  # (tuned) ~1 degree/s: the encoders no longer change
    linear_speed: float = 0.002  # (tuned) 2 mm/s
    dwell: float = 0.12  # (tuned) three 40 ms control chunks
    timeout: float = 2.0  # (tuned) a grasp settles in well under a second

    def __post_init__(self) -> None:
        for name in ("joint_speed", "linear_speed", "dwell", "timeout"):
            object.__setattr__(self, name, check_positive(name, getattr(self, name)))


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

    def update(self, time: float, joint_speed: float, linear_speed: float) -> bool:
        """Record the maximum speeds at ``time``; True once settled for the dwell time."""
        c = self.criteria
        if time < self.start:
            return False
        if joint_speed <= c.joint_speed and linear_speed <= c.linear_speed:
            if self._still_since is None:
                self._still_since = time
            return time - self._still_since >= c.dwell - 1e-12
        self._still_since = None
        return False

    def timed_out(self, time: float) -> bool:
        """True once the window has been open for longer than the timeout."""
        return time - self.start > self.criteria.timeout
