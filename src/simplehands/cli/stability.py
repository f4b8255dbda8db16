"""``simplehands stability ...``: the analytic models of the paper's Sec. 2.

Lengths are in units of the palm radius R, angles in radians, k = 1 unless given.
"""

from __future__ import annotations

import click

from simplehands.cli.lazy import LazyGroup

COMMANDS: dict[str, tuple[str, str]] = {
    "sphere": (
        "simplehands.cli.stability_sphere:sphere",
        "Gradient, Hessian and stability of a sphere on the palm (Sec. 2.2).",
    ),
    "sphere-sweep": (
        "simplehands.cli.stability_sphere:sphere_sweep",
        "Hessian eigenvalues against r/R and the crossover ratio (Fig. 5).",
    ),
    "basin": (
        "simplehands.cli.stability_sphere:basin",
        "Basin of attraction of the centred sphere (Figs. 6, 7).",
    ),
    "disk": (
        "simplehands.cli.stability_disk:disk",
        "2-D disk between compliant point fingers (Fig. 4).",
    ),
    "four-spring": (
        "simplehands.cli.stability_four_spring:four_spring",
        "Sphere in the four-spring hand, by contact-subset enumeration (Fig. 8).",
    ),
    "prism": (
        "simplehands.cli.stability_prism:prism",
        "Stable poses of a convex prism on the palm (Fig. 9).",
    ),
    "nonisolated": (
        "simplehands.cli.stability_prism:nonisolated",
        "A prism with a path of equilibria (end of Sec. 2.3).",
    ),
}


@click.group(cls=LazyGroup, lazy_commands=COMMANDS)
def stability() -> None:
    """Analytic quasi-static models of the simple hand (the paper's Sec. 2)."""
