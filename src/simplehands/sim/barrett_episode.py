"""A Barrett grasp on the table (Sec. 3.2): close, break away, settle, read, lift.

The episode: the object rests on the table under the palm axis; the hand, palm-down
at a fixed height (:func:`~simplehands.sim.barrett_scene.palm_height`), spreads to its
grasp spread, then its three finger motors ramp closed together. Every ``CHECK_STEPS``
steps the TorqueSwitch of each finger is checked: when its proximal link touches the
object and the clutch (the coupling equality) carries more than ``breakaway_torque``,
the clutch disengages (the equality is switched off in ``MjData``, the shared model is
untouched) and the motor closes the distal link alone. After the ramp the hand settles
(joint speeds below ``SETTLE_SPEED`` or ``SETTLE_TIME``) and the encoders are read;
then the arm lifts the hand ``LIFT_HEIGHT`` and the grasp counts as a capture if the
object came up with it (the paper's point B1, "where capture failed", is one that did
not).

``MjData`` stays inside :class:`BarrettPhysics`; callers get a frozen
:class:`BarrettOutcome`.
"""

from __future__ import annotations

import copy
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import mujoco
import numpy as np
from numpy.typing import NDArray

from simplehands.geometry.rotations import quat_multiply
from simplehands.hands.barrett import BarrettHandSpec
from simplehands.hands.barrett_mjcf import BARRETT_MOUNT, BARRETT_PALM, FINGERS
from simplehands.sim.barrett_scene import BarrettScene, barrett_scene_mjcf, object_start_pose
from simplehands.sim.physics import compile_model

#: Steps between TorqueSwitch checks (5 ms at the 1 ms step): far shorter than the 1 s
#: close, so a clutch trips within a few milliradians of the contact. (tuned)
CHECK_STEPS = 5
#: Joint speed below which the closed hand counts as settled (rad/s). (tuned)
SETTLE_SPEED = 0.02
#: Longest settle after the motor ramp (s).
SETTLE_TIME = 1.0
#: Lift of the capture test (m) and its duration (s).
LIFT_HEIGHT = 0.05
LIFT_TIME = 0.5
#: The object counts as captured if it rose at least this share of the lift.
CAPTURE_SHARE = 0.5

_BAD = (
    mujoco.mjtWarning.mjWARN_BADQACC,
    mujoco.mjtWarning.mjWARN_BADQPOS,
    mujoco.mjtWarning.mjWARN_BADQVEL,
    mujoco.mjtWarning.mjWARN_CONTACTFULL,
    mujoco.mjtWarning.mjWARN_CNSTRFULL,
)


@dataclass(frozen=True, slots=True)
class BarrettOutcome:
    """What a Barrett grasp gives (hand frame H, SI units, rad).

    Attributes
    ----------
    encoders : (7,) float, rad
        Spread, then (proximal, distal) of fingers 1-3, quantized.
    broke_away : (3,) bool
        Whether each finger's TorqueSwitch tripped.
    final_pose : (7,) float
        The object in the hand frame after the settle, before the lift.
    final_pose_world : (7,) float
        The object in the world after the settle.
    captured : bool
        The object came up with the lift.
    links_on_object : tuple of str
        Hand links touching the object after the settle (``prox_1``, ``dist_3``, ...).
    touched_parts : tuple of int
        Indices of the object's shapes (``obj.shapes()``) touched by the hand after the
        settle: for a mug, which tell a finger on the handle from one on the body.
    status : str
        ``ok`` or ``diverged``.
    steps : int
    sim_time : float, s
    """

    encoders: NDArray[np.float64]
    broke_away: NDArray[np.bool_]
    final_pose: NDArray[np.float64]
    final_pose_world: NDArray[np.float64]
    captured: bool
    links_on_object: tuple[str, ...]
    touched_parts: tuple[int, ...]
    status: str
    steps: int
    sim_time: float


class BarrettPhysics:
    """The Barrett table scene's model and one state, addressed by name."""

    def __init__(self, hand: BarrettHandSpec, scene: BarrettScene) -> None:
        self.hand, self.scene = hand, scene
        self.xml = barrett_scene_mjcf(hand, scene)
        # A private copy of the cached model: a breakaway writes the angle the worm holds
        # into this model's equality data.
        self._m = copy.copy(compile_model(self.xml))
        self._d = mujoco.MjData(self._m)
        m = self._m
        self._palm = m.body(BARRETT_PALM).id
        self._mocap = int(m.body_mocapid[m.body(BARRETT_MOUNT).id])
        self._obj = m.body("obj_0").id
        self._obj_q = int(m.jnt_qposadr[m.joint("obj_0").id])
        self._finger_act = np.array([m.actuator(f"finger_{k}").id for k in FINGERS])
        self._spread_act = m.actuator("spread").id
        self._couple = np.array([m.equality(f"couple_{k}").id for k in FINGERS])
        self._hold = np.array([m.equality(f"hold_{k}").id for k in FINGERS])
        self._tendon = np.array([m.tendon(f"drive_{k}").id for k in FINGERS])
        self._prox_q = np.array([m.jnt_qposadr[m.joint(f"prox_{k}").id] for k in FINGERS])
        self._speed = 0.0
        self._enc = np.array(
            [m.sensor_adr[m.sensor("enc_spread").id]]
            + [m.sensor_adr[m.sensor(f"enc_{p}_{k}").id] for k in FINGERS for p in ("prox", "dist")]
        )
        self._link_geoms = {
            m.geom(f"{p}_{k}").id: f"{p}_{k}" for k in FINGERS for p in ("prox", "dist")
        }
        self._prox_geom = np.array([m.geom(f"prox_{k}").id for k in FINGERS])
        self._obj_geoms = [g for g in range(m.ngeom) if m.geom_bodyid[g] == self._obj]
        self._hand_dofs = np.array(
            [m.jnt_dofadr[m.joint(n).id] for n in hand.joint_names], dtype=np.intp
        )
        self._start_z = float(m.body_pos[self._palm][2])

    def _handles(self) -> tuple[mujoco.MjModel, mujoco.MjData]:
        """The raw model and data, for :mod:`simplehands.sim.render` only."""
        return self._m, self._d

    @property
    def time(self) -> float:
        return float(self._d.time)

    def palm_pose(self) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
        """World position and quaternion of the palm (the hand frame)."""
        return np.array(self._d.xpos[self._palm]), np.array(self._d.xquat[self._palm])

    def reset(self, object_quat: Any) -> None:
        """Hand open at its spread, palm at its fixed height, object resting in ``quat``."""
        m, d = self._m, self._d
        mujoco.mj_resetData(m, d)
        pose = object_start_pose(self.scene.obj, object_quat)
        d.qpos[self._obj_q : self._obj_q + 7] = pose
        for n in ("spread_1", "spread_2"):
            d.qpos[m.jnt_qposadr[m.joint(n).id]] = self.hand.spread
        d.ctrl[self._spread_act] = self.hand.spread
        d.eq_active[self._couple] = 1
        d.eq_active[self._hold] = 0
        self._speed = 0.0
        mujoco.mj_forward(m, d)

    def step(self, n: int) -> None:
        """``n`` steps; first the finger motors' commands advance by their ramp, but
        never more than ``motor_torque / motor_kp`` ahead of their tendons (the stall)."""
        d, h = self._d, self.hand
        if self._speed:
            lead = d.ten_length[self._tendon] + h.motor_torque / h.motor_kp
            ramp = d.ctrl[self._finger_act] + self._speed * n * self._m.opt.timestep
            d.ctrl[self._finger_act] = np.minimum(np.minimum(ramp, lead), h.motor_max)
        mujoco.mj_step(self._m, d, nstep=n)

    def diverged(self) -> bool:
        w = self._d.warning
        return any(int(w[int(k)].number) > 0 for k in _BAD) or not np.all(np.isfinite(self._d.qpos))

    def set_close_speed(self, speed: float) -> None:
        """Ramp the finger motors' commands at ``speed`` (rad/s of tendon)."""
        self._speed = float(speed)

    def clutch_torque(self) -> NDArray[np.float64]:
        """(3,) |force| carried by each finger's engaged coupling equality (N m)."""
        d = self._d
        out = np.zeros(3)
        eq = d.efc_type == mujoco.mjtConstraint.mjCNSTR_EQUALITY
        for i, e in enumerate(self._couple):
            out[i] = float(np.abs(d.efc_force[eq & (d.efc_id == e)]).sum())
        return out

    def proximal_on_object(self) -> NDArray[np.bool_]:
        """(3,) whether each proximal link touches the object now."""
        d = self._d
        out = np.zeros(3, bool)
        obj = set(self._obj_geoms)
        for c in d.contact[: d.ncon]:
            for i, g in enumerate(self._prox_geom):
                if (c.geom1 == g and c.geom2 in obj) or (c.geom2 == g and c.geom1 in obj):
                    out[i] = True
        return out

    def break_away(self, finger: int) -> None:
        """Disengage finger ``finger``'s (0-based) TorqueSwitch for the rest of the
        episode; the worm holds the proximal link at its present angle."""
        m, d = self._m, self._d
        d.eq_active[self._couple[finger]] = 0
        m.eq_data[self._hold[finger], 0] = d.qpos[self._prox_q[finger]]
        d.eq_active[self._hold[finger]] = 1

    def engaged(self) -> NDArray[np.bool_]:
        return np.array(self._d.eq_active[self._couple], dtype=bool)

    def hand_speed(self) -> float:
        return float(np.max(np.abs(self._d.qvel[self._hand_dofs])))

    def encoders(self) -> NDArray[np.float64]:
        """(7,) spread, (prox, dist) x 3, quantized to the encoder resolution (rad)."""
        theta = np.array(self._d.sensordata[self._enc])
        res = self.hand.encoder_resolution
        return np.round(theta / res) * res if res > 0 else theta

    def object_pose_world(self) -> NDArray[np.float64]:
        return np.array(self._d.qpos[self._obj_q : self._obj_q + 7])

    def object_pose_hand(self) -> NDArray[np.float64]:
        """The object in the hand frame: ``X_HO = X_WH^-1 X_WO``."""
        p_wh, q_wh = self.palm_pose()
        x_wo = self.object_pose_world()
        r_wh = self._d.xmat[self._palm].reshape(3, 3)
        pos = r_wh.T @ (x_wo[:3] - p_wh)
        conj = q_wh * np.array([1.0, -1.0, -1.0, -1.0])
        q = quat_multiply(conj, x_wo[3:])
        return np.concatenate([pos, q / np.linalg.norm(q)])

    def contacts_on_object(self) -> tuple[tuple[str, ...], tuple[int, ...]]:
        """Hand links touching the object, and which of its shapes they touch."""
        d = self._d
        links: set[str] = set()
        parts: set[int] = set()
        first = self._obj_geoms[0]
        obj = set(self._obj_geoms)
        for c in d.contact[: d.ncon]:
            for a, b in ((c.geom1, c.geom2), (c.geom2, c.geom1)):
                if a in self._link_geoms and b in obj:
                    links.add(self._link_geoms[a])
                    parts.add(int(b - first))
        return tuple(sorted(links)), tuple(sorted(parts))

    def move_palm_z(self, z: float) -> None:
        self._d.mocap_pos[self._mocap, 2] = z


def run_barrett_grasp(
    hand: BarrettHandSpec,
    scene: BarrettScene,
    object_quat: Any,
    *,
    recorder: Callable[[Any], None] | None = None,
    physics: BarrettPhysics | None = None,
) -> BarrettOutcome:
    """One Barrett grasp of ``scene.obj`` resting in orientation ``object_quat``.

    Deterministic: no randomness enters (the orientation is the sample's input).

    Parameters
    ----------
    hand : BarrettHandSpec
    scene : BarrettScene
    object_quat : (4,) float, wxyz
        The object's orientation on the table (a resting pose with a yaw).
    recorder : callable, optional
        Called with the physics every ``CHECK_STEPS`` steps (a ``FrameRecorder``).
    physics : BarrettPhysics, optional
        A physics of the same hand and scene to reuse.
    """
    ph = physics or BarrettPhysics(hand, scene)
    ph.reset(object_quat)
    dt = scene.timestep
    steps = 0

    def advance() -> bool:
        nonlocal steps
        ph.step(CHECK_STEPS)
        steps += CHECK_STEPS
        if recorder is not None:
            recorder(ph)
        return not ph.diverged()

    # Let the spread servo and the object settle before the fingers move.
    ok = all(advance() for _ in range(int(0.1 / (dt * CHECK_STEPS))))
    ph.set_close_speed(hand.motor_max / hand.close_time)
    t_end = ph.time + hand.close_time + SETTLE_TIME
    ramp_end = ph.time + hand.close_time
    while ok and ph.time < t_end:
        ok = advance()
        trip = ph.engaged() & ph.proximal_on_object() & (ph.clutch_torque() > hand.breakaway_torque)
        for finger in np.nonzero(trip)[0]:
            ph.break_away(int(finger))
        if ph.time > ramp_end and ph.hand_speed() < SETTLE_SPEED:
            break
    encoders = ph.encoders()
    pose_h, pose_w = ph.object_pose_hand(), ph.object_pose_world()
    links, parts = ph.contacts_on_object()
    broke = ~ph.engaged()
    captured = False
    if ok:
        z0, obj_z0 = ph.palm_pose()[0][2], pose_w[2]
        n_lift = int(LIFT_TIME / (dt * CHECK_STEPS))
        for i in range(1, n_lift + 1):
            ph.move_palm_z(z0 + LIFT_HEIGHT * i / n_lift)
            if not (ok := advance()):
                break
        for _ in range(int(0.2 / (dt * CHECK_STEPS))):
            if not (ok := advance()):
                break
        captured = ok and ph.object_pose_world()[2] - obj_z0 > CAPTURE_SHARE * LIFT_HEIGHT
    return BarrettOutcome(
        encoders=encoders,
        broke_away=broke,
        final_pose=pose_h,
        final_pose_world=pose_w,
        captured=bool(captured),
        links_on_object=links,
        touched_parts=parts,
        status="ok" if ok else "diverged",
        steps=steps,
        sim_time=steps * dt,
    )
