"""``workbench life``: crack-growth life, calibration on published lives, the material library.

    workbench life --sigma-max MPA --a0 MM [--material NAME] [--sigma-min MPA | --R R]
                   [--geometry-factor 1.1215 | --geometry edge_strip_tension | --y-table FILE]
                   [--ligament MM] [--yield-strength MPA | --net-section] [--history FILE] [--json]
    workbench life calibrate FILE.csv [--fit-kc] [--K-C MPA_SQRT_M] [--units "m, MPa*sqrt(m)"] [--json]
    workbench life materials [--json]

The action is an optional positional word, so the plain form and the
sub-actions share one parser. JSON output keys are a stable interface:
life: ``cycles`` (null when the crack does not grow), ``a_critical_mm``,
``governed_by``, ``propagates``, ...; calibrate: ``C``, ``m``, ``K_C``,
``units``, ``max_rel_error``, ...
"""

from __future__ import annotations

import argparse
import sys

from workbench.commands import life_actions
from workbench.commands.options import add_json_argument
from workbench.errors import ConfigError

ACTIONS = ("calibrate", "materials")
# options of one action only: given to another they would do nothing (refused)
LIFE_ONLY = {
    "--sigma-max": "sigma_max",
    "--sigma-min": "sigma_min",
    "--a0": "a0",
    "--y-table": "y_table",
    "--ligament": "ligament",
    "--yield-strength": "yield_strength",
    "--history": "history",
    "--paris-C": "paris_C",
    "--paris-m": "paris_m",
    "--delta-K-th": "delta_K_th",
}
CALIBRATE_ONLY = {"--fit-kc": "fit_kc", "--units": "units"}


def _refuse_options_of_other_action(args, options: dict, action: str) -> None:
    for opt, dest in options.items():
        v = getattr(args, dest, None)
        if v not in (None, False):
            raise ConfigError(opt, v, f"does nothing in {action}; leave it out")


EXAMPLES = """examples:
  workbench life --sigma-max 107.04 --a0 1.88                  the paper's baseline: 6.2995e5 cycles
  workbench life --sigma-max 107.04 --a0 1.88 --ligament 2.35  a_c capped at the 2.35 mm beam
  workbench life --sigma-max 100 --a0 1 --R 0.5 --json         or --sigma-min 50
  workbench life calibrate tests/data/paper_tables.csv --fit-kc
  workbench life materials
(docs/user-guide.md: the --history and --y-table examples and the JSON keys)
"""


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "life",
        help="Paris-law crack-growth life; 'life calibrate FILE.csv'; 'life materials'",
        description=__doc__.split("\n\n")[1] if __doc__ else None,
        epilog=EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument(
        "action",
        nargs="*",
        metavar="[calibrate FILE.csv | materials]",
        help="optional sub-action; without it a life is computed",
    )
    g = p.add_argument_group("life")
    g.add_argument(
        "--sigma-max", type=float, metavar="MPA", help="maximum stress of the cycle (MPa)"
    )
    g.add_argument("--a0", type=float, metavar="MM", help="initial crack size (mm)")
    g.add_argument(
        "--material", default="brass", help="material name (see 'workbench life materials')"
    )
    lr = g.add_mutually_exclusive_group()
    lr.add_argument(
        "--sigma-min", type=float, metavar="MPA", help="minimum stress (MPa); default R = 0"
    )
    lr.add_argument("--R", type=float, help="load ratio sigma_min/sigma_max (default 0)")
    g.add_argument(
        "--geometry-factor",
        type=float,
        default=None,
        metavar="Y",
        help="constant geometry factor (default 1.1215, the paper's edge crack); --geometry constant only",
    )
    g.add_argument(
        "--geometry",
        default="constant",
        choices=["constant", "edge_strip_tension", "edge_strip_bending", "tabulated"],
        help="geometry-factor model; edge_strip_* use the ligament as strip width",
    )
    g.add_argument(
        "--y-table",
        metavar="FILE",
        help="CSV of Y(a): columns a_mm,Y or a_mm,K_mpa_sqrt_m,sigma_mpa (implies --geometry tabulated)",
    )
    g.add_argument(
        "--ligament", type=float, metavar="MM", help="beam thickness: caps the critical size"
    )
    ys = g.add_mutually_exclusive_group()
    ys.add_argument(
        "--yield-strength",
        type=float,
        metavar="MPA",
        help="check net-section yield with this strength",
    )
    ys.add_argument(
        "--net-section",
        action="store_true",
        help="check net-section yield with the material's strength",
    )
    g.add_argument(
        "--include-compression", action="store_true", help="count the compressive part of the range"
    )
    g.add_argument("--no-threshold", action="store_true", help="ignore the threshold dK_th")
    g.add_argument("--method", default="auto", choices=["auto", "closed_form", "numeric"])
    g.add_argument(
        "--paris-C", dest="paris_C", type=float, metavar="C", help="override the material's Paris C"
    )
    g.add_argument(
        "--paris-m", dest="paris_m", type=float, metavar="M", help="override the material's Paris m"
    )
    g.add_argument(
        "--paris-units",
        default="m, MPa*sqrt(m)",
        help='units of --paris-C, e.g. "mm, MPa*sqrt(mm)" (default "m, MPa*sqrt(m)")',
    )
    g.add_argument(
        "--delta-K-th",
        dest="delta_K_th",
        type=float,
        metavar="MPA_SQRT_M",
        help="override the material's threshold (MPa*sqrt(m))",
    )
    g.add_argument(
        "--history",
        metavar="FILE",
        help="stress history block in MPa (one value per line, or .npy): rainflow + summed growth",
    )
    c = p.add_argument_group("calibrate")
    c.add_argument("--fit-kc", action="store_true", help="fit K_C as well as C and m")
    c.add_argument(
        "--K-C",
        dest="K_C",
        type=float,
        metavar="MPA_SQRT_M",
        help="fracture toughness (MPa*sqrt(m)): overrides the material's; held in a fit without --fit-kc",
    )
    c.add_argument(
        "--units",
        default=None,
        help='units of the reported C, e.g. "mm, MPa*sqrt(mm)" (default "m, MPa*sqrt(m)")',
    )
    add_json_argument(p)
    p.set_defaults(func=run)


def run(args) -> int:
    action = list(args.action or [])
    if not action:
        _refuse_options_of_other_action(
            args, CALIBRATE_ONLY, "life mode (they are for 'life calibrate')"
        )
        return life_actions.life(args)
    if action[0] not in ACTIONS:
        raise ConfigError(
            "life action", action[0], f"unknown; use one of {list(ACTIONS)} or no action"
        )
    if action[0] == "materials":
        if len(action) != 1:
            raise ConfigError("life materials", action[1:], "takes no file")
        return life_actions.materials(args)
    if len(action) != 2:
        raise ConfigError("life calibrate", action[1:], "needs exactly one CSV file")
    _refuse_options_of_other_action(args, LIFE_ONLY, "'life calibrate' (the CSV gives them)")
    return life_actions.calibrate(args, action[1])


if __name__ == "__main__":  # pragma: no cover
    from workbench.commands.run import run_registered

    sys.exit(run_registered([register], ["life", *sys.argv[1:]]))
