"""``study.realisations``: each case run N times from perturbed starts, the range over the runs
beside the CI over revolutions (issue 21: a chaotic quantity's spread over realisations)."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

import pytest

from workbench.errors import ConfigError
from workbench.study.report import (
    REALISATIONS_NOT_MEASURED,
    headline_table,
    realisation_spread,
    summary_json,
    table_rows,
    write_tables,
)
from workbench.study.result import CaseResult, CrackLoadingSummary
from workbench.study.study import REALISATION_PERTURBATION_URAD, study_from_dict

ROOT = Path(__file__).resolve().parents[1]


def _study(**settings):
    return study_from_dict(
        {
            "study": {
                "name": "runs",
                "parameter": "cracks[0].depth_mm",
                "values": [0.47, 1.88],
                **settings,
            }
        }
    )


def test_each_case_is_realised_with_its_own_seed_and_key():
    from workbench.study.pipeline import case_key

    study = _study(realisations=3)
    assert len(study.cases) == 6
    base = [c for c in study.cases if c.realisation_of is None]
    runs = [c for c in study.cases if c.realisation_of is not None]
    assert [c.index for c in base] == [0, 1] and len(runs) == 4
    assert {(c.realisation_of, c.config.dynamics.realisation_seed) for c in runs} == {
        (0, 1),
        (0, 2),
        (1, 1),
        (1, 2),
    }
    for c in runs:
        assert c.config.dynamics.initial_orbit_perturbation_urad == REALISATION_PERTURBATION_URAD
        assert (
            c.config.cracks[0].depth_mm == study.cases[c.realisation_of].config.cracks[0].depth_mm
        )
    assert base[0].config.dynamics.realisation_seed is None  # realisation 0: the case itself
    # every run is its own case: its own folder and its own cache key (the seed enters it)
    assert len({c.case_id for c in study.cases}) == 6
    assert len({case_key(c, study.settings) for c in study.cases}) == 6


def test_a_set_perturbation_is_kept_and_one_realisation_adds_nothing():
    study = study_from_dict(
        {
            "study": {"name": "r", "parameter": "cracks[0].depth_mm", "values": [1.0]},
            "dynamics": {"initial_orbit_perturbation_urad": 5.0},
        }
    )
    assert len(study.cases) == 1
    study = study_from_dict(
        {
            "study": {
                "name": "r",
                "parameter": "cracks[0].depth_mm",
                "values": [1.0],
                "realisations": 2,
            },
            "dynamics": {"initial_orbit_perturbation_urad": 5.0},
        }
    )
    assert study.cases[1].config.dynamics.initial_orbit_perturbation_urad == 5.0


@pytest.mark.parametrize("bad", [0, -1, 51, 2.5, True, "3"])
def test_bad_realisation_counts_are_refused_with_the_field(bad):
    with pytest.raises(ConfigError) as err:
        _study(realisations=bad)
    assert "study.realisations" in str(err.value)


def test_the_static_chain_refuses_realisations():
    with pytest.raises(ConfigError, match="static chain"):
        _study(realisations=2, chain="static", statistic="max")


def _result(case, K, sigma):
    r = CaseResult(
        case_id=case.case_id,
        index=case.index,
        label=case.label,
        params=case.params,
        case_key="k",
        chain="dynamic",
        status="ok",
        sigma_max_mpa=sigma,
        sigma_measure="von_mises",
        statistic="median_per_revolution_max",
        sigma_ci95_mpa=[sigma - 1.0, sigma + 1.0],
        n_revolutions=3,
        wall_s=10.0,
    )
    r.crack_loading = CrackLoadingSummary(
        K_I_max_mpa_sqrt_m=K, K_I_max_ci95_mpa_sqrt_m=[K - 0.01, K + 0.01]
    )
    return r


def test_the_row_of_a_case_carries_the_range_over_its_runs(tmp_path):
    study = _study(realisations=3)
    values = {0: (0.10, 20.0), 1: (0.40, 50.0), 2: (0.12, 23.0), 3: (0.09, 19.0)}
    values |= {4: (0.55, 61.0), 5: (0.38, 48.0)}
    cases = [(c, _result(c, *values[c.index]), None) for c in study.cases]
    spread = realisation_spread(cases)
    assert set(spread) == {0, 1}
    assert spread[0]["K_I_max_range_mpa_sqrt_m"] == [0.09, 0.12]
    assert spread[1]["root_stress_range_mpa"] == [48.0, 61.0]
    assert spread[1]["runs"] == 3 and spread[1]["finished"] == 3
    base = [t for t in cases if t[0].realisation_of is None]
    rows = table_rows(base, {}, "", spread)
    write_tables(rows, tmp_path)
    table = list(csv.DictReader(io.StringIO((tmp_path / "table.csv").read_text())))
    assert [r["case"] for r in table] == ["depth_mm=0.47", "depth_mm=1.88"]
    assert float(table[0]["K_I_max_realisation_min_mpa_sqrt_m"]) == 0.09
    assert float(table[1]["K_I_max_realisation_max_mpa_sqrt_m"]) == 0.55
    assert table[1]["realisations"] == "3"
    summary = summary_json(tmp_path, base, 1.0, rows, study)
    json.dumps(summary)
    assert summary["cases"][1]["headline"]["realisations"]["K_I_max_range_mpa_sqrt_m"] == [
        0.38,
        0.55,
    ]
    text = "\n".join(headline_table(summary))
    assert "range over runs" in text and "0.38–0.55 (n=3)" in text
    assert REALISATIONS_NOT_MEASURED not in text


def test_one_run_per_case_says_the_spread_was_not_measured(tmp_path):
    study = _study()
    cases = [(c, _result(c, 0.1 + c.index, 20.0), None) for c in study.cases]
    rows = table_rows(cases, {}, "", realisation_spread(cases))
    write_tables(rows, tmp_path)
    header = (tmp_path / "table.csv").read_text().splitlines()[0]
    assert "realisation" not in header  # the table of a study without runs keeps its columns
    text = "\n".join(headline_table(summary_json(tmp_path, cases, 1.0, rows, study)))
    assert REALISATIONS_NOT_MEASURED in text


def test_the_paper_depth_study_runs_three_realisations():
    from workbench.study.study import load_study

    study = load_study(ROOT / "studies" / "crack_depth.toml")
    assert study.settings.realisations >= 3
    quick = load_study(ROOT / "studies" / "crack_depth.toml", quick=True)
    assert quick.settings.realisations == 1  # the main job stays one run per case
