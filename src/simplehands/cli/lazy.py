"""A click group that imports a subcommand's module only when it runs.

``simplehands --help`` must answer in well under a second, so the science stack
(numpy, scipy, MuJoCo, pyarrow, scikit-learn) is imported inside commands, and the
command modules themselves are imported only when the command is invoked. The short
help shown in listings is given here, so listing imports nothing.
"""

from __future__ import annotations

import importlib

import click


class LazyGroup(click.Group):
    """A :class:`click.Group` whose subcommands are ``"module:attribute"`` strings.

    Parameters
    ----------
    lazy_commands : dict of str to (str, str)
        Command name -> (import path ``"pkg.module:attr"``, one-line help).
    """

    def __init__(
        self, *args: object, lazy_commands: dict[str, tuple[str, str]] | None = None, **kw: object
    ) -> None:
        super().__init__(*args, **kw)  # type: ignore[arg-type]
        self.lazy_commands = dict(lazy_commands or {})

    def list_commands(self, ctx: click.Context) -> list[str]:
        return sorted(set(super().list_commands(ctx)) | set(self.lazy_commands))

    def get_command(self, ctx: click.Context, cmd_name: str) -> click.Command | None:
        if cmd_name in self.lazy_commands:
            target, _ = self.lazy_commands[cmd_name]
            module_name, attr = target.split(":")
            return getattr(importlib.import_module(module_name), attr)  # type: ignore[no-any-return]
        return super().get_command(ctx, cmd_name)

    def format_commands(self, ctx: click.Context, formatter: click.HelpFormatter) -> None:
        rows = [(name, help_) for name, (_, help_) in sorted(self.lazy_commands.items())]
        rows += [
            (name, cmd.get_short_help_str())
            for name, cmd in sorted(self.commands.items())
            if name not in self.lazy_commands
        ]
        if rows:
            with formatter.section("Commands"):
                formatter.write_dl(sorted(rows))
