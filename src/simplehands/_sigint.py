"""Ctrl-C belongs to the main process: worker processes started here ignore it.

A terminal sends SIGINT to the whole foreground process group, so every worker
process of a pool or a Dask cluster gets it too and prints its own traceback. An
ignored signal stays ignored across ``exec`` (and Python keeps it ignored at start
up), so workers started inside :func:`workers_ignore_sigint` never see Ctrl-C; the
main process handles it once and stops them.
"""

from __future__ import annotations

import contextlib
import signal
import threading
from collections.abc import Iterator


@contextlib.contextmanager
def workers_ignore_sigint() -> Iterator[None]:
    """Ignore SIGINT while the block starts worker processes (main thread only)."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    old = signal.signal(signal.SIGINT, signal.SIG_IGN)
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, old)


def ignore_sigint() -> None:
    """Worker initializer: Ctrl-C is the parent's to handle (no worker tracebacks)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
