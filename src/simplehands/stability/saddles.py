"""Critical points of the sphere potential by Newton's method from many starts.

A saddle of U is a zero of grad U where the Hessian is indefinite (det < 0). Newton's
iteration x <- x - H(x)^-1 grad U(x) converges to any nondegenerate critical point
from close enough, whatever its index, so it is run from a polar grid of starts over
the domain; converged points are classified by the Hessian and de-duplicated.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from simplehands.stability.sphere import SphereGrasp, in_domain, potential_derivatives

#: Gradient norm (k per R) below which a Newton iterate counts as a critical point:
#: converged Newton iterates reach ~1e-16 (round-off), non-converged ones stay far
#: above; forces here are O(0.01-1).
GRADIENT_TOL = 1e-11
#: Two critical points closer than this (units of R) are the same point.
MERGE_TOL = 1e-7


def critical_points(
    grasp: SphereGrasp,
    *,
    n_radii: int = 12,
    n_angles: int = 36,
    max_iter: int = 60,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Critical points of U inside the domain where every finger can touch.

    Parameters
    ----------
    grasp : SphereGrasp
    n_radii, n_angles : int
        Polar grid of Newton starts over the disk of radius r (the domain's extent
        for three fingers is set by the sphere radius).
    max_iter : int
        Newton iterations.

    Returns
    -------
    points : (m, 2) float
        Distinct critical points (units of R).
    energies : (m,) float
        U at them.
    hessians : (m, 2, 2) float
        The stiffness matrix at them.
    """
    r = grasp.radius
    s = np.linspace(0.0, 1.0, n_radii + 1)[1:] * r
    phi = np.linspace(0.0, 2.0 * math.pi, n_angles, endpoint=False)
    x = (s[:, None, None] * np.stack([np.cos(phi), np.sin(phi)], -1)[None]).reshape(-1, 2)
    x = np.vstack([np.zeros((1, 2)), x[in_domain(grasp, x)]])
    alive = np.ones(x.shape[0], dtype=bool)
    cap = 0.1 * r  # damped Newton: no step longer than this
    for _ in range(max_iter):
        _, g, h = potential_derivatives(grasp, x)
        with np.errstate(invalid="ignore", divide="ignore"):
            det = h[:, 0, 0] * h[:, 1, 1] - h[:, 0, 1] * h[:, 1, 0]
            dx = np.stack(
                [
                    (h[:, 1, 1] * g[:, 0] - h[:, 0, 1] * g[:, 1]) / det,
                    (-h[:, 1, 0] * g[:, 0] + h[:, 0, 0] * g[:, 1]) / det,
                ],
                -1,
            )
        length = np.hypot(dx[:, 0], dx[:, 1])
        dx = np.where((length > cap)[:, None], dx * (cap / np.maximum(length, 1e-300))[:, None], dx)
        good = alive & np.all(np.isfinite(dx), axis=-1)
        x = np.where(good[:, None], x - dx, x)
        alive = good & in_domain(grasp, x)
    u, g, h = potential_derivatives(grasp, x)
    gn = np.hypot(g[:, 0], g[:, 1])
    ok = alive & (gn < GRADIENT_TOL)
    pts: list[NDArray[np.float64]] = []
    for p in x[ok]:
        if all(np.hypot(*(p - q)) > MERGE_TOL for q in pts):
            pts.append(p)
    points = np.array(pts, dtype=np.float64).reshape(-1, 2)
    u, _, h = potential_derivatives(grasp, points)
    return points, np.asarray(u, dtype=np.float64).reshape(-1), h.reshape(-1, 2, 2)


def saddle_points(
    grasp: SphereGrasp, **kwargs: int
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """The critical points of :func:`critical_points` with an indefinite Hessian."""
    points, energies, hessians = critical_points(grasp, **kwargs)
    det = hessians[:, 0, 0] * hessians[:, 1, 1] - hessians[:, 0, 1] * hessians[:, 1, 0]
    sel = det < 0.0
    return points[sel], energies[sel], hessians[sel]
