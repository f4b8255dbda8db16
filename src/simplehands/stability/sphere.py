"""Potential, force and stiffness of a sphere on the palm between line fingers (Sec. 2.2).

Each finger i is driven toward its offset theta_i0 by a spring of stiffness k and is
stopped by the sphere at its contact angle theta_i (:mod:`sphere_angles`). A finger
whose spring would leave it short of the sphere (theta_i0 <= theta_i), or whose plane
misses the sphere, rests at its offset and pushes nothing, so the potential is the
paper's U = 1/2 k sum (theta_i - theta_i0)^2 over the fingers in contact:

    U(x, y) = 1/2 k sum_i max(theta_i0 - theta_i(x, y), 0)^2.

Its gradient is the restoring force's negative in the palm plane and its Hessian the
stiffness matrix; the sphere is in palmar contact (z = r) throughout.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy.optimize import brentq

from simplehands.errors import ParameterError, check_finite, check_nonnegative, check_positive
from simplehands.stability.layout import FingerLayout
from simplehands.stability.sphere_angles import (
    center_contact_angle,
    finger_angle_derivatives,
    finger_angles,
)

#: Large offsets (Sec. 2): the springs would close the fingers onto the palm.
LARGE_OFFSET = 0.5 * math.pi


@dataclass(frozen=True, slots=True)
class SphereGrasp:
    """A sphere of radius r held on the palm by spring-loaded line fingers.

    Parameters
    ----------
    radius : float
        Sphere radius r, in the length unit of ``layout`` (units of R by default).
    layout : FingerLayout
        Finger pivots.
    offsets : tuple of float
        Spring offsets theta_i0, rad, one per finger.
    stiffness : float
        Finger spring stiffness k (torque per rad).
    finger_radius : float
        Radius of cylindrical fingers; 0 for the paper's line fingers.
    """

    radius: float
    layout: FingerLayout
    offsets: tuple[float, ...]
    stiffness: float = 1.0
    finger_radius: float = 0.0

    def __post_init__(self) -> None:
        check_positive("radius", self.radius)
        check_positive("stiffness", self.stiffness)
        check_nonnegative("finger_radius", self.finger_radius)
        if self.radius > self.layout.palm_radius:
            raise ParameterError(
                "radius",
                self.radius,
                f"a sphere that every finger can touch: radius in (0, {self.layout.palm_radius:g}]"
                " (the palm radius)",
            )
        if len(self.offsets) != self.layout.n_fingers:
            raise ParameterError(
                "offsets", self.offsets, f"one offset per finger ({self.layout.n_fingers})"
            )
        object.__setattr__(self, "offsets", tuple(check_finite("offsets", o) for o in self.offsets))

    @classmethod
    def large_offsets(
        cls,
        radius: float,
        layout: FingerLayout | None = None,
        *,
        stiffness: float = 1.0,
        finger_radius: float = 0.0,
    ) -> SphereGrasp:
        """Offsets theta_i0 = pi/2: the springs would close the fingers onto the palm."""
        layout = layout or FingerLayout.equally_spaced()
        return cls(radius, layout, (LARGE_OFFSET,) * layout.n_fingers, stiffness, finger_radius)

    @classmethod
    def small_offsets(
        cls,
        radius: float,
        delta: float,
        layout: FingerLayout | None = None,
        *,
        stiffness: float = 1.0,
        finger_radius: float = 0.0,
    ) -> SphereGrasp:
        """Offsets theta_i0 = (contact angle at the centre) + delta, delta > 0."""
        layout = layout or FingerLayout.equally_spaced()
        check_positive("offset_delta", delta)
        if radius > layout.palm_radius or radius <= 0:
            check_positive("radius", radius)
            raise ParameterError(
                "radius", radius, f"a finite number in (0, {layout.palm_radius:g}]"
            )
        theta_c = center_contact_angle(radius, layout.palm_radius, finger_radius)
        return cls(radius, layout, (theta_c + delta,) * layout.n_fingers, stiffness, finger_radius)

    @property
    def offset_array(self) -> NDArray[np.float64]:
        """(N,) float, rad: the spring offsets."""
        return np.asarray(self.offsets, dtype=np.float64)


def _deflections(grasp: SphereGrasp, theta: NDArray[np.float64]) -> NDArray[np.float64]:
    """Spring deflection max(theta_0 - theta, 0); 0 for a finger that cannot touch."""
    d = grasp.offset_array - theta
    return np.where(np.isnan(theta) | (d < 0.0), 0.0, d)


def in_domain(grasp: SphereGrasp, xy: ArrayLike) -> NDArray[np.bool_]:
    """Whether every finger can touch the sphere at ``xy``.

    The domain D = {|lateral_i| < r + rho for every finger, |(x, y)| < R} of the
    all-fingers potential: beyond its edge a finger's plane misses the sphere and
    that finger falls to its offset (see :mod:`simplehands.stability.basin`).

    Parameters
    ----------
    xy : (..., 2) float
        Sphere centres.

    Returns
    -------
    inside : (...) bool
    """
    xy = np.asarray(xy, dtype=np.float64)
    _, lateral = grasp.layout.finger_coordinates(xy)
    rho = grasp.radius + grasp.finger_radius
    inside_palm = np.hypot(xy[..., 0], xy[..., 1]) < grasp.layout.palm_radius
    return np.asarray(np.all(np.abs(lateral) < rho, axis=-1) & inside_palm)


def potential(grasp: SphereGrasp, xy: ArrayLike) -> NDArray[np.float64]:
    """Spring potential U at sphere positions.

    Parameters
    ----------
    grasp : SphereGrasp
    xy : (..., 2) float
        Sphere centre in the palm plane.

    Returns
    -------
    U : (...) float, energy (k times rad^2)
    """
    theta = finger_angles(xy, grasp.radius, grasp.layout, finger_radius=grasp.finger_radius)
    d = _deflections(grasp, theta)
    return np.asarray(0.5 * grasp.stiffness * np.sum(d * d, axis=-1))


def gradient(grasp: SphereGrasp, xy: ArrayLike) -> NDArray[np.float64]:
    """Exact gradient dU/d(x, y), shape (..., 2); minus the in-plane force."""
    return potential_derivatives(grasp, xy)[1]


def hessian(grasp: SphereGrasp, xy: ArrayLike) -> NDArray[np.float64]:
    """Exact Hessian d^2U/d(x, y)^2 (the stiffness matrix), shape (..., 2, 2)."""
    return potential_derivatives(grasp, xy)[2]


def potential_derivatives(
    grasp: SphereGrasp, xy: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """U, its gradient (..., 2) and Hessian (..., 2, 2) in one pass.

    With deflections d_i = theta_i0 - theta_i > 0 for the fingers in contact,
    grad U = -k sum d_i grad theta_i and
    Hess U = k sum (grad theta_i grad theta_i^T - d_i Hess theta_i).
    """
    theta, g, h = finger_angle_derivatives(
        xy, grasp.radius, grasp.layout, finger_radius=grasp.finger_radius
    )
    d = _deflections(grasp, theta)
    active = d > 0.0
    k = grasp.stiffness
    g0 = np.where(active[..., None], g, 0.0)
    h0 = np.where(active[..., None, None], h, 0.0)
    u = 0.5 * k * np.sum(d * d, axis=-1)
    grad = -k * np.einsum("...n,...ni->...i", d, g0)
    hess = k * (np.einsum("...ni,...nj->...ij", g0, g0) - np.einsum("...n,...nij->...ij", d, h0))
    return np.asarray(u), grad, hess


def center_eigenvalues(grasp: SphereGrasp) -> NDArray[np.float64]:
    """Eigenvalues (ascending) of the stiffness matrix with the sphere centred."""
    return np.asarray(np.linalg.eigvalsh(hessian(grasp, np.zeros(2))), dtype=np.float64)


def crossover_ratio(
    *,
    n_fingers: int = 3,
    offset_delta: float | None = None,
    finger_radius: float = 0.0,
    rtol: float = 1e-12,
) -> float | None:
    """The sphere size r/R at which the centred grasp changes stability (Fig. 5).

    The eigenvalues of the centred stiffness matrix (equal for N >= 3 by symmetry)
    change sign at the crossover; it is found by scanning (0, 1] for a sign change and
    refining with Brent's method to ``rtol`` relative.

    Parameters
    ----------
    n_fingers : int
        Equally spaced fingers, palm radius 1.
    offset_delta : float, optional
        Small offsets theta_0 = theta_c + delta; ``None`` for large offsets.
    finger_radius : float
        Finger radius in units of R.
    rtol : float
        Relative tolerance of the root.

    Returns
    -------
    float or None
        The crossover ratio, or ``None`` if the sign never changes in (0, 1].
    """
    layout = FingerLayout.equally_spaced(n_fingers, 1.0)

    def eig(r: float) -> float:
        if offset_delta is None:
            grasp = SphereGrasp.large_offsets(r, layout, finger_radius=finger_radius)
        else:
            grasp = SphereGrasp.small_offsets(r, offset_delta, layout, finger_radius=finger_radius)
        return float(center_eigenvalues(grasp)[0])

    grid = np.linspace(1e-3, 1.0, 200)
    values = np.array([eig(float(r)) for r in grid])
    change = np.nonzero(np.sign(values[:-1]) * np.sign(values[1:]) < 0)[0]
    if change.size == 0:
        return None
    i = int(change[0])
    return float(brentq(eig, grid[i], grid[i + 1], xtol=1e-15, rtol=max(rtol, 4e-16)))


#: Most fingers the symmetric model accepts (beyond this the hand is a cup).
MAX_FINGERS = 64


def make_grasp(
    ratio: float,
    *,
    offset_delta: float | None = None,
    n_fingers: int = 3,
    finger_radius: float = 0.0,
) -> SphereGrasp:
    """A validated symmetric grasp in units of R (palm radius 1, k = 1).

    Parameters
    ----------
    ratio : float
        r/R in (0, 1].
    offset_delta : float, optional
        Small offsets theta_0 = theta_c + delta (delta > 0, rad); ``None``: large.
    n_fingers : int
        Equally spaced fingers, 3 to ``MAX_FINGERS``. With fewer than three the
        centred sphere is not held in the palm plane: one finger pushes it off the
        palm, and two leave it free to roll out sideways between them.
    finger_radius : float
        Cylindrical finger radius, units of R, in [0, 1).
    """
    from simplehands.errors import check_int_range, check_range

    r = check_range("ratio", ratio, 0.0, 1.0, low_open=True)
    n = check_int_range("fingers", n_fingers, 3, MAX_FINGERS)
    rho = check_range("finger_radius", finger_radius, 0.0, 1.0, high_open=True)
    layout = FingerLayout.equally_spaced(n, 1.0)
    if offset_delta is None:
        return SphereGrasp.large_offsets(r, layout, finger_radius=rho)
    return SphereGrasp.small_offsets(r, offset_delta, layout, finger_radius=rho)
