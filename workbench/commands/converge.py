"""``workbench converge``: the convergence protocol of the crack-loading statistic.

The protocol is ``workbench.study.convergence`` (refinements, criterion, the JSON written to
``--output``, a stable interface); this command reads its options (a ``--protocol`` TOML, then
the command line), builds the case's reduced cage (``reduction.cache.reduced_cage_for_config``)
and prints the table.
"""

from __future__ import annotations

import argparse
import json
from dataclasses import replace

from workbench.commands.options import add_json_argument, add_mesh_arguments, config_from_args
from workbench.errors import ConfigError


def _options_from_args(args):
    from workbench.study.convergence import ProtocolOptions, load_protocol

    opts, case = load_protocol(args.protocol) if args.protocol else (ProtocolOptions(), {})
    if case.get("config") and not (args.config or args.config_file):
        args.config = case["config"]
    if case.get("size_mm") and args.size is None:
        args.size = float(case["size_mm"])
    changes = {
        k: v
        for k, v in {
            "statistic": args.statistic,
            "measure": args.measure,
            "tolerance": args.tolerance,
            "max_refinements": args.max_refinements,
            "rtol": args.rtol,
            "duration_s": args.duration,
            "modes_cutoff_hz": args.modes_cutoff_hz,
            "settle_s": args.settle,
            "n_boot": args.n_boot,
            "seed": args.seed,
        }.items()
        if v is not None
    }
    return replace(opts, **changes).validate()


def cmd_converge(args: argparse.Namespace) -> int:
    from workbench.dynamics.quasistatic import check_operating_for_dynamics
    from workbench.reduction.cache import reduced_cage_for_config
    from workbench.storage import atomic_write_text
    from workbench.study import convergence as conv

    opts = _options_from_args(args)
    cfg = config_from_args(args)
    if args.warmup is not None:
        cfg = replace(cfg, dynamics=replace(cfg.dynamics, warmup_s=float(args.warmup)))
        try:
            cfg.validate()
        except ConfigError as err:
            if err.field != "dynamics.warmup_s":
                raise
            raise ConfigError(f"--warmup ({err.field})", err.value, err.limit) from None
    if not cfg.cracks:
        raise ConfigError("--no-crack", True, "the protocol converges the crack-root stress")
    check_operating_for_dynamics(cfg)
    from workbench.dynamics.limits import check_simulation_size
    from workbench.storage import check_output_file, save_or_rescue

    # before the work: the output path (a bad one cost four simulations, issue 21) and the
    # run-time guard at the protocol's starting duration
    check_output_file(args.output, "--output", (".json",))
    if opts.duration_s:
        start = replace(cfg, dynamics=replace(cfg.dynamics, duration_s=float(opts.duration_s)))
    else:
        start = cfg
    check_simulation_size(start, rigid_cage=False, n_modes=cfg.reduction.n_modes)
    _, reduced = reduced_cage_for_config(cfg, args.cache_dir, progress=False)
    defaults = conv.ProtocolSettings(
        rtol=opts.rtol or float(cfg.dynamics.rtol),
        duration_s=opts.duration_s or float(cfg.dynamics.duration_s),
        modes_cutoff_hz=opts.modes_cutoff_hz or conv.default_cutoff_hz(cfg, reduced),
        settle_s=None if opts.settle_s < 0 else float(opts.settle_s),
    )
    record: dict = {}
    log = None if args.json else (lambda msg: print(msg, flush=True))
    result = conv.run_protocol(
        conv.simulate_runner(cfg, reduced, record),
        defaults,
        opts.statistic,
        opts.measure,
        opts.tolerance,
        opts.max_refinements,
        opts.n_boot,
        opts.seed,
        log=log,
    )
    result.history_source = record.get("history_source", "")
    if result.history_source == "dense_history":
        result.notes.append(
            "statistics from the dense output history (the result had no per-step record);"
            " opening stress = max principal stress"
        )
    out = result.as_dict()
    out["case"] = {"mesh_size_mm": float(cfg.mesh.size_mm), "config_hash": _hash(cfg)}
    text = json.dumps(out, indent=2, allow_nan=False)
    save_or_rescue(lambda path: atomic_write_text(path, text), args.output, "--output")
    if args.json:
        print(json.dumps(out))
    else:
        print(result.table())
        print(f"wrote {args.output}")
    return 0


def _hash(cfg) -> str:
    try:
        from workbench.config import config_hash

        return config_hash(cfg)
    except Exception:  # pragma: no cover - informative only
        return ""


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "converge",
        help="convergence protocol of the crack-loading statistic (rtol, duration, mode cutoff)",
        description="Refine the integrator tolerance (x0.1), the duration (x2) and the mode cutoff"
        " (x1.5) one at a time from the defaults; a setting is converged when a refinement moves"
        " the statistic by less than its 95 % CI or 5 %. Prints a table, writes convergence.json.",
    )
    add_mesh_arguments(p)
    g = p.add_argument_group("protocol")
    g.add_argument("--protocol", metavar="FILE.toml", help="protocol TOML ([convergence], [case])")
    g.add_argument("--statistic", help="median_per_revolution_max (default), p99.9, ...")
    g.add_argument("--measure", help="von_mises (default), max_principal, opening")
    g.add_argument("--tolerance", type=float, help="relative change accepted (default 0.05)")
    g.add_argument("--max-refinements", type=int, help="refinements per setting (default 2)")
    g.add_argument("--rtol", type=float, help="starting integrator rtol (default dynamics.rtol)")
    g.add_argument("--duration", type=float, metavar="S", help="starting duration (s)")
    g.add_argument("--modes-cutoff-hz", type=float, metavar="HZ", help="starting mode cutoff")
    g.add_argument("--settle", type=float, metavar="S", help="settle time (s); default the run's")
    g.add_argument("--warmup", type=float, metavar="S", help="rigid warm-up (s), dynamics.warmup_s")
    g.add_argument("--n-boot", type=int, help="bootstrap resamples (default 2000)")
    g.add_argument("--seed", type=int, help="bootstrap seed (default 0)")
    p.add_argument("--output", "-o", default="convergence.json", help="JSON file written")
    add_json_argument(p)
    p.set_defaults(func=cmd_converge)
