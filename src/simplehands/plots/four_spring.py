"""Fig. 8: potential surface and contours of a sphere in the four-spring hand.

Plot functions take computed arrays and return the figure; they compute no physics
(the potential comes from :mod:`simplehands.stability.four_spring`).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
from numpy.typing import ArrayLike


def plot_fig8(
    x: ArrayLike,
    y: ArrayLike,
    v: ArrayLike,
    *,
    levels: Sequence[float] | int = 12,
    pivots: ArrayLike | None = None,
    title: str = "",
) -> Any:
    """The reduced potential V(x, y) as a surface and as contours.

    Parameters
    ----------
    x, y : (M, M) float
        Sphere-centre grid, length unit of the model.
    v : (M, M) float
        Reduced potential, torque times rad.
    levels : sequence of float or int
        Contour levels (or how many).
    pivots : (N, 2) float, optional
        Finger directions to mark (drawn as rays from the centre).
    title : str

    Returns
    -------
    matplotlib.figure.Figure
    """
    x, y, v = np.asarray(x), np.asarray(y), np.asarray(v)
    fig = plt.figure(figsize=(10, 4.5))
    ax3 = fig.add_subplot(1, 2, 1, projection="3d")
    ax3.plot_surface(x, y, v, cmap="viridis", linewidth=0, rstride=2, cstride=2)
    ax3.set_xlabel("x (length unit of r)")
    ax3.set_ylabel("y (length unit of r)")
    ax3.set_zlabel("V (k rad$^2$)")
    ax3.set_title("potential surface")
    ax = fig.add_subplot(1, 2, 2)
    cs = ax.contour(x, y, v, levels=levels, cmap="viridis")
    ax.clabel(cs, fontsize=7, fmt="%.3g")
    ax.plot([0.0], [0.0], "k+", ms=10)
    if pivots is not None:
        reach = float(np.max(np.abs(x)))
        for px, py in np.asarray(pivots):
            d = np.hypot(px, py)
            ax.plot([0.0, reach * px / d], [0.0, reach * py / d], "k:", lw=0.8)
    ax.set_aspect("equal")
    ax.set_xlabel("x (length unit of r)")
    ax.set_ylabel("y (length unit of r)")
    ax.set_title("contours (dotted: finger planes)")
    fig.suptitle(title)
    fig.tight_layout()
    return fig
