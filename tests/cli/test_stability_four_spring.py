"""``simplehands stability four-spring``: JSON output, plot file, one-line errors."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from simplehands.cli.main import cli, main


def run_json(*args: str) -> dict[str, object]:
    res = CliRunner().invoke(cli, ["stability", "four-spring", *args, "--json"])
    assert res.exit_code == 0, res.output
    out: dict[str, object] = json.loads(res.output)
    return out


def test_medium_sphere_default_is_stable_with_all_fingers_in_contact() -> None:
    out = run_json("--radius", "1")
    assert out["stable"] is True
    assert out["contact_subset"] == [0, 1, 2]
    lam = out["eigenvalues"]
    assert isinstance(lam, list) and lam[0] == pytest.approx(lam[1], rel=1e-9) and lam[0] > 0


def test_explicit_parameters_and_scale_invariance() -> None:
    # Lengths enter only through r/R: scaling both leaves V unchanged and divides the
    # stiffness (per length^2) by the scale squared.
    a = run_json("--radius", "1", "--palm-radius", "2", "--finger-k", "10", "--motor-k", "1")
    b = run_json("--radius", "3", "--palm-radius", "6", "--finger-k", "10", "--motor-k", "1")
    assert b["potential_center"] == pytest.approx(a["potential_center"], rel=1e-12)
    lam_a, lam_b = a["eigenvalues"], b["eigenvalues"]
    assert isinstance(lam_a, list) and isinstance(lam_b, list)
    assert lam_b == pytest.approx([v / 9 for v in lam_a], rel=1e-9)


def test_motor_offset_short_of_contact() -> None:
    out = run_json("--radius", "0.5", "--palm-radius", "1", "--motor-offset", "0.1")
    assert out["contact_subset"] == []
    assert out["stable"] is False


def test_summary_and_plot(tmp_path: Path) -> None:
    target = tmp_path / "f8.png"
    res = CliRunner().invoke(
        cli,
        ["stability", "four-spring", "--fingers", "4", "--palm-radius", "3", "--plot", str(target)],
    )
    assert res.exit_code == 0, res.output
    assert "fingers in contact: [0, 1, 2, 3]" in res.output
    assert target.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize(
    "args",
    [
        ["--radius", "2", "--palm-radius", "1"],
        ["--radius", "-1"],
        ["--palm-radius", "0"],
        ["--finger-k", "0"],
        ["--motor-k", "nan"],
        ["--motor-offset", "inf"],
        ["--fingers", "1"],
        ["--fingers", "40"],
        ["--plot", "f.gif"],
    ],
)
def test_bad_input_is_one_line_exit_2(
    args: list[str],
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    # In process through the console script's entry point (fast); one subprocess
    # test below checks the real exit status.
    monkeypatch.chdir(tmp_path)
    with pytest.raises(SystemExit) as exc:
        main(["stability", "four-spring", *args])
    assert exc.value.code == 2
    err = capsys.readouterr()
    assert err.err.count("\n") == 1 and "Traceback" not in err.err
    assert err.out == ""
    assert list(tmp_path.iterdir()) == []


def test_bad_input_exit_status_in_a_subprocess(tmp_path: Path) -> None:
    proc = subprocess.run(
        [
            sys.executable,
            "-m",
            "simplehands.cli.main",
            "stability",
            "four-spring",
            "--radius",
            "-1",
        ],
        capture_output=True,
        text=True,
        check=False,
        cwd=tmp_path,
    )
    assert proc.returncode == 2
    assert proc.stderr.startswith("simplehands: error: --radius=")
    assert proc.stderr.count("\n") == 1


def test_help_imports_no_science_stack() -> None:
    code = (
        "import sys\n"
        "from click.testing import CliRunner\n"
        "from simplehands.cli.main import cli\n"
        "r = CliRunner().invoke(cli, ['stability', 'four-spring', '--help'])\n"
        "assert r.exit_code == 0, r.output\n"
        "print(','.join(m for m in ('numpy', 'scipy', 'matplotlib') if m in sys.modules))\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert proc.stdout.strip() == ""
