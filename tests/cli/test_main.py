"""The console script: fast help, one-line errors with exit code 2."""

from __future__ import annotations

import subprocess
import sys
import time


def run(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        [sys.executable, "-m", "simplehands.cli.main", *args],
        capture_output=True,
        text=True,
        check=False,
    )


def test_help_is_fast_and_lists_commands() -> None:
    t0 = time.perf_counter()
    proc = run("--help")
    elapsed = time.perf_counter() - t0
    assert proc.returncode == 0
    for name in ("stability", "sim", "table", "localize", "figures", "demo"):
        assert name in proc.stdout
    # A generous bound for a loaded CI machine; interactively it is ~0.15 s.
    assert elapsed < 2.0


def test_help_imports_no_science_stack() -> None:
    code = (
        "import sys\n"
        "from simplehands.cli.main import cli\n"
        "from click.testing import CliRunner\n"
        "CliRunner().invoke(cli, ['--help'])\n"
        "CliRunner().invoke(cli, ['stability', '--help'])\n"
        "CliRunner().invoke(cli, ['sim', '--help'])\n"
        "CliRunner().invoke(cli, ['table', '--help'])\n"
        "CliRunner().invoke(cli, ['localize', '--help'])\n"
        "heavy = [m for m in ('numpy', 'scipy', 'mujoco', 'matplotlib') if m in sys.modules]\n"
        "print(','.join(heavy))\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert proc.stdout.strip() == ""


def test_unknown_command_is_one_line_exit_2() -> None:
    proc = run("no-such-command")
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1
    assert "no-such-command" in proc.stderr
    assert "Traceback" not in proc.stderr
