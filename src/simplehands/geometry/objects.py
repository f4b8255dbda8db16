"""The graspable objects: primitives with exact mass properties, as frozen specs.

Every object is in its own body frame ``O`` (docs/conventions.md): the centroid at the
origin for the primitives, an axis of symmetry along z where there is one. Mass
properties are closed forms for a uniform density; each is checked in the tests against
trimesh's mass properties of a fine triangulation of the same solid. The sphere and the
3-4-5 prism are the paper's test objects (Sec. 2.2, 2.3, Fig. 9); cylinders fill the bin
of Fig. 3.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np
from numpy.typing import NDArray

from simplehands.errors import ParameterError, check_positive
from simplehands.geometry.materials import PLASTIC_DENSITY as PLASTIC_DENSITY
from simplehands.geometry.polygon import ConvexPolygon
from simplehands.geometry.shapes import Shape
from simplehands.geometry.symmetry import SymmetryGroup, box_symmetry, prism_symmetry

FloatArray = NDArray[np.float64]

#: A polygon centroid within this (relative to the polygon size) counts as at the origin.
CENTROID_ATOL = 1e-12


#: Side ratios of the paper's triangle (Fig. 9), used to recognise the 3-4-5 prism.
RATIO_345 = (3.0, 4.0, 5.0)

#: Relative tolerance for recognising a 3-4-5 triangle from float side lengths.
RATIO_RTOL = 1e-6


@runtime_checkable
class ObjectSpec(Protocol):
    """What every object offers (primitives here, meshes in :mod:`geometry.mesh`)."""

    @property
    def name(self) -> str: ...

    @property
    def density(self) -> float: ...

    def shapes(self) -> tuple[Shape, ...]: ...

    @property
    def volume(self) -> float: ...

    @property
    def mass(self) -> float: ...

    @property
    def com(self) -> FloatArray: ...

    @property
    def inertia(self) -> FloatArray: ...

    @property
    def bounding_radius(self) -> float: ...

    @property
    def symmetry(self) -> SymmetryGroup: ...

    def to_dict(self) -> dict[str, Any]: ...


def _set_positive(spec: object, *names: str) -> None:
    """Validate each named field of a frozen spec as a finite number > 0 (stored as float)."""
    for name in names:
        object.__setattr__(spec, name, check_positive(name, getattr(spec, name)))


def _readonly(a: FloatArray) -> FloatArray:
    a.setflags(write=False)
    return a


class _Uniform:
    """Mass properties of a uniform solid centred at its centroid (mixin)."""

    __slots__ = ()
    density: float

    @property
    def volume(self) -> float:
        raise NotImplementedError

    def _unit_inertia(self) -> FloatArray:
        """Inertia about the centroid per unit density, (3, 3) m^5."""
        raise NotImplementedError

    @property
    def mass(self) -> float:
        """Mass, kg."""
        return self.density * self.volume

    @property
    def com(self) -> FloatArray:
        """(3,) float, m: the centre of mass in the object frame (the origin)."""
        return _readonly(np.zeros(3))

    @property
    def inertia(self) -> FloatArray:
        """(3, 3) float, kg m^2: the inertia tensor about the com, object axes."""
        return _readonly(self.density * self._unit_inertia())


@dataclass(frozen=True, slots=True)
class Sphere(_Uniform):
    """A solid sphere of ``radius`` (m); symmetric under all of SO(3)."""

    radius: float = 0.03
    density: float = PLASTIC_DENSITY

    def __post_init__(self) -> None:
        _set_positive(self, "radius", "density")

    @property
    def name(self) -> str:
        return "sphere"

    def shapes(self) -> tuple[Shape, ...]:
        return (Shape("sphere", (self.radius,)),)

    @property
    def volume(self) -> float:
        return 4.0 / 3.0 * math.pi * self.radius**3

    def _unit_inertia(self) -> FloatArray:
        return np.eye(3) * (0.4 * self.volume * self.radius**2)

    @property
    def bounding_radius(self) -> float:
        return self.radius

    @property
    def symmetry(self) -> SymmetryGroup:
        return SymmetryGroup.so3()

    def to_dict(self) -> dict[str, Any]:
        return {"kind": "sphere", "radius": self.radius, "density": self.density}


@dataclass(frozen=True, slots=True)
class Cylinder(_Uniform):
    """A solid cylinder, axis along object z, ``length`` the full length (m)."""

    radius: float = 0.012
    length: float = 0.06
    density: float = PLASTIC_DENSITY

    def __post_init__(self) -> None:
        _set_positive(self, "radius", "length", "density")

    @property
    def name(self) -> str:
        return "cylinder"

    def shapes(self) -> tuple[Shape, ...]:
        return (Shape("cylinder", (self.radius, 0.5 * self.length)),)

    @property
    def volume(self) -> float:
        return math.pi * self.radius**2 * self.length

    def _unit_inertia(self) -> FloatArray:
        v, r, h = self.volume, self.radius, self.length
        side = v * (3.0 * r * r + h * h) / 12.0
        return np.diag([side, side, 0.5 * v * r * r])

    @property
    def bounding_radius(self) -> float:
        return math.hypot(self.radius, 0.5 * self.length)

    @property
    def symmetry(self) -> SymmetryGroup:
        return SymmetryGroup.so2((0.0, 0.0, 1.0), flip=True)

    def to_dict(self) -> dict[str, Any]:
        return {
            "kind": "cylinder",
            "radius": self.radius,
            "length": self.length,
            "density": self.density,
        }


@dataclass(frozen=True, slots=True)
class Box(_Uniform):
    """A solid box with full edge lengths ``size = (lx, ly, lz)`` (m) along object x, y, z."""

    size: tuple[float, float, float] = (0.04, 0.03, 0.02)
    density: float = PLASTIC_DENSITY

    def __post_init__(self) -> None:
        s = tuple(self.size)
        if len(s) != 3:
            raise ParameterError("size", self.size, "three edge lengths (lx, ly, lz)")
        size = tuple(check_positive("size", x) for x in s)
        object.__setattr__(self, "size", size)
        _set_positive(self, "density")

    @property
    def name(self) -> str:
        return "box"

    def shapes(self) -> tuple[Shape, ...]:
        return (Shape("box", tuple(0.5 * x for x in self.size)),)

    @property
    def volume(self) -> float:
        return self.size[0] * self.size[1] * self.size[2]

    def _unit_inertia(self) -> FloatArray:
        a, b, c = (x * x for x in self.size)
        return np.diag([b + c, a + c, a + b]) * (self.volume / 12.0)

    @property
    def bounding_radius(self) -> float:
        return 0.5 * math.sqrt(sum(x * x for x in self.size))

    @property
    def symmetry(self) -> SymmetryGroup:
        return box_symmetry(self.size)

    def to_dict(self) -> dict[str, Any]:
        return {"kind": "box", "size": list(self.size), "density": self.density}


@dataclass(frozen=True, slots=True)
class Capsule(_Uniform):
    """A cylinder of ``length`` (its straight part, m) capped by two hemispheres, axis z."""

    radius: float = 0.01
    length: float = 0.04
    density: float = PLASTIC_DENSITY

    def __post_init__(self) -> None:
        _set_positive(self, "radius", "length", "density")

    @property
    def name(self) -> str:
        return "capsule"

    def shapes(self) -> tuple[Shape, ...]:
        return (Shape("capsule", (self.radius, 0.5 * self.length)),)

    @property
    def volume(self) -> float:
        r = self.radius
        return math.pi * r * r * self.length + 4.0 / 3.0 * math.pi * r**3

    def _unit_inertia(self) -> FloatArray:
        # Cylinder plus two hemispheres (derivation: docs/derivations/objects.md). A
        # hemisphere of volume v_h about a transverse axis through the centre of its flat
        # face has 2/5 v_h r^2; moved by the parallel-axis theorem (via its centroid at
        # 3r/8) to the capsule centre at distance h = L/2 from that face it becomes
        # v_h (2/5 r^2 + h^2 + 3 h r / 4).
        r, h = self.radius, 0.5 * self.length
        v_c = math.pi * r * r * self.length
        v_h = 2.0 / 3.0 * math.pi * r**3
        side = v_c * (3.0 * r * r + self.length**2) / 12.0 + 2.0 * v_h * (
            0.4 * r * r + h * h + 0.75 * h * r
        )
        axial = 0.5 * v_c * r * r + 2.0 * 0.4 * v_h * r * r
        return np.diag([side, side, axial])

    @property
    def bounding_radius(self) -> float:
        return 0.5 * self.length + self.radius

    @property
    def symmetry(self) -> SymmetryGroup:
        return SymmetryGroup.so2((0.0, 0.0, 1.0), flip=True)

    def to_dict(self) -> dict[str, Any]:
        return {
            "kind": "capsule",
            "radius": self.radius,
            "length": self.length,
            "density": self.density,
        }


@dataclass(frozen=True, slots=True, eq=False)
class Prism(_Uniform):
    """A right prism: a convex polygon (m) extruded along z over ``height`` (m).

    The polygon is moved so that its area centroid is at the origin, and the prism spans
    ``z in [-height/2, height/2]``: the object origin is the centre of mass.
    """

    polygon: ConvexPolygon
    height: float = 0.01
    density: float = PLASTIC_DENSITY

    def __post_init__(self) -> None:
        if not isinstance(self.polygon, ConvexPolygon):
            raise ParameterError("polygon", self.polygon, "a ConvexPolygon")
        c = self.polygon.centroid
        scale = float(np.max(np.abs(self.polygon.vertices)))
        # Re-centre only if needed, so to_dict -> from_dict reproduces the vertices bit
        # for bit (a second translation would add rounding noise of ~1e-18 m).
        if float(np.max(np.abs(c))) > CENTROID_ATOL * scale:
            object.__setattr__(self, "polygon", self.polygon.translated(-c))
        _set_positive(self, "height", "density")

    @property
    def name(self) -> str:
        v = self.polygon.vertices
        if v.shape[0] == 3:
            sides = np.sort(np.linalg.norm(np.roll(v, -1, axis=0) - v, axis=1))
            if np.allclose(sides / sides[0] * RATIO_345[0], RATIO_345, rtol=RATIO_RTOL):
                return "prism345"
        return "prism"

    @property
    def vertices(self) -> FloatArray:
        """(2n, 3) float, m: the bottom (z = -h/2) then the top (z = +h/2) polygon."""
        v = self.polygon.vertices
        n = v.shape[0]
        z = 0.5 * self.height
        bottom = np.column_stack([v, np.full(n, -z)])
        top = np.column_stack([v, np.full(n, z)])
        return _readonly(np.vstack([bottom, top]))

    def shapes(self) -> tuple[Shape, ...]:
        return (Shape("mesh", (), vertices=self.vertices),)

    @property
    def volume(self) -> float:
        return self.polygon.area * self.height

    def _unit_inertia(self) -> FloatArray:
        # Area second moments of the polygon about its centroid (Green's theorem over
        # the edges), then extrusion: Ixx = h*int(y^2) + V h^2/12, etc.
        jxx, jyy, jxy = polygon_second_moments(self.polygon.vertices)
        h, v = self.height, self.volume
        return np.array(
            [
                [h * jyy + v * h * h / 12.0, -h * jxy, 0.0],
                [-h * jxy, h * jxx + v * h * h / 12.0, 0.0],
                [0.0, 0.0, h * (jxx + jyy)],
            ]
        )

    @property
    def bounding_radius(self) -> float:
        return float(np.max(np.linalg.norm(self.vertices, axis=1)))

    @property
    def symmetry(self) -> SymmetryGroup:
        return prism_symmetry(self.polygon.vertices, self.height)

    def to_dict(self) -> dict[str, Any]:
        return {
            "kind": "prism",
            "vertices": self.polygon.vertices.tolist(),
            "height": self.height,
            "density": self.density,
        }

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Prism):
            return NotImplemented
        return (
            np.array_equal(self.polygon.vertices, other.polygon.vertices)
            and self.height == other.height
            and self.density == other.density
        )

    def __hash__(self) -> int:
        return hash((self.polygon.vertices.tobytes(), self.height, self.density))


def polygon_second_moments(vertices: FloatArray) -> tuple[float, float, float]:
    """Area moments ``(int x^2 dA, int y^2 dA, int x y dA)`` of a CCW polygon, m^4.

    About the origin of the given coordinates (Green's theorem, summed over edges).
    """
    x, y = vertices[:, 0], vertices[:, 1]
    x1, y1 = np.roll(x, -1), np.roll(y, -1)
    c = x * y1 - x1 * y
    jxx = float(np.sum(c * (x * x + x * x1 + x1 * x1)) / 12.0)
    jyy = float(np.sum(c * (y * y + y * y1 + y1 * y1)) / 12.0)
    jxy = float(np.sum(c * (x * y1 + 2 * x * y + 2 * x1 * y1 + x1 * y)) / 24.0)
    return jxx, jyy, jxy
