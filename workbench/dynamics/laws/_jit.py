"""numba's ``njit`` (numba is a required dependency) with an on-disk cache that cannot go stale.

The scalar laws that the compiled kernel (``workbench.dynamics.compiled``) calls are written
once, with this decorator, and called alike from the numpy model and from the kernel.

numba's on-disk cache (``cache=True``) is keyed by the source file of the decorated function
alone: a kernel whose callee lives in another file (``compiled.rhs_kernel`` calls
``laws.guidance.guide_patch_forces``) is loaded from the cache with the callee it was built
with, after the callee has changed (numba's documentation, "Cache invalidation"; the fix,
numba PR #8396, is not merged). So every function decorated here carries a stamp beside
its cache entry: the SHA-256 of every source file of ``workbench.dynamics``. A function
whose stamp differs from today's sources has its cache index emptied before its first call
(``Cache.flush``) and is compiled afresh; an edit, a ``git pull`` or an upgrade can then
never run a kernel that mixes old and new physics.
"""

from __future__ import annotations

import hashlib
import os
from pathlib import Path

import numba

#: the sources every compiled function may depend on (the dynamics package, laws included)
SOURCES = Path(__file__).resolve().parents[1]


def sources_fingerprint(root: Path = SOURCES) -> str:
    """SHA-256 over the relative paths and bytes of every ``*.py`` file under ``root``."""
    h = hashlib.sha256()
    for p in sorted(root.rglob("*.py")):
        h.update(p.relative_to(root).as_posix().encode())
        h.update(b"\0")
        h.update(p.read_bytes())
        h.update(b"\0")
    return h.hexdigest()


FINGERPRINT = sources_fingerprint()


def refresh_if_stale(dispatcher, fingerprint: str | None = None) -> bool:
    """Empty ``dispatcher``'s cache index when its stamp is not ``fingerprint`` (default:
    ``FINGERPRINT``), then stamp it; True when it was flushed. A cache folder that cannot be
    written is left alone (numba then cannot save there either)."""
    cache = getattr(dispatcher, "_cache", None)
    path = getattr(cache, "cache_path", None)
    if cache is None or path is None:
        return False
    fp = FINGERPRINT if fingerprint is None else fingerprint
    f = dispatcher.py_func
    stamp = Path(path) / f"{f.__module__}.{f.__qualname__}.sources-sha256"
    try:
        if stamp.is_file() and stamp.read_text().strip() == fp:
            return False
        cache.flush()
        stamp.parent.mkdir(parents=True, exist_ok=True)
        tmp = stamp.with_name(f"{stamp.name}.{os.getpid()}.tmp")
        tmp.write_text(fp + "\n")
        os.replace(tmp, stamp)
    except OSError:
        return False
    return True


def njit_options(**options):
    """``numba.njit(cache=True, **options)`` with the cache refreshed when any dynamics
    source changed (``refresh_if_stale``)."""

    def decorate(f):
        d = numba.njit(cache=True, **options)(f)
        refresh_if_stale(d)
        return d

    return decorate


njit = njit_options()
