"""The grasp-table generators against the analytic model and their own invariants."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from simplehands.hands.simple_hand import SimpleHandSpec
from simplehands.stability.four_spring import solve_bounds
from simplehands.stability.sphere_angles import center_contact_angle
from simplehands.tables.build import build_table
from simplehands.tables.chunk import sample_rng
from simplehands.tables.energy import spring_equilibrium
from simplehands.tables.generators import kinematic, refine
from simplehands.tables.schema import NONDETERMINISTIC
from simplehands.tables.spec import TableSpec
from simplehands.tables.storage import load

#: Kinematic closure bisects to 1e-7 rad; the rest is MuJoCo's distance round-off.
KINEMATIC_TOL = 1e-6


def exact_hand(**kw: object) -> SimpleHandSpec:
    """The default hand with exact encoders (no quantization), for comparisons."""
    return SimpleHandSpec.from_dict({**SimpleHandSpec().to_dict(), "encoder_resolution": 0.0, **kw})


@pytest.mark.parametrize("radius", [0.02, 0.03, 0.04])
def test_kinematic_centered_sphere_matches_analytic_contact_angle(radius: float) -> None:
    hand = exact_hand()
    spec = TableSpec(objects="sphere", generator="kinematic", object_overrides={"radius": radius})
    objects = kinematic.objects_of(spec)
    pose = np.array([0.0, 0.0, radius, 1.0, 0.0, 0.0, 0.0])
    grasp = kinematic.kinematic_hand(hand, objects).close(pose)
    expected = center_contact_angle(radius, hand.palm_radius, hand.finger_radius)
    assert np.all(grasp.touching)
    np.testing.assert_allclose(grasp.angles, expected, atol=KINEMATIC_TOL)


def test_kinematic_off_center_sphere_matches_analytic_formula() -> None:
    from simplehands.stability import FingerLayout, finger_angles

    hand = exact_hand()
    r = 0.03
    spec = TableSpec(objects="sphere", generator="kinematic", object_overrides={"radius": r})
    kh = kinematic.kinematic_hand(hand, kinematic.objects_of(spec))
    layout = FingerLayout.equally_spaced(3, hand.palm_radius)
    rng = np.random.default_rng(4)
    for _ in range(5):
        xy = rng.uniform(-0.006, 0.006, size=2)
        grasp = kh.close(np.array([xy[0], xy[1], r, 1.0, 0.0, 0.0, 0.0]))
        expected = finger_angles(xy, r, layout, finger_radius=hand.finger_radius)
        np.testing.assert_allclose(grasp.angles, expected, atol=KINEMATIC_TOL)


def test_four_spring_energy_is_the_enumeration_lcp() -> None:
    hand = SimpleHandSpec()
    stops = np.array([0.4, 0.6, 2.0])  # the third finger touches nothing: the palm stops it
    eq = spring_equilibrium(hand, stops)
    ref = solve_bounds(
        np.minimum(stops, hand.close_limit),
        hand.finger_stiffness,
        hand.motor_stiffness,
        hand.motor_offset,
    )
    assert eq.energy == pytest.approx(float(ref.energy))
    assert np.all(eq.angles <= np.minimum(stops, hand.close_limit) + 1e-12)


def test_stall_equilibrium_balances_the_stall_torque() -> None:
    hand = SimpleHandSpec(coupling="stall")
    stops = np.array([0.3, 0.5, 0.9])
    eq = spring_equilibrium(hand, stops)
    torque = hand.finger_stiffness * np.sum(np.maximum(eq.actuator - stops, 0.0))
    assert torque == pytest.approx(hand.stall_torque)


def test_refinement_never_raises_energy_and_reaches_stable_poses() -> None:
    hand = exact_hand()
    spec = TableSpec(objects="sphere", generator="refine", object_overrides={"radius": 0.03})
    objects = kinematic.objects_of(spec)
    kh = kinematic.kinematic_hand(hand, objects)
    rng = np.random.default_rng(0)
    for k in range(3):
        xy = rng.uniform(-0.006, 0.006, size=2)
        start = np.array([xy[0], xy[1], 0.03, 1.0, 0.0, 0.0, 0.0])
        out = refine.refine(hand, kh, start, rng=sample_rng(7, k), iterations=60)
        assert out.energy_after <= out.energy_before
        # r/R = 0.6 in the four-spring hand: the centre is the stable pose (Fig. 8).
        assert out.stable
        np.testing.assert_allclose(out.pose[:2], 0.0, atol=1e-4)


def test_kinematic_tables_identical_for_one_and_two_workers(tmp_path: Path) -> None:
    spec = TableSpec(objects="prism345", generator="kinematic", samples=60, chunk_size=20, seed=5)
    one, _ = load(build_table(spec, tmp_path / "a", workers=1, progress=False).out_dir)
    two, _ = load(build_table(spec, tmp_path / "b", workers=2, progress=False).out_dir)
    cols = list(NONDETERMINISTIC)
    assert one.drop_columns(cols).equals(two.drop_columns(cols))


def test_dynamic_palm_table(tmp_path: Path) -> None:
    spec = TableSpec(objects="sphere", scene="palm", generator="dynamic", samples=6, chunk_size=3)
    table, _ = load(build_table(spec, tmp_path / "d", workers=0, progress=False).out_dir)
    assert table.num_rows == 6
    assert set(table.column("status").to_pylist()) == {"ok"}
    assert all(n == 1 for n in table.column("n_held").to_pylist())


def test_bin_design_table_records_its_design(tmp_path: Path) -> None:
    from simplehands.hands.simple_hand import bin_hand
    from simplehands.tables.designs import design_settings

    hand, episode, friction = design_settings("bin")
    assert hand == bin_hand().to_dict() and "reach_depth" in episode
    spec = TableSpec(
        objects="cylinder:4",
        scene="bin",
        generator="dynamic",
        samples=2,
        chunk_size=2,
        hand=hand,
        episode=episode | {"shake": True},
        friction=friction or 0.0,
    )
    table, loaded = load(build_table(spec, tmp_path / "b", workers=0, progress=False).out_dir)
    assert loaded.episode["shake"] is True and loaded.hand["n_fingers"] == bin_hand().n_fingers
    assert table.num_rows == 2
    assert all(len(e) == bin_hand().n_fingers for e in table.column("encoders").to_pylist())
    assert all(b is not None for b in table.column("bin_seed").to_pylist())
