"""Fig. 4: a disk between two, and between four, compliant point fingers (Sec. 2.1)."""

from __future__ import annotations

from pathlib import Path
from typing import Any

#: Radial samples of the Fig. 4 surfaces (twice as many angles).
GRID = 41


def reproduce(
    out_dir: Path, *, radius: float = 1.0, stiffness: float = 1.0, fmt: str = "png"
) -> dict[str, Any]:
    """Write ``fig4.png`` into ``out_dir`` and return the numbers behind it.

    Returns
    -------
    dict
        Per hand (``two_fingers``, ``four_fingers``): centred stiffness eigenvalues
        (numerical and closed form), min/max of U where every finger touches (sampled
        and analytic bounds); for four fingers also the largest deviation of U from
        2 k a^2 over the grid.
    """
    import numpy as np

    from simplehands._atomic import save_figure_atomic
    from simplehands.plots.disk import plot_fig4
    from simplehands.stability.disk import (
        DiskGrasp,
        center_eigenvalues,
        center_eigenvalues_closed_form,
        potential,
        potential_range,
    )

    out = Path(out_dir)
    # A polar grid over the closed disk |p| <= a, the region where every finger touches,
    # so the surfaces end on a clean rim.
    rho, beta = np.meshgrid(np.linspace(0.0, radius, GRID), np.linspace(0.0, 2.0 * np.pi, 2 * GRID))
    x, y = rho * np.cos(beta), rho * np.sin(beta)
    xy = np.stack([x, y], axis=-1)
    inside = np.ones(x.shape, dtype=bool)
    result: dict[str, Any] = {"radius": radius, "stiffness": stiffness}
    surfaces = []
    for name, n in (("two_fingers", 2), ("four_fingers", 4)):
        grasp = DiskGrasp.equally_spaced(n, radius, stiffness=stiffness)
        u = np.where(inside, potential(grasp, xy), np.nan)
        surfaces.append(u)
        rng_ = potential_range(grasp)
        part: dict[str, Any] = {
            "eigenvalues": center_eigenvalues(grasp).tolist(),
            "eigenvalues_closed_form": center_eigenvalues_closed_form(grasp).tolist(),
            "potential_min": rng_.potential_min,
            "potential_max": rng_.potential_max,
            "bound_low": rng_.bound_low,
            "bound_high": rng_.bound_high,
        }
        if n == 4:
            part["max_deviation_from_2ka2"] = float(
                np.nanmax(np.abs(u - 2.0 * stiffness * radius**2))
            )
        result[name] = part
    fig = plot_fig4(x, y, surfaces[0], surfaces[1], scale=stiffness * radius**2)
    save_figure_atomic(fig, out / f"fig4.{fmt}")
    import matplotlib.pyplot as plt

    plt.close(fig)
    result["figure"] = str(out / f"fig4.{fmt}")
    return result
