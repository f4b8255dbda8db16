"""The simple hand of the paper's Sec. 1.1 (Fig. 2) as a frozen, validated spec.

A disk palm of radius ``palm_radius`` (R, the distance from the palm centre to every
finger pivot); N rigid cylindrical fingers on revolute joints at the palm rim, closing
toward the centre; an encoder per finger; all fingers compliantly coupled to one
actuator (Sec. 2.2), in one of three ways:

``four-spring`` (default)
    A stiff finger spring k_f between each finger and one shared actuator coordinate
    (the motor shaft), the shaft driven through a soft spring k_m whose offset moves to
    a large value: "a very soft actuator spring with a very large offset provides a
    reasonable approximation of a stalling actuator" (Sec. 2.2, Fig. 8).
``stall``
    The same finger springs, the shaft driven by a stiff servo whose torque saturates at
    ``stall_torque``: "driving the actuator until a threshold force is exceeded".
``three-spring``
    Each finger its own spring k_f with offset ``finger_offset`` (theta_0); pi/2 gives
    the paper's "large offsets" of Figs. 5-7 (the springs would close the fingers onto
    the palm).

Angles are radians; theta = 0 points along the palm normal, theta = pi/2 lies on the
palm (docs/conventions.md). Every default says where it comes from: (paper), (real) for
a plausible real gripper of about a human hand's size, or (tuned) for a value chosen so
that the simulation behaves (stable at the default 2 ms step, captures a frictionless
sphere).
"""

from __future__ import annotations

import math
import tomllib
from dataclasses import asdict, dataclass, fields
from enum import StrEnum
from pathlib import Path
from typing import Any

from simplehands.errors import (
    ParameterError,
    SimpleHandsError,
    check_finite,
    check_int_range,
    check_nonnegative,
    check_positive,
    check_range,
)


class Coupling(StrEnum):
    """How the fingers are coupled to the one actuator (module docstring).

    Each member *is* its string (``Coupling.STALL == "stall"``), so hand specs, their
    dicts and TOML hold the same strings as before; :meth:`SimpleHandSpec.to_dict`
    writes the plain ``str``, so hand digests are unchanged.
    """

    FOUR_SPRING = "four-spring"
    STALL = "stall"
    THREE_SPRING = "three-spring"


#: The coupling names, as plain strings (``Coupling`` order).
COUPLINGS = tuple(c.value for c in Coupling)

#: Large offsets (Sec. 2): the finger springs would close the fingers onto the palm.
LARGE_OFFSET = 0.5 * math.pi


@dataclass(frozen=True, slots=True)
class SimpleHandSpec:
    """Parameters of the simple hand; SI units, radians.

    Parameters
    ----------
    n_fingers : int
        Number of fingers, equally spaced, finger 0 on the hand's +x axis.
    palm_radius : float, m
        R: palm centre to finger pivots (the palm disk's radius).
    palm_thickness : float, m
        Thickness of the palm disk.
    finger_radius : float, m
        rho: radius of the cylindrical fingers.
    finger_length : float, m
        Pivot to fingertip.
    coupling : Coupling or str
        ``four-spring``, ``stall`` or ``three-spring`` (module docstring); stored as
        a :class:`Coupling`.
    finger_stiffness : float, N m/rad
        k_f of every finger spring.
    motor_stiffness : float, N m/rad
        k_m of the actuator spring (``four-spring``).
    motor_offset : float, rad
        Final offset of the actuator spring (``four-spring``), "very large".
    stall_torque : float, N m
        Torque at which the actuator stalls (``stall``), on the shaft (all fingers).
    finger_offset : float, rad
        theta_0 of the finger springs (``three-spring``).
    open_angle : float, rad
        Finger angle when open (negative: opened outward past the palm normal).
    close_limit : float, rad
        Joint limit the fingers close to (pi/2: onto the palm, as in the paper).
    close_time : float, s
        Duration of the actuator ramp from open to its final command.
    finger_mass, palm_mass : float, kg
    finger_damping : float, N m s/rad
        Viscous damping of each finger joint.
    encoder_resolution : float, rad
        Quantization step of the encoders; 0 for exact readings.
    encoder_noise : float, rad
        Standard deviation of Gaussian encoder noise (MuJoCo has no sensor noise).
    friction : float
        Coulomb friction of the palm and finger surfaces; 0 is frictionless (Sec. 1.1).
    wrist_force : float, N
        Force limit of the wrist's approach (z) servo: how hard the hand can push.
    shaft_damping : float, N m s/rad
        Viscous damping of the actuator shaft (``four-spring``, ``stall``): with the
        shaft torque it sets how fast the fingers close, so how hard they hit.
    """

    n_fingers: int = 3  # (paper) Fig. 2: three fingers at 120 degrees
    palm_radius: float = 0.05  # (real) a 10 cm palm, about a human hand's width
    palm_thickness: float = 0.01  # (real)
    finger_radius: float = 0.005  # (real) 1 cm rods; rho/R = 0.1
    finger_length: float = 0.08  # (tuned) reaches under a sphere of r <= 0.8 R
    coupling: str = Coupling.FOUR_SPRING  # (paper) Sec. 2.2, the design the paper adopts
    finger_stiffness: float = 0.5  # (paper ratio, real scale) k_f = 10 k_m as in Fig. 8
    motor_stiffness: float = 0.05  # (paper) Fig. 8: finger springs ten times stiffer
    motor_offset: float = 4.0 * math.pi  # (paper) "very large offset"; (tuned) magnitude
    stall_torque: float = 0.6  # (tuned) about the four-spring squeeze, 0.2 N m a finger
    finger_offset: float = LARGE_OFFSET  # (paper) Figs. 5-7, "large offsets"
    open_angle: float = -0.3  # (tuned) open 17 degrees past vertical to clear objects
    close_limit: float = LARGE_OFFSET  # (paper) the fingers close onto the palm
    close_time: float = 0.5  # (real) a hobby-servo speed, ~1.9 rad in 0.5 s
    finger_mass: float = 0.02  # (real) a 8 cm aluminium rod with its hinge
    palm_mass: float = 0.3  # (real)
    finger_damping: float = 0.004  # (tuned) about critical for k_f and the finger inertia
    encoder_resolution: float = 2.0 * math.pi / 2**14  # (real) 14-bit magnetic encoder
    encoder_noise: float = 0.0  # (paper) ideal sensing unless asked
    friction: float = 0.0  # (paper) "low-friction palm and fingers", Sec. 1.1
    wrist_force: float = 5.0  # (tuned) compliant wrist: the floor can push the hand up
    shaft_damping: float = 0.03  # (tuned) closes the free fingers in about close_time

    def __post_init__(self) -> None:
        check_int_range("n_fingers", self.n_fingers, 2, 12)
        for name in (
            "palm_radius",
            "palm_thickness",
            "finger_radius",
            "finger_length",
            "finger_stiffness",
            "motor_stiffness",
            "stall_torque",
            "close_time",
            "finger_mass",
            "palm_mass",
            "wrist_force",
            "shaft_damping",
        ):
            object.__setattr__(self, name, check_positive(name, getattr(self, name)))
        for name in ("finger_damping", "encoder_resolution", "encoder_noise", "friction"):
            object.__setattr__(self, name, check_nonnegative(name, getattr(self, name)))
        object.__setattr__(self, "n_fingers", int(self.n_fingers))
        if self.coupling not in COUPLINGS:
            raise ParameterError("coupling", self.coupling, f"one of {', '.join(COUPLINGS)}")
        object.__setattr__(self, "coupling", Coupling(self.coupling))
        if self.finger_radius >= 0.5 * self.palm_radius:
            raise ParameterError(
                "finger_radius",
                self.finger_radius,
                f"less than half the palm radius ({0.5 * self.palm_radius:g} m)",
            )
        object.__setattr__(
            self, "open_angle", check_range("open_angle", self.open_angle, -0.5 * math.pi, 0.5)
        )
        object.__setattr__(
            self,
            "close_limit",
            check_range("close_limit", self.close_limit, self.open_angle + 0.1, 0.5 * math.pi),
        )
        object.__setattr__(
            self,
            "finger_offset",
            check_range("finger_offset", self.finger_offset, self.open_angle, 2.0 * math.pi),
        )
        object.__setattr__(
            self,
            "motor_offset",
            check_range("motor_offset", self.motor_offset, self.close_limit, 100.0),
        )
        check_finite("friction", self.friction)

    # ----------------------------------------------------------------- geometry
    @property
    def finger_azimuths(self) -> tuple[float, ...]:
        """Azimuth phi_i of each pivot about the palm normal, rad (finger 0 at 0)."""
        return tuple(2.0 * math.pi * i / self.n_fingers for i in range(self.n_fingers))

    @property
    def finger_names(self) -> tuple[str, ...]:
        """Joint (and encoder) names, ``finger_0`` ..."""
        return tuple(f"finger_{i}" for i in range(self.n_fingers))

    # ------------------------------------------------------------ round trips
    def to_dict(self) -> dict[str, Any]:
        """Plain-type dict (SI, rad) that :meth:`from_dict` reads back."""
        return asdict(self) | {"coupling": str(self.coupling)}

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> SimpleHandSpec:
        """Build from a dict; unknown keys are an error naming the valid ones."""
        if not isinstance(data, dict):
            raise ParameterError("hand", data, "a table (dict) of hand parameters")
        known = {f.name for f in fields(cls)}
        unknown = sorted(set(data) - known)
        if unknown:
            raise ParameterError("hand", unknown[0], f"one of {', '.join(sorted(known))}")
        return cls(**data)

    def to_toml(self) -> str:
        """TOML text with a ``[hand]`` table."""
        from simplehands._toml import dumps_table

        return dumps_table("hand", self.to_dict())

    @classmethod
    def from_toml(cls, text_or_path: str | Path) -> SimpleHandSpec:
        """Read a ``[hand]`` table (or top-level keys) from TOML text or a file path."""
        if isinstance(text_or_path, Path):
            try:
                text = text_or_path.read_text(encoding="utf-8")
            except OSError as exc:
                raise SimpleHandsError(f"cannot read hand file {text_or_path}: {exc}") from None
        else:
            text = text_or_path
        try:
            data = tomllib.loads(text)
        except tomllib.TOMLDecodeError as exc:
            raise SimpleHandsError(f"invalid TOML for the hand: {exc}") from None
        return cls.from_dict(data.get("hand", data))


def bin_hand(**overrides: Any) -> SimpleHandSpec:
    """The hand design tuned for blind capture of parts in a bin (Sec. 1.1, Figs. 2-3).

    The default :class:`SimpleHandSpec` is the one the analysis of Sec. 2 and the grasp
    tables are built for; in the bin it captures almost nothing (its frictionless
    fingertips ride over lying cylinders and a fast close flings parts out between the
    fingers). This design changes what ``benchmarks/capture_rates.py`` showed to matter
    (docs/derivations/capture.md); every other field keeps its default.

    Parameters
    ----------
    **overrides
        Fields to change on top of the design.

    Returns
    -------
    SimpleHandSpec
    """
    design: dict[str, Any] = {
        # (tuned) five fingers: no gap wide enough for a squeezed cylinder to escape
        # between two of them, and an odd count, so no finger pair squeezes a part
        # straight across (random search over 3-6 fingers: mean P(one held) 0.48 with
        # 3, 0.58 with 4, 0.70 with 5, 0.67 with 6; docs/derivations/capture.md).
        "n_fingers": 5,
        # (tuned) a 134 mm palm: wider than a 60 mm cylinder lying in any direction.
        "palm_radius": 0.067,
        # (tuned) long enough to reach under a part the palm rests on.
        "finger_length": 0.081,
        # (tuned) open about vertical: the fingertips land on the floor, not on parts.
        "open_angle": 0.02,
        # (tuned) a slow, gentle close: a fast one hits and throws the parts.
        "close_time": 1.5,
        "shaft_damping": 0.1,
        "motor_stiffness": 0.02,
        # (tuned) a light wrist: the pile pushes the hand up instead of being crushed.
        "wrist_force": 2.6,
        # (tuned) rubber-like fingertips: capture rises with friction over 0.2-1.2
        # (the strongest factor of the search, correlation +0.55); 0.7 is where it
        # levels off without the settle timeouts of stickier hands.
        "friction": 0.7,
    }
    return SimpleHandSpec(**{**design, **overrides})
