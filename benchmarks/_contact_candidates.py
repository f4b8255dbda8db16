"""Contact candidates of contact_penetration.py: parsing, applying, tabulating.

Each candidate replaces, in this process only, what it names of the shipped bin
setting (docs/derivations/contacts.md); :func:`apply` sets a candidate's fields and
``apply({})`` restores the shipped setting.
"""

from __future__ import annotations

import dataclasses
import json
from typing import Any

import simplehands.hands.mjcf as hand_mjcf_mod
import simplehands.sim.episode as episode_mod
import simplehands.sim.objects_mjcf as objects_mod
import simplehands.sim.scene as scene_mod
from simplehands.sim.episode import clear_caches

#: Pair classes and their bounds after the drop (m), issue 12.
PAIRS = ("hand-part", "part-part", "part-bin")

#: The contact constants and solver options as shipped, restored between candidates.
DEFAULTS = {
    "solref": None,
    "solimp": hand_mjcf_mod.HAND_SOLIMP,
    "option": scene_mod.SOLVER_OPTIONS,
    "flag": scene_mod.BIN_FLAGS,
}
_SOLREF_FN = hand_mjcf_mod.contact_solref


def set_contacts(solref: str | None, solimp: str | None) -> None:
    """Replace the contact constants in every module that writes them (this process):
    a fixed ``solref`` instead of :func:`~simplehands.hands.mjcf.contact_solref`'s two
    steps, and ``solimp``."""
    for mod in (hand_mjcf_mod, objects_mod, scene_mod):
        if solref is not None:
            mod.contact_solref = lambda timestep: solref  # type: ignore[attr-defined]
        else:
            mod.contact_solref = _SOLREF_FN  # type: ignore[attr-defined]
        if solimp is not None:
            mod.HAND_SOLIMP = solimp  # type: ignore[attr-defined]
    clear_caches()


_HAND_MJCF = scene_mod.hand_mjcf


def set_xy_force(force: str | None) -> None:
    """Replace the wrist x/y servos' force limit (50 N in hands/mjcf.py) in this process."""
    if force is None:
        scene_mod.hand_mjcf = _HAND_MJCF  # type: ignore[attr-defined]
        return

    def patched(*a: Any, **k: Any) -> Any:
        hm = _HAND_MJCF(*a, **k)
        acts = hm.actuators.replace('forcerange="-50 50"', f'forcerange="-{force} {force}"')
        return dataclasses.replace(hm, actuators=acts)

    scene_mod.hand_mjcf = patched  # type: ignore[attr-defined]


_SHAKE = getattr(episode_mod.shake_bin, "_orig", episode_mod.shake_bin)
_SHAKE_MOVE: list[float | None] = [None]


def set_shake_move(period: str | None) -> None:
    """Move the shaken bin every ``period`` s (``prep.shake_bin``'s ``move_period``;
    0.04 is once per control chunk, as before); ``None``: the shipped period."""
    _SHAKE_MOVE[0] = None if period is None else float(period)


def shake_patched(runner: Any, **kw: Any) -> None:
    if _SHAKE_MOVE[0] is not None:
        kw["move_period"] = _SHAKE_MOVE[0]
    _SHAKE(runner, **kw)


_FACETS = scene_mod.BIN_CYLINDER_FACETS


def set_cyl_mesh(n: str | None) -> None:
    """Cylinder parts in the bin as an ``n``-gon prism (0: MuJoCo cylinders;
    ``scene.BIN_CYLINDER_FACETS``); ``None`` restores the shipped count."""
    scene_mod.BIN_CYLINDER_FACETS = _FACETS if n is None else int(n)  # type: ignore[misc]


_SWEEP = getattr(episode_mod.sweep_bin, "_orig", episode_mod.sweep_bin)
_SWEEP_SPEED: list[float | None] = [None]


def sweep_patched(runner: Any, **kw: Any) -> None:
    if _SWEEP_SPEED[0] is not None:
        kw["speed"] = _SWEEP_SPEED[0]
    _SWEEP(runner, **kw)


def parse_candidate(text: str) -> tuple[str, dict[str, str]]:
    """``NAME:dt=0.002;solref=0.004 1;solimp=...;option=...;flag=...`` as (name, fields);
    a key left out is the shipped setting (``dt``: ``scene.BIN_TIMESTEP``)
    (``flag``: attributes of the bin's ``<option><flag/>``, e.g. ``speculative="enable"``;
    ``xyforce``: the force limit of the wrist's x and y servos, N, shipped 50;
    ``shakemove``: how often the shaken bin is moved along its circle, s, shipped
    ``prep.SHAKE_MOVE_PERIOD``, 0.04 the old once per control chunk; ``cylmesh``:
    cylinder parts collide as an N-gon prism (0: as MuJoCo cylinders; shipped
    ``scene.BIN_CYLINDER_FACETS``); ``sweepspeed``: the sweep's speed, m/s, shipped
    the reach speed 0.2)."""
    name, _, rest = text.partition(":")
    fields = dict(kv.split("=", 1) for kv in rest.split(";") if kv)
    unknown = set(fields) - {
        "dt",
        "solref",
        "solimp",
        "option",
        "flag",
        "xyforce",
        "shakemove",
        "cylmesh",
        "sweepspeed",
    }
    if unknown:
        raise SystemExit(f"candidate {name}: unknown keys {sorted(unknown)}")
    return name, fields


def apply(f: dict[str, str]) -> None:
    """Set a candidate's fields (a key left out: the shipped setting)."""
    set_contacts(f.get("solref"), f.get("solimp", DEFAULTS["solimp"]))
    scene_mod.SOLVER_OPTIONS = f.get("option", DEFAULTS["option"])  # type: ignore[misc]
    scene_mod.BIN_FLAGS = f.get("flag", DEFAULTS["flag"])  # type: ignore[misc]
    set_xy_force(f.get("xyforce"))
    set_shake_move(f.get("shakemove"))
    set_cyl_mesh(f.get("cylmesh"))
    _SWEEP_SPEED[0] = None if "sweepspeed" not in f else float(f["sweepspeed"])
    clear_caches()


def markdown_table(path: str) -> str:
    """The candidates of a ``compare`` JSON as the table of docs/derivations/contacts.md:
    max / p99 after the drop (mm), chunks over the bound, cost against the first."""
    with open(path) as f:
        res = json.load(f)
    lines = [
        "| candidate | hand-part | part-part | part-bin | steps | CPU | P(one) |",
        "|---|---|---|---|---|---|---|",
    ]
    for name, c in res["candidates"].items():
        cells = []
        for pair in PAIRS:
            a = c["after_drop"][pair]
            ok = "**" if a["meets_bound"] else ""
            cells.append(
                f"{ok}{a['max_mm']:.2f}{ok} / {a['p99_mm']:.2f} "
                f"({a['chunks_over_bound']} of {a['chunks']})"
            )
        k = sum(h == 1 for h in c["held"])
        lines.append(
            f"| {name} | {' | '.join(cells)} | {c['steps_ratio']:.2f} | "
            f"{c['cpu_ratio']:.2f} | {k}/{len(c['held'])} |"
        )
    return "\n".join(lines)
