"""Verification cases of the crack-growth loop (``workbench.fracture.growth``).

The SENT grown at constant amplitude against the Paris integral of Tada's
F(a/W); the first kink of an inclined crack against the MTS closed form; a
penny crack that must stay circular. Tolerances are the growth loop's acceptance criteria
(docs/theory/fracture.md, "Crack growth with remeshing"); the values computed in the last
full run are in docs/verification.md.
"""

from __future__ import annotations

import math
from functools import lru_cache

from workbench.verify.core import Check, case

SENT_CYCLES_TOL = 0.03  # acceptance criteria of the growth loop (docs/theory/fracture.md)
KINK_TOL_DEG = 2.0
PENNY_ASPECT_TOL = 0.02  # max/min radius - 1 after five steps


def _paris():
    from workbench.fracture.materials import get_material

    mat = get_material("brass")
    return mat.paris.C_si, mat.paris.m


@lru_cache(maxsize=2)
def _grown_sent(a0: float, a1: float, da_mm: float, tip_over_a: float):
    from workbench.fracture.growth import GrowthOptions, grow
    from workbench.fracture.specimen_solutions import sent_growth_problem

    C, m = _paris()
    p = sent_growth_problem(a0, tip_over_a=tip_over_a)
    opts = GrowthOptions(da_max=da_mm * 1e-3, C=C, m=m, steps=60, target_size=a1 * 20e-3)
    return grow(p, opts)


@case("growth.sent_cycles", stage="fracture", quick=False)
def sent_cycles(a0=0.2, a1=0.5, da_mm=0.5, tip_over_a=1 / 40, **opts) -> list[Check]:
    """SENT grown from a/W = 0.2 to 0.5 (constant amplitude, R = 0): cycles vs the Paris integral of Tada's F."""
    from workbench.fracture.growth import paris_cycles_numeric
    from workbench.fracture.specimen_solutions import tada_sent_factor

    C, m = _paris()
    r = _grown_sent(a0, a1, da_mm, tip_over_a)
    W = 20e-3
    a_end = r.steps[-1].size
    n_ref = paris_cycles_numeric(lambda a: tada_sent_factor(a / W), a0 * W, a_end, 100e6, C, m)
    return [
        Check(
            f"cycles from a/W = {a0} to {a_end / W:.4f}",
            r.cycles[-1],
            n_ref,
            "integral of da / (C (F(a/W) sigma sqrt(pi a))^m), Tada et al. (2000) p. 52",
            SENT_CYCLES_TOL,
            "rel",
        ),
        Check(
            "stop reason is the target size",
            float(r.stop_reason == "target"),
            1.0,
            "loop",
            0.0,
            "abs",
        ),
    ]


@case("growth.inclined_first_kink", stage="fracture", quick=True)
def inclined_first_kink(angle_deg=30.0, **opts) -> list[Check]:
    """Central crack at beta = 30 deg: the loop's first MTS kink at mid-front vs the closed form."""
    import numpy as np

    from workbench.fracture.growth import GrowthOptions, grow
    from workbench.fracture.life import mts_kink_angle
    from workbench.fracture.specimen_solutions import inclined_growth_problem

    C, m = _paris()
    r = grow(
        inclined_growth_problem(angle_deg), GrowthOptions(da_max=0.1e-3, C=C, m=m, steps=0, **opts)
    )
    k = r.steps[0].kink
    mid = float(np.degrees(k[len(k) // 2]))
    b = math.radians(angle_deg)
    ref = math.degrees(mts_kink_angle(math.cos(b) ** 2, math.sin(b) * math.cos(b)))
    return [
        Check(
            "first kink angle at mid-front (deg)",
            mid,
            ref,
            "MTS with K_II/K_I = tan(beta) (Erdogan & Sih 1963)",
            KINK_TOL_DEG,
            "abs",
        )
    ]


@case("growth.penny_circular", stage="fracture", quick=False)
def penny_circular(steps=5, **opts) -> list[Check]:
    """Penny crack under uniform tension grown five steps: the front stays circular (radius max/min within 2 %)."""
    from workbench.fracture.growth import GrowthOptions, fronts_aspect, grow
    from workbench.fracture.specimen_solutions import penny_growth_problem

    C, m = _paris()
    p = penny_growth_problem()
    r = grow(p, GrowthOptions(da_max=0.2e-3, C=C, m=m, steps=steps, **opts))
    last = r.steps[-1]
    grown = last.size - r.steps[0].size
    return [
        Check(
            f"max/min radius - 1 after {len(r.steps) - 1} steps",
            fronts_aspect(last.front, [0.0, 0.0, 0.0]) - 1.0,
            PENNY_ASPECT_TOL,
            "axisymmetry: a penny crack under uniform tension grows as a circle",
            0.0,
            "le",
        ),
        Check(
            "mean radius growth / (steps x da_max)",
            grown / (steps * 0.2e-3),
            0.9,  # stations off the lead advance slightly less (remeshing); value: docs/verification.md
            "uniform K: every station advances about da_max",
            0.0,
            "ge",
        ),
    ]


SURFACE_ASPECT_TOL = 0.05  # acceptance criterion of the growth loop (docs/theory/fracture.md)


@case("growth.surface_aspect", stage="fracture", quick=False)
def surface_aspect(steps=5, da_mm=0.3, **opts) -> list[Check]:
    """Semi-elliptical surface crack (a = 1.5, c = 2.5, t = 10 mm) grown in tension: a/c vs a Newman-Raju integration."""
    from workbench.fracture.growth import GrowthOptions, grow
    from workbench.fracture.specimen_solutions import newman_raju_trajectory, surface_growth_problem

    C, m = _paris()
    p = surface_growth_problem()
    shapes = []
    mesher = p.mesher

    def recording(fronts):
        mesh = mesher(fronts)
        shapes.append((p.shape["a"], p.shape["c"]))
        return mesh

    p.mesher = recording
    grow(p, GrowthOptions(da_max=da_mm * 1e-3, C=C, m=m, steps=steps, **opts))
    a1, c1 = shapes[-1]
    _, c_ref = newman_raju_trajectory(1.5, 2.5, a1, m)
    return [
        Check(
            f"a/c at a = {a1:.3f} mm after {len(shapes) - 1} steps",
            a1 / c1,
            a1 / float(c_ref[-1]),
            "da/dN = C dK_A^m, dc/dN = C dK_C^m with Newman & Raju (1981) K",
            SURFACE_ASPECT_TOL,
            "rel",
        )
    ]
