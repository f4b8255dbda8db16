"""Convex decomposition of a mesh part: quality against time for CoACD settings.

Run as a script; it writes one JSON object (``--out``)::

    python benchmarks/bench_mesh.py --out mesh.json

The part is a closed, non-convex 5 cm blob of about 2,500 triangles (a UV sphere whose
radius has six dents, :func:`blob`). For every setting it records CoACD's CPU and wall
time, the number of convex parts, and two volume errors from 20,000 points drawn in
the bounding box (seeded), inside the part when nearer its centre than its analytic
surface: ``missed`` is the fraction of the part's volume that no
convex piece covers, ``excess`` the volume the pieces cover outside the part, as a
fraction of the part's volume. A grasp only feels the surface, so both matter; each
point's error is one sample, so they are good to about +-1 % of the volume.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
from pathlib import Path
from typing import Any

import numpy as np

from _provenance import provenance

RADIUS = 0.025  # m: a 5 cm part


def blob_radius(directions: np.ndarray) -> np.ndarray:
    """The blob's surface radius (m) along unit ``directions`` (n, 3)."""
    theta = np.arccos(np.clip(directions[:, 2], -1, 1))
    phi = np.arctan2(directions[:, 1], directions[:, 0])
    dents = 0.25 * np.sin(theta) ** 2 * np.cos(3 * phi) ** 2 + 0.15 * np.cos(2 * theta) ** 2
    return np.asarray(RADIUS * (1.0 - dents))


def blob() -> Any:
    """A closed 5 cm part of 2,496 triangles with six dents (non-convex)."""
    import trimesh

    m = trimesh.creation.uv_sphere(radius=1.0, count=[26, 26])
    v = m.vertices / np.linalg.norm(m.vertices, axis=1, keepdims=True)
    return trimesh.Trimesh(vertices=v * blob_radius(v)[:, None], faces=m.faces, process=True)


SETTINGS: dict[str, dict[str, Any]] = {
    "coacd-default (before)": {"threshold": 0.05},
    "fast": {
        "threshold": 0.05,
        "preprocess_resolution": 30,
        "resolution": 1000,
        "mcts_nodes": 10,
        "mcts_iterations": 60,
        "mcts_max_depth": 2,
    },
    "fast-coarse": {
        "threshold": 0.08,
        "preprocess_resolution": 30,
        "resolution": 1000,
        "mcts_nodes": 10,
        "mcts_iterations": 40,
        "mcts_max_depth": 2,
    },
}


def quality(mesh: Any, parts: list[np.ndarray], n: int = 20_000) -> dict[str, float]:
    from scipy.spatial import ConvexHull

    rng = np.random.default_rng(0)
    lo, hi = mesh.bounds
    pts = rng.uniform(lo, hi, size=(n, 3))
    box = float(np.prod(hi - lo))
    # Inside the part: nearer the centre than its surface (the blob is star-shaped).
    norm = np.linalg.norm(pts, axis=1)
    inside = norm < blob_radius(pts / norm[:, None])
    covered = np.zeros(n, bool)
    for p in parts:
        eq = ConvexHull(p).equations
        covered |= np.all(pts @ eq[:, :3].T + eq[:, 3] <= 1e-9, axis=1)
    vol = float(mesh.volume)
    return {
        "missed": float(np.sum(inside & ~covered)) * box / n / vol,
        "excess": float(np.sum(~inside & covered)) * box / n / vol,
    }


GRASP = """
import sys, time
t0 = time.perf_counter()
import numpy as np
from simplehands.geometry import make_object
from simplehands.hands import SimpleHandSpec
from simplehands.sim import SceneSpec, run_grasp
obj = make_object("mesh:" + sys.argv[1])
out = run_grasp(SimpleHandSpec(), SceneSpec(kind="table", objects=((obj, 1),)),
                rng=np.random.default_rng(0))
print(time.perf_counter() - t0, len(obj.parts), out.status)
"""


def grasp_times(mesh: Any) -> dict[str, Any]:
    """Wall time of one blind grasp of the part in a fresh process (load, decompose,
    compile, simulate): with an empty decomposition cache, then with it filled."""
    import subprocess
    import sys
    import tempfile

    with tempfile.TemporaryDirectory() as tmp:
        stl = Path(tmp) / "blob.stl"
        mesh.export(stl)
        env = dict(os.environ, SIMPLEHANDS_CACHE_DIR=str(Path(tmp) / "cache"))
        runs = {}
        for name in ("cold", "cached"):
            t0, c0 = time.perf_counter(), os.times()
            res = subprocess.run(
                [sys.executable, "-c", GRASP, str(stl)],
                env=env,
                capture_output=True,
                text=True,
                check=True,
            )
            c1 = os.times()
            seconds, parts, status = res.stdout.split()
            runs[name] = {
                "wall_s": time.perf_counter() - t0,
                "in_process_s": float(seconds),
                "cpu_s": (c1.children_user - c0.children_user)
                + (c1.children_system - c0.children_system),
                "parts": int(parts),
                "status": status,
            }
        return runs


def main(argv: list[str] | None = None) -> None:
    import coacd

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--out", default=str(Path(__file__).resolve().parent / "results" / "bench_mesh.json")
    )
    ap.add_argument("--settings", default=",".join(SETTINGS))
    ap.add_argument("--grasp", action="store_true", help="also time one grasp, cold and cached")
    args = ap.parse_args(argv)
    Path(args.out).parent.mkdir(parents=True, exist_ok=True)
    coacd.set_log_level("error")
    mesh = blob()
    rows = []
    for name in args.settings.split(","):
        kw = SETTINGS[name]
        t0, c0 = time.perf_counter(), time.process_time()
        result = coacd.run_coacd(
            coacd.Mesh(np.asarray(mesh.vertices), np.asarray(mesh.faces)),
            max_convex_hull=32,
            seed=0,
            **kw,
        )
        wall, cpu = time.perf_counter() - t0, time.process_time() - c0
        parts = [np.asarray(v, dtype=np.float64) for v, _ in result]
        row = {"setting": name, "params": kw, "wall_s": wall, "cpu_s": cpu, "parts": len(parts)}
        row |= quality(mesh, parts)
        rows.append(row)
        print(json.dumps(row), flush=True)
        doc = {
            "benchmark": "bench_mesh",
            "provenance": provenance(),
            "faces": len(mesh.faces),
            "machine": {"platform": platform.platform(), "load_before": os.getloadavg()},
            "results": rows,
        }
        with open(args.out, "w", encoding="utf-8") as f:
            json.dump(doc, f, indent=2)
    if args.grasp:
        doc["grasp"] = grasp_times(mesh)
        print(json.dumps(doc["grasp"]), flush=True)
        with open(args.out, "w", encoding="utf-8") as f:
            json.dump(doc, f, indent=2)


if __name__ == "__main__":
    main()
