"""Benchmark of the studies: all the paper's cases from a cold cache, a re-run after one change, --jobs 2.

    python studies/benchmarks/bench_studies.py [--quick] [--chain static|dynamic] [--no-jobs2]

The paper's cases are the depth, angle, location and mesh-independence
studies: 13 cases, 10 distinct (the 1.88 mm / 0 deg / side-beam / 0.5 mm case
is in all four; the stage caches share it). Three measurements, each with its
baseline measured in the same run:

1. cold: every study one after the other, ``jobs = 1``, from an empty cache
   (the baseline);
2. one change: the angle study's 75 deg case moved to 60 deg, then all four
   studies again: only that case is recomputed; ratio against (1);
3. ``--jobs 2`` from an empty cache; speed-up = (1) / (3).

Goals (issue 6, at the paper's mesh on 2 cores): cold <= 20 min, one changed
case <= 3 min. Results go to a temporary folder; the caches too.
"""

from __future__ import annotations

import argparse
import dataclasses
import os
import sys
import tempfile
import time
from pathlib import Path

REPO = Path(__file__).resolve().parents[2]
STUDIES = ("crack_depth", "crack_angle", "crack_location", "mesh_independence")


def load_all(quick: bool, chain: str | None, changed: bool = False):
    from workbench.study.study import load_study, set_param

    out = []
    for name in STUDIES:
        s = load_study(REPO / "studies" / f"{name}.toml", quick=quick)
        if chain:
            # the static chain has one load cycle: its maximum is the statistic
            stat = "max" if chain == "static" else s.settings.statistic
            s.settings = dataclasses.replace(s.settings, chain=chain, statistic=stat)
        if changed and name == "crack_angle":
            last = s.cases[-1]
            last.config = set_param(last.config, "cracks[0].angle_deg", 60.0)
            last.params = {"cracks[0].angle_deg": 60.0}
            last.label = "60 deg"
        out.append(s)
    return out


def run_all(studies, results: Path, jobs: int) -> tuple[float, int, int]:
    from workbench.study.runner import run_study

    t0 = time.perf_counter()
    n_ok = n = 0
    for s in studies:
        summary = run_study(s, results_root=results, jobs=jobs, progress=False)
        n += len(summary["cases"])
        n_ok += sum(c["status"] == "ok" for c in summary["cases"])
    return time.perf_counter() - t0, n_ok, n


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="the studies' --quick settings")
    ap.add_argument(
        "--chain", choices=("static", "dynamic"), default=None, help="override the studies' chain"
    )
    ap.add_argument("--no-jobs2", action="store_true", help="skip the --jobs 2 measurement")
    ap.add_argument(
        "--results",
        default=None,
        help="keep the cold run's results here (default: a temporary folder)",
    )
    args = ap.parse_args(argv)
    os.environ.setdefault("MPLBACKEND", "Agg")
    tmp = Path(tempfile.mkdtemp(prefix="bench_studies_"))
    print(
        f"bench_studies: quick={args.quick} chain={args.chain or 'as in the study files'} cpus={os.cpu_count()}"
        f" load={os.getloadavg()[0]:.1f} tmp={tmp}"
    )

    os.environ["WORKBENCH_CACHE"] = str(tmp / "cache1")
    results1 = Path(args.results) if args.results else tmp / "results1"
    t_cold, ok, n = run_all(load_all(args.quick, args.chain), results1, jobs=1)
    print(f"cold cache, jobs 1 (baseline): {t_cold:8.1f} s  ({ok}/{n} cases ok)  goal <= 1200 s")

    # the angle study's 75 deg case moves to 60 deg: one case to compute, the rest is resumed
    t_one, ok1, n1 = run_all(load_all(args.quick, args.chain, changed=True), results1, jobs=1)
    print(
        f"one changed case, re-run all:  {t_one:8.1f} s  ({ok1}/{n1} ok)  ratio to cold {t_one / t_cold:.3f}"
        "  goal <= 180 s"
    )

    # restore the angle study's outputs to its real cases (75 deg from the stage cache; not timed)
    run_all(
        [s for s in load_all(args.quick, args.chain) if s.settings.name == "crack_angle"],
        results1,
        jobs=1,
    )

    if not args.no_jobs2:
        os.environ["WORKBENCH_CACHE"] = str(tmp / "cache2")
        t_j2, ok2, n2 = run_all(load_all(args.quick, args.chain), tmp / "results2", jobs=2)
        print(
            f"cold cache, jobs 2:            {t_j2:8.1f} s  ({ok2}/{n2} ok)  speed-up over jobs 1 "
            f"{t_cold / t_j2:.2f}x"
        )
    return 0


if __name__ == "__main__":
    sys.exit(main())
