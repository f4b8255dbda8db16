"""Stiffness of the centred sphere against its size r/R (the paper's Fig. 5).

With the sphere centred every finger sees it at the same place in its own frame
(inward a = R, lateral b = 0), so the stiffness matrix has a closed form that is
vectorized over sphere radii. From the derivatives in :mod:`sphere_angles` at b = 0
(theta_b = theta_ab = 0):

    H = k sum_i [ theta_a^2 J_a J_a^T - d_i (theta_aa J_a J_a^T + theta_bb J_b J_b^T) ],

with d_i = theta_i0 - theta_c the centred deflection (0 for a finger whose spring leaves
it short of the sphere), theta_bb = 1 / sqrt(C T) and J_a, J_b the rows of
d(a, b)/d(x, y). For N >= 3 equally spaced fingers sum J J^T = N/2 I, so the two
eigenvalues are equal (Sec. 2.2: "The two eigenvalues are equal").
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from simplehands.errors import ParameterError, check_int_range, check_nonnegative, check_positive
from simplehands.stability.layout import FingerLayout
from simplehands.stability.sphere import LARGE_OFFSET, crossover_ratio
from simplehands.stability.sphere_angles import finger_jacobians, local_angle_terms

#: Default sweep: the paper's Fig. 5 spans sphere sizes up to r = R.
DEFAULT_N_RATIOS = 200
#: Smallest ratio of the default sweep (r -> 0 is a degenerate point sphere).
MIN_RATIO = 1e-3


def center_hessians(
    ratios: ArrayLike,
    *,
    layout: FingerLayout | None = None,
    offset_delta: float | None = None,
    stiffness: float = 1.0,
    finger_radius: float = 0.0,
) -> NDArray[np.float64]:
    """Stiffness matrices of the centred sphere for many sphere radii at once.

    Parameters
    ----------
    ratios : (n,) float
        Sphere radii r in units of the layout's palm radius R, each in (0, 1].
    layout : FingerLayout, optional
        Finger pivots; default three equally spaced fingers, R = 1.
    offset_delta : float, optional
        Small offsets theta_0 = theta_c + delta, rad; ``None`` for large offsets
        (theta_0 = pi/2).
    stiffness : float
        Finger spring stiffness k.
    finger_radius : float
        Cylindrical finger radius in units of R (0: the paper's line fingers).

    Returns
    -------
    hessian : (n, 2, 2) float, k per R^2
        d^2 U / d(x, y)^2 at the centre.
    """
    layout = layout or FingerLayout.equally_spaced()
    ratio = np.atleast_1d(np.asarray(ratios, dtype=np.float64))
    check_positive("stiffness", stiffness)
    check_nonnegative("finger_radius", finger_radius)
    if not np.all(np.isfinite(ratio)) or np.any(ratio <= 0.0) or np.any(ratio > 1.0):
        bad = ratio[~(np.isfinite(ratio) & (ratio > 0.0) & (ratio <= 1.0))][0]
        raise ParameterError("ratio", float(bad), "a finite number in (0, 1]")
    if offset_delta is not None:
        check_positive("offset_delta", offset_delta)
    big_r = layout.palm_radius
    r = ratio * big_r
    rho = r + finger_radius * big_r
    theta_c, th_a, _, th_aa, _, th_bb = local_angle_terms(big_r, 0.0 * r, r, rho)
    offset = LARGE_OFFSET if offset_delta is None else theta_c + offset_delta
    d = np.maximum(offset - theta_c, 0.0)  # (n,)
    # Only fingers that push (d > 0) contribute; with equal d all are alike.
    active = (d > 0.0).astype(np.float64)
    ja, jb = finger_jacobians(layout)
    aa = np.einsum("ni,nj->ij", ja, ja)
    bb = np.einsum("ni,nj->ij", jb, jb)
    coef_aa = active * (th_a * th_a - d * th_aa)
    coef_bb = active * (-d * th_bb)
    hess = stiffness * (coef_aa[:, None, None] * aa + coef_bb[:, None, None] * bb)
    return np.asarray(hess, dtype=np.float64)


@dataclass(frozen=True, slots=True)
class SphereSweep:
    """Eigenvalues of the centred stiffness matrix against r/R (Fig. 5).

    Attributes
    ----------
    ratios : (n,) float
        r/R.
    eigenvalues : (n, 2) float, k per R^2
        Ascending eigenvalues at each ratio.
    crossover_ratio : float or None
        r/R where the centred grasp changes stability; ``None`` if it never does.
    n_fingers : int
    offset_delta : float or None
        ``None`` for large offsets.
    """

    ratios: NDArray[np.float64]
    eigenvalues: NDArray[np.float64]
    crossover_ratio: float | None
    n_fingers: int
    offset_delta: float | None

    def __post_init__(self) -> None:
        self.ratios.setflags(write=False)
        self.eigenvalues.setflags(write=False)

    def to_dict(self) -> dict[str, object]:
        """JSON-able dict with the CLI's keys."""
        return {
            "ratios": self.ratios.tolist(),
            "eigenvalues": self.eigenvalues.tolist(),
            "crossover_ratio": self.crossover_ratio,
            "fingers": self.n_fingers,
            "offset": "large" if self.offset_delta is None else "small",
            "offset_delta": self.offset_delta,
        }


def sphere_sweep(
    *,
    n_fingers: int = 3,
    offset_delta: float | None = None,
    finger_radius: float = 0.0,
    ratios: ArrayLike | None = None,
) -> SphereSweep:
    """Sweep the centred eigenvalues over r/R in (0, 1] and find the crossover.

    Parameters
    ----------
    n_fingers : int
        Equally spaced fingers (>= 3: with fewer the centre is not an isolated
        equilibrium of the in-plane problem; see the CLI docs).
    offset_delta : float, optional
        Small-offset deflection, rad; ``None`` for large offsets.
    finger_radius : float
        Finger radius in units of R.
    ratios : (n,) float, optional
        Sphere sizes; default ``DEFAULT_N_RATIOS`` points in [1e-3, 1].

    Returns
    -------
    SphereSweep
    """
    n = check_int_range("fingers", n_fingers, 3)
    layout = FingerLayout.equally_spaced(n, 1.0)
    grid = np.linspace(MIN_RATIO, 1.0, DEFAULT_N_RATIOS) if ratios is None else ratios
    hess = center_hessians(
        grid, layout=layout, offset_delta=offset_delta, finger_radius=finger_radius
    )
    lam = np.linalg.eigvalsh(hess)
    rc = crossover_ratio(n_fingers=n, offset_delta=offset_delta, finger_radius=finger_radius)
    return SphereSweep(
        ratios=np.atleast_1d(np.asarray(grid, dtype=np.float64)),
        eigenvalues=np.asarray(lam, dtype=np.float64),
        crossover_ratio=rc,
        n_fingers=n,
        offset_delta=offset_delta,
    )


def crossover_by_bisection(
    *,
    n_fingers: int = 3,
    offset_delta: float | None = None,
    finger_radius: float = 0.0,
    xtol: float = 1e-14,
) -> float | None:
    """The crossover by plain bisection on the closed-form eigenvalue.

    A second, independent root finder (no Brent, no per-ratio ``SphereGrasp``) used
    to check :func:`~simplehands.stability.sphere.crossover_ratio`.
    """
    layout = FingerLayout.equally_spaced(check_int_range("fingers", n_fingers, 3), 1.0)

    def eig(r: float) -> float:
        h = center_hessians(
            [r], layout=layout, offset_delta=offset_delta, finger_radius=finger_radius
        )
        return float(np.linalg.eigvalsh(h)[0, 0])

    grid = np.linspace(MIN_RATIO, 1.0, DEFAULT_N_RATIOS)
    lam = np.linalg.eigvalsh(
        center_hessians(grid, layout=layout, offset_delta=offset_delta, finger_radius=finger_radius)
    )[:, 0]
    change = np.nonzero(np.sign(lam[:-1]) * np.sign(lam[1:]) < 0)[0]
    if change.size == 0:
        return None
    lo, hi = float(grid[change[0]]), float(grid[change[0] + 1])
    f_lo = eig(lo)
    while hi - lo > xtol:
        mid = 0.5 * (lo + hi)
        f_mid = eig(mid)
        if np.sign(f_mid) == np.sign(f_lo):
            lo, f_lo = mid, f_mid
        else:
            hi = mid
    return 0.5 * (lo + hi)
