"""Analytic quasi-static models of the simple hand (the paper's Sec. 2).

Pure, vectorized math: specs and arrays in, arrays or frozen results out. No I/O,
no MuJoCo.
"""

from simplehands.stability.basin import Basin, basin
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
from simplehands.stability.sphere_sweep import SphereSweep, center_hessians, sphere_sweep

__all__ = [
    "Basin",
    "CubicTerm",
    "FingerLayout",
    "SphereGrasp",
    "SphereSweep",
    "basin",
    "center_contact_angle",
    "center_eigenvalues",
    "center_hessians",
    "crossover_ratio",
    "cubic_term",
    "finger_angle_derivatives",
    "finger_angles",
    "potential_derivatives",
    "sphere_sweep",
]
