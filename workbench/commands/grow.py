"""``workbench grow``: incremental crack growth with remeshing (``fracture.growth``).

``workbench grow specimen sent --a-over-w A0 --to A1``: the SENT specimen at constant amplitude
(``fracture.specimen_growth.grow_sent``); ``workbench grow cage [case options]``: the cage's
crack under the static pocket load case or, with ``--dataset``, the bearing chain's loads
(``fracture.cage_growth``). ``--json`` prints the record of the run, one object (a public
interface; its keys are listed in those two modules): ``a_mm``, ``cycles``, ``K_I_max``,
``kink_deg``, ``stop_reason``, ``path_file``, ``cycles_reference`` (SENT), ``Y_fe``,
``sigma_ref_mpa``, ``life_paper_form_cycles``, ``load_source``, ... (cage). Steps are saved in
``--workdir`` (default ``$WORKBENCH_CACHE/grow/<name>`` or ``./grow/<name>``) and a rerun
resumes from them.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

from workbench.commands.options import add_json_argument, add_mesh_arguments, config_from_args
from workbench.errors import ConfigError

CAGE_FORCE_N = 50.0  # N, fracture.cage_growth.CAGE_FORCE_N (a test checks they agree)
GROWTH_FRONT_ZONE_FACTOR = 10.0  # fracture.cage_growth.GROWTH_FRONT_ZONE_FACTOR (the same)


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "grow", help="grow a crack step by step (K by interaction integral, MTS kink, remesh)"
    )
    sub = p.add_subparsers(dest="target", required=True)
    s = sub.add_parser("specimen", help="grow the crack of a verification specimen")
    kinds = s.add_subparsers(dest="specimen", required=True)
    k = kinds.add_parser("sent", help="single-edge-cracked plate in tension, plane strain")
    k.add_argument("--a-over-w", type=float, required=True, help="initial crack depth / width")
    k.add_argument("--to", type=float, required=True, help="final crack depth / width")
    k.add_argument(
        "--da", type=float, default=0.5, metavar="MM", help="largest advance per step (mm)"
    )
    k.add_argument("--steps", type=int, default=60, help="step limit")
    k.add_argument(
        "--stress", type=float, default=100.0, metavar="MPA", help="maximum remote stress (R = 0)"
    )
    k.add_argument("--tip-over-a", type=float, default=1 / 40, help="near-tip element size / a")
    k.add_argument(
        "--material", default="brass", help="Paris law and K_C (workbench life materials)"
    )
    k.add_argument("--kink", choices=("mts", "merr", "none"), default="mts", help="kink criterion")
    k.add_argument("--workdir", type=Path, default=None, help="folder of the per-step files")
    add_json_argument(k)
    k.set_defaults(func=_run_sent)
    register_cage(sub)


def _run_sent(args) -> int:
    from workbench.fracture.specimen_growth import SENT_WIDTH_MM, grow_sent

    a0, a1 = args.a_over_w, args.to
    if not (math.isfinite(a0) and 0 < a0 < 0.9):
        raise ConfigError("--a-over-w", a0, "must lie in (0, 0.9)")
    if not (math.isfinite(a1) and a0 < a1 < 0.9):
        raise ConfigError("--to", a1, f"must lie in (--a-over-w = {a0}, 0.9)")
    if not (math.isfinite(args.da) and args.da > 0):
        raise ConfigError("--da", args.da, "must be a positive length in mm")
    if not (math.isfinite(args.stress) and args.stress > 0):
        raise ConfigError("--stress", args.stress, "must be a positive stress in MPa")
    if not (math.isfinite(args.tip_over_a) and 0 < args.tip_over_a <= 0.25):
        raise ConfigError("--tip-over-a", args.tip_over_a, "must lie in (0, 0.25]")
    if args.steps < 1:
        raise ConfigError("--steps", args.steps, "must be >= 1")
    d = grow_sent(
        a0,
        a1,
        da_mm=args.da,
        steps=args.steps,
        stress_mpa=args.stress,
        tip_over_a=args.tip_over_a,
        material=args.material,
        kink=args.kink,
        workdir=args.workdir,
    )
    if args.json:
        print(json.dumps(d))
        return 0
    a_end = d["a_mm"][-1] * 1e-3
    n_ref = d["cycles_reference"]
    print(
        f"SENT grown from a/W = {a0:g} to {a_end / (SENT_WIDTH_MM * 1e-3):.4g}:"
        f" stop = {d['stop_reason']}"
    )
    print(f"{'step':>4} {'a (mm)':>8} {'cycles':>12} {'K_I max':>9} {'kink':>7}")
    for i, (a, n, k, t) in enumerate(
        zip(d["a_mm"], d["cycles"], d["K_I_max"], d["kink_deg"], strict=True)
    ):
        print(f"{i:4d} {a:8.4f} {n:12.5g} {k:9.4f} {t:7.2f}")
    err = d["cycles"][-1] / n_ref - 1
    print(
        f"cycles {d['cycles'][-1]:.6g} vs Tada-integral {n_ref:.6g} ({err:+.2%}); path: {d['path_file']}"
    )
    return 0


def register_cage(sub) -> None:
    c = sub.add_parser(
        "cage",
        help="grow the cage crack under the static pocket load case (crack-depth remeshing)",
    )
    add_mesh_arguments(c)
    c.add_argument(
        "--da", type=float, default=0.1, metavar="MM", help="largest advance per step (mm)"
    )
    c.add_argument("--steps", type=int, default=8, help="step limit")
    c.add_argument(
        "--pocket-force",
        type=float,
        default=CAGE_FORCE_N,
        metavar="N",
        help=f"roller push on the cracked pocket's wall, one cycle 0 -> F (default {CAGE_FORCE_N:g} N)",
    )
    c.add_argument(
        "--min-ligament",
        type=float,
        default=None,
        metavar="MM",
        help="stop when the ligament ahead of the front is below this (default 7 front sizes)",
    )
    ch = c.add_argument_group("loads from the bearing chain (default: the static pocket load case)")
    ch.add_argument(
        "--dataset",
        type=Path,
        default=None,
        metavar="FILE",
        help="simulation dataset (cases/<id>/dataset.nc of a dynamic study): the pocket and guide"
        " forces at the instant of the extreme root stress",
    )
    ch.add_argument(
        "--stress-cycle",
        choices=("rainflow", "zero_to_max"),
        default="rainflow",
        help="with --dataset: the rainflow classes of the opening stress (default) or one"
        " cycle 0 -> sigma_ref",
    )
    ch.add_argument(
        "--statistic",
        default="max",
        help="with --dataset: which root stress picks the instant (study.statistic; default max)",
    )
    ch.add_argument(
        "--measure",
        choices=("von_mises", "max_principal", "opening"),
        default="von_mises",
        help="with --dataset: the root-stress measure (study.sigma_measure; default von_mises)",
    )
    c.add_argument(
        "--front-zone",
        type=float,
        default=None,
        metavar="MM",
        help="radius of the constant-size zone around the front (default"
        f" {GROWTH_FRONT_ZONE_FACTOR:g} front sizes, at most the mesher's min(20 h, a/4))",
    )
    c.add_argument(
        "--straight",
        action="store_true",
        help="keep the crack straight (remesh the planar crack at the grown depth) instead of"
        " following the kinked path",
    )
    c.add_argument("--workdir", type=Path, default=None, help="folder of the per-step files")
    c.add_argument(
        "--render", action="store_true", help="render the front polylines (PyVista, off-screen)"
    )
    add_json_argument(c)
    c.set_defaults(func=_run_cage)


def _run_cage(args) -> int:
    from workbench.fracture.cage_growth import (
        EQUIVALENT_STATEMENT,
        CageGrowthRequest,
        grow_cage_crack,
        write_cage_growth,
    )

    cfg = config_from_args(args)
    request = CageGrowthRequest(
        da_mm=args.da,
        steps=args.steps,
        pocket_force_n=args.pocket_force,
        min_ligament_mm=args.min_ligament,
        dataset=args.dataset,
        stress_cycle=args.stress_cycle,
        statistic=args.statistic,
        measure=args.measure,
        front_zone_mm=args.front_zone,
        straight=args.straight,
        workdir=args.workdir,
        cache_dir=args.cache_dir,
    )
    d = write_cage_growth(grow_cage_crack(cfg, request), render=args.render)
    if args.json:
        print(json.dumps(d))
        return 0
    print(f"cage crack grown from {d['a_mm'][0]:.3f} mm: stop = {d['stop_reason']} ({d['loads']})")
    print(f"why: {d['why_stopped']}")
    print(f"equivalent range: {EQUIVALENT_STATEMENT}")
    print(f"{'step':>4} {'a (mm)':>8} {'cycles':>12} {'K_I max':>9} {'Y_FE':>7} {'kink':>7}")
    for i in range(len(d["a_mm"])):
        print(
            f"{i:4d} {d['a_mm'][i]:8.4f} {d['cycles'][i]:12.5g} {d['K_I_max'][i]:9.4f}"
            f" {d['Y_fe'][i]:7.3f} {d['kink_deg'][i]:7.2f}"
        )
    print(
        f"paper-form life (Y = 1.1215, sigma_ref = {d['sigma_ref_mpa']:.1f} MPa):"
        f" {d['life_paper_form_cycles']:.4g}"
    )
    print(f"path: {d['path_file']}")
    return 0
