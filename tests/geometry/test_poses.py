"""Poses, and pose comparison modulo symmetry against brute force over the group."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from simplehands.geometry import SymmetryGroup, box_symmetry, make_object, prism_symmetry
from simplehands.geometry.poses import (
    IDENTITY_POSE,
    canonical_pose,
    canonical_quat,
    make_pose,
    pose_apply,
    pose_compose,
    pose_error,
    pose_from_matrix,
    pose_invert,
    pose_to_matrix,
    rotation_distance,
)
from simplehands.geometry.rotations import (
    quat_angle_between,
    quat_from_axis_angle,
    quat_multiply,
    random_quat,
)

TIGHT = 1e-12
#: Canonical representatives of equivalent rotations agree to rounding (~1e-15) except
#: where the closed forms lose precision near ties; 1e-9 is far below any real gap.
CANON_ATOL = 1e-9

GROUPS = {
    "trivial": SymmetryGroup.trivial(),
    "box D2": box_symmetry((0.04, 0.03, 0.02)),
    "cube O": box_symmetry((0.03, 0.03, 0.03)),
    "hexagon D6": make_object(
        "prism:0.02,0;0.01,0.017320508075688773;-0.01,0.017320508075688773;-0.02,0;-0.01,-0.017320508075688773;0.01,-0.017320508075688773"
    ).symmetry,
    "cylinder": SymmetryGroup.so2((0.0, 0.0, 1.0), flip=True),
    "so2 no flip": SymmetryGroup.so2((0.0, 1.0, 1.0), flip=False),
    "sphere": SymmetryGroup.so3(),
}


def _random_poses(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return make_pose(rng.uniform(-0.1, 0.1, (n, 3)), random_quat(n, rng=rng))


def _random_elements(group: SymmetryGroup, n: int, rng: np.random.Generator) -> np.ndarray:
    """n random elements of the group (quaternions)."""
    if group.continuous == "so3":
        return random_quat(n, rng=rng)
    base = group.quats[rng.integers(0, group.quats.shape[0], n)]
    if group.continuous == "so2":
        assert group.axis is not None
        spin = quat_from_axis_angle(
            np.broadcast_to(group.axis, (n, 3)), rng.uniform(0, 2 * math.pi, n)
        )
        return quat_multiply(base, spin)
    return base


def test_compose_invert_matrix() -> None:
    a, b = _random_poses(20, 0), _random_poses(20, 1)
    np.testing.assert_allclose(
        pose_to_matrix(pose_compose(a, b)), pose_to_matrix(a) @ pose_to_matrix(b), atol=TIGHT
    )
    ident = pose_compose(a, pose_invert(a))
    np.testing.assert_allclose(ident[:, :3], 0.0, atol=TIGHT)
    np.testing.assert_allclose(np.abs(ident[:, 3]), 1.0, atol=TIGHT)
    back = pose_from_matrix(pose_to_matrix(a))
    d, ang = pose_error(back, a)
    assert d.max() < TIGHT and ang.max() < 1e-7
    p = np.random.default_rng(2).standard_normal((20, 3))
    hom = np.concatenate([p, np.ones((20, 1))], axis=1)
    np.testing.assert_allclose(
        pose_apply(a, p), np.einsum("nij,nj->ni", pose_to_matrix(a), hom)[:, :3], atol=TIGHT
    )
    np.testing.assert_array_equal(make_pose([0, 0, 0], [1, 0, 0, 0]), IDENTITY_POSE)


@pytest.mark.parametrize("name", list(GROUPS))
def test_error_matches_brute_force(name: str) -> None:
    group = GROUPS[name]
    a, b = _random_poses(30, 3), _random_poses(30, 4)
    dist, ang = pose_error(a, b, group)
    np.testing.assert_allclose(dist, np.linalg.norm(a[:, :3] - b[:, :3], axis=1), atol=TIGHT)
    # Brute force: minimise the plain angle over a fine sample of the group.
    n_grid = 2000
    elems = group.sample(n_grid)
    qb_g = quat_multiply(b[:, None, 3:], elems[None])  # (30, m, 4)
    brute = quat_angle_between(a[:, None, 3:], qb_g).min(axis=1)
    if group.continuous == "none":
        np.testing.assert_allclose(ang, brute, atol=1e-7)
    elif group.continuous == "so2":
        # The grid misses the optimum by at most half a step; the angle is Lipschitz-1.
        assert np.all(ang <= brute + 1e-9)
        assert np.all(brute - ang <= math.pi / n_grid + 1e-9)
    else:
        np.testing.assert_allclose(ang, 0.0)
    # Zero error for a symmetric copy; equal to the plain angle for the trivial group.
    g = _random_elements(group, 30, np.random.default_rng(5))
    copy = make_pose(a[:, :3], quat_multiply(a[:, 3:], g))
    _, ang0 = pose_error(a, copy, group)
    assert ang0.max() < 1e-6
    if group.is_trivial:
        np.testing.assert_allclose(ang, quat_angle_between(a[:, 3:], b[:, 3:]), atol=TIGHT)


@pytest.mark.parametrize("name", list(GROUPS))
def test_canonical_quat(name: str) -> None:
    group = GROUPS[name]
    rng = np.random.default_rng(6)
    q = random_quat(200, rng=rng)
    g = _random_elements(group, 200, rng)
    c1 = canonical_quat(q, group)
    c2 = canonical_quat(quat_multiply(q, g), group)
    np.testing.assert_allclose(c1, c2, atol=CANON_ATOL)
    # The representative is in the class, and canonicalising is idempotent.
    assert rotation_distance(q, c1, group).max() < 1e-6
    np.testing.assert_allclose(canonical_quat(c1, group), c1, atol=CANON_ATOL)
    # Batch equals loop.
    loop = np.array([canonical_quat(qi, group) for qi in q[:10]])
    np.testing.assert_allclose(c1[:10], loop, atol=0.0)


def test_canonical_ties_are_broken_consistently() -> None:
    # Axis-aligned resting poses tie exactly: Rz(90) and Rz(270) are the same box pose.
    box = box_symmetry((0.04, 0.03, 0.02))
    z = np.array([0.0, 0.0, 1.0])
    q90, q270 = quat_from_axis_angle(z, math.pi / 2), quat_from_axis_angle(z, 3 * math.pi / 2)
    np.testing.assert_allclose(canonical_quat(q90, box), canonical_quat(q270, box), atol=CANON_ATOL)
    cyl = GROUPS["cylinder"]
    x = np.array([1.0, 0.0, 0.0])
    side_a, side_b = quat_from_axis_angle(x, math.pi / 2), quat_from_axis_angle(x, -math.pi / 2)
    np.testing.assert_allclose(
        canonical_quat(side_a, cyl), canonical_quat(side_b, cyl), atol=CANON_ATOL
    )


def test_canonical_pose_keeps_position() -> None:
    a = _random_poses(5, 7)
    c = canonical_pose(a, GROUPS["box D2"])
    np.testing.assert_array_equal(c[:, :3], a[:, :3])
    d, ang = pose_error(a, c, GROUPS["box D2"])
    assert d.max() == 0.0 and ang.max() < 1e-6


def test_prism_group_in_pose_error() -> None:
    # The 3-4-5 prism has no symmetry: turning it over is a different pose.
    g = prism_symmetry(make_object("prism345").polygon.vertices)  # type: ignore[attr-defined]
    flip = make_pose([0, 0, 0], quat_from_axis_angle(np.array([1.0, 0, 0]), math.pi))
    _, ang = pose_error(IDENTITY_POSE, flip, g)
    assert ang == pytest.approx(math.pi)


@settings(max_examples=60, deadline=None)
@given(
    name=st.sampled_from(["trivial", "box D2", "cube O", "hexagon D6", "cylinder", "so2 no flip"]),
    seed=st.integers(0, 100_000),
)
def test_distance_modulo_symmetry_is_a_metric(name: str, seed: int) -> None:
    # The distance between classes {R g} is a metric on the quotient: symmetric, zero on
    # the diagonal, and obeying the triangle inequality.
    group = GROUPS[name]
    q = random_quat(3, rng=np.random.default_rng(seed))
    d01 = rotation_distance(q[0], q[1], group)
    d12 = rotation_distance(q[1], q[2], group)
    d02 = rotation_distance(q[0], q[2], group)
    assert d01 == pytest.approx(rotation_distance(q[1], q[0], group), abs=1e-9)
    assert rotation_distance(q[0], q[0], group) < 1e-6
    assert d02 <= d01 + d12 + 1e-9


@settings(max_examples=60, deadline=None)
@given(seed=st.integers(0, 100_000))
def test_compose_is_associative(seed: int) -> None:
    a, b, c = _random_poses(3, seed)
    left = pose_compose(pose_compose(a, b), c)
    right = pose_compose(a, pose_compose(b, c))
    d, ang = pose_error(left, right)
    assert d < 1e-12 and ang < 1e-7
