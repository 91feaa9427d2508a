"""Whether a front's elements can support a K method (warnings, not refusals)."""

from __future__ import annotations

# Default extrapolation window (workbench.fracture.sif: r in [2h, 20h] behind the front) and the
# fewest front stations across a slab the interaction integral was seen to need (issue 21:
# SENT a/W 0.6 at --tip-over-a 0.05, three stations across its 1 mm slab, K_I -17.9 % against
# Tada's F).
EXTRAPOLATION_WINDOW_ELEMENTS = 20
MIN_STATIONS_PER_SLAB = 4


def front_discretisation_warnings(
    method: str, tip_over_a: float, a_mm: float | None = None, slab_mm: float | None = None
) -> list[str]:
    """Warnings when the front's elements cannot support the K method (empty when they can).

    extrapolation: the fit window reaches r = 20 h = 20 tip_over_a a; past a/2 the near-tip
    field K / sqrt(2 pi r) no longer describes the displacements (the window then samples the
    crack's far field). interaction: a slab of thickness B along the front holds about
    B / h + 1 stations; with fewer than 4 the domain integral across the slab is not resolved.
    """
    out = []
    reach = EXTRAPOLATION_WINDOW_ELEMENTS * tip_over_a
    if method == "extrapolation" and reach > 0.5:
        out.append(
            f"the extrapolation window reaches r = {EXTRAPOLATION_WINDOW_ELEMENTS} h ="
            f" {reach:.3g} a, past a/2 where the near-tip field holds; use --tip-over-a <="
            f" {0.5 / EXTRAPOLATION_WINDOW_ELEMENTS:g}"
        )
    if method == "interaction" and a_mm and slab_mm:
        h = tip_over_a * a_mm
        stations = slab_mm / h + 1
        if stations < MIN_STATIONS_PER_SLAB:
            out.append(
                f"about {stations:.1f} front stations across the {slab_mm:g} mm slab (element"
                f" {h:.3g} mm): the interaction integral needs >= {MIN_STATIONS_PER_SLAB} (3"
                f" stations measured -17.9 % on the SENT); use --tip-over-a <="
                f" {slab_mm / (MIN_STATIONS_PER_SLAB - 1) / a_mm:.3g}"
            )
    return out
