"""How a grasp episode is run: :class:`EpisodeSpec` and the bin task's :func:`bin_episode`.

The settings of :func:`simplehands.sim.episode.run_grasp` and of the phase functions
(``reach``, ``close``, ``withdraw``, ``release``, ``reopen``); both names are also
importable from :mod:`simplehands.sim.episode` and :mod:`simplehands.sim`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

from simplehands.errors import (
    ParameterError,
    check_finite,
    check_int_range,
    check_nonnegative,
    check_positive,
)
from simplehands.sim.settle import SettleCriteria

#: The controller's period (s), the same at every MuJoCo step: servo targets are
#: speeds that MuJoCo integrates inside the chunk. (tuned)
CONTROL_PERIOD = 0.04


@dataclass(frozen=True, slots=True)
class EpisodeSpec:
    """How a grasp episode is run.

    Parameters
    ----------
    reach_speed : float, m/s
        Approach speed of the palm-down hand.
    press : float, m
        After the first contact the approach target goes this far past it, so the
        force-limited wrist pushes with its full ``wrist_force``.
    lift_height, lift_speed : float, m and m/s
        The withdraw.
    settle : SettleCriteria
        The quasi-static detector, used after the close and after the withdraw.
    chunk_steps : int, optional
        MuJoCo steps between controller actions; ``None`` (the default) keeps the
        control period ``CONTROL_PERIOD`` (40 ms) at whatever step the scene has
        (:meth:`steps_per_chunk`).
    penetration_tol : float, m
        Interpenetration deeper than this is a divergence.
    bin_settle_time : float, s
        How long dropped bin objects fall and settle before the grasp.
    shake, sweep : bool
        Preparatory actions of Sec. 1.1 (bin scene only).
    reach_depth : float, m, optional
        Reach down to this palm height (world z) whatever is touched on the way, the
        force-limited wrist yielding where it is blocked; ``None`` stops at the first
        contact.
    grasp_xy : (2,) float, m, optional
        World (x, y) of the palm centre for the blind grasp of :func:`run_grasp`;
        ``None`` grasps where the preparation leaves the hand: above the object
        (table), the bin centre, or the heap at the end of a sweep.
    grasp_yaw : float, rad
        Wrist yaw of the grasp (about world z).
    sweep_grasp_offset : float, m
        After a sweep, how far from the sweep's end toward the bin centre (+x) the
        grasp of :func:`run_grasp` goes when ``grasp_xy`` is ``None``.
    sweep_speed : float, m/s, optional
        Speed of the sweep's moves; ``None``: ``reach_speed``.
    close_time : float, s, optional
        Duration of the closing actuators' ramp; ``None`` takes the hand's
        ``close_time``.
    """

    reach_speed: float = 0.2  # (real) a careful approach
    press: float = 0.02  # (tuned) 20 mm x 1000 N/m saturates the 5 N wrist
    lift_height: float = 0.1  # (real) clear of a 6 cm bin wall
    lift_speed: float = 0.2  # (real)
    settle: SettleCriteria = field(default_factory=SettleCriteria)
    chunk_steps: int | None = None
    penetration_tol: float = 0.01  # (tuned) a dropped object dents the floor ~2 mm
    bin_settle_time: float = 1.0  # (tuned) a 10-object drop stops bouncing in < 1 s
    shake: bool = False
    sweep: bool = False
    reach_depth: float | None = None
    grasp_xy: tuple[float, float] | None = None
    grasp_yaw: float = 0.0
    sweep_grasp_offset: float = 0.0  # (paper) Fig. 3: the grasp follows the sweep
    sweep_speed: float | None = None
    close_time: float | None = None

    def __post_init__(self) -> None:
        if isinstance(self.settle, dict):  # from a table spec's or a config's episode
            try:
                object.__setattr__(self, "settle", SettleCriteria(**self.settle))
            except TypeError as exc:
                raise ParameterError(
                    "settle", self.settle, f"SettleCriteria fields ({exc})"
                ) from None
        if not isinstance(self.settle, SettleCriteria):
            raise ParameterError("settle", self.settle, "a SettleCriteria or a dict of its fields")
        for name in ("reach_speed", "lift_height", "lift_speed", "penetration_tol"):
            object.__setattr__(self, name, check_positive(name, getattr(self, name)))
        for name in ("press", "bin_settle_time"):
            object.__setattr__(self, name, check_nonnegative(name, getattr(self, name)))
        if self.chunk_steps is not None:
            steps = check_int_range("chunk_steps", self.chunk_steps, 1)
            object.__setattr__(self, "chunk_steps", steps)
        if self.reach_depth is not None:
            object.__setattr__(
                self, "reach_depth", check_nonnegative("reach_depth", self.reach_depth)
            )
        if self.grasp_xy is not None:
            xy = tuple(float(v) for v in self.grasp_xy)
            if len(xy) != 2 or not all(math.isfinite(v) for v in xy):
                raise ParameterError("grasp_xy", self.grasp_xy, "two finite numbers (m)")
            object.__setattr__(self, "grasp_xy", xy)
        for name in ("sweep_speed", "close_time"):
            if getattr(self, name) is not None:
                object.__setattr__(self, name, check_positive(name, getattr(self, name)))
        object.__setattr__(self, "grasp_yaw", check_finite("grasp_yaw", self.grasp_yaw))
        object.__setattr__(
            self, "sweep_grasp_offset", check_finite("sweep_grasp_offset", self.sweep_grasp_offset)
        )

    @property
    def effective_sweep_speed(self) -> float:
        """The sweep's speed (m/s): ``sweep_speed``, else ``reach_speed``."""
        return self.reach_speed if self.sweep_speed is None else self.sweep_speed

    def steps_per_chunk(self, timestep: float) -> int:
        """MuJoCo steps per control chunk at ``timestep`` (s): ``chunk_steps`` if set,
        else ``CONTROL_PERIOD`` in whole steps (20 at 2 ms, 40 at 1 ms)."""
        if self.chunk_steps is not None:
            return self.chunk_steps
        return max(1, round(CONTROL_PERIOD / timestep))


def bin_episode(**overrides: Any) -> EpisodeSpec:
    """The episode that goes with :func:`simplehands.hands.simple_hand.bin_hand`.

    The wrist aims the palm at ``reach_depth`` = 20 mm above the bin floor whatever it
    touches on the way, so the light (force-limited) wrist settles the palm onto the
    parts while the fingertips close along the floor (docs/derivations/capture.md);
    after a sweep the grasp goes 20 mm in from the sweep's end. (tuned)
    """
    # (tuned, with the hand of bin_hand() in one random search, docs/derivations/
    # capture.md) a 20 mm reach depth lets the light wrist settle the palm onto the
    # parts; after a sweep the grasp goes 20 mm in from the sweep's end.
    # (measured, docs/guide/performance.md) the faster bin grasp of issue 14: reach
    # at 0.4 m/s (the sweep stays at 0.2 m/s), a 0.75 s closing ramp, a 70 mm lift
    # at 0.4 m/s (the held test needs 35 mm off the floor), a still hand ends a
    # settle after 0.2 s (five chunks): 200 grasps a strategy held 0 / 1 / 2+ parts
    # inside the 95 % intervals of the slower episode's.
    fast: dict[str, Any] = {
        "reach_speed": 0.4,
        "sweep_speed": 0.2,  # a faster sweep changed the heaps (more single captures)
        "close_time": 0.75,
        "lift_height": 0.07,
        "lift_speed": 0.4,
        "settle": SettleCriteria(hand_dwell=0.2),
    }
    return EpisodeSpec(**{"reach_depth": 0.02, "sweep_grasp_offset": 0.02, **fast, **overrides})
