"""The simulation and the analytic model of Sec. 2 tell the same story.

These tests run both ``simplehands.sim`` and ``simplehands.stability`` (the library
modules never import each other, ARCHITECTURE.md).
"""

from __future__ import annotations

import numpy as np
import pytest

from simplehands.geometry import make_object
from simplehands.hands import SimpleHandSpec
from simplehands.sim import SceneSpec, run_grasp
from simplehands.stability import center_contact_angle, crossover_ratio

#: The spec's bound: settled encoders within 1 mrad of the analytic contact angle.
#: The difference is the fingers' penetration into the soft contact (~10 um over a
#: ~45 mm lever) plus the 14-bit encoder's half step (0.19 mrad).
ANGLE_TOL = 1e-3
#: "Returns to the centre": closer than this after settling (m).
CENTRED = 1e-4
#: "Drifts off": farther than this, ten times the 1 mm start offset, or not held.
DRIFTED = 1e-2


def _palm(hand: SimpleHandSpec, r: float, offset: tuple[float, float] = (0.0, 0.0)):  # type: ignore[no-untyped-def]
    scene = SceneSpec(
        kind="palm", objects=((make_object("sphere", radius=r), 1),), offset_xy=offset
    )
    return run_grasp(hand, scene, rng=np.random.default_rng(0))


@pytest.mark.parametrize("r", [0.025, 0.03, 0.04])
@pytest.mark.parametrize(
    "hand",
    [
        SimpleHandSpec(),
        SimpleHandSpec(coupling="stall"),
        # Same squeeze as the four-spring default (0.2 N m a finger): the large-offset
        # springs at the default k_f squeeze three times harder and sink deeper.
        SimpleHandSpec(coupling="three-spring", finger_stiffness=0.15),
        # The centred contact angle does not depend on the number of fingers.
        SimpleHandSpec(n_fingers=4),
    ],
    ids=lambda h: f"{h.coupling}-{h.n_fingers}",
)
def test_centred_sphere_encoders_equal_the_contact_angle(hand: SimpleHandSpec, r: float) -> None:
    out = _palm(hand, r)
    assert out.status == "ok"
    theta_c = center_contact_angle(r, hand.palm_radius, hand.finger_radius)
    np.testing.assert_allclose(out.encoders, theta_c, atol=ANGLE_TOL)


def test_fig5_crossover_small_spheres_drift_large_ones_centre() -> None:
    """Large offsets (three-spring, theta_0 = pi/2): the centred grasp is unstable
    below the crossover r/R of Fig. 5 (for fingers of radius rho/R = 0.1) and stable
    above it. Started 1.1 mm off-centre, spheres at 0.8 and 1.25 times the crossover
    radius must drift off and come back respectively."""
    hand = SimpleHandSpec(coupling="three-spring")
    ratio = crossover_ratio(finger_radius=hand.finger_radius / hand.palm_radius)
    assert ratio is not None
    r_c = ratio * hand.palm_radius
    offset = (0.001, 0.0005)
    small = _palm(hand, 0.8 * r_c, offset)
    large = _palm(hand, 1.25 * r_c, offset)
    assert large.held.tolist() == [True]
    assert np.hypot(*large.object_poses[0, :2]) < CENTRED
    assert not small.held[0] or np.hypot(*small.object_poses[0, :2]) > DRIFTED
