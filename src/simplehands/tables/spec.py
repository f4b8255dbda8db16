"""What a grasp table is made of: the frozen spec that generates it (Sec. 3.1).

A :class:`TableSpec` holds everything that determines a table's data — hand, objects,
scene, sampler, generator, sample count, chunk size, root seed — so that the same spec
gives the same table byte for byte. It round-trips through dicts and TOML files and is
stored as JSON in every part file's schema metadata; its :attr:`~TableSpec.digest`
identifies the table.
"""

from __future__ import annotations

import functools
import hashlib
import json
import tomllib
from dataclasses import asdict, dataclass, field, fields, replace
from enum import StrEnum
from pathlib import Path
from typing import TYPE_CHECKING, Any

from simplehands.errors import ParameterError, Rule, SimpleHandsError, check_fields, checked
from simplehands.tables.enums import Generator, Preparation, Sampler, Scene

if TYPE_CHECKING:  # imported when resolved: MuJoCo is not needed to read a spec
    from simplehands.geometry.objects import ObjectSpec
    from simplehands.hands.barrett import BarrettHandSpec
    from simplehands.hands.simple_hand import SimpleHandSpec
    from simplehands.sim.episode import EpisodeSpec

GENERATORS = tuple(g.value for g in Generator)
#: Bin preparations before a blind grasp (``bin_attempt`` tables, Sec. 1.1).
PREPARATIONS = tuple(p.value for p in Preparation)
SCENES = tuple(s.value for s in Scene)
SAMPLERS = tuple(s.value for s in Sampler)


@dataclass(frozen=True, slots=True)
class SamplerSpec:
    """How initial object poses relative to the hand are drawn.

    Parameters
    ----------
    kind : str
        ``"resting"``: one of the object's resting orientations on the palm/table with
        a random yaw; ``"uniform"``: uniformly random orientations; ``"disk"``:
        resting orientations with positions uniform in a disk (the default too).
    position_radius : float
        Radius of the disk of initial positions about the palm axis, m.
    yaw : bool
        Draw a random yaw about the vertical.
    """

    kind: str = checked(Rule("choice", choices=SAMPLERS), Sampler.RESTING.value)
    position_radius: float = checked(Rule("number", 0.0, allowed="a finite length >= 0 (m)"), 0.01)
    yaw: bool = True

    def __post_init__(self) -> None:
        check_fields(self, "sampler.")
        object.__setattr__(self, "kind", Sampler(self.kind))


@dataclass(frozen=True, slots=True)
class TableSpec:
    """Everything that determines a grasp table.

    Parameters
    ----------
    objects : str
        Object counts as on the CLI, e.g. ``"sphere"`` or ``"cylinder:10"``.
    scene : str
        ``"table"``, ``"palm"`` or ``"bin"``.
    generator : str
        ``"dynamic"`` (MuJoCo episodes), ``"kinematic"`` (fingers close to first
        contact), ``"refine"`` (kinematic, then annealed to minimum energy),
        ``"bin_attempt"`` (one prepared blind attempt on a fresh bin), or a custom
        generator registered by an installed package under the entry-point group
        ``simplehands.generators`` (its name or its ``"package.module:function"``;
        see :func:`simplehands.tables.chunk.resolve_generator`).
    samples : int
        Number of grasps in the table.
    seed : int
        Root seed; sample ``i`` draws from ``SeedSequence(seed, spawn_key=(i,))``.
    chunk_size : int
        Samples per part file and per task (20-100 is a good range).
    hand : dict
        The hand spec as a dict (``SimpleHandSpec.to_dict()``); empty = defaults.
    sampler : SamplerSpec
        Initial poses.
    friction : float
        Sliding friction coefficient of every contact (0 = frictionless).
    object_overrides : dict
        Size overrides of the object, e.g. ``{"radius": 0.02}``.
    episode : dict
        Settings of the grasp episode (``simplehands.sim.EpisodeSpec`` fields, e.g.
        ``{"reach_depth": 0.03}``) for the ``dynamic`` and ``bin_attempt``
        generators; empty = defaults.
    preparations : tuple of str
        ``bin_attempt`` only: the preparations drawn evenly before each attempt, each
        one of ``none``, ``shake``, ``sweep``, ``shake+sweep``. Left out of
        :meth:`to_dict` (and so of the digest) when empty, so that the specs of
        other tables read and hash as before it existed.
    grasps_per_bin : int
        Bin scenes with a generator that varies the grasp spot (``bin_attempt``, the
        bin-picking tables): the ``grasps_per_bin`` samples from ``b * grasps_per_bin``
        on grasp bin ``b``, dropped and prepared once (``simplehands.sim.snapshot``);
        1 = a fresh bin every sample.
    """

    objects: str = checked(None, "sphere", help="Object counts, e.g. sphere or cylinder:10.")
    scene: str = checked(
        Rule("choice", choices=SCENES), Scene.PALM.value, help="table, palm or bin."
    )
    generator: str = checked(
        None,
        Generator.DYNAMIC.value,
        help="dynamic, kinematic, refine, bin_attempt, or a registered custom generator.",
    )
    # At most 1e8 grasps: a larger count is a typo, not a table (hours per million).
    samples: int = checked(Rule("int", 1, 10**8), 1000, help="Number of grasps.")
    seed: int = checked(Rule("int", 0), 0, help="Root seed.")
    chunk_size: int = checked(Rule("int", 1, 100_000), 50, help="Samples per part/task.")
    hand: dict[str, Any] = field(default_factory=dict)
    sampler: SamplerSpec = field(default_factory=SamplerSpec)
    friction: float = checked(
        Rule("number", 0.0, 10.0, high_open=True),
        0.0,
        help="Friction of the objects, table and bin.",
    )
    object_overrides: dict[str, Any] = field(default_factory=dict)
    episode: dict[str, Any] = field(default_factory=dict)
    preparations: tuple[str, ...] = ()
    grasps_per_bin: int = checked(Rule("int", 1, 10_000), 1)

    def __post_init__(self) -> None:
        check_fields(self)
        _check_preparations(self.generator, self.scene, self.preparations)
        if self.generator not in GENERATORS and not _is_custom(self.generator):
            raise ParameterError(
                "generator",
                self.generator,
                f"one of {', '.join(GENERATORS)}, or a custom generator registered by an "
                f"installed package under the entry-point group {GENERATOR_GROUP!r}",
            )
        # Parsed once here: the names as enums (each equal to its string).
        object.__setattr__(self, "scene", Scene(self.scene))
        object.__setattr__(self, "preparations", tuple(map(Preparation, self.preparations)))
        if self.generator in GENERATORS:
            object.__setattr__(self, "generator", Generator(self.generator))
        spot_varying = self.generator == "bin_attempt" or self.generator not in GENERATORS
        if self.grasps_per_bin > 1 and (self.scene != "bin" or not spot_varying):
            raise ParameterError(
                "grasps_per_bin",
                self.grasps_per_bin,
                "1, or more for a bin generator that varies the grasp spot "
                "(the bin-picking tables)",
            )
        if not isinstance(self.objects, str) or not self.objects:
            raise ParameterError("objects", self.objects, "object counts like 'cylinder:10'")
        if self.generator.startswith("barrett-") and self.scene != "table":
            raise ParameterError("scene", self.scene, "table for the Barrett hand (Sec. 3.2)")
        if self.generator in ("kinematic", "refine") and self.scene == "bin":
            raise ParameterError(
                "generator", self.generator, "'dynamic' for bin scenes (clutter needs dynamics)"
            )
        # Frozen specs hold read-only views of their dicts' contents.
        object.__setattr__(self, "hand", dict(self.hand))
        object.__setattr__(self, "object_overrides", dict(self.object_overrides))
        object.__setattr__(self, "episode", dict(self.episode))

    @property
    def n_chunks(self) -> int:
        """Number of part files: ceil(samples / chunk_size)."""
        return -(-self.samples // self.chunk_size)

    def chunk_range(self, chunk: int) -> range:
        """Sample ids of chunk ``chunk``."""
        start = chunk * self.chunk_size
        return range(start, min(start + self.chunk_size, self.samples))

    def to_dict(self) -> dict[str, Any]:
        """A JSON/TOML-able dict; :meth:`from_dict` inverts it."""
        d: dict[str, Any] = _plain(asdict(self))
        if not d["preparations"]:
            del d["preparations"]
        else:
            d["preparations"] = list(d["preparations"])
        if d["grasps_per_bin"] == 1:
            # Left out at its default, so that specs (and digests) of tables made
            # before the field existed are unchanged.
            del d["grasps_per_bin"]
        return d

    @property
    def data_dict(self) -> dict[str, Any]:
        """The fields that determine the data (not how it is chunked)."""
        d = self.to_dict()
        d.pop("chunk_size")
        return d

    @property
    def digest(self) -> str:
        """SHA-256 (hex, 16 chars) of the canonical JSON of the spec."""
        text = json.dumps(self.to_dict(), sort_keys=True, separators=(",", ":"))
        return hashlib.sha256(text.encode()).hexdigest()[:16]

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> TableSpec:
        """Build a spec from a dict, naming any unknown key or wrong type."""
        if not isinstance(data, dict):
            raise ParameterError("config", data, "a table of settings")
        known = {f.name for f in fields(cls)}
        for key in data:
            if key not in known:
                raise ParameterError("config key", key, f"one of {', '.join(sorted(known))}")
        kwargs = dict(data)
        if "sampler" in kwargs:
            sampler = kwargs["sampler"]
            if isinstance(sampler, SamplerSpec):
                pass
            elif isinstance(sampler, dict):
                sknown = {f.name for f in fields(SamplerSpec)}
                for key in sampler:
                    if key not in sknown:
                        raise ParameterError(
                            "config key", f"sampler.{key}", f"one of {', '.join(sorted(sknown))}"
                        )
                kwargs["sampler"] = SamplerSpec(**sampler)
            else:
                raise ParameterError("sampler", sampler, "a table of sampler settings")
        types: dict[str, type | tuple[type, ...]] = {
            "objects": str,
            "scene": str,
            "generator": str,
            "samples": int,
            "seed": int,
            "chunk_size": int,
            "hand": dict,
            "friction": (int, float),
            "object_overrides": dict,
            "episode": dict,
            "preparations": (list, tuple),
            "grasps_per_bin": int,
        }
        for key, typ in types.items():
            if key in kwargs and (
                not isinstance(kwargs[key], typ) or isinstance(kwargs[key], bool)
            ):
                raise ParameterError(key, kwargs[key], f"a value of type {_type_name(typ)}")
        return cls(**kwargs)

    @classmethod
    def from_toml(cls, path: str | Path) -> TableSpec:
        """Read a spec from a TOML file (the keys of :meth:`to_dict`)."""
        p = Path(path)
        try:
            data = tomllib.loads(p.read_text(encoding="utf-8"))
        except FileNotFoundError:
            raise ParameterError("config", str(p), "an existing TOML file") from None
        except tomllib.TOMLDecodeError as exc:
            raise SimpleHandsError(f"config={str(p)!r} is not valid TOML: {exc}") from None
        return cls.from_dict(data)

    def hand_spec(self) -> SimpleHandSpec | BarrettHandSpec:
        """The hand as its frozen spec, resolved once per distinct ``hand`` dict.

        A ``barrett-*`` generator's hand is a :class:`~simplehands.hands.barrett.
        BarrettHandSpec`; every other table's a :class:`~simplehands.hands.
        SimpleHandSpec` (its defaults where the dict is silent). The ``hand`` dict
        itself, what is stored and hashed, is unchanged.
        """
        return _hand_spec(self.generator.startswith("barrett-"), _canonical(self.hand))

    def episode_spec(self) -> EpisodeSpec | None:
        """The grasp episode as its frozen spec, resolved once per distinct ``episode``.

        ``bin_attempt`` tables run :func:`~simplehands.sim.episode.bin_episode` (its
        bin defaults under the dict's settings); the other simple-hand generators an
        :class:`~simplehands.sim.episode.EpisodeSpec` (which the kinematic and refine
        generators never run). ``None`` for the Barrett hand, whose episode has no
        settings here.
        """
        if self.generator.startswith("barrett-"):
            return None
        return _episode_spec(self.generator == "bin_attempt", _canonical(self.episode))

    def objects_spec(self) -> tuple[tuple[ObjectSpec, int], ...]:
        """The objects and their counts as frozen specs (``objects`` parsed with the
        ``object_overrides``), resolved once per distinct pair; what is stored and
        hashed is still the string."""
        return _objects_spec(str(self.objects), _canonical(self.object_overrides))

    def with_overrides(self, **overrides: Any) -> TableSpec:
        """A copy with the given fields replaced (``None`` values are ignored)."""
        given = {k: v for k, v in overrides.items() if v is not None}
        return replace(self, **given)


#: Entry-point group under which installed packages register custom generators.
GENERATOR_GROUP = "simplehands.generators"


def registered_generators() -> dict[str, str]:
    """Custom generators registered by installed packages: name -> ``"module:function"``."""
    from importlib.metadata import entry_points

    return {ep.name: ep.value for ep in entry_points(group=GENERATOR_GROUP)}


def _is_custom(text: str) -> bool:
    """A registered custom generator, named by its entry point's name or value."""
    registered = registered_generators()
    return text in registered or text in registered.values()


def _check_preparations(generator: str, scene: str, preparations: Any) -> None:
    if generator != "bin_attempt":
        if preparations:
            raise ParameterError(
                "preparations", preparations, "empty unless generator is bin_attempt"
            )
        return
    if scene != "bin":
        raise ParameterError("scene", scene, "'bin' for the bin_attempt generator")
    if not isinstance(preparations, list | tuple) or not preparations:
        raise ParameterError(
            "preparations", preparations, f"a non-empty list of {', '.join(PREPARATIONS)}"
        )
    for p in preparations:
        if p not in PREPARATIONS:
            raise ParameterError("preparations", p, f"one of {', '.join(PREPARATIONS)}")


def _canonical(data: dict[str, Any]) -> str:
    """The dict as canonical JSON: a hashable cache key of its contents."""
    return json.dumps(_plain(data), sort_keys=True)


@functools.lru_cache(maxsize=32)
def _hand_spec(barrett: bool, hand_json: str) -> SimpleHandSpec | BarrettHandSpec:
    from simplehands.hands.barrett import BarrettHandSpec
    from simplehands.hands.simple_hand import SimpleHandSpec

    data = json.loads(hand_json)
    if barrett:
        return BarrettHandSpec.from_dict(data) if data else BarrettHandSpec()
    return SimpleHandSpec.from_dict(data) if data else SimpleHandSpec()


@functools.lru_cache(maxsize=32)
def _objects_spec(objects: str, overrides_json: str) -> tuple[tuple[ObjectSpec, int], ...]:
    from simplehands.geometry.catalog import parse_object_counts

    return parse_object_counts(objects, **json.loads(overrides_json))


@functools.lru_cache(maxsize=32)
def _episode_spec(bin_attempt: bool, episode_json: str) -> EpisodeSpec:
    from simplehands.sim.episode import EpisodeSpec, bin_episode

    data = json.loads(episode_json)
    try:
        return bin_episode(**data) if bin_attempt else EpisodeSpec(**data)
    except TypeError as exc:  # an unknown key
        raise ParameterError("episode", data, f"EpisodeSpec fields ({exc})") from None


def _plain(value: Any) -> Any:
    """``value`` with every enum member replaced by its plain ``str`` (for digests)."""
    if isinstance(value, StrEnum):
        return value.value
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return type(value)(_plain(v) for v in value)
    return value


def _type_name(typ: type | tuple[type, ...]) -> str:
    if isinstance(typ, tuple):
        return " or ".join(t.__name__ for t in typ)
    return typ.__name__
