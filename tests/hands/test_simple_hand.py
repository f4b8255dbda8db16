"""The hand spec: validation, round trips, and the kinematics of its MJCF."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from simplehands.errors import ParameterError, SimpleHandsError
from simplehands.geometry import make_object
from simplehands.hands import COUPLINGS, SimpleHandSpec
from simplehands.sim.physics import compile_model
from simplehands.sim.scene import SceneSpec, scene_mjcf

#: Forward kinematics in float64 reproduces the closed form to round-off.
KINEMATICS_TOL = 1e-12


def test_defaults_are_the_papers_hand() -> None:
    hand = SimpleHandSpec()
    assert hand.n_fingers == 3
    assert hand.coupling == "four-spring"
    assert hand.friction == 0.0
    assert hand.close_limit == pytest.approx(math.pi / 2)
    # Fig. 8: the finger springs ten times stiffer than the motor spring.
    assert hand.finger_stiffness == pytest.approx(10 * hand.motor_stiffness)
    assert hand.finger_azimuths == pytest.approx((0.0, 2 * math.pi / 3, 4 * math.pi / 3))


@pytest.mark.parametrize(
    ("field", "value"),
    [
        ("palm_radius", -0.05),
        ("finger_radius", 0.0),
        ("finger_radius", 0.03),
        ("n_fingers", 1),
        ("coupling", "five-spring"),
        ("friction", -0.1),
        ("finger_stiffness", float("nan")),
        ("open_angle", -3.0),
    ],
)
def test_bad_parameters_name_themselves(field: str, value: object) -> None:
    with pytest.raises(ParameterError, match=field):
        SimpleHandSpec(**{field: value})  # type: ignore[arg-type]


def test_dict_and_toml_round_trip() -> None:
    hand = SimpleHandSpec(coupling="stall", friction=0.2, n_fingers=4)
    assert SimpleHandSpec.from_dict(hand.to_dict()) == hand
    assert SimpleHandSpec.from_toml(hand.to_toml()) == hand
    with pytest.raises(ParameterError, match="hand"):
        SimpleHandSpec.from_dict({"palm_radios": 0.05})
    with pytest.raises(SimpleHandsError, match="TOML"):
        SimpleHandSpec.from_toml("hand = [")


def test_toml_file(tmp_path) -> None:  # type: ignore[no-untyped-def]
    path = tmp_path / "hand.toml"
    path.write_text("[hand]\nfinger_length = 0.09\n", encoding="utf-8")
    assert SimpleHandSpec.from_toml(path).finger_length == 0.09
    with pytest.raises(SimpleHandsError, match="cannot read"):
        SimpleHandSpec.from_toml(tmp_path / "missing.toml")


@pytest.mark.parametrize("coupling", COUPLINGS)
def test_mjcf_is_radian_and_commented(coupling: str) -> None:
    hand = SimpleHandSpec(coupling=coupling)
    scene = SceneSpec(kind="palm", objects=((make_object("sphere"), 1),))
    xml = scene_mjcf(hand, scene).xml
    assert '<compiler angle="radian"' in xml
    assert xml.count("<!--") >= 6
    model = compile_model(xml)
    n_tendons = 0 if coupling == "three-spring" else hand.n_fingers
    assert model.ntendon == n_tendons
    lo, hi = model.joint("finger_0").range
    assert (lo, hi) == pytest.approx((hand.open_angle, hand.close_limit))


def test_finger_kinematics_match_the_closed_form() -> None:
    """A finger at angle theta has its tip at R - L sin(theta) toward the centre,
    L cos(theta) along the palm normal (docs/conventions.md), in the hand frame."""
    hand = SimpleHandSpec()
    scene = SceneSpec(kind="palm", objects=((make_object("sphere"), 1),))
    model = compile_model(scene_mjcf(hand, scene).xml)
    data = mujoco.MjData(model)
    rng = np.random.default_rng(2)
    theta = rng.uniform(hand.open_angle, hand.close_limit, size=hand.n_fingers)
    for i, th in enumerate(theta):
        data.joint(f"finger_{i}").qpos = th
    mujoco.mj_forward(model, data)
    palm = model.body("palm").id
    p_wh, r_wh = data.xpos[palm], data.xmat[palm].reshape(3, 3)
    for i, (th, phi) in enumerate(zip(theta, hand.finger_azimuths, strict=True)):
        g = model.geom(f"finger_{i}").id
        pivot_w = data.xpos[model.body(f"finger_{i}").id]
        tip_w = 2.0 * data.geom_xpos[g] - pivot_w  # the capsule's centre is mid-finger
        tip_h = r_wh.T @ (tip_w - p_wh)
        radial = hand.palm_radius - hand.finger_length * math.sin(th)
        expected = [
            radial * math.cos(phi),
            radial * math.sin(phi),
            hand.finger_length * math.cos(th),
        ]
        np.testing.assert_allclose(tip_h, expected, atol=KINEMATICS_TOL)


#: Hand digests (``tables.generators.common.hand_digest``) measured before ``Coupling``
#: became a StrEnum: the enum must leave every table's hand digest as it was.
DIGESTS_BEFORE_ENUM = {
    "default": "77b3308e8f32fac5",
    "bin_hand": "01a42c0c4b7fc721",
    "stall": "82c6d8e54eba4f30",
    "three-spring": "de0c7dc773bc254c",
}


def test_coupling_enum_keeps_plain_strings_and_digests() -> None:
    from simplehands.hands import Coupling, bin_hand
    from simplehands.tables.generators.common import hand_digest

    hands = {
        "default": SimpleHandSpec(),
        "bin_hand": bin_hand(),
        "stall": SimpleHandSpec(coupling="stall"),
        "three-spring": SimpleHandSpec(coupling=Coupling.THREE_SPRING),
    }
    assert {k: hand_digest(h) for k, h in hands.items()} == DIGESTS_BEFORE_ENUM
    for h in hands.values():
        assert isinstance(h.coupling, Coupling)
        assert type(h.to_dict()["coupling"]) is str
        assert SimpleHandSpec.from_dict(h.to_dict()) == h
    assert SimpleHandSpec(coupling="stall") == SimpleHandSpec(coupling=Coupling.STALL)
    assert COUPLINGS == tuple(Coupling) == ("four-spring", "stall", "three-spring")
    with pytest.raises(ParameterError, match="coupling"):
        SimpleHandSpec(coupling="five-spring")
