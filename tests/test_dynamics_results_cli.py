"""``workbench simulate``: a short rigid-cage run (JSON keys, saved dataset) and bad-input errors."""

import json

import pytest

from workbench.commands.main import main
from workbench.config import n1013, save_toml
from workbench.dynamics.results import SimulationResult

KEYS = ("cage_speed_rpm", "cage_slip", "max_root_stress_mpa", "simulated_s", "wall_s", "steps")


def test_simulate_rigid_short_json(tmp_path, capsys):
    out = tmp_path / "run.nc"
    argv = [
        "simulate",
        "--rigid-cage",
        "--duration",
        "0.0003",
        "--method",
        "bdf",
        "--json",
        "--output",
        str(out),
    ]
    rc = main(argv)
    assert rc == 0
    data = json.loads(capsys.readouterr().out)
    for k in KEYS:
        assert k in data
    assert data["max_root_stress_mpa"] is None  # rigid cage
    assert data["simulated_s"] == pytest.approx(0.0003)
    assert data["steps"] > 0 and data["wall_s"] > 0
    # started from the quasi-static state with the epicyclic cage speed: within 1 % of it
    n_epi = 6000 * (1 - 8 / 82.46) / 2
    assert data["cage_speed_rpm"] == pytest.approx(n_epi, rel=0.01)
    res = SimulationResult.load(out)
    assert res.dataset.attrs["config_hash"] == data["config_hash"]
    assert res.dataset.sizes["roller"] == 25
    for v in ("cage_position", "inner_contact_force", "pocket_force", "guide_force"):
        assert v in res.dataset


def _err(capsys, argv):
    rc = main(argv)
    assert rc == 2
    return capsys.readouterr().err


def test_bad_duration(capsys):
    assert "--duration" in _err(capsys, ["simulate", "--rigid-cage", "--duration", "-1"])
    assert "--duration" in _err(capsys, ["simulate", "--rigid-cage", "--duration", "nan"])


def test_load_beyond_static_capacity(tmp_path, capsys):
    c = n1013()
    c.operating.radial_load_n = 1e6
    save_toml(c, tmp_path / "c.toml")
    err = _err(capsys, ["simulate", str(tmp_path / "c.toml"), "--rigid-cage", "--duration", "1e-4"])
    assert "operating.radial_load_n" in err and "C0r" in err


def test_zero_speed_rejected(tmp_path, capsys):
    c = n1013()
    c.operating.inner_speed_rpm = 0.0
    save_toml(c, tmp_path / "c.toml")
    err = _err(capsys, ["simulate", str(tmp_path / "c.toml"), "--rigid-cage", "--duration", "1e-4"])
    assert "operating.inner_speed_rpm" in err


def test_negative_clearance_rejected(tmp_path, capsys):
    c = n1013()
    c.bearing.radial_clearance_mm = -0.01
    save_toml(c, tmp_path / "c.toml")
    assert "radial_clearance_mm" in _err(
        capsys, ["simulate", str(tmp_path / "c.toml"), "--rigid-cage"]
    )


def test_bad_viscosity_in_toml(tmp_path, capsys):
    c = n1013()
    c.dynamics.oil_viscosity_mpa_s = 0.0
    save_toml(c, tmp_path / "c.toml")
    assert "dynamics.oil_viscosity_mpa_s" in _err(
        capsys, ["simulate", str(tmp_path / "c.toml"), "--rigid-cage"]
    )


def test_bad_rate(capsys):
    assert "output_rate_hz" in _err(capsys, ["simulate", "--rigid-cage", "--rate", "0"])


@pytest.mark.slow
def test_simulate_flexible_coarse_mesh(tmp_path, monkeypatch, capsys):
    """mesh -> FE -> Craig-Bampton -> dynamics through the CLI (about 40 s on 2 cores)."""
    monkeypatch.setenv("WORKBENCH_CACHE", str(tmp_path))
    out = tmp_path / "flex.nc"
    argv = [
        "simulate",
        "--size",
        "2.0",
        "--front-size",
        "0.3",
        "--duration",
        "2e-4",
        "--json",
        "--cache-dir",
        str(tmp_path / "meshes"),
        "--output",
        str(out),
    ]
    assert main(argv) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["rigid_cage"] is False and data["n_modes"] > 20
    # the integrated modes are the configured count (dynamics.max_modes), not the whole basis
    assert data["n_modes_integrated"] == min(data["n_modes"], n1013().dynamics.max_modes)
    assert data["max_root_stress_mpa"] is not None and data["max_root_stress_mpa"] >= 0.0
    res = SimulationResult.load(out)
    for v in ("modal_q", "root_stress", "cage_radial_displacement", "step_root_von_mises"):
        assert v in res.dataset


def test_simulate_flexible_json_root_stress_block(monkeypatch, capsys):
    # the flexible path of the CLI on the synthetic ring cage (no mesh): the root_stress block
    # and the options that reach it
    import workbench.reduction.cache as red_cache
    from workbench.testing import SyntheticRingCage

    monkeypatch.setattr(
        red_cache,
        "reduced_cage_for_config",
        lambda cfg, *a, **k: (None, SyntheticRingCage(cfg, n_pairs=3)),
    )
    base = ["simulate", "--duration", "2e-4", "--json"]
    assert main([*base, "--warmup", "1e-4", "--damping", "0.05"]) == 0
    data = json.loads(capsys.readouterr().out)
    for k in KEYS:
        assert k in data
    rs = data["root_stress"]
    for k in (
        "max_mpa",
        "t_of_max_s",
        "initial_mpa",
        "samples",
        "settle_s",
        "revolutions",
        "per_revolution_max_mpa",
        "median_per_revolution_max_mpa",
    ):
        assert k in rs
    assert rs["settle_s"] == pytest.approx(1e-4) and rs["samples"] >= data["steps"]
    assert rs["max_mpa"] == pytest.approx(data["max_root_stress_mpa"])
    assert rs["max_mpa"] >= rs["initial_mpa"] > 0
    assert main([*base, "--modes-cutoff-hz", "1e-3"]) == 2  # keeps no mode: a clear error
    assert "modes_cutoff_hz" in capsys.readouterr().err
    assert main([*base, "--damping", "1.5"]) == 2
    assert "modal_damping_ratio" in capsys.readouterr().err
