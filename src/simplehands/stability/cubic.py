"""The third-order ("monkey saddle") term of the potential at the centre (Sec. 2.2).

At the crossover of Fig. 5 the centred Hessian vanishes and the potential's shape near
the centre is set by its cubic Taylor term. The D3 symmetry of three equally spaced
fingers leaves only the 3-fold harmonic,

    U(x, y) ~ U0 + c (x^3 - 3 x y^2) + s (3 x^2 y - y^3) + O(|x|^4),

the paper's "three-lobed saddle, sometimes called a monkey saddle". The third
derivatives are computed exactly (to round-off) by the complex step applied to the
exact Hessian: for an analytic H, d H / d x_k = Im H(x + i h e_k) / h + O(h^2) with no
subtractive cancellation, so h = 1e-30 gives the derivative to machine precision.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from simplehands.errors import ParameterError
from simplehands.stability.sphere import SphereGrasp
from simplehands.stability.sphere_angles import finger_jacobians, local_angle_terms

#: Complex-step size: far below any scale of the problem, exact to round-off.
COMPLEX_STEP = 1e-30


def hessian_analytic(grasp: SphereGrasp, xy: ArrayLike) -> NDArray[np.complex128]:
    """The Hessian of U as an analytic function of a (complex) position.

    Same formula as :func:`~simplehands.stability.sphere.potential_derivatives`,
    written without branches so that it extends to complex arguments. Valid where
    every finger touches (all deflections positive) and lies on the palm side of
    the sphere, as near the centre.

    Parameters
    ----------
    xy : (2,) complex
        Sphere centre.

    Returns
    -------
    hessian : (2, 2) complex
    """
    p = np.asarray(xy, dtype=np.complex128)
    layout = grasp.layout
    ja, jb = finger_jacobians(layout)
    px = layout.pivots / layout.palm_radius
    a = layout.palm_radius - (p[0] * px[:, 0] + p[1] * px[:, 1])
    b = -p[0] * px[:, 1] + p[1] * px[:, 0]
    theta, th_a, th_b, th_aa, th_ab, th_bb = local_angle_terms(
        a, b, grasp.radius, grasp.radius + grasp.finger_radius
    )
    d = grasp.offset_array - theta
    if np.any(d.real <= 0.0):
        raise ParameterError("xy", xy, "a position where every finger presses on the sphere")
    g = th_a[:, None] * ja + th_b[:, None] * jb  # (N, 2)
    h = (
        th_aa[:, None, None] * ja[:, :, None] * ja[:, None, :]
        + th_ab[:, None, None] * (ja[:, :, None] * jb[:, None, :] + jb[:, :, None] * ja[:, None, :])
        + th_bb[:, None, None] * jb[:, :, None] * jb[:, None, :]
    )
    k = grasp.stiffness
    out = k * (np.einsum("ni,nj->ij", g, g) - np.einsum("n,nij->ij", d, h))
    return np.asarray(out, dtype=np.complex128)


def third_derivatives(grasp: SphereGrasp, xy: ArrayLike = (0.0, 0.0)) -> NDArray[np.float64]:
    """T_ijk = d^3 U / dx_i dx_j dx_k at ``xy`` by the complex step, shape (2, 2, 2)."""
    x0 = np.asarray(xy, dtype=np.float64)
    out = np.empty((2, 2, 2))
    for k in range(2):
        e = np.zeros(2, dtype=np.complex128)
        e[k] = 1j * COMPLEX_STEP
        out[:, :, k] = hessian_analytic(grasp, x0 + e).imag / COMPLEX_STEP
    return out


@dataclass(frozen=True, slots=True)
class CubicTerm:
    """The cubic Taylor term of U about the centre, in harmonic form.

    (1/6) T_ijk x_i x_j x_k = c (x^3 - 3xy^2) + s (3x^2y - y^3)
    + p x (x^2 + y^2) + q y (x^2 + y^2); D3 symmetry makes p = q = 0.

    Attributes
    ----------
    c, s : float, k rad^2 per R^3
        The 3-fold (monkey-saddle) coefficients.
    p, q : float
        The 1-fold remainder (zero up to round-off for symmetric hands).
    amplitude : float
        sqrt(c^2 + s^2): U - U0 ~ amplitude rho^3 cos(3 (phi - phase)).
    phase : float, rad
        Direction of steepest cubic rise, atan2(s, c) / 3 (0: toward finger 0).
    """

    c: float
    s: float
    p: float
    q: float

    @property
    def amplitude(self) -> float:
        return math.hypot(self.c, self.s)

    @property
    def phase(self) -> float:
        return math.atan2(self.s, self.c) / 3.0

    def to_dict(self) -> dict[str, float]:
        """JSON-able dict."""
        return {
            "c": self.c,
            "s": self.s,
            "p": self.p,
            "q": self.q,
            "amplitude": self.amplitude,
            "phase": self.phase,
        }


def cubic_term(grasp: SphereGrasp) -> CubicTerm:
    """The cubic Taylor term of U at the centre (exact third derivatives)."""
    t = third_derivatives(grasp)
    # Monomial coefficients of (1/6) T x x x: x^3, x^2 y, x y^2, y^3.
    m_xxx = t[0, 0, 0] / 6.0
    m_xxy = (t[0, 0, 1] + t[0, 1, 0] + t[1, 0, 0]) / 6.0
    m_xyy = (t[0, 1, 1] + t[1, 0, 1] + t[1, 1, 0]) / 6.0
    m_yyy = t[1, 1, 1] / 6.0
    # Solve c + p = m_xxx, -3c + p = m_xyy, 3s + q = m_xxy, -s + q = m_yyy.
    c = (m_xxx - m_xyy) / 4.0
    p = (3.0 * m_xxx + m_xyy) / 4.0
    s = (m_xxy - m_yyy) / 4.0
    q = (m_xxy + 3.0 * m_yyy) / 4.0
    return CubicTerm(c=float(c), s=float(s), p=float(p), q=float(q))
