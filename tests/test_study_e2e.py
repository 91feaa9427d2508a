"""End to end: the quick depth and angle studies, images, resume after a kill, failing cases.

The chain that runs is the study file's (``dynamic``: mesh -> FE -> reduction ->
dynamics -> K -> life, slow, and one short case in the default run), and the ``static`` chain (mesh -> FE static solve under the quasi-static
pocket load -> K -> life) which needs no time integration. Both share one
session cache (meshes are built once).

Reference images: ``tests/data/images/*.png``; regenerate them (after a
reviewed change of the mesher or the renderer) with
``WORKBENCH_REGENERATE_IMAGES=1 python -m pytest tests/test_study_e2e.py -k images``.
"""

from __future__ import annotations

import csv
import json
import os
import shutil
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import tomllib

from workbench.study import load_study, run_study
from workbench.study.render import compare_to_reference, image_is_blank
from workbench.study.study import study_from_dict

REPO = Path(__file__).resolve().parents[1]
IMAGES = REPO / "tests" / "data" / "images"
# pyvista.compare_images error (pytest-pyvista fails above 500). Measured on this machine: a quick
# mesh rebuilt from scratch (one gmsh thread, as the quick studies use) and re-rendered gives 0.0;
# with two gmsh threads HXT gives a slightly different mesh and the error reached 143 (whole cage)
# and 523 (pocket view). 100 therefore catches a changed mesh or field, not rendering noise.
IMAGE_TOLERANCE = 100.0


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    """One cache for meshes and stages, shared by every test of this module."""
    d = tmp_path_factory.mktemp("wbcache")
    old = os.environ.get("WORKBENCH_CACHE")
    os.environ["WORKBENCH_CACHE"] = str(d)
    yield d
    if old is None:
        os.environ.pop("WORKBENCH_CACHE", None)
    else:
        os.environ["WORKBENCH_CACHE"] = old


def _study_data(study_file: str, **study_over) -> dict:
    data = tomllib.loads((REPO / "studies" / f"{study_file}.toml").read_text())
    data["study"].update(study_over)
    if study_over.get("chain") == "static":  # the statistics over revolutions are dynamic
        data["quick"].get("study", {}).pop("statistic", None)
        data["study"]["statistic"] = study_over.get("statistic", "max")  # one cycle: its max
    return data


def _run(name, chain, results, **over):
    study = study_from_dict(
        _study_data(name, chain=chain, **over),
        quick=True,
        source=str(REPO / "studies" / f"{name}.toml"),
    )
    return study, run_study(study, results_root=results, progress=False)


def _check_outputs(study, summary):
    out = Path(summary["results_dir"])
    assert out.name == study.results_name
    for f in (
        "table.csv",
        "table.md",
        "report.md",
        "report.html",
        "summary.json",
        "study.json",
        "sigma_and_life.png",
    ):
        assert (out / f).is_file() and (out / f).stat().st_size > 0, f
    assert {"results_dir", "cases", "wall_s", "compute_s", "worst_case", "quick"} <= set(summary)
    for c in summary["cases"]:
        assert c["status"] == "ok", (c["label"], c["reason"])
        assert {"params", "sigma_max_mpa", "K_I", "cycles", "status", "headline"} <= set(c)
        # sigma_max_mpa is the documented alias of the root stress under its own name
        assert c["sigma_max_mpa"] == c["root_stress_mpa"] and c["root_stress_name"]
        d = out / "cases" / [s.case_id for s in study.cases if s.label == c["label"]][0]
        with np.load(d / "fields.npz", allow_pickle=False) as z:
            assert z["element_von_mises_pa"].ndim == 1 and np.isfinite(z["root_sigma_pa"]).all()
        for img in ("nephogram_cage.png", "nephogram_pocket.png", "nephogram_tip.png"):
            assert not image_is_blank(d / img), img
    rows = list(csv.DictReader((out / "table.csv").open()))
    assert len(rows) == len(study.cases)
    assert all(r["paper_sigma_max_mpa"] for r in rows)  # every case found its published row
    report = (out / "report.md").read_text()
    assert "Comparison with Yang et al. 2025" in report and "Parameters and their sources" in report
    return out, [c["sigma_max_mpa"] for c in summary["cases"]], rows


# the dynamic chain integrates the bearing for every case: slow on 2 shared cores, kept out of the default run
CHAINS = [
    "static",
    pytest.param(
        "dynamic",
        marks=[pytest.mark.slow],
    ),
]


@pytest.mark.parametrize("chain", CHAINS)
def test_quick_depth_study_end_to_end(cache, tmp_path_factory, chain):
    results = tmp_path_factory.mktemp(f"results_{chain}")
    study, summary = _run("crack_depth", chain, results)
    out, sigma, rows = _check_outputs(study, summary)
    # a deeper crack concentrates more stress at its root and leaves a shorter life
    assert all(b > a for a, b in zip(sigma, sigma[1:], strict=False)), sigma
    paper_form = [float(r["cycles_paper_form"]) for r in rows]
    assert all(b < a for a, b in zip(paper_form, paper_form[1:], strict=False)), paper_form
    assert (out / "life_fit.png").is_file()
    for c in summary["cases"]:  # the nodal-averaged root stress of the field lies below its max
        assert 0 < c["root_nodal_average_mpa"] < c["root_element_max_mpa"], c
        if chain == "static":  # the field is the static solve: its max is sigma_max
            assert c["root_element_max_mpa"] == pytest.approx(c["sigma_max_mpa"], rel=1e-12)
    for r, c in zip(rows, summary["cases"], strict=True):  # and the table shows it (6 digits)
        assert float(r["root_nodal_average_mpa"]) == pytest.approx(
            c["root_nodal_average_mpa"], rel=1e-5
        )
    fit = json.loads((out / "life_fit.json").read_text())
    assert set("ABCD") <= set(fit) and fit["r2"] > 0.9


@pytest.mark.parametrize("chain", CHAINS)
def test_quick_angle_study_end_to_end(cache, tmp_path_factory, chain):
    results = tmp_path_factory.mktemp(f"results_{chain}")
    study, summary = _run("crack_angle", chain, results)
    _, sigma, _ = _check_outputs(study, summary)
    # turning the crack away from the cage axis (its opening direction) lowers the root stress
    assert sigma[0] > sigma[-1], sigma
    assert sigma[0] == max(sigma), sigma


def test_nephograms_match_the_reference_images(cache, tmp_path_factory):
    results = tmp_path_factory.mktemp("results_images")
    data = _study_data("crack_depth", chain="static", values=[1.88], labels=["1.88 mm"])
    study = study_from_dict(data, quick=True)
    summary = run_study(study, results_root=results, progress=False)
    assert summary["cases"][0]["status"] == "ok", summary["cases"][0]["reason"]
    case_dir = Path(summary["results_dir"]) / "cases" / study.cases[0].case_id
    regenerate = os.environ.get("WORKBENCH_REGENERATE_IMAGES") == "1"
    for name in ("nephogram_cage", "nephogram_pocket", "nephogram_tip"):
        img, ref = case_dir / f"{name}.png", IMAGES / f"depth_1.88_quick_static_{name}.png"
        assert not image_is_blank(img)
        if regenerate:
            IMAGES.mkdir(parents=True, exist_ok=True)
            shutil.copyfile(img, ref)
        assert ref.is_file(), f"missing reference {ref}: regenerate (see the module docstring)"
        err = compare_to_reference(img, ref)
        print(f"{name}: compare_images error {err:.1f}")
        assert err <= IMAGE_TOLERANCE, (name, err)
    # the comparison can fail: a blank image of the same size is far from the reference
    from PIL import Image

    blank = tmp_path_factory.mktemp("blank") / "blank.png"
    Image.new("RGB", Image.open(ref).size, (255, 255, 255)).save(blank)
    assert image_is_blank(blank)
    assert compare_to_reference(blank, ref) > IMAGE_TOLERANCE


def test_interrupted_study_resumes_without_redoing_finished_cases(cache, tmp_path):
    import tomli_w

    data = _study_data(
        "crack_depth", chain="static", values=[0.47, 0.94], labels=["a", "b"], name="resume"
    )
    toml = tmp_path / "resume.toml"
    toml.write_text(tomli_w.dumps(data))
    results = tmp_path / "results"
    env = dict(os.environ, MPLBACKEND="Agg")
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "workbench.commands",
            "study",
            str(toml),
            "--quick",
            "--results",
            str(results),
            "--no-progress",
        ],
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    cases = results / "resume_quick" / "cases"
    t0 = time.time()
    try:
        while time.time() - t0 < 300 and proc.poll() is None:
            if list(cases.glob("*/result.json")):
                break
            time.sleep(0.05)
    finally:
        proc.kill()
        proc.wait()
    done = sorted(p.parent.name for p in cases.glob("*/result.json"))
    assert done, "the study did not finish a case before it was killed"
    stamps = {d: (cases / d / "result.json").stat().st_mtime_ns for d in done}
    # nothing written is ever half a file: every result and dataset that exists reads back
    for p in cases.glob("*/result.json"):
        assert json.loads(p.read_text())["status"] == "ok"
    for p in cases.glob("*/fields.npz"):
        np.load(p, allow_pickle=False)["root_sigma_pa"]

    study = load_study(toml, quick=True)
    summary = run_study(study, results_root=results, progress=False)
    assert [c["status"] for c in summary["cases"]] == ["ok", "ok"]
    for d in done:  # finished cases are not redone
        assert (cases / d / "result.json").stat().st_mtime_ns == stamps[d]
    redone = {c.case_id for c in study.cases} - set(done)
    for d in redone:
        assert (cases / d / "result.json").is_file()
    # a second run recomputes nothing at all
    stamps = {
        c.case_id: (cases / c.case_id / "result.json").stat().st_mtime_ns for c in study.cases
    }
    again = run_study(study, results_root=results, progress=False)
    assert [c["sigma_max_mpa"] for c in again["cases"]] == [
        c["sigma_max_mpa"] for c in summary["cases"]
    ]
    assert stamps == {
        c.case_id: (cases / c.case_id / "result.json").stat().st_mtime_ns for c in study.cases
    }
    # the warm re-run reports its own wall time and, separately, the computing time it resumed
    assert again["resumed_cases"] == len(study.cases)
    assert again["compute_s"] == pytest.approx(sum(c["wall_s"] for c in summary["cases"]))
    assert again["resumed_compute_s"] == again["compute_s"] > again["computed_now_s"] == 0.0


def test_a_failing_case_is_reported_while_the_others_finish(cache, tmp_path):
    data = _study_data(
        "crack_depth",
        chain="static",
        values=[1.88, 5.0],
        labels=["fine", "too deep"],
        name="failing",
    )
    study = study_from_dict(data, quick=True, source=str(REPO / "studies" / "crack_depth.toml"))
    summary = run_study(study, results_root=tmp_path, progress=False)
    status = {c["label"]: c for c in summary["cases"]}
    assert status["fine"]["status"] == "ok" and status["fine"]["sigma_max_mpa"] > 0
    assert status["too deep"]["status"] == "failed"
    assert "depth_mm" in status["too deep"]["reason"] and "beam" in status["too deep"]["reason"]
    rows = {r["case"]: r for r in csv.DictReader((tmp_path / "failing_quick" / "table.csv").open())}
    assert rows["too deep"]["status"] == "failed" and "depth_mm" in rows["too deep"]["reason"]
    assert "too deep" in (tmp_path / "failing_quick" / "report.md").read_text()


def test_dynamic_chain_one_case_end_to_end(cache, tmp_path):
    """The full chain on one coarse case and 1 ms of simulated time (the default run's check of it)."""
    data = _study_data("crack_depth", values=[1.88], labels=["1.88 mm"], name="dyn")
    # 1 ms from t = 0 (no warm-up): a check of the chain, not a statistic over revolutions
    data["quick"]["dynamics"].update(duration_s=0.001, warmup_s=0.0)
    data["quick"]["study"]["statistic"] = "max"
    data["quick"]["reduction"]["n_modes"] = 8
    study = study_from_dict(data, quick=True, source=str(REPO / "studies" / "crack_depth.toml"))
    assert study.settings.chain == "dynamic"
    summary = run_study(study, results_root=tmp_path, progress=False)
    case = summary["cases"][0]
    assert case["status"] == "ok", case["reason"]
    out = Path(summary["results_dir"])
    result = json.loads((out / "cases" / study.cases[0].case_id / "result.json").read_text())
    assert result["cache_hits"]["dynamics"] is False and "reduction" in result["timings_s"]
    assert result["field_source"].startswith("reduced model")
    with np.load(out / "cases" / study.cases[0].case_id / "fields.npz", allow_pickle=False) as z:
        assert z["time_s"][-1] == pytest.approx(0.001)
    assert case["sigma_max_mpa"] > 0 and np.isfinite(case["K_I"])
    # the life is built from this case's FE K (the K history), not from a stress times 1.1215
    cl, life = case["crack_loading"], case["life"]
    assert life["K_source"] == "fe" and life["method"] == "K_block_loading"
    assert life["K_max_mpa_sqrt_m"] == cl["K_I_max_mpa_sqrt_m"] > 0
    assert result["paper_form"]["K_source"] == "paper_form"
    assert cl["statistic"] == "max_over_record"  # 1 ms: a check of the chain, no CI
    assert case["cage_motion"]["class"] in ("land_guided", "whirl", "circling", "unsettled")
    # the cage turns near its epicyclic speed from the quasi-static start
    dyn = result["dynamics"]
    assert dyn["cage_speed_rpm"] == pytest.approx(dyn["epicyclic_cage_speed_rpm"], rel=0.1)
    from workbench.dynamics.results import SimulationResult

    dataset = out / "cases" / study.cases[0].case_id / "dataset.nc"
    sim = SimulationResult.load(dataset)
    # sigma_max is the von Mises stress (written here) of the dataset's root tensors, maximised
    # over the root elements and the output times
    # (the tensors are stored in float32, dynamics.results.STORAGE_DTYPES: equal up to that
    # rounding; sigma_max itself comes from the double-precision values of the run)
    stored = sim.dataset["root_stress"].dtype
    sv = np.asarray(sim.dataset["root_stress"].values, dtype=float)
    xx, yy, zz, yz, xz, xy = (sv[..., i] for i in range(6))
    vm = np.sqrt(
        0.5 * ((xx - yy) ** 2 + (yy - zz) ** 2 + (zz - xx) ** 2) + 3 * (yz**2 + xz**2 + xy**2)
    )
    tol = 1e-12 if stored == np.float64 else float(np.finfo(stored).eps)
    assert case["sigma_max_mpa"] == pytest.approx(vm.max() / 1e6, rel=tol)
    # the results folder holds its own copy of the dataset, not a link to the cache entry
    assert os.stat(dataset).st_nlink == 1 and dataset.stat().st_size > 0
    for f in ("root_stress.png", "cage_speed.png", "orbit.png", "radial_displacement.png"):
        assert (out / f).is_file(), f
    # a re-run takes every stage from the cache
    again = run_study(study, results_root=tmp_path / "again", progress=False)
    r2 = json.loads(
        (
            tmp_path / "again" / "dyn_quick" / "cases" / study.cases[0].case_id / "result.json"
        ).read_text()
    )
    assert r2["cache_hits"]["dynamics"] is True and r2["cache_hits"]["post"] is True
    assert again["cases"][0]["sigma_max_mpa"] == case["sigma_max_mpa"]


def test_a_case_writes_its_fields_for_paraview(cache, tmp_path_factory):
    """fields.vtu (point displacement mm, cell stress MPa) and crack_front.vtp hold the same
    field as fields.npz, read back by meshio and PyVista; von Mises is recomputed here from
    the stored components by its formula, not by the code under test."""
    import meshio
    import pyvista as pv

    results = tmp_path_factory.mktemp("results_paraview")
    data = _study_data("crack_depth", chain="static", values=[1.88], labels=["1.88 mm"])
    data.setdefault("study", {})["render"] = False
    study = study_from_dict(data, quick=True)
    summary = run_study(study, results_root=results, progress=False)
    assert summary["cases"][0]["status"] == "ok", summary["cases"][0]["reason"]
    case_dir = Path(summary["results_dir"]) / "cases" / study.cases[0].case_id
    with np.load(case_dir / "fields.npz", allow_pickle=False) as z:
        u = z["u_tmax_m"].astype(float).reshape(-1, 3)
        s = z["element_stress_voigt_pa"].astype(float)
        vm_npz = z["element_von_mises_pa"].astype(float)
    m = meshio.read(case_dir / "fields.vtu")
    point = {k.split(" ")[0]: v for k, v in m.point_data.items()}
    disp = next(v for k, v in point.items() if k.startswith("displacement"))
    np.testing.assert_allclose(disp, u * 1e3, rtol=1e-6, atol=1e-12)
    grid = pv.read(case_dir / "fields.vtu")
    names = {n.split(" ")[0]: n for n in grid.cell_data.keys()}
    vm_name = next(n for k, n in names.items() if k.startswith("von_mises"))
    xx, yy, zz, yz, xz, xy = (s[:, i] for i in range(6))
    vm = np.sqrt(
        0.5 * ((xx - yy) ** 2 + (yy - zz) ** 2 + (zz - xx) ** 2) + 3 * (yz**2 + xz**2 + xy**2)
    )
    np.testing.assert_allclose(np.asarray(grid.cell_data[vm_name]), vm / 1e6, rtol=1e-5, atol=1e-9)
    np.testing.assert_allclose(vm, vm_npz, rtol=1e-5, atol=1e-3)
    front = pv.read(case_dir / "crack_front.vtp")
    assert front.n_points >= 2
