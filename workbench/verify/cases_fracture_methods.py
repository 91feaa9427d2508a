"""The two K extractions against each other on the cage: displacement extrapolation vs the
interaction integral (issue 19: within 3 % at the front sizes 0.08 / 0.05 / 0.03 mm).

The cage's SHARP 1.88 mm side-beam crack (pocket 0, corner 0; the ligament ahead of it is
0.47 mm of the 2.35 mm beam) on the quick study's 1.5 mm mesh (refinement radius 0.6 mm, one
gmsh thread, the constant-size front zone of the mesher's default min(20 h, a/4)), under the
static pocket load case (``fe.load_cases.pocket_load_case``: 100 N on the cracked pocket's
wall, the opposite pocket's walls held). At each front size h the front-mean K_I (stations
within 10 % of the front length of either end, at the bore and outer surfaces, left out: not
stress intensity factors there) and the mid-front K_I of the default extrapolation
(``fracture.sif.stress_intensity``) are compared with the interaction integral's
(``fracture.interaction.interaction_integral``, default tube (2, 6) h) on the same field.

Tolerance 3 %, stated before the run (issue 19). Measured 2026-12-24 (docs/theory/crack_loading.md,
"The extraction checked by the interaction integral"): extrapolation / interaction - 1 = -0.4 / -1.3 / -0.5 %
(front mean) and -0.2 / -1.8 / -1.3 % (mid-front) at h = 0.08 / 0.05 / 0.03 mm; with the
former window ([2h, 20h], ``exclude_first=True, ligament_fraction=None``) -1.9 / +2.6 / +3.9 %
and -2.1 / +1.7 / +4.3 %: the 0.03 mm checks then fail (the test of the case's power).

The paper's 0.1 mm slot is not checked this way: its flanks are not traction-free for the
Williams auxiliary field (they lie at x2 = +-w/2, not on theta = +-pi), and the interaction
integral on the slot scattered by 30-50 % between tubes on these meshes.
"""

from __future__ import annotations

import dataclasses
from functools import lru_cache

import numpy as np

from workbench.verify.core import Check, case

CAGE_METHODS_TOL = 0.03  # issue 19
CAGE_METHODS_FRONTS_MM = (0.08, 0.05, 0.03)
CAGE_METHODS_MARGIN = 0.1  # fraction of the front left out at each free surface
SIF_KEYS = (
    "jump_factor",
    "window",
    "exclude_first",
    "fit",
    "plane",
    "samples",
    "ligament_fraction",
)


@lru_cache(maxsize=3)
def _cage_field(front_mm: float, size_mm: float = 1.5):
    """(mesh, FEModel, u) of the sharp 1.88 mm side-beam crack under the pocket load case."""
    from workbench.config import n1013
    from workbench.fe.load_cases import pocket_load_case
    from workbench.fe.model import FEModel
    from workbench.mesh.cage import mesh_cage

    cfg = n1013().with_crack(width_mm=0.0)
    mesh_opts = dataclasses.replace(
        cfg.mesh,
        size_mm=size_mm,
        crack_front_size_mm=front_mm,
        refinement_radius_mm=0.6,
        threads=1,
    )
    cfg = dataclasses.replace(cfg, mesh=mesh_opts).validate()
    mesh = mesh_cage(cfg)
    fe = FEModel(mesh, cfg.cage_material)
    u, _ = pocket_load_case(mesh, fe, cfg.cracks[0], 100.0, cfg.cage.n_pockets)
    return mesh, fe, u


def method_checks(front_mm: float, **opts) -> list[Check]:
    """Front-mean and mid-front K_I: extrapolation (options ``opts``) vs interaction integral."""
    from workbench.fracture.interaction import interaction_integral
    from workbench.fracture.sif import stress_intensity

    mesh, fe, u = _cage_field(float(front_mm))
    sif_opts = {k: v for k, v in opts.items() if k in SIF_KEYS}
    ex = stress_intensity(mesh, u, 0, E=fe.E, nu=fe.nu, **sif_opts)
    mi = interaction_integral(mesh, u, 0, E=fe.E, nu=fe.nu)
    src = "interaction integral on the same field (fracture.interaction, tube (2, 6) h)"
    m = CAGE_METHODS_MARGIN
    return [
        Check(
            f"front-mean K_I, h = {front_mm:g} mm (MPa sqrt m)",
            float(ex.mean(m)[0]) / 1e6,
            float(mi.mean(m)[0]) / 1e6,
            src,
            CAGE_METHODS_TOL,
            "rel",
        ),
        Check(
            f"mid-front K_I, h = {front_mm:g} mm (MPa sqrt m)",
            float(ex.at(0.5)[0]) / 1e6,
            float(mi.at(0.5)[0]) / 1e6,
            src,
            CAGE_METHODS_TOL,
            "rel",
        ),
    ]


@case("fracture.cage_extrapolation_vs_interaction", stage="fracture", quick=False)
def cage_extrapolation_vs_interaction(fronts_mm=CAGE_METHODS_FRONTS_MM, **opts) -> list[Check]:
    """Sharp 1.88 mm cage crack: extrapolated K_I within 3 % of the interaction integral's at
    the front sizes 0.08 / 0.05 / 0.03 mm (issue 19)."""
    checks = []
    for h in fronts_mm:
        checks += method_checks(h, **opts)
    return checks


@case("fracture.cage_extrapolation_vs_interaction_coarse", stage="fracture", quick=True)
def cage_extrapolation_vs_interaction_coarse(**opts) -> list[Check]:
    """The same at the coarsest front size only (0.08 mm, 9k nodes): the quick form."""
    return method_checks(0.08, **opts)


# ----------------------------------------------------------------- the nominal stress both ways
NOMINAL_TOL = 0.03  # stated before the run: K within ~1 % (fracture.sent), Tada's F within 0.5 %
NOMINAL_CASE = {"a_over_w": 0.3, "sigma_m_mpa": 60.0, "sigma_b_mpa": 40.0, "width_mm": 20.0}


def linear_traction_loads(mesh, facet_set: str, traction) -> np.ndarray:
    """Consistent nodal forces (3n,) N of a traction varying linearly over a facet set:
    ``traction(points (k, 3) m) -> (k, 3) Pa``, exact on P1 triangles,
    f_i = A/12 (t_i + sum_j t_j) (the P1 mass matrix of the triangle)."""
    f = np.zeros((mesh.n_nodes, 3))
    tri = mesh.facets(facet_set)
    p = mesh.points[tri]
    area = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
    t = np.stack([traction(p[:, k]) for k in range(3)], axis=1)  # (m, 3 nodes, 3)
    tsum = t.sum(axis=1)
    for k in range(3):
        np.add.at(f, tri[:, k], (area / 12.0)[:, None] * (t[:, k] + tsum))
    return f.ravel()


@lru_cache(maxsize=1)
def _strip_in_tension_and_bending():
    """The plane-strain SENT plate (W = 20 mm, H = 3 W, a/W = 0.3, tip a/40) with the end
    traction sigma_yy(x) = +-(sigma_m + sigma_b (1 - 2 x / W)), x from the cracked edge."""
    from workbench.fracture.specimen_solutions import (
        SPECIMEN_E,
        SPECIMEN_NU,
        _through_crack_fixed,
        _through_crack_sizes,
        solve_linear_static,
    )
    from workbench.mesh.specimen_meshes import sent_mesh

    c = NOMINAL_CASE
    W = c["width_mm"]
    a, B = c["a_over_w"] * W, 0.05 * W
    sizes = _through_crack_sizes(a, W - a, B, 1 / 40)
    sizes.far = max(B, sizes.tip)
    mesh = sent_mesh(W, 3 * W, B, a, sizes)
    sm, sb = c["sigma_m_mpa"] * 1e6, c["sigma_b_mpa"] * 1e6
    Wm = W * 1e-3

    def t(sign):
        return lambda p: sign * np.outer(sm + sb * (1 - 2 * p[:, 0] / Wm), [0.0, 1.0, 0.0])

    f = linear_traction_loads(mesh, "y_max", t(1.0)) + linear_traction_loads(mesh, "y_min", t(-1.0))
    u = solve_linear_static(mesh, SPECIMEN_E, SPECIMEN_NU, f, _through_crack_fixed("plane_strain"))
    return mesh, u, SPECIMEN_E, SPECIMEN_NU


def nominal_checks(Y_override: float | None = None, **opts) -> list[Check]:
    from workbench.fe.stress import element_stress
    from workbench.fracture.geometry import nominal_stress_from_K
    from workbench.fracture.sif import stress_intensity
    from workbench.post.k_loading import linearised_section, section_stress

    mesh, u, E, nu = _strip_in_tension_and_bending()
    c = NOMINAL_CASE
    W, a = c["width_mm"] * 1e-3, c["a_over_w"] * c["width_mm"] * 1e-3
    z_mid = float(mesh.points[:, 2].mean())
    H = float(mesh.points[:, 1].max())
    s_el = element_stress(mesh.points, mesh.tets, u, E, nu)
    # the crack site's section without the crack: the section one width from the crack plane
    # (St Venant: the crack's disturbance has decayed there), through the whole width
    x, s = section_stress(mesh, s_el, [0.0, min(W, 0.66 * H), z_mid], [1, 0, 0], [0, 1, 0], W)
    sm, sb = linearised_section(x, s, W)
    K = stress_intensity(mesh, u, 0, E=E, nu=nu, **{k: v for k, v in opts.items() if k in SIF_KEYS})
    K_I = float(K.at(0.5)[0])
    if Y_override is None:
        sigma_K = nominal_stress_from_K(K_I, sm, sb, a, W)
    else:  # e.g. the paper's 1.1215: the check must then fail
        sigma_K = K_I / (Y_override * np.sqrt(np.pi * a))
    return [
        Check(
            "uncracked section: surface stress sigma_m + sigma_b (MPa)",
            (sm + sb) / 1e6,
            (c["sigma_m_mpa"] + c["sigma_b_mpa"]),
            "the applied end traction (linear: sigma_m + sigma_b at the cracked edge)",
            0.01,
            "rel",
        ),
        Check(
            "nominal stress from K, K_I / (Y sqrt(pi a)) (MPa)",
            sigma_K / 1e6,
            (sm + sb) / 1e6,
            "the uncracked section's surface stress; Y of its linearised stress with Tada's"
            " strip factors in tension and bending (Tada, Paris & Irwin 2000, pp. 2.10, 2.13)",
            NOMINAL_TOL,
            "rel",
        ),
    ]


@case("fracture.nominal_stress_two_ways", stage="fracture", quick=True)
def nominal_stress_two_ways(**opts) -> list[Check]:
    """An edge-cracked strip (a/W = 0.3) under tension + bending: the nominal stress at the
    crack site read from the section without the crack equals K_FE / (Y sqrt(pi a)) within
    3 % (issue 19, item 3: "the nominal stress ... and K/(Y sqrt(pi a)); show that they agree")."""
    return nominal_checks(**opts)
