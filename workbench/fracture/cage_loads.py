"""The loads of the cage crack growth: from the bearing chain, or the static pocket load case.

The growth loop remeshes the cage at every step, so it cannot reuse the chain's
displacement field; it re-applies the chain's loads to each new mesh:

* ``chain_growth_loading`` (``load_source = "dynamic"``): the crack loading of a
  simulation (``post.loading.dynamic_crack_loading``, ``contracts.CrackLoading``)
  gives the instant t_max of the extreme root stress (by ``statistic``), the
  interface forces there (the rollers on every pocket wall and the guide film on
  the bore patches, cage frame) and the cage speed omega. On each mesh the forces
  are spread over the same patches as the reduction's RBE3
  (``reduction.interfaces.find_interfaces``, ``reduction.statics.patch_load_vector``:
  node i of patch p carries w_i / W F_p), the centrifugal load rho omega^2 r_perp
  is added (``FEModel.centrifugal_load``) and the free cage is solved with inertia
  relief (``reduction.statics.FreeBodyStatics``: K u + M R lambda = f, R^T M u = 0;
  the rigid-body accelerations balance the resultant, Nastran's INREL). This is the
  quasi-static part of the chain's response at t_max (the modal inertia of the
  elastic modes is left out: the cage's first elastic mode is near 900 Hz, far
  above the roller pass frequency). One load pattern; the cycles: with
  ``stress_cycle = "rainflow"`` the rainflow classes of the signed opening stress
  (``CrackLoading.cycles``), each scaled to the pattern by its extremes over the
  opening stress at t_max (c = sigma_j / sigma_open(t_max); K is linear in the
  load); with ``"zero_to_max"`` one cycle 0 -> sigma_ref (c_max = sigma_ref /
  sigma(t_max), 1 for the ``max`` statistic).
* ``static_growth_loading`` (``load_source = "static"``): the static pocket load
  case (``fe.load_cases.pocket_load_case``), one cycle 0 -> F.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from workbench.errors import ConfigError, WorkbenchError
from workbench.fracture.growth import LoadBlock


@dataclass
class GrowthLoading:
    """What the cage growth takes from its load source.

    source: "dynamic" or "static"; description: one sentence for the result;
    solver(mesh) -> [u] (one load pattern); block: the cycle classes in units of that pattern.
    """

    source: str
    description: str
    solver: Callable
    block: LoadBlock
    meta: dict = field(default_factory=dict)


def static_growth_loading(cfg, pocket_force_n: float) -> GrowthLoading:
    """The static pocket load case: ``pocket_force_n`` on the cracked pocket's wall, the opposite
    pocket held, one cycle 0 -> F (R = 0)."""
    from workbench.fe.load_cases import pocket_load_case
    from workbench.fe.model import FEModel

    crack = cfg.cracks[0]

    def solver(mesh):
        fe = FEModel(mesh, cfg.cage_material)
        u, _ = pocket_load_case(mesh, fe, crack, pocket_force_n, cfg.cage.n_pockets)
        return [u]

    return GrowthLoading(
        "static",
        f"static pocket load case: {pocket_force_n:g} N roller push on the cracked pocket's"
        " wall, opposite pocket held, one cycle 0 -> F",
        solver,
        LoadBlock.constant(1.0, 0.0),
        {"pocket_force_n": pocket_force_n},
    )


def inertia_relief_balance(M, points: np.ndarray, f: np.ndarray) -> np.ndarray:
    """f - M R c with R^T (f - M R c) = 0: the load balanced by the rigid-body inertia forces
    (c = (R^T M R)^-1 R^T f; R the six rigid modes, ``reduction.statics.rigid_body_modes``)."""
    from workbench.reduction.statics import rigid_body_modes

    R = rigid_body_modes(points)
    MR = np.asarray(M @ R)
    c = np.linalg.solve(R.T @ MR, R.T @ f)
    return f - MR @ c


def three_two_one_support(mesh) -> list:
    """A statically determinate support (six DOFs) for a balanced load: outer-surface nodes
    A, B nearest to (0, +R), (0, -R) and C nearest to (-R, 0), away from pocket 0 at +x:
    A xyz, B x and z, C z (blocks the three translations and the three rotations); as
    (node indices, components) pairs for ``FEModel.solve_static``."""
    outer = np.asarray(mesh.nodes("outer"))
    x = mesh.points[outer]
    R = float(np.hypot(x[:, 0], x[:, 1]).max())
    zc = float(np.median(x[:, 2]))

    def nearest(p):
        return int(outer[np.argmin(np.linalg.norm(x - p, axis=1))])

    A, B, C = (nearest(np.array(p)) for p in ((0, R, zc), (0, -R, zc), (-R, 0, zc)))
    return [(np.array([A]), "xyz"), (np.array([B]), "xz"), (np.array([C]), "z")]


def interface_load_solve(mesh, cfg, forces: np.ndarray, names, omega: float) -> np.ndarray:
    """u (3n,) m of the free cage ``mesh`` under the interface ``forces`` (r, 3) N on the patches
    ``names`` and the centrifugal load of spin ``omega`` rad/s, by inertia relief (module
    docstring): the load balanced by ``inertia_relief_balance`` and solved on the statically
    determinate ``three_two_one_support`` (its reactions vanish, so u is the inertia-relief
    solution up to a rigid motion, which K ignores; one SPD Cholesky instead of the
    indefinite saddle system of ``reduction.statics.FreeBodyStatics``)."""
    from workbench.fe.model import FEModel
    from workbench.reduction.interfaces import find_interfaces
    from workbench.reduction.statics import patch_load_vector

    forces = np.asarray(forces, dtype=float)
    names = list(names)
    if forces.shape != (len(names), 3):
        raise ConfigError("interface_loads_n", forces.shape, f"must be ({len(names)}, 3)")
    fe = FEModel(mesh, cfg.cage_material)
    patches = {p.name: p for p in find_interfaces(mesh, cfg.reduction)}
    missing = [n for n in names if n not in patches]
    if missing:
        raise ConfigError(
            "interface_names",
            missing[:3],
            f"have no patch on the growth mesh (its patches: {sorted(patches)[:4]}...;"
            " the reduction options of the case must match the simulation's)",
        )
    f = patch_load_vector([patches[n] for n in names], forces, fe.n_dofs)
    if omega:
        f = f + fe.centrifugal_load(float(omega))
    f = inertia_relief_balance(fe.M, fe.points, f)
    return np.asarray(fe.solve_static(force=f, fixed=three_two_one_support(mesh)))


def chain_load_block(loading, normal: np.ndarray) -> LoadBlock:
    """The cycle classes of ``loading`` (``CrackLoading``) in units of the load pattern at t_max."""
    from workbench.fe.stress import stress_measure

    tensors = np.asarray(loading.root_tensors_pa["t_max"], dtype=float)
    if loading.cycles is None:
        at_t = float(stress_measure(tensors, loading.measure, normal).max())
        if not at_t > 0:
            raise WorkbenchError(f"the {loading.measure} root stress at t_max is not positive")
        return LoadBlock.constant(loading.sigma_ref_pa / at_t, 0.0)
    opening = float(stress_measure(tensors, "opening", normal).max())
    if not opening > 0:
        raise WorkbenchError(
            f"the opening root stress at t_max is {opening:.4g} Pa: the pattern does not open"
            " the crack, so the rainflow classes cannot be scaled to it"
        )
    cyc = loading.cycles
    keep = np.asarray(cyc.counts) > 0
    c_max = (np.asarray(cyc.maxima_pa)[keep] / opening)[:, None]
    c_min = (np.asarray(cyc.minima_pa)[keep] / opening)[:, None]
    return LoadBlock(c_max, c_min, np.asarray(cyc.counts, dtype=float)[keep])


def chain_growth_loading(
    cfg,
    sim,
    mesh,
    measure: str = "max_principal",
    stress_cycle: str = "rainflow",
    statistic: str = "max",
) -> GrowthLoading:
    """The growth loading of the bearing chain's simulation ``sim`` (module docstring).

    ``mesh``: the growth's initial cracked mesh (its front gives the crack-plane normal).
    Raises ``WorkbenchError`` if the simulation has no interface forces or root stress.
    """
    from workbench.post.loading import crack_plane_normal, dynamic_crack_loading

    loading = dynamic_crack_loading(sim, None, mesh, measure, stress_cycle, statistic)
    if "t_max" not in loading.interface_loads_n or not loading.interface_names:
        raise WorkbenchError(
            "the simulation has no interface forces (dataset variable 'interface_force'):"
            " the growth needs the pocket and guide loads at t_max"
        )
    forces = loading.interface_loads_n["t_max"]
    names = loading.interface_names
    omega = float(loading.cage_speed_rad_s.get("t_max", 0.0))
    if not math.isfinite(omega):
        raise WorkbenchError(f"cage speed at t_max is {omega}")
    block = chain_load_block(loading, crack_plane_normal(mesh))
    t = loading.instants_s["t_max"]
    n_cls = len(block.counts)
    cyc = (
        f"scaled by the rainflow spectrum of the opening stress ({n_cls} classes)"
        if loading.cycles is not None
        else f"one cycle 0 -> sigma_ref = {loading.sigma_ref_pa / 1e6:.4g} MPa"
    )
    return GrowthLoading(
        "dynamic",
        f"bearing chain: pocket and guide forces at t_max = {t:.6g} s ({statistic} of the"
        f" {measure} root stress) with the centrifugal load at {omega:.4g} rad/s, free cage"
        f" by inertia relief; {cyc}",
        lambda m: [interface_load_solve(m, cfg, forces, names, omega)],
        block,
        {
            "t_max_s": t,
            "cage_speed_rad_s": omega,
            "sigma_ref_mpa": loading.sigma_ref_pa / 1e6,
            "n_classes": n_cls,
            "statistic": statistic,
            "measure": measure,
            "stress_cycle": stress_cycle,
            "loading_source": loading.source,
        },
    )
