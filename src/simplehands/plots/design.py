"""Figures of the hand design study: Pareto scatter, parameter importance, headline."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure
from numpy.typing import NDArray


def plot_pareto(
    friction: NDArray[np.float64],
    p_one: NDArray[np.float64],
    fingers: NDArray[np.int64],
    front: NDArray[np.bool_],
) -> Figure:
    """P(one held) after shake+sweep against hand friction, one marker a trial.

    Parameters
    ----------
    friction, p_one : (n,) float
    fingers : (n,) int
        Finger count (colour).
    front : (n,) bool
        Trials on the (five-objective) Pareto front, drawn with a black edge.
    """
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    sc = ax.scatter(friction, p_one, c=fingers, cmap="viridis", s=18, alpha=0.6)
    ax.scatter(
        friction[front], p_one[front], facecolors="none", edgecolors="k", s=40, label="Pareto front"
    )
    fig.colorbar(sc, ax=ax, label="fingers (count)")
    ax.set_xlabel("hand friction (coefficient)")
    ax.set_ylabel("P(exactly one held), shake+sweep (probability)")
    ax.set_ylim(-0.02, 1.02)
    ax.legend(loc="upper left")
    fig.tight_layout()
    return fig


def plot_importance(importance: Mapping[str, Mapping[str, float]]) -> Figure:
    """Horizontal bars: each parameter's importance for each objective."""
    fig, ax = plt.subplots(figsize=(7.0, 4.8))
    names = sorted({p for imp in importance.values() for p in imp})
    if not names:
        ax.text(0.5, 0.5, "too few trials for importances", ha="center", va="center")
        ax.set_axis_off()
        return fig
    y = np.arange(len(names))
    h = 0.8 / max(len(importance), 1)
    for k, (obj, imp) in enumerate(importance.items()):
        ax.barh(y + k * h, [imp.get(p, 0.0) for p in names], height=h, label=obj)
    ax.set_yticks(y + 0.4 - h / 2, names)
    ax.set_ylabel("design parameter (name)")
    ax.set_xlabel("fANOVA importance (fraction of variance)")
    ax.legend(fontsize="small")
    fig.tight_layout()
    return fig


def plot_headline(rows: Sequence[Mapping[str, Any]]) -> Figure:
    """Best estimated success per attempt against hand friction: 3 and 5 fingers,
    encoders only (solid) and with the wrist load (dashed)."""
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    mid = np.array([0.5 * (r["friction_low"] + r["friction_high"]) for r in rows])
    for n, colour in ((3, "tab:blue"), (5, "tab:orange")):
        for key, style, label in (
            ("success_est", "-", "encoders"),
            ("success_est_load", "--", "with wrist load"),
        ):
            v = np.array([np.nan if r[f"{key}_{n}f"] is None else r[f"{key}_{n}f"] for r in rows])
            ax.plot(mid, v, style, marker="o", color=colour, label=f"{n} fingers, {label}")
    ax.axhline(0.5, color="grey", lw=0.8, ls=":")
    ax.set_xlabel("hand friction, band centre (coefficient)")
    ax.set_ylabel("best estimated success per attempt (fraction)")
    ax.set_ylim(-0.02, 1.02)
    ax.legend(fontsize="small")
    fig.tight_layout()
    return fig
