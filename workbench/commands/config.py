"""``workbench config init [--preset n1013] [--output FILE]`` and ``workbench config check FILE``.

``init`` writes a commented TOML template of a whole case: every table and field of
``WorkbenchConfig`` with the preset's value and, above it, the note written beside the field in
``workbench/config/*.py`` (its source, or ``ASSUMED: ...``). Edit the values of your bearing,
then use the file as a case (``workbench simulate --config my.toml``) or as the base of a study
(add a ``[study]`` table; see docs/your_bearing.md). ``check`` loads and validates a file and
prints what it differs in from the preset.
"""

from __future__ import annotations

import argparse
import sys

from workbench.commands.options import add_json_argument
from workbench.config.template import PRESETS, changed_fields, preset, template_toml

EPILOG = """examples:
  workbench config init > my.toml                 the N1013 preset, every field commented
  workbench config init --preset n1013 -o my.toml  the same, written to a file
  workbench config check my.toml                  load, validate, list the changed fields
"""


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "config",
        help="write a commented configuration template, or check a configuration file",
        description="Configuration files of the workbench: a commented template of a whole case "
        "(init) and the check of an edited one (check).",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    sub = p.add_subparsers(dest="config_command", required=True)
    i = sub.add_parser(
        "init",
        help="print a commented TOML template of a case (the preset's values and their sources)",
        epilog=EPILOG,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    i.add_argument(
        "--preset", default="n1013", choices=sorted(PRESETS), help="preset to start from"
    )
    i.add_argument("--output", "-o", default=None, help="write to this file (default: stdout)")
    i.set_defaults(func=_init)
    c = sub.add_parser("check", help="load and validate a configuration TOML")
    c.add_argument("config", help="configuration TOML (e.g. written by `workbench config init`)")
    add_json_argument(c, "print the changed fields as JSON")
    c.set_defaults(func=_check)


def _init(args) -> int:
    text = template_toml(preset(args.preset), args.preset)
    if args.output:
        from workbench.storage import atomic_write_text

        atomic_write_text(args.output, text)
        print(f"wrote {args.output}", file=sys.stderr)
    else:
        sys.stdout.write(text)
    return 0


def _check(args) -> int:
    """A case file, or a study file (a ``[study]`` table): the study is loaded as
    ``workbench study`` loads it, full and quick, with every case's config validated and the
    checks ``simulate`` makes (a case that would fail is named with its reason)."""
    import json

    from workbench.config import WorkbenchConfig, load_toml
    from workbench.config.core import read_toml_file

    study = None
    if "study" in read_toml_file(args.config):
        from workbench.study.study import load_study

        study = {q: load_study(args.config, quick=q) for q in (False, True)}
        cfg = study[False].base
    else:
        cfg = load_toml(WorkbenchConfig, args.config)  # validates; ConfigError names the field
    diff = changed_fields(cfg, preset("n1013"))
    out: dict = {"config": args.config, "valid": True, "changed": diff}
    if study is not None:
        out["study"] = {
            ("quick" if q else "full"): {
                "name": s.results_name,
                "cases": len(s.cases),
                "invalid_cases": {c.label: c.config_error for c in s.cases if c.config_error},
            }
            for q, s in study.items()
        }
        out["valid"] = not any(v["invalid_cases"] for v in out["study"].values())
    if args.json:
        print(json.dumps(out, default=str))
    else:
        what = "study file" if study else "valid"
        print(f"{args.config}: {what}; {len(diff)} field(s) differ from the n1013 preset")
        for name, v, b in diff:
            print(f"  {name} = {v!r}  (preset {b!r})")
        for kind, info in (out.get("study") or {}).items():
            print(f"  {kind}: {info['cases']} case(s) in results/{info['name']}/")
            for label, why in info["invalid_cases"].items():
                print(f"    {label}: {why}")
    return 0 if out["valid"] else 2


if __name__ == "__main__":
    from workbench.commands.run import run_registered

    sys.exit(run_registered([register], ["config", *sys.argv[1:]]))
