"""The one rule for a cache entry (``workbench.storage.load_entry``): intact is a hit, anything
damaged is a logged miss, never a hit and never a crash; NPZ and JSON are read without pickle."""

from __future__ import annotations

import logging
from pathlib import Path

import numpy as np
import pytest

from workbench.errors import CacheError
from workbench.storage import (
    checksum_path,
    load_entry,
    load_json,
    load_npz,
    save_json,
    save_npz,
    write_checksums,
)


class _Obj:
    def __init__(self, arrays, meta):
        self.arrays, self.meta = arrays, meta


def _entry(folder: Path, key: str = "k1") -> tuple[Path, Path]:
    """A two-file entry as the study's post cache writes it: arrays, then the JSON, then sums."""
    npz, js = folder / f"{key}.npz", folder / f"{key}.json"
    save_npz(npz, x=np.arange(6.0))
    save_json(js, {"key": key, "value": 1.5, "nan": float("nan")})
    write_checksums(npz, [npz, js])
    return npz, js


def _load(npz: Path):
    return _Obj(load_npz(npz), load_json(npz.with_suffix(".json")))


def test_an_intact_entry_is_a_hit_and_a_missing_one_a_silent_miss(tmp_path, caplog):
    npz, js = _entry(tmp_path)
    with caplog.at_level(logging.WARNING):
        obj = load_entry(npz, _load, "post", files=[npz, js], key="k1", key_field="key")
        assert load_entry(tmp_path / "none.npz", _load, "post") is None
    np.testing.assert_array_equal(obj.arrays["x"], np.arange(6.0))
    assert obj.meta == {"key": "k1", "value": 1.5, "nan": None}  # strict JSON: NaN -> null
    assert caplog.text == ""


@pytest.mark.parametrize(
    "damage", ["json_edited", "npz_bytes", "no_sidecar", "wrong_key", "loader"]
)
def test_a_damaged_entry_is_a_logged_miss(tmp_path, caplog, damage):
    npz, js = _entry(tmp_path)
    load = _load
    if damage == "json_edited":  # valid JSON, same length, other content: only the sum sees it
        js.write_text(js.read_text().replace("1.5", "2.5"))
    elif damage == "npz_bytes":
        raw = bytearray(npz.read_bytes())
        raw[len(raw) // 2] ^= 0x01
        npz.write_bytes(bytes(raw))
    elif damage == "no_sidecar":
        checksum_path(npz).unlink()
    elif damage == "loader":

        def load(path):
            raise ValueError("half-written record")

    key = "k2" if damage == "wrong_key" else "k1"
    with caplog.at_level(logging.WARNING):
        got = load_entry(npz, load, "post", files=[npz, js], key=key, key_field="key")
    assert got is None
    assert "post cache:" in caplog.text and "rebuilding" in caplog.text


def test_npz_with_objects_is_refused_not_unpickled(tmp_path):
    p = tmp_path / "obj.npz"
    np.savez(p, x=np.array([{"a": 1}], dtype=object))
    with pytest.raises(CacheError, match="unreadable"):
        load_npz(p)
