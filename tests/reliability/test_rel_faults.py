"""The ten data-loss faults of issue 15, each a test: nothing lost, one line on stderr.

Campaign outcomes are chaotic (they differ across CPUs), so nothing here asserts a
result: only that every finished record is saved once, that a refused run leaves no
work behind, and that what a user sees is one line.
"""

from __future__ import annotations

import json
import os
import shutil
import signal
import stat
import subprocess
import sys
import time
from collections import Counter
from pathlib import Path

import pyarrow.parquet as pq
import pytest
from relhelp import (
    CAMPAIGN,
    ctrl_c,
    env,
    journal_records,
    run_cli,
    start_cli,
    stderr_lines,
    wait_for,
)

from simplehands.cli.main import main
from simplehands.tables.storage import load

#: A tiny bin table may hold no single-object grasp on some CPU: the localizer then warns.
pytestmark = pytest.mark.filterwarnings(
    "ignore:the table holds no single-object grasp:simplehands.errors.SimpleHandsWarning"
)


def cli(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    """Run the CLI in this process; (exit code, stdout, stderr)."""
    with pytest.raises(SystemExit) as exc:
        main(list(argv))
    out, err = capsys.readouterr()
    code = exc.value.code
    return (code if isinstance(code, int) else 1), out, err


def one_error_line(err: str, *needles: str) -> None:
    lines = stderr_lines(err)
    assert len(lines) == 1, err
    assert "Traceback" not in err
    assert lines[0].startswith("simplehands: error: "), lines
    for needle in needles:
        assert needle in lines[0], (needle, lines[0])


# ------------------------------------------------------ 1. two builds, one folder
def test_a_second_writer_is_refused_naming_the_holder(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from simplehands.tables.storage import exclusive_out_dir

    out = tmp_path / "t"
    with exclusive_out_dir(out):
        code, _, err = cli(capsys, "table", "build", "--out", str(out), "--samples", "10",
                           "--object", "sphere", "--workers", "0", "--quiet")  # fmt: skip
    assert code == 2
    one_error_line(err, f"--out='{out}'", "another build", f"pid {os.getpid()}")
    assert not out.exists() or not any(out.iterdir())  # nothing was written


def test_two_concurrent_builds_of_different_specs_leave_one_table(tmp_path: Path) -> None:
    out = tmp_path / "t"
    args = ("table", "build", "--out", str(out), "--samples", "10", "--chunk-size", "2",
            "--object", "sphere", "--workers", "0", "--quiet")  # fmt: skip
    procs = [start_cli(*args, "--seed", str(seed), cwd=tmp_path) for seed in (1, 2)]
    done = [(p.wait(timeout=300), p.communicate()) for p in procs]
    codes = sorted(rc for rc, _ in done)
    assert codes == [0, 2], done
    refused = next(err for rc, (_, err) in done if rc == 2)
    one_error_line(refused, f"--out='{out}'")
    table, spec = load(out)  # every part of one spec, all of them
    assert table.num_rows == 10 and spec.seed in (1, 2)
    assert table.column("sample_id").to_pylist() == list(range(10))


# --------------------------------------------------------- 2. a flipped byte
def flip_page_byte(part: Path) -> None:
    """Flip the last byte of the largest column chunk (always page data)."""
    meta = pq.ParquetFile(part).metadata
    cols = [meta.row_group(0).column(i) for i in range(meta.num_columns)]
    col = max(cols, key=lambda c: c.total_compressed_size)
    start = col.dictionary_page_offset or col.data_page_offset
    pos = start + col.total_compressed_size - 1
    data = bytearray(part.read_bytes())
    data[pos] ^= 0xFF
    part.write_bytes(bytes(data))


@pytest.mark.parametrize("command", ["info", "fit", "resume"])
def test_a_flipped_byte_is_an_error_for_every_reader(
    sphere_table: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str], command: str
) -> None:
    table = tmp_path / "t"
    shutil.copytree(sphere_table, table)
    flip_page_byte(table / "part-000001.parquet")
    argv = {
        "info": ("table", "info", str(table), "--json"),
        "fit": ("localize", "fit", str(table), "--out", str(tmp_path / "m.npz")),
        "resume": ("table", "build", "--out", str(table), "--samples", "10", "--chunk-size",
                   "5", "--object", "sphere", "--workers", "0", "--resume", "--quiet"),
    }[command]  # fmt: skip
    code, _, err = cli(capsys, *argv)
    assert code == 2
    one_error_line(err, "part-000001.parquet", "corrupt")
    assert not (tmp_path / "m.npz").exists()


def test_bytes_flipped_across_a_part_are_refused_or_harmless(
    sphere_table: Path, tmp_path: Path
) -> None:
    """Every 16th byte of a part inverted in turn: never a wrong table, never a traceback."""
    from simplehands.errors import SimpleHandsError

    table = tmp_path / "t"
    shutil.copytree(sphere_table, table)
    part = table / "part-000001.parquet"
    good = part.read_bytes()
    reference = json.dumps(load(sphere_table)[0].to_pylist())  # NaN-aware: "NaN" == "NaN"
    refused = 0
    for pos in range(0, len(good), 16):
        damaged = bytearray(good)
        damaged[pos] ^= 0xFF
        part.write_bytes(bytes(damaged))
        try:
            got = load(table)[0]
        except SimpleHandsError as exc:
            assert "part-000001.parquet" in str(exc) and "\n" not in str(exc)
            refused += 1
            continue
        assert json.dumps(got.to_pylist()) == reference, f"byte {pos} changed the table"
    assert refused > len(good) // 32  # most of the file is checked data


# ------------------------------------- 3. foreign, duplicate and metadata-less parts
def foreign_part(sphere_table: Path, tmp_path: Path) -> Path:
    """A part of another spec (seed 9) in place of chunk 1."""
    from simplehands.tables.build import build_table
    from simplehands.tables.spec import TableSpec

    other = tmp_path / "other"
    spec = TableSpec().with_overrides(objects="sphere", samples=10, chunk_size=5, seed=9)
    build_table(spec, other, workers=0, progress=False)
    return other / "part-000001.parquet"


@pytest.mark.parametrize("fault", ["foreign", "duplicate", "no-metadata"])
@pytest.mark.parametrize("command", ["info", "fit"])
def test_every_part_is_checked_not_only_the_first(
    sphere_table: Path,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    fault: str,
    command: str,
) -> None:
    table = tmp_path / "t"
    shutil.copytree(sphere_table, table)
    target = table / "part-000001.parquet"
    if fault == "foreign":
        shutil.copy(foreign_part(sphere_table, tmp_path), target)
        needle = "another table"
    elif fault == "duplicate":
        shutil.copy(table / "part-000000.parquet", target)
        needle = "duplicate"
    else:
        t = pq.read_table(target)
        pq.write_table(t.replace_schema_metadata(None), target)
        needle = "no metadata"
    argv = {
        "info": ("table", "info", str(table), "--json"),
        "fit": ("localize", "fit", str(table), "--out", str(tmp_path / "m.npz")),
    }[command]
    code, out, err = cli(capsys, *argv)
    assert code == 2 and out == ""
    one_error_line(err, "part-000001.parquet", needle)


# ------------------------------------------------------------ 4-6. signals
def campaign(tmp_path: Path, cache: Path, *extra: str) -> tuple[subprocess.Popen[str], Path]:
    report = tmp_path / "rep"
    proc = start_cli(
        "binpick", *CAMPAIGN, "--trials", "40", "--cache", str(cache), "--report", str(report),
        "--no-video", "--json", *extra, cwd=tmp_path,
    )  # fmt: skip
    return proc, report


def saved_once(report: Path, journaled: int) -> list[dict[str, object]]:
    """The saved records: each (strategy, trial, attempt) once, none fewer than journaled."""
    doc = json.loads((report / "results.json").read_text())
    (res,) = doc.values()
    records = res["records"]
    keys = Counter((r["strategy"], r["trial"], r["attempt"]) for r in records)
    assert max(keys.values()) == 1, "a record saved twice"
    assert len(records) >= journaled >= 1
    assert res["attempts"] == len(records)  # the summary counts each record once
    assert journal_records(report / "journal.jsonl") == len(records)
    return list(records)


def interrupted_line(err: str, code: int, proc: subprocess.Popen[str]) -> None:
    assert proc.returncode == code, err
    assert "Traceback" not in err
    lines = [ln for ln in stderr_lines(err) if "warning:" not in ln]
    assert len(lines) == 1, err
    assert lines[0].startswith("simplehands: interrupted: ") and "--resume" in lines[0]


def test_ctrl_c_with_two_workers_saves_each_record_once(
    campaign_cache: Path, tmp_path: Path
) -> None:
    proc, report = campaign(tmp_path, campaign_cache, "--workers", "2")
    wait_for(lambda: journal_records(report / "journal.jsonl") >= 2, proc, 300)
    journaled = journal_records(report / "journal.jsonl")
    ctrl_c(proc)  # the workers get it too: none may print a traceback
    _, err = proc.communicate(timeout=120)
    interrupted_line(err, 130, proc)
    saved_once(report, journaled)


@pytest.mark.parametrize(
    ("signals", "code"),
    [((signal.SIGINT, signal.SIGINT), 130), ((signal.SIGTERM,), 143)],
    ids=["sigint-twice", "sigterm"],
)
def test_a_second_ctrl_c_or_sigterm_still_saves_everything(
    campaign_cache: Path, tmp_path: Path, signals: tuple[int, ...], code: int
) -> None:
    proc, report = campaign(tmp_path, campaign_cache, "--workers", "0")
    wait_for(lambda: journal_records(report / "journal.jsonl") >= 2, proc, 300)
    journaled = journal_records(report / "journal.jsonl")
    for s in signals:
        if s == signal.SIGINT:
            ctrl_c(proc)
        else:
            proc.send_signal(s)
        time.sleep(0.2)
    _, err = proc.communicate(timeout=120)
    interrupted_line(err, code, proc)
    saved_once(report, journaled)


def test_kill_9_loses_nothing_and_resume_finishes_the_campaign(
    campaign_cache: Path, tmp_path: Path
) -> None:
    proc, report = campaign(tmp_path, campaign_cache, "--workers", "0", "--trials", "4")
    wait_for(lambda: journal_records(report / "journal.jsonl") >= 2, proc, 300)
    proc.kill()
    proc.communicate()
    survived = journal_records(report / "journal.jsonl")
    assert survived >= 2
    done = run_cli(
        "binpick", *CAMPAIGN, "--trials", "4", "--cache", str(campaign_cache), "--report",
        str(report), "--no-video", "--json", "--workers", "0", "--resume", cwd=tmp_path,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    (res,) = json.loads((report / "results.json").read_text()).values()
    keys = Counter((r["trial"], r["attempt"]) for r in res["records"])
    assert max(keys.values()) == 1
    assert {t for t, _ in keys} == set(range(4))  # every trial, each once
    assert not (report / "journal.jsonl").exists()  # all of it is in results.json


def test_ctrl_c_during_a_dask_build_is_one_line_and_resumable(tmp_path: Path) -> None:
    out = tmp_path / "t"
    args = ("table", "build", "--out", str(out), "--samples", "40", "--chunk-size", "2",
            "--object", "sphere", "--workers", "2", "--quiet")  # fmt: skip
    proc = start_cli(*args, cwd=tmp_path)
    wait_for(lambda: out.is_dir() and len(list(out.glob("part-*"))) >= 1, proc, 300)
    ctrl_c(proc)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130 and "Traceback" not in err, err
    (line,) = stderr_lines(err)  # one line, with the resume hint
    assert line.startswith("simplehands: interrupted") and "--resume" in line, line
    kept = len(list(out.glob("part-*")))
    done = run_cli(*args, "--resume", "--json", cwd=tmp_path)
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout)["chunks_kept"] == kept
    table, _ = load(out)
    assert table.column("sample_id").to_pylist() == list(range(40))


# ------------------------------------------------------- 7-8. report preflight
def test_an_unwritable_report_folder_is_refused_before_the_first_grasp(tmp_path: Path) -> None:
    blocker = tmp_path / "a-file"
    blocker.write_text("x")
    cache = tmp_path / "cache"
    t0 = time.monotonic()
    done = run_cli(
        "binpick", *CAMPAIGN, "--trials", "2", "--cache", str(cache), "--report",
        str(blocker / "rep"), cwd=tmp_path,
    )  # fmt: skip
    assert done.returncode == 2
    one_error_line(done.stderr, "--report=", "not writable")
    assert not cache.exists() or not any(cache.iterdir())  # no table built, no grasp
    assert time.monotonic() - t0 < 60


@pytest.mark.skipif(os.geteuid() == 0, reason="root writes into a read-only folder")
def test_a_read_only_report_folder_is_refused(tmp_path: Path) -> None:
    parent = tmp_path / "ro"
    parent.mkdir()
    parent.chmod(stat.S_IRUSR | stat.S_IXUSR)
    try:
        done = run_cli("binpick", *CAMPAIGN, "--trials", "2", "--cache", str(tmp_path / "c"),
                       "--report", str(parent / "rep"), cwd=tmp_path)  # fmt: skip
    finally:
        parent.chmod(stat.S_IRWXU)
    assert done.returncode == 2
    one_error_line(done.stderr, "--report=", "not writable")


def test_a_foreign_report_html_is_never_overwritten(tmp_path: Path) -> None:
    rep = tmp_path / "rep"
    rep.mkdir()
    mine = "<html><body>my own report</body></html>"
    (rep / "report.html").write_text(mine)
    done = run_cli("binpick", *CAMPAIGN, "--trials", "2", "--cache", str(tmp_path / "c"),
                   "--report", str(rep), cwd=tmp_path)  # fmt: skip
    assert done.returncode == 2
    one_error_line(done.stderr, "--report=", "report.html", "did not write")
    assert (rep / "report.html").read_text() == mine
    assert not (tmp_path / "c").exists()


def test_a_report_into_a_table_folder_is_refused(sphere_table: Path, tmp_path: Path) -> None:
    table = tmp_path / "t"
    shutil.copytree(sphere_table, table)
    done = run_cli("binpick", *CAMPAIGN, "--trials", "2", "--cache", str(tmp_path / "c"),
                   "--report", str(table), cwd=tmp_path)  # fmt: skip
    assert done.returncode == 2
    one_error_line(done.stderr, "--report=", "grasp-table folder")
    assert sorted(p.name for p in table.iterdir()) == ["part-000000.parquet", "part-000001.parquet"]
    load(table)  # still readable


# ------------------------------------------------------------------ 9. umask
@pytest.mark.parametrize(("umask", "mode"), [(0o022, 0o644), (0o027, 0o640), (0o002, 0o664)])
def test_written_files_honour_the_umask(tmp_path: Path, umask: int, mode: int) -> None:
    from simplehands._atomic import save_figure_atomic, write_text_atomic

    old = os.umask(umask)
    try:
        text = write_text_atomic(tmp_path / "a.json", "{}")
        import matplotlib.pyplot as plt

        fig = plt.figure()
        png = save_figure_atomic(fig, tmp_path / "b.png")
        plt.close(fig)
    finally:
        os.umask(old)
    assert stat.S_IMODE(text.stat().st_mode) == mode
    assert stat.S_IMODE(png.stat().st_mode) == mode


def test_a_saved_model_is_readable_by_the_group_under_umask_022(
    sphere_table: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    old = os.umask(0o022)
    try:
        code, _, err = cli(capsys, "localize", "fit", str(sphere_table), "--out",
                           str(tmp_path / "m.npz"))  # fmt: skip
    finally:
        os.umask(old)
    assert code == 0, err
    assert stat.S_IMODE((tmp_path / "m.npz").stat().st_mode) == 0o644


# ------------------------------------------------------------ 10. MuJoCo's log
UNSTABLE = """
import numpy as np, mujoco
import simplehands.sim  # sets MuJoCo up as every simulation does
m = mujoco.MjModel.from_xml_string(
    '<mujoco><worldbody><body><freejoint/><geom size="0.1"/></body></worldbody></mujoco>')
d = mujoco.MjData(m)
d.qvel[:] = 1e30  # MuJoCo warns: huge value in QVEL
mujoco.mj_step(m, d)
assert d.warning[mujoco.mjtWarning.mjWARN_BADQVEL].number == 1
"""


def test_mujoco_writes_no_log_in_the_current_folder(tmp_path: Path) -> None:
    done = subprocess.run([sys.executable, "-c", UNSTABLE], cwd=tmp_path, env=env(),
                          capture_output=True, text=True, timeout=120)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert list(tmp_path.iterdir()) == []
    assert "QVEL" not in done.stdout + done.stderr


def test_mujoco_log_goes_where_asked(tmp_path: Path) -> None:
    log = tmp_path / "logs" / "mujoco.txt"
    log.parent.mkdir()
    e = env() | {"SIMPLEHANDS_MUJOCO_LOG": str(log)}
    done = subprocess.run([sys.executable, "-c", UNSTABLE], cwd=tmp_path, env=e,
                          capture_output=True, text=True, timeout=120)  # fmt: skip
    assert done.returncode == 0, done.stderr
    assert "Nan, Inf or huge value in QVEL" in log.read_text()
    assert sorted(p.name for p in tmp_path.iterdir()) == ["logs"]


# -------------------------------------------- a full disk, a failing worker
def test_a_full_disk_during_a_build_keeps_the_parts_written(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    import errno

    import simplehands.tables.storage as storage

    real = pq.write_table
    calls = []

    def full_after_one(table: object, where: object, **kw: object) -> None:
        calls.append(where)
        if len(calls) > 1:
            raise OSError(errno.ENOSPC, "No space left on device")
        real(table, where, **kw)

    monkeypatch.setattr(storage.pq, "write_table", full_after_one)
    out = tmp_path / "t"
    args = ("table", "build", "--out", str(out), "--samples", "6", "--chunk-size", "2",
            "--object", "sphere", "--workers", "0", "--quiet")  # fmt: skip
    code, _, err = cli(capsys, *args)
    assert code == 2
    one_error_line(err, "part-000001.parquet", "No space left", "--resume")
    assert [p.name for p in out.iterdir()] == ["part-000000.parquet"]
    monkeypatch.setattr(storage.pq, "write_table", real)
    code, _, err = cli(capsys, *args, "--resume")
    assert code == 0, err
    assert load(out)[0].column("sample_id").to_pylist() == list(range(6))


def test_an_error_on_a_dask_worker_is_the_same_one_line(tmp_path: Path) -> None:
    (tmp_path / ".t.staging").write_text("in the way")  # the worker cannot stage its part
    done = run_cli("table", "build", "--out", str(tmp_path / "t"), "--samples", "2",
                   "--object", "sphere", "--workers", "1", "--quiet", cwd=tmp_path)  # fmt: skip
    assert done.returncode == 2
    one_error_line(done.stderr, "part-000000.parquet", "could not be written")


@pytest.mark.parametrize("where", ["journal", "report"])
def test_a_full_disk_during_a_campaign_is_one_line_and_keeps_the_journal(
    campaign_cache: Path,
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
    where: str,
) -> None:
    import errno

    import simplehands.tasks.binpick.journal as bj
    import simplehands.tasks.binpick.report as br
    from simplehands.tasks.binpick.journal import read_journal

    def full(*args: object, **kw: object) -> None:
        raise OSError(errno.ENOSPC, "No space left on device")

    if where == "journal":
        real = bj.Journal._append
        lines: list[object] = []

        def full_after_four(self: object, doc: dict[str, object]) -> None:
            lines.append(doc)
            if len(lines) > 4:  # the bin's start, the header, two records
                full()
            real(self, doc)  # type: ignore[arg-type]

        monkeypatch.setattr(bj.Journal, "_append", full_after_four)
    else:
        monkeypatch.setattr(br, "write_text_atomic", full)
    report = tmp_path / "rep"
    code, _, err = cli(capsys, "binpick", *CAMPAIGN, "--trials", "2", "--cache",
                       str(campaign_cache), "--report", str(report), "--no-video", "--json",
                       "--workers", "0")  # fmt: skip
    assert code == 2
    one_error_line(err, "No space left", "journal.jsonl")
    _, bins, _ = read_journal(report / "journal.jsonl")
    saved = [r for recs in bins.values() for r in recs]
    if where == "journal":
        assert len(saved) == 2  # two records, then the disk was full
    else:
        assert {r["trial"] for r in saved} == {0, 1}  # every trial is in the journal


def test_a_second_campaign_into_one_report_folder_is_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from simplehands.tables.storage import exclusive_out_dir

    rep = tmp_path / "rep"
    with exclusive_out_dir(rep, option="--report", who="campaign"):
        code, _, err = cli(capsys, "binpick", *CAMPAIGN, "--trials", "2", "--cache",
                           str(tmp_path / "c"), "--report", str(rep))  # fmt: skip
    assert code == 2
    one_error_line(err, f"--report='{rep}'", "another campaign", f"pid {os.getpid()}")
    assert not any((tmp_path / "c").iterdir())  # refused before the table was built


def test_a_journal_line_cut_by_a_kill_is_dropped_before_appending(tmp_path: Path) -> None:
    from simplehands.tasks.binpick.journal import Journal, read_journal

    campaign = {"spec": {"seed": 1}, "strategies": ["plain"]}
    j = Journal(tmp_path, campaign)
    j.start("plain", 0)
    j.record({"strategy": "plain", "bin": 0, "trial": 0, "attempt": 1})
    j.finish("plain", 0)
    j.close()
    with open(j.path, "a", encoding="utf-8") as fh:
        fh.write('{"start": ["plain", 1]}\n{"record": {"strategy": "pl')  # kill -9 here
    resumed = Journal(tmp_path, campaign, resume=True)
    assert list(resumed.done) == [("plain", 0)]
    resumed.start("plain", 1)
    resumed.record({"strategy": "plain", "bin": 1, "trial": 1, "attempt": 1})
    resumed.finish("plain", 1)
    resumed.close()
    _, bins, done = read_journal(j.path)
    assert done == {("plain", 0), ("plain", 1)}
    assert [len(bins[k]) for k in sorted(bins)] == [1, 1]


def test_an_unfinished_journal_is_never_overwritten_without_resume(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    from simplehands.tasks.binpick.journal import Journal

    rep = tmp_path / "rep"
    j = Journal(rep, {"spec": {}, "strategies": ["plain"]})
    j.start("plain", 0)
    j.close()
    before = j.path.read_bytes()
    code, _, err = cli(capsys, "binpick", *CAMPAIGN, "--trials", "2", "--cache",
                       str(tmp_path / "c"), "--report", str(rep))  # fmt: skip
    assert code == 2
    one_error_line(err, "journal.jsonl", "--resume")
    code, _, err = cli(capsys, "binpick", *CAMPAIGN, "--trials", "2", "--cache",
                       str(tmp_path / "c"), "--report", str(rep), "--resume")  # fmt: skip
    assert code == 2
    one_error_line(err, "journal of another campaign")
    assert j.path.read_bytes() == before


@pytest.mark.parametrize("ending", ["error", "success"])
def test_a_campaign_without_report_leaves_nothing_in_the_current_folder(
    tmp_path: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
    ending: str,
) -> None:
    import simplehands.tasks.binpick as bp
    from simplehands.errors import SimpleHandsError

    def stub(spec: object, strategies: object, **kw: object) -> dict[str, object]:
        if ending == "error":
            raise SimpleHandsError("the table could not be built")
        return {}

    monkeypatch.setattr(bp, "run_comparison", stub)
    monkeypatch.setattr("simplehands.cli.binpick._result", lambda results, compare: {})
    monkeypatch.setattr("simplehands.cli.binpick._summary", lambda *a: "done")
    monkeypatch.chdir(tmp_path)
    code, _, err = cli(capsys, "binpick", *CAMPAIGN, "--trials", "2", "--cache",
                       str(tmp_path / "c"))  # fmt: skip
    assert code == (2 if ending == "error" else 0), err
    assert sorted(p.name for p in tmp_path.iterdir()) == ["c"]  # no journal folder, no lock
