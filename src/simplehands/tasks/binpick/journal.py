"""A campaign's append-only journal of attempt records, and its signal handling.

Every attempt record is appended to ``journal.jsonl`` (one JSON document a line,
flushed and fsynced) as soon as it is made, so that whatever stops a campaign —
Ctrl-C, a second Ctrl-C, SIGTERM from a timeout or a scheduler, kill -9, a full
disk — the finished records are on disk, each once. The journal's lines:

- ``{"journal": 1, "campaign": {...}}``: the header, the campaign that wrote it;
- ``{"start": [strategy, bin]}``: a bin's (re)start; the records of that bin written
  before it are superseded (a bin is rerun whole on ``--resume``, and a rerun bin
  gives the same records, its seeds being fixed);
- ``{"record": {...}}``: one attempt record;
- ``{"done": [strategy, bin]}``: every record of the bin is in.

A last line cut short by kill -9 has no newline and is ignored. :func:`read_journal`
gives every bin's latest records, each record once.
"""

from __future__ import annotations

import contextlib
import json
import os
import signal
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path
from types import FrameType
from typing import Any

from simplehands._atomic import file_mode
from simplehands.errors import SimpleHandsError

JOURNAL_NAME = "journal.jsonl"
JOURNAL_VERSION = 1


class Interrupted(KeyboardInterrupt):
    """The campaign was stopped by a signal (SIGINT or SIGTERM); ``signum`` says which."""

    def __init__(self, signum: int) -> None:
        super().__init__(signal.Signals(signum).name)
        self.signum = signum

    @property
    def exit_code(self) -> int:
        """The shell's convention: 128 + the signal number (130 for SIGINT)."""
        return 128 + self.signum


#: Depth of :func:`critical` sections, and the signals that arrived inside one.
_CRITICAL = [0]
_PENDING: list[int] = []


@contextlib.contextmanager
def critical() -> Iterator[None]:
    """A section a signal must not cut in two (a record kept in memory and journaled).

    Under :func:`stop_on_signals`, a signal that arrives inside it is raised as
    :class:`Interrupted` when the outermost section ends.
    """
    _CRITICAL[0] += 1
    try:
        yield
    finally:
        _CRITICAL[0] -= 1
        if _CRITICAL[0] == 0 and _PENDING:
            raise Interrupted(_PENDING.pop())


@contextlib.contextmanager
def stop_on_signals() -> Iterator[list[int]]:
    """Turn the first SIGINT or SIGTERM into :class:`Interrupted`; ignore the later ones.

    The later signals are noted in the yielded list, not acted on, so that a second
    Ctrl-C cannot interrupt the saving of the records the first one stopped. Outside
    the main thread (where handlers cannot be installed) it does nothing.
    """
    seen: list[int] = []

    def on_signal(signum: int, frame: FrameType | None) -> None:
        seen.append(signum)
        if len(seen) == 1:
            if _CRITICAL[0]:
                _PENDING.append(signum)  # raised when the critical section ends
            else:
                raise Interrupted(signum)

    names = (signal.SIGINT, signal.SIGTERM)
    try:
        old = {s: signal.signal(s, on_signal) for s in names}
    except ValueError:  # not the main thread
        yield seen
        return
    try:
        yield seen
    finally:
        _PENDING.clear()
        for s, handler in old.items():
            signal.signal(s, handler)


@dataclass
class Journal:
    """The append-only journal of one campaign (or comparison) in ``folder``.

    Parameters
    ----------
    folder : path
        Where ``journal.jsonl`` lives (the report folder).
    campaign : dict
        What identifies the campaign (spec and strategies); a resumed journal must
        have been written by the same one.
    resume : bool
        Keep the bins already done in an existing journal; else an existing journal
        is refused.
    """

    folder: Path
    campaign: dict[str, Any]
    resume: bool = False
    done: dict[tuple[str, int], list[dict[str, Any]]] = field(default_factory=dict)
    _fh: Any = None

    def __post_init__(self) -> None:
        self.folder = Path(self.folder)
        path = self.path
        if path.exists():
            if not self.resume:
                raise SimpleHandsError(
                    f"{path} holds the journal of an unfinished campaign; pass --resume to "
                    "finish it, or choose another --report folder"
                )
            header, bins, finished = read_journal(path)
            if header != _plain(self.campaign):
                raise SimpleHandsError(
                    f"{path} is the journal of another campaign; --resume needs the same "
                    "options as the interrupted run"
                )
            self.done = {k: v for k, v in bins.items() if k in finished}

    @property
    def path(self) -> Path:
        return self.folder / JOURNAL_NAME

    def _write(self, doc: dict[str, Any]) -> None:
        try:
            self._append(doc)
        except OSError as exc:
            self.close()
            raise SimpleHandsError(
                f"{self.path} cannot be appended to ({exc.strerror or exc}); the records "
                "written before are in it"
            ) from None

    def _append(self, doc: dict[str, Any]) -> None:
        if self._fh is None:
            self.folder.mkdir(parents=True, exist_ok=True)
            new = not self.path.exists()
            if not new:
                _drop_cut_line(self.path)
            fd = os.open(self.path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, file_mode())
            self._fh = os.fdopen(fd, "a", encoding="utf-8")
            if new:
                self._append({"journal": JOURNAL_VERSION, "campaign": _plain(self.campaign)})
        # NaN stays NaN (Python's JSON reads it back), so a resumed record is the record.
        self._fh.write(json.dumps(doc, default=_default) + "\n")
        self._fh.flush()
        os.fsync(self._fh.fileno())

    def start(self, strategy: str, b: int) -> None:
        """Bin ``b`` of ``strategy`` starts (again): its earlier records are superseded."""
        self._write({"start": [strategy, b]})

    def record(self, rec: dict[str, Any]) -> None:
        """Append one attempt record."""
        self._write({"record": rec})

    def finish(self, strategy: str, b: int) -> None:
        """Every record of bin ``b`` of ``strategy`` is in."""
        self._write({"done": [strategy, b]})

    def close(self) -> None:
        if self._fh is not None:
            fh, self._fh = self._fh, None
            # Its lines were flushed and fsynced as they were written.
            with contextlib.suppress(OSError):
                fh.close()

    def remove(self) -> None:
        """Delete the journal (once its records are saved in ``results.json``)."""
        self.close()
        self.path.unlink(missing_ok=True)


def _drop_cut_line(path: Path) -> None:
    """Truncate a last line that a kill cut short (no newline), before appending."""
    with open(path, "rb+") as fh:
        data = fh.read()
        if data and not data.endswith(b"\n"):
            fh.truncate(data.rfind(b"\n") + 1)


def read_journal(
    path: Path,
) -> tuple[dict[str, Any], dict[tuple[str, int], list[dict[str, Any]]], set[tuple[str, int]]]:
    """The header, every bin's latest records, and the bins done, of a journal file.

    Raises
    ------
    SimpleHandsError
        If the file cannot be read or a complete line is not a journal line.
    """
    try:
        text = path.read_text(encoding="utf-8")
    except (OSError, UnicodeDecodeError) as exc:
        raise SimpleHandsError(f"{path} cannot be read: {exc}") from None
    lines = text.split("\n")
    lines.pop()  # the text after the last newline: empty, or a line cut short by a kill
    header: dict[str, Any] | None = None
    bins: dict[tuple[str, int], list[dict[str, Any]]] = {}
    finished: set[tuple[str, int]] = set()
    for n, line in enumerate(lines, 1):
        try:
            doc = json.loads(line)
            if n == 1:
                if doc.get("journal") != JOURNAL_VERSION:
                    raise ValueError("not a journal header")
                header = doc["campaign"]
            elif "record" in doc:
                rec = doc["record"]
                bins.setdefault((rec["strategy"], int(rec["bin"])), []).append(rec)
            elif "start" in doc:
                key = (str(doc["start"][0]), int(doc["start"][1]))
                bins[key] = []
                finished.discard(key)
            elif "done" in doc:
                finished.add((str(doc["done"][0]), int(doc["done"][1])))
            else:
                raise ValueError("unknown line")
        except (ValueError, KeyError, TypeError, IndexError, AttributeError) as exc:
            raise SimpleHandsError(f"{path} line {n} is not a journal line ({exc})") from None
    if header is None:
        raise SimpleHandsError(f"{path} is an empty journal")
    return header, bins, finished


def _plain(obj: Any) -> Any:
    """JSON round trip: tuples become lists, so that headers compare as read back."""
    return json.loads(json.dumps(obj, allow_nan=False, default=_default))


def _default(obj: Any) -> Any:
    import numpy as np

    if isinstance(obj, np.ndarray | np.generic):
        return obj.tolist()
    raise TypeError(f"{type(obj).__name__} is not JSON")
