"""A prism whose equilibria form a path: the non-isolated case at the end of Sec. 2.3.

The energy depends on the pose only through the entry distances s_i. A rigid motion
that keeps every s_i fixed keeps each contact point q_i = p_i + s_i u_i fixed in the
palm, i.e. keeps the supporting line of each finger's entry edge through its q_i.
Three body-fixed lines through three fixed points move rigidly only if the lines are
concurrent (the paper's "three concurrent edges", after Rimon and Burdick [9]); three
distinct edges of a *convex* polygon cannot be concurrent at a finite point (the
polygon would be a wedge the third line only touches at its apex), so in this hand
the concurrency point is at infinity: two fingers enter one edge A, the third enters
the parallel edge B, and the prism slides along A with every s_i, every finger angle
and U unchanged (``docs/derivations/prism.md``).

For the default three-finger hand, A faces the gap between fingers 0 and 1 (outward
normal n at azimuth pi/3), B faces finger 2. The gradient vanishes along the whole
slide when the finger forces balance: along n, ``4 g(s_A) = g(s_B)`` with
``g(s) = (theta_0 - theta(s)) theta'(s)`` (the factor 4 = 2 fingers / |n . u| = 1/2);
about psi, by the mirror symmetry of the contacts about the n axis.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import brentq

from simplehands.errors import ParameterError, check_positive
from simplehands.geometry.polygon import ConvexPolygon
from simplehands.geometry.section import ray_entry
from simplehands.stability.layout import FingerLayout
from simplehands.stability.prism import (
    DEFAULT_PALM_RADIUS,
    LARGE_OFFSET,
    PrismGrasp,
    evaluate,
)

#: Corrector iterations stop at this |grad U| (round-off floor for U ~ 0.1).
PATH_GRAD_TOL = 1e-11


def _g(s: float, h: float) -> float:
    """Deflection times d theta / d s for a finger touching at s (large offsets)."""
    return (LARGE_OFFSET - math.atan2(s, h)) * h / (h * h + s * s)


def balanced_entry(s_a: float, height: float) -> float:
    """The entry distance s_B on edge B that balances two fingers at s_A on edge A.

    Solves ``4 g(s_A) = g(s_B)``; g decreases from pi / (2 h) at s = 0 to 0.
    """
    target = 4.0 * _g(s_a, height)
    if target >= _g(0.0, height):
        raise ParameterError("s_a", s_a, "an entry distance whose force finger 2 can balance")
    return float(brentq(lambda s: _g(s, height) - target, 0.0, 1e3 * (1.0 + height), xtol=1e-14))


@dataclass(frozen=True, slots=True)
class SlidingPrism:
    """The constructed prism, its hand and one equilibrium on the path.

    Attributes
    ----------
    grasp : PrismGrasp
        Rectangle section (edges A and B parallel), large offsets.
    q0 : (3,) float
        An equilibrium (centroid, psi) on the path.
    tangent : (3,) float
        Unit direction of the path (along edge A, psi fixed).
    half_length : float
        The path is ``q0 + lam * tangent`` for |lam| < half_length (the contacts stay
        inside their edges).
    s_a, s_b : float
        Entry distances of fingers 0, 1 (edge A) and finger 2 (edge B).
    """

    grasp: PrismGrasp
    q0: NDArray[np.float64]
    tangent: NDArray[np.float64]
    half_length: float
    s_a: float
    s_b: float


def sliding_prism(
    *,
    s_a: float = 3.0,
    half_length: float = 2.0,
    height: float = 1.0,
    palm_radius: float = DEFAULT_PALM_RADIUS,
) -> SlidingPrism:
    """Build the rectangle prism and the hand in which it slides in equilibrium.

    Parameters
    ----------
    s_a : float
        Entry distance of fingers 0 and 1 on edge A (length, < palm_radius).
    half_length : float
        Half the length of edges A and B (length).
    height, palm_radius : float
        Prism height h and palm radius R.
    """
    check_positive("height", height)
    r = check_positive("palm_radius", palm_radius)
    if not 0.0 < s_a < r:
        raise ParameterError("s_a", s_a, f"a number in (0, {r:g})")
    s_b = balanced_entry(s_a, height)
    n = np.array([math.cos(math.pi / 3), math.sin(math.pi / 3)])  # outward normal of A
    e = np.array([-n[1], n[0]])  # along A
    # Edge lines n . q = alpha (A, through q_0 = (R - s_A) (1, 0)) and
    # n . q = beta (B, through q_2 = (R - s_B) (cos 4pi/3, sin 4pi/3) = -(R - s_B) n).
    alpha = (r - s_a) * n[0]
    beta = -(r - s_b)
    # The contacts on A sit at e . q = -/+ (R - s_A) sin(pi/3); the edges must reach past.
    reach = (r - s_a) * math.sin(math.pi / 3)
    if half_length <= reach:
        raise ParameterError("half_length", half_length, f"a length > {reach:.6g}")
    corners = [
        alpha * n - half_length * e,
        alpha * n + half_length * e,
        beta * n + half_length * e,
        beta * n - half_length * e,
    ]
    polygon = ConvexPolygon(np.array(corners))
    layout = FingerLayout.equally_spaced(3, r)
    grasp = PrismGrasp(polygon, height, layout, (LARGE_OFFSET,) * 3)
    q0 = np.array([*polygon.centroid, 0.0])
    tangent = np.array([e[0], e[1], 0.0])
    return SlidingPrism(grasp, q0, tangent, half_length - reach, s_a, s_b)


@dataclass(frozen=True, slots=True)
class EquilibriumPath:
    """Equilibria traced by continuation.

    Attributes
    ----------
    q : (M, 3) float
        Configurations along the path.
    arclength : (M,) float
        Signed distance along the path from the start (in (x, y, psi)).
    grad_norm : (M,) float
        |grad U| at each sample.
    eigenvalues : (M, 3) float
        Ascending Hessian eigenvalues.
    null_alignment : (M,) float
        |cos| of the angle between the path tangent and the Hessian's eigenvector of
        the eigenvalue nearest 0 (1: the tangent is the null vector).
    energy : (M,) float
        U along the path.
    """

    q: NDArray[np.float64]
    arclength: NDArray[np.float64]
    grad_norm: NDArray[np.float64]
    eigenvalues: NDArray[np.float64]
    null_alignment: NDArray[np.float64]
    energy: NDArray[np.float64]


def _correct(
    grasp: PrismGrasp, q: NDArray[np.float64], tangent: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Newton on grad U = 0 restricted to the plane through q normal to the tangent."""
    for _ in range(30):
        st = evaluate(grasp, q)
        if float(np.linalg.norm(st.grad)) < PATH_GRAD_TOL:
            break
        system = np.vstack([st.hess, tangent[None, :]])
        rhs = np.concatenate([-st.grad, [0.0]])
        q = q + np.linalg.lstsq(system, rhs, rcond=None)[0]
    return q


def trace_path(
    grasp: PrismGrasp,
    q0: NDArray[np.float64],
    *,
    step: float = 0.05,
    max_steps: int = 200,
) -> EquilibriumPath:
    """Trace the equilibria through ``q0`` in both directions by continuation.

    Predictor: a step along the Hessian's null vector (the eigenvector of the
    eigenvalue of least magnitude); corrector: Newton on grad U = 0 normal to it.
    The trace stops where a finger's entry edge changes, a finger reaches a vertex
    or leaves the prism, or the corrector fails: the end of the path of one contact
    pattern.
    """
    check_positive("step", step)
    start = _correct(grasp, np.asarray(q0, dtype=np.float64), _null_vector(grasp, q0))
    base = _edges(grasp, start)
    branches = []
    for sign in (-1.0, 1.0):
        q = start.copy()
        tau = sign * _null_vector(grasp, q)
        pts = []
        for _ in range(max_steps):
            trial = _correct(grasp, q + step * tau, tau)
            st = evaluate(grasp, trial)
            if (
                not bool(st.smooth)
                or not bool(np.all(st.contact))
                or not np.array_equal(_edges(grasp, trial), base)
                or float(np.linalg.norm(st.grad)) > 1e3 * PATH_GRAD_TOL
            ):
                break
            new_tau = _null_vector(grasp, trial)
            tau = new_tau if float(new_tau @ tau) >= 0 else -new_tau
            q = trial
            pts.append(q)
        branches.append(pts)
    qs = np.array([*reversed(branches[0]), start, *branches[1]])
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(qs, axis=0), axis=1))])
    arc -= arc[len(branches[0])]
    st = evaluate(grasp, qs)
    w, v = np.linalg.eigh(st.hess)
    null_idx = np.argmin(np.abs(w), axis=1)
    null_vec = v[np.arange(len(qs)), :, null_idx]
    tangents = np.gradient(qs, axis=0)
    tangents /= np.linalg.norm(tangents, axis=1, keepdims=True)
    return EquilibriumPath(
        q=qs,
        arclength=arc,
        grad_norm=np.linalg.norm(st.grad, axis=1),
        eigenvalues=w,
        null_alignment=np.abs(np.sum(null_vec * tangents, axis=1)),
        energy=st.energy,
    )


def _null_vector(grasp: PrismGrasp, q: NDArray[np.float64]) -> NDArray[np.float64]:
    w, v = np.linalg.eigh(evaluate(grasp, q).hess)
    return np.asarray(v[:, int(np.argmin(np.abs(w)))])


def _edges(grasp: PrismGrasp, q: NDArray[np.float64]) -> NDArray[np.int64]:
    return ray_entry(grasp.polygon, q, grasp.ray_origins, grasp.ray_directions).edge
