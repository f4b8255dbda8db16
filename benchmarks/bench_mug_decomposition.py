"""The mug's exact convex decomposition against CoACD on the same solid.

Run as a script (``python benchmarks/bench_mug_decomposition.py [OUT.json]``). Both are
measured in one run on the same cup (the mug without its handle: CoACD needs one closed
manifold surface, and the revolved cup is one):

1. ``geometry.mug.Mug`` with no handle parts counted: its 16 wall wedges and bottom, the
   time to build them and their volume against the closed form of the polygonal cup;
2. CoACD (its default threshold, as ``geometry.mesh`` uses it) on the cup's closed
   triangle surface: time, part count, and the volume of the union of its hulls (the
   hulls overlap little; their summed volume is what a simulator's contacts see);
3. with ``--sweep``: CoACD under several settings (threshold, preprocess resolution,
   most hulls; the rest as ``geometry.mesh.COACD_SEARCH``) on two inputs, the closed cup
   and the whole mug as a user's broken file gives it to ``mesh:PATH`` (its 23 convex
   parts in one surface soup with a hole, merged as ``geometry.mesh`` merges it): time,
   parts and summed hull volume against the solid's.

Prints and writes one JSON object.
"""

from __future__ import annotations

import json
import math
import platform
import sys
import time

import numpy as np

from _provenance import provenance


def cup_surface(mug: object, n: int) -> tuple[np.ndarray, np.ndarray]:
    """A closed triangle surface of the polygonal cup (the mug without its handle)."""
    h, t = mug.height, mug.wall  # type: ignore[attr-defined]
    ro0, ro1 = mug.bottom_radius, mug.top_radius  # type: ignore[attr-defined]
    ri0, ri1 = ro0 - t, ro1 - t
    ri_t = ri0 + (ri1 - ri0) * t / h
    # Profile (r, z) going round the cross-section: outer bottom, outer rim, inner rim,
    # inner bottom, centre of the inner bottom, centre of the outer bottom.
    profile = [(ro0, 0.0), (ro1, h), (ri1, h), (ri_t, t)]
    ang = 2.0 * math.pi * (np.arange(n) + 0.5) / n
    verts = [(r * math.cos(a), r * math.sin(a), z) for r, z in profile for a in ang]
    verts += [(0.0, 0.0, t), (0.0, 0.0, 0.0)]
    top_c, bot_c = len(verts) - 2, len(verts) - 1
    faces = []
    m = len(profile)
    for j in range(m - 1):
        for i in range(n):
            a, b = j * n + i, j * n + (i + 1) % n
            c, d = (j + 1) * n + (i + 1) % n, (j + 1) * n + i
            faces += [(a, b, c), (a, c, d)]
    inner = (m - 1) * n
    for i in range(n):  # inner bottom disk and outer bottom disk
        faces.append((inner + i, inner + (i + 1) % n, top_c))
        faces.append(((i + 1) % n, i, bot_c))
    return np.array(verts), np.array(faces)


#: The settings compared by ``--sweep``: (threshold, preprocess_resolution, max hulls).
SWEEP = (
    (0.05, 30, 32),
    (0.05, 50, 32),
    (0.05, 80, 32),
    (0.05, 50, 64),
    (0.03, 50, 64),
)


def broken_mug(mug: object) -> tuple[np.ndarray, np.ndarray, float]:
    """The mug as ``tests/tables/test_barrett_generators.py`` breaks it: its convex parts
    concatenated into one surface with two triangles removed, vertices merged; and the
    solid's volume (m^3)."""
    import trimesh

    from simplehands.geometry.mug import convex_mass_properties

    parts = [np.asarray(s.vertices, dtype=np.float64) for s in mug.shapes()]  # type: ignore[attr-defined]
    joined = trimesh.util.concatenate([trimesh.Trimesh(vertices=p).convex_hull for p in parts])
    soup = trimesh.Trimesh(joined.vertices, joined.faces[2:], process=True)
    volume = sum(convex_mass_properties(p)[0] for p in parts)
    return np.asarray(soup.vertices), np.asarray(soup.faces), float(volume)


def sweep(inputs: dict[str, tuple[np.ndarray, np.ndarray, float]]) -> list[dict[str, object]]:
    """CoACD under each of :data:`SWEEP` on each input; CPU and wall seconds in one run."""
    import coacd
    import trimesh

    from simplehands.geometry.mesh import COACD_SEARCH

    rows: list[dict[str, object]] = []
    for name, (verts, faces, volume) in inputs.items():
        for threshold, prep, most in SWEEP:
            settings = {**COACD_SEARCH, "preprocess_resolution": prep}
            t0, c0 = time.perf_counter(), time.process_time()
            parts = coacd.run_coacd(
                coacd.Mesh(verts, faces), threshold=threshold, max_convex_hull=most, **settings
            )
            wall, cpu = time.perf_counter() - t0, time.process_time() - c0
            v = sum(float(trimesh.convex.convex_hull(p[0]).volume) for p in parts)
            rows.append(
                {
                    "input": name,
                    "threshold": threshold,
                    "preprocess_resolution": prep,
                    "max_convex_hull": most,
                    "parts": len(parts),
                    "cpu_seconds": cpu,
                    "wall_seconds": wall,
                    "volume_rel_error": v / volume - 1.0,
                }
            )
            print(json.dumps(rows[-1]), file=sys.stderr, flush=True)
    return rows


def main(*, with_sweep: bool = False) -> dict[str, object]:
    import coacd
    import trimesh

    from simplehands.geometry.mug import Mug, convex_mass_properties

    t0 = time.perf_counter()
    mug = Mug()
    t_exact = time.perf_counter() - t0
    cup_parts = mug.shapes()[: mug.n_body_parts]
    v_exact = sum(convex_mass_properties(s.vertices)[0] for s in cup_parts)
    verts, faces = cup_surface(mug, mug.n_wall)
    surface = trimesh.Trimesh(verts, faces, process=True)
    trimesh.repair.fix_normals(surface)
    v_surface = float(abs(surface.volume))
    coacd.set_log_level("error")
    t0 = time.perf_counter()
    parts = coacd.run_coacd(coacd.Mesh(surface.vertices, surface.faces), threshold=0.05)
    t_coacd = time.perf_counter() - t0
    v_coacd = sum(float(trimesh.convex.convex_hull(p[0]).volume) for p in parts)
    result = {
        "benchmark": "bench_mug_decomposition",
        "provenance": provenance(),
        "machine": platform.platform(),
        "watertight_surface": bool(surface.is_watertight),
        "exact": {
            "parts": len(cup_parts),
            "seconds": t_exact,
            "volume_rel_error": v_exact / v_surface - 1.0,
        },
        "coacd": {
            "parts": len(parts),
            "seconds": t_coacd,
            "volume_rel_error": v_coacd / v_surface - 1.0,
        },
        "speedup": t_coacd / t_exact,
    }
    if with_sweep:
        result["sweep"] = sweep(
            {
                "closed_cup": (np.asarray(surface.vertices), np.asarray(surface.faces), v_surface),
                "broken_mug": broken_mug(mug),
            }
        )
    return result


if __name__ == "__main__":
    args = [a for a in sys.argv[1:] if a != "--sweep"]
    res = main(with_sweep="--sweep" in sys.argv[1:])
    text = json.dumps(res, indent=2)
    print(text)
    if args:
        with open(args[0], "w", encoding="utf-8") as f:
            f.write(text + "\n")
