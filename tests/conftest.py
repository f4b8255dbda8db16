"""Shared test fixtures."""

from __future__ import annotations

import os

# Offscreen rendering without a display; set before MuJoCo is imported anywhere.
os.environ.setdefault("MUJOCO_GL", "egl")
