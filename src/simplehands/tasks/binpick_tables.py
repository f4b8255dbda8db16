"""The grasp tables a bin-picking localizer learns from, built once and cached.

The localizer must learn from grasps in clutter made the way the campaign makes them
(issue 6): a table is a ``dynamic``-style bin table whose every sample drops a fresh
bin and makes one attempt (``sim.bin_episode()``, as the campaign's) with a
preparation and grasp spot from
:func:`~simplehands.tasks.binpick_strategy.table_plan`: by default one of the paper's
four preparations at random (``mixed``, one table for every strategy), or the
strategy's own. These are custom table
generators (``TableSpec.generator = "simplehands.tasks.binpick_tables:
shake_sweep"``), so the Parquet storage, the Dask build, resume and the metadata are
the table layer's own.

Tables are cached under ``<cache>/<spec digest>-<code digest>``: the spec digest
covers everything in the spec, and the code digest (a hash of the simulation and hand
code, docstrings and comments left out) makes a retuned hand or episode build a new
table instead of reusing a stale one.
"""

from __future__ import annotations

import ast
import functools
import hashlib
import math
import os
from pathlib import Path
from typing import Any

import numpy as np

from simplehands.tables.generators.common import base_row, hand_of, objects_of
from simplehands.tables.spec import TableSpec
from simplehands.tasks.binpick_strategy import (
    STRATEGIES,
    check_strategy,
    preparation_name,
    table_plan,
)

#: Generator function name of each strategy's own table, and of the shared mixed one
#: (module attributes below).
GENERATOR_OF = {s: s.replace("+", "_") for s in (*STRATEGIES, "mixed")}


def default_cache() -> Path:
    """``$XDG_CACHE_HOME/simplehands/tables`` (``~/.cache/...`` by default)."""
    root = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(root) / "simplehands" / "tables"


def code_text(source: str) -> str:
    """What of a module's source decides what it computes: its syntax tree without
    docstrings (comments and layout are not in the tree), as text.

    Editing a comment or a docstring then keeps every cached table; any change to
    the code itself (a number, a name, a statement) changes the text.
    """
    tree = ast.parse(source)
    for node in ast.walk(tree):
        body = getattr(node, "body", None)
        if (
            isinstance(node, ast.Module | ast.ClassDef | ast.FunctionDef | ast.AsyncFunctionDef)
            and body
            and isinstance(body[0], ast.Expr)
            and isinstance(body[0].value, ast.Constant)
            and isinstance(body[0].value.value, str)
        ):
            node.body = body[1:] or [ast.Pass()]
    return ast.dump(tree)


@functools.lru_cache(maxsize=1)
def code_digest() -> str:
    """SHA-256 (12 hex chars) of the code (:func:`code_text`) that decides a simulated
    grasp."""
    import simplehands

    root = Path(simplehands.__file__).parent
    h = hashlib.sha256(simplehands.__version__.encode())
    files = [p for sub in ("hands", "sim", "geometry") for p in sorted((root / sub).glob("*.py"))]
    # The training grasps' own code: these two modules, not the whole tasks layer.
    files += [root / "tasks" / "binpick_tables.py", root / "tasks" / "binpick_strategy.py"]
    for p in files:
        h.update(p.name.encode())
        h.update(code_text(p.read_text(encoding="utf-8")).encode())
    return h.hexdigest()[:12]


def table_spec(
    strategy: str,
    *,
    objects: str,
    samples: int,
    seed: int,
    hand: dict[str, Any],
    friction: float,
    chunk_size: int = 20,
    episode: dict[str, Any] | None = None,
) -> TableSpec:
    """The spec of ``strategy``'s bin table (``samples`` first attempts on fresh bins);
    ``strategy="mixed"``: the table shared by every strategy."""
    if strategy != "mixed":
        check_strategy(strategy)
    return TableSpec(
        objects=objects,
        scene="bin",
        generator=f"simplehands.tasks.binpick_tables:{GENERATOR_OF[strategy]}",
        samples=samples,
        seed=seed,
        chunk_size=chunk_size,
        hand=hand,
        friction=friction,
        episode=episode or {},
    )


def table_dir(spec: TableSpec, cache: str | Path | None) -> Path:
    """Where ``spec``'s table is cached."""
    root = Path(cache) if cache is not None else default_cache()
    return root / f"{spec.digest}-{code_digest()}"


def ensure_table(
    spec: TableSpec,
    cache: str | Path | None,
    *,
    workers: int | None,
    progress: bool | None = None,
) -> tuple[Path, bool]:
    """Build ``spec``'s table into the cache unless it is there (a partial one is resumed).

    Returns
    -------
    path : Path
        The table folder.
    built : bool
        Whether any part was built now.
    """
    from simplehands.tables.build import build_table

    out = table_dir(spec, cache)
    report = build_table(spec, out, workers=workers, resume=True, progress=progress)
    return out, report.chunks_built > 0


def fit_localizer(path: Path, settings: Any = None) -> Any:
    """Fit a :class:`~simplehands.localize.Localizer` on the table at ``path``."""
    from simplehands.localize.from_table import fit_table
    from simplehands.tables.storage import load

    table, spec = load(path)
    return fit_table(table, spec, settings)


# ------------------------------------------------------------------ generators
def _sample(
    strategy: str, spec: TableSpec, sample_id: int, rng: np.random.Generator
) -> dict[str, Any]:
    """One training grasp: a fresh bin, the strategy's preparation and spot, one attempt."""
    from simplehands.sim.episode import bin_episode
    from simplehands.sim.scene import SceneSpec
    from simplehands.sim.session import BinSession

    hand = hand_of(spec)
    row = base_row(spec, hand)
    scene = SceneSpec(kind="bin", objects=objects_of(spec), friction=spec.friction)
    bin_seed = int(rng.integers(0, 2**31 - 1))
    # The design's episode settings (``bin_episode`` overrides; empty for ``bin``).
    session = BinSession(hand, scene, episode=bin_episode(**spec.episode))
    episode_rng = np.random.default_rng(bin_seed)
    ok = session.fill(rng=episode_rng)
    plan = table_plan(strategy, session.reach_limit, rng=rng, heap_x=session.heap_x)
    att = session.attempt(plan.xy, shake=plan.shake, sweep=plan.sweep, rng=episode_rng)
    status = att.status if ok else "diverged"
    n_held = att.n_held
    poses = att.object_poses
    single = int(np.argmax(att.held)) if n_held == 1 else -1
    row |= {
        "bin_seed": bin_seed,
        "init_pose": None,
        "grasp_xy_yaw": [att.xy[0], att.xy[1], 0.0],
        "encoders": [float(v) for v in att.encoders],
        "preparation": preparation_name(plan.shake, plan.sweep),
        "closed_encoders": [float(v) for v in att.closed_encoders],
        "actuator": None if math.isnan(att.actuator) else float(att.actuator),
        "wrist_load": None if math.isnan(att.wrist_load) else float(att.wrist_load),
        "final_poses": [[float(v) for v in p] for p in poses],
        "held": [bool(h) for h in att.held],
        "n_held": n_held,
        "final_pose": [float(v) for v in poses[single]] if single >= 0 else None,
        "contacts": [],
        "success": n_held == 1,
        "energy": None,
        "status": status,
        "steps": int(att.steps),
        "sim_time": float(att.sim_time),
    }
    return row


def plain(spec: TableSpec, sample_id: int, *, rng: np.random.Generator) -> dict[str, Any]:
    """Table generator: ``plain`` strategy grasps."""
    return _sample("plain", spec, sample_id, rng)


def shake(spec: TableSpec, sample_id: int, *, rng: np.random.Generator) -> dict[str, Any]:
    """Table generator: ``shake`` strategy grasps."""
    return _sample("shake", spec, sample_id, rng)


def sweep(spec: TableSpec, sample_id: int, *, rng: np.random.Generator) -> dict[str, Any]:
    """Table generator: ``sweep`` strategy grasps."""
    return _sample("sweep", spec, sample_id, rng)


def shake_sweep(spec: TableSpec, sample_id: int, *, rng: np.random.Generator) -> dict[str, Any]:
    """Table generator: ``shake+sweep`` strategy grasps."""
    return _sample("shake+sweep", spec, sample_id, rng)


def mixed(spec: TableSpec, sample_id: int, *, rng: np.random.Generator) -> dict[str, Any]:
    """Table generator: grasps after one of the paper's four preparations, drawn evenly."""
    return _sample("mixed", spec, sample_id, rng)


def adaptive(spec: TableSpec, sample_id: int, *, rng: np.random.Generator) -> dict[str, Any]:
    """Table generator: the ``adaptive`` strategy's mix of attempts."""
    return _sample("adaptive", spec, sample_id, rng)


def regrasp(spec: TableSpec, sample_id: int, *, rng: np.random.Generator) -> dict[str, Any]:
    """Table generator: the ``regrasp`` strategy's grasps (each one close, never given up)."""
    return _sample("regrasp", spec, sample_id, rng)
