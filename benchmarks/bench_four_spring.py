"""Four-spring equilibria: vectorized subset enumeration against per-position loops.

Prints, from one run, the time per position of (a) the vectorized enumeration over
all positions and 2^N subsets at once, (b) the same enumeration in a plain Python loop
over positions and subsets, (c) scipy's bounded least squares (BVLS) per position,
and the ratios.
"""

from __future__ import annotations

import itertools
import math
import os
import platform
import time

import numpy as np
from scipy.optimize import lsq_linear

from simplehands.stability.four_spring import FourSpringHand, finger_bounds, solve_bounds

N_POS = 2000


def loop_enumeration(b: np.ndarray, kf: float, km: float, phi0: float) -> float:
    """Plain-Python enumeration for one position: the energy of the KKT subset."""
    best = math.inf
    for mask in itertools.product((False, True), repeat=len(b)):
        on = [bi for bi, m in zip(b, mask, strict=True) if m]
        off = [bi for bi, m in zip(b, mask, strict=True) if not m]
        phi = (kf * sum(on) + km * phi0) / (kf * len(on) + km)
        if all(phi > bi for bi in on) and all(phi <= bi for bi in off):
            best = 0.5 * kf * sum((bi - phi) ** 2 for bi in on) + 0.5 * km * (phi - phi0) ** 2
    return best


def bvls(b: np.ndarray, kf: float, km: float, phi0: float) -> float:
    n = len(b)
    a = np.zeros((n + 1, n + 1))
    a[:n, :n] = math.sqrt(kf) * np.eye(n)
    a[:n, n] = -math.sqrt(kf)
    a[n, n] = math.sqrt(km)
    d = np.zeros(n + 1)
    d[n] = math.sqrt(km) * phi0
    res = lsq_linear(a, d, bounds=(np.full(n + 1, -np.inf), np.append(b, np.inf)), method="bvls")
    return 0.5 * float(np.sum((a @ res.x - d) ** 2))


def main() -> None:
    rng = np.random.default_rng(0)
    hand = FourSpringHand.equally_spaced(1.0, 2.0)
    xy = rng.uniform(-0.6, 0.6, size=(N_POS, 2))
    b = finger_bounds(hand, xy)
    kf, km, phi0 = hand.finger_stiffness, hand.motor_stiffness, hand.motor_offset

    t0 = time.perf_counter()
    vec = solve_bounds(b, kf, km, phi0).energy
    t_vec = time.perf_counter() - t0
    t0 = time.perf_counter()
    loop = np.array([loop_enumeration(bi, kf, km, phi0) for bi in b])
    t_loop = time.perf_counter() - t0
    n_ref = 200
    t0 = time.perf_counter()
    ref = np.array([bvls(bi, kf, km, phi0) for bi in b[:n_ref]])
    t_ref = (time.perf_counter() - t0) * N_POS / n_ref

    assert np.allclose(vec, loop, atol=1e-12) and np.allclose(vec[:n_ref], ref, atol=1e-9)
    print(
        f"machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}"
    )
    print(f"{N_POS} positions, 3 fingers (8 subsets each)")
    print(f"vectorized enumeration : {1e6 * t_vec / N_POS:8.2f} us/position")
    print(f"python-loop enumeration: {1e6 * t_loop / N_POS:8.2f} us/position")
    print(f"scipy BVLS per position: {1e6 * t_ref / N_POS:8.2f} us/position")
    print(f"ratio loop / vectorized: {t_loop / t_vec:8.1f}")
    print(f"ratio BVLS / vectorized: {t_ref / t_vec:8.1f}")


if __name__ == "__main__":
    main()
