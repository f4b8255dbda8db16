"""``simplehands stability disk``: a disk between compliant point fingers (Fig. 4)."""

from __future__ import annotations

from pathlib import Path

import click

from simplehands.cli.output import emit, json_option

#: Figure formats accepted by ``--plot`` (chosen from the suffix).
PLOT_SUFFIXES = (".png", ".pdf", ".svg")


def check_plot_path(plot: Path | None) -> None:
    """Reject a ``--plot`` file whose suffix names no figure format, before any work."""
    from simplehands.errors import ParameterError

    if plot is not None and plot.suffix.lower() not in PLOT_SUFFIXES:
        raise ParameterError(
            "--plot", str(plot), f"a file name ending in {', '.join(PLOT_SUFFIXES)}"
        )


@click.command()
@click.option(
    "--fingers",
    type=int,
    default=2,
    show_default=True,
    help="Equally spaced fingers N >= 2 (2: the saddle, 4: the constant potential of Fig. 4).",
)
@click.option("--radius", type=float, default=1.0, show_default=True, help="Disk radius a.")
@click.option("--stiffness", type=float, default=1.0, show_default=True, help="Spring stiffness k.")
@click.option("--plot", type=click.Path(dir_okay=False, path_type=Path), help="Write U(x, y) here.")
@json_option
def disk(fingers: int, radius: float, stiffness: float, plot: Path | None, as_json: bool) -> None:
    """Centred stiffness eigenvalues and the range of U where every finger touches.

    Point fingers slide on lines through the palm centre, sprung toward it; the disk
    (radius a) touches them all while it covers the centre, |p| < a.
    """
    from simplehands.errors import check_int_range, check_positive

    n = check_int_range("--fingers", fingers, 2, 64)
    check_positive("--radius", radius)
    check_positive("--stiffness", stiffness)
    check_plot_path(plot)

    import numpy as np

    from simplehands.stability.disk import (
        DiskGrasp,
        center_eigenvalues,
        center_eigenvalues_closed_form,
        potential,
        potential_range,
    )

    grasp = DiskGrasp.equally_spaced(n, radius, stiffness=stiffness)
    lam = center_eigenvalues(grasp)
    rng_ = potential_range(grasp)
    result = {
        "fingers": n,
        "radius": radius,
        "stiffness": stiffness,
        "eigenvalues": lam.tolist(),
        "eigenvalues_closed_form": center_eigenvalues_closed_form(grasp).tolist(),
        "potential_min": rng_.potential_min,
        "potential_max": rng_.potential_max,
        "bound_low": rng_.bound_low,
        "bound_high": rng_.bound_high,
    }
    if plot is not None:
        import matplotlib.pyplot as plt

        from simplehands._atomic import save_figure_atomic
        from simplehands.plots.disk import plot_potential_surface

        # Polar grid over the closed disk |p| <= a, where every finger touches.
        rho, beta = np.meshgrid(np.linspace(0.0, radius, 41), np.linspace(0.0, 2 * np.pi, 82))
        x, y = rho * np.cos(beta), rho * np.sin(beta)
        u = potential(grasp, np.stack([x, y], -1))
        top = max(rng_.potential_max, 1e-300) * 1.25
        fig = plot_potential_surface(
            x, y, u, title=f"disk, {n} fingers, a = {radius:g}", zlim=(0.0, top)
        )
        save_figure_atomic(fig, plot)
        plt.close(fig)
        result["plot"] = str(plot)
    summary = (
        f"disk a = {radius:g} between {n} point fingers (k = {stiffness:g})\n"
        f"eigenvalues at the centre: {lam[0]:.6g}, {lam[1]:.6g}\n"
        f"U where every finger touches: min {rng_.potential_min:.6g}, "
        f"max {rng_.potential_max:.6g} (analytic bounds [{rng_.bound_low:.6g}, "
        f"{rng_.bound_high:.6g}])"
    )
    if plot is not None:
        summary += f"\nplot: {plot}"
    emit(result, as_json, summary=summary)
