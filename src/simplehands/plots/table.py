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


def plot_table_file(table_dir: str | Path, out_file: str | Path) -> Path:
    """Load a table, find its pose classes, write the encoder-space scatter.

    Tables from the ``refine`` generator also carry the kinematic encoders before
    refinement; they get a second row of panels (Fig. 11c: the clusters shrink).
    """
    from simplehands.localize.classes import find_pose_classes
    from simplehands.localize.features import table_features, table_poses
    from simplehands.localize.from_table import object_symmetry
    from simplehands.tables.storage import load

    table, spec = load(table_dir)
    enc = table_features(table, use_actuator=False)
    held = np.asarray(table.column("n_held").to_pylist())
    labels = np.full(table.num_rows, -2, dtype=np.int64)
    single = held == 1
    found = find_pose_classes(
        table_poses(table)[single], object_symmetry(spec.objects, spec.object_overrides)
    )
    labels[single] = found.labels
    before = None
    if "encoders_before" in table.column_names:
        rows = table.column("encoders_before").to_pylist()
        if all(r is not None for r in rows):
            before = np.asarray(rows, dtype=np.float64)
    title = f"{spec.objects}, {spec.scene} scene, {spec.generator}: {found.n_classes} classes"
    if before is None:
        fig = plot_encoder_scatter(enc, labels, title=title)
    else:
        pairs = min(3, enc.shape[1] * (enc.shape[1] - 1) // 2)
        fig, axes = plt.subplots(2, pairs, figsize=(4 * pairs, 7.6), squeeze=False)
        plot_encoder_scatter(before, labels, axes=axes[0])
        plot_encoder_scatter(enc, labels, axes=axes[1])
        axes[0][0].set_title("kinematic (before refinement)", loc="left", fontsize=9)
        axes[1][0].set_title("refined (minimum energy)", loc="left", fontsize=9)
        fig.suptitle(title)
    path = save_figure_atomic(fig, out_file, dpi=120)
    plt.close(fig)
    return path
