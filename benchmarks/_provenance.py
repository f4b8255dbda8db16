"""Where and when a benchmark ran: the ``provenance`` block of every results JSON.

``benchmarks/results_pages.py`` turns the results JSON into the pages under
``docs/results/``; each page shows this block, so a figure always comes with the command
that measured it, the commit of the code, the machine, the date and the load.
"""

from __future__ import annotations

import datetime
import os
import platform
import shlex
import subprocess
import sys
from pathlib import Path
from typing import Any

_REPO = Path(__file__).resolve().parent.parent


def _commit() -> str | None:
    """``git rev-parse HEAD`` of this checkout, with ``+dirty`` when files are changed
    (the figures then belong to uncommitted code); None outside a git checkout."""
    try:
        head = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=_REPO, capture_output=True, text=True, check=True
        ).stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"],
            cwd=_REPO,
            capture_output=True,
            text=True,
            check=True,
        ).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return None
    return head + ("+dirty" if dirty else "")


def _cpu_model() -> str | None:
    """The CPU's model name (``/proc/cpuinfo`` on Linux), None where unknown."""
    from simplehands.sim.engine import cpu_model

    name = cpu_model()
    return None if name == "unknown" else name


def provenance() -> dict[str, Any]:
    """The command line, commit, machine, load average and UTC date of this run.

    Returns
    -------
    dict
        ``command`` (this process's command line), ``commit`` (``git rev-parse HEAD`` of
        the checkout holding the script, ``+dirty`` if tracked files differ from it; None
        outside git: a script that imports another checkout's ``simplehands``, such as a
        baseline, records which in its own ``source`` field), ``platform``,
        ``cpu_model``, ``cpus``, ``python``, ``load_average`` (1, 5 and 15 minutes, when this
        is called: the machine is shared) and ``date_utc`` (ISO 8601).
    """
    return {
        "command": shlex.join([Path(sys.executable).name, *sys.argv]),
        "commit": _commit(),
        "platform": platform.platform(),
        "cpu_model": _cpu_model(),
        "cpus": os.cpu_count(),
        "python": platform.python_version(),
        "load_average": list(os.getloadavg()),
        "date_utc": datetime.datetime.now(datetime.UTC).isoformat(timespec="seconds"),
    }
