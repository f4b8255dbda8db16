"""Unsupervised clusters of a grasp table in sensor space, and their outliers (Fig. 10).

"Three clusters appear in the sensor space ... red points for the upright mug, green
points for the inverted mug, and blue points for the mug on its side ... Besides the
clusters, we observe some outliers, for example point G1 where one finger landed on the
handle instead of the body, and point B1 where capture failed" (Sec. 3.2).

:func:`cluster_table` clusters the encoder vectors **without labels** with scikit-learn's
HDBSCAN (density-based: it finds the number of clusters itself and leaves points of low
density as noise, which is exactly the outlier notion of the figure), each encoder first
put on unit variance over the table (:func:`standardized`). Only afterwards are
the labels read: each cluster's dominant resting pose, its purity (the share of its
grasps whose object rested in that pose) and its spread (RMS distance to its mean,
rad). Each noise point is explained from the simulator's record (the ``record`` column
of Barrett tables): a failed capture, a finger on the handle, or neither.
"""

from __future__ import annotations

import json
import math
from collections import Counter
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from simplehands.errors import ParameterError

#: Default smallest cluster: a twentieth of the table, at least 5 grasps. HDBSCAN merges
#: groups smaller than this into their neighbours or leaves them as noise. (measured) A
#: tenth was too coarse: on a 60-grasp mug table, 5 side grasps whose third finger had
#: wrapped after a TorqueSwitch trip form a tight group of their own, and with 6 as the
#: smallest cluster HDBSCAN merged them into the upright cluster (purity 76 %);
#: docs/guide/section3.md.
MIN_CLUSTER_SHARE = 0.05
MIN_CLUSTER_FLOOR = 5
#: Smallest encoder scale (rad) in :func:`standardized`: one step of a 12-bit joint
#: encoder (the Barrett's), below which a column's variation is quantization noise.
SCALE_FLOOR = 2.0 * math.pi / 4096.0


def standardized(enc: NDArray[np.float64]) -> NDArray[np.float64]:
    """Each encoder column over its standard deviation in the table (no labels used).

    Density clustering measures distance, and the Barrett's joints move by very
    different amounts (measured on 60-grasp mug tables): the spread joint, commanded
    to 0, reads 0.034-0.052 rad on a standing or inverted mug and 0-0.012 on a lying
    one (5th-95th percentiles), while a proximal joint varies by 0.1 rad within one
    pose. In radians the spread joint's signal is lost beside the proximal ones: side
    grasps whose third finger tripped read as upright ones, and a cluster was below
    90 % pure on 5 of 20 tables (lowest 57 %). On unit variance each joint weighs
    alike, and no cluster of the same 20 tables is below 91.7 %
    (docs/guide/section3.md). A column that varies by less than :data:`SCALE_FLOOR`
    is divided by that floor, so encoder noise is not blown up.
    """
    scale = np.maximum(enc.std(axis=0), SCALE_FLOOR)
    z: NDArray[np.float64] = (enc - enc.mean(axis=0)) / scale
    return z


@dataclass(frozen=True, slots=True)
class Cluster:
    """One cluster in sensor space.

    Attributes
    ----------
    size : int
    resting_pose : str
        The pose most of its grasps started in (``upright``, ``inverted``, ``side``).
    purity : float
        Share of its grasps in ``resting_pose``.
    spread : float, rad
        RMS distance of its encoder vectors to their mean.
    mean : (d,) float, rad
    sample_ids : (size,) int
    """

    size: int
    resting_pose: str
    purity: float
    spread: float
    mean: NDArray[np.float64]
    sample_ids: NDArray[np.int64]

    def to_dict(self) -> dict[str, Any]:
        return {
            "size": self.size,
            "resting_pose": self.resting_pose,
            "purity": self.purity,
            "spread": self.spread,
        }


@dataclass(frozen=True, slots=True)
class Outlier:
    """A grasp in no cluster, and why (from the simulator's record)."""

    sample_id: int
    reason: str
    resting_pose: str

    def to_dict(self) -> dict[str, Any]:
        return {"sample_id": self.sample_id, "reason": self.reason}


@dataclass(frozen=True, slots=True)
class ClusterReport:
    """The clusters and outliers of one table (:func:`cluster_table`)."""

    clusters: tuple[Cluster, ...]
    outliers: tuple[Outlier, ...]
    labels: NDArray[np.int64]
    sample_ids: NDArray[np.int64]
    min_cluster_size: int

    def to_dict(self) -> dict[str, Any]:
        """The JSON of ``localize clusters --json``."""
        return {
            "clusters": [c.to_dict() for c in self.clusters],
            "outliers": [o.to_dict() for o in self.outliers],
            "min_cluster_size": self.min_cluster_size,
        }


def rms_spread(x: NDArray[np.float64]) -> float:
    """RMS distance of the rows of ``x`` to their mean (0 for fewer than 2 rows)."""
    if len(x) < 2:
        return 0.0
    return float(math.sqrt(np.mean(np.sum((x - x.mean(axis=0)) ** 2, axis=1))))


def resting_labels(table: Any) -> list[str]:
    """Each row's resting pose: the record's label, else the class of the initial
    orientation (an axis-z object), else ``unknown``."""
    from simplehands.geometry.mug import mug_class

    names = table.column_names
    records = table.column("record").to_pylist() if "record" in names else [None] * len(table)
    inits = table.column("init_pose").to_pylist() if "init_pose" in names else [None] * len(table)
    out = []
    for rec, init in zip(records, inits, strict=True):
        label = json.loads(rec).get("resting_pose") if rec else None
        if label is None and init is not None and all(v == v for v in init[3:]):
            label = mug_class(init[3:])
        out.append(str(label) if label else "unknown")
    return out


def explain(record: dict[str, Any] | None, success: bool | None, status: str) -> str:
    """Why a grasp is an outlier, from what the simulator recorded.

    In order: a simulation that did not finish, a failed capture (the object stayed on
    the table when the hand lifted: the paper's B1), a finger on the handle (the paper's
    G1); otherwise what was recorded (the pose, the links on the object, the
    TorqueSwitch trips), marked as not explained by either cause.
    """
    if status != "ok":
        return f"the simulation {status}"
    if success is False:
        return "failed capture: the object did not come up with the lift"
    if not record:
        return "no simulator record (a measured row): low density in sensor space"
    if record.get("start_contact"):
        return "the open hand touched the object at the start (no clear placement found)"
    if "handle" in record.get("parts_touched", []):
        links = ", ".join(record.get("links_on_object", []))
        return f"finger on the handle (links on the mug: {links})"
    links = ", ".join(record.get("links_on_object", [])) or "none"
    broke = [str(i + 1) for i, b in enumerate(record.get("broke_away", [])) if b]
    trips = f"; TorqueSwitch tripped on finger {', '.join(broke)}" if broke else ""
    pose = record.get("resting_pose", "unknown")
    return f"no handle contact or failed capture: {pose} pose, links on the mug: {links}{trips}"


def cluster_table(
    table: Any,
    *,
    min_cluster_size: int | None = None,
    standardize: bool = True,
) -> ClusterReport:
    """Cluster a grasp table's encoders without labels; report clusters and outliers.

    Parameters
    ----------
    table : pyarrow.Table
        A grasp table (``simplehands.tables.storage.load``), any hand.
    min_cluster_size : int, optional
        HDBSCAN's smallest cluster; default ``max(5, 5 % of the rows)``.
    standardize : bool
        Cluster the encoders on unit variance (:func:`standardized`, the default) or
        in radians as they are (kept to compare the two).

    Returns
    -------
    ClusterReport
        Clusters sorted by size (largest first); outliers in sample order.
    """
    from sklearn.cluster import HDBSCAN

    status = table.column("status").to_pylist()
    ok = np.array([s == "ok" for s in status])
    enc_list = table.column("encoders").to_pylist()
    ids = np.array(table.column("sample_id").to_pylist(), dtype=np.int64)
    if not ok.any():
        raise ParameterError("table", "no ok rows", "a table with simulated or measured grasps")
    enc = np.array([e for e, k in zip(enc_list, ok, strict=True) if k], dtype=np.float64)
    if not np.all(np.isfinite(enc)):
        raise ParameterError("encoders", "non-finite values", "finite encoder readings")
    n = len(enc)
    mcs = (
        max(MIN_CLUSTER_FLOOR, round(MIN_CLUSTER_SHARE * n))
        if min_cluster_size is None
        else min_cluster_size
    )
    # The default may exceed a tiny table (fewer rows than the floor: all noise below);
    # a size the user gave must fit the table.
    bad = isinstance(mcs, bool) or not isinstance(mcs, int) or not 2 <= mcs <= max(2, n)
    if min_cluster_size is not None and bad:
        raise ParameterError("min_cluster_size", mcs, f"an integer in [2, {max(2, n)}]")
    labels = np.full(len(ids), -1, dtype=np.int64)
    if n >= mcs:
        labels[ok] = HDBSCAN(min_cluster_size=mcs, copy=True).fit_predict(
            standardized(enc) if standardize else enc
        )
    poses = resting_labels(table)
    records = table.column("record").to_pylist() if "record" in table.column_names else None
    success = table.column("success").to_pylist()
    clusters = []
    for k in sorted(set(labels[ok].tolist()) - {-1}):
        member = labels == k
        counts = Counter(p for p, m in zip(poses, member, strict=True) if m)
        dominant, top = counts.most_common(1)[0]
        x = np.array([e for e, m in zip(enc_list, member, strict=True) if m], dtype=np.float64)
        clusters.append(
            Cluster(
                size=int(member.sum()),
                resting_pose=dominant,
                purity=top / int(member.sum()),
                spread=rms_spread(x),
                mean=x.mean(axis=0),
                sample_ids=ids[member],
            )
        )
    clusters.sort(key=lambda c: -c.size)
    outliers = []
    for i in np.nonzero(labels == -1)[0]:
        rec = json.loads(records[i]) if records and records[i] else None
        outliers.append(Outlier(int(ids[i]), explain(rec, success[i], status[i]), poses[i]))
    return ClusterReport(tuple(clusters), tuple(outliers), labels, ids, int(mcs))
