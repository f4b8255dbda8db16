"""What :class:`~simplehands.sim.physics.Physics` reads from the simulation state.

Readings of the hand (encoders, palm pose, actuator, wrist load), of the objects
(positions, poses in the hand, contacts) and the settle detector's samples, as a base
class of ``Physics``: it owns the state and the index arrays these methods read.
"""

from __future__ import annotations

import mujoco
import numpy as np
from numpy.typing import NDArray

from simplehands.errors import SimpleHandsError
from simplehands.geometry.rotations import quat_multiply
from simplehands.hands.simple_hand import SimpleHandSpec
from simplehands.sim.settle import ChunkSpeeds


class Readings:
    """Readings of a :class:`~simplehands.sim.physics.Physics` (its base class)."""

    # Set by Physics.__init__.
    hand: SimpleHandSpec
    _d: mujoco.MjData
    _qpos: NDArray[np.float64]
    _xpos: NDArray[np.float64]
    _encoder_adr: NDArray[np.intp]
    _palm: int
    _obj_body: NDArray[np.intp]
    _geom_obj: NDArray[np.intp]
    _geom_kind: NDArray[np.intp]
    _is_hand_geom: NDArray[np.bool_]
    _flags: NDArray[np.bool_]
    _shaft_q: int
    _wrist_act: NDArray[np.intp]
    _hand_rot_qpos: NDArray[np.intp]
    _xyz_bodies: NDArray[np.intp]
    _touch_pair: NDArray[np.intp]
    _touch_init: NDArray[np.bool_]
    _probe: ChunkSpeeds | None

    def joint_angles(self) -> NDArray[np.float64]:
        """(N,) finger angles, rad (exact, before the encoder model)."""
        return np.array(self._d.sensordata[self._encoder_adr])

    def encoders(self, *, rng: np.random.Generator | None = None) -> NDArray[np.float64]:
        """(N,) encoder readings, rad: noise (needs ``rng``) then quantization."""
        theta = self.joint_angles()
        if self.hand.encoder_noise > 0.0:
            if rng is None:
                raise SimpleHandsError("encoder noise needs an rng")
            theta = theta + rng.normal(0.0, self.hand.encoder_noise, size=theta.shape)
        res = self.hand.encoder_resolution
        if res > 0.0:
            theta = np.round(theta / res) * res
        return np.asarray(theta)

    def palm_pose(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """Hand frame in the world: position (3,) m and quaternion (4,) wxyz."""
        return np.array(self._d.xpos[self._palm]), np.array(self._d.xquat[self._palm])

    def object_positions(self) -> NDArray[np.float64]:
        """(n, 3) object frame origins in the world, m."""
        return np.array(self._d.xpos[self._obj_body])

    def object_poses_in_hand(self) -> NDArray[np.float64]:
        """(n, 7) ``X_HO`` as [x, y, z, qw, qx, qy, qz] (hand frame, m)."""
        p_wh, q_wh = self.palm_pose()
        r_wh = np.array(self._d.xmat[self._palm]).reshape(3, 3)
        p_wo = self.object_positions()
        q_wo = np.array(self._d.xquat[self._obj_body])
        p_ho = (p_wo - p_wh) @ r_wh  # R_WH^T (p_WO - p_WH), row-wise
        q_hw = q_wh * np.array([1.0, -1.0, -1.0, -1.0])
        q_ho = quat_multiply(np.broadcast_to(q_hw, q_wo.shape), q_wo)
        q_ho *= np.where(q_ho[:, :1] < 0.0, -1.0, 1.0)  # a canonical sign: qw >= 0
        return np.concatenate([p_ho, q_ho], axis=1)

    def contacts(self) -> tuple[NDArray[np.bool_], NDArray[np.bool_]]:
        """Which objects touch the hand, and which touch the floor or bin.

        Returns
        -------
        touch_hand, touch_floor : (n,) bool
        """
        d = self._d
        n = len(self._obj_body)
        if d.ncon == 0 or n == 0:
            return np.zeros(n, bool), np.zeros(n, bool)
        # Few numpy calls on small arrays: this runs once per control chunk.
        geom = d.contact.geom[: d.ncon]
        obj = self._geom_obj[geom]  # (k, 2) object index or n
        other = self._geom_kind[geom[:, ::-1]]  # (k, 2) what the other geom is
        flags = self._flags
        flags[:] = False
        flags[obj, other] = True
        return flags[:n, 1].copy(), flags[:n, 2].copy()

    def actuator_angle(self) -> float:
        """The actuator coordinate (the motor shaft), rad; NaN for ``three-spring``."""
        if self._shaft_q < 0:
            return float("nan")
        return float(self._qpos[self._shaft_q])

    def wrist_load(self) -> float:
        """Upward force of the approach (z) servo, N: what a wrist force sensor reads.

        The wrist and the hand float at gravity compensation (hands/mjcf.py), so at
        rest this is the weight of whatever the hand carries (minus any support from
        below): about m g per held part once the withdraw has settled.
        """
        return float(self._d.actuator_force[self._wrist_act[2]])

    def hand_object_contacts(self) -> NDArray[np.float64]:
        """(k, 3) hand-object contact points in the hand frame, m."""
        d = self._d
        if d.ncon == 0:
            return np.zeros((0, 3))
        geom = d.contact.geom[: d.ncon]
        n = len(self._obj_body)
        obj = self._geom_obj[geom] < n
        hand = self._is_hand_geom[geom]
        pick = (obj[:, 0] & hand[:, 1]) | (obj[:, 1] & hand[:, 0])
        p_wh, _ = self.palm_pose()
        r_wh = np.array(self._d.xmat[self._palm]).reshape(3, 3)
        return np.asarray((d.contact.pos[: d.ncon][pick] - p_wh) @ r_wh)

    def hand_in_contact(self) -> bool:
        """Any hand geom touches anything (objects, table, bin)."""
        d = self._d
        return bool(d.ncon) and bool(np.count_nonzero(self._is_hand_geom[d.contact.geom[: d.ncon]]))

    def settle_sample(self) -> NDArray[np.float64]:
        """Coordinates the settle detector differentiates over a chunk.

        Returns
        -------
        (h + 3 + 3 n,) float
            Every hinge of the hand (fingers, shaft, wrist yaw; rad), the palm origin
            (m), then every object's position (m) with NaN for objects that do not
            touch the hand, so that they never count as moving.
        """
        h = self.n_hand_angles
        out = np.empty(h + 3 * len(self._xyz_bodies))
        xyz = out[h:].reshape(-1, 3)
        touch = np.empty(len(self._touch_init), bool)
        self.settle_fill(out[:h], xyz, touch)
        xyz[~touch[: len(xyz)]] = np.nan
        return out

    def settle_fill(
        self, angles: NDArray[np.float64], xyz: NDArray[np.float64], touch: NDArray[np.bool_]
    ) -> None:
        """:meth:`settle_sample` into preallocated arrays, without the NaNs: the lean
        per-chunk read of the settle detector (``simplehands.sim.settle.ChunkSpeeds``).

        Parameters
        ----------
        angles : (h,) float
            Receives the hand's hinges, rad.
        xyz : (n + 1, 3) float
            Receives the palm origin, then every object's position, m.
        touch : (n + 2,) bool
            Receives True for the palm (entry 0) and for each object touching the
            hand (entry 1 + k); the last entry is scratch.
        """
        # mode="clip" (the indices are valid): with the default "raise", numpy
        # buffers ``out`` and costs several times more.
        np.take(self._qpos, self._hand_rot_qpos, out=angles, mode="clip")
        np.take(self._xpos, self._xyz_bodies, axis=0, out=xyz, mode="clip")
        np.copyto(touch, self._touch_init)
        d = self._d
        if d.ncon:
            geom = d.contact.geom
            touch[self._touch_pair[geom[:, 0], geom[:, 1]]] = True

    def settle_probe(self) -> ChunkSpeeds:
        """The settle detector's speeds over chunks, first sample taken now (one
        probe per physics: its buffers are made once)."""
        if self._probe is None:
            self._probe = ChunkSpeeds(self.n_hand_angles, len(self._obj_body), self.settle_fill)
        else:
            self._probe.sample()
        return self._probe

    @property
    def n_hand_angles(self) -> int:
        """How many leading entries of :meth:`settle_sample` are angles."""
        return len(self._hand_rot_qpos)
