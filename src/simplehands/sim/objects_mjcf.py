"""Objects (``simplehands.geometry`` shapes) as MJCF bodies, geoms and mesh assets.

Each object becomes one free body whose frame is the object's own frame O; its shapes
become geoms at their poses in O, and its mass properties are written explicitly
(``<inertial>`` at the object's centre of mass with its full inertia) so MuJoCo does
not re-derive them from geom densities.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from simplehands.errors import ParameterError
from simplehands.hands.mjcf import HAND_SOLIMP, contact_solref
from simplehands.hands.mjcf import mjcf_num as _f


@dataclass(frozen=True, slots=True)
class ObjectMJCF:
    """One object's MJCF: the ``<body>`` (free joint included) and its mesh assets."""

    body: str
    assets: str


def _vec(xs: Any) -> str:
    return " ".join(_f(x) for x in np.asarray(xs, dtype=np.float64).ravel())


def quat_to_matrix(quat: Any) -> NDArray[np.float64]:
    """Rotation matrix (3, 3) of a unit quaternion (w, x, y, z)."""
    w, x, y, z = np.asarray(quat, dtype=np.float64) / np.linalg.norm(quat)
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def cylinder_prism(radius: float, half_length: float, facets: int) -> NDArray[np.float64]:
    """Vertices (2 n, 3) of the ``facets``-gon prism inscribed in a cylinder (axis z).

    MuJoCo gives two parallel cylinders lying side by side one contact point on their
    line of contact, and in a swept heap such a pair rocked about it and sank 2-3 mm
    into each other at a 1 ms step; as a prism (a convex mesh) the pair touches face
    to face and multiccd gives it several points (docs/derivations/contacts.md).
    """
    t = np.linspace(0.0, 2.0 * np.pi, facets, endpoint=False)
    ring = np.stack([radius * np.cos(t), radius * np.sin(t)], axis=1)
    top = np.column_stack([ring, np.full(facets, half_length)])
    bottom = np.column_stack([ring, np.full(facets, -half_length)])
    return np.concatenate([top, bottom])


def _shape_geom(shape: Any, name: str, mesh_name: str | None, contact: str, timestep: float) -> str:
    kind = shape.kind
    pos = _vec(shape.pos)
    quat = _vec(shape.quat)
    common = (
        f'name="{name}" pos="{pos}" quat="{quat}" {contact} group="1" rgba="0.85 0.45 0.2 1" '
        f'solref="{contact_solref(timestep)}" solimp="{HAND_SOLIMP}"'
    )
    if mesh_name is not None:
        return f'<geom type="mesh" mesh="{mesh_name}" {common} density="0"/>'
    if kind not in ("sphere", "cylinder", "box", "capsule"):
        raise ParameterError("shape.kind", kind, "sphere, cylinder, box, capsule or mesh")
    return f'<geom type="{kind}" size="{_vec(shape.size)}" {common} density="0"/>'


def object_mjcf(
    obj: Any,
    body_name: str,
    *,
    pos: Any = (0.0, 0.0, 0.0),
    quat: Any = (1.0, 0.0, 0.0, 0.0),
    friction: float = 0.0,
    timestep: float = 0.002,
    cylinder_facets: int = 0,
) -> ObjectMJCF:
    """MJCF of one object as a free body.

    Parameters
    ----------
    obj : object with ``shapes()``, ``mass``, ``com`` (3,) and ``inertia`` (3, 3)
        An object from ``simplehands.geometry`` (e.g. ``make_object("sphere")``).
    body_name : str
        Unique body (and free joint) name; geoms are ``{body_name}_g{k}``.
    pos : (3,) float, m
        Initial position of the object frame in the world.
    quat : (4,) float, wxyz
        Initial orientation in the world.
    friction : float
        Coulomb friction of the object's surfaces against the environment and other
        objects; 0 is frictionless. (Hand contacts take the hand's friction.)
    timestep : float, s
        The scene's step: the contact time constant follows it
        (``hands.mjcf.contact_solref``).
    cylinder_facets : int
        0: cylinders collide as MuJoCo cylinders; n >= 3: as the n-gon prism inscribed
        in them (:func:`cylinder_prism`; mass and inertia stay the cylinder's).
    """
    contact = (
        'condim="1" friction="0 0 0"'
        if friction == 0.0
        else f'condim="3" friction="{_f(friction)} 0.005 0.0001"'
    )
    geoms = []
    assets = []
    for k, shape in enumerate(obj.shapes()):
        mesh_name = None
        if shape.kind == "mesh" or (shape.kind == "cylinder" and cylinder_facets >= 3):
            mesh_name = f"{body_name}_mesh{k}"
            verts = (
                np.asarray(shape.vertices, dtype=np.float64)
                if shape.kind == "mesh"
                else cylinder_prism(shape.size[0], shape.size[1], cylinder_facets)
            )
            assets.append(f'<mesh name="{mesh_name}" vertex="{_vec(verts)}"/>')
        geoms.append(_shape_geom(shape, f"{body_name}_g{k}", mesh_name, contact, timestep))
    inertia = np.asarray(obj.inertia, dtype=np.float64)
    full = (
        inertia[0, 0],
        inertia[1, 1],
        inertia[2, 2],
        inertia[0, 1],
        inertia[0, 2],
        inertia[1, 2],
    )
    geom_xml = "\n      ".join(geoms)
    body = f"""
    <body name="{body_name}" pos="{_vec(pos)}" quat="{_vec(quat)}">
      <!-- solref/solimp as stiff as the hand's (hands/mjcf.py), so objects neither sink
           into the palm and table nor into each other. (tuned) -->
      <freejoint name="{body_name}"/>
      <inertial pos="{_vec(obj.com)}" mass="{_f(obj.mass)}" fullinertia="{_vec(full)}"/>
      {geom_xml}
    </body>"""
    return ObjectMJCF(body, "\n    ".join(assets))


def lowest_point(obj: Any, quat: Any = (1.0, 0.0, 0.0, 0.0)) -> float:
    """Lowest z of the object's surface with its frame at the origin, rotated by ``quat``.

    Used to rest an object exactly on a surface. Exact for the primitives (support
    function in -z of each shape) and for meshes (their vertices).

    Returns
    -------
    float, m
        Minimum z over every shape (negative: below the object's origin).
    """
    r_wo = quat_to_matrix(quat)
    lowest = np.inf
    for shape in obj.shapes():
        r = r_wo @ quat_to_matrix(shape.quat)
        c = r_wo @ np.asarray(shape.pos, dtype=np.float64)
        size = np.asarray(shape.size, dtype=np.float64)
        axis = r[:, 2]  # the shape's local z in the world
        if shape.kind == "sphere":
            z = c[2] - size[0]
        elif shape.kind == "capsule":
            z = c[2] - abs(axis[2]) * size[1] - size[0]
        elif shape.kind == "cylinder":
            # Lowest point of the lower end disk: centre minus radius times the
            # horizontal part of the axis.
            z = c[2] - abs(axis[2]) * size[1] - size[0] * np.sqrt(max(0.0, 1.0 - axis[2] ** 2))
        elif shape.kind == "box":
            z = c[2] - float(np.sum(np.abs(r[2, :]) * size[:3]))
        else:
            verts = np.asarray(shape.vertices, dtype=np.float64)
            z = float(np.min(verts @ r[2, :])) + c[2]
        lowest = min(lowest, float(z))
    return float(lowest)
