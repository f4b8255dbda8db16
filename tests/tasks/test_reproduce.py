"""``simplehands reproduce`` writes a page that opens in headless Chromium with every
image loaded, every local link resolved and the sensor-space plot drawn.

Two pages are checked: one written by the page writer from a small made-up summary
(seconds: the browser checks run on it, including a control with a corrupt image that
must be caught), and one from the whole pipeline with a shrunk campaign (3 parts, 2
trials, a 10-grasp table; about a minute, marked ``integration``). ``--quick`` itself
is the same code with 20 trials and a 300-grasp table.

Chromium is Debian's ``chromium`` (``.ci/run`` installs it); without it the browser
checks skip, except under ``CI=true``, where a missing browser fails.
"""

from __future__ import annotations

import html
import json
import os
import re
import shutil
import subprocess
from html.parser import HTMLParser
from pathlib import Path
from typing import Any
from urllib.parse import unquote, urlparse

import matplotlib.image as mpimg
import numpy as np
import pytest

from simplehands.plots.sensor_space import plot_data, sensor_space_html
from simplehands.tasks.reproduce import NOT_REPRODUCED, SECTION2, SECTION3, page, reproduce_paper

#: A unit, or what a dimensionless quantity counts, in parentheses or brackets.
UNIT = re.compile(r"[(\[].+[)\]]")
TINY = {"objects": "cylinder:3", "trials": 2, "attempts": 1, "table_samples": 10}
FIGURES = ["fig4", "fig5", "fig6", "fig7", "fig8", "fig9", "fig9_well", "nonisolated"]

#: Appended to a copy of the page: once everything has loaded, write what the browser
#: sees (every image's natural width, every plot's traces) into the DOM for --dump-dom.
CHECK_SCRIPT = """<script>
window.addEventListener('load', () => {
  const images = [...document.images].map(i => [i.getAttribute('src'), i.naturalWidth]);
  const plots = [...document.querySelectorAll('.js-plotly-plot')].map(
    d => [d.id, d.data.map(t => t.dimensions[0].values.length)]);
  const pre = document.createElement('pre');
  pre.id = 'chromium-check';
  pre.textContent = JSON.stringify({images, plots});
  document.body.appendChild(pre);
});
</script>"""


def chromium() -> str:
    """The chromium binary; skip without one, unless under CI=true (then fail)."""
    for name in ("chromium", "chromium-browser", "google-chrome"):
        found = shutil.which(name)
        if found:
            return found
    if os.environ.get("CI") == "true":
        pytest.fail("CI=true but no chromium on PATH: .ci/run installs Debian's chromium")
    pytest.skip("no chromium binary on PATH (apt-get install chromium); CI=true fails instead")


def open_in_chromium(index: Path, profile: Path) -> tuple[str, dict[str, Any]]:
    """Load ``index`` in headless Chromium; return the DOM after load and the check."""
    probe = index.with_name("_chromium_check.html")
    text = index.read_text(encoding="utf-8")
    probe.write_text(text.replace("</body>", CHECK_SCRIPT + "</body>"), encoding="utf-8")
    cmd = [
        chromium(),
        "--headless",
        "--no-sandbox",  # the tests may run as root (CI)
        "--disable-gpu",
        f"--user-data-dir={profile}",  # not a profile shared with any other browser
        "--virtual-time-budget=20000",  # ms of page time to let every load finish
        "--dump-dom",
        probe.as_uri(),
    ]
    done = subprocess.run(cmd, capture_output=True, text=True, timeout=120, check=False)
    probe.unlink()
    assert done.returncode == 0, done.stderr[-2000:]
    found = re.search(r'<pre id="chromium-check">(.*?)</pre>', done.stdout, re.S)
    assert found is not None, "the page's load event never fired"
    return done.stdout, json.loads(html.unescape(found.group(1)))


class _Refs(HTMLParser):
    """Every href and src of a page."""

    def __init__(self) -> None:
        super().__init__()
        self.images: list[str] = []
        self.refs: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = dict(attrs)
        if tag == "img" and a.get("src"):
            self.images.append(str(a["src"]))
        self.refs.extend(str(a[k]) for k in ("href", "src") if a.get(k))


def broken_local_refs(dom: str, folder: Path) -> list[str]:
    """The hrefs and srcs of ``dom`` that name a local file that does not exist."""
    parser = _Refs()
    parser.feed(dom)
    broken = []
    for ref in parser.refs:
        url = urlparse(ref)
        if url.scheme in ("http", "https", "data", "javascript", "mailto") or not url.path:
            continue  # not a local file (an anchor, a web address, inline data)
        path = Path(unquote(url.path)) if url.scheme == "file" else folder / unquote(url.path)
        if not path.exists():
            broken.append(ref)
    return broken


def _fixture_page(out: Path) -> Path:
    """A page by the same writer, from a made-up summary and small real PNG files."""
    import matplotlib.pyplot as plt

    (out / "section2").mkdir(parents=True)
    for name in FIGURES:
        fig, ax = plt.subplots(figsize=(2, 2))
        ax.plot([0, 1], [0, 1])
        fig.savefig(out / "section2" / f"{name}.png", dpi=60)
        plt.close(fig)
    (out / "binpick").mkdir()
    (out / "binpick" / "report.html").write_text("<html></html>", encoding="utf-8")
    (out / "results.json").write_text("{}", encoding="utf-8")
    rate = {"success_per_attempt": 0.4, "ci95": [0.2, 0.6], "attempts": 10}
    summary = {
        "quick": True,
        "campaign": TINY,
        "workers": 2,
        "section2": {},
        "binpick": {s: rate for s in ("plain", "shake")},
        "stages": [{"stage": "Section 2: Figs. 4-9", "wall_s": 1.0, "cpu_s": 1.5}],
        "wall_s": 1.0,
    }
    rng = np.random.default_rng(0)
    groups = np.array(["held one"] * 7 + ["empty"] * 5)
    sensor = sensor_space_html(rng.uniform(0.0, 1.0, (12, 3)), groups)
    index = out / "index.html"
    index.write_text(page(summary, out, sensor), encoding="utf-8")
    return index


def test_the_page_opens_in_chromium_with_every_image_and_the_plot(tmp_path: Path) -> None:
    index = _fixture_page(tmp_path / "page")
    dom, check = open_in_chromium(index, tmp_path / "profile")
    assert [Path(src).stem for src, _ in check["images"]] == FIGURES
    assert all(width > 0 for _, width in check["images"]), check["images"]
    # The plot was drawn by the embedded plotly.js (no network): one trace per group.
    assert check["plots"] == [["sensor-space", [5, 7]]]
    assert broken_local_refs(dom, index.parent) == []


def test_chromium_catches_a_corrupt_image_and_a_missing_file(tmp_path: Path) -> None:
    # The control: the same checks must fail on a page that is broken.
    index = _fixture_page(tmp_path / "page")
    (index.parent / "section2" / "fig8.png").write_bytes(b"not a PNG")
    (index.parent / "binpick" / "report.html").unlink()
    dom, check = open_in_chromium(index, tmp_path / "profile")
    assert [Path(s).stem for s, w in check["images"] if w == 0] == ["fig8"]
    assert broken_local_refs(dom, index.parent) == ["binpick/report.html"]


def test_a_missing_chromium_skips_here_and_fails_under_ci(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(shutil, "which", lambda name: None)
    monkeypatch.delenv("CI", raising=False)
    with pytest.raises(pytest.skip.Exception, match="no chromium"):
        chromium()
    monkeypatch.setenv("CI", "true")
    with pytest.raises(pytest.fail.Exception, match="CI=true"):
        chromium()


def test_the_sensor_space_plot_holds_every_attempt_by_group() -> None:
    enc = np.arange(15, dtype=float).reshape(5, 3) / 10.0
    groups = np.array(["b", "a", "b", "b", "a"])
    fragment = sensor_space_html(enc, groups, div_id="plot")
    assert '<div id="plot"' in fragment
    # plotly.js is inside the fragment (megabytes of it), not fetched from a network.
    assert "<script src=" not in fragment.replace(" ", "") and len(fragment) > 1_000_000
    traces = plot_data(fragment, "plot")
    assert [t["name"] for t in traces] == ["a (2)", "b (3)"]
    dims = traces[1]["dimensions"]
    assert [d["label"] for d in dims] == ["finger 0 (rad)", "finger 1 (rad)", "finger 2 (rad)"]
    assert [d["values"] for d in dims] == enc[[0, 2, 3]].T.tolist()


@pytest.mark.integration
@pytest.mark.filterwarnings(
    # A 10-grasp table may hold no single-part grasp on some CPU (bins are chaotic).
    "ignore:the table holds no single-object grasp:simplehands.errors.SimpleHandsWarning"
)
def test_the_pipeline_page_shows_every_item_and_nothing_is_broken(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    from matplotlib.figure import Figure

    labels: list[tuple[str, str]] = []  # (file, axis label) of every figure written
    savefig = Figure.savefig

    def checked_savefig(fig: Figure, fname: Any, *args: Any, **kw: Any) -> None:
        for ax in fig.axes:
            if not ax.axison:  # a picture panel (a rendered snapshot): no axes drawn
                continue
            names = [ax.get_xlabel(), ax.get_ylabel()]
            names += [ax.get_zlabel()] if hasattr(ax, "get_zlabel") else []
            labels.extend((str(fname), n) for n in names if n or ax.get_label() != "<colorbar>")
        savefig(fig, fname, *args, **kw)

    monkeypatch.setattr(Figure, "savefig", checked_savefig)
    out = tmp_path / "repro"
    summary = reproduce_paper(
        out,
        quick=True,
        workers=0,
        cache=tmp_path / "cache",
        progress=False,
        campaign=TINY,
        section3_samples=12,
    )
    # Figs. 4-9 and the bin report's figures (workers=0: all drawn in this process).
    assert len({f for f, _ in labels}) >= len(FIGURES) + 2
    unitless = [(Path(f).name, n) for f, n in labels if not UNIT.search(n)]
    assert unitless == [], f"every axis label names its unit: {sorted(set(unitless))}"
    text = (out / "index.html").read_text(encoding="utf-8")
    for item in [*SECTION2.values(), *SECTION3.values()]:
        assert item.name in text
    for fig, _ in NOT_REPRODUCED:
        assert fig in text
    assert "close to 50%" in text
    parser = _Refs()
    parser.feed(text)
    assert [Path(src).stem for src in parser.images] == [*FIGURES, "fig10", "fig11", "fig12"]
    for src in parser.images:
        img = mpimg.imread(out / src)
        assert img.shape[0] > 100 and img.shape[1] > 100
    assert broken_local_refs(text, out) == []
    saved = json.loads((out / "results.json").read_text(encoding="utf-8"))
    assert set(saved["binpick"]) == {"plain", "shake", "sweep", "shake+sweep"}
    assert saved["campaign"]["trials"] == 2
    for r in summary["binpick"].values():
        assert 0.0 <= r["success_per_attempt"] <= 1.0
    # Every stage is timed, the four campaigns and the Section 2 figures among them.
    stages = [st["stage"] for st in saved["stages"]]
    assert stages[0].startswith("Section 2") and stages[1].startswith("Section 3")
    assert len(stages) == 7
    assert saved["section3"]["samples"] == 12 and "shrink" in saved["section3"]["fig11"]
    assert all(st["cpu_s"] >= 0.0 and st["wall_s"] >= 0.0 for st in saved["stages"])
    # Every attempt that did not diverge is a point of the sensor-space plot.
    attempts = sum(len(t["dimensions"][0]["values"]) for t in plot_data(text))
    assert 0 < attempts <= sum(r["attempts"] for r in summary["binpick"].values())
    dom, check = open_in_chromium(out / "index.html", tmp_path / "profile")
    assert all(width > 0 for _, width in check["images"]), check["images"]
    assert len(check["plots"]) == 1
    assert broken_local_refs(dom, out) == []
