"""Resting (stable) orientations of an object on a horizontal plane, with probabilities.

Each :class:`RestingPose` is one face the object can lie on: the orientation ``R_WO``
(object in a world whose plane is z = 0, gravity -z), the height of the object origin
above the plane, and the quasi-static probability of landing on that face when dropped
in a uniformly random orientation. Any yaw about world z and any (x, y) give the same
rest; the grasp-table samplers add those.

Probabilities follow the quasi-static model of parts-feeding work (the paper's roots in
parts orienting, Sec. 1.2): the downward direction in the object frame is uniform on
the sphere; the face hit by the ray from the centre of mass in that direction is where
the object first settles, so each face collects the solid angle it subtends at the com
/ 4 pi. A face whose com projection falls outside it is unstable and tips over the edge
the projection lies beyond, handing its probability to the neighbouring face. For
meshes trimesh's ``compute_stable_poses`` applies the same model to the convex hull.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from simplehands.geometry.objects import Box, Capsule, Cylinder, ObjectSpec, Prism, Sphere
from simplehands.geometry.rotations import quat_between_vectors, quat_from_axis_angle, quat_rotate
from simplehands.geometry.symmetry import SymmetryGroup

FloatArray = NDArray[np.float64]

DOWN = np.array([0.0, 0.0, -1.0])

#: A com projection closer than this (relative to the face size) to an edge counts as
#: on it: such a face is a limit case (an equilibrium that is not strictly stable) and is
#: treated as unstable, so no pose of zero basin is reported.
EDGE_RTOL = 1e-9


@dataclass(frozen=True, slots=True)
class RestingPose:
    """One resting face of an object on the plane z = 0.

    Parameters
    ----------
    quat : (4,) float
        Orientation ``R_WO`` (w, x, y, z) putting this face down.
    height : float, m
        Height of the object origin above the plane.
    probability : float
        Quasi-static probability of this rest (``nan`` if unknown).
    label : str
        Which face (``"side"``, ``"end +z"``, ``"face -x"``, ``"cap -z"``, ``"side 2"``).
    """

    quat: tuple[float, float, float, float]
    height: float
    probability: float
    label: str

    @property
    def down(self) -> FloatArray:
        """(3,) float: the world -z direction seen in the object frame (the face normal)."""
        q = np.asarray(self.quat)
        conj = q * np.array([1.0, -1.0, -1.0, -1.0])
        return np.asarray(quat_rotate(conj, DOWN))


def _pose(normal: FloatArray, height: float, prob: float, label: str) -> RestingPose:
    """The rest with the outward face normal ``normal`` (object frame) pointing down."""
    q = quat_between_vectors(normal, DOWN)
    return RestingPose((float(q[0]), float(q[1]), float(q[2]), float(q[3])), height, prob, label)


def solid_angle_polygon(vertices: FloatArray, point: FloatArray) -> float:
    """Solid angle (sr) subtended at ``point`` by a planar convex polygon ``(n, 3)``.

    A fan of triangles, each by the formula of Van Oosterom and Strackee (1983):
    ``tan(omega/2) = a.(b x c) / (|a||b||c| + (a.b)|c| + (a.c)|b| + (b.c)|a|)``.
    """
    r = vertices - point
    total = 0.0
    for i in range(1, r.shape[0] - 1):
        a, b, c = r[0], r[i], r[i + 1]
        la, lb, lc = (float(np.linalg.norm(x)) for x in (a, b, c))
        num = float(np.dot(a, np.cross(b, c)))
        den = la * lb * lc + float(a @ b) * lc + float(a @ c) * lb + float(b @ c) * la
        total += 2.0 * math.atan2(abs(num), den)
    return total


def _box_poses(box: Box) -> tuple[RestingPose, ...]:
    half = 0.5 * np.asarray(box.size)
    out = []
    for axis in range(3):
        u, v = [k for k in range(3) if k != axis]
        for sign in (1.0, -1.0):
            n = np.zeros(3)
            n[axis] = sign
            corners = np.array([[su, sv] for su, sv in ((1, 1), (-1, 1), (-1, -1), (1, -1))])
            face = np.zeros((4, 3))
            face[:, axis] = sign * half[axis]
            face[:, u] = corners[:, 0] * half[u]
            face[:, v] = corners[:, 1] * half[v]
            prob = solid_angle_polygon(face, np.zeros(3)) / (4 * math.pi)
            label = f"face {'+' if sign > 0 else '-'}{'xyz'[axis]}"
            out.append(_pose(n, float(half[axis]), prob, label))
    return tuple(out)


def _cylinder_poses(cyl: Cylinder) -> tuple[RestingPose, ...]:
    h = 0.5 * cyl.length
    # Rays from the com within the cone of half-angle alpha (tan alpha = r / h) about
    # the axis hit an end cap: each cap collects (1 - cos alpha) / 2 of the sphere.
    cos_a = h / math.hypot(cyl.radius, h)
    return (
        _pose(np.array([0.0, -1.0, 0.0]), cyl.radius, cos_a, "side"),
        _pose(np.array([0.0, 0.0, -1.0]), h, 0.5 * (1.0 - cos_a), "end -z"),
        _pose(np.array([0.0, 0.0, 1.0]), h, 0.5 * (1.0 - cos_a), "end +z"),
    )


def _prism_poses(prism: Prism) -> tuple[RestingPose, ...]:
    v2 = prism.polygon.vertices
    n = v2.shape[0]
    hz = 0.5 * prism.height
    verts = prism.vertices
    bottom, top = verts[:n], verts[n:]
    origin = np.zeros(3)
    caps = [
        ("cap -z", np.array([0.0, 0.0, -1.0]), bottom[::-1], hz),
        ("cap +z", np.array([0.0, 0.0, 1.0]), top, hz),
    ]
    probs = {label: solid_angle_polygon(face, origin) / (4 * math.pi) for label, _, face, _ in caps}
    # Side i is the rectangle over edge (v_i, v_{i+1}); its outward normal is the edge
    # direction turned clockwise (the polygon is counter-clockwise).
    side_prob = np.zeros(n)
    normals, dists, target = [], [], list(range(n))
    for i in range(n):
        j = (i + 1) % n
        e = v2[j] - v2[i]
        length = float(np.linalg.norm(e))
        normal2 = np.array([e[1], -e[0]]) / length
        normals.append(np.array([normal2[0], normal2[1], 0.0]))
        dists.append(float(normal2 @ v2[i]))
        face = np.array([bottom[i], bottom[j], top[j], top[i]])
        side_prob[i] = solid_angle_polygon(face, origin) / (4 * math.pi)
        # The com (the origin) projects onto the edge line at parameter t along it; the
        # side is stable iff 0 < t < 1, else it tips about the vertical edge at v_i
        # (t <= 0) onto side i-1, or at v_{i+1} (t >= 1) onto side i+1.
        t = float(-(v2[i] @ e)) / length**2
        if t <= EDGE_RTOL:
            target[i] = (i - 1) % n
        elif t >= 1.0 - EDGE_RTOL:
            target[i] = j
    # Follow tipping chains to a stable side (a convex polygon always has one: the
    # side nearest the centroid is stable, so the chains end).
    final = []
    for i in range(n):
        k, steps = i, 0
        while target[k] != k and steps <= n:
            k, steps = target[k], steps + 1
        final.append(k)
    gathered = np.zeros(n)
    for i in range(n):
        gathered[final[i]] += side_prob[i]
    out = [_pose(nz, h, probs[label], label) for label, nz, _, h in caps]
    out += [
        _pose(normals[i], dists[i], float(gathered[i]), f"side {i}")
        for i in range(n)
        if final[i] == i
    ]
    return tuple(out)


def _mesh_poses(obj: ObjectSpec) -> tuple[RestingPose, ...]:
    from simplehands.geometry.mesh import MeshObject
    from simplehands.geometry.rotations import matrix_to_quat

    assert isinstance(obj, MeshObject)
    import trimesh

    mesh = obj.to_trimesh()
    transforms, probs = trimesh.poses.compute_stable_poses(mesh, center_mass=np.zeros(3))
    out = []
    for k, (t, p) in enumerate(zip(transforms, probs, strict=True)):
        q = matrix_to_quat(np.asarray(t)[:3, :3])
        out.append(
            RestingPose(
                (float(q[0]), float(q[1]), float(q[2]), float(q[3])),
                float(t[2, 3]),
                float(p),
                f"hull face {k}",
            )
        )
    return tuple(out)


def resting_poses(obj: ObjectSpec) -> tuple[RestingPose, ...]:
    """The resting faces of ``obj`` on a horizontal plane (see the module docstring).

    Sphere: one pose (any orientation rests; height r). Cylinder: on its side and on
    either end. Box: its six faces. Capsule: on its side only (on a hemispherical end
    the com is above the centre of curvature, an unstable equilibrium). Prism: both caps
    and every side whose com projection lies inside it. Mesh: trimesh's stable poses of
    the convex hull.
    """
    if isinstance(obj, Sphere):
        return (RestingPose((1.0, 0.0, 0.0, 0.0), obj.radius, 1.0, "any"),)
    if isinstance(obj, Cylinder):
        return _cylinder_poses(obj)
    if isinstance(obj, Capsule):
        q = quat_from_axis_angle(np.array([1.0, 0.0, 0.0]), math.pi / 2)
        return (
            RestingPose(
                (float(q[0]), float(q[1]), float(q[2]), float(q[3])), obj.radius, 1.0, "side"
            ),
        )
    if isinstance(obj, Box):
        return _box_poses(obj)
    if isinstance(obj, Prism):
        return _prism_poses(obj)
    own = getattr(obj, "resting_poses", None)  # objects that know their rests (the mug)
    if callable(own):
        return tuple(own())
    return _mesh_poses(obj)


def merge_equivalent(
    poses: tuple[RestingPose, ...], symmetry: SymmetryGroup, *, atol: float = 1e-6
) -> tuple[RestingPose, ...]:
    """One pose per class of rests equivalent under the object's symmetry and world yaw.

    Two rests are equivalent iff their down directions ``d`` (object frame) are related
    by a symmetry: ``d2 = g d1``. The first pose of each class is kept and the class's
    probabilities are summed.
    """
    if symmetry.continuous == "so3":
        return (
            RestingPose(
                poses[0].quat,
                poses[0].height,
                math.fsum(p.probability for p in poses),
                poses[0].label,
            ),
        )
    kept: list[RestingPose] = []
    sums: list[float] = []
    for p in poses:
        for k, r in enumerate(kept):
            if symmetry.continuous == "so2":
                same = _same_so2(p.down, r.down, symmetry, atol)
            else:
                images = quat_rotate(symmetry.quats, p.down)
                same = bool(np.min(np.linalg.norm(images - r.down, axis=1)) < atol)
            if same:
                sums[k] += p.probability
                break
        else:
            kept.append(p)
            sums.append(p.probability)
    return tuple(RestingPose(r.quat, r.height, s, r.label) for r, s in zip(kept, sums, strict=True))


def _same_so2(d1: FloatArray, d2: FloatArray, symmetry: SymmetryGroup, atol: float) -> bool:
    """For SO(2) about e: d1 ~ d2 iff their components along e agree (up to the flip)."""
    assert symmetry.axis is not None
    e = np.asarray(symmetry.axis)
    a, b = float(d1 @ e), float(d2 @ e)
    return abs(a - b) < atol or (symmetry.has_flip and abs(a + b) < atol)


def sample_resting_poses(
    obj: ObjectSpec,
    n: int,
    *,
    rng: np.random.Generator,
    poses: tuple[RestingPose, ...] | None = None,
) -> tuple[FloatArray, NDArray[np.intp]]:
    """Random rests on the plane z = 0: a face drawn by its probability, a uniform yaw.

    Parameters
    ----------
    obj : ObjectSpec
    n : int
        How many.
    rng : numpy.random.Generator
    poses : tuple of RestingPose, optional
        Precomputed ``resting_poses(obj)`` (meshes are slow to analyse).

    Returns
    -------
    X_WO : (n, 7) float
        Object poses at (0, 0, height), yaw about world z uniform in [0, 2 pi). For a
        sphere, whose every orientation rests, the orientation is uniform on SO(3).
    face : (n,) int
        Index into ``poses`` of each draw.
    """
    from simplehands.errors import check_int_range
    from simplehands.geometry.rotations import quat_multiply, random_quat

    check_int_range("n", n, 0)
    rests = resting_poses(obj) if poses is None else poses
    p = np.array([r.probability for r in rests], dtype=np.float64)
    if not np.all(np.isfinite(p)) or p.sum() <= 0:
        p = np.ones(len(rests))  # unknown probabilities: every face alike
    face = rng.choice(len(rests), size=n, p=p / p.sum())
    base = np.array([r.quat for r in rests])[face]
    height = np.array([r.height for r in rests])[face]
    if isinstance(obj, Sphere):
        quat = random_quat(n, rng=rng)
    else:
        yaw = rng.uniform(0.0, 2.0 * math.pi, n)
        spin = quat_from_axis_angle(np.broadcast_to([0.0, 0.0, 1.0], (n, 3)), yaw)
        quat = quat_multiply(spin, base)  # yaw applied in the world frame, after the rest
    pos = np.column_stack([np.zeros(n), np.zeros(n), height])
    return np.concatenate([pos, quat], axis=1), np.asarray(face, dtype=np.intp)
