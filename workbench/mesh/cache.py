"""Mesh cache: one NPZ file per distinct mesh, keyed by a hash of what defines it.

key = ``config_hash(cage geometry, cracks, mesh options, MESHER_VERSION)``;
file ``<cache_dir>/<key>.npz`` written atomically by ``Mesh.save``. The cache
directory is the ``cache_dir`` argument, else ``workbench.storage.mesh_cache_dir()``
(``$WORKBENCH_CACHE/meshes``, or ``meshes/cache`` under the current directory).
Every entry carries a content checksum (``<key>.npz.sha256``) checked before it is
loaded (``workbench.storage.load_entry``): a corrupt, truncated or overwritten file,
or one without a checksum, is logged and rebuilt.
"""

from __future__ import annotations

import logging
import os
import time
from dataclasses import replace
from pathlib import Path

from workbench import __version__
from workbench.config.core import asdict_clean, config_hash
from workbench.config.model import WorkbenchConfig
from workbench.errors import CacheError
from workbench.mesh.cage import (
    MESHER_VERSION,
    analytic_cage_volume_mm3,
    front_zone_radius,
    mesh_cage,
)
from workbench.mesh.limits import check_mesh_size
from workbench.mesh.model import Mesh
from workbench.storage import clean_stale_temp_files, load_entry, mesh_cache_dir, write_checksums

log = logging.getLogger(__name__)


def mesh_key(cfg: WorkbenchConfig) -> str:
    """Hash of everything that defines the mesh, the gmsh thread count included when it is > 1.

    One thread (the default) gives the same mesh bit for bit on every build;
    HXT with more threads does not (a warm cache and a rebuild would differ),
    so a multi-thread mesh is another entry. Keys of one-thread meshes are the
    keys of before the thread count mattered.
    """
    opts = replace(cfg.mesh, threads=1)
    parts = [cfg.cage, list(cfg.cracks), opts, MESHER_VERSION]
    if cfg.mesh.threads > 1:
        parts.append({"gmsh_threads": cfg.mesh.threads})
    # Sharp fronts are meshed with a constant-size zone whose radius is derived
    # when ``front_zone_radius_mm`` is None (not hashed then); hash the radius
    # actually used so meshes built before the zone existed are not reused.
    # Slot-only meshes keep their keys.
    zones = [front_zone_radius(cfg.mesh, c.depth_mm) for c in cfg.cracks if c.sharp]
    if zones:
        parts.append({"sharp_front_zone_mm": zones})
    return config_hash(*parts)


def cache_file(cfg: WorkbenchConfig, cache_dir: str | os.PathLike | None = None) -> Path:
    """Where the mesh of ``cfg`` is (or would be) cached."""
    folder = Path(cache_dir) if cache_dir is not None else mesh_cache_dir()
    return folder / f"{mesh_key(cfg)}.npz"


VOLUME_TOLERANCE = 0.01  # relative volume loss above which a mesh is reported as too coarse


def check_mesh_volume(mesh: Mesh, cfg: WorkbenchConfig) -> float:
    """Relative volume error of the mesh against the exact cage volume; a warning above 1 %.

    Exact volume: ``analytic_cage_volume_mm3`` minus each slot's depth x width x
    radial wall thickness. Stored in ``mesh.meta["volume_error"]``.
    """
    c = cfg.cage
    exact = analytic_cage_volume_mm3(c)
    exact -= sum(k.depth_mm * k.width_mm * c.radial_thickness_mm for k in cfg.cracks)
    got = mesh.volume() * 1e9
    err = (got - exact) / exact
    mesh.meta["volume_error"] = err
    if abs(err) > VOLUME_TOLERANCE:
        log.warning(
            "mesh volume %.2f mm^3 is %.1f %% %s the cage's %.2f mm^3: element size %g mm is too"
            " coarse for its features (radial wall %.2f mm, side beam %.2f mm); results on this"
            " mesh carry that error",
            got,
            abs(err) * 100,
            "below" if err < 0 else "above",
            exact,
            cfg.mesh.size_mm,
            c.radial_thickness_mm,
            c.side_beam_thickness_mm,
        )
    return err


CRACK_PATH_VERSION = "path-1"  # bump when the grown-path surface (mesh.crack_path) changes


def crack_paths_key(crack_paths) -> dict | None:
    """The JSON-able part of a mesh key for grown crack paths (fronts rounded to 1 nm), or None."""
    if not crack_paths:
        return None
    import numpy as np

    return {
        "crack_paths": {
            str(i): [np.round(np.asarray(f, dtype=float), 9).tolist() for f in fronts]
            for i, fronts in sorted(dict(crack_paths).items())
        },
        "version": CRACK_PATH_VERSION,
    }


def build_cage_mesh(
    cfg: WorkbenchConfig,
    cache_dir: str | os.PathLike | None = None,
    progress: bool = False,
    crack_paths=None,
) -> tuple[Mesh, bool]:
    """The mesh of ``cfg``'s cage and cracks, from the cache or freshly built.

    Returns ``(mesh, cache_hit)``. ``mesh.meta`` holds the key (``"hash"``),
    the cache file (``"mesh_file"``) and the build timings. ``cfg`` is validated first.
    ``crack_paths`` ({crack index: fronts (m)}, ``mesh_cage``) makes a grown, non-planar
    crack; its fronts join the key.
    """
    cfg.validate()
    key = mesh_key(cfg)
    extra = crack_paths_key(crack_paths)
    if extra is not None:
        key = config_hash(key, extra)
    folder = Path(cache_dir) if cache_dir is not None else mesh_cache_dir()
    path = folder / f"{key}.npz"
    t0 = time.perf_counter()
    mesh = load_entry(path, Mesh.load, "mesh", key=key, key_field="hash", logger=log)
    if mesh is not None:
        msg = f"mesh cache hit: {path} ({mesh.n_nodes} nodes, {time.perf_counter() - t0:.2f} s)"
        log.info(msg)
        if progress:
            print(f"[mesh] {msg}", flush=True)
        mesh.meta["mesh_file"] = str(path)
        check_mesh_volume(mesh, cfg)
        return mesh, True
    check_mesh_size(cfg)  # before gmsh allocates: refuse what the machine cannot hold
    clean_stale_temp_files(path.parent)
    # crack_paths only when given: a mesher without grown paths keeps its two-argument form
    extra = {} if crack_paths is None else {"crack_paths": crack_paths}
    mesh = mesh_cage(cfg, progress=progress, **extra)
    check_mesh_volume(mesh, cfg)
    mesh.meta.update(
        {
            "hash": key,
            "mesh_file": str(path),
            "workbench_version": __version__,
            "config": asdict_clean(
                {"cage": cfg.cage, "cracks": list(cfg.cracks), "mesh": cfg.mesh}
            ),
        }
    )
    mesh.save(path)
    write_checksums(path, [path])
    log.info(
        "mesh built and cached: %s (%d nodes, %d tets, %.2f s)",
        path,
        mesh.n_nodes,
        mesh.n_elements,
        time.perf_counter() - t0,
    )
    return canonical_mesh(mesh, path), False


def canonical_mesh(mesh: Mesh, path: Path) -> Mesh:
    """The mesh as a cache hit hands it on: read back from its file (the canonical form).

    A stage's result must be a function of its key alone: downstream stages get
    the object a later cache hit would give them (the arrays, dtypes, layout and
    metadata of the stored file), never the in-memory object of the build. If
    the file cannot be read back (a disk that filled up after the write, a
    concurrent prune), the built mesh is round-tripped through the same
    serialisation in memory.
    """
    try:
        stored = Mesh.load(path)
    except CacheError as err:
        log.warning("mesh cache: %s; using the built mesh through its serialised form", err)
        import tempfile

        with tempfile.TemporaryDirectory() as tmp:
            stored = Mesh.load(mesh.save(Path(tmp) / "mesh.npz"))
    stored.meta["mesh_file"] = str(path)
    return stored
