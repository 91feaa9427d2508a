"""What the stage caches hold, and trimming them safely (``workbench cache info|prune``).

The cache folders (``WORKBENCH_CACHE`` moves them all, see the stages):

    mesh        ``workbench.mesh.cache.default_cache_dir()``     $WORKBENCH_CACHE/meshes, else ./meshes/cache
    reduction   ``workbench.reduction.cache.default_cache_dir()`` $WORKBENCH_CACHE/reduced, else
                                                                  ./meshes/cache/reduced
    study/<x>   ``workbench.study.pipeline.cache_root()/<x>``     $WORKBENCH_CACHE/study/<x>, else
                                                                  ./.cache/study/<x> (dynamics, post, ...)

An *entry* is the group of files of one key in one folder: the files whose
names agree up to the first dot (``<key>.npz`` + ``<key>.basis.npy`` of a
reduced model, ``<key>.npz`` + ``<key>.json`` of a post result). Only regular
files directly inside a cache folder are entries; symbolic links, sub-folders
(another cache nested inside, as the reduction cache inside the mesh cache)
and anything outside the folders are never touched. Hidden ``.<name>.*.tmp``
files are the temporaries of atomic writes: listed apart, and pruned only
when stale.

An entry's *last use* is the latest of its files' modification and access
times (access times are kept by the file system at least once a day under
the usual ``relatime`` mount option).

Pruning is safe against a concurrent writer or reader:
- an entry with a file modified within ``grace_minutes`` (default 10) is kept,
  whatever the options (it may be in the middle of being written); its time
  is checked again just before removal;
- an entry's files are first renamed into a private ``.prune-<pid>-*`` folder
  inside the cache folder (atomic renames, newest file first: the file written
  last marks an entry complete, so the entry stops being a cache hit at the
  first rename), then that folder is deleted; a reader that has a file open
  keeps reading it (POSIX), a later lookup is a miss and rebuilds;
- a ``.prune-*`` folder left by a killed prune is removed by the next one.
"""

from __future__ import annotations

import os
import shutil
import stat
import tempfile
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path

from workbench.errors import CacheError, ConfigError

DEFAULT_GRACE_MINUTES = 10.0
_TRASH_PREFIX = ".prune-"


@dataclass
class CacheEntry:
    folder: str  # cache folder name ("mesh", "reduction", "study/dynamics", ...)
    key: str
    files: list[str]  # absolute paths
    size_bytes: int
    modified: float  # newest modification time (s since the epoch)
    last_used: float  # newest of modification and access times

    def age_days(self, now: float) -> float:
        return (now - self.last_used) / 86400.0


@dataclass
class CacheFolder:
    name: str
    path: str
    entries: list[CacheEntry] = field(default_factory=list)
    temporaries: list[str] = field(default_factory=list)  # atomic-write temp files
    stale_trash: list[str] = field(default_factory=list)  # .prune-* folders

    @property
    def size_bytes(self) -> int:
        return sum(e.size_bytes for e in self.entries)


def cache_folders() -> list[tuple[str, Path]]:
    """(name, folder) of every stage cache, in pipeline order (folders that do not exist included)."""
    from workbench.mesh.cache import default_cache_dir as mesh_dir
    from workbench.reduction.cache import default_cache_dir as reduced_dir

    out = [("mesh", mesh_dir()), ("reduction", reduced_dir())]
    study = study_cache_root()
    known = ["dynamics", "post"]
    if study.is_dir():
        known += sorted(
            p.name
            for p in study.iterdir()
            if p.is_dir() and not p.is_symlink() and not p.name.startswith(".")
        )
    for sub in dict.fromkeys(known):
        out.append((f"study/{sub}", study / sub))
    seen, unique = set(), []
    for name, path in out:  # one folder listed once, under its first name
        real = path.resolve()
        if real not in seen:
            seen.add(real)
            unique.append((name, path))
    return unique


def study_cache_root() -> Path:
    """The study stage caches' folder (``workbench.study.pipeline.cache_root``)."""
    from workbench.study.pipeline import cache_root

    return cache_root()


def _is_temporary(name: str) -> bool:
    return name.startswith(".") and name.endswith(".tmp")


def scan_folder(name: str, folder: Path) -> CacheFolder:
    """The entries of one cache folder (regular files directly inside it, grouped by key)."""
    result = CacheFolder(name, str(folder.absolute()))
    if not folder.is_dir():
        return result
    groups: dict[str, list[tuple[Path, os.stat_result]]] = {}
    try:
        listing = sorted(folder.iterdir())
    except OSError as err:
        raise CacheError(f"cache folder {folder} cannot be listed: {err.strerror or err}") from err
    for p in listing:
        try:
            st = p.lstat()
        except FileNotFoundError:  # removed meanwhile
            continue
        if p.name.startswith(_TRASH_PREFIX) and stat.S_ISDIR(st.st_mode):
            result.stale_trash.append(str(p.absolute()))
            continue
        if not stat.S_ISREG(st.st_mode):  # links, folders, sockets: never an entry
            continue
        if _is_temporary(p.name):
            result.temporaries.append(str(p.absolute()))
            continue
        if p.name.startswith("."):
            continue
        groups.setdefault(p.name.split(".", 1)[0], []).append((p, st))
    for key, items in groups.items():
        result.entries.append(
            CacheEntry(
                folder=name,
                key=key,
                files=[str(p.absolute()) for p, _ in items],
                size_bytes=sum(st.st_size for _, st in items),
                modified=max(st.st_mtime for _, st in items),
                last_used=max(max(st.st_mtime, st.st_atime) for _, st in items),
            )
        )
    return result


def scan_caches() -> list[CacheFolder]:
    return [scan_folder(name, path) for name, path in cache_folders()]


def cache_info(now: float | None = None) -> dict:
    """JSON-able summary: per folder its path, entries, size and the ages of its entries (days)."""
    now = time.time() if now is None else now
    folders = []
    for f in scan_caches():
        ages = [e.age_days(now) for e in f.entries]
        folders.append(
            {
                "name": f.name,
                "path": f.path,
                "exists": Path(f.path).is_dir(),
                "entries": len(f.entries),
                "size_bytes": f.size_bytes,
                "newest_days": round(min(ages), 4) if ages else None,
                "oldest_days": round(max(ages), 4) if ages else None,
                "temporaries": len(f.temporaries),
            }
        )
    return {
        "folders": folders,
        "entries": sum(f["entries"] for f in folders),
        "size_bytes": sum(f["size_bytes"] for f in folders),
    }


def select_for_pruning(
    folders: list[CacheFolder],
    older_than_days: float | None,
    max_size_gb: float | None,
    grace_minutes: float,
    now: float,
) -> list[CacheEntry]:
    """The entries to remove: unused for ``older_than_days``, then least recently used first until
    the total is at most ``max_size_gb``; never one modified within ``grace_minutes``."""
    entries = [e for f in folders for e in f.entries]
    recent = now - 60.0 * grace_minutes
    removable = [e for e in entries if e.modified < recent]
    chosen: dict[int, CacheEntry] = {}
    if older_than_days is not None:
        for e in removable:
            if e.age_days(now) > older_than_days:
                chosen[id(e)] = e
    if max_size_gb is not None:
        total = sum(e.size_bytes for e in entries) - sum(e.size_bytes for e in chosen.values())
        limit = max_size_gb * 1e9
        for e in sorted(removable, key=lambda e: e.last_used):
            if total <= limit:
                break
            if id(e) not in chosen:
                chosen[id(e)] = e
                total -= e.size_bytes
    return sorted(chosen.values(), key=lambda e: (e.folder, e.last_used))


def _inside(path: Path, folder: Path) -> bool:
    """``path`` is a regular file directly inside ``folder`` (no link, resolved without following it)."""
    try:
        st = path.lstat()
    except FileNotFoundError:
        return False
    return stat.S_ISREG(st.st_mode) and path.parent.resolve() == folder.resolve()


def remove_entry(entry: CacheEntry, folder: Path, grace_minutes: float, now: float) -> bool:
    """Remove one entry atomically (renamed away newest file first, then deleted); False if kept."""
    files = [Path(f) for f in entry.files]
    recent = now - 60.0 * grace_minutes
    stats = []
    for p in files:
        try:
            stats.append((p, p.lstat()))
        except FileNotFoundError:  # removed meanwhile
            continue
    if any(st.st_mtime >= recent for _, st in stats):  # written meanwhile: a writer is at work
        return False
    if not all(_inside(p, folder) for p, _ in stats):
        raise ConfigError("cache entry", entry.key, f"files directly inside {folder} only")
    trash = Path(tempfile.mkdtemp(dir=folder, prefix=f"{_TRASH_PREFIX}{os.getpid()}-"))
    try:
        for p, _ in sorted(stats, key=lambda item: -item[1].st_mtime):
            try:
                os.replace(p, trash / p.name)
            except FileNotFoundError:
                continue
    finally:
        shutil.rmtree(trash, ignore_errors=True)
    return True


def prune_caches(
    older_than_days: float | None = None,
    max_size_gb: float | None = None,
    dry_run: bool = False,
    grace_minutes: float = DEFAULT_GRACE_MINUTES,
    now: float | None = None,
) -> dict:
    """Prune the stage caches; returns a JSON-able account (removed entries, bytes freed, kept)."""
    for name, value in (("--older-than", older_than_days), ("--max-size", max_size_gb)):
        if value is not None and not (value >= 0 and value < float("inf")):
            raise ConfigError(name, value, "a finite number >= 0")
    if not grace_minutes >= 0:
        raise ConfigError("--grace-minutes", grace_minutes, "a number >= 0")
    if older_than_days is None and max_size_gb is None:
        raise ConfigError("prune", "no limit", "--older-than DAYS and/or --max-size GB")
    now = time.time() if now is None else now
    folders = scan_caches()
    paths = {f.name: Path(f.path) for f in folders}
    chosen = select_for_pruning(folders, older_than_days, max_size_gb, grace_minutes, now)
    picked = {(e.folder, e.key) for e in chosen}
    protected = [  # what the limits would take but the grace period keeps
        e
        for e in select_for_pruning(folders, older_than_days, max_size_gb, 0.0, now)
        if (e.folder, e.key) not in picked
    ]
    removed, skipped, failed = [], [], []
    for e in chosen:
        try:
            if dry_run or remove_entry(e, paths[e.folder], grace_minutes, now):
                removed.append(e)
            else:
                skipped.append(e)
        except OSError as err:  # read-only folder, vanished mount...: say so, go on with the others
            failed.append(dict(_entry_json(e, now), error=f"{err.strerror or err}"))
    recent = now - 60.0 * grace_minutes
    stale_temps = [t for f in folders for t in f.temporaries if _mtime(t) < recent]
    stale_trash = [t for f in folders for t in f.stale_trash if _mtime(t) < recent]
    if not dry_run:
        for t in stale_temps:
            Path(t).unlink(missing_ok=True)
        for t in stale_trash:
            shutil.rmtree(t, ignore_errors=True)
    total = sum(f.size_bytes for f in folders)
    freed = sum(e.size_bytes for e in removed)
    return {
        "dry_run": bool(dry_run),
        "removed": [_entry_json(e, now) for e in removed],
        "kept_in_use": [_entry_json(e, now) for e in skipped],
        "kept_recent": [_entry_json(e, now) for e in protected],
        "failed": failed,
        "removed_temporaries": stale_temps,
        "removed_stale_prune_folders": stale_trash,
        "freed_bytes": freed,
        "size_before_bytes": total,
        "size_after_bytes": total - freed,
    }


def _mtime(path: str) -> float:
    try:
        return os.lstat(path).st_mtime
    except FileNotFoundError:
        return float("inf")


def _entry_json(e: CacheEntry, now: float) -> dict:
    d = asdict(e)
    d["age_days"] = round(e.age_days(now), 4)
    return d
