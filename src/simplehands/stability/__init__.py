"""Analytic quasi-static models of the simple hand (the paper's Sec. 2).

Pure, vectorized math: specs and arrays in, arrays or frozen results out. No I/O,
no MuJoCo.
"""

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

__all__ = [
    "FingerLayout",
    "SphereGrasp",
    "center_contact_angle",
    "center_eigenvalues",
    "crossover_ratio",
    "finger_angle_derivatives",
    "finger_angles",
    "potential_derivatives",
]
