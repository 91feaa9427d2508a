"""Benchmark: the cost of K along the crack front at every accepted step (issue 19: <= 15 %).

Baseline, measured in the same run: the same flexible-cage integration (the quick depth
study's 1.88 mm case, its mesh, reduction and dynamics settings) WITHOUT the K history.
Then with it (``simulate(front_K=...)``: the fracture stage's displacement-extrapolation
functional restricted to the reduced cage's recovery nodes, one (3 n_stations x m) matrix
applied to the reduced state at every step inside the batched compiled recorder).

Prints, for both runs: the integration wall time, the steps, the recorder's own time, and
the ratio (with - without) / without of the integration wall time; and the per-step cost
of the functional alone (its matrix-vector product, timed over the run's steps) against the
integration's wall time per step. The last is the number to quote: the two whole runs differ
by noise on a shared machine.

    python studies/benchmarks/bench_k_history.py [--ms 25] [--case 3]
"""

from __future__ import annotations

import argparse
import time
from dataclasses import replace
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--ms", type=float, default=25.0, help="flexible integration (ms)")
    ap.add_argument("--case", type=int, default=3, help="case of the quick depth study")
    args = ap.parse_args(argv)

    from workbench.dynamics.simulate import simulate
    from workbench.fracture.sif import front_K_functional
    from workbench.reduction.cache import reduced_cage_for_config
    from workbench.study import load_study

    study = load_study(ROOT / "studies" / "crack_depth.toml", quick=True)
    cfg = study.cases[args.case].config
    cfg = replace(cfg, dynamics=replace(cfg.dynamics, warmup_s=0.005))
    mesh, reduced = reduced_cage_for_config(cfg)
    t0 = time.perf_counter()
    fk = front_K_functional(mesh, reduced, cfg.cage_material.E, cfg.cage_material.nu)
    build = time.perf_counter() - t0
    rows = []
    for label, front_K in (("without K (baseline)", None), ("with K", fk), ("without K", None)):
        res = simulate(
            cfg, reduced=reduced, duration_s=args.ms * 1e-3, progress=False, front_K=front_K
        )
        a = res.dataset.attrs
        rows.append((label, float(a["wall_s"]), int(a["steps"]), float(a["root_stress_wall_s"])))
        print(
            f"{label:22s} integration {a['wall_s']:.2f} s, {a['steps']} steps,"
            f" recorder {a['root_stress_wall_s']:.3f} s"
        )
        if front_K is not None:
            steps = res.front_K_steps.K_I_pa.shape[0]
    base = 0.5 * (rows[0][1] + rows[2][1])
    print(f"K operator built in {build:.3f} s ({fk[0].shape[0]} rows over {fk[0].shape[1]} DOFs)")
    print(f"whole-run ratio (with - without) / without: {(rows[1][1] - base) / base:+.1%} (noise)")
    # the functional alone: the recorder's compiled product per step (functional_row), on
    # dense states (an upper bound: a wall out of contact has zero forces and is skipped)
    from workbench.dynamics.root_stress_kernel import functional_row

    kept = reduced.select(count=min(cfg.dynamics.max_modes, reduced.n_modes))
    C = np.ascontiguousarray((fk[0] @ kept.recovery_operator()).T)  # (m, mk)
    x = np.random.default_rng(0).normal(size=C.shape[0])
    out = np.empty(C.shape[1])
    functional_row(x, C, out)  # compiled
    n = 20000
    t0 = time.perf_counter()
    for _ in range(n):
        functional_row(x, C, out)
    per_step = (time.perf_counter() - t0) / n
    per_int = rows[1][1] / rows[1][2]
    print(
        f"functional per step {per_step * 1e6:.2f} us ({C.shape[1]} K values over {C.shape[0]}"
        f" state entries, dense) against {per_int * 1e6:.1f} us of integration per step:"
        f" {per_step / per_int:.1%} ({steps} K samples)"
    )
    rec = (rows[1][3] - rows[2][3]) / rows[2][1]
    print(f"recorder time with K minus without, over the integration without: {rec:+.1%}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
