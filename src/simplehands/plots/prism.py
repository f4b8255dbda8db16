"""Figures of the prism on the palm: Fig. 9's level surfaces, one well, the sliding path.

Plot functions take computed arrays (the potential on a grid, minima, the traced path)
and return the figure; they never compute physics (see
:mod:`simplehands.tasks.section2.prism` for the numbers behind them).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure
from mpl_toolkits.mplot3d.art3d import Poly3DCollection
from numpy.typing import NDArray

from simplehands.plots._marching import isosurface

_LIGHT = np.array([0.4, -0.5, 0.77])


def _shaded(tris: NDArray[np.float64], color: Any, alpha: float) -> Poly3DCollection:
    """Triangles lit by a fixed light (|cos| shading, so orientation does not matter)."""
    n = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
    n /= np.maximum(np.linalg.norm(n, axis=1, keepdims=True), 1e-300)
    shade = 0.35 + 0.65 * np.abs(n @ (_LIGHT / np.linalg.norm(_LIGHT)))
    rgb = np.asarray(matplotlib.colors.to_rgb(color))
    face = np.clip(shade[:, None] * rgb[None, :], 0.0, 1.0)
    coll = Poly3DCollection(tris, facecolors=np.c_[face, np.full(len(face), alpha)])
    coll.set_edgecolor("none")
    return coll


def _grid_scaled(tris: NDArray[np.float64]) -> NDArray[np.float64]:
    # psi is plotted in degrees, lengths as they are.
    out = tris.copy()
    out[..., 2] = np.degrees(out[..., 2])
    return out


def plot_level_surfaces(
    axes: tuple[NDArray[np.float64], NDArray[np.float64], NDArray[np.float64]],
    energy: NDArray[np.float64],
    levels: Sequence[float],
    *,
    minima: NDArray[np.float64] | None = None,
    title: str = "",
    ax: Any = None,
    colors: Sequence[str] = ("tab:blue", "tab:orange", "tab:green", "tab:red"),
) -> Figure:
    """Level surfaces U = level in (x, y, psi) (Fig. 9).

    Parameters
    ----------
    axes : (x (nx,), y (ny,), psi (npsi,)) float
        Grid coordinates: length, length, rad.
    energy : (nx, ny, npsi) float
        U on the grid (k rad^2); +inf where infeasible.
    levels : sequence of float
        Levels, innermost first; outer ones are drawn more transparent.
    minima : (M, 3) float, optional
        Minima (x, y, psi) to mark.
    """
    if ax is None:
        fig = plt.figure(figsize=(6.4, 5.6))
        ax = fig.add_subplot(projection="3d")
    else:
        fig = ax.figure
    for i, level in enumerate(levels):
        tris = _grid_scaled(isosurface(axes, energy, level))
        if len(tris):
            alpha = 0.9 if i == 0 else max(0.15, 0.45 / i)
            ax.add_collection3d(_shaded(tris, colors[i % len(colors)], alpha))
    if minima is not None and len(minima):
        m = np.asarray(minima)
        ax.scatter(m[:, 0], m[:, 1], np.degrees(m[:, 2]), color="k", s=12, depthshade=False)
    ax.set_xlim(axes[0][0], axes[0][-1])
    ax.set_ylim(axes[1][0], axes[1][-1])
    ax.set_zlim(np.degrees(axes[2][0]), np.degrees(axes[2][-1]))
    ax.set_xlabel("x (units of the prism's short side / 3)")
    ax.set_ylabel("y (same unit as x)")
    ax.set_zlabel("psi (deg)")
    label = ", ".join(f"U = {lv:.4g}" for lv in levels)
    ax.set_title(title or f"Level surfaces {label}", fontsize=9)
    return fig


def plot_well_slices(
    x: NDArray[np.float64],
    y: NDArray[np.float64],
    energy_xy: NDArray[np.float64],
    psi: NDArray[np.float64],
    energy_xpsi: NDArray[np.float64],
    minimum: NDArray[np.float64],
    levels: Sequence[float],
    *,
    axs: Sequence[Any] | None = None,
) -> Figure:
    """Contours of U through one well: the (x, y) slice at the well's psi and (x, psi).

    Parameters
    ----------
    x, y, psi : (nx,), (ny,), (npsi,) float
        Slice coordinates (length, length, rad).
    energy_xy : (nx, ny) float
        U(x, y, psi*).
    energy_xpsi : (nx, npsi) float
        U(x, y*, psi).
    minimum : (3,) float
        The well's minimum (x*, y*, psi*).
    levels : sequence of float
        Contour levels.
    axs : two matplotlib axes, optional
        Where to draw the two slices (default: a new figure).
    """
    if axs is None:
        fig = plt.figure(figsize=(10, 4.4))
        ax1, ax2 = fig.add_subplot(1, 2, 1), fig.add_subplot(1, 2, 2)
    else:
        ax1, ax2 = axs
        fig = ax1.figure
    cs = ax1.contour(x, y, energy_xy.T, levels=levels, cmap="viridis")
    ax1.clabel(cs, fontsize=6, fmt="%.4f")
    ax1.plot(minimum[0], minimum[1], "k+", ms=10)
    ax1.set_xlabel("x (length unit of the prism)")
    ax1.set_ylabel("y (length unit of the prism)")
    ax1.set_aspect("equal")
    ax1.set_title(f"U(x, y) at psi = {np.degrees(minimum[2]):.2f} deg", fontsize=9)
    cs2 = ax2.contour(x, np.degrees(psi), energy_xpsi.T, levels=levels, cmap="viridis")
    ax2.clabel(cs2, fontsize=6, fmt="%.4f")
    ax2.plot(minimum[0], np.degrees(minimum[2]), "k+", ms=10)
    ax2.set_xlabel("x (length unit of the prism)")
    ax2.set_ylabel("psi (deg)")
    ax2.set_title(f"U(x, psi) at y = {minimum[1]:.4f}", fontsize=9)
    return fig


def plot_sliding_path(
    pivots: NDArray[np.float64],
    polygons: Sequence[NDArray[np.float64]],
    path_xy: NDArray[np.float64],
    arclength: NDArray[np.float64],
    eigenvalues: NDArray[np.float64],
    grad_norm: NDArray[np.float64],
    *,
    palm_radius: float,
    fig: Figure | None = None,
) -> Figure:
    """The non-isolated case: the prism sliding along its path, and its Hessian spectrum.

    Parameters
    ----------
    pivots : (N, 2) float
        Finger pivots.
    polygons : sequence of (E, 2) float
        Posed prism sections to draw (e.g. both ends and the middle of the path).
    path_xy : (M, 2) float
        Centroid along the path.
    arclength : (M,) float
        Position along the path.
    eigenvalues : (M, 3) float
        Ascending Hessian eigenvalues along the path.
    grad_norm : (M,) float
        |grad U| along the path.
    """
    fig = fig or plt.figure(figsize=(11, 4.6))
    ax = fig.add_subplot(1, 2, 1)
    t = np.linspace(0, 2 * np.pi, 200)
    ax.plot(palm_radius * np.cos(t), palm_radius * np.sin(t), color="0.7", lw=1)
    for p in pivots:
        ax.plot([p[0], 0.0], [p[1], 0.0], color="0.5", lw=0.8, ls="--")
        ax.plot(*p, "ko", ms=5)
    cmap = plt.get_cmap("coolwarm")
    for i, poly in enumerate(polygons):
        closed = np.vstack([poly, poly[:1]])
        ax.plot(closed[:, 0], closed[:, 1], color=cmap(i / max(1, len(polygons) - 1)), lw=1.5)
    ax.plot(path_xy[:, 0], path_xy[:, 1], "k-", lw=2, label="centroid path")
    ax.set_aspect("equal")
    ax.set_xlabel("x (length unit of the prism)")
    ax.set_ylabel("y (length unit of the prism)")
    ax.legend(fontsize=8, loc="lower right")
    ax.set_title("Equilibria along a path (ends and middle drawn)", fontsize=9)
    ax2 = fig.add_subplot(1, 2, 2)
    for j in range(eigenvalues.shape[1]):
        ax2.plot(arclength, eigenvalues[:, j], label=f"eigenvalue {j + 1}")
    ax2.plot(arclength, grad_norm, "k:", label="|grad U|")
    ax2.set_xlabel("distance along the path (length unit of the prism)")
    ax2.set_ylabel("Hessian eigenvalue (k rad^2 / unit^2)")
    ax2.legend(fontsize=8)
    ax2.set_title("One eigenvalue stays 0 along the path", fontsize=9)
    fig.tight_layout()
    return fig


def plot_traced_path(grasp: Any, path: Any) -> Figure:
    """:func:`plot_sliding_path` of a traced path of equilibria (start, middle, end).

    Parameters
    ----------
    grasp : PrismGrasp
        The sliding prism's grasp (pivots, polygon, palm radius).
    path : object
        A traced path with ``q`` (m, 3), ``arclength``, ``eigenvalues`` and ``grad_norm``.
    """
    from simplehands.geometry.section import posed_vertices

    ends = [path.q[0], path.q[len(path.q) // 2], path.q[-1]]
    return plot_sliding_path(
        grasp.layout.pivots,
        [posed_vertices(grasp.polygon, q) for q in ends],
        path.q[:, :2],
        path.arclength,
        path.eigenvalues,
        path.grad_norm,
        palm_radius=grasp.layout.palm_radius,
    )
