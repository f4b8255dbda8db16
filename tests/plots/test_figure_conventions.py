"""Figures: units on every axis, >= 200 dpi, PNG/PDF/SVG chosen by the extension."""

from __future__ import annotations

import re
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import pytest

from simplehands._atomic import FIGURE_DPI, save_figure_atomic
from simplehands.errors import ParameterError
from simplehands.plots.binpick import plot_decisions, plot_success_by_attempt
from simplehands.plots.design import plot_headline, plot_importance, plot_pareto
from simplehands.plots.disk import plot_potential_surface
from simplehands.plots.localize import (
    plot_confusion,
    plot_coverage,
    plot_evaluation,
    plot_reliability,
)
from simplehands.plots.table import plot_encoder_scatter

#: A unit, or what a dimensionless quantity counts, in parentheses or brackets.
UNIT = re.compile(r"[(\[].+[)\]]")
MAGIC = {".png": b"\x89PNG", ".pdf": b"%PDF", ".svg": b"<?xml"}


def _figures() -> list[object]:
    rng = np.random.default_rng(0)
    enc = rng.uniform(0, 1.5, size=(40, 3))
    labels = rng.integers(-2, 3, size=40)
    g = np.linspace(-1, 1, 9)
    x, y = np.meshgrid(g, g)
    k = np.arange(1, 4)
    ci = np.vstack([np.full(3, 0.1), np.full(3, 0.6)])
    return [
        plot_encoder_scatter(enc, labels),
        plot_potential_surface(x, y, x**2 - y**2),
        plot_success_by_attempt({"plain": (k, np.array([0.2, 0.3, 0.4]), ci)}),
        plot_decisions(enc, np.array(["true_accept"] * 40), title="t"),
        *_design_figures(rng),
        *_localize_figures(),
    ]


def _design_figures(rng: np.random.Generator) -> list[object]:
    p_one = rng.uniform(0, 1, 20)
    row = {"friction_low": 0.1, "friction_high": 0.2}
    row |= {"success_est_3f": 0.3, "success_est_load_3f": 0.4}
    row |= {"success_est_5f": None, "success_est_load_5f": 0.5}
    return [
        plot_pareto(rng.uniform(0, 1, 20), p_one, rng.integers(3, 6, 20), p_one > 0.5),
        plot_importance({"p_one": {"friction": 0.7, "fingers": 0.3}}),
        plot_headline([row]),
    ]


def _evaluation() -> dict[str, object]:
    return {
        "curve": [{"coverage": 0.5, "precision": 0.9}, {"coverage": 0.8, "precision": 0.8}],
        "reliability": {
            "bin_confidence": [0.2, 0.8],
            "bin_accuracy": [0.3, 0.7],
            "bin_count": [5, 9],
            "ece": [0.05],
        },
        "confusion": np.eye(3, dtype=int),
    }


def _localize_figures() -> list[object]:
    result = _evaluation()
    return [plot_coverage(result), plot_reliability(result), plot_confusion(result)]


@pytest.mark.parametrize("fmt", ["png", "pdf", "svg"])
def test_localize_eval_writes_its_figures_in_the_format_asked(tmp_path: Path, fmt: str) -> None:
    # `localize eval --plot DIR --plot-format FMT`: a folder has no extension to follow.
    paths = plot_evaluation(_evaluation(), tmp_path, fmt=fmt)
    assert [Path(p).name for p in paths] == [
        f"{n}.{fmt}" for n in ("coverage", "reliability", "confusion")
    ]
    for p in paths:
        assert Path(p).read_bytes().startswith(MAGIC[f".{fmt}"])


def test_every_axis_says_its_unit() -> None:
    for fig in _figures():
        for ax in fig.axes:  # type: ignore[attr-defined]
            names = [ax.get_xlabel(), ax.get_ylabel()]
            if ax.get_label() == "<colorbar>":
                names = [n for n in names if n]  # a colorbar labels its one axis
            if hasattr(ax, "get_zlabel"):
                names.append(ax.get_zlabel())
            for name in names:
                assert UNIT.search(name), f"axis label {name!r} has no unit"
        plt.close(fig)  # type: ignore[arg-type]


@pytest.mark.parametrize("suffix", [".png", ".pdf", ".svg"])
def test_the_format_follows_the_extension(tmp_path: Path, suffix: str) -> None:
    fig, ax = plt.subplots(figsize=(2, 1))
    ax.plot([0, 1])
    path = save_figure_atomic(fig, tmp_path / f"f{suffix}", dpi=72)
    plt.close(fig)
    assert path.read_bytes().startswith(MAGIC[suffix])
    if suffix == ".png":
        import matplotlib.image as mpimg

        # 2 x 1 inches at >= 200 dpi, although 72 was asked for.
        h, w = mpimg.imread(path).shape[:2]
        assert (w, h) == (2 * FIGURE_DPI, FIGURE_DPI)


def test_another_extension_is_refused_and_nothing_written(tmp_path: Path) -> None:
    fig, _ = plt.subplots()
    with pytest.raises(ParameterError, match=r"--plot='.*f\.jpg'.*\.png, \.pdf, \.svg"):
        save_figure_atomic(fig, tmp_path / "f.jpg", param="--plot")
    plt.close(fig)
    assert list(tmp_path.iterdir()) == []
