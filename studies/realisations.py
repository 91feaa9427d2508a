"""Discriminating experiment: N realisations per case (issue 12, item 5).

The paper's σmax is one draw of a chaotic cage whirl. Each case of a study file is run N times
with its initial roller orbit angles perturbed (``dynamics.initial_orbit_perturbation_urad``,
default 1 urad, ``dynamics.realisation_seed`` = 0..N-1; ``workbench.dynamics.start``); per case
the 5-95 % band of the configured statistic (``study.statistic``, the σmax of the tables) over
the realisations, and whether the paper's value lies inside it.

    python studies/realisations.py STUDY.toml [--quick] [-n 5] [--perturbation-urad 1]
                                   [--cases LABEL ...] [--jobs N] [--results DIR] [--json]

Runs one study of N x (cases) cases (``workbench.study.variants``; stage caches shared with
the paper studies: only the dynamics and the post stage are new) into
``DIR/<name>_realisations[_quick]/``, and writes ``realisations.json`` there.
Cost: N times the study's dynamics. A study file does the same with ``study.realisations = N``
(the range over the runs in its own table); this script adds the 5-95 % band and the paper's
value against it.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
AMPLITUDE_PATH = "dynamics.initial_orbit_perturbation_urad"
SEED_PATH = "dynamics.realisation_seed"


def realisation_cases(study, n: int, amplitude_urad: float) -> list[dict]:
    """Every case of ``study`` once per seed 0..n-1, with the perturbation set."""
    return [
        {
            "label": f"{c.label} | seed {k}",
            "set": {**c.params, AMPLITUDE_PATH: amplitude_urad, SEED_PATH: k},
        }
        for c in study.cases
        if c.realisation_of is None  # the file's own runs (study.realisations) are not cases
        for k in range(n)
    ]


def band(values, paper: float | None, lo: float = 5.0, hi: float = 95.0) -> dict:
    """The lo-hi % band (linear-interpolated percentiles) of ``values`` and whether ``paper``
    lies inside it (None without a paper value)."""
    v = np.asarray([x for x in values if x is not None and np.isfinite(x)], dtype=float)
    if v.size == 0:
        return {"n": 0, "band_mpa": None, "median_mpa": None, "paper_inside": None}
    b = [float(np.percentile(v, lo)), float(np.percentile(v, hi))]
    inside = None if paper is None else bool(b[0] <= paper <= b[1])
    return {
        "n": int(v.size),
        "values_mpa": v.tolist(),
        "median_mpa": float(np.median(v)),
        "band_mpa": b,
        "band_percent": [lo, hi],
        "paper_mpa": paper,
        "paper_inside": inside,
    }


def run_study_cases(study, results_root: Path, jobs: int) -> list[dict]:
    """Run ``study`` and return its per-case statistics (replaced by a stub in the tests)."""
    from workbench.study.runner import run_study
    from workbench.study.variants import case_statistics

    return case_statistics(run_study(study, results_root=results_root, jobs=jobs, progress=False))


def realisations(
    study_path: Path,
    n: int = 5,
    amplitude_urad: float = 1.0,
    quick: bool = False,
    results_root: Path | None = None,
    jobs: int = 1,
    only: list[str] | None = None,
) -> dict:
    from workbench.config.core import read_toml_file
    from workbench.errors import ConfigError
    from workbench.storage import atomic_write_text
    from workbench.study import load_study
    from workbench.study.variants import variant_study

    if not (isinstance(n, int) and n >= 2):
        raise ConfigError("n", n, "at least 2 realisations for a band")
    base = load_study(study_path, quick=quick)
    if only:
        labels = [c.label for c in base.cases]
        unknown = [x for x in only if x not in labels]
        if unknown:
            raise ConfigError("--cases", unknown, f"labels of the study's cases: {labels}")
        base.cases = [c for c in base.cases if c.label in only]
    data = read_toml_file(Path(study_path), "study")
    name = f"{base.settings.name}_realisations"
    study = variant_study(
        data, realisation_cases(base, n, amplitude_urad), name, quick, str(study_path)
    )
    root = Path(results_root or ROOT / "results")
    rows = run_study_cases(study, root, jobs)
    per_case = {}
    for c in base.cases:
        mine = [r for r in rows if r["label"].rsplit(" | seed ", 1)[0] == c.label]
        failed = [r["label"] for r in mine if r["status"] != "ok"]
        paper = next((r["paper_mpa"] for r in mine if r["paper_mpa"] is not None), None)
        per_case[c.label] = {
            **band([r["value_mpa"] for r in mine if r["status"] == "ok"], paper),
            "failed": failed,
            "ci95_mpa": [r["ci95_mpa"] for r in mine],
        }
    out = {
        "study": str(study_path),
        "quick": quick,
        "statistic": study.settings.statistic,
        "n_realisations": n,
        "perturbation_urad": amplitude_urad,
        "cases": per_case,
    }
    folder = root / study.results_name
    atomic_write_text(folder / "realisations.json", json.dumps(out, indent=2) + "\n")
    out["results_dir"] = str(folder)
    return out


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("study", type=Path, help="a study file, e.g. studies/crack_depth.toml")
    p.add_argument("--quick", action="store_true")
    p.add_argument("-n", type=int, default=5, help="realisations per case (seeds 0..n-1)")
    p.add_argument("--perturbation-urad", type=float, default=1.0)
    p.add_argument("--jobs", type=int, default=1)
    p.add_argument("--results", type=Path, default=None)
    p.add_argument("--cases", nargs="+", default=None, help="only these case labels")
    p.add_argument("--json", action="store_true")
    a = p.parse_args(argv)
    out = realisations(a.study, a.n, a.perturbation_urad, a.quick, a.results, a.jobs, a.cases)
    if a.json:
        print(json.dumps(out))
        return 0
    print(f"{out['statistic']} over {a.n} realisations ({a.perturbation_urad:g} urad)")
    print(f"{'case':<24}{'median':>9}{'5 %':>9}{'95 %':>9}{'paper':>9}  inside")
    for label, c in out["cases"].items():
        if c["band_mpa"] is None:
            print(f"{label:<24} no completed realisation ({c['failed']})")
            continue
        pp = "" if c["paper_mpa"] is None else f"{c['paper_mpa']:.2f}"
        print(
            f"{label:<24}{c['median_mpa']:>9.2f}{c['band_mpa'][0]:>9.2f}{c['band_mpa'][1]:>9.2f}"
            f"{pp:>9}  {c['paper_inside']}"
        )
    print(f"wrote {out['results_dir']}/realisations.json")
    return 0


if __name__ == "__main__":
    sys.exit(main())
