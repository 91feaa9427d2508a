"""Run a whole study: its cases (in parallel if asked), then the tables, plots and the report.

Layout of ``results/<study>[_quick]/``::

    study.json            the resolved study (settings, cases and their parameters)
    cases/<id>/result.json  per-case result (written last: its presence marks the case done)
    cases/<id>/fields.npz   root-stress history, element von Mises at t_max, K per station
    cases/<id>/dataset.nc   the dynamics dataset (reload with SimulationResult.load)
    cases/<id>/nephogram_{cage,pocket,tip}.png
    table.csv, table.md   sigma_max, K, dK_eq, a_c, life, the paper's values and the differences
    sigma_and_life.png, life_fit.png, root_stress.png, cage_speed.png, orbit.png, ...
    convergence.json      (mesh-independence studies) Richardson / GCI
    report.md, report.html
"""

from __future__ import annotations

import contextlib
import dataclasses
import json
import logging
import math
import time
from pathlib import Path

import numpy as np

from workbench.config import asdict_clean
from workbench.storage import atomic_write_text
from workbench.study import plots, report
from workbench.study.paper import load_paper
from workbench.study.parallel import default_jobs, map_unordered
from workbench.study.pipeline import run_case
from workbench.study.progress import StudyProgress
from workbench.study.result import CaseResult
from workbench.study.richardson import resolved_by_ci, richardson
from workbench.threads import one_thread

log = logging.getLogger(__name__)


def _case_task(case, settings, case_dir, reporter=None):
    """Module-level task (picklable by reference for processes and dask); ``reporter``: the
    in-process ``StudyProgress`` (None in worker processes)."""
    if reporter is None:
        return run_case(case, settings, case_dir)
    reporter.case_started(case.index, case.label)
    return run_case(case, settings, case_dir, on_step=reporter.step)


def run_study(
    study,
    results_root: str | Path = "results",
    jobs: int | None = None,
    scheduler: str | None = None,
    progress: bool = True,
) -> dict:
    """Run (or resume) every case of ``study`` and write its outputs; returns the summary JSON object.

    ``jobs``: local processes running cases at once; None (the default) is one per core, at
    most one per case (``parallel.default_jobs``): the results do not depend on it (each case
    runs the same code with one BLAS/OpenMP thread in a worker; ``tests/test_study_parallel.py``).
    """
    t0 = time.perf_counter()
    out = Path(results_root) / study.results_name
    (out / "cases").mkdir(parents=True, exist_ok=True)
    from workbench.storage import (
        clean_stale_temp_files,
        mesh_cache_dir,
        reduced_cache_dir,
        study_cache_root,
    )

    # temp files of a killed run
    for folder in (out, study_cache_root(), mesh_cache_dir(), reduced_cache_dir()):
        clean_stale_temp_files(folder)
    atomic_write_text(
        out / "study.json",
        json.dumps(
            {
                "settings": dataclasses.asdict(study.settings),
                "quick": study.quick,
                "source": study.source,
                "cases": [
                    {"case_id": c.case_id, "label": c.label, "params": c.params}
                    for c in study.cases
                ],
                "base_config": asdict_clean(study.base),
            },
            indent=2,
            default=str,
        )
        + "\n",
    )
    if study.settings.render and not all(
        (out / "cases" / c.case_id / "result.json").is_file() for c in study.cases
    ):
        # before any work: a machine that cannot render off screen is refused here, not after
        # the dynamics of the first case (or killed by a native crash inside VTK)
        from workbench.study.render import check_render_libraries

        check_render_libraries()
    if jobs is None:
        jobs = default_jobs(len(study.cases))
    in_process = jobs == 1 and not scheduler
    reporter = StudyProgress(len(study.cases), study.results_name, enabled=progress)
    tasks = [
        (c, study.settings, str(out / "cases" / c.case_id), reporter if in_process else None)
        for c in study.cases
    ]
    results: list[CaseResult | None] = [None] * len(tasks)
    # Cases run in this process with one BLAS/OpenMP thread, as they do in a worker process
    # (``parallel.map_unordered``): the thread count changes the last bits of the reduction and
    # of the solves, and the bearing dynamics carries such a difference into every statistic
    # (the quick depth study's p90 moved by up to 11 % between a serial and a --jobs 2 run,
    # docs/performance.md). One thread in both is the same table whatever --jobs is.
    limit = one_thread() if in_process else contextlib.nullcontext()
    try:
        with limit:
            for i, res in map_unordered(_case_task, tasks, jobs=jobs, scheduler=scheduler):
                results[i] = res
                reporter.label = study.cases[i].label
                reporter.case_done(i, res.status, res.resumed)
        reporter.step("images")  # the study's tables, figures and report
        reporter.write(f"{study.results_name}: writing tables, figures and the report")
    finally:
        reporter.close()
    cases = [(c, r, out / "cases" / c.case_id) for c, r in zip(study.cases, results, strict=True)]
    summary = write_outputs(study, cases, out, time.perf_counter() - t0)
    return summary


def write_outputs(study, cases, out: Path, wall_s: float) -> dict:
    """The tables, figures and report of a study. The runs from perturbed starts
    (``study.realisations``) enter their case's row as the range over the runs
    (``report.realisation_spread``); the figures and the rest show the cases themselves."""
    spread = report.realisation_spread(cases)
    runs_compute = report.timing_summary(cases, wall_s)
    cases = [t for t in cases if t[0].realisation_of is None]
    s = study.settings
    paper = load_paper(study.source)
    rows = report.table_rows(cases, paper, s.paper, spread)
    report.write_tables(rows, out)
    report.write_life_inputs(cases, out, s.parameter)  # the user guide's `life` examples
    xlabel = s.parameter or "case"
    figures: dict[str, str] = {}
    extra: list[str] = []
    life_fit = None
    try:
        f = plots.plot_sigma_and_life(cases, out, s.parameter, xlabel, rows)
        if f:
            figures["sigma_max_and_life"] = f
        f, life_fit = plots.plot_life_fit(cases, out, s.parameter, xlabel)
        if f:
            figures["life_fit"] = f
            atomic_write_text(out / "life_fit.json", json.dumps(life_fit, indent=2) + "\n")
        f = plots.plot_root_stress(cases, out)
        if f:
            figures["root_stress_history"] = f
        figures.update(plots.plot_dynamics(cases, out))
        figures.update(plots.plot_crack_loading(cases, out, s.sigma_measure, s.statistic))
    except Exception as err:  # a figure must not lose the table and the report
        log.warning("plotting failed: %s", err)
    if s.richardson:
        extra.extend(
            mesh_independence_section(
                cases, out, figures, paper.get("studies", {}).get(s.paper, {})
            )
        )
    summary = report.summary_json(out, cases, wall_s, rows, study, runs_compute)
    report.write_report(study, cases, rows, out, figures, extra, wall_s, life_fit, paper)
    atomic_write_text(out / "summary.json", json.dumps(summary, indent=2) + "\n")
    return summary


def mesh_independence_section(cases, out: Path, figures: dict, paper_study: dict) -> list[str]:
    """Richardson extrapolation, observed order and GCI of sigma_max and K_I over the mesh sizes."""
    ok = [(c, r) for c, r, _ in cases if r.ok]
    md = ["## Mesh independence", ""]
    h = [float(c.config.mesh.size_mm) for c, _ in ok]
    if len(ok) < 3:
        md += [f"Only {len(ok)} mesh(es) completed: Richardson extrapolation needs three.", ""]
        return md
    # the three finest distinct sizes
    order = np.argsort(h)[:3]
    conv = {}
    md += [
        "| quantity | h (mm) | values | observed order p | extrapolated | GCI fine (%) | GCI medium (%) | note |",
        "|---|---|---|---|---|---|---|---|",
    ]
    statistic = str(ok[order[0]][1].statistic or "max")
    for key, label in (
        ("sigma_max_mpa", f"σ_ref = {statistic} (MPa)"),
        ("K_I", f"K_I at the {statistic} instant (MPa√m)"),
    ):
        vals = [getattr(ok[i][1], key) for i in order]
        if any(v is None or not math.isfinite(float(v)) for v in vals):
            md.append(f"| {label} | – | – | – | – | – | – | not available |")
            continue
        try:
            rr = richardson([h[i] for i in order], vals)
        except ValueError as err:
            md.append(f"| {label} | – | – | – | – | – | – | {err} |")
            continue
        conv[key] = rr.as_dict()
        conv[key]["statistic"] = statistic
        note = rr.note
        if key == "sigma_max_mpa":
            # sorted by h like rr.phi: the statistic's CI at each mesh, and whether the mesh
            # changes exceed it (else the GCI measures the statistic's scatter)
            ci = [ok[i][1].sigma_ci95_mpa for i in order]
            res = resolved_by_ci(rr.phi, ci)
            conv[key]["ci95_mpa"] = ci
            conv[key]["ci_resolution"] = res
            if statistic == "max":
                note = (note + "; " if note else "") + (
                    "a sample maximum, not a converged statistic (issue 12): its GCI is not an"
                    " error band"
                )
            elif res["resolved"] is False:
                note = (note + "; " if note else "") + (
                    "the mesh changes lie within the statistic's 95 % CI: the GCI is not resolved"
                )
        md.append(
            f"| {label} | {', '.join(f'{x:g}' for x in rr.h)} | {', '.join(f'{x:.4g}' for x in rr.phi)} | "
            f"{rr.order:.3g} | {rr.extrapolated:.4g} | {100 * rr.gci_fine:.3g} | {100 * rr.gci_medium:.3g} | "
            f"{note or '–'} |"
        )
        figures[f"convergence_{key}"] = plots.plot_convergence(
            rr.h, rr.phi, rr, out, f"convergence_{key}", label
        )
    rows = paper_study.get("rows", [])
    if len(rows) >= 3:
        try:
            pr = richardson(
                [r["match"]["mesh.size_mm"] for r in rows], [r["sigma_max_mpa"] for r in rows]
            )
            conv["paper_sigma_max_mpa"] = pr.as_dict()
            md.append(
                f"| paper σmax (MPa) | {', '.join(f'{x:g}' for x in pr.h)} | "
                f"{', '.join(f'{x:.4g}' for x in pr.phi)} | {pr.order:.3g} | {pr.extrapolated:.4g} | "
                f"{100 * pr.gci_fine:.3g} | {100 * pr.gci_medium:.3g} | {pr.note or '–'} |"
            )
        except (ValueError, KeyError):
            pass
    md += [
        "",
        "Equations: Roache (1998) / Celik et al. (2008), see `workbench/study/richardson.py`. "
        "h is the nominal global element size; the crack-front size is held fixed, so the sequence measures "
        "the global mesh only. An observed order far above the formal order of the element stress (1 for "
        "linear tetrahedra) means the sequence is not in the asymptotic range.",
        "",
    ]
    atomic_write_text(out / "convergence.json", json.dumps(conv, indent=2) + "\n")
    return md
