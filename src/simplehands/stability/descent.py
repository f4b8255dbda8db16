"""Quasi-static descent of the sphere: the gradient flow of its potential (Sec. 2.2).

The sphere's centre follows dx/dt = -grad U(x) until it reaches a certified trap
around a stable centre (:class:`CaptureRegion`) or leaves the domain where every finger
can touch it (:func:`~simplehands.stability.sphere.in_domain`). Used by
:mod:`basin` to classify starts.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from simplehands.stability.sphere import (
    SphereGrasp,
    in_domain,
    potential,
    potential_derivatives,
)

#: Descent outcomes.
CAPTURED, ESCAPED, STALLED = 1, -1, 0

#: Largest descent step, as a fraction of the sphere radius: small enough that a
#: step cannot jump over the narrow valleys and ridges of the monkey saddle. With
#: Heun's corrector the basin area moves by ~6e-5 R^2 (r = R) when it is halved.
STEP_FRACTION = 1e-2
#: Armijo sufficient-decrease constant of the backtracking line search.
ARMIJO = 1e-4
#: A centre with smallest stiffness eigenvalue below this (k per R^2) is not
#: certified stable (the crossover has eigenvalue ~1e-16, a round-off zero).
STABLE_TOL = 1e-9


@dataclass(frozen=True, slots=True)
class CaptureRegion:
    """A sublevel set around a stable centre that provably flows to it.

    K = {|x| < radius, U(x) - U(0) < level}. The Hessian is positive definite on
    the disk, and U - U(0) >= level on its circle, so the flow (which lowers U) can
    never leave K and, U being strictly convex there, ends at the centre.
    """

    radius: float
    level: float
    u0: float

    def contains(self, xy: NDArray[np.float64], u: NDArray[np.float64]) -> NDArray[np.bool_]:
        """(...) bool: whether the points (with potentials ``u``) lie in K."""
        r = np.hypot(xy[..., 0], xy[..., 1])
        return np.asarray((r < self.radius) & (u - self.u0 < self.level))


def centre_is_stable(grasp: SphereGrasp) -> bool:
    """Whether the centred stiffness matrix is positive definite (beyond round-off)."""
    h = potential_derivatives(grasp, np.zeros(2))[2]
    return bool(np.linalg.eigvalsh(h)[0] > STABLE_TOL)


def capture_region(grasp: SphereGrasp, *, n_check: int = 48) -> CaptureRegion | None:
    """The largest checked disk where U is strictly convex, as a :class:`CaptureRegion`.

    Starts at a quarter of the sphere radius and halves the radius until the Hessian
    is positive definite on a polar grid of the disk. ``None`` for an unstable centre.
    """
    if not centre_is_stable(grasp):
        return None
    u0 = float(potential(grasp, np.zeros(2)))
    phi = np.linspace(0.0, 2.0 * math.pi, n_check, endpoint=False)
    radius = 0.25 * grasp.radius
    for _ in range(60):
        s = np.linspace(0.0, radius, 12)[1:]
        pts = s[:, None, None] * np.stack([np.cos(phi), np.sin(phi)], -1)[None]
        h = potential_derivatives(grasp, pts)[2]
        # Positive definite 2x2: positive trace and determinant.
        tr = h[..., 0, 0] + h[..., 1, 1]
        det = h[..., 0, 0] * h[..., 1, 1] - h[..., 0, 1] ** 2
        if np.all(in_domain(grasp, pts)) and np.all(tr > 0.0) and np.all(det > 0.0):
            ring = potential(grasp, pts[-1]) - u0
            return CaptureRegion(radius=radius, level=float(np.min(ring)), u0=u0)
        radius *= 0.5
    return None  # pragma: no cover - a positive definite centre always has such a disk


def descend(
    grasp: SphereGrasp,
    starts: ArrayLike,
    *,
    capture: CaptureRegion | None = None,
    max_steps: int = 4000,
    step_fraction: float = STEP_FRACTION,
    heun: bool = True,
) -> tuple[NDArray[np.int8], NDArray[np.float64]]:
    """Quasi-static descent of many sphere positions at once.

    Steepest descent with a per-point backtracking (Armijo) line search, each step
    at most ``step_fraction * r`` long: U decreases monotonically and, with short
    steps, the iterates follow the gradient flow's paths.

    Parameters
    ----------
    grasp : SphereGrasp
    starts : (n, 2) float
        Start positions.
    capture : CaptureRegion, optional
        Region that counts as arrived; default :func:`capture_region`.
    max_steps : int
        Iteration limit; points still moving are ``STALLED`` (near a saddle or at
        another equilibrium).
    step_fraction : float
        Largest step over the sphere radius.
    heun : bool
        Correct each step with Heun's method (default); ``False`` gives plain
        steepest descent, whose paths are only first-order accurate.

    Returns
    -------
    status : (n,) int8
        ``CAPTURED`` (1), ``ESCAPED`` (-1) or ``STALLED`` (0).
    final : (n, 2) float
        Last positions.
    """
    x = np.array(starts, dtype=np.float64).reshape(-1, 2)
    n = x.shape[0]
    status = np.zeros(n, dtype=np.int8)
    status[~in_domain(grasp, x)] = ESCAPED
    moving = status == 0
    cap = capture if capture is not None else capture_region(grasp)
    h_max = step_fraction * grasp.radius
    t = np.full(n, 1.0)  # per-point step "time", adapted
    for _ in range(max_steps):
        idx = np.nonzero(moving)[0]
        if idx.size == 0:
            break
        xi = x[idx]
        u, g, _ = potential_derivatives(grasp, xi)
        if cap is not None:
            done = cap.contains(xi, u)
            status[idx[done]] = CAPTURED
            moving[idx[done]] = False
            keep = ~done
            idx, xi, u, g = idx[keep], xi[keep], u[keep], g[keep]
        gn = np.hypot(g[:, 0], g[:, 1])
        step_t = np.minimum(t[idx], h_max / np.maximum(gn, 1e-300))
        trial, out = _trial_step(grasp, xi, g, step_t, heun=heun)
        u_trial = potential(grasp, trial)
        ok = ~out & (u_trial <= u - ARMIJO * step_t * gn * gn)
        # A full-length step that leaves D goes the way the flow does: the sphere
        # has been pushed past a finger's reach.
        gone = out & (step_t * gn >= 0.999 * h_max)
        status[idx[gone]] = ESCAPED
        moving[idx[gone]] = False
        x[idx[ok]] = trial[ok]
        t[idx] = np.where(ok, 2.0 * step_t, 0.5 * step_t)
        # Steps that shrink to nothing: a critical point that is not the centre.
        moving[idx[t[idx] * gn < 1e-14 * grasp.radius]] = False
    return status, x


def _trial_step(
    grasp: SphereGrasp,
    xi: NDArray[np.float64],
    g: NDArray[np.float64],
    step_t: NDArray[np.float64],
    *,
    heun: bool,
) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """One trial step of :func:`descend` from ``xi`` (m, 2) along ``-g`` for ``step_t``,
    and which trials leave the domain D."""
    trial = xi - step_t[:, None] * g
    out = ~in_domain(grasp, trial)
    if heun:
        # Heun's corrector (trapezoidal slope): second-order accurate paths, so
        # the rim found by the descent moves as O(h^2) with the step, not O(h).
        with np.errstate(invalid="ignore"):
            g1 = potential_derivatives(grasp, np.where(out[:, None], xi, trial))[1]
        trial = np.where(out[:, None], trial, xi - 0.5 * step_t[:, None] * (g + g1))
        out = ~in_domain(grasp, trial)
    return trial, out
