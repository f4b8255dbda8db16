"""Entry point of the ``simplehands`` console script.

Every user error (a :class:`~simplehands.errors.SimpleHandsError` or a click usage
error) becomes one line on stderr and exit code 2, with no traceback.
"""

from __future__ import annotations

import sys

import click

from simplehands.cli.lazy import LazyGroup

COMMANDS: dict[str, tuple[str, str]] = {
    "stability": ("simplehands.cli.stability:stability", "Analytic quasi-static models (Sec. 2)."),
    "sim": ("simplehands.cli.sim:sim", "MuJoCo simulation of blind grasps."),
    "table": ("simplehands.cli.table:table", "Grasp tables: build, info, plot (Sec. 3)."),
    "localize": (
        "simplehands.cli.localize:localize",
        "Singulation and pose from finger encoders (Sec. 3.3).",
    ),
    "binpick": (
        "simplehands.cli.binpick:binpick",
        "Bin picking: grasp, classify, retry; compare strategies (Sec. 1.1).",
    ),
    "figures": ("simplehands.cli.figures:figures", "Reproduce the paper's Figs. 4-9."),
    "demo": ("simplehands.cli.demo:demo", "Run the main job on the default configuration."),
    "design": ("simplehands.cli.design:design", "Hand design study: search, report (issue 12)."),
}


@click.group(cls=LazyGroup, lazy_commands=COMMANDS, context_settings={"max_content_width": 100})
@click.version_option(package_name="simplehands")
def cli() -> None:
    """simplehands: design, analyse and simulate simple robot hands."""


def _warning_line(
    message: Warning | str,
    category: type[Warning],
    filename: str,
    lineno: int,
    file: object = None,
    line: str | None = None,
) -> None:
    """Print a warning as one line on stderr (no source line, no path)."""
    from simplehands.errors import SimpleHandsWarning

    kind = "" if issubclass(category, SimpleHandsWarning) else f"{category.__name__}: "
    click.echo(f"simplehands: warning: {kind}{message}", err=True)


def main(argv: list[str] | None = None) -> None:
    """Run the CLI; user errors print one line and exit with code 2."""
    import warnings

    from simplehands.errors import SimpleHandsError

    warnings.showwarning = _warning_line
    try:
        rv = cli.main(args=argv, prog_name="simplehands", standalone_mode=False)
    except click.exceptions.Exit as exc:
        sys.exit(exc.exit_code)
    except click.exceptions.Abort:
        click.echo("simplehands: aborted", err=True)
        sys.exit(130)
    except click.UsageError as exc:
        where = f"{exc.ctx.command_path}: " if exc.ctx is not None else ""
        click.echo(f"simplehands: error: {where}{exc.format_message()}", err=True)
        sys.exit(2)
    except click.ClickException as exc:
        click.echo(f"simplehands: error: {exc.format_message()}", err=True)
        sys.exit(exc.exit_code)
    except SimpleHandsError as exc:
        click.echo(f"simplehands: error: {exc}", err=True)
        sys.exit(2)
    sys.exit(rv if isinstance(rv, int) else 0)


if __name__ == "__main__":  # pragma: no cover
    main()
