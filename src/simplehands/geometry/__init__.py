"""Shapes, poses, symmetry groups and convex sections (numpy/scipy only).

trimesh and coacd are imported lazily inside :mod:`simplehands.geometry.mesh`.
"""

from simplehands.geometry.catalog import make_object, object_from_dict, parse_object_counts
from simplehands.geometry.mesh import MeshObject
from simplehands.geometry.objects import (
    PLASTIC_DENSITY,
    Box,
    Capsule,
    Cylinder,
    ObjectSpec,
    Prism,
    Sphere,
)
from simplehands.geometry.polygon import ConvexPolygon
from simplehands.geometry.poses import (
    canonical_pose,
    canonical_quat,
    make_pose,
    pose_compose,
    pose_error,
    pose_invert,
    rotation_distance,
)
from simplehands.geometry.resting import (
    RestingPose,
    merge_equivalent,
    resting_poses,
    sample_resting_poses,
)
from simplehands.geometry.section import (
    RayEntry,
    edge_normals,
    enclosing_radius,
    ray_entry,
    support,
)
from simplehands.geometry.shapes import Shape
from simplehands.geometry.symmetry import SymmetryGroup, box_symmetry, prism_symmetry

__all__ = [
    "PLASTIC_DENSITY",
    "Box",
    "Capsule",
    "ConvexPolygon",
    "Cylinder",
    "MeshObject",
    "ObjectSpec",
    "Prism",
    "RayEntry",
    "RestingPose",
    "Shape",
    "Sphere",
    "SymmetryGroup",
    "box_symmetry",
    "canonical_pose",
    "canonical_quat",
    "edge_normals",
    "enclosing_radius",
    "make_object",
    "make_pose",
    "merge_equivalent",
    "object_from_dict",
    "parse_object_counts",
    "pose_compose",
    "pose_error",
    "pose_invert",
    "prism_symmetry",
    "ray_entry",
    "resting_poses",
    "rotation_distance",
    "sample_resting_poses",
    "support",
]
