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
import math
import time
from pathlib import Path
from typing import Any

import numpy as np

from simplehands._atomic import save_figure_atomic, write_text_atomic

#: Snapshot time of a Fig. 10 grasp (s): after the close, before the lift.
SNAPSHOT_TIME = 1.3
#: Neighbours that vote in the ambiguity measure (Fig. 12).
AMBIGUITY_NEIGHBORS = 9
AMBIGUITY_SHARE = 0.25


def _build(kind: str, out: Path, samples: int, seed: int, workers: int) -> tuple[Any, Any]:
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
    path = out / "tables" / kind
    build_table(spec, path, workers=workers, resume=True, progress=False)
    return load(path)


def _records(table: Any) -> list[dict[str, Any]]:
    return [json.loads(r) if r else {} for r in table.column("record").to_pylist()]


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
    from simplehands.localize.clusters import cluster_table, resting_labels
    from simplehands.plots.section3 import plot_fig10
    from simplehands.tables.storage import load

    table, _ = load(table_dir)
    report = cluster_table(table)
    enc = np.array(table.column("encoders").to_pylist(), dtype=np.float64)
    ids = table.column("sample_id").to_pylist()
    outl = [(ids.index(o.sample_id), o.sample_id, o.reason) for o in report.outliers]
    shots, note = _snapshots(table, report) if snapshots else ([], "not asked")
    save_figure_atomic(plot_fig10(enc, resting_labels(table), outl, shots), Path(out_file))
    return {"out": str(out_file), **report.to_dict(), "snapshots": note}


def basin_shrink(
    records: list[dict[str, Any]], before: Any, after: Any, *, min_size: int = 3
) -> dict[str, Any]:
    """Within-basin shrink of a refined table: rows share a basin when they started in
    the same rest (the body axis that points down, to 0.1) with the same TorqueSwitch
    state. Groups of at least ``min_size`` rows; size-weighted RMS spread before over
    after (docs/derivations/barrett-refine.md)."""
    from simplehands.geometry.rotations import quat_conjugate, quat_rotate
    from simplehands.localize.clusters import rms_spread

    keys = []
    for r in records:
        q = r.get("object_pose_before", [math.nan] * 7)[3:]
        down = np.round(quat_rotate(quat_conjugate(q), [0.0, 0.0, -1.0]), 1) + 0.0
        keys.append(f"{down.tolist()} {[bool(b) for b in r.get('broke_away', [])]}")
    groups, num, den = [], 0.0, 0.0
    for key in sorted(set(keys)):
        member = np.array([k == key for k in keys])
        if member.sum() < min_size:
            continue
        s0, s1 = rms_spread(before[member]), rms_spread(after[member])
        groups.append({"basin": key, "size": int(member.sum()), "before": s0, "after": s1})
        num, den = num + member.sum() * s0**2, den + member.sum() * s1**2
    return {"shrink": math.sqrt(num / den) if den > 0 else math.nan, "basins": groups}


def _pose_error_mm(pred: Any, true: Any) -> Any:
    return 1e3 * np.linalg.norm(np.asarray(pred)[:, :3] - np.asarray(true)[:, :3], axis=1)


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
    from scipy.spatial import cKDTree

    from simplehands.localize.ambiguity import label_overlaps
    from simplehands.localize.clusters import cluster_table, resting_labels, rms_spread
    from simplehands.plots.section3 import plot_fig10, plot_fig11, plot_fig12

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    dyn, _ = _build("dynamic", out, samples, seed, workers)
    ref, ref_spec = _build("refine", out, samples, seed, workers)
    seconds_tables = time.perf_counter() - t0

    # ---------------------------------------------------------------- Fig. 10
    rep10 = cluster_table(dyn)
    enc_dyn = np.array(dyn.column("encoders").to_pylist(), dtype=np.float64)
    poses_dyn = resting_labels(dyn)
    ids_dyn = dyn.column("sample_id").to_pylist()
    outl = [(ids_dyn.index(o.sample_id), o.sample_id, o.reason) for o in rep10.outliers]
    shots, shot_note = _snapshots(dyn, rep10) if snapshots else ([], "not asked")
    save_figure_atomic(plot_fig10(enc_dyn, poses_dyn, outl, shots), out / "fig10.png")
    reasons: dict[str, int] = {}
    for o in rep10.outliers:
        key = o.reason.split(":")[0].split(" (")[0]
        reasons[key] = reasons.get(key, 0) + 1

    # ---------------------------------------------------------------- Fig. 11
    before = np.array(ref.column("encoders_before").to_pylist(), dtype=np.float64)
    after = np.array(ref.column("encoders").to_pylist(), dtype=np.float64)
    rec_ref = _records(ref)
    kin_view = ref.set_column(
        ref.schema.get_field_index("encoders"), "encoders", ref.column("encoders_before")
    )
    rep11 = cluster_table(kin_view)
    ids_ref = np.array(ref.column("sample_id").to_pylist())
    labels_before = np.full(len(ids_ref), -1)
    per_cluster = []
    for k, c in enumerate(rep11.clusters):
        member = np.isin(ids_ref, c.sample_ids)
        labels_before[member] = k
        s0, s1 = rms_spread(before[member]), rms_spread(after[member])
        per_cluster.append(
            {
                "resting_pose": c.resting_pose,
                "size": c.size,
                "purity": c.purity,
                "spread_before": s0,
                "spread_after": s1,
                "shrink": s0 / s1 if s1 > 0 else math.inf,
            }
        )
    sizes = np.array([c["size"] for c in per_cluster], dtype=np.float64)
    s_before = np.array([c["spread_before"] for c in per_cluster])
    s_after = np.array([c["spread_after"] for c in per_cluster])
    # Size-weighted RMS of the clusters' spreads, before over after.
    shrink = (
        float(math.sqrt(np.sum(sizes * s_before**2) / np.sum(sizes * s_after**2)))
        if per_cluster and np.sum(sizes * s_after**2) > 0
        else math.nan
    )
    energy = np.array(ref.column("energy").to_pylist(), dtype=np.float64)
    energy0 = np.array([r.get("energy_before", math.nan) for r in rec_ref], dtype=np.float64)
    raised = int(np.sum(energy > energy0 + 1e-12))
    offsets = np.array(
        [
            [*r["object_pose_before"][:2], 0.0] if "object_pose_before" in r else [0.0] * 3
            for r in rec_ref
        ]
    )
    poses_ref = resting_labels(ref)
    save_figure_atomic(
        plot_fig11(offsets, poses_ref, before, labels_before, after, shrink if shrink else 1.0),
        out / "fig11.png",
    )

    # ---------------------------------------------------------------- Fig. 12
    classes = sorted(set(poses_ref))
    lab = np.array([classes.index(p) for p in poses_ref])
    amb = {}
    for name, x in (("before", before), ("after", after)):
        pairs = label_overlaps(x, lab, n_neighbors=AMBIGUITY_NEIGHBORS, share=AMBIGUITY_SHARE)
        amb[name] = [
            {
                "classes": [classes[p["classes"][0]], classes[p["classes"][1]]],
                "overlap": p["overlap"],
                "flagged": p["flagged"],
                "example": int(ids_ref[p["example"]]),
            }
            for p in pairs
        ]
    from simplehands.tables.generators.barrett_kinematic import pose_in_hand

    pose_before = np.array(
        [pose_in_hand(ref_spec, r.get("object_pose_before", [np.nan] * 7)) for r in rec_ref]
    )
    pose_after = np.array(
        [pose_in_hand(ref_spec, r.get("object_pose_world", [np.nan] * 7)) for r in rec_ref]
    )
    dyn_ok = np.array(dyn.column("success").to_pylist(), dtype=bool)
    dyn_pose = np.array(
        [p if p is not None else [np.nan] * 7 for p in dyn.column("final_pose").to_pylist()]
    )
    errors: dict[str, dict[str, Any]] = {}
    err_after_by_class: dict[str, Any] = {}
    for name, x, poses in (("kinematic", before, pose_before), ("refined", after, pose_after)):
        _, nn = cKDTree(x).query(enc_dyn[dyn_ok], k=1)
        err = _pose_error_mm(poses[nn], dyn_pose[dyn_ok])
        by_class = {}
        for c in classes:
            sel = np.array([p == c for p in np.array(poses_dyn)[dyn_ok]])
            if sel.any():
                by_class[c] = {
                    "n": int(sel.sum()),
                    "median_mm": float(np.median(err[sel])),
                    "p90_mm": float(np.percentile(err[sel], 90)),
                }
                if name == "refined":
                    err_after_by_class[c] = err[sel]
        errors[name] = {"median_mm": float(np.median(err)), "by_class": by_class}
    outlines = []
    fingers = np.array([[0.0, 0.05], [0.025, -0.05], [-0.025, -0.05]])
    if amb["before"]:
        from scipy.spatial import ConvexHull

        from simplehands.geometry import make_object
        from simplehands.sim.objects_mjcf import quat_to_matrix

        top = amb["before"][0]
        a_row = int(np.nonzero(ids_ref == top["example"])[0][0])
        other = classes.index(
            top["classes"][1]
            if lab[a_row] == classes.index(top["classes"][0])
            else top["classes"][0]
        )
        cand = np.nonzero(lab == other)[0]
        b_row = int(cand[np.argmin(np.linalg.norm(before[cand] - before[a_row], axis=1))])
        pts = make_object("mug").hull_points()

        def top_view(pose: Any) -> Any:
            xy = (pts @ quat_to_matrix(pose[3:]).T + pose[:3])[:, :2]
            return xy[ConvexHull(xy).vertices]

        outlines.append(
            (
                f"read alike: {poses_ref[a_row]} (sample {ids_ref[a_row]}) vs "
                f"{poses_ref[b_row]} (sample {ids_ref[b_row]})",
                top_view(pose_before[a_row]),
                top_view(pose_before[b_row]),
            )
        )
    save_figure_atomic(plot_fig12(outlines, fingers, err_after_by_class), out / "fig12.png")

    summary = {
        "samples": samples,
        "seed": seed,
        "fig10": {
            "clusters": [c.to_dict() for c in rep10.clusters],
            "outliers": len(rep10.outliers),
            "outlier_reasons": reasons,
            "failed_captures": int((~dyn_ok).sum()),
            "snapshots": shot_note,
        },
        "fig11": {
            "kinematic_clusters": per_cluster,
            "kinematic_outliers": len(rep11.outliers),
            "shrink": shrink,
            "shrink_by_basin": basin_shrink(rec_ref, before, after),
            "energy_raised": raised,
            "mean_energy_change_J": float(np.nanmean(energy - energy0)),
        },
        "fig12": {"ambiguity": amb, "pose_error": errors},
        "seconds_tables": seconds_tables,
    }
    from simplehands._json import to_jsonable

    write_text_atomic(out / "section3.json", json.dumps(to_jsonable(summary), indent=2))
    return summary
