"""A TOML writer for the flat tables the package writes (hand specs).

Reading uses the standard library's :mod:`tomllib`; the standard library has no writer,
and the few flat tables written here (scalars and lists of scalars) do not justify a
runtime dependency.
"""

from __future__ import annotations

import math
from typing import Any

from simplehands.errors import SimpleHandsError


def _string(text: str) -> str:
    """A TOML basic string: quote, backslash and control characters escaped."""
    out = []
    for ch in text:
        if ch in '"\\':
            out.append("\\" + ch)
        elif ord(ch) < 0x20 or ord(ch) == 0x7F:
            out.append(f"\\u{ord(ch):04x}")
        else:
            out.append(ch)
    return '"' + "".join(out) + '"'


def _value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        if math.isnan(value):
            return "nan"
        if math.isinf(value):
            return "inf" if value > 0 else "-inf"
        # repr round-trips a float exactly; TOML needs a dot or exponent in a float.
        text = repr(value)
        return text if any(c in text for c in ".eE") else text + ".0"
    if isinstance(value, str):
        return _string(value)
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_value(v) for v in value) + "]"
    raise SimpleHandsError(f"cannot write {value!r} ({type(value).__name__}) as a TOML value")


def dumps_table(name: str, data: dict[str, Any]) -> str:
    """TOML text of one table ``[name]`` holding ``data``'s scalars and lists.

    Examples
    --------
    >>> print(dumps_table("hand", {"n_fingers": 3, "palm_radius": 0.04}), end="")
    [hand]
    n_fingers = 3
    palm_radius = 0.04
    """
    lines = [f"[{name}]"]
    for key, value in data.items():
        if not key.replace("_", "").isalnum():
            raise SimpleHandsError(f"cannot write the key {key!r} as a bare TOML key")
        lines.append(f"{key} = {_value(value)}")
    return "\n".join(lines) + "\n"
