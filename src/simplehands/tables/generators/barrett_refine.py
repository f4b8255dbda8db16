"""The Barrett ``refine`` generator (Sec. 3.3, Fig. 11 (c)): kinematic, then annealed.

"the kinematic samples are perturbed into the nearest statically stable minimum energy
configuration using simulated annealing" (Sec. 3.3). Each sample starts as the
kinematic generator's (same seed, same start, same closure); then simulated annealing
moves the object on the table (x, y and yaw; it keeps its resting face) to lower

    F(q) = E(q) + mu m g (|p - p_0| + rho |yaw - yaw_0|),

where E is the closed hand's motor-plus-gravity potential at pose q (the fingers
re-closed kinematically there) and the second term the work friction takes to slide the
object from its kinematic pose p_0, on the table (mu_table m g) and along the fingers
that squeeze it (mu_hand times each touching finger's stall torque over its lever);
rho is the friction radius of the footprint, a third of the bounding radius. A pose
where no small move lowers F is statically stable: the energy a move would release does
not pay the friction it must overcome.

Moves are refused that would let a finger that touched the object close past it (the
motor potential keeps falling as a finger closes on nothing, so the "minimum" would be
a hand that lets go) or that would need a finger to open (the Barrett's worm drives
cannot be back-driven: the object is squeezed, it never pushes a finger back). Because
F(q_0) = E(q_0) and the best F seen is kept, the refined energy never exceeds the
kinematic one (E <= F <= E_0). docs/derivations/barrett-refine.md gives the reasons.
"""

from __future__ import annotations

import json
import math
from typing import Any

import numpy as np

from simplehands.geometry.rotations import quat_from_axis_angle, quat_multiply
from simplehands.tables.generators.barrett_dynamic import barrett_of, draw_start, object_of
from simplehands.tables.generators.barrett_kinematic import closer_of, kinematic_row
from simplehands.tables.spec import TableSpec

GRAVITY = 9.81
#: Annealing schedule: iterations, first step sizes (m, rad), their final share, and the
#: first temperature as a share of the motor torque times the first angular step (the
#: energy scale of one move). (tuned: 60 moves settle a mug within 0.5 mm.)
ITERATIONS = 60
STEP_XY = 0.003
STEP_YAW = math.radians(4.0)
STEP_FINAL = 0.1
T0_SHARE = 0.5
#: A move may open no finger's drive (proximal + distal) by more than this (rad): about
#: the encoder resolution, so the scan's discretisation does not block every move.
OPEN_TOL = 2e-3


def _moved(pose0: np.ndarray, dx: float, dy: float, dyaw: float) -> np.ndarray:
    """The start pose slid by (dx, dy) and turned by dyaw about the world vertical."""
    pose = pose0.copy()
    pose[0] += dx
    pose[1] += dy
    spin = quat_from_axis_angle(np.array([0.0, 0.0, 1.0]), dyaw)
    pose[3:] = quat_multiply(spin, pose0[3:])
    return pose


def refine(
    spec: TableSpec, pose0: np.ndarray, *, rng: np.random.Generator
) -> tuple[np.ndarray, Any, Any, float]:
    """Anneal the kinematic grasp at ``pose0``.

    Returns
    -------
    pose : (7,) float
        The refined world pose.
    grasp, grasp0 : KinematicGrasp
        The closure there and at the start.
    friction_work : float, J
        The friction term at the refined pose.
    """
    closer = closer_of(spec)
    obj = object_of(spec)
    hand = barrett_of(spec)
    mu_mg = float(spec.friction) * float(obj.mass) * GRAVITY
    # The squeeze: each touching finger presses with about its stall torque over its
    # lever (half the proximal link for a proximal contact, the distal link's middle for a
    # distal one); sliding the object along the fingers costs mu_hand times that force.
    levers = {
        "prox": 0.5 * hand.proximal_length,
        "dist": hand.proximal_length + 0.5 * hand.distal_length,
    }
    rho = float(obj.bounding_radius) / 3.0
    grasp0 = closer.close(pose0)
    if grasp0.start_contact:
        return pose0, grasp0, grasp0, 0.0
    squeeze = sum(hand.motor_torque / levers[t] for t in grasp0.touching if t != "none")
    mu_mg += hand.friction * squeeze
    best = cur = (0.0, 0.0, 0.0)
    f_best = f_cur = grasp0.energy
    g_best = g_cur = grasp0
    floor = grasp0.encoders[1:].reshape(3, 2).sum(1)
    t0 = T0_SHARE * hand.motor_torque * STEP_YAW
    for i in range(ITERATIONS):
        frac = i / max(ITERATIONS - 1, 1)
        scale = STEP_FINAL**frac
        temp = t0 * (1.0 - frac) ** 2
        cand = (
            cur[0] + rng.normal(0.0, STEP_XY * scale),
            cur[1] + rng.normal(0.0, STEP_XY * scale),
            cur[2] + rng.normal(0.0, STEP_YAW * scale),
        )
        pose = _moved(pose0, *cand)
        if not closer.clear(pose):
            continue  # the object would start inside an open finger: not reachable
        g = closer.close(pose, hint=g_cur.encoders)
        if any(
            a != "none" and b == "none" for a, b in zip(grasp0.touching, g.touching, strict=True)
        ):
            continue  # a finger would close past the object: no longer a grasp of it
        drive = g.encoders[1:].reshape(3, 2).sum(1)
        if np.any(drive < floor - OPEN_TOL):
            continue  # a finger would have to open: the worm drives cannot be back-driven
        work = mu_mg * (math.hypot(cand[0], cand[1]) + rho * abs(cand[2]))
        f = g.energy + work
        if f <= f_cur or (temp > 0 and rng.uniform() < math.exp(-(f - f_cur) / temp)):
            cur, f_cur, g_cur = cand, f, g
            floor = np.maximum(floor, drive)  # how far each finger has closed so far
            if f < f_best:
                best, f_best, g_best = cand, f, g
    work = mu_mg * (math.hypot(best[0], best[1]) + rho * abs(best[2]))
    return _moved(pose0, *best), g_best, grasp0, work


def sample(spec: TableSpec, sample_id: int, *, rng: np.random.Generator) -> dict[str, Any]:
    """One refined Barrett grasp-table row (``encoders_before``: the kinematic ones)."""
    pose0, label, clear = draw_start(spec, rng=rng, offset_radius=spec.sampler.position_radius)
    pose, grasp, grasp0, work = refine(spec, pose0, rng=rng)
    row = kinematic_row(spec, pose, label, clear, grasp)
    res = barrett_of(spec).encoder_resolution
    before = np.round(grasp0.encoders / res) * res if res > 0 else grasp0.encoders
    row["encoders_before"] = [float(v) for v in before]
    record = json.loads(row["record"])
    record |= {
        "energy_before": float(grasp0.energy),
        "friction_work": float(work),
        "object_pose_before": [float(v) for v in pose0],
    }
    row["record"] = json.dumps(record, sort_keys=True)
    return row
