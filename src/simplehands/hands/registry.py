"""One way to choose a hand: named designs and hand TOML files (issue 12, item 2).

A *design* is what a command needs to run a hand the way it was meant to be run: the
hand spec, its episode settings (how deep the reach aims, where the grasp goes after a
sweep) and its sensing (``"load"``: the localizer may read a wrist force sensor;
``"encoders"``: finger encoders and the actuator position only, the paper's hand).

:func:`resolve_hand` turns a name (``simple``, ``bin``, ``paper-bin``) or a path to a
TOML file into a frozen :class:`HandDesign`. A TOML file holds a ``[hand]`` table (the
spec's fields) and optionally a ``[design]`` table (``name``, ``kind``, ``sensing``,
``reach_depth``, ``sweep_grasp_offset``, ``description``); a file of ``[hand]`` only
(``SimpleHandSpec.to_toml()``) is a simple hand with the plain episode and encoders.

Hands of another kind (a Barrett-style hand) register a factory in :data:`KINDS` (how
a ``[hand]`` table becomes a spec) and their named designs with :func:`register_hand`;
everything downstream reads only :class:`HandDesign`'s fields.
"""

from __future__ import annotations

import math
import tomllib
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from simplehands.errors import ParameterError, SimpleHandsError
from simplehands.hands.barrett import BarrettHandSpec
from simplehands.hands.simple_hand import SimpleHandSpec, bin_hand

SENSING = ("load", "encoders")

#: How a ``[hand]`` table of each kind becomes a spec. A new hand kind adds its spec
#: class's ``from_dict`` here (and its MJCF writer where scenes are built).
KINDS: dict[str, Callable[[dict[str, Any]], Any]] = {
    "simple": SimpleHandSpec.from_dict,
    "barrett": BarrettHandSpec.from_dict,
}


@dataclass(frozen=True, slots=True)
class HandDesign:
    """A hand as a command runs it: spec, episode settings and sensing.

    Parameters
    ----------
    name : str
        Registry name, or the TOML file's ``[design] name`` (its stem by default).
    hand : SimpleHandSpec
        The hand spec (for ``kind="simple"``).
    kind : str
        Which hand family (a key of :data:`KINDS`).
    sensing : str
        ``"load"`` (encoders, actuator and the wrist's vertical load) or ``"encoders"``
        (encoders and actuator only).
    reach_depth : float or None, m
        ``EpisodeSpec.reach_depth``: the palm height the reach aims at whatever it
        touches; ``None`` stops at the first contact.
    sweep_grasp_offset : float, m
        ``EpisodeSpec.sweep_grasp_offset``: after a sweep, how far in from its end the
        grasp goes.
    description : str
        One line on where the design comes from.
    source : str
        ``"builtin"`` or the TOML file it was read from.
    """

    name: str
    hand: SimpleHandSpec
    kind: str = "simple"
    sensing: str = "encoders"
    reach_depth: float | None = None
    sweep_grasp_offset: float = 0.0
    description: str = ""
    source: str = "builtin"

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ParameterError("kind", self.kind, f"one of {', '.join(KINDS)}")
        if self.sensing not in SENSING:
            raise ParameterError("sensing", self.sensing, "'load' or 'encoders'")
        if self.reach_depth is not None:
            rd = float(self.reach_depth)
            if not (math.isfinite(rd) and rd >= 0.0):
                raise ParameterError("reach_depth", self.reach_depth, "a finite number >= 0 (m)")
            object.__setattr__(self, "reach_depth", rd)
        off = float(self.sweep_grasp_offset)
        if not math.isfinite(off):
            raise ParameterError("sweep_grasp_offset", self.sweep_grasp_offset, "a finite number")
        object.__setattr__(self, "sweep_grasp_offset", off)

    @property
    def use_load(self) -> bool:
        """Whether the localizer reads the wrist load (``sensing == "load"``)."""
        return self.sensing == "load"

    def episode_overrides(self) -> dict[str, Any]:
        """The ``EpisodeSpec`` fields this design sets (``bin_episode(**these)``)."""
        return {"reach_depth": self.reach_depth, "sweep_grasp_offset": self.sweep_grasp_offset}

    def with_hand(self, **changes: Any) -> HandDesign:
        """The same design with hand fields changed (e.g. ``friction``)."""
        from dataclasses import replace

        data = self.hand.to_dict() | changes
        return replace(self, hand=KINDS[self.kind](data))

    def to_dict(self) -> dict[str, Any]:
        """Every field, plain types: what ``--json`` and ``results.json`` show."""
        return {
            "name": self.name,
            "kind": self.kind,
            "sensing": self.sensing,
            "reach_depth": self.reach_depth,
            "sweep_grasp_offset": self.sweep_grasp_offset,
            "description": self.description,
            "source": self.source,
            "hand": self.hand.to_dict(),
        }

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> HandDesign:
        """Read back :meth:`to_dict`."""
        d = dict(data)
        kind = d.get("kind", "simple")
        if kind not in KINDS:
            raise ParameterError("kind", kind, f"one of {', '.join(KINDS)}")
        hand = KINDS[kind](d.pop("hand", {}))
        known = {"name", "kind", "sensing", "reach_depth", "sweep_grasp_offset"}
        known |= {"description", "source"}
        unknown = sorted(set(d) - known)
        if unknown:
            raise ParameterError("design", unknown[0], f"one of {', '.join(sorted(known))}")
        return cls(hand=hand, **d)

    def to_toml(self) -> str:
        """TOML with ``[design]`` and ``[hand]`` tables (what :func:`resolve_hand` reads)."""
        import tomli_w

        design = {k: v for k, v in self.to_dict().items() if k not in ("hand", "source")}
        if design["reach_depth"] is None:
            del design["reach_depth"]  # TOML has no null: absent means None
        return tomli_w.dumps({"design": design, "hand": self.hand.to_dict()})


def _simple() -> HandDesign:
    return HandDesign(
        name="simple",
        hand=SimpleHandSpec(),
        sensing="encoders",
        description="the Sec. 2 hand: three frictionless fingers, the analysis' design",
    )


def _bin() -> HandDesign:
    return HandDesign(
        name="bin",
        hand=bin_hand(),
        sensing="load",
        # (tuned) docs/derivations/capture.md, as sim.bin_episode().
        reach_depth=0.02,
        sweep_grasp_offset=0.02,
        description="five fingers, friction 0.7, wrist load (docs/derivations/capture.md)",
    )


#: The paper's hand in the bin (issue 12): three fingers, hand friction <= 0.3, one
#: actuator, encoders and actuator only. (study) Trial 172 of the 301-trial design
#: study (``simplehands design search``, docs/guide/design.md): of the study's five
#: best three-finger, friction <= 0.3 designs, the one that held exactly one part most
#: often on 30 fresh bins (``design refine``: 7 of 60 grasps). Values rounded to 1e-4;
#: fields not listed keep bin_hand()'s. It does not reach the issue's targets.
PAPER_BIN: dict[str, Any] = {
    "n_fingers": 3,
    "coupling": "four-spring",
    "friction": 0.2514,
    "palm_radius": 0.056,
    "finger_length": 0.0584,
    "finger_radius": 0.0072,
    "open_angle": -0.1886,
    "close_time": 1.5257,
    "finger_stiffness": 0.8995,
    "motor_stiffness": 0.0238,
    "wrist_force": 4.9954,
}
PAPER_BIN_EPISODE: dict[str, Any] = {
    "reach_depth": 0.0201,
    "sweep_grasp_offset": 0.0039,
}


def _paper_bin() -> HandDesign:
    return HandDesign(
        name="paper-bin",
        hand=bin_hand(**PAPER_BIN),
        sensing="encoders",
        description=(
            "the paper's bin hand: three fingers, friction <= 0.3, encoders only "
            "(docs/guide/design.md)"
        ),
        **PAPER_BIN_EPISODE,
    )


def _barrett() -> HandDesign:
    return HandDesign(
        name="barrett",
        hand=BarrettHandSpec(),  # type: ignore[arg-type]
        kind="barrett",
        sensing="encoders",
        description="the BH8-280 of Sec. 3: stiff, frictional, 7 DOF, 4 actuators",
    )


_REGISTRY: dict[str, Callable[[], HandDesign]] = {
    "simple": _simple,
    "bin": _bin,
    "paper-bin": _paper_bin,
    "barrett": _barrett,
}


def register_hand(name: str, factory: Callable[[], HandDesign]) -> None:
    """Add a named design (e.g. another hand kind's); names are unique."""
    if name in _REGISTRY:
        raise SimpleHandsError(f"a hand named {name!r} is already registered")
    _REGISTRY[name] = factory


def hand_names() -> tuple[str, ...]:
    """The registered design names."""
    return tuple(_REGISTRY)


def design_from_toml(path: Path) -> HandDesign:
    """Read a hand TOML file (``[hand]``, optionally ``[design]``)."""
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as exc:
        raise SimpleHandsError(f"cannot read hand file {path}: {exc.strerror}") from None
    try:
        data = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise SimpleHandsError(f"invalid TOML in hand file {path}: {exc}") from None
    design = data.get("design", {})
    if not isinstance(design, dict) or not isinstance(data.get("hand", {}), dict):
        raise ParameterError("--hand", str(path), "a TOML file with [hand] and [design] tables")
    hand_table = data.get("hand", {k: v for k, v in data.items() if k != "design"})
    return HandDesign.from_dict(
        {"name": path.stem, **design, "source": str(path), "hand": hand_table}
    )


def resolve_hand(hand: str | Path | HandDesign | None = None) -> HandDesign:
    """The design a name, a TOML path or a design stands for.

    Parameters
    ----------
    hand : str, Path, HandDesign or None
        A registered name (:func:`hand_names`), a path to a ``.toml`` file, or a design
        (returned as it is); ``None`` is ``"bin"``, the campaign's default.

    Returns
    -------
    HandDesign
    """
    if isinstance(hand, HandDesign):
        return hand
    if hand is None:
        hand = "bin"
    if isinstance(hand, Path) or str(hand).endswith(".toml"):
        return design_from_toml(Path(hand))
    if isinstance(hand, str) and hand in _REGISTRY:
        return _REGISTRY[hand]()
    raise ParameterError(
        "--hand", hand, f"one of {', '.join(_REGISTRY)} or a path to a .toml hand file"
    )
