"""The Barrett BH8-280: its spec, its exported model, and its TorqueSwitch."""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

import mujoco
import numpy as np
import pytest
from click.testing import CliRunner

from simplehands.cli.main import cli
from simplehands.errors import ParameterError
from simplehands.geometry import Shape, make_object
from simplehands.hands.barrett import BarrettHandSpec
from simplehands.sim.barrett_episode import run_barrett_grasp
from simplehands.sim.barrett_scene import BarrettScene, barrett_scene_mjcf

#: The TorqueSwitch coupling holds the distal angle to ratio * proximal within this
#: (rad) while engaged: the equality is soft (solref), a contact load bends it a little.
COUPLING_TOL = 0.02
#: The spread equality is soft too: the two spread joints agree within this (rad) while
#: the fingers move.
SPREAD_TOL = 0.005


@dataclass(frozen=True)
class _Stand:
    """A 6 cm plate 8-10 cm up on a 1 cm pillar, 20 kg: a fixed obstacle."""

    name: str = "stand"
    mass: float = 20.0

    def shapes(self) -> tuple[Shape, ...]:
        return (
            Shape("box", (0.005, 0.005, 0.04), pos=(0.0, 0.0, 0.04)),
            Shape("box", (0.03, 0.03, 0.01), pos=(0.0, 0.0, 0.09)),
        )

    @property
    def com(self) -> np.ndarray:
        return np.array([0.0, 0.0, 0.02])

    @property
    def inertia(self) -> np.ndarray:
        return np.eye(3) * 0.1


def test_spec_round_trips_and_validates() -> None:
    spec = BarrettHandSpec(friction=0.3)
    assert BarrettHandSpec.from_dict(spec.to_dict()) == spec
    assert spec.to_dict()["model"] == "barrett"
    with pytest.raises(ParameterError, match="spread"):
        BarrettHandSpec(spread=4.0)
    with pytest.raises(ParameterError, match="breakaway_torque"):
        BarrettHandSpec(breakaway_torque=2.0, motor_torque=1.0)
    with pytest.raises(ParameterError, match="hand"):
        BarrettHandSpec.from_dict({"fingers": 3})


def test_export_writes_8_hinges_4_actuators_and_steps_1s_without_warnings(
    tmp_path: Path,
) -> None:
    out = tmp_path / "bh.xml"
    result = CliRunner().invoke(
        cli, ["sim", "export", "--hand", "barrett", "--object", "mug", "--out", str(out), "--json"]
    )
    assert result.exit_code == 0, result.output
    assert json.loads(result.output)["nu"] == 4
    m = mujoco.MjModel.from_xml_path(str(out))
    hinges = [
        m.joint(j).name for j in range(m.njnt) if m.jnt_type[j] == mujoco.mjtJoint.mjJNT_HINGE
    ]
    assert len(hinges) == 8
    assert m.nu == 4 and m.nsensor == 7
    # 8 hinges, one spread equality: 7 DOF of the hand (plus the palm's and the mug's
    # free joints).
    assert m.nv - 12 == 8
    d = mujoco.MjData(m)
    d.ctrl[m.actuator("spread").id] = 1.0
    for k in (1, 2, 3):
        d.ctrl[m.actuator(f"finger_{k}").id] = 0.5
    mujoco.mj_step(m, d, nstep=round(1.0 / m.opt.timestep))
    assert all(int(w.number) == 0 for w in d.warning), [int(w.number) for w in d.warning]
    # The spread equality keeps fingers 1 and 2 together.
    q = lambda n: float(d.qpos[m.jnt_qposadr[m.joint(n).id]])  # noqa: E731
    assert abs(q("spread_1") - q("spread_2")) < SPREAD_TOL


def test_free_fingers_keep_the_coupling_and_blocked_ones_break_away() -> None:
    hand = BarrettHandSpec()
    # A heavy table-like stand between the fingers (too heavy for them to push): a plate
    # at the height of the proximal links on a thin pillar. The proximal links hit the
    # plate, every clutch trips and the distal links close on under it, past the
    # coupled angle.
    out = run_barrett_grasp(hand, BarrettScene(_Stand()), (1.0, 0.0, 0.0, 0.0))
    assert out.status == "ok"
    enc = out.encoders
    prox, dist = enc[1::2], enc[2::2]
    blocked = [k for k in range(3) if f"prox_{k + 1}" in out.links_on_object]
    assert len(blocked) >= 2, out.links_on_object
    for k in blocked:
        assert out.broke_away[k], out.broke_away
        assert dist[k] > hand.coupling_ratio * prox[k] + 0.1, (prox, dist)
    # Without an object the clutches never trip and the coupling holds.
    far = BarrettScene(make_object("sphere", radius=0.01))
    sc = barrett_scene_mjcf(hand, far)
    assert "couple_1" in sc
    free = run_barrett_grasp(hand, far, (1.0, 0.0, 0.0, 0.0))
    if not free.links_on_object:  # the small sphere may be touched by a fingertip
        assert not free.broke_away.any()
        np.testing.assert_allclose(
            free.encoders[2::2], hand.coupling_ratio * free.encoders[1::2], atol=COUPLING_TOL
        )
    assert math.isclose(free.encoders[0], hand.spread, abs_tol=0.02)


def test_sim_grasp_barrett_json_and_bad_scene() -> None:
    import subprocess
    import sys

    res = CliRunner().invoke(
        cli, ["sim", "grasp", "--hand", "barrett", "--object", "mug", "--seed", "1", "--json"]
    )
    assert res.exit_code == 0, res.output
    doc = json.loads(res.output)
    assert len(doc["encoders"]) == 7 and doc["resting_pose"] in ("upright", "inverted", "side")
    assert doc["status"] == "ok"
    bad = subprocess.run(
        [
            sys.executable,
            "-m",
            "simplehands.cli.main",
            "sim",
            "grasp",
            "--hand",
            "barrett",
            "--scene",
            "palm",
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    assert bad.returncode == 2 and "--scene" in bad.stderr
    assert len(bad.stderr.strip().splitlines()) == 1


def test_barrett_is_a_registered_design_of_its_own_kind() -> None:
    from simplehands.cli.sim_barrett import is_barrett
    from simplehands.hands.registry import hand_names, resolve_hand

    design = resolve_hand("barrett")
    assert "barrett" in hand_names()
    assert design.kind == "barrett" and design.hand == BarrettHandSpec()
    assert design.with_hand(friction=0.3).hand == BarrettHandSpec(friction=0.3)
    assert is_barrett({"hand_name": "barrett"}) and not is_barrett({"hand_name": "simple"})
    assert not is_barrett({"hand_name": None})
