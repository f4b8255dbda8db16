"""What the ``sim`` commands share: the one object, the recording, the seed search.

Shared by ``sim grasp|export`` for the simple hand and for the Barrett hand
(:mod:`simplehands.cli.sim_barrett`), so neither command module imports the other.
"""

from __future__ import annotations

from typing import Any


def single_object(kw: dict[str, Any]) -> Any:
    """The catalog object ``--object`` with the size options given (SI units)."""
    from simplehands.geometry import make_object

    names = ("radius", "length", "density", "scale")
    overrides = {k: kw[k] for k in names if kw.get(k) is not None}
    return make_object(kw["object_name"], **overrides)


def save_recording(
    recorder: Any, kw: dict[str, Any], result: dict[str, Any], *, progress: bool | None = None
) -> None:
    """Write the frames (``--frames``) and video (``--video``) a grasp recorded into
    their destinations, add their names to ``result``, and close the recorder.

    ``progress``: a bar per frame on a terminal (``False`` with ``--json``; ``None``:
    on unless ``-q``; :class:`~simplehands.tables.progress.Progress`).
    """
    if recorder is None:
        return
    from simplehands.tables.progress import Progress

    enabled = progress
    try:
        if kw.get("frames_dir") is not None:
            with Progress(len(recorder.frames), "frames", enabled=enabled) as bar:
                paths = recorder.write_frames(kw["frames_dir"], on_frame=bar.update)
            result["frames"] = len(paths)
        if kw.get("video") is not None:
            with Progress(len(recorder.frames), "video frames", enabled=enabled) as bar:
                result["video"] = str(recorder.write_video(kw["video"], on_frame=bar.update))
    finally:
        recorder.close()


def find_seed(hand: Any, scene: Any, episode: Any, kw: dict[str, Any]) -> tuple[int, int]:
    """The first seed from ``--seed`` whose grasp holds ``--until-held`` parts, and how
    many seeds were tried: bin outcomes are chaotic and differ across CPUs, so a figure
    (Fig. 3's two-part capture) is found on the machine that renders it."""
    import numpy as np

    from simplehands.errors import SimpleHandsError
    from simplehands.sim import run_grasp

    want, limit = kw["until_held"], kw["max_seeds"]
    for k in range(limit):
        seed = kw["seed"] + k
        outcome = run_grasp(hand, scene, rng=np.random.default_rng(seed), episode=episode)
        if int(outcome.held.sum()) == want:
            return seed, k + 1
    last = kw["seed"] + limit - 1
    raise SimpleHandsError(
        f"--until-held {want}: no seed in {kw['seed']}..{last} held {want} parts "
        "(raise --max-seeds)"
    )
