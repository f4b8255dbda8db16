"""``sim grasp`` of a mesh part given in millimetres (``--scale``)."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import trimesh


def test_a_mesh_in_millimetres_is_grasped_with_scale(tmp_path: Path) -> None:
    path = tmp_path / "box_mm.stl"
    trimesh.creation.box(extents=(40.0, 30.0, 20.0)).export(path)  # mm, as CAD writes
    cmd = [sys.executable, "-m", "simplehands.cli.main", "sim", "grasp", "--object"]
    proc = subprocess.run(
        [*cmd, f"mesh:{path}", "--scale", "0.001", "--json"],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 0, proc.stderr
    out = json.loads(proc.stdout)
    assert out["status"] in ("ok", "timeout")
    # A scale for an object that has none is a one-line error, exit 2.
    bad = subprocess.run(
        [*cmd, "sphere", "--scale", "0.001"], capture_output=True, text=True, check=False
    )
    assert bad.returncode == 2 and bad.stderr.count("\n") == 1 and "scale" in bad.stderr
