"""Resting poses: the face is down and touches the plane, the rest is stable, and the
probabilities agree with trimesh's independent quasi-static implementation."""

from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh
from scipy.spatial import ConvexHull

from simplehands.geometry import make_object
from simplehands.geometry.mesh import MeshObject
from simplehands.geometry.objects import ObjectSpec
from simplehands.geometry.resting import merge_equivalent, resting_poses, solid_angle_polygon
from simplehands.geometry.rotations import quat_rotate

#: Two exact computations of the same quantity (heights, solid angles) agree to rounding.
TIGHT = 1e-12
#: Probabilities from two implementations of the same model: rounding only.
PROB_ATOL = 1e-9
#: A 256-sided polygonal cylinder differs from the round one by ~(2 pi / 256)^2.
FACET_ATOL = 2e-3

#: Objects with flat faces (their exact convex hull is a mesh).
POLYHEDRA = ["box", "prism345", "prism:0,0;0.05,0;0.04,0.005", "prism:0,0;0.02,0;0.02,0.02;0,0.02"]


def _surface_points(obj: ObjectSpec) -> np.ndarray:
    """Points on (or a fine sample of) the object's surface, object frame, m."""
    if obj.name == "box":
        return np.asarray(trimesh.creation.box(extents=obj.size).vertices)  # type: ignore[attr-defined]
    if obj.name.startswith("prism"):
        v = obj.shapes()[0].vertices
        assert v is not None
        return np.asarray(v)
    if obj.name == "cylinder":
        return np.asarray(trimesh.creation.cylinder(obj.radius, obj.length, sections=720).vertices)  # type: ignore[attr-defined]
    if obj.name == "sphere":
        return np.asarray(trimesh.creation.icosphere(6, obj.radius).vertices)  # type: ignore[attr-defined]
    ball = trimesh.creation.icosphere(6, obj.radius).vertices  # type: ignore[attr-defined]
    off = np.array([0.0, 0.0, 0.5 * obj.length])  # type: ignore[attr-defined]
    return np.vstack([ball + off, ball - off])


@pytest.mark.parametrize("name", ["sphere", "cylinder", "box", "capsule", *POLYHEDRA])
def test_poses_touch_the_plane_and_are_stable(name: str) -> None:
    obj = make_object(name)
    poses = resting_poses(obj)
    assert math.fsum(p.probability for p in poses) == pytest.approx(1.0, abs=1e-12)
    pts = _surface_points(obj)
    # Sampled curved surfaces sit up to r (1 - cos(step/2)) inside the true one.
    tol = 1e-12 if name in POLYHEDRA else 1e-5 * obj.bounding_radius
    for p in poses:
        world = quat_rotate(np.asarray(p.quat), pts)
        world[:, 2] += p.height
        assert world[:, 2].min() == pytest.approx(0.0, abs=tol), p.label
        if name in POLYHEDRA:
            # A whole face lies on the plane, and the com (world (0, 0, height)) projects
            # strictly inside it: a stable rest.
            contact = world[np.abs(world[:, 2]) < 1e-12, :2]
            assert contact.shape[0] >= 3, p.label
            hull = ConvexHull(contact)
            assert np.all(hull.equations[:, 2] < -1e-9 * obj.bounding_radius), p.label


def _match_trimesh(obj: ObjectSpec, mesh: trimesh.Trimesh) -> tuple[np.ndarray, np.ndarray]:
    """trimesh's probabilities and heights, keyed by the down direction of our poses."""
    transforms, probs = trimesh.poses.compute_stable_poses(mesh, center_mass=np.zeros(3))
    downs = np.array([t[:3, :3].T @ [0.0, 0.0, -1.0] for t in transforms])
    ours = resting_poses(obj)
    assert len(ours) == len(transforms)
    got_p, got_h = [], []
    for p in ours:
        k = int(np.argmin(np.linalg.norm(downs - p.down, axis=1)))
        assert np.linalg.norm(downs[k] - p.down) < 1e-9
        got_p.append(probs[k])
        got_h.append(transforms[k][2, 3])
    return np.array(got_p), np.array(got_h)


@pytest.mark.parametrize("name", POLYHEDRA)
def test_polyhedra_match_trimesh(name: str) -> None:
    obj = make_object(name)
    verts = _surface_points(obj)
    mesh = trimesh.Trimesh(vertices=verts).convex_hull
    probs, heights = _match_trimesh(obj, mesh)
    ours = resting_poses(obj)
    np.testing.assert_allclose([p.probability for p in ours], probs, atol=PROB_ATOL)
    np.testing.assert_allclose([p.height for p in ours], heights, atol=TIGHT)


def test_obtuse_prism_tips_over() -> None:
    # Triangle with an obtuse angle at (0.04, 0.005): the com projects beyond the short
    # side next to it, so that side is not a rest and its share goes to its neighbour.
    poses = resting_poses(make_object("prism:0,0;0.05,0;0.04,0.005"))
    assert sorted(p.label for p in poses) == ["cap +z", "cap -z", "side 0", "side 2"]


def test_cylinder_against_faceted_cylinder() -> None:
    cyl = make_object("cylinder")
    mesh = trimesh.creation.cylinder(cyl.radius, cyl.length, sections=256)  # type: ignore[attr-defined]
    transforms, probs = trimesh.poses.compute_stable_poses(mesh, center_mass=np.zeros(3))
    downs = np.array([t[:3, :3].T @ [0.0, 0.0, -1.0] for t in transforms])
    side = probs[np.abs(downs[:, 2]) < 1e-9].sum()
    ours = {p.label: p.probability for p in resting_poses(cyl)}
    assert ours["side"] == pytest.approx(side, abs=FACET_ATOL)
    assert ours["end +z"] == pytest.approx(probs[downs[:, 2] > 0.5].sum(), abs=FACET_ATOL)


def test_solid_angles() -> None:
    # A face of a cube subtends 4 pi / 6 at its centre.
    face = np.array([[1.0, 1, 1], [-1, 1, 1], [-1, -1, 1], [1, -1, 1]])
    assert solid_angle_polygon(face, np.zeros(3)) == pytest.approx(4 * math.pi / 6, abs=TIGHT)
    # A rectangle 2a x 2b at distance d, seen from its axis: 4 asin(ab / sqrt((a^2+d^2)(b^2+d^2))).
    a, b, d = 0.3, 0.7, 0.4
    rect = np.array([[a, b, d], [-a, b, d], [-a, -b, d], [a, -b, d]])
    ref = 4 * math.asin(a * b / math.sqrt((a * a + d * d) * (b * b + d * d)))
    assert solid_angle_polygon(rect, np.zeros(3)) == pytest.approx(ref, abs=TIGHT)


def test_merge_equivalent() -> None:
    box = make_object("box")
    merged = merge_equivalent(resting_poses(box), box.symmetry)
    assert len(merged) == 3
    assert math.fsum(p.probability for p in merged) == pytest.approx(1.0)
    cyl = make_object("cylinder")
    assert [p.label for p in merge_equivalent(resting_poses(cyl), cyl.symmetry)] == [
        "side",
        "end -z",
    ]
    prism = make_object("prism345")  # no symmetry: both caps stay distinct
    assert len(merge_equivalent(resting_poses(prism), prism.symmetry)) == 5
    sphere = make_object("sphere")
    assert len(merge_equivalent(resting_poses(sphere), sphere.symmetry)) == 1


def test_mesh_rests_match_the_box(l_mesh: tuple[np.ndarray, np.ndarray]) -> None:
    box = trimesh.creation.box(extents=(0.04, 0.03, 0.02))
    obj = MeshObject.from_arrays(box.vertices, box.faces)
    mesh_poses = resting_poses(obj)
    prim = {tuple(np.round(p.down, 9)): p for p in resting_poses(make_object("box"))}
    assert len(mesh_poses) == 6
    for p in mesh_poses:
        q = prim[tuple(np.round(p.down, 9) + 0.0)]
        assert p.height == pytest.approx(q.height, abs=TIGHT)
        assert p.probability == pytest.approx(q.probability, abs=PROB_ATOL)
    # A non-convex mesh rests on faces of its hull; the poses touch the plane.
    ell = MeshObject.from_arrays(*l_mesh)
    for p in resting_poses(ell):
        world = quat_rotate(np.asarray(p.quat), ell.vertices)
        assert world[:, 2].min() + p.height == pytest.approx(0.0, abs=TIGHT)


@pytest.mark.parametrize("name", ["sphere", "cylinder", "box", "prism345"])
def test_sample_resting_poses(name: str) -> None:
    from simplehands.geometry.resting import sample_resting_poses

    obj = make_object(name)
    rests = resting_poses(obj)
    n = 4000
    x, face = sample_resting_poses(obj, n, rng=np.random.default_rng(0))
    assert x.shape == (n, 7) and face.shape == (n,)
    pts = _surface_points(obj)
    # A randomly turned icosphere sits up to r (1 - cos(edge/2)) ~ 3e-5 r above its lowest
    # vertex; the polyhedra are exact.
    tol = 1e-12 if name in POLYHEDRA else 1e-4 * obj.bounding_radius
    for i in range(0, n, 400):
        world = quat_rotate(x[i, 3:], pts) + x[i, :3]
        assert world[:, 2].min() == pytest.approx(0.0, abs=tol)
    # Face frequencies follow the probabilities (binomial standard error <= 0.008).
    freq = np.bincount(face, minlength=len(rests)) / n
    np.testing.assert_allclose(freq, [r.probability for r in rests], atol=0.03)
    # Same seed, same draw.
    again, _ = sample_resting_poses(obj, n, rng=np.random.default_rng(0))
    np.testing.assert_array_equal(x, again)
