"""Content checksums of cache entries and result files, checked before they are trusted.

A cache entry is a main file (``<key>.npz``) plus optional companions
(``<key>.basis.npy``); ``write_checksums(entry, files)`` stores the SHA-256 of
each in ``<entry>.sha256`` (JSON, written last and atomically, so its presence
marks the entry complete) and ``verify_checksums(entry, files)`` raises
``CacheError`` when the sidecar is missing or a file's content differs: a
``.basis.npy`` overwritten with random bytes of the right length is a miss,
not a hit. ``broken_case_files(case_dir, result)`` lists the files of a
finished study case whose content no longer matches ``result["checksums"]``
(the study pipeline recomputes such a case on resume).
"""

from __future__ import annotations

import functools
import hashlib
import json
import os
from pathlib import Path

from workbench.errors import CacheError
from workbench.storage.atomic import atomic_write_text


@functools.cache
def code_fingerprint(*subpackages: str) -> str:
    """SHA-256 (16 hex) of the source files of ``workbench.<subpackage>`` for each name given
    (sorted paths and bytes of every ``*.py``): it changes whenever that code changes, so a
    cache key that holds it never serves a result of older code (the package version alone
    does not change between edits)."""
    return source_digest(Path(__file__).resolve().parents[1], subpackages)


def source_digest(root: Path, subpackages) -> str:
    """SHA-256 (16 hex) of the relative paths and bytes of every ``*.py`` under ``root/<name>``."""
    digest = hashlib.sha256()
    for name in subpackages:
        for path in sorted((root / name).rglob("*.py")):
            digest.update(str(path.relative_to(root)).encode())
            digest.update(path.read_bytes())
    return digest.hexdigest()[:16]


CHUNK = 1 << 22  # 4 MiB reads: a 1.3 GB basis hashes in about a second


def file_sha256(path: str | os.PathLike) -> str:
    """Hex SHA-256 of the file's bytes."""
    h = hashlib.sha256()
    with open(path, "rb") as fh:
        while block := fh.read(CHUNK):
            h.update(block)
    return h.hexdigest()


def checksum_path(entry: str | os.PathLike) -> Path:
    """The sidecar of a cache entry: ``<entry>.sha256``."""
    entry = Path(entry)
    return entry.with_name(entry.name + ".sha256")


def file_checksums(folder: str | os.PathLike, names) -> dict[str, str]:
    """``{name: sha256}`` of the files ``folder/name`` (names relative to ``folder``)."""
    folder = Path(folder)
    return {str(n): file_sha256(folder / n) for n in names}


def write_checksums(entry: str | os.PathLike, files) -> Path:
    """Store the SHA-256 of ``files`` (paths beside ``entry``) in ``<entry>.sha256``."""
    entry = Path(entry)
    sums = file_checksums(entry.parent, [Path(f).name for f in files])
    side = checksum_path(entry)
    atomic_write_text(side, json.dumps({"sha256": sums}, indent=1, sort_keys=True) + "\n")
    return side


def verify_checksums(entry: str | os.PathLike, files=None) -> None:
    """Raise ``CacheError`` unless ``entry`` and every file of ``files`` match the sidecar of ``entry``.

    ``files=None``: the entry and every file the sidecar lists.
    """
    entry = Path(entry)
    side = checksum_path(entry)
    try:
        stored = json.loads(side.read_text(encoding="utf-8"))["sha256"]
    except FileNotFoundError:
        raise CacheError(f"{entry}: no content checksum ({side.name} missing)") from None
    except (OSError, ValueError, KeyError, TypeError) as err:
        raise CacheError(f"{side}: unreadable checksum file ({err})") from err
    if not isinstance(stored, dict):
        raise CacheError(f"{side}: unreadable checksum file (no table of checksums)")
    names = [Path(f).name for f in files] if files is not None else sorted(stored)
    if entry.name not in names:
        names.insert(0, entry.name)
    for name in names:
        path = entry.parent / name
        if name not in stored:
            raise CacheError(f"{path}: not listed in {side.name}")
        if not path.is_file():
            raise CacheError(f"{path}: missing")
        got = file_sha256(path)
        if got != stored[name]:
            raise CacheError(
                f"{path}: content checksum {got[:12]}... != stored {stored[name][:12]}..."
            )


def broken_case_files(case_dir: str | os.PathLike, result) -> list[str]:
    """Files of a finished case that are missing or whose content differs from its checksums.

    ``result``: the case's ``CaseResult`` (``.files``, ``.checksums``) or its dict.

    A result written before checksums existed (no ``"checksums"``) has each
    file of ``result["files"]`` checked for existence only. Empty list: intact.
    """
    case_dir = Path(case_dir)
    if isinstance(result, dict):
        sums, files = result.get("checksums") or {}, result.get("files") or {}
    else:  # a study CaseResult
        sums, files = getattr(result, "checksums", None) or {}, result.files or {}
    names = set(sums) | set(files.values())
    broken = []
    for name in sorted(names):
        path = case_dir / name
        if not path.is_file():
            broken.append(name)
        elif name in sums and file_sha256(path) != sums[name]:
            broken.append(name)
    return broken


STALE_TEMP_ENV = "WORKBENCH_STALE_TMP_S"
STALE_TEMP_SECONDS = 3600.0  # a temp file untouched this long belongs to a killed process


def is_temp_name(name: str) -> bool:
    """Names of the workbench's atomic-write temp files: ``.<name>.<...>.tmp[.ext]``."""
    return name.startswith(".") and ".tmp" in name


def clean_stale_temp_files(folder: str | os.PathLike, older_than_s: float | None = None) -> int:
    """Remove the temp files of interrupted writes in ``folder`` (and below) older than the threshold.

    A SIGKILL during an atomic write leaves its ``.<name>.<...>.tmp`` behind;
    the next run removes those untouched for ``older_than_s`` (default 1 h,
    ``WORKBENCH_STALE_TMP_S`` overrides), never a younger one that a running
    process may still be writing. Returns the number removed.
    """
    import logging
    import time

    folder = Path(folder)
    if older_than_s is None:
        from workbench.values import env_number

        older_than_s = env_number(STALE_TEMP_ENV, STALE_TEMP_SECONDS, 0.0, 1e9, "s")
    if not folder.is_dir():
        return 0
    now = time.time()
    removed = 0
    for root, _dirs, names in os.walk(folder):
        for name in names:
            if not is_temp_name(name):
                continue
            p = Path(root) / name
            try:
                if now - p.stat().st_mtime >= older_than_s:
                    p.unlink()
                    removed += 1
            except OSError:  # raced with its writer or another cleaner
                continue
    if removed:
        logging.getLogger(__name__).info("removed %d stale temp file(s) under %s", removed, folder)
    return removed
