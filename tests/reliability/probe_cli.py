"""Probe the CLI with bad input, as a new user would; write a JSON tally.

Usage (from the repository root, a few minutes)::

    MUJOCO_GL=egl .venv/bin/python tests/reliability/probe_cli.py probe.json

Every input here is wrong (a NaN, an infinity, a negative or absurd count, a string
where a number belongs, an unknown object, an unreadable file, a destination that
cannot be written). Each runs the real command in this process with a 30 s alarm;
the right outcome is exit code 2 with one line on stderr. Anything else — a
traceback, exit 0 (a wrong value accepted), a run past the alarm — is tallied as a
failure with its command line. Not collected by pytest (no ``test_`` prefix): the
suite's property tests cover the same parsers with the work stubbed out.
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import signal
import sys
import tempfile
from pathlib import Path
from typing import Any


def cases(tmp: Path, table: Path, model: Path) -> list[list[str]]:
    out: list[list[str]] = []
    nums = ["nan", "inf", "-inf", "abc", "1e400", ""]
    huge = "100000000000000"
    for v in [*nums, "-1", huge]:
        for opt in ["--trials", "--attempts", "--seed", "--table-samples", "--threshold",
                    "--friction", "--workers", "--picks-per-bin"]:  # fmt: skip
            if v == huge and opt == "--seed":
                continue  # a valid seed
            out.append(["binpick", "--objects", "cylinder:3", opt, v, "--cache", str(tmp / "c")])
    for v in ["cylinder:-1", "cylinder:x", "teapot:3", "cylinder:3,,", "", "cylinder:1e9",
              "mesh:/etc/passwd:3", "cylinder:100", "sphere:0"]:  # fmt: skip
        out.append(["binpick", "--objects", v, "--cache", str(tmp / "c")])
    for v in [*nums, "-1", huge]:
        for opt in ["--samples", "--seed", "--chunk-size", "--friction", "--radius", "--workers"]:
            if v == huge and opt == "--seed":
                continue  # a valid seed
            out.append(["table", "build", "--out", str(tmp / "tb"), "--object", "sphere", opt, v])
    for opt, v in [("--object", "teapot"), ("--scene", "moon"), ("--design", "fancy"),
                   ("--generator", "magic"), ("--objects", "cylinder:-3")]:  # fmt: skip
        out.append(["table", "build", "--out", str(tmp / "tb"), opt, v])
    configs = [b"\xff\xfe", b"samples = 'x'", b"[[[", b"samplez = 3", b"samples = 10\nseed = -4",
               b"samples = nan", b"friction = inf", b"[sampler]\nkind = 'moon'"]  # fmt: skip
    for i, content in enumerate(configs):
        path = tmp / f"c{i}.toml"
        path.write_bytes(content)
        out.append(["table", "build", str(path), "--out", str(tmp / "tb2")])
    out.append(["table", "build", str(tmp / "none.toml"), "--out", str(tmp / "tb2")])
    out.append(["table", "build", str(tmp), "--out", str(tmp / "tb2")])
    out += [["table", "info", str(tmp / "none")], ["table", "info", "/etc/passwd"],
            ["table", "plot", str(table), "--out", str(tmp)],
            ["table", "plot", str(table), "--out", str(table / "x.png")]]  # fmt: skip
    for v in [*nums, "-1"]:
        for opt in ["--neighbors", "--threshold", "--position-tol", "--angle-tol",
                    "--min-class-size"]:  # fmt: skip
            out.append(["localize", "fit", str(table), "--out", str(tmp / "m.npz"), opt, v])
    out += [["localize", "fit", str(table), "--out", str(tmp)],
            ["localize", "fit", str(table), "--out", str(table / "m.npz")],
            ["localize", "eval", "--train", str(table), "--test", str(table), "--seed", "-1"],
            ["localize", "eval", "--train", str(table), "--test", str(table), "--noise", "nan"],
            ["localize", "eval", "--train", str(table), "--test", str(table), "--plot",
             "/etc/passwd"]]  # fmt: skip
    for enc in [["nan", "0", "0"], ["inf", "0", "0"], ["x", "0", "0"], ["0"]]:
        argv = ["localize", "predict", str(model)]
        for e in enc:
            argv += ["--encoders", e]
        out.append([*argv, "--actuator", "0"])
    for content in [b"", b"junk", b"PK\x03\x04" + bytes(40)]:
        path = tmp / f"bad{len(content)}.npz"
        path.write_bytes(content)
        out.append(["localize", "predict", str(path), "--encoders", "0"])
    for v in [*nums, "-1", "1e9"]:
        for opt in ["--radius", "--length", "--density", "--friction", "--scene-friction",
                    "--seed", "--finger-offset"]:  # fmt: skip
            if v == "-1" and opt == "--finger-offset":
                continue  # a valid offset
            out.append(["sim", "grasp", opt, v, "--json"])
    hand = tmp / "h.toml"
    hand.write_bytes(b"\xff\xfe")
    out += [["sim", "grasp", "--object", "mesh:/etc/passwd", "--json"],
            ["sim", "grasp", "--object", "prism:1,2", "--json"],
            ["sim", "grasp", "--offset-xy", "nan", "0", "--json"],
            ["sim", "grasp", "--video", str(tmp), "--json"],
            ["sim", "grasp", "--frames", "/etc/passwd", "--json"],
            ["sim", "grasp", "--hand-file", str(hand), "--json"],
            ["sim", "bin", "--objects", "cylinder:-2", "--json"],
            ["sim", "bin", "--objects", "cylinder:100000", "--json"],
            ["sim", "export", "--out", str(tmp)]]  # fmt: skip
    for v in nums:
        out += [["stability", "disk", "--radius", v], ["stability", "sphere", "--ratio", v],
                ["stability", "prism", "--height", v],
                ["stability", "four-spring", "--finger-k", v]]  # fmt: skip
    out += [["stability", "prism", "--starts", huge], ["stability", "disk", "--fingers", huge]]
    return out


class _Alarm(Exception):
    pass


def _on_alarm(signum: int, frame: Any) -> None:
    raise _Alarm


def probe(path: Path) -> dict[str, Any]:
    from simplehands.cli.main import main
    from simplehands.localize.from_table import fit_table
    from simplehands.tables.build import build_table
    from simplehands.tables.spec import TableSpec
    from simplehands.tables.storage import load

    tmp = Path(tempfile.mkdtemp(prefix="simplehands-probe-"))
    table = tmp / "table"
    build_table(
        TableSpec().with_overrides(objects="sphere", samples=10, chunk_size=5),
        table,
        workers=0,
        progress=False,
    )
    model = tmp / "model.npz"
    fit_table(*load(table)).save(model)
    signal.signal(signal.SIGALRM, _on_alarm)
    tally: dict[str, Any] = {"inputs": 0, "refused_in_one_line": 0, "failures": []}
    for argv in cases(tmp, table, model):
        err, out = io.StringIO(), io.StringIO()
        signal.alarm(30)
        try:
            with contextlib.redirect_stderr(err), contextlib.redirect_stdout(out):
                main(argv)
            outcome = "exit 0"
        except SystemExit as exc:
            outcome = f"exit {exc.code}"
        except _Alarm:
            outcome = "ran past 30 s"
        except BaseException as exc:  # a traceback
            outcome = f"{type(exc).__name__}: {str(exc)[:120]}"
        finally:
            signal.alarm(0)
        lines = [ln for ln in err.getvalue().splitlines() if ln.strip()]
        tally["inputs"] += 1
        if outcome == "exit 2" and len(lines) == 1:
            tally["refused_in_one_line"] += 1
        else:
            tally["failures"].append({"argv": argv, "outcome": outcome, "stderr": lines[-3:]})
    path.write_text(json.dumps(tally, indent=1))
    return tally


if __name__ == "__main__":
    os.environ.setdefault("MUJOCO_GL", "egl")
    result = probe(Path(sys.argv[1] if len(sys.argv) > 1 else "probe.json"))
    print(f"{result['refused_in_one_line']} of {result['inputs']} bad inputs refused in one line")
    for f in result["failures"]:
        print("FAIL", f["outcome"], " ".join(f["argv"]), "|", " / ".join(f["stderr"])[:200])
