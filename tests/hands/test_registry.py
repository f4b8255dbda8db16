"""The hand registry: names, TOML files, bad input (issue 12, item 2)."""

from __future__ import annotations

from pathlib import Path

import pytest

from simplehands.errors import ParameterError, SimpleHandsError
from simplehands.hands import SimpleHandSpec, bin_hand
from simplehands.hands.registry import (
    HandDesign,
    hand_names,
    register_hand,
    resolve_hand,
)


def test_names_resolve_to_their_designs() -> None:
    assert {"simple", "bin", "paper-bin"} <= set(hand_names())
    assert resolve_hand("simple").hand == SimpleHandSpec()
    b = resolve_hand("bin")
    assert b.hand == bin_hand() and b.sensing == "load" and b.use_load
    # bin's episode is sim.bin_episode()'s, so `sim bin --hand bin` runs a campaign's grasp
    from simplehands.sim import bin_episode

    ep = bin_episode()
    assert b.episode_overrides() == {
        "reach_depth": ep.reach_depth,
        "sweep_grasp_offset": ep.sweep_grasp_offset,
    }
    p = resolve_hand("paper-bin")
    # The constraints on the paper's hand: three fingers, friction <= 0.3,
    # encoders only.
    assert p.hand.n_fingers == 3 and p.hand.friction <= 0.3 and p.sensing == "encoders"
    assert resolve_hand(None) == b


def test_toml_round_trip(tmp_path: Path) -> None:
    d = resolve_hand("paper-bin").with_hand(friction=0.15)
    f = tmp_path / "mine.toml"
    f.write_text(d.to_toml())
    back = resolve_hand(str(f))
    assert back.hand == d.hand and back.sensing == d.sensing
    assert back.reach_depth == d.reach_depth and back.source == str(f)
    assert HandDesign.from_dict(back.to_dict()) == back


def test_plain_hand_toml_is_a_simple_design(tmp_path: Path) -> None:
    f = tmp_path / "h.toml"
    f.write_text(SimpleHandSpec(n_fingers=4).to_toml())
    d = resolve_hand(f)
    assert d.name == "h" and d.hand.n_fingers == 4
    assert d.sensing == "encoders" and d.reach_depth is None


@pytest.mark.parametrize("bad", ["nope", "bin2", ""])
def test_unknown_name_is_one_parameter_error(bad: str) -> None:
    with pytest.raises(ParameterError, match="--hand") as exc:
        resolve_hand(bad)
    assert "paper-bin" in str(exc.value) and "\n" not in str(exc.value)


def test_bad_files(tmp_path: Path) -> None:
    with pytest.raises(SimpleHandsError, match="cannot read"):
        resolve_hand(str(tmp_path / "missing.toml"))
    f = tmp_path / "bad.toml"
    f.write_text("[hand\n")
    with pytest.raises(SimpleHandsError, match="invalid TOML"):
        resolve_hand(f)
    f.write_text('[design]\nsensing = "eyes"\n[hand]\nn_fingers = 3\n')
    with pytest.raises(ParameterError, match="sensing"):
        resolve_hand(f)
    f.write_text("[hand]\nfingers = 3\n")
    with pytest.raises(ParameterError, match="fingers"):
        resolve_hand(f)


def test_register_another_name() -> None:
    with pytest.raises(SimpleHandsError, match="already"):
        register_hand("bin", lambda: resolve_hand("bin"))
