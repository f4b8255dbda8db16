"""The grasp episode of Sec. 1.1: reach, grasp, let it settle, withdraw, settle again.

:func:`run_grasp` is the pure-ish function the grasp-table builder calls thousands of
times: (hand spec, scene spec, episode spec, rng) in, a frozen
:class:`~simplehands.sim.outcome.GraspOutcome` out. The compiled model is cached per
(hand, scene) (``sim.physics.compile_model``), so a batch compiles once; a diverged
simulation becomes ``status="diverged"``, never an exception. Its settings,
:class:`EpisodeSpec` and :func:`bin_episode`, live in :mod:`simplehands.sim.episode_spec`
and are importable from here too.
"""

from __future__ import annotations

import functools
import math
import threading
import time
from collections.abc import Callable

import mujoco
import numpy as np
from numpy.typing import NDArray

from simplehands.hands.simple_hand import SimpleHandSpec
from simplehands.sim.episode_spec import EpisodeSpec, bin_episode
from simplehands.sim.outcome import GraspOutcome
from simplehands.sim.physics import Physics, compile_model
from simplehands.sim.prep import drop_objects, hover_height, hover_over_pile, shake_bin, sweep_bin
from simplehands.sim.runner import Diverged, Runner
from simplehands.sim.scene import SceneLayout, SceneSpec, scene_mjcf
from simplehands.sim.settle import SettleDetector

__all__ = [
    "RELEASE_FALL",
    "RELEASE_TIMEOUT",
    "EpisodeSpec",
    "bin_episode",
    "clear_caches",
    "close",
    "held_objects",
    "physics_for",
    "reach",
    "release",
    "reopen",
    "run_grasp",
    "withdraw",
]


#: Physics objects by (hand, scene XML), per thread: a batch of episodes reuses one
#: model and one MjData (reset between episodes) instead of rebuilding them; each
#: thread (e.g. of a Dask worker) has its own MjData. Compiled models are shared.
_LOCAL = threading.local()
_PHYSICS_MAX = 8


def _caches() -> tuple[
    dict[tuple[SimpleHandSpec, str], Physics],
    dict[int, tuple[SimpleHandSpec, SceneSpec, SceneLayout]],
]:
    if not hasattr(_LOCAL, "physics"):
        _LOCAL.physics = {}
        _LOCAL.layouts = {}
    return _LOCAL.physics, _LOCAL.layouts


def clear_caches() -> None:
    """Forget this thread's physics and every compiled model (tests, memory)."""
    physics, layouts = _caches()
    physics.clear()
    layouts.clear()
    compile_model.cache_clear()


def _layout(hand: SimpleHandSpec, scene: SceneSpec) -> SceneLayout:
    """The scene's MJCF, remembered for the same scene object (a batch's usual case)."""
    layouts = _caches()[1]
    hit = layouts.get(id(scene))
    if hit is not None and hit[1] is scene and hit[0] == hand:
        return hit[2]
    layout = scene_mjcf(hand, scene)
    if len(layouts) >= _PHYSICS_MAX:
        layouts.clear()
    layouts[id(scene)] = (hand, scene, layout)
    return layout


def physics_for(hand: SimpleHandSpec, scene: SceneSpec) -> Physics:
    """A reset :class:`Physics` for (hand, scene), reused across calls in a thread."""
    cache = _caches()[0]
    layout = _layout(hand, scene)
    key = (hand, layout.xml)
    ph = cache.pop(key, None)
    if ph is None:
        ph = Physics(hand, scene, layout)
    else:
        # Same model; the scene may still differ in what is not compiled (start poses).
        ph.scene = scene
        ph.reset()
    cache[key] = ph  # most recently used last
    while len(cache) > _PHYSICS_MAX:
        del cache[next(iter(cache))]
    return ph


@functools.cache
def _default_episode() -> EpisodeSpec:
    """``EpisodeSpec()``, made once (frozen; its validation costs a batch each time)."""
    return EpisodeSpec()


def run_grasp(
    hand: SimpleHandSpec,
    scene: SceneSpec,
    *,
    rng: np.random.Generator,
    episode: EpisodeSpec | None = None,
    recorder: Callable[[Physics], None] | None = None,
    trace: list[object] | None = None,
) -> GraspOutcome:
    """One blind grasp: reach, close, settle, withdraw, settle.

    Parameters
    ----------
    hand : SimpleHandSpec
    scene : SceneSpec
    rng : numpy.random.Generator
        Bin drops and encoder noise; the same seed gives the same outcome.
    episode : EpisodeSpec, optional
    recorder : callable, optional
        ``recorder(physics)`` after every control chunk (frames for a video).
    trace : list, optional
        Collects the state before every chunk (benchmarks replay it).

    Returns
    -------
    GraspOutcome
    """
    ep = episode or _default_episode()
    t_wall = time.perf_counter()
    physics = physics_for(hand, scene)
    runner = Runner(
        physics, ep.steps_per_chunk(physics.timestep), ep.penetration_tol, recorder, trace
    )
    status, detail = "ok", ""
    try:
        if scene.kind == "bin":
            drop_objects(runner, rng=rng, settle_time=ep.bin_settle_time)
            if ep.shake:
                shake_bin(runner)
            if ep.sweep:
                sweep_bin(
                    runner, speed=ep.effective_sweep_speed, grasp_offset=ep.sweep_grasp_offset
                )
        if physics.layout.palm_down:
            here = physics.wrist_position()
            xy = ep.grasp_xy if ep.grasp_xy is not None else (float(here[0]), float(here[1]))
            reach(runner, ep, xy=xy, yaw=ep.grasp_yaw)
        if not close(runner, ep):
            status, detail = "timeout", "the grasp did not settle"
        z_before = physics.object_positions()[:, 2].copy()
        if not withdraw(runner, ep):
            status, detail = "timeout", "the withdraw did not settle"
    except Diverged as exc:
        status, detail = "diverged", str(exc)
    except mujoco.FatalError as exc:  # the engine gave up: still a status, in a batch
        status, detail = "diverged", f"MuJoCo error: {exc}"
    if status == "diverged":
        n = physics.n_objects
        encoders = np.full(hand.n_fingers, np.nan)
        poses = np.full((n, 7), np.nan)
        held = np.zeros(n, bool)
        actuator, contact_points = float("nan"), np.zeros((0, 3))
        load = float("nan")
    else:
        actuator = physics.actuator_angle()
        load = physics.wrist_load()
        contact_points = physics.hand_object_contacts()
        encoders = physics.encoders(rng=rng)
        poses = physics.object_poses_in_hand()
        held = held_objects(physics, z_before, ep)
    return GraspOutcome(
        encoders=encoders,
        object_poses=poses,
        held=held,
        status=status,
        steps=runner.steps,
        sim_time=physics.time,
        wall_time=time.perf_counter() - t_wall,
        detail=detail,
        object_names=physics.layout.object_names,
        actuator=actuator,
        contacts=contact_points,
        wrist_load=load,
    )


def held_objects(
    physics: Physics, z_before: NDArray[np.float64], ep: EpisodeSpec
) -> NDArray[np.bool_]:
    """Which objects the hand holds after the withdraw.

    Parameters
    ----------
    physics : Physics
        After :func:`withdraw`.
    z_before : (n,) float, m
        Object heights (world z) after the close, before the withdraw.
    ep : EpisodeSpec

    Returns
    -------
    (n,) bool
        Touching the hand, lifted by at least half the lift, and touching neither the
        floor nor the bin (an object pinned against a wall is not held).
    """
    touch_hand, touch_floor = physics.contacts()
    lifted = physics.object_positions()[:, 2] - z_before >= 0.5 * ep.lift_height
    return np.asarray(touch_hand & lifted & ~touch_floor & ~physics.removed)


def reach(
    runner: Runner,
    ep: EpisodeSpec,
    *,
    xy: tuple[float, float] = (0.0, 0.0),
    yaw: float = 0.0,
) -> None:
    """Bring the palm-down hand above world ``xy`` (m) with wrist ``yaw`` (rad), then
    lower it until it touches something (or to ``ep.reach_depth``) and press on with
    the compliant wrist.

    If the hand is not already there, it is lifted to clear every object and the bin
    wall and put over ``xy`` through free space (a set-up move: no contact changes);
    the descent is simulated.
    """
    ph = runner.physics
    here = ph.wrist_position()
    if abs(here[0] - xy[0]) > 1e-9 or abs(here[1] - xy[1]) > 1e-9 or abs(here[3] - yaw) > 1e-9:
        z = max(float(here[2]), hover_height(runner))
        ph.teleport_wrist((xy[0], xy[1], z, yaw))
    _descend(runner, ep)


def _descend(runner: Runner, ep: EpisodeSpec) -> None:
    """Lower the palm-down hand until it touches something (or to ``reach_depth``),
    then press on with the compliant wrist."""
    ph = runner.physics
    # Never drive the palm below the finger radius over the floor (a missed grasp
    # reaches the floor with the open fingertips long before that).
    limit = ph.hand.finger_radius
    if ep.reach_depth is not None:
        limit = max(limit, ep.reach_depth)
        ph.set_wrist_velocity(vz=-ep.reach_speed)
        runner.run_until(lambda: ph.wrist_target_z() <= limit, 10.0)
    else:
        ph.set_wrist_velocity(vz=-ep.reach_speed)
        runner.run_until(lambda: ph.hand_in_contact() or ph.wrist_target_z() <= limit, 10.0)
    ph.set_wrist_velocity()
    target = ph.wrist_target()
    # With a reach depth the servo keeps aiming at it (the wrist yields, force-limited,
    # where the pile or the floor blocks the hand); otherwise ``press`` past contact.
    target[2] = (
        limit if ep.reach_depth is not None else max(ph.wrist_position()[2] - ep.press, limit)
    )
    ph.set_wrist_target(target)


def _settle(runner: Runner, ep: EpisodeSpec, start: float) -> bool:
    """Run until the quasi-static detector fires (True) or its timeout (False).

    The detector sees mean speeds over each chunk (``Physics.settle_probe``); no
    sample is taken while the ramp still has more than a chunk to go.
    """
    ph = runner.physics
    det = SettleDetector(ep.settle, start)
    probe = ph.settle_probe()
    t0 = ph.time
    chunk_time, joint_still = runner.chunk_time, ep.settle.joint_speed

    def done() -> bool:
        nonlocal t0
        t = ph.time
        if t + chunk_time < start:
            return False  # still ramping: no need to sample yet
        joint, linear, hand = probe.speeds(max(t - t0, 1e-12), joint_still)
        t0 = t
        if joint > joint_still:
            return det.update(t, joint, math.inf)  # moving: the objects cannot matter
        return det.update(t, joint, linear, hand)

    return runner.run_until(done, start - ph.time + ep.settle.timeout)


def close(runner: Runner, ep: EpisodeSpec) -> bool:
    """Ramp the actuator to its final command and settle after the ramp.

    Returns
    -------
    bool
        False if the settle detector timed out.
    """
    ph = runner.physics
    ramp = ph.start_close(ep.close_time)
    return _settle(runner, ep, ph.time + ramp)


def withdraw(runner: Runner, ep: EpisodeSpec) -> bool:
    """Lift the hand by ``lift_height`` (world +z) and settle again.

    Returns
    -------
    bool
        False if the settle detector timed out.
    """
    ph = runner.physics
    _rise_to(runner, ep, ph.wrist_position()[2] + ep.lift_height)
    return _settle(runner, ep, ph.time)


def _rise_to(runner: Runner, ep: EpisodeSpec, goal: float) -> None:
    """Move the wrist's target up at ``ep.lift_speed`` to palm height ``goal`` (m)
    and hold it there (the simulated hand follows through its servos)."""
    ph = runner.physics
    ph.set_wrist_velocity(vz=ep.lift_speed)
    runner.run_until(lambda: ph.wrist_target_z() >= goal, 10.0)
    ph.set_wrist_velocity()
    target = ph.wrist_target()
    target[2] = goal
    ph.set_wrist_target(target)


#: Longest wait for the fingers to open and for released objects to land (s).
RELEASE_TIMEOUT = 2.0
#: Time given to released objects to fall back into the bin and settle (s).
RELEASE_FALL = 0.5


def release(runner: Runner, ep: EpisodeSpec) -> None:
    """Open the fingers where the hand is (above the bin after a withdraw), let what
    they held fall back, and return the open hand to its start above the bin centre.

    The actuator ramps back to its open command at the closing speed, and the fingers
    open until nothing touches the hand (at most ``RELEASE_TIMEOUT`` s); the objects
    get ``RELEASE_FALL`` s to land. The soft actuator spring would take seconds more
    to bring the empty fingers back to ``open_angle``, so they are put there (a set-up
    move in free space), and the hand over the pile at (0, 0), yaw 0, ready for the
    next :func:`reach`.
    """
    ph = runner.physics
    ramp = ph.start_open()
    runner.run_for(ramp)
    ph.stop_actuator()
    runner.run_until(lambda: not ph.contacts()[0].any(), RELEASE_TIMEOUT)
    runner.run_for(RELEASE_FALL)
    ph.open_fingers_now()
    hover_over_pile(runner, (0.0, 0.0))


def reopen(runner: Runner, ep: EpisodeSpec) -> None:
    """Give up a grasp before the withdraw: open the fingers where they closed, lift
    the open hand clear of the pile and let whatever it stirred up settle.

    The actuator ramps back to its open command at the closing speed (the fingers
    open against the soft spring, releasing what they pinched onto the pile); the
    wrist rises at ``ep.lift_speed`` to the hover height over the highest object;
    objects get up to ``RELEASE_TIMEOUT`` s to stop touching the hand and
    ``RELEASE_FALL`` s to land. Then, as in :func:`release`, the empty fingers are put
    at ``open_angle`` (a set-up move in free space), ready for another :func:`reach`.
    """
    ph = runner.physics
    ramp = ph.start_open()
    runner.run_for(ramp)
    ph.stop_actuator()
    _rise_to(runner, ep, hover_height(runner))
    runner.run_until(lambda: not ph.contacts()[0].any(), RELEASE_TIMEOUT)
    runner.run_for(RELEASE_FALL)
    ph.open_fingers_now()
