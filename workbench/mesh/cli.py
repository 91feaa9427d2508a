"""``workbench mesh``: build (or reuse) the cage mesh; shared mesh/crack options.

``add_mesh_arguments(parser)`` and ``config_from_args(args)`` are reused by the
commands that need a cage mesh (``workbench modes``, ``workbench reduce``, ...);
``add_cache_folder_argument`` by every command with a cache-folder option
(``--cache-dir``, ``workbench reduce --reduced-dir``, ``workbench cache --cache``).
"""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

from workbench.config.core import load_toml
from workbench.config.model import CRACK_LOCATIONS, WorkbenchConfig, n1013
from workbench.errors import ConfigError

_CRACK_OPTIONS = {  # CLI dest -> CrackSpec field
    "crack_depth": "depth_mm",
    "crack_angle": "angle_deg",
    "crack_width": "width_mm",
    "crack_location": "location",
    "crack_pocket": "pocket",
    "crack_corner": "corner",
}


def add_mesh_arguments(parser: argparse.ArgumentParser) -> None:
    """Options that define the cage, its crack and the mesh (units in the names)."""
    g = parser.add_argument_group("case, crack and mesh")
    g.add_argument(
        "config", nargs="?", default=None, help="case TOML file (default: the n1013 preset)"
    )
    g.add_argument(
        "--config", dest="config_file", metavar="FILE", default=None, help="case TOML file"
    )
    g.add_argument("--crack-depth", type=float, metavar="MM", help="crack depth (mm)")
    g.add_argument(
        "--crack-angle", type=float, metavar="DEG", help="crack angle from the beam normal (deg)"
    )
    g.add_argument(
        "--crack-width", type=float, metavar="MM", help="slot width (mm); 0 = sharp crack"
    )
    g.add_argument("--crack-location", choices=CRACK_LOCATIONS, help="side_beam or cross_beam")
    g.add_argument("--crack-pocket", type=int, metavar="J", help="pocket index 0..Z-1")
    g.add_argument("--crack-corner", type=int, metavar="C", help="pocket corner 0..3")
    g.add_argument("--no-crack", action="store_true", help="uncracked cage")
    g.add_argument("--size", type=float, metavar="MM", help="global element size (mm)")
    g.add_argument(
        "--front-size", type=float, metavar="MM", help="element size at the crack front (mm)"
    )
    add_cache_folder_argument(
        g, "--cache-dir", "mesh cache folder", "$WORKBENCH_CACHE/meshes or meshes/cache"
    )
    g.add_argument(
        "--force",
        action="store_true",
        help="run even when the size estimate exceeds this machine's memory",
    )


def add_cache_folder_argument(parser, flag: str, what: str, default: str) -> None:
    """The option ``flag DIR`` naming a cache folder; not given (None), the stage's default.

    The help reads ``"<what> (default <default>)"``; the folders and ``$WORKBENCH_CACHE``
    are those of ``workbench.mesh.cache`` (see ``workbench.caches``). ``parser`` is a
    parser or an argument group.
    """
    parser.add_argument(flag, default=None, metavar="DIR", help=f"{what} (default {default})")


def config_from_args(args: argparse.Namespace) -> WorkbenchConfig:
    """The validated case the options describe (preset or TOML, then overrides)."""
    if args.config and args.config_file:
        raise ConfigError(
            "--config", args.config_file, f"give the case file once (also got {args.config!r})"
        )
    path = args.config or args.config_file
    cfg = load_toml(WorkbenchConfig, path) if path else n1013()
    changes = {
        f: getattr(args, d) for d, f in _CRACK_OPTIONS.items() if getattr(args, d, None) is not None
    }
    if getattr(args, "no_crack", False):
        if changes:
            opt = "--" + next(d for d, f in _CRACK_OPTIONS.items() if f in changes).replace(
                "_", "-"
            )
            raise ConfigError(
                opt,
                changes[_CRACK_OPTIONS[opt[2:].replace("-", "_")]],
                "cannot be combined with --no-crack",
            )
        cfg = replace(cfg, cracks=[])
    elif changes:
        cfg = cfg.with_crack(**changes)
    mesh_changes = {}
    if getattr(args, "size", None) is not None:
        mesh_changes["size_mm"] = args.size
    if getattr(args, "front_size", None) is not None:
        mesh_changes["crack_front_size_mm"] = args.front_size
    if mesh_changes:
        cfg = replace(cfg, mesh=replace(cfg.mesh, **mesh_changes))
    try:
        return cfg.validate()
    except ConfigError as err:
        raise _with_option_name(err, args) from None


def _with_option_name(err: ConfigError, args) -> ConfigError:
    """The error with the command-line option that set the offending field, if one did."""
    options = {f"cracks[0].{f}": "--" + d.replace("_", "-") for d, f in _CRACK_OPTIONS.items()}
    options.update({"mesh.size_mm": "--size", "mesh.crack_front_size_mm": "--front-size"})
    opt = options.get(err.field)
    if opt is None or getattr(args, opt[2:].replace("-", "_"), None) is None:
        return err
    return ConfigError(f"{opt} ({err.field})", err.value, err.limit)


EXPORT_SUFFIXES = (".vtu", ".vtk", ".xdmf")


def cmd_mesh(args: argparse.Namespace) -> int:
    from workbench.mesh.cache import build_cage_mesh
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


def export_mesh(mesh, path) -> Path:
    """Write the mesh for viewing (meshio, format from the extension: .vtu, .vtk, .xdmf, ...).

    Blocks: the tetrahedra (group 0) and one triangle block per facet set
    (group k, in sorted name order); cell data ``group`` holds the number, and
    the file's field data ``group_names`` is not portable, so the names are
    listed in the same order in ``<file>.groups.json``. Points in mm.
    """
    import os

    import meshio

    from workbench.storage import atomic_write_text

    path = Path(path)
    names = sorted(mesh.facet_sets)
    cells = [("tetra", mesh.tets)] + [("triangle", mesh.facet_sets[n]) for n in names]
    group = [np.zeros(len(mesh.tets), dtype=np.int32)]
    group += [np.full(len(mesh.facet_sets[n]), k + 1, dtype=np.int32) for k, n in enumerate(names)]
    m = meshio.Mesh(mesh.points * 1e3, cells, cell_data={"group": group})
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.stem}.tmp{path.suffix}")
    try:
        meshio.write(tmp, m)
        os.replace(tmp, path)
    finally:
        if tmp.exists():
            tmp.unlink()
    atomic_write_text(path.with_name(path.name + ".groups.json"), json.dumps(["cage", *names]))
    return path


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "mesh",
        help="build (or reuse) the cage mesh",
        description="Build the gmsh mesh of the cage with its cracks (cached).",
    )
    add_mesh_arguments(p)
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.add_argument("--progress", action="store_true", help="print stage lines while meshing")
    p.add_argument(
        "--export",
        metavar="FILE",
        default=None,
        help="also write the mesh for viewing (.vtu, .vtk, .xdmf; points in mm)",
    )
    p.set_defaults(func=cmd_mesh)
