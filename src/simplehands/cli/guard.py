"""The CLI's guarded boundary: destinations checked before any work, files read safely.

Every command checks its destinations (``--out``, ``--report``, ``--video``,
``--frames``, ``--plot``, ``--cache``) here before the first grasp, so that a run is
never lost to a folder found unwritable at the end; and reads every input file
through :func:`read_text`, which turns ``OSError`` and ``UnicodeDecodeError`` into one
:class:`~simplehands.errors.SimpleHandsError` line (the CLI exits 2).
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

from simplehands.errors import SimpleHandsError


def _reason(exc: OSError) -> str:
    return exc.strerror or type(exc).__name__


def is_table_dir(path: Path) -> bool:
    """Whether ``path`` is a folder holding grasp-table parts."""
    try:
        return path.is_dir() and any(path.glob("part-*.parquet"))
    except OSError:
        return False


def writable_dir(name: str, path: Path, *, create: bool = True) -> Path:
    """Check that ``path`` is (or can be made) a folder this process can write into.

    A probe file is created and removed, which is the only test that also holds for
    read-only mounts, full disks of inodes and ACLs (``os.access`` is not).

    Raises
    ------
    SimpleHandsError
        ``name=path`` and why it cannot be written.
    """
    if path.exists() and not path.is_dir():
        raise SimpleHandsError(f"{name}={str(path)!r} exists and is not a folder")
    try:
        if create:
            path.mkdir(parents=True, exist_ok=True)
        fd, probe = tempfile.mkstemp(prefix=".simplehands-probe.", dir=path)
        os.close(fd)
        os.unlink(probe)
    except OSError as exc:
        raise SimpleHandsError(
            f"{name}={str(path)!r} is not writable ({_reason(exc)}); choose another folder"
        ) from None
    return path


def writable_file(name: str, path: Path, *, suffixes: tuple[str, ...] = ()) -> Path:
    """Check that the file ``path`` can be written: its folder writable, not a table.

    Raises
    ------
    SimpleHandsError
        If ``path`` is a folder, lies in a grasp-table folder, has the wrong suffix,
        or its folder cannot be written.
    """
    if path.is_dir():
        raise SimpleHandsError(f"{name}={str(path)!r} is a folder; expected a file name")
    if suffixes and path.suffix.lower() not in suffixes:
        raise SimpleHandsError(
            f"{name}={str(path)!r} has the wrong suffix; expected {' or '.join(suffixes)}"
        )
    parent = path.parent if str(path.parent) else Path(".")
    if is_table_dir(parent):
        raise SimpleHandsError(
            f"{name}={str(path)!r} lies in a grasp-table folder, which must hold only its "
            "parts; choose another folder"
        )
    writable_dir(name, parent)
    return path


def read_text(name: str, path: Path, *, limit: int = 16 * 2**20) -> str:
    """Read a UTF-8 text file of at most ``limit`` bytes; every failure is one line."""
    try:
        size = path.stat().st_size
        if size > limit:
            raise SimpleHandsError(
                f"{name}={str(path)!r} is {size} bytes; at most {limit} are read"
            )
        return path.read_text(encoding="utf-8")
    except OSError as exc:
        raise SimpleHandsError(f"{name}={str(path)!r} cannot be read ({_reason(exc)})") from None
    except UnicodeDecodeError as exc:
        raise SimpleHandsError(
            f"{name}={str(path)!r} is not UTF-8 text (byte {exc.start})"
        ) from None
