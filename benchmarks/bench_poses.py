"""Pose comparison modulo symmetry: vectorized calls against per-pose loops.

Prints, from one run, the time per pose pair of ``pose_error`` and ``canonical_quat``
(a) vectorized over all pairs at once, (b) called once per pair in a Python loop, and
(c) for the cylinder, the brute-force minimum over 360 sampled group elements that
the closed form replaces; and the ratios.
"""

from __future__ import annotations

import os
import platform
import time

import numpy as np

from simplehands.geometry import make_object, make_pose, pose_error
from simplehands.geometry.poses import canonical_quat
from simplehands.geometry.rotations import quat_angle_between, quat_multiply, random_quat

N = 5000


def _timed(fn: object) -> float:
    t0 = time.perf_counter()
    fn()  # type: ignore[operator]
    return time.perf_counter() - t0


def main() -> None:
    rng = np.random.default_rng(0)
    a = make_pose(rng.uniform(-0.1, 0.1, (N, 3)), random_quat(N, rng=rng))
    b = make_pose(rng.uniform(-0.1, 0.1, (N, 3)), random_quat(N, rng=rng))
    print(
        f"machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}"
    )
    print(f"{N} pose pairs; times in us per pair")
    for name in ("box", "cylinder"):
        group = make_object(name).symmetry
        t_vec = _timed(lambda g=group: pose_error(a, b, g))
        t_loop = _timed(lambda g=group: [pose_error(a[i], b[i], g) for i in range(N)])
        t_can = _timed(lambda g=group: canonical_quat(a[:, 3:], g))
        t_can_loop = _timed(lambda g=group: [canonical_quat(a[i, 3:], g) for i in range(N)])
        print(f"{name} ({group.label})")
        print(f"  pose_error vectorized    : {1e6 * t_vec / N:8.2f}")
        print(f"  pose_error loop          : {1e6 * t_loop / N:8.2f}  ratio {t_loop / t_vec:6.1f}")
        print(f"  canonical_quat vectorized: {1e6 * t_can / N:8.2f}")
        print(
            f"  canonical_quat loop      : {1e6 * t_can_loop / N:8.2f}"
            f"  ratio {t_can_loop / t_can:6.1f}"
        )
        if group.continuous == "so2":
            elems = group.sample(180)  # 360 elements with the flip
            n_bf = 500

            def brute(elems: np.ndarray = elems, n_bf: int = n_bf) -> None:
                qb = quat_multiply(b[:n_bf, None, 3:], elems[None])
                quat_angle_between(a[:n_bf, None, 3:], qb).min(axis=1)

            t_bf = _timed(brute) * N / n_bf
            print(f"  brute force (360 elems)  : {1e6 * t_bf / N:8.2f}  ratio {t_bf / t_vec:6.1f}")


if __name__ == "__main__":
    main()
