"""Study machinery that does not need the FE chain: study files, sweeps, Richardson/GCI, tables, HTML."""

import json
import math

import numpy as np
import pytest

from workbench.errors import ConfigError
from workbench.study import get_param, load_study, richardson, set_param
from workbench.study.report import (
    markdown_table,
    markdown_to_html,
    match_paper_row,
    parameter_table,
    table_rows,
)
from workbench.study.study import study_from_dict


def test_every_study_file_loads_full_and_quick():
    for name in (
        "crack_depth",
        "crack_angle",
        "crack_location",
        "mesh_independence",
        "sharp_vs_slot",
        "radial_load",
    ):
        for quick in (False, True):
            s = load_study(f"studies/{name}.toml", quick=quick)
            assert s.cases, name
            assert s.results_name == name + ("_quick" if quick else "")
            for c in s.cases:
                assert not getattr(c, "config_error", None), (name, c.label, c.config_error)


def test_depth_study_sets_the_paper_depths_and_quick_coarsens_the_mesh():
    full = load_study("studies/crack_depth.toml")
    quick = load_study("studies/crack_depth.toml", quick=True)
    cases = [c for c in full.cases if c.realisation_of is None]  # and 2 runs each (realisations)
    assert [c.config.cracks[0].depth_mm for c in cases] == [0.47, 0.94, 1.41, 1.88]
    assert all(c.config.mesh.size_mm == 0.5 for c in full.cases)
    assert all(c.config.mesh.size_mm > 1.0 for c in quick.cases)
    assert all(
        c.config.cracks[0].width_mm == 0.1 and c.config.cracks[0].angle_deg == 0.0
        for c in full.cases
    )


def test_set_param_copies_and_converts():
    s = load_study("studies/crack_angle.toml")
    base = s.base
    cfg = set_param(base, "cracks[0].angle_deg", 15)
    assert cfg.cracks[0].angle_deg == 15.0 and isinstance(cfg.cracks[0].angle_deg, float)
    assert base.cracks[0].angle_deg == 0.0  # the base is not modified
    assert (
        get_param(set_param(base, "operating.radial_load_n", 1000), "operating.radial_load_n")
        == 1000.0
    )
    with pytest.raises(ConfigError, match="no field"):
        set_param(base, "cracks[0].depht_mm", 1.0)
    with pytest.raises(ConfigError, match=r"no item \[3\]"):
        set_param(base, "cracks[3].depth_mm", 1.0)


def test_bad_study_tables_are_named():
    with pytest.raises(ConfigError, match="study"):
        study_from_dict({})
    with pytest.raises(ConfigError, match="study.values"):
        study_from_dict({"study": {"name": "x", "parameter": "cracks[0].depth_mm"}})
    with pytest.raises(ConfigError, match="study.chain"):
        study_from_dict(
            {"study": {"name": "x", "parameter": "mesh.size_mm", "values": [1.0], "chain": "magic"}}
        )
    with pytest.raises(ConfigError, match="study.labels"):
        study_from_dict(
            {
                "study": {
                    "name": "x",
                    "parameter": "mesh.size_mm",
                    "values": [1.0, 2.0],
                    "labels": ["a"],
                }
            }
        )


def test_an_invalid_case_is_kept_with_its_error_not_raised():
    s = study_from_dict(
        {"study": {"name": "x", "parameter": "cracks[0].depth_mm", "values": [1.0, 5.0]}}
    )
    assert not getattr(s.cases[0], "config_error", None)
    assert "depth_mm" in s.cases[1].config_error


@pytest.mark.parametrize("p_true", [1.0, 2.0, 3.0])
def test_richardson_recovers_a_manufactured_sequence(p_true):
    # phi(h) = phi0 + C h^p on three meshes of non-constant refinement ratio (like 0.45 / 0.50 / 0.55)
    phi0, C = 100.0, -7.0
    h = np.array([0.45, 0.50, 0.55])
    r = richardson(h, phi0 + C * h**p_true)
    assert r.order == pytest.approx(p_true, rel=1e-8)
    assert r.extrapolated == pytest.approx(phi0, rel=1e-10)
    assert r.converged and not r.oscillatory
    # GCI_fine = Fs |e21/phi1| / (r21^p - 1) (Roache); exact error of phi1 is |C h1^p / phi1|
    f1, f2 = phi0 + C * h[0] ** p_true, phi0 + C * h[1] ** p_true
    assert r.gci_fine == pytest.approx(
        1.25 * abs((f1 - f2) / f1) / ((h[1] / h[0]) ** p_true - 1), rel=1e-10
    )
    assert r.gci_fine == pytest.approx(1.25 * abs(C * h[0] ** p_true / f1), rel=1e-8)
    assert r.asymptotic_ratio == pytest.approx(1.0, rel=0.05)


def test_richardson_flags_oscillation_and_input_order_does_not_matter():
    r1 = richardson([1.0, 2.0, 4.0], [10.0, 11.0, 10.5])
    assert r1.oscillatory and not r1.converged
    a = richardson([0.55, 0.45, 0.5], [98.67, 108.23, 107.04])
    b = richardson([0.45, 0.5, 0.55], [108.23, 107.04, 98.67])
    assert a.order == b.order and a.h == (0.45, 0.5, 0.55)
    with pytest.raises(ValueError):
        richardson([1.0, 1.0, 2.0], [1.0, 2.0, 3.0])


def test_paper_rows_match_cases_by_their_config_values():
    paper = json.loads(open("studies/data/paper_results.json").read())
    s = load_study("studies/crack_angle.toml")
    rows = paper["studies"]["crack_angle"]["rows"]
    got = [match_paper_row(c, rows)["sigma_max_mpa"] for c in s.cases]
    assert got == [107.04, 91.15, 38.58, 27.19]
    loc = load_study("studies/crack_location.toml")
    got = [
        match_paper_row(c, paper["studies"]["crack_location"]["rows"])["cycles"] for c in loc.cases
    ]
    assert got == [6.2995e5, 2.3404e8]
    # the paper's published tables agree with the life engineer's calibration CSV
    import csv

    with open("tests/data/paper_tables.csv") as fh:
        csv_rows = [r for r in csv.DictReader(line for line in fh if not line.startswith("#"))]
    pub = {(float(r["a0_mm"]), float(r["sigma_max_mpa"])): float(r["cycles"]) for r in csv_rows}
    for st in ("crack_depth", "crack_angle", "crack_location"):
        for row in paper["studies"][st]["rows"]:
            key = (row["match"]["cracks[0].depth_mm"], row["sigma_max_mpa"])
            assert pub[key] == row["cycles"]


def test_parameter_table_carries_sources():
    s = load_study("studies/crack_depth.toml")
    table = {name: (v, src) for name, v, src in parameter_table(s.base)}
    assert "ASSUMED" in table["bearing.radial_clearance_mm"][1]
    assert "Table 2" in table["cage_material.youngs_modulus_mpa"][1]
    assert table["cracks[0].depth_mm"][0] == "1.88"


def test_markdown_table_and_html():
    rows = [
        {
            "case": "a",
            "status": "ok",
            "root_stress_mpa": 12.5,
            "cycles": math.inf,
            "propagates": False,
        },
        {"case": "b", "status": "failed", "reason": "MeshError: boom | x"},
    ]
    md = markdown_table(rows)
    assert md.count("\n") == 3 and "12.5" in md and "inf" in md and "boom / x" in md
    html = markdown_to_html("# T\n\n" + md + "\n\n![fig](a.png)\n", "T")
    assert "<table" in html and "<h1>T</h1>" in html and '<img alt="fig" src="a.png"' in html


def test_ci_resolution_of_mesh_changes():
    from workbench.study.richardson import resolved_by_ci

    phi = (100.0, 103.0, 110.0)
    # half-widths 1, 1, 1: |e21| = 3 > sqrt(2), |e32| = 7 > sqrt(2)
    r = resolved_by_ci(phi, [[99, 101], [102, 104], [109, 111]])
    assert r["half_widths"] == [1.0, 1.0, 1.0] and r["resolved"] is True
    # half-widths 2.5: sqrt(2) * 2.5 = 3.54 > |e21| = 3, < |e32| = 7
    r = resolved_by_ci(phi, [[97.5, 102.5], [100.5, 105.5], [107.5, 112.5]])
    assert r["e21_resolved"] is False and r["e32_resolved"] is True and r["resolved"] is False
    assert resolved_by_ci(phi, [None, [1, 2], [1, 2]])["resolved"] is None


@pytest.mark.parametrize("statistic", ["median_per_revolution_max", "max"])
def test_mesh_independence_gci_on_the_statistic_and_on_K(tmp_path, statistic):
    """GCI of the study's statistic (σ_ref) and of K_I on a manufactured sequence
    f(h) = f0 + c h^p (p = 2 for sigma, 1.5 for K), recovered from convergence.json."""
    from types import SimpleNamespace

    from workbench.study.runner import mesh_independence_section

    h = [0.45, 0.5, 0.55]
    sig = [110.0 - 20.0 * x**2 for x in h]
    K = [3.0 + 0.8 * x**1.5 for x in h]
    cases = []
    for x, s, k in zip(h[::-1], sig[::-1], K[::-1], strict=True):  # any input order
        spec = SimpleNamespace(config=SimpleNamespace(mesh=SimpleNamespace(size_mm=x)))
        res = SimpleNamespace(
            ok=True, sigma_max_mpa=s, K_I=k, statistic=statistic, sigma_ci95_mpa=[s - 0.1, s + 0.1]
        )
        cases.append((spec, res, tmp_path))
    md = mesh_independence_section(cases, tmp_path, {}, {})
    conv = json.loads((tmp_path / "convergence.json").read_text())
    s, k = conv["sigma_max_mpa"], conv["K_I"]
    assert s["statistic"] == statistic and k["statistic"] == statistic
    assert s["order"] == pytest.approx(2.0, rel=1e-8) and s["extrapolated"] == pytest.approx(110.0)
    assert k["order"] == pytest.approx(1.5, rel=1e-8) and k["extrapolated"] == pytest.approx(3.0)
    f1, f2 = sig[0], sig[1]
    assert s["gci_fine"] == pytest.approx(1.25 * abs((f1 - f2) / f1) / ((0.5 / 0.45) ** 2 - 1))
    # the CI of +-0.1 MPa resolves the mesh changes (|e21| = 0.95, |e32| = 1.05 MPa)
    assert s["ci_resolution"]["resolved"] is True
    text = "\n".join(md)
    assert f"σ_ref = {statistic}" in text
    assert ("a sample maximum" in text) == (statistic == "max")


def test_table_says_whether_the_paper_lies_inside_our_ci():
    from workbench.study.result import CaseResult

    def result(sigma, ci, statistic):
        return CaseResult(
            case_id="00",
            index=0,
            label="0 deg",
            params={},
            case_key="k",
            chain="dynamic",
            status="ok",
            sigma_max_mpa=sigma,
            sigma_ci95_mpa=ci,
            statistic=statistic,
        )

    s = load_study("studies/crack_angle.toml")
    paper = json.loads(open("studies/data/paper_results.json").read())
    # the 0 deg case: the paper's 107.04 MPa; one band holds it, one does not, one has no CI
    c = s.cases[0]
    cases = [
        (c, result(110.0, [100.0, 120.0], "median_per_revolution_max"), None),
        (c, result(150.0, [140.0, 160.0], "median_per_revolution_max"), None),
        (c, result(150.0, None, "max"), None),
    ]
    rows = table_rows(cases, paper, "crack_angle")
    assert [r["paper_in_ci95"] for r in rows] == [True, False, None]
    assert rows[0]["sigma_ci95"] == "100–120" and rows[2]["sigma_ci95"] is None
    assert "paper σmax inside root-stress CI" in markdown_table(rows)
