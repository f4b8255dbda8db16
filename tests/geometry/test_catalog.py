"""Object names and the object:count grammar."""

from __future__ import annotations

import json

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from simplehands.errors import ParameterError
from simplehands.geometry import (
    Cylinder,
    Prism,
    Sphere,
    make_object,
    object_from_dict,
    parse_object_counts,
)


def test_overrides_apply() -> None:
    s = make_object("sphere", radius=0.02)
    assert isinstance(s, Sphere) and s.radius == 0.02
    c = make_object("CYLINDER", length=0.1, density=800.0)
    assert isinstance(c, Cylinder) and c.length == 0.1 and c.density == 800.0
    p = make_object("prism345", scale=0.02)
    assert isinstance(p, Prism) and p.height == pytest.approx(0.02)
    assert p.name == "prism345"


def test_custom_prism() -> None:
    p = make_object("prism:0,0;0.03,0;0.03,0.02;0,0.02", height=0.005)
    assert isinstance(p, Prism)
    assert p.name == "prism"
    assert p.volume == pytest.approx(0.03 * 0.02 * 0.005)


@pytest.mark.parametrize(
    ("name", "param"),
    [
        ("teapot", "object"),
        ("sphere:0.1", "object"),
        ("prism", "object"),
        ("prism:0,0;1,1", "object"),
        ("prism:0,0;1,0;a,b", "object"),
        ("prism:0,0;2,0;1,0.2;1,2", "object"),  # not convex
    ],
)
def test_bad_names(name: str, param: str) -> None:
    with pytest.raises(ParameterError) as info:
        make_object(name)
    assert info.value.name == param


def test_unknown_name_lists_valid_names() -> None:
    with pytest.raises(ParameterError, match="sphere, cylinder, box, capsule, prism345"):
        make_object("teapot")


def test_bad_override() -> None:
    with pytest.raises(ParameterError) as info:
        make_object("sphere", length=0.1)
    assert info.value.name == "length"
    with pytest.raises(ParameterError) as info:
        make_object("sphere", radius=-0.1)
    assert info.value.name == "radius"


def test_counts_grammar() -> None:
    got = parse_object_counts("cylinder:10, prism345:8,prism:0,0;0.03,0;0,0.04:2,sphere")
    assert [(o.name, n) for o, n in got] == [
        ("cylinder", 10),
        ("prism345", 8),
        ("prism345", 2),  # the 3-4-5 triangle typed by hand is recognised
        ("sphere", 1),
    ]


def test_counts_overrides_apply_where_accepted() -> None:
    got = parse_object_counts("sphere:2,box", radius=0.01)
    assert isinstance(got[0][0], Sphere) and got[0][0].radius == 0.01
    assert got[1][0].name == "box"


@pytest.mark.parametrize("text", ["", "sphere:0", "cylinder:-1", "cylinder:x", "sphere,,box"])
def test_bad_counts(text: str) -> None:
    with pytest.raises(ParameterError):
        parse_object_counts(text)


@settings(max_examples=50, deadline=None)
@given(
    st.lists(
        st.tuples(
            st.sampled_from(
                ["sphere", "cylinder", "box", "capsule", "prism345", "prism:0,0;0.02,0;0.01,0.02"]
            ),
            st.one_of(st.none(), st.integers(1, 500)),
        ),
        min_size=1,
        max_size=6,
    )
)
def test_counts_grammar_round_trip(items: list[tuple[str, int | None]]) -> None:
    text = ",".join(name if n is None else f"{name}:{n}" for name, n in items)
    got = parse_object_counts(text)
    assert [n for _, n in got] == [1 if n is None else n for _, n in items]
    assert [o.name for o, _ in got] == [name.partition(":")[0] for name, _ in items]


def test_to_dict_is_json() -> None:
    for name in ["sphere", "cylinder", "box", "capsule", "prism345"]:
        obj = make_object(name)
        assert object_from_dict(json.loads(json.dumps(obj.to_dict()))) == obj
