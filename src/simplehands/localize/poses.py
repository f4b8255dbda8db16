"""Averaging poses modulo symmetry."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from simplehands.geometry.poses import canonical_quat, pose_error
from simplehands.geometry.symmetry import SymmetryGroup

#: Power iterations before the certificate is checked. Neighbours of one pose class
#: lie within a few degrees, so the scatter's second eigenvalue is ~1e-3 of the first
#: and every iteration shrinks the error of the start vector by that factor.
POWER_ITERATIONS = 3
#: Certified bound on sin(angle) between the returned vector and the true principal
#: eigenvector; rows that cannot be certified this tightly go to ``numpy.linalg.eigh``.
#: 1e-12 is ~1e4 float64 epsilons: far below any pose tolerance, and attainable in a
#: few iterations.
EIGEN_TOL = 1e-12
#: Fewer rows than this go straight to eigh: its per-matrix cost is then smaller than
#: the power iteration's fixed per-call overhead (measured crossover ~32 rows).
EIGH_BELOW = 32


def within_tolerance(
    estimate: NDArray[np.float64],
    true: NDArray[np.float64],
    symmetry: SymmetryGroup,
    position_tol: float,
    angle_tol: float,
) -> NDArray[np.bool_]:
    """Whether each estimated pose (n, 7) is within the class tolerances of the true one.

    Distance <= ``position_tol`` (m) and angle <= ``angle_tol`` (rad), modulo the
    symmetry; rows with a NaN on either side are not. This is what evaluation, the
    localizer's calibration and the bin-picking score count as a right pose.
    """
    est = np.asarray(estimate, dtype=np.float64).reshape(-1, 7)
    tru = np.asarray(true, dtype=np.float64).reshape(-1, 7)
    out = np.zeros(est.shape[0], dtype=bool)
    fine = np.all(np.isfinite(est), axis=1) & np.all(np.isfinite(tru), axis=1)
    if np.any(fine):
        dist, ang = pose_error(est[fine], tru[fine], symmetry)
        out[fine] = (dist <= position_tol) & (ang <= angle_tol)
    return out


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


def principal_eigenvectors(
    scatter: NDArray[np.float64], start: NDArray[np.float64]
) -> NDArray[np.float64]:
    """Unit principal eigenvectors (n, 4) of symmetric PSD matrices (n, 4, 4).

    Power iteration from ``start`` (n, 4), each result *certified*: with the Rayleigh
    quotient rho = v.S v and residual r = |S v - rho v|, the eigenvalue nearest rho is
    within r of it (rho <= lambda_1), and every other eigenvalue is at most
    trace(S) - rho (eigenvalues are >= 0 and sum to the trace). So when
    gap = 2 rho - trace(S) > 0, sin(v, v_1) <= r / gap. Rows whose bound exceeds
    :data:`EIGEN_TOL` (a spread class, or a poor start) fall back to
    ``numpy.linalg.eigh``, as do batches under :data:`EIGH_BELOW` rows. The sign of
    the result is arbitrary, as eigh's.
    See docs/derivations/localize-perf.md.
    """
    if scatter.shape[0] < EIGH_BELOW:
        return np.asarray(np.linalg.eigh(scatter)[1][:, :, -1])
    # A zero start (or S v = 0) gives NaN here, which the certificate rejects.
    with np.errstate(invalid="ignore", divide="ignore"):
        v = start / np.linalg.norm(start, axis=1, keepdims=True)
        for _ in range(POWER_ITERATIONS):
            v = np.matmul(scatter, v[:, :, None])[:, :, 0]
            v /= np.linalg.norm(v, axis=1, keepdims=True)
        sv = np.matmul(scatter, v[:, :, None])[:, :, 0]
        rho = np.einsum("ni,ni->n", v, sv)
        residual = np.linalg.norm(sv - rho[:, None] * v, axis=1)
        gap = 2.0 * rho - np.trace(scatter, axis1=1, axis2=2)
        # Comparisons with NaN are False: not certified.
        certified = residual < EIGEN_TOL * np.where(gap > 0.0, gap, 0.0)
    if not np.all(certified):
        bad = ~certified
        v[bad] = np.linalg.eigh(scatter[bad])[1][:, :, -1]
    return np.asarray(v)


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
    out = np.full((neighbours.shape[0], 7), np.nan)
    # Only rows with a class and at least one neighbour in it have a mean (the
    # others stay NaN): gather and average just those.
    w = (classes[neighbours] == predicted[:, None]) & (predicted[:, None] >= 0)
    count = np.count_nonzero(w, axis=1)
    has = count > 0
    if not np.any(has):
        return out
    wf, nb = w[has].astype(np.float64), neighbours[has]
    n_in = count[has].astype(np.float64)
    # Batched (1, k) @ (k, d) products: BLAS-backed, faster than the einsum forms.
    # np.take gathers rows several times faster than fancy indexing here.
    pos = np.take(positions, nb, axis=0)  # (h, k, 3)
    out[has, :3] = np.matmul(wf[:, None, :], pos)[:, 0, :] / n_in[:, None]
    q = np.take(canonical, nb, axis=0)  # (h, k, 4)
    qw = q * wf[:, :, None]
    scatter = np.matmul(qw.transpose(0, 2, 1), q)  # sum_k w q q^T, (h, 4, 4)
    # Start from the mean of the members sign-aligned to the first member: for a tight
    # class it is already within O(spread^2) of the principal eigenvector.
    first = np.take_along_axis(q, np.argmax(w[has], axis=1)[:, None, None], axis=1)[:, 0, :]
    sign = np.where(np.einsum("nki,ni->nk", q, first) < 0.0, -1.0, 1.0)
    start = np.einsum("nk,nki->ni", wf * sign, q)
    mean_q = principal_eigenvectors(scatter, start)
    mean_q *= np.where(mean_q[:, :1] < 0.0, -1.0, 1.0)
    out[has, 3:] = mean_q
    return out
