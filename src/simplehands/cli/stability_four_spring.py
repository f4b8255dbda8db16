"""``simplehands stability four-spring``: a sphere in the four-spring hand (Fig. 8)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING

import click

from simplehands.cli.output import emit, json_option
from simplehands.cli.stability_disk import check_plot_path

if TYPE_CHECKING:
    from simplehands.stability.four_spring import FourSpringHand


@click.command("four-spring")
@click.option("--radius", type=float, default=1.0, show_default=True, help="Sphere radius r.")
@click.option(
    "--palm-radius",
    type=float,
    default=None,
    help="Palm radius R >= r (same length unit); default: the medium sphere's, r / 0.50609.",
)
@click.option("--finger-k", type=float, default=10.0, show_default=True, help="Finger springs k_f.")
@click.option("--motor-k", type=float, default=1.0, show_default=True, help="Motor spring k_m.")
@click.option(
    "--motor-offset",
    type=float,
    default=0.5 * math.pi,
    show_default=True,
    help="Motor spring rest angle phi_0, rad (pi/2: onto the palm).",
)
@click.option("--fingers", type=int, default=3, show_default=True, help="Equally spaced fingers.")
@click.option("--plot", type=click.Path(dir_okay=False, path_type=Path), help="Write Fig. 8 here.")
@json_option
def four_spring(
    radius: float,
    palm_radius: float | None,
    finger_k: float,
    motor_k: float,
    motor_offset: float,
    fingers: int,
    plot: Path | None,
    as_json: bool,
) -> None:
    """Potential, stiffness eigenvalues and contacts of the centred sphere.

    Three (or N) stiff finger springs couple the fingers to one actuator held by a
    soft motor spring; the equilibrium is found by trying every contact subset.
    """
    from simplehands.errors import ParameterError, check_finite, check_int_range, check_positive
    from simplehands.stability.four_spring import MAX_FINGERS

    check_positive("--radius", radius)
    if palm_radius is not None:
        check_positive("--palm-radius", palm_radius)
        if radius > palm_radius:
            raise ParameterError(
                "--radius", radius, f"at most --palm-radius ({palm_radius:g}) to touch every finger"
            )
    check_positive("--finger-k", finger_k)
    check_positive("--motor-k", motor_k)
    check_finite("--motor-offset", motor_offset)
    n = check_int_range("--fingers", fingers, 2, MAX_FINGERS)
    check_plot_path(plot)

    from simplehands.stability.four_spring import FourSpringHand, center_stability
    from simplehands.stability.sphere import crossover_ratio

    if palm_radius is None:
        ratio = crossover_ratio(n_fingers=n)
        if ratio is None:
            raise ParameterError("--palm-radius", None, f"a value (no crossover for {n} fingers)")
        palm_radius = radius / ratio
    hand = FourSpringHand.equally_spaced(
        radius,
        palm_radius,
        n,
        finger_stiffness=finger_k,
        motor_stiffness=motor_k,
        motor_offset=motor_offset,
    )
    c = center_stability(hand)
    result: dict[str, object] = {
        "radius": radius,
        "palm_radius": palm_radius,
        "fingers": n,
        **c.to_dict(),
    }
    if plot is not None:
        _write_fig8(hand, plot, radius, palm_radius, finger_k=finger_k, motor_k=motor_k)
        result["plot"] = str(plot)
    lam = c.eigenvalues
    summary = (
        f"sphere r = {radius:g} on palm R = {palm_radius:.6g}, {n} fingers, "
        f"k_f = {finger_k:g}, k_m = {motor_k:g}, phi_0 = {motor_offset:.6g} rad\n"
        f"potential at the centre: {c.potential_center:.6g}\n"
        f"eigenvalues: {lam[0]:.6g}, {lam[1]:.6g} -> {'stable' if c.stable else 'not stable'}\n"
        f"fingers in contact: {list(c.contact_subset)}, actuator phi = {c.phi:.6g} rad"
    )
    if plot is not None:
        summary += f"\nplot: {plot}"
    emit(result, as_json, summary=summary)


def _write_fig8(
    hand: FourSpringHand,
    plot: Path,
    radius: float,
    palm_radius: float,
    *,
    finger_k: float,
    motor_k: float,
) -> None:
    """Write Fig. 8 (the potential around the centred sphere) of ``hand`` to ``plot``;
    the other arguments are the command's options, for the title."""
    import matplotlib.pyplot as plt
    import numpy as np

    from simplehands._atomic import save_figure_atomic
    from simplehands.plots.four_spring import plot_fig8
    from simplehands.stability.four_spring import potential

    half = 0.9 * min(radius, palm_radius - radius) if palm_radius > radius else 0.9 * radius
    t = np.linspace(-half, half, 101)
    x, y = np.meshgrid(t, t)
    v = potential(hand, np.stack([x, y], axis=-1))
    fig = plot_fig8(
        x,
        y,
        v,
        levels=14,
        pivots=hand.layout.pivots,
        title=f"sphere r = {radius:g}, palm R = {palm_radius:.4g}, k_f = {finger_k:g}, "
        f"k_m = {motor_k:g}",
    )
    save_figure_atomic(fig, plot)
    plt.close(fig)
