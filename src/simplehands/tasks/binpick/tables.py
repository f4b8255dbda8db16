"""The grasp tables a bin-picking localizer learns from, built once and cached.

The localizer must learn from grasps in clutter made the way the campaign makes them
(issue 6): a table is a ``dynamic``-style bin table whose every sample drops a bin (or
restores the snapshot that :data:`GRASPS_PER_BIN` samples share) and makes one attempt
(``sim.bin_episode()``, as the campaign's) after a preparation: by default one of the
paper's four preparations at random (``mixed``, one table for every strategy), or the
strategy's own (:data:`TABLE_PREPARATIONS`).
They are tables of the table layer's ``bin_attempt`` generator
(:mod:`simplehands.tables.generators.bin_attempt`) with the preparation mix as data in
the spec, so the Parquet storage, the Dask build, resume and the metadata are the
table layer's own.

Tables are cached under ``<cache>/<spec digest>-<code digest>``: the spec digest
covers everything in the spec, and the code digest (a hash of the simulation and hand
code, docstrings and comments left out) makes a retuned hand or episode build a new
table instead of reusing a stale one.
"""

from __future__ import annotations

import ast
import functools
import hashlib
import os
from pathlib import Path
from typing import Any

from simplehands.sim.engine import engine_info
from simplehands.tables.spec import PREPARATIONS, TableSpec
from simplehands.tasks.binpick.strategy import REGISTRY, check_strategy

#: The preparations a strategy's own table draws from before each training grasp
#: (as :func:`~simplehands.tasks.binpick.strategy.table_plan` plans them: the
#: strategy's own), and those of the ``mixed`` table every strategy shares: the
#: paper's four, evenly. Every ``adaptive`` or ``regrasp`` attempt is shaken and swept.
TABLE_PREPARATIONS: dict[str, tuple[str, ...]] = {
    **{str(name): (s.preparation,) for name, s in REGISTRY.items()},
    "mixed": PREPARATIONS,
}

#: Samples of a campaign's training table that grasp one dropped and prepared bin
#: (settled-bin snapshots, ``TableSpec.grasps_per_bin``). 1, a fresh bin a grasp: with
#: 10 (1.6x more shake+sweep grasps per CPU-second, outcome statistics unchanged) the
#: default 300-grasp table holds only 30 bins, and `make demo`'s shake+sweep success
#: fell from 48.6 % to 8.8 % per attempt (seed 1, 20 trials; docs/guide/performance.md);
#: even 3 a bin lowered a 600-row table's accept precision at threshold 0.45 from 85 %
#: to 73 %: a localizer learns from distinct bins, not from grasps of the same few.
GRASPS_PER_BIN = 1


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
    # Another engine release takes other trajectories from the same seeds (see
    # simplehands.sim.engine): its tables are other tables.
    h.update(engine_info()["mujoco"].encode())
    files = [p for sub in ("hands", "sim", "geometry") for p in sorted((root / sub).glob("*.py"))]
    # The training grasps' own code: their generator, how a chunk becomes rows, and
    # this module (which preparations a strategy's table holds); not the whole tables
    # or tasks layer.
    tables = root / "tables"
    files += [
        tables / "generators" / "bin_attempt.py",
        tables / "generators" / "common.py",
        tables / "chunk.py",
        tables / "schema.py",
        root / "tasks" / "binpick" / "tables.py",
    ]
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
    grasps_per_bin: int | None = None,
    episode: dict[str, Any] | None = None,
) -> TableSpec:
    """The spec of ``strategy``'s bin table (``samples`` first attempts, each bin
    grasped by ``grasps_per_bin`` of them, default :data:`GRASPS_PER_BIN`);
    ``strategy="mixed"``: the table shared by every strategy."""
    if strategy != "mixed":
        check_strategy(strategy)
    return TableSpec(
        objects=objects,
        scene="bin",
        generator="bin_attempt",
        preparations=TABLE_PREPARATIONS[strategy],
        samples=samples,
        seed=seed,
        chunk_size=chunk_size,
        hand=hand,
        friction=friction,
        grasps_per_bin=GRASPS_PER_BIN if grasps_per_bin is None else grasps_per_bin,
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
