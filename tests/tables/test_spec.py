"""Table specs: enums parsed once, one declarative validator, digests unchanged."""

from __future__ import annotations

import dataclasses
import json
from typing import Any

import pytest

from simplehands.errors import ParameterError
from simplehands.tables.enums import Generator, Preparation, Sampler, Scene
from simplehands.tables.spec import SamplerSpec, TableSpec

BIN = TableSpec(
    objects="cylinder:10",
    scene="bin",
    generator="bin_attempt",
    samples=40,
    seed=3,
    chunk_size=20,
    preparations=("shake", "shake+sweep"),
    grasps_per_bin=4,
    friction=0.3,
    episode={"reach_depth": 0.03},
)
BARRETT = TableSpec(
    objects="box",
    scene="table",
    generator="barrett-kinematic",
    sampler=SamplerSpec(kind="uniform", position_radius=0.0, yaw=False),
    hand={"n_fingers": 3},
)


# Digests printed by the spec code of commit 2a11679, before the enums and the
# validator: the dict form (and so every stored table's identity) must not move.
@pytest.mark.parametrize(
    ("spec", "digest"),
    [(TableSpec(), "f3e42a071e7a45f1"), (BIN, "8b4bd3d1b0ed37c7"), (BARRETT, "93671ee514ed767a")],
)
def test_digests_are_those_of_the_string_specs(spec: TableSpec, digest: str) -> None:
    assert spec.digest == digest
    assert TableSpec.from_dict(json.loads(json.dumps(spec.to_dict()))) == spec


def test_names_are_enums_inside_and_plain_strings_outside() -> None:
    assert BIN.scene is Scene.BIN and BIN.generator is Generator.BIN_ATTEMPT
    assert BIN.preparations == (Preparation.SHAKE, Preparation.SHAKE_SWEEP)
    assert BARRETT.sampler.kind is Sampler.UNIFORM and BIN.scene == "bin"
    d = BIN.to_dict()
    assert type(d["scene"]) is str and type(d["generator"]) is str
    assert all(type(p) is str for p in d["preparations"])
    assert type(d["sampler"]["kind"]) is str


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"scene": "floor"}, "scene='floor' is invalid: expected one of table, palm, bin"),
        ({"samples": 0}, "samples=0 is invalid: expected an integer in [1, 100000000]"),
        ({"samples": True}, "samples=True is invalid: expected an integer in [1, 100000000]"),
        ({"samples": 10**8 + 1}, "expected an integer in [1, 100000000]"),
        ({"seed": -1}, "seed=-1 is invalid: expected an integer >= 0"),
        ({"chunk_size": 10**6}, "expected an integer in [1, 100000]"),
        ({"friction": 10.0}, "friction=10.0 is invalid: expected a number in [0, 10)"),
        ({"friction": float("nan")}, "expected a number in [0, 10)"),
    ],
)
def test_one_validator_names_the_field_value_and_what_is_allowed(
    change: dict[str, Any], message: str
) -> None:
    with pytest.raises(ParameterError) as err:
        TableSpec(**change)
    assert message in str(err.value)


def test_sampler_fields_are_named_with_their_prefix() -> None:
    with pytest.raises(ParameterError, match=r"sampler\.kind='grid'"):
        SamplerSpec(kind="grid")
    with pytest.raises(ParameterError, match=r"sampler\.position_radius=-0\.1.*length >= 0"):
        SamplerSpec(position_radius=-0.1)


def test_hand_and_episode_views_are_the_generators_and_leave_the_dicts_alone() -> None:
    from simplehands.hands.barrett import BarrettHandSpec
    from simplehands.hands.simple_hand import SimpleHandSpec
    from simplehands.sim.episode import EpisodeSpec
    from simplehands.tables.generators.barrett_dynamic import barrett_of
    from simplehands.tables.generators.common import hand_of
    from simplehands.tables.generators.dynamic import episode_of

    plain = TableSpec(hand={"friction": 0.8}, episode={"reach_depth": 0.01})
    before = (plain.to_dict(), plain.digest, BIN.digest, BARRETT.digest)
    hand = plain.hand_spec()
    assert isinstance(hand, SimpleHandSpec) and hand == hand_of(plain)
    assert hand.friction == 0.8 and hand is plain.hand_spec()  # resolved once
    assert plain.episode_spec() == episode_of(plain) == EpisodeSpec(reach_depth=0.01)
    assert TableSpec().hand_spec() == SimpleHandSpec()
    assert TableSpec().episode_spec() == EpisodeSpec()
    # bin_attempt runs the bin episode: its 20 mm sweep offset under the spec's depth.
    episode = BIN.episode_spec()
    assert episode is not None and episode.reach_depth == 0.03
    assert episode.sweep_grasp_offset == 0.02 != EpisodeSpec().sweep_grasp_offset
    arm = TableSpec(
        objects="box", scene="table", generator="barrett-dynamic", hand={"friction": 0.9}
    )
    barrett = arm.hand_spec()
    assert isinstance(barrett, BarrettHandSpec) and barrett == barrett_of(arm)
    assert barrett.friction == 0.9 and arm.episode_spec() is None
    assert (plain.to_dict(), plain.digest, BIN.digest, BARRETT.digest) == before


def test_an_unknown_episode_key_is_named() -> None:
    with pytest.raises(ParameterError, match=r"episode=.*EpisodeSpec fields"):
        TableSpec(episode={"reach_dept": 0.01}).episode_spec()


def test_the_objects_are_parsed_once_into_frozen_specs() -> None:
    from simplehands.geometry.catalog import parse_object_counts

    spec = TableSpec(
        objects="cylinder:3,prism345:2", object_overrides={"density": 900.0}, scene="palm"
    )
    before = (spec.to_dict(), spec.digest)
    parsed = spec.objects_spec()
    assert parsed == parse_object_counts("cylinder:3,prism345:2", density=900.0)
    assert [n for _, n in parsed] == [3, 2]
    assert all(obj.density == 900.0 for obj, _ in parsed)
    assert parsed is spec.objects_spec()  # resolved once
    with pytest.raises(dataclasses.FrozenInstanceError):
        parsed[0][0].density = 1.0  # type: ignore[misc]
    assert (spec.to_dict(), spec.digest) == before
