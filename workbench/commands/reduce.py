"""``workbench reduce``: Craig-Bampton reduction of the (cached) cage mesh, itself cached."""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import replace

import numpy as np

from workbench.commands.options import (
    add_cache_folder_argument,
    add_json_argument,
    add_mesh_arguments,
    config_from_args,
)


def reduction_options_from_args(cfg, args: argparse.Namespace):
    """cfg.reduction with the command-line overrides applied and validated."""
    opts = cfg.reduction
    changes = {}
    if args.modes is not None:
        changes.update(n_modes=args.modes, cutoff_hz=None)
    if getattr(args, "fixed_interface_cutoff_hz", None) is not None:
        changes["cutoff_hz"] = args.fixed_interface_cutoff_hz
    if args.cutoff_hz is not None:
        changes["modes_cutoff_hz"] = args.cutoff_hz
    if getattr(args, "all_modes", False):
        changes["modes_cutoff_hz"] = None
    if getattr(args, "no_residual_vectors", False):
        changes["residual_vectors"] = False
    for dest, name in (
        ("interface", "interface"),
        ("dofs", "dofs"),
        ("guide_patches", "n_guide_patches"),
    ):
        v = getattr(args, dest, None)
        if v is not None:
            changes[name] = v
    opts = replace(opts, **changes)
    opts.validate("reduction")
    return opts


def cmd_reduce(args: argparse.Namespace) -> int:
    from workbench.mesh.cache import build_cage_mesh
    from workbench.reduction.cache import reduce_cached

    t0 = time.perf_counter()
    cfg = config_from_args(args)
    opts = reduction_options_from_args(cfg, args)
    # Exudyn export (workbench.interop.exudyn): its folder is checked before any computation
    if getattr(args, "export", None):
        from workbench.interop.exudyn import check_export_dir, export_for_cli

        check_export_dir(args.export)
    mesh, _ = build_cage_mesh(cfg, cache_dir=args.cache_dir)
    red, hit = reduce_cached(mesh, cfg.cage_material, opts, cache_dir=args.reduced_dir)
    out = {
        "coordinates": int(red.n_modes),
        "frequencies_hz": [round(float(f), 6) for f in red.frequencies_hz],
        "seconds": round(time.perf_counter() - t0, 3),
        "cache_hit": bool(hit),
        "interfaces": len(red.interface_names),
        "mass_kg": float(red.mass),
        "file": red.meta.get("file"),
        # static completeness (mode acceleration): the modes above the cutoff are kept as
        # residual flexibility of the interfaces and of the spin
        "modes_cutoff_hz": opts.modes_cutoff_hz,
        "modes_full": int(red.meta.get("n_modes_full", red.n_modes)),
        "modes_dropped": int(red.meta.get("n_modes_dropped", 0)),
        "residual_vectors": int(red.meta.get("n_residual_vectors", 0)),
        "root_elements": int(len(red.root_element_ids)),
        "residual_mb": round(
            sum(
                getattr(red, k).nbytes
                for k in (
                    "root_stress_residual",
                    "root_stress_centrifugal_residual",
                    "recovery_residual",
                    "recovery_centrifugal_residual",
                )
            )
            / 2**20,
            3,
        ),
        "max_root_stress_residual_mpa_per_n": float(np.abs(red.root_stress_residual).max() / 1e6)
        if red.root_stress_residual.size
        else 0.0,
        "crack_normal": [round(float(x), 9) for x in red.crack_normal],
        "guide_patch_angles_deg": [round(float(np.degrees(a)), 6) for a in red.guide_patch_angles],
    }
    if getattr(args, "export", None):
        out["export"] = export_for_cli(red, mesh, cfg.cage_material, opts, args.export)
    if args.json:
        print(json.dumps(out))
    else:
        f = red.frequencies_hz
        state = "cache hit" if hit else "built"
        cut = out["modes_cutoff_hz"]
        print(
            f"{out['coordinates']} elastic coordinates"
            + (f" below {cut:g} Hz" if cut is not None else "")
            + f" ({out['modes_dropped']} of {out['modes_full']} kept as residual flexibility),"
            f" {out['interfaces']} interfaces, first elastic"
            f" modes {', '.join(f'{x:.1f}' for x in f[:6])} Hz ({state} in {out['seconds']:.2f} s):"
            f" {out['file']}"
        )
        if "export" in out:
            print(f"Exudyn export: {out['export']['manifest']}")
    return 0


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "reduce",
        help="Craig-Bampton reduction of the cage (cached)",
        description="Reduce the cage to interface reference nodes and modes (RBE3/RBE2 patches on the"
        " pocket walls and the guide surface, fixed-interface modes, second eigen-solution).",
    )
    add_mesh_arguments(p)
    g = p.add_mutually_exclusive_group()
    g.add_argument("--modes", type=int, metavar="N", help="fixed-interface normal modes to keep")
    g.add_argument(
        "--fixed-interface-cutoff-hz",
        type=float,
        metavar="F",
        help="keep every fixed-interface normal mode below F Hz (instead of --modes)",
    )
    c = p.add_mutually_exclusive_group()
    c.add_argument(
        "--cutoff-hz",
        "--modes-cutoff-hz",
        dest="cutoff_hz",
        type=float,
        metavar="F",
        help="keep the free-free elastic modes below F Hz, the others as residual flexibility"
        " (reduction.modes_cutoff_hz, default 200 kHz)",
    )
    c.add_argument("--all-modes", action="store_true", help="keep every elastic mode (no cutoff)")
    p.add_argument(
        "--no-residual-vectors",
        action="store_true",
        help="plain Craig-Bampton basis, without the inertia-relief and spin residual vectors",
    )
    p.add_argument(
        "--interface", choices=("rbe3", "rbe2"), help="multipoint constraint of the patches"
    )
    p.add_argument("--dofs", choices=("translations", "full"), help="DOFs per reference node")
    p.add_argument(
        "--guide-patches", type=int, metavar="N", help="angular patches of the guide surface"
    )
    add_cache_folder_argument(
        p, "--reduced-dir", "reduced-model cache folder", "$WORKBENCH_CACHE/reduced"
    )
    p.add_argument(
        "--export",
        metavar="DIR",
        default=None,
        help="also write the model for Exudyn's ObjectFFRFreducedOrder into DIR (docs/interop.md)",
    )
    add_json_argument(p)
    p.set_defaults(func=cmd_reduce)
