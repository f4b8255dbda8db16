"""The one object of a single-object ``sim`` command, from its options.

Shared by ``sim grasp|export`` for the simple hand and for the Barrett hand
(:mod:`simplehands.cli.sim_barrett`), so neither command module imports the other.
"""

from __future__ import annotations

from typing import Any


def single_object(kw: dict[str, Any]) -> Any:
    """The catalog object ``--object`` with the size options given (SI units)."""
    from simplehands.geometry import make_object

    names = ("radius", "length", "density", "scale")
    overrides = {k: kw[k] for k in names if kw.get(k) is not None}
    return make_object(kw["object_name"], **overrides)
