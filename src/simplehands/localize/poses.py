"""Averaging poses modulo symmetry."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from simplehands.geometry.poses import canonical_quat
from simplehands.geometry.symmetry import SymmetryGroup


def mean_pose(poses: NDArray[np.float64], symmetry: SymmetryGroup) -> NDArray[np.float64]:
    """Mean of poses (m, 7) that belong to one pose class.

    Positions are averaged; orientations are first mapped to their canonical
    representatives (so symmetric equivalents agree), then averaged as the principal
    eigenvector of sum q q^T (Markley et al. 2007), which is sign-invariant.
    Returns NaNs for an empty set.
    """
    poses = np.asarray(poses, dtype=np.float64).reshape(-1, 7)
    if poses.shape[0] == 0:
        return np.full(7, np.nan)
    q = canonical_quat(poses[:, 3:], symmetry)
    _, vecs = np.linalg.eigh(q.T @ q)
    mean_q = vecs[:, -1]
    if mean_q[0] < 0:
        mean_q = -mean_q
    return np.concatenate([poses[:, :3].mean(axis=0), mean_q])
