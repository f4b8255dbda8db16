"""The one thin wrapper around MuJoCo's ``MjModel``/``MjData`` for a built scene.

Callers get names and a few verbs (reset, place objects, command the wrist and the
closing actuator, step, read encoders and poses); ``MjData`` never leaves this module
and its base class of readings (:mod:`simplehands.sim.readings`); the renderer asks
for :meth:`Physics._handles`. Compiled models are cached by their
XML text, so a batch of episodes on one (hand, scene) compiles once.
"""

from __future__ import annotations

import functools
import math
from typing import Any

import mujoco
import numpy as np
from numpy.typing import NDArray

from simplehands.errors import ParameterError, SimpleHandsError
from simplehands.hands.mjcf import (
    PALM_BODY,
    SHAFT_JOINT,
    WRIST_JOINTS,
    close_actuators,
    close_target,
)
from simplehands.hands.simple_hand import SimpleHandSpec
from simplehands.sim.readings import Readings
from simplehands.sim.scene import SceneLayout, SceneSpec, initial_state, scene_mjcf
from simplehands.sim.settle import ChunkSpeeds

#: MuJoCo warnings that mean the step went wrong (the others are informational).
_BAD_WARNINGS = (
    mujoco.mjtWarning.mjWARN_BADQACC,
    mujoco.mjtWarning.mjWARN_BADQPOS,
    mujoco.mjtWarning.mjWARN_BADQVEL,
    mujoco.mjtWarning.mjWARN_CONTACTFULL,
    mujoco.mjtWarning.mjWARN_CNSTRFULL,
    mujoco.mjtWarning.mjWARN_BADCTRL,
)


@functools.lru_cache(maxsize=32)
def compile_model(xml: str) -> mujoco.MjModel:
    """Compile MJCF text (cached: the same text returns the same model)."""
    try:
        return mujoco.MjModel.from_xml_string(xml)
    except ValueError as exc:
        first = str(exc).strip().splitlines()[0] if str(exc).strip() else "compile error"
        raise SimpleHandsError(f"the model does not compile: {first}") from None


class Physics(Readings):
    """A scene's model and one simulation state, addressed by name.

    Parameters
    ----------
    hand : SimpleHandSpec
    scene : SceneSpec
    """

    def __init__(
        self, hand: SimpleHandSpec, scene: SceneSpec, layout: SceneLayout | None = None
    ) -> None:
        self.hand = hand
        self.scene = scene
        self.layout: SceneLayout = layout or scene_mjcf(hand, scene)
        self._m = compile_model(self.layout.xml)
        self._d = mujoco.MjData(self._m)
        m = self._m
        name2id = functools.partial(mujoco.mj_name2id, m)
        self._finger_q = np.array([m.jnt_qposadr[m.joint(n).id] for n in hand.finger_names])
        self._finger_v = np.array([m.jnt_dofadr[m.joint(n).id] for n in hand.finger_names])
        self._wrist_q = np.array([m.jnt_qposadr[m.joint(n).id] for n in WRIST_JOINTS])
        self._wrist_v = np.array([m.jnt_dofadr[m.joint(n).id] for n in WRIST_JOINTS])
        self._wrist_act = np.array([m.actuator(n).id for n in WRIST_JOINTS])
        self._close_act = np.array([m.actuator(n).id for n in close_actuators(hand)])
        self._close_target = close_target(hand)
        self._close_speed = (self._close_target - hand.open_angle) / hand.close_time
        self._encoder_adr = np.array(
            [m.sensor_adr[m.sensor(f"encoder_{i}").id] for i in range(hand.n_fingers)]
        )
        self._palm = m.body(PALM_BODY).id
        # Hand dofs: everything from the wrist down, for the settle detector.
        wrist_body = m.body("wrist").id
        hand_bodies = {b for b in range(m.nbody) if _is_under(m, b, wrist_body)}
        self._hand_geoms = np.array([g for g in range(m.ngeom) if m.geom_bodyid[g] in hand_bodies])
        self._hand_rot_qpos = np.array(
            [
                m.jnt_qposadr[j]
                for j in range(m.njnt)
                if m.jnt_bodyid[j] in hand_bodies and m.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE
            ]
        )
        self._obj_body = np.array([m.body(n).id for n in self.layout.object_names])
        self._obj_q = np.array([m.jnt_qposadr[m.joint(n).id] for n in self.layout.object_names])
        self._obj_v = np.array([m.jnt_dofadr[m.joint(n).id] for n in self.layout.object_names])
        # geom id -> object index (n for anything else), and what each geom is:
        # 0 other, 1 hand, 2 floor or bin.
        self._geom_obj = np.full(m.ngeom, len(self._obj_body))
        for k, b in enumerate(self._obj_body):
            self._geom_obj[m.geom_bodyid == b] = k
        self._is_hand_geom = np.zeros(m.ngeom, bool)
        self._is_hand_geom[self._hand_geoms] = True
        self._is_floor_geom = np.zeros(m.ngeom, bool)
        for n in self.layout.floor_geoms:
            self._is_floor_geom[name2id(mujoco.mjtObj.mjOBJ_GEOM, n)] = True
        self._geom_kind = np.where(self._is_hand_geom, 1, np.where(self._is_floor_geom, 2, 0))
        self._bad_warnings = np.array([int(w) for w in _BAD_WARNINGS])
        bin_id = name2id(mujoco.mjtObj.mjOBJ_BODY, "bin")
        self._bin_mocap = int(m.body_mocapid[bin_id]) if bin_id >= 0 else -1
        self._removed = np.zeros(len(self._obj_body), bool)
        # Live views into MjData's buffers (they never move for the life of ``_d``) and
        # preallocated outputs: the per-chunk checks read them with no allocation
        # beyond what numpy's reductions need (the lean loop of issue 14).
        d = self._d
        self._warn = d.warning.number
        self._bad_mask = np.zeros(len(self._warn), bool)
        self._bad_mask[self._bad_warnings] = True
        self._qpos, self._qvel, self._xpos, self._act = d.qpos, d.qvel, d.xpos, d.act
        self._wrist_z_act = int(self._wrist_act[2])
        n_o = len(self._obj_body)
        self._flags = np.zeros((n_o + 1, 3), bool)
        # The settle sample in two reads: the hinges from qpos, and the palm with every
        # object from xpos (one ``take``); ``_touch_pair[g1, g2]`` is 1 + the index of
        # the object a contact of geoms g1 and g2 puts against the hand, else n + 1 (a
        # spare slot), so that one fancy index marks every touching object.
        self._xyz_bodies = np.concatenate([[self._palm], self._obj_body]).astype(np.intp)
        hand_obj = np.where(self._is_hand_geom[:, None], self._geom_obj[None, :] + 1, n_o + 1)
        self._touch_pair = np.minimum(hand_obj, hand_obj.T).astype(np.intp)
        self._touch_init = np.zeros(n_o + 2, bool)
        self._touch_init[0] = True  # the palm always counts
        self._start: tuple[SceneSpec | None, Any] = (None, None)
        three = hand.coupling == "three-spring"  # no shaft joint
        self._shaft_q = -1 if three else int(m.jnt_qposadr[m.joint(SHAFT_JOINT).id])
        self._probe: ChunkSpeeds | None = None
        self.reset()

    # ------------------------------------------------------------------ state
    def reset(self) -> None:
        """Back to the scene's start: hand open at its start height, objects placed."""
        m, d = self._m, self._d
        mujoco.mj_resetData(m, d)
        if self._start[0] is not self.scene:  # a batch resets to one scene's start
            self._start = (self.scene, initial_state(self.hand, self.scene))
        palm_z, poses = self._start[1]
        d.qpos[self._wrist_q[2]] = palm_z
        d.act[self._wrist_act[2]] = palm_z
        for k, pose in enumerate(poses):
            a = self._obj_q[k]
            d.qpos[a : a + 7] = pose
        d.qpos[self._finger_q] = self.hand.open_angle
        d.act[self._close_act] = self.hand.open_angle
        if self.hand.coupling != "three-spring":
            d.qpos[m.jnt_qposadr[m.joint("shaft").id]] = self.hand.open_angle
        self._removed[:] = False
        mujoco.mj_forward(m, d)

    @property
    def time(self) -> float:
        """Simulated time, s."""
        return float(self._d.time)

    @property
    def timestep(self) -> float:
        return float(self._m.opt.timestep)

    @property
    def n_objects(self) -> int:
        return len(self._obj_body)

    def step(self, n: int) -> None:
        """Advance ``n`` steps inside MuJoCo (no Python per step)."""
        mujoco.mj_step(self._m, self._d, nstep=n)

    def forward(self) -> None:
        mujoco.mj_forward(self._m, self._d)

    def set_object_pose(self, k: int, pos: Any, quat: Any) -> None:
        """Place object ``k`` (world frame, at rest)."""
        a = self._obj_q[k]
        self._d.qpos[a : a + 3] = pos
        self._d.qpos[a + 3 : a + 7] = np.asarray(quat) / np.linalg.norm(quat)
        v = self._obj_v[k]
        self._d.qvel[v : v + 6] = 0.0

    def remove_object(self, k: int) -> None:
        """Take object ``k`` out of the scene for good (an accepted part leaves the bin).

        It is parked at rest on the ground plane, 10 m away and 0.5 m from any other
        parked object, so it never touches the hand, the bin or another object again;
        the model (shared between Physics objects) is not changed. :meth:`reset`
        brings it back.
        """
        if not 0 <= k < self.n_objects:
            raise ParameterError("object", k, f"an object index in 0..{self.n_objects - 1}")
        low = float(self.scene.object_list()[k].bounding_radius)
        ground = float(self._m.geom_pos[self._m.geom("floor").id][2])
        self.set_object_pose(k, (10.0 + 0.5 * k, 10.0, ground + low + 1e-3), (1.0, 0.0, 0.0, 0.0))
        self._removed[k] = True
        mujoco.mj_forward(self._m, self._d)

    @property
    def removed(self) -> NDArray[np.bool_]:
        """(n,) which objects :meth:`remove_object` has taken out since the reset."""
        return self._removed.copy()

    # ---------------------------------------------------------------- commands
    def set_wrist_velocity(self, vx: float = 0.0, vy: float = 0.0, vz: float = 0.0) -> None:
        """World-frame speed of the wrist servos' targets (m/s); yaw held."""
        self._d.ctrl[self._wrist_act[:3]] = (vx, vy, vz)
        self._d.ctrl[self._wrist_act[3]] = 0.0

    def wrist_target(self) -> NDArray[np.float64]:
        """(4,) the wrist servos' targets: x, y, z of the palm centre (m), yaw (rad)."""
        return np.array(self._d.act[self._wrist_act])

    def set_wrist_target(self, target: Any) -> None:
        """Move the wrist servos' targets (x, y, z of the palm centre, yaw)."""
        self._d.act[self._wrist_act] = target

    def wrist_target_z(self) -> float:
        """The approach servo's target: palm-centre height (m); a scalar read."""
        return float(self._act[self._wrist_z_act])

    def wrist_position(self) -> NDArray[np.float64]:
        """(4,) the wrist joints: x, y, z of the palm centre (m), yaw (rad)."""
        return np.array(self._d.qpos[self._wrist_q])

    def teleport_wrist(self, target: Any) -> None:
        """Put the wrist (and its servo targets) at ``target`` at rest (set-up only)."""
        self._d.qpos[self._wrist_q] = target
        self._d.qvel[self._wrist_v] = 0.0
        self._d.act[self._wrist_act] = target
        mujoco.mj_forward(self._m, self._d)

    def start_close(self, duration: float | None = None) -> float:
        """Start the actuator ramp to the closing command over ``duration`` (s; the
        hand's ``close_time`` by default); returns the duration."""
        if duration is None:
            self._d.ctrl[self._close_act] = self._close_speed
            return self.hand.close_time
        travel = self._close_target - self.hand.open_angle
        self._d.ctrl[self._close_act] = travel / duration
        return float(duration)

    def start_open(self) -> float:
        """Ramp the closing actuators back to the open command at the closing speed;
        returns the ramp's duration (s). The command stops at ``open_angle`` (its
        ``actrange``)."""
        d = self._d
        travel = float(np.max(d.act[self._close_act])) - self.hand.open_angle
        d.ctrl[self._close_act] = -self._close_speed
        return max(travel, 0.0) / self._close_speed

    def open_fingers_now(self) -> None:
        """Put fingers, shaft and closing command at ``open_angle``, at rest (a set-up
        move for a hand in free space: the soft actuator spring would take seconds)."""
        m, d = self._m, self._d
        d.qpos[self._finger_q] = self.hand.open_angle
        d.qvel[self._finger_v] = 0.0
        d.act[self._close_act] = self.hand.open_angle
        d.ctrl[self._close_act] = 0.0
        if self.hand.coupling != "three-spring":
            j = m.joint(SHAFT_JOINT).id
            d.qpos[m.jnt_qposadr[j]] = self.hand.open_angle
            d.qvel[m.jnt_dofadr[j]] = 0.0
        mujoco.mj_forward(m, d)

    def stop_actuator(self) -> None:
        """Hold the closing actuators' commands where they are."""
        self._d.ctrl[self._close_act] = 0.0

    def close_done(self) -> bool:
        """The ramp has reached its final command."""
        return bool(np.all(self._d.act[self._close_act] >= self._close_target - 1e-9))

    def set_bin_offset(self, xy: Any) -> None:
        """Move the (mocap) bin to ``xy`` (m) from its home; for shaking."""
        if self._bin_mocap < 0:
            return
        self._d.mocap_pos[self._bin_mocap, :2] = xy

    def warned(self) -> bool:
        """Whether MuJoCo raised any warning since the reset (the per-chunk fast test
        before :meth:`divergence`)."""
        return bool(np.count_nonzero(self._warn))

    def divergence(self) -> str:
        """Why the state is broken ('' if it is not): a MuJoCo warning or NaN."""
        # This runs once per control chunk. MuJoCo checks qpos, qvel and qacc itself
        # at every step (NaN, inf or beyond 1e10 raise BADQPOS/BADQVEL/BADQACC), so
        # the warning counters cover a non-finite state; one ``any`` over them decides
        # almost every call.
        warn = self._warn
        if not np.count_nonzero(warn):  # a C call: cheaper than a ufunc reduction
            return ""
        if (warn > 0)[self._bad_mask].any():
            bad = [w for w in _BAD_WARNINGS if warn[int(w)] > 0]
            return f"MuJoCo warning {bad[0].name}"
        if not math.isfinite(float(self._qvel.sum()) + float(self._qpos.sum())):
            return "non-finite state"
        return ""

    def penetration(self) -> float:
        """Deepest interpenetration of any contact now (m; 0 without contacts)."""
        d = self._d
        return max(-float(d.contact.dist[: d.ncon].min()), 0.0) if d.ncon else 0.0

    def penetrates(self, tol: float) -> bool:
        """Whether any contact interpenetrates deeper than ``tol`` (m) now: the
        per-chunk test, without a reduction (:meth:`penetration` gives the depth)."""
        # The contact rows of the constraint arrays (after the equality, friction and
        # limit rows) carry each contact's distance (every row of a pyramidal cone
        # the same): reading ``efc_pos`` costs a third of building ``d.contact``.
        d = self._d
        lo = d.ne + d.nf + d.nl
        return d.nefc > lo and bool(np.count_nonzero(d.efc_pos[lo:] < -tol))

    def any_warning(self) -> bool:
        """True if MuJoCo has raised any warning since the reset."""
        return bool(np.any(self._d.warning.number > 0))

    def to_xml(self) -> str:
        """The exact MJCF this physics was compiled from."""
        return self.layout.xml

    def get_state(self) -> NDArray[np.float64]:
        """The full integration state (time, qpos, qvel, act, ctrl, mocap ...)."""
        spec = mujoco.mjtState.mjSTATE_INTEGRATION
        state = np.empty(mujoco.mj_stateSize(self._m, spec))
        mujoco.mj_getState(self._m, self._d, state, spec)
        return state

    def set_state(self, state: NDArray[np.float64]) -> None:
        """Restore a state from :meth:`get_state`."""
        mujoco.mj_setState(self._m, self._d, state, mujoco.mjtState.mjSTATE_INTEGRATION)

    def restore(self, state: NDArray[np.float64]) -> None:
        """Start over from a state of :meth:`get_state` (a settled-bin snapshot).

        Everything else is reset first (warning counters, removed objects), so that
        the simulation continues exactly as it did from the moment the state was
        taken: the integration state holds all that ``mj_step`` reads.
        """
        mujoco.mj_resetData(self._m, self._d)
        self.set_state(state)
        self._removed[:] = False
        mujoco.mj_forward(self._m, self._d)

    def _handles(self) -> tuple[mujoco.MjModel, mujoco.MjData]:
        """The raw model and data, for :mod:`simplehands.sim.render` only."""
        return self._m, self._d


def _is_under(m: mujoco.MjModel, body: int, ancestor: int) -> bool:
    while body > 0:
        if body == ancestor:
            return True
        body = int(m.body_parentid[body])
    return ancestor == 0


def random_quaternion(rng: np.random.Generator) -> NDArray[np.float64]:
    """A uniformly distributed unit quaternion (w, x, y, z) (Shoemake's method)."""
    u1, u2, u3 = rng.random(3)
    a, b = math.sqrt(1.0 - u1), math.sqrt(u1)
    return np.array(
        [
            b * math.cos(2 * math.pi * u3),
            a * math.sin(2 * math.pi * u2),
            a * math.cos(2 * math.pi * u2),
            b * math.sin(2 * math.pi * u3),
        ]
    )
