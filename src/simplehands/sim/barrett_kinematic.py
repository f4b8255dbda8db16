"""Kinematic Barrett grasps (Sec. 3.3): fingers close to first contact, object fixed.

"Simulating such contact dynamics is computationally expensive and inaccurate. Instead,
we chose a two-step approach of building the grasp table kinematically ... followed by
a refinement step" (Sec. 3.3). Here the object does not move: each finger closes with
its TorqueSwitch engaged (distal = ratio * proximal) until one of its links touches the
object; if the proximal link touched, the switch breaks away and the distal link alone
closes on to its own first contact (or its limit). Contacts come from MuJoCo's own
collision detection on the scene's model (no stepping), located by a scan of
``SCAN_STEP`` and a bisection to ``ANGLE_TOL``.

The energy of a closed configuration, for the refinement (docs/derivations/
barrett-refine.md): the stalled motors are constant-torque sources, so their potential
is ``-motor_torque * sum_k (prox_k + dist_k)`` (the drive tendon's length), plus the
object's gravity ``m g z_com``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np
from numpy.typing import NDArray

from simplehands.hands.barrett_mjcf import FINGERS
from simplehands.sim.barrett_episode import BarrettPhysics

#: Scan step of the closing angle (rad) and the bisection's final bracket (rad).
SCAN_STEP = 0.02
ANGLE_TOL = 1e-4
GRAVITY = 9.81


@dataclass(frozen=True, slots=True)
class KinematicGrasp:
    """Joint angles at first contact for a fixed object pose.

    Attributes
    ----------
    encoders : (7,) float, rad
        Spread, (prox, dist) x 3 (exact, not quantized).
    broke_away : (3,) bool
    touching : (3,) str
        Per finger the link that made the last contact (``prox``, ``dist``) or ``none``.
    start_contact : bool
        A finger already touched the object open (the pose is not reachable).
    energy : float, J
        Motor potential plus the object's gravity (module docstring).
    """

    encoders: NDArray[np.float64]
    broke_away: NDArray[np.bool_]
    touching: tuple[str, ...]
    start_contact: bool
    energy: float


class KinematicCloser:
    """Closes the fingers of a :class:`BarrettPhysics` on a fixed object by geometry."""

    def __init__(self, physics: BarrettPhysics) -> None:
        self.ph = physics
        m, _ = physics._handles()
        self._m = m
        self._d = mujoco.MjData(m)
        self._q = {n: int(m.jnt_qposadr[m.joint(n).id]) for n in physics.hand.joint_names}
        self._obj_q = int(m.jnt_qposadr[m.joint("obj_0").id])
        obj = m.body("obj_0").id
        self._obj_geoms = {g for g in range(m.ngeom) if m.geom_bodyid[g] == obj}
        self._geoms = {(k, p): m.geom(f"{p}_{k}").id for k in FINGERS for p in ("prox", "dist")}
        self._mass = float(m.body_subtreemass[obj])
        self._com_body = obj

    def _set(self, pose: Any, angles: dict[str, float]) -> None:
        d = self._d
        d.qpos[:] = self._m.qpos0
        d.qpos[self._obj_q : self._obj_q + 7] = pose
        spread = self.ph.hand.spread
        d.qpos[self._q["spread_1"]] = spread
        d.qpos[self._q["spread_2"]] = spread
        for n, v in angles.items():
            d.qpos[self._q[n]] = v
        mujoco.mj_kinematics(self._m, d)
        mujoco.mj_collision(self._m, d)

    def _touch(self, k: int) -> tuple[bool, bool]:
        """Whether finger ``k``'s proximal / distal link penetrates the object now."""
        d = self._d
        prox = dist = False
        gp, gd = self._geoms[(k, "prox")], self._geoms[(k, "dist")]
        for c in d.contact[: d.ncon]:
            if c.dist >= 0.0:
                continue
            pair = {int(c.geom1), int(c.geom2)}
            if pair & self._obj_geoms:
                prox |= gp in pair
                dist |= gd in pair
        return prox, dist

    def _first(
        self, pose: Any, k: int, angles: Any, lo: float, hi: float, hint: float = 0.0
    ) -> float | None:
        """Smallest s in [lo, hi] where finger k touches (angles(s) -> joint dict).

        The scan starts at ``hint`` (a nearby configuration's contact angle, less a
        margin) when the finger is free there, else at ``lo``.
        """
        s = lo
        if hint > lo + 2 * SCAN_STEP:
            start = hint - 2 * SCAN_STEP
            self._set(pose, angles(start))
            if not any(self._touch(k)):
                s = start
        while s < hi:
            nxt = min(s + SCAN_STEP, hi)
            self._set(pose, angles(nxt))
            if any(self._touch(k)):
                a, b = s, nxt
                while b - a > ANGLE_TOL:
                    mid = 0.5 * (a + b)
                    self._set(pose, angles(mid))
                    a, b = (a, mid) if any(self._touch(k)) else (mid, b)
                return a
            s = nxt
        return None

    def clear(self, pose: Any) -> bool:
        """Whether the open hand is free of the object at world pose ``pose``."""
        self._set(pose, {})
        return not any(any(self._touch(k)) for k in FINGERS) and not self._palm_touch()

    def _palm_touch(self) -> bool:
        d = self._d
        palm = self._m.geom("bh_palm").id
        return any(
            c.dist < 0.0 and palm in (c.geom1, c.geom2) and ({c.geom1, c.geom2} & self._obj_geoms)
            for c in d.contact[: d.ncon]
        )

    def close(self, pose: Any, hint: NDArray[np.float64] | None = None) -> KinematicGrasp:
        """Close every finger on the object at world pose ``pose`` ``[x,y,z,qw,qx,qy,qz]``.

        ``hint``: the encoders of a nearby pose, to start the scans near the contacts.
        """
        h = self.ph.hand
        r = h.coupling_ratio
        self._set(pose, {})
        start = any(any(self._touch(k)) for k in FINGERS)
        enc = [h.spread]
        broke, touching = [], []
        for k in FINGERS:
            pn, dn = f"prox_{k}", f"dist_{k}"
            if start:
                enc += [0.0, 0.0]
                broke.append(False)
                touching.append("none")
                continue

            def coupled(s: float, pn: str = pn, dn: str = dn) -> dict[str, float]:
                return {pn: s, dn: min(r * s, h.distal_max)}

            s = self._first(
                pose, k, coupled, 0.0, h.proximal_max, 0.0 if hint is None else hint[2 * k - 1]
            )
            if s is None:
                enc += [h.proximal_max, min(r * h.proximal_max, h.distal_max)]
                broke.append(False)
                touching.append("none")
                continue
            self._set(pose, coupled(s + ANGLE_TOL))
            prox_hit, _ = self._touch(k)
            if not prox_hit:  # the distal link stopped the finger: both stay
                enc += [s, r * s]
                broke.append(False)
                touching.append("dist")
                continue

            def distal(t: float, pn: str = pn, dn: str = dn, s: float = s) -> dict[str, float]:
                return {pn: s, dn: t}

            # TorqueSwitch: the proximal link stays, the distal link closes on.
            t0 = min(r * s, h.distal_max)
            t = self._first_distal(pose, k, distal, t0, h.distal_max)
            enc += [s, h.distal_max if t is None else t]
            broke.append(True)
            touching.append("prox" if t is None else "dist")
        encoders = np.array(enc, dtype=np.float64)
        return KinematicGrasp(
            encoders=encoders,
            broke_away=np.array(broke, dtype=bool),
            touching=tuple(touching),
            start_contact=bool(start),
            energy=self.energy(encoders, pose),
        )

    def follow(
        self, pose: Any, start: KinematicGrasp, hint: NDArray[np.float64] | None = None
    ) -> KinematicGrasp | None:
        """The fingers of grasp ``start`` following the object to world pose ``pose``.

        Each finger keeps its TorqueSwitch state (the refinement moves the object under
        closed fingers, it does not re-close them from open): an engaged finger closes
        or opens along its coupled path to first contact; a broken-away finger keeps
        its proximal angle (the worm holds it) and only its distal link follows.
        ``None`` when a held proximal link would be inside the object there.
        """
        h = self.ph.hand
        r = h.coupling_ratio
        hint = start.encoders if hint is None else hint
        enc, touching = [h.spread], []
        for k in FINGERS:
            pn, dn = f"prox_{k}", f"dist_{k}"
            s0 = float(start.encoders[2 * k - 1])
            if not start.broke_away[k - 1]:

                def coupled(s: float, pn: str = pn, dn: str = dn) -> dict[str, float]:
                    return {pn: s, dn: min(r * s, h.distal_max)}

                s = self._first(pose, k, coupled, 0.0, h.proximal_max, float(hint[2 * k - 1]))
                s = h.proximal_max if s is None else s
                enc += [s, min(r * s, h.distal_max)]
                self._set(pose, coupled(s + ANGLE_TOL))
                prox, dist = self._touch(k)
                touching.append("dist" if dist and not prox else "prox" if prox else "none")
                continue
            self._set(pose, {pn: s0, dn: 0.0})
            if self._touch(k)[0]:
                return None  # the object would push into the held proximal link

            def distal(t: float, pn: str = pn, dn: str = dn, s0: float = s0) -> dict[str, float]:
                return {pn: s0, dn: t}

            t = self._first_distal(pose, k, distal, 0.0, h.distal_max)
            enc += [s0, h.distal_max if t is None else t]
            touching.append("none" if t is None else "dist")
        encoders = np.array(enc, dtype=np.float64)
        return KinematicGrasp(
            encoders=encoders,
            broke_away=start.broke_away.copy(),
            touching=tuple(touching),
            start_contact=False,
            energy=self.energy(encoders, pose),
        )

    def _first_distal(self, pose: Any, k: int, angles: Any, lo: float, hi: float) -> float | None:
        """As :meth:`_first`, but only the distal link's contact counts."""
        s = lo
        while s < hi:
            nxt = min(s + SCAN_STEP, hi)
            self._set(pose, angles(nxt))
            if self._touch(k)[1]:
                a, b = s, nxt
                while b - a > ANGLE_TOL:
                    mid = 0.5 * (a + b)
                    self._set(pose, angles(mid))
                    a, b = (a, mid) if self._touch(k)[1] else (mid, b)
                return a
            s = nxt
        return None

    def energy(self, encoders: NDArray[np.float64], pose: Any) -> float:
        """``-motor_torque * sum(prox + dist) + m g z_com`` (J); the object frame's origin
        is its centre of mass for the catalog objects (``com`` is added otherwise)."""
        h = self.ph.hand
        com = np.asarray(getattr(self.ph.scene.obj, "com", np.zeros(3)), dtype=np.float64)
        from simplehands.sim.objects_mjcf import quat_to_matrix

        z = float(pose[2] + (quat_to_matrix(pose[3:]) @ com)[2])
        return float(-h.motor_torque * np.sum(encoders[1:]) + self._mass * GRAVITY * z)
