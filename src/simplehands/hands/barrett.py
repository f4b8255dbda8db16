"""The Barrett BH8-280 hand (Sec. 3 of the paper) as a frozen, validated spec.

The paper's Sec. 3 asks whether grasp tables still work when the simple hand's
assumptions are violated: the BarrettHand is stiff, not frictionless, and has 7 DOF of
which 4 are active. This spec is generated from the hand's published figures; no model
file is copied from anywhere.

Published figures used (Barrett Technology, "BarrettHand BH8-280/282 Kinematics, joint
ranges, conversion factors", support.barrett.com/wiki/Hand/280/
KinematicsJointRangesConversionFactors, and "BH8-Series System Components",
support.barrett.com/wiki/Hand/280/SystemComponentList):

* kinematic lengths ``Aw = 25 mm`` (palm centre to the spread axes of fingers 1 and
  2), ``A1 = 50 mm`` (spread axis to the proximal joint; finger 3 sits the same
  distance from the palm centre), ``A2 = 70 mm`` (proximal link), ``A3 = 50 mm``
  (distal link), ``D3 = 9.5 mm`` (fingertip offset, used as the links' half-thickness);
  the page also draws the fingertip link bent by 42 degrees (its Phi_3), which
  ``distal_bend`` can model. **Departure:** the default is a straight fingertip
  (``distal_bend = 0``): with the 42 degree bend the open fingertips point to 16 mm
  from the palm axis, so no top-down grasp could pass around a mug, while the paper's
  Fig. 10 shows the hand closing around one;
* joint ranges: spread 0-180 degrees, proximal 0-140 degrees, distal 0-48 degrees;
* "Two of the fingers, F1 & F2, rotate synchronously and symmetrically about the base
  joint in a spreading action"; each finger's two joints are "driven by a single DC
  brushless servo motor" through the TorqueSwitch: "When the inner link encounters an
  object with sufficient force, it will stop, while the outer link continues to close";
* the distal joint moves with the proximal one through the finger's gear train; we use
  the ratio of the ranges, 48/140, rounded to 1/3 (the kinematic coupling most
  BarrettHand models use);
* the fingertip torque sensor's range, +/- 1 N m at the distal joint ("about 20 N at
  5 cm"), which bounds the motor torque we give the links.

Values marked (tuned) were chosen so that the simulation behaves (stable at its step,
holds a 0.3 kg mug); (real) ones are plausible for the real hand but not from a
datasheet.

Joints (8 hinges, 7 DOF): ``spread_1``, ``spread_2`` (one DOF: an equality keeps them
equal), ``prox_k`` and ``dist_k`` for fingers k = 1, 2, 3. Actuators (4): ``spread`` and
``finger_1..3``. Encoders (7): spread, then (prox, dist) of each finger.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, fields
from typing import Any

from simplehands.errors import ParameterError, check_nonnegative, check_positive, check_range

#: Name a ``--hand`` option uses for this hand.
BARRETT_NAME = "barrett"

DEG = math.pi / 180.0


@dataclass(frozen=True, slots=True)
class BarrettHandSpec:
    """Parameters of the Barrett BH8-280; SI units, radians.

    Parameters
    ----------
    spread_offset : float, m
        Aw: palm centre to the spread axes of fingers 1 and 2.
    knuckle_length : float, m
        A1: spread axis to proximal joint (finger 3: palm centre offset).
    proximal_length, distal_length : float, m
        A2 and A3.
    link_half_thickness : float, m
        Half-thickness of the finger links (D3).
    link_half_width : float, m
        Half-width of the finger links.
    distal_bend : float, rad
        Fixed inward bend of the distal link at distal angle 0 (0 by default; the
        datasheet draws 42 degrees, see the module docstring).
    palm_radius, palm_thickness : float, m
        The palm, modelled as a disk.
    spread_max, proximal_max, distal_max : float, rad
        Upper joint limits (lower limits are 0).
    coupling_ratio : float
        Distal angle per proximal angle while the TorqueSwitch is engaged.
    spread : float, rad
        Spread command of a grasp (0: fingers 1 and 2 side by side, opposing finger 3).
    close_time : float, s
        Motor ramp from open to closed (about 1 s for the BH8 series).
    motor_kp : float, N m/rad
        Stiffness of the position-controlled finger motors ("stiff").
    motor_torque : float, N m
        Torque limit of a finger motor.
    breakaway_torque : float, N m
        TorqueSwitch threshold: the proximal link stops and the motor drives the distal
        one alone once contact loads the proximal link above this.
    friction : float
        Coulomb friction of the hand's surfaces ("moderate").
    link_mass, palm_mass : float, kg
    encoder_resolution : float, rad
    """

    spread_offset: float = 0.025  # (datasheet) Aw
    knuckle_length: float = 0.050  # (datasheet) A1
    proximal_length: float = 0.070  # (datasheet) A2
    distal_length: float = 0.050  # (datasheet) A3
    link_half_thickness: float = 0.0095  # (datasheet) D3
    link_half_width: float = 0.012  # (real) 24 mm wide links
    distal_bend: float = 0.0  # (departure) the datasheet draws 42 degrees; see above
    palm_radius: float = 0.06  # (real) the palm's footprint, about 12 cm across
    palm_thickness: float = 0.02  # (real)
    spread_max: float = 180.0 * DEG  # (datasheet)
    proximal_max: float = 140.0 * DEG  # (datasheet)
    distal_max: float = 48.0 * DEG  # (datasheet)
    coupling_ratio: float = 1.0 / 3.0  # (datasheet ranges) 48/140 ~ 1/3
    spread: float = 0.0  # (real) fingers 1 and 2 side by side opposing finger 3: a
    # cylinder grasp; at 60 degrees finger 3 pushed the mug out between them
    close_time: float = 1.0  # (real) the BH8 closes in about a second
    motor_kp: float = 30.0  # (tuned) stiff: 0.1 rad lag costs 3 N m, beyond the limit
    motor_torque: float = 1.0  # (datasheet) +/- 1 N m at the distal joint
    breakaway_torque: float = 0.4  # (tuned) the TorqueSwitch trips on a firm contact
    friction: float = 0.5  # (real) "moderate": aluminium/rubber on a ceramic mug
    link_mass: float = 0.08  # (real) the hand weighs about 1.2 kg, mostly palm
    palm_mass: float = 0.7  # (real)
    encoder_resolution: float = 2.0 * math.pi / 4096.0  # (real) 12-bit joint sensing

    def __post_init__(self) -> None:
        for name in (
            "spread_offset",
            "knuckle_length",
            "proximal_length",
            "distal_length",
            "link_half_thickness",
            "link_half_width",
            "palm_radius",
            "palm_thickness",
            "spread_max",
            "proximal_max",
            "distal_max",
            "coupling_ratio",
            "close_time",
            "motor_kp",
            "motor_torque",
            "breakaway_torque",
            "link_mass",
            "palm_mass",
        ):
            object.__setattr__(self, name, check_positive(name, getattr(self, name)))
        for name in ("friction", "encoder_resolution"):
            object.__setattr__(self, name, check_nonnegative(name, getattr(self, name)))
        object.__setattr__(
            self, "distal_bend", check_range("distal_bend", self.distal_bend, 0.0, 0.5 * math.pi)
        )
        object.__setattr__(self, "spread", check_range("spread", self.spread, 0.0, self.spread_max))
        if self.spread_max > math.pi + 1e-12:
            raise ParameterError("spread_max", self.spread_max, "at most pi (180 degrees)")
        if self.breakaway_torque >= self.motor_torque:
            raise ParameterError(
                "breakaway_torque",
                self.breakaway_torque,
                f"less than motor_torque ({self.motor_torque:g} N m), or it never trips",
            )

    # ------------------------------------------------------------ kinematics
    @property
    def finger_names(self) -> tuple[str, ...]:
        return ("finger_1", "finger_2", "finger_3")

    @property
    def joint_names(self) -> tuple[str, ...]:
        """The 8 hinge joints, spread first."""
        return ("spread_1", "spread_2", "prox_1", "dist_1", "prox_2", "dist_2", "prox_3", "dist_3")

    @property
    def encoder_names(self) -> tuple[str, ...]:
        """The 7 encoders: the spread (one DOF) and each finger's two joints."""
        return ("spread", "prox_1", "dist_1", "prox_2", "dist_2", "prox_3", "dist_3")

    @property
    def motor_max(self) -> float:
        """Final motor command in proximal-joint units (rad): full proximal travel plus
        the distal travel left after coupling, so a broken-away finger still closes."""
        return self.proximal_max + self.distal_max

    # ------------------------------------------------------------ round trips
    def to_dict(self) -> dict[str, Any]:
        """Plain-type dict (SI, rad) with ``model: "barrett"`` so tables can tell."""
        return {"model": BARRETT_NAME, **asdict(self)}

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> BarrettHandSpec:
        """Build from a dict (``model`` key optional); unknown keys are an error."""
        if not isinstance(data, dict):
            raise ParameterError("hand", data, "a table (dict) of hand parameters")
        data = dict(data)
        model = data.pop("model", BARRETT_NAME)
        if model != BARRETT_NAME:
            raise ParameterError("hand.model", model, f"'{BARRETT_NAME}'")
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(data) - known)
        if unknown:
            raise ParameterError("hand", unknown[0], f"one of {', '.join(sorted(known))}")
        return cls(**data)


def is_barrett_dict(data: dict[str, Any]) -> bool:
    """Whether a stored hand dict describes a Barrett hand."""
    return isinstance(data, dict) and data.get("model") == BARRETT_NAME
