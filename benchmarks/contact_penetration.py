"""Penetration per geom pair and phase during bin grasps, and timestep convergence.

A measurement script, not a test (docs/derivations/contacts.md)::

    python benchmarks/contact_penetration.py depth --hand bin --seeds 20 --out d.json
    python benchmarks/contact_penetration.py depth --hand three --seeds 20 \\
        --solref "0.004 1" --solimp "0.99 0.999 0.001" --out d3.json
    python benchmarks/contact_penetration.py converge --hand bin --seeds 120 --out c.json

``depth`` runs shake+sweep grasps of ``cylinder:10`` (``bin_episode``) and records,
after every control chunk, the deepest interpenetration of each pair class
(hand-part: a finger or the palm against a part; part-part; part-bin: a part against
the bin floor, a wall or the ground) in each phase of the episode (drop, shake, sweep,
reach, close, lift). ``converge`` runs the same grasps at ``--timestep`` and at half
of it and compares the fractions holding exactly one part (a Wilson 95 % interval on
each and a Newcombe interval on the difference). ``--solref``/``--solimp`` replace the
contact constants of hands/mjcf.py for every geom (hand, parts, bin) in this process
only, to compare candidates in one run; without ``--solref`` the time constant is two
steps (``hands.mjcf.contact_solref``), so halving the step also hardens the contacts. JSON out.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from collections.abc import Callable
from typing import Any

import numpy as np

import simplehands.hands.mjcf as hand_mjcf_mod
import simplehands.sim.episode as episode_mod
import simplehands.sim.scene as scene_mod
from _contact_candidates import (
    PAIRS,
    apply,
    markdown_table,
    parse_candidate,
    set_contacts,
    shake_patched,
    sweep_patched,
)
from _contact_geometry import _TYPES, exact_depth
from simplehands.geometry import parse_object_counts
from simplehands.hands import bin_hand
from simplehands.hands.registry import resolve_hand
from simplehands.sim import BIN_FRICTION, SceneSpec, bin_episode, run_grasp
from simplehands.sim.physics import Physics

PHASES = ("drop", "shake", "sweep", "reach", "close", "lift")

#: The hands measured: today's bin design and its three-finger, low-friction variant
#: (the paper's hand in the bin, issue 12).
#: Each gives the hand spec and its episode settings (a named design's own).
HANDS: dict[str, Callable[[], tuple[Any, dict[str, Any]]]] = {
    "bin": lambda: (bin_hand(), {}),
    "three": lambda: (bin_hand(n_fingers=3, friction=0.2), {}),
    "paper-bin": lambda: (
        resolve_hand("paper-bin").hand,
        resolve_hand("paper-bin").episode_overrides(),
    ),
}


class DepthRecorder:
    """Deepest penetration per (phase, pair class) over every chunk it sees.

    A chunk whose deepest contact of a class after the drop is past the class's bound
    is checked against the geometry itself (:func:`exact_depth`), so a convex-convex
    depth estimate is not mistaken for sinking, nor sinking for an estimate.
    """

    def __init__(self) -> None:
        self.phase = "drop"
        self.max = {(ph, p): 0.0 for ph in PHASES for p in PAIRS}
        self.samples: dict[tuple[str, str], list[float]] = {k: [] for k in self.max}
        self.events: list[dict[str, Any]] = []
        self.seed = -1

    def __call__(self, physics: Physics) -> None:
        m, d = physics._handles()
        n = physics.n_objects
        if d.ncon == 0:
            return
        geom = d.contact.geom[: d.ncon]
        depth = -d.contact.dist[: d.ncon]
        obj = physics._geom_obj[geom] < n
        kind = physics._geom_kind[geom]
        hand_part = (obj[:, 0] & (kind[:, 1] == 1)) | (obj[:, 1] & (kind[:, 0] == 1))
        part_part = obj[:, 0] & obj[:, 1]
        part_bin = (obj[:, 0] & (kind[:, 1] == 2)) | (obj[:, 1] & (kind[:, 0] == 2))
        for name, mask in zip(PAIRS, (hand_part, part_part, part_bin), strict=True):
            if mask.any():
                i = int(np.flatnonzero(mask)[np.argmax(depth[mask])])
                worst = max(float(depth[i]), 0.0)
                key = (self.phase, name)
                self.max[key] = max(self.max[key], worst)
                self.samples[key].append(worst)
                if self.phase != "drop" and worst > BOUNDS[name] and len(self.events) < 500:
                    self.events.append(self._event(m, d, name, int(geom[i, 0]), int(geom[i, 1])))
                    self.events[-1]["contact_mm"] = round(1e3 * worst, 3)

    def _event(self, m: Any, d: Any, pair: str, g1: int, g2: int) -> dict[str, Any]:
        import mujoco

        fromto = np.zeros(6)
        gd = mujoco.mj_geomDistance(m, d, g1, g2, 0.05, fromto)
        return {
            "seed": self.seed,
            "phase": self.phase,
            "pair": pair,
            "types": [_TYPES.get(int(m.geom_type[g]), "?") for g in (g1, g2)],
            "geom_distance_mm": round(-1e3 * gd, 3),
            "sampled_mm": round(1e3 * exact_depth(m, d, g1, g2), 3),
        }


#: The recorder the wrapped phase functions tell their phase (the latest ``_phased``).
_CURRENT: list[DepthRecorder] = []


def _phased(rec: DepthRecorder) -> None:
    """Wrap the episode's phase functions (once) so the recorder knows the phase."""
    _CURRENT[:] = [rec]

    def wrap(name: str, phase: str) -> None:
        fn = getattr(episode_mod, name)
        if getattr(fn, "_phased", False):
            return

        def inner(*a: Any, **k: Any) -> Any:
            _CURRENT[0].phase = phase
            return fn(*a, **k)

        inner._phased = True  # type: ignore[attr-defined]
        inner._orig = fn  # type: ignore[attr-defined]
        setattr(episode_mod, name, inner)

    if not getattr(episode_mod.shake_bin, "_phased", False):
        episode_mod.shake_bin = shake_patched
    if not getattr(episode_mod.sweep_bin, "_phased", False):
        episode_mod.sweep_bin = sweep_patched
    for name, phase in (
        ("drop_objects", "drop"),
        ("shake_bin", "shake"),
        ("sweep_bin", "sweep"),
        ("reach", "reach"),
        ("close", "close"),
        ("withdraw", "lift"),
    ):
        wrap(name, phase)


def grasps(
    hand_name: str,
    seeds: range,
    timestep: float,
    rec: DepthRecorder | None,
    contacts: str = "hard",
) -> list[dict[str, Any]]:
    """Shake+sweep grasps of ``cylinder:10``, one per seed: held count and status
    (``contacts``: the scene's profile, ``SceneSpec.contacts``; the candidates of
    ``compare`` modify the ``hard`` one)."""
    hand, settings = HANDS[hand_name]()
    scene = SceneSpec(
        kind="bin",
        objects=parse_object_counts("cylinder:10"),
        friction=BIN_FRICTION,
        timestep=timestep,
        contacts=contacts,
    )
    # The control period stays 40 ms at every step (EpisodeSpec.steps_per_chunk).
    ep = bin_episode(shake=True, sweep=True, **settings)
    rows = []
    for s in seeds:
        if rec is not None:
            rec.seed = s
        out = run_grasp(hand, scene, rng=np.random.default_rng([s, 12]), episode=ep, recorder=rec)
        rows.append(
            {"seed": s, "held": int(out.held.sum()), "status": out.status, "steps": out.steps}
        )
    return rows


def wilson(k: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """Wilson score interval of a binomial fraction k/n."""
    if n == 0:
        return (0.0, 1.0)
    p = k / n
    den = 1 + z * z / n
    mid = (p + z * z / (2 * n)) / den
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / den
    return (mid - half, mid + half)


def newcombe(k1: int, n1: int, k2: int, n2: int) -> tuple[float, float]:
    """Newcombe's hybrid score 95 % interval of p2 - p1 (independent samples)."""
    p1, p2 = k1 / n1, k2 / n2
    l1, u1 = wilson(k1, n1)
    l2, u2 = wilson(k2, n2)
    d = p2 - p1
    lo = d - math.sqrt((p2 - l2) ** 2 + (u1 - p1) ** 2)
    hi = d + math.sqrt((u2 - p2) ** 2 + (p1 - l1) ** 2)
    return (lo, hi)


def depth_report(rec: DepthRecorder) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for (phase, pair), worst in rec.max.items():
        s = np.asarray(rec.samples[(phase, pair)])
        out[f"{phase}/{pair}"] = {
            "max_mm": round(1e3 * worst, 3),
            "p99_mm": round(1e3 * float(np.quantile(s, 0.99)), 3) if len(s) else 0.0,
            "chunks": len(s),
        }
    return out


#: Penetration bounds of issue 12 after the drop (m), per pair class.
BOUNDS = {"hand-part": 0.0005, "part-part": 0.001, "part-bin": 0.001}
#: A depth this large is a part passing through, not a soft contact (m).
PASS_THROUGH = 0.02


def after_drop(rec: DepthRecorder) -> dict[str, Any]:
    """Deepest and p99 penetration per pair class over every phase after the drop."""
    out: dict[str, Any] = {}
    for pair in PAIRS:
        worst = max(rec.max[(ph, pair)] for ph in PHASES[1:])
        s = np.concatenate([np.asarray(rec.samples[(ph, pair)]) for ph in PHASES[1:]])
        p99 = float(np.quantile(s, 0.99)) if len(s) else 0.0
        out[pair] = {
            "max_mm": round(1e3 * worst, 3),
            "p99_mm": round(1e3 * p99, 3),
            "chunks_over_bound": int((s > BOUNDS[pair]).sum()),
            "chunks": len(s),
            "meets_bound": worst <= BOUNDS[pair],
            "pass_through": worst > PASS_THROUGH,
        }
    return out


def _events_summary(events: list[dict[str, Any]]) -> dict[str, Any]:
    """Per pair class: chunks past the bound by MuJoCo's contact depth, how many the
    geometry confirms (sampled depth past the bound), and the deepest of each."""
    out = {}
    for pair in PAIRS:
        ev = [e for e in events if e["pair"] == pair]
        real = [e for e in ev if e["sampled_mm"] > 1e3 * BOUNDS[pair]]
        out[pair] = {
            "over_bound": len(ev),
            "confirmed": len(real),
            "max_contact_mm": max((e["contact_mm"] for e in ev), default=0.0),
            "max_sampled_mm": max((e["sampled_mm"] for e in ev), default=0.0),
        }
    return out


def compare(
    hand: str, seeds: range, candidates: list[str], cost_only: bool = False
) -> dict[str, Any]:
    """Depth and cost of each candidate on the same seeds, in this one process
    (``cost_only``: no depth recorded, the CPU of the episodes alone)."""
    rows_out: dict[str, Any] = {}
    for text in candidates:
        name, f = parse_candidate(text)
        apply(f)
        rec = DepthRecorder()
        _phased(rec)
        t0 = time.process_time()
        # Without a recorder (cost_only) the CPU is the episode's own: the recorder
        # runs Python after every chunk, and the smooth shake has 20x the chunks.
        rows = grasps(
            hand, seeds, float(f.get("dt", scene_mod.BIN_TIMESTEP)), None if cost_only else rec
        )
        cpu = time.process_time() - t0
        rows_out[name] = {
            "fields": f,
            "after_drop": None if cost_only else after_drop(rec),
            "depth": None if cost_only else depth_report(rec),
            "p_one": sum(r["held"] == 1 for r in rows) / len(rows),
            "held": [r["held"] for r in rows],
            "statuses": {s: sum(r["status"] == s for r in rows) for s in ("ok", "timeout")},
            "steps_per_grasp": float(np.mean([r["steps"] for r in rows])),
            "cpu_s_per_grasp": round(cpu / len(rows), 3),
            "deep_events": _events_summary(rec.events),
            "events": rec.events,
        }
        print(name, json.dumps(rows_out[name]["after_drop"]), f"{cpu:.0f} cpu-s", file=sys.stderr)
        print(name, json.dumps(rows_out[name]["deep_events"]), f"{cpu:.0f} cpu-s", file=sys.stderr)
    first = next(iter(rows_out.values()))
    for r in rows_out.values():
        r["cpu_ratio"] = round(r["cpu_s_per_grasp"] / first["cpu_s_per_grasp"], 2)
        r["steps_ratio"] = round(r["steps_per_grasp"] / first["steps_per_grasp"], 2)
    apply({})
    return rows_out


def _parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="stage", required=True)
    cmp = sub.add_parser("compare", help="Several contact candidates on the same seeds.")
    cmp.add_argument("--hand", choices=sorted(HANDS), default="three")
    cmp.add_argument("--seeds", type=int, default=20)
    cmp.add_argument("--first-seed", type=int, default=0)
    cmp.add_argument("--candidate", action="append", required=True, help=parse_candidate.__doc__)
    cmp.add_argument("--out", required=True)
    cmp.add_argument("--cost-only", action="store_true", help="No depth recorder.")
    tab = sub.add_parser("table", help="A compare JSON as a markdown table.")
    tab.add_argument("json")
    for name in ("depth", "converge"):
        p = sub.add_parser(name)
        p.add_argument("--hand", choices=sorted(HANDS), default="bin")
        p.add_argument("--seeds", type=int, default=20)
        p.add_argument("--first-seed", type=int, default=0)
        p.add_argument("--timestep", type=float, default=scene_mod.BIN_TIMESTEP)
        p.add_argument("--contacts", choices=("soft", "hard"), default="hard")
        p.add_argument("--solref", default=None)
        p.add_argument("--solimp", default=None)
        p.add_argument("--out", required=True)
    sub.choices["converge"].add_argument(
        "--only-half",
        action="store_true",
        help="Run only the half step (its full-step twin is another run's, same seeds).",
    )
    return ap


def main(argv: list[str] | None = None) -> None:
    args = _parser().parse_args(argv)
    if args.stage == "table":
        print(markdown_table(args.json))
        return
    seeds = range(args.first_seed, args.first_seed + args.seeds)
    if args.stage == "compare":
        t0 = time.perf_counter()
        res = {"stage": "compare", "hand": args.hand, "seeds": [seeds.start, seeds.stop]}
        res["candidates"] = compare(args.hand, seeds, args.candidate, args.cost_only)
        res["cost_only"] = args.cost_only
        res["wall_s"] = round(time.perf_counter() - t0, 1)
        with open(args.out, "w") as f:
            json.dump(res, f, indent=1)
        return
    set_contacts(args.solref, args.solimp)
    t0 = time.perf_counter()
    result: dict[str, Any] = {
        "stage": args.stage,
        "hand": args.hand,
        "seeds": [seeds.start, seeds.stop],
        "solref": args.solref or "2 steps (contact_solref)",
        "solimp": hand_mjcf_mod.HAND_SOLIMP,
    }
    if args.stage == "depth":
        rec = DepthRecorder()
        _phased(rec)
        rows = grasps(args.hand, seeds, args.timestep, rec, args.contacts)
        result |= {"timestep": args.timestep, "depth": depth_report(rec)}
        result["p_one"] = sum(r["held"] == 1 for r in rows) / len(rows)
        result["statuses"] = {s: sum(r["status"] == s for r in rows) for s in ("ok", "timeout")}
    else:
        runs = {}
        steps = (0.5 * args.timestep,) if args.only_half else (args.timestep, 0.5 * args.timestep)
        for dt in steps:
            rows = grasps(args.hand, seeds, dt, None, args.contacts)
            k = sum(r["held"] == 1 for r in rows)
            runs[repr(dt)] = {
                "p_one": k / len(rows),
                "k": k,
                "n": len(rows),
                "wilson95": wilson(k, len(rows)),
                "timeouts": sum(r["status"] != "ok" for r in rows),
                "diverged": sum(r["status"] == "diverged" for r in rows),
            }
        result["runs"] = runs
        if len(runs) == 2:
            a, b = runs.values()
            half_width = 0.5 * (a["wilson95"][1] - a["wilson95"][0])
            result |= {
                "difference": b["p_one"] - a["p_one"],
                "difference_newcombe95": newcombe(a["k"], a["n"], b["k"], b["n"]),
                "interval_half_width": half_width,
                "converged": abs(b["p_one"] - a["p_one"]) < half_width,
            }
    result["wall_s"] = round(time.perf_counter() - t0, 1)
    with open(args.out, "w") as f:
        json.dump(result, f, indent=1)
    print(json.dumps(result, indent=1))
    print(f"{time.perf_counter() - t0:.0f} s", file=sys.stderr)


if __name__ == "__main__":
    main()
