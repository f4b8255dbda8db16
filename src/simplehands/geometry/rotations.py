"""Unit quaternions (w, x, y, z), active rotations, vectorized over leading batch axes.

Every function takes arrays of shape ``(..., 4)`` (quaternions), ``(..., 3, 3)``
(rotation matrices) or ``(..., 3)`` (vectors / rotation vectors) and broadcasts over the
leading axes, so a batch gives the same result as a loop (tested). Quaternions follow
MuJoCo's scalar-first order; ``q`` and ``-q`` are the same rotation.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from simplehands.errors import ParameterError

#: Rotation angles below this (rad) are treated as zero when an axis is needed; the
#: series expansions used below are accurate to double precision there.
SMALL_ANGLE = 1e-8

FloatArray = NDArray[np.float64]

IDENTITY_QUAT: FloatArray = np.array([1.0, 0.0, 0.0, 0.0])
IDENTITY_QUAT.setflags(write=False)


def _as_quat(q: ArrayLike, name: str = "q") -> FloatArray:
    a = np.asarray(q, dtype=np.float64)
    if a.shape[-1:] != (4,):
        raise ParameterError(name, f"shape {a.shape}", "an array of shape (..., 4) (w, x, y, z)")
    return a


def quat_normalize(q: ArrayLike) -> FloatArray:
    """Unit quaternions ``(..., 4)``; raises on a zero quaternion."""
    a = _as_quat(q)
    n = np.linalg.norm(a, axis=-1, keepdims=True)
    if np.any(n == 0.0) or not np.all(np.isfinite(n)):
        raise ParameterError("q", "a zero or non-finite quaternion", "a non-zero quaternion")
    return np.asarray(a / n)


def quat_multiply(q1: ArrayLike, q2: ArrayLike) -> FloatArray:
    """Hamilton product ``q1 * q2`` (apply ``q2`` first, then ``q1``), ``(..., 4)``."""
    a = _as_quat(q1, "q1")
    b = _as_quat(q2, "q2")
    w1, x1, y1, z1 = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    w2, x2, y2, z2 = b[..., 0], b[..., 1], b[..., 2], b[..., 3]
    return np.stack(
        [
            w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2,
            w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2,
            w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2,
        ],
        axis=-1,
    )


def quat_conjugate(q: ArrayLike) -> FloatArray:
    """Conjugate (the inverse of a unit quaternion), ``(..., 4)``."""
    a = _as_quat(q)
    return np.asarray(a * np.array([1.0, -1.0, -1.0, -1.0]))


def quat_canonical_sign(q: ArrayLike) -> FloatArray:
    """The one of ``q``, ``-q`` whose first non-zero component is positive, ``(..., 4)``."""
    a = _as_quat(q)
    # Index of the first component that is clearly non-zero decides the sign.
    nz = np.abs(a) > 1e-12
    first = np.argmax(nz, axis=-1)
    lead = np.take_along_axis(a, first[..., None], axis=-1)
    return np.asarray(np.where(lead < 0.0, -a, a))


def cross(a: FloatArray, b: FloatArray) -> FloatArray:
    """``a x b`` over the last axis, ``(..., 3)``; spelled out: ``np.cross`` costs ~20 us a call."""
    return np.stack(
        [
            a[..., 1] * b[..., 2] - a[..., 2] * b[..., 1],
            a[..., 2] * b[..., 0] - a[..., 0] * b[..., 2],
            a[..., 0] * b[..., 1] - a[..., 1] * b[..., 0],
        ],
        axis=-1,
    )


def quat_rotate(q: ArrayLike, v: ArrayLike) -> FloatArray:
    """Rotate vectors ``v`` (..., 3) by unit quaternions ``q`` (..., 4)."""
    a = _as_quat(q)
    vec = np.asarray(v, dtype=np.float64)
    w = a[..., :1]
    u = a[..., 1:]
    # v' = v + 2 w (u x v) + 2 u x (u x v), the expanded form of q v q*.
    t = 2.0 * cross(u, vec)
    return np.asarray(vec + w * t + cross(u, t))


def quat_to_matrix(q: ArrayLike) -> FloatArray:
    """Rotation matrices ``(..., 3, 3)`` of unit quaternions ``(..., 4)``."""
    a = _as_quat(q)
    w, x, y, z = a[..., 0], a[..., 1], a[..., 2], a[..., 3]
    m = np.stack(
        [
            1 - 2 * (y * y + z * z),
            2 * (x * y - w * z),
            2 * (x * z + w * y),
            2 * (x * y + w * z),
            1 - 2 * (x * x + z * z),
            2 * (y * z - w * x),
            2 * (x * z - w * y),
            2 * (y * z + w * x),
            1 - 2 * (x * x + y * y),
        ],
        axis=-1,
    )
    return np.asarray(m.reshape((*a.shape[:-1], 3, 3)))


def matrix_to_quat(m: ArrayLike) -> FloatArray:
    """Unit quaternions ``(..., 4)`` with ``w >= 0`` of rotation matrices ``(..., 3, 3)``.

    Uses the numerically stable branch (Shepperd's method): the largest of
    ``w^2, x^2, y^2, z^2`` is taken from the diagonal and the rest from off-diagonals.
    """
    r = np.asarray(m, dtype=np.float64)
    if r.shape[-2:] != (3, 3):
        raise ParameterError("m", f"shape {r.shape}", "an array of shape (..., 3, 3)")
    r00, r11, r22 = r[..., 0, 0], r[..., 1, 1], r[..., 2, 2]
    tr = r00 + r11 + r22
    cand = np.stack(
        [
            np.stack(
                [
                    1 + tr,
                    r[..., 2, 1] - r[..., 1, 2],
                    r[..., 0, 2] - r[..., 2, 0],
                    r[..., 1, 0] - r[..., 0, 1],
                ],
                axis=-1,
            ),
            np.stack(
                [
                    r[..., 2, 1] - r[..., 1, 2],
                    1 + r00 - r11 - r22,
                    r[..., 0, 1] + r[..., 1, 0],
                    r[..., 0, 2] + r[..., 2, 0],
                ],
                axis=-1,
            ),
            np.stack(
                [
                    r[..., 0, 2] - r[..., 2, 0],
                    r[..., 0, 1] + r[..., 1, 0],
                    1 - r00 + r11 - r22,
                    r[..., 1, 2] + r[..., 2, 1],
                ],
                axis=-1,
            ),
            np.stack(
                [
                    r[..., 1, 0] - r[..., 0, 1],
                    r[..., 0, 2] + r[..., 2, 0],
                    r[..., 1, 2] + r[..., 2, 1],
                    1 - r00 - r11 + r22,
                ],
                axis=-1,
            ),
        ],
        axis=-2,
    )  # (..., 4, 4): row k is 4 q_k q, for k = the largest component
    diag = np.stack([tr, r00, r11, r22], axis=-1)
    k = np.argmax(diag, axis=-1)
    q = np.take_along_axis(cand, k[..., None, None], axis=-2)[..., 0, :]
    q = q / np.linalg.norm(q, axis=-1, keepdims=True)
    return np.asarray(np.where(q[..., :1] < 0.0, -q, q))


def quat_from_axis_angle(axis: ArrayLike, angle: ArrayLike) -> FloatArray:
    """Quaternions ``(..., 4)`` rotating by ``angle`` (..., rad) about ``axis`` (..., 3).

    The axis need not be unit; it is normalized (and must be non-zero).
    """
    ax = np.asarray(axis, dtype=np.float64)
    ang = np.asarray(angle, dtype=np.float64)
    n = np.linalg.norm(ax, axis=-1, keepdims=True)
    if np.any(n == 0.0):
        raise ParameterError("axis", "a zero vector", "a non-zero axis")
    half = 0.5 * ang[..., None]
    return np.asarray(np.concatenate([np.cos(half) * np.ones_like(n), np.sin(half) * ax / n], -1))


def quat_from_rotvec(rotvec: ArrayLike) -> FloatArray:
    """Quaternions ``(..., 4)`` of rotation vectors (axis times angle, rad) ``(..., 3)``."""
    rv = np.asarray(rotvec, dtype=np.float64)
    angle = np.linalg.norm(rv, axis=-1, keepdims=True)
    half = 0.5 * angle
    # sin(a/2)/a with its series near zero, so tiny rotation vectors stay accurate.
    safe = np.where(angle < SMALL_ANGLE, 1.0, angle)
    scale = np.where(angle < SMALL_ANGLE, 0.5 - angle**2 / 48.0, np.sin(half) / safe)
    return np.asarray(np.concatenate([np.cos(half), scale * rv], axis=-1))


def quat_to_rotvec(q: ArrayLike) -> FloatArray:
    """Rotation vectors ``(..., 3)`` (angle in [0, pi], rad) of unit quaternions."""
    a = _as_quat(q)
    a = np.where(a[..., :1] < 0.0, -a, a)  # the short way round
    w = np.clip(a[..., :1], -1.0, 1.0)
    s = np.linalg.norm(a[..., 1:], axis=-1, keepdims=True)
    angle = 2.0 * np.arctan2(s, w)
    safe = np.where(s < SMALL_ANGLE, 1.0, s)
    scale = np.where(s < SMALL_ANGLE, 2.0 / np.maximum(w, SMALL_ANGLE), angle / safe)
    return np.asarray(scale * a[..., 1:])


def quat_to_axis_angle(q: ArrayLike) -> tuple[FloatArray, FloatArray]:
    """Unit axes ``(..., 3)`` and angles ``(...)`` in [0, pi] (rad); +z for no rotation."""
    rv = quat_to_rotvec(q)
    angle = np.linalg.norm(rv, axis=-1)
    safe = np.where(angle < SMALL_ANGLE, 1.0, angle)[..., None]
    axis = np.where(angle[..., None] < SMALL_ANGLE, np.array([0.0, 0.0, 1.0]), rv / safe)
    return np.asarray(axis), np.asarray(angle)


def quat_angle(q: ArrayLike) -> FloatArray:
    """Rotation angle in [0, pi] (rad) of unit quaternions ``(..., 4)``."""
    a = _as_quat(q)
    s = np.linalg.norm(a[..., 1:], axis=-1)
    # atan2 keeps full precision for small and near-pi angles (acos would not).
    return np.asarray(2.0 * np.arctan2(s, np.abs(a[..., 0])))


def quat_angle_between(q1: ArrayLike, q2: ArrayLike) -> FloatArray:
    """Angle (rad, in [0, pi]) of the rotation taking ``q1`` to ``q2``, ``(...)``."""
    return quat_angle(quat_multiply(quat_conjugate(q1), q2))


def quat_between_vectors(a: ArrayLike, b: ArrayLike) -> FloatArray:
    """The smallest rotation taking direction ``a`` to direction ``b``, ``(..., 4)``.

    Both are normalized. For opposite directions the half-turn axis is the unit vector
    perpendicular to ``a`` closest to the coordinate axis ``a`` is least aligned with,
    a fixed (deterministic) choice.
    """
    u = np.asarray(a, dtype=np.float64)
    v = np.asarray(b, dtype=np.float64)
    u = u / np.linalg.norm(u, axis=-1, keepdims=True)
    v = v / np.linalg.norm(v, axis=-1, keepdims=True)
    u, v = np.broadcast_arrays(u, v)
    w = 1.0 + np.sum(u * v, axis=-1, keepdims=True)
    xyz = cross(u, v)
    # Antipodal case: any axis perpendicular to u works; pick one deterministically.
    idx = np.argmin(np.abs(u), axis=-1)
    e = np.zeros_like(u)
    np.put_along_axis(e, idx[..., None], 1.0, axis=-1)
    perp = cross(u, e)
    perp = perp / np.linalg.norm(perp, axis=-1, keepdims=True)
    anti = w < 1e-12
    q = np.where(anti, np.concatenate([np.zeros_like(w), perp], -1), np.concatenate([w, xyz], -1))
    return np.asarray(q / np.linalg.norm(q, axis=-1, keepdims=True))


def random_quat(shape: int | tuple[int, ...] = (), *, rng: np.random.Generator) -> FloatArray:
    """Uniformly (Haar) distributed random unit quaternions, ``shape + (4,)``.

    Normalized 4-D Gaussians are uniform on S^3, hence uniform over SO(3).
    """
    shp = (shape,) if isinstance(shape, int) else tuple(shape)
    q = rng.standard_normal((*shp, 4))
    n = np.linalg.norm(q, axis=-1, keepdims=True)
    # A zero draw has probability zero; guard anyway so the result is always unit.
    q = np.where(n < 1e-12, IDENTITY_QUAT, q / np.maximum(n, 1e-12))
    return np.asarray(q)
