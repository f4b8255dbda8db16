"""Interactive sensor-space plots (Plotly) for HTML pages that must work offline.

A grasp is a point in sensor space: one finger encoder (rad) per axis. A static scatter
(:mod:`simplehands.plots.table`) shows three finger pairs; here a scatter-plot matrix
shows every finger pair, and a reader can zoom, hover and hide groups. plotly.js is
embedded in the returned HTML (``include_plotlyjs=True``, about 4.6 MB), so a page
opened from a disk without a network still draws.
"""

from __future__ import annotations

from html import escape
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

#: Names of the special pose-class labels of :class:`~simplehands.localize.TableClasses`.
LABEL_NAMES = {-1: "unrecognized", -2: "not one object"}


def class_names(labels: NDArray[np.int64]) -> NDArray[np.str_]:
    """Pose-class labels (-1, -2, 0, 1, ...) as group names for :func:`sensor_space_html`."""
    return np.array([LABEL_NAMES.get(int(c), f"class {int(c)}") for c in labels], dtype=str)


def sensor_space_figure(
    encoders: NDArray[np.float64], groups: NDArray[np.str_], *, title: str = ""
) -> Any:
    """A Plotly scatter-plot matrix of every finger pair, one trace per group.

    Parameters
    ----------
    encoders : (n, N) float, rad
        Finger encoders of ``n`` grasps of an ``N``-finger hand.
    groups : (n,) str
        The group of every grasp (an outcome, a pose class): one legend entry each.
    title : str

    Returns
    -------
    plotly.graph_objects.Figure
    """
    import plotly.colors
    import plotly.graph_objects as go

    enc = np.asarray(encoders, dtype=float).reshape(len(groups), -1)
    fig = go.Figure()
    for name in sorted(set(groups.tolist())):
        sel = groups == name
        # Plain lists, not numpy arrays: plotly would write those as base64 typed
        # arrays, which a reader (or a test) of the page's JSON cannot read as numbers.
        dims = [
            {"label": f"finger {i} (rad)", "values": enc[sel, i].round(6).tolist()}
            for i in range(enc.shape[1])
        ]
        fig.add_trace(
            go.Splom(dimensions=dims, name=f"{name} ({int(sel.sum())})", marker={"size": 4})
        )
    fig.update_traces(diagonal_visible=False, showupperhalf=False)
    side = 180 * max(enc.shape[1], 2)
    # D3's palette: plotly's default puts blue and purple side by side, hard to tell apart.
    fig.update_layout(
        title=title,
        width=side + 200,
        height=side,
        dragmode="select",
        colorway=plotly.colors.qualitative.D3,
    )
    return fig


def sensor_space_html(
    encoders: NDArray[np.float64],
    groups: NDArray[np.str_],
    *,
    div_id: str = "sensor-space",
    title: str = "",
) -> str:
    """The scatter-plot matrix of :func:`sensor_space_figure` as an HTML fragment.

    The fragment holds a ``<div id=div_id>`` and the script that draws it, plotly.js
    included, so it can be pasted into any page and works offline.
    """
    fig = sensor_space_figure(encoders, groups, title=title)
    html: str = fig.to_html(full_html=False, include_plotlyjs=True, div_id=div_id)
    return html


def plot_data(fragment: str, div_id: str = "sensor-space") -> list[dict[str, Any]]:
    """The traces a fragment of :func:`sensor_space_html` draws, read back from its script.

    Raises
    ------
    ValueError
        If the fragment draws no plot into ``div_id``.
    """
    import json

    decoder = json.JSONDecoder()
    call = fragment.find("Plotly.newPlot(")
    if call < 0:
        raise ValueError("no Plotly.newPlot call in the fragment")
    pos = call + len("Plotly.newPlot(")

    def value(at: int) -> tuple[Any, int]:
        while fragment[at] in " \n\t\r,":
            at += 1
        return decoder.raw_decode(fragment, at)

    target, pos = value(pos)
    if target != div_id:
        raise ValueError(f"the plot draws into {target!r}, not {div_id!r}")
    data, _ = value(pos)
    return list(data)


def write_sensor_space_page(
    encoders: NDArray[np.float64],
    groups: NDArray[np.str_],
    path: str | Path,
    *,
    title: str = "",
) -> Path:
    """Write the scatter-plot matrix as a whole HTML page (plotly.js embedded).

    Parameters
    ----------
    encoders : (n, N) float, rad
    groups : (n,) str
    path : path
        The page; written atomically.
    title : str
    """
    from simplehands._atomic import write_text_atomic

    fragment = sensor_space_html(encoders, groups, title=title)
    page = (
        "<!doctype html><html><head><meta charset='utf-8'/>"
        f"<title>{escape(title or 'sensor space')}</title></head><body>"
        f"{fragment}</body></html>\n"
    )
    write_text_atomic(Path(path), page)
    return Path(path)
