"""Kinematic grasps: each finger closes until its first contact, the object held fixed.

The paper's Sec. 3.3 builds grasp tables "kinematically": no dynamics, only geometry.
:class:`KinematicHand` works from any compiled MuJoCo hand model with named finger
joints and object geoms, using MuJoCo's own collision queries
(:func:`mujoco.mj_geomDistance`): for each finger, the signed distance between its
geoms and the object's is a function of the finger angle alone (the others do not
move it), found on a coarse sweep from the open angle toward the closing limit and
refined by bisection.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import mujoco
import numpy as np
from numpy.typing import NDArray

#: Bisection stops when the bracket is this narrow (rad): far below a 14-bit encoder.
ANGLE_TOL = 1e-7
#: Coarse sweep steps between the open angle and the closing limit.
SWEEP_STEPS = 48
#: Half-width of the bracket tried around a guessed contact angle (rad).
GUESS_WIDTH = 0.02
#: Distances are only resolved up to this far (m); beyond it a finger is "clear".
DIST_MAX = 1.0


@dataclass(frozen=True, slots=True)
class KinematicGrasp:
    """Where the fingers stop.

    Attributes
    ----------
    angles : (N,) float, rad
        Finger angles: at first contact, or the closing limit if a finger touches nothing.
    touching : (N,) bool
        The finger stopped on the object.
    contacts : (k, 3) float, m
        Contact points of the touching fingers, in the hand frame.
    """

    angles: NDArray[np.float64]
    touching: NDArray[np.bool_]
    contacts: NDArray[np.float64]


class KinematicHand:
    """Kinematic closure of a MuJoCo hand around one fixed object.

    Parameters
    ----------
    model : mujoco.MjModel
        A compiled scene with the hand and the object (palm body ``palm_body``).
    finger_joints : sequence of str
        The hinge joints that close, one per finger.
    object_body : str
        The body (with a free joint) of the object.
    open_angle, close_limit : float, rad
        Where each finger's sweep starts and ends.
    palm_body : str
        The body whose frame is the hand frame.
    """

    def __init__(
        self,
        model: mujoco.MjModel,
        finger_joints: Sequence[str],
        object_body: str,
        *,
        open_angle: float,
        close_limit: float,
        palm_body: str = "palm",
    ) -> None:
        self.model = model
        self.data = mujoco.MjData(model)
        m = model
        self._palm = m.body(palm_body).id
        self._qadr = [int(m.jnt_qposadr[m.joint(j).id]) for j in finger_joints]
        obj = m.body(object_body).id
        self._obj_qadr = int(m.jnt_qposadr[m.body_jntadr[obj]])
        self._obj_geoms = [g for g in range(m.ngeom) if m.geom_bodyid[g] == obj]
        self._finger_geoms = []
        for j in finger_joints:
            body = m.jnt_bodyid[m.joint(j).id]
            geoms = [
                g
                for g in range(m.ngeom)
                if _under(m, int(m.geom_bodyid[g]), int(body)) and m.geom_contype[g] != 0
            ]
            self._finger_geoms.append(geoms)
        self.open_angle = float(open_angle)
        self.close_limit = float(close_limit)
        self._fromto = np.zeros(6)
        mujoco.mj_kinematics(m, self.data)

    @property
    def n_fingers(self) -> int:
        """Fingers N."""
        return len(self._qadr)

    def hand_frame(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Hand frame in the world: origin (3,) and rotation matrix (3, 3)."""
        d = self.data
        return np.array(d.xpos[self._palm]), np.array(d.xmat[self._palm]).reshape(3, 3)

    def set_object_pose(self, pose_in_hand: NDArray[np.float64]) -> None:
        """Place the object at ``X_HO`` = [x, y, z, qw, qx, qy, qz] (hand frame)."""
        p_wh, r_wh = self.hand_frame()
        q_wh = np.zeros(4)
        mujoco.mju_mat2Quat(q_wh, r_wh.ravel())
        q_wo = np.zeros(4)
        mujoco.mju_mulQuat(q_wo, q_wh, np.asarray(pose_in_hand[3:], dtype=np.float64))
        qpos = self.data.qpos
        qpos[self._obj_qadr : self._obj_qadr + 3] = p_wh + r_wh @ pose_in_hand[:3]
        qpos[self._obj_qadr + 3 : self._obj_qadr + 7] = q_wo / np.linalg.norm(q_wo)

    def _distance(self, finger: int, angle: float) -> float:
        self.data.qpos[self._qadr[finger]] = angle
        mujoco.mj_kinematics(self.model, self.data)
        best = DIST_MAX
        for g1 in self._finger_geoms[finger]:
            for g2 in self._obj_geoms:
                dist = mujoco.mj_geomDistance(self.model, self.data, g1, g2, DIST_MAX, None)
                best = min(best, dist)
        return float(best)

    def close(
        self, pose_in_hand: NDArray[np.float64], guess: NDArray[np.float64] | None = None
    ) -> KinematicGrasp:
        """Close every finger onto the object at ``pose_in_hand``.

        ``guess`` (N,) are angles expected near the answer (a nearby pose's): each
        finger's contact is then bracketed around its guess before the full sweep, which
        gives the same first contact with far fewer collision queries.
        """
        self.set_object_pose(np.asarray(pose_in_hand, dtype=np.float64))
        angles = np.full(self.n_fingers, self.close_limit)
        touching = np.zeros(self.n_fingers, dtype=bool)
        for i in range(self.n_fingers):
            found = None if guess is None else self._bracket(i, float(guess[i]))
            angles[i], touching[i] = found if found is not None else self._close_finger(i)
        # Every finger at its final angle, for the contact points.
        for i, a in enumerate(angles):
            self.data.qpos[self._qadr[i]] = a
        mujoco.mj_kinematics(self.model, self.data)
        p_wh, r_wh = self.hand_frame()
        points = []
        for i in (int(k) for k in np.nonzero(touching)[0]):
            best, point = DIST_MAX, None
            for g1 in self._finger_geoms[i]:
                for g2 in self._obj_geoms:
                    dist = mujoco.mj_geomDistance(
                        self.model, self.data, g1, g2, DIST_MAX, self._fromto
                    )
                    if dist < best:
                        best, point = dist, 0.5 * (self._fromto[:3] + self._fromto[3:])
            if point is not None:
                points.append((point - p_wh) @ r_wh)
        return KinematicGrasp(angles, touching, np.asarray(points).reshape(-1, 3))

    def _bracket(self, i: int, guess: float) -> tuple[float, bool] | None:
        """First contact near ``guess``, or ``None`` to fall back to the full sweep.

        The bracket [guess - w, guess + w] must be clear at its low end and touching at
        its high end, and the low end must be clear all the way from the open angle
        (checked on the coarse sweep grid), so the contact found is the first one.
        """
        width = GUESS_WIDTH
        lo, hi = max(guess - width, self.open_angle), min(guess + width, self.close_limit)
        if self._distance(i, lo) <= 0.0 or self._distance(i, hi) > 0.0:
            return None
        for a in np.linspace(self.open_angle, lo, SWEEP_STEPS // 8 + 1)[:-1]:
            if self._distance(i, float(a)) <= 0.0:
                return None
        return self._bisect(i, lo, hi), True

    def _bisect(self, i: int, lo: float, hi: float) -> float:
        while hi - lo > ANGLE_TOL:
            mid = 0.5 * (lo + hi)
            if self._distance(i, mid) <= 0.0:
                hi = mid
            else:
                lo = mid
        self.data.qpos[self._qadr[i]] = lo
        return lo

    def _close_finger(self, i: int) -> tuple[float, bool]:
        lo = self.open_angle
        if self._distance(i, lo) <= 0.0:
            return lo, True  # already touching when open: blocked at once
        for hi in np.linspace(self.open_angle, self.close_limit, SWEEP_STEPS + 1)[1:]:
            if self._distance(i, float(hi)) <= 0.0:
                break
            lo = float(hi)
        else:
            self.data.qpos[self._qadr[i]] = self.close_limit
            return self.close_limit, False
        return self._bisect(i, lo, float(hi)), True


def _under(m: mujoco.MjModel, body: int, ancestor: int) -> bool:
    while body != ancestor and body != 0:
        body = int(m.body_parentid[body])
    return body == ancestor
