"""Objects by name, and object/count lists as the CLI spells them.

Names (:func:`make_object`)::

    sphere | cylinder | box | capsule | prism345 | mug
    prism:X1,Y1;X2,Y2;X3,Y3[;...]   any convex polygon, vertices in metres
    mesh:PATH                       an STL/OBJ/PLY file read with trimesh

Default sizes suit a simple hand whose palm radius is about 0.05 m (the sim's default):
each object fits under the palm, and a finger of ~0.06 m can close over it.

Counts (:func:`parse_object_counts`)::

    LIST  := ITEM ("," ITEM)*
    ITEM  := NAME [":" COUNT]          COUNT a positive integer; bare NAME means 1

Items are split at commas that are followed by a letter (an object name always starts
with one, a coordinate never does), so ``"prism:0,0;0.03,0;0,0.04:2,sphere"`` is a
prism twice and a sphere once. The count is a trailing ``:DIGITS``, so
``"mesh:parts/bracket.stl:3"`` is three meshes. Consequently a mesh path must not
contain a comma followed by a letter, nor end in ``:DIGITS``.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from typing import Any

import numpy as np

from simplehands.errors import ParameterError
from simplehands.geometry.objects import (
    PLASTIC_DENSITY,
    Box,
    Capsule,
    Cylinder,
    ObjectSpec,
    Prism,
    Sphere,
)
from simplehands.geometry.polygon import ConvexPolygon

#: Scale of the paper's 3-4-5 prism (Fig. 9: sides 3, 4, 5, height 1): 1 cm per unit,
#: so its sides are 0.03/0.04/0.05 m and its height 0.01 m, a part the default hand
#: (palm radius 0.05 m) can hold flat against its palm.
PRISM345_SCALE = 0.01


def _sphere(**kw: Any) -> ObjectSpec:
    # r = 0.03 m: 0.6 of the palm radius, a "large" sphere in the sense of Fig. 5,
    # which the three fingers grasp stably.
    return Sphere(**{"radius": 0.03, **kw})


def _cylinder(**kw: Any) -> ObjectSpec:
    # r = 0.012 m, length 0.06 m: a dowel-like bin part (Fig. 3). Its diameter is about
    # half the palm radius, so two can end up in one grasp (the failure the hand must
    # detect), and its length exceeds the palm radius, so lying on its side is the
    # only likely resting pose and the grasp aligns it across the fingers.
    return Cylinder(**{"radius": 0.012, "length": 0.06, **kw})


def _box(**kw: Any) -> ObjectSpec:
    # 40 x 30 x 20 mm: three distinct edges, so the symmetry group is D2 (4 rotations),
    # the generic box; about the size of the other defaults.
    return Box(**{"size": (0.04, 0.03, 0.02), **kw})


def _capsule(**kw: Any) -> ObjectSpec:
    # r = 0.01 m, straight part 0.04 m (0.06 m overall): rounded like a pill or a
    # pen cap; the same overall length as the default cylinder.
    return Capsule(**{"radius": 0.01, "length": 0.04, **kw})


def _prism345(**kw: Any) -> ObjectSpec:
    scale = kw.pop("scale", PRISM345_SCALE)
    poly = ConvexPolygon.triangle_345(scale)
    return Prism(poly, **{"height": scale, **kw})


def _mug(**kw: Any) -> ObjectSpec:
    # The mug of Sec. 3 (Fig. 10), in its own module: a tapered cup and a handle.
    from simplehands.geometry.mug import Mug

    return Mug(**kw)


_FACTORIES: dict[str, Callable[..., ObjectSpec]] = {
    "mug": _mug,
    "sphere": _sphere,
    "cylinder": _cylinder,
    "box": _box,
    "capsule": _capsule,
    "prism345": _prism345,
}

#: The overrides each name accepts (dataclass fields, plus ``scale`` for prisms/meshes).
OVERRIDES: dict[str, tuple[str, ...]] = {
    "sphere": ("radius", "density"),
    "cylinder": ("radius", "length", "density"),
    "box": ("size", "density"),
    "capsule": ("radius", "length", "density"),
    "prism345": ("height", "density", "scale"),
    "prism": ("height", "density"),
    "mesh": ("scale", "density"),
    "mug": ("top_radius", "bottom_radius", "height", "wall", "handle_radius", "density"),
}

VALID_NAMES = "sphere, cylinder, box, capsule, prism345, mug, 'prism:X1,Y1;X2,Y2;...', 'mesh:PATH'"


def parse_polygon(text: str) -> ConvexPolygon:
    """The polygon of ``"X1,Y1;X2,Y2;..."`` (m); raises ParameterError("object", ...)."""
    try:
        pts = [[float(c) for c in p.split(",")] for p in text.strip().strip(";").split(";")]
        arr = np.array(pts, dtype=np.float64)
        if arr.ndim != 2 or arr.shape[1] != 2:
            raise ValueError
    except ValueError:
        raise ParameterError(
            "object", f"prism:{text}", "'prism:X1,Y1;X2,Y2;X3,Y3[;...]' with numbers in m"
        ) from None
    try:
        return ConvexPolygon(arr)
    except ParameterError as exc:
        raise ParameterError("object", f"prism:{text}", f"a convex polygon ({exc})") from None


def make_object(name: str, **overrides: Any) -> ObjectSpec:
    """An object by catalog name with optional size/density overrides.

    Parameters
    ----------
    name : str
        See the module docstring for the names.
    **overrides
        ``radius``, ``length``, ``size``, ``height``, ``density`` (SI), ``scale``; which
        apply depends on the object (:data:`OVERRIDES`).

    Raises
    ------
    ParameterError
        ``object`` for an unknown name (listing the valid ones) or a bad polygon/mesh;
        the override's own name for a bad or inapplicable value.
    """
    if not isinstance(name, str) or not name.strip():
        raise ParameterError("object", name, f"one of {VALID_NAMES}")
    key, _, arg = name.strip().partition(":")
    key = key.strip().lower()
    if key not in OVERRIDES or (key in _FACTORIES and arg) or (key not in _FACTORIES and not arg):
        raise ParameterError("object", name, f"one of {VALID_NAMES}")
    for k in overrides:
        if k not in OVERRIDES[key]:
            raise ParameterError(k, overrides[k], f"an override of {key}: {list(OVERRIDES[key])}")
    if key in _FACTORIES:
        return _FACTORIES[key](**overrides)
    if key == "prism":
        return Prism(parse_polygon(arg), **overrides)
    from simplehands.geometry.mesh import MeshObject  # trimesh only when needed

    mesh: ObjectSpec = MeshObject.load(arg.strip(), **{"density": PLASTIC_DENSITY, **overrides})
    return mesh


_ITEM_SPLIT = re.compile(r",\s*(?=[A-Za-z])")
_COUNT = re.compile(r"^(?P<name>.*?):(?P<count>\s*\d+\s*)$")


def parse_object_counts(text: str, **overrides: Any) -> tuple[tuple[ObjectSpec, int], ...]:
    """Objects and how many of each: ``"cylinder:10,prism345:8"`` (grammar above).

    ``overrides`` apply to every item that accepts them (e.g. ``density``).

    Returns
    -------
    tuple of (ObjectSpec, int)
        In the order given; a name listed twice stays two entries.
    """
    if not isinstance(text, str) or not text.strip():
        raise ParameterError("objects", text, "a list like 'cylinder:10,prism345:8'")
    out: list[tuple[ObjectSpec, int]] = []
    for item in _ITEM_SPLIT.split(text.strip()):
        item = item.strip()
        m = _COUNT.match(item)
        name, count = (m.group("name"), int(m.group("count"))) if m else (item, 1)
        if count < 1:
            raise ParameterError("objects", item, "a count >= 1 after the name (NAME:COUNT)")
        key = name.partition(":")[0].strip().lower()
        kw = {k: v for k, v in overrides.items() if k in OVERRIDES.get(key, ())}
        out.append((make_object(name, **kw), count))
    return tuple(out)


_KINDS = ("sphere", "cylinder", "box", "capsule", "prism", "mesh", "mug")


def object_from_dict(d: dict[str, Any]) -> ObjectSpec:
    """Rebuild an object from its :meth:`to_dict` form (meshes are re-read from disk).

    Here, above every object module, so that no object module imports another
    (``objects`` ↔ ``mesh`` and ``objects`` → ``mug`` → ``resting`` → ``objects`` were
    circles).
    """
    if not isinstance(d, dict) or d.get("kind") not in _KINDS:
        kind = d.get("kind") if isinstance(d, dict) else d
        raise ParameterError("object", kind, f"a dict with kind in {list(_KINDS)}")
    kind = d["kind"]
    args = {k: v for k, v in d.items() if k != "kind"}
    try:
        if kind == "sphere":
            return Sphere(**args)
        if kind == "cylinder":
            return Cylinder(**args)
        if kind == "capsule":
            return Capsule(**args)
        if kind == "box":
            return Box(size=tuple(args.pop("size")), **args)
        if kind == "prism":
            poly = ConvexPolygon(np.asarray(args.pop("vertices"), dtype=np.float64))
            return Prism(poly, **args)
        if kind == "mug":
            from simplehands.geometry.mug import Mug

            return Mug(**args)
    except TypeError as exc:  # unknown or missing keys
        raise ParameterError("object", d, f"the fields of a {kind} ({exc})") from None
    # trimesh only when needed
    from simplehands.geometry.mesh import MeshObject

    mesh: ObjectSpec = MeshObject.from_dict(d)
    return mesh
