"""What ran a simulation: the engine, the package and the machine.

Bin outcomes are chaotic: two MuJoCo releases (4.1.0 and 4.2.0 differ by about
1e-14 in the positions of a dropping bin after 16 steps, and by centimetres after
300) or two CPUs take different trajectories from the same seed, so a bin figure is
a draw from a distribution that is tied to the engine and machine that drew it. Every
campaign result records :func:`engine_info` beside its numbers, and a cached training
table is keyed by the engine version (:mod:`simplehands.tasks.binpick.tables`).
"""

from __future__ import annotations

import functools
import platform
from pathlib import Path

import mujoco


def cpu_model() -> str:
    """The CPU's model name (``/proc/cpuinfo`` on Linux), else ``platform.processor()``."""
    try:
        for line in Path("/proc/cpuinfo").read_text(encoding="utf-8").splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


@functools.lru_cache(maxsize=1)
def engine_info() -> dict[str, str]:
    """The versions and the machine a simulation ran on, as JSON-ready strings.

    Returns
    -------
    dict
        ``mujoco`` (the engine's version), ``simplehands``, ``python``, ``machine``
        (e.g. ``x86_64``) and ``cpu`` (the CPU model name).
    """
    import simplehands

    return {
        "mujoco": str(mujoco.__version__),
        "simplehands": simplehands.__version__,
        "python": platform.python_version(),
        "machine": platform.machine(),
        "cpu": cpu_model(),
    }
