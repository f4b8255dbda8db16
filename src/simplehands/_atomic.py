"""Write files so that a reader never sees one half-written.

Outputs go to a temporary name in the destination folder and are renamed over the
final name with :func:`os.replace` only once complete; a crash leaves at most a stray
temporary file, never a truncated output.

:func:`tempfile.mkstemp` creates its file with mode 0600 whatever the umask; the final
file is given the mode an ordinary ``open(path, "w")`` would have given it
(``0666 & ~umask``: 0644 under the usual umask 022), so that a shared report or model
stays readable by the colleagues the umask allows.
"""

from __future__ import annotations

import contextlib
import os
import tempfile
import threading
from collections.abc import Iterator
from pathlib import Path

_UMASK_LOCK = threading.Lock()


def current_umask() -> int:
    """The process's umask (read without changing it for other threads)."""
    try:
        # Linux reports it in /proc without the set-and-restore race of os.umask.
        with open("/proc/self/status", encoding="ascii") as fh:
            for line in fh:
                if line.startswith("Umask:"):
                    return int(line.split()[1], 8)
    except (OSError, ValueError):
        pass
    with _UMASK_LOCK:
        mask = os.umask(0o022)
        os.umask(mask)
    return mask


def file_mode() -> int:
    """Mode of a new regular file under the current umask (``0666 & ~umask``)."""
    return 0o666 & ~current_umask()


@contextlib.contextmanager
def atomic_path(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path beside ``path``; rename it to ``path`` on success.

    The temporary name keeps the suffix of ``path`` so that writers that choose a
    format from the suffix (matplotlib, imageio) still do the right thing.
    """
    final = Path(path)
    final.parent.mkdir(parents=True, exist_ok=True)
    fd, tmp_name = tempfile.mkstemp(
        prefix=f".{final.stem}.", suffix=f".tmp{final.suffix}", dir=final.parent
    )
    os.close(fd)
    tmp = Path(tmp_name)
    try:
        yield tmp
        if tmp.exists():
            os.chmod(tmp, file_mode())
        os.replace(tmp, final)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def write_text_atomic(path: str | os.PathLike[str], text: str) -> Path:
    """Write ``text`` to ``path`` atomically and return the final path."""
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)


#: Figure formats a command writes, chosen by the output file's extension.
FIGURE_SUFFIXES = (".png", ".pdf", ".svg")
#: Raster resolution of every figure written (print quality; vector formats ignore it
#: except for rasterized artists).
FIGURE_DPI = 200


def check_figure_path(path: str | os.PathLike[str], param: str = "figure") -> Path:
    """Return ``path`` if its extension is a figure format, else raise naming ``param``.

    Commands call it before they compute, so that a wrong name costs nothing.
    """
    from simplehands.errors import ParameterError

    final = Path(path)
    if final.suffix.lower() not in FIGURE_SUFFIXES:
        raise ParameterError(
            param, str(final), f"a file name ending in {', '.join(FIGURE_SUFFIXES)}"
        )
    return final


def save_figure_atomic(
    fig: object, path: str | os.PathLike[str], *, param: str = "figure", **kwargs: object
) -> Path:
    """Save a matplotlib figure to ``path`` atomically, as PNG, PDF or SVG by its suffix.

    Raster output is at least :data:`FIGURE_DPI`; a ``dpi`` below it is raised to it.
    """
    final = check_figure_path(path, param)
    dpi = kwargs.pop("dpi", FIGURE_DPI)
    kwargs["dpi"] = max(float(dpi), FIGURE_DPI)  # type: ignore[arg-type]
    with atomic_path(final) as tmp:
        fig.savefig(tmp, format=final.suffix.lower().lstrip("."), **kwargs)  # type: ignore[attr-defined]
    return final
