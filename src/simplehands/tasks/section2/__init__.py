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
    out_dir: str | Path,
    *,
    fmt: str = "png",
    progress: bool | None = None,
    workers: int | None = 0,
) -> dict[str, Any]:
    """Run every part, write its figures and ``summary.json`` into ``out_dir``.

    Parameters
    ----------
    out_dir : path
    fmt : str
        The figures' format: ``png``, ``pdf`` or ``svg``.
    progress : bool, optional
        One step per part (:class:`~simplehands.tables.progress.Progress`; ``None``:
        on unless ``simplehands -q``).
    workers : int, optional
        Worker processes for the parts (:func:`~simplehands.tables.executor.map_jobs`;
        ``None``: one per CPU; 0: in this process). The parts are independent, so
        this only changes where they are computed, never a number.

    Returns
    -------
    dict
        ``{part: {...numbers...}, "seconds": {part: wall time}, "cpu_seconds": {part:
        CPU time of the process that computed it}}``.
    """
    from simplehands.tables.executor import map_jobs

    check_figure_path(f"figure.{fmt}", "--format")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    found: dict[str, tuple[dict[str, Any], float, float]] = {}
    with Progress(len(PARTS), "figures", enabled=progress) as bar:

        def keep(result: tuple[str, dict[str, Any], float, float]) -> None:
            found[result[0]] = result[1:]
            bar.update(1)

        map_jobs(run_part, [(name, str(out), fmt) for name, _ in PARTS], keep, workers=workers)
    # The paper's order, whatever order the workers finished in.
    summary: dict[str, Any] = {name: found[name][0] for name, _ in PARTS}
    summary["seconds"] = {name: found[name][1] for name, _ in PARTS}
    summary["cpu_seconds"] = {name: found[name][2] for name, _ in PARTS}
    write_text_atomic(out / "summary.json", json.dumps(to_jsonable(summary), indent=2) + "\n")
    return summary


def run_part(name: str, out_dir: str, fmt: str) -> tuple[str, dict[str, Any], float, float]:
    """Run the part ``name`` (a job for :func:`~simplehands.tables.executor.map_jobs`).

    Returns
    -------
    tuple
        ``(name, numbers, wall seconds, CPU seconds)``.
    """
    module = importlib.import_module(f"{__name__}.{name}")
    t0, c0 = time.perf_counter(), time.process_time()
    numbers = module.reproduce(Path(out_dir), fmt=fmt)
    wall, cpu = time.perf_counter() - t0, time.process_time() - c0
    return name, numbers, round(wall, 3), round(cpu, 3)
