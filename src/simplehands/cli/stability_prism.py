"""``simplehands stability prism`` and ``nonisolated``: the prism of Sec. 2.3 (Fig. 9).

Lengths are in the model's units (the 3-4-5 prism's sides 3, 4, 5; palm radius 4),
angles in radians in ``--json`` and degrees in the summary; k = 1.
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Any

import click

from simplehands.cli.output import emit, json_option

if TYPE_CHECKING:
    from simplehands.stability.prism_minima import MinimaSearch


def parse_vertices(text: str) -> list[tuple[float, float]]:
    """``"x1,y1 x2,y2 ..."`` -> [(x1, y1), ...]; a ParameterError on anything else."""
    from simplehands.errors import ParameterError

    allowed = 'vertices as "x1,y1 x2,y2 x3,y3 ..." (at least three finite points)'
    points = []
    for item in text.split():
        parts = item.split(",")
        if len(parts) != 2:
            raise ParameterError("--vertices", text, allowed)
        try:
            points.append((float(parts[0]), float(parts[1])))
        except ValueError:
            raise ParameterError("--vertices", text, allowed) from None
    if len(points) < 3:
        raise ParameterError("--vertices", text, allowed)
    return points


@click.command()
@click.option(
    "--sides",
    nargs=3,
    type=float,
    default=(3.0, 4.0, 5.0),
    show_default=True,
    help="Side lengths of a triangular prism section.",
)
@click.option("--height", type=float, default=1.0, show_default=True, help="Prism height h.")
@click.option(
    "--palm-radius", type=float, default=4.0, show_default=True, help="Pivot circle radius R."
)
@click.option(
    "--vertices",
    type=str,
    default=None,
    help='Any convex section instead of --sides: "x1,y1 x2,y2 ...".',
)
@click.option(
    "--offset",
    type=float,
    default=None,
    help="Spring offset theta_0 of every finger, rad (default pi/2: large offsets).",
)
@click.option("--seed", type=int, default=0, show_default=True, help="Seed of the random starts.")
@click.option("--starts", type=int, default=200, show_default=True, help="Random starts per face.")
@click.option(
    "--plot",
    "plot_path",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    help="Write the face-up level surface of U (Fig. 9) to this figure (.png, .pdf or .svg).",
)
@json_option
def prism(
    sides: tuple[float, float, float],
    height: float,
    palm_radius: float,
    vertices: str | None,
    offset: float | None,
    seed: int,
    starts: int,
    plot_path: Path | None,
    as_json: bool,
) -> None:
    """Every stable pose of a convex prism on the palm, face up and turned over."""
    import numpy as np

    from simplehands._atomic import check_figure_path
    from simplehands.errors import check_finite, check_int_range
    from simplehands.geometry.polygon import ConvexPolygon
    from simplehands.stability.layout import FingerLayout
    from simplehands.stability.prism import LARGE_OFFSET, PrismGrasp
    from simplehands.stability.prism_minima import find_minima, mirror_pairs

    if plot_path is not None:
        check_figure_path(plot_path, "--plot")

    check_int_range("--starts", starts, 1, 100_000)
    polygon = (
        ConvexPolygon(np.array(parse_vertices(vertices)))
        if vertices is not None
        else ConvexPolygon.from_side_lengths(*sides)
    )
    layout = FingerLayout.equally_spaced(3, palm_radius)
    theta0 = LARGE_OFFSET if offset is None else check_finite("--offset", offset)
    grasp = PrismGrasp(polygon, height, layout, (theta0,) * 3)
    search = find_minima(grasp, rng=np.random.default_rng(seed), starts=starts)
    result: dict[str, Any] = {
        "prism": {
            "vertices": grasp.polygon.vertices.tolist(),
            "height": grasp.height,
            "palm_radius": palm_radius,
            "offset": theta0,
        },
        "minima": [m.to_dict() for m in search.minima],
        "orbits": [list(o) for o in search.orbits],
        "mirror_pairs": [list(p) for p in mirror_pairs(search.minima)],
        "starts": search.starts,
    }
    if plot_path is not None:
        import matplotlib.pyplot as plt

        from simplehands._atomic import save_figure_atomic
        from simplehands.tasks.section2.prism import level_surface_figure

        up = [m for m in search.minima if m.face == "up"]
        fig, well, _ = level_surface_figure(grasp, up)
        save_figure_atomic(fig, plot_path)
        plt.close(fig)
        result["plot"] = str(plot_path)
        result["well"] = well
    emit(result, as_json, summary=_prism_summary(search, starts, seed, plot_path))


def _prism_summary(search: MinimaSearch, starts: int, seed: int, plot_path: Path | None) -> str:
    """The text summary of :func:`prism`: one line per minimum, the mirror pairs and
    what became of the starts."""
    import math

    from simplehands.stability.prism_minima import mirror_pairs

    lines = [
        f"{len(search.minima)} stable poses in {len(search.orbits)} orbit(s) of the"
        f" 3-fold rotation ({starts} starts per face, seed {seed}):",
        "  face orbit        x        y   psi(deg)    energy   Hessian eigenvalues  smooth",
    ]
    for m in search.minima:
        eig = " ".join(f"{v:.4g}" for v in m.hessian_eigenvalues)
        lines.append(
            f"  {m.face:>4} {m.orbit:>5} {m.q[0]:8.4f} {m.q[1]:8.4f} {math.degrees(m.q[2]):10.3f}"
            f" {m.energy:9.5f}   {eig:<20} {m.smooth}"
        )
    pairs = mirror_pairs(search.minima)
    if pairs:
        lines.append(
            "  flipped = face up mirrored across the x axis (x, -y, -psi): "
            + ", ".join(f"{i}<->{j}" for i, j in pairs)
            + " (indices in the list above)"
        )
    for face, c in search.starts.items():
        lines.append(
            f"  starts face {face}: {c['minimum']} reached a minimum, {c['escaped']} ended with"
            f" a finger off the prism (no grasp), {c['unconverged'] + c['saddle']} other"
        )
    if plot_path is not None:
        lines.append(f"wrote {plot_path}")
    return "\n".join(lines)


@click.command()
@click.option(
    "--s-a",
    type=float,
    default=3.0,
    show_default=True,
    help="Entry distance of the two fingers on edge A.",
)
@click.option(
    "--half-length", type=float, default=2.0, show_default=True, help="Half length of edge A."
)
@click.option("--height", type=float, default=1.0, show_default=True, help="Prism height h.")
@click.option(
    "--palm-radius", type=float, default=4.0, show_default=True, help="Pivot circle radius R."
)
@click.option(
    "--plot",
    "plot_path",
    type=click.Path(dir_okay=False, path_type=Path),
    default=None,
    help="Write the path and its Hessian eigenvalues to this figure (.png, .pdf or .svg).",
)
@json_option
def nonisolated(
    s_a: float,
    half_length: float,
    height: float,
    palm_radius: float,
    plot_path: Path | None,
    as_json: bool,
) -> None:
    """A rectangle prism that slides along a path of equilibria (end of Sec. 2.3)."""
    import numpy as np

    from simplehands._atomic import check_figure_path
    from simplehands.stability.nonisolated import sliding_prism, trace_path
    from simplehands.tasks.section2.prism import nonisolated_summary

    if plot_path is not None:
        check_figure_path(plot_path, "--plot")
    sp = sliding_prism(s_a=s_a, half_length=half_length, height=height, palm_radius=palm_radius)
    path = trace_path(sp.grasp, sp.q0)
    result: dict[str, Any] = {
        **nonisolated_summary(sp, path),
        "path": {
            "q": path.q,
            "arclength": path.arclength,
            "grad_norm": path.grad_norm,
            "hessian_eigenvalues": path.eigenvalues,
            "null_alignment": path.null_alignment,
            "energy": path.energy,
        },
    }
    if plot_path is not None:
        import matplotlib.pyplot as plt

        from simplehands._atomic import save_figure_atomic
        from simplehands.plots.prism import plot_traced_path

        fig = plot_traced_path(sp.grasp, path)
        save_figure_atomic(fig, plot_path)
        plt.close(fig)
        result["plot"] = str(plot_path)
    lines = [
        "Rectangle prism, corners " + " ".join(f"({x:.4f}, {y:.4f})" for x, y in result["polygon"]),
        f"fingers 0, 1 enter edge A at s = {sp.s_a:.6g}; finger 2 enters edge B at"
        f" s = {sp.s_b:.6g} (force balance 4 g(s_A) = g(s_B))",
        f"path of equilibria: {len(path.q)} samples over length {result['path_length']:.4g}"
        f" (predicted {2 * sp.half_length:.4g})",
        f"max |grad U| = {path.grad_norm.max():.3g}, max |zero eigenvalue| ="
        f" {np.abs(path.eigenvalues[:, 0]).max():.3g}, other eigenvalues >="
        f" {path.eigenvalues[:, 1].min():.4g}, tangent vs null vector |cos| >="
        f" {path.null_alignment.min():.12f}",
    ]
    if plot_path is not None:
        lines.append(f"wrote {plot_path}")
    emit(result, as_json, summary="\n".join(lines))
