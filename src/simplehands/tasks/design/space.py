"""The design space of the study: which hand and episode fields it varies, and how far.

Every parameter is a field of :class:`~simplehands.hands.simple_hand.SimpleHandSpec`
or an episode setting of :class:`~simplehands.hands.registry.HandDesign`; fields not
listed keep ``bin_hand()``'s values. Hand friction starts at 0 (the paper's
frictionless hand) and runs to 1 so the study can say how much friction the bin needs.

Not covered (issue 12 lists them; the episode and the MJCF have no such option yet):
palm shape (a shallow cone), finger placement other than equal spacing, fingertip
shape (a bent tip, a tip radius), the grasp motion (close while descending, squeeze
then lift), and the shake and sweep parameters.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from simplehands.hands.registry import HandDesign
from simplehands.hands.simple_hand import bin_hand


@dataclass(frozen=True, slots=True)
class FloatParam:
    """A float drawn from ``[low, high]`` (SI units, rad)."""

    name: str
    low: float
    high: float
    where: str  # "hand" or "episode"


#: The box the study samples (hand fields, then episode settings).
FLOATS: tuple[FloatParam, ...] = (
    FloatParam("friction", 0.0, 1.0, "hand"),
    FloatParam("palm_radius", 0.035, 0.08, "hand"),
    FloatParam("finger_length", 0.045, 0.10, "hand"),
    FloatParam("finger_radius", 0.003, 0.008, "hand"),
    FloatParam("open_angle", -0.35, 0.15, "hand"),
    FloatParam("close_time", 0.5, 2.5, "hand"),
    FloatParam("finger_stiffness", 0.2, 1.0, "hand"),
    FloatParam("motor_stiffness", 0.01, 0.08, "hand"),
    FloatParam("wrist_force", 1.0, 5.0, "hand"),
    FloatParam("reach_depth", 0.0, 0.045, "episode"),
    FloatParam("sweep_grasp_offset", 0.0, 0.04, "episode"),
)
FINGERS = (3, 5)  # low and high of the finger count (int)
COUPLINGS = ("four-spring", "stall")


def suggest(trial: Any) -> dict[str, Any]:
    """Draw a design's parameters from an optuna trial (a flat dict)."""
    params: dict[str, Any] = {"n_fingers": trial.suggest_int("n_fingers", *FINGERS)}
    for p in FLOATS:
        params[p.name] = trial.suggest_float(p.name, p.low, p.high)
    params["coupling"] = trial.suggest_categorical("coupling", COUPLINGS)
    return params


def design_of(
    params: dict[str, Any], *, name: str = "study", sensing: str = "encoders"
) -> HandDesign:
    """The :class:`HandDesign` of a flat parameter dict (as :func:`suggest` returns).

    Keys that are not parameters are ignored (a study's table carries more columns);
    absent episode settings take ``bin_episode()``'s 20 mm.
    """
    hand_keys = {p.name for p in FLOATS if p.where == "hand"} | {"n_fingers", "coupling"}
    hand = {k: v for k, v in params.items() if k in hand_keys}
    if "n_fingers" in hand:
        hand["n_fingers"] = int(hand["n_fingers"])
    return HandDesign(
        name=name,
        hand=bin_hand(**hand),
        sensing=sensing,
        reach_depth=float(params.get("reach_depth", 0.02)),
        sweep_grasp_offset=float(params.get("sweep_grasp_offset", 0.02)),
        description="a design of the hand design study (simplehands design search)",
        source="study",
    )
