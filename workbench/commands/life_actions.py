"""The three actions of ``workbench life`` (``workbench.commands.life`` parses): a life, a
calibration on published lives, the material library. Each checks the options as typed, calls
the fracture stage (``fracture.life``, ``fracture.life_inputs``, ``fracture.calibration``,
``fracture.materials``) and prints.
"""

from __future__ import annotations

import json
import math
import sys

from workbench.errors import ConfigError

# physical ranges of the life options, in the units typed (upper bounds: beyond any metal)
LIFE_RANGES = {
    # option: (dest, low, high, unit, low open)
    "--sigma-max": ("sigma_max", 1e-3, 1e5, "MPa", False),
    "--a0": ("a0", 0.0, 1e4, "mm", True),
    "--ligament": ("ligament", 0.0, 1e4, "mm", True),
    "--geometry-factor": ("geometry_factor", 0.0, 100.0, "", True),
    "--yield-strength": ("yield_strength", 1e-2, 1e4, "MPa", False),
    "--paris-m": ("paris_m", 0.0, 20.0, "(metals 2-4, ceramics and polymers up to ~20)", True),
    "--K-C": ("K_C", 0.0, 1e4, "MPa*sqrt(m)", True),
    "--delta-K-th": ("delta_K_th", 0.0, 1e3, "MPa*sqrt(m)", False),
}


def _print_json(obj) -> None:
    print(json.dumps(obj, indent=2, allow_nan=False))


def _warn(msg: str) -> None:
    print(f"workbench life: warning: {msg}", file=sys.stderr)


def _check_positive_options(args) -> None:
    """Options in the units the user typed them, named as typed (not the SI field inside)."""
    for opt, dest, field, unit in (
        ("--ligament", "ligament", "ligament", " (mm)"),
        ("--geometry-factor", "geometry_factor", "geometry_factor", ""),
        ("--yield-strength", "yield_strength", "yield_strength", " (MPa)"),
        ("--paris-C", "paris_C", "paris.C", " (in --paris-units)"),
        ("--paris-m", "paris_m", "paris.m", ""),
    ):
        v = getattr(args, dest, None)
        if v is not None and not (math.isfinite(v) and v > 0):
            raise ConfigError(f"{opt} ({field})", v, f"must be a positive finite number{unit}")


def _named(opt: str) -> str:
    """The option as typed with the field it sets, as ``_check_positive_options`` names it."""
    fields = {"--paris-m": "paris.m", "--geometry-factor": "geometry_factor"}
    return f"{opt} ({fields[opt]})" if opt in fields else opt


def _check_ranges(args) -> None:
    from workbench.config.core import require_range

    for opt, (dest, low, high, unit, low_open) in LIFE_RANGES.items():
        v = getattr(args, dest, None)
        if v is not None:
            require_range(_named(opt), v, low, high, unit, low_open)
    for opt, dest in (("--sigma-min", "sigma_min"), ("--R", "R"), ("--paris-C", "paris_C")):
        v = getattr(args, dest, None)
        if v is not None and not math.isfinite(v):
            raise ConfigError(opt, v, "must be a finite number")


def life(args) -> int:
    """``workbench life`` without an action: the life of the options."""
    _check_positive_options(args)
    _check_ranges(args)
    try:
        return _life_checked(args)
    except (OverflowError, ZeroDivisionError) as err:
        raise ConfigError(
            "life",
            f"{type(err).__name__}: {err}",
            "the life of these inputs is beyond double precision (more than ~1e308 cycles or a"
            " zero range); check --sigma-max, --paris-C/--paris-m and --no-threshold",
        ) from None


def _life_checked(args) -> int:
    from workbench.fracture.life_inputs import (
        life_of_inputs,
        life_warnings,
        material_with_overrides,
    )

    _check_positive_options(args)
    mat = material_with_overrides(
        args.material, args.paris_C, args.paris_m, args.paris_units, args.K_C, args.delta_K_th
    )
    res = life_of_inputs(
        args.a0,
        mat,
        sigma_max_mpa=args.sigma_max,
        sigma_min_mpa=args.sigma_min,
        R=args.R,
        history=args.history,
        geometry=args.geometry,
        geometry_factor=args.geometry_factor,
        y_table=args.y_table,
        ligament_mm=args.ligament,
        yield_strength_mpa=args.yield_strength,
        net_section=args.net_section,
        include_compression=args.include_compression,
        method=args.method,
        apply_threshold=not args.no_threshold,
    )
    d = res.to_dict()
    warnings = life_warnings(d)
    for w in warnings:
        _warn(w)
    if args.json:
        d["warnings"] = warnings
        _print_json(d)
        return 0
    cyc = "no growth (below threshold)" if d["cycles"] is None else f"{d['cycles']:.5g}"
    print(
        f"material        {d['material']}  (C = {d['paris_C']:.4g} {d['paris_units']}, m = {d['paris_m']:g})"
    )
    print(f"geometry factor {d['geometry_factor']}   method {d['method']}")
    print(
        f"sigma max / min {d['sigma_max_mpa']:.6g} / {d['sigma_min_mpa']:.6g} MPa   R = {d['R']:.4g}"
        f"   delta sigma = {d['delta_sigma_mpa']:.6g} MPa"
    )
    print(
        f"dK(a0)          {d['delta_K_initial_mpa_sqrt_m']:.4g} MPa*sqrt(m)   threshold {d['delta_K_th_mpa_sqrt_m']:.4g}"
    )
    ac = d["a_critical_mm"]
    print(f"a0 -> a_c       {d['a0_mm']:g} mm -> {ac:.6g} mm   (governed by {d['governed_by']})")
    print(f"cycles          {cyc}   (Paris, no threshold: {d['cycles_paris']:.5g})")
    if d["blocks"] is not None:
        print(f"blocks          {d['blocks']:.5g} x {d['cycles_per_block']:g} cycles per block")
    for n in d["notes"]:
        print(f"note            {n}")
    return 0


def calibrate(args, file: str) -> int:
    """``workbench life calibrate FILE.csv``: C, m (and K_C) fitted to published lives."""
    from workbench.fracture.calibration import calibrate_paris, read_life_table
    from workbench.fracture.life_inputs import DEFAULT_UNITS, DEFAULT_Y
    from workbench.fracture.materials import ParisUnits, get_material

    if args.geometry != "constant":
        raise ConfigError(
            "--geometry", args.geometry, "'life calibrate' fits with a constant --geometry-factor"
        )
    _check_ranges(args)
    if args.geometry_factor is None:
        args.geometry_factor = DEFAULT_Y
    rows = read_life_table(file)
    units = ParisUnits.parse(args.units or DEFAULT_UNITS)
    if args.K_C is not None and not (math.isfinite(args.K_C) and args.K_C > 0):
        raise ConfigError("--K-C", args.K_C, "must be a positive toughness in MPa*sqrt(m)")
    kc = args.K_C * 1e6 if args.K_C is not None else get_material(args.material).K_C
    R = 0.0 if args.R is None else args.R
    fit = calibrate_paris(
        rows,
        K_C=None if args.fit_kc else kc,
        fit_kc=args.fit_kc,
        Y=args.geometry_factor,
        R=R,
        units=units,
    )
    d = fit.to_dict()
    lost = [r["case"] for r in d["rows"] if not math.isfinite(r["rel_error"])]
    if lost:
        raise ConfigError(
            "--K-C" if args.K_C is not None else "life calibrate",
            args.K_C if args.K_C is not None else file,
            f"the fitted law gives no life for {len(lost)} of {len(d['rows'])} rows ({', '.join(lost)}):"
            f" a_c <= a0 with K_C = {d['K_C']:g} MPa*sqrt(m); the fit is not usable",
        )
    if args.json:
        _print_json(d)
        return 0
    print(
        f"C = {d['C']:.6g} ({d['units']}),  m = {d['m']:.6g},  K_C = {d['K_C']:.6g} MPa*sqrt(m)"
        f"{' (fitted)' if fit.fit_kc else ' (held)'}"
    )
    print(
        f"{'case':24s} {'a0 mm':>7s} {'smax MPa':>9s} {'N published':>12s} {'N model':>12s} {'rel err':>9s}"
    )
    for r in d["rows"]:
        print(
            f"{r['case']:24s} {r['a0_mm']:7.3g} {r['sigma_max_mpa']:9.5g} {r['cycles']:12.5g}"
            f" {r['cycles_model']:12.5g} {r['rel_error']:9.2e}"
        )
    print(f"max |relative error| = {d['max_rel_error']:.3e}")
    return 0


def materials(args) -> int:
    """``workbench life materials``: the material library."""
    from workbench.fracture.materials import material_library

    lib = {name: m.summary() for name, m in material_library().items()}
    if args.json:
        _print_json(lib)
        return 0
    for name, s in lib.items():
        print(
            f"{name}: C = {s['C_m_per_cycle_MPa_sqrt_m']:.4g} m/cycle (MPa*sqrt(m))^-m, m = {s['m']:g},"
            f" K_C = {s['K_C_MPa_sqrt_m']:g}, dK_th = {s['delta_K_th_MPa_sqrt_m']:g} MPa*sqrt(m)"
            f"  [assumed: {', '.join(s['assumed']) or 'none'}]"
        )
    return 0
