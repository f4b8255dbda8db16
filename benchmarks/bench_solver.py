"""What solver settings cost and save on bin-table rows, paired and interleaved; JSON.

Run as a script::

    python benchmarks/bench_solver.py --samples 200 --out solver.json

For every row of the shake+sweep bin table (10 cylinders, ``bin_hand()``,
``BIN_FRICTION``, as ``bench_bin_table.py`` makes them) it runs the row once per
setting, one after the other, with the setting's ``MjModel.opt`` fields put on the
compiled model for that row only: the settings see the same bins and spots, and the
load of a shared machine hits them alike (their CPU times are measured a row apart,
so ratios of summed CPU times are stable where separate runs differ by +-15 %). Per
setting: CPU per row and per step relative to the shipped model, the parts held
(0 / 1 / 2+) with their 95 % Wilson intervals, and how many rows changed class against
the shipped model on the same bin and spot. The contact parameters are untouched; the
JSON is written after every 10 rows.
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import time
from pathlib import Path
from typing import Any

import mujoco
import numpy as np

from _provenance import provenance
from bench_bin_table import wilson
from simplehands.geometry import parse_object_counts
from simplehands.hands.simple_hand import bin_hand
from simplehands.sim import BIN_FRICTION, SceneSpec, physics_for
from simplehands.sim.snapshot import clear_snapshots
from simplehands.tables.chunk import resolve_generator, sample_rng
from simplehands.tasks.binpick import tables as binpick_tables

#: name -> ``opt`` fields (and disable / enable flags) changed from the shipped model.
SETTINGS: dict[str, dict[str, Any]] = {
    "shipped": {},
    "iterations 20 ls 10": {"iterations": 20, "ls_iterations": 10},
    "iterations 10 ls 5": {"iterations": 10, "ls_iterations": 5},
    "tolerance 1e-6": {"tolerance": 1e-6},
    "islands off": {"disableflags": int(mujoco.mjtDisableBit.mjDSBL_ISLAND)},
    "tolerance 1e-6 islands off": {
        "tolerance": 1e-6,
        "disableflags": int(mujoco.mjtDisableBit.mjDSBL_ISLAND),
    },
}


def _apply(opt: Any, fields: dict[str, Any], shipped: dict[str, Any]) -> None:
    for k, v in shipped.items():
        setattr(opt, k, v)
    for k, v in fields.items():
        setattr(opt, k, v | shipped[k] if k.endswith("flags") else v)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=200)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--strategy", default="shake+sweep")
    ap.add_argument("--settings", default=",".join(SETTINGS))
    ap.add_argument(
        "--out", default=str(Path(__file__).resolve().parent / "results" / "bench_solver.json")
    )
    args = ap.parse_args(argv)
    names = args.settings.split(",")
    hand = bin_hand()
    spec = binpick_tables.table_spec(
        args.strategy,
        objects="cylinder:10",
        samples=args.samples,
        seed=args.seed,
        hand=hand.to_dict(),
        friction=BIN_FRICTION,
    )
    scene = SceneSpec(kind="bin", objects=parse_object_counts("cylinder:10"), friction=BIN_FRICTION)
    opt = physics_for(hand, scene)._handles()[0].opt  # the compiled model every row uses
    keys = {k for n in names for k in SETTINGS[n]}
    shipped = {k: getattr(opt, k) for k in keys}
    fn = resolve_generator(spec.generator)
    rows: dict[str, dict[str, list[Any]]] = {
        n: {"cpu": [], "steps": [], "n_held": [], "status": []} for n in names
    }
    load0 = os.getloadavg()
    for i in range(args.samples):
        for n in names:
            _apply(opt, SETTINGS[n], shipped)
            clear_snapshots()  # a cached bin was made under another setting
            t0 = time.process_time()
            row = fn(spec, i, rng=sample_rng(spec.seed, i))
            r = rows[n]
            r["cpu"].append(time.process_time() - t0)
            r["steps"].append(int(row["steps"]))
            r["n_held"].append(int(row["n_held"]))
            r["status"].append(str(row["status"]))
        _apply(opt, {}, shipped)
        if (i + 1) % 10 == 0 or i + 1 == args.samples:
            _write(args, rows, load0)
            print(_summary(rows, i + 1), flush=True)


def _stats(r: dict[str, list[Any]], ref: dict[str, list[Any]]) -> dict[str, Any]:
    n = len(r["cpu"])
    h = np.minimum(np.array(r["n_held"]), 2)
    h_ref = np.minimum(np.array(ref["n_held"][:n]), 2)
    counts = {name: int(np.sum(h == k)) for name, k in (("0", 0), ("1", 1), ("2+", 2))}
    cpu, steps = sum(r["cpu"]), sum(r["steps"])
    return {
        "rows": n,
        "cpu_per_row_s": cpu / n,
        "steps_per_row": steps / n,
        "cpu_per_step_us": 1e6 * cpu / steps,
        "cpu_vs_shipped": cpu / sum(ref["cpu"][:n]),
        "per_step_vs_shipped": (cpu / steps) / (sum(ref["cpu"][:n]) / sum(ref["steps"][:n])),
        "held_counts": counts,
        "held_intervals95": {k: wilson(v, n) for k, v in counts.items()},
        "rows_changed_class": int(np.sum(h != h_ref)),
        "timeouts": r["status"].count("timeout"),
        "diverged": r["status"].count("diverged"),
    }


def _summary(rows: dict[str, dict[str, list[Any]]], done: int) -> str:
    ref = rows["shipped"] if "shipped" in rows else next(iter(rows.values()))
    parts = []
    for n, r in rows.items():
        s = _stats(r, ref)
        parts.append(f"{n}: cpu x{s['cpu_vs_shipped']:.3f} held {s['held_counts']}")
    return f"{done} rows | " + " | ".join(parts)


def _write(
    args: argparse.Namespace, rows: dict[str, dict[str, list[Any]]], load0: tuple[float, ...]
) -> None:
    ref = rows["shipped"] if "shipped" in rows else next(iter(rows.values()))
    doc = {
        "benchmark": "bench_solver",
        "provenance": provenance(),
        "strategy": args.strategy,
        "seed": args.seed,
        "settings": {n: SETTINGS[n] for n in rows},
        "machine": {
            "platform": platform.platform(),
            "cpus": os.cpu_count(),
            "mujoco": mujoco.__version__,
            "load_before": load0,
            "load_now": os.getloadavg(),
        },
        "results": {n: _stats(r, ref) for n, r in rows.items()},
        "rows": rows,
    }
    Path(args.out).write_text(json.dumps(doc, indent=2), encoding="utf-8")


if __name__ == "__main__":
    main()
