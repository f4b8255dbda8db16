"""``simplehands stability prism`` / ``nonisolated``: JSON output, plots, bad input."""

from __future__ import annotations

import json
import math
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from simplehands.cli.main import cli, main


def run_json(*args: str) -> dict:  # type: ignore[type-arg]
    res = CliRunner().invoke(cli, ["stability", *args, "--json"])
    assert res.exit_code == 0, res.output
    return json.loads(res.output)


def test_prism_json_lists_six_minima_in_two_orbits(tmp_path: Path) -> None:
    plot = tmp_path / "fig9.png"
    out = run_json("prism", "--starts", "40", "--seed", "1", "--plot", str(plot))
    minima = out["minima"]
    assert len(minima) == 6
    assert sorted(m["face"] for m in minima) == ["down"] * 3 + ["up"] * 3
    assert len(out["orbits"]) == 2
    for m in minima:
        assert set(m) >= {"x", "y", "psi", "face", "energy", "hessian_eigenvalues", "orbit"}
        assert min(m["hessian_eigenvalues"]) > 0 and m["smooth"]
        # The three wells of one face share the energy (3-fold symmetry).
        assert m["energy"] == pytest.approx(minima[0]["energy"], rel=1e-9)
    assert plot.stat().st_size > 10_000


def test_prism_summary_and_custom_vertices() -> None:
    res = CliRunner().invoke(
        cli, ["stability", "prism", "--vertices", "0,0 2,0 2,1.5", "--starts", "20"]
    )
    assert res.exit_code == 0, res.output
    assert "stable poses" in res.output


def test_prism_general_offsets() -> None:
    out = run_json("prism", "--offset", "1.3", "--starts", "30")
    assert out["prism"]["offset"] == 1.3
    assert all(min(m["hessian_eigenvalues"]) > 0 for m in out["minima"])


def test_nonisolated_json(tmp_path: Path) -> None:
    plot = tmp_path / "path.png"
    out = run_json("nonisolated", "--plot", str(plot))
    assert len(out["polygon"]) == 4
    assert out["max_grad_norm"] < 1e-12
    assert out["max_abs_null_eigenvalue"] < 1e-12
    assert out["min_other_eigenvalue"] > 0
    assert out["path_length"] > 2.0
    eig = out["path"]["hessian_eigenvalues"]
    assert len(eig) == out["samples"] and all(abs(e[0]) < 1e-12 for e in eig)
    assert math.isclose(max(out["path"]["grad_norm"]), out["max_grad_norm"])
    assert plot.exists()


@pytest.mark.parametrize(
    "args",
    [
        ["prism", "--vertices", "0,0 1,0 0,1 1,1"],  # self-intersecting
        ["prism", "--vertices", "0,0 1,0 0.5,0.5 0,1"],  # not convex
        ["prism", "--vertices", "0,0 1,0"],  # too few points
        ["prism", "--vertices", "0,0 1,x 0,1"],  # not a number
        ["prism", "--vertices", "0,0 nan,0 0,1"],
        ["prism", "--sides", "1", "1", "5"],  # impossible triangle
        ["prism", "--height", "0"],
        ["prism", "--height", "nan"],
        ["prism", "--sides", "7", "7", "7"],  # too big for the pivots
        ["prism", "--starts", "0"],
        ["prism", "--offset", "nan"],
        ["prism", "--palm-radius", "2"],  # the 3-4-5 prism no longer fits
        ["prism", "--palm-radius", "-1"],
        ["nonisolated", "--half-length", "0.1"],
        ["nonisolated", "--height", "-1"],
    ],
)
def test_bad_input_is_one_line_exit_2(args: list[str], capsys: pytest.CaptureFixture[str]) -> None:
    # In process through the console script's entry point (its error handling).
    with pytest.raises(SystemExit) as exc:
        main(["stability", *args])
    assert exc.value.code == 2
    err = capsys.readouterr()
    assert err.err.count("\n") == 1 and "Traceback" not in err.err
    assert err.out == ""


def test_bad_input_from_the_shell() -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "simplehands.cli.main", "stability", "prism", "--height", "-1"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "height" in proc.stderr
