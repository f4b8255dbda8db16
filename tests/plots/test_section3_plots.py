"""Section 3 figures from given arrays (the plots compute nothing)."""

from __future__ import annotations

import numpy as np

from simplehands.plots.section3 import pca_basis, plot_fig10, plot_fig11, plot_fig12, project


def test_pca_basis_finds_the_spread_direction() -> None:
    rng = np.random.default_rng(0)
    x = np.outer(rng.normal(size=50), [1.0, 2.0, 0.0]) + 1e-3 * rng.normal(size=(50, 3))
    mean, axes = pca_basis(x)
    first = axes[:, 0] / np.linalg.norm(axes[:, 0])
    assert abs(abs(first @ np.array([1.0, 2.0, 0.0]) / np.sqrt(5.0)) - 1.0) < 1e-3
    assert project(x, (mean, axes)).shape == (50, 2)


def test_figures_have_their_panels() -> None:
    rng = np.random.default_rng(1)
    enc = rng.normal(size=(30, 7))
    poses = ["upright", "inverted", "side"] * 10
    fig = plot_fig10(
        enc, poses, [(0, 0, "finger on the handle")], [("upright", np.zeros((8, 8, 3), np.uint8))]
    )
    assert len(fig.axes) == 2
    labels = np.repeat([0, 1, -1], 10)
    fig = plot_fig11(rng.normal(size=(30, 3)) * 0.01, poses, enc, labels, 0.5 * enc, 2.0)
    assert len(fig.axes) == 3 and "shrink 2.00" in fig.axes[2].get_title()
    square = np.array([[0.0, 0.0], [0.01, 0.0], [0.01, 0.01], [0.0, 0.01]])
    fig = plot_fig12(
        [("pair", square, square + 0.005)], np.zeros((3, 2)), {"upright": np.array([1.0, 2.0])}
    )
    assert len(fig.axes) == 2
