"""Figs. 11 and 12 of Section 3: the kinematic table, its refinement, pose ambiguity and
the predicted pose (see :mod:`simplehands.tasks.section3`)."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from simplehands._atomic import save_figure_atomic
from simplehands.localize.clusters import rms_spread

#: Neighbours that vote in the ambiguity measure (Fig. 12).
AMBIGUITY_NEIGHBORS = 9
AMBIGUITY_SHARE = 0.25
#: Where the fingers touch the mug in the top views of Fig. 12 (hand frame, m).
FINGERS_XY = np.array([[0.0, 0.05], [0.025, -0.05], [-0.025, -0.05]])


@dataclass(frozen=True)
class KinematicTable:
    """The refine table's grasps before (kinematic) and after refinement."""

    before: np.ndarray  # (n, 7) encoders of the kinematic grasps, rad
    after: np.ndarray  # (n, 7) encoders after refinement, rad
    records: list[dict[str, Any]]
    ids: np.ndarray  # (n,) sample ids
    poses: list[str]  # resting-pose class of each row


def records_of(table: Any) -> list[dict[str, Any]]:
    """The ``record`` column of a table, parsed."""
    return [json.loads(r) if r else {} for r in table.column("record").to_pylist()]


def basin_keys(records: list[dict[str, Any]]) -> list[str]:
    """Each row's basin: the rest it started in (the body axis that points down, to
    0.1) and its TorqueSwitch state."""
    from simplehands.geometry.rotations import quat_conjugate, quat_rotate

    keys = []
    for r in records:
        q = r.get("object_pose_before", [math.nan] * 7)[3:]
        down = np.round(quat_rotate(quat_conjugate(q), [0.0, 0.0, -1.0]), 1) + 0.0
        keys.append(f"{down.tolist()} {[bool(b) for b in r.get('broke_away', [])]}")
    return keys


def label_shrink(labels: Any, before: Any, after: Any) -> float:
    """Size-weighted RMS spread before over after within each label's rows."""
    labels = np.asarray(labels)
    groups = []
    for lab in sorted(set(labels.tolist())):
        m = labels == lab
        groups.append(
            {
                "size": int(m.sum()),
                "spread_before": rms_spread(before[m]),
                "spread_after": rms_spread(after[m]),
            }
        )
    return _weighted_shrink(groups)


def between_share(labels: Any, basins: list[str], after: Any) -> float:
    """Over the rows with a label >= 0: the share of their squared refined spread about
    their label's mean that lies between the means of the basins within each label
    (the law of total variance)."""
    labels, keys = np.asarray(labels), np.asarray(basins)
    total = between = 0.0
    for lab in set(labels.tolist()) - {-1}:
        m = labels == lab
        mean = after[m].mean(axis=0)
        total += float(np.sum((after[m] - mean) ** 2))
        for key in set(keys[m].tolist()):
            mk = m & (keys == key)
            between += int(mk.sum()) * float(np.sum((after[mk].mean(axis=0) - mean) ** 2))
    return between / total if total > 0 else math.nan


def _per_group(clusters: Any, ids: Any, before: Any, after: Any) -> list[dict[str, Any]]:
    """Each cluster's members' spread before and after refinement."""
    out = []
    for c in clusters:
        member = np.isin(ids, c.sample_ids)
        s0, s1 = rms_spread(before[member]), rms_spread(after[member])
        out.append(
            {
                "resting_pose": c.resting_pose,
                "size": c.size,
                "purity": c.purity,
                "spread_before": s0,
                "spread_after": s1,
                "shrink": s0 / s1 if s1 > 0 else math.inf,
            }
        )
    return out


def basin_shrink(
    records: list[dict[str, Any]], before: Any, after: Any, *, min_size: int = 3
) -> dict[str, Any]:
    """Within-basin shrink of a refined table: rows share a basin when they started in
    the same rest (the body axis that points down, to 0.1) with the same TorqueSwitch
    state. Groups of at least ``min_size`` rows; size-weighted RMS spread before over
    after (docs/derivations/barrett-refine.md)."""

    keys = basin_keys(records)
    groups, num, den = [], 0.0, 0.0
    for key in sorted(set(keys)):
        member = np.array([k == key for k in keys])
        if member.sum() < min_size:
            continue
        s0, s1 = rms_spread(before[member]), rms_spread(after[member])
        groups.append({"basin": key, "size": int(member.sum()), "before": s0, "after": s1})
        num, den = num + member.sum() * s0**2, den + member.sum() * s1**2
    return {"shrink": math.sqrt(num / den) if den > 0 else math.nan, "basins": groups}


def fig11(ref: Any, out: Path) -> tuple[dict[str, Any], KinematicTable]:
    """Fig. 11 (``fig11.png``): the kinematic grasps clustered, the same grasps refined;
    the numbers and the table's grasps for Fig. 12."""
    import pyarrow as pa

    from simplehands.localize.clusters import cluster_table, resting_labels
    from simplehands.plots.section3 import plot_fig11

    # A start that touched the open hand (no clear placement found) is no grasp: its
    # fingers never closed, it reads all zeros, and it sat in a cluster of its own or
    # inflated a side cluster's refined spread (3 rows of seed 0's 60). Figs. 11-12
    # take the grasped rows, told by the table's own ``success``, not by a pose label.
    grasped = np.array(ref.column("success").to_pylist(), dtype=bool)
    not_grasped = int((~grasped).sum())
    if grasped.any():  # a tiny table with no grasp at all is drawn as it is
        ref = ref.filter(pa.array(grasped))
    before = np.array(ref.column("encoders_before").to_pylist(), dtype=np.float64)
    after = np.array(ref.column("encoders").to_pylist(), dtype=np.float64)
    rec_ref = records_of(ref)
    kin_view = ref.set_column(
        ref.schema.get_field_index("encoders"), "encoders", ref.column("encoders_before")
    )
    rep11 = cluster_table(kin_view)
    ids_ref = np.array(ref.column("sample_id").to_pylist())
    labels_before = np.full(len(ids_ref), -1)
    for k, c in enumerate(rep11.clusters):
        labels_before[np.isin(ids_ref, c.sample_ids)] = k
    per_cluster = _per_group(rep11.clusters, ids_ref, before, after)
    shrink = _weighted_shrink(per_cluster)
    energy = np.array(ref.column("energy").to_pylist(), dtype=np.float64)
    energy0 = np.array([r.get("energy_before", math.nan) for r in rec_ref], dtype=np.float64)
    offsets = np.array(
        [
            [*r["object_pose_before"][:2], 0.0] if "object_pose_before" in r else [0.0] * 3
            for r in rec_ref
        ]
    )
    poses_ref = resting_labels(ref)
    basins = basin_keys(rec_ref)
    by_refined = _per_group(cluster_table(ref).clusters, ids_ref, before, after)
    save_figure_atomic(
        plot_fig11(
            offsets,
            poses_ref,
            before,
            labels_before,
            after,
            shrink if shrink else 1.0,
            _weighted_shrink(by_refined),
        ),
        out / "fig11.png",
    )
    summary = {
        "kinematic_clusters": per_cluster,
        "kinematic_outliers": len(rep11.outliers),
        "not_grasped": not_grasped,
        "shrink": shrink,
        "shrink_by_basin": basin_shrink(rec_ref, before, after),
        # The same shrink within the refined table's own clusters (found without
        # labels on the refined encoders) and within each resting-pose class.
        "refined_clusters": by_refined,
        "shrink_by_refined_cluster": _weighted_shrink(by_refined),
        "shrink_by_class": label_shrink(poses_ref, before, after),
        # Of the refined spread within each kinematic cluster, the share between the
        # basins its members went to (1: they collapsed into distinct wells).
        "between_basin_share": between_share(labels_before, basins, after),
        "energy_raised": int(np.sum(energy > energy0 + 1e-12)),
        "mean_energy_change_J": float(np.nanmean(energy - energy0)),
    }
    return summary, KinematicTable(before, after, rec_ref, ids_ref, list(poses_ref))


def _weighted_shrink(per_cluster: list[dict[str, Any]]) -> float:
    """Size-weighted RMS of the clusters' spreads, before over after."""
    sizes = np.array([c["size"] for c in per_cluster], dtype=np.float64)
    s_before = np.array([c["spread_before"] for c in per_cluster])
    s_after = np.array([c["spread_after"] for c in per_cluster])
    if not per_cluster or np.sum(sizes * s_after**2) <= 0:
        return math.nan
    return float(math.sqrt(np.sum(sizes * s_before**2) / np.sum(sizes * s_after**2)))


def fig12(dyn: Any, ref_spec: Any, kin: KinematicTable, out: Path) -> dict[str, Any]:
    """Fig. 12 (``fig12.png``): pose ambiguity before and after refinement, and the pose
    each table predicts for the dynamic grasps against the pose they reached."""
    from simplehands.plots.section3 import plot_fig12
    from simplehands.tables.generators.barrett_kinematic import pose_in_hand

    classes = sorted(set(kin.poses))
    lab = np.array([classes.index(p) for p in kin.poses])
    amb = _ambiguity(kin, classes, lab)
    pose_before = np.array(
        [pose_in_hand(ref_spec, r.get("object_pose_before", [np.nan] * 7)) for r in kin.records]
    )
    pose_after = np.array(
        [pose_in_hand(ref_spec, r.get("object_pose_world", [np.nan] * 7)) for r in kin.records]
    )
    errors, err_after_by_class = _pose_errors(dyn, kin, classes, pose_before, pose_after)
    outlines = _outlines(amb["before"], kin, classes, lab, pose_before)
    save_figure_atomic(plot_fig12(outlines, FINGERS_XY, err_after_by_class), out / "fig12.png")
    return {"ambiguity": amb, "pose_error": errors}


def _ambiguity(kin: KinematicTable, classes: list[str], lab: np.ndarray) -> dict[str, Any]:
    from simplehands.localize.ambiguity import label_overlaps

    amb = {}
    for name, x in (("before", kin.before), ("after", kin.after)):
        pairs = label_overlaps(x, lab, n_neighbors=AMBIGUITY_NEIGHBORS, share=AMBIGUITY_SHARE)
        amb[name] = [
            {
                "classes": [classes[p["classes"][0]], classes[p["classes"][1]]],
                "overlap": p["overlap"],
                "flagged": p["flagged"],
                "example": int(kin.ids[p["example"]]),
            }
            for p in pairs
        ]
    return amb


def _pose_errors(
    dyn: Any,
    kin: KinematicTable,
    classes: list[str],
    pose_before: np.ndarray,
    pose_after: np.ndarray,
) -> tuple[dict[str, dict[str, Any]], dict[str, Any]]:
    """Position error (mm) of the nearest table grasp's pose for every captured dynamic
    grasp, per table and resting class; and the refined table's errors by class."""
    from scipy.spatial import cKDTree

    from simplehands.localize.clusters import resting_labels

    enc_dyn = np.array(dyn.column("encoders").to_pylist(), dtype=np.float64)
    poses_dyn = np.array(resting_labels(dyn))
    dyn_ok = np.array(dyn.column("success").to_pylist(), dtype=bool)
    dyn_pose = np.array(
        [p if p is not None else [np.nan] * 7 for p in dyn.column("final_pose").to_pylist()]
    )
    errors: dict[str, dict[str, Any]] = {}
    err_after_by_class: dict[str, Any] = {}
    for name, x, poses in (
        ("kinematic", kin.before, pose_before),
        ("refined", kin.after, pose_after),
    ):
        dist, nn = cKDTree(x).query(enc_dyn[dyn_ok], k=1)
        err = 1e3 * np.linalg.norm(poses[nn][:, :3] - dyn_pose[dyn_ok][:, :3], axis=1)
        table_class = np.array(kin.poses)[nn]
        by_class = {}
        for c in classes:
            sel = np.array([p == c for p in poses_dyn[dyn_ok]])
            if sel.any():
                own = np.array([p == c for p in kin.poses])
                by_class[c] = {
                    "n": int(sel.sum()),
                    "median_mm": float(np.median(err[sel])),
                    "p90_mm": float(np.percentile(err[sel], 90)),
                    # Where the mug sits in the hand frame (mean x, y, mm): in the
                    # dynamic grasps and in the table's grasps of the class.
                    "dynamic_xy_mm": (1e3 * dyn_pose[dyn_ok][sel, :2].mean(axis=0)).tolist(),
                    "table_xy_mm": (1e3 * poses[own, :2].mean(axis=0)).tolist(),
                }
                if name == "refined":
                    err_after_by_class[c] = err[sel]
        errors[name] = {
            "median_mm": float(np.median(err)),
            # The share of dynamic grasps whose nearest table grasp is of their class,
            # and how far (rad) that nearest reading is.
            "class_right": float(np.mean(table_class == poses_dyn[dyn_ok])),
            "median_encoder_distance": float(np.median(dist)),
            "by_class": by_class,
        }
    return errors, err_after_by_class


def _outlines(
    overlaps: list[dict[str, Any]],
    kin: KinematicTable,
    classes: list[str],
    lab: np.ndarray,
    pose_before: np.ndarray,
) -> list[tuple[str, Any, Any]]:
    """The most overlapping pair of kinematic grasps drawn as two mug outlines (top
    view, hand frame) that read alike; none when no pair overlaps."""
    if not overlaps:
        return []
    from scipy.spatial import ConvexHull

    from simplehands.geometry.mug import Mug
    from simplehands.sim.objects_mjcf import quat_to_matrix

    top = overlaps[0]
    a_row = int(np.nonzero(kin.ids == top["example"])[0][0])
    other = classes.index(
        top["classes"][1] if lab[a_row] == classes.index(top["classes"][0]) else top["classes"][0]
    )
    cand = np.nonzero(lab == other)[0]
    b_row = int(cand[np.argmin(np.linalg.norm(kin.before[cand] - kin.before[a_row], axis=1))])
    pts = Mug().hull_points()  # the catalog's "mug" is the default Mug

    def top_view(pose: Any) -> Any:
        xy = (pts @ quat_to_matrix(pose[3:]).T + pose[:3])[:, :2]
        return xy[ConvexHull(xy).vertices]

    title = (
        f"read alike: {kin.poses[a_row]} (sample {kin.ids[a_row]}) vs "
        f"{kin.poses[b_row]} (sample {kin.ids[b_row]})"
    )
    return [(title, top_view(pose_before[a_row]), top_view(pose_before[b_row]))]
