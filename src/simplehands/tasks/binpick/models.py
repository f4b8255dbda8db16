"""A campaign's bin as a job, and the fitted models its decisions and regrasps use.

:class:`Models` are fitted on first use, once per run in this process and once per
worker process (:mod:`~simplehands.tasks.binpick.jobs` gives every worker its own),
never a cache at module level shared by whichever code happens to ask.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from simplehands.tasks.binpick.spec import CampaignSpec
from simplehands.tasks.binpick.tables import fit_localizer


@dataclass(frozen=True, slots=True)
class BinJob:
    """One bin of a campaign: ``n_trials`` trials from ``first_trial`` on bin ``index``."""

    spec: CampaignSpec
    table_path: str
    index: int
    first_trial: int
    n_trials: int


def localizer_settings(spec: CampaignSpec) -> Any:
    """The :class:`~simplehands.localize.LocalizerSettings` of a campaign."""
    from simplehands.localize import LocalizerSettings

    return LocalizerSettings(
        threshold=spec.threshold,
        position_tol=spec.class_position_tol,
        angle_tol=spec.class_angle_tol,
        min_class_size=spec.min_class_size,
        n_neighbors=spec.n_neighbors,
        use_load=bool(spec.use_load),  # resolved to a bool by CampaignSpec
    )


@dataclass
class Models:
    """The fitted models of one table and localizer settings, each fitted on first use.

    Parameters
    ----------
    table_path : str
        The training table's folder.
    settings : LocalizerSettings
    """

    table_path: str
    settings: Any
    _localizer: Any = field(default=None, repr=False)
    _capture: Any = field(default=None, repr=False)

    @classmethod
    def of(cls, spec: CampaignSpec, table_path: str | Path) -> Models:
        """The models of a campaign's table."""
        return cls(str(table_path), localizer_settings(spec))

    def serves(self, spec: CampaignSpec, table_path: str | Path) -> bool:
        """Whether these are the models of ``spec`` on ``table_path`` (a comparison's
        strategies share them when they share the table)."""
        return self.table_path == str(table_path) and self.settings == localizer_settings(spec)

    @property
    def localizer(self) -> Any:
        """The fitted :class:`~simplehands.localize.Localizer`."""
        if self._localizer is None:
            self._localizer = fit_localizer(Path(self.table_path), self.settings)
        return self._localizer

    @property
    def capture(self) -> Any:
        """``regrasp``'s :class:`~simplehands.localize.capture.CapturePredictor`."""
        if self._capture is None:
            from simplehands.localize.capture import CapturePredictor
            from simplehands.tables.storage import load

            # regrasp's attempts are shaken and swept: learn from such grasps only.
            table = load(Path(self.table_path))[0]
            self._capture = CapturePredictor.from_table(table, preparation="shake+sweep")
        return self._capture
