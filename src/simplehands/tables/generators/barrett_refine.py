"""The Barrett ``refine`` generator (Sec. 3.3, Fig. 11 (c)): kinematic, then annealed.

"the kinematic samples are perturbed into the nearest statically stable minimum energy
configuration using simulated annealing" (Sec. 3.3), a refinement "motivated by
Section 2", where the energy is the potential of the finger springs. Each sample starts
as the kinematic generator's (same seed, same start, same closure); then simulated
annealing moves the object on the table (x, y and yaw; it keeps its resting face), the
fingers re-closing onto it at every pose (they follow the object and stay in contact),
to lower

    E(q) = min_c [ sum_k K/2 (c - L_k(q))^2 - n tau c ] + m g z_com(q)
         = K/2 sum_k (L_k - mean L)^2 - n tau mean L + const + m g z_com(q).

The stiff position-controlled finger motors are springs of stiffness K (``motor_kp``) on
the drive tendons ``L_k = prox_k + dist_k`` about one commanded closure c for the n
touching fingers, and the command settles where the springs balance the stall torque
tau (``motor_torque``): ``c = mean L + tau / K``, the lead at which a stalled motor
stops. A finger pushed open presses harder, so the equilibrium centres the object
between the fingers, unlike constant-torque motors (two fingers against one push the
object off), and it does not depend on where the sample started. Each finger keeps its
TorqueSwitch state while it follows (``KinematicCloser.follow``). Friction is
dissipative, not energy: it makes the descent a short one into the nearest well (small
steps, a temperature that falls to zero, then a compass descent, and a slide of at
most ``MAX_SLIDE``); it adds no term.

Moves are refused that would let a finger that touched the object close past it (the
hand would no longer hold it) or that start the object inside an open finger. Because
the best energy seen is kept and the start is one of the candidates, the refined energy
never exceeds the start's. docs/derivations/barrett-refine.md gives the reasons.
"""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np

from simplehands.geometry.rotations import quat_from_axis_angle, quat_multiply
from simplehands.tables.generators.barrett_dynamic import barrett_of, draw_start
from simplehands.tables.generators.barrett_kinematic import closer_of, kinematic_row
from simplehands.tables.spec import TableSpec

#: Annealing schedule: iterations, first step sizes (m, rad), their final share, and the
#: first temperature as a share of K * lag^2 (the spring energy of one stalled finger).
#: (tuned: 120 moves bring a mug 10 mm off centre to within 0.5 mm of its well.)
ITERATIONS = 120
STEP_XY = 0.003
STEP_YAW = math.radians(4.0)
STEP_FINAL = 0.1
T0_SHARE = 0.2
#: The descent that ends the annealing: compass steps in x and y (m), each halved when
#: no neighbour is lower, and at most this many moves per step size.
DESCENT_STEPS = (1e-3, 5e-4, 2.5e-4, 1.25e-4)
DESCENT_MOVES = 12
#: The farthest the object may slide from its kinematic pose (m), the radius of the
#: kinematic samples' offsets: the refinement perturbs a sample into its nearest well.
#: (measured) Without it one upright start in five slid 24 mm, out between fingers 1
#: and 2, into a deeper well far from the table's region.
MAX_SLIDE = 0.01


def _moved(pose0: np.ndarray, dx: float, dy: float, dyaw: float) -> np.ndarray:
    """The start pose slid by (dx, dy) and turned by dyaw about the world vertical."""
    pose = pose0.copy()
    pose[0] += dx
    pose[1] += dy
    spin = quat_from_axis_angle(np.array([0.0, 0.0, 1.0]), dyaw)
    pose[3:] = quat_multiply(spin, pose0[3:])
    return pose


def drive(encoders: np.ndarray) -> np.ndarray:
    """Each finger's drive closure ``prox + dist`` (rad) from the 7 encoders."""
    pairs = np.asarray(encoders[1:], dtype=np.float64).reshape(3, 2)
    closure: np.ndarray = pairs.sum(axis=1)
    return closure


def spring_energy(
    grasp: Any, command: float, stiffness: float, held: np.ndarray, gravity: float
) -> float:
    """``sum_k K/2 (c - L_k)^2`` over the fingers ``held`` plus the object's gravity
    (J); ``gravity`` is the object's ``m g z_com`` part of the closer's energy."""
    gap = command - drive(grasp.encoders)[held]
    return float(0.5 * stiffness * np.sum(gap**2) + gravity)


def settled_energy(
    grasp: Any, stiffness: float, torque: float, held: np.ndarray, gravity: float
) -> float:
    """:func:`spring_energy` at the command where the motors stall, ``c = mean(L) +
    torque / stiffness`` over the fingers ``held``, less the motors' work ``n torque c``:
    ``K/2 sum_k (L_k - mean L)^2 - n torque mean(L)`` plus constants and gravity (J)."""
    d = drive(grasp.encoders)[held]
    n, mean = len(d), float(np.mean(d))
    lag = torque / stiffness
    command = mean + lag
    return spring_energy(grasp, command, stiffness, held, gravity) - n * torque * command


def _gravity(closer: Any, grasp: Any, pose: np.ndarray) -> float:
    """The ``m g z_com`` part of the closer's motor-plus-gravity energy."""
    return float(grasp.energy + closer.ph.hand.motor_torque * np.sum(grasp.encoders[1:]))


def refine(
    spec: TableSpec, pose0: np.ndarray, *, rng: np.random.Generator
) -> tuple[np.ndarray, Any, Any, float, float]:
    """Anneal the kinematic grasp at ``pose0``.

    Returns
    -------
    pose : (7,) float
        The refined world pose.
    grasp, grasp0 : KinematicGrasp
        The closure there and at the start.
    energy, energy0 : float, J
        The spring energy there and at the start.
    """
    closer = closer_of(spec)
    hand = barrett_of(spec)
    grasp0 = closer.close(pose0)
    held = np.array([t != "none" for t in grasp0.touching])
    if grasp0.start_contact or not held.any():
        e0 = _gravity(closer, grasp0, pose0)
        return pose0, grasp0, grasp0, e0, e0
    k = hand.motor_kp

    def energy(g: Any, pose: np.ndarray) -> float:
        return settled_energy(g, k, hand.motor_torque, held, _gravity(closer, g, pose))

    best = cur = (0.0, 0.0, 0.0)
    e_best = e_cur = e0 = energy(grasp0, pose0)
    g_best = g_cur = grasp0
    t0 = T0_SHARE * k * (hand.motor_torque / k) ** 2
    for i in range(ITERATIONS):
        frac = i / max(ITERATIONS - 1, 1)
        scale = STEP_FINAL**frac
        temp = t0 * (1.0 - frac) ** 2
        cand = (
            cur[0] + rng.normal(0.0, STEP_XY * scale),
            cur[1] + rng.normal(0.0, STEP_XY * scale),
            cur[2] + rng.normal(0.0, STEP_YAW * scale),
        )
        if math.hypot(cand[0], cand[1]) > MAX_SLIDE:
            continue
        pose = _moved(pose0, *cand)
        g = _reach(closer, pose, grasp0, g_cur)
        if g is None:
            continue
        e = energy(g, pose)
        if e <= e_cur or (temp > 0 and rng.uniform() < math.exp(-(e - e_cur) / temp)):
            cur, e_cur, g_cur = cand, e, g
            if e < e_best:
                best, e_best, g_best = cand, e, g
    best, g_best, e_best = _descend(closer, pose0, grasp0, energy, best, g_best, e_best)
    return _moved(pose0, *best), g_best, grasp0, e_best, e0


def _descend(
    closer: Any, pose0: np.ndarray, grasp0: Any, energy: Any, best: Any, g_best: Any, e: float
) -> tuple[Any, Any, float]:
    """Compass descent in (x, y) from the annealing's best: the annealing's random moves
    leave a sample near, not at, its well's bottom, and the spread of the refined table
    is that residual. Only lower energies are taken, so the guarantee holds."""
    for step in DESCENT_STEPS:
        for _ in range(DESCENT_MOVES):
            moved = False
            for dx, dy in ((step, 0.0), (-step, 0.0), (0.0, step), (0.0, -step)):
                cand = (best[0] + dx, best[1] + dy, best[2])
                if math.hypot(cand[0], cand[1]) > MAX_SLIDE:
                    continue
                g = _reach(closer, _moved(pose0, *cand), grasp0, g_best)
                if g is not None and (en := energy(g, _moved(pose0, *cand))) < e:
                    best, g_best, e, moved = cand, g, en, True
                    break
            if not moved:
                break
    return best, g_best, e


def _reach(closer: Any, pose: np.ndarray, grasp0: Any, near: Any) -> Any:
    """The fingers of ``grasp0`` following the object to ``pose``, or ``None`` where the
    move is refused (the object inside an open finger, a held link inside it, or a
    finger that touched it closing past it)."""
    if not closer.clear(pose):
        return None
    g = closer.follow(pose, grasp0, hint=near.encoders)
    if g is None or any(
        a != "none" and b == "none" for a, b in zip(grasp0.touching, g.touching, strict=True)
    ):
        return None
    return g


def sample(spec: TableSpec, sample_id: int, *, rng: np.random.Generator) -> dict[str, Any]:
    """One refined Barrett grasp-table row (``encoders_before``: the kinematic ones)."""
    pose0, label, clear = draw_start(spec, rng=rng, offset_radius=spec.sampler.position_radius)
    pose, grasp, grasp0, e, e0 = refine(spec, pose0, rng=rng)
    row = kinematic_row(spec, pose, label, clear, grasp)
    row["energy"] = float(e)
    res = barrett_of(spec).encoder_resolution
    before = np.round(grasp0.encoders / res) * res if res > 0 else grasp0.encoders
    row["encoders_before"] = [float(v) for v in before]
    record = json.loads(row["record"])
    record |= {
        "energy_before": float(e0),
        "object_pose_before": [float(v) for v in pose0],
    }
    row["record"] = json.dumps(record, sort_keys=True)
    return row
