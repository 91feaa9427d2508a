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
import json
import math
import re
from pathlib import Path
from typing import Any

from workbench.config.core import atomic_write_text
from workbench.study.study import get_param

REPO_ROOT = Path(__file__).resolve().parents[2]

TABLE_COLUMNS = [
    ("case", "case"),
    ("status", "status"),
    ("statistic", "statistic"),
    ("sigma_max_mpa", "σ (MPa)"),
    ("sigma_ci95", "95 % CI (MPa)"),
    ("paper_sigma_max_mpa", "paper σmax (MPa)"),
    ("paper_in_ci95", "paper inside CI"),
    ("sigma_rel_diff_pct", "Δσmax (%)"),
    ("root_nodal_average_mpa", "nodal-averaged root σ at t_max (MPa)"),
    ("K_I", "K_I (MPa√m)"),
    ("K_II", "K_II (MPa√m)"),
    ("K_III", "K_III (MPa√m)"),
    ("delta_K_eq", "ΔK_eq (MPa√m)"),
    ("a_critical_mm", "a_c (mm)"),
    ("governed_by", "a_c governed by"),
    ("cycles", "life (cycles)"),
    ("cycles_paper_form", "Paris life, paper form (cycles)"),
    ("paper_cycles", "paper life (cycles)"),
    ("cycles_rel_diff_pct", "Δlife (%)"),
    ("propagates", "propagates"),
    ("paper_propagates", "paper propagates"),
    ("reason", "reason"),
]


# ------------------------------------------------------------------ paper values
def paper_results_path(study_source: str = "") -> Path | None:
    cands = []
    if study_source:
        cands.append(Path(study_source).resolve().parent / "data" / "paper_results.json")
    cands.append(REPO_ROOT / "studies" / "data" / "paper_results.json")
    for p in cands:
        if p.is_file():
            return p
    return None


def load_paper(study_source: str = "") -> dict:
    p = paper_results_path(study_source)
    if p is None:
        return {}
    return json.loads(p.read_text(encoding="utf-8"))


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


def table_rows(cases, paper: dict, paper_key: str) -> list[dict]:
    """One row per case (failed ones too, with their reason), the paper's values beside ours."""
    rows_pub = paper.get("studies", {}).get(paper_key, {}).get("rows", []) if paper_key else []
    rows = []
    for c, r, _ in cases:
        row = {k: getattr(r, k, None) for k, _ in TABLE_COLUMNS}
        row["case"] = c.label
        row["params"] = c.params
        pub = match_paper_row(c, rows_pub)
        row["paper_sigma_max_mpa"] = pub.get("sigma_max_mpa") if pub else None
        row["paper_cycles"] = pub.get("cycles") if pub else None
        row["paper_propagates"] = pub.get("propagates") if pub else None
        row["sigma_rel_diff_pct"] = _rel_pct(r.sigma_max_mpa, row["paper_sigma_max_mpa"])
        ci = getattr(r, "sigma_ci95_mpa", None)
        row["sigma_ci95"] = f"{ci[0]:.4g}–{ci[1]:.4g}" if ci else None
        pv = row["paper_sigma_max_mpa"]
        row["paper_in_ci95"] = bool(ci[0] <= pv <= ci[1]) if (ci and pv is not None) else None
        # the paper tabulates the Paris life to the toughness size without threshold: compare like with like
        row["cycles_rel_diff_pct"] = _rel_pct(r.cycles_paper_form, row["paper_cycles"])
        rows.append(row)
    return rows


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


def write_tables(rows: list[dict], out: Path) -> dict[str, str]:
    buf = io.StringIO()
    w = csv.writer(buf)
    w.writerow([k for k, _ in TABLE_COLUMNS])
    for row in rows:
        w.writerow(["" if row.get(k) is None else row.get(k) for k, _ in TABLE_COLUMNS])
    atomic_write_text(out / "table.csv", buf.getvalue())
    atomic_write_text(out / "table.md", markdown_table(rows) + "\n")
    return {"table_csv": "table.csv", "table_md": "table.md"}


def markdown_table(rows: list[dict], columns=TABLE_COLUMNS) -> str:
    lines = ["| " + " | ".join(h for _, h in columns) + " |", "|" + "---|" * len(columns)]
    for row in rows:
        lines.append("| " + " | ".join(_fmt(row.get(k)) for k, _ in columns) + " |")
    return "\n".join(lines)


# ------------------------------------------------------------------ parameters and sources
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
            pending.append(s.lstrip("#").strip())
            continue
        m = re.match(r"([A-Za-z_][A-Za-z0-9_]*)\s*:", s)
        if m and pending:
            out[m.group(1)] = " ".join(pending)
        if s:
            pending = []
    return out


# where the preset's uncommented fields come from (workbench/config/model.py module docstring)
_PRESET_SOURCES = {
    "BearingGeometry": "Yang et al. 2025, Table 1 (consistent reading: docs/geometry.md)",
    "CageGeometry": "Yang et al. 2025, Table 1 (consistent reading: docs/geometry.md)",
    "OperatingPoint": "Yang et al. 2025, section 3 (3000 N, 6000 r/min)",
    "CrackSpec": "Yang et al. 2025, Tables 3, 5, 7",
    "MeshOptions": "Yang et al. 2025, section 3.1 (0.5 mm baseline)",
}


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
                source = ("set by the study file; " + source) if source else "set by the study file"
            elif not source:
                source = _PRESET_SOURCES.get(type(cfg).__name__, "")
            rows.append((name, _fmt(v) if not isinstance(v, str) else v, source))
    return rows


# ------------------------------------------------------------------ explanations
def explain_difference(
    row: dict, result: dict, settings, quick: bool, paris_m: float | None
) -> str:
    """Known reasons for a difference above 10 % from the paper, as far as they are known."""
    reasons = []
    ds, dl = row.get("sigma_rel_diff_pct"), row.get("cycles_rel_diff_pct")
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
            "σmax: the paper's inputs that drive the pocket forces (pocket and guide clearances, friction, "
            "oil drag, simulated time) are not published and were assumed; the paper does not say which "
            f"stress its σmax is (we use {settings.sigma_measure} over the root elements) nor how its "
            "0.1 mm slot root was meshed in Hypermesh"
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

    body = markdown.markdown(md, extensions=["tables"], output_format="html")
    return (
        f"<!DOCTYPE html>\n<html><head><meta charset='utf-8'><title>{html.escape(title)}</title>"
        "<style>body{font-family:sans-serif;max-width:1100px;margin:auto}td,th{font-size:12px}"
        "table{border-collapse:collapse}td,th{border:1px solid #999;padding:3px}"
        "img{max-width:100%}</style>"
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
    md.append(
        f"Generated {_dt.datetime.now(_dt.timezone.utc).strftime('%Y-%m-%d %H:%M UTC')} by "
        f"`workbench study {study.source}{' --quick' if study.quick else ''}` in {wall_s:.1f} s; "
        f"chain `{s.chain}`; σmax = " + _sigma_meaning(s) + "."
    )
    cis = [(c, r) for c, r, _ in cases if r.sigma_ci95_mpa]
    if cis:
        md.append("")
        md.append(
            "σmax with its bootstrap 95 % confidence interval (MPa): "
            + "; ".join(
                f"{c.label} {_fmt(r.sigma_max_mpa)} [{_fmt(r.sigma_ci95_mpa[0])}, "
                f"{_fmt(r.sigma_ci95_mpa[1])}]"
                for c, r in cis
            )
            + "."
        )
    n_ok = sum(1 for _, r, _ in cases if r.ok)
    md.append("")
    md.append(f"{n_ok} of {len(cases)} cases completed.")
    md.append("")
    md.append("## Results")
    md.append("")
    md.append(markdown_table(rows))
    md.append("")
    if paper_study:
        md.append(f"## Comparison with Yang et al. 2025, {paper_study.get('table', '')}")
        md.append("")
        md.append(
            "Relative difference = (ours − paper) / paper. The life compared with the paper's is our "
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
                for v in (row.get("sigma_rel_diff_pct"), row.get("cycles_rel_diff_pct"))
                if v is not None and abs(v) > 10
            ]
            if big or not r.ok:
                any_big = True
                md.append(
                    f"- **{row['case']}**: Δσmax {_fmt(row.get('sigma_rel_diff_pct'))} %, Δlife "
                    f"{_fmt(row.get('cycles_rel_diff_pct'))} %. "
                    + explain_difference(row, r, s, study.quick, m)
                )
        if not any_big:
            md.append("- every compared value is within 10 % of the paper.")
        md.append("")
    if life_fit:
        md.append("## Life fit")
        md.append("")
        md.append(
            f"{life_fit['form']} ({life_fit['source']}): A = {life_fit['A']:.4e}, B = {life_fit['B']:.4e}, "
            f"C = {life_fit['C']:.4e}, D = {life_fit['D']:.4e}, R² = {life_fit['r2']:.5f}."
        )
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
            "t of σmax (s) |"
        )
        md.append("|---|---|---|---|---|---|---|")
        for c, r in dyn_rows:
            d = r.dynamics
            md.append(
                f"| {c.label} | {_fmt(d.get('simulated_s'))} | {_fmt(d.get('cage_speed_rpm'))} | "
                f"{_fmt(d.get('epicyclic_cage_speed_rpm'))} | {_fmt(d.get('cage_slip'))} | "
                f"{_fmt(d.get('orbit_regime'))} | {_fmt(r.t_max_s)} |"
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
            "| case | meaning | K_I | K_II | K_III | K_I mean | Y_FE = K_I/(σmax√(πa)) | notch-root max principal "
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
            md.append(f"### {name.replace('_', ' ')}")
            md.append("")
            md.append(f"![{name}]({fname})")
            md.append("")
    md.append("## Nephograms")
    md.append("")
    md.append(
        "von Mises stress per element at the instant of maximum root stress "
        "(field: see each case's `field_source` in `cases/*/result.json`)."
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
            f"field: {r.field_source}; σmax {_fmt(r.sigma_max_mpa)} MPa at t = {_fmt(r.t_max_s)} s"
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
    md.append(f"Study settings: `{json.dumps(dataclasses.asdict(s), default=str)}`")
    md.append("")
    text = "\n".join(md)
    atomic_write_text(out / "report.md", text)
    atomic_write_text(out / "report.html", markdown_to_html(text, s.title or s.name))
    return {"report_md": "report.md", "report_html": "report.html"}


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


def summary_json(results_dir: Path, cases, wall_s: float) -> dict[str, Any]:
    return {
        "results_dir": str(results_dir),
        "cases": [r.summary() for _, r, _ in cases],
        "wall_s": round(wall_s, 3),
    }
