"""An on-disk cache of convex decompositions, keyed by the mesh's content and settings.

CoACD takes seconds to minutes on a scanned or CAD part, and every process that
builds the part's scene (each worker of a table build, each CLI run) would pay it
again. The parts are stored under ``$XDG_CACHE_HOME/simplehands/convex`` (default
``~/.cache/simplehands/convex``; ``SIMPLEHANDS_CACHE_DIR`` overrides the root) in one
``.npz`` file per key: the SHA-256 of the centred mesh's vertex and triangle bytes,
the decomposition settings and a format version. Files are plain arrays read with
``allow_pickle=False`` (data never loads code), written atomically, and checked on
load: a file that is corrupt, from another key or out of range is ignored and
rewritten, never trusted.
"""

from __future__ import annotations

import hashlib
import json
import os
import zipfile
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from simplehands._atomic import atomic_path

#: Bumped whenever what a key decides changes (the settings or the format).
CACHE_FORMAT = 1


def cache_root() -> Path:
    """``$SIMPLEHANDS_CACHE_DIR``, else ``$XDG_CACHE_HOME/simplehands``, else
    ``~/.cache/simplehands``."""
    explicit = os.environ.get("SIMPLEHANDS_CACHE_DIR")
    if explicit:
        return Path(explicit)
    root = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(root) / "simplehands"


def parts_key(
    vertices: NDArray[np.float64], faces: NDArray[np.int64], settings: dict[str, Any]
) -> str:
    """SHA-256 (hex) of the mesh's exact bytes and the decomposition settings."""
    h = hashlib.sha256(f"simplehands-convex-{CACHE_FORMAT}".encode())
    h.update(json.dumps(settings, sort_keys=True).encode())
    v = np.ascontiguousarray(vertices, dtype="<f8")
    f = np.ascontiguousarray(faces, dtype="<i8")
    h.update(np.array(v.shape, dtype="<i8").tobytes() + v.tobytes())
    h.update(np.array(f.shape, dtype="<i8").tobytes() + f.tobytes())
    return h.hexdigest()


def _path(key: str) -> Path:
    return cache_root() / "convex" / f"{key}.npz"


def load_parts(key: str, max_parts: int) -> tuple[NDArray[np.float64], ...] | None:
    """The cached parts of ``key``, or None if absent or not valid."""
    path = _path(key)
    if not path.is_file():
        return None
    try:
        with np.load(path, allow_pickle=False) as data:
            stored = str(data["key"])
            counts = np.array(data["counts"], dtype=np.int64)
            verts = np.array(data["vertices"], dtype=np.float64)
    except (OSError, KeyError, ValueError, zipfile.BadZipFile):
        return None
    if (
        stored != key
        or counts.ndim != 1
        or not 1 <= len(counts) <= max_parts
        or np.any(counts < 4)
        or verts.shape != (int(counts.sum()), 3)
        or not np.all(np.isfinite(verts))
    ):
        return None
    return tuple(np.split(verts, np.cumsum(counts)[:-1]))


def save_parts(key: str, parts: tuple[NDArray[np.float64], ...]) -> Path | None:
    """Store ``parts`` under ``key`` (atomically); None if the cache is not writable."""
    path = _path(key)
    try:
        with atomic_path(path) as tmp, open(tmp, "wb") as f:
            np.savez(
                f,
                key=np.array(key),
                counts=np.array([len(p) for p in parts], dtype=np.int64),
                vertices=np.concatenate(parts).astype(np.float64),
            )
    except OSError:
        return None  # a read-only home: decompose again next time, never fail
    return path
