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


def canonical_quats(poses: NDArray[np.float64], symmetry: SymmetryGroup) -> NDArray[np.float64]:
    """(n, 4) canonical orientations of poses (n, 7); zero rows where a pose is NaN."""
    poses = np.asarray(poses, dtype=np.float64).reshape(-1, 7)
    out = np.zeros((poses.shape[0], 4))
    ok = np.all(np.isfinite(poses), axis=1)
    if np.any(ok):
        out[ok] = canonical_quat(poses[ok, 3:], symmetry)
    return out


def mean_class_poses(
    positions: NDArray[np.float64],
    canonical: NDArray[np.float64],
    classes: NDArray[np.int64],
    neighbours: NDArray[np.intp],
    predicted: NDArray[np.int64],
) -> NDArray[np.float64]:
    """Vectorized :func:`mean_pose` of each query's neighbours in its predicted class.

    Parameters
    ----------
    positions : (m, 3) float
        Training positions.
    canonical : (m, 4) float
        Training canonical quaternions (:func:`canonical_quats`).
    classes : (m,) int
        Training pose classes.
    neighbours : (n, k) int
        Training indices of each query's nearest neighbours.
    predicted : (n,) int
        Predicted class of each query (-1: no pose, NaN row out).

    Returns
    -------
    (n, 7) float
    """
    w = (classes[neighbours] == predicted[:, None]) & (predicted[:, None] >= 0)
    wf = w.astype(np.float64)
    count = wf.sum(axis=1)
    out = np.full((neighbours.shape[0], 7), np.nan)
    has = count > 0
    if not np.any(has):
        return out
    wf, nb = wf[has], neighbours[has]
    out[has, :3] = np.einsum("nk,nkd->nd", wf, positions[nb]) / count[has, None]
    q = canonical[nb]
    scatter = np.einsum("nk,nki,nkj->nij", wf, q, q)
    _, vecs = np.linalg.eigh(scatter)
    mean_q = vecs[:, :, -1]
    mean_q *= np.where(mean_q[:, :1] < 0.0, -1.0, 1.0)
    out[has, 3:] = mean_q
    return out
