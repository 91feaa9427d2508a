"""The printed summary and the JSON headline of a study, from hand-filled case results.

Two cases: one with the issue-19 K-based crack loading and the life keys filled, one without
them (today's results): the first shows them, the second says ``n/a`` where they are missing,
and a life that grows while the FE K lies below the threshold says why.
"""

from __future__ import annotations

import dataclasses
import json
from types import SimpleNamespace

import pytest

from workbench.commands.study import summary_text
from workbench.contracts import CrackLoadingSummary
from workbench.fracture.life import crack_growth_life
from workbench.study.report import (
    NA,
    QUICK_NOTE,
    case_headline,
    headline_table,
    root_stress_name,
    summary_json,
    table_rows,
    write_tables,
)
from workbench.study.result import CaseResult, SifSummary
from workbench.study.study import load_study


def _result(label, sigma_mpa, with_k: bool, K_I=0.5, index=0):
    life = crack_growth_life(1.88e-3, sigma_mpa * 1e6, material="brass")
    r = CaseResult(
        case_id=f"{index:02d}",
        index=index,
        label=label,
        params={},
        case_key="k",
        chain="dynamic",
        status="ok",
        sigma_max_mpa=sigma_mpa,
        sigma_measure="von_mises",
        statistic="p90",
        sigma_ci95_mpa=[sigma_mpa - 2.0, sigma_mpa + 3.0],
        n_revolutions=3,
        sif=SifSummary(K_I=K_I, K_II=0.0, K_III=0.0),
        life=life,
        wall_s=70.0,
    )
    if with_k:
        r.crack_loading = CrackLoadingSummary(
            K_I_max_mpa_sqrt_m=2.71,
            K_I_max_ci95_mpa_sqrt_m=[2.5, 2.9],
            delta_K_mpa_sqrt_m=2.6,
            R=0.0,
            sigma_nominal_mpa=31.5,
            extra={"K_I_max_per_revolution_range_mpa_sqrt_m": [2.4, 3.1]},
        )
        # the issue-19 life keys (LifeResult: K_source, K_max in Pa sqrt m, hours)
        life.hours, life.K_source, life.K_max = 12.5, "fe", 2.71e6
    return r


@pytest.fixture
def depth_cases():
    study = load_study("studies/crack_depth.toml", quick=True)
    a, b = study.cases[0], study.cases[3]  # 0.47 mm (paper 19.21 MPa), 1.88 mm (107.04 MPa)
    return study, [
        (a, _result(a.label, 22.6, with_k=False, index=0), None),
        (b, _result(b.label, 110.0, with_k=True, index=3), None),
    ]


def test_headline_shows_the_K_loading_when_present_and_na_when_absent(depth_cases):
    study, cases = depth_cases
    paper = json.load(open("studies/data/paper_results.json"))
    rows = table_rows(cases, paper, "crack_depth")
    summary = summary_json("results/x", cases, 5.0, rows, study)
    h0, h1 = (c["headline"] for c in summary["cases"])
    # absent: None in JSON
    assert h0["K_I_max_mpa_sqrt_m"] is None and h0["sigma_nominal_mpa"] is None
    assert h0["life"]["hours"] is None and h0["life"]["K_source"] is None
    # present: the values, and the nominal stress compared with the paper's σmax
    assert h1["K_I_max_mpa_sqrt_m"] == 2.71 and h1["K_I_max_ci95_mpa_sqrt_m"] == [2.5, 2.9]
    assert h1["paper_sigma_max_mpa"] == 107.04
    assert h1["sigma_nominal_rel_diff_pct"] == pytest.approx(100 * (31.5 - 107.04) / 107.04)
    assert h1["life"]["hours"] == 12.5 and h1["life"]["K_source"] == "fe"
    # the root stress under its own name; sigma_max_mpa is its alias
    assert h0["root_stress_name"] == "root σ_vM p90"
    assert summary["cases"][0]["sigma_max_mpa"] == summary["cases"][0]["root_stress_mpa"] == 22.6
    assert summary["worst_case"] == 1  # the case with the K loading (largest K_I,max)
    text = "\n".join(headline_table(summary))
    assert QUICK_NOTE in text and "K_I,max" in text and "root σ_vM p90" in text
    lines = text.splitlines()
    row0 = next(x for x in lines if x.startswith("0.47 mm"))
    row1 = next(x for x in lines if x.startswith("1.88 mm *"))
    assert row0.count(NA) >= 4 and "2.71 [2.5, 2.9]" in row1 and "2.4–3.1" in row1
    assert "31.5" in row1 and "107 (-71 %)" in row1 and "12.5 h" in row1
    assert "fitted to the paper's own lives" in text  # the constants' provenance at the life
    assert "steel_ferrite_pearlite_barsom" in text  # and a measured alternative named


def test_a_life_that_grows_below_threshold_says_why(depth_cases):
    study, cases = depth_cases
    # 110 MPa at 1.88 mm in the paper form grows (ΔK ≈ 10.6 > 3.5) while the FE K_I is 0.5
    r = dataclasses.replace(cases[0][1], sigma_max_mpa=110.0)
    r.life = crack_growth_life(1.88e-3, 110e6, material="brass")
    assert r.life.propagates
    h = case_headline(cases[0][0], r, None, None)
    assert "below ΔK_th" in h["life"]["warning"] and "0.5" in h["life"]["warning"]
    # a case below threshold says so, instead of a life
    r.life = crack_growth_life(0.47e-3, 5e6, material="brass")
    assert not r.life.propagates
    assert case_headline(cases[0][0], r, None, None)["life"]["text"].startswith(
        "no growth: ΔK < ΔK_th"
    )


def test_printed_summary_reports_compute_and_resume_time_separately(depth_cases):
    study, cases = depth_cases
    cases[0][1].resumed = True
    summary = summary_json("results/x", cases, 1.95, None, study)
    assert summary["wall_s"] == 1.95 and summary["compute_s"] == 140.0
    assert summary["resumed_cases"] == 1 and summary["resumed_compute_s"] == 70.0
    text = summary_text(summary)
    assert "this run 1.9 s wall; 1 case(s) resumed from earlier runs that computed 70.0 s" in text


def test_root_stress_names():
    assert root_stress_name("von_mises", "median_per_revolution_max") == (
        "root σ_vM median per-revolution max"
    )
    assert root_stress_name("opening", "max") == "root σ_open max over the output samples"


def test_csv_has_separate_ci_columns_and_no_float_noise(depth_cases, tmp_path):
    import csv

    study, cases = depth_cases
    cases[0][1].sigma_max_mpa = 2.3499999999999996
    cases[0][1].sigma_ci95_mpa = [2.1000000000000001, 2.6999999999999997]
    paper = json.load(open("studies/data/paper_results.json"))
    rows = table_rows(cases, paper, "crack_depth")
    write_tables(rows, tmp_path)
    text = (tmp_path / "table.csv").read_text()
    assert "99999" not in text and "00000" not in text and "–" not in text
    got = list(csv.DictReader(text.splitlines()))
    assert float(got[0]["root_stress_mpa"]) == 2.35
    assert float(got[0]["root_stress_ci95_lo_mpa"]) == 2.1
    assert float(got[0]["root_stress_ci95_hi_mpa"]) == 2.7
    assert got[1]["K_I_max_mpa_sqrt_m"] == "2.71" and got[0]["K_I_max_mpa_sqrt_m"] == ""


def test_unused_namespace_is_not_a_case():
    # a SimpleNamespace without the issue-19 fields reads as absent, not as an error
    r = SimpleNamespace(
        crack_loading=None,
        life=None,
        sif=None,
        chain="static",
        sigma_measure="von_mises",
        statistic="max",
        sigma_max_mpa=10.0,
        sigma_ci95_mpa=None,
        n_revolutions=None,
    )
    h = case_headline(None, r, None, None)
    assert h["K_I_max_mpa_sqrt_m"] is None and h["life"]["text"] == NA


def test_report_links_work_sources_are_clean_and_settings_are_a_table(depth_cases, tmp_path):
    import re

    from workbench.study.report import SHORT_COLUMNS, write_report

    study, cases = depth_cases
    paper = json.load(open("studies/data/paper_results.json"))
    rows = table_rows(cases, paper, "crack_depth")
    out = tmp_path / "results" / study.results_name
    out.mkdir(parents=True)
    cases = [(c, r, out / "cases" / c.case_id) for c, r, _ in cases]
    write_report(study, cases, rows, out, {}, [], 12.0, None, paper)
    md = (out / "report.md").read_text()
    # every relative link of the report opens a file
    links = re.findall(r"\]\(([^)]+)\)", md)
    doc_links = [x for x in links if "docs/" in x or "studies/" in x]
    assert doc_links, "the report links its documents"
    for link in doc_links:
        assert (out / link).resolve().is_file(), link
    # no link inside a command shown as code
    assert "`workbench study studies/crack_depth.toml --quick`" in md
    # no section rule of a config module leaks into the sources
    assert "----" not in md.split("## Parameters and their sources")[1]
    # the settings are a table, not a JSON dump
    assert "| `study.statistic` | p90 |" in md and "Study settings: `{" not in md
    # the short table fits a page: few columns; the long one is collapsible
    assert len(SHORT_COLUMNS) <= 9
    html = (out / "report.html").read_text()
    details = html.split("<details")[1].split("</details>")[0]
    assert "<table>" in details
    assert QUICK_NOTE[1:] in md
    # a default changed by the study says what it changed from
    assert "set by the study file (default 30)" in md
