"""One attempt's record: what was done, what the hand read, what was decided, the truth.

:class:`AttemptRecord` is frozen and typed; :meth:`AttemptRecord.to_dict` gives the
JSON-ready dict that ``results.json`` and the journal hold (the same keys, in the same
order, as the campaigns before it wrote), and :meth:`AttemptRecord.from_dict` reads one
back, so a saved campaign can be re-scored (:func:`~simplehands.tasks.binpick.score.rescore`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from simplehands.tasks.binpick.score import Outcome

#: The keys every record starts with: where and how the attempt was made, what the
#: hand read (``to_dict`` order).
_ACT_KEYS = (
    "strategy",
    "bin",
    "trial",
    "attempt",
    "xy",
    "shake",
    "sweep",
    "status",
    "detail",
    "closes",
    "bin_state",
    "n_in_bin",
    "n_held",
    "encoders",
    "actuator",
    "wrist_load",
)
#: Then, for an attempt with a decision: the localizer's reading and the outcome.
_DECISION_KEYS = ("count", "pose_class", "true_class", "confidence", "ambiguous", "accept")


@dataclass(frozen=True, slots=True)
class AttemptRecord:
    """One attempt of a campaign.

    Attributes
    ----------
    strategy : str
    bin, trial, attempt : int
        The bin, the campaign's trial, and the attempt within it (1-based).
    xy : (2,) float, m
        Where the hand grasped (world frame, bin centre at the origin).
    shake, sweep : bool
        The preparation.
    status : str
        The episode's status (``"diverged"``: no reading, no decision).
    detail : str
    closes : int
        Times the hand closed (given-up grasps of ``regrasp`` included).
    bin_state : str
        Digest of the bin's dropped poses (equal digests, equal bins).
    n_in_bin, n_held : int
        Parts in the bin before the attempt, and held after the withdraw (truth).
    encoders : (N,) float, rad
    actuator : float, rad
    wrist_load : float, N
    count, pose_class : int
        The localizer's count and pose class (-1: none).
    true_class : int
        The held part's true pose class (-1: not one part, or a pose no class covers).
    confidence : float or None
    ambiguous : bool or None
    accept : bool
    outcome : Outcome or str
        Stored as an :class:`~simplehands.tasks.binpick.score.Outcome`; saved as its
        plain string.
    held_pose : (7,) float or None
        The held part's true pose in the hand frame (m, wxyz), when one part is held.
    pose_error_mm, pose_error_deg : float or None
        An accepted single part's pose error, modulo symmetry.
    sim_time : float, s
        Simulated time of the attempt and of taking the part or putting it back.
    """

    strategy: str
    bin: int
    trial: int
    attempt: int
    xy: list[float]
    shake: bool
    sweep: bool
    status: str
    detail: Any
    closes: int
    bin_state: str
    n_in_bin: int
    n_held: int
    encoders: list[float]
    actuator: Any
    wrist_load: Any
    accept: bool
    outcome: Outcome
    count: int
    sim_time: float
    pose_class: int | None = None
    true_class: int | None = None
    confidence: float | None = None
    ambiguous: bool | None = None
    held_pose: list[float] | None = None
    pose_error_mm: float | None = None
    pose_error_deg: float | None = None

    def __post_init__(self) -> None:
        # A saved record reads back plain strings; an unknown one is a ValueError.
        object.__setattr__(self, "outcome", Outcome(self.outcome))

    @property
    def diverged(self) -> bool:
        """The attempt diverged: no reading, no decision."""
        return self.status == "diverged"

    def to_dict(self) -> dict[str, Any]:
        """The record as saved (the keys of an attempt without a decision left out)."""
        d = {k: getattr(self, k) for k in _ACT_KEYS}
        if self.diverged:
            return d | {
                "outcome": str(self.outcome),
                "accept": self.accept,
                "count": self.count,
                "sim_time": self.sim_time,
            }
        d |= {k: getattr(self, k) for k in _DECISION_KEYS}
        d["outcome"] = str(self.outcome)
        if self.held_pose is not None:
            # The truth, kept so that a campaign can be re-scored offline.
            d["held_pose"] = self.held_pose
        if self.pose_error_mm is not None:
            d |= {"pose_error_mm": self.pose_error_mm, "pose_error_deg": self.pose_error_deg}
        d["sim_time"] = self.sim_time
        return d

    @classmethod
    def from_dict(cls, d: Mapping[str, Any]) -> AttemptRecord:
        """A saved record read back (``results.json``, the journal)."""
        return cls(**{k: d[k] for k in cls.__dataclass_fields__ if k in d})
