"""The bin report's pieces without a simulation: parameters, figures, the filmed trial."""

from __future__ import annotations

import dataclasses
import io

import numpy as np
import pytest

from simplehands.errors import ParameterError
from simplehands.tasks.binpick import REGISTRY, STRATEGIES, CampaignResult, CampaignSpec
from simplehands.tasks.binpick.figures import DPI, plot_fingers, png_base64, sensor_space_html
from simplehands.tasks.binpick.report import parameters
from simplehands.tasks.binpick.strategy import StrategyName, get_strategy
from simplehands.tasks.binpick.video import check_video_trial, choose_trial, first_detected_failure


def _rec(trial: int, attempt: int, outcome: str, n_held: int) -> dict[str, object]:
    return {"trial": trial, "attempt": attempt, "outcome": outcome, "n_held": n_held,
            "accept": outcome.endswith("accept")}  # fmt: skip


def test_every_strategy_is_registered_under_its_name() -> None:
    assert list(REGISTRY) == list(StrategyName) and tuple(map(str, StrategyName)) == STRATEGIES
    assert STRATEGIES[:4] == ("plain", "shake", "sweep", "shake+sweep")
    assert all(get_strategy(n).name == n for n in STRATEGIES)
    with pytest.raises(ParameterError, match="--strategy"):
        get_strategy("wiggle")


def test_the_report_lists_every_parameter_of_the_run() -> None:
    spec = CampaignSpec(objects="cylinder:3", trials=2)
    res = CampaignResult(spec=spec, records=(), summary={}, table={})
    got = parameters(res)
    fields = [f.name for f in dataclasses.fields(CampaignSpec) if f.name not in ("hand", "design")]
    assert [k for k in got if k.startswith("campaign.")] == [f"campaign.{f}" for f in fields]
    assert {f"hand.{k}" for k in spec.hand} <= set(got)
    assert {f"design.{k}" for k in spec.design if k != "hand"} <= set(got)
    assert got["hand.n_fingers"] == 5 and got["campaign.trials"] == 2


def test_every_finger_is_plotted_at_report_resolution() -> None:
    from PIL import Image

    rng = np.random.default_rng(0)
    enc = rng.uniform(0.3, 1.5, size=(12, 5))
    out = np.array(["true_accept", "correct_reject", "false_reject"] * 4)
    fig = plot_fingers(enc, out)
    axes = [ax for ax in fig.axes if ax.get_visible()]
    assert [ax.get_xlabel() for ax in axes] == [f"finger {i} encoder (rad)" for i in range(5)]
    assert all(ax.get_ylabel() == "attempts (count)" for ax in axes)
    import base64

    png = Image.open(io.BytesIO(base64.b64decode(png_base64(fig))))
    assert png.info["dpi"] == pytest.approx((DPI, DPI), abs=0.5) and DPI >= 200


def test_the_sensor_space_plot_is_interactive_and_offline() -> None:
    enc = np.linspace(0.2, 1.4, 15).reshape(5, 3)
    out = np.array(["true_accept", "correct_reject", "correct_reject", "false_accept", "x"])
    html = sensor_space_html(enc, out, [f"t{i}" for i in range(5)], title="t", div_id="d0",
                             include_plotlyjs=True)  # fmt: skip
    assert 'id="d0"' in html and "splom" in html and "finger 2 (rad)" in html
    assert "cdn.plot.ly" not in html.split("<script", 2)[1][:200]  # the library is inline
    alone = sensor_space_html(enc, out, ["a"] * 5, title="t", div_id="d1", include_plotlyjs=False)
    assert len(alone) < len(html) // 10


def test_the_filmed_trial_is_the_first_detected_failure_and_its_retry() -> None:
    recs = [
        _rec(0, 1, "true_accept", 1),
        _rec(1, 1, "false_reject", 1),  # rejected one part: not a detected failure
        _rec(1, 2, "diverged", 0),
        _rec(1, 3, "correct_reject", 2),  # rejected two parts: detected
        _rec(1, 4, "true_accept", 1),
        _rec(2, 1, "correct_reject", 0),
    ]
    assert first_detected_failure(recs) == (1, 3)
    spec = CampaignSpec(objects="cylinder:3", trials=3, attempts=4)
    res = CampaignResult(spec=spec, records=tuple(recs), summary={}, table={})
    assert choose_trial(res, None)[:2] == (1, (3, 4))
    assert choose_trial(res, 0)[:2] == (0, (1,))
    none = CampaignResult(spec=spec, records=tuple(recs[:2]), summary={}, table={})
    assert choose_trial(none, None)[:2] == (0, (1,))


@pytest.mark.parametrize("trial", [-1, 3, True])
def test_a_video_trial_outside_the_campaign_is_refused(trial: int) -> None:
    with pytest.raises(ParameterError, match="--video-trial"):
        check_video_trial(trial, 3)
    assert check_video_trial(2, 3) == 2 and check_video_trial(None, 3) is None
