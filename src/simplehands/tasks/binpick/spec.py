"""What determines a bin-picking campaign: :class:`CampaignSpec`, its bin and its hand."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from simplehands.errors import ParameterError
from simplehands.tasks.binpick.strategy import TABLE_KINDS, check_strategy

#: First spawn-key entry of campaign bins, so that they never coincide with a grasp
#: table's samples (keyed by ``(i,)``) of the same root seed.
BIN_KEY = 0x62696E
#: Fraction of the bin's volume (below the wall top) that parts may fill: about the
#: random loose packing of convex parts, so that a drop stays inside the walls.
PACKING = 0.5


@dataclass(frozen=True, slots=True)
class CampaignSpec:
    """Everything that determines a campaign's results.

    Parameters
    ----------
    objects : str
        Part set, e.g. ``"cylinder:10"`` or ``"cylinder:6,prism345:3"``.
    strategy : str
        One of :data:`~simplehands.tasks.binpick.strategy.STRATEGIES`.
    trials : int
        Parts to try to pick.
    attempts : int
        Attempt budget per trial.
    seed : int
        Root seed of the bins and of every blind choice.
    table_samples : int
        Grasps in the strategy's training table.
    table_seed : int
        Root seed of the training table (independent of ``seed`` so that a cached
        table serves every campaign seed; never the same bins as the campaign's).
    threshold : float
        The localizer's acceptance threshold on its calibrated confidence.
    class_position_tol, class_angle_tol : float
        Pose-class tolerances of the localizer (m, rad). Looser than the localizer's
        defaults (3 mm, 10 deg): a cylinder held across the fingers slides along its
        axis, so its held poses spread over ~25 mm (a non-isolated family, Sec. 2.3),
        and the 3 mm clusters hold too few grasps to form classes.
    min_class_size : int
        Smallest pose class, in single-part table grasps.
    n_neighbors : int
        Neighbours that vote in the localizer. Fewer than its default 15: a table of a
        few hundred bin grasps holds only some 50 single-part grasps spread over
        several classes, so 15 neighbours always mix classes (measured on 100-grasp
        tables: 0 of 61 single-part grasps accepted with 15 or 7, 8 with 5, none of
        the non-single grasps).
    friction : float, optional
        Sliding friction of the parts and the bin (``None``: ``sim.BIN_FRICTION``).
    hand : str or dict
        The hand: a registered design name (``"bin"``, ``"paper-bin"``, ``"simple"``)
        or a hand TOML path (``hands.registry.resolve_hand``), or a hand spec as a
        dict (``SimpleHandSpec.to_dict()``, run with the ``bin`` design's episode and
        sensing); empty = ``"bin"``. After validation it is the resolved spec's dict.
        Every attempt runs ``sim.bin_episode()`` with the design's episode settings.
    design : dict
        The resolved design (``HandDesign.to_dict()``: name, sensing, reach depth,
        sweep offset, the hand): filled from ``hand``; given, it is read back.
    picks_per_bin : int, optional
        Trials a bin serves before a fresh one is dropped (a tote swapped for a full
        one). ``None``: half its parts, rounded up, so the bin never falls below half
        full; ``0``: every part, until the bin is empty (the last trials then grasp
        blindly for one or two parts in a 20 cm tote, far harder than a full bin).
    table_kind : str
        ``"mixed"``: one training table shared by every strategy, its grasps after the
        paper's four preparations drawn evenly (a ``--compare`` builds it once);
        ``"strategy"``: a table of the strategy's own attempts.
    use_load : bool, optional
        ``None``: as the design's sensing says (``"load"`` or ``"encoders"``). Let
        the localizer read the wrist's vertical load too (a wrist force sensor:
        the weight held), which tells a stacked pair from one part where the encoders
        cannot (``LocalizerSettings.use_load``); ``False``: encoders and actuator only.
    """

    objects: str = "cylinder:10"
    strategy: str = "shake+sweep"
    trials: int = 50
    attempts: int = 5
    seed: int = 1
    table_samples: int = 300
    table_seed: int = 0
    threshold: float = 0.9
    class_position_tol: float = 0.01
    class_angle_tol: float = math.radians(30.0)
    min_class_size: int = 3
    n_neighbors: int = 5
    friction: float | None = None
    hand: str | dict[str, Any] = field(default_factory=dict)
    picks_per_bin: int | None = None
    table_kind: str = "mixed"
    use_load: bool | None = None
    design: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        check_strategy(self.strategy)
        for name, low in (("trials", 1), ("attempts", 1), ("seed", 0), ("table_samples", 10)):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < low:
                raise ParameterError(f"--{name.replace('_', '-')}", v, f"an integer >= {low}")
        if isinstance(self.table_seed, bool) or not isinstance(self.table_seed, int):
            raise ParameterError("--table-seed", self.table_seed, "an integer >= 0")
        if not (isinstance(self.threshold, int | float) and 0.0 <= self.threshold <= 1.0):
            raise ParameterError("--threshold", self.threshold, "a number in [0, 1]")
        for name in ("class_position_tol", "class_angle_tol"):
            v = getattr(self, name)
            if not (isinstance(v, int | float) and math.isfinite(v) and v > 0):
                raise ParameterError(name, v, "a finite number > 0")
        for name in ("min_class_size", "n_neighbors"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                raise ParameterError(name, v, "an integer >= 1")
        if self.table_kind not in TABLE_KINDS:
            raise ParameterError("--table-kind", self.table_kind, " or ".join(TABLE_KINDS))
        scene = check_bin(self.objects, self.friction)
        ppb = self.picks_per_bin
        if ppb is not None:
            n_parts = sum(n for _, n in scene.objects)
            if isinstance(ppb, bool) or not isinstance(ppb, int) or not 0 <= ppb <= n_parts:
                raise ParameterError(
                    "--picks-per-bin", ppb, f"an integer from 0 (until empty) to {n_parts}"
                )
        d = _resolve_design(self.hand, self.design)
        object.__setattr__(self, "hand", d.hand.to_dict())
        object.__setattr__(self, "design", d.to_dict())
        if self.use_load is None:
            object.__setattr__(self, "use_load", d.use_load)
        elif not isinstance(self.use_load, bool):
            raise ParameterError("use_load", self.use_load, "true, false or None (the design's)")

    @property
    def bin_trials(self) -> int:
        """Trials one bin serves (see ``picks_per_bin``)."""
        n_parts = sum(n for _, n in check_bin(self.objects, self.friction).objects)
        if self.picks_per_bin is None:
            return -(-n_parts // 2)
        return self.picks_per_bin or n_parts

    def to_dict(self) -> dict[str, Any]:
        """Every field, as the JSON of a run and its journal's header hold it."""
        return asdict(self)

    def hand_spec(self) -> Any:
        """The campaign's hand spec (the resolved design's ``SimpleHandSpec``)."""
        return campaign_hand(self)


def _resolve_design(hand: Any, design: dict[str, Any]) -> Any:
    """The :class:`~simplehands.hands.registry.HandDesign` of a campaign's fields."""
    from simplehands.hands.registry import HandDesign, resolve_hand
    from simplehands.hands.simple_hand import SimpleHandSpec

    if isinstance(hand, str | Path | HandDesign):
        return resolve_hand(hand)
    if not isinstance(hand, dict):
        raise ParameterError("hand", hand, "a design name, a .toml path or a hand dict")
    if design:
        d = HandDesign.from_dict(design)  # read back (e.g. dataclasses.replace)
    else:
        d = resolve_hand("bin")
        if hand:
            # A bare spec dict: the bin design's episode and sensing with this hand.
            d = replace(d, name="custom", description="a hand spec dict", source="dict")
    return replace(d, hand=SimpleHandSpec.from_dict(hand)) if hand else d


def design_episode(overrides: dict[str, Any]) -> dict[str, Any]:
    """Of a design's episode settings (``HandDesign.episode_overrides()``), those that
    differ from ``bin_episode()``'s (so that the ``bin`` design's tables keep their
    digests)."""
    from simplehands.sim.episode import bin_episode

    base = bin_episode()
    return {k: v for k, v in overrides.items() if getattr(base, k) != v}


def campaign_episode(spec: CampaignSpec) -> dict[str, Any]:
    """The campaign design's ``bin_episode`` overrides (:func:`design_episode`)."""
    return design_episode({k: spec.design[k] for k in ("reach_depth", "sweep_grasp_offset")})


def check_bin(objects: str, friction: float | None = None) -> Any:
    """Validate a part set for the bin; returns the ``SceneSpec``.

    Raises a :class:`ParameterError` for an unknown object, more parts than the bin
    holds (their volume beyond :data:`PACKING` of the bin's, or a part wider than the
    bin), or a friction out of range.
    """
    from simplehands.geometry.catalog import parse_object_counts
    from simplehands.sim.scene import BIN_FRICTION, SceneSpec

    parts = parse_object_counts(objects)
    scene = SceneSpec(
        kind="bin", objects=parts, friction=BIN_FRICTION if friction is None else friction
    )
    w, h = scene.bin_half_width, scene.bin_wall_height
    capacity = PACKING * (2 * w) ** 2 * h
    volume = sum(float(o.volume) * n for o, n in parts)
    widest = max(2.0 * float(o.bounding_radius) for o, _ in parts)
    if volume > capacity or widest > 2 * w:
        raise ParameterError(
            "--objects",
            objects,
            f"parts that fit the bin: {volume * 1e6:.0f} cm^3 of parts in a bin that holds "
            f"{capacity * 1e6:.0f} cm^3 ({PACKING:g} of {2 * w * 100:g} x {2 * w * 100:g} x "
            f"{h * 100:g} cm)",
        )
    return scene


def bin_rngs(seed: int, b: int) -> tuple[np.random.Generator, np.random.Generator]:
    """The two generators of bin ``b``: drops, and attempts (blind spots, encoder noise)."""
    drop, act = np.random.SeedSequence(seed, spawn_key=(BIN_KEY, b)).spawn(2)
    return np.random.default_rng(drop), np.random.default_rng(act)


def campaign_hand(spec: CampaignSpec) -> Any:
    """The campaign's hand spec (the resolved design's)."""
    from simplehands.hands.simple_hand import SimpleHandSpec

    assert isinstance(spec.hand, dict)  # resolved by CampaignSpec.__post_init__
    return SimpleHandSpec.from_dict(spec.hand)


def hand_dict(spec: CampaignSpec) -> dict[str, Any]:
    """The full hand dict, so that a change of the hand's defaults changes the table."""
    return dict(campaign_hand(spec).to_dict())


def bin_friction(spec: CampaignSpec) -> float:
    """Sliding friction of the parts and the bin (the default filled in)."""
    return float(check_bin(spec.objects, spec.friction).friction)
