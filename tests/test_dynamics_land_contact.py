"""The cage on its land: where the guide film ends, the Hertz contact beyond, its friction.

Hand formulas here, not the model's own functions: the film limit eps_max = 1 - Lambda sigma/C
(Hamrock, Schmid & Jacobson 2004, sec. 8.7), Palmgren's line-contact stiffness
delta_mm = 3.84e-5 Q^0.9 / l_mm^0.8 scaled by the contact moduli (Harris & Kotzalas 2007,
eq. 6.54; Johnson 1985, eq. 4.21), and Coulomb friction mu Q at the bore radius.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from workbench.config import n1013
from workbench.dynamics.flexible import cage_body_from_reduced
from workbench.dynamics.model import BearingModel
from workbench.errors import ConfigError
from workbench.testing import SyntheticRingCage


def _cfg(**dyn):
    cfg = n1013()
    return dataclasses.replace(cfg, dynamics=dataclasses.replace(cfg.dynamics, **dyn))


def _flexible(cfg):
    body = cage_body_from_reduced(SyntheticRingCage(cfg, n_pairs=4), cfg.cage.pocket_walls)
    return BearingModel.from_config(cfg, cage=body)


def _state(model, ecc_ratio, e_dot=0.0):
    """Quasi-static state with the cage at ecc_ratio C from the inner ring, moving radially."""
    y, _ = model.quasi_static_state()
    lay = model.layout
    u = np.array([0.6, -0.8])
    C = model.laws.guide_clearance
    y[lay.pos("cage")][:2] = y[lay.pos("inner")] + ecc_ratio * C * u
    y[lay.vel("cage")][:2] = y[lay.vel("inner")] + e_dot * u
    return y, u


def _e_star(E1, nu1, E2, nu2):
    return 1.0 / ((1 - nu1**2) / E1 + (1 - nu2**2) / E2)


def test_film_ends_at_the_full_film_limit_of_the_roughness():
    cfg = n1013()
    opts, C_um = cfg.dynamics, cfg.cage.guide_clearance_mm * 1e3
    m = BearingModel.from_config(cfg)
    sigma = math.sqrt(opts.guide_roughness_cage_um**2 + opts.guide_roughness_land_um**2)
    assert m.laws.guide_eps_max == pytest.approx(1.0 - 3.0 * sigma / C_um, rel=1e-12)
    assert 0.945 < m.laws.guide_eps_max < 0.955  # 2.5 um of film on the 50 um guide clearance
    rough = BearingModel.from_config(_cfg(guide_roughness_cage_um=2.0))
    assert rough.laws.guide_eps_max < m.laws.guide_eps_max
    land = BearingModel.from_config(_cfg(guide_roughness_land_um=1.0))
    assert land.laws.guide_eps_max < m.laws.guide_eps_max
    mixed = BearingModel.from_config(_cfg(guide_film_parameter_min=1.0))  # Lambda = 1
    assert mixed.laws.guide_eps_max == pytest.approx(1.0 - sigma / C_um, rel=1e-12)


def test_land_stiffness_is_palmgren_per_land_scaled_to_brass_on_steel():
    cfg = n1013()
    m = BearingModel.from_config(cfg)
    l_mm = cfg.cage.side_beam_thickness_mm  # one land = one side beam's width
    K_mm = (l_mm**0.8 / 3.84e-5) ** (1 / 0.9)  # N/mm^(10/9), steel on steel
    K_si = K_mm * 1e3 ** (10 / 9)
    r, c = cfg.ring_material, cfg.cage_material
    ratio = _e_star(r.E, r.nu, c.E, c.nu) / _e_star(2.07e11, 0.3, 2.07e11, 0.3)
    assert m.laws.n_lands == 2
    assert m.laws.K_guide == pytest.approx(2 * K_si * ratio, rel=1e-12)
    assert m.laws.guide_exponent == pytest.approx(10 / 9)
    # the former closure is still there when asked for: linear, no friction
    p = BearingModel.from_config(_cfg(guide_contact="penalty"))
    assert (p.laws.guide_eps_max, p.laws.K_guide, p.laws.guide_exponent, p.laws.mu_guide) == (
        0.95,
        1.0e8,
        1.0,
        0.0,
    )


def test_contact_force_beyond_the_film_is_hertz_and_continuous():
    cfg = _cfg(guide_contact_friction=0.0)
    m = BearingModel.from_config(cfg)
    L, C = m.laws, m.laws.guide_clearance
    eps_max = L.guide_eps_max
    # continuous where the film ends
    y_lo, u = _state(m, eps_max * (1 - 1e-10))
    y_hi, _ = _state(m, eps_max * (1 + 1e-10))
    F_lo, _, _ = m._guide(0.0, y_lo)
    F_hi, _, _ = m._guide(0.0, y_hi)
    assert np.allclose(F_lo, F_hi, rtol=1e-6)
    # 1 um into the contact: the film is frozen at eps_max, the contact adds K delta^(10/9)
    delta = 1e-6
    y_in, _ = _state(m, eps_max + delta / C)
    F_in, _, _ = m._guide(0.0, y_in)
    extra_radial = (F_in - F_hi) @ u
    assert extra_radial == pytest.approx(-L.K_guide * delta ** (10 / 9), rel=1e-4)
    # a few tens of newtons per micrometre: the bore on its lands, not an arbitrary penalty
    assert 1e7 < L.K_guide * delta ** (10 / 9) / delta < 1e9
    # the penalty closure of the same state is a different force (the option moves the answer)
    p = BearingModel.from_config(_cfg(guide_contact="penalty"))
    F_p, _, _ = p._guide(0.0, y_in)
    assert not np.allclose(F_p, F_in, rtol=1e-3)


def test_land_friction_turns_the_slower_cage_forward():
    mu = 0.1
    m0 = BearingModel.from_config(_cfg(guide_contact_friction=0.0))
    m1 = BearingModel.from_config(_cfg(guide_contact_friction=mu))
    L, C = m1.laws, m1.laws.guide_clearance
    delta = 2e-6
    y, u = _state(m1, L.guide_eps_max + delta / C)
    F0, M0, _ = m0._guide(0.0, y)
    F1, M1, _ = m1._guide(0.0, y)
    Q = L.K_guide * delta ** (10 / 9)
    R = L.guide_radius + C
    w_i, w_c = m1.inner_omega(0.0), y[m1.layout.vel("cage")][2]
    assert w_i > w_c  # the cage runs at about 0.43 of the ring
    assert M1 - M0 == pytest.approx(mu * Q * R, rel=1e-6)  # gross sliding: tanh = 1
    dF = F1 - F0
    assert dF @ u == pytest.approx(0.0, abs=1e-9 * Q)  # tangential only
    assert np.hypot(*dF) == pytest.approx(mu * Q, rel=1e-6)
    # its line of action: the torque of dF about the cage centre at the contact point
    # (-R u from the centre) is +mu Q R, counter-clockwise like the ring
    r = -R * u
    assert r[0] * dF[1] - r[1] * dF[0] == pytest.approx(mu * Q * R, rel=1e-6)


@pytest.mark.parametrize("friction", [0.0, 0.1])
def test_kernel_applies_the_same_land_contact_to_body_and_modes(friction):
    model = _flexible(_cfg(guide_contact_friction=friction))
    if model.compiled is None:
        pytest.skip("numba not available")
    L, C = model.laws, model.laws.guide_clearance
    y, _ = _state(model, L.guide_eps_max + 3e-6 / C, e_dot=-1e-3)
    ref, info = model.evaluate(0.0, y, details=True)
    got = model.compiled.rhs(0.0, y)
    assert np.allclose(got, ref, rtol=1e-9, atol=1e-9 * np.abs(ref).max())
    # the patch forces carry the contact (and its friction): they sum to the body's force
    patches = info["guide_patch_forces"]
    th = y[model.layout.pos("cage")][2]
    rot = np.array([[math.cos(th), -math.sin(th)], [math.sin(th), math.cos(th)]])
    F, _, _ = model._guide(0.0, y)
    assert np.allclose(rot @ patches.sum(axis=0), F, rtol=1e-9)


def test_a_film_limit_beyond_the_clearance_is_refused():
    with pytest.raises(ConfigError, match="guide_film_parameter_min"):
        BearingModel.from_config(_cfg(guide_roughness_cage_um=100.0))
