"""Progress of a long build: a live bar on a terminal, periodic log lines otherwise."""

from __future__ import annotations

import sys
import time
from typing import TextIO


class Progress:
    """Report ``done`` of ``total`` units.

    On a terminal the line is redrawn in place at most ~10 times a second; elsewhere
    (logs, CI) one line is printed every ``log_interval`` seconds and at the end, so
    logs stay short.

    Parameters
    ----------
    total : int
        Units of work (samples).
    label : str
        Prefix of every line.
    stream : file, optional
        Where to write; default stderr.
    enabled : bool, optional
        ``False`` silences it; ``None`` (default) enables it.
    log_interval : float
        Seconds between log lines when not on a terminal.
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
        self.enabled = True if enabled is None else enabled
        self.tty = bool(getattr(self.stream, "isatty", lambda: False)())
        self.log_interval = log_interval
        self.done = 0
        self.start = time.perf_counter()
        self._last = self.start

    def update(self, n: int) -> None:
        """Add ``n`` finished units."""
        self.done += n
        now = time.perf_counter()
        if not self.enabled:
            return
        if self.tty and now - self._last >= 0.1:
            self._last = now
            self.stream.write("\r" + self._line(now))
            self.stream.flush()
        elif not self.tty and now - self._last >= self.log_interval:
            self._last = now
            self.stream.write(self._line(now) + "\n")
            self.stream.flush()

    def close(self) -> None:
        """Print the final line."""
        if not self.enabled:
            return
        line = self._line(time.perf_counter())
        self.stream.write(("\r" + line + "\n") if self.tty else (line + "\n"))
        self.stream.flush()

    def _line(self, now: float) -> str:
        elapsed = now - self.start
        frac = self.done / self.total if self.total else 1.0
        rate = self.done / elapsed if elapsed > 0 else 0.0
        eta = (self.total - self.done) / rate if rate > 0 else float("inf")
        bar = "#" * int(30 * frac)
        eta_text = f"{eta:6.0f}s" if eta != float("inf") else "     ?"
        return (
            f"{self.label}: [{bar:<30}] {self.done}/{self.total} "
            f"{100 * frac:5.1f}% {rate:7.1f}/s eta {eta_text}"
        )
