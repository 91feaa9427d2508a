"""BearingModel.from_config reads every dynamics option from the config (one source of defaults)."""

from __future__ import annotations

import dataclasses

import pytest

from workbench.config import n1013
from workbench.dynamics.model import BearingModel

# config field -> (new value, function of the model that must equal the new value's SI form)
FIELDS = {
    "contact_damping": ("hunt_crossley", lambda m: m.laws.damping_law),
    "contact_damping_race_ns_m": (123.0, lambda m: m.laws.c_race),
    "contact_damping_pocket_ns_m": (45.0, lambda m: m.laws.c_pocket),
    "damping_ramp_um": (2.0, lambda m: m.laws.damping_ramp_m * 1e6),
    "hunt_crossley_alpha_s_m": (0.3, lambda m: m.laws.hc_alpha),
    "traction_law": ("ehl", lambda m: m.laws.traction_law),
    "ehl_mu_limit": (0.07, lambda m: m.laws.ehl_srr[0]),
    "ehl_initial_slope": (6.0, lambda m: m.laws.ehl_srr[1]),
    "ehl_rolling_speed_floor_m_s": (0.3, lambda m: m.laws.ehl_srr[2]),
    "mu_static": (0.12, lambda m: m.laws.mu_s),
    "mu_dynamic": (0.04, lambda m: m.laws.mu_d),
    "v_static_m_s": (0.2, lambda m: m.laws.v_s),
    "v_dynamic_m_s": (2.0, lambda m: m.laws.v_d),
    "oil_viscosity_mpa_s": (20.0, lambda m: m.laws.eta * 1e3),
    "guide_contact": ("penalty", lambda m: m.laws.guide_exponent == 1.0),
    "guide_contact_friction": (0.2, lambda m: m.laws.mu_guide),
    "guide_contact_damping_ns_m": (300.0, lambda m: m.laws.c_guide),
    "drag_coefficient": (1.2, lambda m: m.laws.drag_cd),
    "housing_stiffness_n_m": (4e8, lambda m: m.support_stiffness),
    "housing_damping_ns_m": (1e3, lambda m: m.support_damping),
}


@pytest.mark.parametrize("name", list(FIELDS))
def test_every_option_reaches_the_model(name):
    value, read = FIELDS[name]
    cfg = n1013()
    base = read(BearingModel.from_config(cfg))
    cfg = dataclasses.replace(cfg, dynamics=dataclasses.replace(cfg.dynamics, **{name: value}))
    cfg.dynamics.validate()
    got = read(BearingModel.from_config(cfg))
    if name == "guide_contact":
        assert got and not base
        return
    assert got == pytest.approx(value) if isinstance(value, float) else got == value
    assert got != base


# read by the former closure only (dynamics.guide_contact = "penalty")
PENALTY_FIELDS = {
    "guide_eps_max": (0.9, lambda m: m.laws.guide_eps_max),
    "guide_contact_stiffness_n_m": (2e8, lambda m: m.laws.K_guide),
}


@pytest.mark.parametrize("name", list(PENALTY_FIELDS))
def test_penalty_closure_options_reach_the_model(name):
    value, read = PENALTY_FIELDS[name]
    cfg = n1013()
    cfg = dataclasses.replace(
        cfg, dynamics=dataclasses.replace(cfg.dynamics, guide_contact="penalty")
    )
    base = read(BearingModel.from_config(cfg))
    cfg = dataclasses.replace(cfg, dynamics=dataclasses.replace(cfg.dynamics, **{name: value}))
    got = read(BearingModel.from_config(cfg))
    assert got == pytest.approx(value) and got != base


def test_derived_options_reach_the_model():
    cfg = n1013()
    opts = cfg.dynamics
    m = BearingModel.from_config(cfg)
    # the config's values, not restated fallbacks (effective length 0.9 l, mixture rules)
    assert m.roller_length == pytest.approx(0.9 * cfg.bearing.roller_length_mm * 1e-3)
    assert m.laws.drag_density == opts.mixture_density_kg_m3
    assert m.laws.eta_mixture == opts.mixture_viscosity_pa_s
    off = dataclasses.replace(
        cfg, dynamics=dataclasses.replace(opts, drag_law="none", gravity=False)
    )
    m_off = BearingModel.from_config(off)
    assert m_off.laws.drag is False and not m_off.gravity.any()
    iso = dataclasses.replace(
        cfg, dynamics=dataclasses.replace(opts, contact_stiffness="iso_ts16281")
    )
    assert BearingModel.from_config(iso).laws.K_inner != m.laws.K_inner
