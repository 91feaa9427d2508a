"""``workbench mesh``: build (or reuse) the cage mesh (``--export``: also for viewing).

JSON keys: ``nodes``, ``elements``, ``volume_mm3``, ``mesh_file``, ``seconds``, ``cache_hit``,
``volume_error`` and, with ``--export``, ``export``.
"""

from __future__ import annotations

import argparse
import json
import time

from workbench.commands.options import add_json_argument, add_mesh_arguments, config_from_args


def cmd_mesh(args: argparse.Namespace) -> int:
    from workbench.mesh.cache import build_cage_mesh
    from workbench.mesh.export import EXPORT_SUFFIXES, export_mesh
    from workbench.storage import check_output_file

    cfg = config_from_args(args)
    if args.export:  # before meshing: a bad path must not cost the mesh
        check_output_file(args.export, "--export", EXPORT_SUFFIXES)
    t0 = time.perf_counter()
    mesh, hit = build_cage_mesh(
        cfg, cache_dir=args.cache_dir, progress=args.progress and not args.json
    )
    out = {
        "nodes": mesh.n_nodes,
        "elements": mesh.n_elements,
        "volume_mm3": mesh.volume() * 1e9,
        "mesh_file": mesh.meta.get("mesh_file"),
        "seconds": round(time.perf_counter() - t0, 3),
        "cache_hit": hit,
        "volume_error": mesh.meta.get("volume_error"),
    }
    if args.export:
        try:
            out["export"] = str(export_mesh(mesh, args.export))
        except OSError as err:  # the mesh itself is safe in the cache
            from workbench.errors import WorkbenchError
            from workbench.storage import os_error_line

            raise WorkbenchError(
                f"--export {args.export}: {os_error_line(err)}; the mesh is kept in"
                f" {mesh.meta.get('mesh_file')}"
            ) from None
    if args.json:
        print(json.dumps(out))
    else:
        state = "cache hit" if hit else "built"
        print(
            f"{out['nodes']} nodes, {out['elements']} tetrahedra, {out['volume_mm3']:.2f} mm^3"
            f" ({state} in {out['seconds']:.2f} s): {out['mesh_file']}"
        )
    return 0


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "mesh",
        help="build (or reuse) the cage mesh",
        description="Build the gmsh mesh of the cage with its cracks (cached).",
    )
    add_mesh_arguments(p)
    add_json_argument(p)
    p.add_argument("--progress", action="store_true", help="print stage lines while meshing")
    p.add_argument(
        "--export",
        metavar="FILE",
        default=None,
        help="also write the mesh for viewing (.vtu, .vtk, .xdmf; points in mm)",
    )
    p.set_defaults(func=cmd_mesh)
