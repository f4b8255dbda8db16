"""Sphere potential and Hessian throughput: vectorized batch vs a plain Python loop.

Evaluates U and its exact Hessian for a batch of 10^6 sphere positions (three line
fingers, r/R = 0.6, large offsets) with ``simplehands.stability.sphere``, and the same
quantities one position at a time with the ``math`` module on a subsample, in the same
run. Threads are pinned to one (OMP/OPENBLAS/MKL) so the numbers are per core.
Run: ``.venv/bin/python benchmarks/bench_sphere.py``.
"""

from __future__ import annotations

import os

for _var in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ[_var] = "1"

import math  # noqa: E402
import platform  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable  # noqa: E402

import numpy as np  # noqa: E402

from simplehands.stability.sphere import SphereGrasp, potential, potential_derivatives  # noqa: E402

N_BATCH = 1_000_000
N_LOOP = 20_000
RATIO = 0.6
ANGLES = (0.0, 2.0 * math.pi / 3.0, 4.0 * math.pi / 3.0)


def loop_potential(x: float, y: float, r: float) -> float:
    """U for one position: the paper's formula, plain Python."""
    u = 0.0
    for phi in ANGLES:
        c, s = math.cos(phi), math.sin(phi)
        a = 1.0 - (x * c + y * s)
        b = -x * s + y * c
        theta = (
            0.5 * math.pi
            - math.atan2(r, a)
            - math.atan2(math.sqrt(r * r - b * b), math.hypot(a, b))
        )
        d = 0.5 * math.pi - theta
        u += 0.5 * d * d
    return u


def loop_hessian(x: float, y: float, r: float) -> tuple[float, float, float]:
    """(Hxx, Hxy, Hyy) for one position, from the same closed-form derivatives."""
    hxx = hxy = hyy = 0.0
    for phi in ANGLES:
        c, s = math.cos(phi), math.sin(phi)
        a = 1.0 - (x * c + y * s)
        b = -x * s + y * c
        cc = r * r - b * b
        t = a * a + b * b
        ss = a * a + r * r
        q = math.sqrt(cc / t)
        theta = 0.5 * math.pi - math.atan2(r, a) - math.atan2(math.sqrt(cc), math.sqrt(t))
        d = 0.5 * math.pi - theta
        ta = (r + a * q) / ss
        tb = b / math.sqrt(cc * t)
        taa = ((q - a * a * q / t) * ss - 2.0 * a * (r + a * q)) / (ss * ss)
        tab = -a * b / (math.sqrt(cc) * t * math.sqrt(t))
        tbb = (cc * t - b * b * (cc - t)) / (cc * t) ** 1.5
        ja = (-c, -s)
        jb = (-s, c)
        g = (ta * ja[0] + tb * jb[0], ta * ja[1] + tb * jb[1])

        # Hessian of theta in the palm frame: J^T [[taa, tab], [tab, tbb]] J.
        h00 = taa * ja[0] * ja[0] + 2.0 * tab * ja[0] * jb[0] + tbb * jb[0] * jb[0]
        h01 = taa * ja[0] * ja[1] + tab * (ja[0] * jb[1] + jb[0] * ja[1]) + tbb * jb[0] * jb[1]
        h11 = taa * ja[1] * ja[1] + 2.0 * tab * ja[1] * jb[1] + tbb * jb[1] * jb[1]
        hxx += g[0] * g[0] - d * h00
        hxy += g[0] * g[1] - d * h01
        hyy += g[1] * g[1] - d * h11
    return hxx, hxy, hyy


REPEAT = 3


def best(fn: Callable[[], object]) -> float:
    """Shortest wall time of ``REPEAT`` calls, s."""
    times = []
    for _ in range(REPEAT):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def rate(n: int, seconds: float) -> float:
    return n / seconds


def main() -> None:
    rng = np.random.default_rng(2009)
    grasp = SphereGrasp.large_offsets(RATIO)
    # Positions inside the domain where all three fingers touch (|lateral| < r).
    rho = rng.uniform(0.0, 0.45, N_BATCH)
    phi = rng.uniform(0.0, 2.0 * math.pi, N_BATCH)
    xy = np.stack([rho * np.cos(phi), rho * np.sin(phi)], -1)

    potential(grasp, xy[:1000])  # warm up
    # Best of REPEAT runs: the machine is shared, and the minimum is the least noisy.
    t_pot = best(lambda: potential(grasp, xy))
    t_hess = best(lambda: potential_derivatives(grasp, xy))
    u = potential(grasp, xy)
    hess = potential_derivatives(grasp, xy)[2]

    sub = xy[:N_LOOP].tolist()
    t_pot_loop = best(lambda: [loop_potential(x, y, RATIO) for x, y in sub])
    t_hess_loop = best(lambda: [loop_hessian(x, y, RATIO) for x, y in sub])
    u_loop = [loop_potential(x, y, RATIO) for x, y in sub]
    h_loop = [loop_hessian(x, y, RATIO) for x, y in sub]

    # The two implementations must agree before their speeds mean anything.
    np.testing.assert_allclose(u[:N_LOOP], u_loop, rtol=1e-12, atol=1e-12)
    h = np.array(h_loop)
    np.testing.assert_allclose(hess[:N_LOOP, 0, 0], h[:, 0], rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(hess[:N_LOOP, 0, 1], h[:, 1], rtol=1e-9, atol=1e-9)

    print(
        f"machine: {platform.machine()}, {os.cpu_count()} cores, Python {platform.python_version()}"
    )
    print(f"threads pinned to 1; best of {REPEAT}; batch {N_BATCH:,}, loop {N_LOOP:,} positions")
    print(f"{'quantity':<12}{'batch /s':>14}{'loop /s':>14}{'speed-up':>10}")
    for name, tb, nl, tl in (
        ("potential", t_pot, N_LOOP, t_pot_loop),
        ("Hessian", t_hess, N_LOOP, t_hess_loop),
    ):
        rb, rl = rate(N_BATCH, tb), rate(nl, tl)
        print(f"{name:<12}{rb:>14.3g}{rl:>14.3g}{rb / rl:>9.1f}x")


if __name__ == "__main__":
    main()
