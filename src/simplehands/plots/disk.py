"""Fig. 4: the potential of a disk between two and between four compliant fingers.

Plot functions take computed arrays and return the figure; they compute no physics
(the potentials come from :mod:`simplehands.stability.disk`).
"""

from __future__ import annotations

from typing import Any

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
from numpy.typing import ArrayLike


def plot_potential_surface(
    x: ArrayLike,
    y: ArrayLike,
    u: ArrayLike,
    *,
    ax: Any | None = None,
    title: str = "",
    zlim: tuple[float, float] | None = None,
) -> Any:
    """One potential surface U(x, y) on a 3-D axis.

    Parameters
    ----------
    x, y : (M, M) float
        Disk-centre grid (length unit of the model); NaN in ``u`` hides a point.
    u : (M, M) float
        Potential, energy unit.
    ax : matplotlib 3-D axes, optional
    title : str
    zlim : (float, float), optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    if ax is None:
        fig = plt.figure(figsize=(5, 4))
        ax = fig.add_subplot(projection="3d")
    u = np.ma.masked_invalid(np.asarray(u))
    # A fixed colour range: a constant surface must not show its round-off as colour.
    lo, hi = zlim if zlim is not None else (float(u.min()), float(u.max()))
    ax.plot_surface(
        np.asarray(x),
        np.asarray(y),
        u,
        cmap="viridis",
        vmin=lo,
        vmax=hi,
        linewidth=0,
        rstride=2,
        cstride=2,
    )
    ax.set_xlabel("x (length unit of a)")
    ax.set_ylabel("y (length unit of a)")
    ax.set_zlabel("U (k length$^2$)")
    if zlim is not None:
        ax.set_zlim(*zlim)
    ax.set_title(title)
    return ax.figure


def plot_fig4(
    x: ArrayLike, y: ArrayLike, u_two: ArrayLike, u_four: ArrayLike, *, scale: float = 1.0
) -> Any:
    """Fig. 4: the two-finger saddle beside the four-finger constant potential.

    Parameters
    ----------
    x, y : (M, M) float
        Disk-centre grid, with NaN in the potentials outside the region where every
        finger touches.
    u_two, u_four : (M, M) float
        Potentials of the two- and four-finger hands.
    scale : float
        k a^2, used for the common vertical range [0, 2 k a^2 * 1.25].
    """
    fig = plt.figure(figsize=(10, 4.2))
    zlim = (0.0, 2.5 * scale)
    plot_potential_surface(
        x,
        y,
        u_two,
        ax=fig.add_subplot(1, 2, 1, projection="3d"),
        title="two fingers: saddle",
        zlim=zlim,
    )
    plot_potential_surface(
        x,
        y,
        u_four,
        ax=fig.add_subplot(1, 2, 2, projection="3d"),
        title="four fingers: constant",
        zlim=zlim,
    )
    fig.suptitle("Fig. 4: disk between point fingers sprung toward the centre")
    fig.tight_layout()
    return fig
