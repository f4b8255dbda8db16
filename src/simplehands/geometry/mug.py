"""The mug of Sec. 3 (Fig. 10): a slightly tapered cup with a handle, as convex parts.

A mug is not convex, and MuJoCo collides every geom through its convex hull, so the mug
is given to it as convex parts. The decomposition here is exact for the polygonal mug it
describes (no approximate convex decomposition such as CoACD is needed):

* the wall: ``n_wall`` wedges, each the hexahedron between two consecutive vertices of
  the outer and the inner ``n_wall``-gon (both taper linearly from ``bottom_radius`` to
  ``top_radius``; the four corners of each face are coplanar because the chords at the
  bottom and the top are parallel), so every wedge is convex;
* the bottom: the frustum under the inner wall, ``wall`` thick;
* the handle: a half ring on the +x side in the x-z plane, ``n_handle`` segments, each
  the hull of two square cross-sections of side ``2 handle_half``, normal to the ring.

The parts do not overlap (the handle's ends touch the wall's outer face), so the mug's
mass properties are the sums of its parts', each computed exactly for its polyhedron
(:func:`convex_mass_properties`, tetrahedra from the centroid). The object frame O has
its origin at the centre of mass, its z along the mug's axis (bottom to rim) and x
toward the handle.

Default sizes: a small coffee mug (real), 90 mm tall, 72 mm across the rim, 64 mm
across the base, 4 mm walls, a handle ring of 22 mm radius; ceramic density. It is
sized for the Barrett hand's finger circle (its proximal joints 50-75 mm from the palm
axis), which an ordinary 82 mm mug would touch before closing.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.spatial import ConvexHull

from simplehands.errors import ParameterError, check_int_range, check_positive
from simplehands.geometry.shapes import Shape
from simplehands.geometry.symmetry import SymmetryGroup

FloatArray = NDArray[np.float64]

#: Density of glazed stoneware, kg/m^3 (real; 2300-2500).
CERAMIC_DENSITY = 2400.0

#: Pose classes of a mug on a table, by where its axis points (Sec. 3.2, Fig. 10).
MUG_CLASSES = ("upright", "inverted", "side")

#: The axis within this angle of vertical is upright/inverted; beyond it the mug lies on
#: its side. A tapered mug on its side tilts its axis by the taper angle (a few degrees),
#: far from this; half-way between vertical and horizontal is the natural boundary.
CLASS_ANGLE = math.radians(45.0)


def convex_mass_properties(points: FloatArray) -> tuple[float, FloatArray, FloatArray]:
    """Volume, centre of mass and second moment of the convex hull of ``points``.

    Tetrahedra from an interior point to every hull triangle; for a tetrahedron with
    vertices v_0..v_3 of volume V, ``int x x^T dV = V/20 (sum v_i v_i^T + s s^T)``
    with ``s = sum v_i`` (the standard closed form).

    Parameters
    ----------
    points : (k, 3) float, m

    Returns
    -------
    volume : float, m^3
    com : (3,) float, m
    second_moment : (3, 3) float, m^5
        ``int x x^T dV`` about the origin of ``points``' frame.
    """
    hull = ConvexHull(points)
    c = points[hull.vertices].mean(axis=0)
    tri = points[hull.simplices]  # (t, 3, 3)
    a, b, d = tri[:, 0] - c, tri[:, 1] - c, tri[:, 2] - c
    vol = np.abs(np.einsum("ij,ij->i", a, np.cross(b, d))) / 6.0
    verts = np.concatenate([np.broadcast_to(c, (len(tri), 1, 3)), tri], axis=1)  # (t, 4, 3)
    s = verts.sum(axis=1)
    centroid = s / 4.0
    outer = np.einsum("tki,tkj->tij", verts, verts) + np.einsum("ti,tj->tij", s, s)
    volume = float(vol.sum())
    com = (vol[:, None] * centroid).sum(axis=0) / volume
    second = (vol[:, None, None] * outer / 20.0).sum(axis=0)
    return volume, com, second


@dataclass(frozen=True, slots=True)
class Mug:
    """A tapered mug with a handle (module docstring), uniform density, SI units.

    Parameters
    ----------
    top_radius, bottom_radius : float, m
        Outer radius at the rim and at the base (a slight taper: top > bottom).
    height : float, m
    wall : float, m
        Wall and bottom thickness.
    handle_radius : float, m
        Radius of the handle ring's centre line.
    handle_half : float, m
        Half the side of the handle's square cross-section.
    n_wall, n_handle : int
        Wedges of the wall, segments of the handle.
    density : float, kg/m^3
    """

    top_radius: float = 0.032
    bottom_radius: float = 0.025
    height: float = 0.08
    wall: float = 0.0035
    handle_radius: float = 0.020
    handle_half: float = 0.005
    n_wall: int = 16
    n_handle: int = 6
    density: float = CERAMIC_DENSITY
    _parts: tuple[FloatArray, ...] = field(init=False, repr=False, compare=False)
    _mass: tuple[float, FloatArray, FloatArray] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        for name in (
            "top_radius",
            "bottom_radius",
            "height",
            "wall",
            "handle_radius",
            "handle_half",
            "density",
        ):
            object.__setattr__(self, name, check_positive(name, getattr(self, name)))
        object.__setattr__(self, "n_wall", check_int_range("n_wall", self.n_wall, 6, 64))
        object.__setattr__(self, "n_handle", check_int_range("n_handle", self.n_handle, 2, 32))
        if self.wall >= 0.5 * min(self.bottom_radius, self.top_radius, self.height):
            raise ParameterError("wall", self.wall, "less than half the mug's radius and height")
        if self.handle_radius + self.handle_half >= 0.5 * self.height:
            raise ParameterError(
                "handle_radius",
                self.handle_radius,
                f"with handle_half below half the height ({0.5 * self.height:g} m)",
            )
        if self.handle_half >= self.handle_radius:
            raise ParameterError("handle_half", self.handle_half, "less than handle_radius")
        raw = self._raw_parts()
        total_v, first, second = 0.0, np.zeros(3), np.zeros((3, 3))
        for p in raw:
            v, c, s2 = convex_mass_properties(p)
            total_v += v
            first += v * c
            second += s2
        com = first / total_v
        # Second moment about the com, then the inertia tensor per unit density.
        s_com = second - total_v * np.outer(com, com)
        inertia = (np.trace(s_com) * np.eye(3) - s_com) * self.density
        parts = tuple(_ro(p - com) for p in raw)
        object.__setattr__(self, "_parts", parts)
        object.__setattr__(self, "_mass", (total_v, _ro(com), _ro(inertia)))

    # ------------------------------------------------------------ geometry
    def outer_radius(self, z: float) -> float:
        """Outer radius at height ``z`` above the base (m)."""
        return self.bottom_radius + (self.top_radius - self.bottom_radius) * z / self.height

    def _raw_parts(self) -> list[FloatArray]:
        """Convex parts in the mug frame (base centre at the origin, z up)."""
        n, h, t = self.n_wall, self.height, self.wall
        # A wall vertex on the -x side and none on +x: the handle meets the middle of
        # a flat wedge face, whose outer plane is at distance r cos(pi/n) there.
        ang = 2.0 * math.pi * (np.arange(n) + 0.5) / n
        ro = np.array([self.outer_radius(0.0), self.outer_radius(h)])
        ri = ro - t
        parts = []
        for i in range(n):
            a0, a1 = ang[i], ang[(i + 1) % n]
            pts = [
                (r * math.cos(a), r * math.sin(a), z)
                for a in (a0, a1)
                for r, z in (
                    (ro[0], 0.0),
                    (ro[1], h),
                    (ri[0], 0.0),
                    (ri[1], h),
                )
            ]
            parts.append(np.array(pts, dtype=np.float64))
        r_b0, r_bt = ri[0], ri[0] + (ri[1] - ri[0]) * t / h
        bottom = [(r_b0 * math.cos(a), r_b0 * math.sin(a), 0.0) for a in ang]
        bottom += [(r_bt * math.cos(a), r_bt * math.sin(a), t) for a in ang]
        parts.append(np.array(bottom, dtype=np.float64))
        # Handle: centre of the ring on the wall's outer face (the flat wedge face on +x).
        zc = 0.5 * h
        xc = self.outer_radius(zc) * math.cos(math.pi / n)
        phis = np.linspace(0.5 * math.pi, -0.5 * math.pi, self.n_handle + 1)
        a, rh = self.handle_half, self.handle_radius
        for j in range(self.n_handle):
            pts = []
            for phi in (phis[j], phis[j + 1]):
                radial = np.array([math.cos(phi), 0.0, math.sin(phi)])
                centre = np.array([xc, 0.0, zc]) + rh * radial
                for u in (-a, a):
                    for v in (-a, a):
                        pts.append(centre + u * radial + np.array([0.0, v, 0.0]))
            parts.append(np.array(pts, dtype=np.float64))
        return parts

    @property
    def n_body_parts(self) -> int:
        """Parts of the cup (wall wedges and bottom); the handle's follow them."""
        return self.n_wall + 1

    def part_kind(self, index: int) -> str:
        """``wall``, ``bottom`` or ``handle`` for part ``index`` of :meth:`shapes`."""
        if index < self.n_wall:
            return "wall"
        return "bottom" if index == self.n_wall else "handle"

    # ------------------------------------------------------------ ObjectSpec
    @property
    def name(self) -> str:
        return "mug"

    def shapes(self) -> tuple[Shape, ...]:
        return tuple(Shape(kind="mesh", size=(), vertices=p) for p in self._parts)

    @property
    def volume(self) -> float:
        return float(self._mass[0])

    @property
    def mass(self) -> float:
        return self.volume * self.density

    @property
    def com(self) -> FloatArray:
        """The object frame's origin is the centre of mass."""
        return _ro(np.zeros(3))

    @property
    def axis_point(self) -> FloatArray:
        """Where the mug's axis meets its base, in the object frame (m)."""
        return _ro(-np.asarray(self._mass[1]))

    @property
    def inertia(self) -> FloatArray:
        return self._mass[2]

    @property
    def bounding_radius(self) -> float:
        return float(max(np.max(np.linalg.norm(p, axis=1)) for p in self._parts))

    @property
    def symmetry(self) -> SymmetryGroup:
        """Only the identity: the handle breaks the cup's rotational symmetry (its mirror
        symmetry in the x-z plane is a reflection, not a rotation)."""
        return SymmetryGroup.trivial()

    def hull_points(self) -> FloatArray:
        """(k, 3) every part's vertices (the mug's convex hull is theirs)."""
        return np.concatenate(self._parts)

    def resting_poses(self) -> tuple[Any, ...]:
        """Stable rests on a plane, from the hull and the centre of mass (trimesh's
        quasi-static model, as for meshes); labels ``upright``, ``inverted``, ``side``."""
        return hull_resting_poses(self.hull_points(), np.zeros(3))

    def to_dict(self) -> dict[str, Any]:
        return {
            "kind": "mug",
            "top_radius": self.top_radius,
            "bottom_radius": self.bottom_radius,
            "height": self.height,
            "wall": self.wall,
            "handle_radius": self.handle_radius,
            "handle_half": self.handle_half,
            "n_wall": self.n_wall,
            "n_handle": self.n_handle,
            "density": self.density,
        }


def _ro(a: FloatArray) -> FloatArray:
    a = np.array(a, dtype=np.float64)
    a.setflags(write=False)
    return a


def mug_class(quat: Any) -> str:
    """The pose class of an axis-z object (a mug) in world orientation ``quat`` (wxyz).

    ``upright`` when its axis points up within :data:`CLASS_ANGLE`, ``inverted`` when
    it points down, ``side`` otherwise.
    """
    _w, x, y, _z = np.asarray(quat, dtype=np.float64) / np.linalg.norm(quat)
    axis_z = 1.0 - 2.0 * (x * x + y * y)  # world z component of the object's z axis
    if axis_z >= math.cos(CLASS_ANGLE):
        return "upright"
    if axis_z <= -math.cos(CLASS_ANGLE):
        return "inverted"
    return "side"


def hull_resting_poses(points: FloatArray, com: FloatArray) -> tuple[Any, ...]:
    """Resting poses of a solid with hull ``points`` and centre of mass ``com``.

    trimesh's ``compute_stable_poses`` on the convex hull (the quasi-static model of
    :mod:`simplehands.geometry.resting`); each pose labelled by :func:`mug_class`.
    """
    import trimesh

    from simplehands.geometry.resting import RestingPose
    from simplehands.geometry.rotations import matrix_to_quat

    hull = trimesh.convex.convex_hull(points)
    transforms, probs = trimesh.poses.compute_stable_poses(hull, center_mass=com)
    out = []
    for t, p in zip(transforms, probs, strict=True):
        q = matrix_to_quat(np.asarray(t)[:3, :3])
        quat = (float(q[0]), float(q[1]), float(q[2]), float(q[3]))
        out.append(RestingPose(quat, float(t[2, 3]), float(p), mug_class(quat)))
    return tuple(out)
