"""``workbench simulate``: one dynamic run of the bearing (rigid or flexible cracked cage).

JSON keys (a stable interface): ``cage_speed_rpm`` (mean over the steady
window), ``cage_slip`` (1 - n_c / n_c,epicyclic), ``max_root_stress_mpa``
(null for a rigid cage), ``simulated_s``, ``wall_s``, ``steps``; also
``epicyclic_cage_speed_rpm``, ``orbit_regime``, ``orbit``, ``cage_motion`` (``class``,
``eccentricity_ratio``, ``whirl_to_cage`` and the measures behind them,
``dynamics.cage_motion``), ``method``,
``rigid_cage``, ``n_modes`` (of the basis), ``n_modes_integrated``, ``output``, ``config_hash``, and ``root_stress`` (null for a
rigid cage): ``{max_mpa, t_of_max_s, initial_mpa, samples, settle_s, revolutions,
per_revolution_max_mpa, median_per_revolution_max_mpa}``, from the root stress at every
accepted integrator step.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import time
from dataclasses import replace

from workbench.commands.options import (
    add_json_argument,
    add_mesh_arguments,
    add_no_progress_argument,
    config_from_args,
    with_option_name,
)
from workbench.errors import ConfigError

# the values of dynamics.method (config/dynamics.py), listed here so --help imports no stage;
# tests/test_dynamics_integrate_bdf_compiled.py holds the two lists equal
INTEGRATORS = ("bdf", "cvode", "bdf_compiled")


def _positive_seconds(name: str, value):
    if value is None:
        return None
    if not (math.isfinite(value) and value > 0):
        raise ConfigError(name, value, "must be a positive, finite number of seconds")
    return value


# DynamicsOptions field -> the simulate option that sets it (a refusal names what was typed)
_DYNAMICS_FIELDS = {
    "output_rate_hz": "--rate",
    "duration_s": "--duration",
    "warmup_s": "--warmup",
    "modal_damping_ratio": "--damping",
    "modes_cutoff_hz": "--modes-cutoff-hz",
    "method": "--method",
}
_DYNAMICS_OPTIONS = {f"dynamics.{f}": opt for f, opt in _DYNAMICS_FIELDS.items()}


def cmd_simulate(args: argparse.Namespace) -> int:
    from workbench.dynamics.quasistatic import check_operating_for_dynamics

    cfg = config_from_args(args)
    _positive_seconds("--duration", args.duration)
    dyn_changes = {
        f: getattr(args, opt[2:].replace("-", "_"))
        for f, opt in _DYNAMICS_FIELDS.items()
        if getattr(args, opt[2:].replace("-", "_")) is not None
    }
    if dyn_changes:
        cfg = replace(cfg, dynamics=replace(cfg.dynamics, **dyn_changes))
        try:
            cfg.validate()  # the whole case: a ramp or a statistic may depend on the duration
        except ConfigError as err:
            raise with_option_name(err, args, _DYNAMICS_OPTIONS) from None
    check_operating_for_dynamics(cfg)
    from workbench.dynamics.limits import check_simulation_size
    from workbench.storage import check_output_file

    check_simulation_size(cfg, rigid_cage=args.rigid_cage, n_modes=cfg.reduction.n_modes)
    if args.output:  # before the run: a bad path must not cost the simulation
        check_output_file(args.output, "--output", (".nc", ".nc4"))
    from workbench.dynamics.simulate import simulate
    from workbench.reduction.cache import reduced_cage_for_config

    progress = not (args.json or args.no_progress)
    t0 = time.perf_counter()
    mesh, reduced = (
        (None, None) if args.rigid_cage else reduced_cage_for_config(cfg, args.cache_dir, progress)
    )
    front_K = None
    if mesh is not None and mesh.crack_fronts:  # K along the front at every step
        from workbench.fracture.sif import front_K_functional

        front_K = front_K_functional(mesh, reduced, cfg.cage_material.E, cfg.cage_material.nu)
    res = simulate(
        cfg,
        reduced=reduced,
        front_K=front_K,
        duration_s=cfg.dynamics.duration_s,
        method=cfg.dynamics.method,
        progress=progress,
        rigid_cage=args.rigid_cage,
        output_rate_hz=cfg.dynamics.output_rate_hz,
    )
    wall = time.perf_counter() - t0
    res.attach_config(cfg)
    if args.output:
        from workbench.storage import save_or_rescue

        save_or_rescue(res.save, args.output, "--output")
    summary = res.summary()
    a = res.dataset.attrs
    out = {
        "cage_speed_rpm": summary["cage_speed_rpm"],
        "cage_slip": summary["cage_slip"],
        "max_root_stress_mpa": summary["max_root_stress_mpa"],
        "simulated_s": summary["simulated_s"],
        "wall_s": wall,
        "steps": int(a.get("steps", -1)),
        "epicyclic_cage_speed_rpm": summary["epicyclic_cage_speed_rpm"],
        "orbit_regime": summary["orbit_regime"],
        "orbit": summary["orbit"],
        "cage_motion": summary["cage_motion"],
        "method": str(a.get("method", cfg.dynamics.method)),
        "rigid_cage": bool(args.rigid_cage),
        "n_modes": int(res.dataset.sizes.get("mode", 0)),
        # the modes the integrator carried (the basis above may hold more, at zero)
        "n_modes_integrated": int(a.get("n_modes_integrated", res.dataset.sizes.get("mode", 0))),
        "output": str(args.output) if args.output else None,
        "config_hash": a.get("config_hash"),
        "root_stress": _root_stress_summary(res),
        "K": _K_summary(res),
    }
    if args.json:
        print(json.dumps(out))
        return 0
    slip = "n/a" if out["cage_slip"] is None else f"{100 * out['cage_slip']:.2f} %"
    stress = (
        "n/a (rigid cage)"
        if out["max_root_stress_mpa"] is None
        else f"{out['max_root_stress_mpa']:.2f} MPa"
    )
    print(
        f"cage speed {out['cage_speed_rpm']:.1f} r/min (epicyclic {out['epicyclic_cage_speed_rpm']:.1f}),"
        f" slip {slip}, orbit {out['orbit_regime']}, max root stress {stress}"
    )
    cm = out["cage_motion"]
    ecc, ratio = cm.get("eccentricity_ratio"), cm.get("whirl_to_cage")
    print(
        f"cage motion {cm['class']}"
        + ("" if ecc is None else f", eccentricity ratio {ecc:.3f}")
        + ("" if ratio is None else f", whirl/cage {ratio:.3f}")
    )
    print(
        f"simulated {out['simulated_s']:.4g} s in {wall:.1f} s wall, {out['steps']} steps ({out['method']})"
        + (f"; saved {args.output}" if args.output else "")
    )
    return 0


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "simulate",
        help="bearing dynamics with a rigid or flexible cracked cage",
        description="Simulate the bearing (default: the N1013 preset) and report cage speed, slip, orbit and"
        " crack-root stress. Units: seconds, r/min, MPa.",
    )
    add_mesh_arguments(p)
    p.add_argument(
        "--duration",
        type=float,
        metavar="S",
        help="simulated time (s); default dynamics.duration_s",
    )
    p.add_argument("--rigid-cage", action="store_true", help="rigid cage (no mesh, no modes)")
    p.add_argument(
        "--method",
        choices=INTEGRATORS,
        help="integrator (default dynamics.method)",
    )
    p.add_argument("--rate", type=float, metavar="HZ", help="output sampling rate (Hz)")
    p.add_argument(
        "--modes-cutoff-hz",
        type=float,
        metavar="F",
        help="integrate the cage modes below F Hz (the rest quasi-statically);"
        " default dynamics.modes_cutoff_hz",
    )
    p.add_argument(
        "--damping",
        type=float,
        metavar="ZETA",
        help="modal damping ratio of the cage modes; default dynamics.modal_damping_ratio",
    )
    p.add_argument(
        "--warmup",
        type=float,
        metavar="S",
        help="rigid-cage warm-up (s) before the flexible cage starts; default dynamics.warmup_s",
    )
    p.add_argument("--output", "-o", metavar="FILE.nc", help="save the result dataset (netCDF)")
    add_json_argument(p)
    add_no_progress_argument(p)
    p.set_defaults(func=cmd_simulate)


def _root_stress_summary(res):
    # the post stage's summaries (a command sits on top of every stage); imported here:
    # ``workbench simulate --help`` starts without the post stage (scipy)
    from workbench.post.history import root_stress_summary

    return root_stress_summary(res)


def _K_summary(res):
    from workbench.post.history import K_summary

    return K_summary(res)


if __name__ == "__main__":  # pragma: no cover
    from workbench.commands.run import run_registered

    sys.exit(run_registered([register], ["simulate", *sys.argv[1:]]))
