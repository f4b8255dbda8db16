"""Figs. 5-7 of the paper: the sphere's stability against size, potential surfaces, basins.

Three sphere sizes, as in Sec. 2.2:

- small, r/R = 0.2: well below the large-offset crossover (0.506), so its centred grasp
  is clearly unstable with large offsets, yet above the crossover for the paper's
  tiny deflection pi/10000 (0.043), so it shows the paper's claim that small offsets
  "can stabilize the grasp even for the small sphere";
- medium, the large-offset crossover of Fig. 5;
- large, r = R, where the fingers stand exactly vertical.

Large offsets close the fingers to the palm (Fig. 6); small offsets are the spring
deflections of Fig. 7's caption: pi/10 for the large and medium spheres, pi/10000 for
the small one.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import numpy as np

from simplehands._atomic import save_figure_atomic

#: The small sphere (see the module docstring for the choice).
SMALL_RATIO = 0.2
#: The large sphere: r = R.
LARGE_RATIO = 1.0
#: Fig. 7's spring deflections.
DELTA_LARGE_MEDIUM = math.pi / 10
DELTA_SMALL = math.pi / 10000
#: Grid nodes per side of each surface panel.
GRID = 121


def _panel(grasp: Any, result: Any, half: float, title: str) -> Any:
    """Tabulate U - U(0) on a square grid and package it with the basin for plotting."""
    from simplehands.plots.sphere import SurfacePanel
    from simplehands.stability.basin import domain_boundary, potential_surface

    xs, u = potential_surface(grasp, half, GRID)
    rim = None
    if result.stable:
        rim = np.stack([result.radius * np.cos(result.phi), result.radius * np.sin(result.phi)], -1)
    return SurfacePanel(
        title=title,
        x=xs,
        y=xs,
        u=np.asarray(u),
        rim=rim,
        saddles=result.saddles,
        edge=domain_boundary(grasp),
    )


def _zoom_half_width(grasp: Any, result: Any) -> float:
    """Zoom to 1.6x the nearest saddle, or to a tenth of the radius if there is none."""
    from simplehands.stability.saddles import saddle_points

    pts = result.saddles if result.saddles.size else saddle_points(grasp)[0]
    dist = np.hypot(pts[:, 0], pts[:, 1])
    # A degenerate centre (the crossover) can come back as a round-off "saddle".
    dist = dist[dist > 1e-3 * grasp.radius]
    if dist.size:
        return 1.6 * float(np.min(dist))
    return 0.1 * float(grasp.radius)


def surfaces(offset: str, sizes: dict[str, float]) -> tuple[dict[str, Any], list[Any], list[Any]]:
    """Basins and plot panels for one offset kind (``"large"`` or ``"small"``)."""
    from simplehands.stability.basin import basin, domain_extent
    from simplehands.stability.cubic import cubic_term
    from simplehands.stability.sphere import SphereGrasp, center_eigenvalues

    numbers: dict[str, Any] = {}
    full, zoom = [], []
    for name, ratio in sizes.items():
        if offset == "large":
            grasp = SphereGrasp.large_offsets(ratio)
            tag = "large offsets"
        else:
            delta = DELTA_SMALL if name == "small" else DELTA_LARGE_MEDIUM
            grasp = SphereGrasp.small_offsets(ratio, delta)
            tag = f"deflection {'pi/10000' if name == 'small' else 'pi/10'}"
        result = basin(grasp)
        lam = center_eigenvalues(grasp)
        entry: dict[str, Any] = {
            "ratio": ratio,
            "eigenvalues": lam,
            **result.to_dict(),
        }
        if name == "medium" and offset == "large":
            # At the crossover the Hessian vanishes: the cubic term shapes U.
            entry["cubic"] = cubic_term(grasp).to_dict()
        numbers[name] = entry
        area = f"basin {result.area:.3g} R$^2$" if result.stable else "unstable: empty basin"
        label = f"{name} r/R = {ratio:.4g}, {tag}\n{area}"
        full.append(_panel(grasp, result, domain_extent(grasp), label))
        zoom.append(_panel(grasp, result, _zoom_half_width(grasp, result), "zoomed"))
    return numbers, full, zoom


def reproduce(out_dir: Path, *, fmt: str = "png") -> dict[str, Any]:
    """Write ``fig5.png``, ``fig6.png`` and ``fig7.png`` into ``out_dir``.

    Returns
    -------
    dict
        Crossover ratios, centred eigenvalues, basin areas (R^2), barriers (k rad^2),
        rim saddles and the cubic term at the crossover, per offset kind and size.
    """
    import matplotlib.pyplot as plt

    from simplehands.plots.sphere import plot_eigenvalues, plot_surfaces
    from simplehands.stability.sphere_sweep import sphere_sweep

    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    large = sphere_sweep()
    small_10 = sphere_sweep(offset_delta=DELTA_LARGE_MEDIUM, ratios=large.ratios)
    small_10000 = sphere_sweep(offset_delta=DELTA_SMALL, ratios=large.ratios)
    assert large.crossover_ratio is not None  # Fig. 5 has one; tested
    fig = plot_eigenvalues(
        large.ratios,
        large.eigenvalues,
        large.crossover_ratio,
        extra=[
            ("small offsets, pi/10", small_10.eigenvalues, small_10.crossover_ratio),
            ("small offsets, pi/10000", small_10000.eigenvalues, small_10000.crossover_ratio),
        ],
    )
    save_figure_atomic(fig, out / f"fig5.{fmt}")
    plt.close(fig)

    sizes = {"small": SMALL_RATIO, "medium": large.crossover_ratio, "large": LARGE_RATIO}
    result: dict[str, Any] = {
        "crossover_ratio": {
            "large_offsets": large.crossover_ratio,
            "small_offsets_pi_10": small_10.crossover_ratio,
            "small_offsets_pi_10000": small_10000.crossover_ratio,
        },
        "sizes": sizes,
    }
    for offset, fig_name, title in (
        (
            "large",
            f"fig6.{fmt}",
            "Fig. 6: large offsets (the springs would close the fingers to the palm)",
        ),
        (
            "small",
            f"fig7.{fmt}",
            "Fig. 7: small offsets (deflection pi/10; pi/10000 for the small sphere)",
        ),
    ):
        numbers, full, zoom = surfaces(offset, sizes)
        fig = plot_surfaces(full, zoom, title=title)
        save_figure_atomic(fig, out / fig_name)
        plt.close(fig)
        result[f"{offset}_offsets"] = numbers
    return result
