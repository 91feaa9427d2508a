"""Where the caches are: one environment variable moves them all.

    folder     with ``WORKBENCH_CACHE`` set     without it
    mesh       $WORKBENCH_CACHE/meshes          ./meshes/cache
    reduction  $WORKBENCH_CACHE/reduced         ./meshes/cache/reduced (inside the mesh cache)
    study      $WORKBENCH_CACHE/study           ./.cache/study (dynamics, post, ...)
    unsaved    $WORKBENCH_CACHE/unsaved         ./.cache/unsaved (outputs whose path failed)

Relative folders are taken from the current directory when the function is called (a
command run from another folder uses that folder's caches).
"""

from __future__ import annotations

import os
from pathlib import Path

CACHE_ENV = "WORKBENCH_CACHE"


def cache_base() -> Path | None:
    """``$WORKBENCH_CACHE`` as a folder, None when the variable is unset or empty."""
    env = os.environ.get(CACHE_ENV)
    return Path(env) if env else None


def mesh_cache_dir() -> Path:
    """``$WORKBENCH_CACHE/meshes`` if the variable is set, else ``./meshes/cache``."""
    base = cache_base()
    return base / "meshes" if base else Path("meshes") / "cache"


def reduced_cache_dir() -> Path:
    """``$WORKBENCH_CACHE/reduced`` if the variable is set, else ``reduced`` inside the mesh
    cache folder (``./meshes/cache/reduced``, ignored by git like the meshes)."""
    base = cache_base()
    return base / "reduced" if base else mesh_cache_dir() / "reduced"


def study_cache_root() -> Path:
    """``$WORKBENCH_CACHE/study`` or ``./.cache/study``."""
    base = cache_base()
    return (base if base else Path.cwd() / ".cache") / "study"


def rescue_dir() -> Path:
    """Where an output that could not be written is kept: ``$WORKBENCH_CACHE/unsaved`` (or ./.cache)."""
    base = cache_base()
    return (base if base else Path.cwd() / ".cache") / "unsaved"
