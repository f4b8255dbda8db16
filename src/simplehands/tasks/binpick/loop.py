"""One bin's trials: plan -> attempt -> decide -> take or put back -> record.

The loop moves the hand and keeps the bin; the strategy plans
(:mod:`~simplehands.tasks.binpick.strategy`), the decider reads only the hand's
sensors (:mod:`~simplehands.tasks.binpick.decide`) and the score alone reads the
simulator's truth (:mod:`~simplehands.tasks.binpick.score`).
"""

from __future__ import annotations

import hashlib
import math
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from simplehands.tasks.binpick.decide import Decider, Decision
from simplehands.tasks.binpick.models import BinJob, Models
from simplehands.tasks.binpick.record import AttemptRecord
from simplehands.tasks.binpick.score import Outcome, Score, score_attempt
from simplehands.tasks.binpick.spec import campaign_episode, campaign_hand, check_bin
from simplehands.tasks.binpick.strategy import Observation, Plan, get_strategy, regrasp_rule

#: First spawn-key entry of campaign bins, so that they never coincide with a grasp
#: table's samples (keyed by ``(i,)``) of the same root seed.
BIN_KEY = 0x62696E


def bin_rngs(seed: int, b: int) -> tuple[np.random.Generator, np.random.Generator]:
    """The two generators of bin ``b``: drops, and attempts (blind spots, encoder noise)."""
    drop, act = np.random.SeedSequence(seed, spawn_key=(BIN_KEY, b)).spawn(2)
    return np.random.default_rng(drop), np.random.default_rng(act)


def bin_state(session: Any) -> str:
    """Digest (12 hex chars) of the parts' poses after a drop: equal digests, equal bins."""
    poses = np.round(session.physics.object_positions(), 9)
    return hashlib.sha256(poses.tobytes()).hexdigest()[:12]


def _remaining_scene(scene: Any, removed: list[int]) -> Any:
    """The bin scene of the parts not taken (all of them again if none is left)."""
    kinds = [i for i, (_, n) in enumerate(scene.objects) for _ in range(n)]
    left = [0] * len(scene.objects)
    for k, kind in enumerate(kinds):
        if k not in removed:
            left[kind] += 1
    if sum(left) == 0:
        return scene
    objects = tuple((o, n) for (o, _), n in zip(scene.objects, left, strict=True) if n)
    return replace(scene, objects=objects)


@dataclass
class Tote:
    """The bin being picked: its session, its generators, and what the hand saw of it."""

    job: BinJob
    hand: Any
    episode: Any
    drop_rng: np.random.Generator
    act_rng: np.random.Generator
    session: Any = None
    state: str = ""
    #: What the hand saw on this bin (the adaptive strategy remembers empty spots).
    history: list[Observation] = field(default_factory=list)

    @classmethod
    def open(cls, job: BinJob, recorder: Any = None) -> Tote:
        """Drop the job's bin (its first trial filmed by ``recorder``)."""
        from simplehands.sim.episode import bin_episode

        spec = job.spec
        tote = cls(job, campaign_hand(spec), bin_episode(**campaign_episode(spec)),
                   *bin_rngs(spec.seed, job.index))  # fmt: skip
        tote._drop(check_bin(spec.objects, spec.friction), recorder)
        return tote

    def _drop(self, scene: Any, recorder: Any = None) -> None:
        from simplehands.sim.session import BinSession

        self.session = BinSession(self.hand, scene, episode=self.episode, recorder=recorder)
        self.session.fill(rng=self.drop_rng)
        self.state = bin_state(self.session)
        self.history = []

    def refill_if_needed(self) -> None:
        """A diverged bin, or an emptied one: drop what is left (or a full bin)."""
        if self.session.broken or self.session.remaining == 0:
            self._drop(_remaining_scene(self.session.scene, self.session.removed))

    def plan(self) -> Plan:
        """The strategy's next attempt on this bin."""
        s = self.session
        heap_x = -s.reach_limit if s.heap_x is None else s.heap_x
        strategy = get_strategy(self.job.spec.strategy)
        return strategy.plan(self.history, s.reach_limit, rng=self.act_rng, heap_x=heap_x)

    def attempt(self, plan: Plan, models: Models) -> Any:
        """Prepare, grasp (``regrasp``: give up doubtful closes), withdraw."""
        s = self.session
        rule = None
        if plan.regrasps:
            rule = regrasp_rule(models.capture, s.reach_limit, s.heap_x, self.act_rng)
        return s.attempt(plan.xy, shake=plan.shake, sweep=plan.sweep, rng=self.act_rng,
                         regrasp=rule, max_regrasps=plan.regrasps)  # fmt: skip

    def take_or_put_back(self, att: Any, decision: Decision | None) -> float:
        """Take an accepted part out, or drop a rejected grasp back; the simulated
        seconds it took (none after a diverged attempt: the bin is dropped anew)."""
        if decision is None:
            return 0.0
        return float(self.session.take(att) if decision.accept else self.session.put_back())

    def observe(self, att: Any, decision: Decision | None, plan: Plan) -> None:
        """Remember what the hand saw (no truth): the localizer's count, or -1."""
        count = -1 if decision is None else decision.count
        accepted = decision is not None and decision.accept
        self.history.append(Observation(att.xy, count, accepted, plan.sweep))


def run_bin(
    job: BinJob,
    models: Models | None = None,
    *,
    on_record: Callable[[AttemptRecord], None] | None = None,
    recorder: Any = None,
    film: Callable[[int, int], bool] | None = None,
) -> list[AttemptRecord]:
    """Run one bin's trials; one :class:`AttemptRecord` per attempt, in order.

    ``models``: the table's fitted models (default: fitted now); ``on_record`` is
    called with each record as it is made; ``recorder`` films the attempts that
    ``film(t, k)`` selects (trial ``t`` of this job, 0-based; attempt ``k``, 1-based;
    default: the first trial, its drop included).
    """
    models = models if models is not None else Models.of(job.spec, job.table_path)
    wanted = film if film is not None else (lambda t, k: t == 0)
    decider = Decider(models.localizer)
    tote = Tote.open(job, recorder if wanted(0, 1) else None)
    records: list[AttemptRecord] = []
    for t in range(job.n_trials):
        for k in range(1, job.spec.attempts + 1):
            tote.refill_if_needed()
            if recorder is not None:
                tote.session.runner.recorder = recorder if wanted(t, k) else None
            n_in_bin = tote.session.remaining
            plan = tote.plan()
            att = tote.attempt(plan, models)
            decision = None if att.status == "diverged" else decider.decide(att)
            score = None if decision is None else _score(models, att, decision)
            back = tote.take_or_put_back(att, decision)
            rec = _record(job, t, k, n_in_bin, tote.state, plan, att, decision, score, back)
            tote.observe(att, decision, plan)
            records.append(rec)
            if on_record is not None:
                on_record(rec)
            if rec.accept:
                break
    return records


def _score(models: Models, att: Any, decision: Decision) -> Score:
    """The decision scored on the truth, before the part is taken or put back."""
    return score_attempt(models.localizer, att, decision.accept, decision.pose_class,
                         decision.pose)  # fmt: skip


def _record(
    job: BinJob,
    t: int,
    k: int,
    n_in_bin: int,
    state: str,
    plan: Plan,
    att: Any,
    decision: Decision | None,
    score: Score | None,
    back: float,
) -> AttemptRecord:
    """The record of attempt ``k`` of trial ``t``, scored on the truth."""
    act = {
        "strategy": job.spec.strategy,
        "bin": job.index,
        "trial": job.first_trial + t,
        "attempt": k,
        "xy": list(att.xy),
        "shake": plan.shake,
        "sweep": plan.sweep,
        "status": att.status,
        "detail": att.detail,
        "closes": att.closes,
        "bin_state": state,
        "n_in_bin": n_in_bin,
        "n_held": att.n_held,
        "encoders": att.encoders.tolist(),
        "actuator": att.actuator,
        "wrist_load": att.wrist_load,
    }
    if decision is None or score is None:
        return AttemptRecord(**act, accept=False, outcome=Outcome.DIVERGED, count=-1,
                             sim_time=att.sim_time)  # fmt: skip
    err = score.pose_error
    return AttemptRecord(
        **act,
        count=decision.count,
        pose_class=decision.pose_class,
        true_class=score.true_class,
        confidence=decision.confidence,
        ambiguous=decision.ambiguous,
        accept=decision.accept,
        outcome=score.outcome,
        held_pose=score.held_pose,
        pose_error_mm=None if err is None else 1e3 * err[0],
        pose_error_deg=None if err is None else math.degrees(err[1]),
        sim_time=att.sim_time + back,
    )
