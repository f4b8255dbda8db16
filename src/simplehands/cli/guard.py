"""The CLI's guarded boundary: typed bounded options, destinations, files read safely.

Options are parsed by the types here (:class:`FiniteFloat`, :data:`SEED`, ...), so a
NaN, an infinity, a negative seed or a count beyond any sensible run is a usage error
(one line, exit 2) before any work.

Every command checks its destinations (``--out``, ``--report``, ``--video``,
``--frames``, ``--plot``, ``--cache``) here before the first grasp, so that a run is
never lost to a folder found unwritable at the end; and reads every input file
through :func:`read_text`, which turns ``OSError`` and ``UnicodeDecodeError`` into one
:class:`~simplehands.errors.SimpleHandsError` line (the CLI exits 2).
"""

from __future__ import annotations

import math
import os
import tempfile
from pathlib import Path
from typing import Any

import click

from simplehands.errors import ParameterError, SimpleHandsError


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


def _name(param: click.Parameter | None) -> str:
    opts = getattr(param, "opts", None)
    return str(opts[0]) if opts else (param.name or "value") if param else "value"


class FiniteFloat(click.ParamType):
    """A float option that must be finite and inside ``[low, high]`` (bounds optional).

    ``click.FloatRange`` lets NaN through (every comparison with NaN is false), so
    the CLI's numbers are parsed by this type instead: a bad value is a
    :class:`~simplehands.errors.ParameterError` (one line naming the option, the value
    and what is allowed; exit 2) before any work.
    """

    name = "number"

    def __init__(
        self,
        low: float | None = None,
        high: float | None = None,
        *,
        low_open: bool = False,
        high_open: bool = False,
        unit: str = "",
    ) -> None:
        self.low, self.high = low, high
        self.low_open, self.high_open = low_open, high_open
        self.unit = unit

    def allowed(self) -> str:
        unit = f" ({self.unit})" if self.unit else ""
        if self.low is None and self.high is None:
            return f"a finite number{unit}"
        lo = "-inf" if self.low is None else f"{self.low:g}"
        hi = "inf" if self.high is None else f"{self.high:g}"
        left = "(" if self.low_open or self.low is None else "["
        right = ")" if self.high_open or self.high is None else "]"
        return f"a finite number in {left}{lo}, {hi}{right}{unit}"

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None) -> Any:
        try:
            v = float(value)
        except (TypeError, ValueError):
            raise ParameterError(_name(param), value, self.allowed()) from None
        bad = not math.isfinite(v)
        if self.low is not None:
            bad |= v <= self.low if self.low_open else v < self.low
        if self.high is not None:
            bad |= v >= self.high if self.high_open else v > self.high
        if bad:
            raise ParameterError(_name(param), value, self.allowed())
        return v


class BoundedInt(click.ParamType):
    """An integer option in ``[low, high]``: no float, no bool, no unbounded count."""

    name = "integer"

    def __init__(self, low: int, high: int) -> None:
        self.low, self.high = low, high

    def convert(self, value: Any, param: click.Parameter | None, ctx: click.Context | None) -> Any:
        allowed = f"an integer in [{self.low}, {self.high}]"
        if isinstance(value, bool):
            raise ParameterError(_name(param), value, allowed)
        try:
            v = value if isinstance(value, int) else int(str(value).strip(), 10)
        except ValueError:
            raise ParameterError(_name(param), value, allowed) from None
        if not self.low <= v <= self.high:
            raise ParameterError(_name(param), v, allowed)
        return v


#: Seeds: numpy takes any integer >= 0; 2**63 - 1 keeps them exact in JSON and Parquet.
SEED = BoundedInt(0, 2**63 - 1)
#: Worker processes: beyond a few hundred a local pool only thrashes.
WORKERS = BoundedInt(0, 512)
#: Friction coefficients (MuJoCo's sliding friction; rubber on rubber is about 1-2).
FRICTION = FiniteFloat(0.0, 10.0)


def read_toml(name: str, path: Path) -> dict[str, Any]:
    """Parse a TOML file; unreadable, non-UTF-8 or malformed files are one line."""
    import tomllib

    text = read_text(name, path)
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise SimpleHandsError(f"{name}={str(path)!r} is not valid TOML ({exc})") from None
