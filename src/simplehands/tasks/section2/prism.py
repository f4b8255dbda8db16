"""Fig. 9 and the end of Sec. 2.3: stable poses of the 3-4-5 prism, a sliding prism.

``reproduce(out_dir)`` finds every stable pose of the 3-4-5 prism (height 1, palm
radius 4, large offsets) face up and turned over, groups them into orbits of the
hand's 3-fold rotation, draws the level surfaces of U(x, y, psi) (``fig9.png``), a
closer view of one well (``fig9_well.png``), and the path of equilibria of the
sliding rectangle prism (``nonisolated.png``).
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import NDArray

from simplehands.stability.prism import PrismGrasp, evaluate

#: Grid of Fig. 9: centroid box half-width (length) and points per axis.
BOX = 1.4
N_XY = 64
N_PSI = 96
#: Contours of the closer view, as fractions of the way from the well's minimum up to
#: the Fig. 9 level.
WELL_LEVELS = (0.02, 0.05, 0.1, 0.2, 0.35, 0.5, 0.7, 1.0)


def energy_grid(
    grasp: PrismGrasp,
    x: NDArray[np.float64],
    y: NDArray[np.float64],
    psi: NDArray[np.float64],
) -> tuple[NDArray[np.float64], NDArray[np.bool_]]:
    """U and "every finger on the prism" on the grid x (nx,) * y (ny,) * psi (npsi,)."""
    q = np.stack(np.meshgrid(x, y, psi, indexing="ij"), axis=-1)
    st = evaluate(grasp, q)
    return st.energy, np.all(st.contact, axis=-1)


def barrier_level(
    energy: NDArray[np.float64],
    all_contact: NDArray[np.bool_],
    seed_index: tuple[int, int, int],
    low: float,
    high: float,
) -> float:
    """Lowest level at which the well around ``seed_index`` stops being a closed well.

    Bisection on the level: the sublevel component containing the well's grid point
    is closed while it stays inside the box and every finger stays on the prism (it
    opens toward a pose where a finger slips off, or merges with another well). A
    grid estimate: resolution-limited by the grid spacing.
    """
    from scipy import ndimage

    def closed(level: float) -> bool:
        lab, _ = ndimage.label(energy < level)
        c = lab[seed_index]
        if c == 0:
            return True
        comp = lab == c
        edge = comp[0].any() or comp[-1].any() or comp[:, 0].any() or comp[:, -1].any()
        return bool(not edge and all_contact[comp].all())

    for _ in range(24):
        mid = 0.5 * (low + high)
        low, high = (mid, high) if closed(mid) else (low, mid)
    return 0.5 * (low + high)


def only_wells(
    energy: NDArray[np.float64],
    seed_indices: list[tuple[int, int, int]],
    level: float,
) -> NDArray[np.float64]:
    """``energy`` with its sublevel set ``< level`` cut down to the wells' components.

    The sublevel set also holds poses where a finger has slipped off the prism (lower
    U, but no grasp: U jumps down there); those points are set to +inf ("above every
    level") so that the level surfaces drawn are the wells' own.
    """
    from scipy import ndimage

    lab, _ = ndimage.label(energy < level)
    keep = np.zeros(energy.shape, dtype=bool)
    for idx in seed_indices:
        if lab[idx]:
            keep |= lab == lab[idx]
    return np.where(keep | (energy >= level), energy, np.inf)


def _nearest(axis: NDArray[np.float64], v: float) -> int:
    return int(np.argmin(np.abs(axis - v)))


def level_surface_figure(
    grasp: PrismGrasp, minima: list[Any]
) -> tuple[Any, dict[str, float], tuple[Any, Any, Any, float]]:
    """Fig. 9: one level surface of U(x, y, psi) around the given (face-up) minima.

    The level is 80 % of the way from the lowest minimum up to its well's barrier
    (grid estimate, :func:`barrier_level`), so each well shows as a closed surface.

    Returns
    -------
    fig : matplotlib Figure
    well : dict
        ``energy``, ``barrier_estimate``, ``depth_estimate``, ``fig9_level``.
    grids : (x, psi, energy, level)
        The grid axes (x is also y), U on it, and the level drawn.
    """
    from simplehands.plots.prism import plot_level_surfaces

    r_max = max((float(np.hypot(m.q[0], m.q[1])) for m in minima), default=1.0)
    box = 1.5 * r_max + 0.4
    x = np.linspace(-box, box, N_XY)
    psi = np.linspace(-math.pi, math.pi, N_PSI)
    energy, all_contact = energy_grid(grasp, x, x, psi)
    if not minima:
        fig = plot_level_surfaces((x, x, psi), energy, [], title="no stable pose found")
        return fig, {}, (x, psi, energy, float("nan"))
    well = min(minima, key=lambda m: m.energy)
    u_min = well.energy
    seed_idx = (_nearest(x, well.q[0]), _nearest(x, well.q[1]), _nearest(psi, well.q[2]))
    barrier = barrier_level(energy, all_contact, seed_idx, u_min, u_min + 0.1)
    level = u_min + 0.8 * (barrier - u_min)
    seeds = [(_nearest(x, m.q[0]), _nearest(x, m.q[1]), _nearest(psi, m.q[2])) for m in minima]
    fig = plot_level_surfaces(
        (x, x, psi),
        only_wells(energy, seeds, level),
        [level],
        minima=np.array([m.q for m in minima]),
        title=f"prism face {well.face}: level surface U = {level:.4f} (minimum U = {u_min:.4f})",
    )
    info = {
        "energy": u_min,
        "barrier_estimate": barrier,
        "depth_estimate": barrier - u_min,
        "fig9_level": level,
    }
    return fig, info, (x, psi, energy, level)


def reproduce(
    out_dir: Path, *, seed: int = 0, starts: int = 120, fmt: str = "png"
) -> dict[str, Any]:
    """Compute Fig. 9 and the non-isolated case; write the three PNG files.

    Returns
    -------
    dict
        ``minima`` (list of records), ``orbits``, ``mirror_pairs``, ``starts``,
        ``well`` (level surface, barrier estimate), ``nonisolated`` (path summary),
        ``files``.
    """
    import matplotlib.pyplot as plt

    from simplehands._atomic import save_figure_atomic
    from simplehands.geometry.polygon import ConvexPolygon
    from simplehands.plots.prism import (
        plot_level_surfaces,
        plot_traced_path,
        plot_well_slices,
    )
    from simplehands.stability.nonisolated import sliding_prism, trace_path
    from simplehands.stability.prism_minima import find_minima, mirror_pairs

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    rng = np.random.default_rng(seed)
    grasp = PrismGrasp(ConvexPolygon.triangle_345())
    search = find_minima(grasp, rng=rng, starts=starts)
    up = [m for m in search.minima if m.face == "up"]

    fig, well_info, grids = level_surface_figure(grasp, up)
    x, psi, energy, level = grids
    well = min(up, key=lambda m: m.energy)
    u_min = well.energy
    seed_idx = (_nearest(x, well.q[0]), _nearest(x, well.q[1]), _nearest(psi, well.q[2]))
    files = [save_figure_atomic(fig, out / f"fig9.{fmt}")]
    plt.close(fig)

    # Closer view of one well: a finer grid over the well's extent at the Fig. 9 level.
    comp = np.nonzero(np.isfinite(only_wells(energy, [seed_idx], level)) & (energy < level))
    axes = (x, x, psi)
    lo = np.array([axes[k][max(int(comp[k].min()) - 1, 0)] for k in range(3)])
    hi = np.array([axes[k][min(int(comp[k].max()) + 1, len(axes[k]) - 1)] for k in range(3)])
    ax_w = [np.linspace(lo[k], hi[k], 41) for k in range(3)]
    e_w, _ = energy_grid(grasp, *ax_w)
    w_idx = (
        _nearest(ax_w[0], well.q[0]),
        _nearest(ax_w[1], well.q[1]),
        _nearest(ax_w[2], well.q[2]),
    )
    e_w = only_wells(e_w, [w_idx], level)
    levels = [u_min + f * (level - u_min) for f in WELL_LEVELS]
    fig = plt.figure(figsize=(14, 4.4))
    ax3 = fig.add_subplot(1, 3, 1, projection="3d")
    plot_level_surfaces(
        (ax_w[0], ax_w[1], ax_w[2]),
        e_w,
        levels[2::3],
        minima=well.q[None, :],
        ax=ax3,
        title="one well: nested level surfaces",
    )
    e_xy = evaluate(
        grasp,
        np.stack(
            [*np.meshgrid(ax_w[0], ax_w[1], indexing="ij"), np.full((41, 41), well.q[2])], axis=-1
        ),
    ).energy
    e_xpsi = evaluate(
        grasp,
        np.stack(
            [
                np.meshgrid(ax_w[0], ax_w[2], indexing="ij")[0],
                np.full((41, 41), well.q[1]),
                np.meshgrid(ax_w[0], ax_w[2], indexing="ij")[1],
            ],
            axis=-1,
        ),
    ).energy
    plot_well_slices(
        ax_w[0],
        ax_w[1],
        e_xy,
        ax_w[2],
        e_xpsi,
        well.q,
        levels,
        axs=(fig.add_subplot(1, 3, 2), fig.add_subplot(1, 3, 3)),
    )
    fig.tight_layout()
    files.append(save_figure_atomic(fig, out / f"fig9_well.{fmt}"))
    plt.close(fig)

    sp = sliding_prism()
    path = trace_path(sp.grasp, sp.q0)
    fig = plot_traced_path(sp.grasp, path)
    files.append(save_figure_atomic(fig, out / f"nonisolated.{fmt}"))
    plt.close(fig)

    return {
        "minima": [m.to_dict() for m in search.minima],
        "orbits": [list(o) for o in search.orbits],
        "mirror_pairs": mirror_pairs(search.minima),
        "starts": search.starts,
        "well": well_info,
        "nonisolated": nonisolated_summary(sp, path),
        "files": [str(f) for f in files],
    }


def nonisolated_summary(sp: Any, path: Any) -> dict[str, Any]:
    """JSON-able numbers of the sliding prism and its traced path."""
    return {
        "polygon": (sp.grasp.polygon.vertices + sp.q0[:2]).tolist(),
        "height": sp.grasp.height,
        "palm_radius": sp.grasp.layout.palm_radius,
        "s_a": sp.s_a,
        "s_b": sp.s_b,
        "predicted_half_length": sp.half_length,
        "path_length": float(path.arclength[-1] - path.arclength[0]),
        "samples": len(path.q),
        "max_grad_norm": float(path.grad_norm.max()),
        "max_abs_null_eigenvalue": float(np.abs(path.eigenvalues[:, 0]).max()),
        "min_other_eigenvalue": float(path.eigenvalues[:, 1].min()),
        "min_null_alignment": float(path.null_alignment.min()),
        "energy_range": float(np.ptp(path.energy)),
    }
