"""Figures of Sec. 3 (the Barrett hand and the mug): Figs. 10, 11 and 12.

Plot functions take computed arrays (``simplehands.tasks.section3`` computes them) and
return the figure; nothing here simulates. Sensor space is drawn in the plane of its
first two principal components (fitted on the table drawn, or given), since the
Barrett's encoders have seven dimensions.
"""

from __future__ import annotations

from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure
from numpy.typing import NDArray

#: The paper's colours (Fig. 10): red upright, green inverted, blue on its side.
POSE_COLORS = {"upright": "tab:red", "inverted": "tab:green", "side": "tab:blue"}


def pca_basis(x: NDArray[np.float64]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Mean (d,) and the first two principal directions (d, 2) of the rows of ``x``."""
    mean = x.mean(axis=0)
    _, _, vt = np.linalg.svd(x - mean, full_matrices=False)
    return mean, vt[:2].T


def project(x: NDArray[np.float64], basis: tuple[NDArray[np.float64], NDArray[np.float64]]) -> Any:
    mean, axes = basis
    return (x - mean) @ axes


def _scatter_poses(ax: Any, xy: NDArray[np.float64], poses: list[str], size: float = 14) -> None:
    for label in sorted(set(poses)):
        sel = np.array([p == label for p in poses])
        ax.scatter(
            xy[sel, 0], xy[sel, 1], s=size, color=POSE_COLORS.get(label, "grey"), label=label
        )


def plot_fig10(
    encoders: NDArray[np.float64],
    poses: list[str],
    outliers: list[tuple[int, int, str]],
    snapshots: list[tuple[str, NDArray[np.uint8]]] | None = None,
) -> Figure:
    """Fig. 10: the dynamic table in sensor space, coloured by resting pose.

    Parameters
    ----------
    encoders : (n, 7) float, rad
    poses : list of str
        Each grasp's resting pose.
    outliers : list of (row index, sample id, reason)
    snapshots : list of (title, image), optional
        One rendered grasp per cluster.
    """
    n_snap = len(snapshots or [])
    fig, axes = plt.subplots(1, 1 + n_snap, figsize=(5.5 + 3.2 * n_snap, 4.2), squeeze=False)
    ax = axes[0][0]
    xy = project(encoders, pca_basis(encoders))
    _scatter_poses(ax, xy, poses)
    for row, sid, reason in outliers:
        ax.scatter(xy[row, 0], xy[row, 1], s=60, facecolors="none", edgecolors="black")
        tag = "H" if "handle" in reason else ("B" if "capture" in reason else "o")
        ax.annotate(f"{tag}{sid}", xy[row], fontsize=6, xytext=(3, 3), textcoords="offset points")
    ax.set_xlabel("sensor PC 1 (rad)")
    ax.set_ylabel("sensor PC 2 (rad)")
    ax.set_title(
        "Fig. 10: dynamic table (circled: outliers;\nH finger on handle, B failed capture)"
    )
    ax.legend(fontsize=7)
    for k, (title, img) in enumerate(snapshots or []):
        a = axes[0][1 + k]
        a.imshow(img)
        a.set_title(title, fontsize=8)
        a.axis("off")
    fig.tight_layout()
    return fig


def plot_fig11(
    offsets: NDArray[np.float64],
    poses: list[str],
    before: NDArray[np.float64],
    before_labels: NDArray[np.int64],
    after: NDArray[np.float64],
    shrink: float,
    shrink_refined: float | None = None,
) -> Figure:
    """Fig. 11: (a) input samples, (b) kinematic table clustered, (c) after refinement.

    Parameters
    ----------
    offsets : (n, 3) float
        Object start offset x, y (m) and yaw (rad) of each input sample.
    before, after : (n, 7) float, rad
        Encoders of the kinematic grasps and of the same grasps refined.
    before_labels : (n,) int
        Clusters of the kinematic table (-1 noise).
    shrink : float
        Measured within-cluster spread ratio, before / after, in the kinematic clusters.
    shrink_refined : float, optional
        The same ratio within the refined table's own clusters.
    """
    fig, axes = plt.subplots(1, 3, figsize=(14, 4.2))
    _scatter_poses(axes[0], 1e3 * offsets[:, :2], poses, size=10)
    axes[0].set_xlabel("start x (mm)")
    axes[0].set_ylabel("start y (mm)")
    axes[0].set_title("(a) input samples (colour: resting pose)")
    axes[0].legend(fontsize=7)
    basis = pca_basis(before)
    cmap = plt.get_cmap("tab10")
    for panel, (x, title) in enumerate(
        ((before, "(b) kinematic table, clustered"), (after, "(c) after refinement"))
    ):
        ax = axes[1 + panel]
        xy = project(x, basis)
        for c in np.unique(before_labels):
            sel = before_labels == c
            color = "lightgrey" if c < 0 else cmap(int(c) % 10)
            ax.scatter(xy[sel, 0], xy[sel, 1], s=8, color=color, label="noise" if c < 0 else f"{c}")
        ax.set_xlabel("sensor PC 1 (rad)")
        ax.set_ylabel("sensor PC 2 (rad)")
        ax.set_title(title)
    title = f"(c) after refinement: kinematic clusters shrink {shrink:.2f}x"
    if shrink_refined is not None:
        title += f",\nrefined clusters {shrink_refined:.2f}x"
    axes[2].set_title(title, fontsize=9)
    axes[1].legend(fontsize=6, title="cluster", title_fontsize=7)
    fig.tight_layout()
    return fig


def plot_fig12(
    outlines: list[tuple[str, NDArray[np.float64], NDArray[np.float64]]],
    fingers: NDArray[np.float64],
    errors: dict[str, NDArray[np.float64]],
) -> Figure:
    """Fig. 12: ambiguous poses drawn as poses (right), pose errors per cluster (left).

    Parameters
    ----------
    outlines : list of (title, hull_a (k, 2), hull_b (k, 2))
        Top views (hand frame, m) of two poses that read alike, for each shown pair.
    fingers : (3, 2) float, m
        Finger pivots in the same view.
    errors : dict of str to (m,) float
        Position errors (mm) of the predicted pose per cluster.
    """
    n = max(1, len(outlines))
    fig, axes = plt.subplots(1, 1 + n, figsize=(4.5 + 3.5 * n, 4.0), squeeze=False)
    ax = axes[0][0]
    names = list(errors)
    if names:
        ax.boxplot([errors[k] for k in names], tick_labels=names)
    ax.set_xlabel("resting pose of the mug (class)")
    ax.set_ylabel("position error of the predicted pose (mm)")
    ax.set_title("left: refined table vs dynamic grasps")
    for k, (title, a, b) in enumerate(outlines):
        axp = axes[0][1 + k]
        for hull, color in ((a, "tab:orange"), (b, "tab:purple")):
            closed = np.vstack([hull, hull[:1]])
            axp.plot(1e3 * closed[:, 0], 1e3 * closed[:, 1], color=color)
        axp.scatter(1e3 * fingers[:, 0], 1e3 * fingers[:, 1], marker="s", color="black", s=30)
        axp.set_aspect("equal")
        axp.set_title(title, fontsize=8)
        axp.set_xlabel("hand x (mm)")
        axp.set_ylabel("hand y (mm)")
    fig.tight_layout()
    return fig
