"""``simplehands stability sphere | sphere-sweep | basin``: the sphere of Sec. 2.2.

Lengths are in units of the palm radius R, stiffness k = 1, angles in rad.
Offsets: ``--offset large`` (default; theta_0 = pi/2, the springs would close the
fingers to the palm) or ``--offset-delta D`` (small offsets theta_0 = theta_c + D,
D > 0). ``--fingers`` must be at least 3: with fewer the centred sphere is not held in
the palm plane (one finger pushes it away, two let it roll out between them).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import click

from simplehands.cli.output import emit, json_option


def _offset_options(f: Any) -> Any:
    f = click.option(
        "--offset-delta",
        type=float,
        default=None,
        help="Small offsets: spring deflection D > 0 (rad) past the centred contact angle.",
    )(f)
    f = click.option(
        "--offset",
        type=click.Choice(["large"]),
        default=None,
        help="Large offsets (default): the springs would close the fingers onto the palm.",
    )(f)
    return f


def _plot_option(f: Any) -> Any:
    return click.option(
        "--plot",
        "plot_path",
        type=click.Path(dir_okay=False, path_type=Path),
        default=None,
        help="Write a figure here (.png, .pdf or .svg).",
    )(f)


def _delta(offset: str | None, offset_delta: float | None) -> float | None:
    """The small-offset deflection, or None for large offsets; validated early."""
    from simplehands.errors import ParameterError, check_positive

    if offset is not None and offset_delta is not None:
        raise ParameterError(
            "--offset-delta", offset_delta, "either --offset large or --offset-delta, not both"
        )
    if offset_delta is None:
        return None
    return check_positive("--offset-delta", offset_delta)


def _check_plot_path(path: Path | None) -> None:
    from simplehands._atomic import check_figure_path

    if path is not None:
        check_figure_path(path, "--plot")


def _parse_ratio(text: str, delta: float | None, fingers: int, finger_radius: float) -> float:
    """A number in (0, 1], or ``crossover`` for the crossover ratio of these offsets."""
    from simplehands.errors import ParameterError, check_range

    if text.strip().lower() == "crossover":
        from simplehands.stability.sphere import crossover_ratio

        rc = crossover_ratio(n_fingers=fingers, offset_delta=delta, finger_radius=finger_radius)
        if rc is None:
            raise ParameterError(
                "--ratio", text, "a number in (0, 1]: these offsets have no crossover"
            )
        return rc
    try:
        value = float(text)
    except ValueError:
        raise ParameterError("--ratio", text, "a finite number in (0, 1] or 'crossover'") from None
    return check_range("--ratio", value, 0.0, 1.0, low_open=True)


def _surface_panel(grasp: Any, title: str, rim: Any = None, saddles: Any = None) -> Any:
    import numpy as np

    from simplehands.plots.sphere import SurfacePanel
    from simplehands.stability.basin import domain_boundary, domain_extent, potential_surface

    xs, u = potential_surface(grasp, domain_extent(grasp), 161)
    return SurfacePanel(
        title=title,
        x=xs,
        y=xs,
        u=np.asarray(u),
        rim=rim,
        saddles=np.zeros((0, 2)) if saddles is None else saddles,
        edge=domain_boundary(grasp),
    )


def _save(fig: Any, path: Path) -> None:
    import matplotlib.pyplot as plt

    from simplehands._atomic import save_figure_atomic

    save_figure_atomic(fig, path)
    plt.close(fig)


def _offset_text(delta: float | None) -> str:
    return "large offsets" if delta is None else f"small offsets, deflection {delta:g} rad"


def _common_checks(
    offset: str | None, offset_delta: float | None, fingers: int, plot_path: Path | None
) -> float | None:
    """Validate the options every sphere command shares; return the offset delta."""
    from simplehands.errors import check_int_range
    from simplehands.stability.sphere import MAX_FINGERS

    delta = _delta(offset, offset_delta)
    _check_plot_path(plot_path)
    check_int_range("--fingers", fingers, 3, MAX_FINGERS)
    return delta


@click.command()
@click.option("--ratio", type=float, default=0.5, show_default=True, help="Sphere radius r/R.")
@_offset_options
@click.option("--fingers", type=int, default=3, show_default=True, help="Fingers (>= 3).")
@click.option("--finger-radius", type=float, default=0.0, show_default=True, help="rho/R.")
@json_option
@_plot_option
def sphere(
    ratio: float,
    offset: str | None,
    offset_delta: float | None,
    fingers: int,
    finger_radius: float,
    as_json: bool,
    plot_path: Path | None,
) -> None:
    """Gradient, Hessian (stiffness) and stability of the centred sphere (Sec. 2.2)."""
    from simplehands.errors import check_range

    check_range("--ratio", ratio, 0.0, 1.0, low_open=True)
    delta = _common_checks(offset, offset_delta, fingers, plot_path)
    check_range("--finger-radius", finger_radius, 0.0, 1.0, high_open=True)
    import numpy as np

    from simplehands.stability.descent import STABLE_TOL
    from simplehands.stability.sphere import make_grasp, potential_derivatives

    grasp = make_grasp(ratio, offset_delta=delta, n_fingers=fingers, finger_radius=finger_radius)
    _, grad, hess = potential_derivatives(grasp, np.zeros(2))
    lam = np.linalg.eigvalsh(hess)
    result = {
        "ratio": grasp.radius,
        "offset": "large" if delta is None else "small",
        "offset_delta": delta,
        "fingers": fingers,
        "finger_radius": finger_radius,
        "gradient": grad,
        "hessian": hess,
        "eigenvalues": lam,
        "stable": bool(lam[0] > STABLE_TOL),
    }
    if plot_path is not None:
        title = f"r/R = {grasp.radius:g}, {_offset_text(delta)}"
        from simplehands.plots.sphere import plot_single_surface

        _save(plot_single_surface(_surface_panel(grasp, title)), plot_path)
        result["plot"] = str(plot_path)
    summary = (
        f"sphere r/R = {grasp.radius:g}, {fingers} fingers, {_offset_text(delta)}\n"
        f"  gradient at centre: [{grad[0]:.3g}, {grad[1]:.3g}]\n"
        f"  stiffness eigenvalues: {lam[0]:.6g}, {lam[1]:.6g} (k/R^2)\n"
        f"  centred grasp is {'stable' if result['stable'] else 'not stable'}"
    )
    emit(result, as_json, summary=summary)


@click.command("sphere-sweep")
@_offset_options
@click.option("--fingers", type=int, default=3, show_default=True, help="Fingers (>= 3).")
@json_option
@_plot_option
def sphere_sweep(
    offset: str | None,
    offset_delta: float | None,
    fingers: int,
    as_json: bool,
    plot_path: Path | None,
) -> None:
    """Centred stiffness eigenvalues against r/R and the crossover ratio (Fig. 5)."""
    delta = _common_checks(offset, offset_delta, fingers, plot_path)
    from simplehands.stability.sphere_sweep import sphere_sweep as sweep

    result = sweep(n_fingers=fingers, offset_delta=delta)
    out: dict[str, Any] = result.to_dict()
    if plot_path is not None:
        from simplehands.plots.sphere import plot_eigenvalues

        fig = plot_eigenvalues(
            result.ratios, result.eigenvalues, result.crossover_ratio, label=_offset_text(delta)
        )
        _save(fig, plot_path)
        out["plot"] = str(plot_path)
    rc = result.crossover_ratio
    lam = result.eigenvalues
    summary = (
        f"{fingers} fingers, {_offset_text(delta)}: {len(result.ratios)} ratios in "
        f"[{result.ratios[0]:g}, {result.ratios[-1]:g}]\n"
        f"  eigenvalue from {lam[0, 0]:.4g} to {lam[-1, 0]:.4g} (k/R^2)\n"
        f"  crossover r/R: {'none' if rc is None else f'{rc:.12f}'}"
    )
    emit(out, as_json, summary=summary)


@click.command()
@click.option(
    "--ratio",
    "ratio_text",
    default="crossover",
    show_default=True,
    help="Sphere radius r/R in (0, 1], or 'crossover'.",
)
@_offset_options
@click.option("--fingers", type=int, default=3, show_default=True, help="Fingers (>= 3).")
@json_option
@_plot_option
def basin(
    ratio_text: str,
    offset: str | None,
    offset_delta: float | None,
    fingers: int,
    as_json: bool,
    plot_path: Path | None,
) -> None:
    """Basin of attraction of the centred sphere, its lowest barrier (Figs. 6, 7)."""
    delta = _common_checks(offset, offset_delta, fingers, plot_path)
    ratio = _parse_ratio(ratio_text, delta, fingers, 0.0)
    import numpy as np

    from simplehands.stability.basin import basin as compute_basin
    from simplehands.stability.cubic import cubic_term
    from simplehands.stability.sphere import make_grasp

    grasp = make_grasp(ratio, offset_delta=delta, n_fingers=fingers)
    result = compute_basin(grasp)
    out: dict[str, Any] = {
        "ratio": ratio,
        "offset": "large" if delta is None else "small",
        "offset_delta": delta,
        "fingers": fingers,
        **result.to_dict(),
    }
    if fingers == 3:
        # The 3-fold (monkey-saddle) cubic term; it shapes U where the Hessian
        # vanishes, at the crossover.
        out["cubic"] = cubic_term(grasp).to_dict()
    if plot_path is not None:
        from simplehands.plots.sphere import plot_single_surface

        rim = None
        if result.stable:
            rim = np.stack(
                [result.radius * np.cos(result.phi), result.radius * np.sin(result.phi)], -1
            )
        title = f"r/R = {ratio:.4g}, {_offset_text(delta)}"
        _save(plot_single_surface(_surface_panel(grasp, title, rim, result.saddles)), plot_path)
        out["plot"] = str(plot_path)
    if result.stable:
        barrier = (
            "none (no saddle on the rim)"
            if result.barrier is None
            else f"{result.barrier:.5g} k rad^2"
        )
        text = (
            f"  stable centre; basin area {result.area:.5g} R^2, lowest barrier {barrier},"
            f" {len(result.saddles)} rim saddles"
        )
    else:
        text = "  centre not stable: the basin is empty (area 0)"
    summary = f"sphere r/R = {ratio:.6g}, {fingers} fingers, {_offset_text(delta)}\n{text}"
    if "cubic" in out:
        c = out["cubic"]
        summary += f"\n  cubic term: amplitude {c['amplitude']:.5g}, phase {c['phase']:.3g} rad"
    emit(out, as_json, summary=summary)
