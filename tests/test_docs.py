"""Every fenced code block of README.md and docs/ runs; shown output is compared.

The convention (docs/guide/development.md, "Code blocks in the README and the docs are
tests"):

- ``console`` blocks: ``$ `` lines are bash commands (``\\`` continues one), run in a
  fresh temporary folder; the lines up to the next ``$ `` are the expected output
  (stdout and stderr together; none shown: not compared, but no traceback).
  ``...`` matches any lines; text after two spaces and
  ``# `` on an output line is a comment of the doc; numbers compare to a relative
  1e-6; wall-clock times (a number before ``ms wall`` / ``s wall``, or a duration
  ``in 9.6 s``) are not compared.
- ``python`` blocks run in order, one namespace a page; a block of ``>>> `` lines is a
  doctest, its output compared (numbers to a relative 1e-6).
- other blocks (bash, text, none) are not run.
- ``<!-- doc-test: skip (reason) -->`` before a block: not run;
  ``<!-- doc-test: no-output (reason) -->``: run, output not compared.
"""

from __future__ import annotations

import doctest
import math
import os
import re
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PAGES = [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md"))]
FENCE = re.compile(r"^```(\w*)\s*$")
MARK = re.compile(r"^<!-- doc-test: (skip|no-output)\b(.*)-->\s*$")
NUMBER = re.compile(r"[-+]?(?:\d+\.\d*|\.\d+|\d+)(?:[eE][-+]?\d+)?")
WALL = re.compile(r"[-+]?\d+(?:\.\d+)?\s*(?:ms|s|us)\s+wall")
#: A duration in a summary ("built ... in 9.6 s"): wall-clock too.
DURATION = re.compile(r"\bin [-+]?\d+(?:\.\d+)?\s*(?:ms|s|us|min)\b")
#: Numbers printed by the code agree with the docs to this relative tolerance (the docs
#: show what one machine printed; the last digits of a float may differ on another).
RTOL = 1e-6
#: Seconds one block may take: the docs show what runs in seconds; a block that needs
#: minutes is marked skip with its reason.
BLOCK_TIMEOUT = 300


@dataclass(frozen=True)
class Block:
    page: Path
    line: int
    lang: str
    text: str
    mark: str  # "", "skip" or "no-output"

    @property
    def id(self) -> str:
        return f"{self.page.relative_to(ROOT)}:{self.line}"


def blocks(page: Path) -> list[Block]:
    lines = page.read_text(encoding="utf-8").splitlines()
    found: list[Block] = []
    i = 0
    while i < len(lines):
        m = FENCE.match(lines[i])
        if not m:
            i += 1
            continue
        lang, start = m.group(1), i
        j = i + 1
        while j < len(lines) and not lines[j].startswith("```"):
            j += 1
        k = start - 1
        while k >= 0 and not lines[k].strip():
            k -= 1
        mark = MARK.match(lines[k]) if k >= 0 else None
        found.append(
            Block(page, start + 1, lang, "\n".join(lines[i + 1 : j]), mark.group(1) if mark else "")
        )
        i = j + 1
    return found


ALL = [b for p in PAGES for b in blocks(p)]
RUN = [b for b in ALL if b.lang in ("console", "python") and b.mark != "skip"]


def test_every_skip_says_why() -> None:
    for page in PAGES:
        for n, line in enumerate(page.read_text(encoding="utf-8").splitlines(), 1):
            m = MARK.match(line)
            if m:
                assert m.group(2).strip().startswith("("), f"{page}:{n}: give the reason"


def _normalize(line: str) -> str:
    line = re.sub(r"\s{2,}# .*$", "", line)  # a comment of the doc
    line = WALL.sub("<wall>", line)
    line = DURATION.sub("in <time>", line)
    return " ".join(line.split())


def _same_line(got: str, want: str) -> bool:
    g, w = _normalize(got), _normalize(want)
    if NUMBER.sub("#", g) != NUMBER.sub("#", w):
        return False
    for a, b in zip(NUMBER.findall(g), NUMBER.findall(w), strict=True):
        x, y = float(a), float(b)
        if not math.isclose(x, y, rel_tol=RTOL, abs_tol=1e-12):
            return False
    return True


def _matches(got: list[str], want: list[str]) -> bool:
    """Line by line, ``...`` in ``want`` matching any run of lines."""
    got = [g for g in got if g.strip()]
    want = [w for w in want if w.strip()]
    memo: dict[tuple[int, int], bool] = {}

    def match(i: int, j: int) -> bool:
        if (i, j) in memo:
            return memo[(i, j)]
        if j == len(want):
            ok = i == len(got)
        elif want[j].strip() == "...":
            ok = match(i, j + 1) or (i < len(got) and match(i + 1, j))
        else:
            ok = i < len(got) and _same_line(got[i], want[j]) and match(i + 1, j + 1)
        memo[(i, j)] = ok
        return ok

    return match(0, 0)


def _console_steps(text: str) -> list[tuple[str, list[str]]]:
    steps: list[tuple[str, list[str]]] = []
    lines = text.splitlines()
    i = 0
    while i < len(lines):
        if not lines[i].startswith("$ "):
            i += 1
            continue
        cmd = lines[i][2:]
        while cmd.rstrip().endswith("\\") and i + 1 < len(lines):
            i += 1
            cmd = cmd.rstrip()[:-1] + " " + lines[i].strip()
        out: list[str] = []
        i += 1
        while i < len(lines) and not lines[i].startswith("$ "):
            out.append(lines[i])
            i += 1
        steps.append((cmd, out))
    return steps


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["PATH"] = os.pathsep.join([str(Path(sys.executable).parent), env.get("PATH", "")])
    env.setdefault("MUJOCO_GL", "egl")
    env.pop("DISPLAY", None)  # `sim view` must refuse, not open a window
    env["COLUMNS"] = "100"
    return env


def _run_console(block: Block, cwd: Path) -> None:
    for cmd, want in _console_steps(block.text):
        proc = subprocess.run(
            ["bash", "-c", cmd],
            cwd=cwd,
            env=_env(),
            capture_output=True,
            text=True,
            timeout=BLOCK_TIMEOUT,
            check=False,
        )
        got = (proc.stdout + proc.stderr).splitlines()
        if block.mark == "no-output" or not any(w.strip() for w in want):
            assert "Traceback" not in proc.stderr, (cmd, proc.stderr)
            continue
        assert _matches(got, want), (
            f"{block.id}: $ {cmd}\n--- docs show:\n"
            + "\n".join(want)
            + "\n--- it printed:\n"
            + "\n".join(got)
        )


class _Checker(doctest.OutputChecker):
    def check_output(self, want: str, got: str, optionflags: int) -> bool:
        if super().check_output(want, got, optionflags):
            return True
        return _matches(got.splitlines(), want.splitlines())


_NAMESPACES: dict[Path, dict[str, object]] = {}


def _run_python(block: Block) -> None:
    ns = _NAMESPACES.setdefault(block.page, {"__name__": "__doc_example__"})
    if ">>> " in block.text and block.mark != "no-output":
        test = doctest.DocTestParser().get_doctest(block.text, ns, block.id, str(block.page), 0)
        runner = doctest.DocTestRunner(checker=_Checker(), optionflags=doctest.ELLIPSIS)
        runner.run(test, clear_globs=False)
        ns.update(test.globs)  # DocTest copies its globals; later blocks see these names
        assert runner.failures == 0, f"{block.id}: doctest failed (output above)"
        return
    source = block.text
    if ">>> " in source:  # no-output: run the statements only
        source = "\n".join(
            line[4:] for line in source.splitlines() if line.startswith((">>> ", "... "))
        )
    exec(compile(source, block.id, "exec"), ns)


@pytest.mark.integration
@pytest.mark.parametrize("block", RUN, ids=[b.id for b in RUN])
def test_a_doc_block_runs(
    block: Block, tmp_path_factory: pytest.TempPathFactory, monkeypatch: pytest.MonkeyPatch
) -> None:
    # One folder a page, so that a later block finds what an earlier one wrote.
    cwd = tmp_path_factory.getbasetemp() / ("doc-" + re.sub(r"\W", "_", str(block.page.name)))
    cwd.mkdir(exist_ok=True)
    monkeypatch.chdir(cwd)
    if block.lang == "console":
        _run_console(block, cwd)
    else:
        _run_python(block)


def test_the_readme_is_a_short_front_page() -> None:
    text = (ROOT / "README.md").read_text(encoding="utf-8")
    assert len(text.splitlines()) <= 200
    # The two-command Quickstart, exactly.
    assert (
        "make demo   # creates .venv, installs, runs the main job on the default configuration\n"
        "make test   # creates .venv, installs with test extras, runs lint, types and the whole"
        " suite\n"
    ) in text
    # Every relative link of the README points at a file of the repository.
    for target in re.findall(r"\]\(([^)#:]+)(?:#[^)]*)?\)", text):
        assert (ROOT / target).exists(), target


def test_mkdocs_nav_lists_every_page() -> None:
    nav = (ROOT / "mkdocs.yml").read_text(encoding="utf-8")
    for page in sorted((ROOT / "docs").rglob("*.md")):
        rel = page.relative_to(ROOT / "docs").as_posix()
        assert rel in nav, f"{rel} is not in mkdocs.yml's nav"
