"""The pages under docs/results/ are generated from benchmarks/results/*.json and match it."""

from __future__ import annotations

import datetime
import importlib.util
import json
import re
import shutil
import subprocess
import sys
from pathlib import Path
from types import ModuleType

import pytest

ROOT = Path(__file__).resolve().parent.parent
RESULTS = ROOT / "benchmarks" / "results"
PAGES = ROOT / "docs" / "results"


def _load(name: str) -> ModuleType:
    """A module of benchmarks/ (a folder of scripts, not a package)."""
    spec = importlib.util.spec_from_file_location(name, ROOT / "benchmarks" / f"{name}.py")
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


rp = _load("results_pages")


def test_the_committed_pages_are_what_the_json_gives(tmp_path: Path) -> None:
    # Regenerate into a temporary folder: every page there equals the committed one.
    rp.write(rp.render(RESULTS), tmp_path)
    generated = sorted(p.name for p in tmp_path.glob("*.md"))
    assert "index.md" in generated and len(generated) >= 2
    kinds = {json.loads(p.read_text())["benchmark"] for p in RESULTS.rglob("*.json")}
    assert set(generated) == {"index.md"} | {f"{k}.md" for k in kinds}
    for name in generated:
        committed = PAGES / name
        assert committed.exists(), f"{name}: run python benchmarks/results_pages.py"
        assert committed.read_text(encoding="utf-8") == (tmp_path / name).read_text(
            encoding="utf-8"
        ), f"docs/results/{name} differs from the JSON: run python benchmarks/results_pages.py"
    assert rp.main(["--check"]) == 0


def test_a_changed_json_value_shows_up_in_its_page(tmp_path: Path) -> None:
    results = tmp_path / "results"
    shutil.copytree(RESULTS, results)
    path = results / "issue14" / "startup.json"
    doc = json.loads(path.read_text())
    before = rp.render(results)["bench_startup.md"]
    assert f"| median.baseline | {doc['median']['baseline']:.4g} |" in before
    doc["median"]["baseline"] = 98.7654
    path.write_text(json.dumps(doc))
    after = rp.render(results)["bench_startup.md"]
    assert "| median.baseline | 98.77 |" in after
    assert after != before
    out = tmp_path / "pages"
    shutil.copytree(PAGES, out)
    assert rp.main(["--results", str(results), "--out", str(out), "--check"]) == 1


def test_old_files_say_not_recorded_and_new_files_show_their_provenance(tmp_path: Path) -> None:
    old = {"benchmark": "bench_phases", "machine": {"platform": "Linux-x"}, "grasps": 3}
    new = old | {
        "provenance": {
            "command": "python3 benchmarks/bench_phases.py --grasps 3",
            "commit": "0123456789abcdef0123456789abcdef01234567",
            "platform": "Linux-y",
            "cpu_model": "Some CPU @ 2.0GHz",
            "cpus": 2,
            "python": "3.11.7",
            "load_average": [1.5, 1.25, 1.0],
            "date_utc": "2026-12-17T23:10:00+00:00",
        }
    }
    (tmp_path / "old.json").write_text(json.dumps(old))
    (tmp_path / "new.json").write_text(json.dumps(new))
    page = rp.render(tmp_path)["bench_phases.md"]
    old_part = page.split("## `old.json`")[1]
    new_part = page.split("## `new.json`")[1].split("## `old.json`")[0]
    for row in ("command", "commit", "CPU model", "date (UTC)", "load average (1, 5, 15 min)"):
        assert f"| {row} | not recorded |" in old_part
    assert "| machine | Linux-x |" in old_part
    assert "not recorded" not in new_part
    assert "| command | `python3 benchmarks/bench_phases.py --grasps 3` |" in new_part
    assert "| commit | `0123456789abcdef0123456789abcdef01234567` |" in new_part
    assert "| date (UTC) | 2026-12-17T23:10:00+00:00 |" in new_part
    assert "| load average (1, 5, 15 min) | [1.5, 1.25, 1] |" in new_part
    assert "| grasps | 3 |" in new_part
    # What was measured: the first paragraph of the script's docstring.
    assert "MuJoCo steps and CPU time of every phase of a shake+sweep bin grasp" in page


def test_a_json_without_a_benchmark_key_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (tmp_path / "stray.json").write_text(json.dumps({"seconds": 1.0}))
    assert rp.main(["--results", str(tmp_path), "--out", str(tmp_path / "pages")]) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("results_pages: error:") and "stray.json" in err and "\n" not in err
    assert not (tmp_path / "pages").exists()  # nothing half-written


def test_write_removes_stale_generated_pages_only(tmp_path: Path) -> None:
    (tmp_path / "gone.md").write_text(rp.MARK + "\n\n# gone\n")
    (tmp_path / "by-hand.md").write_text("# pasted\n")
    rp.write({"index.md": rp.MARK + "\n"}, tmp_path)
    assert sorted(p.name for p in tmp_path.glob("*.md")) == ["by-hand.md", "index.md"]


def test_provenance_records_command_commit_machine_and_date(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    prov = _load("_provenance")
    monkeypatch.setattr(sys, "argv", ["benchmarks/bench_x.py", "--out", "a b.json"])
    p = prov.provenance()
    assert p["command"].endswith("benchmarks/bench_x.py --out 'a b.json'")
    head = subprocess.run(
        ["git", "rev-parse", "HEAD"], cwd=ROOT, capture_output=True, text=True, check=False
    ).stdout.strip()
    if head:  # a git checkout (an sdist has none, and then commit is None)
        assert re.fullmatch(r"[0-9a-f]{40}(\+dirty)?", p["commit"])
        assert p["commit"].startswith(head)
    date = datetime.datetime.fromisoformat(p["date_utc"])
    assert date.utcoffset() == datetime.timedelta(0)
    assert abs((datetime.datetime.now(datetime.UTC) - date).total_seconds()) < 60
    assert len(p["load_average"]) == 3 and p["cpus"] >= 1
    assert p["platform"] and p["python"].count(".") == 2


def test_figures_become_tables(tmp_path: Path) -> None:
    doc = {
        "benchmark": "bench_x",
        "machine": "Linux-z",  # bench_mug_decomposition writes the platform string alone
        "phases": {"drop": {"steps": 500, "share": 0.125}, "close": {"steps": 1200.0}},
        "runs": [{"workers": 1, "seconds": 2.5}, {"workers": 2, "seconds": 1.25}],
        "long": list(range(7)),
        "short": [1.0, 2.0],
    }
    (tmp_path / "x.json").write_text(json.dumps(doc))
    page = rp.render(tmp_path)["bench_x.md"]
    assert "| phases | steps | share |\n|---|---|---|\n| drop | 500 | 0.125 |\n" in page
    assert "| close | 1200 |  |" in page  # a missing figure is an empty cell, not a zero
    assert "| workers | seconds |\n|---|---|\n| 1 | 2.5 |\n| 2 | 1.25 |" in page
    assert "| long | 7 values (in the JSON) |" in page and "| short | [1, 2] |" in page
    assert "No script `benchmarks/bench_x.py`" in page
    assert "| machine | Linux-z |" in page
