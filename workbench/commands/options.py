"""The options several commands share, and the case they describe.

- ``add_mesh_arguments(parser)``: the case (preset or TOML), crack and mesh options, the mesh
  ``--cache-dir`` and ``--force`` (``workbench mesh``, ``modes``, ``reduce``, ``simulate``,
  ``converge``, ``grow cage``); ``config_from_args(args)``: the validated case they describe.
- ``add_cache_folder_argument``: an option naming a cache folder (``--cache-dir``,
  ``workbench reduce --reduced-dir``, ``workbench cache --cache``).
- ``add_json_argument``, ``add_no_progress_argument``, ``add_force_argument``: the flags of the
  same name, with their usual help (a command may give its own help line).

Only argparse is imported at the top (``CMD --help`` starts at once; ``study``, ``verify`` and
``config`` take only the flags); the configuration stage when the case options are used.
"""

from __future__ import annotations

import argparse
from dataclasses import replace

from workbench.errors import ConfigError

_CRACK_OPTIONS = {  # CLI dest -> CrackSpec field
    "crack_depth": "depth_mm",
    "crack_angle": "angle_deg",
    "crack_width": "width_mm",
    "crack_location": "location",
    "crack_pocket": "pocket",
    "crack_corner": "corner",
}

JSON_HELP = "print one JSON object"
FORCE_HELP = "run even when the size estimate exceeds this machine's memory"


def add_json_argument(parser, help: str = JSON_HELP) -> None:
    """``--json``: print the result as JSON (the keys are the command's public interface)."""
    parser.add_argument("--json", action="store_true", help=help)


def add_no_progress_argument(parser, help: str = "no progress bar") -> None:
    """``--no-progress``: no progress bar or progress lines."""
    parser.add_argument("--no-progress", action="store_true", help=help)


def add_force_argument(parser, help: str = FORCE_HELP) -> None:
    """``--force``: let the size guards through (``workbench.commands.run`` sets
    ``WORKBENCH_FORCE=1`` for the command, worker processes included)."""
    parser.add_argument("--force", action="store_true", help=help)


def add_mesh_arguments(parser: argparse.ArgumentParser) -> None:
    """Options that define the cage, its crack and the mesh (units in the names)."""
    from workbench.config.model import CRACK_LOCATIONS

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
    add_force_argument(g)


def add_cache_folder_argument(parser, flag: str, what: str, default: str) -> None:
    """The option ``flag DIR`` naming a cache folder; not given (None), the stage's default.

    The help reads ``"<what> (default <default>)"``; the folders and ``$WORKBENCH_CACHE``
    are those of ``workbench.mesh.cache`` (see ``workbench.storage.caches``). ``parser`` is a
    parser or an argument group.
    """
    parser.add_argument(flag, default=None, metavar="DIR", help=f"{what} (default {default})")


def config_from_args(args: argparse.Namespace):
    """The validated ``WorkbenchConfig`` the options describe (preset or TOML, then overrides)."""
    from workbench.config.core import load_toml
    from workbench.config.model import WorkbenchConfig, n1013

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
        raise with_option_name(err, args) from None


def with_option_name(err: ConfigError, args, options: dict[str, str] | None = None) -> ConfigError:
    """The error with the command-line option that set the offending field, if one did.

    ``options``: {config field: option}, by default the crack and mesh options of
    ``add_mesh_arguments``; a command adds its own (``workbench simulate``: the dynamics
    options)."""
    if options is None:
        options = {f"cracks[0].{f}": "--" + d.replace("_", "-") for d, f in _CRACK_OPTIONS.items()}
        options.update({"mesh.size_mm": "--size", "mesh.crack_front_size_mm": "--front-size"})
    opt = options.get(err.field)
    if opt is None or getattr(args, opt[2:].replace("-", "_"), None) is None:
        return err
    return ConfigError(f"{opt} ({err.field})", err.value, err.limit)
