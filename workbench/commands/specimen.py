"""``workbench specimen {sent,inclined,penny,surface,edge}``: K of a verification specimen vs its handbook value.

With ``--json`` one object is printed with the keys ``K_I``, ``K_II``,
``K_III`` (MPa sqrt m, at mid-front / mid-thickness; front mean for the
penny crack), ``K_ref`` = {"K_I", "K_II", "K_III", "source"}, ``method``
("extrapolation" or "interaction", ``--method``) and ``kink_deg`` (the
maximum-tangential-stress kink angle from K_I, K_II; a public interface),
plus the mesh and parameters.
"""

from __future__ import annotations

import json
import math
import sys

from workbench.commands.options import add_force_argument, add_json_argument
from workbench.errors import ConfigError


def _common(p, tip_default: float) -> None:
    p.add_argument(
        "--stress", type=float, default=100.0, metavar="MPA", help="remote tension (MPa)"
    )
    p.add_argument(
        "--tip-over-a",
        type=float,
        default=tip_default,
        help=f"near-tip element size / crack size (default {tip_default:g})",
    )
    p.add_argument(
        "--method",
        choices=("extrapolation", "interaction"),
        default="extrapolation",
        help="K by displacement extrapolation (default) or by the interaction (M-) integral",
    )
    add_json_argument(p)
    add_force_argument(p, "run even when the size estimate is over")


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "specimen", help="stress intensity of a verification specimen vs the handbook"
    )
    sub = p.add_subparsers(dest="specimen", required=True)
    s = sub.add_parser("sent", help="single-edge-cracked plate in tension (Tada F(a/W))")
    s.add_argument("--a-over-w", type=float, required=True, help="crack depth / width, in (0, 0.9)")
    s.add_argument(
        "--free-faces",
        action="store_true",
        help="leave the plate faces free (3D; K at mid-thickness) instead of plane strain",
    )
    _common(s, 1 / 40)
    s.set_defaults(func=_run)
    s = sub.add_parser("inclined", help="central crack inclined to the load (mixed mode I/II)")
    s.add_argument(
        "--angle",
        type=float,
        required=True,
        metavar="DEG",
        help="angle between the crack and the plane normal to the load, in [0, 90)",
    )
    s.add_argument("--mirror", action="store_true", help="crack at -angle (K_II changes sign)")
    _common(s, 1 / 40)
    s.set_defaults(func=_run)
    s = sub.add_parser("penny", help="penny-shaped crack in a block (Sneddon)")
    _common(s, 1 / 20)
    s.set_defaults(func=_run)
    s = sub.add_parser(
        "surface", help="semicircular surface crack in a plate (Newman-Raju, deepest point)"
    )
    _common(s, 1 / 30)
    s.set_defaults(func=_run)
    s = sub.add_parser("edge", help="shallow edge crack in a wide plate (1.1215)")
    s.add_argument("--a-over-w", type=float, default=0.05, help="crack depth / width, in (0, 0.05]")
    _common(s, 1 / 40)
    s.set_defaults(func=_run)


def _check_tip(v: float) -> None:
    if not (math.isfinite(v) and 0 < v <= 0.25):
        raise ConfigError("--tip-over-a", v, "must lie in (0, 0.25]")


def _run(args) -> int:
    from workbench.fracture import specimen_solutions as S

    _check_tip(args.tip_over_a)
    from workbench.mesh.limits import check_specimen_size

    check_specimen_size(args.specimen, args.tip_over_a)
    if not (math.isfinite(args.stress) and args.stress > 0):
        raise ConfigError("--stress", args.stress, "must be a positive stress in MPa")
    kind = args.specimen
    from workbench.fracture.limits import front_discretisation_warnings

    geometry = {}
    if kind == "sent":
        if not (math.isfinite(args.a_over_w) and 0 < args.a_over_w < 0.9):
            raise ConfigError("--a-over-w", args.a_over_w, "must lie in (0, 0.9)")
        # solve_sent's plate: W = 20 mm, slab B = 0.05 W
        geometry = {"a_mm": args.a_over_w * 20.0, "slab_mm": 0.05 * 20.0}
    for w in front_discretisation_warnings(args.method, args.tip_over_a, **geometry):
        print(f"warning: {w}", file=sys.stderr)
    if kind == "sent":
        r = S.solve_sent(
            args.a_over_w,
            args.stress,
            tip_over_a=args.tip_over_a,
            lateral="free" if args.free_faces else "plane_strain",
            method=args.method,
        )
    elif kind == "inclined":
        if not (math.isfinite(args.angle) and 0 <= args.angle <= 90):
            raise ConfigError("--angle", args.angle, "must lie in [0, 90] degrees")
        r = S.solve_inclined(
            args.angle,
            args.stress,
            tip_over_a=args.tip_over_a,
            mirror=args.mirror,
            method=args.method,
        )
    elif kind == "penny":
        r = S.solve_penny(args.stress, tip_over_a=args.tip_over_a, method=args.method)
    elif kind == "surface":
        r = S.solve_surface_crack(args.stress, tip_over_a=args.tip_over_a, method=args.method)
    else:
        if not (math.isfinite(args.a_over_w) and 0 < args.a_over_w <= 0.05):
            raise ConfigError(
                "--a-over-w", args.a_over_w, "must lie in (0, 0.05] for a shallow edge crack"
            )
        r = S.solve_edge(args.a_over_w, args.stress, tip_over_a=args.tip_over_a, method=args.method)
    d = r.as_dict()
    d["params"] = {k: v for k, v in d["params"].items() if k != "sif_defaults"}
    d["extra"].pop("work_J", None)
    d["extra"].pop("phi_deg", None)
    if args.json:
        print(json.dumps(d))
        return 0
    ref = d["K_ref"]
    print(
        f"specimen {kind}: {d['mesh']['nodes']} nodes, {d['mesh']['elements']} tetrahedra,"
        f" tip {d['mesh']['tip_mm']:.4g} mm, {d['seconds']:.1f} s"
    )
    print(f"{'':6} {'FE':>10} {'handbook':>10} {'error':>8}   (MPa*sqrt(m), mid-front)")
    for m in ("K_I", "K_II", "K_III"):
        err = (d[m] - ref[m]) / abs(ref[m]) if ref[m] else float("nan")
        print(f"{m:6} {d[m]:10.4f} {ref[m]:10.4f} {err:8.2%}")
    print(f"reference: {ref['source']}")
    print(f"method: {d['method']}; MTS kink angle {d['kink_deg']:.2f} deg")
    return 0
