"""The reduced cage for Exudyn's ``ObjectFFRFreducedOrder`` (``workbench reduce ... --export DIR``).

Exudyn (Gerstmayr, https://github.com/jgerstmayr/EXUDYN) builds a modally
reduced floating-frame body from what its ``exudyn.FEM.FEMinterface`` holds:
the nodal reference positions, the full mass and stiffness matrices (DOF
``3 * node + component``, the workbench's order too), the mode basis at the
nodes (``modeBasis['matrix']``, 3n x m) and, for drawing, the elements and the
surface triangles; ``ObjectFFRFreducedOrderInterface(fem)`` then computes the
reduced matrices Psi^T M Psi, Psi^T K Psi and the inertia terms, and
``AddObjectFFRFreducedOrder(mbs, ...)`` adds the body (a rigid-body node for
the frame, a ``NodeGenericODE2`` for the modal coordinates). Exudyn docs:
``docs/RST/ModelOrderReductionAndComponentModeSynthesis.rst`` and
``docs/RST/items/ObjectFFRFreducedOrder.rst``.

The export (a folder) holds no pickles, so it is read with
``numpy.load(..., allow_pickle=False)`` (Exudyn's own ``FEMinterface.SaveToFile``
writes Python objects); ``load_fem_interface`` turns it into a
``FEMinterface``:

``cage_fem.npz``
    ``nodes_m``            (n, 3) node reference positions, m (the cage frame: axis z)
    ``tets``               (e, 4) linear tetrahedra (node indices, 0-based)
    ``surface_triangles``  (k, 3) boundary triangles, outward
    ``mass_{data,indices,indptr,shape}``       full FE mass matrix M, CSR, kg
    ``stiffness_{data,indices,indptr,shape}``  full FE stiffness matrix K, CSR, N/m
    ``mode_basis``         (3n, m) the free-free elastic modes of the Craig-Bampton model at the
                           nodes, mass-orthonormal (Psi^T M Psi = 1, Psi^T K Psi = diag(omega^2),
                           mean axes: M-orthogonal to the six rigid motions)
    ``eigenvalues``        (m,) omega^2, rad^2/s^2; ``frequencies_hz`` (m,)
    ``modal_mass``         (m, m) = 1, ``modal_stiffness`` (m, m) = diag(omega^2): the workbench's
                           reduced matrices (Exudyn recomputes them from M, K and Psi)
    ``interface_positions_m`` (r, 3) the reference points of the interface patches
    ``interface_<p>_nodes``, ``interface_<p>_weights``  patch p's nodes and RBE3 weights (sum 1):
                           a force F on the patch is w_i F on node i, the patch moves with
                           sum_i w_i u_i; an Exudyn ``MarkerSuperElementPosition`` with these
                           ``meshNodeNumbers`` / ``weightingFactors`` is that patch
``manifest.json``
    format, units, counts, the interface names in order (``interfaces[p]`` is patch p), the
    material, the mass properties, and the reduction key.

Loading in Exudyn (what ``interop.exudyn`` in ``workbench verify`` does)::

    import exudyn as exu, exudyn.itemInterface as eii
    from exudyn.FEM import ObjectFFRFreducedOrderInterface
    from workbench.interop.exudyn import load_fem_interface, load_export
    fem = load_fem_interface("DIR")
    cms = ObjectFFRFreducedOrderInterface(fem)
    SC = exu.SystemContainer(); mbs = SC.AddSystem()
    body = cms.AddObjectFFRFreducedOrder(mbs)
    export = load_export("DIR")
    nodes, w = export.interface("pocket_0_wall_minus")
    m = mbs.AddMarker(eii.MarkerSuperElementPosition(
        bodyNumber=body["oFFRFreducedOrder"], meshNodeNumbers=nodes, weightingFactors=w))
"""

from __future__ import annotations

import json
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import scipy.sparse as sp

from workbench.errors import CacheError, ConfigError

EXPORT_FORMAT = "workbench-exudyn-ffrf/1"
FEM_FILE = "cage_fem.npz"
MANIFEST_FILE = "manifest.json"


def boundary_triangles(tets: np.ndarray) -> np.ndarray:
    """(k, 3) faces that belong to one tetrahedron only, ordered outward for positive tets."""
    tets = np.asarray(tets, dtype=np.int64)
    # faces of a positively oriented tet (0, 1, 2, 3) with outward normals
    local = np.array([[1, 2, 3], [0, 3, 2], [0, 1, 3], [0, 2, 1]])
    faces = tets[:, local].reshape(-1, 3)
    key = np.sort(faces, axis=1)
    _, inv, counts = np.unique(key, axis=0, return_inverse=True, return_counts=True)
    return faces[counts[inv.ravel()] == 1]


def _csr_arrays(prefix: str, A) -> dict[str, np.ndarray]:
    A = sp.csr_matrix(A)
    A.sort_indices()
    return {
        f"{prefix}_data": A.data.astype(float),
        f"{prefix}_indices": A.indices.astype(np.int64),
        f"{prefix}_indptr": A.indptr.astype(np.int64),
        f"{prefix}_shape": np.asarray(A.shape, dtype=np.int64),
    }


def export_reduced_cage(reduced, mesh, fe, options, out_dir: str | Path) -> dict[str, str]:
    """Write the Exudyn export of ``reduced`` (built from ``mesh``, ``fe`` and ``options``) into ``out_dir``.

    ``fe`` supplies the full ``M`` and ``K`` (an ``FEModel`` of ``mesh``);
    ``options`` the ``ReductionOptions`` whose interface patches made the
    model (their nodes and weights are found again from the mesh by
    ``reduced.interface_patches``: interop imports no stage after ``fe``). Returns
    {"fem": path, "manifest": path}. Files are written atomically, the
    manifest last.
    """
    from workbench.storage import atomic_write_stream, atomic_write_text

    if reduced.basis is None:
        raise CacheError(
            "the reduced model carries no mode basis (saved without it): rebuild it to export"
        )
    n = mesh.n_nodes
    if reduced.points.shape != mesh.points.shape or not np.array_equal(reduced.tets, mesh.tets):
        raise ConfigError("mesh", f"{n} nodes", "the mesh the reduced model was built from")
    basis = np.asarray(reduced.basis, dtype=float)
    if basis.shape != (3 * n, reduced.n_modes):
        raise CacheError(f"mode basis of shape {basis.shape} does not fit {n} nodes")
    patches = reduced.interface_patches(mesh, options)
    names = [p.name for p in patches]
    if names != list(reduced.interface_names):
        raise ConfigError(
            "options", "interfaces", f"the reduced model's patches {reduced.interface_names[:3]}..."
        )
    arrays: dict[str, np.ndarray] = {
        "nodes_m": np.asarray(mesh.points, dtype=float),
        "tets": np.asarray(mesh.tets, dtype=np.int64),
        "surface_triangles": boundary_triangles(mesh.tets),
        "mode_basis": basis,
        "eigenvalues": np.asarray(reduced.modal_stiffness, dtype=float),
        "frequencies_hz": np.asarray(reduced.frequencies_hz, dtype=float),
        "modal_mass": np.asarray(reduced.modal_mass, dtype=float),
        "modal_stiffness": np.diag(np.asarray(reduced.modal_stiffness, dtype=float)),
        "interface_positions_m": np.array([p.position for p in patches]),
    }
    arrays.update(_csr_arrays("mass", fe.M))
    arrays.update(_csr_arrays("stiffness", fe.K))
    for i, p in enumerate(patches):
        arrays[f"interface_{i}_nodes"] = np.asarray(p.nodes, dtype=np.int64)
        arrays[f"interface_{i}_weights"] = np.asarray(p.weights, float) / float(p.weights.sum())
    material = getattr(fe, "material", None)
    manifest = {
        "format": EXPORT_FORMAT,
        "units": {"length": "m", "mass": "kg", "stiffness": "N/m", "eigenvalues": "rad^2/s^2"},
        "dof_order": "3 * node + component (x, y, z), as Exudyn's FEMinterface",
        "n_nodes": int(n),
        "n_elements": int(mesh.n_elements),
        "n_modes": int(reduced.n_modes),
        "mode_type": "free-free elastic modes of the Craig-Bampton model, mass-orthonormal, mean axes",
        "interfaces": names,
        "interface_kind": options.interface,
        "mass_kg": float(reduced.mass),
        "center_of_mass_m": np.asarray(reduced.center_of_mass, float).tolist(),
        "inertia_kg_m2": np.asarray(reduced.inertia, float).tolist(),
        "youngs_modulus_pa": float(reduced.youngs_modulus),
        "poisson_ratio": float(reduced.poisson_ratio),
        "density_kg_m3": float(getattr(material, "rho", float("nan"))),
        "reduction_key": reduced.meta.get("key", ""),
        "workbench_version": reduced.meta.get("version", ""),
        "load_with": "workbench.interop.exudyn.load_fem_interface(DIR)",
    }
    out_dir = Path(out_dir)
    if out_dir.exists() and not out_dir.is_dir():
        raise ConfigError("--export", str(out_dir), "a folder (this is a file)")
    # streamed: the basis of a fine mesh is GBs
    atomic_write_stream(out_dir / FEM_FILE, lambda fh: np.savez(fh, **arrays))
    atomic_write_text(out_dir / MANIFEST_FILE, json.dumps(manifest, indent=2) + "\n")
    return {"fem": str(out_dir / FEM_FILE), "manifest": str(out_dir / MANIFEST_FILE)}


@dataclass
class ExudynExport:
    """An export folder read back (plain arrays; no Exudyn needed)."""

    manifest: dict
    arrays: dict[str, np.ndarray]

    def matrix(self, prefix: str) -> sp.csr_matrix:
        a = self.arrays
        return sp.csr_matrix(
            (a[f"{prefix}_data"], a[f"{prefix}_indices"], a[f"{prefix}_indptr"]),
            shape=tuple(a[f"{prefix}_shape"]),
        )

    def interface(self, name: str) -> tuple[np.ndarray, np.ndarray]:
        """(node numbers, weights summing to 1) of the interface patch ``name``."""
        names = self.manifest["interfaces"]
        if name not in names:
            raise ConfigError("interface", name, f"one of {names}")
        i = names.index(name)
        return self.arrays[f"interface_{i}_nodes"], self.arrays[f"interface_{i}_weights"]


def load_export(out_dir: str | Path) -> ExudynExport:
    """Read an export written by ``export_reduced_cage`` (``CacheError`` if missing or of another format)."""
    out_dir = Path(out_dir)
    try:
        manifest = json.loads((out_dir / MANIFEST_FILE).read_text(encoding="utf-8"))
        with np.load(out_dir / FEM_FILE, allow_pickle=False) as z:
            arrays = {k: z[k] for k in z.files}
    except (OSError, ValueError) as err:
        raise CacheError(f"{out_dir}: not a readable Exudyn export ({err})") from err
    if manifest.get("format") != EXPORT_FORMAT:
        raise CacheError(f"{out_dir}: export format {manifest.get('format')!r} != {EXPORT_FORMAT}")
    return ExudynExport(manifest, arrays)


def exudyn_available() -> tuple[bool, str]:
    """(True, version) if Exudyn imports, else (False, the reason and how to install it)."""
    try:
        import exudyn
    except ImportError as err:
        return False, (
            f"exudyn is not installed ({err}); install the optional extra:"
            " pip install 'cage-crack-workbench[interop]' (or pip install exudyn)"
        )
    return True, str(getattr(exudyn, "__version__", "?"))


def load_fem_interface(out_dir: str | Path):
    """An ``exudyn.FEM.FEMinterface`` holding the export (nodes, elements, M, K, surface, modes, node sets)."""
    ok, why = exudyn_available()
    if not ok:
        raise ImportError(why)
    from exudyn.FEM import FEMinterface

    ex = load_export(out_dir)
    a = ex.arrays
    fem = FEMinterface()
    fem.metaData = {"source": "cage-crack workbench", "format": EXPORT_FORMAT}
    fem.nodes = {"Position": a["nodes_m"]}
    fem.elements = [{"Name": "cage", "Tet4": a["tets"]}]
    fem.surface = [{"Name": "cage surface", "Trigs": a["surface_triangles"]}]
    fem.massMatrix = ex.matrix("mass")
    fem.stiffnessMatrix = ex.matrix("stiffness")
    fem.modeBasis = {"matrix": a["mode_basis"], "type": "NormalModes"}
    fem.eigenValues = a["eigenvalues"]
    fem.nodeSets = [
        {
            "Name": name,
            "NodeNumbers": a[f"interface_{i}_nodes"],
            "NodeWeights": a[f"interface_{i}_weights"],
        }
        for i, name in enumerate(ex.manifest["interfaces"])
    ]
    return fem


def check_export_dir(out_dir: str | Path) -> Path:
    """Refuse, before any computation, an export folder that cannot be one (a file, or under a file)."""
    out_dir = Path(out_dir)
    for p in (out_dir, *out_dir.parents):
        if p.exists():
            if not p.is_dir():
                raise ConfigError("--export", str(out_dir), f"a folder ({p} is a file)")
            if not os.access(p, os.W_OK | os.X_OK):
                raise ConfigError("--export", str(out_dir), f"a writable folder ({p} is not)")
            break
    return out_dir


def export_for_cli(reduced, mesh, material, options, out_dir: str | Path) -> dict[str, str]:
    """``workbench reduce --export DIR``: assemble the FE model of ``mesh`` and write the export."""
    from workbench.fe import FEModel

    return export_reduced_cage(reduced, mesh, FEModel(mesh, material), options, out_dir)
