"""Mesh objects: loading, validation, mass properties, convex decomposition."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import trimesh
from scipy.spatial import ConvexHull

from simplehands.errors import ParameterError, SimpleHandsWarning
from simplehands.geometry import Box, ObjectSpec, make_object, object_from_dict, parse_object_counts
from simplehands.geometry.mesh import MeshObject, mesh_volume_of_parts

#: Flat-faced solids are integrated exactly by trimesh; only rounding differs.
EXACT_RTOL = 1e-9
#: Binary STL stores float32 coordinates (relative precision 6e-8); offset by 0.2 m in
#: the file, a 2 cm box's edges carry ~1e-6 relative error, its volume a few times that.
STL_RTOL = 1e-5
#: CoACD approximates each piece by a convex hull of a remeshed surface: the union of
#: its pieces matched the volume of small test solids to better than 1 %; allow 3 %.
DECOMP_RTOL = 0.03
#: A vertex "on the hull" lies within this of some hull facet plane (m; meshes here are
#: ~1 cm, and qhull's own precision is ~1e-15 relative).
ON_HULL_ATOL = 1e-9


@pytest.fixture
def box_stl(tmp_path: Path) -> Path:
    mesh = trimesh.creation.box(extents=(0.04, 0.03, 0.02))
    mesh.apply_translation([0.1, -0.2, 0.05])  # off-origin in the file
    path = tmp_path / "box.stl"
    mesh.export(path)
    return path


#: Volume of the L-shaped plate of conftest.py, m^3 (three 10 x 10 x 10 mm cubes).
L_VOLUME = 3e-6


@pytest.fixture
def l_obj(tmp_path: Path, l_mesh: tuple[np.ndarray, np.ndarray]) -> Path:
    v, f = l_mesh
    path = tmp_path / "ell.obj"
    trimesh.Trimesh(vertices=v, faces=f, process=False).export(path)
    return path


def test_box_mesh_matches_box_primitive(box_stl: Path) -> None:
    obj = MeshObject.load(box_stl, density=1100.0)
    prim = Box(size=(0.04, 0.03, 0.02), density=1100.0)
    assert obj.is_convex and len(obj.shapes()) == 1
    assert obj.mass == pytest.approx(prim.mass, rel=STL_RTOL)
    np.testing.assert_allclose(obj.inertia, prim.inertia, atol=STL_RTOL * prim.inertia.max())
    np.testing.assert_allclose(obj.vertices.mean(axis=0), 0.0, atol=1e-9)  # centred at the com
    assert obj.bounding_radius == pytest.approx(prim.bounding_radius, rel=STL_RTOL)
    assert obj.symmetry.is_trivial
    assert isinstance(obj, ObjectSpec)
    assert obj.name == f"mesh:{box_stl}"


def test_scale_and_winding(tmp_path: Path) -> None:
    mesh = trimesh.creation.box(extents=(40.0, 30.0, 20.0))  # a file in millimetres
    mesh.invert()  # inward-facing triangles: negative volume as written
    path = tmp_path / "inverted_mm.stl"
    mesh.export(path)
    obj = MeshObject.load(path, scale=0.001)
    assert obj.volume == pytest.approx(0.04 * 0.03 * 0.02, rel=STL_RTOL)


def test_l_shape_is_decomposed(l_obj: Path) -> None:
    obj = MeshObject.load(l_obj, density=1000.0)
    assert obj.volume == pytest.approx(L_VOLUME, rel=EXACT_RTOL)
    ref = trimesh.load(l_obj, force="mesh")
    ref.density = 1000.0
    assert obj.mass == pytest.approx(ref.mass, rel=EXACT_RTOL)
    np.testing.assert_allclose(obj.inertia, ref.moment_inertia, atol=EXACT_RTOL * obj.inertia.max())
    assert not obj.is_convex and len(obj.parts) >= 2
    for part in obj.parts:
        hull = ConvexHull(part)
        # Every vertex of a piece is on its hull: the piece is a convex polytope.
        dist = np.abs(part @ hull.equations[:, :3].T + hull.equations[:, 3])
        assert np.all(dist.min(axis=1) < ON_HULL_ATOL)
    assert mesh_volume_of_parts(obj.parts) == pytest.approx(L_VOLUME, rel=DECOMP_RTOL)
    shapes = obj.shapes()
    assert all(s.kind == "mesh" for s in shapes) and len(shapes) == len(obj.parts)
    # Deterministic: the same seed gives the same pieces.
    again = MeshObject.load(l_obj, density=1000.0)
    assert all(np.array_equal(a, b) for a, b in zip(obj.parts, again.parts, strict=True))


@pytest.mark.slow
def test_annulus_is_decomposed() -> None:
    ring = trimesh.creation.annulus(r_min=0.02, r_max=0.03, height=0.02)
    obj = MeshObject.from_arrays(ring.vertices, ring.faces)
    assert len(obj.parts) >= 4
    # A ring's pieces are hulls of curved wall segments: they bulge over the inner
    # wall, so allow 5 %.
    assert mesh_volume_of_parts(obj.parts) == pytest.approx(obj.volume, rel=0.05)


def test_catalog_and_round_trip(box_stl: Path, l_mesh: tuple[np.ndarray, np.ndarray]) -> None:
    obj = make_object(f"mesh:{box_stl}", density=900.0)
    assert isinstance(obj, MeshObject) and obj.density == 900.0
    assert object_from_dict(obj.to_dict()) == obj
    ((o, n),) = parse_object_counts(f"mesh:{box_stl}:3")
    assert n == 3 and isinstance(o, MeshObject)
    mem = MeshObject.from_arrays(*l_mesh)
    assert mem.name == "mesh" and object_from_dict(mem.to_dict()) == mem


def test_bad_meshes(tmp_path: Path) -> None:
    with pytest.raises(ParameterError) as info:
        make_object(f"mesh:{tmp_path / 'missing.stl'}")
    assert info.value.name == "mesh"
    garbage = tmp_path / "garbage.stl"
    garbage.write_bytes(b"this is not a mesh at all")
    with pytest.raises(ParameterError) as info:
        MeshObject.load(garbage)
    assert info.value.name == "mesh"
    flat = trimesh.creation.box(extents=(0.01, 0.01, 1e-6))  # 1e-10 m^3
    with pytest.raises(ParameterError, match="volume"):
        MeshObject.from_arrays(flat.vertices, flat.faces)
    with pytest.raises(ParameterError) as info:
        MeshObject.load(garbage, scale=-1.0)
    assert info.value.name == "scale"


def test_a_mesh_with_a_hole_is_repaired_with_a_warning() -> None:
    box = trimesh.creation.box(extents=(0.04, 0.03, 0.02))
    with pytest.warns(SimpleHandsWarning, match="repaired"):
        obj = MeshObject.from_arrays(box.vertices, box.faces[:-1])  # one triangle missing
    assert obj.volume == pytest.approx(0.04 * 0.03 * 0.02, rel=EXACT_RTOL)
    assert obj.is_convex


def test_a_triangle_soup_with_duplicate_vertices_is_one_closed_solid() -> None:
    box = trimesh.creation.box(extents=(0.04, 0.03, 0.02))
    soup = box.vertices[box.faces].reshape(-1, 3)  # every corner repeated per triangle
    obj = MeshObject.from_arrays(soup, np.arange(len(soup)).reshape(-1, 3))
    assert obj.volume == pytest.approx(0.04 * 0.03 * 0.02, rel=EXACT_RTOL)


@pytest.mark.slow
def test_a_surface_that_cannot_be_closed_is_decomposed_with_a_warning() -> None:
    # An open tube: its two rims are 32-gons that hole filling does not close. CoACD
    # remeshes the open surface as a thin-walled shell, so the solid is the tube's wall.
    r, h = 0.015, 0.03
    tube = trimesh.creation.cylinder(radius=r, height=h, sections=32)
    side = tube.faces[np.abs(tube.face_normals[:, 2]) < 0.5]
    with pytest.warns(SimpleHandsWarning, match="union of its convex decomposition"):
        obj = MeshObject.from_arrays(tube.vertices, side)
    assert 0.0 < obj.volume < np.pi * r**2 * h
    # The pieces lie along the wall, centred on the tube (the centre of mass is the
    # origin), and the solid has a proper inertia.
    radial = np.linalg.norm(np.concatenate(obj.parts)[:, :2], axis=1)
    assert np.all(radial < r + 0.002)
    assert np.all(np.linalg.eigvalsh(obj.inertia) > 0)


def test_decompositions_are_cached_on_disk(
    l_mesh: tuple[np.ndarray, np.ndarray], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import coacd

    monkeypatch.setenv("SIMPLEHANDS_CACHE_DIR", str(tmp_path))
    first = MeshObject.from_arrays(*l_mesh)
    files = list((tmp_path / "convex").glob("*.npz"))
    assert len(files) == 1 and not first.is_convex

    def refuse(*args: object, **kwargs: object) -> None:
        raise AssertionError("decomposed again despite the cache")

    monkeypatch.setattr(coacd, "run_coacd", refuse)
    again = MeshObject.from_arrays(*l_mesh)
    assert all(np.array_equal(a, b) for a, b in zip(first.parts, again.parts, strict=True))
    # A corrupt file is never trusted: it is decomposed again (and rewritten).
    files[0].write_bytes(b"PK not really a zip")
    monkeypatch.undo()
    monkeypatch.setenv("SIMPLEHANDS_CACHE_DIR", str(tmp_path))
    third = MeshObject.from_arrays(*l_mesh)
    assert len(third.parts) == len(first.parts)
    assert files[0].read_bytes()[:2] == b"PK" and files[0].stat().st_size > 100


def test_a_mesh_over_the_face_limit_is_one_line(monkeypatch: pytest.MonkeyPatch) -> None:
    import simplehands.geometry.mesh as mesh_module

    monkeypatch.setattr(mesh_module, "MAX_FACES", 10)
    box = trimesh.creation.box(extents=(0.01, 0.01, 0.01))
    with pytest.raises(ParameterError, match="at most 10 triangles, got 12"):
        MeshObject.from_arrays(box.vertices, box.faces)
