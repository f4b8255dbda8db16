"""A disk between compliant point fingers in the plane (Sec. 2.1, Fig. 4).

The Hanafusa-Asada style hand of the paper's Sec. 2.1: a disk of radius a with its
centre at p = (x, y); N point fingertips, finger i sliding along the line through the
palm centre with outward unit direction u_i = (cos alpha_i, sin alpha_i) (from the
centre toward the finger's base). A spring of stiffness k pulls each fingertip inward
toward its rest position, the palm centre: the "offsets that would bring the fingers
to rest at the center" of Fig. 4.

Sign convention. The fingertip of finger i sits at s_i u_i, with s_i its signed
distance from the centre along u_i (s_i > 0: pushed outward from the rest position).
Coming in from s = +infinity it stops where its line first meets the disk, the larger
root of |s u_i - p|^2 = a^2:

    s_i = p . u_i + sqrt(a^2 - (p x u_i)^2),      p x u = x u_y - y u_x.

The finger touches the disk (and is deflected) only when the line meets the disk and
s_i > 0; otherwise it rests at the centre and pushes nothing, so

    U(p) = 1/2 k sum_i max(s_i, 0)^2      (lines that miss the disk contribute 0).

For fingers that surround the disk (no angular gap between directions wider than pi)
every finger touches exactly when |p| < a, the disk covers the palm centre.

Closed forms (``docs/derivations/disk-four-spring.md``): two opposed fingers give
U = k (x^2 + a^2 - y^2), a saddle with Hessian diag(2k, -2k); four equally spaced
fingers give the constant U = 2 k a^2 (each opposed pair's positive and negative
stiffness cancel the other's: the paper's "metastable grasp"). In general the Hessian
at the centre is k sum_i (u_i u_i^T - n_i n_i^T), with eigenvalues
+-k |sum_i exp(2 i alpha_i)|.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from simplehands.errors import ParameterError, check_int_range, check_positive

#: Slack when checking that the finger directions surround the disk (rad).
_GAP_SLACK = 1e-12


@dataclass(frozen=True, slots=True)
class DiskGrasp:
    """A disk of radius a held by N spring-loaded point fingers on lines through the centre.

    Parameters
    ----------
    radius : float
        Disk radius a (any length unit).
    angles : tuple of float
        Azimuth alpha_i of each finger's outward direction u_i, rad. The fingers must
        surround the disk: no angular gap between neighbouring directions wider than pi.
    stiffness : float
        Finger spring stiffness k (force per length).
    """

    radius: float = 1.0
    angles: tuple[float, ...] = (0.0, math.pi)
    stiffness: float = 1.0

    def __post_init__(self) -> None:
        check_positive("radius", self.radius)
        check_positive("stiffness", self.stiffness)
        angles = tuple(float(a) for a in self.angles)
        if len(angles) < 2 or not all(math.isfinite(a) for a in angles):
            raise ParameterError("angles", self.angles, "at least two finite angles in rad")
        wrapped = np.sort(np.mod(np.asarray(angles), 2.0 * math.pi))
        gaps = np.diff(np.concatenate([wrapped, wrapped[:1] + 2.0 * math.pi]))
        if float(np.max(gaps)) > math.pi + _GAP_SLACK:
            raise ParameterError(
                "angles",
                self.angles,
                "finger directions that surround the disk (no gap between them wider than pi)",
            )
        object.__setattr__(self, "angles", angles)

    @classmethod
    def equally_spaced(
        cls, n_fingers: int = 2, radius: float = 1.0, *, stiffness: float = 1.0
    ) -> DiskGrasp:
        """``n_fingers`` >= 2 directions at equal angles, the first along +x."""
        n = check_int_range("fingers", n_fingers, 2)
        return cls(radius, tuple(2.0 * math.pi * i / n for i in range(n)), stiffness)

    @property
    def n_fingers(self) -> int:
        """Number of fingers N."""
        return len(self.angles)

    @property
    def directions(self) -> NDArray[np.float64]:
        """(N, 2) float: the outward unit directions u_i."""
        a = np.asarray(self.angles)
        return np.stack([np.cos(a), np.sin(a)], axis=-1)


def _parts(
    grasp: DiskGrasp, xy: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """w = p.u, v = p x u, h = sqrt(a^2 - v^2) (NaN if the line misses), each (..., N)."""
    p = np.asarray(xy, dtype=np.float64)
    if p.shape[-1:] != (2,):
        raise ParameterError("xy", p.shape, "an array of shape (..., 2)")
    u = grasp.directions
    w = p @ u.T
    v = p[..., 0, None] * u[:, 1] - p[..., 1, None] * u[:, 0]
    with np.errstate(invalid="ignore"):
        h = np.sqrt(grasp.radius**2 - v * v)
    return p, w, v, h


def contact_distances(grasp: DiskGrasp, xy: ArrayLike) -> NDArray[np.float64]:
    """Signed fingertip distance s_i from the centre where each line enters the disk.

    Parameters
    ----------
    grasp : DiskGrasp
    xy : (..., 2) float
        Disk centre p.

    Returns
    -------
    s : (..., N) float, length
        ``p.u_i + sqrt(a^2 - (p x u_i)^2)``; NaN where finger i's line misses the disk.
    """
    _, w, _, h = _parts(grasp, xy)
    return w + h


def touching(grasp: DiskGrasp, xy: ArrayLike) -> NDArray[np.bool_]:
    """(..., N) bool: finger i is deflected by the disk (its line meets it, s_i > 0)."""
    s = contact_distances(grasp, xy)
    return np.asarray(np.nan_to_num(s, nan=-1.0) > 0.0)


def potential(grasp: DiskGrasp, xy: ArrayLike) -> NDArray[np.float64]:
    """Spring potential U = 1/2 k sum max(s_i, 0)^2, shape (...)."""
    s = np.nan_to_num(contact_distances(grasp, xy), nan=0.0)
    d = np.maximum(s, 0.0)
    return np.asarray(0.5 * grasp.stiffness * np.sum(d * d, axis=-1))


def potential_derivatives(
    grasp: DiskGrasp, xy: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """U, its exact gradient (..., 2) and Hessian (..., 2, 2).

    With n_i = (u_iy, -u_ix) (so that v_i = p . n_i) and h_i = sqrt(a^2 - v_i^2),

        grad s_i = u_i - (v_i / h_i) n_i,      Hess s_i = -(a^2 / h_i^3) n_i n_i^T,
        grad U = k sum s_i grad s_i,  Hess U = k sum (grad s_i grad s_i^T + s_i Hess s_i),

    summed over the touching fingers (the others contribute nothing; max(s, 0)^2 is
    C^1 where a finger leaves the disk). A line tangent to the disk (h_i = 0) is not
    differentiable there: the fingertip would snap from the disk edge to the centre.
    """
    _, w, v, h = _parts(grasp, xy)
    u = grasp.directions
    n = np.stack([u[:, 1], -u[:, 0]], axis=-1)
    s = w + h
    on = np.nan_to_num(s, nan=-1.0) > 0.0
    k = grasp.stiffness
    a2 = grasp.radius**2
    with np.errstate(invalid="ignore", divide="ignore"):
        grad_s = u - (v / h)[..., None] * n  # (..., N, 2)
        curv = -a2 / (h * h * h)  # (..., N): Hess s_i = curv_i n_i n_i^T
    s0 = np.where(on, s, 0.0)
    grad_s = np.where(on[..., None], grad_s, 0.0)
    curv = np.where(on, curv, 0.0)
    u_val = 0.5 * k * np.sum(s0 * s0, axis=-1)
    grad = k * np.einsum("...n,...ni->...i", s0, grad_s)
    nn = n[:, :, None] * n[:, None, :]
    hess = k * (
        np.einsum("...ni,...nj->...ij", grad_s, grad_s)
        + np.einsum("...n,nij->...ij", s0 * curv, nn)
    )
    return np.asarray(u_val), grad, hess


def hessian(grasp: DiskGrasp, xy: ArrayLike) -> NDArray[np.float64]:
    """Exact Hessian d^2U/d(x, y)^2 (the stiffness matrix), shape (..., 2, 2)."""
    return potential_derivatives(grasp, xy)[2]


def center_eigenvalues(grasp: DiskGrasp) -> NDArray[np.float64]:
    """Eigenvalues (ascending) of the stiffness matrix with the disk centred, numerically."""
    return np.asarray(np.linalg.eigvalsh(hessian(grasp, np.zeros(2))), dtype=np.float64)


def center_eigenvalues_closed_form(grasp: DiskGrasp) -> NDArray[np.float64]:
    """(-lam, +lam) with lam = k |sum_i exp(2 i alpha_i)|: the centred Hessian's eigenvalues.

    At p = 0 every s_i = a, grad s_i = u_i and Hess s_i = -n_i n_i^T / a, so
    Hess U = k sum (u_i u_i^T - n_i n_i^T) = k sum [[cos 2a_i, sin 2a_i],
    [sin 2a_i, -cos 2a_i]], a traceless symmetric matrix. Two opposed fingers: +-2k
    (a saddle for every disk radius); N >= 3 equally spaced: 0.
    """
    z = np.sum(np.exp(2j * np.asarray(grasp.angles)))
    lam = grasp.stiffness * float(abs(z))
    return np.array([-lam, lam])


@dataclass(frozen=True, slots=True)
class PotentialRange:
    """Extremes of U over the region where every finger touches (the disk |p| < a).

    Attributes
    ----------
    potential_min, potential_max : float
        Sampled min and max of U over the closed disk |p| <= a (U is continuous there,
        so these are the inf and sup over the open region).
    argmin, argmax : tuple of float
        Where they were found (disk centre p).
    bound_low, bound_high : float
        Analytic bounds that every value of U in the region respects.
    n_samples : int
    """

    potential_min: float
    potential_max: float
    argmin: tuple[float, float]
    argmax: tuple[float, float]
    bound_low: float
    bound_high: float
    n_samples: int


def analytic_bounds(grasp: DiskGrasp) -> tuple[float, float]:
    """Bounds (low, high) of U over the region |p| < a where every finger touches.

    With w_i = p.u_i, v_i = p x u_i, h_i = sqrt(a^2 - v_i^2) and
    Z = sum_i exp(2 i alpha_i),

        2U/k = sum (w_i + h_i)^2 = N a^2 + sum (w_i^2 - v_i^2) + 2 sum w_i h_i,
        sum (w_i^2 - v_i^2) = |p|^2 Re(Z exp(-2 i beta)) in [-|p|^2 |Z|, |p|^2 |Z|].

    If the directions come in opposed pairs the cross terms cancel (w flips sign, h
    does not), so U lies in [k a^2 (N - |Z|) / 2, k a^2 (N + |Z|) / 2], both ends
    reached on the rim: two opposed fingers give [0, 2 k a^2], four equally spaced
    ones (Z = 0) the constant 2 k a^2. Otherwise (w + h)^2 <= 2 (w^2 + h^2) =
    2 (a^2 + w^2 - v^2) gives 0 <= U <= k a^2 (N + |Z|).
    """
    k, a2, n = grasp.stiffness, grasp.radius**2, grasp.n_fingers
    u = grasp.directions
    z = float(abs(np.sum(np.exp(2j * np.asarray(grasp.angles)))))
    # Opposed pairs: every direction has its negative among the directions.
    paired = bool(all(np.min(np.linalg.norm(u + ui, axis=1)) < 1e-12 for ui in u))
    if paired:
        return max(0.0, 0.5 * k * a2 * (n - z)), 0.5 * k * a2 * (n + z)
    return 0.0, k * a2 * (n + z)


def potential_range(
    grasp: DiskGrasp, *, n_radial: int = 201, n_angular: int = 720
) -> PotentialRange:
    """Sample U densely over the closed disk |p| <= a (a polar grid incl. its rim).

    Parameters
    ----------
    grasp : DiskGrasp
    n_radial, n_angular : int
        Grid size; ``n_angular`` divisible by 4 puts samples on the axes.
    """
    nr = check_int_range("n_radial", n_radial, 2)
    na = check_int_range("n_angular", n_angular, 4)
    rho = np.linspace(0.0, grasp.radius, nr)
    beta = np.linspace(0.0, 2.0 * math.pi, na, endpoint=False)
    pts = (rho[:, None, None] * np.stack([np.cos(beta), np.sin(beta)], axis=-1)[None]).reshape(
        -1, 2
    )
    u = potential(grasp, pts)
    i_min, i_max = int(np.argmin(u)), int(np.argmax(u))
    lo, hi = analytic_bounds(grasp)
    return PotentialRange(
        potential_min=float(u[i_min]),
        potential_max=float(u[i_max]),
        argmin=(float(pts[i_min, 0]), float(pts[i_min, 1])),
        argmax=(float(pts[i_max, 0]), float(pts[i_max, 1])),
        bound_low=lo,
        bound_high=hi,
        n_samples=int(pts.shape[0]),
    )
