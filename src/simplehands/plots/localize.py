"""Figures of a localizer evaluation: accuracy against coverage, reliability, confusion."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure

from simplehands._atomic import save_figure_atomic


def plot_coverage(result: dict[str, Any], ax: Any = None) -> Figure:
    """Precision of accepted predictions against coverage as the threshold rises."""
    fig, ax = _fig_ax(ax)
    pts = [(c["coverage"], c["precision"]) for c in result["curve"] if c["precision"] is not None]
    if pts:
        cov, prec = np.array(pts).T
        ax.plot(100 * cov, 100 * prec, "o-", ms=3)
    ax.axhline(98, color="grey", ls=":", lw=1)
    ax.set_xlabel("coverage: grasps accepted (%)")
    ax.set_ylabel("accepted grasps that are right (%)")
    ax.set_title("Abort-and-retry trade-off")
    return fig


def plot_reliability(result: dict[str, Any], ax: Any = None) -> Figure:
    """Reliability curve: observed accuracy against calibrated confidence."""
    fig, ax = _fig_ax(ax)
    rel = result["reliability"]
    ax.plot([0, 1], [0, 1], color="grey", ls=":", lw=1)
    ax.scatter(rel["bin_confidence"], rel["bin_accuracy"], s=10 + np.sqrt(rel["bin_count"]))
    ax.set_xlabel("calibrated confidence (probability)")
    ax.set_ylabel("observed accuracy (fraction)")
    ax.set_title(f"Reliability (ECE {rel['ece'][0]:.3f})")
    return fig


def plot_confusion(result: dict[str, Any], ax: Any = None) -> Figure:
    """Singulation confusion matrix (rows true 0/1/2+, columns predicted)."""
    fig, ax = _fig_ax(ax)
    m = np.asarray(result["confusion"])
    ax.imshow(m, cmap="Blues")
    for i in range(3):
        for j in range(3):
            ax.text(j, i, str(m[i, j]), ha="center", va="center")
    ticks = ["0", "1", "2+"]
    ax.set_xticks(range(3), ticks)
    ax.set_yticks(range(3), ticks)
    ax.set_xlabel("predicted held (objects)")
    ax.set_ylabel("true held (objects)")
    ax.set_title("Singulation")
    return fig


def plot_evaluation(result: dict[str, Any], out_dir: str | Path, fmt: str = "png") -> list[str]:
    """Write the three figures into ``out_dir`` as ``fmt`` (png, pdf, svg); return their
    paths."""
    out = Path(out_dir)
    paths = []
    for name, fn in (
        ("coverage", plot_coverage),
        ("reliability", plot_reliability),
        ("confusion", plot_confusion),
    ):
        fig = fn(result)
        paths.append(str(save_figure_atomic(fig, out / f"{name}.{fmt}", param="--plot-format")))
        plt.close(fig)
    return paths


def _fig_ax(ax: Any) -> tuple[Figure, Any]:
    if ax is None:
        fig, ax = plt.subplots(figsize=(4.5, 4))
        return fig, ax
    return ax.figure, ax
