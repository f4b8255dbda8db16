"""Bin-picking strategies: what to do before each blind grasp, and where to grasp.

Sec. 1.1 of the paper tried "shaking the bin, and sweeping the bin with the fingers,
preparatory to the grasping operation"; both helped and together brought the
success rate "close to 50%". The four paper strategies are those combinations, each
grasping blindly:

``plain``
    No preparation; grasp at a uniformly random spot the open hand fits.
``shake``
    Shake the bin, then grasp at a random spot.
``sweep``
    Sweep the parts into a heap against the -x wall, grasp over the heap (Fig. 3).
``shake+sweep``
    Both, in that order.

Beyond the paper, ``adaptive`` lets the outcomes of the earlier attempts on this bin —
as the *localizer* read them from the encoders, never the simulator's truth — choose
where to grasp ("a variety of motion and perceptual strategies", Sec. 1.1). It always
shakes and sweeps (the paper's best preparation, and in a 750-attempt campaign of the
bin design the best after every kind of attempt: 31-33 % success after an empty
grasp, a rejected single part or a first attempt, where a plain grasp in place after
a rejected single part succeeded in 21 % and a plain first grasp in 21-23 %), and
grasps over the heap at the spot farthest from the recent grasps there that came up
empty (the encoders read "nothing held"), on the idea that a blind grasp that found
nothing says the heap is thin there. Measured since, that idea rarely holds: most
empty grasps are a part caught and then lost during the lift (docs/derivations/
capture.md), and with the 4800-grasp table ``adaptive`` (58.5 %) did not beat
shake+sweep (62.9 %) (README, "Bin picking", "Measured").

``regrasp``, also beyond the paper, acts on that finding ("aborting early from the
encoder trace", issue 6). It shakes, sweeps and grasps over the heap like
shake+sweep, but before the withdraw it reads the encoders where the close settled:
if a :class:`~simplehands.localize.capture.CapturePredictor` learned from the
training table gives that reading less than ``REGRASP_THRESHOLD`` probability of
ending with one part held, the hand gives the grasp up (opens on the pile, rises)
and grasps again at another random spot along the heap, at most ``MAX_REGRASPS``
times; then it lifts and the localizer classifies as for every strategy. An attempt
is still one withdraw and one decision; its given-up closes are counted (``closes``,
``success_per_close``) and their time is in ``sim_seconds_per_success``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from enum import StrEnum
from typing import Any, Literal

import numpy as np
from numpy.typing import NDArray

from simplehands.errors import ParameterError


class StrategyName(StrEnum):
    """The strategies' names: the paper's four, then ours."""

    PLAIN = "plain"
    SHAKE = "shake"
    SWEEP = "sweep"
    SHAKE_SWEEP = "shake+sweep"
    ADAPTIVE = "adaptive"
    REGRASP = "regrasp"


#: ``regrasp``: give a grasp up before the withdraw when the capture predictor's
#: P(one part held) is below this, at most ``MAX_REGRASPS`` times per attempt.
#: (tuned, exploratory, 200 fresh bins of 6-10 cylinders, seeds 2000-2199, with a
#: predictor fitted on 400 other bins: threshold 0.5 with at most 2 regrasps held one
#: part in 70.5 % of attempts, 0.6 with at most 3 in 74.0 %, against 56.0 % for
#: shake+sweep on the same bins; docs/derivations/capture.md)
REGRASP_THRESHOLD = 0.6
MAX_REGRASPS = 3

#: Candidate spots along the heap the adaptive strategy chooses from, and how many
#: recent attempts it remembers.
HEAP_CANDIDATES = 9
MEMORY = 8

#: The training tables a campaign's localizer can learn from: one shared table whose
#: grasps mix the paper's four preparations, or the strategy's own.
TABLE_KINDS = ("mixed", "strategy")


@dataclass(frozen=True, slots=True)
class Observation:
    """What the hand knew after an attempt (no simulator truth).

    Attributes
    ----------
    xy : (2,) float, m
        Where it grasped.
    count : int
        The localizer's count: 0, 1 or 2 (two or more); -1 if the attempt diverged.
    accepted : bool
    swept : bool
        The attempt followed a sweep (its spot is on the heap).
    """

    xy: tuple[float, float]
    count: int
    accepted: bool
    swept: bool = False


@dataclass(frozen=True, slots=True)
class Plan:
    """The next attempt: preparation, where to grasp (world xy, m), and how many
    times the grasp may be given up and made again before the withdraw."""

    shake: bool
    sweep: bool
    xy: tuple[float, float]
    regrasps: int = 0  # at most this many grasps given up before the withdraw


#: Where a strategy grasps: a random spot the open hand fits, a random spot along the
#: heap a sweep leaves, or the heap spot farthest from the recent empty grasps.
Spot = Literal["random", "heap", "adaptive"]


@dataclass(frozen=True, slots=True)
class Strategy:
    """A bin-picking strategy: its preparation, where it grasps, and its table.

    Attributes
    ----------
    name : StrategyName
    shake, sweep : bool
        The preparation before every grasp.
    spot : {"random", "heap", "adaptive"}
        Where it grasps (see :data:`Spot`).
    regrasps : int
        Grasps it may give up before the withdraw (``regrasp``: the capture predictor
        decides, :func:`regrasp_rule`).
    paper : bool
        One of the paper's four (Sec. 1.1).
    """

    name: StrategyName
    shake: bool
    sweep: bool
    spot: Spot
    regrasps: int = 0
    paper: bool = False

    @property
    def preparation(self) -> str:
        """Its training grasps' ``preparation`` (a table's column)."""
        return preparation_name(self.shake, self.sweep)

    def plan(
        self,
        history: list[Observation],
        limit: float,
        *,
        rng: np.random.Generator,
        heap_x: float,
    ) -> Plan:
        """The next attempt given the earlier observations on this bin (only
        ``adaptive`` reads them); ``limit`` (m): the hand fits in ``[-limit, limit]^2``."""
        if self.spot == "random":
            return Plan(self.shake, self.sweep, _random_spot(limit, rng))
        if self.spot == "heap":
            return Plan(self.shake, self.sweep, heap_spot(limit, heap_x, rng), self.regrasps)
        return _adaptive(history, limit, heap_x, rng)

    def table_plan(self, limit: float, *, rng: np.random.Generator, heap_x: float) -> Plan:
        """One training grasp made as the strategy makes its grasps: the same
        preparation, one close never given up (the outcome of every close is what the
        capture predictor learns); adaptive's spots lie along the heap."""
        if self.spot == "random":
            return Plan(self.shake, self.sweep, _random_spot(limit, rng))
        return Plan(self.shake, self.sweep, heap_spot(limit, heap_x, rng))


_S = StrategyName
#: Every strategy by name, the paper's four first.
REGISTRY: dict[StrategyName, Strategy] = {
    s.name: s
    for s in (
        Strategy(_S.PLAIN, False, False, "random", paper=True),
        Strategy(_S.SHAKE, True, False, "random", paper=True),
        Strategy(_S.SWEEP, False, True, "heap", paper=True),
        Strategy(_S.SHAKE_SWEEP, True, True, "heap", paper=True),
        Strategy(_S.ADAPTIVE, True, True, "adaptive"),
        Strategy(_S.REGRASP, True, True, "heap", regrasps=MAX_REGRASPS),
    )
}

#: The paper's strategies, then ours (plain strings, as specs and records hold them).
PAPER_STRATEGIES: tuple[str, ...] = tuple(str(n) for n, s in REGISTRY.items() if s.paper)
STRATEGIES: tuple[str, ...] = tuple(str(n) for n in REGISTRY)


def preparation_name(shake: bool, sweep: bool) -> str:
    """``none``, ``shake``, ``sweep`` or ``shake+sweep`` (a table's ``preparation``)."""
    return "+".join(n for n, on in (("shake", shake), ("sweep", sweep)) if on) or "none"


def check_strategy(name: str) -> str:
    """Return ``name`` if it is a strategy, else raise naming the valid ones."""
    if name not in STRATEGIES:
        raise ParameterError("--strategy", name, f"one of {', '.join(STRATEGIES)}")
    return str(name)


def get_strategy(name: str) -> Strategy:
    """The registered :class:`Strategy` of ``name`` (validated)."""
    return REGISTRY[StrategyName(check_strategy(name))]


def parse_compare(text: str) -> tuple[str, ...]:
    """``"plain,shake"`` or ``"all"`` -> strategy names, validated, order kept."""
    if text.strip() == "all":
        return STRATEGIES
    names = tuple(s.strip() for s in text.split(",") if s.strip())
    if not names:
        raise ParameterError("--compare", text, f"'all' or a list of {', '.join(STRATEGIES)}")
    for n in names:
        if n not in STRATEGIES:
            raise ParameterError("--compare", n, f"'all' or a list of {', '.join(STRATEGIES)}")
    if len(set(names)) != len(names):
        raise ParameterError("--compare", text, "each strategy at most once")
    return names


def _random_spot(limit: float, rng: np.random.Generator) -> tuple[float, float]:
    x, y = rng.uniform(-limit, limit, size=2)
    return (float(x), float(y))


def heap_spot(limit: float, heap_x: float, rng: np.random.Generator) -> tuple[float, float]:
    """A blind spot over the heap a sweep leaves (also where ``regrasp`` tries again)."""
    # The sweep leaves the hand over the heap at x = heap_x (sim.prep.sweep_bin); the
    # heap runs along the wall, so only y is blind.
    return (heap_x, float(rng.uniform(-limit, limit)))


def regrasp_rule(
    capture: Any,
    limit: float,
    heap_x: float,
    rng: np.random.Generator,
    threshold: float = REGRASP_THRESHOLD,
) -> Callable[[NDArray[np.float64]], tuple[float, float] | None]:
    """``regrasp``'s decision after each close, for ``BinSession.attempt(regrasp=...)``.

    Parameters
    ----------
    capture : CapturePredictor
        Anything with ``p_one(encoders) -> (1,) P(one part held)``.
    limit, heap_x : float, m
        Where the hand fits, and the heap's x (:func:`heap_spot`).
    rng : numpy.random.Generator
        The next spot is blind.
    threshold : float
        Lift (return None) when P(one part held) is at least this; otherwise return
        another random spot along the heap.
    """

    def rule(encoders: NDArray[np.float64]) -> tuple[float, float] | None:
        if capture.p_one(encoders)[0] >= threshold:
            return None
        return heap_spot(limit, heap_x, rng)

    return rule


def plan_attempt(
    strategy: str,
    history: list[Observation],
    limit: float,
    *,
    rng: np.random.Generator,
    heap_x: float | None = None,
) -> Plan:
    """The next attempt of ``strategy`` given the earlier observations on this bin.

    Parameters
    ----------
    strategy : str
        One of :data:`STRATEGIES`.
    history : list of Observation
        Earlier attempts on this bin, oldest first (only ``adaptive`` reads it).
    limit : float, m
        The hand fits anywhere in ``[-limit, limit]^2`` (bin centre at the origin).
    rng : numpy.random.Generator
        Blind spots are random.
    heap_x : float, m, optional
        Where the hand is left over the heap after a sweep (default ``-limit``).
    """
    hx = -limit if heap_x is None else heap_x
    return get_strategy(strategy).plan(history, limit, rng=rng, heap_x=hx)


def _farthest(
    cands: NDArray[np.float64], empty: NDArray[np.float64], rng: np.random.Generator
) -> NDArray[np.float64]:
    """A candidate (row) farthest from every empty spot; random among ties."""
    if empty.size == 0:
        return np.asarray(cands[rng.integers(len(cands))])
    gap = np.min(np.linalg.norm(cands[:, None, :] - empty[None, :, :], axis=2), axis=1)
    best = np.flatnonzero(gap >= gap.max() - 1e-12)
    return np.asarray(cands[rng.choice(best)])


def _adaptive(
    history: list[Observation], limit: float, heap_x: float, rng: np.random.Generator
) -> Plan:
    ys = np.linspace(-limit, limit, HEAP_CANDIDATES)
    heap = np.stack([np.full_like(ys, heap_x), ys], axis=1)
    empty = np.array([o.xy for o in history[-MEMORY:] if o.count == 0 and o.swept]).reshape(-1, 2)
    x, y = _farthest(heap, empty, rng)
    return Plan(True, True, (float(x), float(y)))


def table_plan(
    strategy: str, limit: float, *, rng: np.random.Generator, heap_x: float | None = None
) -> Plan:
    """The preparation and spot of one training grasp for ``strategy``'s localizer.

    The localizer must learn from grasps made as the strategy makes them (the same
    preparation). ``"mixed"`` draws one of the paper's four preparations with equal
    weight, so that one table serves every strategy (the encoders depend on how a part
    is held, not on how the bin was prepared).
    """
    hx = -limit if heap_x is None else heap_x
    if strategy == "mixed":
        kind = PAPER_STRATEGIES[int(rng.integers(len(PAPER_STRATEGIES)))]
        return get_strategy(kind).plan([], limit, rng=rng, heap_x=hx)
    return get_strategy(strategy).table_plan(limit, rng=rng, heap_x=hx)
