"""Benchmark: K extraction by displacement extrapolation against the FE solve it post-processes.

Baseline: assembling and solving the plane-strain SENT specimen (a/W = 0.3)
on the same mesh in the same run. Prints, for two near-tip sizes, the time of
the mesh, the solve, ``stress_intensity`` over every front station, and the
ratio extraction / solve.

    .venv/bin/python studies/benchmarks/bench_fracture_sif.py
"""

from __future__ import annotations

import time

import numpy as np

from workbench.fracture.sif import stress_intensity
from workbench.fracture.specimen_solutions import (
    SPECIMEN_E,
    SPECIMEN_NU,
    _through_crack_fixed,
    _through_crack_sizes,
    solve_linear_static,
    traction_loads,
)
from workbench.mesh.specimen_meshes import sent_mesh


def main() -> None:
    W, a, B = 20.0, 6.0, 1.0
    print(
        f"{'tip':>8} {'nodes':>7} {'stations':>8} {'mesh s':>7} {'solve s':>8} {'K s':>7} {'K/solve':>8}"
    )
    for tip_over_a in (1 / 40, 1 / 80):
        sizes = _through_crack_sizes(a, W - a, B, tip_over_a)
        t0 = time.perf_counter()
        mesh = sent_mesh(W, 3 * W, B, a, sizes)
        t1 = time.perf_counter()
        f = traction_loads(mesh, {"y_max": np.array([0, 1e8, 0]), "y_min": np.array([0, -1e8, 0])})
        u = solve_linear_static(
            mesh, SPECIMEN_E, SPECIMEN_NU, f, _through_crack_fixed("plane_strain")
        )
        t2 = time.perf_counter()
        res = stress_intensity(mesh, u, 0, E=SPECIMEN_E, nu=SPECIMEN_NU)
        t3 = time.perf_counter()
        print(
            f"a/{1 / tip_over_a:<6.0f} {mesh.n_nodes:7d} {len(res.s):8d} {t1 - t0:7.2f} {t2 - t1:8.2f}"
            f" {t3 - t2:7.3f} {(t3 - t2) / (t2 - t1):8.3f}"
        )


if __name__ == "__main__":
    main()
