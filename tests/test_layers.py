"""The layers contract of ARCHITECTURE.md, enforced by import-linter in ``make lint``.

The contract lives in ``pyproject.toml``; these tests check that it says what
ARCHITECTURE.md says, that it holds today, and that it fails on an upward import,
lazy (function-level) ones included.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import tomllib
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
LINT = Path(sys.executable).with_name("lint-imports")


def _contracts() -> list[dict[str, object]]:
    data = tomllib.loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    contracts: list[dict[str, object]] = data["tool"]["importlinter"]["contracts"]
    return contracts


def _lint(src: Path) -> subprocess.CompletedProcess[str]:
    """lint-imports with the project's contracts over the package found in ``src``."""
    env = dict(os.environ, PYTHONPATH=str(src))
    return subprocess.run(
        [str(LINT), "--no-cache", "--config", str(ROOT / "pyproject.toml")],
        capture_output=True,
        text=True,
        env=env,
        cwd=src,
        timeout=300,
        check=False,
    )


def test_the_contract_lists_the_layers_of_architecture_md() -> None:
    text = (ROOT / "ARCHITECTURE.md").read_text(encoding="utf-8")
    declared = re.search(r"^Layers, top to bottom: (.+)$", text, re.MULTILINE)
    assert declared, "ARCHITECTURE.md must state 'Layers, top to bottom: ...'"
    layers = [s.strip().strip("`") for s in declared.group(1).rstrip(".").split(",")]
    (contract,) = [c for c in _contracts() if c["type"] == "layers"]
    assert contract["layers"] == layers
    # Every subpackage of simplehands is in a layer (exhaustive).
    packages = {
        p.name for p in (ROOT / "src" / "simplehands").iterdir() if (p / "__init__.py").exists()
    }
    in_layers = {name.strip() for layer in layers for name in layer.split("|")}
    assert packages == in_layers
    assert contract["exhaustive"] is True


@pytest.fixture(scope="module")
def copy_of_src(tmp_path_factory: pytest.TempPathFactory) -> Path:
    dst = tmp_path_factory.mktemp("src")
    shutil.copytree(
        ROOT / "src" / "simplehands",
        dst / "simplehands",
        ignore=shutil.ignore_patterns("__pycache__"),
    )
    return dst


def test_the_package_keeps_every_contract(copy_of_src: Path) -> None:
    result = _lint(copy_of_src)
    assert result.returncode == 0, result.stdout + result.stderr
    assert "0 broken" in result.stdout


@pytest.mark.parametrize(
    ("module", "injected", "broken"),
    [
        # A lazy (function-level) upward import: plots -> tasks.
        (
            "plots/table.py",
            "\n\ndef _upward() -> None:\n    from simplehands.tasks.binpick import tables\n",
            "simplehands.plots.table -> simplehands.tasks.binpick.tables",
        ),
        # A top-level one: geometry -> cli.
        (
            "geometry/polygon.py",
            "\nimport simplehands.cli.output\n",
            "simplehands.geometry.polygon -> simplehands.cli.output",
        ),
        # Side by side: sim never imports stability.
        (
            "sim/settle.py",
            "\n\ndef _sideways() -> None:\n    import simplehands.stability.sphere\n",
            "simplehands.sim.settle -> simplehands.stability.sphere",
        ),
    ],
)
def test_an_injected_upward_import_breaks_the_contract(
    tmp_path: Path, copy_of_src: Path, module: str, injected: str, broken: str
) -> None:
    src = tmp_path / "src"
    shutil.copytree(copy_of_src, src)
    target = src / "simplehands" / module
    target.write_text(target.read_text(encoding="utf-8") + injected, encoding="utf-8")
    result = _lint(src)
    assert result.returncode != 0
    assert "BROKEN" in result.stdout
    assert broken in result.stdout, result.stdout
