"""The dynamics reads the config once, into its SI parameter record (dynamics.parameters)."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from workbench.config import n1013
from workbench.dynamics.flexible import rigid_cage_body
from workbench.dynamics.model import BearingModel
from workbench.dynamics.parameters import dynamics_parameters
from workbench.dynamics.results import SimulationResult
from workbench.errors import ConfigError

DYNAMICS = Path(__file__).resolve().parents[1] / "workbench" / "dynamics"


def _with(cfg, section: str, **changes):
    return dataclasses.replace(
        cfg, **{section: dataclasses.replace(getattr(cfg, section), **changes)}
    )


def test_the_record_holds_the_config_in_si():
    cfg = n1013()
    p = dynamics_parameters(cfg)
    assert p.guide_clearance == pytest.approx(cfg.cage.guide_clearance_mm * 1e-3, rel=1e-15)
    assert p.roller_diameter == pytest.approx(cfg.bearing.roller_diameter_mm * 1e-3, rel=1e-15)
    assert p.pitch_radius == pytest.approx(cfg.bearing.pitch_diameter_mm * 0.5e-3, rel=1e-15)
    assert p.inner_speed == pytest.approx(cfg.operating.inner_speed_rpm * math.pi / 30, rel=1e-15)
    assert p.load.tolist() == [0.0, -cfg.operating.radial_load_n]
    assert p.cage.n_pockets == cfg.bearing.n_rollers
    assert p.cage.pocket_half_width == pytest.approx(cfg.cage.pocket_width_mm * 0.5e-3)
    assert p.modal_damping_ratio == cfg.dynamics.modal_damping_ratio
    assert (p.run.duration_s, p.run.method, p.run.rtol) == (
        cfg.dynamics.duration_s,
        cfg.dynamics.method,
        cfg.dynamics.rtol,
    )
    shaken = _with(cfg, "dynamics", initial_orbit_perturbation_urad=3.0, realisation_seed=7)
    assert dynamics_parameters(shaken).run.orbit_perturbation_rad == pytest.approx(3e-6)
    assert dynamics_parameters(shaken).run.realisation_seed == 7


def test_the_guide_clearance_reaches_the_law_the_model_and_the_result_from_the_record():
    cfg = n1013()
    # the clearance is (bore - land diameter) / 2: a land smaller by 2 C doubles it
    c = cfg.cage
    wide = _with(cfg, "cage", guide_land_diameter_mm=c.inner_diameter_mm - 4 * c.guide_clearance_mm)
    p, q = dynamics_parameters(cfg), dynamics_parameters(wide)
    assert q.guide_clearance == pytest.approx(2 * p.guide_clearance, rel=1e-9)
    # the film limit eps_max = 1 - h_lim / C moves with C (the guide law's input)
    assert (1 - q.laws.guide_eps_max) == pytest.approx((1 - p.laws.guide_eps_max) / 2, rel=1e-9)
    model = BearingModel.from_parameters(q)
    assert model.laws.guide_clearance == q.guide_clearance
    t = np.array([0.0, 1.0])
    arrays = dict(
        cage_speed=np.full(2, 100.0),
        cage_position=np.zeros((2, 2)),
        inner_position=np.zeros((2, 2)),
        roller_orbit_speed=np.full((2, 25), 100.0),
        roller_spin_speed=np.full((2, 25), -1000.0),
    )
    ds = SimulationResult.from_arrays(t, arrays, cfg=wide).dataset
    assert ds.attrs["guide_clearance_m"] == q.guide_clearance


def test_from_config_is_from_parameters_of_the_record():
    cfg = n1013()
    a = BearingModel.from_config(cfg)
    b = BearingModel.from_parameters(dynamics_parameters(cfg))
    for f in dataclasses.fields(BearingModel):
        if f.name in ("laws", "cage"):
            continue
        assert np.array_equal(getattr(a, f.name), getattr(b, f.name)), f.name
    assert a.laws == b.laws
    assert a.cage.mass == b.cage.mass and np.array_equal(
        a.cage.wall_normal["plus"], b.cage.wall_normal["plus"]
    )


def test_a_model_that_switches_a_law_off_leaves_the_record_alone():
    p = dynamics_parameters(n1013())
    model = BearingModel.from_parameters(p)
    model.laws.traction = False
    assert p.laws.traction is True
    assert BearingModel.from_parameters(p).laws.traction is True


def test_the_rigid_cage_takes_numbers():
    # a square of pockets on a unit pitch circle with parallel walls 0.1 m off the centre line
    body = rigid_cage_body(4, 1.0, 0.1, "parallel", 2.0, 3.0)
    assert body.mass == 2.0 and body.inertia == 3.0
    assert np.allclose(body.pocket_centre, [[1, 0], [0, 1], [-1, 0], [0, -1]], atol=1e-15)
    assert np.allclose(body.wall_positions["plus"][0], [1.0, 0.1])
    with pytest.raises(ConfigError, match="pocket_walls"):
        rigid_cage_body(4, 1.0, 0.1, "curved", 2.0, 3.0)


def test_the_config_stops_at_the_door():
    # the guide clearance is converted from mm once, in parameters.py; the laws and the
    # bodies take no config
    hits = [
        f"{p.name}:{i}"
        for p in sorted(DYNAMICS.rglob("*.py"))
        for i, line in enumerate(p.read_text().splitlines(), 1)
        if "guide_clearance_mm *" in line
    ]
    assert len(hits) == 1 and hits[0].startswith("parameters.py:"), hits
    for path in sorted((DYNAMICS / "laws").glob("*.py")) + [DYNAMICS / "flexible.py"]:
        assert "cfg" not in path.read_text(), path.name
    # simulate takes every option from the record, none from cfg.dynamics
    assert "cfg.dynamics." not in (DYNAMICS / "simulate.py").read_text().replace(
        "``cfg.dynamics", ""
    )
