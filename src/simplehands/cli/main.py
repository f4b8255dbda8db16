"""Entry point of the ``simplehands`` console script.

Conventions every command follows (docs/guide/cli.md):

- ``-h`` and ``--help`` everywhere; a bare ``simplehands`` (or a bare group such as
  ``simplehands table``) prints its help and exits 0.
- Every user error (a :class:`~simplehands.errors.SimpleHandsError` or a click usage
  error) becomes one line ``simplehands: error: ...`` on stderr and exit code 2, with no
  traceback.
- ``-v`` (more, repeatable) and ``-q`` (less) set the level of the ``simplehands``
  logger, which writes ``simplehands: ...`` lines on stderr; progress lines off a
  terminal are its INFO messages.
- Ctrl-C prints one line (and, for commands that can, how to resume) and exits 130.
"""

from __future__ import annotations

import logging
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
    "reproduce": (
        "simplehands.cli.reproduce:reproduce",
        "Every figure and number of the paper on one page (--quick: minutes).",
    ),
    "demo": ("simplehands.cli.demo:demo", "Run the main job on the default configuration."),
    "design": ("simplehands.cli.design:design", "Hand design study: search, report (issue 12)."),
}


#: Help options of every command (subcommands inherit the context settings).
CONTEXT_SETTINGS = {"max_content_width": 100, "help_option_names": ["-h", "--help"]}


@click.group(
    cls=LazyGroup,
    lazy_commands=COMMANDS,
    context_settings=CONTEXT_SETTINGS,
    invoke_without_command=True,
)
@click.version_option(package_name="simplehands")
@click.option("-v", "--verbose", count=True, help="More log output (-vv: debug).")
@click.option("-q", "--quiet", is_flag=True, help="Only warnings and errors: no progress.")
@click.pass_context
def cli(ctx: click.Context, verbose: int, quiet: bool) -> None:
    """simplehands: design, analyse and simulate simple robot hands.

    Run `simplehands COMMAND -h` for a command's options. Shell completion (bash):
    `eval "$(_SIMPLEHANDS_COMPLETE=bash_source simplehands)"`; zsh and fish likewise
    (docs/guide/cli.md).
    """
    setup_logging(verbose, quiet)
    if ctx.invoked_subcommand is None:
        click.echo(ctx.get_help())


def setup_logging(verbose: int, quiet: bool) -> None:
    """Level of the ``simplehands`` logger: WARNING with ``-q``, INFO by default (progress
    lines off a terminal), DEBUG with ``-vv`` or more; one ``simplehands: ...`` line each.
    """
    level = logging.WARNING if quiet else (logging.DEBUG if verbose >= 2 else logging.INFO)
    logger = logging.getLogger("simplehands")
    logger.setLevel(level)
    if not any(getattr(h, "_simplehands", False) for h in logger.handlers):
        handler = logging.StreamHandler()  # stderr, looked up when each record is written
        handler.setFormatter(logging.Formatter("simplehands: %(message)s"))
        handler._simplehands = True  # type: ignore[attr-defined]
        logger.addHandler(handler)
    logger.propagate = False
    if verbose >= 1:
        # Dask's own INFO lines (cluster start, workers) are for -v only.
        logging.getLogger("distributed").setLevel(logging.INFO if verbose >= 2 else logging.WARNING)


def _resume_hint(argv: list[str]) -> str:
    """`` (...--resume...)`` when the interrupted command takes ``--resume``, else ``""``."""
    cmd: click.Command = cli
    ctx = click.Context(cli)
    for arg in argv:
        if isinstance(cmd, click.Group) and not arg.startswith("-"):
            sub = cmd.get_command(ctx, arg)
            if sub is not None:
                cmd = sub
    if any(p.name == "resume" for p in cmd.params):
        return "; finished parts are kept: run the same command with --resume to continue"
    return ""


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
    args = sys.argv[1:] if argv is None else list(argv)
    try:
        rv = cli.main(args=args, prog_name="simplehands", standalone_mode=False)
    except click.exceptions.Exit as exc:
        sys.exit(exc.exit_code)
    except (click.exceptions.Abort, KeyboardInterrupt):
        click.echo(f"simplehands: interrupted{_resume_hint(args)}", err=True)
        sys.exit(130)
    except click.exceptions.NoArgsIsHelpError as exc:
        # A bare group (``simplehands table``) asks for its help: give it, exit 0.
        click.echo(exc.ctx.get_help() if exc.ctx is not None else cli.get_help(click.Context(cli)))
        sys.exit(0)
    except click.UsageError as exc:
        # "simplehands: error: table build: ..." -- the program's name once.
        path = exc.ctx.command_path if exc.ctx is not None else ""
        where = path.removeprefix("simplehands").strip()
        click.echo(
            f"simplehands: error: {where + ': ' if where else ''}{exc.format_message()}", err=True
        )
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
