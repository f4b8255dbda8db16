"""A grasp table in encoder space, coloured by final pose class (Fig. 11b, c)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure
from numpy.typing import NDArray

from simplehands._atomic import save_figure_atomic


def plot_encoder_scatter(
    encoders: NDArray[np.float64],
    labels: NDArray[np.int64],
    *,
    title: str = "",
    axes: Any = None,
) -> Figure:
    """Pairwise scatter of encoder values (rad) coloured by class (-1 = grey).

    Parameters
    ----------
    encoders : (n, N) float, rad
    labels : (n,) int
        Pose class of every grasp; -2 marks "not one object held".
    """
    n_fingers = encoders.shape[1]
    pairs = [(i, j) for i in range(n_fingers) for j in range(i + 1, n_fingers)][:3]
    if axes is None:
        fig, axes = plt.subplots(1, len(pairs), figsize=(4 * len(pairs), 3.8), squeeze=False)
        axes = axes[0]
    else:
        fig = axes[0].figure
    cmap = plt.get_cmap("tab10")
    for ax, (i, j) in zip(axes, pairs, strict=False):
        for c in np.unique(labels):
            sel = labels == c
            color = "lightgrey" if c == -1 else ("black" if c == -2 else cmap(int(c) % 10))
            name = {-1: "unrecognized", -2: "not one object"}.get(int(c), f"class {c}")
            ax.scatter(encoders[sel, i], encoders[sel, j], s=4, color=color, label=name)
        ax.set_xlabel(f"finger {i} (rad)")
        ax.set_ylabel(f"finger {j} (rad)")
    axes[0].legend(fontsize=7, markerscale=3, loc="best")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    return fig


def plot_table_classes(
    encoders: NDArray[np.float64],
    labels: NDArray[np.int64],
    out_file: str | Path,
    *,
    before: NDArray[np.float64] | None = None,
    title: str = "",
) -> Path:
    """Write the encoder-space scatter of a table's grasps coloured by pose class.

    Tables from the ``refine`` generator also carry the kinematic encoders before
    refinement (``before``); they get a second row of panels (Fig. 11c: the clusters
    shrink). The format follows the extension of ``out_file`` (PNG, PDF or SVG).

    Parameters
    ----------
    encoders : (n, N) float, rad
    labels : (n,) int
        As for :func:`plot_encoder_scatter`.
    out_file : path
    before : (n, N) float, rad, optional
    title : str
    """
    if before is None:
        fig = plot_encoder_scatter(encoders, labels, title=title)
    else:
        pairs = min(3, encoders.shape[1] * (encoders.shape[1] - 1) // 2)
        fig, axes = plt.subplots(2, pairs, figsize=(4 * pairs, 7.6), squeeze=False)
        plot_encoder_scatter(before, labels, axes=axes[0])
        plot_encoder_scatter(encoders, labels, axes=axes[1])
        axes[0][0].set_title("kinematic (before refinement)", loc="left", fontsize=9)
        axes[1][0].set_title("refined (minimum energy)", loc="left", fontsize=9)
        fig.suptitle(title)
    path = save_figure_atomic(fig, out_file)
    plt.close(fig)
    return path
