"""Contact parameters follow the step (docs/derivations/contacts.md)."""

from __future__ import annotations

import re

import numpy as np
import pytest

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
