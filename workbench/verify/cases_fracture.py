"""Verification cases of the stress-intensity part of the fracture stage.

Every case accepts ``jump_factor`` (and other ``stress_intensity`` options as
keywords): ``jump_factor=1`` applies the one-face formula to the jump, the
classic factor-of-two error, and the K checks then fail -- the tests use it to
prove the suite can fail. Tolerances are set from the errors measured on these
meshes (docs/theory/fracture.md), with a margin for mesh-generator noise.
"""

from __future__ import annotations

import math
from functools import lru_cache

from workbench.verify.core import Check, case

SENT_TOL = 0.02  # measured <= 0.6 % at tip = a/40 (a/W = 0.2, 0.3, 0.5)
INCLINED_TOL = 0.05  # measured K_I +0.1 %, K_II +2.4 % at beta = 30 deg
EDGE_TOL = 0.03  # measured F = 1.127 vs 1.1215 (+0.5 %) and vs Tada F(0.05) = 1.147 (-1.8 %)
PENNY_TOL = 0.05
PENNY_UNIFORM_TOL = 0.05
HALVING_TOL = 0.02  # K change between tip = a/40 and a/80
COMPLIANCE_TOL = 0.03  # K_extrapolation vs sqrt(E' G)
MODE_MIX_TOL = 0.01  # |K_II|/K_I and |K_III|/K_I of a pure mode-I load

TADA_SOURCE = "Tada, Paris & Irwin (2000) p. 52"
NEWMAN_RAJU_SOURCE = "Newman & Raju (1981), Eng. Fract. Mech. 15, 185"
SNEDDON_SOURCE = "Sneddon (1946), 2 sigma sqrt(a/pi)"


# ----------------------------------------------------------------- the checks the cases share
def _mpa_check(
    quantity: str, computed_pa: float, reference_pa: float, source: str, tol: float
) -> Check:
    """K (Pa sqrt m) against its reference, both shown in MPa sqrt m, relative tolerance."""
    return Check(quantity, computed_pa / 1e6, reference_pa / 1e6, source, tol, "rel")


def _tada_factor_check(quantity: str, K_I: float, r, tol: float) -> Check:
    """F = K_I / (sigma sqrt(pi a)) of SENT result ``r`` vs Tada's F(a/W) (``r.extra["F_ref"]``)."""
    F_ref = r.extra["F_ref"]
    return Check(quantity, K_I / (r.K_ref["K_I"] / F_ref), F_ref, TADA_SOURCE, tol, "rel")


def _over_tada_check(quantity: str, ratio: float, tol: float) -> Check:
    """A K divided by Tada's K for the same SENT specimen: 1 within ``tol``."""
    return Check(quantity, ratio, 1.0, "Tada et al. (2000) p. 52", tol, "rel")


def _sneddon_checks(
    mean_K: float, r, max_deviation: float, tol: float, uniform_tol: float
) -> list[Check]:
    """The penny crack's front-mean K_I vs Sneddon and its uniformity along the front."""
    return [
        _mpa_check(
            "mean K_I along the front (MPa sqrt m)", mean_K, r.K_ref["K_I"], SNEDDON_SOURCE, tol
        ),
        Check(
            "max |K_I - mean| / mean along the front",
            max_deviation,
            uniform_tol,
            "axisymmetry: K_I uniform along the front",
            0.0,
            "le",
        ),
    ]


def _newman_raju_checks(r, tol: float, surface_quantity: str, surface_source: str) -> list[Check]:
    """The surface crack's K_I at the deepest point and at phi = 10 deg vs Newman-Raju."""
    return [
        _mpa_check(
            "K_I deepest point (MPa sqrt m)", r.K[0], r.K_ref["K_I"], NEWMAN_RAJU_SOURCE, tol
        ),
        _mpa_check(
            surface_quantity,
            r.extra["K_surface_10deg"],
            r.extra["K_ref_surface_10deg"],
            surface_source,
            tol,
        ),
    ]


def _sif_opts(opts: dict) -> dict:
    keys = (
        "jump_factor",
        "window",
        "exclude_first",
        "fit",
        "plane",
        "samples",
        "ligament_fraction",
    )
    return {k: v for k, v in opts.items() if k in keys}


@lru_cache(maxsize=8)
def _sent(a_over_w: float, tip_over_a: float):
    from workbench.fracture.specimen_solutions import solve_sent

    return solve_sent(a_over_w, tip_over_a=tip_over_a)


def _with_options(result, opts: dict):
    """A copy of a cached specimen result with K re-extracted under other SIF options."""
    import copy

    sif_opts = _sif_opts(opts)
    if not sif_opts:
        return result
    from workbench.fracture.sif import stress_intensity
    from workbench.fracture.specimen_solutions import SPECIMEN_E, SPECIMEN_NU

    r = copy.copy(result)
    base = result.params.get("sif_defaults", {})
    r.sif = [
        stress_intensity(r.mesh, r.u, i, E=SPECIMEN_E, nu=SPECIMEN_NU, **{**base, **sif_opts})
        for i in range(len(result.sif))
    ]
    r.K = r.sif[0].at(0.5) if result.name != "penny" else r.sif[0].mean()
    r.extra = dict(result.extra)
    if "F_fe" in r.extra:
        r.extra["F_fe"] = r.extra["F_fe"] * r.K[0] / result.K[0]
    if len(r.sif) > 1:
        r.extra["K_tip1"] = r.sif[1].at(0.5).tolist()
    return r


def _sent_opts(a_over_w, tip_over_a=1 / 40, **opts):
    return _with_options(_sent(a_over_w, tip_over_a), opts)


@case("fracture.sent", stage="fracture", quick=True)
def sent(a_over_w=(0.2, 0.3, 0.5), **opts) -> list[Check]:
    """SENT in plane strain at a/W = 0.2, 0.3, 0.5: K_I at mid-front vs Tada's F(a/W)."""
    out = []
    for aw in a_over_w:
        r = _sent_opts(aw, **opts)
        out.append(
            _tada_factor_check(f"K_I / (sigma sqrt(pi a)) at a/W = {aw}", r.K[0], r, SENT_TOL)
        )
    return out


@case("fracture.pure_mode_I", stage="fracture", quick=True)
def pure_mode_one(**opts) -> list[Check]:
    """SENT at a/W = 0.3 (symmetric opening load): |K_II| and |K_III| below 1 % of K_I at every station."""
    r = _sent_opts(0.3, **opts)
    s = r.sif[0]
    k1 = abs(s.mean()[0])
    return [
        Check(
            "max |K_II| / K_I over the front",
            float(max(abs(s.K_II).max(), 0) / k1),
            MODE_MIX_TOL,
            "symmetry of the load about the crack plane (K_II = 0)",
            0.0,
            "le",
        ),
        Check(
            "max |K_III| / K_I over the front",
            float(abs(s.K_III).max() / k1),
            MODE_MIX_TOL,
            "plane strain, symmetric load (K_III = 0)",
            0.0,
            "le",
        ),
    ]


@lru_cache(maxsize=4)
def _inclined_cached(angle: float, mirror: bool):
    from workbench.fracture.specimen_solutions import solve_inclined

    return solve_inclined(angle, mirror=mirror)


def _inclined(angle: float, mirror: bool, opts: dict):
    return _with_options(_inclined_cached(angle, mirror), opts)


@case("fracture.inclined", stage="fracture", quick=True)
def inclined(**opts) -> list[Check]:
    """Central crack at beta = 30 deg: K_I and K_II (signed) at both tips vs sigma sqrt(pi a)(cos^2, sin cos)."""
    r = _inclined(30.0, False, opts)
    src = "Anderson (2017) eq. 2.66 with Feddersen width correction"
    k1_tip1, k2_tip1 = r.extra["K_tip1"][0], r.extra["K_tip1"][1]
    return [
        _mpa_check("K_I tip 0 (MPa sqrt m)", r.K[0], r.K_ref["K_I"], src, INCLINED_TOL),
        _mpa_check("K_II tip 0 (MPa sqrt m)", r.K[1], r.K_ref["K_II"], src, INCLINED_TOL),
        _mpa_check("K_I tip 1 (MPa sqrt m)", k1_tip1, r.K_ref["K_I"], src, INCLINED_TOL),
        _mpa_check("K_II tip 1 (MPa sqrt m)", k2_tip1, r.K_ref["K_II"], src, INCLINED_TOL),
    ]


@case("fracture.inclined_mirror", stage="fracture", quick=True)
def inclined_mirror(**opts) -> list[Check]:
    """The crack mirrored to beta = -30 deg: K_II changes sign, K_I does not."""
    r = _inclined(30.0, True, opts)
    src = "mirror symmetry: K_II(-beta) = -K_II(beta)"
    return [
        _mpa_check("K_II(-30 deg) (MPa sqrt m)", r.K[1], r.K_ref["K_II"], src, INCLINED_TOL),
        _mpa_check("K_I(-30 deg) (MPa sqrt m)", r.K[0], r.K_ref["K_I"], src, INCLINED_TOL),
        Check("sign of K_II(-30 deg)", math.copysign(1.0, r.K[1]), -1.0, src, 0.0, "abs"),
    ]


@case("fracture.edge_shallow", stage="fracture", quick=True)
def edge_shallow(**opts) -> list[Check]:
    """Edge crack a/W = 0.05 in a wide plate: F = K_I/(sigma sqrt(pi a)) vs 1.1215 and vs Tada's F(0.05)."""
    from workbench.fracture.specimen_solutions import solve_edge

    r = solve_edge(0.05, sif_options=_sif_opts(opts))
    return [
        Check(
            "F, a/W = 0.05",
            r.extra["F_fe"],
            1.1215,
            "semi-infinite edge crack (Tada et al. 2000 p. 52)",
            EDGE_TOL,
            "rel",
        ),
        Check(
            "F vs finite-width Tada F(0.05)",
            r.extra["F_fe"],
            r.extra["F_tada"],
            "Tada, Paris & Irwin (2000) p. 52",
            EDGE_TOL,
            "rel",
        ),
    ]


def _penny(method: str, sif_options: dict):
    """The penny crack of the two penny cases: radius a in a cube 8a, tip element a/30."""
    from workbench.fracture.specimen_solutions import solve_penny

    return solve_penny(tip_over_a=1 / 30, method=method, sif_options=sif_options)


def _surface_crack(method: str, sif_options: dict):
    """The semicircular surface crack (a/t = 0.2) of the two Newman-Raju cases, tip a/30."""
    from workbench.fracture.specimen_solutions import solve_surface_crack

    return solve_surface_crack(tip_over_a=1 / 30, method=method, sif_options=sif_options)


@case("fracture.penny", stage="fracture", quick=False)
def penny(**opts) -> list[Check]:
    """Penny crack (radius a in a cube 8a): front-mean K_I vs 2 sigma sqrt(a/pi) and its uniformity."""
    r = _penny("extrapolation", _sif_opts(opts))
    return _sneddon_checks(r.K[0], r, r.extra["max_dev"], PENNY_TOL, PENNY_UNIFORM_TOL)


@case("fracture.mesh_halving", stage="fracture", quick=False)
def mesh_halving(**opts) -> list[Check]:
    """SENT a/W = 0.3: halving the near-tip element size (a/40 -> a/80) changes K_I by less than 2 %."""
    coarse = _sent_opts(0.3, 1 / 40, **opts)
    fine = _sent_opts(0.3, 1 / 80, **opts)
    change = abs(fine.K[0] - coarse.K[0]) / abs(fine.K[0])
    return [
        Check(
            "|K(a/80) - K(a/40)| / K(a/80)",
            change,
            HALVING_TOL,
            "mesh convergence (stated tolerance)",
            0.0,
            "le",
        ),
        _over_tada_check("K_I(a/80) / K_Tada", fine.K[0] / fine.K_ref["K_I"], SENT_TOL),
    ]


@case("fracture.compliance_vs_extrapolation", stage="fracture", quick=True)
def compliance_vs_extrapolation(**opts) -> list[Check]:
    """SENT a/W = 0.3: K from the compliance change (a -+ 5 %) vs K by displacement extrapolation."""
    from workbench.fracture.compliance import sent_compliance_check

    c = sent_compliance_check(0.3, sif_options=_sif_opts(opts))
    return [
        _mpa_check(
            "K_extrapolation (MPa sqrt m)",
            c.K_extrapolation,
            c.K_compliance,
            "K = sqrt(E' G), G = (1/2) dW/dA (Irwin & Kies 1954)",
            COMPLIANCE_TOL,
        ),
        _over_tada_check("K_compliance / K_Tada", c.K_compliance / c.K_ref, COMPLIANCE_TOL),
    ]


SURFACE_TOL = (
    0.05  # Newman-Raju's stated accuracy; measured -2.8 % (deepest), +3.5 % (phi = 10 deg) at a/30
)


@case("fracture.surface_newman_raju", stage="fracture", quick=False)
def surface_newman_raju(**opts) -> list[Check]:
    """Semicircular surface crack (a/t = 0.2): K_I at the deepest point and at phi = 10 deg vs Newman-Raju."""
    return _newman_raju_checks(
        _surface_crack("extrapolation", _sif_opts(opts)),
        SURFACE_TOL,
        "K_I at phi = 10 deg, near the surface (MPa sqrt m)",
        NEWMAN_RAJU_SOURCE + " (phi = 0 itself is a corner point)",
    )


CLOSURE_TOL = 0.03  # measured +0.30 % (da = 0.05 a), +0.79 % (da = 0.1 a)


@case("fracture.closure_vs_extrapolation", stage="fracture", quick=True)
def closure_vs_extrapolation(**opts) -> list[Check]:
    """SENT a/W = 0.3, one mesh: G by closing the crack over da, 2 da behind the front vs extrapolated K."""
    from workbench.fracture.compliance import sent_closure_check
    from workbench.fracture.specimen_solutions import tada_sent_factor

    c = sent_closure_check(0.3, 0.05, sif_options=_sif_opts(opts))
    k_ext = math.sqrt(c.G_extrapolation * c.E_prime)
    k_ref = tada_sent_factor(0.3) * 1e8 * math.sqrt(math.pi * 6e-3)
    return [
        _mpa_check(
            "sqrt(E' G_extrapolation) (MPa sqrt m)",
            k_ext,
            c.K_closure,
            "K = sqrt(E' G), G from closing the crack on the same mesh (Irwin 1957)",
            CLOSURE_TOL,
        ),
        _over_tada_check("K_closure / K_Tada", c.K_closure / k_ref, CLOSURE_TOL),
    ]


# ----------------------------------------------------------------- interaction (M-) integral
# Tolerances of the issue (13); measured errors in docs/theory/fracture.md.
M_SENT_TOL = 0.01  # measured -0.83 / -0.41 / +0.43 % at a/W = 0.2 / 0.3 / 0.5 (a/40)
M_SENT_DEEP_TOL = 0.01  # a/W = 0.6 at a/60, far size B/2: measured -0.90 %
M_INCLINED_RATIO_TOL = 0.02  # K_II/K_I vs tan(beta): measured -0.04 / -0.12 %
M_DOMAIN_TOL = 0.01  # max/min - 1 over three tubes: measured 0.63 %
M_PENNY_TOL = 0.015  # mean +0.73 %, max deviation from the mean 1.12 %
M_SURFACE_TOL = 0.03  # deepest -1.5 %, phi = 10 deg +0.2 %
M_VS_EXTRAPOLATION_TOL = 0.02
M_DOMAINS = ((1.0, 4.0), (2.0, 6.0), (3.0, 10.0))  # (r_in, r_out) in front element sizes


def _m_opts(opts: dict) -> dict:
    keys = ("tube", "tube_units", "span", "along", "plane", "quadrature", "near_quadrature")
    return {k: v for k, v in opts.items() if k in keys}


def _interaction(result, front_index: int = 0, **opts):
    from workbench.fracture.specimen_solutions import extract_sif

    return extract_sif(
        result.mesh,
        result.u,
        front_index,
        "interaction",
        result.params.get("sif_defaults", {}),
        _m_opts(opts),
    )


@case("fracture.interaction_sent", stage="fracture", quick=True)
def interaction_sent(a_over_w=(0.2, 0.3, 0.5), **opts) -> list[Check]:
    """SENT in plane strain: K_I by the interaction integral at mid-front vs Tada's F(a/W) (1 %)."""
    out = []
    for aw in a_over_w:
        r = _sent(aw, 1 / 40)
        K = _interaction(r, **opts).at(0.5)
        out.append(
            _tada_factor_check(
                f"interaction K_I / (sigma sqrt(pi a)) at a/W = {aw}", K[0], r, M_SENT_TOL
            )
        )
    return out


@lru_cache(maxsize=1)
def _sent_deep():
    from workbench.fracture.specimen_solutions import solve_sent

    return solve_sent(0.6, tip_over_a=1 / 60, far_over_thickness=0.5)


@case("fracture.interaction_sent_deep", stage="fracture", quick=False)
def interaction_sent_deep(**opts) -> list[Check]:
    """SENT a/W = 0.6 (tip a/60, far size B/2): interaction K_I vs Tada (1 %)."""
    r = _sent_deep()
    K = _interaction(r, **opts).at(0.5)
    return [
        _tada_factor_check(
            "interaction K_I / (sigma sqrt(pi a)) at a/W = 0.6", K[0], r, M_SENT_DEEP_TOL
        )
    ]


@case("fracture.interaction_inclined", stage="fracture", quick=True)
def interaction_inclined(**opts) -> list[Check]:
    """Central crack at beta = 30 deg: K_II/K_I by the interaction integral vs tan(beta) at both tips."""
    r = _inclined_cached(30.0, False)
    src = "K_II/K_I = tan(beta) (Anderson 2017, eq. 2.66)"
    out = []
    for tip in (0, 1):
        K = _interaction(r, tip, **opts).at(0.5)
        out.append(
            Check(
                f"K_II/K_I tip {tip}",
                K[1] / K[0],
                math.tan(math.radians(30.0)),
                src,
                M_INCLINED_RATIO_TOL,
                "rel",
            )
        )
    return out


@case("fracture.interaction_domain", stage="fracture", quick=True)
def interaction_domain(**opts) -> list[Check]:
    """SENT a/W = 0.3: K_I from three tubes (1-4, 2-6, 3-10 h) agree within 1 % (domain independence)."""
    r = _sent(0.3, 1 / 40)
    base = {k: v for k, v in opts.items() if k != "tube"}
    ks = [_interaction(r, tube=t, **base).at(0.5)[0] for t in M_DOMAINS]
    return [
        Check(
            "max K_I / min K_I - 1 over three domains",
            max(ks) / min(ks) - 1.0,
            M_DOMAIN_TOL,
            "path independence of the interaction integral (Moran & Shih 1987)",
            0.0,
            "le",
        )
    ]


@case("fracture.interaction_vs_extrapolation", stage="fracture", quick=True)
def interaction_vs_extrapolation(**opts) -> list[Check]:
    """SENT a/W = 0.3 and the inclined crack: interaction and extrapolation K agree within 2 %."""
    s = _sent(0.3, 1 / 40)
    i = _inclined_cached(30.0, False)
    k_s = _interaction(s, **opts).at(0.5)
    k_i = _interaction(i, **opts).at(0.5)
    src = "displacement extrapolation on the same mesh (workbench.fracture.sif)"
    return [
        Check("SENT K_I (MPa sqrt m)", k_s[0] / 1e6, s.K[0] / 1e6, src, M_VS_EXTRAPOLATION_TOL),
        Check("inclined K_I (MPa sqrt m)", k_i[0] / 1e6, i.K[0] / 1e6, src, M_VS_EXTRAPOLATION_TOL),
        Check(
            "inclined K_II (MPa sqrt m)",
            k_i[1] / 1e6,
            i.K[1] / 1e6,
            src,
            3 * M_VS_EXTRAPOLATION_TOL,  # extrapolation's K_II is +2.4 % high itself
        ),
    ]


@case("fracture.interaction_penny", stage="fracture", quick=False)
def interaction_penny(**opts) -> list[Check]:
    """Penny crack (a/30): interaction front-mean K_I vs Sneddon within 1.5 % and uniform within 1.5 %."""
    import numpy as np

    r = _penny("interaction", _m_opts(opts))
    s = r.sif[0]
    mean = float(np.nanmean(s.K_I))
    max_deviation = float(np.nanmax(np.abs(s.K_I - mean)) / mean)
    return _sneddon_checks(mean, r, max_deviation, M_PENNY_TOL, M_PENNY_TOL)


@case("fracture.interaction_surface", stage="fracture", quick=False)
def interaction_surface(**opts) -> list[Check]:
    """Semicircular surface crack: interaction K_I at the deepest point and at phi = 10 deg vs Newman-Raju (3 %)."""
    return _newman_raju_checks(
        _surface_crack("interaction", _m_opts(opts)),
        M_SURFACE_TOL,
        "K_I at phi = 10 deg (MPa sqrt m)",
        NEWMAN_RAJU_SOURCE,
    )
