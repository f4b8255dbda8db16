"""Scenes: the hand, its objects and their surroundings, as one MJCF model.

``table``
    One object resting on a table (the floor plane), the hand palm-down above it,
    reaching from above (Sec. 1.1).
``palm``
    The hand palm-up, the object resting on the palm at ``offset_xy`` from its centre,
    the fingers closing on it: the setting of the analysis of Sec. 2.
``bin``
    A walled bin; its objects are dropped at random (seeded, at episode start) and
    settled before the grasp (Figs. 2-3).

A scene is a frozen spec; :func:`scene_mjcf` turns (hand, scene) into the exact XML an
episode compiles and runs.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from enum import StrEnum
from typing import Any

import numpy as np

from simplehands.errors import ParameterError, check_nonnegative, check_positive
from simplehands.geometry.rotations import quat_multiply
from simplehands.hands.mjcf import HAND_SOLIMP, contact_solref, hand_mjcf
from simplehands.hands.mjcf import mjcf_num as _f
from simplehands.hands.simple_hand import SimpleHandSpec
from simplehands.sim.objects_mjcf import lowest_point, object_mjcf

SCENE_KINDS = ("table", "palm", "bin")

#: Palm-down: the hand frame turned half a turn about world x (hand z = world -z).
PALM_DOWN = (0.0, 1.0, 0.0, 0.0)
PALM_UP = (1.0, 0.0, 0.0, 0.0)
#: Height of the palm in the palm scene (m): well above the floor, so an object that
#: falls off lands far from the hand.
PALM_SCENE_HEIGHT = 0.4
#: Friction of the bin and its parts for capture measurements with ``bin_hand`` (the
#: SceneSpec default stays 0, the paper's frictionless analysis): (tuned) the smallest
#: that let the fingertips drag lying parts instead of sliding over them
#: (docs/derivations/capture.md).
BIN_FRICTION = 0.1
#: Clearance between the open fingertips and the highest object at the start (m).
START_CLEARANCE = 0.01

#: The MuJoCo step of the table and palm scenes (s): 2 ms, at which the settled
#: encoders match the analytic contact angle within 1 mrad (tests/sim/test_agreement.py)
#: and this hand runs ~120 k steps/s. (tuned)
TIMESTEP = 0.002


class Contacts(StrEnum):
    """How hard the contacts of a bin scene are (docs/derivations/contacts.md).

    ``soft`` (the default): the bin steps like the table and the palm (``TIMESTEP``),
    cylinders collide as MuJoCo cylinders, the shaken bin moves once per control
    chunk; fingers reach up to ~1.5 mm into parts and parts up to ~10 mm into each
    other in swept heaps. ``hard``: every penetration within issue 12's bounds
    (finger/palm-part 0.5 mm, part-part and part-bin 1 mm) on the designs measured,
    at 2-3x the CPU: a ``BIN_TIMESTEP`` step, cylinders as inscribed
    ``BIN_CYLINDER_FACETS``-face prisms, the bin moved every ``HARD_SHAKE_MOVE_PERIOD``.
    ``hard`` is not the default because its prisms change what is captured (the bin
    hand holds one part in 0.35 of 100 grasps with 24 faces, 0.54 with 48, 0.59 with
    true cylinders at 1 ms): the outcome is not converged in the facet count.
    Table and palm scenes ignore it.
    """

    SOFT = "soft"
    HARD = "hard"


#: The MuJoCo step of ``hard`` bin scenes (s): the longest at which the bin grasps keep
#: every penetration within issue 12's bounds (docs/derivations/contacts.md). (tuned)
BIN_TIMESTEP = 0.001

#: Cylinder parts in ``hard`` bins collide as the prism of this many faces inscribed in
#: them (``objects_mjcf.cylinder_prism``): two side-by-side cylinders get one MuJoCo
#: contact point and sank 2-3 mm into each other in swept heaps; 24 faces kept every
#: part-part penetration within 0.3 mm (docs/derivations/contacts.md). The flats lie
#: 0.1 mm inside a 12 mm cylinder. (tuned)
BIN_CYLINDER_FACETS = 24
#: How often the shaken bin of a ``hard`` scene is put on its circle (s); once per
#: 40 ms control chunk its walls jumped 7.5 mm at a time into the parts. (tuned)
HARD_SHAKE_MOVE_PERIOD = 0.002

#: MuJoCo ``<option>`` attributes besides the step (docs/derivations/contacts.md
#: compares cone, impratio and noslip candidates against these).
SOLVER_OPTIONS = 'integrator="implicitfast" cone="pyramidal"'
#: Attributes of the ``<option><flag/></option>`` element of bin scenes (e.g.
#: ``multiccd="enable"``); empty writes no flag element.
BIN_FLAGS = ""


@dataclass(frozen=True, slots=True)
class SceneSpec:
    """Where the hand meets its objects.

    Parameters
    ----------
    kind : str
        ``table``, ``palm`` or ``bin``.
    objects : tuple of (object, int)
        Objects from ``simplehands.geometry`` and how many of each (as returned by
        ``parse_object_counts``); ``table`` and ``palm`` take exactly one object.
    offset_xy : (2,) float, m
        ``palm``: the object's start on the palm, in the hand frame. ``table``: the
        object's position relative to the point under the hand's axis.
    object_quat : (4,) float, wxyz
        Initial orientation of the single object (world frame for ``table``, hand
        frame for ``palm``).
    friction : float
        Friction of the objects, table and bin (the hand's own is in the hand spec).
    timestep : float, s
        MuJoCo step; 0 (the default) takes the scene's: ``BIN_TIMESTEP`` (1 ms) in a
        bin with ``contacts="hard"``, else ``TIMESTEP`` (2 ms). The contacts' time
        constant follows the step.
    bin_half_width, bin_wall_height : float, m
        Inner half-width and wall height of the square bin.
    contacts : {"soft", "hard"}
        The bin's contact profile (:class:`Contacts`); ``soft`` by default.
    placements : tuple of (7,) float, optional
        Start poses ``[x, y, z, qw, qx, qy, qz]`` (world, m) of every object, for
        constructed cases: instead of the bin's random drop (the objects still settle
        before the grasp) or the single object's default place (then ``table`` and
        ``palm`` may hold several objects).
    """

    kind: str = "table"
    objects: tuple[tuple[Any, int], ...] = ()
    offset_xy: tuple[float, float] = (0.0, 0.0)
    object_quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)
    friction: float = 0.0  # (paper) low friction everywhere
    timestep: float = 0.0  # the kind's step (TIMESTEP, or BIN_TIMESTEP for hard bins)
    bin_half_width: float = 0.1  # (real) a 20 cm tote
    bin_wall_height: float = 0.06  # (real)
    placements: tuple[tuple[float, ...], ...] | None = None
    contacts: str = Contacts.SOFT
    _names: tuple[str, ...] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.kind not in SCENE_KINDS:
            raise ParameterError("scene", self.kind, f"one of {', '.join(SCENE_KINDS)}")
        objects = tuple((o, int(n)) for o, n in self.objects)
        if any(n < 1 for _, n in objects):
            raise ParameterError("objects", self.objects, "a count >= 1 for every object")
        total = sum(n for _, n in objects)
        if self.kind in ("table", "palm") and total != 1 and self.placements is None:
            raise ParameterError("objects", total, f"exactly one object in the {self.kind} scene")
        if self.kind == "bin" and not 1 <= total <= 40:
            raise ParameterError("objects", total, "1 to 40 objects in the bin")
        object.__setattr__(self, "objects", objects)
        off = tuple(float(v) for v in self.offset_xy)
        if len(off) != 2 or not all(np.isfinite(off)):
            raise ParameterError("offset_xy", self.offset_xy, "two finite numbers (m)")
        object.__setattr__(self, "offset_xy", off)
        q = np.asarray(self.object_quat, dtype=np.float64)
        if q.shape != (4,) or not np.all(np.isfinite(q)) or np.linalg.norm(q) < 1e-9:
            raise ParameterError("object_quat", self.object_quat, "a non-zero quaternion wxyz")
        object.__setattr__(self, "object_quat", tuple(float(v) for v in q / np.linalg.norm(q)))
        object.__setattr__(self, "friction", check_nonnegative("friction", self.friction))
        if self.contacts not in tuple(Contacts):
            raise ParameterError("contacts", self.contacts, "soft or hard")
        object.__setattr__(self, "contacts", Contacts(self.contacts))
        step = self.timestep or (BIN_TIMESTEP if self.hard else TIMESTEP)
        object.__setattr__(self, "timestep", check_positive("timestep", step))
        if self.timestep > 0.01:
            raise ParameterError("timestep", self.timestep, "a step of at most 0.01 s")
        check_positive("bin_half_width", self.bin_half_width)
        check_positive("bin_wall_height", self.bin_wall_height)
        if self.placements is not None:
            pl = tuple(tuple(float(v) for v in p) for p in self.placements)
            if len(pl) != total or any(len(p) != 7 or not all(np.isfinite(p)) for p in pl):
                raise ParameterError(
                    "placements", self.placements, f"{total} poses of 7 finite numbers"
                )
            object.__setattr__(self, "placements", pl)
        names = tuple(f"obj_{k}" for k in range(total))
        object.__setattr__(self, "_names", names)

    @property
    def hard(self) -> bool:
        """A bin scene with the ``hard`` contact profile (:class:`Contacts`)."""
        return self.kind == "bin" and self.contacts == Contacts.HARD

    @property
    def cylinder_facets(self) -> int:
        """Faces of the prism cylinders collide as (0: MuJoCo cylinders)."""
        return BIN_CYLINDER_FACETS if self.hard else 0

    @property
    def shake_move_period(self) -> float | None:
        """How often the shaken bin moves (s); None: once per control chunk."""
        return HARD_SHAKE_MOVE_PERIOD if self.hard else None

    @property
    def object_names(self) -> tuple[str, ...]:
        """Body names of the objects, ``obj_0`` ... in the order of ``objects``."""
        return self._names

    def object_list(self) -> tuple[Any, ...]:
        """Every object instance, repeated by its count, in body order."""
        return tuple(o for o, n in self.objects for _ in range(n))

    def to_dict(self) -> dict[str, Any]:
        """Plain-type description (objects via their own ``to_dict``)."""
        return {
            "kind": self.kind,
            "objects": [
                {"object": o.to_dict() if hasattr(o, "to_dict") else str(o), "count": n}
                for o, n in self.objects
            ],
            "offset_xy": list(self.offset_xy),
            "object_quat": list(self.object_quat),
            "friction": self.friction,
            "timestep": self.timestep,
            "contacts": str(self.contacts),
            "bin_half_width": self.bin_half_width,
            "bin_wall_height": self.bin_wall_height,
            "placements": None if self.placements is None else [list(p) for p in self.placements],
        }


@dataclass(frozen=True, slots=True)
class SceneLayout:
    """What an episode needs to know about a built scene (besides the model)."""

    xml: str
    palm_down: bool
    object_names: tuple[str, ...]
    floor_geoms: tuple[str, ...]


def _start_height(hand: SimpleHandSpec, top: float) -> float:
    """Palm height that puts the open fingertips START_CLEARANCE above ``top``."""
    tip_drop = hand.finger_length * max(np.cos(hand.open_angle), 0.0) + hand.finger_radius
    return float(top + tip_drop + START_CLEARANCE)


def initial_state(
    hand: SimpleHandSpec, scene: SceneSpec
) -> tuple[float, tuple[tuple[float, ...], ...]]:
    """Where an episode starts: the palm's height and every object's world pose.

    These are set on the state at reset, not compiled into the model, so that
    episodes that differ only in where things start share one compiled model.

    Returns
    -------
    palm_z : float, m
        World height of the palm centre (the wrist z joint).
    poses : tuple of (7,) float
        ``[x, y, z, qw, qx, qy, qz]`` of every object in the world.
    """
    objs = scene.object_list()
    if scene.kind == "bin":
        # Parked in a row beside the bin; the episode drops them (sim.prep).
        poses = tuple((3.0 + 0.3 * k, 0.0, 0.5, 1.0, 0.0, 0.0, 0.0) for k in range(len(objs)))
        return _start_height(hand, scene.bin_wall_height), scene.placements or poses
    if scene.placements is not None:
        tops = [
            p[2] + float(o.bounding_radius) for o, p in zip(objs, scene.placements, strict=True)
        ]
        palm_z = PALM_SCENE_HEIGHT if scene.kind == "palm" else _start_height(hand, max(tops))
        return palm_z, scene.placements
    obj = objs[0]
    q = np.asarray(scene.object_quat)
    low = lowest_point(obj, q)
    x, y = scene.offset_xy
    if scene.kind == "palm":
        pose = (x, y, PALM_SCENE_HEIGHT - low, *q)
        return PALM_SCENE_HEIGHT, (tuple(float(v) for v in pose),)
    pose = (x, y, -low, *q)
    return _start_height(hand, _top(obj, q) - low), (tuple(float(v) for v in pose),)


def scene_mjcf(hand: SimpleHandSpec, scene: SceneSpec) -> SceneLayout:
    """The exact MJCF an episode runs for ``hand`` in ``scene``.

    The model holds no start poses (:func:`initial_state` sets them at reset): the
    wrist is mounted at the world origin, so its z joint is the palm's height, and
    the objects are parked beside the scene.

    Returns
    -------
    SceneLayout
        The XML and the facts the episode needs (palm orientation, object and floor
        names).
    """
    objs = scene.object_list()
    bodies: list[str] = []
    assets: list[str] = []
    floor = ["floor"]
    walls = ""
    ground_z = 0.0
    palm_down = scene.kind != "palm"
    mount = (0.0, 0.0, 0.0)
    if scene.kind == "bin":
        w, h = scene.bin_half_width, scene.bin_wall_height
        t = 0.01
        # The bin is a mocap body so that it can be shaken (sim.prep); its floor's top
        # is at z = 0, the ground plane far below catches anything thrown out.
        wall = [
            f'<geom name="bin_floor" class="environment" type="box" size="{_f(w + 2 * t)} '
            f'{_f(w + 2 * t)} {_f(t)}" pos="0 0 {_f(-t)}" material="bin"/>'
        ]
        floor.append("bin_floor")
        for k, (cx, cy, sx, sy) in enumerate(
            [
                (w + t, 0, t, w + 2 * t),
                (-w - t, 0, t, w + 2 * t),
                (0, w + t, w, t),
                (0, -w - t, w, t),
            ]
        ):
            wall.append(
                f'<geom name="bin_wall_{k}" class="environment" type="box" '
                f'size="{_f(sx)} {_f(sy)} {_f(0.5 * h)}" '
                f'pos="{_f(cx)} {_f(cy)} {_f(0.5 * h)}" material="bin"/>'
            )
            floor.append(f"bin_wall_{k}")
        walls = (
            '<body name="bin" mocap="true" pos="0 0 0">\n      '
            + "\n      ".join(wall)
            + "\n    </body>"
        )
        ground_z = -0.3
    for k, obj in enumerate(objs):
        om = object_mjcf(
            obj,
            f"obj_{k}",
            pos=(3.0 + 0.3 * k, 0.0, 0.5),
            friction=scene.friction,
            timestep=scene.timestep,
            cylinder_facets=scene.cylinder_facets,
        )
        bodies.append(om.body)
        assets.append(om.assets)
    hm = hand_mjcf(
        hand, mount=mount, palm_quat=PALM_DOWN if palm_down else PALM_UP, timestep=scene.timestep
    )
    env_contact = (
        'condim="1" friction="0 0 0"'
        if scene.friction == 0.0
        else f'condim="3" friction="{_f(scene.friction)} 0.005 0.0001"'
    )
    xml = f"""<mujoco model="simplehands_{scene.kind}">
  <!-- Generated by simplehands.sim.scene from a SimpleHandSpec and a SceneSpec. -->
  <compiler angle="radian" autolimits="true"/>
  <option timestep="{_f(scene.timestep)}" {SOLVER_OPTIONS}{_flags(scene)}
  <!-- implicitfast: the joint and servo damping are integrated implicitly, which keeps
       the light fingers stable at the 2 ms step. -->
  <visual>
    <global offwidth="640" offheight="480"/>
    <quality shadowsize="1024"/>
  </visual>
  <asset>
    <texture name="grid" type="2d" builtin="checker" rgb1="0.2 0.3 0.4" rgb2="0.3 0.4 0.5"
             width="256" height="256"/>
    <material name="floor" texture="grid" texrepeat="8 8" reflectance="0.1"/>
    <material name="bin" rgba="0.4 0.5 0.4 0.5"/>
    {"".join(assets)}
  </asset>
  <default>{hm.defaults}
    <default class="environment">
      <!-- as stiff as the hand's contacts (hands/mjcf.py): the default solref let a
           5 N press sink a light part 12 mm into the table. (tuned) -->
      <geom {env_contact} solref="{contact_solref(scene.timestep)}" solimp="{HAND_SOLIMP}"/>
    </default>
  </default>
  <worldbody>
    <light pos="0 0 2" dir="0 0 -1" directional="true"/>
    <geom name="floor" class="environment" type="plane" size="2 2 0.05" material="floor"
          pos="0 0 {_f(ground_z)}"/>
    {walls}{hm.body}{"".join(bodies)}
  </worldbody>
  <contact>{hm.contacts}
  </contact>
  <tendon>{hm.tendons}
  </tendon>
  <actuator>{hm.actuators}
  </actuator>
  <sensor>{hm.sensors}
  </sensor>
</mujoco>
"""
    return SceneLayout(xml, palm_down, scene.object_names, tuple(floor))


def _flags(scene: SceneSpec) -> str:
    """The rest of the ``<option`` element: a ``<flag>`` child in bin scenes if any."""
    if not scene.hard or not BIN_FLAGS:
        return "/>"
    return f"><flag {BIN_FLAGS}/></option>"


def _top(obj: Any, quat: Any) -> float:
    """Highest z of the object's surface with its frame at the origin (m)."""
    # The highest point is the lowest point of the object turned upside down about x.
    flip = np.array([0.0, 1.0, 0.0, 0.0])
    q = quat_multiply(flip, np.asarray(quat, dtype=np.float64))
    return -lowest_point(obj, q)
