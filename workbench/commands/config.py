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
    import json

    from workbench.config import WorkbenchConfig, load_toml

    cfg = load_toml(WorkbenchConfig, args.config)  # validates; ConfigError names the field
    diff = changed_fields(cfg, preset("n1013"))
    if args.json:
        print(json.dumps({"config": args.config, "valid": True, "changed": diff}, default=str))
    else:
        print(f"{args.config}: valid; {len(diff)} field(s) differ from the n1013 preset")
        for name, v, b in diff:
            print(f"  {name} = {v!r}  (preset {b!r})")
    return 0


if __name__ == "__main__":
    from workbench.commands.run import run_registered

    sys.exit(run_registered([register], ["config", *sys.argv[1:]]))
