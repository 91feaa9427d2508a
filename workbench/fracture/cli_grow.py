"""``workbench grow specimen sent --a-over-w A0 --to A1``: incremental crack growth with remeshing.

The crack is grown by ``workbench.fracture.growth`` (interaction-integral K
along the front, MTS kink, Paris advance, remesh) at constant amplitude
(R = 0, the traction ``--stress`` at the maximum load). With ``--json`` one
object is printed with the keys ``a_mm`` (list), ``cycles`` (list,
cumulative), ``K_I_max`` (list, MPa sqrt m), ``kink_deg`` (list),
``stop_reason`` ("target", "K_C", "ligament" or "steps") and ``path_file``
(the NPZ with the fronts and K of every step), plus ``cycles_reference``:
the numerical integral of the Paris law with Tada's F(a/W) between the same
crack lengths (a public interface). Steps are saved in ``--workdir``
(default ``$WORKBENCH_CACHE/grow/<name>`` or ``./grow/<name>``) and a rerun
resumes from them.

``workbench grow cage [case options] [--da MM] [--steps N] [--dataset FILE] [--json]``
grows the cage's crack (``cage_growth_problem``) under the bearing chain's loads
(``--dataset``: pocket and guide forces at the instant of the extreme root
stress, cycles from the rainflow spectrum; ``fracture.cage_loads``) or, without
it, the static pocket load case; ``load_source`` says which. The crack surface
is rebuilt from every front so that the path follows the kinks (``--straight``:
a planar crack remeshed at the grown depth). Same JSON keys, plus Y_fe
(K_I/(sigma_ref sqrt(pi a)) per step), Tada's edge-strip tension and bending
factors, the paper's 1.1215, sigma_ref and the paper-form life.
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path

from workbench.errors import ConfigError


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
    k.add_argument("--json", action="store_true", help="print one JSON object")
    k.set_defaults(func=_run_sent)
    register_cage(sub)


def _workdir(args, name: str) -> Path:
    if args.workdir is not None:
        return args.workdir
    root = os.environ.get("WORKBENCH_CACHE")
    return (Path(root) if root else Path(".")) / "grow" / name


def _growth_options(args, mat, **extra):
    """``GrowthOptions`` of a ``grow`` command: --da (mm), --steps and the material's Paris
    law and toughness, plus the command's own fields."""
    from workbench.fracture.growth import GrowthOptions

    return GrowthOptions(
        da_max=args.da * 1e-3,
        C=mat.paris.C_si,
        m=mat.paris.m,
        K_C=mat.K_C,
        steps=args.steps,
        **extra,
    )


def _run_sent(args) -> int:
    from workbench.fracture.growth import grow, paris_cycles_numeric
    from workbench.fracture.materials import get_material
    from workbench.fracture.specimen_solutions import sent_growth_problem, tada_sent_factor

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
    mat = get_material(args.material)
    W = 20.0  # mm, the SENT of ``workbench specimen sent``
    problem = sent_growth_problem(a0, args.stress, width_mm=W, tip_over_a=args.tip_over_a)
    opts = _growth_options(args, mat, kink=args.kink, target_size=a1 * W * 1e-3)
    wd = _workdir(args, problem.name + f"_to{a1:g}_da{args.da:g}_{args.material}_{args.kink}")
    res = grow(problem, opts, workdir=wd)
    d = res.as_dict()
    a_end = d["a_mm"][-1] * 1e-3
    n_ref = paris_cycles_numeric(
        lambda a: tada_sent_factor(a / (W * 1e-3)),
        a0 * W * 1e-3,
        a_end,
        args.stress * 1e6,
        opts.C,
        opts.m,
    )
    d.update(
        {
            "path_file": str(wd / "path.npz"),
            "cycles_reference": n_ref,
            "reference": "Paris law with Tada, Paris & Irwin (2000) p. 52 F(a/W), Simpson rule",
            "material": mat.name,
            "units": {"a": "mm", "K": "MPa*sqrt(m)", "kink": "deg"},
        }
    )
    if args.json:
        print(json.dumps(d))
        return 0
    print(f"SENT grown from a/W = {a0:g} to {a_end / (W * 1e-3):.4g}: stop = {d['stop_reason']}")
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


# ----------------------------------------------------------------- the cage
# Stations at each end of the cage front (on the bore and the outer surface) left out of the
# K fit along the front (GrowthOptions.smooth_exclude_ends): the M-integral's domain is cut by
# the free surface there (measured on the 1.0 mm quick mesh, 45 deg crack: 18x the interior
# K_I at the end station, 1.4x at the next, the third within 2 %).
CAGE_SMOOTH_EXCLUDE_ENDS = 2
# Constant-size zone around the growing cage front: GROWTH_FRONT_ZONE_FACTOR front sizes
# (MeshOptions.front_zone_radius_mm, unless the case or --front-zone sets it), capped by the
# mesher's default min(20 h, a/4). The M-integral tube ends at 6 h (interaction.DEFAULT_TUBE),
# inside the zone; the default 20 h zone serves the displacement extrapolation's [2h, 20h]
# window and holds most of the nodes (paper resolution: 182k nodes with it). Measured on the
# 1.0 mm mesh, h = 0.03 mm, 1.88 mm crack: mean K_I 0.3311 (20 h zone, 102k nodes), 0.3284
# (12 h, 72k), 0.3286 (10 h, 57k), 0.3252 MPa sqrt m (8 h, 45k) (docs/performance.md).
GROWTH_FRONT_ZONE_FACTOR = 10.0
CAGE_FORCE_N = 50.0  # N, the static chain's default roller push (study.StaticLoad, ASSUMED there)


def register_cage(sub) -> None:
    from workbench.mesh.cli import add_mesh_arguments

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
    c.add_argument("--json", action="store_true", help="print one JSON object")
    c.set_defaults(func=_run_cage)


def cage_crack_measures(cfg, crack_index: int = 0):
    """(size(front), ligament(front)) in m for a (possibly kinked) sharp cage crack.

    size: distance of the front's mean point from the corner line (the crack mouth),
    = the depth for a straight crack. ligament: the remaining beam thickness ahead
    of the deepest station along the beam's through-thickness direction (the cage
    axis for a side beam, the circumferential direction for a cross beam), divided
    by cos(angle) so that a straight crack gets ``crack_ligament - depth``.
    """
    import numpy as np

    from workbench.mesh.cage import crack_frame

    crack = cfg.cracks[crack_index]
    fr = crack_frame(cfg.cage, crack)
    origin, radial = fr.origin * 1e-3, fr.radial
    through = fr.axial_out if crack.location == "side_beam" else fr.circ_away
    t = crack.beam_thickness_mm(cfg.cage) * 1e-3
    cos_a = max(math.cos(math.radians(crack.angle_deg)), 1e-6)

    def size(front):
        x = np.asarray(front).mean(axis=0) - origin
        return float(np.linalg.norm(x - (x @ radial) * radial))

    def ligament(front):
        return float((t - np.max((np.asarray(front) - origin) @ through)) / cos_a)

    return size, ligament


def growth_mesh_config(cfg, front_zone_mm: float | None = None):
    """``cfg`` with the growth's constant-size front zone: ``front_zone_mm`` if given, else the
    case's ``mesh.front_zone_radius_mm`` if set, else min(``GROWTH_FRONT_ZONE_FACTOR`` h, the
    mesher's default ``front_zone_radius``)."""
    import dataclasses

    from workbench.mesh.cage import front_zone_radius

    if front_zone_mm is None:
        if cfg.mesh.front_zone_radius_mm is not None:
            return cfg
        h = cfg.mesh.crack_front_size_mm
        front_zone_mm = min(
            GROWTH_FRONT_ZONE_FACTOR * h, front_zone_radius(cfg.mesh, cfg.cracks[0].depth_mm)
        )
    if not (math.isfinite(front_zone_mm) and front_zone_mm >= 0):
        raise ConfigError("--front-zone", front_zone_mm, "must be a length >= 0 mm")
    mesh = dataclasses.replace(cfg.mesh, front_zone_radius_mm=float(front_zone_mm))
    return dataclasses.replace(cfg, mesh=mesh).validate()


def growth_loading(cfg, args):
    """The ``cage_loads.GrowthLoading`` of ``grow cage``: the bearing chain's loads when
    ``--dataset`` is given (its reduction options define the interface patches; its cage must
    be the case's), else the static pocket load case."""
    import hashlib

    from workbench.fracture.cage_loads import chain_growth_loading, static_growth_loading

    if args.dataset is None:
        return static_growth_loading(cfg, args.pocket_force)
    from workbench.dynamics.results import SimulationResult
    from workbench.errors import CacheError
    from workbench.mesh.cache import build_cage_mesh

    path = Path(args.dataset)
    if not path.is_file():
        raise ConfigError("--dataset", str(path), "must be a simulation dataset file (dataset.nc)")
    try:
        sim = SimulationResult.load(path)
    except (CacheError, OSError, ValueError) as err:
        raise ConfigError(
            "--dataset", str(path), f"must be a readable simulation ({err})"
        ) from None
    cfg = chain_config(cfg, sim, str(path))
    mesh0, _ = build_cage_mesh(cfg, args.cache_dir)
    loading = chain_growth_loading(
        cfg,
        sim,
        mesh0,
        measure=args.measure,
        stress_cycle=args.stress_cycle,
        statistic=args.statistic,
    )
    digest = hashlib.sha256(path.read_bytes()).hexdigest()[:10]
    loading.meta.update({"dataset": str(path), "key": digest})
    return loading


def chain_config(cfg, sim, where: str):
    """``cfg`` with the reduction options of the simulation ``sim`` (they define its interface
    patches); ``ConfigError`` if ``sim`` was run for another cage geometry."""
    import dataclasses

    from workbench.config.core import asdict_clean

    raw = sim.dataset.attrs.get("config_json")
    if not raw:
        return cfg
    d = json.loads(raw)
    if "cage" in d and d["cage"] != asdict_clean(cfg.cage):
        raise ConfigError(
            "--dataset", where, "was simulated for another cage geometry than the case's"
        )
    red = d.get("reduction") or {}
    known = {f.name for f in dataclasses.fields(cfg.reduction)}
    changes = {k: v for k, v in red.items() if k in known}
    return dataclasses.replace(cfg, reduction=dataclasses.replace(cfg.reduction, **changes))


def cage_growth_problem(
    cfg,
    pocket_force_n: float,
    cache_dir=None,
    follow_kink: bool = True,
    solver=None,
    load_tag: str = "custom",
):
    """A ``growth.GrowthProblem`` of the sharp cage crack of ``cfg`` under the static pocket load case.

    follow_kink=True (default): the mesher builds the crack surface from the whole
    front history, the initial straight front and every grown front advanced along
    its kinked direction (``mesh_cage(..., crack_paths=...)``, ruled strips between
    successive fronts, refined at the last one): the path follows the kinks.
    follow_kink=False: the mesher remeshes the straight crack family at the depth
    ``size(front)`` (the kink is reported, not followed).
    Load: ``fe.load_cases.pocket_load_case`` with ``pocket_force_n`` (one cycle
    0 -> F, R = 0), or ``solver(mesh) -> [u, ...]`` if given (e.g. the bearing chain's,
    ``cage_loads.chain_growth_loading``; ``load_tag`` then joins the problem's name).
    size / ligament: ``cage_crack_measures``.
    """
    import dataclasses

    from workbench.fracture.cage_loads import static_growth_loading
    from workbench.fracture.growth import GrowthProblem
    from workbench.mesh.cache import build_cage_mesh

    mesh0, _ = build_cage_mesh(cfg, cache_dir)
    cf0 = mesh0.crack_fronts[0]
    size, ligament = cage_crack_measures(cfg)

    def mesher(fronts):
        if len(fronts) == 1:
            return mesh0
        if follow_kink:
            return build_cage_mesh(cfg, cache_dir, crack_paths={0: list(fronts)})[0]
        c = cfg.with_crack(depth_mm=size(fronts[-1]) * 1e3)
        return build_cage_mesh(dataclasses.replace(c).validate(), cache_dir)[0]

    tag = "path" if follow_kink else "straight"
    if solver is None:
        solver = static_growth_loading(cfg, pocket_force_n).solver
    else:
        tag += f"_{load_tag}"
    return GrowthProblem(
        cf0.points.copy(),
        mesher,
        solver,
        crack_size=size,
        ligament=ligament,
        E=cfg.cage_material.E,
        nu=cfg.cage_material.nu,
        name=f"cage_{mesh0.meta.get('hash', 'nohash')}_F{pocket_force_n:g}_{tag}",
    )


def slot_root_stress(cfg, pocket_force_n: float, cache_dir=None) -> float:
    """sigma_ref (Pa): max principal stress at the root of the paper's 0.1 mm slot of the same depth
    under the same load (the stress the paper's life formula takes, with Y = 1.1215)."""
    from workbench.fe.load_cases import pocket_load_case
    from workbench.fe.model import FEModel
    from workbench.fracture.sif import notch_root_stress
    from workbench.mesh.cache import build_cage_mesh

    c = cfg.with_crack(width_mm=0.1).validate()
    mesh, _ = build_cage_mesh(c, cache_dir)
    fe = FEModel(mesh, c.cage_material)
    u, _ = pocket_load_case(mesh, fe, c.cracks[0], pocket_force_n, c.cage.n_pockets)
    return float(notch_root_stress(mesh, fe, u, 0).summary()["max_principal_mpa"] * 1e6)


EQUIVALENT_STATEMENT = (
    "Tanaka 1974: dK_eq = (dK_I^4 + 8 dK_II^4 + 8 dK_III^4 / (1 - nu))^(1/4) per station, closure"
    " below K_I = 0 (workbench.fracture.life.fe_equivalent_delta_K); it sets the advance, the"
    " cycles and the threshold check"
)


def _why_stopped(d: dict, threshold: float, min_lig: float, K_C: float) -> str:
    """One sentence on why the growth ended, with the numbers."""
    stop = d["stop_reason"]
    dk = d["dK_eq_max"][-1]
    if stop == "threshold":
        return (
            f"the largest equivalent range dK_eq = {dk:.4g} MPa*sqrt(m) is below the threshold"
            f" {threshold / 1e6:.4g} MPa*sqrt(m) ({threshold / 1e6 / dk:.3g} x): the crack does"
            " not grow; the cycles stop there"
            + (" (no growth at all: infinite life)" if len(d["a_mm"]) == 1 else "")
        )
    if stop == "ligament":
        return (
            f"the ligament ahead of the front {d['ligament_mm'][-1]:.4g} mm reached the stop"
            f" ligament {min_lig * 1e3:.4g} mm"
        )
    if stop == "K_C":
        return f"K_I max {d['K_I_max'][-1]:.4g} reached K_C = {K_C / 1e6:.4g} MPa*sqrt(m)"
    if stop == "target":
        return "the target size was reached"
    return f"the step limit ({len(d['a_mm']) - 1} steps) was reached; dK_eq = {dk:.4g} MPa*sqrt(m)"


def _run_cage(args) -> int:
    import numpy as np

    from workbench.fracture.growth import grow
    from workbench.fracture.life import (
        EdgeCrackStripY,
        paper_form_life,
    )
    from workbench.fracture.materials import get_material
    from workbench.mesh.cli import config_from_args

    cfg = config_from_args(args)
    if not cfg.cracks:
        raise ConfigError("--no-crack", True, "crack growth needs a crack")
    note = ""
    if not cfg.cracks[0].sharp:
        note = f"the {cfg.cracks[0].width_mm} mm slot is grown as a sharp crack of the same depth"
        cfg = cfg.with_crack(width_mm=0.0).validate()
    for name, v in (("--da", args.da), ("--pocket-force", args.pocket_force)):
        if not (math.isfinite(v) and v > 0):
            raise ConfigError(name, v, "must be positive")
    if args.steps < 1:
        raise ConfigError("--steps", args.steps, "must be >= 1")
    cfg = growth_mesh_config(cfg, args.front_zone)
    mat = get_material(cfg.fracture.material)
    h = cfg.mesh.crack_front_size_mm
    min_lig = (args.min_ligament if args.min_ligament is not None else 7 * h) * 1e-3
    from workbench.fracture.checks import crack_ligament

    # before the work: a front whose ligament is already below the stop ligament cannot grow
    # (it stopped at step 0 with 0 cycles, issue 21)
    c0 = cfg.cracks[0]
    lig0 = crack_ligament(cfg) - c0.depth_mm * 1e-3 * math.cos(math.radians(c0.angle_deg))
    if lig0 <= min_lig:
        why = (
            f"--min-ligament = {args.min_ligament:g} mm"
            if args.min_ligament is not None
            else f"7 front sizes of {h:g} mm = {7 * h:.4g} mm (--front-size too coarse: at most"
            f" {lig0 * 1e3 / 7:.4g} mm, or give --min-ligament)"
        )
        raise ConfigError(
            "--front-size" if args.min_ligament is None else "--min-ligament",
            h if args.min_ligament is None else args.min_ligament,
            f"the crack cannot grow: its ligament {lig0 * 1e3:.4g} mm is already below the stop"
            f" ligament {why}",
        )
    loading = growth_loading(cfg, args)
    problem = cage_growth_problem(
        cfg,
        args.pocket_force,
        args.cache_dir,
        follow_kink=not args.straight,
        solver=loading.solver if loading.source == "dynamic" else None,
        load_tag=f"{loading.source}_{loading.meta.get('key', '')}",
    )
    # K_III enters through Tanaka's equivalent range, and the material's threshold applies
    # unless the case's [fracture] apply_threshold is off
    threshold = float(mat.delta_K_th) if cfg.fracture.apply_threshold else 0.0
    opts = _growth_options(
        args,
        mat,
        min_ligament=min_lig,
        smooth_exclude_ends=CAGE_SMOOTH_EXCLUDE_ENDS,
        load=loading.block,
        equivalent="tanaka",
        delta_K_th=threshold,
    )
    wd = _workdir(args, problem.name + f"_da{args.da:g}_n{args.steps}")
    res = grow(problem, opts, workdir=wd)
    d = res.as_dict()
    if loading.source == "dynamic":  # the chain's sigma_max at the paper's 0.1 mm slot root
        sigma_ref = loading.meta["sigma_ref_mpa"] * 1e6
    else:
        sigma_ref = slot_root_stress(cfg, args.pocket_force, args.cache_dir)
    a = np.array(d["a_mm"]) * 1e-3
    K = np.array(d["K_I_max"]) * 1e6
    W = crack_ligament(cfg)
    Y_fe = (K / (sigma_ref * np.sqrt(np.pi * a))).tolist()
    strip = EdgeCrackStripY(W)
    from workbench.fracture.geometry import edge_crack_strip_bending

    paper = paper_form_life(float(a[0]), sigma_ref, mat)
    d.update(
        {
            "path_file": str(wd / "path.npz"),
            "load_source": loading.source,
            "loads": loading.description,
            "load_meta": loading.meta,
            "front_model": (
                "kinked path: the crack surface is rebuilt from every front, each advanced along"
                " its MTS-kinked direction (ruled strips between successive fronts)"
                if not args.straight
                else "straight through crack remeshed at the grown depth; kink angles are"
                " reported, not followed"
            ),
            "note": note,
            "sigma_ref_mpa": sigma_ref / 1e6,
            "sigma_ref": (
                f"the chain's sigma_ref ({loading.meta.get('statistic')} of the"
                f" {loading.meta.get('measure')} root stress of its case)"
                if loading.source == "dynamic"
                else "max principal stress at the root of the 0.1 mm slot of the initial depth"
            ),
            "Y_fe": Y_fe,
            "Y_tada_tension": [float(strip(x)) for x in a],
            "Y_tada_bending": [float(edge_crack_strip_bending(x / W)) for x in a],
            "Y_paper": 1.1215,
            "ligament_width_mm": W * 1e3,
            "life_paper_form_cycles": float(paper.cycles),
            "material": mat.name,
            "equivalent_delta_K": EQUIVALENT_STATEMENT,
            "delta_K_th_mpa_sqrt_m": threshold / 1e6,
            "grows": d["stop_reason"] != "threshold" or len(d["a_mm"]) > 1,
            "why_stopped": _why_stopped(d, threshold, min_lig, opts.K_C),
        }
    )
    if args.render:
        from workbench.mesh.cage import crack_frame, wall_range_along_corner

        fr = crack_frame(cfg.cage, cfg.cracks[0])
        mid = 0.5 * sum(wall_range_along_corner(cfg.cage, fr))
        d["image"] = str(
            render_fronts(res, wd / "fronts.png", (fr.origin + mid * fr.radial) * 1e-3)
        )
    d["plots"] = [str(p) for p in plot_cage_growth(d, wd)]
    from workbench.storage import atomic_write_text

    atomic_write_text(wd / "cage_growth.json", json.dumps(d, indent=1))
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
            f" {Y_fe[i]:7.3f} {d['kink_deg'][i]:7.2f}"
        )
    print(
        f"paper-form life (Y = 1.1215, sigma_ref = {sigma_ref / 1e6:.1f} MPa): {paper.cycles:.4g}"
    )
    print(f"path: {d['path_file']}")
    return 0


def render_fronts(res, path: Path, mouth=None) -> Path:
    """The crack path, rendered off-screen with PyVista (``pv.Plotter(off_screen=True)``).

    Left: the front polylines of every step seen along the initial crack normal e2
    (the crack plane faces the camera), e1 up. Right: the path seen along the front
    (the initial tangent e3): each front is nearly a point there, so the kinks show;
    ``mouth`` (3,) m, if given, starts the path. Blue = the initial front, red = the last.
    """
    import numpy as np
    import pyvista as pv

    fronts = [s.front * 1e3 for s in res.steps]
    e1 = res.steps[0].e1.mean(axis=0)
    e2 = res.steps[0].e2.mean(axis=0)
    e3 = np.cross(e1, e2)
    pl = pv.Plotter(off_screen=True, window_size=(1400, 650), shape=(1, 2))
    n = len(fronts)
    centre = np.concatenate(fronts).mean(axis=0)
    mids = [f[len(f) // 2] for f in fronts]
    if mouth is not None:
        mids = [np.asarray(mouth) * 1e3, *mids]
    for view, (normal, title) in enumerate(
        ((e2, "fronts seen along the crack normal (mm)"), (e3, "path seen along the front (mm)"))
    ):
        pl.subplot(0, view)
        for k, pts in enumerate(fronts):
            c = k / max(n - 1, 1)
            pl.add_mesh(pv.lines_from_points(pts), color=(c, 0.2, 1 - c), line_width=5)
        if view == 1 and len(mids) > 1:
            pl.add_mesh(pv.lines_from_points(np.array(mids)), color="black", line_width=2)
        pl.add_text(title, font_size=10)
        pl.show_bounds(xtitle="x (mm)", ytitle="y (mm)", ztitle="z (mm)", font_size=8)
        pl.camera.focal_point = centre
        pl.camera.position = centre + 10.0 * normal / np.linalg.norm(normal)
        pl.camera.up = e1 / np.linalg.norm(e1) if view == 0 else e2 / np.linalg.norm(e2)
        pl.enable_parallel_projection()
        pl.reset_camera()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    pl.screenshot(str(path))
    pl.close()
    return path


def plot_cage_growth(d: dict, folder: Path) -> list[Path]:
    """Y(a) beside Tada's edge-strip tension and bending factors and 1.1215, and a(N), as PNGs in ``folder``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    a = d["a_mm"]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(a, d["Y_fe"], "o-", label="FE (interaction integral), K_I / (sigma_ref sqrt(pi a))")
    ax.plot(a, d["Y_tada_tension"], "--", label="Tada edge strip, tension")
    ax.plot(a, d["Y_tada_bending"], ":", label="Tada edge strip, bending")
    ax.axhline(d["Y_paper"], color="k", lw=0.8, label="paper, 1.1215")
    ax.set_xlabel("crack depth a (mm)")
    ax.set_ylabel("Y(a)")
    ax.set_yscale("log")
    ax.legend(fontsize=7)
    p1 = folder / "Y_a.png"
    fig.tight_layout()
    fig.savefig(p1, dpi=120)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(d["cycles"], a, "o-", label=f"FE growth ({d.get('load_source', 'static')} loads)")
    ax.set_xlabel("cycles N")
    ax.set_ylabel("crack depth a (mm)")
    ax.set_title(f"paper-form life {d['life_paper_form_cycles']:.3g} cycles", fontsize=9)
    ax.legend(fontsize=7)
    p2 = folder / "a_N.png"
    fig.tight_layout()
    fig.savefig(p2, dpi=120)
    plt.close(fig)
    return [p1, p2]
