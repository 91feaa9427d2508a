"""Verification of K on the cage: displacement extrapolation against the crack-closure energy.

The cage's sharp side-beam crack (1.88 mm, pocket 0 corner 0, the paper's
deepest case) is loaded by pushing the pocket-0 walls apart (+-100 N) with the
opposite pocket's walls clamped. On ONE mesh, ``cage_closure_check`` closes the
crack over bands da, 2 da behind the front and extrapolates the released
energy to the front (no mesh-to-mesh noise); its K = sqrt(E' G) is compared
with the front mean of the extrapolated K (G summed over the three modes).

The mesh is coarse away from the crack (1.0 mm) with a front size h = 0.03 mm
and a constant-size zone of radius R = 0.3 mm = 10 h (``front_zone_radius_mm``);
the fit window is 10 elements, so it ends inside the zone (the rule: window
n <= R / h). With the zone both checks pass with a margin, without it
(``front_zone_radius_mm = 0``, the former mesher) both fail: the measured errors of each are
in docs/theory/fracture.md, "The cage".

``front_zone_radius_mm`` and SIF options may be passed as keywords (the test
passes ``front_zone_radius_mm=0`` and checks that the case then fails).
"""

from __future__ import annotations

import dataclasses
import math
from functools import lru_cache

from workbench.mesh import names
from workbench.verify.core import Check, case

# between the errors with and without the front zone (docs/theory/fracture.md, "The cage")
CAGE_CLOSURE_TOL = 0.05
CAGE_WINDOW_TOL = 0.04
CAGE_DA_MM = 0.15  # 5 front elements
CAGE_WINDOW = 10  # elements; ends at 0.3 mm = R, inside the zone (ligament ahead 0.47 mm)


@lru_cache(maxsize=2)
def _cage_problem(front_zone_radius_mm: float = 0.3):
    from workbench.config import n1013
    from workbench.fe.model import FEModel
    from workbench.mesh.cage import mesh_cage

    cfg = n1013().with_crack(width_mm=0.0)  # 1.88 mm side-beam crack
    mesh_opts = dataclasses.replace(
        cfg.mesh,
        size_mm=1.0,
        crack_front_size_mm=0.03,
        refinement_radius_mm=1.0,
        front_zone_radius_mm=front_zone_radius_mm,
        threads=1,
    )
    cfg = dataclasses.replace(cfg, mesh=mesh_opts).validate()
    mesh = mesh_cage(cfg)
    fe = FEModel(mesh, cfg.cage_material)
    Z = cfg.cage.n_pockets
    loads = {"pocket_0_wall_minus": [0, -100.0, 0], "pocket_0_wall_plus": [0, 100.0, 0]}
    fixed = {names.pocket_wall(Z // 2, "minus"): "xyz", names.pocket_wall(Z // 2, "plus"): "xyz"}
    return mesh, fe, loads, fixed


@case("fracture.cage_extrapolation_vs_closure", stage="fracture", quick=False)
def cage_extrapolation_vs_closure(front_zone_radius_mm: float = 0.3, **opts) -> list[Check]:
    """Sharp 1.88 mm cage crack, one mesh: extrapolated K vs crack-closure energy, and the window sensitivity."""
    from workbench.fracture.compliance import cage_closure_check
    from workbench.fracture.sif import stress_intensity

    sif_opts = {
        k: v
        for k, v in opts.items()
        if k in ("jump_factor", "exclude_first", "fit", "plane", "samples", "ligament_fraction")
    }
    mesh, fe, loads, fixed = _cage_problem(float(front_zone_radius_mm))
    c = cage_closure_check(
        mesh,
        fe,
        loads,
        fixed,
        CAGE_DA_MM * 1e-3,
        0,
        sif_options={"window": CAGE_WINDOW, **sif_opts},
    )
    k_ext = math.sqrt(c.G_extrapolation * c.E_prime)
    u = fe.solve_static(loads=loads, fixed=fixed)
    # the window check tests the mesh (K a limit independent of the window): the raw windows
    # [2h, 5h] and [2h, 20h], not bounded by the ligament (the bound would make them nearly one)
    raw = {"exclude_first": True, "ligament_fraction": None, **sif_opts}
    k5, k20 = (
        stress_intensity(mesh, u, 0, E=fe.E, nu=fe.nu, window=w, **raw).mean()[0] for w in (5, 20)
    )
    return [
        Check(
            "sqrt(E' G_extrapolation), cage (MPa sqrt m)",
            k_ext / 1e6,
            c.K_closure / 1e6,
            "K = sqrt(E' G), G from closing the crack over 0.15 / 0.3 mm on the same mesh (Irwin 1957)",
            CAGE_CLOSURE_TOL,
            "rel",
        ),
        Check(
            "K_I(window 5) / K_I(window 20), cage",
            k5 / k20,
            1.0,
            "K is a limit r -> 0: independent of the fit window",
            CAGE_WINDOW_TOL,
            "rel",
        ),
    ]


# ----------------------------------------------------------------- the K history against statics
# the K of the history at an instant within 2 % of a static solve (docs/theory/crack_loading.md)
K_HISTORY_TOL = 0.02


def _k_history_checks(
    load_cases: dict, spin_rad_s: float, rigid_rotation: float = 0.0, size_mm: float = 2.0
):
    """K of the reduced state (``fracture.sif.reduced_sif_operator`` of x = [q, f, W^2], the
    functional the dynamics records at every step) against K of the full-FE static solve of
    the same interface loads and spin (inertia relief), both by the same extraction."""
    import numpy as np

    from workbench.fracture.sif import reduced_sif_operator, sif_operator
    from workbench.reduction.interfaces import find_interfaces
    from workbench.reduction.statics import patch_load_vector
    from workbench.verify.cases_reduction import coarse_free_body, coarse_mesh, coarse_reduced

    mesh, fe, cfg = coarse_mesh(size_mm)
    red = coarse_reduced(size_mm=size_mm)
    op = sif_operator(mesh, 0, E=fe.E, nu=fe.nu, window=20)
    patches = find_interfaces(mesh, cfg.reduction)
    checks = []
    for label, sub in (("cutoff basis", red), ("12 modes", red.select(count=12))):
        Kop = reduced_sif_operator(op, sub)
        for name, f in load_cases.items():
            F = patch_load_vector(patches, f, fe.n_dofs) + fe.centrifugal_load(spin_rad_s)
            u = coarse_free_body(size_mm).solve(F[:, None])[:, 0]
            if rigid_rotation:  # a wrong frame: the full field turned rigidly about z
                P = mesh.points
                u = (
                    u
                    + rigid_rotation
                    * np.column_stack([-P[:, 1], P[:, 0], np.zeros(len(P))]).ravel()
                )
            q = np.einsum("pdk,pd->k", sub.interface_modes, f)
            q = (q + spin_rad_s**2 * sub.centrifugal_modal_force) / sub.modal_stiffness
            x = np.concatenate([q, f.ravel(), [spin_rad_s**2]])
            K_red = (Kop @ x).reshape(-1, 3)[op.valid]
            K_full = op.apply(u)[op.valid]
            checks.append(
                Check(
                    f"{name}, {label}: |K_hist - K_FE| / |K_FE| over the front (K_I, K_II, K_III)",
                    float(np.linalg.norm(K_red - K_full) / np.linalg.norm(K_full)),
                    0.0,
                    "full-FE static solve of the same patch loads and spin with inertia relief,"
                    " K by the same displacement extrapolation",
                    K_HISTORY_TOL,
                    "abs",
                )
            )
    return checks


@case("fracture.K_history_vs_static", stage="fracture", quick=True)
def K_history_vs_static(
    speed_rpm: float = 2700.0, rigid_rotation: float = 0.0, size_mm: float = 2.0, **_
):
    """The K recorded at every step equals a full static FE solve's K for the same loads.

    The dynamics records K(t) = G (Phi_f q + U_res f + W^2 u_cf,res) (the reduced cage's
    recovery-node displacement in its mode-acceleration form through the extraction G). At
    the quasi-static state of given pocket-wall and guide loads and cage spin it must equal
    K of the full FE static solution (2 %, issue 19; exact to round-off in theory). The
    coarse cracked cage of the reduction cases; ``rigid_rotation`` (rad) adds a rigid turn
    to the full field: the test uses it to show the check can fail.
    """
    import numpy as np

    from workbench.verify.cases_reduction import _unit_patch_force, coarse_mesh, coarse_reduced

    red = coarse_reduced(size_mm=size_mm)
    mesh, _, cfg = coarse_mesh(size_mm)
    j = cfg.cracks[0].pocket
    names_ = red.interface_names
    cases = {}
    for side in ("minus", "plus"):
        i = names_.index(names.pocket_wall(j, side))
        cases[f"pocket {j} {side} wall tangential 10 N"] = 10 * _unit_patch_force(
            red, i, "tangential"
        )
    i = names_.index(names.pocket_wall(j, "minus"))
    f = 10 * _unit_patch_force(red, i, "radial")
    guide = red.guide_patch_index
    front = np.asarray(mesh.crack_fronts[0].points)
    near = int(
        np.argmin(
            [np.min(np.linalg.norm(front - red.interface_positions[g], axis=1)) for g in guide]
        )
    )
    f = f + 5 * _unit_patch_force(red, guide[near], "radial")
    cases[f"pocket {j} minus wall radial 10 N + guide patch 5 N"] = f
    return _k_history_checks(cases, speed_rpm * 2 * math.pi / 60, rigid_rotation, size_mm)


@case("fracture.K_history_vs_static_fine", stage="fracture", quick=False)
def K_history_vs_static_fine(size_mm: float = 1.5, **kw):
    """``fracture.K_history_vs_static`` on the quick study's 1.5 mm mesh size."""
    return K_history_vs_static(size_mm=size_mm, **kw)
