"""Atomic writes: a temporary file beside the target, fsync'ed, then renamed over it.

A reader sees the old file or the new one, never half of one; a killed writer leaves a
hidden ``.<name>.<...>.tmp`` that ``checksums.clean_stale_temp_files`` removes later.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import BinaryIO


def current_umask() -> int:
    """The process umask (read by setting and restoring it)."""
    mask = os.umask(0o022)
    os.umask(mask)
    return mask


def chmod_as_umask(fd: int) -> None:
    """Give a ``mkstemp`` file (always 0600) the mode ``open()`` would: 0666 minus the umask."""
    os.fchmod(fd, 0o666 & ~current_umask())


def atomic_write_stream(path: str | os.PathLike, write: Callable[[BinaryIO], object]) -> None:
    """Call ``write(fh)`` on a temp file beside ``path``, then rename it to ``path`` (atomic).

    For writers that stream into a file object (``numpy.save``, ``numpy.savez``: the basis
    of a fine mesh is GBs, too much to hold as bytes first). The file gets the mode a
    plain ``open()`` would give (0666 minus the umask), not ``mkstemp``'s 0600; it is
    fsync'ed before the rename; on any failure the temp file is removed and an
    ``OSError`` that names no file (or only the temp file) is raised naming ``path``.
    """
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(dir=path.parent, prefix=f".{path.name}.", suffix=".tmp")
    except OSError as err:  # name the file that was to be written, not its temp file
        raise OSError(err.errno, err.strerror or str(err), str(path)) from err
    try:
        chmod_as_umask(fd)
        with os.fdopen(fd, "wb") as fh:
            write(fh)
            fh.flush()
            os.fsync(fh.fileno())
        os.replace(tmp, path)
    except BaseException as err:
        if os.path.exists(tmp):
            os.unlink(tmp)
        if isinstance(err, OSError) and err.filename in (None, tmp):  # name the target file
            raise OSError(err.errno, err.strerror or str(err), str(path)) from err
        raise


def atomic_write_bytes(path: str | os.PathLike, data: bytes) -> None:
    """Write ``data`` to ``path`` atomically (``atomic_write_stream``: same folder, then rename).

    The file gets the mode a plain ``open()`` would give (0666 minus the umask),
    not ``mkstemp``'s 0600.
    """
    atomic_write_stream(path, lambda fh: fh.write(data))


def atomic_write_text(path: str | os.PathLike, text: str) -> None:
    atomic_write_bytes(path, text.encode("utf-8"))


def save_atomically(path: Path, save: Callable[[Path], object]) -> None:
    """``save(tmp)`` to a temporary name beside ``path``, then rename (atomic).

    For writers that take a file name, not a file object (``SimulationResult.save``,
    ``shutil.copyfile``).
    """
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    try:
        save(tmp)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()


def copy_file(src: Path, dst: Path) -> None:
    """``dst`` becomes a copy of ``src`` (a temporary name first, then renamed: atomic).

    A copy, not a hard link: a result must not alias a cache entry that a later run may
    rebuild or a cache cleaner may remove.
    """
    import shutil

    save_atomically(dst, lambda tmp: shutil.copyfile(src, tmp))
