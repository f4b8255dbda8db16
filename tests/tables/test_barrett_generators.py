"""Barrett generators: kinematic closure with the TorqueSwitch, refinement's guarantees."""

from __future__ import annotations

import json

import numpy as np
import pytest

from simplehands.geometry import make_object, resting_poses
from simplehands.hands.barrett import BarrettHandSpec
from simplehands.sim.barrett_episode import BarrettPhysics
from simplehands.sim.barrett_kinematic import ANGLE_TOL, KinematicCloser
from simplehands.sim.barrett_scene import BarrettScene, object_start_pose
from simplehands.tables.chunk import sample_rng
from simplehands.tables.generators import barrett_kinematic, barrett_refine
from simplehands.tables.generators.barrett_dynamic import draw_start
from simplehands.tables.spec import TableSpec


def _spec(generator: str) -> TableSpec:
    return TableSpec(
        objects="mug",
        scene="table",
        generator=generator,
        samples=4,
        hand=BarrettHandSpec().to_dict(),
        friction=0.5,
    )


def test_kinematic_closure_touches_at_the_reported_angles() -> None:
    hand = BarrettHandSpec()
    mug = make_object("mug")
    closer = KinematicCloser(BarrettPhysics(hand, BarrettScene(mug)))
    up = next(r for r in resting_poses(mug) if r.label == "upright")
    pose = np.array(object_start_pose(mug, up.quat))
    assert closer.clear(pose)
    g = closer.close(pose)
    assert not g.start_contact and all(t != "none" for t in g.touching)
    # At the reported angles a finger is free; ANGLE_TOL further in, it touches.
    for k, touching in zip((1, 2, 3), g.touching, strict=True):
        prox, dist = g.encoders[2 * k - 1], g.encoders[2 * k]
        closer._set(pose, {f"prox_{k}": prox, f"dist_{k}": dist})
        assert not any(closer._touch(k))
        if touching == "dist" and not g.broke_away[k - 1]:
            step = {f"prox_{k}": prox + 2 * ANGLE_TOL, f"dist_{k}": dist + 2 * ANGLE_TOL / 3}
            closer._set(pose, step)
            assert any(closer._touch(k))
        # While engaged the distal link follows the proximal one by the coupling ratio.
        if not g.broke_away[k - 1]:
            assert abs(dist - hand.coupling_ratio * prox) < 1e-9
    # Energy: motor potential plus gravity, from its definition.
    e = -hand.motor_torque * g.encoders[1:].sum() + mug.mass * 9.81 * pose[2]
    assert abs(g.energy - e) < 1e-9


def test_refinement_never_raises_energy_and_keeps_the_fingers_on_the_object() -> None:
    spec = _spec("barrett-refine")
    for sid in range(3):
        row = barrett_refine.sample(spec, sid, rng=sample_rng(0, sid))
        rec = json.loads(row["record"])
        assert row["energy"] <= rec["energy_before"] + 1e-12
        assert rec["touching"].count("none") == 0 or rec["start_contact"]


def test_spring_energy_is_its_definition() -> None:
    from simplehands.sim.barrett_kinematic import KinematicGrasp

    enc = np.array([0.0, 0.1, 0.03, 0.2, 0.05, 0.15, 0.05])
    g = KinematicGrasp(enc, np.zeros(3, bool), ("dist",) * 3, False, 0.0)
    held = np.array([True, True, False])
    e = barrett_refine.spring_energy(g, 0.3, 30.0, held, 0.5)
    assert abs(e - (0.5 * 30.0 * ((0.3 - 0.13) ** 2 + (0.3 - 0.25) ** 2) + 0.5)) < 1e-12
    # The motors settled at their stall: K/2 sum (L - mean L)^2 - n tau mean L - n tau^2/2K.
    e = barrett_refine.settled_energy(g, 30.0, 1.0, held, 0.5)
    want = 0.5 * 30.0 * 2 * 0.06**2 - 2 * 1.0 * 0.19 - 2 * 1.0**2 / (2 * 30.0) + 0.5
    assert abs(e - want) < 1e-12


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_refinement_collapses_offset_upright_grasps(seed: int) -> None:
    """Five kinematic grasps of the upright mug, each offset uniformly in a 10 mm disk
    with a uniform yaw, no TorqueSwitch trip at the start (one basin: a trip is a state
    the refinement keeps): refined, their encoder spread shrinks by at least 5x, the
    issue's target. Measured 8.7x, 6.3x and 9.1x on these seeds, 5.5x on seed 4
    (docs/derivations/barrett-refine.md)."""
    from simplehands.localize.clusters import rms_spread

    spec = _spec("barrett-refine")
    mug = make_object("mug")
    up = next(r for r in resting_poses(mug) if r.label == "upright")
    closer = barrett_kinematic.closer_of(spec)
    before, after = [], []
    rng = np.random.default_rng(seed)
    while len(before) < 5:
        pose = np.array(object_start_pose(mug, up.quat))
        r, phi = 0.01 * np.sqrt(rng.uniform()), rng.uniform(0.0, 2 * np.pi)
        pose = barrett_refine._moved(pose, r * np.cos(phi), r * np.sin(phi), rng.uniform(0, 6.3))
        if not closer.clear(pose) or closer.close(pose).broke_away.any():
            continue
        _, g, g0, e, e0 = barrett_refine.refine(spec, pose, rng=rng)
        assert e <= e0 + 1e-12
        before.append(g0.encoders)
        after.append(g.encoders)
    shrink = rms_spread(np.array(before)) / rms_spread(np.array(after))
    assert shrink >= 5.0, shrink


def test_kinematic_and_refine_start_from_the_same_sample() -> None:
    kin = barrett_kinematic.sample(_spec("barrett-kinematic"), 1, rng=sample_rng(0, 1))
    ref = barrett_refine.sample(_spec("barrett-refine"), 1, rng=sample_rng(0, 1))
    assert kin["init_pose"] == json.loads(ref["record"])["object_pose_before"]
    np.testing.assert_allclose(kin["encoders"], ref["encoders_before"])
    pose, _, clear = draw_start(_spec("barrett-kinematic"), rng=sample_rng(0, 1))
    assert clear and pose.shape == (7,)


def test_a_mesh_object_runs_through_the_dynamic_generator(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """Any catalog object works: a tapered frustum as ``mesh:PATH`` (convex, so today's
    mesh loader accepts it; a scanned mug needs the mesh repair of geometry.mesh)."""
    import trimesh

    from simplehands.tables.generators import barrett_dynamic

    ang = np.linspace(0.0, 2 * np.pi, 24, endpoint=False)
    ring = lambda r, z: np.column_stack([r * np.cos(ang), r * np.sin(ang), np.full(24, z)])  # noqa: E731
    hull = trimesh.convex.convex_hull(np.vstack([ring(0.025, 0.0), ring(0.03, 0.08)]))
    path = tmp_path / "cup.stl"
    hull.export(path)
    spec = TableSpec(
        objects=f"mesh:{path}",
        scene="table",
        generator="barrett-dynamic",
        samples=1,
        hand=BarrettHandSpec().to_dict(),
        friction=0.5,
    )
    row = barrett_dynamic.sample(spec, 0, rng=sample_rng(0, 0))
    assert row["status"] == "ok" and len(row["encoders"]) == 7
    assert json.loads(row["record"])["resting_pose"] in ("upright", "inverted", "side")


def test_a_broken_millimetre_mug_mesh_runs_the_fig10_pipeline(tmp_path, monkeypatch) -> None:  # type: ignore[no-untyped-def]
    """``mesh:PATH`` end to end from the CLI: the mug exported as its convex parts in one
    STL, in millimetres (``scale = 0.001``), with duplicate vertices and a hole. It is
    warned about, not refused; the table builds and ``localize clusters`` reads it.
    CoACD (minutes on 2 cores: docs/guide/section3.md) is replaced by the mug's exact
    parts, which cover the same solid."""
    import trimesh
    from click.testing import CliRunner

    from simplehands.cli.main import cli
    from simplehands.errors import SimpleHandsWarning
    from simplehands.geometry import mesh as mesh_module

    mug = make_object("mug")
    parts = tuple(np.asarray(s.vertices, dtype=np.float64) for s in mug.shapes())
    hulls = [trimesh.Trimesh(vertices=p).convex_hull for p in parts]
    joined = trimesh.util.concatenate(hulls)
    broken = trimesh.Trimesh(joined.vertices * 1000.0, joined.faces[2:], process=False)
    path = tmp_path / "mug_mm.stl"
    broken.export(path)
    monkeypatch.setattr(mesh_module, "_convex_parts", lambda *a, **k: parts)
    config = tmp_path / "mesh.toml"
    config.write_text(f'objects = "mesh:{path}"\n[object_overrides]\nscale = 0.001\n')
    out = tmp_path / "t"
    with pytest.warns(SimpleHandsWarning, match="not closed"):  # warned, not refused
        run = CliRunner().invoke(
            cli,
            [
                *("table", "build", str(config), "--hand", "barrett", "--samples", "3"),
                *("--workers", "0", "--quiet", "--out", str(out)),
            ],
        )
    assert run.exit_code == 0, run.output
    got = CliRunner().invoke(cli, ["localize", "clusters", str(out), "--json"])
    assert got.exit_code == 0, got.output
    report = json.loads(got.output[got.output.index("{") :])
    assert sum(c["size"] for c in report["clusters"]) + len(report["outliers"]) == 3
