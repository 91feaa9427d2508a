"""The SENT growth use case (``workbench grow specimen sent``): growth vs the Tada integral.

``grow_sent`` grows the edge crack of the single-edge-notched plate in tension of
``workbench specimen sent`` (W = 20 mm, plane strain; ``specimens.sent_growth_problem``) by
``fracture.growth.grow`` at constant amplitude (R = 0, the traction ``stress_mpa`` at the maximum
load) and integrates the Paris law with Tada's F(a/W) between the same crack lengths
(``cycles_reference``). The record is ``GrowthResult.as_dict`` plus ``path_file``,
``cycles_reference``, ``reference``, ``material`` and ``units`` (a public interface).
"""

from __future__ import annotations

from pathlib import Path

SENT_WIDTH_MM = 20.0  # the SENT of ``workbench specimen sent`` (specimens.solve_sent)


def grow_sent(
    a_over_w: float,
    to: float,
    da_mm: float = 0.5,
    steps: int = 60,
    stress_mpa: float = 100.0,
    tip_over_a: float = 1 / 40,
    material: str = "brass",
    kink: str = "mts",
    workdir: str | Path | None = None,
) -> dict:
    """Grow the SENT crack from ``a_over_w`` to ``to`` (crack depth / width); the record."""
    from workbench.fracture.growth import (
        grow,
        growth_workdir,
        material_growth_options,
        paris_cycles_numeric,
    )
    from workbench.fracture.materials import get_material
    from workbench.fracture.specimen_solutions import sent_growth_problem, tada_sent_factor

    mat = get_material(material)
    W = SENT_WIDTH_MM
    problem = sent_growth_problem(a_over_w, stress_mpa, width_mm=W, tip_over_a=tip_over_a)
    opts = material_growth_options(da_mm, steps, mat, kink=kink, target_size=to * W * 1e-3)
    wd = growth_workdir(problem.name + f"_to{to:g}_da{da_mm:g}_{material}_{kink}", workdir)
    res = grow(problem, opts, workdir=wd)
    d = res.as_dict()
    a_end = d["a_mm"][-1] * 1e-3
    n_ref = paris_cycles_numeric(
        lambda a: tada_sent_factor(a / (W * 1e-3)),
        a_over_w * W * 1e-3,
        a_end,
        stress_mpa * 1e6,
        opts.C,
        opts.m,
    )
    d.update(
        {
            "path_file": str(wd / "path.npz"),
            "cycles_reference": n_ref,
            "reference": "Paris law with Tada, Paris & Irwin (2000) p. 52 F(a/W), Simpson rule",
            "material": mat.name,
            "units": {"a": "mm", "K": "MPa*sqrt(m)", "kink": "deg"},
        }
    )
    return d
