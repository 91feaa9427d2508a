"""Nodal-averaged crack-root stress beside the element maximum (issue 12, item 5).

A P1 tetrahedron has one constant stress; the crack loading of the workbench is the largest
stress measure over the crack-root elements (``post.loading``), the "unaveraged" element
value. The contour plots of commercial post-processors (ANSYS Mechanical's default "averaged"
nodal results; the paper's nephograms come from such a tool) show instead, at each node, the
average of the stress components of the elements that share it, and the equivalent stress of
that averaged tensor (ANSYS Mechanical APDL, PLNSOL with AVPRIN,0: components are averaged,
then the equivalent is derived). At a notch root this averaging lowers the peak. Here:

    sigma_n = sum_{e in patch(n)} w_e sigma_e / sum_{e in patch(n)} w_e,
    w_e = V_e ("volume": the volume-weighted patch average) or 1 ("count": the plain
    average of the element nodal values, what a post-processor does for P1 elements),

the measure of sigma_n at every crack-root node, and its maximum over those nodes. The
patch of a root node is every element containing it, i.e. every root element touching it
(``loading.root_element_ids``), so the average is complete at the root nodes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from workbench.errors import ConfigError, WorkbenchError
from workbench.fe.stress import nodal_average, stress_measure
from workbench.mesh import names
from workbench.post.loading import crack_plane_normal, root_element_ids

NODAL_WEIGHTINGS = ("volume", "count")


@dataclass(frozen=True)
class NodalRootStress:
    """The crack-root stress of one stress field, averaged at the nodes and per element (Pa)."""

    measure: str
    weighting: str
    nodal_max_pa: float  # max over the root nodes of the measure of the averaged tensor
    element_max_pa: float  # max over the root elements of the measure (the workbench's σ)
    node: int  # the root node of nodal_max_pa
    element: int  # the root element of element_max_pa

    @property
    def ratio(self) -> float:
        """nodal_max / element_max (<= 1 for von Mises and max principal, convex measures)."""
        return self.nodal_max_pa / self.element_max_pa if self.element_max_pa else float("nan")


def root_node_ids(mesh, crack_index: int = 0) -> np.ndarray:
    """The nodes of the crack root: the notch-root surface of a slot, else the front."""
    for name in (names.crack_root(crack_index), names.crack_front(crack_index)):
        if name in mesh.node_sets and len(mesh.node_sets[name]):
            return np.asarray(mesh.node_sets[name], dtype=np.int64)
    if len(mesh.crack_fronts) > crack_index:
        return np.asarray(mesh.crack_fronts[crack_index].nodes, dtype=np.int64)
    raise WorkbenchError(f"mesh has no crack root / front node set for crack {crack_index}")


def patch_average(
    element_values: np.ndarray,
    tets: np.ndarray,
    volumes: np.ndarray,
    n_nodes: int,
    elements: np.ndarray | None = None,
    weighting: str = "volume",
) -> np.ndarray:
    """Average at every node of the element values of its patch (NaN where no element).

    sigma_n = sum w_e sigma_e / sum w_e over the elements containing n (``elements``:
    only those), w_e = V_e (``weighting = "volume"``) or 1 (``"count"``).
    """
    if weighting not in NODAL_WEIGHTINGS:
        raise ConfigError("weighting", weighting, f"one of {list(NODAL_WEIGHTINGS)}")
    w = np.asarray(volumes, dtype=float)
    if weighting == "count":
        w = np.ones_like(w)
    return nodal_average(element_values, tets, w, n_nodes, elements)


def nodal_averaged_root_stress(
    mesh,
    element_stress: np.ndarray,
    measure: str = "von_mises",
    crack_index: int = 0,
    weighting: str = "volume",
) -> NodalRootStress:
    """The root stress of the element stress field (m, 6) Pa: nodal-averaged and element max."""
    s = np.asarray(element_stress, dtype=float)
    if s.shape != (mesh.n_elements, 6):
        raise ConfigError(
            "element_stress", s.shape, f"({mesh.n_elements}, 6) Voigt tensors of every element"
        )
    elems = root_element_ids(mesh, crack_index)
    nodes = root_node_ids(mesh, crack_index)
    normal = crack_plane_normal(mesh, crack_index) if len(mesh.crack_fronts) else None
    avg = patch_average(
        s, mesh.tets, mesh.element_volumes(), mesh.n_nodes, elements=elems, weighting=weighting
    )[nodes]
    at_nodes = stress_measure(avg, measure, normal)
    at_elements = stress_measure(s[elems], measure, normal)
    i, k = int(np.nanargmax(at_nodes)), int(np.nanargmax(at_elements))
    return NodalRootStress(
        measure=measure,
        weighting=weighting,
        nodal_max_pa=float(at_nodes[i]),
        element_max_pa=float(at_elements[k]),
        node=int(nodes[i]),
        element=int(elems[k]),
    )
