"""Benchmark of the bearing dynamics: simulated seconds per wall second, against a named baseline.

Baseline (measured in the same run, same model, same start, same rtol/atol,
same simulated interval, BLAS limited to one thread for both):
scipy ``solve_ivp(method="BDF")`` with its default dense finite-difference
Jacobian (MEASURED.md: such a baseline simulated 2 ms in ~10 s). With the
default multi-threaded OpenBLAS on a loaded 2-core machine scipy's 164 x 164
``lu_factor`` alone took 0.23 s per call (30x slower), which would flatter the
ratio; ``integrate`` limits BLAS to one thread itself.

Workbench, both with the numba-compiled right-hand side and Jacobian
(``workbench.dynamics.compiled``), for the rigid cage and for the flexible cage (a real
ReducedCage from ``--reduced FILE.npz``, else the synthetic thin-ring cage with 20 modes):

* ``cvode``: SUNDIALS CVODE (scikit-sundae, BDF orders 1-5, Newton, dense LU), stepped
  one internal step at a time from Python;
* ``bdf_compiled``: scipy's BDF algorithm in numba (``workbench.dynamics.integrators.
  bdf_kernel``), the step loop and the kernels compiled, back in Python per batch.

Every workbench figure is the median of ``--repeat`` runs (default 3), the two methods
alternating; the kernels are compiled (or loaded from numba's cache) before any clock.
``--quick-case`` instead times ``simulate`` of the quick study's case (1.5 mm mesh, 12 modes,
40 ms rigid warm-up + 75 ms flexible, the README's main job's deepest crack) with each
method, reduced cage from the cache (built on the first call).

    .venv/bin/python studies/benchmarks/bench_dynamics.py [--baseline-ms 10] [--ms 100]
        [--flexible-ms 100] [--reduced FILE] [--modes 20] [--repeat 3]
    .venv/bin/python studies/benchmarks/bench_dynamics.py --quick-case [--repeat 3]
    .venv/bin/python studies/benchmarks/bench_dynamics.py --root-stress 30 50000hz
        [--size 1.5] [--root-ms 5]      (per-step root-stress cost, mode bases)
    .venv/bin/python studies/benchmarks/bench_dynamics.py --root-stress 30@25 default@250 \
        --size 0.5                      (issue 11: 0.25 s at the paper mesh vs 25 ms, 30 modes)

Prints one line per case and the ratios. Run it alone: the numbers are wall
times on whatever else the machine is doing.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np


def _model(cfg, reduced=None):
    from workbench.dynamics.flexible import cage_body_from_reduced
    from workbench.dynamics.model import BearingModel

    cage = cage_body_from_reduced(reduced, cfg.cage.pocket_walls) if reduced is not None else None
    return BearingModel.from_config(cfg, cage=cage)


def run_baseline(model, y0, T, rtol, atol):
    from scipy.integrate import solve_ivp
    from threadpoolctl import threadpool_limits

    t0 = time.perf_counter()
    with threadpool_limits(limits=1, user_api="blas"):  # one core, as the workbench run
        sol = solve_ivp(model.rhs, (0.0, T), y0, method="BDF", rtol=rtol, atol=atol)
    wall = time.perf_counter() - t0
    if not sol.success:
        raise RuntimeError(sol.message)
    return wall, sol.t.size - 1, sol.nfev, sol.y[:, -1]


METHODS = ("cvode", "bdf_compiled")


def run_workbench(model, y0, T, rtol, atol, method="cvode"):
    from workbench.dynamics.integrate import integrate

    res = integrate(model, y0, (0.0, T), method=method, rtol=rtol, atol=atol)
    return res.wall_s, res.nsteps, res.nfev, res.y[-1]


def run_both(model, y0, T, rtol, atol, repeat):
    """{method: (median wall, steps, f-evals, final state)}, the methods alternating."""
    walls = {m: [] for m in METHODS}
    last = {}
    for _ in range(repeat):
        for m in METHODS:
            w, n, f, y = run_workbench(model, y0, T, rtol, atol, m)
            walls[m].append(w)
            last[m] = (n, f, y)
    return {m: (float(np.median(walls[m])), *last[m]) for m in METHODS}


def run_quick_case(repeat: int) -> None:
    """``simulate`` of the quick study's deepest-crack case with each method (wall, steps)."""
    import dataclasses

    from workbench.dynamics.simulate import simulate
    from workbench.reduction.cache import reduced_cage_for_config
    from workbench.study.study import load_study

    study = load_study(Path(__file__).resolve().parents[1] / "crack_depth.toml", quick=True)
    cfg = study.cases[-1].config  # 1.88 mm
    t0 = time.perf_counter()
    _, red = reduced_cage_for_config(cfg)
    print(f"quick case: reduced cage {red.n_modes} modes in {time.perf_counter() - t0:.1f} s")
    out = {m: [] for m in METHODS}
    for _ in range(repeat):
        for m in METHODS:
            c = dataclasses.replace(cfg, dynamics=dataclasses.replace(cfg.dynamics, method=m))
            t0 = time.perf_counter()
            res = simulate(c, reduced=red, progress=False)
            a = res.dataset.attrs
            out[m].append((time.perf_counter() - t0, float(a["wall_s"]), int(a["steps"])))
    for m in METHODS:
        tot, wall, steps = (float(np.median([r[i] for r in out[m]])) for i in range(3))
        print(
            f"quick case {m:>12}: simulate {tot:6.1f} s, flexible integration {wall:6.1f} s"
            f" ({steps:.0f} steps)"
        )
    tc, tb = (float(np.median([r[0] for r in out[m]])) for m in METHODS)
    wc, wb = (float(np.median([r[1] for r in out[m]])) for m in METHODS)
    print(
        f"SUMMARY quick_case simulate cvode/bdf_compiled x{tc / tb:.2f}, integration x{wc / wb:.2f}"
    )


def run_root_stress(size_mm: float, T: float, bases: list[str]) -> None:
    """Cost of the per-step crack-root stress and of the mode basis, one ``simulate`` per basis.

    The flexible cage of the N1013 preset at mesh size ``size_mm`` (mesh, FE and reduction
    from their caches), ``T`` simulated seconds from the quasi-static start; each basis is
    ``"N"`` (the lowest N modes), ``"<F>hz"`` (the modes below F Hz; the rest
    quasi-statically) or ``"default"`` (``cfg.dynamics``), each optionally ``@MS`` (its own
    simulated milliseconds; the first basis is the named baseline of the ratios). Prints the
    integration wall time, the part of it spent in the per-step root-stress evaluation
    (``root_stress_wall_s`` less the first step's set-up ``setup_s``, which ``integrate``
    runs before its clock starts), steps, full and partial evaluations of the root region and
    the running maximum, and the ratio of each basis's wall time to the first's.
    """
    import dataclasses

    import workbench.dynamics.root_stress as rs
    from workbench.config import n1013
    from workbench.dynamics.simulate import simulate
    from workbench.reduction.cache import reduced_cage_for_config

    cfg = n1013()
    cfg = dataclasses.replace(cfg, mesh=dataclasses.replace(cfg.mesh, size_mm=size_mm))
    _, red = reduced_cage_for_config(cfg)
    print(
        f"N1013 flexible cage, mesh {size_mm} mm: {red.n_modes} modes up to"
        f" {red.frequencies_hz[-1] / 1e3:.0f} kHz, {red.root_stress_modes.shape[0]} root elements"
    )
    made = []
    init = rs.RootStressRecorder.__init__

    def record(self, *a, **k):
        init(self, *a, **k)
        made.append(self)

    rs.RootStressRecorder.__init__ = record
    first = None
    out = []
    for basis in bases:
        basis, _, ms = basis.partition("@")
        T_b = float(ms) * 1e-3 if ms else T
        if basis == "default":  # cfg.dynamics: modes_cutoff_hz if > 0, else max_modes
            kw = {}
        elif basis.endswith("hz"):
            kw = {"max_hz": float(basis[:-2])}
        else:
            kw = {"n_modes": int(basis)}
        t_start = time.perf_counter()
        res = simulate(cfg, reduced=red, duration_s=T_b, progress=False, **kw)
        total = time.perf_counter() - t_start
        a, rec = res.dataset.attrs, made[-1]
        wall, stress = float(a["wall_s"]), float(a["root_stress_wall_s"])
        per_s = wall / T_b
        first = first or per_s
        k = rec.operator.n_elements if rec.operator is not None else 0
        setup = float(getattr(rec, "setup_s", 0.0))
        groups = f" ({rec.group_evaluations} groups)" if hasattr(rec, "group_evaluations") else ""
        front = rec.front.size if rec.front is not None else k
        print(
            f"basis {basis:>8} ({rec.operator.n_modes if rec.operator else '?'} modes):"
            f" {T_b * 1e3:g} ms in {wall:6.1f} s integration, {total:6.1f} s whole simulate"
            f" ({a['steps']} steps; wall per simulated s x{per_s / first:.2f} of the first);"
            f" root stress {stress - setup:6.2f} s at the steps ="
            f" {100 * (stress - setup) / wall:.1f} % of the integration, + {setup:.2f} s at the"
            f" first step (before the integration's clock starts;"
            f" {rec.n_candidates} candidates among {front} front elements of {k},"
            f" {rec.full_evaluations} full / {rec.partial_evaluations} partial evaluations"
            f"{groups}, {rec.off_front_maxima} steps with the maximum off the candidates);"
            f" max {rec.max_pa * 1e-6:.2f} MPa at {rec.t_of_max_s * 1e3:.3f} ms",
            flush=True,
        )
        out.append((basis, T_b, wall, total, stress))
    rs.RootStressRecorder.__init__ = init
    if len(out) > 1:
        (b0, T0, w0, tot0, _), (b1, T1, w1, tot1, _) = out[0], out[-1]
        print(
            f"SUMMARY baseline {b0} {T0 * 1e3:g} ms: {w0:.1f} s integration ({tot0:.1f} s"
            f" simulate); {b1} {T1 * 1e3:g} ms: {w1:.1f} s integration ({tot1:.1f} s simulate);"
            f" wall ratio x{w1 / w0:.2f} for x{T1 / T0:g} the simulated time"
            f" (per simulated second x{(w1 / T1) / (w0 / T0):.2f})"
        )
    return out


def main(argv=None) -> None:
    from workbench.config import n1013
    from workbench.testing import SyntheticRingCage

    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--root-stress",
        nargs="+",
        metavar="BASIS",
        help="per-step root-stress cost instead: bases 'N', '<F>hz' or 'default', each with an"
        " optional '@MS' (e.g. 30@25 default@250)",
    )
    ap.add_argument("--size", type=float, default=1.5, help="mesh size (mm), --root-stress")
    ap.add_argument("--root-ms", type=float, default=5.0, help="simulated ms, --root-stress")
    ap.add_argument("--baseline-ms", type=float, default=10.0, help="simulated ms of the baseline")
    ap.add_argument("--ms", type=float, default=100.0, help="simulated ms, rigid cage")
    ap.add_argument("--flexible-ms", type=float, default=100.0, help="simulated ms, flexible cage")
    ap.add_argument(
        "--reduced", default=None, help="ReducedCage NPZ (default: synthetic ring, --modes)"
    )
    ap.add_argument("--modes", type=int, default=20)
    ap.add_argument("--repeat", type=int, default=3, help="runs per workbench figure (median)")
    ap.add_argument(
        "--quick-case", action="store_true", help="time the quick study case's simulate instead"
    )
    args = ap.parse_args(argv)
    if args.root_stress:
        run_root_stress(args.size, args.root_ms * 1e-3, args.root_stress)
        return
    if args.quick_case:
        run_quick_case(args.repeat)
        return

    cfg = n1013()
    opts = cfg.dynamics
    t0 = time.perf_counter()
    rigid = _model(cfg)
    y0, _ = rigid.quasi_static_state()
    atol = rigid.atol_from_options(opts)
    rtol = opts.rtol
    for m in METHODS:  # compile (or load from numba's cache) before timing
        run_workbench(rigid, y0, 1e-5, rtol, atol, m)
    print(f"model build + numba kernels compile/load: {time.perf_counter() - t0:.1f} s")
    # the baseline runs on the numpy reference right-hand side (BearingModel.evaluate)
    base_model = _model(cfg)
    base_model.use_compiled = False
    base_model.refresh()
    print(
        f"N1013, 3000 N, 6000 r/min, rtol {rtol:g}, atol {opts.atol_displacement_m:g} m; "
        f"{rigid.layout.size} states (rigid)"
    )

    wb, nb, fb, yb = run_baseline(base_model, y0, args.baseline_ms * 1e-3, rtol, atol)
    base_rate = args.baseline_ms * 1e-3 / wb
    print(
        f"baseline  scipy solve_ivp BDF, FD Jacobian, rigid : {args.baseline_ms:g} ms in {wb:7.2f} s "
        f"({nb} steps, {fb} f-evals) -> {base_rate:.2e} sim-s/wall-s"
    )
    lay = rigid.layout
    summary = {}
    short = run_both(rigid, y0, args.baseline_ms * 1e-3, rtol, atol, args.repeat)
    for m, (w1, n1, f1, y1) in short.items():
        dw = abs(y1[lay.vel("cage")][2] - yb[lay.vel("cage")][2]) / abs(yb[lay.vel("cage")][2])
        print(
            f"workbench {m:>12}, rigid: {args.baseline_ms:g} ms in {w1:7.3f} s ({n1} steps, "
            f"{f1} f-evals) -> ratio {wb / w1:.1f}x  (cage speed differs {dw:.1e} from the baseline)"
        )
        summary[f"rigid_{args.baseline_ms:g}ms_{m}"] = wb / w1
    long = run_both(rigid, y0, args.ms * 1e-3, rtol, atol, args.repeat)
    for m, (w2, n2, _, _) in long.items():
        rate_r = args.ms * 1e-3 / w2
        print(
            f"workbench {m:>12}, rigid: {args.ms:g} ms in {w2:7.2f} s ({n2} steps) "
            f"-> {rate_r:.2e} sim-s/wall-s = {rate_r / base_rate:.1f}x baseline"
        )
        summary[f"rigid_{args.ms:g}ms_{m}"] = rate_r / base_rate

    if args.reduced:
        from workbench.reduction.reduced import ReducedCage

        red = ReducedCage.load(args.reduced).select(count=args.modes)
        label = f"ReducedCage {args.reduced} ({red.n_modes} modes)"
    else:
        red = SyntheticRingCage(cfg, n_pairs=(args.modes + 1) // 2).select(count=args.modes)
        label = f"synthetic ring cage ({red.n_modes} modes)"
    flex = _model(cfg, red)
    yf, _ = flex.quasi_static_state()
    af = flex.atol_from_options(opts)
    for m in METHODS:
        run_workbench(flex, yf, 1e-5, rtol, af, m)
    fl = run_both(flex, yf, args.flexible_ms * 1e-3, rtol, af, args.repeat)
    for m, (w3, n3, _, _) in fl.items():
        rate_f = args.flexible_ms * 1e-3 / w3
        print(
            f"workbench {m:>12}, flexible cage, {label}: {args.flexible_ms:g} ms in {w3:7.2f} s"
            f" ({n3} steps) -> {rate_f:.2e} sim-s/wall-s = {rate_f / base_rate:.1f}x baseline;"
            f" 0.1 s would take ~{0.1 / rate_f:.1f} s"
        )
        summary[f"flexible_{m}"] = rate_f / base_rate
    print(
        "SUMMARY "
        + " ".join(f"{k}={v:.1f}" for k, v in summary.items())
        + f" n_states_flexible={flex.layout.size}"
    )


if __name__ == "__main__":
    main()
