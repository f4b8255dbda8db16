"""The quasi-static energy of the simple hand holding an object (Sec. 2, Sec. 3.3).

Given where each finger is stopped — its contact angle with the object, or the closing
limit for a finger that touches nothing — the hand's springs settle at the minimum of
their potential, which depends on the coupling (Sec. 2.2):

- ``three-spring``: each finger its own spring to ``finger_offset``;
- ``four-spring``: finger springs to one actuator coordinate held by a soft motor spring;
  solved by the paper's enumeration of contact subsets
  (:func:`simplehands.stability.four_spring.solve_bounds`);
- ``stall``: finger springs to an actuator driven by a constant stall torque tau, whose
  potential is -tau phi.

The total adds the object's gravitational energy m g z. The refinement of
Fig. 11c minimizes this total over the object's pose.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from simplehands.hands.simple_hand import SimpleHandSpec
from simplehands.stability.four_spring import solve_bounds

GRAVITY = 9.81


@dataclass(frozen=True, slots=True)
class HandEnergy:
    """The springs' equilibrium for given finger stops.

    Attributes
    ----------
    energy : float, J
        Spring potential (plus the stall actuator's -tau phi).
    angles : (N,) float, rad
        Finger angles at equilibrium (a finger not stopped follows the actuator).
    actuator : float, rad
        Actuator coordinate (NaN for ``three-spring``, which has none).
    """

    energy: float
    angles: NDArray[np.float64]
    actuator: float


def spring_equilibrium(hand: SimpleHandSpec, stops: NDArray[np.float64]) -> HandEnergy:
    """Equilibrium of the hand's springs with finger i unable to pass ``stops[i]``."""
    b = np.minimum(np.asarray(stops, dtype=np.float64), hand.close_limit)
    kf = hand.finger_stiffness
    if hand.coupling == "three-spring":
        theta = np.minimum(b, hand.finger_offset)
        e = 0.5 * kf * float(np.sum((theta - hand.finger_offset) ** 2))
        return HandEnergy(e, theta, float("nan"))
    if hand.coupling == "four-spring":
        eq = solve_bounds(b, kf, hand.motor_stiffness, hand.motor_offset)
        return HandEnergy(float(eq.energy), np.array(eq.theta), float(eq.phi))
    # Stall: the actuator turns until the finger springs resist with the stall torque,
    # k_f sum_i max(phi - b_i, 0) = tau, a monotone piecewise-linear equation in phi.
    tau = hand.stall_torque
    order = np.sort(b)
    phi = order[0]
    for j in range(1, b.size + 1):
        # With the j lowest stops engaged, phi solves k_f sum_{i<j} (phi - b_i) = tau.
        phi = (tau / kf + float(np.sum(order[:j]))) / j
        if j == b.size or phi <= order[j]:
            break
    theta = np.minimum(b, phi)
    e = 0.5 * kf * float(np.sum((phi - theta) ** 2)) - tau * phi
    return HandEnergy(e, theta, float(phi))


def gravity_energy(mass: float, height: float) -> float:
    """m g z of the object, J (z of its centre of mass above the palm, m)."""
    return float(mass * GRAVITY * height)


def spring_energy_at(hand: SimpleHandSpec, angles: NDArray[np.float64], actuator: float) -> float:
    """Spring potential (J) of the hand at measured finger angles and actuator coordinate.

    The same potentials as :func:`spring_equilibrium`, evaluated where the simulation
    ended rather than minimized: ``three-spring`` 1/2 k_f sum (theta - theta_0)^2,
    ``four-spring`` 1/2 k_f sum (theta - phi)^2 + 1/2 k_m (phi - phi_0)^2, ``stall``
    1/2 k_f sum (theta - phi)^2 - tau phi.
    """
    theta = np.asarray(angles, dtype=np.float64)
    kf = hand.finger_stiffness
    if hand.coupling == "three-spring":
        return 0.5 * kf * float(np.sum((theta - hand.finger_offset) ** 2))
    fingers = 0.5 * kf * float(np.sum((theta - actuator) ** 2))
    if hand.coupling == "four-spring":
        return fingers + 0.5 * hand.motor_stiffness * (actuator - hand.motor_offset) ** 2
    return fingers - hand.stall_torque * actuator
