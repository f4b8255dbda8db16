"""The finger angle at which a line finger first touches a sphere (Sec. 2.2).

For a sphere of radius r at (x, y, z) in a finger's frame (x toward the palm centre
from the pivot, y across the finger's plane, z up), the paper's formula is

    theta = pi/2 - atan(z / x) - atan( sqrt(r^2 - y^2) / sqrt(x^2 + y^2 + z^2 - r^2) ).

The second term is the elevation of the sphere centre seen from the pivot; the third
is the half-angle of the tangent from the pivot to the circle in which the finger's
plane cuts the sphere. A cylindrical finger of radius rho touches the sphere when
its axis does so for a sphere of radius r + rho, so ``contact_radius`` generalizes the
line finger (rho = 0) to the simulated cylinders.
"""

from __future__ import annotations

import functools
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from simplehands.stability.layout import FingerLayout

_Arr = Any  # real or complex ndarray (or scalar)


def finger_angles(
    xy: ArrayLike,
    radius: float,
    layout: FingerLayout,
    *,
    height: ArrayLike | None = None,
    finger_radius: float = 0.0,
) -> NDArray[np.float64]:
    """Contact angle of every finger with a sphere, vectorized over positions.

    Parameters
    ----------
    xy : (..., 2) float
        Sphere centre in the palm plane, length unit of ``layout``.
    radius : float
        Sphere radius r.
    layout : FingerLayout
        Finger pivots.
    height : (...) float, optional
        Height z of the centre above the palm; default r (palmar contact).
    finger_radius : float
        Radius of cylindrical fingers (0 for the paper's line fingers).

    Returns
    -------
    theta : (..., N) float, rad
        Finger angles; NaN where the finger's plane misses the sphere or the pivot
        lies inside it (no contact is possible).
    """
    xy = np.asarray(xy, dtype=np.float64)
    inward, lateral = layout.finger_coordinates(xy)
    z = np.full(xy.shape[:-1], radius) if height is None else np.asarray(height, np.float64)
    z = z[..., None]
    rho = radius + finger_radius
    chord2 = rho * rho - lateral * lateral
    tangent2 = inward * inward + lateral * lateral + z * z - rho * rho
    ok = (chord2 >= 0.0) & (tangent2 > 0.0)
    with np.errstate(invalid="ignore"):
        theta = 0.5 * np.pi - np.arctan2(z, inward) - np.arctan2(np.sqrt(chord2), np.sqrt(tangent2))
    return np.where(ok, theta, np.nan)


def finger_angle_derivatives(
    xy: ArrayLike,
    radius: float,
    layout: FingerLayout,
    *,
    finger_radius: float = 0.0,
) -> tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]]:
    """Finger angles and their exact first and second derivatives in (x, y).

    The sphere stays in palmar contact (z = r) while it moves in the palm plane.
    With a = inward, b = lateral, C = rho^2 - b^2, T = a^2 + b^2 + z^2 - rho^2,
    S = a^2 + z^2 = C + T and q = sqrt(C / T), the derivatives of the formula are

        theta_a  = (z + a q) / S,                theta_b = b / sqrt(C T),
        theta_aa = ((q - a^2 q / T) S - 2 a (z + a q)) / S^2,
        theta_ab = -a b / (sqrt(C) T^(3/2)),
        theta_bb = (C T - b^2 (C - T)) / (C T)^(3/2),

    mapped to the palm frame by the constant Jacobian d(a, b)/d(x, y) of each finger
    (derivation in ``docs/derivations/sphere.md``).

    Parameters
    ----------
    xy : (..., 2) float
        Sphere centre in the palm plane.
    radius : float
        Sphere radius r.
    layout : FingerLayout
        Finger pivots.
    finger_radius : float
        Radius of cylindrical fingers (0 for line fingers).

    Returns
    -------
    theta : (..., N) float, rad
        Finger angles (NaN where no contact is possible, as in :func:`finger_angles`).
    gradient : (..., N, 2) float, rad per length
        d theta_i / d(x, y).
    hessian : (..., N, 2, 2) float, rad per length^2
        d^2 theta_i / d(x, y)^2. NaN where the finger's plane is tangent to the
        sphere (C = 0), where the angle is not differentiable.
    """
    xy = np.asarray(xy, dtype=np.float64)
    theta = finger_angles(xy, radius, layout, finger_radius=finger_radius)
    a, b = layout.finger_coordinates(xy)
    with np.errstate(invalid="ignore", divide="ignore"):
        _, th_a, th_b, th_aa, th_ab, th_bb = local_angle_terms(a, b, radius, radius + finger_radius)
    ja, jb = finger_jacobians(layout)
    # Where the finger cannot touch, the terms are inf/NaN; they are masked below.
    with np.errstate(invalid="ignore"):
        grad = th_a[..., None] * ja + th_b[..., None] * jb
        hess = (
            th_aa[..., None, None] * (ja[:, :, None] * ja[:, None, :])
            + th_ab[..., None, None]
            * (ja[:, :, None] * jb[:, None, :] + jb[:, :, None] * ja[:, None, :])
            + th_bb[..., None, None] * (jb[:, :, None] * jb[:, None, :])
        )
    invalid = np.isnan(theta)
    grad = np.where(invalid[..., None], np.nan, grad)
    hess = np.where(invalid[..., None, None], np.nan, hess)
    return theta, grad, hess


def local_angle_terms(a: _Arr, b: _Arr, z: _Arr, rho: _Arr) -> tuple[_Arr, ...]:
    """The finger angle and its derivatives in the finger's own coordinates (a, b).

    Pure algebra plus ``sqrt`` and ``arctan``, so it also accepts complex ``a``, ``b``
    (complex-step differentiation in :mod:`cubic`); the angle uses
    ``atan(z / a)``, equal to ``atan2(z, a)`` for a > 0 (the sphere on the palm side
    of the pivot). Returns theta, theta_a, theta_b, theta_aa, theta_ab, theta_bb.
    """
    c_ = rho * rho - b * b
    t_ = a * a + b * b + z * z - rho * rho
    s_ = a * a + z * z
    q = np.sqrt(c_ / t_)
    ct = c_ * t_
    theta = 0.5 * np.pi - np.arctan(z / a) - np.arctan(np.sqrt(c_) / np.sqrt(t_))
    th_a = (z + a * q) / s_
    th_b = b / np.sqrt(ct)
    th_aa = ((q - a * a * q / t_) * s_ - 2.0 * a * (z + a * q)) / (s_ * s_)
    th_ab = -a * b / (np.sqrt(c_) * t_ * np.sqrt(t_))
    th_bb = (ct - b * b * (c_ - t_)) / (ct * np.sqrt(ct))
    return theta, th_a, th_b, th_aa, th_ab, th_bb


@functools.lru_cache(maxsize=64)
def finger_jacobians(layout: FingerLayout) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Rows d a_i / d(x, y) and d b_i / d(x, y), each (N, 2), of every finger.

    d(a, b)/d(x, y) = [[-cos phi_i, -sin phi_i], [-sin phi_i, cos phi_i]]; constant.
    """
    cos = -layout.pivots[:, 0] / layout.palm_radius
    sin = -layout.pivots[:, 1] / layout.palm_radius
    ja, jb = np.stack([cos, sin], axis=-1), np.stack([sin, -cos], axis=-1)
    # Cached per layout (frozen, hashable): callers must not modify them.
    ja.setflags(write=False)
    jb.setflags(write=False)
    return ja, jb


def center_contact_angle(radius: float, palm_radius: float, finger_radius: float = 0.0) -> float:
    """Finger angle of a sphere centred on the palm, in palmar contact.

    Closed form of :func:`finger_angles` at the origin:
    ``pi/2 - atan(r / R) - atan((r + rho) / sqrt(R^2 + r^2 - (r + rho)^2))``, which for
    line fingers (rho = 0) is ``pi/2 - 2 atan(r / R)``.
    """
    rho = radius + finger_radius
    return float(
        0.5 * np.pi
        - np.arctan2(radius, palm_radius)
        - np.arctan2(rho, np.sqrt(palm_radius**2 + radius**2 - rho**2))
    )
