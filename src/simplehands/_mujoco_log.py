"""Where MuJoCo's warnings go: nowhere unless asked, never ``MUJOCO_LOG.TXT`` here.

MuJoCo's default warning handler appends every warning to ``MUJOCO_LOG.TXT`` in the
current folder (and prints it), so a user's working folder fills with a log they did
not ask for. :func:`route_mujoco_log` installs a handler that passes each warning to
the ``simplehands.mujoco`` logger at DEBUG level, and appends it to the file named by
the environment variable ``SIMPLEHANDS_MUJOCO_LOG`` when that is set. The simulation
itself still reads the warnings it needs from ``MjData.warning`` (``sim.physics``).
"""

from __future__ import annotations

import logging
import os
import time

import mujoco

#: Environment variable naming a file that MuJoCo's warnings are appended to.
LOG_ENV = "SIMPLEHANDS_MUJOCO_LOG"

_logger = logging.getLogger("simplehands.mujoco")


def _on_warning(message: str) -> None:
    _logger.debug("MuJoCo warning: %s", message)
    path = os.environ.get(LOG_ENV)
    if not path:
        return
    try:
        with open(path, "a", encoding="utf-8") as fh:
            fh.write(f"{time.strftime('%Y-%m-%dT%H:%M:%S')} WARNING: {message}\n")
    except OSError as exc:
        # A warning handler runs inside a MuJoCo step: it must never raise.
        _logger.debug("cannot append to %s=%r: %s", LOG_ENV, path, exc)


def route_mujoco_log() -> None:
    """Install the handler (idempotent: MuJoCo keeps one handler per process)."""
    mujoco.set_mju_user_warning(_on_warning)
