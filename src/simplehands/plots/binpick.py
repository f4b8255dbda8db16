"""Figures of a bin-picking campaign: success against attempt, and decisions in encoder space."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
from matplotlib.figure import Figure
from numpy.typing import NDArray

#: Marker colour of each decision outcome.
OUTCOME_COLORS = {
    "true_accept": "tab:green",
    "false_accept": "tab:red",
    "correct_reject": "tab:grey",
    "false_reject": "tab:orange",
}


def plot_success_by_attempt(
    curves: Mapping[str, tuple[NDArray[np.int64], NDArray[np.float64], NDArray[np.float64]]],
    ax: Any = None,
) -> Figure:
    """Fraction of trials picked by attempt k, per strategy, with Wilson 95 % bands.

    Parameters
    ----------
    curves : mapping of str to (k, rate, (2, K) ci)
        ``k`` (K,) attempt numbers 1..budget; ``rate`` (K,) fraction of trials whose
        part was picked at attempt <= k; ``ci`` (2, K) low and high bounds.
    """
    fig, ax = _fig_ax(ax)
    for name, (k, rate, ci) in curves.items():
        (line,) = ax.plot(k, rate, marker="o", label=name)
        ax.fill_between(k, ci[0], ci[1], color=line.get_color(), alpha=0.15)
    ax.set_xlabel("attempt k (count)")
    ax.set_ylabel("trials picked by attempt k (fraction)")
    ax.set_ylim(0.0, 1.0)
    ax.grid(alpha=0.3)
    if curves:
        ax.legend(fontsize=8)
    fig.tight_layout()
    return fig


def plot_decisions(
    encoders: NDArray[np.float64],
    outcomes: NDArray[np.str_],
    ax: Any = None,
    *,
    title: str = "",
) -> Figure:
    """Attempts in encoder space (finger 0 against finger 1, rad) by decision outcome.

    Parameters
    ----------
    encoders : (n, N) float, rad
        Encoder readings of the attempts (diverged ones left out by the caller).
    outcomes : (n,) str
        ``true_accept``, ``false_accept``, ``correct_reject`` or ``false_reject``.
    """
    fig, ax = _fig_ax(ax)
    enc = np.asarray(encoders, dtype=np.float64).reshape(len(outcomes), -1)
    j = 1 if enc.shape[1] > 1 else 0
    for name, color in OUTCOME_COLORS.items():
        sel = np.asarray(outcomes) == name
        if np.any(sel):
            ax.scatter(enc[sel, 0], enc[sel, j], s=14, color=color, label=f"{name} ({sel.sum()})")
    ax.set_xlabel("finger 0 encoder (rad)")
    ax.set_ylabel(f"finger {j} encoder (rad)")
    if len(outcomes):
        ax.legend(fontsize=7)
    if title:
        ax.set_title(title, fontsize=9)
    fig.tight_layout()
    return fig


def _fig_ax(ax: Any) -> tuple[Figure, Any]:
    if ax is None:
        fig, ax = plt.subplots(figsize=(5.0, 3.8))
        return fig, ax
    return ax.figure, ax
