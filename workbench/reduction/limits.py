"""Size estimate of the reduction stage, checked before the eigen-solver allocates
(``workbench.guards``): the number of modes below a cutoff, the Lanczos memory and time.
"""

from __future__ import annotations

import math

import numpy as np

from workbench.guards import check_memory, check_time, safe_estimate


def weyl_mode_count(cutoff_hz: float, volume_m3: float, E: float, nu: float, rho: float) -> float:
    """Number of eigenmodes of an elastic solid below ``cutoff_hz`` (Weyl's law).

    N(w) = V w^3 / (6 pi^2) (1/c_L^3 + 2/c_T^3), c_L, c_T the dilatational and
    shear wave speeds (Weyl 1915; e.g. Courant & Hilbert, Methods of
    Mathematical Physics I, ch. VI). A lower bound at low frequencies for a
    thin part; the asymptote that matters for a large cutoff.
    """
    lam = E * nu / ((1 + nu) * (1 - 2 * nu))
    mu = E / (2 * (1 + nu))
    c_l = math.sqrt((lam + 2 * mu) / rho)
    c_t = math.sqrt(mu / rho)
    w = 2 * math.pi * cutoff_hz
    return volume_m3 * w**3 / (6 * math.pi**2) * (1 / c_l**3 + 2 / c_t**3)


def shell_mode_count(cutoff_hz: float, area_m2: float, thickness_m: float, material) -> float:
    """Bending modes of a thin shell below ``cutoff_hz``, times 3 for the in-plane families.

    Modal density of a plate n(w) = A/(4 pi) sqrt(rho h / D), D = E h^3 / (12 (1 - nu^2))
    (Cremer, Heckl & Petersson, Structure-Borne Sound, 3rd ed., 2005, sec. 7.3), so
    N(w) = A w sqrt(rho h / D) / (4 pi). The factor 3 and this formula together are
    within a factor two of the fixed-interface counts measured on the cage (123 below
    100 kHz, 296 below 200 kHz on a 6,021-DOF mesh).
    """
    D = material.E * thickness_m**3 / (12 * (1 - material.nu**2))
    w = 2 * math.pi * cutoff_hz
    return 3 * area_m2 * w * math.sqrt(material.rho * thickness_m / D) / (4 * math.pi)


# Shift-invert Lanczos with doubling (workbench.reduction.craig_bampton) on the cage, measured:
# 181 / 293 / 466 modes of 6,021 DOFs in 3.6 / 23 / 70 s, i.e. t = 1.5e-10 N k^3 s.
LANCZOS_SECONDS_PER_N_K3 = 1.5e-10


def check_reduction_size(mesh, material, options) -> None:
    """Refuse a reduction whose Lanczos vectors or run time exceed the machine.

    k = interface coordinates + fixed-interface modes (for a cutoff: the larger
    of Weyl's law and ``shell_mode_count`` on the mesh's volume / wall), capped
    at the DOF count N; memory 8 (3 k N + 2 k^2) bytes, time 1.5e-10 N k^3 s.
    """
    n_dofs = 3 * int(mesh.n_nodes)
    per_node = 6 if getattr(options, "dofs", "translations") == "full" else 3
    n_interfaces = len(getattr(mesh, "facet_sets", {})) or 60
    constraint = per_node * n_interfaces
    if options.cutoff_hz is None:
        k = float(options.n_modes)
        field, value = "reduction.n_modes (--modes)", options.n_modes
    else:
        volume = float(mesh.volume())
        p = mesh.points
        r = np.hypot(p[:, 0], p[:, 1])
        thickness = float(r.max() - r.min())
        area = volume / thickness if thickness > 0 else 0.0
        k = safe_estimate(
            lambda: max(
                weyl_mode_count(options.cutoff_hz, volume, material.E, material.nu, material.rho),
                shell_mode_count(options.cutoff_hz, area, thickness, material) if area else 0.0,
            )
        )
        field, value = "reduction.cutoff_hz (--fixed-interface-cutoff-hz)", options.cutoff_hz
    k = min(k + constraint, float(n_dofs))
    # ARPACK keeps ncv = 2k + 1 vectors; the kept basis and the dense Rayleigh-Ritz add ~k more
    what = f"about {k:.3g} modes of {n_dofs} DOFs"
    hint = "lower the cutoff or the number of modes"
    check_memory(8.0 * (3.0 * k * n_dofs + 2.0 * k * k), what, field, value, hint)
    check_time(LANCZOS_SECONDS_PER_N_K3 * n_dofs * k**3, what, field, value, hint)
