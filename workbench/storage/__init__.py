"""The storage layer: every file the workbench writes or trusts goes through here.

Parts (one job each; import from ``workbench.storage``):

``atomic``     atomic writes (temp file beside the target, fsync, rename): ``atomic_write_bytes``,
               ``atomic_write_text``, ``atomic_write_stream``, ``save_atomically``, ``copy_file``
``checksums``  content checksums of cache entries and case files (``<entry>.sha256``), the
               code fingerprint that keys the caches, stale temp files of killed writers
``roots``      where the caches are (``WORKBENCH_CACHE`` moves them all)
``files``      the one rule for a damaged cache entry (``load_entry``: a miss, logged, never a
               hit) and NPZ/JSON read without pickle
``paths``      output paths and names checked before the work, ``save_or_rescue``
``caches``     what the caches hold and pruning them safely (``workbench cache info|prune``)

It imports nothing of the stages (only ``workbench.errors``): every stage may use it.
"""

from workbench.storage.atomic import (
    atomic_write_bytes,
    atomic_write_stream,
    atomic_write_text,
    chmod_as_umask,
    copy_file,
    current_umask,
    save_atomically,
)
from workbench.storage.caches import cache_folders, cache_info, prune_caches
from workbench.storage.checksums import (
    broken_case_files,
    checksum_path,
    clean_stale_temp_files,
    code_fingerprint,
    file_checksums,
    file_sha256,
    source_digest,
    verify_checksums,
    write_checksums,
)
from workbench.storage.files import (
    DAMAGED_ENTRY_ERRORS,
    load_entry,
    load_json,
    load_npz,
    save_json,
    save_npz,
)
from workbench.storage.paths import (
    check_output_dir,
    check_output_file,
    os_error_line,
    probe_writable,
    require_inside,
    require_plain_name,
    save_or_rescue,
)
from workbench.storage.roots import (
    CACHE_ENV,
    cache_base,
    mesh_cache_dir,
    reduced_cache_dir,
    rescue_dir,
    study_cache_root,
)

__all__ = [
    "CACHE_ENV",
    "DAMAGED_ENTRY_ERRORS",
    "atomic_write_bytes",
    "atomic_write_stream",
    "atomic_write_text",
    "broken_case_files",
    "cache_base",
    "cache_folders",
    "cache_info",
    "check_output_dir",
    "check_output_file",
    "checksum_path",
    "chmod_as_umask",
    "clean_stale_temp_files",
    "code_fingerprint",
    "copy_file",
    "current_umask",
    "file_checksums",
    "file_sha256",
    "load_entry",
    "load_json",
    "load_npz",
    "mesh_cache_dir",
    "os_error_line",
    "probe_writable",
    "prune_caches",
    "reduced_cache_dir",
    "require_inside",
    "require_plain_name",
    "rescue_dir",
    "save_atomically",
    "save_json",
    "save_npz",
    "save_or_rescue",
    "source_digest",
    "study_cache_root",
    "verify_checksums",
    "write_checksums",
]
