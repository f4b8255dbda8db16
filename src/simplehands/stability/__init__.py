"""Analytic quasi-static models of the simple hand (the paper's Sec. 2).

Pure, vectorized math: specs and arrays in, arrays or frozen results out. No I/O,
no MuJoCo. Functions named like their module (``basin.basin``,
``sphere_sweep.sphere_sweep``) are not re-exported here, so that
``import simplehands.stability.basin`` keeps naming the module.


Names are imported on first use (PEP 562): importing one submodule, e.g.
``four_spring`` for a table's spring energy, does not import SciPy's optimizers that
the sphere analysis needs (about a second of start-up).
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from simplehands.stability.basin import Basin
    from simplehands.stability.cubic import CubicTerm, cubic_term
    from simplehands.stability.layout import FingerLayout
    from simplehands.stability.sphere import (
        SphereGrasp,
        center_eigenvalues,
        crossover_ratio,
        potential_derivatives,
    )
    from simplehands.stability.sphere_angles import (
        center_contact_angle,
        finger_angle_derivatives,
        finger_angles,
    )
    from simplehands.stability.sphere_sweep import SphereSweep, center_hessians

#: Public name -> the submodule that defines it.
_SOURCES = {
    "Basin": "basin",
    "CubicTerm": "cubic",
    "cubic_term": "cubic",
    "FingerLayout": "layout",
    "SphereGrasp": "sphere",
    "center_eigenvalues": "sphere",
    "crossover_ratio": "sphere",
    "potential_derivatives": "sphere",
    "center_contact_angle": "sphere_angles",
    "finger_angle_derivatives": "sphere_angles",
    "finger_angles": "sphere_angles",
    "SphereSweep": "sphere_sweep",
    "center_hessians": "sphere_sweep",
}


def __getattr__(name: str) -> Any:
    source = _SOURCES.get(name)
    if source is None:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    value = getattr(importlib.import_module(f"{__name__}.{source}"), name)
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(globals()) | set(_SOURCES))


__all__ = [
    "Basin",
    "CubicTerm",
    "FingerLayout",
    "SphereGrasp",
    "SphereSweep",
    "center_contact_angle",
    "center_eigenvalues",
    "center_hessians",
    "crossover_ratio",
    "cubic_term",
    "finger_angle_derivatives",
    "finger_angles",
    "potential_derivatives",
]
