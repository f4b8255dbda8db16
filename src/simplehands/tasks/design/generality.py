"""Generality (issue 12, item 4): singulation and pose from the encoders, per part and hand.

The paper's subject is whether one simple hand serves many parts. For a bin of parts
and a hand design, :func:`measure_generality` builds a shake+sweep training table of
that design (a campaign's ``bin_attempt`` table, :mod:`simplehands.tasks.binpick.tables`),
fits the localizer with a campaign's settings on the **encoders and the actuator only**
(no wrist load, whatever the design's own sensing: the paper's sensing), and scores it on
a held-out table of fresh bins (another seed).

On the held-out grasps:

* ``capture``: grasps holding exactly one part;
* ``accept``: grasps the localizer accepts (one part, confident);
* ``class_right_of_accepted``: accepted grasps holding one part in the predicted pose
  class;
* ``right_of_accepted``: accepted grasps holding one part in the right class or within
  the class tolerances of the true pose (:func:`simplehands.localize.evaluate.evaluate`);
* ``singulation_accuracy``: grasps whose count (0, 1, 2+) the localizer gets right.

Each count comes with its Wilson 95 % interval. ``simplehands design generality`` runs it
from the command line.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

#: The issue's bins: three part shapes and a mixed bin.
BINS = ("prism345:8", "box:8", "capsule:8", "prism345:2,box:2,capsule:2,cylinder:2")
#: The paper's hand from the design study, and the five-finger bin design.
DESIGNS = ("paper-bin", "bin")
#: The held-out table's seed is the training seed plus this (other bins).
TEST_SEED_OFFSET = 1000


@dataclass(frozen=True, slots=True)
class GeneralitySpec:
    """One generality measurement: the parts, the hand and the table sizes.

    Parameters
    ----------
    objects : str
        The bin's parts, ``name:count,...`` (e.g. ``prism345:8``).
    design : str
        A hand design name or TOML file (:func:`~simplehands.hands.registry.resolve_hand`).
    train, test : int
        Grasps in the training and in the held-out table (each a fresh bin).
    seed : int
        Seed of the training table; the held-out table uses ``seed + 1000``.
    """

    objects: str = BINS[0]
    design: str = DESIGNS[0]
    train: int = 60
    test: int = 40
    seed: int = 1

    def __post_init__(self) -> None:
        from simplehands.errors import ParameterError
        from simplehands.hands.registry import resolve_hand
        from simplehands.tasks.binpick import check_bin

        for name in ("train", "test"):
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                raise ParameterError(name, v, "an integer >= 1")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int) or self.seed < 0:
            raise ParameterError("seed", self.seed, "an integer >= 0")
        check_bin(self.objects)
        resolve_hand(self.design)


def _rate(k: int, n: int) -> dict[str, Any]:
    from simplehands.tasks.binpick.score import wilson_interval

    lo, hi = wilson_interval(k, n) if n else (0.0, 1.0)
    return {"k": k, "n": n, "rate": k / n if n else None, "wilson95": [lo, hi]}


def _settings() -> Any:
    """A campaign's localizer settings (``CampaignSpec``'s defaults), encoders only."""
    from dataclasses import replace

    from simplehands.tasks.binpick import CampaignSpec
    from simplehands.tasks.binpick.models import localizer_settings

    return replace(localizer_settings(CampaignSpec()), use_load=False)


def _tables(spec: GeneralitySpec, cache: str | Path | None, workers: int | None) -> list[Path]:
    """The training and the held-out table of ``spec`` (built into the cache if absent)."""
    from simplehands.hands.registry import resolve_hand
    from simplehands.tasks.binpick import check_bin
    from simplehands.tasks.binpick.spec import design_episode
    from simplehands.tasks.binpick.tables import ensure_table, table_spec

    design = resolve_hand(spec.design)
    episode = design_episode(design.episode_overrides())  # as a campaign runs it
    paths = []
    for samples, seed in ((spec.train, spec.seed), (spec.test, spec.seed + TEST_SEED_OFFSET)):
        tspec = table_spec(
            "shake+sweep",
            objects=spec.objects,
            samples=samples,
            seed=seed,
            hand=dict(design.hand.to_dict()),
            friction=float(check_bin(spec.objects).friction),
            episode=episode,
            chunk_size=10,
        )
        paths.append(ensure_table(tspec, cache, workers=workers, progress=False)[0])
    return paths


def measure_generality(
    spec: GeneralitySpec, *, cache: str | Path | None = None, workers: int | None = 1
) -> dict[str, Any]:
    """Train on one table of ``spec.design``'s grasps of ``spec.objects``, score on another.

    Parameters
    ----------
    spec : GeneralitySpec
        The parts, the hand and the table sizes.
    cache : path, optional
        Table cache (default: ``simplehands binpick``'s).
    workers : int, optional
        Worker processes for the table builds (0 or 1: in this process).

    Returns
    -------
    dict
        ``objects``, ``design``, ``pose_classes`` and the counts of the module
        docstring (``capture``, ``accept``, ``class_right_of_accepted``,
        ``right_of_accepted``: ``k``, ``n``, ``rate``, ``wilson95``), with
        ``singulation_accuracy``, ``confusion`` and ``pose_error_mm_p50``.
    """
    from simplehands.localize.evaluate import evaluate
    from simplehands.tables.storage import load
    from simplehands.tasks.binpick.tables import fit_localizer

    train, held_out = _tables(spec, cache, workers)
    model = fit_localizer(train, _settings())
    test, _ = load(held_out)
    m = evaluate(model, test, rng=np.random.default_rng(spec.seed))
    n = int(m["samples"])
    held = np.minimum(np.asarray(test.column("n_held").to_pylist()), 2)
    accepted = round((m["coverage"] or 0.0) * n)
    right = round((m["accept_precision"] or 0.0) * accepted)
    class_right = round((m["accept_precision_class"] or 0.0) * accepted)
    return {
        "objects": spec.objects,
        "design": spec.design,
        "pose_classes": model.n_classes,
        "capture": _rate(int(np.sum(held == 1)), n),
        "accept": _rate(accepted, n),
        "class_right_of_accepted": _rate(class_right, accepted),
        "right_of_accepted": _rate(right, accepted),
        "singulation_accuracy": m["singulation_accuracy"],
        "confusion": m["confusion"],
        "pose_error_mm_p50": m["pose_error_mm_p50"],
    }
