"""The ``refine`` generator: kinematic samples annealed to minimum energy (Fig. 11c).

Sec. 3.3: "the kinematic samples are perturbed into the nearest statically stable
minimum energy configuration using simulated annealing". Starting from a kinematic
sample, the object slides on the palm — its resting face kept, its planar pose
(x, y, psi) free — and at every candidate the fingers re-close onto it; the energy
is the hand's spring potential plus gravity (:mod:`simplehands.tables.energy`).
Metropolis moves at a falling temperature explore the nearby wells; a Nelder-Mead
polish then settles in the best one found. Candidates where a finger loses the object
are rejected (the object would fall out): if the minimum found still sits on that
boundary, or its Hessian is not positive semi-definite with neutral flat directions,
the pose is not a stable grasp: the sample records the object as not held and the
encoders of the empty hand it leaves behind.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray
from scipy.optimize import minimize

from simplehands.geometry.rotations import quat_from_axis_angle, quat_multiply
from simplehands.hands.simple_hand import SimpleHandSpec
from simplehands.sim.kinematic import KinematicHand
from simplehands.tables.energy import spring_equilibrium
from simplehands.tables.generators import kinematic
from simplehands.tables.generators.common import base_row, hand_of, initial_pose, objects_of
from simplehands.tables.spec import TableSpec

#: Annealing schedule: iterations, and proposal steps (m, rad) shrinking geometrically.
ITERATIONS = 150
STEP_XY = (1e-3, 5e-5)
STEP_PSI = (0.05, 2.5e-3)
#: Temperatures relative to the finger stiffness k_f (J): k_f (0.01 rad)^2 ... k_f 1e-7.
TEMPERATURE = (1e-4, 1e-7)
#: Nelder-Mead iterations of the final polish (each one or two closures).
POLISH_ITERATIONS = 120
#: Finite-difference steps of the stability check's Hessian (m, m, rad).
HESS_STEP = np.array([2e-5, 2e-5, 5e-4])
#: Energy changes below this (relative) along a flat direction make it neutral.
SYMMETRY_RTOL = 1e-12
#: Curvatures below this fraction of the largest count as flat.
FLAT_RTOL = 1e-6
#: How far (in Hessian steps) a flat direction is probed for neutrality.
NEUTRAL_STEPS = 20.0


@dataclass(frozen=True, slots=True)
class Refined:
    """The annealed pose and energies (J)."""

    pose: NDArray[np.float64]
    energy_before: float
    energy_after: float
    stable: bool


def planar_pose(base: NDArray[np.float64], q: NDArray[np.float64]) -> NDArray[np.float64]:
    """``base`` moved by (dx, dy) and turned by psi about the palm normal."""
    dx, dy, psi = q
    yaw = quat_from_axis_angle(np.array([0.0, 0.0, 1.0]), psi)
    quat = quat_multiply(yaw, base[3:])
    # Rotating about the object origin's vertical keeps the resting height exact.
    return np.array([base[0] + dx, base[1] + dy, base[2], *quat])


def spring_energy(
    hand: SimpleHandSpec,
    kh: KinematicHand,
    pose: NDArray[np.float64],
    guess: NDArray[np.float64] | None = None,
) -> tuple[float, NDArray[np.float64]]:
    """Spring energy with the object at ``pose`` (+inf if a finger misses it), and the
    finger stops (a guess for the next nearby pose)."""
    grasp = kh.close(pose, guess)
    if not np.all(grasp.touching):
        return math.inf, grasp.angles
    return spring_equilibrium(hand, grasp.angles).energy, grasp.angles


def refine(
    hand: SimpleHandSpec,
    kh: KinematicHand,
    start: NDArray[np.float64],
    *,
    rng: np.random.Generator,
    iterations: int = ITERATIONS,
) -> Refined:
    """Anneal the planar pose of the object from ``start`` (hand frame) to low energy.

    Gravity is constant while the object slides on one face, so only the spring
    energy changes; the returned energies are spring energies.
    """

    last: list[NDArray[np.float64] | None] = [None]

    def energy(q: NDArray[np.float64]) -> float:
        e, angles = spring_energy(hand, kh, planar_pose(start, q), last[0])
        if math.isfinite(e):
            last[0] = angles  # candidates stay close: warm-start the next closure
        return e

    q = np.zeros(3)
    e = e0 = energy(q)
    best_q, best_e = q.copy(), e
    kf = hand.finger_stiffness
    for k in range(iterations):
        frac = k / max(iterations - 1, 1)
        temp = kf * TEMPERATURE[0] * (TEMPERATURE[1] / TEMPERATURE[0]) ** frac
        sxy = STEP_XY[0] * (STEP_XY[1] / STEP_XY[0]) ** frac
        spsi = STEP_PSI[0] * (STEP_PSI[1] / STEP_PSI[0]) ** frac
        cand = q + rng.normal(size=3) * np.array([sxy, sxy, spsi])
        ec = energy(cand)
        if ec <= e or (math.isfinite(ec) and rng.uniform() < math.exp(-(ec - e) / temp)):
            q, e = cand, ec
            if e < best_e:
                best_q, best_e = q.copy(), e
    polished = minimize(
        energy,
        best_q,
        method="Nelder-Mead",
        options={
            "xatol": 1e-7,
            "fatol": 1e-12,
            "maxiter": 300,
            "initial_simplex": _simplex(best_q),
        },
    )
    if polished.fun <= best_e:
        best_q, best_e = np.asarray(polished.x), float(polished.fun)
    return Refined(planar_pose(start, best_q), e0, best_e, _stable(energy, best_q))


def _simplex(q: NDArray[np.float64]) -> NDArray[np.float64]:
    steps = np.diag([2e-4, 2e-4, 1e-2])
    return np.vstack([q, q + steps])


def _stable(energy: Any, q: NDArray[np.float64]) -> bool:
    """A local minimum away from the loss-of-contact boundary.

    The Hessian (central differences, in units of the steps ``HESS_STEP``) must be
    positive semi-definite, and every direction whose curvature vanishes must be
    *neutral*: the energy does not change at all along it, a step of ``NEUTRAL_STEPS``
    either way (turning a sphere about the palm normal, sliding a lying cylinder along
    its axis). Such a direction is a continuous family of equilibria — the paper's
    non-isolated poses (Sec. 2.3) — not an instability; the grasp is held.
    """
    h = HESS_STEP
    e0 = energy(q)
    if not math.isfinite(e0):
        return False
    hess = np.zeros((3, 3))
    for i in range(3):
        for j in range(i, 3):
            ei, ej = np.eye(3)[i] * h[i], np.eye(3)[j] * h[j]
            f = [energy(q + ei + ej), energy(q + ei - ej), energy(q - ei + ej), energy(q - ei - ej)]
            if not all(math.isfinite(v) for v in f):
                return False
            # Dimensionless: the curvature over one step in each coordinate.
            hess[i, j] = hess[j, i] = (f[0] - f[1] - f[2] + f[3]) / 4.0
    lam, vecs = np.linalg.eigh(hess)
    scale = max(float(np.max(np.abs(lam))), 1e-300)
    for k in range(3):
        if lam[k] > FLAT_RTOL * scale:
            continue
        step = NEUTRAL_STEPS * h * vecs[:, k]
        for e in (energy(q + step), energy(q - step)):
            if not (math.isfinite(e) and abs(e - e0) <= SYMMETRY_RTOL * (1.0 + abs(e0))):
                return False
    return True


def sample(spec: TableSpec, sample_id: int, *, rng: np.random.Generator) -> dict[str, Any]:
    """One refined grasp-table row."""
    hand = hand_of(spec)
    objects = objects_of(spec)
    obj = objects[0][0]
    init = initial_pose(spec, rng=rng)
    start = kinematic.resting_pose_in_hand(obj, init.offset_xy, init.quat)
    kh = kinematic.kinematic_hand(hand, objects)
    before = kinematic.grasp_row(spec, hand, start, rng=rng)
    refined = refine(hand, kh, start, rng=rng)
    row: dict[str, Any] = base_row(spec, hand)
    row |= {"init_pose": [float(v) for v in start], "grasp_xy_yaw": [0.0] * 3}
    row |= kinematic.grasp_row(spec, hand, refined.pose, rng=rng)
    row["encoders_before"] = before["encoders"]
    if not refined.stable:
        # No stable pose nearby: the object slides out of the grasp and the fingers
        # close on nothing, so the encoders read the empty hand.
        empty = spring_equilibrium(hand, np.full(hand.n_fingers, hand.close_limit))
        row |= {
            "held": [False],
            "n_held": 0,
            "final_pose": None,
            "success": False,
            "encoders": kinematic.read_encoders(hand, empty.angles, rng=rng),
            "actuator": None if np.isnan(empty.actuator) else empty.actuator,
            "contacts": [],
            "energy": empty.energy,
        }
    return row
