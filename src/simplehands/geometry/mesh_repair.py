"""Repairs and mass properties for meshes as scanned or exported from CAD.

:func:`repair_surface` closes what trimesh can close (degenerate and repeated
triangles, holes, inconsistent winding); :func:`union_mass` gives the mass properties
of a solid known only as the union of its convex pieces (a surface that could not be
closed, decomposed as it is).
"""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np
from numpy.typing import NDArray

from simplehands.errors import SimpleHandsWarning

FloatArray = NDArray[np.float64]


def repair_surface(mesh: Any, label: str) -> bool:
    """Close an open surface in place (drop degenerate and repeated triangles, fill
    holes, orient the triangles); True if it is now watertight. Warns either way."""
    import trimesh

    before = len(mesh.faces)
    mesh.update_faces(mesh.nondegenerate_faces())
    mesh.update_faces(mesh.unique_faces())
    mesh.remove_unreferenced_vertices()
    mesh.merge_vertices()
    trimesh.repair.fix_winding(mesh)  # type: ignore[no-untyped-call]
    trimesh.repair.fill_holes(mesh)
    if mesh.is_watertight:
        warnings.warn(
            f"mesh={label!r} was not closed: repaired (holes filled, {before} -> "
            f"{len(mesh.faces)} triangles)",
            SimpleHandsWarning,
            stacklevel=5,
        )
        return True
    warnings.warn(
        f"mesh={label!r} is not closed and could not be repaired: its solid is taken "
        "as the union of its convex decomposition",
        SimpleHandsWarning,
        stacklevel=5,
    )
    return False


def union_mass(parts: tuple[FloatArray, ...], density: float) -> tuple[float, Any, FloatArray]:
    """Volume (m^3), centre of mass (3,) and inertia about it (3, 3) of the convex
    pieces taken as one solid (their overlaps, small for CoACD's, counted twice)."""
    import trimesh

    hulls = [trimesh.Trimesh(vertices=p).convex_hull for p in parts]
    vols = np.array([h.volume for h in hulls])
    volume = float(vols.sum())
    com = np.sum([v * h.center_mass for v, h in zip(vols, hulls, strict=True)], axis=0) / volume
    inertia = np.zeros((3, 3))
    for h in hulls:
        h.density = density
        inertia += np.asarray(h.moment_inertia_frame(_translation(com)), dtype=np.float64)
    return volume, com, inertia


def _translation(t: Any) -> FloatArray:
    m = np.eye(4)
    m[:3, 3] = t
    return m
