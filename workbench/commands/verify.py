"""``workbench verify``: run the verification cases and print (or write) their table.

    workbench verify [--quick] [--only PATTERN[,PATTERN...]] [--json] [--list]
                     [--write-docs docs/verification.md]
    workbench verify --write-parameters docs/theory.md

Exit code 0 when every selected case passes, 1 when one fails, 2 on bad
options (e.g. a pattern that selects nothing). A progress line per case goes
to stderr; the table (or with ``--json`` a JSON list of check records) to stdout.
"""

from __future__ import annotations

import json
import sys
import time

from workbench.commands.options import add_json_argument, add_no_progress_argument
from workbench.errors import ConfigError
from workbench.storage import atomic_write_text


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "verify",
        help="run the verification cases against closed-form/handbook values",
        description=__doc__.split("\n\n")[0] if __doc__ else None,
    )
    p.add_argument(
        "--quick", action="store_true", help="only the cases marked quick (about 3 min on 2 cores)"
    )
    p.add_argument(
        "--only",
        metavar="PATTERN",
        help="glob or substring of case names, comma-separated (e.g. 'life.*,fe.patch*')",
    )
    add_json_argument(p, "print a JSON list of check records")
    p.add_argument(
        "--list", action="store_true", help="list the selected cases without running them"
    )
    p.add_argument(
        "--write-docs",
        metavar="PATH",
        help="also write the Markdown manual page (docs/verification.md)",
    )
    p.add_argument(
        "--write-parameters",
        metavar="PATH",
        help="regenerate the parameter table of the theory manual (docs/theory.md) and exit",
    )
    p.add_argument(
        "--commit",
        metavar="SHA",
        help="commit to print in the manual page (default: git rev-parse HEAD of this package;"
        " for runs from an exported tree, e.g. git archive HEAD)",
    )
    add_no_progress_argument(p, "no progress lines on stderr")
    p.add_argument(
        "--jobs",
        type=int,
        default=1,
        help="cases run in parallel local processes (default 1)",
    )
    p.add_argument(
        "--scheduler", default=None, help="address of a running dask.distributed scheduler"
    )
    p.set_defaults(func=run)


def selected_cases(only: str | None, quick: bool):
    from workbench.verify.core import select

    if only is None:
        return select(None, quick=quick)
    patterns = [s.strip() for s in only.split(",")]
    if not any(patterns):
        raise ConfigError(
            "--only", only, "is empty: give a glob or substring of case names (see --list)"
        )
    seen, out = set(), []
    for pat in patterns:
        if not pat:
            continue
        for c in select(pat, quick=quick):
            if c.name not in seen:
                seen.add(c.name)
                out.append(c)
    return out


def run(args) -> int:
    from workbench.verify.report import as_records, format_table, markdown_report, run_cases

    if args.write_parameters:
        from workbench.storage import check_output_file
        from workbench.verify.report import update_parameter_block

        check_output_file(args.write_parameters, "--write-parameters", (".md",))

        update_parameter_block(args.write_parameters)
        print(f"wrote the parameter table into {args.write_parameters}", file=sys.stderr)
        return 0
    if args.write_docs:  # before the cases run: a bad path must not cost the run
        from workbench.storage import check_output_file

        check_output_file(args.write_docs, "--write-docs", (".md",))
    cases = selected_cases(args.only, args.quick)
    if not cases:
        from workbench.verify.core import load_cases

        raise ConfigError("--only", args.only, f"selects no case; known: {sorted(load_cases())}")
    if args.list:
        for c in cases:
            print(f"{c.name}\t{c.stage}\t{'quick' if c.quick else 'full'}")
        return 0
    if not 1 <= args.jobs <= 256:
        raise ConfigError("--jobs", args.jobs, "must be an integer in [1, 256] (worker processes)")
    t0 = time.perf_counter()
    results = run_cases(
        cases,
        progress=None if args.no_progress else sys.stderr,
        jobs=args.jobs,
        scheduler=args.scheduler,
    )
    wall = time.perf_counter() - t0
    if args.json:
        print(json.dumps(as_records(results), indent=1, allow_nan=False))
    else:
        print(format_table(results))
        print(f"wall time {wall:.1f} s")
    if args.write_docs:
        cmd = (
            "workbench verify"
            + (" --quick" if args.quick else "")
            + (f" --only '{args.only}'" if args.only is not None else "")
        )
        from workbench.storage import save_or_rescue

        text = markdown_report(
            results, command=cmd, wall_seconds=wall, cases=cases, commit=args.commit
        )
        save_or_rescue(lambda p: atomic_write_text(p, text), args.write_docs, "--write-docs")
        print(f"wrote {args.write_docs}", file=sys.stderr)
    return 0 if all(r.passed for r in results) else 1
