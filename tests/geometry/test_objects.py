"""Mass properties of the primitive objects against trimesh, and their specs."""

from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh
from hypothesis import given, settings
from hypothesis import strategies as st

from simplehands.errors import ParameterError
from simplehands.geometry import (
    Box,
    Capsule,
    ConvexPolygon,
    Cylinder,
    ObjectSpec,
    Prism,
    Sphere,
    make_object,
    object_from_dict,
)

#: Relative error of a fine triangulation of a curved solid: an inscribed polyhedron
#: with angular step ~2pi/256 loses ~(step)^2/6 ~ 1e-4 of its volume; 2e-3 is generous.
CURVED_RTOL = 2e-3
#: Flat solids (box, prism) are triangulated exactly: only rounding remains.
FLAT_RTOL = 1e-9

DENSITY = 1100.0


def _check_against(obj: ObjectSpec, mesh: trimesh.Trimesh, rtol: float) -> None:
    mesh.density = DENSITY
    assert mesh.is_watertight
    assert obj.mass == pytest.approx(mesh.mass, rel=rtol)
    np.testing.assert_allclose(obj.com, mesh.center_mass, atol=rtol * obj.bounding_radius)
    scale = np.max(np.abs(mesh.moment_inertia))
    np.testing.assert_allclose(obj.inertia, mesh.moment_inertia, atol=rtol * scale)
    # No vertex lies outside the bounding radius, and some lie (nearly) on it.
    r = np.linalg.norm(mesh.vertices - obj.com, axis=1)
    assert r.max() <= obj.bounding_radius * (1 + 1e-9)
    assert r.max() >= obj.bounding_radius * (1 - rtol)


def test_sphere_mass_properties() -> None:
    obj = Sphere(radius=0.03, density=DENSITY)
    mesh = trimesh.creation.icosphere(subdivisions=5, radius=0.03)
    _check_against(obj, mesh, CURVED_RTOL)


def test_cylinder_mass_properties() -> None:
    obj = Cylinder(radius=0.012, length=0.06, density=DENSITY)
    mesh = trimesh.creation.cylinder(radius=0.012, height=0.06, sections=256)
    _check_against(obj, mesh, CURVED_RTOL)


def test_box_mass_properties() -> None:
    obj = Box(size=(0.04, 0.03, 0.02), density=DENSITY)
    mesh = trimesh.creation.box(extents=(0.04, 0.03, 0.02))
    _check_against(obj, mesh, FLAT_RTOL)


def test_capsule_mass_properties() -> None:
    obj = Capsule(radius=0.01, length=0.04, density=DENSITY)
    # A capsule is the convex hull of its two end spheres (trimesh's own capsule mesh
    # is not watertight at its seams, so its volume is not defined).
    ball = trimesh.creation.icosphere(subdivisions=5, radius=0.01).vertices
    offset = np.array([0.0, 0.0, 0.02])
    pts = np.vstack([ball + offset, ball - offset])
    mesh = trimesh.Trimesh(vertices=pts).convex_hull
    _check_against(obj, mesh, CURVED_RTOL)


@pytest.mark.parametrize(
    "verts",
    [
        ConvexPolygon.triangle_345(0.01).vertices,
        [[0.0, 0.0], [0.05, 0.01], [0.04, 0.03], [0.01, 0.02]],  # off-centre, no symmetry
        [[0.0, 0.0], [0.02, 0.0], [0.02, 0.02], [0.0, 0.02]],
    ],
)
def test_prism_mass_properties(verts: list[list[float]]) -> None:
    obj = Prism(ConvexPolygon(np.asarray(verts, dtype=float)), height=0.013, density=DENSITY)
    # The exact triangulated solid: the convex hull of the prism's vertices.
    mesh = trimesh.Trimesh(vertices=obj.vertices).convex_hull
    _check_against(obj, mesh, FLAT_RTOL)
    np.testing.assert_allclose(obj.polygon.centroid, 0.0, atol=1e-15)


@pytest.mark.parametrize("name", ["sphere", "cylinder", "box", "capsule", "prism345"])
def test_inertia_is_physical(name: str) -> None:
    obj = make_object(name)
    inertia = obj.inertia
    np.testing.assert_allclose(inertia, inertia.T)
    principal = np.linalg.eigvalsh(inertia)
    assert np.all(principal > 0.0)
    # Principal moments of any rigid body obey the triangle inequality I1 + I2 >= I3.
    assert principal[0] + principal[1] >= principal[2] * (1 - 1e-12)
    assert not inertia.flags.writeable


def test_prism345_is_the_papers_prism_scaled() -> None:
    obj = make_object("prism345")
    assert isinstance(obj, Prism)
    assert obj.name == "prism345"
    v = obj.polygon.vertices
    sides = sorted(np.linalg.norm(np.roll(v, -1, axis=0) - v, axis=1))
    np.testing.assert_allclose(sides, [0.03, 0.04, 0.05], rtol=1e-12)
    assert obj.height == pytest.approx(0.01)
    assert obj.volume == pytest.approx(0.5 * 0.03 * 0.04 * 0.01)


@pytest.mark.parametrize("name", ["sphere", "cylinder", "box", "capsule", "prism345"])
def test_round_trip_and_protocol(name: str) -> None:
    obj = make_object(name)
    assert isinstance(obj, ObjectSpec)
    assert object_from_dict(obj.to_dict()) == obj
    assert obj.name == name
    assert obj.density == pytest.approx(1100.0)
    assert all(s.kind in ("sphere", "cylinder", "box", "capsule", "mesh") for s in obj.shapes())


def test_shapes_use_mujoco_size_semantics() -> None:
    assert Cylinder(radius=0.01, length=0.08).shapes()[0].size == (0.01, 0.04)
    assert Capsule(radius=0.01, length=0.08).shapes()[0].size == (0.01, 0.04)
    assert Box(size=(0.02, 0.04, 0.06)).shapes()[0].size == pytest.approx((0.01, 0.02, 0.03))
    prism = make_object("prism345").shapes()[0]
    assert prism.kind == "mesh" and prism.vertices is not None
    assert prism.vertices.shape == (6, 3)


@pytest.mark.parametrize(
    ("factory", "param"),
    [
        (lambda: Sphere(radius=-0.01), "radius"),
        (lambda: Cylinder(length=0.0), "length"),
        (lambda: Capsule(radius=math.nan), "radius"),
        (lambda: Box(size=(0.01, -0.02, 0.03)), "size"),
        (lambda: Box(size=(0.01, 0.02)), "size"),  # type: ignore[arg-type]
        (lambda: Sphere(density=0.0), "density"),
        (lambda: Prism(ConvexPolygon.triangle_345(), height=-1.0), "height"),
    ],
)
def test_bad_sizes_name_the_parameter(factory: object, param: str) -> None:
    with pytest.raises(ParameterError) as info:
        factory()  # type: ignore[operator]
    assert info.value.name == param


def test_object_from_dict_rejects_unknown_kind() -> None:
    with pytest.raises(ParameterError) as info:
        object_from_dict({"kind": "torus"})
    assert info.value.name == "object"
    with pytest.raises(ParameterError):
        object_from_dict({"kind": "sphere", "radius": 0.01, "colour": "red"})


@settings(max_examples=30, deadline=None)
@given(seed=st.integers(0, 100_000), height=st.floats(0.001, 0.05))
def test_random_prisms_match_trimesh(seed: int, height: float) -> None:
    from scipy.spatial import ConvexHull

    pts = np.random.default_rng(seed).uniform(-0.03, 0.05, (9, 2))
    poly = ConvexPolygon(pts[ConvexHull(pts).vertices])
    obj = Prism(poly, height=height, density=DENSITY)
    _check_against(obj, trimesh.Trimesh(vertices=obj.vertices).convex_hull, 1e-8)


@settings(max_examples=30, deadline=None)
@given(name=st.sampled_from(["sphere", "cylinder", "box", "capsule"]), s=st.floats(0.1, 10.0))
def test_mass_properties_scale_like_length(name: str, s: float) -> None:
    # Scaling every length by s multiplies the mass by s^3 and the inertia by s^5.
    base = make_object(name)
    d = base.to_dict()
    for key in ("radius", "length"):
        if key in d:
            d[key] *= s
    if "size" in d:
        d["size"] = [x * s for x in d["size"]]
    scaled = object_from_dict(d)
    assert scaled.mass == pytest.approx(base.mass * s**3, rel=1e-12)
    np.testing.assert_allclose(scaled.inertia, base.inertia * s**5, rtol=1e-12, atol=0.0)
    assert scaled.bounding_radius == pytest.approx(base.bounding_radius * s, rel=1e-12)


@pytest.mark.parametrize("name", ["sphere", "cylinder", "box", "capsule", "prism345"])
def test_pickle_round_trip(name: str) -> None:
    # Dask ships specs to its workers by pickling them.
    import pickle

    obj = make_object(name)
    back = pickle.loads(pickle.dumps(obj))
    assert back == obj and back.symmetry == obj.symmetry
    np.testing.assert_array_equal(back.inertia, obj.inertia)
