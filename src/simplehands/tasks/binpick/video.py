"""The video of one trial of a campaign, re-simulated with the campaign's seeds.

By default the trial of the first *detected failure*: a grasp the decider rejected
that held no part or two and more (the encoders told it apart), filmed with its
retry. Re-simulating a bin gives the same records as the campaign (its seeds are
fixed), so the video shows the attempts the report counts; :class:`TrialVideo`
says whether the re-simulated records matched the saved ones.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from simplehands.errors import ParameterError
from simplehands.tasks.binpick.campaign import CampaignResult
from simplehands.tasks.binpick.jobs import bin_jobs
from simplehands.tasks.binpick.loop import run_bin

#: Frames per simulated second of the trial video (a trial lasts 5-30 s).
VIDEO_FPS = 15.0


@dataclass(frozen=True, slots=True)
class TrialVideo:
    """A rendered trial.

    Attributes
    ----------
    path : Path
        The MP4 file.
    trial : int
        The campaign's trial (0-based, as the records' ``trial``).
    attempts : tuple of int
        The attempts filmed (1-based).
    why : str
        Why this trial (the first detected failure, or asked for).
    matches : bool
        The re-simulated records of the trial equal the campaign's.
    """

    path: Path
    trial: int
    attempts: tuple[int, ...]
    why: str
    matches: bool


def first_detected_failure(records: Sequence[Mapping[str, Any]]) -> tuple[int, int] | None:
    """``(trial, attempt)`` of the first rejected grasp that held 0 or 2+ parts."""
    for r in sorted(records, key=lambda r: (r["trial"], r["attempt"])):
        if r["outcome"] != "diverged" and not r["accept"] and r["n_held"] != 1:
            return int(r["trial"]), int(r["attempt"])
    return None


def check_video_trial(trial: int | None, trials: int) -> int | None:
    """``trial`` if the campaign has it (``None``: the default), else raise."""
    if trial is not None and (isinstance(trial, bool) or not 0 <= trial < trials):
        raise ParameterError("--video-trial", trial, f"a trial from 0 to {trials - 1}")
    return trial


def choose_trial(res: CampaignResult, trial: int | None) -> tuple[int, tuple[int, ...], str]:
    """The trial to film, its attempts, and why (see the module docstring)."""
    attempts = sorted(int(r["attempt"]) for r in res.records if r["trial"] == trial)
    if trial is not None:
        return trial, tuple(attempts) or (1,), f"trial {trial}, as asked (--video-trial)"
    fail = first_detected_failure(res.records)
    if fail is None:
        return 0, (1,), "the first trial (no rejected grasp held 0 or 2+ parts)"
    t, k = fail
    kept = tuple(a for a in sorted(int(r["attempt"]) for r in res.records if r["trial"] == t)
                 if a in (k, k + 1))  # fmt: skip
    return t, kept, f"the first detected failure (trial {t}, attempt {k}) and its retry"


def record_video(
    res: CampaignResult,
    table_path: str,
    path: Path,
    *,
    trial: int | None = None,
    fps: float = VIDEO_FPS,
) -> TrialVideo:
    """Re-simulate one trial of the campaign (same seeds) into an MP4 at ``path``.

    Raises ``SimpleHandsError`` when the video cannot be encoded (no imageio-ffmpeg).
    """
    from simplehands.sim.render import FrameRecorder

    t_film, ks, why = choose_trial(res, trial)
    job = next(j for j in bin_jobs(res.spec, Path(table_path))
               if j.first_trial <= t_film < j.first_trial + j.n_trials)  # fmt: skip
    # Run the bin up to the filmed trial: the earlier trials make the bin it found.
    job = replace(job, n_trials=t_film - job.first_trial + 1)
    offset = t_film - job.first_trial
    rec = FrameRecorder(width=320, height=240, fps=fps)
    try:
        again = run_bin(job, recorder=rec, film=lambda t, k: t == offset and k in ks)
        made = rec.write_video(path)
    finally:
        rec.close()
    saved = [r for r in res.records if r["trial"] == t_film]
    redone = [r.to_dict() for r in again if r.trial == t_film]
    return TrialVideo(Path(made), t_film, ks, why, _same(saved, redone))


def _same(a: Sequence[Mapping[str, Any]], b: Sequence[Mapping[str, Any]]) -> bool:
    import json

    return json.dumps(list(a), default=str) == json.dumps(list(b), default=str)
