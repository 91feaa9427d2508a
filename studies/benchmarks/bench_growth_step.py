"""Benchmark: one cage growth step (mesh + solve + K) and its breakdown (issue 13).

One step of ``workbench grow cage``: gmsh builds the cage with the sharp
crack, the FE model is assembled and factorised (PARDISO, ``workbench.fe``),
the static pocket load case is solved and K is computed at every front
station by the interaction integral. Printed: nodes, stations, the time of
each part (wall and process CPU), the peak resident memory and the machine's
load average before and after. Baseline named in the same run: the solve
(the interaction integral's goal is <= 10 % of it), and the 60 s goal for the
whole step.

    python studies/benchmarks/bench_growth_step.py [--size 0.5] [--front-size 0.03]
        [--depth 1.88] [--zone MM] [--refinement MM] [--threads 2] [--json]

``--zone`` is ``MeshOptions.front_zone_radius_mm`` (default: the mesher's
auto zone min(20 h, a/4)); ``--threads`` sets gmsh's and MKL's threads (the
environment's OMP/MKL_NUM_THREADS are overridden before numpy loads).
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time


def _args(argv=None):
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--size", type=float, default=0.5, help="element size (mm)")
    p.add_argument("--front-size", type=float, default=0.03, help="size at the front (mm)")
    p.add_argument("--depth", type=float, default=1.88, help="sharp crack depth (mm)")
    p.add_argument("--zone", type=float, default=None, help="constant-size zone radius (mm)")
    p.add_argument(
        "--refinement", type=float, default=None, help="refinement radius (mm; default the case's)"
    )
    p.add_argument("--threads", type=int, default=2, help="gmsh and MKL threads")
    p.add_argument("--force", type=float, default=50.0, help="pocket force (N)")
    p.add_argument("--json", action="store_true")
    return p.parse_args(argv)


def main(argv=None) -> int:
    args = _args(argv)
    for var in ("OMP_NUM_THREADS", "MKL_NUM_THREADS"):
        os.environ[var] = str(args.threads)
    import dataclasses
    import resource

    import numpy as np

    from workbench.config import n1013
    from workbench.fe.load_cases import pocket_load_case
    from workbench.fe.model import FEModel
    from workbench.fracture.interaction import interaction_integral
    from workbench.mesh.cage import mesh_cage

    load0 = os.getloadavg()
    cfg = n1013().with_crack(width_mm=0.0, depth_mm=args.depth)
    mesh_opts = dataclasses.replace(
        cfg.mesh,
        size_mm=args.size,
        crack_front_size_mm=args.front_size,
        front_zone_radius_mm=args.zone,
        threads=args.threads,
    )
    if args.refinement is not None:
        mesh_opts = dataclasses.replace(mesh_opts, refinement_radius_mm=args.refinement)
    cfg = dataclasses.replace(cfg, mesh=mesh_opts).validate()
    mat = cfg.cage_material

    def clock():
        return time.perf_counter(), time.process_time()

    t = {}
    w0, c0 = clock()
    mesh = mesh_cage(cfg)
    w1, c1 = clock()
    t["mesh"] = (w1 - w0, c1 - c0)
    fe = FEModel(mesh, mat)
    _ = fe.K
    w2, c2 = clock()
    t["assembly"] = (w2 - w1, c2 - c1)
    u, _ = pocket_load_case(mesh, fe, cfg.cracks[0], args.force, cfg.cage.n_pockets)
    w3, c3 = clock()
    factor_s = sum(f.seconds for _, f in fe._factors.values())
    t["factor+solve"] = (w3 - w2, c3 - c2)
    interaction_integral(mesh, u, 0, E=mat.E, nu=mat.nu, stations=np.array([0]))  # numba warm-up
    w4, c4 = clock()
    s = interaction_integral(mesh, u, 0, E=mat.E, nu=mat.nu)
    w5, c5 = clock()
    t["K (M-integral)"] = (w5 - w4, c5 - c4)
    step_wall = (w3 - w0) + (w5 - w4)
    solve_wall = w3 - w1
    mid = slice(len(s.K_I) // 6, -(len(s.K_I) // 6))
    out = {
        "nodes": mesh.n_nodes,
        "tets": mesh.n_elements,
        "stations": len(s.K_I),
        "zone_mm": mesh.meta["front_zone_radius_mm"][0],
        "threads": args.threads,
        "seconds_wall": {k: v[0] for k, v in t.items()},
        "seconds_cpu": {k: v[1] for k, v in t.items()},
        "factorisation_s": factor_s,
        "step_wall_s": step_wall,
        "K_over_solve": t["K (M-integral)"][0] / solve_wall,
        "K_I_mid_mean_mpa": float(np.mean(s.K_I[mid]) / 1e6),
        "K_I_max_mpa": float(np.max(s.K_I[mid]) / 1e6),
        "peak_rss_gb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e6,
        "loadavg_before": load0,
        "loadavg_after": os.getloadavg(),
    }
    if args.json:
        print(json.dumps(out))
        return 0
    print(
        f"cage step: {out['nodes']} nodes, {out['tets']} tets, {out['stations']} stations,"
        f" zone {out['zone_mm']:.3f} mm, {args.threads} threads"
    )
    for k, (w, c) in t.items():
        print(f"  {k:16s} {w:8.2f} s wall {c:8.2f} s CPU")
    print(f"  (factorisation {factor_s:.2f} s of the factor+solve)")
    print(
        f"step (mesh + assembly + solve + K) {step_wall:.1f} s wall (goal <= 60 s);"
        f" K / (assembly + solve) = {out['K_over_solve']:.3f} (goal <= 0.10)"
    )
    print(
        f"K_I mean over the middle two thirds {out['K_I_mid_mean_mpa']:.4f} MPa sqrt m;"
        f" peak RSS {out['peak_rss_gb']:.2f} GB; load {load0} -> {out['loadavg_after']}"
    )
    return 0


if __name__ == "__main__":
    sys.exit(main())
