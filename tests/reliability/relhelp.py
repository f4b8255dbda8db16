"""Helpers of the fault and fuzz suite: the CLI as a user runs it."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path

import pytest

#: The console script of this environment.
SIMPLEHANDS = str(Path(sys.executable).with_name("simplehands"))
#: A tiny bin campaign (cylinders; a 10-grasp table): a few seconds an attempt.
CAMPAIGN = ("--objects", "cylinder:3", "--attempts", "2", "--table-samples", "10")


def env() -> dict[str, str]:
    e = dict(os.environ)
    e.setdefault("MUJOCO_GL", "egl")
    e.pop("SIMPLEHANDS_MUJOCO_LOG", None)
    return e


def run_cli(*args: str, cwd: Path, timeout: float = 300) -> subprocess.CompletedProcess[str]:
    """Run ``simplehands ARGS`` in a fresh process, as a user would."""
    return subprocess.run(
        [SIMPLEHANDS, *args], cwd=cwd, env=env(), capture_output=True, text=True, timeout=timeout
    )


def start_cli(*args: str, cwd: Path) -> subprocess.Popen[str]:
    """Start ``simplehands ARGS`` as the leader of its own process group.

    :func:`ctrl_c` then signals the whole group, as a terminal's Ctrl-C does (every
    worker process gets it too).
    """
    return subprocess.Popen(
        [SIMPLEHANDS, *args],
        cwd=cwd,
        env=env(),
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )


def ctrl_c(proc: subprocess.Popen[str]) -> None:
    """SIGINT to the process group of ``proc``, as a terminal sends it."""
    os.killpg(proc.pid, signal.SIGINT)


def wait_for(cond: Callable[[], bool], proc: subprocess.Popen[str], timeout: float) -> None:
    """Wait until ``cond()`` holds; fail (killing ``proc``) if it never does."""
    t0 = time.monotonic()
    while not cond():
        if proc.poll() is not None:
            _, err = proc.communicate()
            pytest.fail(f"the process ended (rc {proc.returncode}) too early: {err[-2000:]}")
        if time.monotonic() - t0 > timeout:
            proc.send_signal(signal.SIGKILL)
            proc.communicate()
            pytest.fail(f"the condition did not hold within {timeout} s")
        time.sleep(0.1)


def journal_records(path: Path) -> int:
    """Complete record lines in a campaign journal (0 if there is none)."""
    try:
        text = path.read_text(encoding="utf-8")
    except FileNotFoundError:
        return 0
    return sum(1 for line in text.split("\n")[:-1] if line.startswith('{"record"'))


def stderr_lines(text: str) -> list[str]:
    return [line for line in text.splitlines() if line.strip()]
