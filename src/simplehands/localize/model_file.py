"""A localizer's file: ``.npz`` arrays and JSON settings, a digest, checked on load.

A model file is a zip of ``.npy`` arrays (no pickle) written by
:meth:`Localizer.save`; it carries a SHA-256 digest of its arrays and settings
(``digest``), so that a flipped byte, a truncated copy or an edited array is found on
load instead of serving wrong poses. :func:`read_model_file` checks, before a model
is built from it: the size of the file and of every member (a zip bomb is refused
unread), the keys, dtypes and shapes of the arrays, that their lengths agree, that
the numbers are finite where they must be and in range, and the digest. Every fault
is one :class:`~simplehands.errors.SimpleHandsError` naming the file.
"""

from __future__ import annotations

import hashlib
import json
import zipfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from simplehands._atomic import atomic_path
from simplehands.errors import SimpleHandsError
from simplehands.localize.settings import LocalizerSettings

#: Version of the model file: 2 adds a content digest, checked on load.
FORMAT_VERSION = 2

#: Largest model file read, and largest total of its uncompressed arrays (bytes).
MAX_FILE_BYTES = 2**30
MAX_ARRAY_BYTES = 4 * 2**30
#: The arrays of a model file, and the dtype kind each must have.
ARRAYS: dict[str, str] = {
    "features": "f",
    "counts": "i",
    "classes": "i",
    "poses": "f",
    "representatives": "f",
    "count_map_x": "f",
    "count_map_y": "f",
    "accept_map_x": "f",
    "accept_map_y": "f",
    "load_unit": "f",
    "settings_json": "u",
}


def content_digest(arrays: Mapping[str, NDArray[Any]]) -> str:
    """SHA-256 over every array's name, dtype, shape and bytes (``digest`` left out)."""
    h = hashlib.sha256()
    for name in sorted(arrays):
        if name == "digest":
            continue
        a = np.ascontiguousarray(arrays[name])
        h.update(f"{name}|{a.dtype.str}|{a.shape}|".encode())
        h.update(a.tobytes())
    return h.hexdigest()


def digest_array(arrays: Mapping[str, NDArray[Any]]) -> NDArray[np.uint8]:
    """The ``digest`` member to save beside ``arrays``."""
    return np.frombuffer(content_digest(arrays).encode(), dtype=np.uint8)


def model_arrays(model: Any) -> dict[str, NDArray[Any]]:
    """The arrays a fitted :class:`~simplehands.localize.Localizer` is saved as."""
    return {
        "features": model.features_,
        "counts": model.counts_,
        "classes": model.pose_classes_,
        "poses": model.poses_,
        "representatives": model.representatives_,
        "count_map_x": model.count_map_.x,
        "count_map_y": model.count_map_.y,
        "accept_map_x": model.accept_map_.x,
        "accept_map_y": model.accept_map_.y,
        "load_unit": np.array([model.load_unit_]),
    }


def write_model_file(path: Path, arrays: Mapping[str, NDArray[Any]], doc: dict[str, Any]) -> Path:
    """Write ``arrays`` and the settings document ``doc`` (+ format and digest) atomically."""
    text = json.dumps({"format_version": FORMAT_VERSION, **doc})
    members = dict(arrays, settings_json=np.frombuffer(text.encode(), dtype=np.uint8))
    members = {k: np.ascontiguousarray(v) for k, v in members.items()}
    with atomic_path(path) as tmp, open(tmp, "wb") as fh:
        # numpy's stub types **kwds as its allow_pickle flag; they are arrays here.
        np.savez_compressed(fh, digest=digest_array(members), **members)  # type: ignore[arg-type]
    return path


def read_localizer(
    path: Path, symmetry_from_meta: Any
) -> tuple[dict[str, NDArray[Any]], LocalizerSettings, dict[str, Any], Any]:
    """The checked arrays, settings, meta and symmetry group of a model file.

    Raises
    ------
    SimpleHandsError
        For a file that is not an intact model of :data:`FORMAT_VERSION`, or whose
        settings or meta are not valid.
    """
    arrays, doc = read_model_file(path)
    if doc.get("format_version") != FORMAT_VERSION:
        raise SimpleHandsError(
            f"model={str(path)!r} has format {doc.get('format_version')!r}, expected "
            f"{FORMAT_VERSION} (refit it with 'localize fit')"
        )
    meta = doc["meta"]
    try:
        settings = LocalizerSettings(**doc["settings"])
        symmetry = symmetry_from_meta(meta)
    except (TypeError, KeyError, ValueError) as exc:
        raise SimpleHandsError(
            f"model={str(path)!r} is not a valid simplehands model: bad settings or meta "
            f"({_first_line(exc)})"
        ) from None
    return arrays, settings, meta, symmetry


def read_model_file(path: Path) -> tuple[dict[str, NDArray[Any]], dict[str, Any]]:
    """The checked arrays and settings document of a model file.

    Raises
    ------
    SimpleHandsError
        ``model='PATH' ...: the fault`` for any file that is not an intact model.
    """
    what = f"model={str(path)!r}"

    def fault(text: str) -> SimpleHandsError:
        return SimpleHandsError(f"{what} is not a valid simplehands model: {text}")

    try:
        size = path.stat().st_size
        if size > MAX_FILE_BYTES:
            raise fault(f"{size} bytes, more than the {MAX_FILE_BYTES} read")
        with zipfile.ZipFile(path) as zf:
            infos = zf.infolist()
            total = sum(i.file_size for i in infos)
            if len(infos) > 64 or total > MAX_ARRAY_BYTES:
                raise fault(f"{len(infos)} members of {total} bytes uncompressed (too large)")
        with np.load(path, allow_pickle=False) as data:
            arrays = {k: data[k] for k in data.files}
    except SimpleHandsError:
        raise
    except IsADirectoryError:
        raise fault("a folder, not a file") from None
    except FileNotFoundError:
        raise SimpleHandsError(f"{what} does not exist") from None
    except Exception as exc:
        # zipfile and np.load raise a dozen kinds on a damaged file (BadZipFile,
        # zlib.error, EOFError, struct.error, ValueError, NotImplementedError for an
        # unknown compression, RuntimeError for "encrypted"): all are this one fault.
        raise fault(f"unreadable ({type(exc).__name__}: {_first_line(exc)})") from None
    missing = sorted((set(ARRAYS) | {"digest"}) - set(arrays))
    extra = sorted(set(arrays) - set(ARRAYS) - {"digest"})
    if missing or extra:
        raise fault(f"missing arrays {missing}, unknown arrays {extra}")
    stored = arrays["digest"]
    if stored.dtype != np.uint8 or stored.ndim != 1:
        raise fault("a malformed digest")
    if bytes(stored.tobytes()).decode("ascii", "replace") != content_digest(arrays):
        raise fault("its content does not match its digest (damaged or edited)")
    for name, kind in ARRAYS.items():
        if arrays[name].dtype.kind != kind:
            raise fault(f"array {name!r} has dtype {arrays[name].dtype}, expected kind {kind!r}")
    try:
        doc = json.loads(arrays["settings_json"].tobytes().decode("utf-8"))
    except (UnicodeDecodeError, ValueError) as exc:
        raise fault(f"settings are not JSON ({_first_line(exc)})") from None
    if not isinstance(doc, dict) or not isinstance(doc.get("settings"), dict):
        raise fault("settings are not a settings document")
    if not isinstance(doc.get("meta"), dict):
        raise fault("no 'meta' document")
    problem = _check_arrays(arrays, doc)
    if problem:
        raise fault(problem)
    return arrays, doc


def _check_arrays(a: Mapping[str, NDArray[Any]], doc: Mapping[str, Any]) -> str:
    """What is wrong with the arrays (shapes, lengths, ranges), or ``""``."""
    X, counts, classes, poses = a["features"], a["counts"], a["classes"], a["poses"]
    reps = a["representatives"]
    if X.ndim != 2 or X.shape[0] < 1 or X.shape[1] < 1:
        return f"features have shape {X.shape}, expected (n >= 1, d >= 1)"
    n = X.shape[0]
    for name, arr, shape in (
        ("counts", counts, (n,)),
        ("classes", classes, (n,)),
        ("poses", poses, (n, 7)),
        ("load_unit", a["load_unit"], (1,)),
    ):
        if arr.shape != shape:
            return f"{name} have shape {arr.shape}, expected {shape} (lengths must agree)"
    if reps.ndim != 2 or reps.shape[1] != 7:
        return f"representatives have shape {reps.shape}, expected (k, 7)"
    if not np.all(np.isfinite(X)):
        return "features hold NaN or inf"
    if not np.all((counts >= 0) & (counts <= 2)):
        return "counts outside 0..2"
    k = reps.shape[0]
    if not np.all((classes >= -1) & (classes < k)):
        return f"classes outside -1..{k - 1}"
    if np.any(classes[counts != 1] >= 0):
        return "a pose class on a grasp that did not hold one object"
    if not np.all(np.isfinite(poses[counts == 1])) or not np.all(np.isfinite(reps)):
        return "single-object poses or representatives hold NaN or inf"
    unit = float(a["load_unit"][0])
    if not (np.isfinite(unit) and unit > 0):
        return f"load_unit {unit!r}, expected a finite number > 0"
    for m in ("count_map", "accept_map"):
        x, y = a[f"{m}_x"], a[f"{m}_y"]
        if x.ndim != 1 or x.shape != y.shape or x.size < 1:
            return f"{m} knots have shapes {x.shape} and {y.shape}, expected equal (m >= 1,)"
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(y))):
            return f"{m} holds NaN or inf"
        if np.any(np.diff(x) < 0) or np.any(np.diff(y) < 0) or np.any((y < 0) | (y > 1)):
            return f"{m} is not a non-decreasing map into [0, 1]"
    settings = doc["settings"]
    extra = int(bool(settings.get("use_actuator"))) + int(bool(settings.get("use_load")))
    n_enc = doc["meta"].get("n_encoders")
    if isinstance(n_enc, int) and X.shape[1] != n_enc + extra:
        return f"{X.shape[1]} feature columns, but {n_enc} encoders and {extra} more features"
    return ""


def _first_line(exc: BaseException) -> str:
    lines = str(exc).strip().splitlines()
    return lines[0] if lines else type(exc).__name__
