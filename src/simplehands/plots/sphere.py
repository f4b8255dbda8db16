"""Figures of the sphere models of Sec. 2.2: Fig. 5 (eigenvalues) and Figs. 6-7.

Plot functions take computed arrays and return the figure; they never compute physics.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
from numpy.typing import NDArray


def plot_eigenvalues(
    ratios: NDArray[np.float64],
    eigenvalues: NDArray[np.float64],
    crossover: float | None,
    *,
    label: str = "large offsets",
    ax: Any = None,
    extra: Sequence[tuple[str, NDArray[np.float64], float | None]] = (),
) -> Any:
    """Fig. 5: stiffness eigenvalues of the centred sphere against r/R.

    Parameters
    ----------
    ratios : (n,) float
        r/R.
    eigenvalues : (n, 2) float, k per R^2
        Ascending eigenvalues (equal for three fingers; both drawn).
    crossover : float or None
        Ratio where they change sign, marked with a vertical line.
    extra : sequence of (label, eigenvalues (n, 2), crossover)
        Further sweeps on the same ratios (e.g. small offsets), drawn thinner.

    Returns
    -------
    matplotlib.figure.Figure
    """
    if ax is None:
        fig, ax = plt.subplots(figsize=(6.0, 4.0), layout="constrained")
    else:
        fig = ax.figure
    ax.plot(ratios, eigenvalues[:, 0], color="C0", lw=2.0, label=f"{label}: $\\lambda_1$")
    ax.plot(ratios, eigenvalues[:, 1], color="C1", lw=1.0, ls="--", label="$\\lambda_2$")
    if crossover is not None:
        ax.axvline(crossover, color="k", lw=0.8, ls=":")
        ax.annotate(
            f"crossover r/R = {crossover:.4f}",
            (crossover, 0.0),
            xytext=(8, 12),
            textcoords="offset points",
        )
    for i, (name, lam, rc) in enumerate(extra):
        ax.plot(ratios, lam[:, 0], color=f"C{i + 2}", lw=1.0, label=name)
        if rc is not None:
            ax.axvline(rc, color=f"C{i + 2}", lw=0.6, ls=":")
    ax.axhline(0.0, color="0.5", lw=0.6)
    finite = eigenvalues[np.isfinite(eigenvalues)]
    ax.set_ylim(max(float(finite.min()), -4.0) * 1.1, float(finite.max()) * 1.3)
    ax.set_xlim(0.0, 1.0)
    ax.set_xlabel("sphere radius r (units of the palm radius R)")
    ax.set_ylabel("stiffness eigenvalue  [k / R$^2$]")
    ax.set_title("Centred sphere, three line fingers (Fig. 5)")
    ax.legend(loc="lower right", fontsize=8)
    return fig


@dataclass(frozen=True)
class SurfacePanel:
    """One potential-surface panel: U - U(0) on a grid, with the basin drawn.

    Attributes
    ----------
    title : str
    x : (nx,) float, y : (ny,) float
        Grid lines, units of R.
    u : (ny, nx) float
        U - U(0), k rad^2 (NaN where undefined).
    rim : (m, 2) float or None
        Basin boundary (closed polyline); ``None`` for an empty basin.
    saddles : (k, 2) float
        Saddle points on the rim.
    edge : (p, 2) float or None
        The domain edge where a finger's plane leaves the sphere.
    """

    title: str
    x: NDArray[np.float64]
    y: NDArray[np.float64]
    u: NDArray[np.float64]
    rim: NDArray[np.float64] | None = None
    saddles: NDArray[np.float64] = field(default_factory=lambda: np.zeros((0, 2)))
    edge: NDArray[np.float64] | None = None


def _draw_surface(ax: Any, panel: SurfacePanel) -> None:
    u = np.ma.masked_invalid(panel.u)
    finite = np.abs(panel.u[np.isfinite(panel.u)])
    # A robust colour range: the steep walls near the domain edge would wash out
    # the saddle structure near the centre.
    span = float(np.percentile(finite, 90)) if finite.size else 1.0
    span = span if span > 0.0 else 1.0
    levels = np.linspace(-span, span, 41)
    cf = ax.contourf(panel.x, panel.y, u, levels=levels, cmap="RdBu_r", extend="both")
    ax.contour(panel.x, panel.y, u, levels=levels[::4], colors="k", linewidths=0.3)
    if panel.edge is not None:
        ax.plot(panel.edge[:, 0], panel.edge[:, 1], color="0.3", lw=0.8, ls="--")
    if panel.rim is not None:
        ax.plot(panel.rim[:, 0], panel.rim[:, 1], color="gold", lw=1.6)
    if panel.saddles.size:
        ax.plot(panel.saddles[:, 0], panel.saddles[:, 1], "x", color="k", ms=6, mew=1.5)
    ax.plot([0.0], [0.0], "o", color="k", ms=3)
    ax.set_xlim(panel.x[0], panel.x[-1])
    ax.set_ylim(panel.y[0], panel.y[-1])
    ax.set_aspect("equal")
    ax.set_title(panel.title, fontsize=9)
    ax.tick_params(labelsize=7)
    bar = ax.figure.colorbar(cf, ax=ax, shrink=0.8, format="%.2g")
    bar.ax.tick_params(labelsize=6)
    bar.set_label("U - U(0) (k rad$^2$)", fontsize=6)


def plot_surfaces(full: Sequence[SurfacePanel], zoom: Sequence[SurfacePanel], *, title: str) -> Any:
    """Figs. 6 and 7: potential contours, full view on top and zoomed below.

    Parameters
    ----------
    full, zoom : sequence of SurfacePanel
        One panel per sphere size (same order in both rows).
    title : str
        Figure title.

    Returns
    -------
    matplotlib.figure.Figure
    """
    n = len(full)
    fig, axes = plt.subplots(2, n, figsize=(4.2 * n, 7.6), layout="constrained", squeeze=False)
    for j in range(n):
        _draw_surface(axes[0, j], full[j])
        _draw_surface(axes[1, j], zoom[j])
        for i, view in enumerate(("full view", "zoomed")):
            # Every panel has its own scale (the zoomed row especially): each says it.
            axes[i, j].set_xlabel("x (units of R)", fontsize=7)
            axes[i, j].set_ylabel(f"y, {view} (units of R)", fontsize=7)
    fig.suptitle(
        f"{title}\nU - U(0) [k rad$^2$]; gold: basin rim; dashed: a finger's plane "
        "leaves the sphere; x: saddles",
        fontsize=10,
    )
    return fig


def plot_single_surface(panel: SurfacePanel, *, ax: Any = None) -> Any:
    """One potential panel (the CLI's ``basin --plot``)."""
    if ax is None:
        fig, ax = plt.subplots(figsize=(5.0, 4.4), layout="constrained")
    else:
        fig = ax.figure
    _draw_surface(ax, panel)
    ax.set_xlabel("x (units of R)")
    ax.set_ylabel("y (units of R)")
    return fig
