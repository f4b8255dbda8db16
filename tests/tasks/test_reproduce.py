"""``simplehands reproduce`` writes a page whose every image loads and link resolves.

The campaign is shrunk (3 parts, 2 trials, a 10-grasp table) so the test runs the whole
pipeline in about a minute; ``--quick`` itself is the same code with 20 trials and a
300-grasp table. (The issue asks for headless Chromium; no browser can be installed
here, so the page is parsed and every image decoded instead.)
"""

from __future__ import annotations

import json
from html.parser import HTMLParser
from pathlib import Path

import matplotlib.image as mpimg
import pytest

from simplehands.tasks.reproduce import NOT_REPRODUCED, SECTION2, reproduce_paper

pytestmark = [
    pytest.mark.integration,
    # A 10-grasp table may hold no single-part grasp on some CPU (bins are chaotic).
    pytest.mark.filterwarnings(
        "ignore:the table holds no single-object grasp:simplehands.errors.SimpleHandsWarning"
    ),
]

TINY = {"objects": "cylinder:3", "trials": 2, "attempts": 1, "table_samples": 10}


class _Links(HTMLParser):
    def __init__(self) -> None:
        super().__init__()
        self.images: list[str] = []
        self.links: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        a = dict(attrs)
        if tag == "img" and a.get("src"):
            self.images.append(str(a["src"]))
        if tag == "a" and a.get("href"):
            self.links.append(str(a["href"]))


def test_the_page_shows_every_item_and_nothing_is_broken(tmp_path: Path) -> None:
    out = tmp_path / "repro"
    summary = reproduce_paper(
        out, quick=True, workers=0, cache=tmp_path / "cache", progress=False, campaign=TINY
    )
    page = (out / "index.html").read_text(encoding="utf-8")
    for item in SECTION2.values():
        assert item.name in page
    for fig, _ in NOT_REPRODUCED:
        assert fig in page
    assert "close to 50%" in page
    parser = _Links()
    parser.feed(page)
    # Figs. 4-9: eight images, each a PNG that decodes.
    names = [Path(src).stem for src in parser.images]
    assert names == ["fig4", "fig5", "fig6", "fig7", "fig8", "fig9", "fig9_well", "nonisolated"]
    for src in parser.images:
        img = mpimg.imread(out / src)
        assert img.shape[0] > 100 and img.shape[1] > 100
    for href in parser.links:
        assert (out / href).exists(), href
    saved = json.loads((out / "results.json").read_text(encoding="utf-8"))
    assert set(saved["binpick"]) == {"plain", "shake", "sweep", "shake+sweep"}
    assert saved["campaign"]["trials"] == 2
    for r in summary["binpick"].values():
        assert 0.0 <= r["success_per_attempt"] <= 1.0
