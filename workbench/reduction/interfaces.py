"""Interface patches of the cage and their reference-node constraints (RBE2 / RBE3).

The bearing model acts on the cage at
    * one contact patch on each pocket wall (``pocket_{j}_wall_minus/plus``):
      the wall nodes within a band centred on the wall's mid-height (the pitch
      circle, where the roller's equator touches) and mid-length, of
      ``patch_radial_fraction`` x height and ``patch_axial_fraction`` x length;
    * ``n_guide_patches`` angular sectors of the guide surface (``guide``),
      sector k centred at 2*pi*k/n from the x axis (nodes assigned by angle);
      with ``guide_patch_region = "side_beams"`` only the bore of the two side
      beams (axially outside the pockets), where the land film acts.
Nodes of any ``crack_*`` set are never part of a patch. Patches are disjoint.

Each patch is condensed to a reference node at its area-weighted centroid
x_r = sum(w_i x_i) / sum(w_i), with w_i the node's tributary area (a third of
the area of each patch facet it belongs to). Two multipoint constraints, both
written as rows of one sparse matrix G acting on z = [u (3n); r (reference
DOFs)], G z = 0:

RBE3 (weighted average; MSC Nastran QRG "RBE3"; the reference node is
dependent and distributes its force F as w_i F / W without adding stiffness):
    u_r     = sum_i w_i u_i / W
    theta_r = J^-1 sum_i w_i d_i x u_i,   J = sum_i w_i (|d_i|^2 I - d_i d_i^T)
                                           (only with dofs = "full")
RBE2 (rigid patch; MSC Nastran QRG "RBE2"):
    u_i = u_r + theta_r x d_i   for every patch node,  d_i = x_i - x_r
    (the reference node always carries theta_r; with dofs = "translations" the
    rotations are internal coordinates, condensed by the reduction; a rotation
    about the line of a collinear patch moves no node and is held at zero).
Both constraints reproduce every rigid-body motion exactly, so the reduced
body keeps exactly six rigid modes.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp

from workbench.errors import ConfigError, MeshError
from workbench.mesh import names

_WALL = re.compile(r"^pocket_(\d+)_wall_(minus|plus)$")
_END = re.compile(r"^pocket_\d+_end_(minus|plus)$")


@dataclass
class InterfacePatch:
    """One patch: its mesh nodes, their tributary-area weights (m^2) and its reference point (m)."""

    name: str
    nodes: np.ndarray
    weights: np.ndarray
    position: np.ndarray


def tributary_areas(points: np.ndarray, facets: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(nodes, a third of the summed area of their triangles, m^2): the weights of a uniform traction."""
    p = points[facets]
    area = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
    nodes = facets.ravel()
    w = np.repeat(area / 3.0, 3)
    uniq, inv = np.unique(nodes, return_inverse=True)
    acc = np.zeros(len(uniq))
    np.add.at(acc, inv, w)
    return uniq, acc


def _crack_nodes(mesh) -> np.ndarray:
    sets = [np.asarray(v) for k, v in mesh.node_sets.items() if k.startswith("crack_")]
    for name, f in mesh.facet_sets.items():
        if name.startswith("crack_"):
            sets.append(np.asarray(f).ravel())
    for cf in mesh.crack_fronts:
        sets.append(np.asarray(cf.nodes))
    return np.unique(np.concatenate(sets)) if sets else np.zeros(0, dtype=np.int64)


def _make_patch(name, points, nodes, weights) -> InterfacePatch:
    if len(nodes) == 0 or weights.sum() <= 0:
        raise MeshError(
            f"interface patch {name!r} is empty: no node of its group lies in the patch band"
        )
    pos = (weights[:, None] * points[nodes]).sum(axis=0) / weights.sum()
    return InterfacePatch(name, np.asarray(nodes, dtype=np.int64), np.asarray(weights, float), pos)


def pocket_wall_patch(
    mesh, set_name: str, axial_fraction: float, radial_fraction: float, exclude: np.ndarray
) -> InterfacePatch:
    """Contact patch of one pocket wall: its nodes in the central band (radial x axial)."""
    if set_name not in mesh.facet_sets:
        raise MeshError(f"mesh has no facet set {set_name!r}: cannot build its interface patch")
    facets = np.asarray(mesh.facet_sets[set_name]).reshape(-1, 3)
    if len(facets) == 0:
        raise MeshError(f"facet set {set_name!r} is empty: cannot build its interface patch")
    nodes, w = tributary_areas(mesh.points, facets)
    x = mesh.points[nodes]
    r = np.hypot(x[:, 0], x[:, 1])
    z = x[:, 2]
    r_mid, r_half = 0.5 * (r.max() + r.min()), 0.5 * (r.max() - r.min())
    z_mid, z_half = 0.5 * (z.max() + z.min()), 0.5 * (z.max() - z.min())
    tol = 1e-9
    keep = (np.abs(r - r_mid) <= radial_fraction * r_half + tol) & (
        np.abs(z - z_mid) <= axial_fraction * z_half + tol
    )
    keep &= ~np.isin(nodes, exclude)
    return _make_patch(set_name, mesh.points, nodes[keep], w[keep])


def side_beam_facets(mesh, facets: np.ndarray) -> np.ndarray:
    """The facets axially outside every pocket (|z| beyond the pocket end faces): the side beams.

    The pockets cut the bore into two side beams (lands) and the cross beams' bore faces;
    the land film acts on the side beams only. Without pocket ends (a plain ring) every
    facet is kept.
    """
    ends = {"minus": [], "plus": []}
    for name, f in mesh.facet_sets.items():
        m = _END.match(name)
        if m and np.size(f):
            ends[m.group(1)].append(np.asarray(f).ravel())
    minus, plus = ends["minus"], ends["plus"]
    if not minus or not plus:
        return facets
    z = mesh.points[:, 2]
    z_lo = max(float(z[m].max()) for m in minus)
    z_hi = min(float(z[p].min()) for p in plus)
    tol = 1e-6 * (z.max() - z.min())
    zf = z[facets]
    keep = np.all(zf <= z_lo + tol, axis=1) | np.all(zf >= z_hi - tol, axis=1)
    return facets[keep]


def guide_patches(
    mesh, n: int, exclude: np.ndarray, taken: np.ndarray, region: str = "bore"
) -> list[InterfacePatch]:
    """The guide surface split into n angular sectors centred at 2*pi*k/n (nodes assigned by angle).

    ``region``: ``"bore"`` (the whole guide surface) or ``"side_beams"`` (``side_beam_facets``).
    """
    if n == 0:
        return []
    if "guide" not in mesh.facet_sets:
        raise MeshError("mesh has no facet set 'guide': cannot build the guide interface patches")
    facets = np.asarray(mesh.facet_sets["guide"]).reshape(-1, 3)
    if region == "side_beams":
        facets = side_beam_facets(mesh, facets)
    elif region != "bore":
        raise ConfigError("reduction.guide_patch_region", region, "must be 'side_beams' or 'bore'")
    nodes, w = tributary_areas(mesh.points, facets)
    ok = ~np.isin(nodes, exclude) & ~np.isin(nodes, taken)
    nodes, w = nodes[ok], w[ok]
    x = mesh.points[nodes]
    ang = np.mod(np.arctan2(x[:, 1], x[:, 0]) + np.pi / n, 2 * np.pi)
    sector = np.minimum((ang / (2 * np.pi / n)).astype(int), n - 1)
    return [
        _make_patch(names.guide_patch(k), mesh.points, nodes[sector == k], w[sector == k])
        for k in range(n)
    ]


def find_interfaces(mesh, options) -> list[InterfacePatch]:
    """Every pocket-wall contact patch (sorted by pocket, minus before plus), then the guide patches."""
    exclude = _crack_nodes(mesh)
    walls = []
    for name in mesh.facet_sets:
        m = _WALL.match(name)
        if m:
            walls.append((int(m.group(1)), 0 if m.group(2) == "minus" else 1, name))
    patches = [
        pocket_wall_patch(
            mesh, name, options.patch_axial_fraction, options.patch_radial_fraction, exclude
        )
        for _, _, name in sorted(walls)
    ]
    taken = np.concatenate([p.nodes for p in patches]) if patches else np.zeros(0, np.int64)
    patches += guide_patches(
        mesh,
        options.n_guide_patches,
        exclude,
        taken,
        options.guide_patch_region,
    )
    if not patches:
        raise ConfigError(
            "reduction.n_guide_patches",
            options.n_guide_patches,
            "the mesh has no pocket walls, so at least one guide patch is needed",
        )
    return patches


def _skew(d: np.ndarray) -> np.ndarray:
    """(k, 3) -> (k, 3, 3) with skew(d) @ v = d x v."""
    s = np.zeros(d.shape[:-1] + (3, 3))
    s[..., 0, 1], s[..., 0, 2] = -d[..., 2], d[..., 1]
    s[..., 1, 0], s[..., 1, 2] = d[..., 2], -d[..., 0]
    s[..., 2, 0], s[..., 2, 1] = -d[..., 1], d[..., 0]
    return s


@dataclass
class Constraints:
    """G z = 0 with z = [u (n_dof); r (n_ref_dof)]; reference DOFs of patch p start at ``offsets[p]``.

    ``boundary``: indices (into r) of the reference DOFs that become Craig-Bampton
    interface coordinates, in patch order, translations (x, y, z) first then
    rotations. ``translation_index[p]``: the three boundary positions of patch
    p's translations; ``rotation_index[p]``: its rotations (or -1).
    """

    G: sp.csr_matrix
    n_dof: int
    n_ref_dof: int
    offsets: np.ndarray
    ref_dofs_per_patch: np.ndarray
    boundary: np.ndarray
    translation_index: np.ndarray
    rotation_index: np.ndarray


def build_constraints(
    points: np.ndarray, patches: list[InterfacePatch], kind: str, dofs: str
) -> Constraints:
    """Assemble the RBE2 or RBE3 constraint rows of all patches (see module docstring)."""
    if kind not in ("rbe2", "rbe3"):
        raise ConfigError("reduction.interface", kind, "must be 'rbe3' or 'rbe2'")
    if dofs not in ("translations", "full"):
        raise ConfigError("reduction.dofs", dofs, "must be 'translations' or 'full'")
    n_dof = 3 * len(points)
    per = 6 if (kind == "rbe2" or dofs == "full") else 3
    offsets = np.arange(len(patches)) * per
    n_ref = per * len(patches)
    rows, cols, vals = [], [], []
    row = 0
    for p, patch in enumerate(patches):
        o = n_dof + offsets[p]
        d = points[patch.nodes] - patch.position
        if kind == "rbe3":
            w = patch.weights / patch.weights.sum()
            for a in range(3):
                rows += [np.full(len(w), row), [row]]
                cols += [3 * patch.nodes + a, [o + a]]
                vals += [w, [-1.0]]
                row += 1
            if dofs == "full":
                J = np.einsum("i,ij,ik->jk", w, d, d)
                J = np.trace(J) * np.eye(3) - J
                if np.linalg.cond(J) > 1e12:
                    raise MeshError(
                        f"RBE3 patch {patch.name!r} is collinear: its rotation is undefined"
                    )
                # theta_a = sum_i (J^-1 w_i skew(d_i))[a, b] u_ib
                coef = np.einsum("ab,i,ibc->iac", np.linalg.inv(J), w, _skew(d))  # (k, a, c)
                for a in range(3):
                    rows += [np.full(3 * len(w), row), [row]]
                    cols += [(3 * patch.nodes[:, None] + np.arange(3)).ravel(), [o + 3 + a]]
                    vals += [coef[:, a, :].ravel(), [-1.0]]
                    row += 1
        else:
            sk = _skew(d)  # u_i - u_r + d_i x theta = 0
            k = len(patch.nodes)
            # a rotation about an axis along which a (collinear) patch lies moves no node: it
            # has no stiffness, so it is held at zero (as Nastran's AUTOSPC would do)
            J = np.einsum("ij,ik->jk", d, d)
            J = np.trace(J) * np.eye(3) - J
            ev, evec = np.linalg.eigh(J)
            null = evec[:, ev <= 1e-8 * max(ev.max(), 1e-300)]
            if null.shape[1] and dofs == "full":
                raise MeshError(
                    f"RBE2 patch {patch.name!r} is collinear: its rotation is undefined;"
                    " use dofs = 'translations' or a wider patch"
                )
            for n_axis in null.T:
                rows.append(np.full(3, row))
                cols.append(o + 3 + np.arange(3))
                vals.append(n_axis)
                row += 1
            for a in range(3):
                r_idx = row + 3 * np.arange(k) + a
                rows += [r_idx, r_idx]
                cols += [3 * patch.nodes + a, np.full(k, o + a)]
                vals += [np.ones(k), -np.ones(k)]
                for b in range(3):
                    c = sk[:, a, b]
                    nz = c != 0
                    rows.append(r_idx[nz])
                    cols.append(np.full(int(nz.sum()), o + 3 + b))
                    vals.append(c[nz])
            row += 3 * k
    G = sp.csr_matrix(
        (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
        shape=(row, n_dof + n_ref),
    )
    t_index = np.zeros((len(patches), 3), dtype=np.int64)
    r_index = -np.ones((len(patches), 3), dtype=np.int64)
    boundary = []
    for p in range(len(patches)):
        t_index[p] = len(boundary) + np.arange(3)
        boundary += list(offsets[p] + np.arange(3))
    if dofs == "full":
        for p in range(len(patches)):
            r_index[p] = len(boundary) + np.arange(3)
            boundary += list(offsets[p] + 3 + np.arange(3))
    return Constraints(
        G,
        n_dof,
        n_ref,
        offsets,
        np.full(len(patches), per),
        np.asarray(boundary, np.int64),
        t_index,
        r_index,
    )
