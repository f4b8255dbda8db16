"""Run every benchmark in this folder (``bench_*.py``) and print its report."""

from __future__ import annotations

import runpy
import sys
from pathlib import Path

here = Path(__file__).parent
for path in sorted(here.glob("bench_*.py")):
    print(f"== {path.name}", flush=True)
    sys.argv = [str(path)]
    runpy.run_path(str(path), run_name="__main__")
