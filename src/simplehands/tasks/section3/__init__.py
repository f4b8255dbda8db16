"""Reproduction of the paper's Section 3 (Figs. 10-12: the Barrett hand and the mug).

:func:`reproduce` builds two grasp tables of the Barrett hand and the mug on the table
scene, with the same seed: a ``dynamic`` one (Fig. 10: MuJoCo grasps, the mug at a
fixed position in sampled resting orientations) and a ``refine`` one (Figs. 11-12: the
kinematic grasps, kept in its ``encoders_before`` column, and the same grasps annealed
into statically stable configurations). From them it computes:

* Fig. 10: the unsupervised clusters of the dynamic table, their purity and spread, and
  the outliers with their reasons;
* Fig. 11: the clusters of the kinematic grasps and the within-cluster spread of the
  same grasps after refinement (the shrink factor: spread before / after), and how many
  refinements raised the energy (the refinement must never);
* Fig. 12: the overlap of the resting-pose classes in sensor space before and after
  refinement (pose ambiguity), drawn as poses for the most overlapping pair, and the
  pose predicted from each table (nearest neighbour in sensor space) for every dynamic
  grasp against the pose the dynamic simulation reached, per resting class.

It writes ``fig10.png``, ``fig11.png``, ``fig12.png`` and ``section3.json`` (the numbers)
into ``out_dir``; the tables stay in ``out_dir/tables``.
"""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Any

import numpy as np

from simplehands._atomic import save_figure_atomic, write_text_atomic
from simplehands.tasks.section3.refined import (
    AMBIGUITY_NEIGHBORS,
    AMBIGUITY_SHARE,
    basin_shrink,
    fig11,
    fig12,
)

__all__ = [
    "AMBIGUITY_NEIGHBORS",
    "AMBIGUITY_SHARE",
    "SNAPSHOT_TIME",
    "basin_shrink",
    "build_mug_table",
    "fig10_file",
    "reproduce",
]

#: Snapshot time of a Fig. 10 grasp (s): after the close, before the lift.
SNAPSHOT_TIME = 1.3


def build_mug_table(
    kind: str, path: str | Path, *, samples: int, seed: int, workers: int
) -> tuple[Any, Any]:
    """Build (or resume) the Barrett mug table of generator ``barrett-{kind}`` into
    ``path``, as ``table build --hand barrett --object mug --generator KIND`` does, and
    load it: the table and its spec."""
    from simplehands.hands.barrett import BarrettHandSpec
    from simplehands.tables.build import build_table
    from simplehands.tables.spec import TableSpec
    from simplehands.tables.storage import load

    spec = TableSpec(
        objects="mug",
        scene="table",
        generator=f"barrett-{kind}",
        samples=samples,
        seed=seed,
        chunk_size=max(1, -(-samples // max(workers, 1))),
        hand=BarrettHandSpec().to_dict(),
        friction=BarrettHandSpec().friction,
    )
    build_table(spec, path, workers=workers, resume=True, progress=False)
    return load(path)


def _build(kind: str, out: Path, samples: int, seed: int, workers: int) -> tuple[Any, Any]:
    return build_mug_table(kind, out / "tables" / kind, samples=samples, seed=seed, workers=workers)


def _snapshots(table: Any, report: Any) -> tuple[list[tuple[str, Any]], str]:
    """One rendered grasp per cluster (the cluster's first sample), or why none."""
    try:
        from simplehands.geometry import make_object
        from simplehands.hands.barrett import BarrettHandSpec
        from simplehands.sim.barrett_episode import run_barrett_grasp
        from simplehands.sim.barrett_scene import BarrettScene
        from simplehands.sim.render import FrameRecorder

        hand = BarrettHandSpec()
        scene = BarrettScene(make_object("mug"), friction=hand.friction)
        ids = table.column("sample_id").to_pylist()
        inits = table.column("init_pose").to_pylist()
        shots = []
        for c in report.clusters:
            row = ids.index(int(c.sample_ids[0]))
            rec = FrameRecorder(width=320, height=240, fps=1e-3)

            def cb(ph: Any, rec: Any = rec) -> None:
                if ph.time >= SNAPSHOT_TIME:
                    rec(ph)

            try:
                run_barrett_grasp(hand, scene, inits[row][3:], recorder=cb)
            finally:
                rec.close()
            if rec.frames:
                shots.append((f"{c.resting_pose} (sample {ids[row]})", rec.frames[0]))
        return shots, "rendered"
    except Exception as exc:  # rendering needs a GL back-end; the numbers do not
        return [], f"unavailable: {exc}"


def fig10_file(
    table_dir: str | Path, out_file: str | Path, *, snapshots: bool = True
) -> dict[str, Any]:
    """Fig. 10 of any Barrett table: clusters, outliers and one rendered grasp per
    cluster (replayed from the table's start poses); what ``table plot`` draws."""
    from simplehands.tables.storage import load

    table, _ = load(table_dir)
    report, note = _draw_fig10(table, Path(out_file), snapshots)
    return {"out": str(out_file), **report.to_dict(), "snapshots": note}


def _draw_fig10(table: Any, out_file: Path, snapshots: bool) -> tuple[Any, str]:
    """Cluster ``table`` without labels and draw Fig. 10 into ``out_file``; the cluster
    report and what became of the snapshots."""
    from simplehands.localize.clusters import cluster_table, resting_labels
    from simplehands.plots.section3 import plot_fig10

    report = cluster_table(table)
    enc = np.array(table.column("encoders").to_pylist(), dtype=np.float64)
    ids = table.column("sample_id").to_pylist()
    outl = [(ids.index(o.sample_id), o.sample_id, o.reason) for o in report.outliers]
    shots, note = _snapshots(table, report) if snapshots else ([], "not asked")
    save_figure_atomic(plot_fig10(enc, resting_labels(table), outl, shots), out_file)
    return report, note


def reproduce(
    out_dir: str | Path,
    *,
    samples: int = 60,
    seed: int = 0,
    workers: int = 2,
    snapshots: bool = True,
) -> dict[str, Any]:
    """Build the tables, compute Figs. 10-12, write them and ``section3.json``.

    Parameters
    ----------
    out_dir : path
    samples : int
        Grasps in each table.
    seed : int
        Root seed of both tables.
    workers : int
        Dask workers (0: in process).
    snapshots : bool
        Render one grasp per Fig. 10 cluster (needs an offscreen GL back-end).

    Returns
    -------
    dict
        The numbers behind the figures (also in ``section3.json``).
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    dyn, _ = _build("dynamic", out, samples, seed, workers)
    ref, ref_spec = _build("refine", out, samples, seed, workers)
    seconds_tables = time.perf_counter() - t0
    summary10 = _fig10(dyn, out, snapshots)
    summary11, kin = fig11(ref, out)
    summary = {
        "samples": samples,
        "seed": seed,
        "fig10": summary10,
        "fig11": summary11,
        "fig12": fig12(dyn, ref_spec, kin, out),
        "seconds_tables": seconds_tables,
    }
    from simplehands._json import to_jsonable

    write_text_atomic(out / "section3.json", json.dumps(to_jsonable(summary), indent=2))
    return summary


def _fig10(dyn: Any, out: Path, snapshots: bool) -> dict[str, Any]:
    """Fig. 10 of the dynamic table (``fig10.png``) and its numbers."""
    rep10, shot_note = _draw_fig10(dyn, out / "fig10.png", snapshots)
    reasons: dict[str, int] = {}
    for o in rep10.outliers:
        key = o.reason.split(":")[0].split(" (")[0]
        reasons[key] = reasons.get(key, 0) + 1
    dyn_ok = np.array(dyn.column("success").to_pylist(), dtype=bool)
    return {
        "clusters": [c.to_dict() for c in rep10.clusters],
        "outliers": len(rep10.outliers),
        "outlier_reasons": reasons,
        "failed_captures": int((~dyn_ok).sum()),
        "snapshots": shot_note,
    }
