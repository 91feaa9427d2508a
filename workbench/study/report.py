"""Tables (CSV, Markdown), the comparison with the paper, and ``report.md`` / ``report.html``.

The parameter table is pulled from the config objects themselves: every field
of the case config with its value, and its documented source (the
``source`` of a material, or the comment block written above the field in
``workbench/config/*.py``, e.g. the ``ASSUMED: ...`` notes).
"""

from __future__ import annotations

import csv
import dataclasses
import datetime as _dt
import html
import inspect
import io
import math
import re
from pathlib import Path
from typing import Any

from workbench.config.template import PRESET_SOURCES as _PRESET_SOURCES
from workbench.storage import atomic_write_text
from workbench.study.study import get_param

REPO_ROOT = Path(__file__).resolve().parents[2]


# the long table (table.csv, and the collapsible section of the report): every figure of a case
TABLE_COLUMNS = [
    ("case", "case"),
    ("status", "status"),
    ("K_I_max_mpa_sqrt_m", "K_I,max (MPa√m)"),
    ("K_I_max_ci95_lo_mpa_sqrt_m", "K_I,max CI low"),
    ("K_I_max_ci95_hi_mpa_sqrt_m", "K_I,max CI high"),
    ("delta_K_mpa_sqrt_m", "ΔK (MPa√m)"),
    ("delta_K_th_mpa_sqrt_m", "ΔK_th (MPa√m)"),
    ("sigma_nominal_mpa", "σ_nom (MPa)"),
    ("paper_sigma_max_mpa", "paper σmax (MPa)"),
    ("sigma_nominal_rel_diff_pct", "Δσ_nom vs paper (%)"),
    ("root_stress_name", "root stress"),
    ("root_stress_mpa", "root stress (MPa)"),
    ("root_stress_ci95_lo_mpa", "root stress CI low (MPa)"),
    ("root_stress_ci95_hi_mpa", "root stress CI high (MPa)"),
    ("paper_in_ci95", "paper σmax inside root-stress CI"),
    ("root_stress_rel_diff_pct", "Δ root stress vs paper σmax (%)"),
    ("root_nodal_average_mpa", "nodal-averaged root σ at t_max (MPa)"),
    ("K_I", "K_I at t_max (MPa√m)"),
    ("K_II", "K_II at t_max (MPa√m)"),
    ("K_III", "K_III at t_max (MPa√m)"),
    ("delta_K_eq", "ΔK_eq (MPa√m)"),
    ("a_critical_mm", "a_c (mm)"),
    ("governed_by", "a_c governed by"),
    ("cycles", "life (cycles)"),
    ("hours", "life (h)"),
    ("K_source", "life K source"),
    ("life", "life"),
    ("cycles_paper_form", "Paris life, paper form (cycles)"),
    ("paper_cycles", "paper life (cycles)"),
    ("cycles_rel_diff_pct", "Δlife paper form vs paper (%)"),
    ("propagates", "propagates"),
    ("paper_propagates", "paper propagates"),
    ("reason", "reason"),
]
# the columns of a study with realisations (``study.realisations`` > 1), after the CI columns
REALISATION_COLUMNS = [
    ("realisations", "runs (realisations)"),
    ("K_I_max_realisation_min_mpa_sqrt_m", "K_I,max over realisations: min"),
    ("K_I_max_realisation_max_mpa_sqrt_m", "K_I,max over realisations: max"),
    ("root_stress_realisation_min_mpa", "root stress over realisations: min (MPa)"),
    ("root_stress_realisation_max_mpa", "root stress over realisations: max (MPa)"),
]
REALISATIONS_NOT_MEASURED = (
    "spread over realisations not measured (study.realisations = 1): a run from a perturbed"
    " start can land outside the CI over revolutions, which is one run's; set"
    " study.realisations = N to run each case N times (docs/reliability.md)"
)
# the short table of the report (fits a 1280 px page)
SHORT_COLUMNS = [
    ("case", "case"),
    ("K_I_max", "K_I,max [95 % CI] (MPa√m)"),
    ("delta_K_vs_th", "ΔK vs ΔK_th (MPa√m)"),
    ("sigma_nominal_mpa", "σ_nom (MPa)"),
    ("paper_sigma_max_mpa", "paper σmax (MPa)"),
    ("sigma_nominal_rel_diff_pct", "Δ (%)"),
    ("root_stress", "root stress [95 % CI] (MPa)"),
    ("life", "life"),
    ("paper_cycles", "paper life (cycles)"),
]
# significant digits of the numbers in table.csv (no float noise such as 2.3499999999999996)
CSV_DIGITS = 6


# ------------------------------------------------------------------ the headline
NA = "n/a"  # what a reader sees where a quantity is not (yet) computed
QUICK_NOTE = "quick mesh: a check of the chain, not a converged answer"
HEADLINE_NAME = "K_I,max"
HEADLINE_MEANING = (
    "K_I,max = median over the settled cage revolutions of the per-revolution maximum of K_I "
    "(front maximum), with its bootstrap 95 % CI (crack_loading.K_I_max_mpa_sqrt_m)"
)
_MEASURE_TEXT = {"von_mises": "von Mises", "max_principal": "max principal", "opening": "opening"}
_MEASURE_SYMBOL = {"von_mises": "σ_vM", "max_principal": "σ_1", "opening": "σ_open"}
# where the default Paris constants come from (workbench.fracture.materials): said at the life
PARIS_PROVENANCE = {
    "brass": (
        "Paris C, m and K_C fitted to the paper's own lives (so a life difference only restates "
        "the loading difference); no measured brass law is in the library: the same C, m are "
        "Barsom's measured ferrite-pearlite steel law (material steel_ferrite_pearlite_barsom)"
    ),
    "brass_yang2025_calibrated": (
        "Paris C, m and K_C least-squares fitted to the paper's own lives; no measured brass law "
        "is in the library: Barsom's measured steel law is steel_ferrite_pearlite_barsom"
    ),
    "steel_ferrite_pearlite_barsom": (
        "Paris C, m measured: Barsom & Rolfe 1987, ferrite-pearlite steels (not a brass)"
    ),
}


def root_stress_name(measure: str | None, statistic: str | None, chain: str = "dynamic") -> str:
    """The root stress under its own name, e.g. ``root σ_vM p90`` (never the paper's σmax)."""
    sym = _MEASURE_SYMBOL.get(measure or "", measure or "σ")
    stat = statistic or "max"
    if chain == "static":
        stat = "peak of the static load case"
    elif stat == "max":
        stat = "max over the output samples"
    elif stat == "median_per_revolution_max":
        stat = "median per-revolution max"
    else:
        stat = stat.replace("_", " ")
    return f"root {sym} {stat}"


def _num(v) -> float | None:
    try:
        v = float(v)
    except (TypeError, ValueError):
        return None
    return v if math.isfinite(v) else None


def _life_dict(r) -> dict:
    life = r.life
    if life is None:
        return {}
    d = life.to_dict() if hasattr(life, "to_dict") else dict(life)
    for k in ("hours", "K_source", "K_max_mpa_sqrt_m"):  # issue 19 keys, read when present
        if d.get(k) is None and getattr(life, k, None) is not None:
            d[k] = getattr(life, k)
    return d


def life_headline(r) -> dict:
    """What the life of a case is and what it is built from (JSON ``headline.life``).

    ``text``: cycles and hours, or ``no growth: ΔK < ΔK_th``; ``built_from``: the K the life
    used (``K_source`` "fe" or "paper_form", issue 19) and the Paris constants' provenance;
    ``warning``: a life that grows while the case's FE K lies below the threshold, said so.
    """
    d = _life_dict(r)
    if not d:
        return {
            "text": NA,
            "cycles": None,
            "hours": None,
            "K_source": None,
            "K_max_mpa_sqrt_m": None,
            "built_from": NA,
            "paris_constants": "",
            "material": None,
            "delta_K_th_mpa_sqrt_m": None,
            "warning": "",
            "warning_short": "",
        }
    cycles, hours = _num(d.get("cycles")), _num(d.get("hours"))
    dk0, dk_th = _num(d.get("delta_K_initial_mpa_sqrt_m")), _num(d.get("delta_K_th_mpa_sqrt_m"))
    src = d.get("K_source")
    if src == "fe":
        built = "FE K of the case (growth law over its ΔK spectrum)"
    elif src == "paper_form":
        built = "paper form: K = 1.1215 σ √(πa) on the nominal stress"
    else:
        built = f"K = Y σ_ref √(πa), Y: {d.get('geometry_factor') or NA}, σ_ref = the root stress"
    k_used = _num(d.get("K_max_mpa_sqrt_m"))  # in the table's K_I,max column, not in the note
    material = str(d.get("material") or "")
    prov = PARIS_PROVENANCE.get(material, f"Paris constants of material {material or NA}")
    if not d.get("propagates"):
        text = "no growth: ΔK < ΔK_th"
        if dk0 is not None and dk_th is not None:
            text += f" ({dk0:.3g} < {dk_th:.3g} MPa√m)"
    elif cycles is None:
        text = NA
    else:
        text = f"{cycles:.3g} cycles, " + (f"{hours:.3g} h" if hours is not None else f"{NA} h")
    warning = warning_short = ""
    cl = r.crack_loading
    fe_dk = _num(cl.delta_K_mpa_sqrt_m) if cl else None
    fe_label = "the FE ΔK"
    if fe_dk is None and r.sif is not None and _num(r.sif.K_I) is not None:
        fe_dk, fe_label = abs(float(r.sif.K_I)), "the FE K_I at the statistic's instant"
    if d.get("propagates") and src != "fe" and fe_dk is not None and dk_th and fe_dk < dk_th:
        warning = (
            f"grows only in the life's own form (ΔK = {_fmt(dk0)} MPa√m from σ_ref); "
            f"{fe_label} {fe_dk:.3g} MPa√m is below ΔK_th {dk_th:.3g}"
        )
        warning_short = f"paper-form growth only: FE K {fe_dk:.3g} < ΔK_th {dk_th:.3g} MPa√m"
    return {
        "text": text,
        "cycles": cycles,
        "hours": hours,
        "K_source": src or None,
        "K_max_mpa_sqrt_m": k_used,
        "built_from": built,
        "paris_constants": prov,
        "material": material or None,
        "delta_K_th_mpa_sqrt_m": dk_th,
        "warning": warning,
        "warning_short": warning_short,
    }


_REV_CACHE: dict[tuple[str, float], tuple[float, float, int] | None] = {}


def revolution_range_mpa(case_dir, measure: str) -> tuple[float, float, int] | None:
    """(lowest, highest, count) of the per-revolution maxima of the root stress (MPa) of a case's
    ``dataset.nc`` after its settle window (``post.statistics.revolution_extremes``); None
    without a dataset or a complete revolution. Memoised on the file's path and mtime."""
    if case_dir is None:
        return None
    p = Path(case_dir) / "dataset.nc"
    if not p.is_file():
        return None
    key = (str(p), p.stat().st_mtime)
    if key not in _REV_CACHE:
        _REV_CACHE[key] = None
        try:
            from workbench.dynamics.results import SimulationResult
            from workbench.post.statistics import revolution_extremes

            st = SimulationResult.load(p).root_stress_steps
            ext = revolution_extremes(
                st.time_s, st.measure(measure), st.cage_angle_rad, st.settle_s
            )
            if ext.n_revolutions:
                mx = ext.max_pa / 1e6
                _REV_CACHE[key] = (float(mx.min()), float(mx.max()), int(mx.size))
        except Exception:  # a figure of the summary, not worth a failed study
            _REV_CACHE[key] = None
    return _REV_CACHE[key]


def case_headline(case, r, case_dir, pub: dict | None, measure: str = "von_mises") -> dict:
    """The headline of one case (JSON ``headline`` of ``study --json`` cases; MPa, MPa√m).

    The K-based crack loading (``crack_loading``, issue 19) first, the nominal stress beside
    the paper's σmax, the root stress as an extra quantity under its own name, the life and
    what it is built from. A quantity not computed is None (printed ``n/a``).
    """
    cl = r.crack_loading
    get = (lambda k: _num(getattr(cl, k, None))) if cl else (lambda k: None)
    k_ci = cl.K_I_max_ci95_mpa_sqrt_m if cl else None
    k_rev = (cl.extra.get("K_I_max_per_revolution_range_mpa_sqrt_m") if cl else None) or None
    sig_nom = get("sigma_nominal_mpa")
    paper_sigma = _num(pub.get("sigma_max_mpa")) if pub else None
    rev = revolution_range_mpa(case_dir, measure) if r.chain == "dynamic" else None
    ci = r.sigma_ci95_mpa
    life = life_headline(r)
    return {
        "K_I_max_mpa_sqrt_m": get("K_I_max_mpa_sqrt_m"),
        "K_I_max_ci95_mpa_sqrt_m": list(k_ci) if k_ci else None,
        "K_I_max_revolution_range_mpa_sqrt_m": list(k_rev) if k_rev else None,
        "delta_K_mpa_sqrt_m": get("delta_K_mpa_sqrt_m"),
        "delta_K_th_mpa_sqrt_m": life["delta_K_th_mpa_sqrt_m"],
        "sigma_nominal_mpa": sig_nom,
        "paper_sigma_max_mpa": paper_sigma,
        "sigma_nominal_rel_diff_pct": _rel_pct(sig_nom, paper_sigma),
        "paper_cycles": _num(pub.get("cycles")) if pub else None,
        "root_stress_name": root_stress_name(
            r.sigma_measure or measure,
            r.statistic,
            r.chain,
        ),
        "root_stress_mpa": _num(r.sigma_max_mpa),
        "root_stress_ci95_mpa": list(ci) if ci else None,
        "root_stress_revolution_range_mpa": None if rev is None else [rev[0], rev[1]],
        "n_revolutions": r.n_revolutions,
        "life": life,
    }


def worst_case(headlines: list[dict | None]) -> int | None:
    """Index of the worst case: the largest K_I,max, else (no K yet) the largest root stress."""
    for key in ("K_I_max_mpa_sqrt_m", "root_stress_mpa"):
        vals = [(h or {}).get(key) for h in headlines]
        if any(v is not None for v in vals):
            return max((i for i, v in enumerate(vals) if v is not None), key=lambda i: vals[i])
    return None


def _ci_text(value, ci, digits: int = 3) -> str:
    if value is None:
        return NA
    s = f"{value:.{digits}g}"
    if ci and len(ci) == 2 and ci[0] is not None and ci[1] is not None:
        s += f" [{ci[0]:.{digits}g}, {ci[1]:.{digits}g}]"
    return s


def _range_text(rng, digits: int = 3) -> str:
    if not rng:
        return NA
    return f"{rng[0]:.{digits}g}–{rng[1]:.{digits}g}"


def _runs_text(sp: dict | None) -> str:
    if not sp:
        return NA
    return f"{_range_text(sp.get('K_I_max_range_mpa_sqrt_m'))} (n={sp['finished']})"


def headline_table(summary: dict) -> list[str]:
    """The printed summary of ``workbench study``: a header and one aligned row per case."""
    cases = summary.get("cases", [])
    hs = [c.get("headline") for c in cases]
    worst = summary.get("worst_case")
    root_names = {h["root_stress_name"] for h in hs if h}
    root_head = (root_names.pop() if len(root_names) == 1 else "root stress") + " [CI] MPa"
    with_runs = any(h and h.get("realisations") for h in hs)
    head = [
        "case",
        f"{HEADLINE_NAME} [95% CI] MPa√m",
        "per-rev range",
        *(["range over runs"] if with_runs else []),
        "ΔK vs ΔK_th MPa√m",
        "σ_nom MPa",
        "paper σmax MPa (Δ)",
        root_head,
        "per-rev range MPa",
        "life",
    ]
    rows = []
    for i, (c, h) in enumerate(zip(cases, hs, strict=True)):
        label = str(c.get("label", "")) + (" *" if i == worst else "")
        if c.get("status") != "ok" or not h:
            rows.append([label, f"{c.get('status')}: {c.get('reason') or ''}"])
            continue
        dk, th = h.get("delta_K_mpa_sqrt_m"), h.get("delta_K_th_mpa_sqrt_m")
        dk_text = (
            f"{NA} vs {th:.3g}"
            if dk is None and th is not None
            else NA
            if dk is None
            else f"{dk:.3g} {'<' if th is not None and dk < th else '≥'} {th:.3g}"
            if th is not None
            else f"{dk:.3g}"
        )
        ps, diff = h.get("paper_sigma_max_mpa"), h.get("sigma_nominal_rel_diff_pct")
        paper = NA if ps is None else f"{ps:.4g} ({NA if diff is None else f'{diff:+.0f} %'})"
        rows.append(
            [
                label,
                _ci_text(h.get("K_I_max_mpa_sqrt_m"), h.get("K_I_max_ci95_mpa_sqrt_m")),
                _range_text(h.get("K_I_max_revolution_range_mpa_sqrt_m")),
                *([_runs_text(h.get("realisations"))] if with_runs else []),
                dk_text,
                NA if h.get("sigma_nominal_mpa") is None else f"{h['sigma_nominal_mpa']:.3g}",
                paper,
                _ci_text(h.get("root_stress_mpa"), h.get("root_stress_ci95_mpa")),
                _range_text(h.get("root_stress_revolution_range_mpa")),
                h["life"]["text"],
            ]
        )
    full = [r for r in [head, *rows] if len(r) == len(head)]  # a failed case spans the row
    widths = [max(len(r[j]) for r in full) for j in range(len(head))]

    def line(cells):
        if len(cells) == 2 and len(head) > 2:  # a failed case: its reason across the row
            return f"{cells[0]:<{widths[0]}}  {cells[1]}"
        return "  ".join(f"{x:<{w}}" for x, w in zip(cells, widths, strict=True)).rstrip()

    out = []
    title = f"{summary.get('study', '')}: {len(cases)} case(s)"
    if summary.get("quick"):
        title += f" ({QUICK_NOTE})"
    out.append(title)
    out.append(HEADLINE_MEANING + ".")
    out.append(line(head))
    out.append("  ".join("-" * w for w in widths))
    out.extend(line(r) for r in rows)
    notes = []
    if worst is not None:
        notes.append(
            "* worst case (largest K_I,max"
            + (
                ""
                if hs[worst] and hs[worst].get("K_I_max_mpa_sqrt_m") is not None
                else "; no K_I,max yet: largest root stress"
            )
            + ")"
        )
    if with_runs:
        notes.append(
            "range over runs: min–max of K_I,max over the case and its runs from perturbed "
            "starts (study.realisations); the CI is over the revolutions of one run."
        )
    elif summary.get("realisations") == 1 and summary.get("chain") == "dynamic":
        notes.append(REALISATIONS_NOT_MEASURED + ".")
    notes.append(
        "σ_nom: nominal stress at the crack site from K (the quantity the paper's σmax compares "
        "with); Δ = (σ_nom − paper) / paper. The root stress is the notch-root peak, not σmax."
    )
    lifes = [h["life"] for h in hs if h]
    if lifes:
        built = sorted({life["built_from"] for life in lifes if life["built_from"] != NA})
        prov = sorted({life["paris_constants"] for life in lifes if life.get("paris_constants")})
        if built:
            notes.append("life: load cycles to a_c; built from " + "; ".join(built) + ".")
        notes.extend(f"life constants: {p}." for p in prov)
    for c, h in zip(cases, hs, strict=True):
        if h and h["life"].get("warning"):
            notes.append(f"{c.get('label')}: {h['life']['warning']}.")
    out.extend(notes)
    return out


# ------------------------------------------------------------------ paper values
def _same(a, b) -> bool:
    if isinstance(a, (int, float)) and isinstance(b, (int, float)) and not isinstance(a, bool):
        return math.isclose(float(a), float(b), rel_tol=1e-9, abs_tol=1e-12)
    return a == b


def match_paper_row(case, rows: list[dict]) -> dict | None:
    """The published row whose ``match`` fields all equal this case's config values."""
    for row in rows:
        try:
            if all(_same(get_param(case.config, k), v) for k, v in row.get("match", {}).items()):
                return row
        except Exception:
            continue
    return None


def _rel_pct(ours, theirs):
    if ours is None or theirs is None:
        return None
    try:
        ours, theirs = float(ours), float(theirs)
    except (TypeError, ValueError):
        return None
    if not (math.isfinite(ours) and math.isfinite(theirs)) or theirs == 0:
        return None
    return 100.0 * (ours - theirs) / theirs


def table_rows(cases, paper: dict, paper_key: str, spread: dict | None = None) -> list[dict]:
    """One row per case (failed ones too, with their reason), the paper's values beside ours:
    the K-based loading and the nominal stress first (``case_headline``), the root stress
    under its own name, the life and what it is built from. ``spread``: the
    ``realisation_spread`` of the study's runs (the row of a case run N times carries the range
    over its N runs)."""
    rows_pub = paper.get("studies", {}).get(paper_key, {}).get("rows", []) if paper_key else []
    rows = []
    for c, r, d in cases:
        row = {k: getattr(r, k, None) for k, _ in TABLE_COLUMNS}
        row["case"] = c.label
        row["params"] = c.params
        pub = match_paper_row(c, rows_pub)
        row["paper_sigma_max_mpa"] = pub.get("sigma_max_mpa") if pub else None
        row["paper_cycles"] = pub.get("cycles") if pub else None
        row["paper_propagates"] = pub.get("propagates") if pub else None
        ok = r.ok
        h = case_headline(c, r, d, pub) if ok else None
        if h:
            for k in (
                "K_I_max_mpa_sqrt_m",
                "delta_K_mpa_sqrt_m",
                "delta_K_th_mpa_sqrt_m",
                "sigma_nominal_mpa",
                "sigma_nominal_rel_diff_pct",
                "root_stress_name",
                "root_stress_mpa",
            ):
                row[k] = h[k]
            kci, sci = h["K_I_max_ci95_mpa_sqrt_m"], h["root_stress_ci95_mpa"]
            row["K_I_max_ci95_lo_mpa_sqrt_m"], row["K_I_max_ci95_hi_mpa_sqrt_m"] = kci or (
                None,
                None,
            )
            row["root_stress_ci95_lo_mpa"], row["root_stress_ci95_hi_mpa"] = sci or (None, None)
            row["K_I_max"] = _ci_text(h["K_I_max_mpa_sqrt_m"], kci)
            row["root_stress"] = f"{h['root_stress_name']}: {_ci_text(h['root_stress_mpa'], sci)}"
            dk, th = h["delta_K_mpa_sqrt_m"], h["delta_K_th_mpa_sqrt_m"]
            row["delta_K_vs_th"] = (
                f"{NA} vs {_fmt(th)}" if dk is None else f"{_fmt(dk)} vs {_fmt(th)}"
            )
            life = h["life"]
            row["life"] = life["text"] + (f" ({life['warning_short']})" if life["warning"] else "")
            row["hours"], row["K_source"] = life["hours"], life["K_source"]
        row["root_stress_rel_diff_pct"] = _rel_pct(r.sigma_max_mpa, row["paper_sigma_max_mpa"])
        ci = r.sigma_ci95_mpa
        row["sigma_ci95"] = f"{ci[0]:.4g}–{ci[1]:.4g}" if ci else None
        pv = row["paper_sigma_max_mpa"]
        row["paper_in_ci95"] = bool(ci[0] <= pv <= ci[1]) if (ci and pv is not None) else None
        # the paper tabulates the Paris life to the toughness size without threshold: compare like with like
        row["cycles_rel_diff_pct"] = _rel_pct(r.cycles_paper_form, row["paper_cycles"])
        sp = (spread or {}).get(c.index)
        if sp:
            row["realisations"] = sp["runs"]
            kr, sr = sp["K_I_max_range_mpa_sqrt_m"], sp["root_stress_range_mpa"]
            row["K_I_max_realisation_min_mpa_sqrt_m"], row["K_I_max_realisation_max_mpa_sqrt_m"] = (
                kr or (None, None)
            )
            row["root_stress_realisation_min_mpa"], row["root_stress_realisation_max_mpa"] = sr or (
                None,
                None,
            )
            row["K_I_max_realisations"] = (
                f"{_range_text(kr)} ({sp['finished']} of {sp['runs']} runs)" if kr else NA
            )
            row["realisation_spread"] = sp
        rows.append(row)
    return rows


def _csv_value(v):
    """A CSV cell: rounded to ``CSV_DIGITS`` significant digits, empty for None / non-finite."""
    if v is None:
        return ""
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        if not math.isfinite(v):
            return "inf" if v > 0 else ""
        return f"{v:.{CSV_DIGITS}g}"
    return v


def _fmt(v) -> str:
    if v is None:
        return "–"
    if isinstance(v, bool):
        return "yes" if v else "no"
    if isinstance(v, float):
        if not math.isfinite(v):
            return "inf" if v > 0 else ("–" if math.isnan(v) else "-inf")
        a = abs(v)
        if a != 0 and (a >= 1e5 or a < 1e-2):
            return f"{v:.4e}"
        return f"{v:.4g}"
    return str(v).replace("|", "/").replace("\n", " ")


def table_columns(rows: list[dict]) -> list[tuple[str, str]]:
    """The long table's columns: ``TABLE_COLUMNS``, and the realisation columns after the
    K_I,max CI when a case of the study was run more than once."""
    if not any(row.get("realisations") for row in rows):
        return TABLE_COLUMNS
    at = [k for k, _ in TABLE_COLUMNS].index("K_I_max_ci95_hi_mpa_sqrt_m") + 1
    return TABLE_COLUMNS[:at] + REALISATION_COLUMNS + TABLE_COLUMNS[at:]


def realisation_spread(cases) -> dict[int, dict[str, Any]]:
    """Per case run more than once (``study.realisations``): the number of runs and the range
    (min, max) of K_I,max and of the root-stress statistic over the runs that finished, keyed
    by the case's index. Its realisations are the cases whose ``realisation_of`` is that index."""
    groups: dict[int, list] = {}
    for c, r, _ in cases:
        groups.setdefault(c.index if c.realisation_of is None else c.realisation_of, []).append(r)
    out: dict[int, dict[str, Any]] = {}
    for index, runs in groups.items():
        if len(runs) < 2:
            continue
        ok = [r for r in runs if r.ok]
        k_vals = [
            v
            for v in (_num(r.crack_loading.K_I_max_mpa_sqrt_m) for r in ok if r.crack_loading)
            if v is not None
        ]
        s_vals = [v for v in (_num(r.sigma_max_mpa) for r in ok) if v is not None]
        out[index] = {
            "runs": len(runs),
            "finished": len(ok),
            "K_I_max_values_mpa_sqrt_m": k_vals,
            "K_I_max_range_mpa_sqrt_m": [min(k_vals), max(k_vals)] if k_vals else None,
            "root_stress_values_mpa": s_vals,
            "root_stress_range_mpa": [min(s_vals), max(s_vals)] if s_vals else None,
        }
    return out


def write_tables(rows: list[dict], out: Path) -> dict[str, str]:
    """``table.csv`` (every column, numbers rounded, CI bounds in their own columns) and
    ``table.md`` (the short table, then the long one)."""
    columns = table_columns(rows)
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow([k for k, _ in columns])
    for row in rows:
        w.writerow([_csv_value(row.get(k)) for k, _ in columns])
    atomic_write_text(out / "table.csv", buf.getvalue())
    short = SHORT_COLUMNS
    if columns is not TABLE_COLUMNS:
        short = SHORT_COLUMNS[:2] + [("K_I_max_realisations", "K_I,max over runs")] + short[2:]
    text = markdown_table(rows, short, none=NA) + "\n\n" + markdown_table(rows, columns) + "\n"
    atomic_write_text(out / "table.md", text)
    return {"table_csv": "table.csv", "table_md": "table.md"}


def markdown_table(rows: list[dict], columns=TABLE_COLUMNS, none: str = "–") -> str:
    """A Markdown table of ``rows``; ``none`` is what an absent value shows (``n/a``, ``–``)."""
    lines = ["| " + " | ".join(h for _, h in columns) + " |", "|" + "---|" * len(columns)]
    for row in rows:
        cells = [none if row.get(k) is None else _fmt(row.get(k)) for k, _ in columns]
        lines.append("| " + " | ".join(cells) + " |")
    return "\n".join(lines)


def write_life_inputs(cases, out: Path, parameter: str = "") -> dict[str, str]:
    """The inputs of the user guide's ``workbench life`` examples, from the study's cases:

    ``cases/<id>/root_stress.csv``  the case's crack-root stress at its output samples (the
                                    study's measure, MPa; ``life --history``)
    ``y_of_a.csv``                  for a sweep of ``cracks[0].depth_mm``: a_mm, Y with Y the
                                    geometry factor the FE K implies at σ_ref
                                    (``CaseResult.Y_fe``, ``life --y-table``)
    """
    import numpy as np

    written: dict[str, str] = {}
    for _, r, d in cases:
        p = Path(d) / "fields.npz"
        if not (r.ok and p.is_file()):
            continue
        with np.load(p, allow_pickle=False) as z:
            t, sig = z["time_s"], z["root_sigma_pa"]
        lines = [
            f"# crack-root {_MEASURE_TEXT.get(r.sigma_measure, r.sigma_measure)} stress (max over"
            " the root elements) at the output samples of the case; workbench life --history",
            "time_ms,stress_mpa",
        ]
        lines += [f"{1e3 * a:.6g},{b / 1e6:.6g}" for a, b in zip(t, sig, strict=True)]
        atomic_write_text(Path(d) / "root_stress.csv", "\n".join(lines) + "\n")
        r.files["root_stress_csv"] = "root_stress.csv"
        written[str(Path(d).name)] = "root_stress.csv"
    if parameter == "cracks[0].depth_mm":
        pts = sorted(
            (float(c.params[parameter]), float(r.Y_fe))
            for c, r, _ in cases
            if r.ok and _num(r.Y_fe) is not None
        )
        if len(pts) >= 2:
            lines = [
                "# Y(a) = K_I / (sigma_ref sqrt(pi a)): the geometry factor the FE K implies at the",
                "# study's root stress sigma_ref (a notch-root stress, not a nominal one: issue 19);",
                "# workbench life --y-table",
                "a_mm,Y",
            ] + [f"{a:.6g},{y:.6g}" for a, y in pts]
            atomic_write_text(out / "y_of_a.csv", "\n".join(lines) + "\n")
            written["y_of_a"] = "y_of_a.csv"
    return written


# ------------------------------------------------------------------ parameters and sources
_SECTION_RULE = re.compile(r"[-=*~ ]{3,}.*?[-=*~ ]{3,}|[-=*~]+")


def _field_comments(cls) -> dict[str, str]:
    """Comment block written directly above each field of a dataclass (its documented source)."""
    try:
        src = inspect.getsource(cls)
    except (OSError, TypeError):
        return {}
    out, pending = {}, []
    for line in src.splitlines():
        s = line.strip()
        if s.startswith("#"):
            text = s.lstrip("#").strip()
            if _SECTION_RULE.fullmatch(text):  # a section rule (``# ---- traction ----``)
                pending = []
            elif text:
                pending.append(text)
            continue
        m = re.match(r"([A-Za-z_][A-Za-z0-9_]*)\s*:", s)
        if m and pending:
            out[m.group(1)] = " ".join(pending)
        if s:
            pending = []
    return out


def _default_of(cls, name):
    for f in dataclasses.fields(cls):
        if f.name == name:
            if f.default is not dataclasses.MISSING:
                return f.default
            if f.default_factory is not dataclasses.MISSING:  # type: ignore[misc]
                return f.default_factory()  # type: ignore[misc]
    return dataclasses.MISSING


def parameter_table(cfg, prefix: str = "") -> list[tuple[str, str, str]]:
    """[(dotted name, value, source)] for every leaf field of the config.

    The source is the comment written above the field in its config module (the
    ``ASSUMED: ...`` notes), a material's ``source``, or for the preset's own
    uncommented fields the table of the paper they come from; a value that
    differs from its default is marked as set by the study or case file.
    """
    rows = []
    if not dataclasses.is_dataclass(cfg):
        return rows
    comments = _field_comments(type(cfg))
    src_default = getattr(cfg, "source", "") if hasattr(cfg, "source") else ""
    for f in dataclasses.fields(cfg):
        v = getattr(cfg, f.name)
        name = f"{prefix}{f.name}"
        if dataclasses.is_dataclass(v):
            rows.extend(parameter_table(v, name + "."))
        elif isinstance(v, list) and v and dataclasses.is_dataclass(v[0]):
            for i, item in enumerate(v):
                rows.extend(parameter_table(item, f"{name}[{i}]."))
        else:
            if f.name == "source":
                continue
            source = comments.get(f.name, "") or (src_default if src_default else "")
            default = _default_of(type(cfg), f.name)
            if (
                default is not dataclasses.MISSING
                and default != v
                and type(cfg).__name__ != "CrackSpec"
            ):
                was = f"set by the study file (default {_fmt(default)})"
                source = f"{was}; the default's source: {source}" if source else was
            elif not source:
                source = _PRESET_SOURCES.get(type(cfg).__name__, "")
            rows.append((name, _fmt(v) if not isinstance(v, str) else v, source))
    return rows


# ------------------------------------------------------------------ explanations
def _stress_difference(row: dict) -> tuple[float | None, str]:
    """(difference % from the paper's σmax, of what): σ_nom where K gives it, else the root stress."""
    if row.get("sigma_nominal_rel_diff_pct") is not None:
        return row["sigma_nominal_rel_diff_pct"], "σ_nom"
    return row.get("root_stress_rel_diff_pct"), str(row.get("root_stress_name") or "root stress")


def explain_difference(
    row: dict, result: dict, settings, quick: bool, paris_m: float | None
) -> str:
    """Known reasons for a difference above 10 % from the paper, as far as they are known."""
    reasons = []
    ds, what = _stress_difference(row)
    dl = row.get("cycles_rel_diff_pct")
    if quick:
        reasons.append(
            "quick mode: coarse mesh and a short simulation, not the paper's 0.5 mm mesh"
        )
    if settings.chain == "static":
        reasons.append(
            "static chain: quasi-static pocket load of an assumed magnitude, not the bearing dynamics"
        )
    if ds is not None and abs(ds) > 10:
        reasons.append(
            f"{what} against the paper's σmax: the paper's inputs that drive the pocket forces (pocket and guide clearances, friction, "
            "oil drag, simulated time) are not published and were assumed; the paper does not say which "
            "stress its σmax is nor how its 0.1 mm slot root was meshed in Hypermesh"
            + (
                "; the root stress is a notch-root peak, not the nominal stress the paper's life"
                " formula expects (issue 19)"
                if what != "σ_nom"
                else ""
            )
        )
    if dl is not None and abs(dl) > 10 and ds is not None and paris_m:
        ratio_s = 1 + ds / 100.0
        predicted = 100.0 * (ratio_s ** (-paris_m) - 1.0)
        reasons.append(
            f"life: our paper-form life uses the Paris constants and K_C that reproduce the paper's lives from "
            f"the paper's own σmax (workbench.fracture.materials), so the whole life difference is the σmax "
            f"difference: through σmax^-m with m = {paris_m:g} it predicts {predicted:+.0f} % (observed "
            f"{dl:+.0f} %), the rest through the critical size a_c = (1/π)(K_C/(f σmax))²"
        )
    pub_prop, our_prop = row.get("paper_propagates"), result.propagates
    life = result.life
    if pub_prop is not None and our_prop is not None and bool(pub_prop) != bool(our_prop):
        reasons.append(
            f"propagation differs: our ΔK(a0) = {_fmt(life.delta_K_initial / 1e6)} MPa√m against the "
            f"threshold ΔK_th = {_fmt(life.delta_K_th / 1e6)} MPa√m ({life.geometry}, Δσ = "
            f"{_fmt(life.delta_sigma / 1e6)} MPa), so the flag follows the σmax difference"
        )
    if not result.ok:
        reasons.append(f"case did not complete: {result.reason}")
    return "; ".join(reasons)


# ------------------------------------------------------------------ markdown -> html
def markdown_to_html(md: str, title: str) -> str:
    """A standalone HTML page of the report's Markdown (Python-Markdown, tables extension)."""
    import markdown

    body = markdown.markdown(md, extensions=["tables", "md_in_html"], output_format="html")
    return (
        f"<!DOCTYPE html>\n<html><head><meta charset='utf-8'><title>{html.escape(title)}</title>"
        "<style>body{font-family:sans-serif;max-width:1200px;margin:auto;padding:0 1em}"
        "td,th{font-size:12px}table{border-collapse:collapse;display:block;overflow-x:auto;"
        "max-width:100%}td,th{border:1px solid #999;padding:3px}"
        "img{max-width:100%}summary{cursor:pointer;font-weight:bold}</style>"
        f"</head><body>\n{body}\n</body></html>\n"
    )


# ------------------------------------------------------------------ the report
def write_report(
    study,
    cases,
    rows,
    out: Path,
    figures: dict,
    extra_sections: list[str],
    wall_s: float,
    life_fit: dict | None,
    paper: dict,
) -> dict[str, str]:
    s = study.settings
    paper_study = paper.get("studies", {}).get(s.paper, {}) if s.paper else {}
    md: list[str] = []
    md.append(f"# {s.title or s.name}{' (quick)' if study.quick else ''}")
    md.append("")
    timing = timing_summary(cases, wall_s)
    run_text = f"in {wall_s:.1f} s wall"
    if timing["resumed_cases"]:
        run_text += (
            f" ({timing['resumed_cases']} of {len(cases)} case(s) resumed from earlier runs that "
            f"computed for {timing['resumed_compute_s']:.1f} s; the cases computed now took "
            f"{timing['computed_now_s']:.1f} s)"
        )
    else:
        run_text += f" (the cases computed for {timing['compute_s']:.1f} s)"
    md.append(
        f"Generated {_dt.datetime.now(_dt.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')} by "
        f"`workbench study {study.source}{' --quick' if study.quick else ''}` {run_text}; "
        f"chain `{s.chain}`."
    )
    if study.quick:
        md.append("")
        md.append(f"**{QUICK_NOTE[0].upper() + QUICK_NOTE[1:]}.**")
    md.append("")
    md.append(
        f"The headline is the K-based crack loading: {HEADLINE_MEANING}; beside it the nominal "
        "stress at the crack site σ_nom (K / (Y √(πa))), the quantity the paper's σmax is "
        f"compared with. The root stress is an extra column under its own name: "
        f"{_sigma_meaning(s)}. `n/a`: not computed by this version of the chain."
    )
    n_ok = sum(1 for _, r, _ in cases if r.ok)
    md.append("")
    md.append(f"{n_ok} of {len(cases)} cases completed.")
    md.append("")
    md.append("## Results")
    md.append("")
    heads = [case_headline(c, r, d, None, s.sigma_measure) if r.ok else None for c, r, d in cases]
    worst = worst_case(heads)
    short = [
        dict(row, case=f"{row['case']} *") if i == worst else row for i, row in enumerate(rows)
    ]
    md.append(markdown_table(short, SHORT_COLUMNS, none=NA))
    md.append("")
    if worst is not None:
        by = "K_I,max" if heads[worst].get("K_I_max_mpa_sqrt_m") is not None else "root stress"
        md.append(f"\\* worst case (largest {by}).")
        md.append("")
    provenance = sorted(
        {h for _, r, _ in cases if r.ok and (h := life_headline(r)["paris_constants"])}
    )
    built = sorted({b for _, r, _ in cases if r.ok and (b := life_headline(r)["built_from"]) != NA})
    if built or provenance:
        md.append(
            "**Life column**: load cycles to the critical size a_c (hours at the operating speed "
            "where the life gives them); built from "
            + ("; ".join(built) or NA)
            + ". "
            + " ".join(f"**{p[0].upper() + p[1:]}.**" for p in provenance)
        )
        md.append("")
    md.append('<details markdown="1"><summary>All columns (also in table.csv)</summary>')
    md.append("")
    md.append(markdown_table(rows))
    md.append("")
    md.append("</details>")
    md.append("")
    if paper_study:
        md.append(f"## Comparison with Yang et al. 2025, {paper_study.get('table', '')}")
        md.append("")
        md.append(
            "Relative difference = (ours − paper) / paper, of the nominal stress σ_nom where K gives "
            "it, else of the root stress (named; a notch-root peak, not the paper's quantity). The "
            "life compared with the paper's is our "
            "Paris life in the paper's own form (constant f = 1.1215, a_c from K_C, no threshold, R = 0); "
            "the `life` column is the governing life (a_c also bounded by the remaining ligament, "
            "no growth below ΔK_th: then `–`). Each difference above 10 % is explained below as far as "
            "its cause is known."
        )
        md.append("")
        m = None
        for _, r, _ in cases:
            m = r.life.paris.m if r.life else m
        any_big = False
        for row, (_, r, _) in zip(rows, cases, strict=True):
            big = [
                v
                for v in (_stress_difference(row)[0], row.get("cycles_rel_diff_pct"))
                if v is not None and abs(v) > 10
            ]
            if big or not r.ok:
                any_big = True
                md.append(
                    f"- **{row['case']}**: Δ {_stress_difference(row)[1]} "
                    f"{_fmt(_stress_difference(row)[0])} %, Δlife (paper form) "
                    f"{_fmt(row.get('cycles_rel_diff_pct'))} %. "
                    + explain_difference(row, r, s, study.quick, m)
                )
        if not any_big:
            md.append("- every compared value is within 10 % of the paper.")
        md.append("")
    if life_fit:
        md.append("## Life fit")
        md.append("")
        ll = life_fit.get("log_linear")
        if ll:
            md.append(
                f"Fit of the paper-form lives: {ll['form']}, a = {ll['a']:.4g}, b = {ll['b']:.4g} "
                f"per unit of the parameter, R² on ln N = {ll['r2_ln']:.3f} "
                f"({life_fit.get('n_points', '?')} points, {ll['dof']} residual degrees of freedom)."
            )
            md.append("")
        cubic = (
            f"{life_fit['form']} ({life_fit['source']}): A = {life_fit['A']:.4e}, "
            f"B = {life_fit['B']:.4e}, C = {life_fit['C']:.4e}, D = {life_fit['D']:.4e}"
        )
        if life_fit.get("exact"):
            md.append(
                f"The paper's cubic form through these {life_fit.get('n_points')} points interpolates "
                f"them exactly (R² = 1 by construction, not a measure of fit; not drawn): {cubic}, "
                "given only beside the paper's coefficients."
            )
        else:
            md.append(f"{cubic}, R² = {life_fit['r2']:.5f}.")
        pf = paper_study.get("cubic_fit")
        if pf:
            md.append("")
            md.append(
                f"The paper's fit ({pf.get('note', '')}): A = {pf['A']}, B = {pf['B']}, C = {pf['C']}, "
                f"D = {pf['D']}."
            )
        md.append("")
    dyn_rows = [(c, r) for c, r, _ in cases if r.dynamics]
    if dyn_rows:
        md.append("## Bearing dynamics")
        md.append("")
        md.append(
            "From each case's simulation (`SimulationResult.summary()`); the orbit regime needs a few "
            "cage turns to be determined."
        )
        md.append("")
        md.append(
            "| case | simulated (s) | cage speed (r/min) | epicyclic (r/min) | cage slip | orbit regime | "
            "t of the root-stress statistic (ms) |"
        )
        md.append("|---|---|---|---|---|---|---|")
        for c, r in dyn_rows:
            d = r.dynamics
            md.append(
                f"| {c.label} | {_fmt(d.get('simulated_s'))} | {_fmt(d.get('cage_speed_rpm'))} | "
                f"{_fmt(d.get('epicyclic_cage_speed_rpm'))} | {_fmt(d.get('cage_slip'))} | "
                f"{_fmt(d.get('orbit_regime'))} | {_fmt(_ms(r.t_max_s))} |"
            )
        md.append("")
    k_rows = [(c, r) for c, r, _ in cases if r.sif is not None]
    if k_rows:
        md.append("## Stress intensity and notch root")
        md.append("")
        md.append(
            "K by displacement extrapolation of the face jump along the front at the instant of max root "
            "stress (MPa√m; station of max K_I, and the front means). For a slot the K are notch-apparent "
            "K of its flanks (a notch has no singularity) and the notch-root stress is what its fatigue "
            "follows."
        )
        md.append("")
        md.append(
            "| case | meaning | K_I | K_II | K_III | K_I mean | Y_FE = K_I/(σ_ref√(πa)) | notch-root max principal "
            "(MPa) | notch-root opening (MPa) |"
        )
        md.append("|---|---|---|---|---|---|---|---|---|")
        for c, r in k_rows:
            md.append(
                f"| {c.label} | {r.sif.meaning} | {_fmt(r.K_I)} | {_fmt(r.K_II)} | "
                f"{_fmt(r.K_III)} | {_fmt(r.sif.K_I_mean)} | {_fmt(r.Y_fe)} | "
                f"{_fmt(r.sif.notch_root.get('max_principal_mpa'))} | "
                f"{_fmt(r.sif.notch_root.get('opening_mpa'))} |"
            )
        md.append("")
        warned = [(c, r) for c, r in k_rows if r.sif.warning]
        for c, r in warned:
            md.append(f"- **{c.label}**: {r.sif.warning}")
        if warned:
            md.append("")
    md.extend(extra_sections)
    if figures:
        md.append("## Figures")
        md.append("")
        for name, fname in figures.items():
            md.append(f"### {FIGURE_TITLES.get(name, name.replace('_', ' '))}")
            md.append("")
            md.append(f"![{name}]({fname})")
            md.append("")
    md.append("## Nephograms")
    md.append("")
    md.append(
        "von Mises stress per element at the instant of the root-stress statistic (written on "
        "each image; field: each case's `field_source` in `cases/*/result.json`), unlit in a "
        "perceptually uniform map (viridis). The three views of a case share one colour range, "
        "up to the largest stress near the crack; a larger stress elsewhere saturates and the "
        "image says so. The arrow marks the crack root."
    )
    md.append("")
    for c, r, d in cases:
        files = r.files
        imgs = [f for k, f in files.items() if k.startswith("nephogram")]
        if not imgs:
            continue
        rel = Path(d).relative_to(out)
        md.append(f"### {c.label}")
        md.append("")
        md.append(
            f"field: {r.field_source}; {root_stress_name(r.sigma_measure, r.statistic, r.chain)} "
            f"{_fmt(r.sigma_max_mpa)} MPa, field at t = {_fmt(_ms(r.t_max_s))} ms"
        )
        md.append("")
        for f in imgs:
            md.append(f"![{c.label} {f}]({rel / f})")
        md.append("")
    md.append("## Case status")
    md.append("")
    md.append("| case | status | reason | wall (s) | cache hits | data |")
    md.append("|---|---|---|---|---|---|")
    for c, r, d in cases:
        rel = Path(d).relative_to(out)
        hits = ", ".join(k for k, v in r.cache_hits.items() if v) or "–"
        data = ", ".join(f"[{f}]({rel / f})" for f in r.files.values() if not f.endswith(".png"))
        md.append(
            f"| {c.label} | {r.status} | {_fmt(r.reason)} | {_fmt(r.wall_s)} | "
            f"{hits} | {data or '–'} |"
        )
    md.append("")
    md.append("## Parameters and their sources")
    md.append("")
    md.append(
        f"Base configuration of the study (each case changes only {', '.join(_swept(study)) or '–'}). "
        "Sources are the notes written beside each field in `workbench/config`."
    )
    md.append("")
    md.append("| parameter | value | source |")
    md.append("|---|---|---|")
    for name, v, src in parameter_table(study.base):
        md.append(f"| `{name}` | {_fmt(v)} | {_fmt(src) if src else ''} |")
    md.append("")
    md.append("## Study settings")
    md.append("")
    md.append("| setting | value |")
    md.append("|---|---|")
    for name, v in settings_rows(s):
        md.append(f"| `{name}` | {_fmt(v)} |")
    md.append("")
    md.append("## Further reading")
    md.append("")
    for doc, what in _DOCS:
        md.append(f"- [{doc}]({doc_link(doc, out)}): {what}")
    md.append("")
    text = link_doc_references("\n".join(md), out)
    atomic_write_text(out / "report.md", text)
    atomic_write_text(out / "report.html", markdown_to_html(text, s.title or s.name))
    return {"report_md": "report.md", "report_html": "report.html"}


# the documents the report points to (paths from the repository root)
_DOCS = (
    ("docs/user-guide.md", "the commands and the outputs of a study"),
    ("docs/studies.md", "the studies, their settings and what their results mean"),
    ("docs/theory/statistics.md", "the crack-loading statistics and their confidence intervals"),
    ("docs/theory/life.md", "the life and where its constants come from"),
    ("docs/theory.md", "the equations of the chain and their sources"),
)
_DOC_REF = re.compile(
    r"(?<![\[(/`])`?\b((?:docs|studies)/[A-Za-z0-9_./-]+\.(?:md|toml|json|csv))`?"
)


def doc_link(doc: str, out: Path) -> str:
    """A relative link from the report in ``out`` to ``doc`` (a path from the repository root)."""
    import os

    return Path(os.path.relpath(REPO_ROOT / doc, Path(out).resolve())).as_posix()


_CODE_SPAN = re.compile(r"`[^`\n]*`")


def link_doc_references(text: str, out: Path) -> str:
    """Every ``docs/...md`` (or ``studies/...``) mention of the report becomes a working link to
    the file, relative to the report: a bare mention, or a code span holding only the path.
    Mentions inside longer code spans (commands) and of files that do not exist stay as they are.
    """

    def link(doc: str) -> str | None:
        return f"[{doc}]({doc_link(doc, out)})" if (REPO_ROOT / doc).is_file() else None

    def bare(m):
        doc = m.group(1).rstrip(".")
        tail = m.group(1)[len(doc) :]
        made = link(doc)
        return m.group(0) if made is None else made + tail

    pieces, last = [], 0
    for m in _CODE_SPAN.finditer(text):
        pieces.append(_DOC_REF.sub(bare, text[last : m.start()]))
        inner = m.group(0)[1:-1]
        made = link(inner) if _DOC_REF.fullmatch(inner) else None
        pieces.append(made or m.group(0))
        last = m.end()
    pieces.append(_DOC_REF.sub(bare, text[last:]))
    return "".join(pieces)


def settings_rows(settings) -> list[tuple[str, Any]]:
    """The study settings as (dotted name, value) rows, nested tables flattened."""
    rows: list[tuple[str, Any]] = []

    def walk(prefix, obj):
        for k, v in obj.items():
            if isinstance(v, dict):
                walk(f"{prefix}{k}.", v)
            elif isinstance(v, list):
                rows.append((f"{prefix}{k}", ", ".join(_fmt(x) for x in v) if v else "–"))
            else:
                rows.append((f"{prefix}{k}", v if v != "" else "–"))

    walk("study.", dataclasses.asdict(settings))
    return rows


FIGURE_TITLES = {
    "sigma_max_and_life": "Crack loading, stresses and life against the parameter",
    "life_fit": "Life against the parameter",
    "root_stress_history": "Crack-root stress histories",
    "cage_speed": "Cage speed",
    "radial_displacement": "Elastic radial displacement of the pockets",
    "orbit": "Cage-centre orbits",
    "spectrum": "Spectrum of the cage-centre motion",
    "revolution_maxima": "Per-revolution maxima of the root stress",
    "rainflow_matrix": "Rainflow matrices of the opening stress",
}


def _ms(t_s):
    return None if t_s is None else 1e3 * float(t_s)


def _sigma_meaning(settings) -> str:
    measure = f"{settings.sigma_measure.replace('_', ' ')} stress"
    if settings.statistic == "max":
        return f"max over the crack-root elements and over time of the {measure}"
    return (
        f"the {settings.statistic.replace('_', ' ')} of the {measure} (max over the crack-root "
        "elements) over every integrator step after the settle time (workbench.post.statistics)"
    )


def _swept(study) -> list[str]:
    keys: list[str] = []
    for c in study.cases:
        for k in c.params:
            if k not in keys:
                keys.append(k)
    return keys


def timing_summary(cases, wall_s: float) -> dict[str, Any]:
    """This run's wall time beside the computing time of its cases: a resumed case reports the
    wall time of the run that computed it, so a warm re-run does not pass for the whole cost."""
    resumed = [r for _, r, _ in cases if r.resumed]
    ran = [r for _, r, _ in cases if not r.resumed]
    return {
        "wall_s": round(wall_s, 3),
        "compute_s": round(sum(float(r.wall_s or 0.0) for _, r, _ in cases), 3),
        "computed_now_s": round(sum(float(r.wall_s or 0.0) for r in ran), 3),
        "resumed_cases": len(resumed),
        "resumed_compute_s": round(sum(float(r.wall_s or 0.0) for r in resumed), 3),
    }


def summary_json(
    results_dir: Path,
    cases,
    wall_s: float,
    rows: list[dict] | None = None,
    study=None,
    timing: dict[str, Any] | None = None,
) -> dict[str, Any]:
    """The object ``workbench study --json`` prints (and ``summary.json``).

    Per case: ``CaseResult.summary()`` plus ``headline`` (``case_headline``: the K-based
    loading, the nominal stress beside the paper's σmax, the root stress under its own name
    ``root_stress_name`` / ``root_stress_mpa``, the life and what it is built from).
    ``sigma_max_mpa`` is kept as an alias of ``root_stress_mpa`` (the root-stress statistic,
    not the paper's σmax). Top level: ``worst_case`` (index), ``quick`` and the timings
    (``timing_summary``: ``wall_s`` of this run, ``compute_s`` of the cases, resumed or not).
    """
    measure = study.settings.sigma_measure if study is not None else "von_mises"
    out_cases, heads = [], []
    for i, (c, r, d) in enumerate(cases):
        row = rows[i] if rows and i < len(rows) else {}
        pub = {"sigma_max_mpa": row.get("paper_sigma_max_mpa"), "cycles": row.get("paper_cycles")}
        entry = r.summary()
        h = case_headline(c, r, d, pub, measure) if r.ok else None
        if h is not None:
            h["realisations"] = row.get("realisation_spread")
        entry["headline"] = h
        if h is not None:
            entry["root_stress_name"] = h["root_stress_name"]
            entry["root_stress_mpa"] = h["root_stress_mpa"]
        out_cases.append(entry)
        heads.append(h)
    timing = timing or timing_summary(cases, wall_s)  # ``timing``: over every run, realisations too
    return {
        "results_dir": str(results_dir),
        "study": study.results_name if study is not None else Path(results_dir).name,
        "quick": bool(study.quick) if study is not None else None,
        "headline": HEADLINE_MEANING,
        "worst_case": worst_case(heads),
        "realisations": study.settings.realisations if study is not None else None,
        "chain": study.settings.chain if study is not None else None,
        "cases": out_cases,
        **timing,
    }
