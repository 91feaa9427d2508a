"""``workbench modes``: free-free natural frequencies of the (cracked) cage mesh."""

from __future__ import annotations

import argparse
import json
import math
import sys
import time

from workbench.commands.options import add_json_argument, add_mesh_arguments, config_from_args
from workbench.errors import ConfigError


def cmd_modes(args: argparse.Namespace) -> int:
    from workbench.fe.model import FEModel
    from workbench.mesh.cache import build_cage_mesh

    count = args.count
    if isinstance(count, bool) or not isinstance(count, int) or not 1 <= count <= 500:
        raise ConfigError("--count", count, "must be an integer in [1, 500]")
    sigma = args.sigma
    if sigma is not None and not (math.isfinite(sigma) and sigma < 0):
        # shift-invert returns the modes nearest sigma: only a negative shift makes them the lowest
        raise ConfigError(
            "--sigma",
            sigma,
            "must be a negative finite shift in (rad/s)^2 (shift-invert returns the modes nearest"
            " the shift: a positive one lists modes near it as the lowest)",
        )
    rigid = args.rigid_below_hz
    if not (math.isfinite(rigid) and rigid > 0):
        raise ConfigError("--rigid-below-hz", rigid, "must be a positive finite frequency (Hz)")
    cfg = config_from_args(args)
    t0 = time.perf_counter()
    mesh, hit = build_cage_mesh(cfg, cache_dir=args.cache_dir)
    t1 = time.perf_counter()
    fe = FEModel(mesh, cfg.cage_material)
    freqs, _ = fe.modes(count, sigma=args.sigma)
    t2 = time.perf_counter()
    n_rigid = int((freqs < args.rigid_below_hz).sum())
    if n_rigid != min(6, count):
        print(
            f"workbench modes: warning: {n_rigid} modes below --rigid-below-hz"
            f" {args.rigid_below_hz} Hz; a free cage has 6 rigid-body modes (lowest frequencies:"
            f" {', '.join(f'{f:.3g}' for f in freqs[:7])} Hz)",
            file=sys.stderr,
        )
    out = {
        "frequencies_hz": [float(f) for f in freqs],
        "n_rigid": int((freqs < args.rigid_below_hz).sum()),
        "nodes": mesh.n_nodes,
        "elements": mesh.n_elements,
        "dofs": fe.n_dofs,
        "mass_kg": fe.total_mass(),
        "mesh_file": mesh.meta.get("mesh_file"),
        "cache_hit": hit,
        "mesh_seconds": round(t1 - t0, 3),
        "modes_seconds": round(t2 - t1, 3),
    }
    if args.json:
        print(json.dumps(out))
        return 0
    state = "cache hit" if hit else "built"
    print(
        f"{mesh.n_nodes} nodes, {mesh.n_elements} tetrahedra ({state}), {fe.n_dofs} DOFs,"
        f" mass {out['mass_kg'] * 1e3:.2f} g; {count} modes in {out['modes_seconds']:.1f} s"
    )
    for i, f in enumerate(freqs):
        kind = "rigid" if f < args.rigid_below_hz else ""
        print(f"  {i + 1:3d}  {f:12.2f} Hz  {kind}")
    return 0


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "modes",
        help="free-free natural frequencies of the cage",
        description="Free-free natural frequencies of the cage mesh (rigid-body modes included, ascending),"
        " by shift-invert Lanczos on the P1 stiffness and consistent mass.",
    )
    add_mesh_arguments(p)
    p.add_argument(
        "--count",
        type=int,
        default=12,
        metavar="N",
        help="number of modes including the six rigid-body modes (default 12)",
    )
    p.add_argument(
        "--sigma",
        type=float,
        default=None,
        metavar="RAD2_S2",
        help="shift (rad/s)^2, negative; default -1e-8 mean(diag K)/mean(diag M)",
    )
    p.add_argument(
        "--rigid-below-hz",
        type=float,
        default=1.0,
        metavar="HZ",
        help="frequency below which a mode is counted as rigid (default 1 Hz)",
    )
    add_json_argument(p)
    p.set_defaults(func=cmd_modes)
