"""Potential, force and stiffness of a convex prism lying on the palm (Sec. 2.3).

A prism is a convex polygon P extruded to height h, lying flat on the palm
(z in [0, h]); its configuration is ``(x, y, psi)``: the centroid of P relative to the
palm centre and its rotation about the palm normal. Each line finger closes in the
vertical plane through its pivot and the palm centre. The prism's section with that
plane is the rectangle ``[s_min, s_max] x [0, h]`` (inward distance, height), so the
finger, rotating from theta = 0 (up) toward the centre, first touches the rectangle's
top corner ``(s_min, h)``:

    theta_i = atan2(s_min_i, h),

``s_min_i`` the distance from pivot i to where the finger's ray enters P
(:func:`simplehands.geometry.section.ray_entry`). A finger whose plane misses P closes
onto the palm (theta = pi/2) or stops at its offset. With the paper's "three springs,
large offsets" (theta_i0 = pi/2),

    U(x, y, psi) = 1/2 k sum_i (theta_i - theta_i0)^2;

general offsets use the deflection ``max(theta_i0 - theta_i, 0)`` as in
:mod:`simplehands.stability.sphere`. Degenerate cases (``docs/derivations/prism.md``):

- a ray through a vertex: ``s_min`` is the max of the two edges' crossing distances,
  so U (decreasing in s_min) is the *min* of two smooth branches: a ridge, and the
  derivatives reported are one-sided (``smooth`` is False);
- a ray grazing P: U jumps down as the finger slips off (hit -> miss);
- P over a pivot (``s_min < 0 <= s_max``): the finger would sit inside the prism;
  the configuration is infeasible and U = +inf there.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from simplehands.errors import ParameterError, check_finite, check_positive
from simplehands.geometry.polygon import ConvexPolygon
from simplehands.geometry.section import enclosing_radius, ray_entry
from simplehands.stability.layout import FingerLayout

#: Large offsets (Sec. 2): the springs would close the fingers onto the palm.
LARGE_OFFSET = 0.5 * math.pi

#: The paper's Fig. 9 hand: three fingers, palm radius 4 (in units of the prism's
#: short side / 3).
DEFAULT_PALM_RADIUS = 4.0

#: The default hand (a frozen, hashable spec, so sharing it as a default is safe).
DEFAULT_LAYOUT = FingerLayout.equally_spaced(3, DEFAULT_PALM_RADIUS)


@dataclass(frozen=True, slots=True)
class PrismGrasp:
    """A convex prism on the palm between spring-loaded line fingers.

    Parameters
    ----------
    polygon : ConvexPolygon
        The prism's section; stored re-centred so its centroid is the body origin.
    height : float
        Prism height h, length unit of ``layout``.
    layout : FingerLayout
        Finger pivots (radius R, azimuths).
    offsets : tuple of float
        Spring offsets theta_i0, rad, one per finger (pi/2: large offsets).
    stiffness : float
        Finger spring stiffness k (torque per rad).
    face : str
        ``"up"`` or ``"down"`` (the prism turned over, i.e. the mirrored section);
        a label only, :meth:`flipped` mirrors the polygon and swaps it.
    """

    polygon: ConvexPolygon
    height: float = 1.0
    layout: FingerLayout = DEFAULT_LAYOUT
    offsets: tuple[float, ...] = (LARGE_OFFSET,) * 3
    stiffness: float = 1.0
    face: str = "up"

    def __post_init__(self) -> None:
        check_positive("height", self.height)
        check_positive("stiffness", self.stiffness)
        if self.face not in ("up", "down"):
            raise ParameterError("face", self.face, '"up" or "down"')
        if len(self.offsets) != self.layout.n_fingers:
            raise ParameterError(
                "offsets", self.offsets, f"one offset per finger ({self.layout.n_fingers})"
            )
        object.__setattr__(self, "offsets", tuple(check_finite("offsets", o) for o in self.offsets))
        poly = self.polygon.translated(-self.polygon.centroid)
        rho = enclosing_radius(poly)
        if rho >= self.layout.palm_radius:
            raise ParameterError(
                "polygon",
                np.round(self.polygon.vertices, 6).tolist(),
                f"a prism that fits between the pivots: enclosing radius {rho:.6g} must be"
                f" < the palm radius {self.layout.palm_radius:g}",
            )
        object.__setattr__(self, "polygon", poly)

    @classmethod
    def from_sides(
        cls,
        a: float,
        b: float,
        c: float,
        *,
        height: float = 1.0,
        palm_radius: float = DEFAULT_PALM_RADIUS,
        n_fingers: int = 3,
    ) -> PrismGrasp:
        """A triangular prism with sides a, b, c and large offsets."""
        layout = FingerLayout.equally_spaced(n_fingers, palm_radius)
        return cls(
            ConvexPolygon.from_side_lengths(a, b, c),
            height,
            layout,
            (LARGE_OFFSET,) * layout.n_fingers,
        )

    def to_dict(self) -> dict[str, Any]:
        """Plain-data form (JSON/TOML-able); :meth:`from_dict` inverts it."""
        return {
            "vertices": self.polygon.vertices.tolist(),
            "height": self.height,
            "palm_radius": self.layout.palm_radius,
            "angles": list(self.layout.angles),
            "offsets": list(self.offsets),
            "stiffness": self.stiffness,
            "face": self.face,
        }

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> PrismGrasp:
        """The spec from :meth:`to_dict` output."""
        layout = FingerLayout(float(d["palm_radius"]), tuple(d["angles"]))
        return cls(
            ConvexPolygon(np.asarray(d["vertices"], dtype=np.float64)),
            float(d["height"]),
            layout,
            tuple(float(o) for o in d["offsets"]),
            float(d["stiffness"]),
            str(d["face"]),
        )

    def flipped(self) -> PrismGrasp:
        """The prism turned over: the mirrored section, the other face label."""
        return replace(
            self, polygon=self.polygon.mirrored(), face="down" if self.face == "up" else "up"
        )

    @property
    def offset_array(self) -> NDArray[np.float64]:
        """(N,) float, rad: the spring offsets."""
        return np.asarray(self.offsets, dtype=np.float64)

    @property
    def ray_origins(self) -> NDArray[np.float64]:
        """(N, 2) float: the pivots, where the fingers' rays start."""
        return self.layout.pivots

    @property
    def ray_directions(self) -> NDArray[np.float64]:
        """(N, 2) float: unit directions from each pivot toward the palm centre."""
        return np.asarray(-self.layout.pivots / self.layout.palm_radius)


@dataclass(frozen=True, slots=True)
class PrismState:
    """Fingers, energy and its derivatives at configurations ``q`` (..., 3).

    Attributes
    ----------
    theta : (..., N) float, rad
        Finger angles (contact angle, or where a free finger rests).
    contact : (..., N) bool
        The finger is stopped by the prism (its spring is deflected by it).
    feasible : (...) bool
        No pivot lies under the prism.
    smooth : (...) bool
        U is twice differentiable here: feasible, and no finger meets P at a vertex.
    energy : (...) float
        U (k rad^2); +inf where infeasible.
    grad : (..., 3) float
        dU/d(x, y, psi) (one-sided where not smooth; NaN where infeasible).
    hess : (..., 3, 3) float
        d^2U/d(x, y, psi)^2, the stiffness matrix.
    """

    theta: NDArray[np.float64]
    contact: NDArray[np.bool_]
    feasible: NDArray[np.bool_]
    smooth: NDArray[np.bool_]
    energy: NDArray[np.float64]
    grad: NDArray[np.float64]
    hess: NDArray[np.float64]


def evaluate(grasp: PrismGrasp, q: ArrayLike) -> PrismState:
    """Finger angles, U, its exact gradient and Hessian at configurations ``q``.

    Parameters
    ----------
    grasp : PrismGrasp
    q : (..., 3) float
        ``(x, y, psi)``: centroid position (length) and rotation (rad).

    Returns
    -------
    PrismState
    """
    q = np.asarray(q, dtype=np.float64)
    if q.shape[-1:] != (3,):
        raise ParameterError("q", q.shape, "configurations of shape (..., 3): (x, y, psi)")
    h = grasp.height
    entry = ray_entry(grasp.polygon, q, grasp.ray_origins, grasp.ray_directions)
    # The pivot under the prism: the ray's line is inside P at s = 0.
    over_pivot = entry.hit & (entry.s < 0.0)
    feasible = ~np.any(over_pivot, axis=-1)
    s = np.where(entry.hit & ~over_pivot, entry.s, np.inf)
    theta_c = np.arctan2(s, h)  # pi/2 on a miss (s = inf): the finger reaches the palm
    theta0 = grasp.offset_array
    rest = np.minimum(theta0, LARGE_OFFSET)  # a free finger stops at its offset or the palm
    contact = entry.hit & ~over_pivot & (theta_c < rest)
    theta = np.where(contact, theta_c, rest)
    d = theta0 - theta
    energy = 0.5 * grasp.stiffness * np.sum(d * d, axis=-1)
    # Chain rule through theta = atan(s / h): theta_s = h / (h^2 + s^2),
    # theta_ss = -2 h s / (h^2 + s^2)^2; U_q = -k sum d theta_q,
    # U_qq = k sum (theta_q theta_q^T - d theta_qq).
    s0 = np.where(contact, s, 0.0)
    den = h * h + s0 * s0
    th_s = np.where(contact, h / den, 0.0)
    th_ss = np.where(contact, -2.0 * h * s0 / (den * den), 0.0)
    th_q = th_s[..., None] * entry.grad
    th_qq = (
        th_ss[..., None, None] * entry.grad[..., :, None] * entry.grad[..., None, :]
        + th_s[..., None, None] * entry.hess
    )
    k = grasp.stiffness
    grad = -k * np.einsum("...i,...ij->...j", d, th_q)
    hess = k * (
        np.einsum("...ij,...ik->...jk", th_q, th_q) - np.einsum("...i,...ijk->...jk", d, th_qq)
    )
    smooth = feasible & ~np.any(entry.at_vertex & contact, axis=-1)
    return PrismState(
        theta=theta,
        contact=contact,
        feasible=feasible,
        smooth=smooth,
        energy=np.where(feasible, energy, np.inf),
        grad=np.where(feasible[..., None], grad, np.nan),
        hess=np.where(feasible[..., None, None], hess, np.nan),
    )


def potential(grasp: PrismGrasp, q: ArrayLike) -> NDArray[np.float64]:
    """U at configurations ``q`` (..., 3): (...) float, +inf where infeasible."""
    return evaluate(grasp, q).energy


def finger_angles(grasp: PrismGrasp, q: ArrayLike) -> NDArray[np.float64]:
    """Finger angles theta_i (rad) at configurations ``q`` (..., 3): (..., N)."""
    return evaluate(grasp, q).theta


def rotate_configuration(q: ArrayLike, angle: float) -> NDArray[np.float64]:
    """Rotate whole configurations about the palm centre by ``angle`` (rad).

    ``(x, y)`` turns by ``angle`` and ``psi`` grows by it (wrapped to [-pi, pi)):
    for ``angle = 2 pi / N`` this is the hand's rotational symmetry.
    """
    q = np.asarray(q, dtype=np.float64)
    c, s = math.cos(angle), math.sin(angle)
    x, y, psi = q[..., 0], q[..., 1], q[..., 2]
    return np.stack([c * x - s * y, s * x + c * y, wrap_angle(psi + angle)], axis=-1)


def mirror_configuration(q: ArrayLike) -> NDArray[np.float64]:
    """Mirror configurations across the palm's x axis: ``(x, -y, -psi)``.

    A hand whose pivots are symmetric about the x axis maps a pose of P to the pose
    of the mirrored polygon (the flipped prism) with the same energy.
    """
    q = np.asarray(q, dtype=np.float64)
    return np.stack([q[..., 0], -q[..., 1], wrap_angle(-q[..., 2])], axis=-1)


def wrap_angle(psi: ArrayLike) -> NDArray[np.float64]:
    """Angles wrapped to [-pi, pi)."""
    return np.asarray(np.mod(np.asarray(psi, dtype=np.float64) + math.pi, 2 * math.pi) - math.pi)
