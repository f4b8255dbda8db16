"""The mug of Sec. 3: exact convex parts, mass properties, resting classes, catalog."""

from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh
from scipy.spatial import ConvexHull

from simplehands.errors import ParameterError
from simplehands.geometry import make_object, object_from_dict, resting_poses
from simplehands.geometry.mug import MUG_CLASSES, Mug, convex_mass_properties, mug_class

#: Independent mass properties (trimesh's of the parts' hulls) agree to rounding.
MASS_RTOL = 1e-9


def test_catalog_and_dict_round_trip() -> None:
    mug = make_object("mug", height=0.09)
    assert isinstance(mug, Mug) and mug.height == 0.09
    assert object_from_dict(mug.to_dict()) == mug
    with pytest.raises(ParameterError, match="wall"):
        Mug(wall=0.02)
    with pytest.raises(ParameterError, match="size"):
        make_object("mug", size=(1, 2, 3))


def test_parts_are_convex_and_tile_without_overlap() -> None:
    mug = Mug()
    shapes = mug.shapes()
    assert len(shapes) == mug.n_wall + 1 + mug.n_handle
    for s in shapes:
        # Every vertex is on its part's hull: the part is its own convex hull.
        hull = ConvexHull(s.vertices)
        assert len(hull.vertices) == len(s.vertices)
    # The exact volume of the polygonal mug: frustum shells and the bottom frustum,
    # from the closed form of a frustum of regular n-gons (area = n/2 r^2 sin(2 pi/n)).
    n, h, t = mug.n_wall, mug.height, mug.wall
    k = 0.5 * n * math.sin(2 * math.pi / n)

    def frustum(r0: float, r1: float, height: float) -> float:
        return k * height * (r0 * r0 + r0 * r1 + r1 * r1) / 3.0

    ro0, ro1 = mug.bottom_radius, mug.top_radius
    ri0, ri1 = ro0 - t, ro1 - t
    ri_t = ri0 + (ri1 - ri0) * t / h
    cup = frustum(ro0, ro1, h) - frustum(ri0, ri1, h) + frustum(ri0, ri_t, t)
    handle = sum(convex_mass_properties(s.vertices)[0] for s in shapes[n + 1 :])
    assert math.isclose(mug.volume, cup + handle, rel_tol=1e-9)


def test_mass_properties_match_trimesh() -> None:
    mug = Mug()
    parts = [trimesh.convex.convex_hull(s.vertices) for s in mug.shapes()]
    mesh = trimesh.util.concatenate(parts)
    mesh.density = mug.density
    assert math.isclose(mesh.mass, mug.mass, rel_tol=MASS_RTOL)
    np.testing.assert_allclose(mesh.center_mass, mug.com, atol=1e-12)
    np.testing.assert_allclose(mesh.moment_inertia, mug.inertia, rtol=1e-9, atol=1e-15)
    # The handle pulls the centre of mass off the axis toward +x.
    assert mug.axis_point[0] < 0.0


def test_resting_poses_have_the_three_classes() -> None:
    rests = resting_poses(Mug())
    labels = [r.label for r in rests]
    assert set(labels) == set(MUG_CLASSES)
    assert labels.count("side") >= 3  # several on its side
    assert math.isclose(sum(r.probability for r in rests), 1.0, rel_tol=1e-6)
    # Upright rests on the base: its centre of mass sits at the base-to-com height.
    up = next(r for r in rests if r.label == "upright")
    assert math.isclose(up.height, -Mug().axis_point[2], rel_tol=1e-6)
    # The taper: inverted rests on the rim, higher than upright.
    inv = next(r for r in rests if r.label == "inverted")
    assert inv.height > up.height


def test_mug_class_from_the_axis() -> None:
    assert mug_class((1.0, 0.0, 0.0, 0.0)) == "upright"
    assert mug_class((0.0, 1.0, 0.0, 0.0)) == "inverted"
    s = math.sqrt(0.5)
    assert mug_class((s, s, 0.0, 0.0)) == "side"
