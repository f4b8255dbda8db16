"""``simplehands design``: one-line errors, exit 2, nothing written."""

from __future__ import annotations

from pathlib import Path

import pytest

from simplehands.cli.main import main


@pytest.mark.parametrize(
    "args",
    [
        ("search", "--trials", "0"),
        ("search", "--seeds", "0"),
        ("search", "--workers", "-1"),
        ("search", "--resume"),
        ("search", "--objects", "nothing:3"),
    ],
)
def test_bad_search_input(
    args: tuple[str, ...], tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "study"
    with pytest.raises(SystemExit) as exc:
        main(["design", args[0], "--out", str(out), *args[1:]])
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and err.startswith("simplehands: error:")
    assert not (out / "study.json").exists()


def test_report_of_a_folder_without_a_study(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    with pytest.raises(SystemExit) as exc:
        main(["design", "report", str(tmp_path)])
    assert exc.value.code == 2
    assert "no design study" in capsys.readouterr().err
