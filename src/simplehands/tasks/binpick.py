"""The bin-picking campaign of Sec. 1.1 and Figs. 2-3: reach, grasp, withdraw, classify, retry.

For a hand and a part set, :func:`run_campaign` builds (or reuses from the cache) the
strategy's bin grasp table, fits the localizer on it, and runs trials. A trial
repeats attempts — the strategy's preparation, a blind grasp, withdraw, classify from
the encoders — until the localizer accepts (one part, a recognized pose, confident)
or the attempt budget is spent. An accepted part leaves the bin and the next trial
starts on the bin as it is; a rejected grasp drops its parts back in.

Trials run in *bins*: bin ``b`` is dropped from ``SeedSequence(seed, spawn_key=(B, b))``
and serves ``picks_per_bin`` trials (by default half its parts; then a new bin is
dropped, as a half-empty tote is swapped for a full one), so the same
seed gives the same bins for every strategy (:func:`run_comparison` relies on it) and
the same results however many worker processes share the bins.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np

from simplehands._sigint import ignore_sigint, workers_ignore_sigint
from simplehands.errors import ParameterError
from simplehands.tables.progress import Progress
from simplehands.tasks.binpick_journal import Journal, critical
from simplehands.tasks.binpick_score import decision_outcome, summarize
from simplehands.tasks.binpick_strategy import (
    TABLE_KINDS,
    Observation,
    check_strategy,
    plan_attempt,
    regrasp_rule,
)
from simplehands.tasks.binpick_tables import ensure_table, fit_localizer, table_spec

#: First spawn-key entry of campaign bins, so that they never coincide with a grasp
#: table's samples (keyed by ``(i,)``) of the same root seed.
BIN_KEY = 0x62696E
#: Fraction of the bin's volume (below the wall top) that parts may fill: about the
#: random loose packing of convex parts, so that a drop stays inside the walls.
PACKING = 0.5


@dataclass(frozen=True, slots=True)
class CampaignSpec:
    """Everything that determines a campaign's results.

    Parameters
    ----------
    objects : str
        Part set, e.g. ``"cylinder:10"`` or ``"cylinder:6,prism345:3"``.
    strategy : str
        One of :data:`~simplehands.tasks.binpick_strategy.STRATEGIES`.
    trials : int
        Parts to try to pick.
    attempts : int
        Attempt budget per trial.
    seed : int
        Root seed of the bins and of every blind choice.
    table_samples : int
        Grasps in the strategy's training table.
    table_seed : int
        Root seed of the training table (independent of ``seed`` so that a cached
        table serves every campaign seed; never the same bins as the campaign's).
    threshold : float
        The localizer's acceptance threshold on its calibrated confidence.
    class_position_tol, class_angle_tol : float
        Pose-class tolerances of the localizer (m, rad). Looser than the localizer's
        defaults (3 mm, 10 deg): a cylinder held across the fingers slides along its
        axis, so its held poses spread over ~25 mm (a non-isolated family, Sec. 2.3),
        and the 3 mm clusters hold too few grasps to form classes.
    min_class_size : int
        Smallest pose class, in single-part table grasps.
    n_neighbors : int
        Neighbours that vote in the localizer. Fewer than its default 15: a table of a
        few hundred bin grasps holds only some 50 single-part grasps spread over
        several classes, so 15 neighbours always mix classes (measured on 100-grasp
        tables: 0 of 61 single-part grasps accepted with 15 or 7, 8 with 5, none of
        the non-single grasps).
    friction : float, optional
        Sliding friction of the parts and the bin (``None``: ``sim.BIN_FRICTION``).
    hand : str or dict
        The hand: a registered design name (``"bin"``, ``"paper-bin"``, ``"simple"``)
        or a hand TOML path (``hands.registry.resolve_hand``), or a hand spec as a
        dict (``SimpleHandSpec.to_dict()``, run with the ``bin`` design's episode and
        sensing); empty = ``"bin"``. After validation it is the resolved spec's dict.
        Every attempt runs ``sim.bin_episode()`` with the design's episode settings.
    design : dict
        The resolved design (``HandDesign.to_dict()``: name, sensing, reach depth,
        sweep offset, the hand): filled from ``hand``; given, it is read back.
    picks_per_bin : int, optional
        Trials a bin serves before a fresh one is dropped (a tote swapped for a full
        one). ``None``: half its parts, rounded up, so the bin never falls below half
        full; ``0``: every part, until the bin is empty (the last trials then grasp
        blindly for one or two parts in a 20 cm tote, far harder than a full bin).
    table_kind : str
        ``"mixed"``: one training table shared by every strategy, its grasps after the
        paper's four preparations drawn evenly (a ``--compare`` builds it once);
        ``"strategy"``: a table of the strategy's own attempts.
    use_load : bool, optional
        ``None``: as the design's sensing says (``"load"`` or ``"encoders"``). Let
        the localizer read the wrist's vertical load too (a wrist force sensor:
        the weight held), which tells a stacked pair from one part where the encoders
        cannot (``LocalizerSettings.use_load``); ``False``: encoders and actuator only.
    """

    objects: str = "cylinder:10"
    strategy: str = "shake+sweep"
    trials: int = 50
    attempts: int = 5
    seed: int = 1
    table_samples: int = 300
    table_seed: int = 0
    threshold: float = 0.9
    class_position_tol: float = 0.01
    class_angle_tol: float = math.radians(30.0)
    min_class_size: int = 3
    n_neighbors: int = 5
    friction: float | None = None
    hand: str | dict[str, Any] = field(default_factory=dict)
    picks_per_bin: int | None = None
    table_kind: str = "mixed"
    use_load: bool | None = None
    design: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        check_strategy(self.strategy)
        for name, low in (("trials", 1), ("attempts", 1), ("seed", 0), ("table_samples", 10)):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < low:
                raise ParameterError(f"--{name.replace('_', '-')}", v, f"an integer >= {low}")
        if isinstance(self.table_seed, bool) or not isinstance(self.table_seed, int):
            raise ParameterError("--table-seed", self.table_seed, "an integer >= 0")
        if not (isinstance(self.threshold, int | float) and 0.0 <= self.threshold <= 1.0):
            raise ParameterError("--threshold", self.threshold, "a number in [0, 1]")
        for name in ("class_position_tol", "class_angle_tol"):
            v = getattr(self, name)
            if not (isinstance(v, int | float) and math.isfinite(v) and v > 0):
                raise ParameterError(name, v, "a finite number > 0")
        for name in ("min_class_size", "n_neighbors"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                raise ParameterError(name, v, "an integer >= 1")
        if self.table_kind not in TABLE_KINDS:
            raise ParameterError("--table-kind", self.table_kind, " or ".join(TABLE_KINDS))
        scene = check_bin(self.objects, self.friction)
        ppb = self.picks_per_bin
        if ppb is not None:
            n_parts = sum(n for _, n in scene.objects)
            if isinstance(ppb, bool) or not isinstance(ppb, int) or not 0 <= ppb <= n_parts:
                raise ParameterError(
                    "--picks-per-bin", ppb, f"an integer from 0 (until empty) to {n_parts}"
                )
        d = _resolve_design(self.hand, self.design)
        object.__setattr__(self, "hand", d.hand.to_dict())
        object.__setattr__(self, "design", d.to_dict())
        if self.use_load is None:
            object.__setattr__(self, "use_load", d.use_load)
        elif not isinstance(self.use_load, bool):
            raise ParameterError("use_load", self.use_load, "true, false or None (the design's)")

    @property
    def bin_trials(self) -> int:
        """Trials one bin serves (see ``picks_per_bin``)."""
        n_parts = sum(n for _, n in check_bin(self.objects, self.friction).objects)
        if self.picks_per_bin is None:
            return -(-n_parts // 2)
        return self.picks_per_bin or n_parts

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


def _resolve_design(hand: Any, design: dict[str, Any]) -> Any:
    """The :class:`~simplehands.hands.registry.HandDesign` of a campaign's fields."""
    from simplehands.hands.registry import HandDesign, resolve_hand
    from simplehands.hands.simple_hand import SimpleHandSpec

    if isinstance(hand, str | Path | HandDesign):
        return resolve_hand(hand)
    if not isinstance(hand, dict):
        raise ParameterError("hand", hand, "a design name, a .toml path or a hand dict")
    if design:
        d = HandDesign.from_dict(design)  # read back (e.g. dataclasses.replace)
    else:
        d = resolve_hand("bin")
        if hand:
            # A bare spec dict: the bin design's episode and sensing with this hand.
            d = replace(d, name="custom", description="a hand spec dict", source="dict")
    return replace(d, hand=SimpleHandSpec.from_dict(hand)) if hand else d


def campaign_episode(spec: CampaignSpec) -> dict[str, Any]:
    """The design's ``bin_episode`` overrides that differ from ``bin_episode()``'s
    (so that the ``bin`` design's tables keep their digests)."""
    from simplehands.sim.episode import bin_episode

    base = bin_episode()
    return {
        k: v
        for k, v in (
            ("reach_depth", spec.design["reach_depth"]),
            ("sweep_grasp_offset", spec.design["sweep_grasp_offset"]),
        )
        if getattr(base, k) != v
    }


def check_bin(objects: str, friction: float | None = None) -> Any:
    """Validate a part set for the bin; returns the ``SceneSpec``.

    Raises a :class:`ParameterError` for an unknown object, more parts than the bin
    holds (their volume beyond :data:`PACKING` of the bin's, or a part wider than the
    bin), or a friction out of range.
    """
    from simplehands.geometry.catalog import parse_object_counts
    from simplehands.sim.scene import BIN_FRICTION, SceneSpec

    parts = parse_object_counts(objects)
    scene = SceneSpec(
        kind="bin", objects=parts, friction=BIN_FRICTION if friction is None else friction
    )
    w, h = scene.bin_half_width, scene.bin_wall_height
    capacity = PACKING * (2 * w) ** 2 * h
    volume = sum(float(o.volume) * n for o, n in parts)
    widest = max(2.0 * float(o.bounding_radius) for o, _ in parts)
    if volume > capacity or widest > 2 * w:
        raise ParameterError(
            "--objects",
            objects,
            f"parts that fit the bin: {volume * 1e6:.0f} cm^3 of parts in a bin that holds "
            f"{capacity * 1e6:.0f} cm^3 ({PACKING:g} of {2 * w * 100:g} x {2 * w * 100:g} x "
            f"{h * 100:g} cm)",
        )
    return scene


def bin_rngs(seed: int, b: int) -> tuple[np.random.Generator, np.random.Generator]:
    """The two generators of bin ``b``: drops, and attempts (blind spots, encoder noise)."""
    drop, act = np.random.SeedSequence(seed, spawn_key=(BIN_KEY, b)).spawn(2)
    return np.random.default_rng(drop), np.random.default_rng(act)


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
class _Bin:
    """State of one bin run (module-level so that worker processes can run it)."""

    spec: CampaignSpec
    table_path: str
    index: int
    first_trial: int
    n_trials: int


_MODELS: dict[str, Any] = {}
_CAPTURE: dict[str, Any] = {}


def _capture(path: str) -> Any:
    """The capture predictor of a table (``regrasp``), once per process."""
    if path not in _CAPTURE:
        from simplehands.localize.capture import CapturePredictor
        from simplehands.tables.storage import load

        # regrasp's attempts are shaken and swept: learn from such grasps only.
        _CAPTURE[path] = CapturePredictor.from_table(load(Path(path))[0], preparation="shake+sweep")
    return _CAPTURE[path]


def _model(path: str, spec: CampaignSpec) -> Any:
    """The fitted localizer of a table, once per process and settings."""
    from simplehands.localize import LocalizerSettings

    settings = LocalizerSettings(
        threshold=spec.threshold,
        position_tol=spec.class_position_tol,
        angle_tol=spec.class_angle_tol,
        min_class_size=spec.min_class_size,
        n_neighbors=spec.n_neighbors,
        use_load=spec.use_load,
    )
    key = f"{path}|{settings!r}"
    if key not in _MODELS:
        _MODELS[key] = fit_localizer(Path(path), settings)
    return _MODELS[key]


def run_bin(
    job: _Bin,
    *,
    on_record: Callable[[dict[str, Any]], None] | None = None,
    recorder: Any = None,
) -> list[dict[str, Any]]:
    """Run one bin's trials; one record (a JSON-ready dict) per attempt.

    A record holds where and how the attempt was made (``bin``, ``trial``,
    ``attempt``, ``xy``, ``shake``, ``sweep``, ``status``), what the hand read
    (``encoders``, ``actuator``, ``wrist_load``), what the localizer said (``count``,
    ``pose_class``, ``confidence``, ``ambiguous``, ``accept``) and the truth it was
    scored on (``n_in_bin``, ``n_held``, ``true_class``, ``held_pose`` in the hand
    frame when one part is held, ``outcome``, the pose error of an accepted part).
    """
    from simplehands.geometry.poses import pose_error
    from simplehands.localize.localizer import assign_classes
    from simplehands.localize.poses import within_tolerance
    from simplehands.sim.episode import bin_episode
    from simplehands.sim.session import BinSession

    spec = job.spec
    model = _model(job.table_path, spec)
    hand = campaign_hand(spec)
    episode = bin_episode(**campaign_episode(spec))
    full = check_bin(spec.objects, spec.friction)
    drop_rng, act_rng = bin_rngs(spec.seed, job.index)
    session = BinSession(hand, full, episode=episode, recorder=recorder)
    session.fill(rng=drop_rng)
    state = bin_state(session)
    records: list[dict[str, Any]] = []
    # What the hand saw on this bin (the adaptive strategy remembers empty spots).
    history: list[Observation] = []
    for t in range(job.n_trials):
        for k in range(1, spec.attempts + 1):
            if session.broken or session.remaining == 0:
                # A diverged bin, or an emptied one: drop what is left (or a full bin).
                scene = _remaining_scene(session.scene, session.removed)
                session = BinSession(hand, scene, episode=episode)
                session.fill(rng=drop_rng)
                state = bin_state(session)
                history = []
            n_in_bin = session.remaining
            plan = plan_attempt(
                spec.strategy, history, session.reach_limit, rng=act_rng, heap_x=session.heap_x
            )
            regrasp = (
                regrasp_rule(_capture(job.table_path), session.reach_limit, session.heap_x, act_rng)
                if plan.regrasps
                else None
            )
            att = session.attempt(
                plan.xy,
                shake=plan.shake,
                sweep=plan.sweep,
                rng=act_rng,
                regrasp=regrasp,
                max_regrasps=plan.regrasps,
            )
            rec: dict[str, Any] = {
                "strategy": spec.strategy,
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
            if att.status == "diverged":
                rec |= {
                    "outcome": "diverged",
                    "accept": False,
                    "count": -1,
                    "sim_time": att.sim_time,
                }
                history.append(Observation(att.xy, -1, False, plan.sweep))
                records.append(rec)
                if on_record:
                    on_record(rec)
                continue
            if model.settings.use_load:
                x = att.features_with_load()
            else:
                x = att.features if model.n_features == att.features.size else att.encoders
            pred = model.localize(x[None, :])
            p = pred.row(0)
            true_class = -1
            held_pose = None
            if att.n_held == 1:
                held_pose = att.object_poses[int(np.argmax(att.held))]
                true_class = int(assign_classes(model, held_pose[None, :])[0])
            err = None
            pose_ok = False
            if p["accept"] and held_pose is not None and np.all(np.isfinite(pred.pose[0])):
                d, a = pose_error(pred.pose[0], held_pose, model.symmetry)
                err = (float(d), float(a))
                s = model.settings
                pose_ok = bool(
                    within_tolerance(
                        pred.pose[:1], held_pose, model.symmetry, s.position_tol, s.angle_tol
                    )[0]
                )
            outcome = decision_outcome(
                p["accept"], att.n_held, true_class, p["pose_class"], pose_ok
            )
            rec |= {
                "count": p["count"],
                "pose_class": p["pose_class"],
                "true_class": true_class,
                "confidence": p["confidence"],
                "ambiguous": p["ambiguous"],
                "accept": p["accept"],
                "outcome": outcome,
            }
            if held_pose is not None:
                # The truth, kept so that a campaign can be re-scored offline.
                rec["held_pose"] = [float(v) for v in held_pose]
            if err is not None:
                rec |= {"pose_error_mm": 1e3 * err[0], "pose_error_deg": math.degrees(err[1])}
            back = session.take(att) if p["accept"] else session.put_back()
            rec["sim_time"] = att.sim_time + back
            history.append(Observation(att.xy, p["count"], p["accept"], plan.sweep))
            records.append(rec)
            if on_record:
                on_record(rec)
            if p["accept"]:
                break
        if t == 0:
            session.runner.recorder = None  # a video shows the first trial only
    return records


def bin_state(session: Any) -> str:
    """Digest (12 hex chars) of the parts' poses after a drop: equal digests, equal bins."""
    import hashlib

    poses = np.round(session.physics.object_positions(), 9)
    return hashlib.sha256(poses.tobytes()).hexdigest()[:12]


def _run_bin_job(job: _Bin) -> list[dict[str, Any]]:
    return run_bin(job)


def bin_jobs(spec: CampaignSpec, table_path: Path) -> list[_Bin]:
    """The campaign's bins: ``spec.bin_trials`` trials each (the last one fewer)."""
    per_bin = spec.bin_trials
    n_bins = -(-spec.trials // per_bin)
    return [
        _Bin(spec, str(table_path), b, b * per_bin, min(per_bin, spec.trials - b * per_bin))
        for b in range(n_bins)
    ]


@dataclass(frozen=True, slots=True)
class CampaignResult:
    """A campaign's spec, attempt records and summary numbers."""

    spec: CampaignSpec
    records: tuple[dict[str, Any], ...]
    summary: dict[str, Any]
    table: dict[str, Any]
    interrupted: bool = False
    wall_seconds: float = 0.0

    def to_dict(self) -> dict[str, Any]:
        return {
            "spec": self.spec.to_dict(),
            **self.summary,
            "table": self.table,
            "interrupted": self.interrupted,
            "wall_seconds": self.wall_seconds,
        }


def prepare_table(
    spec: CampaignSpec,
    cache: str | Path | None,
    *,
    workers: int | None = None,
    progress: bool | None = None,
) -> tuple[Path, dict[str, Any]]:
    """Build or reuse the strategy's table; returns its folder and a description."""
    tspec = table_spec(
        spec.strategy if spec.table_kind == "strategy" else "mixed",
        objects=spec.objects,
        samples=spec.table_samples,
        seed=spec.table_seed,
        hand=_hand_dict(spec),
        friction=_friction(spec),
        episode=campaign_episode(spec),
    )
    path, built = ensure_table(tspec, cache, workers=workers, progress=progress)
    model = _model(str(path), spec)
    return path, {
        "path": str(path),
        "digest": tspec.digest,
        "samples": tspec.samples,
        "built_now": built,
        "pose_classes": model.n_classes,
    }


def campaign_hand(spec: CampaignSpec) -> Any:
    """The campaign's hand spec (the resolved design's)."""
    from simplehands.hands.simple_hand import SimpleHandSpec

    assert isinstance(spec.hand, dict)  # resolved by CampaignSpec.__post_init__
    return SimpleHandSpec.from_dict(spec.hand)


def _hand_dict(spec: CampaignSpec) -> dict[str, Any]:
    # The full hand dict, so that a change of the hand's defaults changes the table.
    return dict(campaign_hand(spec).to_dict())


def _friction(spec: CampaignSpec) -> float:
    return float(check_bin(spec.objects, spec.friction).friction)


def run_campaign(
    spec: CampaignSpec,
    *,
    cache: str | Path | None = None,
    workers: int | None = None,
    progress: bool | None = None,
    on_record: Callable[[dict[str, Any]], None] | None = None,
    journal: Journal | None = None,
) -> CampaignResult:
    """Run ``spec``'s campaign (building its table first if it is not cached).

    Parameters
    ----------
    workers : int, optional
        Worker processes for the table build and the bins (0 or 1: this process).
    on_record : callable, optional
        Called with every attempt record as it is made (serial runs only).
    journal : Journal, optional
        Append every record to it as it is made (serial runs; a whole bin's as the bin
        returns with workers); the bins it already holds done are not rerun.

    Returns
    -------
    CampaignResult
        With ``interrupted=True`` and the trials so far if Ctrl-C stopped it; every
        finished record appears once.
    """
    t0 = time.perf_counter()
    path, table = prepare_table(spec, cache, workers=workers or 0, progress=progress)
    jobs = bin_jobs(spec, path)
    done = journal.done if journal is not None else {}
    records: list[dict[str, Any]] = []
    interrupted = False
    bar = Progress(spec.trials, f"{spec.strategy} trials", enabled=progress)
    todo = []
    for job in jobs:
        kept = done.get((spec.strategy, job.index))
        if kept is None:
            todo.append(job)
        else:
            records.extend(kept)
            bar.update(job.n_trials)

    def keep(rec: dict[str, Any]) -> None:
        with critical():  # in memory and in the journal, or in neither
            records.append(rec)
            if journal is not None:
                journal.record(rec)
        if rec["accept"] or rec["attempt"] == spec.attempts:
            bar.update(1)
        if on_record is not None:
            on_record(rec)

    try:
        if workers is None or workers <= 1 or len(todo) <= 1:
            # Records reach ``records`` as they are made, so Ctrl-C keeps them all.
            sink = keep
            for job in todo:
                if journal is not None:
                    journal.start(spec.strategy, job.index)
                run_bin(job, on_record=sink)
                if journal is not None:
                    journal.finish(spec.strategy, job.index)
        else:
            _run_parallel(todo, workers, bar, records, journal)
    except KeyboardInterrupt:
        interrupted = True  # SIGINT, or SIGTERM under ``stop_on_signals``
    finally:
        bar.close()
    records.sort(key=lambda r: (r["trial"], r["attempt"]))
    trials = len({r["trial"] for r in records}) if interrupted else spec.trials
    return CampaignResult(
        spec=spec,
        records=tuple(records),
        summary=summarize(records, trials),
        table=table,
        interrupted=interrupted,
        wall_seconds=time.perf_counter() - t0,
    )


def _run_parallel(
    jobs: list[_Bin],
    workers: int,
    bar: Any,
    records: list[dict[str, Any]],
    journal: Journal | None,
) -> None:
    """Run the bins on worker processes; each bin's records reach ``records`` once.

    A bin's records are appended (and journaled) as its worker returns them, so an
    interrupt keeps exactly the bins that finished; the workers still running are
    terminated rather than waited for, so a second Ctrl-C is never needed.
    """
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor, as_completed

    ctx = multiprocessing.get_context("spawn")  # MuJoCo and threads do not fork well
    # No more workers than bins: each one only adds start-up.
    n = max(min(workers, len(jobs)), 1)
    pool = ProcessPoolExecutor(max_workers=n, mp_context=ctx, initializer=ignore_sigint)
    clean = False
    try:
        with workers_ignore_sigint():  # the workers start on the first submits
            futures = {pool.submit(_run_bin_job, job): job for job in jobs}
        for f in as_completed(futures):
            job = futures[f]
            recs = f.result()
            with critical():  # in memory and in the journal, or in neither
                records.extend(recs)
                if journal is not None:
                    journal.start(job.spec.strategy, job.index)
                    for rec in recs:
                        journal.record(rec)
                    journal.finish(job.spec.strategy, job.index)
            bar.update(job.n_trials)
        clean = True
    finally:
        if clean:
            pool.shutdown(wait=True)
        else:
            # The running bins' records are lost anyway: stop them now, not at their end.
            procs = list((getattr(pool, "_processes", None) or {}).values())
            pool.shutdown(wait=False, cancel_futures=True)
            for proc in procs:
                proc.terminate()


def run_comparison(
    spec: CampaignSpec,
    strategies: tuple[str, ...],
    *,
    cache: str | Path | None = None,
    workers: int | None = None,
    progress: bool | None = None,
    journal: Journal | None = None,
) -> dict[str, CampaignResult]:
    """Run ``spec`` once per strategy on the same bins (same seeds), side by side."""
    out: dict[str, CampaignResult] = {}
    for s in strategies:
        res = run_campaign(
            replace(spec, strategy=s),
            cache=cache,
            workers=workers,
            progress=progress,
            journal=journal,
        )
        out[s] = res
        if res.interrupted:
            break
    return out
