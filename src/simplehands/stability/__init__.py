"""Analytic quasi-static models of the simple hand (the paper's Sec. 2).

Pure, vectorized math: specs and arrays in, arrays or frozen results out. No I/O,
no MuJoCo. Functions named like their module (``basin.basin``,
``sphere_sweep.sphere_sweep``) are not re-exported here, so that
``import simplehands.stability.basin`` keeps naming the module.
"""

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
