"""``workbench study STUDY.toml [--quick] [--jobs N] [--scheduler ADDRESS] [--results DIR] [--json]``."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from workbench.commands.options import add_json_argument, add_no_progress_argument

EXAMPLES = """examples:
  workbench study studies/crack_depth.toml --quick     the README's main job (a check of the chain)
  workbench study studies/crack_angle.toml --jobs 2 --json
  workbench study my.toml --quick                      your bearing: docs/your_bearing.md

It prints one row per case: the headline K_I,max with its 95 % CI, Delta K against the
threshold, the nominal stress beside the paper's sigma_max, the root stress under its own
name, the life (cycles, hours) or "no growth", and the worst case marked (docs/user-guide.md).
"""


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "study",
        help="run a study (a sweep of cases through the whole chain) and write its tables, plots and report",
        description="Run every case of a study TOML through mesh -> FE -> reduction -> dynamics -> K -> life, "
        "resuming finished cases, and write results/<study>[_quick]/ (tables, figures, nephograms, report).",
        epilog=EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument("study", help="study TOML file, e.g. studies/crack_depth.toml")
    p.add_argument(
        "--quick",
        action="store_true",
        help="apply the study's [quick] overrides (coarse mesh, short run)",
    )
    p.add_argument(
        "--jobs",
        type=int,
        default=None,
        help="cases run in parallel local processes (default: one per core, at most one per case)",
    )
    p.add_argument(
        "--scheduler", default=None, help="address of a running dask.distributed scheduler"
    )
    p.add_argument(
        "--results", default="results", help="root folder of the results (default ./results)"
    )
    add_no_progress_argument(p, "no progress bars")
    add_json_argument(p, "print one JSON object: results_dir, cases, wall_s")
    p.set_defaults(func=_run)


def _run(args) -> int:
    from workbench.errors import ConfigError
    from workbench.study.runner import run_study
    from workbench.study.study import load_study

    if args.jobs is not None and not 1 <= args.jobs <= 256:
        raise ConfigError("--jobs", args.jobs, "must be an integer in [1, 256] (worker processes)")
    study = load_study(args.study, quick=args.quick)
    from workbench.storage import check_output_dir

    check_output_dir(args.results, "--results")  # before any case runs
    out = Path(args.results) / study.results_name
    # a file where the study's folder or a case folder goes is found before the first case runs
    for folder in [out, out / "cases"] + [out / "cases" / c.case_id for c in study.cases]:
        if folder.exists() and not folder.is_dir():
            raise ConfigError(
                "--results",
                str(folder),
                "is a file where the study needs a folder; remove or rename it",
            )
    summary = run_study(
        study,
        results_root=args.results,
        jobs=args.jobs,
        scheduler=args.scheduler,
        progress=not args.no_progress,
    )
    if args.json:
        print(json.dumps(summary))
    else:
        print(summary_text(summary))
    bad = [c for c in summary["cases"] if c["status"] != "ok"]
    if bad and len(bad) == len(summary["cases"]):
        print(f"workbench study: no case completed ({bad[0]['reason']})", file=sys.stderr)
        return 1
    return 0


def summary_text(summary: dict) -> str:
    """The printed summary: the headline table (``report.headline_table``) and the times."""
    from workbench.study.report import headline_table

    lines = headline_table(summary)
    wall = summary.get("wall_s", 0.0)
    timing = f"this run {wall:.1f} s wall"
    if summary.get("resumed_cases"):
        timing += (
            f"; {summary['resumed_cases']} case(s) resumed from earlier runs that computed"
            f" {summary.get('resumed_compute_s', 0.0):.1f} s"
        )
    lines.append(f"results: {summary['results_dir']}/report.md  ({timing})")
    return "\n".join(lines)


def main_for_study(toml_path, argv: list[str]) -> int:
    """Entry of the thin scripts ``studies/NAME.py``: ``workbench study NAME.toml *argv``."""
    from workbench.commands.run import run_registered

    argv = list(argv)
    front = [a for a in argv if a in ("-v", "--verbose")]
    rest = [a for a in argv if a not in ("-v", "--verbose")]
    return run_registered([register], [*front, "study", str(toml_path), *rest])
