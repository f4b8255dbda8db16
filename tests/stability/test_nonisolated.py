"""The sliding prism: a path of equilibria with a zero Hessian eigenvalue along it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from simplehands.errors import ParameterError
from simplehands.geometry.polygon import ConvexPolygon
from simplehands.stability.nonisolated import (
    balanced_entry,
    sliding_prism,
    trace_path,
)
from simplehands.stability.prism import PrismGrasp, evaluate
from simplehands.stability.prism_minima import descend

#: Gradient and the null eigenvalue vanish to round-off (U ~ 0.1).
ROUNDOFF = 1e-12


def test_force_balance_equation() -> None:
    # g(s) = (pi/2 - atan(s/h)) h / (h^2 + s^2): two fingers pushing edge A with
    # |n . u| = 1/2 balance one pushing edge B head on when 4 g(s_A) = g(s_B).
    h = 1.0
    s_a = 3.0
    s_b = balanced_entry(s_a, h)

    def g(s: float) -> float:
        return (math.pi / 2 - math.atan(s / h)) * h / (h * h + s * s)

    assert 4 * g(s_a) == pytest.approx(g(s_b), rel=1e-12)
    assert 0 < s_b < s_a


def test_the_predicted_path_is_a_path_of_equilibria() -> None:
    sp = sliding_prism()
    base = evaluate(sp.grasp, sp.q0)
    for lam in np.linspace(-0.99, 0.99, 9) * sp.half_length:
        st = evaluate(sp.grasp, sp.q0 + lam * sp.tangent)
        assert st.smooth and np.all(st.contact)
        assert np.linalg.norm(st.grad) < ROUNDOFF
        np.testing.assert_allclose(st.theta, base.theta, atol=ROUNDOFF)
        w, v = np.linalg.eigh(st.hess)
        assert abs(w[0]) < ROUNDOFF and w[1] > 0.1
        assert abs(v[:, 0] @ sp.tangent) == pytest.approx(1.0, abs=1e-12)
    # Beyond the end the contact leaves edge A: fingers meet a vertex or another edge.
    st = evaluate(sp.grasp, sp.q0 + 1.05 * sp.half_length * sp.tangent)
    assert np.linalg.norm(st.grad) > 1e-6 or not st.smooth


def test_continuation_finds_the_same_path() -> None:
    sp = sliding_prism()
    path = trace_path(sp.grasp, sp.q0, step=0.05)
    assert path.grad_norm.max() < ROUNDOFF
    assert np.abs(path.eigenvalues[:, 0]).max() < ROUNDOFF
    assert path.null_alignment.min() == pytest.approx(1.0, abs=1e-9)
    # Straight along the tangent, psi fixed, and as long as predicted (to one step).
    rel = path.q - sp.q0
    cross = rel[:, :2] @ np.array([-sp.tangent[1], sp.tangent[0]])
    np.testing.assert_allclose(cross, 0.0, atol=1e-9)
    np.testing.assert_allclose(path.q[:, 2], 0.0, atol=1e-9)
    length = path.arclength[-1] - path.arclength[0]
    assert 2 * sp.half_length - 0.1 <= length <= 2 * sp.half_length + 1e-9


def test_tilting_edge_b_breaks_the_path() -> None:
    # The parallel edges are what makes the path: tilt B by 3 degrees about its
    # middle and the former equilibrium is not one any more; descent from it slides
    # along the old path until a finger slips off (no grasp).
    sp = sliding_prism()
    v = sp.grasp.polygon.vertices.copy()
    centre = 0.5 * (v[2] + v[3])
    c, s = math.cos(math.radians(3)), math.sin(math.radians(3))
    v[2:] = (v[2:] - centre) @ np.array([[c, s], [-s, c]]) + centre
    tilted = ConvexPolygon(v)
    g = PrismGrasp(tilted, sp.grasp.height, sp.grasp.layout, sp.grasp.offsets)
    q0 = np.r_[sp.q0[:2] + tilted.centroid, 0.0]  # same placement, re-centred body frame
    st = evaluate(g, q0)
    assert np.all(st.contact) and np.linalg.norm(st.grad) > 1e-3
    q, _ = descend(g, q0[None, :])
    assert not np.all(evaluate(g, q[0]).contact)


def test_rejects_bad_geometry() -> None:
    with pytest.raises(ParameterError, match="half_length"):
        sliding_prism(half_length=0.5)
    with pytest.raises(ParameterError, match="s_a"):
        sliding_prism(s_a=5.0)
