"""``simplehands stability sphere | sphere-sweep | basin``: output, plots, bad input."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from simplehands.cli.main import main

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def run(capsys: pytest.CaptureFixture[str], *args: str) -> tuple[int, str, str]:
    """Run the console script in-process: exit code, stdout, stderr."""
    with pytest.raises(SystemExit) as exc:
        main(["stability", *args])
    out, err = capsys.readouterr()
    code = exc.value.code
    return (0 if code is None else int(code)), out, err


def test_sphere_json_keys_and_values(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "sphere", "--ratio", "0.5", "--json")
    assert code == 0
    data = json.loads(out)
    assert {"ratio", "gradient", "hessian", "eigenvalues", "stable"} <= set(data)
    assert len(data["gradient"]) == 2 and np.shape(data["hessian"]) == (2, 2)
    np.testing.assert_allclose(data["gradient"], 0.0, atol=1e-12)
    lam = data["eigenvalues"]
    assert lam[0] <= lam[1]
    # r/R = 0.5 is below the large-offset crossover (0.506): unstable (Fig. 5).
    assert data["stable"] is False and lam[1] < 0.0


def test_sphere_small_offsets_are_stable(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "sphere", "--ratio", "0.5", "--offset-delta", "0.314", "--json")
    assert code == 0 and json.loads(out)["stable"] is True


def test_sphere_summary_is_readable(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "sphere", "--ratio", "1", "--fingers", "4")
    assert code == 0 and "stable" in out and "eigenvalues" in out


def test_sweep_json(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "sphere-sweep", "--json")
    assert code == 0
    data = json.loads(out)
    assert np.shape(data["eigenvalues"]) == (len(data["ratios"]), 2)
    assert data["crossover_ratio"] == pytest.approx(0.50609, abs=1e-5)


def test_sweep_without_crossover_gives_null(capsys: pytest.CaptureFixture[str]) -> None:
    # A deflection of 1e-9 moves the crossover to (delta/4)^(1/3) ~ 6e-4 R, below
    # the sweep's first ratio (1e-3): every swept size is stable, no sign change.
    code, out, _ = run(capsys, "sphere-sweep", "--offset-delta", "1e-9", "--json")
    assert code == 0
    data = json.loads(out)
    assert data["crossover_ratio"] is None
    assert min(lam[0] for lam in data["eigenvalues"]) > 0.0


def test_basin_at_the_crossover_reports_the_cubic_term(capsys: pytest.CaptureFixture[str]) -> None:
    code, out, _ = run(capsys, "basin", "--ratio", "crossover", "--json")
    assert code == 0
    data = json.loads(out)
    assert data["stable"] is False and data["area"] == 0.0 and data["barrier"] is None
    cubic = data["cubic"]
    assert cubic["amplitude"] > 0.0 and abs(cubic["p"]) < 1e-12 and abs(cubic["q"]) < 1e-12


def test_basin_stable(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    png = tmp_path / "basin.png"
    code, out, _ = run(
        capsys,
        "basin",
        "--ratio",
        "1",
        "--offset-delta",
        str(math.pi / 10),
        "--json",
        "--plot",
        str(png),
    )
    assert code == 0
    data = json.loads(out)
    assert data["stable"] is True and data["area"] > 1.0
    assert len(data["saddles"]) == 3 and data["barrier"] > 0.0
    assert png.read_bytes()[:8] == PNG_MAGIC


@pytest.mark.parametrize("command", ["sphere", "sphere-sweep"])
def test_plot_writes_a_png(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, command: str
) -> None:
    png = tmp_path / "sub" / f"{command}.png"
    code, _, _ = run(capsys, command, "--plot", str(png))
    assert code == 0
    assert png.read_bytes()[:8] == PNG_MAGIC
    assert [p.name for p in png.parent.iterdir()] == [png.name]  # no temp files left


@pytest.mark.parametrize(
    ("args", "name"),
    [
        (["sphere", "--ratio", "0"], "--ratio"),
        (["sphere", "--ratio", "1.5"], "--ratio"),
        (["sphere", "--ratio", "nan"], "--ratio"),
        (["sphere", "--fingers", "2"], "--fingers"),
        (["sphere", "--offset-delta", "-0.1"], "--offset-delta"),
        (["sphere", "--finger-radius", "-1"], "--finger-radius"),
        (["sphere", "--offset", "large", "--offset-delta", "0.1"], "--offset-delta"),
        (["sphere", "--plot", "out.jpg"], "--plot"),
        (["sphere-sweep", "--fingers", "1"], "--fingers"),
        (["sphere-sweep", "--offset-delta", "nan"], "--offset-delta"),
        (["basin", "--ratio", "-1"], "--ratio"),
        (["basin", "--ratio", "big"], "--ratio"),
        (["basin", "--offset-delta", "0"], "--offset-delta"),
    ],
)
def test_bad_input_is_one_line_exit_2(
    capsys: pytest.CaptureFixture[str], args: list[str], name: str
) -> None:
    code, out, err = run(capsys, *args)
    assert code == 2
    assert out == ""
    assert err.count("\n") == 1 and name in err and "Traceback" not in err


def test_exit_code_from_the_console_script() -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "simplehands.cli.main", "stability", "basin", "--ratio", "0"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "--ratio" in proc.stderr
