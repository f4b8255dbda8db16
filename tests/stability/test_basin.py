"""Basins of attraction of the centred sphere, their areas and rim barriers."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

from simplehands.errors import ParameterError
from simplehands.stability import FingerLayout
from simplehands.stability.basin import (
    basin,
    basin_area_grid,
    basin_area_polar,
    classify_grid,
)
from simplehands.stability.descent import CAPTURED, ESCAPED, capture_region, descend
from simplehands.stability.saddles import GRADIENT_TOL, saddle_points
from simplehands.stability.sphere import (
    SphereGrasp,
    crossover_ratio,
    in_domain,
    potential,
    potential_derivatives,
)

#: Barrier from Newton's saddle vs a 1-D maximization of U along the gap ray:
#: Brent's xtol 1e-10 gives an energy error ~ U'' xtol^2, far below this.
BARRIER_TOL = 1e-9


@pytest.fixture(scope="module")
def large() -> SphereGrasp:
    """r = R with large offsets: a stable centre bounded by three saddles."""
    return SphereGrasp.large_offsets(1.0)


@pytest.fixture(scope="module")
def large_basin(large: SphereGrasp):  # type: ignore[no-untyped-def]
    return basin(large)


def test_unstable_centres_have_empty_basins() -> None:
    rc = crossover_ratio()
    assert rc is not None
    for grasp in (SphereGrasp.large_offsets(0.2), SphereGrasp.large_offsets(rc)):
        result = basin(grasp)
        assert not result.stable
        assert result.area == 0.0 and result.barrier is None
        assert capture_region(grasp) is None


def test_capture_region_is_a_trap(large: SphereGrasp) -> None:
    cap = capture_region(large)
    assert cap is not None and cap.level > 0.0
    phi = np.linspace(0.0, 2 * math.pi, 200)
    for s in np.linspace(0.1, 1.0, 10) * cap.radius:
        pts = s * np.stack([np.cos(phi), np.sin(phi)], -1)
        h = potential_derivatives(large, pts)[2]
        assert np.all(np.linalg.eigvalsh(h) > 0.0)
    ring = cap.radius * np.stack([np.cos(phi), np.sin(phi)], -1)
    assert np.all(potential(large, ring) - cap.u0 >= cap.level * (1 - 1e-12))


def test_descent_batch_equals_one_at_a_time(large: SphereGrasp) -> None:
    rng = np.random.default_rng(3)
    pts = rng.uniform(-0.9, 0.9, size=(40, 2))
    status, final = descend(large, pts)
    for p, s, f in zip(pts, status, final, strict=True):
        s1, f1 = descend(large, p[None])
        assert s1[0] == s
        np.testing.assert_allclose(f1[0], f, atol=1e-12)


def test_every_point_inside_descends_to_the_centre(large: SphereGrasp, large_basin) -> None:  # type: ignore[no-untyped-def]
    rng = np.random.default_rng(11)
    phi = rng.uniform(0.0, 2 * math.pi, 300)
    rim = np.interp(phi, large_basin.phi, large_basin.radius)
    inside = (rng.uniform(0.0, 0.97, 300) * rim)[:, None] * np.stack([np.cos(phi), np.sin(phi)], -1)
    status, _ = descend(large, inside)
    assert np.all(status == CAPTURED)
    # ... and points just past the rim (where it is not the domain's edge) do not.
    outside = (1.03 * rim)[:, None] * np.stack([np.cos(phi), np.sin(phi)], -1)
    keep = in_domain(large, outside)
    status_out, _ = descend(large, outside[keep])
    assert np.all(status_out != CAPTURED)


def test_area_converges_and_two_methods_agree(large: SphereGrasp, large_basin) -> None:  # type: ignore[no-untyped-def]
    # The fixture used the default 48 rays.
    polar = [basin_area_polar(large, n_angles=n)[0] for n in (6, 12, 24)] + [large_basin.area]
    # Each doubling of the rays cuts the change at least in half (trapezoid, O(h^2)
    # away from the rim's kinks).
    steps = np.abs(np.diff(polar))
    assert np.all(steps[1:] < 0.5 * steps[:-1])
    assert steps[-1] < 2e-3
    best = polar[-1]
    ns = (41, 81)
    grid = [basin_area_grid(large, n) for n in ns]
    # Counting grid nodes errs by about (rim length ~ 6 R) x (node spacing) / 2.
    for a, n in zip(grid, ns, strict=True):
        assert abs(a - best) < 6.0 * (2.0 / (n - 1)) / 2
    assert abs(grid[-1] - best) < abs(grid[0] - best)


def test_basin_is_star_shaped_as_assumed(large: SphereGrasp, large_basin) -> None:  # type: ignore[no-untyped-def]
    # The ray bisection assumes each ray leaves the basin once; a grid classification
    # must agree with the polar rim except in a band around it.
    xs = np.linspace(-1.0, 1.0, 61)
    status = classify_grid(large, xs, xs)
    xg, yg = np.meshgrid(xs, xs)
    rho = np.hypot(xg, yg)
    rim = np.interp(np.mod(np.arctan2(yg, xg), 2 * math.pi), large_basin.phi, large_basin.radius)
    band = 0.04
    assert np.all(status[rho < rim - band] == CAPTURED)
    assert np.all(status[rho > rim + band] != CAPTURED)


def test_barrier_is_the_rim_saddle(large: SphereGrasp, large_basin) -> None:  # type: ignore[no-untyped-def]
    assert large_basin.barrier is not None and large_basin.barrier > 0.0
    u0 = float(potential(large, np.zeros(2)))
    assert len(large_basin.saddles) == 3
    for s, e in zip(large_basin.saddles, large_basin.saddle_energies, strict=True):
        u, g, h = potential_derivatives(large, s)
        assert np.hypot(*g) < GRADIENT_TOL
        lam = np.linalg.eigvalsh(h)
        assert lam[0] < 0.0 < lam[1]
        assert e == pytest.approx(float(u) - u0, abs=1e-14)
    assert large_basin.barrier == pytest.approx(min(large_basin.saddle_energies), abs=0)
    # Independently: by the mirror symmetry the saddle in the gap (phi = pi) is the
    # maximum of U along that ray.
    res = minimize_scalar(
        lambda t: -float(potential(large, np.array([-t, 0.0]))),
        bounds=(0.01, 0.9),
        method="bounded",
        options={"xatol": 1e-10},
    )
    assert -res.fun - u0 == pytest.approx(large_basin.barrier, abs=BARRIER_TOL)


def test_saddles_are_three_fold_symmetric(large_basin) -> None:  # type: ignore[no-untyped-def]
    c, s = math.cos(2 * math.pi / 3), math.sin(2 * math.pi / 3)
    rot = np.array([[c, -s], [s, c]])
    pts = large_basin.saddles
    for p in pts:
        q = rot @ p
        assert np.min(np.hypot(*(pts - q).T)) < 1e-7


def test_small_offsets_enlarge_the_basin_and_stabilize_small_spheres() -> None:
    # Sec. 2.2: "small offsets improve the basin of attraction for the large sphere,
    # and can stabilize the grasp even for the small sphere".
    a_large = basin_area_polar(SphereGrasp.large_offsets(1.0), n_angles=8)[0]
    a_small = basin_area_polar(SphereGrasp.small_offsets(1.0, math.pi / 10), n_angles=8)[0]
    assert a_small > a_large
    tiny = basin(SphereGrasp.small_offsets(0.2, math.pi / 10000), n_angles=8)
    assert tiny.stable and tiny.area > 0.0 and tiny.barrier is not None


def test_points_outside_the_domain_have_escaped(large: SphereGrasp) -> None:
    status, _ = descend(large, np.array([[0.0, 1.2], [-1.1, 0.0]]))
    assert np.all(status == ESCAPED)


def test_rejects_asymmetric_hands() -> None:
    layout = FingerLayout(angles=(0.0, 2.0, 4.0))
    with pytest.raises(ParameterError, match="grasp"):
        basin(SphereGrasp(1.0, layout, (1.5, 1.5, 1.5)))


def test_saddle_search_finds_none_at_an_unstable_small_sphere() -> None:
    # Large offsets, r = 0.2: the centre is a maximum and no saddle is near it.
    pts, _, _ = saddle_points(SphereGrasp.large_offsets(0.2))
    assert pts.shape == (0, 2)


@pytest.mark.slow
def test_grid_area_converges_to_the_polar_area(large: SphereGrasp, large_basin) -> None:  # type: ignore[no-untyped-def]
    ns = (41, 81, 161, 241)
    errors = [abs(basin_area_grid(large, n) - large_basin.area) for n in ns]
    for e, n in zip(errors, ns, strict=True):
        assert e < 6.0 * (2.0 / (n - 1)) / 2
    assert errors[-1] < 2e-3


def test_rim_converges_at_second_order_in_the_step(large: SphereGrasp) -> None:
    # Heun-corrected descent: halving the step should cut the area change about
    # fourfold (plain steepest descent only halves it).
    areas = [basin_area_polar(large, n_angles=6, step_fraction=h)[0] for h in (4e-2, 2e-2, 1e-2)]
    d1, d2 = abs(areas[1] - areas[0]), abs(areas[2] - areas[1])
    assert d2 < d1 / 2.5
    assert d2 < 5e-4


def test_descent_crosses_contact_loss_with_small_offsets() -> None:
    # Deflection pi/10000: moving 1e-3 R away from finger 0 already lifts it off the
    # sphere (its spring rests at its offset), so U is piecewise there; the flow must
    # still bring such starts back to the centre.
    from simplehands.stability.sphere_angles import finger_angles

    grasp = SphereGrasp.small_offsets(0.2, math.pi / 10000)
    start = np.array([[-0.01, 0.0], [0.005, 0.008]])
    theta = finger_angles(start, grasp.radius, grasp.layout)
    assert np.all(np.any(grasp.offset_array - theta <= 0.0, axis=-1))  # a finger is off
    status, _ = descend(grasp, start)
    assert np.all(status == CAPTURED)


def test_results_are_read_only(large_basin) -> None:  # type: ignore[no-untyped-def]
    with pytest.raises(ValueError, match="read-only"):
        large_basin.radius[0] = 0.0


def test_rim_agrees_with_an_adaptive_ode_solver(large: SphereGrasp, large_basin) -> None:  # type: ignore[no-untyped-def]
    # A second method: integrate dx/dt = -grad U with scipy's RK45 at tight
    # tolerance from just inside and just outside the rim found by the descent.
    from scipy.integrate import solve_ivp

    cap = capture_region(large)
    assert cap is not None

    def flow(_t: float, x: np.ndarray) -> np.ndarray:
        return -potential_derivatives(large, x)[1]

    def arrived(_t: float, x: np.ndarray) -> float:
        return float(np.hypot(*x) - 0.5 * cap.radius)

    def left(_t: float, x: np.ndarray) -> float:
        return 1.0 if bool(in_domain(large, x)) else -1.0

    arrived.terminal = True  # type: ignore[attr-defined]
    left.terminal = True  # type: ignore[attr-defined]
    for phi in (0.3, 0.7, math.pi):
        rim = float(np.interp(phi, large_basin.phi, large_basin.radius))
        for factor, expected in ((0.98, True), (1.02, False)):
            x0 = factor * rim * np.array([math.cos(phi), math.sin(phi)])
            sol = solve_ivp(flow, (0.0, 200.0), x0, events=(arrived, left), rtol=1e-9, atol=1e-12)
            assert (sol.t_events[0].size > 0) is expected
