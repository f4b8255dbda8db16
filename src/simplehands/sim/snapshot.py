"""Settled-bin snapshots: drop and prepare a bin once, grasp from it many times.

A bin grasp spends about half its MuJoCo steps before the hand moves toward a part:
the drop and settle of the bin, then the paper's shake and sweep (Sec. 1.1,
``docs/guide/performance.md`` has the steps of every phase). None of that depends on
where the hand will grasp, so a table that grasps each bin at several spots can pay
for it once: :func:`bin_snapshot` runs the drop (seeded by ``bin_seed``) and the
preparation, stores MuJoCo's integration state (``qpos``, ``qvel``, ``act``, ``ctrl``,
mocap, warm start) with the seed and the preparation that made it, and
:meth:`~simplehands.sim.session.BinSession.restore` puts a session back into exactly that
state before each grasp. A grasp from a restored snapshot is bit-identical to the same
grasp run straight on after the preparation (``tests/sim/test_snapshot.py``).

Grasps that share a bin share its randomness ("common random numbers"): the design
study scores every design on the same settled bins, and a table's grasps of one bin
differ only in where the hand goes. Snapshots are kept per process (a small LRU
cache keyed by everything that decides them), so each worker settles the bins of its
own chunks; a snapshot is a pure function of its key, whichever worker makes it.
"""

from __future__ import annotations

import threading
from collections import OrderedDict
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from simplehands.errors import ParameterError
from simplehands.hands.simple_hand import SimpleHandSpec
from simplehands.sim.episode import EpisodeSpec
from simplehands.sim.scene import SceneSpec
from simplehands.sim.session import BinSession

#: Snapshots (and sessions) kept per thread: a chunk of a table uses a few bins.
SNAPSHOT_CACHE_SIZE = 32


@dataclass(frozen=True, slots=True)
class BinSnapshot:
    """A dropped, settled and prepared bin, ready to be grasped.

    Attributes
    ----------
    bin_seed : int
        Seed of the random drop (``numpy.random.default_rng(bin_seed)``).
    shake, sweep : bool
        The preparation run after the drop (shake first).
    state : (k,) float
        MuJoCo's ``mjSTATE_INTEGRATION`` state after the preparation (read-only).
    ok : bool
        False if the drop or the preparation diverged (every grasp from it then
        reports ``diverged``).
    detail : str
        Why it is not ok.
    steps : int
        MuJoCo steps it took to make (drop plus preparation).
    sim_time : float, s
        Simulated time it took to make.
    """

    bin_seed: int
    shake: bool
    sweep: bool
    state: NDArray[np.float64]
    ok: bool
    detail: str
    steps: int
    sim_time: float

    def __post_init__(self) -> None:
        state = np.array(self.state, dtype=np.float64)
        state.setflags(write=False)
        object.__setattr__(self, "state", state)


_LOCAL = threading.local()


def _cache() -> OrderedDict[Any, Any]:
    if not hasattr(_LOCAL, "items"):
        _LOCAL.items = OrderedDict()
    items: OrderedDict[Any, Any] = _LOCAL.items
    return items


def _remember(key: Any, value: Any) -> Any:
    cache = _cache()
    cache[key] = value
    cache.move_to_end(key)
    while len(cache) > SNAPSHOT_CACHE_SIZE:
        cache.popitem(last=False)
    return value


def clear_snapshots() -> None:
    """Forget this thread's snapshots and sessions (tests, memory)."""
    _cache().clear()


def bin_session(hand: SimpleHandSpec, scene: SceneSpec, episode: EpisodeSpec) -> BinSession:
    """A :class:`BinSession` for (hand, scene, episode), reused within this thread.

    Callers :meth:`~BinSession.restore` a snapshot into it before every grasp, so
    nothing of the previous grasp carries over.
    """
    key = ("session", hand, scene, episode)
    hit = _cache().get(key)
    if hit is not None:
        _cache().move_to_end(key)
        return hit  # type: ignore[no-any-return]
    return _remember(key, BinSession(hand, scene, episode=episode))  # type: ignore[no-any-return]


def bin_snapshot(
    hand: SimpleHandSpec,
    scene: SceneSpec,
    episode: EpisodeSpec,
    *,
    bin_seed: int,
    shake: bool = False,
    sweep: bool = False,
) -> BinSnapshot:
    """The bin dropped with ``bin_seed`` and prepared (shake, then sweep), cached.

    The prepared snapshot is made from the dropped one, so a table that mixes
    preparations drops each bin once.

    Parameters
    ----------
    hand : SimpleHandSpec
    scene : SceneSpec
        A ``bin`` scene.
    episode : EpisodeSpec
        Drop settle time, sweep speed, chunking and tolerances.
    bin_seed : int
        Seed of the drop, >= 0.
    shake, sweep : bool
        The preparation.

    Returns
    -------
    BinSnapshot
    """
    if scene.kind != "bin":
        raise ParameterError("scene", scene.kind, "a bin scene")
    if isinstance(bin_seed, bool) or not isinstance(bin_seed, int | np.integer) or bin_seed < 0:
        raise ParameterError("bin_seed", bin_seed, "an integer >= 0")
    seed = int(bin_seed)
    key = ("snapshot", hand, scene, episode, seed, bool(shake), bool(sweep))
    hit = _cache().get(key)
    if hit is not None:
        _cache().move_to_end(key)
        return hit  # type: ignore[no-any-return]
    session = bin_session(hand, scene, episode)
    if shake or sweep:
        base = bin_snapshot(hand, scene, episode, bin_seed=seed)
        session.restore(base)
        steps0 = base.steps
        ok, detail = base.ok, base.detail
        if ok:
            ok, detail = session.prepare(shake=shake, sweep=sweep)
    else:
        session.reset()
        steps0 = 0
        ok = session.fill(rng=np.random.default_rng(seed))
        detail = "" if ok else "the drop diverged"
    snap = BinSnapshot(
        bin_seed=seed,
        shake=bool(shake),
        sweep=bool(sweep),
        state=session.physics.get_state(),
        ok=ok,
        detail=detail,
        steps=steps0 + session.runner.steps,
        sim_time=session.physics.time,
    )
    return _remember(key, snap)  # type: ignore[no-any-return]
