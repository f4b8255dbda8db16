"""Basin of attraction of the centred sphere, and the barrier on its rim (Figs. 6, 7).

The sphere moves quasi-statically: its centre follows the gradient flow
dx/dt = -grad U(x) of the spring potential of :mod:`sphere`. It *leaves the hand*
when a finger can no longer touch it, i.e. when the sphere centre crosses the edge
of the domain

    D = { (x, y) : |lateral_i| < r + rho for every finger i, and |(x, y)| < R },

beyond which a finger's plane misses the sphere and it falls to its offset (the
potential drops there, discontinuously), so nothing restrains the sphere on that side.
Inside D a finger may still lose contact because its spring rests at its offset short
of the sphere (small offsets); the potential is then piecewise C^1 and the flow goes on.

The basin of the centre is the set of starts whose flow ends at the centre. Its area
is found two ways: by classifying a grid of starts, and (more accurately) by
multisection along rays, using the potential's dihedral symmetry D_N (rotation by
2 pi/N and reflection in the x axis, for N equally spaced fingers with equal offsets)
and the basin being star shaped about the centre (checked against the grid in the
tests). Derivations and convergence: ``docs/derivations/sphere.md``. The rim's lowest
barrier is the energy of the lowest saddle of U on the rim above U(0); saddles are
zeros of the gradient with an indefinite Hessian, found by Newton's method from many
starts (:mod:`saddles`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from simplehands.errors import ParameterError, check_int_range
from simplehands.stability.descent import (
    CAPTURED,
    STEP_FRACTION,
    CaptureRegion,
    capture_region,
    descend,
)
from simplehands.stability.saddles import saddle_points
from simplehands.stability.sphere import (
    SphereGrasp,
    potential,
)


def _ray_edge(grasp: SphereGrasp, phi: NDArray[np.float64]) -> NDArray[np.float64]:
    """(m,) float: distance from the centre to the edge of D along each ray."""
    rho = grasp.radius + grasp.finger_radius
    diff = phi[:, None] - np.asarray(grasp.layout.angles)[None, :]
    with np.errstate(divide="ignore"):
        reach = rho / np.abs(np.sin(diff))  # |lateral_i| = s |sin(phi - phi_i)|
    return np.asarray(np.minimum(np.min(reach, axis=-1), grasp.layout.palm_radius))


def domain_extent(grasp: SphereGrasp) -> float:
    """Largest distance (units of R) from the centre to the edge of D."""
    phi = np.linspace(0.0, 2.0 * math.pi, 721)
    return float(np.max(_ray_edge(grasp, phi)))


def basin_radii(
    grasp: SphereGrasp,
    phi: ArrayLike,
    *,
    capture: CaptureRegion | None = None,
    n_bisect: int = 20,
    step_fraction: float = STEP_FRACTION,
) -> NDArray[np.float64]:
    """Extent of the centre's basin along rays, by bisection on descent outcomes.

    Assumes the basin is star shaped about the centre (each ray leaves it once);
    the tests check this against a grid classification.

    Parameters
    ----------
    phi : (m,) float, rad
        Ray directions.
    n_bisect : int
        Bisection steps; the radius is known to ``edge / 2**n_bisect``.

    Returns
    -------
    radius : (m,) float, units of R
        0 for an unstable centre.
    """
    phi = np.atleast_1d(np.asarray(phi, dtype=np.float64))
    cap = capture if capture is not None else capture_region(grasp)
    if cap is None:
        return np.zeros_like(phi)
    edge = _ray_edge(grasp, phi) * (1.0 - 1e-12)
    direction = np.stack([np.cos(phi), np.sin(phi)], -1)
    # Points at the edge itself may be captured (rays toward a finger's pivot).
    status, _ = descend(grasp, edge[:, None] * direction, capture=cap, step_fraction=step_fraction)
    todo = status != CAPTURED
    lo = np.where(todo, 0.0, edge)
    hi = edge.copy()
    # Multisection: SPLIT - 1 descents per ray and round cut the bracket by SPLIT,
    # log2(SPLIT) bisection steps in one batched descent (the cost of a descent is
    # per-iteration overhead, nearly independent of how many points it carries).
    k = np.arange(1, _SPLIT)
    for _ in range(math.ceil(n_bisect / math.log2(_SPLIT))):
        frac = lo[todo, None] + (hi - lo)[todo, None] * (k / _SPLIT)[None, :]  # (m, SPLIT-1)
        pts = frac[..., None] * direction[todo][:, None, :]
        st, _ = descend(grasp, pts.reshape(-1, 2), capture=cap, step_fraction=step_fraction)
        captured = (st == CAPTURED).reshape(frac.shape)
        # The first start not captured along the ray bounds the rim from above.
        first_out = np.where(captured.all(axis=1), _SPLIT - 1, np.argmin(captured, axis=1))
        width = (hi - lo)[todo]
        new_lo = lo[todo] + width * first_out / _SPLIT
        new_hi = lo[todo] + width * (first_out + 1) / _SPLIT
        lo[todo], hi[todo] = new_lo, new_hi
    return np.asarray(np.where(todo, 0.5 * (lo + hi), lo), dtype=np.float64)


#: Brackets are cut into this many pieces per multisection round.
_SPLIT = 8


def _check_symmetric(grasp: SphereGrasp) -> None:
    n = grasp.layout.n_fingers
    expected = np.arange(n) * 2.0 * math.pi / n
    if not np.allclose(np.asarray(grasp.layout.angles), expected, atol=1e-12) or (
        len(set(grasp.offsets)) != 1
    ):
        raise ParameterError(
            "grasp",
            grasp.layout.angles,
            "equally spaced fingers (finger 0 on +x) with equal offsets for the symmetric "
            "basin computation",
        )


def basin_area_polar(
    grasp: SphereGrasp,
    *,
    n_angles: int = 48,
    n_bisect: int = 20,
    step_fraction: float = STEP_FRACTION,
) -> tuple[float, NDArray[np.float64], NDArray[np.float64]]:
    """Basin area from its radius along rays of one symmetry sector.

    With N equally spaced fingers and equal offsets U has the dihedral symmetry D_N,
    so the sector 0 <= phi <= pi/N, mirrored and rotated, is the whole basin. The
    area 2N * integral of radius^2/2 over the sector is integrated by the trapezoidal rule
    (the radius has kinks where the rim leaves the domain's edge, which defeat
    higher-order rules; the trapezoid's error falls steadily as O(h^2)).

    Returns
    -------
    area : float, R^2
    phi : (m,) float, rad
        Ray directions over the whole circle (for drawing the rim).
    radius : (m,) float, R
        Basin radius along them.
    """
    from scipy.integrate import trapezoid

    _check_symmetric(grasp)
    n_angles = check_int_range("n_angles", n_angles, 4)
    n = grasp.layout.n_fingers
    sector = np.linspace(0.0, math.pi / n, n_angles + 1)
    rad = basin_radii(grasp, sector, n_bisect=n_bisect, step_fraction=step_fraction)
    area = 2.0 * n * float(trapezoid(0.5 * rad * rad, x=sector))
    # Unfold the sector: mirror, then rotate by 2 pi / N.
    half = np.concatenate([sector, 2.0 * math.pi / n - sector[-2::-1]])
    half_r = np.concatenate([rad, rad[-2::-1]])
    phi_all = np.concatenate([half[:-1] + 2.0 * math.pi * k / n for k in range(n)])
    r_all = np.concatenate([half_r[:-1]] * n)
    return area, np.append(phi_all, phi_all[0] + 2.0 * math.pi), np.append(r_all, r_all[0])


def classify_grid(grasp: SphereGrasp, xs: ArrayLike, ys: ArrayLike) -> NDArray[np.int8]:
    """Descent outcome from every node of a grid.

    Parameters
    ----------
    xs : (nx,) float, ys : (ny,) float
        Grid lines, units of R.

    Returns
    -------
    status : (ny, nx) int8
        ``CAPTURED``, ``ESCAPED`` or ``STALLED`` (all ``ESCAPED``/``STALLED`` for an
        unstable centre).
    """
    xg, yg = np.meshgrid(np.asarray(xs, np.float64), np.asarray(ys, np.float64))
    pts = np.stack([xg, yg], -1).reshape(-1, 2)
    status, _ = descend(grasp, pts)
    return status.reshape(xg.shape)


def basin_area_grid(grasp: SphereGrasp, n: int) -> float:
    """Basin area (R^2) by counting captured nodes of an n x n grid over the domain."""
    n = check_int_range("n", n, 3)
    half = domain_extent(grasp)
    xs = np.linspace(-half, half, n)
    status = classify_grid(grasp, xs, xs)
    return float(np.count_nonzero(status == CAPTURED) * (xs[1] - xs[0]) ** 2)


@dataclass(frozen=True, slots=True)
class Basin:
    """The centred sphere's basin of attraction and the barrier on its rim.

    Attributes
    ----------
    stable : bool
        Positive-definite centred stiffness; otherwise the basin is empty.
    area : float, R^2
        Basin area (0 for an unstable centre).
    barrier : float or None, k rad^2
        Lowest saddle on the rim minus U(0); ``None`` when no saddle bounds the basin
        (unstable centre, or a rim made only of the domain's edge).
    saddles : (m, 2) float, R
        Saddles of U on the basin's rim (those with an unstable branch that descends
        to the centre).
    saddle_energies : (m,) float
        U(saddle) - U(0).
    phi, radius : (p,) float
        The rim in polar form about the centre (rad, R).
    """

    stable: bool
    area: float
    barrier: float | None
    saddles: NDArray[np.float64]
    saddle_energies: NDArray[np.float64]
    phi: NDArray[np.float64]
    radius: NDArray[np.float64]

    def __post_init__(self) -> None:
        for arr in (self.saddles, self.saddle_energies, self.phi, self.radius):
            arr.setflags(write=False)

    def to_dict(self) -> dict[str, object]:
        """JSON-able summary (the CLI's keys)."""
        return {
            "stable": self.stable,
            "area": self.area,
            "barrier": self.barrier,
            "saddles": self.saddles.tolist(),
            "saddle_energies": self.saddle_energies.tolist(),
        }


#: Offset from a saddle along its unstable direction before descending (units of r).
SADDLE_KICK = 1e-4


def rim_saddles(
    grasp: SphereGrasp, capture: CaptureRegion | None = None
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Saddles of U on the rim of the centre's basin, and U there minus U(0).

    A saddle lies on the rim when one branch of its unstable manifold descends to
    the centre: kicked off the saddle either way along the Hessian's negative
    eigenvector, one side is captured.
    """
    cap = capture if capture is not None else capture_region(grasp)
    pts, energies, hess = saddle_points(grasp)
    if cap is None or pts.shape[0] == 0:
        return np.zeros((0, 2)), np.zeros(0)
    _, vec = np.linalg.eigh(hess)
    down = vec[:, :, 0]  # eigenvector of the negative eigenvalue
    kick = SADDLE_KICK * grasp.radius
    starts = np.concatenate([pts + kick * down, pts - kick * down])
    status, _ = descend(grasp, starts, capture=cap)
    m = pts.shape[0]
    on_rim = (status[:m] == CAPTURED) | (status[m:] == CAPTURED)
    return pts[on_rim], energies[on_rim] - cap.u0


def basin(grasp: SphereGrasp, *, n_angles: int = 48, n_bisect: int = 20) -> Basin:
    """Basin of attraction of the centred pose, its area and its lowest barrier.

    Parameters
    ----------
    grasp : SphereGrasp
        Equally spaced fingers with equal offsets (the symmetric problem of Sec. 2.2).
    n_angles, n_bisect : int
        Rays in one symmetry sector and bisection steps along each (see
        :func:`basin_area_polar`).

    Returns
    -------
    Basin
    """
    _check_symmetric(grasp)
    cap = capture_region(grasp)
    if cap is None:
        # An unstable (or degenerate, at the crossover) centre attracts no open set.
        empty = np.zeros(0)
        return Basin(False, 0.0, None, np.zeros((0, 2)), empty, empty, empty)
    area, phi, radius = basin_area_polar(grasp, n_angles=n_angles, n_bisect=n_bisect)
    saddles, energies = rim_saddles(grasp, cap)
    barrier = float(np.min(energies)) if energies.size else None
    return Basin(True, area, barrier, saddles, energies, phi, radius)


def domain_boundary(grasp: SphereGrasp, n: int = 721) -> NDArray[np.float64]:
    """(n, 2) float: the edge of D (where a finger's plane leaves the sphere), closed."""
    phi = np.linspace(0.0, 2.0 * math.pi, n)
    s = _ray_edge(grasp, phi)
    return np.stack([s * np.cos(phi), s * np.sin(phi)], -1)


def potential_surface(
    grasp: SphereGrasp, half_width: float, n: int = 121
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """U - U(0) on a square n x n grid centred on the palm (Figs. 6, 7).

    Returns
    -------
    xs : (n,) float, R
        Grid lines (the same in x and y).
    u : (n, n) float, k rad^2
        ``u[j, i]`` at (xs[i], xs[j]); the piecewise potential, including where
        fewer fingers touch.
    """
    n = check_int_range("n", n, 2)
    xs = np.linspace(-half_width, half_width, n)
    xg, yg = np.meshgrid(xs, xs)
    u = potential(grasp, np.stack([xg, yg], -1)) - potential(grasp, np.zeros(2))
    return xs, np.asarray(u, dtype=np.float64)
