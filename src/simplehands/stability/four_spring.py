"""A sphere in the four-spring hand, by enumeration of contact subsets (Sec. 2.2, Fig. 8).

Each finger i is coupled to one actuator coordinate phi by a stiff finger spring
(stiffness k_f, relaxed at theta_i = phi); the actuator is held by a soft motor spring
(stiffness k_m, relaxed at phi = phi_0, a "large" offset that would close the fingers
onto the palm). A finger cannot pass the sphere: theta_i <= b_i(x, y), its contact
angle from :func:`~simplehands.stability.sphere_angles.finger_angles` (a finger whose
plane misses the sphere is free down to the palm, b_i = pi/2). The hand settles where

    E(theta, phi) = 1/2 k_f sum_i (theta_i - phi)^2 + 1/2 k_m (phi - phi_0)^2

is least subject to theta <= b: a strictly convex QP, i.e. the paper's linear
complementarity problem. As in the paper ("for every subset of the three fingers, we
assume that subset is in contact, and the rest follows easily") every subset S of
fingers is tried at once, vectorized over positions and subsets:

    theta_i = b_i (i in S),  theta_j = phi (j not in S),
    phi_S = (k_f sum_{i in S} b_i + k_m phi_0) / (k_f |S| + k_m),

and the one satisfying the KKT conditions is kept: contact forces
lambda_i = k_f (phi_S - b_i) > 0 for i in S and feasible free fingers phi_S <= b_j for
j not in S. Exactly one subset does (the KKT point of a strictly convex QP is its
unique minimum, and these strict/non-strict inequalities pick S = {i : b_i < phi*});
on a floating-point tie the subsets within ``KKT_TOL`` must agree, which is asserted.

The reduced potential V(x, y) = min E has, by the envelope theorem,
grad V = -sum_{i in S} lambda_i grad b_i, and with grad phi = k_f sum_S grad b_i /
(k_f |S| + k_m),

    Hess V = k_f sum_{i in S} [(grad b_i - grad phi) grad b_i^T - (phi - b_i) Hess b_i].

Derivation in ``docs/derivations/disk-four-spring.md``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from simplehands.errors import ParameterError, check_finite, check_positive
from simplehands.stability.layout import FingerLayout
from simplehands.stability.sphere_angles import finger_angle_derivatives, finger_angles

#: Most fingers enumerated: 2^N subsets per position.
MAX_FINGERS = 16
#: KKT tolerance (rad), relative to the angles' scale of ~1: far above round-off in
#: phi_S (a weighted mean of angles), far below any physical deflection.
KKT_TOL = 1e-10
#: Free fingers may close down to the palm.
PALM_ANGLE = 0.5 * math.pi


@dataclass(frozen=True, slots=True)
class FourSpringHand:
    """A sphere held by N line fingers, each spring-coupled to one spring-loaded actuator.

    Parameters
    ----------
    radius : float
        Sphere radius r, in the length unit of ``layout``.
    layout : FingerLayout
        Finger pivots (palm radius R).
    finger_stiffness : float
        k_f, torque per rad (default 10: ten times the motor spring, Fig. 8).
    motor_stiffness : float
        k_m, torque per rad.
    motor_offset : float
        phi_0, rad, the motor spring's rest angle (default pi/2: onto the palm).
    """

    radius: float
    layout: FingerLayout
    finger_stiffness: float = 10.0
    motor_stiffness: float = 1.0
    motor_offset: float = PALM_ANGLE

    def __post_init__(self) -> None:
        check_positive("radius", self.radius)
        check_positive("finger_stiffness", self.finger_stiffness)
        check_positive("motor_stiffness", self.motor_stiffness)
        check_finite("motor_offset", self.motor_offset)
        if self.radius > self.layout.palm_radius:
            raise ParameterError(
                "radius",
                self.radius,
                f"a sphere that every finger can touch: radius in (0, {self.layout.palm_radius:g}]"
                " (the palm radius)",
            )
        if self.layout.n_fingers > MAX_FINGERS:
            raise ParameterError(
                "fingers", self.layout.n_fingers, f"at most {MAX_FINGERS} (2^N subsets)"
            )

    @classmethod
    def equally_spaced(
        cls,
        radius: float,
        palm_radius: float = 1.0,
        n_fingers: int = 3,
        *,
        finger_stiffness: float = 10.0,
        motor_stiffness: float = 1.0,
        motor_offset: float = PALM_ANGLE,
    ) -> FourSpringHand:
        """The paper's hand: ``n_fingers`` equally spaced pivots on a palm of radius R."""
        layout = FingerLayout.equally_spaced(n_fingers, palm_radius)
        return cls(radius, layout, finger_stiffness, motor_stiffness, motor_offset)


@dataclass(frozen=True, slots=True)
class Equilibrium:
    """The hand's equilibrium at sphere positions (arrays of leading shape ``...``).

    Attributes
    ----------
    energy : (...) float
        V = min E, torque times rad.
    theta : (..., N) float, rad
        Finger angles.
    phi : (...) float, rad
        Actuator angle.
    contact : (..., N) bool
        Fingers pressing on the sphere (positive contact force).
    force : (..., N) float
        Contact multipliers lambda_i = k_f (phi - b_i) >= 0 (0 for free fingers).
    bound : (..., N) float, rad
        The bounds b_i (contact angle, or pi/2 where the plane misses the sphere).
    """

    energy: NDArray[np.float64]
    theta: NDArray[np.float64]
    phi: NDArray[np.float64]
    contact: NDArray[np.bool_]
    force: NDArray[np.float64]
    bound: NDArray[np.float64]


def subset_masks(n_fingers: int) -> NDArray[np.bool_]:
    """(2^N, N) bool: row s has finger i in contact iff bit i of s is set."""
    s = np.arange(2**n_fingers)[:, None]
    return np.asarray((s >> np.arange(n_fingers)) & 1, dtype=bool)


def finger_bounds(hand: FourSpringHand, xy: ArrayLike) -> NDArray[np.float64]:
    """(..., N) float, rad: the upper bound b_i of each finger angle."""
    c = finger_angles(xy, hand.radius, hand.layout)
    return np.asarray(np.where(np.isnan(c), PALM_ANGLE, np.minimum(c, PALM_ANGLE)))


def solve_bounds(
    bound: ArrayLike, finger_stiffness: float, motor_stiffness: float, motor_offset: float
) -> Equilibrium:
    """Minimize E subject to theta <= bound by enumerating all contact subsets.

    Parameters
    ----------
    bound : (..., N) float, rad
        Upper bounds b_i of the finger angles.
    finger_stiffness, motor_stiffness : float
        k_f, k_m.
    motor_offset : float
        phi_0, rad.

    Returns
    -------
    Equilibrium

    Raises
    ------
    AssertionError
        If no subset, or several disagreeing subsets, satisfy the KKT conditions
        (impossible for this strictly convex QP; it would be a bug).
    """
    b = np.asarray(bound, dtype=np.float64)
    n = b.shape[-1]
    kf, km, phi0 = finger_stiffness, motor_stiffness, motor_offset
    m = subset_masks(n)  # (K, N)
    bs = b[..., None, :]  # (..., 1, N)
    phi = (kf * np.sum(np.where(m, bs, 0.0), axis=-1) + km * phi0) / (kf * m.sum(-1) + km)
    gap = phi[..., None] - bs  # (..., K, N): phi_S - b_i
    # Violation of KKT: a contact pulling (b_i > phi) or a free finger past its bound.
    violation = np.max(np.where(m, -gap, gap), axis=-1)  # (..., K)
    strict = np.all(np.where(m, gap > 0.0, gap <= 0.0), axis=-1)
    energy_s = (
        0.5 * kf * np.sum(np.where(m, gap * gap, 0.0), axis=-1) + 0.5 * km * (phi - phi0) ** 2
    )
    n_strict = strict.sum(axis=-1)
    best = np.where(n_strict == 1, np.argmax(strict, axis=-1), np.argmin(violation, axis=-1))
    pick = np.take_along_axis
    energy = pick(energy_s, best[..., None], -1)[..., 0]
    near = violation <= KKT_TOL
    # Explicit raises rather than `assert`, which `python -O` would strip.
    if not np.all(np.any(near, axis=-1)):
        raise AssertionError("no contact subset satisfies the KKT conditions")
    spread = np.where(near, np.abs(energy_s - energy[..., None]), 0.0)
    if not np.all(spread <= KKT_TOL * max(kf, km)):
        raise AssertionError("contact subsets satisfying the KKT conditions disagree")
    phi_star = pick(phi, best[..., None], -1)[..., 0]
    contact = m[best]
    theta = np.where(contact, b, phi_star[..., None])
    force = np.where(contact, kf * (phi_star[..., None] - b), 0.0)
    out = (np.asarray(energy), theta, np.asarray(phi_star), contact, force, b.copy())
    for arr in out:
        arr.setflags(write=False)  # a frozen result holds read-only arrays
    return Equilibrium(*out)


def equilibrium(hand: FourSpringHand, xy: ArrayLike) -> Equilibrium:
    """The hand's equilibrium with the sphere at ``xy`` (..., 2), vectorized."""
    return solve_bounds(
        finger_bounds(hand, xy), hand.finger_stiffness, hand.motor_stiffness, hand.motor_offset
    )


def potential(hand: FourSpringHand, xy: ArrayLike) -> NDArray[np.float64]:
    """Reduced potential V(x, y) = min over (theta, phi) of E, shape (...)."""
    return equilibrium(hand, xy).energy


def potential_derivatives(
    hand: FourSpringHand, xy: ArrayLike
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """V, its exact gradient (..., 2) and Hessian (..., 2, 2).

    Valid where the contact subset is locally constant (no finger exactly at the
    switch between touching and free). Fingers bounded by the palm (plane missing the
    sphere) have a constant bound and contribute only through phi.
    """
    xy = np.asarray(xy, dtype=np.float64)
    eq = equilibrium(hand, xy)
    c, gc, hc = finger_angle_derivatives(xy, hand.radius, hand.layout)
    varying = ~np.isnan(c) & (c < PALM_ANGLE)
    gb = np.where(varying[..., None], gc, 0.0)  # (..., N, 2)
    hb = np.where(varying[..., None, None], hc, 0.0)
    on = eq.contact
    gb_s = np.where(on[..., None], gb, 0.0)
    hb_s = np.where(on[..., None, None], hb, 0.0)
    kf, km = hand.finger_stiffness, hand.motor_stiffness
    grad = -np.einsum("...n,...ni->...i", eq.force, gb_s)
    g_sum = gb_s.sum(axis=-2)  # (..., 2)
    n_on = on.sum(axis=-1)
    grad_phi = kf * g_sum / (kf * n_on + km)[..., None]
    hess = kf * (
        np.einsum("...ni,...nj->...ij", gb_s, gb_s) - grad_phi[..., :, None] * g_sum[..., None, :]
    ) - np.einsum("...n,...nij->...ij", eq.force, hb_s)
    # Round-off keeps the exact symmetry of Hess V only approximately; restore it.
    hess = 0.5 * (hess + np.swapaxes(hess, -1, -2))
    return eq.energy, grad, hess


@dataclass(frozen=True, slots=True)
class CenterStability:
    """Local stability of the centred sphere.

    Attributes
    ----------
    potential_center : float
        V(0, 0).
    eigenvalues : (2,) float
        Of the stiffness matrix Hess V(0, 0), ascending.
    stable : bool
        Both eigenvalues above ``tol`` (a strict local minimum).
    contact_subset : tuple of int
        Fingers in contact at the centre.
    phi : float
        Actuator angle at the centre, rad.
    theta : tuple of float
        Finger angles at the centre, rad.
    """

    potential_center: float
    eigenvalues: tuple[float, float]
    stable: bool
    contact_subset: tuple[int, ...]
    phi: float
    theta: tuple[float, ...]

    def to_dict(self) -> dict[str, object]:
        """JSON-able fields."""
        return {
            "potential_center": self.potential_center,
            "eigenvalues": list(self.eigenvalues),
            "stable": self.stable,
            "contact_subset": list(self.contact_subset),
            "phi": self.phi,
            "theta": list(self.theta),
        }


def center_stability(hand: FourSpringHand, *, tol: float = 1e-9) -> CenterStability:
    """Potential, stiffness eigenvalues and contact subset with the sphere centred.

    ``tol`` (torque times rad per length^2) separates a positive eigenvalue from a
    marginal one computed with round-off.
    """
    origin = np.zeros(2)
    v, _, hess = potential_derivatives(hand, origin)
    eq = equilibrium(hand, origin)
    lam = np.linalg.eigvalsh(hess)
    return CenterStability(
        potential_center=float(v),
        eigenvalues=(float(lam[0]), float(lam[1])),
        stable=bool(lam[0] > tol),
        contact_subset=tuple(int(i) for i in np.nonzero(eq.contact)[0]),
        phi=float(eq.phi),
        theta=tuple(float(t) for t in eq.theta),
    )
