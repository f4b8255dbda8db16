"""Reproduction of the paper's Section 2 (Figs. 4-9) into a folder.

Each part is a module of this package with a function ``reproduce(out_dir) -> dict``
that computes its figures' data, writes its PNG files into ``out_dir`` and returns the
numbers behind them (JSON-able). :func:`reproduce_all` runs them in order and writes
``summary.json``.
"""

from __future__ import annotations

import importlib
import json
import time
from pathlib import Path
from typing import Any

from simplehands._atomic import check_figure_path, write_text_atomic
from simplehands._json import to_jsonable
from simplehands.tables.progress import Progress

#: The parts, in the paper's order: (module name, what it reproduces).
PARTS: tuple[tuple[str, str], ...] = (
    ("disk", "Fig. 4: disk between two and four compliant fingers"),
    ("sphere", "Figs. 5-7: sphere stability, potential surfaces and basins"),
    ("four_spring", "Fig. 8: sphere in the four-spring hand"),
    ("prism", "Fig. 9 and Sec. 2.3: prism stable poses and a non-isolated case"),
)


def reproduce_all(
    out_dir: str | Path, *, fmt: str = "png", progress: bool | None = None
) -> dict[str, Any]:
    """Run every part, write its figures and ``summary.json`` into ``out_dir``.

    ``fmt`` is the figures' format: ``png``, ``pdf`` or ``svg``.

    ``progress`` shows one step per part (:class:`~simplehands.tables.progress.Progress`;
    ``None``: on unless ``simplehands -q``).

    Returns
    -------
    dict
        ``{part: {...numbers...}, "seconds": {part: wall time}}``.
    """
    check_figure_path(f"figure.{fmt}", "--format")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    summary: dict[str, Any] = {}
    seconds: dict[str, float] = {}
    with Progress(len(PARTS), "figures", enabled=progress) as bar:
        for name, _ in PARTS:
            module = importlib.import_module(f"{__name__}.{name}")
            t0 = time.perf_counter()
            summary[name] = module.reproduce(out, fmt=fmt)
            seconds[name] = round(time.perf_counter() - t0, 3)
            bar.update(1)
    summary["seconds"] = seconds
    write_text_atomic(out / "summary.json", json.dumps(to_jsonable(summary), indent=2) + "\n")
    return summary
