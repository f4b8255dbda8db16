"""MuJoCo kinematics + refinement against the analytic prism model (Fig. 9).

The refine generator knows nothing of ``stability.prism``: it closes capsule fingers on
the prism with MuJoCo's collision queries and anneals the pose to minimum spring
energy. Started at an analytic stable pose of the 3-4-5 prism (three springs, large
offsets, the setting of Sec. 2.3), it must stay there, and its fingers must stop at
the analytic line-finger angles less the capsule radius's angular size.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from simplehands.geometry.rotations import quat_from_axis_angle
from simplehands.hands.simple_hand import SimpleHandSpec
from simplehands.stability.prism import PrismGrasp
from simplehands.stability.prism_minima import find_minima
from simplehands.tables.generators import kinematic, refine
from simplehands.tables.spec import TableSpec

#: A thin capsule, so the analytic line fingers are a close model of it.
RHO = 2e-4
#: The refined pose may drift this far from the analytic minimum (m): annealing
#: proposals end at 0.05 mm and the polish is to 1e-7 in (x, y).
POSE_TOL = 5e-5
#: Angles after the first-order capsule correction asin(rho / l); what is left is
#: second order in rho / l plus the obliquity of the edge to the finger plane (measured
#: up to 5.3e-5 rad).
ANGLE_TOL = 2e-4


@pytest.fixture(scope="module")
def analytic_minima() -> list[object]:
    grasp = PrismGrasp.from_sides(0.03, 0.04, 0.05, height=0.01, palm_radius=0.05)
    return [m for m in find_minima(grasp, rng=np.random.default_rng(0)).minima if m.face == "up"]


def test_refined_prism_sits_in_the_analytic_wells(analytic_minima: list[object]) -> None:
    base = SimpleHandSpec().to_dict()
    hand = SimpleHandSpec.from_dict(
        base
        | {
            "coupling": "three-spring",
            "finger_offset": math.pi / 2,
            "finger_radius": RHO,
            "encoder_resolution": 0.0,
        }
    )
    objects = kinematic.objects_of(TableSpec(objects="prism345", generator="refine"))
    kh = kinematic.kinematic_hand(hand, objects)
    assert len(analytic_minima) == 3
    for k, m in enumerate(analytic_minima):
        x, y, psi = m.q  # type: ignore[attr-defined]
        start = np.array([x, y, 0.005, *quat_from_axis_angle(np.array([0.0, 0, 1]), psi)])
        out = refine.refine(hand, kh, start, rng=np.random.default_rng(k), iterations=60)
        assert out.stable
        assert np.linalg.norm(out.pose[:2] - start[:2]) < POSE_TOL
        angles = kh.close(out.pose).angles
        theta = np.asarray(m.theta)  # type: ignore[attr-defined]
        reach = 0.01 / np.cos(theta)  # pivot to the top edge, in the finger's plane
        np.testing.assert_allclose(angles, theta - np.arcsin(RHO / reach), atol=ANGLE_TOL)
