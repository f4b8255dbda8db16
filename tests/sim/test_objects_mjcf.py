"""Objects as MJCF: the resting height agrees with MuJoCo's own collision distance."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from simplehands.geometry import make_object
from simplehands.geometry.rotations import quat_multiply as quat_mul
from simplehands.sim.objects_mjcf import lowest_point, object_mjcf, quat_to_matrix
from simplehands.sim.physics import random_quaternion

#: MuJoCo's primitive-plane distances are exact; its mesh-plane distance uses the
#: convex hull's vertices, also exact, so only round-off remains.
DIST_TOL = 1e-9


@pytest.mark.parametrize("name", ["sphere", "cylinder", "box", "capsule", "prism345"])
def test_lowest_point_rests_on_the_floor(name: str) -> None:
    obj = make_object(name)
    rng = np.random.default_rng(11)
    for _ in range(5):
        q = random_quaternion(rng)
        z = -lowest_point(obj, q)
        om = object_mjcf(obj, "obj", pos=(0.0, 0.0, z), quat=q)
        xml = f"""<mujoco><compiler angle="radian"/><asset>{om.assets}</asset><worldbody>
          <geom name="floor" type="plane" size="1 1 0.1" margin="0.01"/>{om.body}
        </worldbody></mujoco>"""
        model = mujoco.MjModel.from_xml_string(xml)
        data = mujoco.MjData(model)
        mujoco.mj_forward(model, data)
        dists = [data.contact[i].dist for i in range(data.ncon)]
        assert dists, "the object should be within the floor's margin"
        assert min(dists) == pytest.approx(0.0, abs=DIST_TOL)


def test_mass_properties_are_written_explicitly() -> None:
    obj = make_object("box")
    om = object_mjcf(obj, "obj")
    model = mujoco.MjModel.from_xml_string(f"<mujoco><worldbody>{om.body}</worldbody></mujoco>")
    b = model.body("obj").id
    assert model.body_mass[b] == pytest.approx(obj.mass)
    # MuJoCo diagonalizes the inertia: its principal moments are the eigenvalues.
    np.testing.assert_allclose(
        np.sort(model.body_inertia[b]), np.sort(np.linalg.eigvalsh(obj.inertia)), rtol=1e-9
    )


def test_quaternion_helpers_agree() -> None:
    rng = np.random.default_rng(3)
    a, b = random_quaternion(rng), random_quaternion(rng)
    np.testing.assert_allclose(
        quat_to_matrix(quat_mul(a, b)), quat_to_matrix(a) @ quat_to_matrix(b), atol=1e-12
    )
    res = np.zeros(4)
    mujoco.mju_mulQuat(res, a, b)
    np.testing.assert_allclose(quat_mul(a, b), res, atol=1e-15)
