"""DynamicsOptions: the preset validates, TOML round trip, and each bad value names its field."""

import dataclasses

import pytest

from workbench.config import WorkbenchConfig, load_toml, n1013, save_toml
from workbench.config.dynamics import DynamicsOptions
from workbench.errors import ConfigError


def test_defaults_validate_and_mixture_rules():
    d = n1013().dynamics
    d.validate()
    assert d.mixture_density_kg_m3 == pytest.approx(0.03 * 850 + 0.97 * 1.2)
    assert d.oil_viscosity_pa_s == pytest.approx(13.6e-3)


def test_toml_round_trip_keeps_dynamics(tmp_path):
    c = n1013()
    c.dynamics = dataclasses.replace(
        c.dynamics,
        traction_law="ehl",
        method="cvode",
        guide_contact="penalty",
        guide_contact_stiffness_n_m=2e9,
    )
    save_toml(c, tmp_path / "c.toml")
    assert load_toml(WorkbenchConfig, tmp_path / "c.toml").dynamics == c.dynamics


@pytest.mark.parametrize(
    "field, value",
    [
        ("oil_viscosity_mpa_s", 0.0),
        ("oil_viscosity_mpa_s", -1.0),
        ("v_dynamic_m_s", 0.05),  # below v_static: STEP divides by v_d - v_s
        ("v_static_m_s", 0.0),
        ("mu_static", -0.1),
        ("ehl_a", -0.01),  # mu would jump at zero slip
        ("guide_eps_max", 1.0),
        ("housing_stiffness_n_m", 0.0),
        ("rtol", 1.0),
        ("duration_s", 0.0),
        ("output_rate_hz", float("nan")),
        ("oil_volume_fraction", 1.5),
        ("effective_length_ratio", 0.0),
        ("method", "rk45"),
        ("traction_law", "magic"),
        ("ehl_mu_limit", 0.0),
        ("ehl_initial_slope", -1.0),
        ("ehl_rolling_speed_floor_m_s", 0.0),
        ("guide_contact_stiffness_n_m", -5.0),
        ("guide_contact", "glue"),
        ("guide_roughness_cage_um", -0.1),
        ("guide_roughness_land_um", float("nan")),
        ("guide_film_parameter_min", 0.0),
        ("guide_contact_friction", -0.05),
        ("damping_ramp_um", 0.0),
        ("contact_damping_race_ns_m", -1.0),
    ],
)
def test_bad_values_name_field(field, value):
    opts = dataclasses.replace(DynamicsOptions(), **{field: value})
    with pytest.raises(ConfigError) as info:
        opts.validate()
    assert info.value.field == f"dynamics.{field}", str(info.value)
    assert repr(value) in str(info.value) or str(value) in str(info.value)


@pytest.mark.parametrize(
    "field, value", [("guide_eps_max", 0.9), ("guide_contact_stiffness_n_m", 2e8)]
)
def test_penalty_only_fields_are_refused_under_the_hertz_closure(field, value):
    # they act only with guide_contact = "penalty": under "hertz" a changed value would enter
    # the cache key and the report without changing the answer
    opts = dataclasses.replace(DynamicsOptions(), **{field: value})
    assert opts.guide_contact == "hertz"
    with pytest.raises(ConfigError) as info:
        opts.validate()
    assert info.value.field == f"dynamics.{field}"
    assert "penalty" in str(info.value) and str(value) in str(info.value)
    dataclasses.replace(opts, guide_contact="penalty").validate()  # taken there


def test_bad_value_through_workbench_config():
    c = n1013()
    c.dynamics.oil_viscosity_mpa_s = -2.0
    with pytest.raises(ConfigError) as info:
        c.validate()
    assert info.value.field == "dynamics.oil_viscosity_mpa_s"


def test_unknown_toml_key_rejected(tmp_path):
    (tmp_path / "c.toml").write_text("[dynamics]\nviscosity = 3.0\n")
    with pytest.raises(ConfigError) as info:
        load_toml(WorkbenchConfig, tmp_path / "c.toml")
    assert info.value.field == "dynamics.viscosity"
