"""Progress of long work: a live bar with ETA on a terminal, periodic log lines otherwise.

Every long command (table builds, campaigns, figures, videos) reports progress item by
item through :class:`Progress`. On a terminal it is a tqdm bar (rate and ETA) on
stderr; elsewhere (logs, CI, a pipe) it is an INFO line of the ``simplehands`` logger
every ``log_interval`` seconds and one at the end, so logs stay short. The CLI turns it
off with ``--json`` and ``-q`` (the logger's level is then WARNING).

The environment variable ``SIMPLEHANDS_PROGRESS=bar`` draws the bar on any stream (a
CI log that shows carriage returns well, a test); ``--json`` and ``-q`` still win.
"""

from __future__ import annotations

import logging
import os
import sys
import threading
import time
from typing import Any, TextIO

LOG = logging.getLogger("simplehands.progress")
#: Set to ``bar`` to draw the bar whether or not the stream is a terminal.
FORCE_ENV = "SIMPLEHANDS_PROGRESS"


class Progress:
    """Report ``done`` of ``total`` units.

    Parameters
    ----------
    total : int
        Units of work (grasps, trials, figures, frames).
    label : str
        What is counted; the prefix of every line.
    stream : file, optional
        Where the terminal bar goes; default stderr. Whether it is a terminal decides
        between the bar and log lines.
    enabled : bool, optional
        ``False`` silences it; ``None`` (default) or ``True`` enable it unless the
        level of the ``simplehands`` logger is set above INFO (``simplehands -q``).
    log_interval : float
        Seconds between log lines when not on a terminal.

    Notes
    -----
    :meth:`update` may be called from another thread (a Dask client's event handler);
    a lock keeps the count and the output consistent.
    """

    def __init__(
        self,
        total: int,
        label: str = "samples",
        *,
        stream: TextIO | None = None,
        enabled: bool | None = None,
        log_interval: float = 10.0,
    ) -> None:
        self.total = max(int(total), 0)
        self.label = label
        self.stream = stream if stream is not None else sys.stderr
        # `simplehands -q` sets the package logger above INFO, which wins over a
        # caller's True; a library user who configured nothing (level NOTSET) still
        # gets the bar on a terminal.
        pkg = logging.getLogger("simplehands")
        quiet = pkg.level != logging.NOTSET and pkg.level > logging.INFO
        self.enabled = enabled is not False and not quiet
        forced = os.environ.get(FORCE_ENV, "") == "bar"
        self.tty = forced or bool(getattr(self.stream, "isatty", lambda: False)())
        self.log_interval = log_interval
        self.done = 0
        self.start = time.perf_counter()
        self._last = self.start
        self._lock = threading.Lock()
        self._closed = False
        self._logged = -1  # `done` at the last log line (the end is logged once)
        self._bar: Any = None
        if self.enabled and self.tty:
            from tqdm import tqdm

            self._bar = tqdm(
                total=self.total,
                desc=label,
                unit="",
                file=self.stream,
                dynamic_ncols=True,
                leave=True,
                bar_format="{desc}: {percentage:3.0f}%|{bar}| {n_fmt}/{total_fmt} "
                "[{elapsed}<{remaining}, {rate_fmt}]",
            )

    def __enter__(self) -> Progress:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def update(self, n: int = 1) -> None:
        """Add ``n`` finished units."""
        with self._lock:
            self.done += n
            if not self.enabled or self._closed:
                return
            if self._bar is not None:
                self._bar.update(n)
                return
            now = time.perf_counter()
            if now - self._last >= self.log_interval:
                self._last = now
                self._logged = self.done
                LOG.info(self.line(now))

    def close(self) -> None:
        """End the bar, or log the final line."""
        with self._lock:
            if self._closed:
                return
            self._closed = True
            if not self.enabled:
                return
            if self._bar is not None:
                self._bar.close()
            elif self._logged != self.done and self.total > 0:
                # (Nothing to do, e.g. a cached table, is not worth a line.)
                LOG.info(self.line(time.perf_counter()))

    def line(self, now: float | None = None) -> str:
        """One status line: ``label: done/total (pct) rate/s, eta``."""
        now = time.perf_counter() if now is None else now
        elapsed = now - self.start
        frac = self.done / self.total if self.total else 1.0
        rate = self.done / elapsed if elapsed > 0 else 0.0
        eta = (self.total - self.done) / rate if rate > 0 else float("inf")
        eta_text = f"{eta:.0f} s" if eta != float("inf") else "?"
        return (
            f"{self.label}: {self.done}/{self.total} ({100 * frac:.1f}%), "
            f"{rate:.2f}/s, {elapsed:.0f} s elapsed, eta {eta_text}"
        )
