"""An independent check of K: the energy release rate from the change of compliance.

Under fixed loads the potential energy of a linear body is Pi = -W/2 with
W = f . u the work of the loads, so the energy release rate is

    G = -dPi/dA = (1/2) dW/dA = (P^2 / 2B) dC/da     (through crack, thickness B, A = B a)

(Irwin & Kies 1954; Anderson, Fracture Mechanics, 2017, sect. 2.4.1). It is
evaluated by a central difference between two meshes with crack sizes
a - da/2 and a + da/2 built by the same mesher under the same load, and
converted to an equivalent mode-I factor by Irwin's relation

    K_I = sqrt(E' G),  E' = E / (1 - nu^2) (plane strain) or E (plane stress).

The method integrates the whole field, so it does not share the near-tip
errors of displacement extrapolation; it cannot separate the modes (G sums
them: G = (K_I^2 + K_II^2)/E' + K_III^2 (1 + nu)/E).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from workbench.errors import ConfigError
from workbench.fracture.sif import effective_modulus
from workbench.mesh import names


def energy_release_rate(
    work_minus: float, work_plus: float, area_minus: float, area_plus: float
) -> float:
    """G = (1/2) (W+ - W-) / (A+ - A-) (J/m^2) at fixed loads, W = f . u (J), A crack areas (m^2)."""
    dA = area_plus - area_minus
    if not dA > 0:
        raise ConfigError("area_plus", area_plus, f"must exceed area_minus = {area_minus}")
    return 0.5 * (work_plus - work_minus) / dA


def k_from_g(G: float, E: float, nu: float, plane: str = "strain") -> float:
    """Equivalent mode-I factor K_I = sqrt(E' G) (Pa sqrt m) from G (J/m^2) (Irwin)."""
    return math.sqrt(max(G, 0.0) * effective_modulus(E, nu, plane))


@dataclass
class ComplianceCheck:
    """G and K from the compliance change, against the extrapolated K at the mean crack size."""

    G: float  # J/m^2
    K_compliance: float  # Pa sqrt m
    K_extrapolation: float  # Pa sqrt m (mean of the two meshes' mid-front K_I)
    K_ref: float
    da_m: float

    @property
    def difference(self) -> float:
        """(K_extrapolation - K_compliance) / K_compliance."""
        return (self.K_extrapolation - self.K_compliance) / self.K_compliance

    def as_dict(self) -> dict:
        return {
            "G_J_m2": self.G,
            "K_compliance": self.K_compliance / 1e6,
            "K_extrapolation": self.K_extrapolation / 1e6,
            "K_ref": self.K_ref / 1e6,
            "difference": self.difference,
            "da_mm": self.da_m * 1e3,
            "units": "MPa*sqrt(m)",
        }


def sent_compliance_check(
    a_over_w: float = 0.3,
    da_over_a: float = 0.1,
    stress_mpa: float = 100.0,
    tip_over_a: float = 1 / 40,
    sif_options: dict | None = None,
) -> ComplianceCheck:
    """Compliance G of the SENT specimen (plane strain) from crack sizes a -+ da/2, K vs extrapolation."""
    from workbench.fracture.specimen_solutions import (
        SPECIMEN_E,
        SPECIMEN_NU,
        solve_sent,
    )

    if not 0 < da_over_a < 0.5:
        raise ConfigError("da_over_a", da_over_a, "must lie in (0, 0.5)")
    W_mm = 20.0
    a_mm = a_over_w * W_mm
    da_mm = da_over_a * a_mm
    works, areas, ks, B = [], [], [], None
    for s in (-0.5, 0.5):
        aw = (a_mm + s * da_mm) / W_mm
        r = solve_sent(
            aw,
            stress_mpa,
            width_mm=W_mm,
            tip_over_a=tip_over_a * a_mm / (a_mm + s * da_mm),
            sif_options=sif_options,
        )
        B = r.params["thickness_mm"] * 1e-3
        works.append(float(r.extra["work_J"]))
        areas.append(B * (a_mm + s * da_mm) * 1e-3)
        ks.append(r.K[0])
    G = energy_release_rate(works[0], works[1], areas[0], areas[1])
    from workbench.fracture.specimen_solutions import tada_sent_factor

    sigma = stress_mpa * 1e6
    k_ref = tada_sent_factor(a_over_w) * sigma * math.sqrt(math.pi * a_mm * 1e-3)
    return ComplianceCheck(
        G, k_from_g(G, SPECIMEN_E, SPECIMEN_NU, "strain"), float(np.mean(ks)), k_ref, da_mm * 1e-3
    )


def g_from_k(K_I, K_II, K_III, E: float, nu: float, plane: str = "strain"):
    """G = (K_I^2 + K_II^2)/E' + K_III^2 (1 + nu)/E (J/m^2) (Irwin; Anderson 2017 eq. 2.63)."""
    return (np.asarray(K_I) ** 2 + np.asarray(K_II) ** 2) / effective_modulus(
        E, nu, plane
    ) + np.asarray(K_III) ** 2 * (1 + nu) / E


@dataclass
class ClosureCheck:
    """G by closing the crack over a band behind the front on the same mesh, vs extrapolated K.

    Two bands are closed (width da and 2 da, twin face nodes merged); the two
    energy release rates G_1 (released strip [a - da, a]) and G_2
    ([a - 2da, a - da]) are extrapolated linearly to the front:
    G(a) = G_1 + (G_1 - G_2) x_1 / (x_2 - x_1), x the strip mid-positions.
    """

    G: float  # J/m^2 at the front (front average)
    G_strips: tuple[float, float]
    areas: tuple[float, float]  # released areas (m^2) of the two bands
    G_extrapolation: (
        float  # J/m^2, front mean of G(K_I, K_II, K_III) from displacement extrapolation
    )
    K_mean: np.ndarray  # Pa sqrt m, front mean (K_I, K_II, K_III) of the open crack
    E_prime: float

    @property
    def K_closure(self) -> float:
        """Equivalent K = sqrt(E' G) (Pa sqrt m)."""
        return math.sqrt(max(self.G, 0.0) * self.E_prime)

    @property
    def difference(self) -> float:
        """sqrt(G_extrapolation / G_closure) - 1: relative difference of the equivalent K."""
        return math.sqrt(self.G_extrapolation / self.G) - 1.0

    def as_dict(self) -> dict:
        return {
            "G_closure_J_m2": self.G,
            "G_strips_J_m2": list(self.G_strips),
            "G_extrapolation_J_m2": self.G_extrapolation,
            "K_closure": self.K_closure / 1e6,
            "K_mean": (self.K_mean / 1e6).tolist(),
            "K_equivalent_difference": self.difference,
            "units": "MPa*sqrt(m) for K",
        }


def _face_twins(mesh, front_index: int):
    """(plus nodes, their minus twins) at identical coordinates, front (shared) nodes left out."""
    from scipy.spatial import cKDTree

    plus = mesh.nodes(names.crack_face(front_index, "plus"))
    minus = mesh.nodes(names.crack_face(front_index, "minus"))
    span = float(np.ptp(mesh.points, axis=0).max())
    d, j = cKDTree(mesh.points[minus]).query(mesh.points[plus])
    twin = minus[j]
    ok = (d < 1e-9 * span) & (twin != plus)
    return plus[ok], twin[ok]


def _tributary_areas(mesh, facets: np.ndarray) -> np.ndarray:
    """Area (m^2) attributed to each node: a third of each adjacent facet."""
    p = mesh.points[facets]
    area = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
    out = np.zeros(mesh.n_nodes)
    for k in range(3):
        np.add.at(out, facets[:, k], area / 3.0)
    return out


def _merged_work(K, f, constrained, n_nodes, keep, drop) -> float:
    """W = f . u with nodes ``drop`` merged into ``keep`` (tied crack faces), constrained DOFs zero."""
    import scipy.sparse as sp

    from workbench.fe.solver import factorize

    rep = np.arange(n_nodes)
    rep[drop] = keep
    uniq, inv = np.unique(rep, return_inverse=True)
    rows = np.arange(3 * n_nodes)
    cols = (3 * inv[:, None] + np.arange(3)).ravel()
    T = sp.csr_matrix((np.ones(3 * n_nodes), (rows, cols)), shape=(3 * n_nodes, 3 * len(uniq)))
    Kr = (T.T @ K @ T).tocsr()
    fr = T.T @ f
    cons = np.unique(3 * inv[np.asarray(constrained) // 3] + np.asarray(constrained) % 3)
    mask = np.ones(Kr.shape[0], bool)
    mask[cons] = False
    free = np.flatnonzero(mask)
    ur = np.zeros(Kr.shape[0])
    ur[free] = factorize(Kr[free][:, free]).solve(fr[free])
    return float(f @ (T @ ur))


def closure_energy_check(
    mesh,
    K,
    f,
    constrained,
    E: float,
    nu: float,
    da: float,
    front_index: int = 0,
    plane: str = "strain",
    sif_options: dict | None = None,
) -> ClosureCheck:
    """Energy check of K on ONE mesh: close the crack over bands da, 2 da behind the front.

    Closing (merging the twin face nodes) the band 0 < r <= da restores a crack
    shorter by da on the same mesh, so the work difference has no mesh-to-mesh
    noise: G_1 = (W_open - W_1) / (2 A_1) (fixed loads, W = f . u), A_1 the
    released area (tributary face areas of the merged nodes). ``K`` is the
    stiffness (3n x 3n), ``f`` the load vector, ``constrained`` the clamped DOFs.
    r is measured along -e1 from the nearest front station.
    """
    from scipy.spatial import cKDTree

    from workbench.fe.solver import factorize
    from workbench.fracture.sif import stress_intensity

    if not da > 0:
        raise ConfigError("da", da, "must be a positive length (m)")
    cf = mesh.crack_fronts[front_index]
    plus, minus = _face_twins(mesh, front_index)
    _, k = cKDTree(cf.points).query(mesh.points[plus])
    r = -np.einsum("ij,ij->i", mesh.points[plus] - cf.points[k], cf.e1[k])
    trib = _tributary_areas(mesh, mesh.facets(names.crack_face(front_index, "plus")))
    constrained = np.asarray(constrained, dtype=np.int64)
    mask = np.ones(3 * mesh.n_nodes, bool)
    mask[constrained] = False
    free = np.flatnonzero(mask)
    u = np.zeros(3 * mesh.n_nodes)
    u[free] = factorize(K[free][:, free]).solve(f[free])
    works, areas = [float(f @ u)], []
    for band in (da, 2 * da):
        tied = (r > 0) & (r <= band)
        if not tied.any():
            raise ConfigError("da", da, "no crack-face node lies within da behind the front")
        works.append(_merged_work(K, f, constrained, mesh.n_nodes, plus[tied], minus[tied]))
        areas.append(float(trib[plus[tied]].sum()))
    G1 = 0.5 * (works[0] - works[1]) / areas[0]
    G2 = 0.5 * (works[1] - works[2]) / (areas[1] - areas[0])
    x1, x2 = 0.5 * areas[0], 0.5 * (areas[0] + areas[1])
    G = G1 + (G1 - G2) * x1 / (x2 - x1)
    sif = stress_intensity(mesh, u, front_index, E=E, nu=nu, plane=plane, **(sif_options or {}))
    g_ext = float(np.nanmean(g_from_k(sif.K_I, sif.K_II, sif.K_III, E, nu, plane)))
    return ClosureCheck(
        G, (G1, G2), (areas[0], areas[1]), g_ext, sif.mean(), effective_modulus(E, nu, plane)
    )


def sent_closure_check(
    a_over_w: float = 0.3,
    da_over_a: float = 0.05,
    tip_over_a: float = 1 / 40,
    sif_options: dict | None = None,
) -> ClosureCheck:
    """``closure_energy_check`` on the plane-strain SENT (W = 20 mm, H = 3W, B = W/20)."""
    from workbench.fe.assembly import assemble_stiffness
    from workbench.fracture.specimen_solutions import (
        SPECIMEN_E,
        SPECIMEN_NU,
        _through_crack_fixed,
        _through_crack_sizes,
        traction_loads,
    )
    from workbench.mesh.specimen_meshes import sent_mesh

    W, B = 20.0, 1.0
    a = a_over_w * W
    mesh = sent_mesh(W, 3 * W, B, a, _through_crack_sizes(a, W - a, B, tip_over_a))
    K = assemble_stiffness(mesh.points, mesh.tets, SPECIMEN_E, SPECIMEN_NU)
    f = traction_loads(mesh, {"y_max": np.array([0, 1e8, 0]), "y_min": np.array([0, -1e8, 0])})
    cons = []
    for name, comps in _through_crack_fixed("plane_strain").items():
        for ch in comps:
            cons.append(3 * mesh.nodes(name) + "xyz".index(ch))
    return closure_energy_check(
        mesh,
        K,
        f,
        np.unique(np.concatenate(cons)),
        SPECIMEN_E,
        SPECIMEN_NU,
        da_over_a * a * 1e-3,
        sif_options=sif_options,
    )


def cage_closure_check(
    mesh,
    fe,
    loads: dict,
    fixed: dict,
    da: float,
    crack_index: int = 0,
    sif_options: dict | None = None,
) -> ClosureCheck:
    """``closure_energy_check`` on a cage with a sharp crack: ``fe`` a ``FEModel`` of ``mesh``,
    ``loads``/``fixed`` as for ``FEModel.solve_static``, ``da`` in m."""
    if not mesh.crack_fronts[crack_index].sharp:
        raise ConfigError(
            f"cracks[{crack_index}].width_mm",
            "slot",
            "the closure check needs a sharp crack (width_mm = 0)",
        )
    opts = {"window": 20, **(sif_options or {})}
    return closure_energy_check(
        mesh,
        fe.K,
        fe.load_vector(loads),
        fe.constrained_dofs(fixed),
        fe.E,
        fe.nu,
        da,
        crack_index,
        sif_options=opts,
    )
