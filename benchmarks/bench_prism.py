"""Prism potential with derivatives: one vectorized call vs a plain Python loop.

Prints the ratio measured in one run on this machine, and how long the Fig. 9
minima search takes.
"""

from __future__ import annotations

import math
import platform
import time

import numpy as np

from simplehands.geometry.polygon import ConvexPolygon
from simplehands.stability.prism import PrismGrasp, evaluate
from simplehands.stability.prism_minima import find_minima


def loop_energy(grasp: PrismGrasp, q: np.ndarray) -> np.ndarray:
    """U by plain Python: per configuration, per finger, per edge (no numpy batching)."""
    verts = grasp.polygon.vertices.tolist()
    n_e = len(verts)
    out = []
    for x, y, psi in q.tolist():
        c, s = math.cos(psi), math.sin(psi)
        world = [(x + c * vx - s * vy, y + s * vx + c * vy) for vx, vy in verts]
        u_total = 0.0
        for (px, py), theta0 in zip(grasp.layout.pivots.tolist(), grasp.offsets, strict=True):
            ux, uy = -px / grasp.layout.palm_radius, -py / grasp.layout.palm_radius
            s_in, s_out = -math.inf, math.inf
            for k in range(n_e):
                ax, ay = world[k]
                bx, by = world[(k + 1) % n_e]
                nx, ny = by - ay, -(bx - ax)
                a = nx * ux + ny * uy
                b = nx * (ax - px) + ny * (ay - py)
                if a < 0:
                    s_in = max(s_in, b / a)
                elif a > 0:
                    s_out = min(s_out, b / a)
            theta = math.pi / 2
            if s_in <= s_out and s_out >= 0 and s_in >= 0:
                theta = min(math.atan2(s_in, grasp.height), theta0)
            u_total += 0.5 * (theta0 - theta) ** 2
        out.append(u_total)
    return np.array(out)


def main() -> None:
    grasp = PrismGrasp(ConvexPolygon.triangle_345())
    rng = np.random.default_rng(0)
    q = np.c_[rng.uniform(-1, 1, (20_000, 2)), rng.uniform(-math.pi, math.pi, 20_000)]
    t0 = time.perf_counter()
    st = evaluate(grasp, q)
    t_vec = time.perf_counter() - t0
    t0 = time.perf_counter()
    u_loop = loop_energy(grasp, q)
    t_loop = time.perf_counter() - t0
    ok = np.isfinite(st.energy)
    assert np.allclose(st.energy[ok], u_loop[ok], atol=1e-12)
    print(f"machine: {platform.processor() or platform.machine()}, {platform.python_version()}")
    print(
        f"20000 configurations: vectorized U + gradient + Hessian {t_vec * 1e3:.1f} ms,"
        f" plain-loop U only {t_loop * 1e3:.1f} ms: ratio {t_loop / t_vec:.1f}x"
    )
    t0 = time.perf_counter()
    res = find_minima(grasp, rng=np.random.default_rng(0), starts=200)
    print(
        f"find_minima (200 starts per face): {time.perf_counter() - t0:.2f} s,"
        f" {len(res.minima)} minima"
    )


if __name__ == "__main__":
    main()
