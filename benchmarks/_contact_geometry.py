"""Exact overlap of two MuJoCo geoms from their shapes, for contact_penetration.py.

A check independent of MuJoCo's collision code: points on one geom's surface put into
the other's exact signed distance function (docs/derivations/contacts.md).
"""

from __future__ import annotations

from typing import Any

import numpy as np

_TYPES = {0: "plane", 2: "sphere", 3: "capsule", 5: "cylinder", 6: "box", 7: "mesh"}


def _sdf(kind: str, size: Any, p: Any) -> Any:
    """Signed distance of points ``p`` (n, 3), in a geom's frame, to that geom (m)."""
    r = size[0]
    if kind == "sphere":
        return np.linalg.norm(p, axis=1) - r
    if kind == "capsule":
        q = p.copy()
        q[:, 2] -= np.clip(q[:, 2], -size[1], size[1])
        return np.linalg.norm(q, axis=1) - r
    if kind == "cylinder":
        dd = np.stack([np.hypot(p[:, 0], p[:, 1]) - r, np.abs(p[:, 2]) - size[1]], axis=1)
        return np.minimum(dd.max(axis=1), 0.0) + np.linalg.norm(np.maximum(dd, 0.0), axis=1)
    if kind == "box":
        qq = np.abs(p) - np.asarray(size[:3])
        return np.minimum(qq.max(axis=1), 0.0) + np.linalg.norm(np.maximum(qq, 0.0), axis=1)
    if kind == "plane":
        return p[:, 2]
    raise ValueError(kind)


def _surface(kind: str, size: Any, n: int = 48) -> Any:
    """Points (k, 3) on a geom's surface in its frame, rims included (about 1 mm apart
    on a 5 mm part)."""
    t = np.linspace(0.0, 2 * np.pi, n, endpoint=False)
    ring = np.stack([np.cos(t), np.sin(t), np.zeros(n)], axis=1)
    r = size[0]
    if kind == "sphere":
        u = np.linspace(-1, 1, n)[:, None, None]
        pts = np.sqrt(1 - u**2) * ring[None] + u * np.array([0, 0, 1.0])
        return r * pts.reshape(-1, 3)
    if kind in ("cylinder", "capsule"):
        h = size[1]
        zs = np.linspace(-h, h, max(2, int(2 * h / (0.5 * r * 2 * np.pi / n)) + 1))
        side = (r * ring[None] + zs[:, None, None] * np.array([0, 0, 1.0])).reshape(-1, 3)
        if kind == "capsule":
            caps = _surface("sphere", size, n)
            caps[:, 2] += np.where(caps[:, 2] >= 0, h, -h)
            return np.concatenate([side, caps])
        rad = np.linspace(0.0, r, n // 4)[:, None, None]
        disk = (rad * ring[None]).reshape(-1, 3)
        lid = np.array([0.0, 0.0, h])
        return np.concatenate([side, disk + lid, disk - lid])
    if kind == "box":
        g = np.linspace(-1, 1, n // 2)
        a, b = np.meshgrid(g, g)
        a, b = a.ravel(), b.ravel()
        faces = []
        for ax in range(3):
            for sgn in (-1.0, 1.0):
                f = np.empty((a.size, 3))
                f[:, ax] = sgn
                f[:, (ax + 1) % 3], f[:, (ax + 2) % 3] = a, b
                faces.append(f)
        return np.concatenate(faces) * np.asarray(size[:3])
    raise ValueError(kind)


def _mesh_vertices(m: Any, g: int) -> Any:
    """Vertices (k, 3) of a mesh geom in the geom's frame."""
    mid = int(m.geom_dataid[g])
    start, n = int(m.mesh_vertadr[mid]), int(m.mesh_vertnum[mid])
    return np.asarray(m.mesh_vert[start : start + n], dtype=np.float64)


def _mesh_surface_and_sdf(m: Any, g: int) -> tuple[Any, Any]:
    """Surface points of a (convex) mesh geom and its signed distance function: the
    largest face-plane distance, exact inside the hull (where a depth is read)."""
    from scipy.spatial import ConvexHull

    hull = ConvexHull(_mesh_vertices(m, g))
    tri = hull.points[hull.simplices]  # (f, 3, 3)
    w = np.stack(np.meshgrid(np.linspace(0, 1, 9), np.linspace(0, 1, 9)), -1).reshape(-1, 2)
    w = w[w.sum(axis=1) <= 1.0]
    bary = np.column_stack([1.0 - w.sum(axis=1), w])  # (k, 3)
    pts = np.einsum("kj,fjd->fkd", bary, tri).reshape(-1, 3)
    eq = hull.equations

    def sdf(p: Any) -> Any:
        return (p @ eq[:, :3].T + eq[:, 3]).max(axis=1)

    return pts, sdf


def exact_depth(m: Any, d: Any, g1: int, g2: int) -> float:
    """How deep one geom's surface is inside the other, from the shapes themselves (m).

    The deepest surface point of either geom inside the other (by the other's exact
    signed distance function): a lower bound on the depth of the overlap that equals
    it for the line and face contacts of parts, independent of MuJoCo's collision code.
    """
    worst = 0.0
    for a, b in ((g1, g2), (g2, g1)):
        ka, kb = _TYPES.get(int(m.geom_type[a])), _TYPES.get(int(m.geom_type[b]))
        if ka in (None, "plane") or kb is None:
            continue
        pts = _mesh_surface_and_sdf(m, a)[0] if ka == "mesh" else _surface(ka, m.geom_size[a])
        world = pts @ d.geom_xmat[a].reshape(3, 3).T + d.geom_xpos[a]
        local = (world - d.geom_xpos[b]) @ d.geom_xmat[b].reshape(3, 3)
        if kb == "mesh":
            sd = _mesh_surface_and_sdf(m, b)[1](local)
        else:
            sd = _sdf(kb, m.geom_size[b], local)
        worst = max(worst, float(-sd.min()))
    return worst
