"""Where a ray enters a moving convex polygon, and how that distance varies with pose.

A line finger of the simple hand (Sec. 2.3 of the paper) closes in the vertical plane
through its pivot and the palm centre; the prism's section with that plane is
``[s_min, s_max] x [0, h]`` in (inward distance, height), so the finger's angle depends
on the prism's pose only through ``s_min``, the distance from the pivot to where the
finger's horizontal ray ``p + s u`` (s >= 0) enters the polygon.

The polygon is ``P = {q : n_j . q <= c_j}`` (outward unit edge normals ``n_j``) in its
body frame and sits at pose ``(x, y, psi)``: a body point ``v`` is at ``t + R(psi) v``
in the palm plane, ``t = (x, y)``. For the edge ``j`` the ray crosses,

    s_j = (c_j - n . (p - t)) / (n . u),     n = R(psi) n_j,

and the entry distance is ``s_min = max_j s_j`` over the edges the ray enters
(``n . u < 0``); the exit is ``min_j s_j`` over the edges it leaves (``n . u > 0``).
``s_min`` is therefore smooth except where the ray passes a vertex (two edges tie:
``s_min`` has a convex kink) and where it grazes the polygon (hit/miss switch).
The closed-form derivatives (``docs/derivations/prism.md``) hold on one edge.
"""

from __future__ import annotations

from dataclasses import dataclass
from itertools import combinations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from simplehands.geometry.polygon import ConvexPolygon

#: An entry point this close to a vertex (relative to the scene size) is at the
#: vertex: the derivative there is one-sided (or U jumps, if the ray grazes it).
VERTEX_RTOL = 1e-9

#: A ray this close to parallel to an edge (|n . u| below it) is treated as parallel.
PARALLEL_ATOL = 1e-14


def edge_normals(polygon: ConvexPolygon) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Outward unit normals and offsets of the polygon's edges.

    Returns
    -------
    normals : (E, 2) float
        ``n_j`` for the edge from vertex j to vertex j + 1 (CCW order: outward is
        the edge direction turned clockwise).
    offsets : (E,) float, length
        ``c_j = n_j . v_j``, so the polygon is ``{q : n_j . q <= c_j}``.
    """
    v = polygon.vertices
    e = np.roll(v, -1, axis=0) - v
    n = np.stack([e[:, 1], -e[:, 0]], axis=-1)
    n /= np.linalg.norm(n, axis=-1, keepdims=True)
    return n, np.einsum("ij,ij->i", n, v)


def support(polygon: ConvexPolygon, directions: ArrayLike) -> NDArray[np.float64]:
    """Support function ``h(u) = max_k v_k . u``.

    Parameters
    ----------
    directions : (..., 2) float

    Returns
    -------
    (...) float, length (times |u|)
    """
    d = np.asarray(directions, dtype=np.float64)
    return np.asarray(np.max(d @ polygon.vertices.T, axis=-1))


def enclosing_radius(polygon: ConvexPolygon) -> float:
    """Radius of the smallest circle containing the polygon, length.

    Brute force over the circles through two (diametral) or three vertices, one of
    which is the smallest enclosing circle; fine for a prism section's few vertices.
    """
    v = polygon.vertices
    n = v.shape[0]
    pairs = np.array(list(combinations(range(n), 2)))
    cand = [0.5 * (v[pairs[:, 0]] + v[pairs[:, 1]])]
    triples = np.array(list(combinations(range(n), 3)))
    a, b, c = v[triples[:, 0]], v[triples[:, 1]], v[triples[:, 2]]
    # Circumcentre of each triple; collinear triples (d = 0) have none.
    d = 2.0 * (
        a[:, 0] * (b[:, 1] - c[:, 1])
        + b[:, 0] * (c[:, 1] - a[:, 1])
        + c[:, 0] * (a[:, 1] - b[:, 1])
    )
    ok = np.abs(d) > 1e-12 * float(np.max(np.abs(v))) ** 2
    a2, b2, c2 = (np.sum(w * w, axis=1) for w in (a, b, c))
    ux = a2 * (b[:, 1] - c[:, 1]) + b2 * (c[:, 1] - a[:, 1]) + c2 * (a[:, 1] - b[:, 1])
    uy = a2 * (c[:, 0] - b[:, 0]) + b2 * (a[:, 0] - c[:, 0]) + c2 * (b[:, 0] - a[:, 0])
    cand.append(np.stack([ux[ok] / d[ok], uy[ok] / d[ok]], axis=-1))
    centres = np.concatenate(cand)
    radii = np.max(np.linalg.norm(centres[:, None, :] - v[None, :, :], axis=-1), axis=1)
    return float(np.min(radii))


@dataclass(frozen=True, slots=True)
class RayEntry:
    """Entry of rays into a posed polygon, with derivatives w.r.t. the pose.

    Attributes
    ----------
    s : (..., N) float, length
        Entry distance ``s_min`` along each ray (NaN where the ray misses).
    s_exit : (..., N) float, length
        Exit distance ``s_max`` (NaN where the ray misses).
    hit : (..., N) bool
        The ray's line meets the polygon at some s with s_max >= 0.
    edge : (..., N) int
        Index of the entry edge (-1 on a miss); on a tie (a vertex) the lower index.
    at_vertex : (..., N) bool
        The entry point is a vertex: ``s`` is not differentiable there (the
        derivatives given are those of ``edge``, i.e. one-sided).
    grad : (..., N, 3) float
        ``d s / d(x, y, psi)`` (0 on a miss).
    hess : (..., N, 3, 3) float
        ``d^2 s / d(x, y, psi)^2`` (0 on a miss).
    """

    s: NDArray[np.float64]
    s_exit: NDArray[np.float64]
    hit: NDArray[np.bool_]
    edge: NDArray[np.int64]
    at_vertex: NDArray[np.bool_]
    grad: NDArray[np.float64]
    hess: NDArray[np.float64]


def ray_entry(
    polygon: ConvexPolygon,
    pose: ArrayLike,
    origins: ArrayLike,
    directions: ArrayLike,
) -> RayEntry:
    """Entry distances of rays into the polygon at ``pose``, and their derivatives.

    Parameters
    ----------
    polygon : ConvexPolygon
        The section in its body frame.
    pose : (..., 3) float
        ``(x, y, psi)``: body origin in the palm plane (length) and rotation (rad).
    origins : (N, 2) float
        Ray origins ``p`` (the pivots), length.
    directions : (N, 2) float
        Unit ray directions ``u`` (toward the palm centre).

    Returns
    -------
    RayEntry
        Arrays with leading shape ``pose.shape[:-1]`` and one column per ray.
    """
    q = np.asarray(pose, dtype=np.float64)
    p = np.asarray(origins, dtype=np.float64)
    u = np.asarray(directions, dtype=np.float64)
    nb, cb = edge_normals(polygon)
    t = q[..., None, None, :2]  # (..., 1, 1, 2)
    psi = q[..., None, None, 2]
    c, s_ = np.cos(psi), np.sin(psi)
    # Rotated normals n = R(psi) n_j and their derivative J n, shape (..., 1, E, 2).
    n = np.stack([c * nb[:, 0] - s_ * nb[:, 1], s_ * nb[:, 0] + c * nb[:, 1]], axis=-1)
    jn = np.stack([-n[..., 1], n[..., 0]], axis=-1)
    w = p[:, None, :] - t  # (..., N, 1, 2): pivot relative to the body origin
    a = np.sum(n * u[:, None, :], axis=-1)  # (..., N, E)
    b = cb - np.sum(n * w, axis=-1)
    entering = a < -PARALLEL_ATOL
    leaving = a > PARALLEL_ATOL
    # A ray parallel to an edge is inside that edge's half-plane or misses entirely.
    outside_parallel = np.any(~entering & ~leaving & (b < 0.0), axis=-1)
    with np.errstate(divide="ignore", invalid="ignore"):
        cross = b / a
    s_in = np.max(np.where(entering, cross, -np.inf), axis=-1)
    s_out = np.min(np.where(leaving, cross, np.inf), axis=-1)
    hit = (s_in <= s_out) & (s_out >= 0.0) & ~outside_parallel
    edge = np.argmax(np.where(entering, cross, -np.inf), axis=-1)
    at_vertex = _entry_at_vertex(polygon, q, p, u, hit, s_in)
    grad, hess = _entry_derivatives(n, jn, a, w, u, edge, hit, s_in)
    return RayEntry(
        s=np.where(hit, s_in, np.nan),
        s_exit=np.where(hit, s_out, np.nan),
        hit=hit,
        edge=np.where(hit, edge, -1).astype(np.int64),
        at_vertex=at_vertex,
        grad=grad,
        hess=hess,
    )


def _entry_at_vertex(
    polygon: ConvexPolygon,
    q: NDArray[np.float64],
    p: NDArray[np.float64],
    u: NDArray[np.float64],
    hit: NDArray[np.bool_],
    s_in: NDArray[np.float64],
) -> NDArray[np.bool_]:
    """Whether each ray of :func:`ray_entry` enters at a vertex (two entry edges tie,
    or the ray grazes a corner): its entry point within ``VERTEX_RTOL`` (relative to
    the scene's size) of a posed vertex. Shapes as in :func:`ray_entry`."""
    scale = 1.0 + float(np.max(np.abs(polygon.vertices))) + float(np.max(np.abs(p)))
    cz, sz = np.cos(q[..., None, 2]), np.sin(q[..., None, 2])
    vb = polygon.vertices
    vx = q[..., None, 0] + cz * vb[:, 0] - sz * vb[:, 1]  # (..., E)
    vy = q[..., None, 1] + sz * vb[:, 0] + cz * vb[:, 1]
    s_fin = np.where(hit, s_in, 0.0)
    ex = p[:, 0] + s_fin * u[:, 0]  # (..., N) entry points
    ey = p[:, 1] + s_fin * u[:, 1]
    gap = np.hypot(ex[..., None] - vx[..., None, :], ey[..., None] - vy[..., None, :])
    return np.asarray(hit & (np.min(gap, axis=-1) <= VERTEX_RTOL * scale))


def _entry_derivatives(
    n: NDArray[np.float64],
    jn: NDArray[np.float64],
    a: NDArray[np.float64],
    w: NDArray[np.float64],
    u: NDArray[np.float64],
    edge: NDArray[np.intp],
    hit: NDArray[np.bool_],
    s_in: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Gradient (..., N, 3) and Hessian (..., N, 3, 3) of the entry distance over the
    pose ``(x, y, psi)`` on each ray's entry ``edge``; zero where the ray misses.

    ``n``, ``jn`` are the rotated edge normals and their derivative (..., 1, E, 2),
    ``a`` = n.u (..., N, E) and ``w`` the pivots relative to the body origin
    (..., N, 1, 2), as in :func:`ray_entry`.
    """
    take = edge[..., None, None]
    n_e = np.take_along_axis(n, take, axis=-2)[..., 0, :]
    jn_e = np.take_along_axis(np.broadcast_to(jn, n.shape), take, axis=-2)[..., 0, :]
    a_e = np.take_along_axis(a, edge[..., None], axis=-1)[..., 0]
    w_e = np.broadcast_to(w[..., 0, :], n_e.shape)
    s0 = np.where(hit, s_in, 0.0)
    a_safe = np.where(hit, a_e, -1.0)
    # Closed form on one edge (docs/derivations/prism.md, "entry distance"):
    # a = n.u, a' = (Jn).u, b' = -(Jn).w, b'' = n.w with w = p - t.
    da = np.sum(jn_e * u, axis=-1)
    db = -np.sum(jn_e * w_e, axis=-1)
    ddb = np.sum(n_e * w_e, axis=-1)
    s_t = n_e / a_safe[..., None]
    s_psi = (db - s0 * da) / a_safe
    s_tpsi = (jn_e - s_t * da[..., None]) / a_safe[..., None]
    s_psipsi = (ddb - 2.0 * s_psi * da + s0 * a_safe) / a_safe
    grad = np.concatenate([s_t, s_psi[..., None]], axis=-1)
    hess = np.zeros((*s0.shape, 3, 3))
    hess[..., :2, 2] = s_tpsi
    hess[..., 2, :2] = s_tpsi
    hess[..., 2, 2] = s_psipsi
    grad = np.where(hit[..., None], grad, 0.0)
    hess = np.where(hit[..., None, None], hess, 0.0)
    return grad, hess


def posed_vertices(polygon: ConvexPolygon, pose: ArrayLike) -> NDArray[np.float64]:
    """Vertices ``t + R(psi) v`` of the polygon at ``pose`` (3,): (E, 2) float."""
    x, y, psi = (float(v) for v in np.asarray(pose, dtype=np.float64))
    c, s = np.cos(psi), np.sin(psi)
    return np.asarray(polygon.vertices @ np.array([[c, s], [-s, c]]) + np.array([x, y]))


def contains(polygon: ConvexPolygon, pose: ArrayLike, points: ArrayLike) -> NDArray[np.bool_]:
    """Whether ``points`` (N, 2) lie in the closed polygon at ``pose`` (..., 3): (..., N)."""
    q = np.asarray(pose, dtype=np.float64)
    pts = np.asarray(points, dtype=np.float64)
    nb, cb = edge_normals(polygon)
    psi = q[..., None, None, 2]
    c, s = np.cos(psi), np.sin(psi)
    n = np.stack([c * nb[:, 0] - s * nb[:, 1], s * nb[:, 0] + c * nb[:, 1]], axis=-1)
    rel = pts[:, None, :] - q[..., None, None, :2]
    return np.asarray(np.all(np.sum(n * rel, axis=-1) <= cb, axis=-1))
