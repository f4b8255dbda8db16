"""The hand design study of issue 12: which simple hand picks from the bin, and why.

``space`` (the parameters and their ranges), ``evaluate`` (a design's objectives on
common bins), ``study`` (optuna NSGA-II, resumable, parallel), ``results`` (trials
table, Pareto front, headline curve, report).
"""

from simplehands.tasks.design.evaluate import evaluate_design
from simplehands.tasks.design.results import headline, pareto_mask, write_report
from simplehands.tasks.design.space import design_of, suggest
from simplehands.tasks.design.study import OBJECTIVES, StudySpec, run_study

__all__ = [
    "OBJECTIVES",
    "StudySpec",
    "design_of",
    "evaluate_design",
    "headline",
    "pareto_mask",
    "run_study",
    "suggest",
    "write_report",
]
