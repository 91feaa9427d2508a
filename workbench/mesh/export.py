"""The cage mesh written for viewing (``workbench mesh --export``)."""

from __future__ import annotations

import json
import os
from pathlib import Path

import numpy as np

from workbench.storage import atomic_write_text

EXPORT_SUFFIXES = (".vtu", ".vtk", ".xdmf")


def export_mesh(mesh, path) -> Path:
    """Write the mesh for viewing (meshio, format from the extension: .vtu, .vtk, .xdmf, ...).

    Blocks: the tetrahedra (group 0) and one triangle block per facet set
    (group k, in sorted name order); cell data ``group`` holds the number, and
    the file's field data ``group_names`` is not portable, so the names are
    listed in the same order in ``<file>.groups.json``. Points in mm.
    """
    import meshio

    path = Path(path)
    names = sorted(mesh.facet_sets)
    cells = [("tetra", mesh.tets)] + [("triangle", mesh.facet_sets[n]) for n in names]
    group = [np.zeros(len(mesh.tets), dtype=np.int32)]
    group += [np.full(len(mesh.facet_sets[n]), k + 1, dtype=np.int32) for k, n in enumerate(names)]
    m = meshio.Mesh(mesh.points * 1e3, cells, cell_data={"group": group})
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.stem}.tmp{path.suffix}")
    try:
        meshio.write(tmp, m)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    atomic_write_text(path.with_name(path.name + ".groups.json"), json.dumps(["cage", *names]))
    return path
