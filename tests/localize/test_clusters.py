"""``localize clusters``: unsupervised clusters in sensor space, outliers explained."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pyarrow as pa
import pytest
from click.testing import CliRunner

from simplehands.cli.main import cli
from simplehands.errors import ParameterError
from simplehands.localize.clusters import cluster_table, rms_spread, standardized

#: Blob standard deviation (rad) and centre distance: separated by 30 sigma.
SIGMA = 0.01
CENTRES = {"upright": (0.3, 0.3, 0.1), "inverted": (0.6, 0.2, 0.4), "side": (0.1, 0.7, 0.7)}


def _table(n: int = 20, *, seed: int = 0) -> pa.Table:
    rng = np.random.default_rng(seed)
    rows: list[dict] = []  # type: ignore[type-arg]
    for label, c in CENTRES.items():
        for _ in range(n):
            rows.append({"enc": rng.normal(c, SIGMA), "pose": label, "ok": True, "parts": []})
    # Outliers far from every blob: a failed capture, a finger on the handle, and one
    # with nothing recorded against it.
    rows.append({"enc": [1.2, 1.2, 0.0], "pose": "side", "ok": False, "parts": []})
    rows.append({"enc": [0.0, 0.0, 1.3], "pose": "upright", "ok": True, "parts": ["handle"]})
    rows.append({"enc": [1.3, 0.0, 1.3], "pose": "inverted", "ok": True, "parts": ["wall"]})
    return pa.table(
        {
            "sample_id": list(range(len(rows))),
            "encoders": [list(map(float, r["enc"])) for r in rows],
            "status": ["ok"] * len(rows),
            "success": [r["ok"] for r in rows],
            "record": [
                json.dumps(
                    {
                        "resting_pose": r["pose"],
                        "parts_touched": r["parts"],
                        "links_on_object": ["dist_1"],
                        "broke_away": [False, False, False],
                    }
                )
                for r in rows
            ],
        }
    )


def test_finds_the_blobs_without_labels_and_explains_the_outliers() -> None:
    report = cluster_table(_table())
    assert len(report.clusters) == 3
    assert {c.resting_pose for c in report.clusters} == set(CENTRES)
    for c in report.clusters:
        assert c.size == 20 and c.purity == 1.0
        # RMS distance of a 3-d Gaussian to its mean: sigma sqrt(3), within sampling.
        assert 0.6 * SIGMA * np.sqrt(3) < c.spread < 1.4 * SIGMA * np.sqrt(3)
    reasons = {o.sample_id: o.reason for o in report.outliers}
    assert set(reasons) == {60, 61, 62}
    assert reasons[60].startswith("failed capture")
    assert reasons[61].startswith("finger on the handle")
    assert reasons[62].startswith("no handle contact or failed capture: inverted pose")


def _two_poses(seed: int) -> pa.Table:
    """Two poses told apart only by a joint that moves little (0.04 rad apart, 2 mrad
    noise, like the Barrett's spread joint on a standing against a lying mug), beside
    two joints that vary by 0.2 rad within each pose and carry no pose signal."""
    rng = np.random.default_rng(seed)
    n = 30
    spread = np.r_[rng.normal(0.04, 0.002, n), rng.normal(0.0, 0.002, n)]
    free = rng.uniform(0.0, 0.2, (2 * n, 2))
    enc = np.column_stack([spread, free])
    return pa.table(
        {
            "sample_id": list(range(2 * n)),
            "encoders": enc.tolist(),
            "status": ["ok"] * (2 * n),
            "success": [True] * (2 * n),
            "record": [json.dumps({"resting_pose": p}) for p in ["upright"] * n + ["side"] * n],
        }
    )


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_a_joint_that_moves_little_still_separates_poses(seed: int) -> None:
    """On unit-variance encoders the low-variance joint separates the poses (each
    cluster pure); in radians it is lost beside the free joints, and clusters mix."""
    table = _two_poses(seed)
    report = cluster_table(table)
    assert {c.resting_pose for c in report.clusters} == {"upright", "side"}
    assert all(c.purity == 1.0 for c in report.clusters)
    raw = cluster_table(table, standardize=False)
    assert min((c.purity for c in raw.clusters), default=0.0) < 0.9


def test_standardized_floors_a_constant_column() -> None:
    enc = np.array([[0.0, 0.0], [0.0, 1.0], [1e-6, 2.0]])
    z = standardized(enc)
    np.testing.assert_allclose(z[:, 1].std(), 1.0)
    assert np.abs(z[:, 0]).max() < 1e-2  # 1 urad is far below one encoder step


def test_spread_and_bad_input() -> None:
    x = np.array([[0.0, 0.0], [2.0, 0.0]])
    assert rms_spread(x) == pytest.approx(1.0)
    assert rms_spread(x[:1]) == 0.0
    with pytest.raises(ParameterError, match="min_cluster_size"):
        cluster_table(_table(), min_cluster_size=1)


def test_cli_on_a_small_barrett_table(tmp_path: Path) -> None:
    out = tmp_path / "t"
    runner = CliRunner()
    build = runner.invoke(
        cli,
        [
            "table",
            "build",
            "--hand",
            "barrett",
            "--object",
            "mug",
            "--samples",
            "8",
            "--chunk-size",
            "8",
            "--workers",
            "1",
            "--out",
            str(out),
            "--json",
        ],
    )
    assert build.exit_code == 0, build.output
    res = runner.invoke(
        cli, ["localize", "clusters", str(out), "--min-cluster-size", "2", "--json"]
    )
    assert res.exit_code == 0, res.output
    doc = json.loads(res.output)
    assert set(doc) >= {"clusters", "outliers"}
    total = sum(c["size"] for c in doc["clusters"]) + len(doc["outliers"])
    assert total == 8
    for c in doc["clusters"]:
        assert set(c) == {"size", "resting_pose", "purity", "spread"}
        assert c["resting_pose"] in ("upright", "inverted", "side")
    for o in doc["outliers"]:
        assert set(o) == {"sample_id", "reason"} and o["reason"]
    # table plot draws Fig. 10 for a dynamic Barrett table.
    png = tmp_path / "fig10.png"
    res = runner.invoke(cli, ["table", "plot", str(out), "--out", str(png)])
    assert res.exit_code == 0, res.output
    assert png.read_bytes()[:4] == b"\x89PNG"


#: Bounds for the slow statistical test, the purity of the pooled clustered grasps and of
#: any single cluster. Measured on 20 seeds of 60 grasps (benchmarks/section3_purity.py,
#: benchmarks/runs/section3/purity.json): 99.3 % pooled, lowest cluster 91.7 %, 100 % on
#: these three seeds. One seed's chaotic outcome on another CPU may still dip a cluster
#: below the issue's 90 %, hence the margin on the single cluster.
POOLED_PURITY = 0.95
CLUSTER_PURITY = 0.85


@pytest.mark.slow
def test_dynamic_mug_tables_separate_the_three_resting_classes(tmp_path: Path) -> None:
    """The issue's done-when as statistics over three seeds (minutes on two cores)."""
    from simplehands.tables.storage import load

    pure = total = 0
    for seed in (0, 1, 2):
        out = tmp_path / f"t{seed}"
        build = CliRunner().invoke(
            cli,
            [
                "table",
                "build",
                "--hand",
                "barrett",
                "--object",
                "mug",
                "--samples",
                "60",
                "--seed",
                str(seed),
                "--workers",
                "2",
                "--out",
                str(out),
                "--json",
            ],
        )
        assert build.exit_code == 0, build.output
        report = cluster_table(load(out)[0])
        assert {c.resting_pose for c in report.clusters} == {"upright", "inverted", "side"}
        assert all(c.purity >= CLUSTER_PURITY for c in report.clusters)
        assert report.outliers  # the handle and failed captures of Fig. 10
        pure += sum(round(c.purity * c.size) for c in report.clusters)
        total += sum(c.size for c in report.clusters)
    assert pure / total >= POOLED_PURITY
