"""Static influence coefficients of the crack-root stress."""

from __future__ import annotations

import math

import numpy as np
import pytest

from workbench.errors import ConfigError
from workbench.post.influence import (
    pocket_and_guide_influence,
    root_measures,
    static_root_stress,
    unit_load,
)
from workbench.testing import TwoModeCage


def test_static_root_stress_hand_numbers():
    cage = TwoModeCage()
    f = unit_load(cage, "pocket_0_wall_minus", [0.0, -3.0, 0.0])  # 1 N in -y
    # q0 = 2 * (-1) / 4 = -0.5, q1 = 0: sigma_xx = -50 Pa
    s = static_root_stress(cage, f)
    assert s[0, 0] == pytest.approx(-50.0)
    f2 = unit_load(cage, "pocket_0_wall_plus", [0.0, 1.0, 0.0])
    assert static_root_stress(cage, f2)[0, 0] == pytest.approx(1000.0 * 5.0 / 25.0)
    m = root_measures(cage, s)
    assert m["von_mises"] == pytest.approx(50.0) and m["opening"] == pytest.approx(-50.0)
    inf = pocket_and_guide_influence(cage, 0)
    # the walls sit at -/+ atan(0.004/0.04): the outward circumferential push has a y part cos t,
    # -y on the minus wall (q0 = 2 (-cos t) / 4), +y on the plus wall (q1 = 5 cos t / 25)
    c = math.cos(math.atan2(0.004, 0.04))
    assert inf["pocket_wall_minus"]["opening"] == pytest.approx(-50.0 * c)
    assert inf["pocket_wall_plus"]["opening"] == pytest.approx(200.0 * c)
    # guide: radial (+x) 1 N at guide_0: q = (1/4, 1/25) -> 25 + 40 Pa
    assert inf["guide_radial"]["opening"] == pytest.approx(100 / 4 + 1000 / 25)
    with pytest.raises(ConfigError, match="interface"):
        unit_load(cage, "pocket_9_wall_minus", [1, 0, 0])
    with pytest.raises(ConfigError, match="interface_forces"):
        static_root_stress(cage, np.zeros((2, 3)))


def test_a_dropped_mode_keeps_the_static_stress_in_the_residual():
    # guide_0 radial 1 N: Psi q_s = 100/4 + 1000/25 = 65 Pa with both modes; with mode 1
    # dropped, 25 Pa from the kept mode and 40 Pa from S_res (mode acceleration)
    cage = TwoModeCage()
    f = unit_load(cage, "guide_0", [1.0, 0.0, 0.0])
    one = cage.select(count=1)
    assert one.n_modes == 1
    assert static_root_stress(cage, f)[0, 0] == pytest.approx(65.0)
    assert static_root_stress(one, f)[0, 0] == pytest.approx(65.0)
    assert one.root_stress(np.array([0.25]))[0, 0] == pytest.approx(25.0)  # Psi q alone


@pytest.mark.slow
def test_static_root_stress_equals_the_full_fe_free_body():
    """On the coarse verification cage: the influence of a pocket-wall push equals the full-FE
    inertia-relief static solve at the root elements."""
    from workbench.reduction.interfaces import find_interfaces
    from workbench.reduction.statics import patch_load_vector
    from workbench.verify.cases_reduction import coarse_free_body, coarse_mesh, coarse_reduced

    red = coarse_reduced()
    mesh, fe, cfg = coarse_mesh()
    name = f"pocket_{cfg.cracks[0].pocket}_wall_plus"
    x, y, _ = red.interface_positions[list(red.interface_names).index(name)]
    th = math.atan2(y, x)
    f = unit_load(red, name, [-math.sin(th), math.cos(th), 0.0])
    F = patch_load_vector(find_interfaces(mesh, cfg.reduction), f, fe.n_dofs)
    s_full = fe.element_stress(coarse_free_body().solve(F[:, None])[:, 0])[red.root_element_ids]
    s = static_root_stress(red, f)
    assert np.linalg.norm(s - s_full) / np.linalg.norm(s_full) < 1e-6
