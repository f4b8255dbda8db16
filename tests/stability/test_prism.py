"""Prism potential: exact derivatives, geometry by hand, symmetry, and the Fig. 9 minima."""

from __future__ import annotations

import math

import numpy as np
import pytest

from simplehands.errors import ParameterError
from simplehands.geometry.polygon import ConvexPolygon
from simplehands.stability.layout import FingerLayout
from simplehands.stability.prism import (
    LARGE_OFFSET,
    PrismGrasp,
    evaluate,
    mirror_configuration,
    potential,
    rotate_configuration,
)
from simplehands.stability.prism_minima import (
    find_minima,
    mirror_pairs,
    sample_starts,
)

#: Central differences with step 1e-5 on smooth O(1) functions (see test_section).
FD_STEP = 1e-5
FD_TOL = 1e-7
#: The hand's symmetries map U onto itself up to round-off.
SYMMETRY_TOL = 1e-12
#: Minima: Newton stops at |grad| < 1e-8; rotated copies agree to that over the
#: Hessian's smallest eigenvalue (~0.02): ~1e-6 in pose.
POSE_TOL = 1e-5


@pytest.fixture(scope="module")
def grasp() -> PrismGrasp:
    return PrismGrasp(ConvexPolygon.triangle_345())


@pytest.fixture(scope="module")
def search(grasp: PrismGrasp):  # type: ignore[no-untyped-def]
    return find_minima(grasp, rng=np.random.default_rng(2), starts=80)


@pytest.mark.parametrize("face", ["up", "down"])
@pytest.mark.parametrize("offset", [LARGE_OFFSET, 1.3])
def test_gradient_and_hessian_match_finite_differences(
    grasp: PrismGrasp, face: str, offset: float
) -> None:
    from dataclasses import replace

    g = grasp if face == "up" else grasp.flipped()
    g = replace(g, offsets=(offset,) * 3, stiffness=2.0)
    rng = np.random.default_rng(11)
    q = sample_starts(g, 12, rng=rng)
    st = evaluate(g, q)
    for i in np.flatnonzero(st.smooth):
        for k in range(3):
            e = np.zeros(3)
            e[k] = FD_STEP
            sp, sm = evaluate(g, q[i] + e), evaluate(g, q[i] - e)
            if not (sp.smooth and sm.smooth) or np.any(sp.contact != sm.contact):
                continue
            fd = (sp.energy - sm.energy) / (2 * FD_STEP)
            assert st.grad[i, k] == pytest.approx(float(fd), abs=FD_TOL)
            np.testing.assert_allclose(
                st.hess[i, :, k], (sp.grad - sm.grad) / (2 * FD_STEP), atol=FD_TOL
            )


def test_finger_angles_of_a_square_by_hand() -> None:
    # Square of side 2 at the palm centre, R = 4, h = 1.5. Finger 0 (pivot (4, 0))
    # meets the edge x = 1 at s = 3; finger 1 (pivot (-2, 2 sqrt 3), direction
    # (1/2, -sqrt3/2)) meets y = 1 at s = (2 sqrt 3 - 1) / (sqrt 3 / 2), x = -2 + s/2
    # = -0.577 (inside the edge); finger 2 by the mirror symmetry the same.
    sq = ConvexPolygon(np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]]))
    h = 1.5
    g = PrismGrasp(sq, h)
    s1 = (2 * math.sqrt(3) - 1) / (math.sqrt(3) / 2)
    expected = np.arctan2([3.0, s1, s1], h)
    st = evaluate(g, np.zeros(3))
    np.testing.assert_allclose(st.theta, expected, atol=1e-14)
    assert st.energy == pytest.approx(0.5 * np.sum((LARGE_OFFSET - expected) ** 2))


def test_missing_finger_rests_on_palm_and_pivot_under_prism_is_infeasible(
    grasp: PrismGrasp,
) -> None:
    # Far toward finger 0's gap side: finger 1 and 2's rays miss it entirely?
    # Put the prism right over pivot 0: infeasible.
    over = evaluate(grasp, np.array([4.0, 0.0, 0.0]))
    assert not over.feasible and over.energy == np.inf
    # Shifted off the x axis beyond the triangle's reach: finger 0's ray misses it.
    st = evaluate(grasp, np.array([0.0, 3.0, 0.0]))
    assert not st.contact[0] and st.theta[0] == LARGE_OFFSET


def test_finger_on_vertex_is_not_smooth(grasp: PrismGrasp) -> None:
    v = grasp.polygon.vertices
    right = v[np.argmax(v[:, 0])]
    # Put the right-most vertex on finger 0's ray (the x axis) at x = 1.
    q = np.array([1.0 - right[0], -right[1], 0.0])
    st = evaluate(grasp, q)
    assert st.contact[0] and not st.smooth
    assert st.theta[0] == pytest.approx(math.atan2(3.0, 1.0))


def test_symmetries_of_the_potential(grasp: PrismGrasp) -> None:
    q = sample_starts(grasp, 20, rng=np.random.default_rng(4))
    u = potential(grasp, q)
    for k in (1, 2):
        np.testing.assert_allclose(
            potential(grasp, rotate_configuration(q, 2 * math.pi * k / 3)), u, atol=SYMMETRY_TOL
        )
    np.testing.assert_allclose(
        potential(grasp.flipped(), mirror_configuration(q)), u, atol=SYMMETRY_TOL
    )


def test_vectorized_equals_loop(grasp: PrismGrasp) -> None:
    q = sample_starts(grasp, 6, rng=np.random.default_rng(5)).reshape(2, 3, 3)
    batch = evaluate(grasp, q)
    for idx in np.ndindex(2, 3):
        one = evaluate(grasp, q[idx])
        assert batch.energy[idx] == one.energy
        np.testing.assert_array_equal(batch.grad[idx], one.grad)
        np.testing.assert_array_equal(batch.hess[idx], one.hess)


def test_three_wells_up_and_three_flipped(search) -> None:  # type: ignore[no-untyped-def]
    faces = [m.face for m in search.minima]
    assert faces.count("up") == 3 and faces.count("down") == 3
    assert len(search.orbits) == 2 and all(len(o) == 3 for o in search.orbits)
    # Every flipped minimum is the mirror image of a face-up one.
    assert sorted(j for _, j in mirror_pairs(search.minima)) == [3, 4, 5]


def test_minima_are_stationary_and_positive_definite(grasp: PrismGrasp, search) -> None:  # type: ignore[no-untyped-def]
    rng = np.random.default_rng(6)
    for m in search.minima:
        g = grasp if m.face == "up" else grasp.flipped()
        st = evaluate(g, m.q)
        assert m.smooth and st.smooth and np.all(st.contact)
        assert np.linalg.norm(st.grad) < 1e-8
        assert np.linalg.eigvalsh(st.hess)[0] > 1e-3
        # Independently of the Hessian: nothing nearby is lower.
        d = rng.normal(size=(200, 3)) * 1e-3
        assert np.all(potential(g, m.q + d) > m.energy)


def test_rotating_a_minimum_gives_another(search) -> None:  # type: ignore[no-untyped-def]
    for m in search.minima:
        img = rotate_configuration(m.q, 2 * math.pi / 3)
        dist = [
            np.linalg.norm(np.r_[o.q[:2] - img[:2], math.remainder(o.q[2] - img[2], 2 * math.pi)])
            for o in search.minima
            if o.face == m.face
        ]
        assert min(dist) < POSE_TOL


def test_validation() -> None:
    tri = ConvexPolygon.triangle_345()
    with pytest.raises(ParameterError, match="height"):
        PrismGrasp(tri, 0.0)
    with pytest.raises(ParameterError, match="fits between the pivots"):
        PrismGrasp(tri, 1.0, FingerLayout.equally_spaced(3, 2.5))
    with pytest.raises(ParameterError, match="offsets"):
        PrismGrasp(tri, 1.0, offsets=(1.0, 1.0))
    with pytest.raises(ParameterError, match="q"):
        evaluate(PrismGrasp(tri), np.zeros(2))


def test_neighbourhood_check_for_non_smooth_points(grasp: PrismGrasp, search) -> None:  # type: ignore[no-untyped-def]
    from simplehands.stability.prism_minima import _is_local_min

    rng = np.random.default_rng(9)
    m = search.minima[0]
    assert _is_local_min(grasp, m.q, rng=rng)
    # Half-way up the well's wall is not a minimum.
    assert not _is_local_min(grasp, m.q + np.array([0.05, 0.0, 0.0]), rng=rng)
    # A finger on a vertex sits on a ridge of U (min of two smooth branches), never a
    # minimum: the check rejects it.
    v = grasp.polygon.vertices
    right = v[np.argmax(v[:, 0])]
    assert not _is_local_min(grasp, np.array([1.0 - right[0], -right[1], 0.0]), rng=rng)


def test_spec_round_trips_through_a_dict(grasp: PrismGrasp) -> None:
    import json

    for g in (grasp, grasp.flipped()):
        back = PrismGrasp.from_dict(json.loads(json.dumps(g.to_dict())))
        np.testing.assert_array_equal(back.polygon.vertices, g.polygon.vertices)
        assert back.face == g.face and back.layout == g.layout and back.offsets == g.offsets


def test_encoder_triples_are_the_six_permutations(search) -> None:  # type: ignore[no-untyped-def]
    # Rotating by 2 pi / 3 relabels the fingers cyclically; the mirror swaps fingers
    # 1 and 2 (a transposition): the six minima show the six orderings of one triple.
    thetas = np.array([m.theta for m in search.minima])
    np.testing.assert_allclose(
        np.sort(thetas, axis=1), np.sort(thetas[0])[None].repeat(6, 0), atol=1e-8
    )
    orders = {tuple(np.argsort(t)) for t in thetas}
    assert len(orders) == 6


def test_small_offset_finger_rests_short_of_the_prism() -> None:
    # Square as in the hand-derived test: finger 0 would touch at atan2(3, 1.5) =
    # 1.107 rad; with theta_0 = 1.0 it stops at its offset, untouched, no force.
    sq = ConvexPolygon(np.array([[-1.0, -1.0], [1.0, -1.0], [1.0, 1.0], [-1.0, 1.0]]))
    g = PrismGrasp(sq, 1.5, offsets=(1.0, 1.3, 1.3))
    st = evaluate(g, np.zeros(3))
    assert not st.contact[0] and st.theta[0] == 1.0
    assert st.contact[1] and st.contact[2]
    # Only fingers 1 and 2 contribute, and they push symmetrically about the x axis.
    s1 = (2 * math.sqrt(3) - 1) / (math.sqrt(3) / 2)
    assert st.energy == pytest.approx((1.3 - math.atan2(s1, 1.5)) ** 2)
    assert st.grad[1] == pytest.approx(0.0, abs=SYMMETRY_TOL)
