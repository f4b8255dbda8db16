"""Proper symmetry groups of objects: which orientations look the same.

The paper estimates pose "modulo up to symmetries" (Sec. 1) and notes that symmetric
objects have submanifolds of stable poses with equal encoder values (Sec. 2). A
:class:`SymmetryGroup` G is the set of rotations g (object frame) with R ~ R g: an object
at orientation R and at R g occupies the same space. It is one of

- a finite group of proper rotations (box D2, cube O, regular prism D_n, identity C1),
- SO(2) about an object axis e, optionally with a half-turn "flip" mapping e to -e
  (a cylinder or capsule: SO(2) x Z2, i.e. O(2) realised by proper rotations),
- all of SO(3) (a sphere).

Elements are stored as unit quaternions (w, x, y, z) with a canonical sign.
"""

from __future__ import annotations

import functools
import itertools
import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from simplehands.errors import ParameterError
from simplehands.geometry.rotations import (
    quat_angle_between,
    quat_canonical_sign,
    quat_from_axis_angle,
    quat_multiply,
    quat_normalize,
    quat_rotate,
    quat_to_matrix,
)

FloatArray = NDArray[np.float64]

#: Two group elements closer than this (rad) are the same element; group tables
#: built from float vertices agree to ~1e-12, so this only absorbs rounding.
ELEMENT_ATOL = 1e-6

#: Relative tolerance when matching polygon vertices under a candidate symmetry
#: (vertices typed to ~9 significant digits still match; distinct shapes do not).
VERTEX_RTOL = 1e-7

CONTINUOUS_KINDS = ("none", "so2", "so3")


@dataclass(frozen=True, slots=True)
class SymmetryGroup:
    """A group of proper rotations (object frame) leaving an object invariant.

    Parameters
    ----------
    quats : (k, 4) float
        The finite part, unit quaternions (w, x, y, z); must contain the identity and be
        closed under multiplication. For ``continuous == "so2"`` it is the identity,
        optionally with one half-turn flipping ``axis`` (the group is then
        ``{q_i * rot(axis, phi)}``). Ignored (identity) for ``"so3"``.
    continuous : str
        ``"none"``, ``"so2"`` (rotations about ``axis``) or ``"so3"``.
    axis : (3,) float, optional
        The unit symmetry axis (object frame) for ``"so2"``.
    label : str
        A human name (``"D2"``, ``"O"``, ``"SO(2)xZ2"``); informational only.
    """

    quats: FloatArray = field(default_factory=lambda: np.array([[1.0, 0.0, 0.0, 0.0]]))
    continuous: str = "none"
    axis: tuple[float, float, float] | None = None
    label: str = ""

    def __post_init__(self) -> None:
        if self.continuous not in CONTINUOUS_KINDS:
            raise ParameterError("continuous", self.continuous, f"one of {CONTINUOUS_KINDS}")
        q = np.array(self.quats, dtype=np.float64)
        if q.ndim != 2 or q.shape[1] != 4 or q.shape[0] < 1:
            raise ParameterError("quats", f"shape {q.shape}", "a (k, 4) array, k >= 1")
        q = quat_canonical_sign(quat_normalize(q))
        if not np.any(quat_angle_between(q, np.array([1.0, 0, 0, 0])) < ELEMENT_ATOL):
            raise ParameterError("quats", q.tolist(), "a set containing the identity")
        axis: tuple[float, float, float] | None = None
        if self.continuous == "so3":
            q = np.array([[1.0, 0.0, 0.0, 0.0]])
        elif self.continuous == "so2":
            if self.axis is None:
                raise ParameterError("axis", None, "a non-zero 3-vector for an SO(2) symmetry")
            a = np.asarray(self.axis, dtype=np.float64)
            if a.shape != (3,) or not np.all(np.isfinite(a)) or np.linalg.norm(a) == 0:
                raise ParameterError("axis", self.axis, "a non-zero finite 3-vector")
            a = a / np.linalg.norm(a)
            axis = (float(a[0]), float(a[1]), float(a[2]))
            # Each finite element must map the axis to +-axis, and modulo rot(axis, .)
            # only "keeps" or "flips" remain: at most two classes.
            img = quat_rotate(q, a) @ a
            if not np.all(np.abs(np.abs(img) - 1.0) < ELEMENT_ATOL):
                raise ParameterError("quats", q.tolist(), "rotations mapping axis to +-axis")
            flips = q[img < 0]
            q = np.array([[1.0, 0.0, 0.0, 0.0]] + ([flips[0].tolist()] if len(flips) else []))
        elif self.axis is not None:
            raise ParameterError("axis", self.axis, "None unless continuous == 'so2'")
        if self.continuous == "none":
            _check_closed(q)
        q.setflags(write=False)
        object.__setattr__(self, "quats", q)
        object.__setattr__(self, "axis", axis)

    # --- constructors -------------------------------------------------------------------
    @classmethod
    def trivial(cls) -> SymmetryGroup:
        """The identity only (C1): an asymmetric object."""
        return _trivial()

    @classmethod
    def so3(cls) -> SymmetryGroup:
        """All rotations (a sphere)."""
        return _so3()

    @classmethod
    def so2(cls, axis: ArrayLike = (0.0, 0.0, 1.0), *, flip: bool) -> SymmetryGroup:
        """Rotations about ``axis``; with ``flip``, also the half-turns turning it over."""
        a = np.asarray(axis, dtype=np.float64)
        if a.shape != (3,):
            raise ParameterError("axis", axis, "a non-zero 3-vector")
        return _so2(float(a[0]), float(a[1]), float(a[2]), bool(flip))

    @classmethod
    def _build_so2(cls, a: FloatArray, flip: bool) -> SymmetryGroup:
        quats = [[1.0, 0.0, 0.0, 0.0]]
        if flip:
            quats.append(quat_from_axis_angle(_perpendicular(a), math.pi).tolist())
        return cls(
            np.array(quats),
            continuous="so2",
            axis=(float(a[0]), float(a[1]), float(a[2])),
            label="SO(2)xZ2" if flip else "SO(2)",
        )

    @classmethod
    def from_matrices(cls, matrices: ArrayLike, label: str = "") -> SymmetryGroup:
        """A finite group from rotation matrices ``(k, 3, 3)``."""
        from simplehands.geometry.rotations import matrix_to_quat

        return cls(matrix_to_quat(matrices), label=label)

    # --- queries ------------------------------------------------------------------------
    @property
    def order(self) -> float:
        """Number of elements (``math.inf`` for continuous groups)."""
        return math.inf if self.continuous != "none" else float(self.quats.shape[0])

    @property
    def has_flip(self) -> bool:
        """True for an SO(2) symmetry that also turns its axis over."""
        return self.continuous == "so2" and self.quats.shape[0] == 2

    @property
    def is_trivial(self) -> bool:
        """True if the only symmetry is the identity."""
        return self.continuous == "none" and self.quats.shape[0] == 1

    @property
    def matrices(self) -> FloatArray:
        """(k, 3, 3) float: the finite part as rotation matrices."""
        return quat_to_matrix(self.quats)

    def sample(self, n_continuous: int = 360) -> FloatArray:
        """Group elements ``(m, 4)``: all finite ones, or a grid over the continuous part.

        For ``"so2"`` the grid is ``n_continuous`` equally spaced angles about the axis
        for each finite element; for ``"so3"`` it is a fixed Fibonacci-like set. Used by
        brute-force checks, never by the closed forms in :mod:`poses`.
        """
        if self.continuous == "none":
            return np.array(self.quats)
        if self.continuous == "so2":
            assert self.axis is not None
            phi = np.linspace(0.0, 2 * math.pi, n_continuous, endpoint=False)
            spin = quat_from_axis_angle(np.broadcast_to(self.axis, (phi.size, 3)), phi)
            return np.asarray(
                quat_multiply(self.quats[:, None, :], spin[None, :, :]).reshape(-1, 4)
            )
        # Deterministic near-uniform set on S^3: a super-Fibonacci-style spiral.
        i = np.arange(n_continuous) + 0.5
        s = i / n_continuous
        phi_, psi_ = 2 * math.pi * i / math.sqrt(2), 2 * math.pi * i / 1.533751168755204288
        r, big_r = np.sqrt(s), np.sqrt(1 - s)
        return np.stack(
            [r * np.sin(phi_), r * np.cos(phi_), big_r * np.sin(psi_), big_r * np.cos(psi_)], -1
        )

    def contains(self, q: ArrayLike, atol: float = ELEMENT_ATOL) -> NDArray[np.bool_]:
        """Whether rotations ``q`` (..., 4) belong to the group, ``(...)`` bool."""
        qq = quat_normalize(q)
        if self.continuous == "so3":
            return np.ones(qq.shape[:-1], dtype=bool)
        if self.continuous == "so2":
            assert self.axis is not None
            e = np.asarray(self.axis)
            img = quat_rotate(qq, e) @ e
            if self.has_flip:
                return np.asarray(np.abs(img) > math.cos(atol))
            return np.asarray(img > math.cos(atol))
        d = quat_angle_between(qq[..., None, :], self.quats)
        return np.asarray(np.min(d, axis=-1) < atol)

    def to_dict(self) -> dict[str, Any]:
        """A JSON-ready dict."""
        return {
            "quats": self.quats.tolist(),
            "continuous": self.continuous,
            "axis": None if self.axis is None else list(self.axis),
            "label": self.label,
        }

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> SymmetryGroup:
        """Inverse of :meth:`to_dict`."""
        axis = d.get("axis")
        return cls(
            np.asarray(d["quats"], dtype=np.float64),
            continuous=d.get("continuous", "none"),
            axis=None if axis is None else (float(axis[0]), float(axis[1]), float(axis[2])),
            label=d.get("label", ""),
        )

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, SymmetryGroup):
            return NotImplemented
        if self.continuous != other.continuous or self.quats.shape != other.quats.shape:
            return False
        if self.continuous == "so2":
            assert self.axis is not None and other.axis is not None
            e1, e2 = np.asarray(self.axis), np.asarray(other.axis)
            return bool(abs(abs(e1 @ e2) - 1.0) < ELEMENT_ATOL) and self.has_flip == other.has_flip
        return bool(np.all(other.contains(self.quats)))

    def __hash__(self) -> int:
        return hash((self.continuous, self.quats.shape[0]))


# Groups are immutable (frozen, read-only arrays), so the common ones are built once.
@functools.cache
def _trivial() -> SymmetryGroup:
    return SymmetryGroup(label="C1")


@functools.cache
def _so3() -> SymmetryGroup:
    return SymmetryGroup(continuous="so3", label="SO(3)")


@functools.lru_cache(maxsize=64)
def _so2(x: float, y: float, z: float, flip: bool) -> SymmetryGroup:
    return SymmetryGroup._build_so2(np.array([x, y, z]), flip)


def _perpendicular(a: FloatArray) -> FloatArray:
    """A unit vector perpendicular to ``a``, chosen deterministically."""
    a = a / np.linalg.norm(a)
    e = np.zeros(3)
    e[int(np.argmin(np.abs(a)))] = 1.0
    p = np.cross(a, e)
    return np.asarray(p / np.linalg.norm(p))


def _check_closed(q: FloatArray) -> None:
    prod = quat_multiply(q[:, None, :], q[None, :, :]).reshape(-1, 4)
    d = quat_angle_between(prod[:, None, :], q[None, :, :])
    if np.any(np.min(d, axis=1) > ELEMENT_ATOL):
        raise ParameterError("quats", q.tolist(), "a set closed under multiplication (a group)")
    # Duplicates would double-count elements in averages and orders.
    self_d = quat_angle_between(q[:, None, :], q[None, :, :]) + np.eye(q.shape[0]) * 10
    if np.any(self_d < ELEMENT_ATOL):
        raise ParameterError("quats", q.tolist(), "distinct rotations")


# --- the groups of the primitives ------------------------------------------------------


def _signed_permutations() -> FloatArray:
    """The 24 proper signed permutation matrices (the rotation group of a cube)."""
    mats = []
    for perm in itertools.permutations(range(3)):
        for signs in itertools.product((1.0, -1.0), repeat=3):
            m = np.zeros((3, 3))
            for row, col in enumerate(perm):
                m[row, col] = signs[row]
            if np.linalg.det(m) > 0:
                mats.append(m)
    return np.array(mats)


def box_symmetry(size: ArrayLike) -> SymmetryGroup:
    """The proper symmetry group of a box with edge lengths ``size`` (3,), m.

    A rotation maps the box onto itself iff it permutes the coordinate axes (with signs)
    and each axis goes to one of equal length: D2 (4) for distinct edges, D4 (8) for a
    square section, O (24) for a cube. Cached: groups are immutable, and objects ask
    for theirs on every pose comparison.
    """
    s = np.asarray(size, dtype=np.float64)
    if s.shape != (3,):
        raise ParameterError("size", size, "three edge lengths")
    return _box_symmetry(float(s[0]), float(s[1]), float(s[2]))


@functools.lru_cache(maxsize=256)
def _box_symmetry(lx: float, ly: float, lz: float) -> SymmetryGroup:
    s = np.array([lx, ly, lz])
    mats = _signed_permutations()
    # m maps axis j to axis i where m[i, j] != 0: edge j must equal edge i.
    keep = [m for m in mats if np.allclose(np.abs(m) @ s, s, rtol=VERTEX_RTOL, atol=0.0)]
    n = len(keep)
    return SymmetryGroup.from_matrices(np.array(keep), label={4: "D2", 8: "D4", 24: "O"}[n])


def prism_symmetry(polygon_vertices: ArrayLike, height: float | None = None) -> SymmetryGroup:
    """The proper symmetry group of a right prism (see :func:`_prism_symmetry`); cached."""
    v = np.ascontiguousarray(polygon_vertices, dtype=np.float64)
    if v.ndim != 2 or v.shape[1] != 2:
        raise ParameterError("polygon_vertices", f"shape {v.shape}", "an (n, 2) array")
    h = None if height is None else float(height)
    return _prism_symmetry_cached(v.tobytes(), v.shape[0], h)


@functools.lru_cache(maxsize=256)
def _prism_symmetry_cached(data: bytes, n: int, height: float | None) -> SymmetryGroup:
    return _prism_symmetry(np.frombuffer(data, dtype=np.float64).reshape(n, 2), height)


def _prism_symmetry(v: FloatArray, height: float | None) -> SymmetryGroup:
    """The proper symmetry group of a right prism over a polygon centred at the origin.

    The prism spans ``z in [-h/2, h/2]``. A symmetry maps caps to caps unless a cap is
    congruent to a side face, which needs a rectangular section with ``h`` equal to one
    of its edges: that prism is a box with two equal edges, handled by
    :func:`box_symmetry` (given ``height``). Otherwise a proper rotation maps the prism
    onto itself iff it is either a rotation about z that maps the polygon onto itself
    (C_n for a regular n-gon), or a half-turn about an in-plane axis through the origin
    along a mirror line of the polygon (it mirrors the section and swaps the two caps).
    Found by trying every vertex as the image of vertex 0 (any symmetry maps vertices to
    vertices). A scalene triangle gives the identity only.

    Parameters
    ----------
    v : (n, 2) float, m
        The section, its area centroid at the origin.
    height : float, optional
        The prism's height (m); needed only to recognise a prism that is a box with
        a square face.
    """
    if height is not None and v.shape[0] == 4:
        edges = np.roll(v, -1, axis=0) - v
        lengths = np.linalg.norm(edges, axis=1)
        right = (
            np.abs(np.sum(edges * np.roll(edges, -1, axis=0), axis=1)) < VERTEX_RTOL * lengths**2
        )
        if np.all(right):
            # A box with edges (a, b, h) along the rectangle's own axes (edge 0 at angle
            # beta): conjugate the box group by the rotation rz(beta).
            beta = math.atan2(edges[0, 1], edges[0, 0])
            box = box_symmetry((lengths[0], lengths[1], height))
            rz = quat_from_axis_angle(np.array([0.0, 0.0, 1.0]), beta)
            rz_inv = rz * np.array([1.0, -1.0, -1.0, -1.0])
            turned = quat_multiply(quat_multiply(rz, box.quats), rz_inv)
            return SymmetryGroup(turned, label=box.label)
    scale = float(np.max(np.linalg.norm(v, axis=1)))
    tol = VERTEX_RTOL * scale
    ang = np.arctan2(v[:, 1], v[:, 0])

    def same_set(w: FloatArray) -> bool:
        d = np.linalg.norm(w[:, None, :] - v[None, :, :], axis=-1)
        return bool(np.all(np.min(d, axis=1) < tol))

    quats: list[FloatArray] = []
    for j in range(v.shape[0]):
        if abs(np.linalg.norm(v[j]) - np.linalg.norm(v[0])) > tol:
            continue
        # Rotation by psi about z taking v0 to vj.
        psi = ang[j] - ang[0]
        c, s = math.cos(psi), math.sin(psi)
        if same_set(v @ np.array([[c, s], [-s, c]])):
            quats.append(quat_from_axis_angle(np.array([0.0, 0.0, 1.0]), psi))
        # Mirror across the line at angle beta = bisector of v0 and vj.
        beta = 0.5 * (ang[0] + ang[j])
        c2, s2 = math.cos(2 * beta), math.sin(2 * beta)
        if same_set(v @ np.array([[c2, s2], [s2, -c2]])):
            quats.append(np.array([0.0, math.cos(beta), math.sin(beta), 0.0]))
    q = quat_canonical_sign(np.array(quats))
    # Remove duplicates (a vertex on a mirror line is found twice).
    uniq: list[FloatArray] = []
    for qi in q:
        if not any(quat_angle_between(qi, u) < ELEMENT_ATOL for u in uniq):
            uniq.append(qi)
    n_rot = sum(1 for u in uniq if abs(u[0]) > ELEMENT_ATOL or abs(u[3]) > ELEMENT_ATOL)
    label = "C1" if len(uniq) == 1 else (f"D{n_rot}" if len(uniq) == 2 * n_rot else f"C{n_rot}")
    return SymmetryGroup(np.array(uniq), label=label)
