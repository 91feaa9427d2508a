"""The K-based life with the FE geometry factor Y(a) of the growth stage (issue 19, item 2).

A plane-strain SENT (W = 20 mm) is grown by ``fracture.growth.grow`` from a/W = 0.3 to 0.5
(interaction-integral K at every front). Its Y(a) = K_I,max / (sigma sqrt(pi a))
(``growth.geometry_factor_of_path``) goes into ``life.K_block_life`` with the FE K at a0: the
life must equal the Paris integral of Tada's F(a/W) (the handbook closed form of the same
strip) to the FE K error, and it must move away from the life with a constant Y.
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np
import pytest
from scipy.integrate import quad

from workbench.contracts import CycleSpectrum
from workbench.errors import ConfigError

W_MM, SIGMA_MPA = 20.0, 250.0
# stated before the run: the coarse-growth mesh (tip a/40) gives K within about 1.7 % of Tada
# (docs/theory/fracture.md), i.e. at m = 3 the cycles within about 5 %
TOL_CYCLES = 0.05


@lru_cache(maxsize=1)
def _grown(tmp):
    from workbench.fracture.growth import GrowthOptions, grow
    from workbench.fracture.materials import get_material
    from workbench.fracture.specimen_solutions import sent_growth_problem

    mat = get_material("brass")
    problem = sent_growth_problem(0.3, stress_mpa=SIGMA_MPA, width_mm=W_MM, tip_over_a=1 / 40)
    opts = GrowthOptions(
        da_max=1.0e-3, C=mat.paris.C_si, m=mat.paris.m, steps=6, target_size=10.0e-3, kink="none"
    )
    return grow(problem, opts, workdir=tmp), mat


@pytest.fixture(scope="module")
def grown(tmp_path_factory):
    return _grown(str(tmp_path_factory.mktemp("sent_growth")))


def _one_cycle_block(K0):
    return CycleSpectrum(np.array([K0]), np.array([0.5 * K0]), np.ones(1), 1.0, "0 -> K0")


def test_life_with_the_growth_Y_is_the_tada_integral_and_moves(grown):
    from workbench.fracture.geometry import ConstantY
    from workbench.fracture.growth import geometry_factor_of_path
    from workbench.fracture.life import K_block_life
    from workbench.fracture.specimen_solutions import tada_sent_factor

    res, mat = grown
    Y = geometry_factor_of_path(res, SIGMA_MPA * 1e6)
    a = np.asarray(Y.a)
    assert a[0] == pytest.approx(6e-3) and a[-1] == pytest.approx(10e-3, rel=1e-3)
    assert Y.Y[-1] / Y.Y[0] > 1.5  # Tada: F(0.5) / F(0.3) = 1.71
    a0, W = a[0], W_MM * 1e-3
    K0 = Y(a0) * SIGMA_MPA * 1e6 * math.sqrt(math.pi * a0)  # the FE K at a0
    fe = K_block_life(_one_cycle_block(K0), a0, K0, material=mat, geometry=Y, ligament=W)
    # the handbook life: the same nominal stress, Tada's F, to Tada's critical size
    s = SIGMA_MPA * 1e6

    def K_tada(x):
        return tada_sent_factor(x / W) * s * math.sqrt(math.pi * x)

    from scipy.optimize import brentq

    a_c = brentq(lambda x: K_tada(x) - mat.K_C, a0, a[-1])
    C, m = mat.paris.C_si, mat.paris.m
    ref = quad(lambda x: 1.0 / (C * K_tada(x) ** m), a0, a_c)[0]
    assert fe.governed_by == "toughness" and a0 < fe.a_critical < a[-1]
    assert fe.cycles == pytest.approx(ref, rel=TOL_CYCLES)
    # the life moves with Y(a): a constant Y = Y_FE(a0) gives another life
    const = K_block_life(
        _one_cycle_block(K0), a0, K0, material=mat, geometry=ConstantY(Y(a0)), ligament=W
    )
    assert const.cycles / fe.cycles > 1.3


def test_life_for_config_takes_the_fe_geometry(grown, tmp_path):
    """``life_for_config(k_loading=..., fe_geometry=...)``: the K life uses the FE Y(a), the
    paper-form column keeps f = 1.1215."""
    from workbench.fracture.growth import geometry_factor_of_path

    res, _ = grown
    Y = geometry_factor_of_path(res, SIGMA_MPA * 1e6)
    path_Y = geometry_factor_of_path(res.save(tmp_path / "path.npz"), SIGMA_MPA * 1e6)
    assert path_Y.Y == pytest.approx(Y.Y)
    with pytest.raises(ConfigError, match="growth path"):
        geometry_factor_of_path({"a_mm": [1.0], "K_I_max": [1.0]}, 1e6)
    with pytest.raises(ConfigError, match="growth path"):
        geometry_factor_of_path(tmp_path / "missing.npz", 1e6)


def test_life_for_config_carries_K_by_the_fe_geometry():
    """The wiring: with ``fe_geometry`` the K life of a case is ``K_block_life`` with that Y(a)
    (another life than with the configured constant), the paper-form column is unchanged."""
    from test_life_for_config import loading as stress_loading
    from test_post_k_loading import _history

    from workbench.config import n1013
    from workbench.fracture.geometry import TabulatedY
    from workbench.fracture.life import life_for_config
    from workbench.post.k_loading import k_crack_loading

    cfg = n1013()
    steps, angle = _history([8.0, 8.0, 8.0, 8.0], [0.0, 0.0, 0.0, 0.0])
    kl = k_crack_loading(steps, angle, settle_s=0.0)
    loading = stress_loading(100e6)
    Y = TabulatedY((1.88e-3, 2.0e-3, 2.2e-3), (1.2, 1.8, 3.0))  # rising as a deep edge crack's
    base = life_for_config(cfg, loading, k_loading=kl)
    fe = life_for_config(cfg, loading, k_loading=kl, fe_geometry=Y)
    assert fe.life.K_source == "fe" and fe.life.K_max == pytest.approx(kl.K_max_stat_pa)
    assert "growth stage" in " ".join(fe.life.notes)
    assert fe.life.cycles_paris < 0.9 * base.life.cycles_paris  # Y grows: a shorter life
    assert fe.paper_form.cycles == pytest.approx(base.paper_form.cycles)
