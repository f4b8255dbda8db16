"""CLI conventions: -h/--help everywhere, bare groups print help, one error prefix,
-v/-q, Ctrl-C in one line with the resume hint."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import click
import pytest
from click.testing import CliRunner

from simplehands.cli.main import cli

HERE = Path(__file__).resolve().parent


def run(*args: str, **kw: object) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "simplehands.cli.main", *args],
        capture_output=True,
        text=True,
        check=False,
        **kw,  # type: ignore[arg-type]
    )


def _command_paths() -> list[list[str]]:
    """Every command and group, as argument lists (imports the command modules)."""
    paths: list[list[str]] = []

    def walk(group: click.Group, prefix: list[str]) -> None:
        ctx = click.Context(group)
        for name in group.list_commands(ctx):
            cmd = group.get_command(ctx, name)
            assert cmd is not None, name
            paths.append([*prefix, name])
            if isinstance(cmd, click.Group):
                walk(cmd, [*prefix, name])

    walk(cli, [])
    return paths


def test_every_command_answers_h_and_help() -> None:
    runner = CliRunner()
    paths = _command_paths()
    assert len(paths) > 15  # the walk found the subcommands
    for path in [[], *paths]:
        for flag in ("-h", "--help"):
            result = runner.invoke(cli, [*path, flag])
            assert result.exit_code == 0, (path, flag, result.output)
            assert result.output.startswith("Usage: "), (path, flag)


def test_bare_simplehands_prints_help_and_exits_0() -> None:
    proc = run()
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith("Usage: simplehands") and "Commands" in proc.stdout
    assert "completion" in proc.stdout.lower()


@pytest.mark.parametrize("group", ["stability", "sim", "table", "localize"])
def test_a_bare_group_prints_its_help_and_exits_0(group: str) -> None:
    proc = run(group)
    assert proc.returncode == 0, proc.stderr
    assert proc.stdout.startswith(f"Usage: simplehands {group}")


@pytest.mark.parametrize(
    ("args", "where"),
    [(["--no-such-option"], ""), (["table", "build", "--no-such-option"], "table build: ")],
)
def test_a_usage_error_has_one_prefix(args: list[str], where: str) -> None:
    proc = run(*args)
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1
    assert proc.stderr.startswith(f"simplehands: error: {where}No such option")
    assert proc.stderr.count("simplehands") == 1


def test_verbose_and_quiet_are_accepted_before_a_command() -> None:
    for flag in ("-v", "-vv", "-q", "--quiet", "--verbose"):
        proc = run(flag, "table", "-h")
        assert proc.returncode == 0, (flag, proc.stderr)


def test_ctrl_c_prints_one_line_with_the_resume_hint(tmp_path: Path) -> None:
    out = tmp_path / "t"
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(HERE.parent / "tables"), env.get("PYTHONPATH", "")])
    env["SIMPLEHANDS_TEST_SLOW"] = "0.02"
    cmd = [sys.executable, "-m", "simplehands.cli.main", "table", "build", "--out", str(out)]
    cmd += ["--generator", "random_generator:sample", "--samples", "400", "--chunk-size", "10"]
    cmd += ["--workers", "0"]
    proc = subprocess.Popen(cmd, env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline and not list(out.glob("part-*.parquet")):
        time.sleep(0.05)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    lines = [line for line in err.splitlines() if line.strip()]
    assert lines[-1].startswith("simplehands: interrupted; ")
    assert "--resume" in lines[-1]
    assert "Traceback" not in err


def test_predict_help_shows_the_syntax_that_works() -> None:
    # The help once offered "give them after the option", which click refuses.
    result = CliRunner().invoke(cli, ["localize", "predict", "-h"])
    assert "--encoders 0.9 --encoders 0.8" in " ".join(result.output.split())
    assert "after the option" not in result.output


@pytest.mark.parametrize(
    ("words", "cword", "expect"),
    [("simplehands tab", 1, "plain,table"), ("simplehands table build --ou", 3, "plain,--out")],
)
def test_shell_completion_completes_commands_and_options(
    words: str, cword: int, expect: str
) -> None:
    # What the line of docs/guide/cli.md installs: bash asks the program itself.
    env = dict(os.environ, COMP_WORDS=words, COMP_CWORD=str(cword))
    env["_SIMPLEHANDS_COMPLETE"] = "bash_complete"
    proc = run(env=env)
    assert proc.returncode == 0, proc.stderr
    assert expect in proc.stdout.splitlines()


def test_shell_completion_script_is_generated_for_each_shell() -> None:
    for shell in ("bash", "zsh", "fish"):
        proc = run(env=dict(os.environ, _SIMPLEHANDS_COMPLETE=f"{shell}_source"))
        assert proc.returncode == 0, (shell, proc.stderr)
        assert "_SIMPLEHANDS_COMPLETE" in proc.stdout, shell
