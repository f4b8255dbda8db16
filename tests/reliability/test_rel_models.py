"""Model files: every tampered file is refused in one line, or served exactly as saved.

A byte flipped anywhere in a saved localizer either makes :func:`load_model` raise a
:class:`SimpleHandsError` naming the file, or (a flip in zip bookkeeping that no
array depends on) gives back a model whose arrays equal the saved ones: never a
traceback, never a different model. Structural tampering with a recomputed digest
(what an editing tool would do) is caught by the shape, length and range checks.
"""

from __future__ import annotations

import io
import zipfile
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from simplehands.cli.main import main
from simplehands.errors import SimpleHandsError
from simplehands.localize.from_table import fit_table, load_model
from simplehands.localize.model_file import digest_array
from simplehands.tables.storage import load


@pytest.fixture(scope="module")
def model_bytes(sphere_table: Path, tmp_path_factory: pytest.TempPathFactory) -> bytes:
    table, spec = load(sphere_table)
    path = tmp_path_factory.mktemp("rel-model") / "m.npz"
    fit_table(table, spec).save(path)
    return path.read_bytes()


def arrays_of(data: bytes) -> dict[str, np.ndarray[Any, Any]]:
    with np.load(io.BytesIO(data), allow_pickle=False) as z:
        return {k: z[k] for k in z.files}


#: The model file's arrays and the fitted attributes of the localizer they load into.
FILE_ATTRS = {
    "features": "features_",
    "counts": "counts_",
    "classes": "pose_classes_",
    "poses": "poses_",
    "representatives": "representatives_",
}


def write_npz(path: Path, arrays: dict[str, Any], *, redigest: bool = True) -> None:
    arrays = {k: v for k, v in arrays.items() if k != "digest"}
    if redigest:
        arrays["digest"] = digest_array(arrays)
    np.savez(path, **arrays)


def test_a_saved_model_round_trips(model_bytes: bytes, tmp_path: Path) -> None:
    path = tmp_path / "m.npz"
    path.write_bytes(model_bytes)
    model = load_model(path)
    saved = arrays_of(model_bytes)
    np.testing.assert_array_equal(model.features_, saved["features"])
    assert "digest" in saved and len(saved["digest"]) == 64


def test_every_byte_flipped_is_refused_or_harmless(model_bytes: bytes, tmp_path: Path) -> None:
    """Each byte of the file in turn, inverted: zip headers, array data, digest, footer."""
    saved = arrays_of(model_bytes)
    path = tmp_path / "m.npz"
    refused = 0
    for pos in range(len(model_bytes)):
        damaged = bytearray(model_bytes)
        damaged[pos] ^= 0xFF
        path.write_bytes(bytes(damaged))
        try:
            fit = load_model(path)
        except SimpleHandsError as exc:
            assert str(exc).startswith("model=") and "\n" not in str(exc)
            refused += 1
            continue
        for name, attr in FILE_ATTRS.items():
            np.testing.assert_array_equal(getattr(fit, attr), saved[name], err_msg=f"{pos}")
    assert refused > len(model_bytes) // 2  # most bytes matter; the rest are bookkeeping


@settings(
    max_examples=60,
    deadline=None,
    suppress_health_check=[HealthCheck.function_scoped_fixture],
)
@given(data=st.data())
def test_a_flipped_byte_is_refused_or_harmless(
    model_bytes: bytes, tmp_path: Path, data: st.DataObject
) -> None:
    pos = data.draw(st.integers(0, len(model_bytes) - 1), label="position")
    mask = data.draw(st.integers(1, 255), label="xor")
    damaged = bytearray(model_bytes)
    damaged[pos] ^= mask
    path = tmp_path / "m.npz"
    path.write_bytes(bytes(damaged))
    try:
        model = load_model(path)
    except SimpleHandsError as exc:
        assert str(exc).startswith(f"model={str(path)!r}") and "\n" not in str(exc)
        return
    saved = arrays_of(model_bytes)
    fit = model
    np.testing.assert_array_equal(fit.features_, saved["features"])
    np.testing.assert_array_equal(fit.poses_, saved["poses"])
    np.testing.assert_array_equal(fit.pose_classes_, saved["classes"])


@given(cut=st.integers(0, 10_000))
@settings(
    max_examples=30, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
def test_a_truncated_model_is_refused(model_bytes: bytes, tmp_path: Path, cut: int) -> None:
    path = tmp_path / "m.npz"
    path.write_bytes(model_bytes[: min(cut, len(model_bytes) - 1)])
    with pytest.raises(SimpleHandsError, match="model="):
        load_model(path)


def _nan_features(a: dict[str, Any]) -> None:
    a["features"] = a["features"].copy()
    a["features"][0, 0] = np.nan


def _short_counts(a: dict[str, Any]) -> None:
    a["counts"] = a["counts"][:-1]


def _float_counts(a: dict[str, Any]) -> None:
    a["counts"] = a["counts"].astype(np.float64)


def _bad_class(a: dict[str, Any]) -> None:
    a["classes"] = a["classes"] + 7


def _bad_map(a: dict[str, Any]) -> None:
    a["accept_map_y"] = a["accept_map_y"] + 2.0


def _bad_unit(a: dict[str, Any]) -> None:
    a["load_unit"] = np.array([-1.0])


def _poses_2d(a: dict[str, Any]) -> None:
    a["poses"] = a["poses"][:, :3]


def _missing(a: dict[str, Any]) -> None:
    del a["representatives"]


def _extra(a: dict[str, Any]) -> None:
    a["payload"] = np.zeros(3)


def _settings_text(a: dict[str, Any]) -> None:
    a["settings_json"] = np.frombuffer(b"not json", dtype=np.uint8)


def _unknown_setting(a: dict[str, Any]) -> None:
    import json

    doc = json.loads(a["settings_json"].tobytes())
    doc["settings"]["n_neighbours"] = 3
    a["settings_json"] = np.frombuffer(json.dumps(doc).encode(), dtype=np.uint8)


def _old_format(a: dict[str, Any]) -> None:
    import json

    doc = json.loads(a["settings_json"].tobytes())
    doc["format_version"] = 1
    a["settings_json"] = np.frombuffer(json.dumps(doc).encode(), dtype=np.uint8)


@pytest.mark.parametrize(
    ("tamper", "needle"),
    [
        (_nan_features, "NaN"),
        (_short_counts, "lengths must agree"),
        (_float_counts, "dtype"),
        (_bad_class, "classes outside"),
        (_bad_map, "into [0, 1]"),
        (_bad_unit, "load_unit"),
        (_poses_2d, "poses"),
        (_missing, "missing arrays"),
        (_extra, "unknown arrays"),
        (_settings_text, "not JSON"),
        (_unknown_setting, "n_neighbours"),
        (_old_format, "format 1"),
    ],
)
def test_an_edited_model_with_a_fresh_digest_is_refused(
    model_bytes: bytes, tmp_path: Path, tamper: Any, needle: str
) -> None:
    a = arrays_of(model_bytes)
    tamper(a)
    path = tmp_path / "m.npz"
    write_npz(path, a)
    with pytest.raises(SimpleHandsError, match="model=") as exc:
        load_model(path)
    assert needle in str(exc.value)


def test_an_edited_array_without_a_fresh_digest_is_refused(
    model_bytes: bytes, tmp_path: Path
) -> None:
    a = arrays_of(model_bytes)
    a["features"] = a["features"] + 1e-9  # plausible numbers: only the digest tells
    path = tmp_path / "m.npz"
    np.savez(path, **a)
    with pytest.raises(SimpleHandsError, match="does not match its digest"):
        load_model(path)


def test_a_zip_bomb_is_refused_unread(
    model_bytes: bytes, tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import simplehands.localize.model_file as mf

    monkeypatch.setattr(mf, "MAX_ARRAY_BYTES", 1000)  # the model's arrays are larger
    path = tmp_path / "m.npz"
    path.write_bytes(model_bytes)
    with pytest.raises(SimpleHandsError, match="too large"):
        load_model(path)


@pytest.mark.parametrize(
    "content", [b"", b"hello", b"PK\x03\x04" + b"\0" * 40], ids=["empty", "text", "zip-head"]
)
def test_the_cli_refuses_a_non_model_in_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], content: bytes
) -> None:
    path = tmp_path / "m.npz"
    path.write_bytes(content)
    with pytest.raises(SystemExit) as exc:
        main(["localize", "predict", str(path), "--encoders", "0.1"])
    err = capsys.readouterr().err
    assert exc.value.code == 2
    assert err.count("\n") == 1 and err.startswith("simplehands: error: model=")


def test_a_folder_or_a_missing_model_is_one_line(tmp_path: Path) -> None:
    for path, needle in ((tmp_path, "a folder"), (tmp_path / "none.npz", "does not exist")):
        with pytest.raises(SimpleHandsError, match=needle):
            load_model(path)


def test_a_zip_of_other_arrays_is_refused(tmp_path: Path) -> None:
    path = tmp_path / "m.npz"
    with zipfile.ZipFile(path, "w") as zf:
        zf.writestr("features.npy", b"\x93NUMPY garbage")
    with pytest.raises(SimpleHandsError, match="model="):
        load_model(path)
