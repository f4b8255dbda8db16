"""Sphere figures are built from given arrays and return a figure."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np

from simplehands.plots.sphere import (
    SurfacePanel,
    plot_eigenvalues,
    plot_single_surface,
    plot_surfaces,
)


def _panel() -> SurfacePanel:
    xs = np.linspace(-1.0, 1.0, 21)
    xg, yg = np.meshgrid(xs, xs)
    u = xg**3 - 3 * xg * yg**2  # a monkey saddle
    phi = np.linspace(0.0, 2 * np.pi, 30)
    rim = 0.5 * np.stack([np.cos(phi), np.sin(phi)], -1)
    return SurfacePanel("t", xs, xs, u, rim=rim, saddles=np.array([[0.5, 0.0]]), edge=rim * 2)


def test_eigenvalue_figure_marks_the_crossover() -> None:
    r = np.linspace(0.01, 1.0, 50)
    lam = np.stack([r - 0.5, r - 0.5], -1)
    fig = plot_eigenvalues(r, lam, 0.5, extra=[("other", lam + 0.1, 0.4)])
    ax = fig.axes[0]
    vertical = [np.asarray(line.get_xdata(), float) for line in ax.get_lines()]
    assert any(x.shape == (2,) and np.allclose(x, 0.5) for x in vertical)
    plt.close(fig)


def test_surface_figures_have_a_full_and_a_zoomed_row() -> None:
    fig = plot_surfaces([_panel()] * 3, [_panel()] * 3, title="x")
    # Six panels plus six colour bars.
    assert len(fig.axes) == 12
    plt.close(fig)
    fig = plot_single_surface(_panel())
    assert fig.axes[0].get_xlabel() == "x (units of R)"
    plt.close(fig)
