"""A small vectorized marching-tetrahedra isosurface extractor (for drawing only).

scikit-image is not a dependency; this splits every grid cell into six tetrahedra
around its main diagonal (so neighbouring cells share faces and the surface has no
cracks) and cuts each tetrahedron by the level: one triangle where one corner is on
the other side, a quad (two triangles) where two are.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

# Cube corners as (i, j, k) offsets, and six tetrahedra sharing the diagonal 0-7.
_CORNERS = np.array(
    [[0, 0, 0], [1, 0, 0], [0, 1, 0], [1, 1, 0], [0, 0, 1], [1, 0, 1], [0, 1, 1], [1, 1, 1]]
)
_TETS = np.array(
    [[0, 1, 3, 7], [0, 3, 2, 7], [0, 2, 6, 7], [0, 6, 4, 7], [0, 4, 5, 7], [0, 5, 1, 7]]
)


def isosurface(
    axes: tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]],
    values: NDArray[np.float64],
    level: float,
) -> NDArray[np.float64]:
    """Triangles of the level surface ``values == level``.

    Parameters
    ----------
    axes : three 1-D float arrays
        Grid coordinates along each axis (lengths nx, ny, nz).
    values : (nx, ny, nz) float
        Samples; non-finite samples count as above every level.
    level : float

    Returns
    -------
    (T, 3, 3) float
        Triangle vertices in grid coordinates.
    """
    f = np.where(np.isfinite(values), values, np.finfo(float).max)
    nx, ny, nz = f.shape
    ii, jj, kk = np.meshgrid(np.arange(nx - 1), np.arange(ny - 1), np.arange(nz - 1), indexing="ij")
    base = np.stack([ii.ravel(), jj.ravel(), kk.ravel()], axis=-1)  # (C, 3)
    # Keep only cells the level passes through.
    cidx = base[:, None, :] + _CORNERS[None, :, :]  # (C, 8, 3)
    cval = f[cidx[..., 0], cidx[..., 1], cidx[..., 2]]
    below = cval < level
    mixed = np.any(below, axis=1) & ~np.all(below, axis=1)
    cidx, cval = cidx[mixed], cval[mixed]
    tidx = cidx[:, _TETS, :].reshape(-1, 4, 3)  # (T, 4, 3)
    tval = cval[:, _TETS].reshape(-1, 4)
    tb = tval < level
    nb = tb.sum(axis=1)
    pos = np.stack([axes[d][tidx[..., d]] for d in range(3)], axis=-1)  # (T, 4, 3) coordinates

    def cut(
        sel: NDArray[np.bool_], a: NDArray[np.int64], b: NDArray[np.int64]
    ) -> NDArray[np.float64]:
        r = np.arange(int(sel.sum()))
        pa, pb = pos[sel][r, a], pos[sel][r, b]
        fa, fb = tval[sel][r, a], tval[sel][r, b]
        w = (level - fa) / (fb - fa)
        return np.asarray(pa + w[:, None] * (pb - pa))

    # Sort corners so the "below" ones come last; argsort is stable.
    order = np.argsort(tb, axis=1, kind="stable")
    tris = []
    one = nb == 1  # corner order[3] alone below
    if np.any(one):
        o = order[one]
        tris.append(np.stack([cut(one, o[:, 3], o[:, k]) for k in range(3)], axis=1))
    three = nb == 3  # corner order[0] alone above
    if np.any(three):
        o = order[three]
        tris.append(np.stack([cut(three, o[:, 0], o[:, k]) for k in (1, 2, 3)], axis=1))
    two = nb == 2  # above: order[0], order[1]; below: order[2], order[3]
    if np.any(two):
        o = order[two]
        ac = cut(two, o[:, 2], o[:, 0])
        ad = cut(two, o[:, 2], o[:, 1])
        bd = cut(two, o[:, 3], o[:, 1])
        bc = cut(two, o[:, 3], o[:, 0])
        tris.append(np.stack([ac, ad, bd], axis=1))
        tris.append(np.stack([ac, bd, bc], axis=1))
    if not tris:
        return np.zeros((0, 3, 3))
    return np.concatenate(tris)
