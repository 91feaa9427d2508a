"""Discriminating experiment: tornado chart of the parameters the paper leaves open (issue 12).

Each parameter of ``[tornado]`` in ``studies/tornado.toml`` is varied one at a time from the
base case (the file's study tables): a number by -/+ ``factor`` (20 %) of the quantity
(value - relative_to) or of the value, a choice between its two ``values`` (the first is the
default). Every variant is a case of one study (``workbench.study.variants``: the stage
caches, ``--jobs``); the statistic is the configured ``study.statistic`` (σmax of the
tables). The parameters are ranked by their swing |high - low|; ``tornado.json`` and the
chart ``tornado.png`` (``workbench.post.plots.plot_tornado``) are written to the study's
results folder.

    python studies/tornado.py [--config studies/tornado.toml] [--quick] [--jobs N] [--json]
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
DEFAULT_CONFIG = Path(__file__).with_suffix(".toml")
BASELINE = "baseline"


def parameter_variants(base_cfg, spec: dict, factor: float) -> tuple[object, object, object]:
    """(default, low, high) of one tornado parameter at the base config."""
    from workbench.errors import ConfigError
    from workbench.study import get_param

    path = spec.get("path")
    if not path:
        raise ConfigError("tornado.parameters.path", spec, "each parameter needs a dotted path")
    default = get_param(base_cfg, path)
    if "values" in spec:
        vals = list(spec["values"])
        if len(vals) != 2 or vals[0] != default:
            raise ConfigError(
                f"tornado.parameters[{path}].values",
                vals,
                f"two choices, the first the default {default!r}",
            )
        return default, vals[0], vals[1]
    if not isinstance(default, (int, float)) or isinstance(default, bool):
        raise ConfigError(f"tornado.parameters[{path}]", default, "a number, or give 'values'")
    ref = float(get_param(base_cfg, spec["relative_to"])) if spec.get("relative_to") else 0.0
    q = float(default) - ref
    if q == 0:
        raise ConfigError(f"tornado.parameters[{path}]", default, "the varied quantity is zero")
    return default, ref + q * (1 - factor), ref + q * (1 + factor)


def tornado_cases(base_cfg, parameters: list[dict], factor: float) -> tuple[list[dict], dict]:
    """The cases (baseline first; a low that equals the default is the baseline) and
    ``{label: {"path", "default", "low", "high", "low_case", "high_case"}}``."""
    cases = [{"label": BASELINE, "set": {}}]
    meta = {}
    for spec in parameters:
        label = spec.get("label", spec.get("path"))
        default, low, high = parameter_variants(base_cfg, spec, factor)
        entry = {"path": spec["path"], "default": default, "low": low, "high": high}
        for side, v in (("low", low), ("high", high)):
            if v == default:
                entry[f"{side}_case"] = BASELINE
                continue
            name = f"{label} {side}"
            cases.append({"label": name, "set": {spec["path"]: v}})
            entry[f"{side}_case"] = name
        meta[label] = entry
    return cases, meta


def swing_resolved(low, high, ci_low, ci_high) -> bool | None:
    """Whether |high - low| exceeds sqrt(w_low^2 + w_high^2), w the 95 % CI half-widths of the
    two statistics (None without CIs, e.g. ``statistic = "max"``): a swing inside it is the
    statistic's scatter (the cage whirl is chaotic: studies/realisations.py), not the parameter."""
    if low is None or high is None or not ci_low or not ci_high:
        return None
    w = [0.5 * abs(float(c[1]) - float(c[0])) for c in (ci_low, ci_high)]
    return bool(abs(high - low) > math.hypot(*w))


def run_study_cases(study, results_root: Path, jobs: int) -> list[dict]:
    """Run ``study`` and return its per-case statistics (replaced by a stub in the tests)."""
    from workbench.study.runner import run_study
    from workbench.study.variants import case_statistics

    return case_statistics(run_study(study, results_root=results_root, jobs=jobs, progress=False))


def tornado(
    config: Path = DEFAULT_CONFIG,
    quick: bool = False,
    results_root: Path | None = None,
    jobs: int = 1,
) -> dict:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from workbench.config.core import read_toml_file
    from workbench.errors import ConfigError
    from workbench.post.plots import plot_tornado, tornado_order
    from workbench.storage import atomic_write_text
    from workbench.study.variants import variant_study

    data = read_toml_file(Path(config), "tornado")
    spec = data.pop("tornado", None)
    if not isinstance(spec, dict) or not spec.get("parameters"):
        raise ConfigError("tornado", spec, "a [tornado] table with [[tornado.parameters]]")
    factor = float(spec.get("factor", 0.2))
    if not 0 < factor < 1:
        raise ConfigError("tornado.factor", factor, "must lie in (0, 1)")
    name = data.get("study", {}).get("name", "tornado")
    base = variant_study(data, [{"label": BASELINE, "set": {}}], name, quick, str(config)).base
    cases, meta = tornado_cases(base, spec["parameters"], factor)
    study = variant_study(data, cases, name, quick, str(config))
    root = Path(results_root or ROOT / "results")
    rows = {r["label"]: r for r in run_study_cases(study, root, jobs)}
    failed = {k: r["reason"] for k, r in rows.items() if r["status"] != "ok"}
    base_row = rows[BASELINE]
    baseline = base_row["value_mpa"] if base_row["status"] == "ok" else math.nan
    sens, out_params = {}, {}
    for label, m in meta.items():
        lo, hi = (rows[m[f"{s}_case"]] for s in ("low", "high"))
        v_lo = lo["value_mpa"] if lo["status"] == "ok" else None
        v_hi = hi["value_mpa"] if hi["status"] == "ok" else None
        out_params[label] = {
            **m,
            "low_mpa": v_lo,
            "high_mpa": v_hi,
            "low_ci95_mpa": lo["ci95_mpa"],
            "high_ci95_mpa": hi["ci95_mpa"],
            "swing_mpa": None if v_lo is None or v_hi is None else abs(v_hi - v_lo),
            "swing_resolved": swing_resolved(v_lo, v_hi, lo["ci95_mpa"], hi["ci95_mpa"]),
        }
        if v_lo is not None and v_hi is not None:
            sens[label] = (v_lo, v_hi)
    ranking = [r[0] for r in tornado_order(sens, baseline)] if math.isfinite(baseline) else []
    folder = root / study.results_name
    out = {
        "config": str(config),
        "quick": quick,
        "statistic": study.settings.statistic,
        "factor": factor,
        "baseline_mpa": baseline,
        "baseline_ci95_mpa": base_row["ci95_mpa"],
        "parameters": out_params,
        "ranking": ranking,
        "failed": failed,
    }
    if sens and math.isfinite(baseline):
        fig, ax = plt.subplots(figsize=(7, 0.5 * len(sens) + 1.5))
        plot_tornado(sens, baseline, ax=ax, label=f"±{100 * factor:g} %")
        ax.set_title(f"{study.settings.statistic} at the crack root: one parameter at a time")
        fig.tight_layout()
        folder.mkdir(parents=True, exist_ok=True)
        fig.savefig(folder / "tornado.png", dpi=120)
        plt.close(fig)
        out["chart"] = "tornado.png"
    atomic_write_text(folder / "tornado.json", json.dumps(out, indent=2, default=str) + "\n")
    out["results_dir"] = str(folder)
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--config", type=Path, default=DEFAULT_CONFIG)
    p.add_argument("--quick", action="store_true")
    p.add_argument("--jobs", type=int, default=1)
    p.add_argument("--results", type=Path, default=None)
    p.add_argument("--json", action="store_true")
    a = p.parse_args(argv)
    out = tornado(a.config, a.quick, a.results, a.jobs)
    if a.json:
        print(json.dumps(out, default=str))
        return 0
    print(f"{out['statistic']}: baseline {out['baseline_mpa']:.2f} MPa")
    for label in out["ranking"]:
        q = out["parameters"][label]
        res = {True: "", False: "  (within the CI)", None: "  (no CI)"}[q["swing_resolved"]]
        print(
            f"  {label:<36} low {q['low_mpa']:8.2f}  high {q['high_mpa']:8.2f}"
            f"  swing {q['swing_mpa']:.2f}{res}"
        )
    for k, why in out["failed"].items():
        print(f"  failed: {k}: {why}")
    print(f"wrote {out['results_dir']}/tornado.json")
    return 0


if __name__ == "__main__":
    sys.exit(main())
