"""Cache of reduced models: ``<cache>/reduced/<mesh hash>-<options hash>.npz`` (+ ``.basis.npy``).

The cache root is ``workbench.storage.reduced_cache_dir()``: ``$WORKBENCH_CACHE/reduced``
or, without the variable, ``reduced`` inside the mesh cache folder
(``meshes/cache/reduced``, ignored by git like the meshes). The key combines a
hash of the mesh's arrays (points, elements, facet sets) with the material, the
reduction options and the format version. The entry's files (NPZ and basis)
carry a content checksum (``<key>.npz.sha256``) checked before loading
(``workbench.storage.load_entry``): a corrupt or overwritten file is rebuilt.
"""

from __future__ import annotations

import hashlib
import logging
import os
import time
from pathlib import Path

import numpy as np

from workbench.config.core import config_hash
from workbench.errors import CacheError
from workbench.reduction.limits import check_reduction_size
from workbench.reduction.reduced import (
    REDUCED_FORMAT_VERSION,
    ReducedCage,
    basis_path,
    reduce_cage,
)
from workbench.storage import (
    clean_stale_temp_files,
    code_fingerprint,
    load_entry,
    reduced_cache_dir,
    write_checksums,
)

log = logging.getLogger(__name__)


def mesh_identity(mesh) -> str:
    """SHA-256 of the mesh's points, elements and facet sets (a rebuilt mesh never reuses a stale model)."""
    d = hashlib.sha256(np.ascontiguousarray(mesh.points).tobytes())
    d.update(np.ascontiguousarray(mesh.tets).tobytes())
    for k in sorted(mesh.facet_sets):
        d.update(k.encode())
        d.update(np.ascontiguousarray(mesh.facet_sets[k]).tobytes())
    return d.hexdigest()[:16]


def reduced_key(mesh, material, options) -> str:
    """Mesh identity + options, material, format version and the reduction/FE source fingerprint
    (an edit of the reduction code never reuses a model it built before)."""
    code = code_fingerprint("reduction", "fe")
    return f"{mesh_identity(mesh)}-{config_hash(options, material, REDUCED_FORMAT_VERSION, code)}"


def reduce_cached(
    mesh, fe, options, cache_dir: str | os.PathLike | None = None
) -> tuple[ReducedCage, bool]:
    """``(reduced, cache_hit)``: load the reduced model of (mesh, material, options) or build and save it.

    ``fe`` is an ``FEModel`` of ``mesh`` or just its ``Material`` (the FE model
    is then assembled only on a cache miss).
    """
    options.validate()
    folder = Path(cache_dir) if cache_dir is not None else reduced_cache_dir()
    from workbench.config.model import Material

    bare = isinstance(fe, Material)  # a Material alone: the FE model is built on a miss
    material = fe if bare else fe.material
    key = reduced_key(mesh, material, options)
    path = folder / f"{key}.npz"
    t0 = time.perf_counter()
    red = load_entry(path, ReducedCage.load, "reduction", key=key, key_field="key", logger=log)
    if red is not None:
        log.info("reduction cache hit: %s (%.3f s)", path, time.perf_counter() - t0)
        red.meta["file"] = str(path)
        return red, True
    check_reduction_size(mesh, material, options)  # before the eigen-solver allocates
    clean_stale_temp_files(folder)
    if bare:
        from workbench.fe import FEModel

        fe = FEModel(mesh, material)
    red = reduce_cage(mesh, fe, options)
    red.meta.update(key=key, file=str(path))
    red.save(path)
    files = [path] + ([basis_path(path)] if red.basis is not None else [])
    write_checksums(path, files)
    # hand on the stored form, as a hit would (the stage's result is a function of its key)
    try:
        stored = ReducedCage.load(path)
    except CacheError as err:
        log.warning("reduction cache: %s; using the built model", err)
        return red, False
    stored.meta["file"] = str(path)
    return stored, False


def reduced_cage_for_config(cfg, cache_dir=None, progress: bool = False):
    """(mesh, reduced cage) of ``cfg``: mesh -> FE -> Craig-Bampton, each from its stage's
    cache (``mesh.build_cage_mesh``, ``reduce_cached``): the one way from a config to a
    reduced cage outside a study (``workbench simulate``, ``converge``, verify cases)."""
    from workbench.fe import FEModel
    from workbench.mesh import build_cage_mesh

    mesh, _ = build_cage_mesh(cfg, cache_dir=cache_dir, progress=progress)
    reduced, _ = reduce_cached(mesh, FEModel(mesh, cfg.cage_material), cfg.reduction)
    return mesh, reduced
