"""Displacement extrapolation against the interaction integral on the cage (issue 19, item 1);
cases in workbench/verify/cases_fracture_methods.py."""

from __future__ import annotations

import numpy as np
import pytest

from workbench.verify.core import assert_case


def test_cage_methods_agree_at_the_coarse_front():
    assert_case("fracture.cage_extrapolation_vs_interaction_coarse")


@pytest.mark.slow
def test_cage_methods_agree_and_the_former_window_fails():
    """Within 3 % at 0.08 / 0.05 / 0.03 mm; the former window [2h, 20h] (measured +3.9 % front
    mean, +4.3 % mid-front at 0.03 mm) fails the same checks."""
    from workbench.verify.cases_fracture_methods import cage_extrapolation_vs_interaction

    assert_case("fracture.cage_extrapolation_vs_interaction")
    former = cage_extrapolation_vs_interaction(
        fronts_mm=(0.03,), exclude_first=True, ligament_fraction=None
    )
    assert not any(c.passed for c in former)


def test_slot_extraction_is_the_former_one():
    """On the paper's slot (the studies' default) the extraction, hence the K history, is the
    former one to the bit: no ligament bound, the first element left out."""
    from workbench.fracture.sif import sif_operator
    from workbench.verify.cases_reduction import coarse_mesh

    mesh, fe, _ = coarse_mesh()
    assert not mesh.crack_fronts[0].sharp
    new = sif_operator(mesh, 0, E=fe.E, nu=fe.nu)
    old = sif_operator(mesh, 0, E=fe.E, nu=fe.nu, exclude_first=True, ligament_fraction=None)
    assert (new.matrix != old.matrix).nnz == 0
    np.testing.assert_array_equal(new.valid, old.valid)


def test_nominal_stress_two_ways_agree_and_the_paper_factor_fails():
    """Strip in tension + bending: the uncracked section's surface stress equals K / (Y sqrt(pi
    a)) with the section's Y (measured -0.5 %); with the paper's constant 1.1215 it does not."""
    from workbench.verify.cases_fracture_methods import nominal_checks

    assert_case("fracture.nominal_stress_two_ways")
    paper = nominal_checks(Y_override=1.1215)
    assert paper[0].passed and not paper[1].passed


def test_section_linearisation_is_exact_for_a_linear_stress():
    from workbench.errors import ConfigError
    from workbench.fracture.geometry import strip_geometry_factor
    from workbench.post.k_loading import linearised_section

    x = np.linspace(0, 2e-3, 9)
    sm, sb = linearised_section(x, 30e6 + 20e6 * (1 - 2 * x / 2e-3), 2e-3)
    assert sm == pytest.approx(30e6) and sb == pytest.approx(20e6)
    # Y of pure tension / pure bending: Tada's F_t, F_b; -> 1.12 for a shallow crack
    assert strip_geometry_factor(1.0, 0.0, 1e-6, 1.0) == pytest.approx(1.1215, rel=1e-3)
    assert strip_geometry_factor(0.0, 1.0, 1e-6, 1.0) == pytest.approx(1.122, rel=1e-3)
    with pytest.raises(ConfigError, match="section"):
        linearised_section(x, np.full_like(x, np.nan), 2e-3)
