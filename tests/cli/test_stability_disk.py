"""``simplehands stability disk``: JSON output, plot file, one-line errors."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest
from click.testing import CliRunner

from simplehands.cli.main import cli, main

#: The CLI prints the library's floats; closed forms hold to round-off.
ROUNDOFF = 1e-12


def run_json(*args: str) -> dict[str, object]:
    res = CliRunner().invoke(cli, ["stability", "disk", *args, "--json"])
    assert res.exit_code == 0, res.output
    out: dict[str, object] = json.loads(res.output)
    return out


def test_two_fingers_saddle() -> None:
    out = run_json("--fingers", "2", "--radius", "0.5")
    # Eigenvalues +-2k whatever the radius; U = k (x^2 + a^2 - y^2) in [0, 2 k a^2].
    assert out["eigenvalues"] == pytest.approx([-2.0, 2.0], abs=ROUNDOFF)
    assert out["potential_min"] == pytest.approx(0.0, abs=ROUNDOFF)
    assert out["potential_max"] == pytest.approx(0.5, abs=ROUNDOFF)


def test_four_fingers_constant() -> None:
    out = run_json("--fingers", "4", "--radius", "2", "--stiffness", "3")
    assert out["eigenvalues"] == pytest.approx([0.0, 0.0], abs=ROUNDOFF)
    assert out["potential_min"] == pytest.approx(2 * 3 * 4, rel=ROUNDOFF)
    assert out["potential_max"] == pytest.approx(2 * 3 * 4, rel=ROUNDOFF)


def test_summary_and_plot(tmp_path: Path) -> None:
    target = tmp_path / "sub" / "disk.png"
    res = CliRunner().invoke(cli, ["stability", "disk", "--fingers", "4", "--plot", str(target)])
    assert res.exit_code == 0, res.output
    assert "eigenvalues at the centre" in res.output
    assert target.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert list(target.parent.iterdir()) == [target]  # no temporary file left


@pytest.mark.parametrize(
    "args",
    [
        ["--fingers", "1"],
        ["--fingers", "x"],
        ["--radius", "0"],
        ["--radius", "nan"],
        ["--stiffness", "-2"],
        ["--plot", "out.txt"],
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
        main(["stability", "disk", *args])
    assert exc.value.code == 2
    err = capsys.readouterr()
    assert err.err.count("\n") == 1 and "Traceback" not in err.err
    assert err.out == ""
    assert list(tmp_path.iterdir()) == []


def test_bad_input_exit_status_in_a_subprocess(tmp_path: Path) -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "simplehands.cli.main", "stability", "disk", "--radius", "-1"],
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
        "r = CliRunner().invoke(cli, ['stability', 'disk', '--help'])\n"
        "assert r.exit_code == 0, r.output\n"
        "print(','.join(m for m in ('numpy', 'scipy', 'matplotlib') if m in sys.modules))\n"
    )
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert proc.stdout.strip() == ""
