"""Contact parameters follow the step (docs/derivations/contacts.md)."""

from __future__ import annotations

import re

import numpy as np
import pytest

from simplehands.errors import ParameterError
from simplehands.geometry import make_object, parse_object_counts
from simplehands.hands import SimpleHandSpec
from simplehands.hands.mjcf import HAND_SOLREF, contact_solref
from simplehands.sim import EpisodeSpec, SceneSpec, run_grasp, scene_mjcf
from simplehands.sim.physics import Physics


def test_solref_is_two_steps_and_unchanged_at_2_ms() -> None:
    assert contact_solref(0.002) == HAND_SOLREF
    assert contact_solref(0.0005) == "0.001 1"


@pytest.mark.parametrize("dt", [0.002, 0.001, 0.0005])
def test_every_contact_geom_gets_the_step_solref(dt: float) -> None:
    scene = SceneSpec(kind="bin", objects=parse_object_counts("cylinder:2"), timestep=dt)
    xml = scene_mjcf(SimpleHandSpec(), scene).xml
    refs = set(re.findall(r'solref="([^"]+)"', xml))
    assert refs == {contact_solref(dt)}
    # ... and MuJoCo compiles them as written (the two-step clamp does not bite).
    ph = Physics(SimpleHandSpec(), scene)
    m, _ = ph._handles()
    colliding = (m.geom_contype != 0) | (m.geom_conaffinity != 0)
    assert colliding.sum() > 5 and np.allclose(m.geom_solref[colliding, 0], 2 * dt)


def _deepest_hand_contact(dt: float) -> float:
    """Deepest hand-object penetration over a frictionless sphere grasp on the table."""
    worst = [0.0]

    def rec(ph: Physics) -> None:
        _, d = ph._handles()
        if d.ncon:
            g = d.contact.geom[: d.ncon]
            hand = ph._is_hand_geom[g].any(axis=1)
            obj = (ph._geom_obj[g] < ph.n_objects).any(axis=1)
            pick = hand & obj
            if pick.any():
                worst[0] = max(worst[0], float(-d.contact.dist[: d.ncon][pick].min()))

    scene = SceneSpec(kind="palm", objects=((make_object("sphere"), 1),), timestep=dt)
    chunk = max(1, round(20 * 0.002 / dt))
    out = run_grasp(
        SimpleHandSpec(),
        scene,
        rng=np.random.default_rng(0),
        episode=EpisodeSpec(chunk_steps=chunk),
        recorder=rec,
    )
    assert out.status == "ok"
    return worst[0]


def test_a_shorter_step_is_a_harder_contact() -> None:
    # Single object, no clutter: not chaotic. The squeeze's penetration scales with
    # the square of the contact time constant, so halving the step must at least halve
    # it (a fixed 4 ms solref would leave it the same).
    deep_2ms = _deepest_hand_contact(0.002)
    deep_1ms = _deepest_hand_contact(0.001)
    assert deep_1ms < 0.5 * deep_2ms


def test_solver_options_are_the_models() -> None:
    """The scene's ``<option>`` is ``SOLVER_OPTIONS`` (contact_penetration.py compares
    candidates by replacing it): implicitfast integration, pyramidal cone."""
    import mujoco

    from simplehands.sim.scene import SOLVER_OPTIONS

    scene = SceneSpec(kind="bin", objects=parse_object_counts("cylinder:2"))
    assert SOLVER_OPTIONS in scene_mjcf(SimpleHandSpec(), scene).xml
    m, _ = Physics(SimpleHandSpec(), scene)._handles()
    assert m.opt.integrator == mujoco.mjtIntegrator.mjINT_IMPLICITFAST
    assert m.opt.cone == mujoco.mjtCone.mjCONE_PYRAMIDAL
    assert m.opt.timestep == scene.timestep


def test_bins_default_to_soft_contacts_and_hard_is_the_profile_of_the_bounds() -> None:
    """Bins are ``soft`` by default (the 2 ms step of the table and the palm, MuJoCo
    cylinders, the shake moved once per chunk); ``contacts="hard"`` runs at
    ``BIN_TIMESTEP`` with contacts of two steps; an explicit step wins."""
    from simplehands.sim.scene import BIN_TIMESTEP, TIMESTEP, Contacts

    cyl2 = parse_object_counts("cylinder:2")
    soft = SceneSpec(kind="bin", objects=cyl2)
    hard = SceneSpec(kind="bin", objects=cyl2, contacts="hard")
    assert soft.contacts is Contacts.SOFT and soft.timestep == TIMESTEP == 0.002
    assert (soft.cylinder_facets, soft.shake_move_period) == (0, None)
    assert hard.timestep == BIN_TIMESTEP and hard.cylinder_facets > 0
    assert SceneSpec(kind="palm", objects=((make_object("sphere"), 1),)).timestep == TIMESTEP
    table_hard = SceneSpec(kind="table", objects=((make_object("sphere"), 1),), contacts="hard")
    assert table_hard.timestep == TIMESTEP and not table_hard.hard  # bins only
    explicit = SceneSpec(kind="bin", objects=cyl2, timestep=0.002, contacts="hard")
    assert explicit.timestep == 0.002
    xml = scene_mjcf(SimpleHandSpec(), hard).xml
    assert f'timestep="{BIN_TIMESTEP!r}"' in xml
    assert set(re.findall(r'solref="([^"]+)"', xml)) == {contact_solref(BIN_TIMESTEP)}
    with pytest.raises(ParameterError, match="contacts"):
        SceneSpec(kind="bin", objects=cyl2, contacts="rigid")


def test_the_hard_bin_contacts_are_the_ones_the_docs_state() -> None:
    """docs/derivations/contacts.md states the hard profile's bin step, contact time
    constant, cylinder prism and shake period in one sentence; it must match the code."""
    from pathlib import Path

    from simplehands.sim.scene import BIN_CYLINDER_FACETS, BIN_TIMESTEP
    from simplehands.sim.scene import HARD_SHAKE_MOVE_PERIOD as SHAKE_MOVE_PERIOD

    doc = Path(__file__).parents[2] / "docs" / "derivations" / "contacts.md"
    m = re.search(
        r"The hard profile: bin scenes step (\S+) ms, contact time constant (\S+) ms, cylinder "
        r"parts collide as (\d+)-face prisms, the shaken bin moves every (\S+) ms",
        " ".join(doc.read_text().split()),
    )
    assert m is not None
    assert float(m[1]) * 1e-3 == pytest.approx(BIN_TIMESTEP)
    assert float(m[2]) * 1e-3 == pytest.approx(float(contact_solref(BIN_TIMESTEP).split()[0]))
    assert int(m[3]) == BIN_CYLINDER_FACETS
    assert float(m[4]) * 1e-3 == pytest.approx(SHAKE_MOVE_PERIOD)


def test_hard_bin_cylinders_are_inscribed_prisms_and_others_are_not() -> None:
    from simplehands.sim.objects_mjcf import cylinder_prism
    from simplehands.sim.scene import BIN_CYLINDER_FACETS

    v = cylinder_prism(0.012, 0.03, BIN_CYLINDER_FACETS)
    assert v.shape == (2 * BIN_CYLINDER_FACETS, 3)
    np.testing.assert_allclose(np.hypot(v[:, 0], v[:, 1]), 0.012)
    np.testing.assert_allclose(np.abs(v[:, 2]), 0.03)
    cyl = ((make_object("cylinder"), 1),)
    hard_bin = SceneSpec(kind="bin", objects=cyl, contacts="hard")
    m_bin, _ = Physics(SimpleHandSpec(), hard_bin)._handles()
    m_soft, _ = Physics(SimpleHandSpec(), SceneSpec(kind="bin", objects=cyl))._handles()
    m_tab, _ = Physics(SimpleHandSpec(), SceneSpec(kind="table", objects=cyl))._handles()
    obj_bin = m_bin.geom_bodyid == m_bin.body("obj_0").id
    obj_tab = m_tab.geom_bodyid == m_tab.body("obj_0").id
    obj_soft = m_soft.geom_bodyid == m_soft.body("obj_0").id
    assert set(m_bin.geom_type[obj_bin]) == {7}  # mjGEOM_MESH
    assert set(m_tab.geom_type[obj_tab]) == {5}  # mjGEOM_CYLINDER
    assert set(m_soft.geom_type[obj_soft]) == {5}


@pytest.mark.parametrize(("dt", "steps"), [(0.002, 20), (0.001, 40), (0.0005, 80)])
def test_the_control_period_is_40_ms_at_every_step(dt: float, steps: int) -> None:
    from simplehands.sim.episode_spec import CONTROL_PERIOD

    assert EpisodeSpec().steps_per_chunk(dt) == steps
    assert steps * dt == pytest.approx(CONTROL_PERIOD)
    assert EpisodeSpec(chunk_steps=7).steps_per_chunk(dt) == 7


def _hand_part_depths(seeds: range) -> tuple[list[float], int]:
    """Deepest finger/palm-part penetration of every chunk with such a contact, over
    shake+sweep grasps of the ``paper-bin`` design in a ``hard`` bin (m); and how
    many control chunks the episodes ran at 40 ms."""
    from simplehands.hands.registry import resolve_hand
    from simplehands.sim import BIN_FRICTION, bin_episode

    depths: list[float] = []
    times: list[float] = []

    def rec(ph: Physics) -> None:
        _, d = ph._handles()
        times.append(ph.time)
        if d.ncon:
            g = d.contact.geom[: d.ncon]
            hand = ph._is_hand_geom[g]
            obj = ph._geom_obj[g] < ph.n_objects
            pick = (hand[:, 0] & obj[:, 1]) | (hand[:, 1] & obj[:, 0])
            if pick.any():
                depths.append(max(float(-d.contact.dist[: d.ncon][pick].min()), 0.0))

    design = resolve_hand("paper-bin")
    scene = SceneSpec(
        kind="bin",
        objects=parse_object_counts("cylinder:10"),
        friction=BIN_FRICTION,
        contacts="hard",
    )
    ep = bin_episode(shake=True, sweep=True, **design.episode_overrides())
    chunks = 0
    for s in seeds:
        times.clear()
        run_grasp(design.hand, scene, rng=np.random.default_rng([s, 12]), episode=ep, recorder=rec)
        chunks += int(np.sum(np.isclose(np.diff(times), 0.04)))
    return depths, chunks


@pytest.mark.integration
def test_fingers_stay_out_of_the_parts_in_a_hard_bin() -> None:
    """Issue 12's bound, finger/palm-part <= 0.5 mm, at reduced scale: over 4
    shake+sweep grasps of the ``paper-bin`` hand (seeds 0-3) the 99th percentile of
    the per-chunk deepest hand-part penetration is within the bound and at most 1 %
    of those chunks exceed it. At the old 2 ms step this hand had 13 % of its chunks
    over the bound (p99 0.99 mm, 20 grasps, docs/derivations/contacts.md)."""
    depths, chunks_40ms = _hand_part_depths(range(4))
    assert len(depths) > 100  # the hand touched parts in many chunks
    d = np.asarray(depths)
    assert np.quantile(d, 0.99) <= 0.0005
    assert np.mean(d > 0.0005) <= 0.01
    assert chunks_40ms > 50  # the control period stayed 40 ms at the finer step
