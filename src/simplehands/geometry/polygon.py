"""Convex polygons: the sections of extruded prisms (Sec. 2.3 of the paper).

A :class:`ConvexPolygon` holds its vertices counter-clockwise, read-only, and is
checked on construction: finite, at least three vertices, simple (not
self-intersecting), strictly convex (no reflex vertex), non-zero area.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from simplehands.errors import ParameterError

#: Cross products below this (relative to the squared polygon size) count as zero,
#: i.e. three collinear vertices; such a vertex is rejected as degenerate.
COLLINEAR_RTOL = 1e-12


@dataclass(frozen=True, slots=True)
class ConvexPolygon:
    """A strictly convex polygon in the plane.

    Parameters
    ----------
    vertices : (n, 2) float
        Vertices in order (clockwise input is reversed to counter-clockwise).
    """

    vertices: NDArray[np.float64]

    def __post_init__(self) -> None:
        v = np.array(self.vertices, dtype=np.float64)
        # Errors show plain lists: a numpy repr spans lines, the CLI prints one.
        if v.ndim != 2 or v.shape[1] != 2 or v.shape[0] < 3:
            raise ParameterError(
                "vertices", v.tolist(), f"an (n, 2) array of n >= 3 points, got shape {v.shape}"
            )
        if not np.all(np.isfinite(v)):
            raise ParameterError("vertices", v.tolist(), "finite coordinates")
        if _signed_area(v) < 0.0:
            v = v[::-1].copy()
        scale2 = float(np.max(np.sum((v - v.mean(axis=0)) ** 2, axis=1)))
        if scale2 == 0.0:
            raise ParameterError("vertices", self.vertices, "distinct points")
        edges = np.roll(v, -1, axis=0) - v
        turn = (
            edges[:, 0] * np.roll(edges, -1, axis=0)[:, 1]
            - edges[:, 1] * np.roll(edges, -1, axis=0)[:, 0]
        )
        if np.any(turn <= COLLINEAR_RTOL * scale2):
            raise ParameterError(
                "vertices", v.tolist(), "a strictly convex polygon (every turn to the left)"
            )
        # All left turns with a total winding of one turn means simple and convex;
        # a star polygon also turns left everywhere but winds more than once.
        heading = np.arctan2(edges[:, 1], edges[:, 0])
        winding = np.sum(np.mod(np.roll(heading, -1) - heading, 2 * np.pi)) / (2 * np.pi)
        if not np.isclose(winding, 1.0):
            raise ParameterError("vertices", v.tolist(), "a simple (not self-intersecting) polygon")
        v.setflags(write=False)
        object.__setattr__(self, "vertices", v)

    @classmethod
    def from_side_lengths(cls, a: float, b: float, c: float) -> ConvexPolygon:
        """The triangle with sides a, b, c, the side a along +x from the origin."""
        for name, s in (("a", a), ("b", b), ("c", c)):
            if not np.isfinite(s) or s <= 0:
                raise ParameterError(f"side {name}", s, "a finite length > 0")
        if a + b <= c or a + c <= b or b + c <= a:
            raise ParameterError("sides", (a, b, c), "lengths that satisfy the triangle inequality")
        # Third vertex at distance c from the origin and b from (a, 0).
        x = (a * a + c * c - b * b) / (2.0 * a)
        y = float(np.sqrt(max(c * c - x * x, 0.0)))
        return cls(np.array([[0.0, 0.0], [a, 0.0], [x, y]]))

    @classmethod
    def triangle_345(cls, scale: float = 1.0) -> ConvexPolygon:
        """The paper's 3-4-5 right triangle (Fig. 9), scaled, centroid at the origin."""
        tri = cls.from_side_lengths(3.0 * scale, 4.0 * scale, 5.0 * scale)
        return tri.translated(-tri.centroid)

    @property
    def n_vertices(self) -> int:
        """Number of vertices n."""
        return int(self.vertices.shape[0])

    @property
    def area(self) -> float:
        """Area, length^2."""
        return _signed_area(self.vertices)

    @property
    def centroid(self) -> NDArray[np.float64]:
        """(2,) float: area centroid."""
        v = self.vertices
        w = np.roll(v, -1, axis=0)
        cross = v[:, 0] * w[:, 1] - w[:, 0] * v[:, 1]
        return np.asarray(((v + w) * cross[:, None]).sum(axis=0) / (6.0 * self.area))

    def translated(self, offset: ArrayLike) -> ConvexPolygon:
        """The polygon moved by ``offset`` (2,)."""
        return ConvexPolygon(self.vertices + np.asarray(offset, dtype=np.float64))

    def rotated(self, psi: float) -> ConvexPolygon:
        """The polygon rotated by ``psi`` (rad) about the origin."""
        c, s = np.cos(psi), np.sin(psi)
        return ConvexPolygon(self.vertices @ np.array([[c, s], [-s, c]]))

    def mirrored(self) -> ConvexPolygon:
        """The mirror image across the x axis (the section of a prism turned over)."""
        return ConvexPolygon(self.vertices * np.array([1.0, -1.0]))


def _signed_area(v: NDArray[np.float64]) -> float:
    w = np.roll(v, -1, axis=0)
    return float(0.5 * np.sum(v[:, 0] * w[:, 1] - w[:, 0] * v[:, 1]))
