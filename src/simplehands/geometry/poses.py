"""Rigid poses as 7-vectors, and pose comparison modulo an object's symmetry.

A pose ``X_AB`` (frame B in frame A) is ``[x, y, z, qw, qx, qy, qz]``: the position of
B's origin in A (m) and B's orientation as a unit quaternion (docs/conventions.md). All
functions take ``(..., 7)`` arrays and broadcast over leading axes.

Symmetry acts in the object frame: the object at orientation ``R`` and at ``R g``
(``g`` in its :class:`~simplehands.geometry.symmetry.SymmetryGroup`) occupies the same
space, so the paper's "pose modulo symmetries" (Sec. 1) is the class ``{R g}``.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from simplehands.errors import ParameterError
from simplehands.geometry.rotations import (
    cross,
    matrix_to_quat,
    quat_angle,
    quat_between_vectors,
    quat_conjugate,
    quat_multiply,
    quat_normalize,
    quat_rotate,
    quat_to_matrix,
)
from simplehands.geometry.symmetry import SymmetryGroup

FloatArray = NDArray[np.float64]

#: Candidates for a canonical representative whose scores agree to this many decimals
#: are ties, broken by the next component: float noise of ~1e-16 must not decide.
TIE_DECIMALS = 9

IDENTITY_POSE: FloatArray = np.array([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0])
IDENTITY_POSE.setflags(write=False)


def _as_pose(x: ArrayLike, name: str = "X") -> FloatArray:
    a = np.asarray(x, dtype=np.float64)
    if a.shape[-1:] != (7,):
        raise ParameterError(
            name, f"shape {a.shape}", "an array (..., 7): [x, y, z, qw, qx, qy, qz]"
        )
    return a


def make_pose(pos: ArrayLike, quat: ArrayLike) -> FloatArray:
    """Poses ``(..., 7)`` from positions ``(..., 3)`` (m) and quaternions ``(..., 4)``."""
    p = np.asarray(pos, dtype=np.float64)
    q = quat_normalize(quat)
    if p.shape[-1:] != (3,):
        raise ParameterError("pos", f"shape {p.shape}", "an array of shape (..., 3)")
    batch = np.broadcast_shapes(p.shape[:-1], q.shape[:-1])
    p = np.broadcast_to(p, (*batch, 3))
    q = np.broadcast_to(q, (*batch, 4))
    return np.asarray(np.concatenate([p, q], axis=-1))


def pose_compose(x_ab: ArrayLike, x_bc: ArrayLike) -> FloatArray:
    """``X_AC = X_AB * X_BC``, ``(..., 7)``."""
    a = _as_pose(x_ab, "X_AB")
    b = _as_pose(x_bc, "X_BC")
    q = quat_multiply(a[..., 3:], b[..., 3:])
    p = a[..., :3] + quat_rotate(a[..., 3:], b[..., :3])
    return np.asarray(np.concatenate([p, q], axis=-1))


def pose_invert(x_ab: ArrayLike) -> FloatArray:
    """``X_BA = X_AB^-1``, ``(..., 7)``."""
    a = _as_pose(x_ab, "X_AB")
    qi = quat_conjugate(a[..., 3:])
    return np.asarray(np.concatenate([-quat_rotate(qi, a[..., :3]), qi], axis=-1))


def pose_apply(x_ab: ArrayLike, p_b: ArrayLike) -> FloatArray:
    """Points ``p_B`` (..., 3) expressed in A: ``p_A = X_AB p_B``, ``(..., 3)`` m."""
    a = _as_pose(x_ab, "X_AB")
    return np.asarray(a[..., :3] + quat_rotate(a[..., 3:], p_b))


def pose_to_matrix(x: ArrayLike) -> FloatArray:
    """Homogeneous transforms ``(..., 4, 4)`` of poses ``(..., 7)``."""
    a = _as_pose(x)
    out = np.zeros((*a.shape[:-1], 4, 4))
    out[..., :3, :3] = quat_to_matrix(a[..., 3:])
    out[..., :3, 3] = a[..., :3]
    out[..., 3, 3] = 1.0
    return out


def pose_from_matrix(t: ArrayLike) -> FloatArray:
    """Poses ``(..., 7)`` (``qw >= 0``) of homogeneous transforms ``(..., 4, 4)``."""
    m = np.asarray(t, dtype=np.float64)
    if m.shape[-2:] != (4, 4):
        raise ParameterError("T", f"shape {m.shape}", "an array of shape (..., 4, 4)")
    return np.asarray(np.concatenate([m[..., :3, 3], matrix_to_quat(m[..., :3, :3])], axis=-1))


# --- comparison modulo symmetry --------------------------------------------------------


def rotation_distance(q_a: ArrayLike, q_b: ArrayLike, symmetry: SymmetryGroup) -> FloatArray:
    """The smallest rotation angle (rad, ``(...)``) between the classes of ``q_a``, ``q_b``.

    ``min over g in G of angle(R_a^T R_b g)``, in closed form:

    - finite G: the minimum over its elements;
    - SO(2) about e: every ``R_b rot(e, phi)`` maps e to ``R_b e``, and the smallest
      rotation taking ``R_a e`` to ``R_b e`` turns by the angle between them, so the
      distance is ``angle(R_a e, R_b e)``; with the flip also ``R_b e -> -R_b e``, so
      ``min(a, pi - a)`` (docs/derivations/objects.md);
    - SO(3): zero.
    """
    qa = quat_normalize(q_a)
    qb = quat_normalize(q_b)
    if symmetry.continuous == "so3":
        return np.zeros(np.broadcast_shapes(qa.shape, qb.shape)[:-1])
    if symmetry.continuous == "so2":
        assert symmetry.axis is not None
        e = np.asarray(symmetry.axis)
        ea, eb = quat_rotate(qa, e), quat_rotate(qb, e)
        c = np.sum(ea * eb, axis=-1)
        if symmetry.has_flip:
            c = np.abs(c)
        # arccos loses precision near 1; atan2 of |cross| and dot keeps it.
        s = np.linalg.norm(cross(ea, eb), axis=-1)
        return np.asarray(np.arctan2(s, c))
    rel = quat_multiply(quat_conjugate(qa), qb)  # R_a^T R_b
    cand = quat_multiply(rel[..., None, :], symmetry.quats)  # (..., k, 4)
    return np.asarray(np.min(quat_angle(cand), axis=-1))


def pose_error(
    x_a: ArrayLike, x_b: ArrayLike, symmetry: SymmetryGroup | None = None
) -> tuple[FloatArray, FloatArray]:
    """Distance (m) and angle (rad) between poses, modulo the object's symmetry.

    Parameters
    ----------
    x_a, x_b : (..., 7) float
        Poses of the same object (e.g. ``X_HO`` estimated and true).
    symmetry : SymmetryGroup, optional
        The object's group (identity if omitted). Symmetries fix the object origin, so
        the distance is the plain distance between origins.

    Returns
    -------
    distance : (...) float, m
    angle : (...) float, rad, in [0, pi]
    """
    a = _as_pose(x_a, "X_a")
    b = _as_pose(x_b, "X_b")
    group = SymmetryGroup.trivial() if symmetry is None else symmetry
    dist = np.linalg.norm(a[..., :3] - b[..., :3], axis=-1)
    return np.asarray(dist), rotation_distance(a[..., 3:], b[..., 3:], group)


def _first_max(scores: FloatArray, keys: list[FloatArray]) -> NDArray[np.intp]:
    """Index along the last axis of the lexicographic maximum of (scores, *keys), rounded."""
    mask = np.ones(scores.shape, dtype=bool)
    for k in [scores, *keys]:
        r = np.where(mask, np.round(k, TIE_DECIMALS), -np.inf)
        mask &= r == np.max(r, axis=-1, keepdims=True)
    return np.asarray(np.argmax(mask, axis=-1))


def _sign_fix(q: FloatArray) -> FloatArray:
    """``q`` or ``-q``, whichever has its first non-negligible component positive."""
    nz = np.abs(np.round(q, TIE_DECIMALS)) > 0.0
    first = np.argmax(nz, axis=-1)
    lead = np.take_along_axis(q, first[..., None], axis=-1)
    return np.asarray(np.where(lead < 0.0, -q, q))


def canonical_quat(q: ArrayLike, symmetry: SymmetryGroup) -> FloatArray:
    """A canonical representative ``(..., 4)`` of each orientation's symmetry class.

    Equivalent orientations (``q`` and ``q g``) map to the same quaternion (up to ties
    of measure zero, broken deterministically), so poses can be clustered or hashed:

    - finite G: the element of ``{q g}`` closest to the identity (largest ``|w|``),
      ties broken by the largest x, then y, then z; sign with ``w >= 0``;
    - SO(2) about e: the class is fixed by ``d = R e`` (or ``+-d`` with the flip; the
      one closest to e is taken); the representative is the smallest rotation taking
      e to d;
    - SO(3): the identity.
    """
    qq = quat_normalize(q)
    if symmetry.continuous == "so3":
        return np.broadcast_to(np.array([1.0, 0.0, 0.0, 0.0]), qq.shape).copy()
    if symmetry.continuous == "so2":
        assert symmetry.axis is not None
        e = np.asarray(symmetry.axis)
        d = quat_rotate(qq, e)
        if symmetry.has_flip:
            cands = np.stack([d, -d], axis=-2)  # (..., 2, 3)
            idx = _first_max(cands @ e, [cands[..., 0], cands[..., 1], cands[..., 2]])
            d = np.take_along_axis(cands, idx[..., None, None], axis=-2)[..., 0, :]
        return _sign_fix(quat_between_vectors(np.broadcast_to(e, d.shape), d))
    cand = _sign_fix(quat_multiply(qq[..., None, :], symmetry.quats))  # (..., k, 4)
    idx = _first_max(np.abs(cand[..., 0]), [cand[..., 1], cand[..., 2], cand[..., 3]])
    return _sign_fix(np.take_along_axis(cand, idx[..., None, None], axis=-2)[..., 0, :])


def canonical_pose(x: ArrayLike, symmetry: SymmetryGroup) -> FloatArray:
    """Poses ``(..., 7)`` with the orientation replaced by :func:`canonical_quat`."""
    a = _as_pose(x)
    return np.asarray(np.concatenate([a[..., :3], canonical_quat(a[..., 3:], symmetry)], -1))
