"""Shared test fixtures."""

from __future__ import annotations

import os
import tempfile

# Offscreen rendering without a display; set before MuJoCo is imported anywhere.
os.environ.setdefault("MUJOCO_GL", "egl")
# Convex decompositions are cached on disk (geometry.mesh_cache): in a folder of the
# test run's own, never the user's cache.
os.environ.setdefault("SIMPLEHANDS_CACHE_DIR", tempfile.mkdtemp(prefix="simplehands-test-cache-"))
