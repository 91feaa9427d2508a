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
