"""Output paths and names, checked before the work; a finished result kept when its path fails.

Output guards check a path before hours of computing: the folder must be creatable and
writable, the path must not be a folder, lie under a file, or have an extension the writer
does not know. Names that come from input files must be plain names (they become folder
names). ``save_or_rescue`` keeps a result that could not be written at its path in
``roots.rescue_dir()``.
"""

from __future__ import annotations

import errno
import os
import re
from pathlib import Path

from workbench.errors import ConfigError, WorkbenchError
from workbench.storage.roots import rescue_dir


# ------------------------------------------------------------------ output paths
def _first_existing_ancestor(path: Path) -> Path:
    p = path
    while not p.exists():
        if p.parent == p:
            break
        p = p.parent
    return p


def check_output_dir(path: str | os.PathLike, field: str, shown: str | None = None) -> Path:
    """``path`` is (or can be made) a writable folder; else ``ConfigError`` naming it (or ``shown``)."""
    p = Path(path)
    name = shown if shown is not None else str(p)
    if p.exists() and not p.is_dir():
        what = f"lies under {p}, which is a file" if shown is not None else "is a file"
        raise ConfigError(field, name, f"{what}, not a folder")
    base = _first_existing_ancestor(p.absolute())
    if not base.is_dir():
        raise ConfigError(field, name, f"lies under {base}, which is a file, not a folder")
    if not os.access(base, os.W_OK | os.X_OK):
        raise ConfigError(
            field, name, f"folder {base} is not writable (read-only or no permission)"
        )
    probe_writable(p.absolute(), base, field, name)
    return p


def probe_writable(folder: Path, base: Path, field: str, name: str) -> None:
    """Prove that ``folder`` can be made and written: make the missing folders below ``base``
    and a temp file in ``folder``, then remove what the probe made. ``os.access`` alone passes
    for root on a read-only mount or under ``/proc`` (``/proc/nope/x.json`` was found only
    after four simulations, issue 21)."""
    import tempfile

    made = []
    try:
        missing = []
        q = folder
        while q != base and not q.exists():
            missing.append(q)
            q = q.parent
        for d in reversed(missing):
            os.mkdir(d)
            made.append(d)
        fd, tmp = tempfile.mkstemp(dir=folder, prefix=".workbench-probe-", suffix=".tmp")
        os.close(fd)
        os.unlink(tmp)
    except OSError as err:
        raise ConfigError(field, name, f"cannot be written ({os_error_line(err)})") from None
    finally:
        for d in reversed(made):
            try:
                os.rmdir(d)
            except OSError:
                pass


def check_output_file(
    path: str | os.PathLike, field: str, suffixes: tuple[str, ...] | None = None
) -> Path:
    """``path`` can be written as a file (checked before computing); else ``ConfigError``.

    Refuses a path that is a folder, ends with a separator, lies under a file,
    sits in a read-only folder, or has an extension outside ``suffixes``.
    """
    text = os.fspath(path)
    p = Path(text)
    if text.endswith(os.sep) or p.is_dir():
        raise ConfigError(field, text, "is a folder; give a file name")
    if suffixes is not None and p.suffix.lower() not in suffixes:
        raise ConfigError(
            field, text, f"unknown extension {p.suffix!r}; use one of {list(suffixes)}"
        )
    if p.exists() and not os.access(p, os.W_OK):
        raise ConfigError(field, text, "exists and is not writable")
    check_output_dir(p.parent if str(p.parent) else ".", field, shown=text)
    return p


def os_error_line(err: OSError, with_path: bool = True) -> str:
    """One line for an OS error: what failed, on which path (``with_path``), and the errno name."""
    name = errno.errorcode.get(err.errno or 0, "")
    path = err.filename if err.filename is not None else ""
    if err.filename2:
        path = f"{path} -> {err.filename2}"
    msg = err.strerror or str(err)
    hint = {
        errno.ENOSPC: "free some space or choose another folder",
        errno.EDQUOT: "free some space or choose another folder",
        errno.EACCES: "the folder is not writable by you",
        errno.EPERM: "the folder is not writable by you",
        errno.EROFS: "the file system is read-only",
        errno.ENOTDIR: "a component of the path is a file",
        errno.EISDIR: "the path is a folder",
        errno.EEXIST: "a file is in the way of a folder of that name",
    }.get(err.errno or 0, "")
    where = f"{path}: " if path and with_path else ""
    return f"{where}{msg}" + (f" ({name})" if name else "") + (f"; {hint}" if hint else "")


# ------------------------------------------------------------------ names
PLAIN_NAME = re.compile(r"[A-Za-z0-9][A-Za-z0-9_.-]{0,127}")


def require_plain_name(field: str, value) -> str:
    """``value`` is a plain file name: letters, digits, ``_ . -``, not starting with a dot.

    Names that come from input files become folder names; this keeps them from
    being paths (``..``, ``a/b``, absolute paths, hidden files).
    """
    if not isinstance(value, str) or not PLAIN_NAME.fullmatch(value) or ".." in value:
        raise ConfigError(
            field,
            value,
            "must be a plain name (letters, digits, _ . -; not starting with '.', no '..',"
            " at most 128 characters)",
        )
    return value


def require_inside(root: str | os.PathLike, path: str | os.PathLike, field: str) -> Path:
    """``path`` resolves inside ``root`` (symlinks followed); else ``ConfigError``."""
    r = Path(root).resolve()
    p = Path(path).resolve()
    if p != r and r not in p.parents:
        raise ConfigError(field, str(path), f"resolves to {p}, outside the results folder {r}")
    return p


def save_or_rescue(save, path: str | os.PathLike, field: str):
    """``save(path)``; on an OS error keep the result in ``rescue_dir()`` and raise a one-line error.

    A finished computation is never lost because its output path failed after
    the work (a full disk, a folder made read-only meanwhile): the message names
    the path, the errno and where the result was kept.
    """
    try:
        return save(path)
    except OSError as err:
        first = os_error_line(err, with_path=err.filename not in (None, os.fspath(path)))
        kept = rescue_dir() / Path(path).name
        try:
            save(kept)
        except OSError as err2:
            raise WorkbenchError(
                f"{field} {path}: {first}; keeping it in {kept} failed too: {os_error_line(err2)}"
            ) from None
        raise WorkbenchError(f"{field} {path}: {first}; the result is kept in {kept}") from None
