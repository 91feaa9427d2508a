"""The discriminating-experiment scripts of issue 12: realisations and the tornado chart, on a
synthetic case runner (no mesh, no dynamics: seconds)."""

from __future__ import annotations

import importlib.util
import json
import sys
from pathlib import Path

import numpy as np
import pytest

REPO = Path(__file__).resolve().parents[1]


def _script(name):
    spec = importlib.util.spec_from_file_location(f"_study_{name}", REPO / "studies" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod
    spec.loader.exec_module(mod)
    return mod


def test_realisation_band_closed_form():
    rz = _script("realisations")
    b = rz.band([1.0, 2.0, 3.0, 4.0, 5.0], paper=4.9)
    # linear-interpolated percentiles of 1..5: 1 + 0.05 * 4 = 1.2 and 1 + 0.95 * 4 = 4.8
    assert b["band_mpa"] == pytest.approx([1.2, 4.8], abs=1e-12)
    assert b["median_mpa"] == 3.0 and b["paper_inside"] is False
    assert rz.band([1.0, 2.0, 3.0, 4.0, 5.0], paper=4.7)["paper_inside"] is True
    assert rz.band([2.0, 3.0], paper=None)["paper_inside"] is None


def test_realisations_run_every_case_per_seed_and_band_it(tmp_path, monkeypatch):
    rz = _script("realisations")
    from workbench.study.pipeline import case_key

    seen = []

    def fake_run(study, results_root, jobs):
        seen.append(study)
        rows = []
        for c in study.cases:
            d = c.config.dynamics
            depth = c.config.cracks[0].depth_mm
            # a statistic that rises with depth and scatters with the seed
            value = 50 * depth + d.realisation_seed
            paper = {1.88: 107.04}.get(depth)
            rows.append(
                {
                    "label": c.label,
                    "params": c.params,
                    "status": "ok",
                    "reason": "",
                    "value_mpa": value,
                    "ci95_mpa": [value - 1, value + 1],
                    "statistic": study.settings.statistic,
                    "paper_mpa": paper,
                }
            )
        return rows

    monkeypatch.setattr(rz, "run_study_cases", fake_run)
    out = rz.realisations(REPO / "studies" / "crack_depth.toml", 5, 1.0, True, tmp_path)
    (study,) = seen
    assert len(study.cases) == 4 * 5 and not study.settings.render
    seeds = [c.config.dynamics.realisation_seed for c in study.cases]
    assert seeds == [0, 1, 2, 3, 4] * 4
    assert {c.config.dynamics.initial_orbit_perturbation_urad for c in study.cases} == {1.0}
    # the seed enters the case keys: each realisation is its own dynamics run
    assert len({case_key(c, study.settings) for c in study.cases}) == 20
    c188 = out["cases"]["1.88 mm"]
    assert c188["band_mpa"] == pytest.approx([94.2, 97.8], abs=1e-9)  # 94 + 0..4, 5-95 %
    assert c188["paper_inside"] is False and out["cases"]["0.47 mm"]["paper_inside"] is None
    on_disk = json.loads((Path(out["results_dir"]) / "realisations.json").read_text())
    assert on_disk["cases"]["1.88 mm"]["values_mpa"] == [94.0, 95.0, 96.0, 97.0, 98.0]
    # --cases: only the named cases
    out = rz.realisations(
        REPO / "studies" / "crack_depth.toml", 3, 1.0, True, tmp_path, 1, ["1.88 mm"]
    )
    assert list(out["cases"]) == ["1.88 mm"] and len(seen[-1].cases) == 3
    from workbench.errors import ConfigError

    with pytest.raises(ConfigError):
        rz.realisations(REPO / "studies" / "crack_depth.toml", 3, 1.0, True, tmp_path, 1, ["2 mm"])


def test_tornado_varies_one_parameter_at_a_time_and_ranks(tmp_path, monkeypatch):
    tn = _script("tornado")
    from workbench.config import n1013

    cfg0 = n1013()
    cp0 = (cfg0.cage.pocket_width_mm - cfg0.bearing.roller_diameter_mm) / 2
    seen = []

    def fake_run(study, results_root, jobs):
        seen.append(study)
        rows = []
        for c in study.cases:
            cfg = c.config
            cp = (cfg.cage.pocket_width_mm - cfg.bearing.roller_diameter_mm) / 2
            # synthetic response: strong in the pocket clearance, weak in the damping, a step
            # for the traction law, nothing else
            value = (
                100.0
                + 200.0 * (cp - cp0)
                - 50.0 * (cfg.dynamics.modal_damping_ratio - 0.02)
                + (7.0 if cfg.dynamics.traction_law == "ehl" else 0.0)
            )
            rows.append(
                {
                    "label": c.label,
                    "params": c.params,
                    "status": "ok",
                    "reason": "",
                    "value_mpa": value,
                    "ci95_mpa": [value - 0.5, value + 0.5],
                    "statistic": study.settings.statistic,
                    "paper_mpa": None,
                }
            )
        return rows

    monkeypatch.setattr(tn, "run_study_cases", fake_run)
    out = tn.tornado(tn.DEFAULT_CONFIG, quick=True, results_root=tmp_path)
    (study,) = seen
    labels = [c.label for c in study.cases]
    # baseline + 2 per number (5) + 1 per choice (2): the choices' low is the baseline
    assert labels[0] == "baseline" and len(labels) == 1 + 5 * 2 + 2
    by = {c.label: c.config for c in study.cases}
    # one parameter at a time: pocket clearance +-20 % of Cp, i.e. pocket width Dw + 2 Cp (1 +- 0.2)
    lo, hi = by["pocket clearance Cp low"], by["pocket clearance Cp high"]
    assert lo.cage.pocket_width_mm == pytest.approx(cfg0.bearing.roller_diameter_mm + 2 * cp0 * 0.8)
    assert hi.cage.pocket_width_mm == pytest.approx(cfg0.bearing.roller_diameter_mm + 2 * cp0 * 1.2)
    assert lo.dynamics == by["baseline"].dynamics
    g = by["guide clearance high"].cage
    assert (g.inner_diameter_mm - g.guide_land_diameter_mm) / 2 == pytest.approx(
        1.2 * cfg0.cage.guide_clearance_mm
    )
    assert by["modal damping ratio low"].dynamics.modal_damping_ratio == pytest.approx(0.016)
    assert by["traction law (STEP / EHL) high"].dynamics.traction_law == "ehl"
    assert out["baseline_mpa"] == pytest.approx(100.0)
    p = out["parameters"]
    assert p["pocket clearance Cp"]["swing_mpa"] == pytest.approx(200.0 * 0.4 * cp0)
    assert p["traction law (STEP / EHL)"]["low_mpa"] == pytest.approx(100.0)
    assert p["traction law (STEP / EHL)"]["swing_mpa"] == pytest.approx(7.0)
    assert p["modal damping ratio"]["swing_mpa"] == pytest.approx(50.0 * 0.4 * 0.02)
    assert out["ranking"][:3] == [
        "pocket clearance Cp",
        "traction law (STEP / EHL)",
        "modal damping ratio",
    ]
    assert p["drag coefficient Cd"]["swing_mpa"] == pytest.approx(0.0, abs=1e-12)
    # CI half-widths 0.5: a swing must exceed 0.5 sqrt(2) = 0.71 MPa to be resolved
    assert p["traction law (STEP / EHL)"]["swing_resolved"] is True
    assert p["modal damping ratio"]["swing_resolved"] is False  # 0.4 MPa
    assert p["drag coefficient Cd"]["swing_resolved"] is False
    assert tn.swing_resolved(1.0, 2.0, None, [1, 2]) is None
    folder = Path(out["results_dir"])
    assert (folder / "tornado.png").stat().st_size > 0
    assert json.loads((folder / "tornado.json").read_text())["ranking"] == out["ranking"]


def test_tornado_refuses_a_bad_parameter(tmp_path):
    tn = _script("tornado")
    from workbench.config import n1013
    from workbench.errors import ConfigError

    cfg = n1013()
    with pytest.raises(ConfigError):
        tn.parameter_variants(cfg, {"path": "dynamics.traction_law"}, 0.2)  # a choice, no values
    with pytest.raises(ConfigError):
        tn.parameter_variants(cfg, {"path": "dynamics.traction_law", "values": ["ehl", "x"]}, 0.2)
    d, lo, hi = tn.parameter_variants(cfg, {"path": "dynamics.drag_coefficient"}, 0.2)
    assert (lo, hi) == pytest.approx((0.8 * d, 1.2 * d))
    assert np.isfinite(lo)
