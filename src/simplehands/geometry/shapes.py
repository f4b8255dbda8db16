"""Convex collision primitives: the pieces every object is built from.

A :class:`Shape` is one convex primitive of an object, placed in the object frame. Its
``size`` follows MuJoCo's geom ``size`` semantics so the simulation layer can copy it
into MJCF unchanged; ``kind == "mesh"`` carries its own convex vertex set instead.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from simplehands.errors import ParameterError

#: Number of size entries per kind (MuJoCo geom ``size`` semantics).
SIZE_LENGTHS: dict[str, int] = {"sphere": 1, "cylinder": 2, "box": 3, "capsule": 2, "mesh": 0}

#: How far a quaternion's norm may be from 1 before it is rejected rather than
#: renormalized; values typed with 6-8 digits are within this.
QUAT_NORM_TOL = 1e-6


@dataclass(frozen=True, slots=True)
class Shape:
    """One convex collision primitive of an object, in the object frame (m).

    Parameters
    ----------
    kind : str
        ``"sphere" | "cylinder" | "box" | "capsule" | "mesh"``.
    size : tuple of float, m
        MuJoCo geom size: sphere ``(r,)``; cylinder ``(r, half_length)``; box
        ``(half_x, half_y, half_z)``; capsule ``(r, half_length)`` of its cylindrical
        part; mesh ``()``.
    pos : (3,) float, m
        Position of the primitive's frame in the object frame.
    quat : (4,) float
        Orientation (w, x, y, z) of the primitive in the object frame, unit norm
        (renormalized on construction).
    vertices : (k, 3) float, m, optional
        For ``kind == "mesh"`` only: the vertices of one convex part, in the
        primitive's own frame (``pos``/``quat`` applied on top). Read-only.
    """

    kind: str
    size: tuple[float, ...]
    pos: tuple[float, float, float] = (0.0, 0.0, 0.0)
    quat: tuple[float, float, float, float] = (1.0, 0.0, 0.0, 0.0)
    vertices: NDArray[np.float64] | None = None

    def __post_init__(self) -> None:
        if self.kind not in SIZE_LENGTHS:
            raise ParameterError("kind", self.kind, f"one of {sorted(SIZE_LENGTHS)}")
        size = tuple(float(s) for s in self.size)
        if len(size) != SIZE_LENGTHS[self.kind]:
            raise ParameterError(
                "size", self.size, f"{SIZE_LENGTHS[self.kind]} numbers for a {self.kind}"
            )
        if not all(math.isfinite(s) and s > 0.0 for s in size):
            raise ParameterError("size", self.size, "finite numbers > 0")
        pos = tuple(float(p) for p in self.pos)
        if len(pos) != 3 or not all(math.isfinite(p) for p in pos):
            raise ParameterError("pos", self.pos, "3 finite numbers")
        q = tuple(float(c) for c in self.quat)
        norm = math.sqrt(sum(c * c for c in q)) if len(q) == 4 else float("nan")
        if not (math.isfinite(norm) and abs(norm - 1.0) < QUAT_NORM_TOL):
            raise ParameterError("quat", self.quat, "a unit quaternion (w, x, y, z)")
        q = tuple(c / norm for c in q)
        if self.kind == "mesh":
            if self.vertices is None:
                raise ParameterError("vertices", None, "a (k, 3) array for a mesh shape")
            v = np.array(self.vertices, dtype=np.float64)
            if v.ndim != 2 or v.shape[1] != 3 or v.shape[0] < 4:
                raise ParameterError(
                    "vertices", f"shape {v.shape}", "a (k, 3) array of k >= 4 points"
                )
            if not np.all(np.isfinite(v)):
                raise ParameterError("vertices", "non-finite", "finite coordinates")
            v.setflags(write=False)
            object.__setattr__(self, "vertices", v)
        elif self.vertices is not None:
            raise ParameterError("vertices", "an array", f"None for a {self.kind}")
        object.__setattr__(self, "size", size)
        object.__setattr__(self, "pos", pos)
        object.__setattr__(self, "quat", q)

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict (vertices as nested lists)."""
        d: dict[str, Any] = {
            "kind": self.kind,
            "size": list(self.size),
            "pos": list(self.pos),
            "quat": list(self.quat),
        }
        if self.vertices is not None:
            d["vertices"] = self.vertices.tolist()
        return d

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> Shape:
        """Inverse of :meth:`to_dict`."""
        v = d.get("vertices")
        return cls(
            kind=d["kind"],
            size=tuple(d.get("size", ())),
            pos=tuple(d.get("pos", (0.0, 0.0, 0.0))),
            quat=tuple(d.get("quat", (1.0, 0.0, 0.0, 0.0))),
            vertices=None if v is None else np.asarray(v, dtype=np.float64),
        )

    def __eq__(self, other: object) -> bool:
        # The dataclass __eq__ would compare vertex arrays with ==, which is ambiguous.
        if not isinstance(other, Shape):
            return NotImplemented
        same_vertices = (self.vertices is None and other.vertices is None) or (
            self.vertices is not None
            and other.vertices is not None
            and np.array_equal(self.vertices, other.vertices)
        )
        return (
            self.kind == other.kind
            and self.size == other.size
            and self.pos == other.pos
            and self.quat == other.quat
            and same_vertices
        )

    def __hash__(self) -> int:
        vkey = None if self.vertices is None else self.vertices.tobytes()
        return hash((self.kind, self.size, self.pos, self.quat, vkey))
