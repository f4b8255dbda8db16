"""The bin-picking task of Sec. 1.1 and Figs. 2-3, as a package.

``spec`` (:class:`CampaignSpec`), ``strategy`` (the :class:`Strategy` registry),
``tables`` (the training tables), ``jobs`` (bins, fitted models, the worker pool),
``loop`` (:func:`run_bin`: plan -> attempt -> decide -> take or put back -> record),
``decide`` (the decider: the hand's readings only), ``score`` (pure: the truth),
``record`` (:class:`AttemptRecord`), ``campaign`` (:func:`run_campaign`,
:func:`run_comparison`), ``journal`` and ``report``.
"""

from simplehands.tasks.binpick.campaign import (
    CampaignResult,
    prepare_table,
    run_campaign,
    run_comparison,
)
from simplehands.tasks.binpick.decide import Decider, Decision
from simplehands.tasks.binpick.jobs import bin_jobs
from simplehands.tasks.binpick.loop import BIN_KEY, bin_rngs, bin_state, run_bin
from simplehands.tasks.binpick.models import BinJob, Models, localizer_settings
from simplehands.tasks.binpick.record import AttemptRecord
from simplehands.tasks.binpick.spec import (
    PACKING,
    CampaignSpec,
    campaign_episode,
    campaign_hand,
    check_bin,
)
from simplehands.tasks.binpick.strategy import (
    REGISTRY,
    STRATEGIES,
    Strategy,
    StrategyName,
    get_strategy,
)

__all__ = [
    "BIN_KEY",
    "PACKING",
    "REGISTRY",
    "STRATEGIES",
    "AttemptRecord",
    "BinJob",
    "CampaignResult",
    "CampaignSpec",
    "Decider",
    "Decision",
    "Models",
    "Strategy",
    "StrategyName",
    "bin_jobs",
    "bin_rngs",
    "bin_state",
    "campaign_episode",
    "campaign_hand",
    "check_bin",
    "get_strategy",
    "localizer_settings",
    "prepare_table",
    "run_bin",
    "run_campaign",
    "run_comparison",
]
