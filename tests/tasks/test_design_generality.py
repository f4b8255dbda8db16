"""Generality (issue 12, item 4): the paper's hand counts and localizes prisms.

The headline claim (README, docs/results/generality.md): from the encoders and the
actuator alone, ``paper-bin`` counts the parts it holds right in 97.5-100 % of
shake+sweep grasps of every bin, and on prisms it accepts some grasps, each in the
right pose class (9 of 9 with a 60-grasp table, 18 of 18 with 150; how many it accepts
varies with the training table: 0 to 12 of 30 across seeds). Bin outcomes are
chaotic and CPU-dependent, so the test asserts bounds on counts over 30 held-out
bins, each stated with the chance that a hand at the measured rates fails it.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from simplehands.cli.main import main
from simplehands.errors import ParameterError
from simplehands.tasks.design.generality import GeneralitySpec, measure_generality


@pytest.mark.parametrize(
    ("kw", "name"),
    [
        ({"train": 0}, "train"),
        ({"test": -3}, "test"),
        ({"seed": -1}, "seed"),
        ({"objects": "teapot:3"}, "object"),
        ({"design": "nope"}, "hand"),
    ],
)
def test_a_bad_spec_is_refused_naming_the_parameter(kw: dict[str, object], name: str) -> None:
    with pytest.raises(ParameterError, match=name):
        GeneralitySpec(**kw)  # type: ignore[arg-type]


@pytest.mark.parametrize(
    ("args", "names"),
    [
        (["--train", "0"], "train=0"),
        (["--objects", "cube:2"], "cube"),
        (["--workers", "-1"], "--workers"),
    ],
)
def test_the_command_refuses_bad_input_in_one_line(
    args: list[str], names: str, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as info:
        main(["design", "generality", *args, "--cache", str(tmp_path / "c")])
    assert info.value.code == 2
    err = capsys.readouterr().err
    assert len(err.strip().splitlines()) == 1 and names in err
    assert not (tmp_path / "c").exists()  # refused before any grasp


@pytest.mark.integration
def test_paper_bin_counts_prisms_and_accepts_only_right_poses(tmp_path: Path) -> None:
    spec = GeneralitySpec("prism345:8", "paper-bin", train=60, test=30, seed=1)
    r = measure_generality(spec, cache=tmp_path, workers=1)
    n = r["capture"]["n"]
    assert n == 30
    # Counted right in 97.5-100 % of 40 held-out grasps (60 % holding one prism): at a
    # true rate of 90 %, fewer than 24 of 30 has a chance of 2.6 %.
    assert r["singulation_accuracy"] * n >= 24
    # Some prisms are held alone (24 of 40 measured): at a true rate of 40 %, fewer than
    # 6 of 30 has a chance of 1.7 %.
    assert r["capture"]["k"] >= 6
    # Whether any grasp is accepted depends on how many pose classes the 60-grasp table
    # forms: 0, 3, 12 and 0 of 30 on seeds 2-5 (benchmarks/runs/generality_prism_seeds.json),
    # so acceptance is not asserted here. What is: an accepted grasp is in the right pose
    # class (27 of 27 and 15 of 15 measured): at a true 98 %, two or more wrong of ~12
    # has a chance under 2.5 %.
    accepted = r["accept"]["k"]
    assert r["right_of_accepted"]["k"] >= accepted - 1, r
