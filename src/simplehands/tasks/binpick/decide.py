"""The decision after a withdraw: keep the grasp or put it back, from the hand's own readings.

A :class:`Decider` sees what the hand measured (encoders, actuator, wrist load) and
nothing else: never the simulator's truth, which only
:mod:`~simplehands.tasks.binpick.score` reads.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray


@dataclass(frozen=True, slots=True)
class Decision:
    """What the localizer said of one grasp.

    Attributes
    ----------
    count : int
        0, 1 or 2 (two or more parts).
    pose_class : int
        The recognized pose class (-1: none).
    confidence : float
        Calibrated confidence of the accept.
    ambiguous : bool
        Two classes share the neighbours' votes.
    accept : bool
        Keep the part (one part, a recognized pose, confident).
    pose : (7,) float
        The estimated pose in the hand frame (m, wxyz); NaN without a class.
    """

    count: int
    pose_class: int
    confidence: float
    ambiguous: bool
    accept: bool
    pose: NDArray[np.float64]


@dataclass(frozen=True, slots=True)
class Decider:
    """Accept or reject grasps with a fitted :class:`~simplehands.localize.Localizer`."""

    model: Any

    def features(self, att: Any) -> NDArray[np.float64]:
        """The localizer's feature vector of an attempt (as its table's were made)."""
        if self.model.settings.use_load:
            return np.asarray(att.features_with_load())
        if self.model.n_features == att.features.size:
            return np.asarray(att.features)
        return np.asarray(att.encoders)

    def decide(self, att: Any) -> Decision:
        """The decision on one withdrawn grasp (``att``: a ``sim.session`` attempt)."""
        pred = self.model.localize(self.features(att)[None, :])
        p = pred.row(0)
        return Decision(
            count=p["count"],
            pose_class=p["pose_class"],
            confidence=p["confidence"],
            ambiguous=p["ambiguous"],
            accept=p["accept"],
            pose=np.asarray(pred.pose[0], dtype=np.float64),
        )
