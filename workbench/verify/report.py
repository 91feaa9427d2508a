"""Run verification cases and report them: a text table, JSON records, the Markdown manual page.

The JSON record of one check has the stable keys ``case, stage, quantity,
reference, source, computed, error, tol, passed, seconds`` (plus ``mode`` and
``message``); non-finite numbers become null so the output is valid JSON.
"""

from __future__ import annotations

import datetime as _dt
import math
import subprocess
import sys
import time
from collections.abc import Iterable
from pathlib import Path
from typing import TextIO

from workbench.verify.core import Case, CaseResult

JSON_KEYS = (
    "case",
    "stage",
    "quantity",
    "reference",
    "source",
    "computed",
    "error",
    "tol",
    "passed",
    "seconds",
)


def _run_named_case(name: str) -> list[CaseResult]:
    """One case by name in a worker process (its module registers it on import)."""
    from workbench.verify.core import REGISTRY, load_cases

    load_cases()
    return REGISTRY[name].run()


def run_cases(
    cases: Iterable[Case],
    progress: TextIO | None = sys.stderr,
    jobs: int = 1,
    scheduler: str | None = None,
) -> list[CaseResult]:
    """Run each case once, writing one progress line per case to ``progress``.

    ``jobs`` > 1 or a dask ``scheduler``: the cases run in worker processes
    (``study.parallel.map_unordered``, as the studies do); the records keep the cases' order.
    """
    cases = list(cases)
    if jobs != 1 or scheduler:
        from workbench.study.parallel import map_unordered

        done: list[list[CaseResult] | None] = [None] * len(cases)
        items = [(c.name,) for c in cases]
        for k, (i, res) in enumerate(
            map_unordered(_run_named_case, items, jobs=jobs, scheduler=scheduler), 1
        ):
            done[i] = res
            if progress is not None:
                bad = sum(not r.passed for r in res)
                state = "ok" if not bad else f"FAIL ({bad} of {len(res)})"
                print(f"[{k}/{len(cases)}] {cases[i].name} {state}", file=progress, flush=True)
        return [r for res in done for r in res]
    results: list[CaseResult] = []
    for i, c in enumerate(cases, 1):
        if progress is not None:
            print(f"[{i}/{len(cases)}] {c.name} ...", end="", file=progress, flush=True)
        t0 = time.perf_counter()
        res = c.run()
        dt = time.perf_counter() - t0
        results.extend(res)
        if progress is not None:
            ok = all(r.passed for r in res)
            bad = sum(not r.passed for r in res)
            print(
                f" {'ok' if ok else f'FAIL ({bad} of {len(res)})'} ({dt:.2f} s)",
                file=progress,
                flush=True,
            )
    return results


def _num(x):
    if x is None:
        return None
    x = float(x)
    return x if math.isfinite(x) else None


def as_records(results: Iterable[CaseResult]) -> list[dict]:
    """JSON-ready records with the stable keys (non-finite numbers -> None)."""
    out = []
    for r in results:
        out.append(
            {
                "case": r.case,
                "stage": r.stage,
                "quantity": r.quantity,
                "reference": _num(r.reference),
                "source": r.source,
                "computed": _num(r.computed),
                "error": _num(r.error),
                "tol": _num(r.tol),
                "passed": bool(r.passed),
                "seconds": round(float(r.seconds), 4),
                "mode": r.mode,
                "message": r.message,
            }
        )
    return out


def _g(x, digits: int = 6) -> str:
    if x is None or (isinstance(x, float) and not math.isfinite(x)):
        return "-"
    return f"{x:.{digits}g}"


def _err(r: CaseResult) -> str:
    if not math.isfinite(r.error):
        return "-"
    label = {"rel": "rel", "abs": "abs", "le": "over", "ge": "under"}.get(r.mode, r.mode)
    return f"{r.error:.2e} {label}"


def _tol(r: CaseResult) -> str:
    sign = {"rel": "<=", "abs": "<=", "le": "<=", "ge": "<="}.get(r.mode, "")
    if r.mode == "le":
        return "computed <= reference"
    if r.mode == "ge":
        return "computed >= reference"
    return f"{sign} {r.tol:g}"


def format_table(results: list[CaseResult]) -> str:
    """Plain-text table: case, quantity, reference (source), computed, error, tolerance, result, seconds."""
    head = (
        "case",
        "quantity",
        "reference",
        "computed",
        "error",
        "tolerance",
        "result",
        "s",
        "source",
    )
    rows = []
    for r in results:
        rows.append(
            (
                r.case,
                r.quantity,
                _g(r.reference),
                _g(r.computed),
                _err(r),
                _tol(r),
                "pass" if r.passed else "FAIL",
                f"{r.seconds:.2f}",
                r.source + (f" [{r.message}]" if r.message else ""),
            )
        )
    widths = [
        max(len(h), *(len(row[i]) for row in rows)) if rows else len(h) for i, h in enumerate(head)
    ]
    widths[-1] = 0  # the source is last and not padded
    lines = ["  ".join(h.ljust(w) for h, w in zip(head, widths, strict=True)).rstrip()]
    lines.append("  ".join("-" * max(w, len(h)) for h, w in zip(head, widths, strict=True)))
    for row in rows:
        lines.append("  ".join(c.ljust(w) for c, w in zip(row, widths, strict=True)).rstrip())
    n_cases = len({r.case for r in results})
    n_bad = len({r.case for r in results if not r.passed})
    lines.append(
        f"{n_cases} cases, {len(results)} checks: {n_cases - n_bad} cases passed, {n_bad} failed"
    )
    return "\n".join(lines)


def git_commit(repo: str | Path | None = None) -> str:
    """``git rev-parse HEAD`` of the repository holding this package ("unknown" outside git)."""
    root = Path(repo) if repo else Path(__file__).resolve().parents[2]
    try:
        out = subprocess.run(
            ["git", "rev-parse", "HEAD"], cwd=root, capture_output=True, text=True, timeout=10
        )
        sha = out.stdout.strip()
        dirty = subprocess.run(
            ["git", "status", "--porcelain", "--untracked-files=no"],
            cwd=root,
            capture_output=True,
            text=True,
            timeout=10,
        ).stdout.strip()
        return sha + (" (with uncommitted changes)" if dirty else "") if sha else "unknown"
    except (OSError, subprocess.SubprocessError):
        return "unknown"


def _md(text: str) -> str:
    return str(text).replace("|", "\\|").replace("\n", " ")


def markdown_report(
    results: list[CaseResult],
    *,
    command: str,
    wall_seconds: float,
    commit: str | None = None,
    when: _dt.datetime | None = None,
    cases: list[Case] | None = None,
) -> str:
    """docs/verification.md: date, commit, command, a summary per stage and the full table."""
    when = when or _dt.datetime.now(_dt.timezone.utc)
    commit = commit or git_commit()
    stages: dict[str, dict] = {}
    for r in results:
        s = stages.setdefault(
            r.stage, {"cases": set(), "failed": set(), "checks": 0, "seconds": 0.0}
        )
        s["cases"].add(r.case)
        s["checks"] += 1
        s["seconds"] += r.seconds
        if not r.passed:
            s["failed"].add(r.case)
    n_cases = len({r.case for r in results})
    n_bad = len({r.case for r in results if not r.passed})
    lines = [
        "# Verification manual",
        "",
        "Regenerated by `workbench verify --write-docs docs/verification.md`; do not edit by hand.",
        "Every case is a function in `workbench/verify/cases_<stage>.py` that the test suite also calls",
        "(`workbench.verify.core.assert_case`), so this table and the tests cannot drift apart.",
        "",
        f"- date: {when.strftime('%Y-%m-%d %H:%M UTC')}",
        f"- commit: `{commit}`",
        f"- command: `{command}`",
        f"- wall time: {wall_seconds:.1f} s on {_cpu_count()} cores",
        f"- result: {n_cases} cases, {len(results)} checks; {n_cases - n_bad} cases passed, {n_bad} failed",
        "",
        "Error: `rel` = |computed - reference| / |reference|, `abs` = |computed - reference|,",
        "`over`/`under` = amount by which a bound is exceeded.",
        "",
        "## Summary by stage",
        "",
        "| stage | cases | checks | failed cases | seconds |",
        "|---|---:|---:|---:|---:|",
    ]
    for name in sorted(stages):
        s = stages[name]
        lines.append(
            f"| {name} | {len(s['cases'])} | {s['checks']} | {len(s['failed'])} | {s['seconds']:.1f} |"
        )
    if cases:
        lines += [
            "",
            "## Cases",
            "",
            "| case | stage | run | what it verifies |",
            "|---|---|---|---|",
        ]
        for c in cases:
            desc = (c.description or "").split("\n\n")[0].replace("\n", " ").strip()
            lines.append(
                f"| {_md(c.name)} | {c.stage} | {'quick' if c.quick else 'full'} | {_md(desc)} |"
            )
    lines += [
        "",
        "## All checks",
        "",
        "| case | quantity | reference | source | computed | error | tolerance | result | s |",
        "|---|---|---:|---|---:|---:|---|---|---:|",
    ]
    for r in results:
        src = r.source + (f" — {r.message}" if r.message else "")
        lines.append(
            f"| {_md(r.case)} | {_md(r.quantity)} | {_g(r.reference)} | {_md(src)} | {_g(r.computed)} |"
            f" {_err(r)} | {_md(_tol(r))} | {'pass' if r.passed else '**FAIL**'} | {r.seconds:.2f} |"
        )
    lines.append("")
    return "\n".join(lines)


def _cpu_count() -> int:
    import os

    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # pragma: no cover
        return os.cpu_count() or 1


# --------------------------------------------------------------------------- parameter table

PARAMS_BEGIN = (
    "<!-- parameters:begin (generated by `workbench verify --write-parameters docs/theory.md`) -->"
)
PARAMS_END = "<!-- parameters:end -->"
_PAPER_CLASSES = {"BearingGeometry", "CageGeometry", "Material", "OperatingPoint"}
# Fields of other classes whose default is the paper's value.
_PAPER_FIELDS = {
    ("CrackSpec", "depth_mm"): "Yang et al. 2025, Tables 3, 5, 7 (baseline 1.88 mm)",
    ("CrackSpec", "angle_deg"): "Yang et al. 2025, Tables 3, 5 (baseline 0 deg)",
    ("CrackSpec", "width_mm"): "Yang et al. 2025, Tables 3, 5, 7 (0.1 mm)",
    ("CrackSpec", "location"): "Yang et al. 2025, Table 7 (baseline side beam)",
    ("MeshOptions", "size_mm"): "Yang et al. 2025, section 3 (baseline 0.5 mm mesh)",
    ("FractureOptions", "geometry_factor_value"): "Yang et al. 2025, section 2.3.4 (f = 1.1215)",
}


def _field_comments(cls) -> dict[str, str]:
    """Comment block right above each field of a dataclass (and an inline comment), from its source."""
    import inspect
    import re

    try:
        src = inspect.getsource(cls).splitlines()
    except (OSError, TypeError):
        return {}
    out: dict[str, str] = {}
    block: list[str] = []
    prev: str | None = None  # field just above, with no blank line or comment in between
    pat = re.compile(r"^\s{4}(\w+)\s*:\s*[^=]+?(=.*)?$")
    for line in src[1:]:
        s = line.strip()
        if s.startswith("#"):
            text = s.lstrip("#").strip()
            prev = None
            if set(text) <= set("-= "):  # ruler lines
                continue
            block.append(text.strip("- ").strip() if text.startswith("----") else text)
            continue
        m = pat.match(line)
        if m and not s.startswith(("def ", "@", "return")):
            inline = line.split("#", 1)[1].strip() if "#" in line else ""
            text = " ".join(block + ([inline] if inline else [])).strip()
            if not text and prev and out.get(prev):
                words = [w for w in m.group(1).lower().split("_") if len(w) >= 3]
                if any(w in out[prev].lower() for w in words):  # the comment covers this field too
                    text = f"(with `{prev}`) " + out[prev]
            out[m.group(1)] = text
            block = []
            prev = m.group(1) if not text.startswith("(with") else prev
        else:
            block = [] if s else block
            prev = None if not s else prev
            if not s:
                prev = None
    return out


def _docstring_fields(cls) -> dict[str, str]:
    """``name: text`` entries of a class docstring (continuation lines joined)."""
    import re

    doc = (cls.__doc__ or "").splitlines()
    out: dict[str, str] = {}
    key = None
    for line in doc:
        m = re.match(r"^\s*(\w+):\s+(.*)$", line)
        if m:
            key = m.group(1)
            out[key] = m.group(2).strip()
        elif key and line.strip() and line.startswith(" " * 8):
            out[key] += " " + line.strip()
        else:
            key = None
    return out


def _fmt_value(v) -> str:
    if isinstance(v, float):
        return f"{v:.6g}"
    if v is None:
        return "None"
    return str(v)


def parameter_rows(cfg=None) -> list[dict]:
    """Every leaf field of the configuration with its value, class, origin and source text."""
    import dataclasses

    from workbench.config import n1013

    cfg = cfg or n1013()
    rows: list[dict] = []

    def walk(obj, prefix: str):
        cls = type(obj)
        comments = _field_comments(cls)
        docs = _docstring_fields(cls)
        for f in dataclasses.fields(obj):
            v = getattr(obj, f.name)
            name = f"{prefix}.{f.name}" if prefix else f.name
            if dataclasses.is_dataclass(v):
                walk(v, name)
                continue
            if isinstance(v, list) and v and dataclasses.is_dataclass(v[0]):
                walk(v[0], f"{name}[0]")
                continue
            text = comments.get(f.name) or docs.get(f.name, "")
            if (cls.__name__, f.name) in _PAPER_FIELDS:
                origin, text = (
                    "paper",
                    _PAPER_FIELDS[(cls.__name__, f.name)] + (f"; {text}" if text else ""),
                )
            elif "ASSUMED" in text:
                origin = "assumed"
            elif isinstance(v, (bool, str)) or v is None:
                origin = "choice"
            elif cls.__name__ in _PAPER_CLASSES and not text:
                origin = "paper"
            else:
                origin = "default"
            if cls.__name__ == "Material" and f.name in (
                "density_kg_m3",
                "youngs_modulus_mpa",
                "poisson_ratio",
            ):
                origin, text = "paper", text or getattr(obj, "source", "")
            rows.append(
                {
                    "name": name,
                    "value": _fmt_value(v),
                    "class": cls.__name__,
                    "origin": origin,
                    "source": text,
                }
            )

    walk(cfg, "")
    return rows


def parameter_table_markdown(cfg=None) -> str:
    """The theory manual's parameter table: config fields, then the fracture material library."""
    from workbench.fracture.materials import material_library

    rows = parameter_rows(cfg)
    lines = [
        PARAMS_BEGIN,
        "",
        "Generated from the N1013 preset (`workbench.config.n1013()`) and the comments beside each",
        "field in `workbench/config/*.py`; *origin*: `paper` = Yang et al. 2025 Tables 1-2 or text",
        "(under the reading of Table 1 in NOTES/docs/geometry.md), `assumed` = a default the paper",
        "leaves open (source given), `choice` = a method switch, `default` = a numerical setting.",
        "Fields without a comment in a paper class are the paper's values or follow from them.",
        "",
        f"Counts: {len(rows)} fields; {sum(r['origin'] == 'paper' for r in rows)} paper,"
        f" {sum(r['origin'] == 'assumed' for r in rows)} assumed,"
        f" {sum(r['origin'] == 'choice' for r in rows)} choices,"
        f" {sum(r['origin'] == 'default' for r in rows)} numerical defaults.",
        "",
        "| parameter | value | origin | source / reason |",
        "|---|---|---|---|",
    ]
    for r in rows:
        lines.append(f"| `{r['name']}` | {_md(r['value'])} | {r['origin']} | {_md(r['source'])} |")
    lines += [
        "",
        "### Fracture materials (`workbench.fracture.materials`)",
        "",
        "| material | C (m/cycle, MPa√m) | m | K_C (MPa√m) | ΔK_th (MPa√m) | σ_y (MPa) | assumed | sources |",
        "|---|---:|---:|---:|---:|---:|---|---|",
    ]
    for name, mat in material_library().items():
        s = mat.summary()
        src = "; ".join(f"{k}: {v}" for k, v in s["sources"].items())
        ys = "-" if s["yield_strength_mpa"] is None else f"{s['yield_strength_mpa']:g}"
        lines.append(
            f"| `{name}` | {s['C_m_per_cycle_MPa_sqrt_m']:.4g} | {s['m']:g} | {s['K_C_MPa_sqrt_m']:g} |"
            f" {s['delta_K_th_MPa_sqrt_m']:g} | {ys} | {', '.join(s['assumed']) or '-'} | {_md(src)} |"
        )
    lines += ["", PARAMS_END]
    return "\n".join(lines)


def update_parameter_block(path: str | Path) -> None:
    """Replace the generated block of ``path`` (or append it) with a fresh parameter table."""
    from workbench.storage import atomic_write_text

    p = Path(path)
    text = p.read_text() if p.exists() else ""
    block = parameter_table_markdown()
    if PARAMS_BEGIN.split(" (")[0] in text and PARAMS_END in text:
        head = text[: text.index(PARAMS_BEGIN.split(" (")[0])]
        tail = text[text.index(PARAMS_END) + len(PARAMS_END) :]
        text = head + block + tail
    else:
        text = text.rstrip() + "\n\n" + block + "\n"
    atomic_write_text(p, text)
