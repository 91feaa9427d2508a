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
