"""Cache entries and result files: NPZ and JSON read without pickle, and the one rule for a
damaged entry.

``load_entry`` is how every stage cache reads an entry (mesh, reduction, the study's
dynamics and post caches): the entry's content checksums are checked first
(``checksums.verify_checksums``), then it is loaded, then (optionally) the key stored in
it is compared with the one asked for. Anything wrong is logged as ``<what> cache:
<reason>; rebuilding`` and the caller gets None, builds afresh and writes the entry and
its checksums again. A loader reports a damaged file as ``CacheError`` (or one of the
``ValueError``/``KeyError``/``TypeError`` a half-written record raises); an unreadable
file is an ``OSError``: all are a miss, never a crash and never a hit.
"""

from __future__ import annotations

import json
import logging
import math
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

from workbench.errors import CacheError
from workbench.storage.atomic import atomic_write_bytes, atomic_write_text
from workbench.storage.checksums import verify_checksums

log = logging.getLogger(__name__)

# what a damaged entry raises while it is checked and loaded: a cache miss
DAMAGED_ENTRY_ERRORS = (CacheError, OSError, KeyError, TypeError, ValueError)


def load_entry(
    path: Path,
    load: Callable[[Path], Any],
    what: str,
    *,
    key: str | None = None,
    key_field: str | None = None,
    files: Iterable[str | Path] | None = None,
    logger: logging.Logger | None = None,
    checksum: bool = True,
):
    """The object ``load(path)`` of a cache entry if it is intact, else None.

    None without a word when ``path`` does not exist; None with a warning (``<what> cache:
    <reason>; rebuilding``) when its content differs from its ``.sha256`` sidecar (or it has
    none), ``load`` fails, or ``key_field`` is given and ``obj.meta[key_field] != key``.
    ``files``: the files of the entry whose checksums are checked (default: all the
    sidecar lists).
    """
    logger = logger or log
    if not path.is_file():
        return None
    try:
        if checksum:
            verify_checksums(path, files)
        obj = load(path)
        if key_field is not None:
            stored = obj.meta.get(key_field)
            if stored != key:
                raise CacheError(f"{path}: stored key {stored!r} != {key!r}")
    except DAMAGED_ENTRY_ERRORS as err:
        logger.warning("%s cache: %s; rebuilding", what, err)
        return None
    return obj


def save_npz(path: Path, **arrays) -> None:
    """Compressed NPZ of ``arrays``, written atomically."""
    import io

    import numpy as np

    buf = io.BytesIO()
    np.savez_compressed(buf, **arrays)
    atomic_write_bytes(path, buf.getvalue())


def load_npz(path: Path) -> dict:
    """The arrays of an NPZ file (no pickle); ``CacheError`` if it cannot be read."""
    import numpy as np

    try:
        with np.load(path, allow_pickle=False) as z:
            return {k: z[k] for k in z.files}
    except Exception as err:  # corrupt cache: the caller recomputes
        raise CacheError(f"{path}: unreadable ({type(err).__name__}: {err})") from err


def _json_default(o):
    import numpy as np

    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    return str(o)


def _finite_json(o):
    """Non-finite floats become null (strict JSON)."""
    if isinstance(o, float):
        return o if math.isfinite(o) else None
    if isinstance(o, dict):
        return {k: _finite_json(v) for k, v in o.items()}
    if isinstance(o, (list, tuple)):
        return [_finite_json(v) for v in o]
    return o


def save_json(path: Path, obj: Any) -> None:
    """Strict JSON (numpy values as numbers, NaN and inf as null), sorted keys, atomically."""
    obj = _finite_json(json.loads(json.dumps(obj, default=_json_default)))
    text = json.dumps(obj, indent=2, sort_keys=True, allow_nan=False)
    atomic_write_text(path, text + "\n")


def load_json(path: Path) -> dict:
    """A JSON file's content; ``CacheError`` if it cannot be read or parsed."""
    try:
        return json.loads(Path(path).read_text(encoding="utf-8"))
    except Exception as err:
        raise CacheError(f"{path}: unreadable ({type(err).__name__}: {err})") from err
