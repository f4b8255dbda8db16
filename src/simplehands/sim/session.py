"""A bin that lives across attempts: reach, grasp, withdraw, then keep or release.

:func:`~simplehands.sim.episode.run_grasp` starts every grasp on a freshly dropped
bin. Bin picking (Sec. 1.1 of the paper, "iteration of a reach, grasp, withdraw, and
classify strategy") needs the opposite: one bin whose state carries over from one
attempt to the next, where an accepted part leaves the bin and a rejected grasp drops
its objects back in. A :class:`BinSession` owns that one simulation state; the
decision (keep or release) is the caller's, so the session never looks at a
classifier and the caller never touches MuJoCo.

The session knows the truth (which objects are held, their poses in the hand) and
returns it with every attempt, so that a campaign can score each decision; the
encoder readings a real hand would have are kept apart from it.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import mujoco
import numpy as np
from numpy.typing import NDArray

from simplehands.errors import ParameterError
from simplehands.hands.simple_hand import SimpleHandSpec
from simplehands.sim.episode import (
    EpisodeSpec,
    close,
    held_objects,
    reach,
    release,
    reopen,
    withdraw,
)
from simplehands.sim.physics import Physics
from simplehands.sim.prep import drop_objects, shake_bin, sweep_bin, sweep_reach
from simplehands.sim.runner import Diverged, Runner
from simplehands.sim.scene import SceneSpec


def _readonly(a: Any, dtype: Any) -> NDArray[Any]:
    arr = np.array(a, dtype=dtype)
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True, slots=True)
class Attempt:
    """What one reach-grasp-withdraw attempt ended with.

    Attributes
    ----------
    encoders : (N,) float, rad
        Finger encoder readings after the withdraw settled (noise and quantization of
        the hand spec): what a real hand knows.
    actuator : float, rad
        The actuator coordinate (a real hand reads it too); NaN after a divergence.
    wrist_load : float, N
        The wrist's vertical load after the withdraw (a wrist force sensor: the weight
        of what is held); NaN after a divergence.
    held : (n,) bool
        Truth: which objects of the session's scene are held.
    object_poses : (n, 7) float
        Truth: every object's pose in the hand frame, ``[x, y, z, qw, qx, qy, qz]``.
    status : str
        ``ok``, ``timeout`` (a settle phase hit its limit; the reading still counts)
        or ``diverged`` (no reading: a failed attempt).
    detail : str
        Why the status is not ``ok``.
    xy : (2,) float, m
        Where the hand grasped (world, palm centre).
    sim_time : float, s
        Simulated time of the attempt: preparation, reach, close and withdraw.
    steps : int
        MuJoCo steps of the attempt.
    closed_encoders : (N,) float, rad
        Encoder readings when the (last) close settled, before the withdraw: what the
        hand knew when it decided to lift; NaN after a divergence.
    closes : int
        How many times the hand closed in this attempt: 1, plus one for every grasp
        given up before the withdraw and made again elsewhere (``regrasp``).
    """

    encoders: NDArray[np.float64]
    actuator: float
    held: NDArray[np.bool_]
    object_poses: NDArray[np.float64]
    status: str
    detail: str
    xy: tuple[float, float]
    sim_time: float
    steps: int
    wrist_load: float = float("nan")
    closed_encoders: NDArray[np.float64] = field(default_factory=lambda: np.full(0, np.nan))
    closes: int = 1

    def __post_init__(self) -> None:
        object.__setattr__(self, "encoders", _readonly(self.encoders, np.float64))
        object.__setattr__(self, "closed_encoders", _readonly(self.closed_encoders, np.float64))
        object.__setattr__(self, "held", _readonly(self.held, bool))
        object.__setattr__(
            self, "object_poses", _readonly(self.object_poses, np.float64).reshape(-1, 7)
        )

    @property
    def n_held(self) -> int:
        """How many objects are held (truth)."""
        return int(np.count_nonzero(self.held))

    @property
    def features(self) -> NDArray[np.float64]:
        """(N + 1,) float, rad: the encoders and the actuator, as the localizer reads them."""
        return np.append(self.encoders, self.actuator)

    def features_with_load(self) -> NDArray[np.float64]:
        """(N + 2,) float: the encoders, the actuator (rad) and the wrist load (N)."""
        return np.append(self.features, self.wrist_load)


@dataclass
class BinSession:
    """One bin of objects, grasped from again and again.

    Parameters
    ----------
    hand : SimpleHandSpec
    scene : SceneSpec
        A ``bin`` scene; every object in it starts in the bin.
    episode : EpisodeSpec, optional
        Speeds, settle criteria and tolerances of every phase.
    recorder : callable, optional
        ``recorder(physics)`` after every control chunk (frames for a video).

    Notes
    -----
    Objects keep their index in ``scene`` for the whole session; an object taken out
    (:meth:`take`) is listed in :attr:`removed` and is never held again.
    """

    hand: SimpleHandSpec
    scene: SceneSpec
    episode: EpisodeSpec = field(default_factory=EpisodeSpec)
    recorder: Any = None
    removed: list[int] = field(default_factory=list)
    physics: Physics = field(init=False, repr=False)
    runner: Runner = field(init=False, repr=False)
    broken: bool = field(default=False, init=False)

    def __post_init__(self) -> None:
        if self.scene.kind != "bin":
            raise ParameterError("scene", self.scene.kind, "a bin scene")
        self.physics = Physics(self.hand, self.scene)
        ep = self.episode
        self.runner = Runner(
            self.physics,
            ep.steps_per_chunk(self.physics.timestep),
            ep.penetration_tol,
            self.recorder,
        )

    # ------------------------------------------------------------------ set-up
    def fill(self, *, rng: np.random.Generator) -> bool:
        """Drop every object into the bin (seeded) and let them settle.

        Returns
        -------
        bool
            False if the drop itself diverged (the session is then broken).
        """
        try:
            drop_objects(self.runner, rng=rng, settle_time=self.episode.bin_settle_time)
        except (Diverged, mujoco.FatalError):
            self.broken = True
            return False
        return True

    def reset(self) -> None:
        """Back to the scene's start: an empty bin, objects parked, nothing removed."""
        self.physics.reset()
        self._restart()

    def restore(self, snapshot: Any) -> None:
        """Put the bin into the state of a :class:`~simplehands.sim.snapshot.BinSnapshot`
        (dropped, settled, maybe shaken and swept): the next :meth:`attempt` runs as if
        it followed the snapshot's preparation directly."""
        self.physics.restore(snapshot.state)
        self._restart()
        self.broken = not snapshot.ok

    def _restart(self) -> None:
        self.removed.clear()
        self.broken = False
        self.runner.steps = 0
        self.runner.reset_checks()

    def prepare(self, *, shake: bool = False, sweep: bool = False) -> tuple[bool, str]:
        """Shake, then sweep, the bin (Sec. 1.1) without grasping.

        Returns
        -------
        ok : bool
            False if the preparation diverged (the session is then broken).
        detail : str
            Why it diverged.
        """
        ep = self.episode
        try:
            if shake:
                shake_bin(self.runner)
            if sweep:
                sweep_bin(
                    self.runner, speed=ep.effective_sweep_speed, grasp_offset=ep.sweep_grasp_offset
                )
        except Diverged as exc:
            self.broken = True
            return False, str(exc)
        except mujoco.FatalError as exc:
            self.broken = True
            return False, f"MuJoCo error: {exc}"
        return True, ""

    @property
    def remaining(self) -> int:
        """Objects still in the bin."""
        return self.physics.n_objects - len(self.removed)

    @property
    def reach_limit(self) -> float:
        """How far (m) the open hand can go from the bin centre along x or y."""
        return sweep_reach(self.runner)

    @property
    def heap_x(self) -> float:
        """Where (world x, m) the hand is left over the heap after a sweep."""
        return -self.reach_limit + self.episode.sweep_grasp_offset

    def object_kinds(self) -> list[int]:
        """Index into ``scene.objects`` of every object of the scene, in body order."""
        return [i for i, (_, n) in enumerate(self.scene.objects) for _ in range(n)]

    # ----------------------------------------------------------------- attempts
    def attempt(
        self,
        xy: tuple[float, float],
        *,
        shake: bool = False,
        sweep: bool = False,
        rng: np.random.Generator,
        regrasp: Callable[[NDArray[np.float64]], tuple[float, float] | None] | None = None,
        max_regrasps: int = 0,
    ) -> Attempt:
        """Prepare (optional shake, then optional sweep), reach at ``xy``, close, withdraw.

        ``xy`` is clipped to where the open hand fits in the bin. A divergence in any
        phase returns ``status="diverged"`` with NaN readings and leaves the session
        :attr:`broken` (the caller refills a new bin); it never raises.

        With ``regrasp``, after each close ``regrasp(encoders)`` (the readings when the
        close settled) may return another spot: the hand then gives this grasp up
        before the withdraw (:func:`~simplehands.sim.episode.reopen`), reaches there
        and closes again, at most ``max_regrasps`` times; ``None`` lifts.
        """
        ph, runner, ep = self.physics, self.runner, self.episode
        lim = self.reach_limit

        def clip(p: tuple[float, float]) -> tuple[float, float]:
            return (float(np.clip(p[0], -lim, lim)), float(np.clip(p[1], -lim, lim)))

        at = clip(xy)
        t0, s0 = ph.time, runner.steps
        status, detail = "ok", ""
        closes = 0
        closed = np.full(self.hand.n_fingers, np.nan)
        held = np.zeros(0, bool)  # set after the withdraw; unread after a divergence
        try:
            if self.broken:
                raise Diverged("the bin diverged earlier")
            if shake:
                shake_bin(runner)
            if sweep:
                sweep_bin(
                    runner, speed=ep.effective_sweep_speed, grasp_offset=ep.sweep_grasp_offset
                )
            while True:
                reach(runner, ep, xy=at)
                settled = close(runner, ep)
                closes += 1
                closed = ph.encoders(rng=rng)
                spot = regrasp(closed) if regrasp is not None and closes <= max_regrasps else None
                if spot is None:
                    break
                reopen(runner, ep)
                at = clip(spot)
            if not settled:
                status, detail = "timeout", "the grasp did not settle"
            z_before = ph.object_positions()[:, 2].copy()
            if not withdraw(runner, ep):
                status, detail = "timeout", "the withdraw did not settle"
            held = held_objects(ph, z_before, ep)
        except Diverged as exc:
            status, detail = "diverged", str(exc)
        except mujoco.FatalError as exc:  # the engine gave up: a failed attempt
            status, detail = "diverged", f"MuJoCo error: {exc}"
        return self._result(status, detail, at, (t0, s0), closed, closes, held, rng)

    def _result(
        self,
        status: str,
        detail: str,
        at: tuple[float, float],
        start: tuple[float, int],
        closed: NDArray[np.float64],
        closes: int,
        held: NDArray[np.bool_],
        rng: np.random.Generator,
    ) -> Attempt:
        """What :meth:`attempt` returns: NaN readings after a divergence (the session
        is then :attr:`broken`), else the readings (encoders drawn from ``rng``) and the
        truth. ``start`` is the simulated time (s) and step count when it began."""
        ph, n = self.physics, self.physics.n_objects
        sim_time, steps = ph.time - start[0], self.runner.steps - start[1]
        if status == "diverged":
            self.broken = True
            return Attempt(
                encoders=np.full(self.hand.n_fingers, np.nan),
                actuator=float("nan"),
                held=np.zeros(n, bool),
                object_poses=np.full((n, 7), np.nan),
                status=status,
                detail=detail,
                xy=at,
                sim_time=sim_time,
                steps=steps,
                closed_encoders=np.full(self.hand.n_fingers, np.nan),
                closes=max(closes, 1),
            )
        held = np.asarray(held, bool).copy()
        held[self.removed] = False
        return Attempt(
            encoders=ph.encoders(rng=rng),
            actuator=ph.actuator_angle(),
            wrist_load=ph.wrist_load(),
            held=held,
            object_poses=ph.object_poses_in_hand(),
            status=status,
            detail=detail,
            xy=at,
            sim_time=sim_time,
            steps=steps,
            closed_encoders=closed,
            closes=closes,
        )

    def take(self, attempt: Attempt) -> float:
        """Keep what the hand holds: those objects leave the bin; the hand goes back.

        Returns
        -------
        float, s
            Simulated time of the hand's return.
        """
        for k in np.nonzero(attempt.held)[0]:
            self.physics.remove_object(int(k))
            self.removed.append(int(k))
        return self._release()

    def put_back(self) -> float:
        """Reject the grasp: open above the bin, drop what is held, go back.

        Returns
        -------
        float, s
            Simulated time of the release.
        """
        return self._release()

    def _release(self) -> float:
        ph = self.physics
        t0 = ph.time
        if self.broken:
            return 0.0
        try:
            release(self.runner, self.episode)
        except (Diverged, mujoco.FatalError):
            self.broken = True
        return ph.time - t0
