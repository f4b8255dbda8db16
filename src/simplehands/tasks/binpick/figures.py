"""The figures of a bin report: PNG (matplotlib, 200 dpi) and interactive Plotly HTML.

Every finger is drawn: a panel a finger of its encoder readings by decision outcome,
and an interactive scatter matrix of all the encoders (every pair of fingers),
coloured by outcome. Plot functions take computed arrays and return the figure.
"""

from __future__ import annotations

import base64
import io
from typing import Any

import numpy as np
from numpy.typing import NDArray

#: Resolution of the report's PNG figures (dots per inch).
DPI = 200
#: Marker colour of each decision outcome (as ``plots.binpick``).
COLORS = {
    "true_accept": "#2ca02c",
    "false_accept": "#d62728",
    "correct_reject": "#7f7f7f",
    "false_reject": "#ff7f0e",
}


def png_base64(fig: Any, dpi: int = DPI) -> str:
    """The figure as base64 PNG at ``dpi`` (the figure is closed)."""
    import matplotlib.pyplot as plt

    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=dpi)
    plt.close(fig)
    return base64.b64encode(buf.getvalue()).decode()


def plot_fingers(encoders: NDArray[np.float64], outcomes: NDArray[np.str_], title: str = "") -> Any:
    """One panel a finger: histograms of its encoder reading by decision outcome.

    Parameters
    ----------
    encoders : (n, N) float, rad
        The attempts' readings (diverged ones left out), N fingers.
    outcomes : (n,) str
        Each attempt's decision outcome.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    enc = np.asarray(encoders, dtype=np.float64).reshape(len(outcomes), -1)
    n = enc.shape[1]
    cols = min(n, 3)
    rows = -(-n // cols)
    fig, axes = plt.subplots(rows, cols, figsize=(3.4 * cols, 2.6 * rows), squeeze=False)
    bins = np.linspace(np.min(enc), np.max(enc), 21) if enc.size else 20
    for i, ax in enumerate(axes.flat):
        if i >= n:
            ax.remove()  # an empty grid cell: no axes, not a hidden unlabelled one
            continue
        for name, color in COLORS.items():
            sel = np.asarray(outcomes) == name
            if np.any(sel):
                ax.hist(
                    enc[sel, i], bins=bins, color=color, alpha=0.6, label=f"{name} ({sel.sum()})"
                )
        ax.set_xlabel(f"finger {i} encoder (rad)")
        ax.set_ylabel("attempts (count)")
    axes.flat[0].legend(fontsize=6)
    if title:
        fig.suptitle(title, fontsize=9)
    fig.tight_layout()
    return fig


def sensor_space_html(
    encoders: NDArray[np.float64],
    outcomes: NDArray[np.str_],
    labels: list[str],
    *,
    title: str,
    div_id: str,
    include_plotlyjs: bool,
) -> str:
    """An interactive Plotly scatter matrix of every finger's encoder, by outcome.

    ``labels`` (n,) are the hover texts (trial, attempt); ``include_plotlyjs=True``
    embeds plotly.js itself (the page works offline), once a page.
    """
    import plotly.graph_objects as go

    enc = np.asarray(encoders, dtype=np.float64).reshape(len(outcomes), -1)
    fig = go.Figure()
    for name, color in COLORS.items():
        sel = np.flatnonzero(np.asarray(outcomes) == name)
        if sel.size == 0:
            continue
        dims = [
            {"label": f"finger {i} (rad)", "values": enc[sel, i].tolist()}
            for i in range(enc.shape[1])
        ]
        fig.add_trace(go.Splom(dimensions=dims, name=f"{name} ({sel.size})",
                               text=[labels[j] for j in sel], diagonal_visible=False,
                               marker={"color": color, "size": 5}))  # fmt: skip
    fig.update_layout(title=title, height=220 * max(enc.shape[1], 2), width=1000,
                      dragmode="select", hovermode="closest")  # fmt: skip
    html: str = fig.to_html(full_html=False, include_plotlyjs=include_plotlyjs, div_id=div_id)
    return html
