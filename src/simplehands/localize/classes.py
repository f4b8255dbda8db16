"""Pose classes, found rather than hand-labelled (Sec. 3.3, Fig. 11b).

The final poses of single-object grasps in a table cluster around the few stable
poses of the object in the hand. Poses are compared modulo the object's symmetry:
each orientation is first mapped to a canonical representative of its symmetry class
(:func:`simplehands.geometry.poses.canonical_quat`), then embedded as

    f = [p / position_tol, vec(R_canonical) / (sqrt(2) * angle_tol)],

in which one unit is one tolerance (||R_1 - R_2||_F = 2 sqrt(2) sin(theta / 2) ~
sqrt(2) theta for small angles). DBSCAN (scikit-learn) groups dense regions and marks
stragglers (unsettled grasps) as noise, class -1. Classes are numbered by size,
largest first, so the labelling is deterministic.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from simplehands.geometry.poses import canonical_quat, pose_error
from simplehands.geometry.rotations import quat_to_matrix
from simplehands.geometry.symmetry import SymmetryGroup

#: Most poses DBSCAN clusters directly (see :func:`find_pose_classes`).
MAX_CLUSTER = 5000


@dataclass(frozen=True, slots=True)
class PoseClasses:
    """Pose classes of a set of final poses.

    Attributes
    ----------
    labels : (n,) int
        Class of every pose, -1 for noise.
    representatives : (K, 7) float
        For each class, the member pose closest to the class mean (hand frame, m).
    sizes : (K,) int
        Members per class.
    """

    labels: NDArray[np.int64]
    representatives: NDArray[np.float64]
    sizes: NDArray[np.int64]

    @property
    def n_classes(self) -> int:
        """Number of classes K (noise excluded)."""
        return int(self.sizes.shape[0])


def pose_features(
    poses: NDArray[np.float64],
    symmetry: SymmetryGroup,
    *,
    position_tol: float,
    angle_tol: float,
) -> NDArray[np.float64]:
    """Embed poses (n, 7) modulo symmetry so that one unit is one tolerance."""
    poses = np.asarray(poses, dtype=np.float64).reshape(-1, 7)
    q = canonical_quat(poses[:, 3:], symmetry)
    rot = quat_to_matrix(q).reshape(-1, 9)
    return np.concatenate([poses[:, :3] / position_tol, rot / (np.sqrt(2.0) * angle_tol)], axis=1)


def _merge_split_classes(
    raw: NDArray[np.int64],
    poses: NDArray[np.float64],
    feats: NDArray[np.float64],
    symmetry: SymmetryGroup,
    position_tol: float,
    angle_tol: float,
) -> NDArray[np.int64]:
    """Join clusters that one pose class was split into by the canonical chart.

    A canonical representative jumps where two symmetric images are equally close to
    the identity, so a class lying across that seam is embedded as two clusters. Two
    clusters are joined when some members of each are within the tolerances under the
    true distance modulo symmetry (checked on each cluster's nearest members).
    """
    found = [int(c) for c in np.unique(raw) if c >= 0]
    parent = {c: c for c in found}

    def root(c: int) -> int:
        while parent[c] != c:
            c = parent[c]
        return c

    sample = {c: np.nonzero(raw == c)[0][:200] for c in found}
    for i, a in enumerate(found):
        for b in found[i + 1 :]:
            pa, pb = poses[sample[a]], poses[sample[b]]
            dist, ang = pose_error(pa[:, None, :], pb[None, :, :], symmetry)
            if np.any((dist <= position_tol) & (ang <= angle_tol)):
                parent[root(b)] = root(a)
    out = raw.copy()
    for c in found:
        out[raw == c] = root(c)
    return out


def find_pose_classes(
    poses: NDArray[np.float64],
    symmetry: SymmetryGroup,
    *,
    position_tol: float = 0.003,
    angle_tol: float = np.deg2rad(10.0),
    min_size: int = 5,
    max_cluster: int = MAX_CLUSTER,
) -> PoseClasses:
    """Cluster final poses modulo symmetry.

    DBSCAN's memory grows with the neighbours of each point, which in the dense
    clusters of a large table would be thousands each; beyond ``max_cluster`` poses,
    an evenly spaced subset (deterministic) is clustered and every other pose joins the
    class of its nearest clustered pose if that lies within DBSCAN's radius (else -1).

    Parameters
    ----------
    poses : (n, 7) float
        Final poses [x, y, z, qw, qx, qy, qz] in the hand frame.
    symmetry : SymmetryGroup
        The object's symmetry group.
    position_tol : float
        Poses closer than this (m) ...
    angle_tol : float
        ... and this (rad) are neighbours (DBSCAN's radius is one such unit).
    min_size : int
        Neighbours a core pose needs; smaller groups are noise.

    Returns
    -------
    PoseClasses
    """
    from sklearn.cluster import DBSCAN

    poses = np.asarray(poses, dtype=np.float64).reshape(-1, 7)
    if poses.shape[0] == 0:
        return PoseClasses(np.zeros(0, np.int64), np.zeros((0, 7)), np.zeros(0, np.int64))
    feats = pose_features(poses, symmetry, position_tol=position_tol, angle_tol=angle_tol)
    n = poses.shape[0]
    core = np.unique(np.linspace(0, n - 1, min(n, max_cluster)).astype(np.int64))
    raw_core = DBSCAN(eps=1.0, min_samples=min_size).fit(feats[core]).labels_
    raw_core = _merge_split_classes(
        raw_core, poses[core], feats[core], symmetry, position_tol, angle_tol
    )
    if core.size == n:
        raw = raw_core
    else:
        from scipy.spatial import cKDTree

        dist, idx = cKDTree(feats[core]).query(feats, k=1)
        raw = np.where(dist <= 1.0, raw_core[idx], -1)
        raw[core] = raw_core
    found = [c for c in np.unique(raw) if c >= 0]
    # Largest first; ties broken by the smallest member index, so labels are stable.
    order = sorted(found, key=lambda c: (-int(np.sum(raw == c)), int(np.argmax(raw == c))))
    labels = np.full(poses.shape[0], -1, dtype=np.int64)
    reps = np.zeros((len(order), 7))
    sizes = np.zeros(len(order), dtype=np.int64)
    for new, old in enumerate(order):
        members = np.nonzero(raw == old)[0]
        labels[members] = new
        sizes[new] = members.size
        centre = feats[members].mean(axis=0)
        reps[new] = poses[members[np.argmin(np.linalg.norm(feats[members] - centre, axis=1))]]
    return PoseClasses(labels, reps, sizes)
