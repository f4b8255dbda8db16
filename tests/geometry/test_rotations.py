"""Quaternion utilities against scipy's Rotation (which orders quaternions x, y, z, w)."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from simplehands.errors import ParameterError
from simplehands.geometry.rotations import (
    matrix_to_quat,
    quat_angle,
    quat_angle_between,
    quat_between_vectors,
    quat_conjugate,
    quat_from_axis_angle,
    quat_from_rotvec,
    quat_multiply,
    quat_normalize,
    quat_rotate,
    quat_to_axis_angle,
    quat_to_matrix,
    quat_to_rotvec,
    random_quat,
)

#: Double-precision agreement of two exact formulas, a few ulps times a few operations.
TIGHT = 1e-12


def _scipy(q: np.ndarray) -> Rotation:
    return Rotation.from_quat(np.asarray(q)[..., [1, 2, 3, 0]])


def _same_rotation(q1: np.ndarray, q2: np.ndarray, atol: float = TIGHT) -> None:
    # q and -q are the same rotation.
    d = np.minimum(np.linalg.norm(q1 - q2, axis=-1), np.linalg.norm(q1 + q2, axis=-1))
    assert np.all(d < atol), d.max()


@pytest.fixture
def quats() -> np.ndarray:
    return random_quat((5, 7), rng=np.random.default_rng(1))


def test_matrix_matches_scipy(quats: np.ndarray) -> None:
    np.testing.assert_allclose(
        quat_to_matrix(quats),
        _scipy(quats.reshape(-1, 4)).as_matrix().reshape(5, 7, 3, 3),
        atol=TIGHT,
    )


def test_matrix_round_trip(quats: np.ndarray) -> None:
    back = matrix_to_quat(quat_to_matrix(quats))
    _same_rotation(back, quats)
    assert np.all(back[..., 0] >= 0.0)
    # Near-half-turns exercise the other branches of Shepperd's method.
    for axis in np.eye(3):
        q = quat_from_axis_angle(axis, math.pi - 1e-9)
        _same_rotation(matrix_to_quat(quat_to_matrix(q)), q, atol=1e-8)


def test_multiply_matches_scipy(quats: np.ndarray) -> None:
    a, b = quats[0], quats[1]
    got = quat_multiply(a, b)
    ref = (_scipy(a) * _scipy(b)).as_quat()[..., [3, 0, 1, 2]]
    _same_rotation(got, ref)
    np.testing.assert_allclose(
        quat_to_matrix(got), quat_to_matrix(a) @ quat_to_matrix(b), atol=TIGHT
    )


def test_rotate_matches_matrix(quats: np.ndarray) -> None:
    v = np.random.default_rng(2).standard_normal((5, 7, 3))
    ref = np.einsum("...ij,...j->...i", quat_to_matrix(quats), v)
    np.testing.assert_allclose(quat_rotate(quats, v), ref, atol=TIGHT)


def test_rotvec_matches_scipy(quats: np.ndarray) -> None:
    rv = quat_to_rotvec(quats)
    ref = _scipy(quats.reshape(-1, 4)).as_rotvec().reshape(5, 7, 3)
    np.testing.assert_allclose(rv, ref, atol=1e-10)
    _same_rotation(quat_from_rotvec(rv), quats, atol=1e-10)
    # Tiny rotation vectors use a series; compare with scipy there too.
    tiny = np.array([1e-10, -2e-11, 3e-12])
    _same_rotation(quat_from_rotvec(tiny), Rotation.from_rotvec(tiny).as_quat()[[3, 0, 1, 2]])
    np.testing.assert_allclose(quat_to_rotvec(quat_from_rotvec(tiny)), tiny, rtol=1e-8)


def test_axis_angle(quats: np.ndarray) -> None:
    axis, angle = quat_to_axis_angle(quats)
    _same_rotation(quat_from_axis_angle(axis, angle), quats, atol=1e-10)
    np.testing.assert_allclose(
        angle, _scipy(quats.reshape(-1, 4)).magnitude().reshape(5, 7), atol=1e-10
    )
    _, a0 = quat_to_axis_angle(np.array([1.0, 0, 0, 0]))
    assert a0 == 0.0


def test_angle_between_matches_scipy(quats: np.ndarray) -> None:
    a, b = quats[0], quats[1]
    ref = (_scipy(a).inv() * _scipy(b)).magnitude()
    np.testing.assert_allclose(quat_angle_between(a, b), ref, atol=1e-10)
    np.testing.assert_allclose(quat_angle_between(a, -a), 0.0, atol=1e-7)


def test_batch_equals_loop(quats: np.ndarray) -> None:
    b = random_quat((5, 7), rng=np.random.default_rng(3))
    batch = quat_multiply(quats, b)
    loop = np.array([[quat_multiply(quats[i, j], b[i, j]) for j in range(7)] for i in range(5)])
    np.testing.assert_array_equal(batch, loop)
    batch_m = matrix_to_quat(quat_to_matrix(quats))
    loop_m = np.array(
        [[matrix_to_quat(quat_to_matrix(quats[i, j])) for j in range(7)] for i in range(5)]
    )
    np.testing.assert_array_equal(batch_m, loop_m)


def test_between_vectors() -> None:
    rng = np.random.default_rng(4)
    a = rng.standard_normal((50, 3))
    b = rng.standard_normal((50, 3))
    q = quat_between_vectors(a, b)
    an = a / np.linalg.norm(a, axis=1, keepdims=True)
    bn = b / np.linalg.norm(b, axis=1, keepdims=True)
    np.testing.assert_allclose(quat_rotate(q, an), bn, atol=1e-12)
    # The smallest such rotation turns by exactly the angle between the vectors.
    np.testing.assert_allclose(quat_angle(q), np.arccos(np.sum(an * bn, axis=1)), atol=1e-7)
    anti = quat_between_vectors(np.array([0.0, 0, 1]), np.array([0.0, 0, -1]))
    np.testing.assert_allclose(quat_rotate(anti, [0.0, 0, 1]), [0, 0, -1], atol=TIGHT)


def test_random_quat_is_uniform() -> None:
    # Haar measure on SO(3): the rotation angle has density (1 - cos t)/pi on [0, pi],
    # so E[t] = pi/2 + 2/pi and E[R] = 0. n = 20000 gives a standard error ~ 0.005.
    q = random_quat(20000, rng=np.random.default_rng(5))
    np.testing.assert_allclose(np.linalg.norm(q, axis=-1), 1.0, atol=TIGHT)
    t = quat_angle(q)
    assert abs(t.mean() - (math.pi / 2 + 2 / math.pi)) < 0.03
    assert np.abs(quat_to_matrix(q).mean(axis=0)).max() < 0.03
    # The same seed reproduces the draw.
    np.testing.assert_array_equal(q, random_quat(20000, rng=np.random.default_rng(5)))


def test_bad_input() -> None:
    with pytest.raises(ParameterError):
        quat_multiply(np.zeros(3), np.zeros(4))
    with pytest.raises(ParameterError):
        quat_normalize(np.zeros(4))
    with pytest.raises(ParameterError):
        quat_from_axis_angle(np.zeros(3), 1.0)


unit = st.lists(st.floats(-1, 1, allow_nan=False), min_size=4, max_size=4).filter(
    lambda v: np.linalg.norm(v) > 1e-3
)


@settings(max_examples=200, deadline=None)
@given(unit, unit)
def test_group_properties(a: list[float], b: list[float]) -> None:
    qa, qb = quat_normalize(a), quat_normalize(b)
    # q q* = identity; |q1 q2| = 1; (q1 q2)* = q2* q1*.
    _same_rotation(quat_multiply(qa, quat_conjugate(qa)), np.array([1.0, 0, 0, 0]))
    assert abs(np.linalg.norm(quat_multiply(qa, qb)) - 1.0) < TIGHT
    _same_rotation(
        quat_conjugate(quat_multiply(qa, qb)), quat_multiply(quat_conjugate(qb), quat_conjugate(qa))
    )
    # The angle between rotations is a metric: symmetric and zero on the diagonal.
    assert abs(quat_angle_between(qa, qb) - quat_angle_between(qb, qa)) < 1e-9
    _same_rotation(matrix_to_quat(quat_to_matrix(qa)), qa, atol=1e-9)
