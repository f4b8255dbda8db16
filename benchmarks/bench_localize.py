"""Localizer queries: KD-tree against the brute-force scan, measured in one run.

Targets (issue 5): one query under 1 ms, 10^4 queries in a batch under 100 ms (the
kNN core and the whole Localizer), fitting on 10^5 rows under 10 s. Every ratio is
measured in the same run; the load average is printed because the machine is shared.
Run: ``python benchmarks/bench_localize.py``.
"""

from __future__ import annotations

import os

os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import platform
import time

import numpy as np

from simplehands.localize.knn import KDTreeClassifier


def brute_force_proba(X: np.ndarray, labels: np.ndarray, Q: np.ndarray, k: int) -> np.ndarray:
    """k nearest by a full scan of the table (argpartition), votes per class."""
    out = np.zeros((Q.shape[0], labels.max() + 1))
    for i, q in enumerate(Q):
        d = np.einsum("ij,ij->i", X - q, X - q)
        nearest = np.argpartition(d, k)[:k]
        out[i] = np.bincount(labels[nearest], minlength=out.shape[1]) / k
    return out


def best(fn, repeat: int = 5) -> float:  # type: ignore[no-untyped-def]
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    rng = np.random.default_rng(0)
    n, d, k = 100_000, 4, 10
    centers = rng.uniform(0, 1.5, size=(12, d))
    labels = rng.integers(0, 12, size=n)
    X = centers[labels] + 0.02 * rng.normal(size=(n, d))
    t_fit = best(lambda: KDTreeClassifier(n_neighbors=k).fit(X, labels), repeat=3)
    clf = KDTreeClassifier(n_neighbors=k).fit(X, labels)
    q1 = X[:1] + 0.001
    Q = X[rng.integers(0, n, size=10_000)] + 0.001
    t_single_checked = best(lambda: clf.predict_proba(q1), repeat=200)
    t_single_fast = best(lambda: clf.predict_proba_fast(q1), repeat=200)
    t_batch = best(lambda: clf.predict_proba_fast(Q))
    t_brute_single = best(lambda: brute_force_proba(X, labels, q1, k), repeat=20)
    t_brute_batch = best(lambda: brute_force_proba(X, labels, Q[:200], k), repeat=2) * 50
    agree = np.argmax(clf.predict_proba_fast(Q[:200]), 1) == np.argmax(
        brute_force_proba(X, labels, Q[:200], k), 1
    )
    print(f"machine: {platform.machine()} {platform.processor() or ''} cpus={os.cpu_count()}")
    print(f"load average at start: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")
    print(f"table: {n} rows x {d} encoder features, k={k}")
    print(f"fit (build KD-tree)          {t_fit * 1e3:9.1f} ms   (target < 10 s)")
    print(f"single query, checked        {t_single_checked * 1e6:9.1f} us   (target < 1 ms)")
    print(f"single query, fast path      {t_single_fast * 1e6:9.1f} us")
    print(
        f"single query, brute force    {t_brute_single * 1e6:9.1f} us   "
        f"ratio {t_brute_single / t_single_fast:6.1f}x"
    )
    print(f"10^4 batch                   {t_batch * 1e3:9.1f} ms   (target < 100 ms)")
    print(
        f"10^4 batch, brute force      {t_brute_batch * 1e3:9.1f} ms   "
        f"ratio {t_brute_batch / t_batch:6.1f}x  (extrapolated from 200)"
    )
    print(f"agreement with brute force on 200 queries: {agree.mean():.3f}")
    full_localizer(rng)


def brute_force_localize(
    X: np.ndarray, counts: np.ndarray, classes: np.ndarray, Q: np.ndarray, k: int
) -> tuple[np.ndarray, np.ndarray]:
    """Count and pose class of every query by full scans of the table (no tree)."""
    single = np.nonzero(counts == 1)[0]
    count = np.zeros(Q.shape[0], dtype=np.int64)
    pose_class = np.full(Q.shape[0], -1, dtype=np.int64)
    labels = np.unique(classes[single])
    for i, q in enumerate(Q):
        d = np.einsum("ij,ij->i", X - q, X - q)
        count[i] = np.argmax(np.bincount(counts[np.argpartition(d, k)[:k]], minlength=3))
        if count[i] == 1:
            near = single[np.argpartition(d[single], k)[:k]]
            votes = (classes[near][:, None] == labels).sum(axis=0)
            pose_class[i] = labels[np.argmax(votes)]
    return count, pose_class


def full_localizer(rng: np.random.Generator) -> None:
    """The whole Localizer (count + pose class + pose + calibration) on 10^5 grasps."""
    from simplehands.geometry.catalog import make_object
    from simplehands.geometry.rotations import quat_from_axis_angle
    from simplehands.localize.localizer import Localizer, LocalizerSettings

    n = 100_000
    kinds = rng.integers(0, 8, size=n)  # 0: none held, 1: two held, 2..7: six poses
    centers = rng.uniform(0.3, 1.4, size=(8, 3))
    X = centers[kinds] + 0.01 * rng.normal(size=(n, 3))
    held = np.where(kinds == 0, 0, np.where(kinds == 1, 2, 1))
    axes = rng.normal(size=(8, 3))
    quats = np.array([quat_from_axis_angle(a, 1.0) for a in axes])
    poses = np.concatenate([0.002 * rng.normal(size=(n, 3)), quats[kinds]], axis=1)
    sym = make_object("prism345").symmetry
    settings = LocalizerSettings(use_actuator=False)
    model = Localizer.from_settings(settings, sym)
    t_fit = best(lambda: model.fit(X, held, poses), repeat=1)
    Q = X[:10_000]
    t_one = best(lambda: model.localize(Q[:1]), repeat=50)
    t_batch = best(lambda: model.localize(Q), repeat=5)
    # The part of the old path that the shared query removed: a second tree query of
    # every row, over the single-object grasps.
    trees = model.trees
    assert trees.class_clf is not None
    t_count_query = best(lambda: trees.count_clf._neighbors(Q))
    t_class_query = best(lambda: trees.class_clf._neighbors(Q))  # type: ignore[union-attr]
    k = settings.n_neighbors
    t_brute = (
        best(lambda: brute_force_localize(X, model.counts_, model.pose_classes_, Q[:200], k), 2)
        * 50
    )
    count_bf, class_bf = brute_force_localize(X, model.counts_, model.pose_classes_, Q[:200], k)
    pred = model.localize(Q[:200])
    agree = np.mean((pred.count == count_bf) & (pred.pose_class == class_bf))
    print(f"Localizer fit, 10^5 rows (classes, 5-fold calibration) {t_fit:7.2f} s (target < 10 s)")
    print(f"Localizer predict, one grasp      {t_one * 1e3:9.2f} ms   (target < 1 ms)")
    print(f"Localizer predict, 10^4 batch     {t_batch * 1e3:9.1f} ms   (target < 100 ms)")
    print(
        f"  of which the count-tree query   {t_count_query * 1e3:9.1f} ms   "
        f"(the old second, class-tree query: {t_class_query * 1e3:.1f} ms more)"
    )
    print(
        f"Localizer 10^4, brute-force scan  {t_brute * 1e3:9.1f} ms   "
        f"ratio {t_brute / t_batch:6.1f}x  (extrapolated from 200)"
    )
    print(f"agreement (count and class) with the brute-force scan on 200: {agree:.3f}")
    print(f"load average during the run: {' '.join(f'{v:.2f}' for v in os.getloadavg())}")


if __name__ == "__main__":
    main()
