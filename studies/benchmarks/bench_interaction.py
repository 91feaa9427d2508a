"""Benchmark: K by the interaction (M-) integral against the FE solve it post-processes.

Baseline: assembling and solving the specimen on the same mesh in the same
run (``solve_linear_static``). For the plane-strain SENT (a/W = 0.3) at two
near-tip sizes and the semicircular surface crack (free faces), prints the
time of the mesh, the solve, the displacement extrapolation and the
interaction integral over every front station (compiled kernel, after one
warm-up call that loads numba's cache), and the ratio
interaction / solve (goal <= 0.10, issue 13).

    python studies/benchmarks/bench_interaction.py
"""

from __future__ import annotations

import time

import numpy as np

from workbench.fracture.interaction import interaction_integral
from workbench.fracture.sif import stress_intensity
from workbench.fracture.specimen_solutions import (
    SPECIMEN_E,
    SPECIMEN_NU,
    _through_crack_fixed,
    _through_crack_sizes,
    solve_linear_static,
    traction_loads,
)
from workbench.mesh.specimen_meshes import MeshSizes, sent_mesh, surface_crack_mesh


def _cases():
    W, a, B = 20.0, 6.0, 1.0
    for tip_over_a in (1 / 40, 1 / 80):
        sizes = _through_crack_sizes(a, W - a, B, tip_over_a)
        yield (
            f"SENT a/{round(1 / tip_over_a)}",
            lambda s=sizes: sent_mesh(W, 3 * W, B, a, s),
            _through_crack_fixed("plane_strain"),
        )
    ac = 2.0
    yield (
        "surface a/30",
        lambda: surface_crack_mesh(ac, ac, 10.0, 16.0, 16.0, MeshSizes(ac / 30, ac / 2, 0.5 * ac)),
        _through_crack_fixed("free"),
    )


def main() -> None:
    head = f"{'case':>13} {'nodes':>7} {'stations':>8} {'mesh s':>7} {'solve s':>8} {'extrap s':>8}"
    print(head + f" {'M s':>7} {'M/solve':>8}")
    warm = False
    for name, build, fixed in _cases():
        t0 = time.perf_counter()
        mesh = build()
        t1 = time.perf_counter()
        f = traction_loads(mesh, {"y_max": np.array([0, 1e8, 0]), "y_min": np.array([0, -1e8, 0])})
        u = solve_linear_static(mesh, SPECIMEN_E, SPECIMEN_NU, f, fixed)
        t2 = time.perf_counter()
        stress_intensity(mesh, u, 0, E=SPECIMEN_E, nu=SPECIMEN_NU)
        t3 = time.perf_counter()
        if not warm:  # numba's cache load / compile is a one-time cost per process
            interaction_integral(mesh, u, 0, E=SPECIMEN_E, nu=SPECIMEN_NU, stations=[1])
            warm = True
        t4 = time.perf_counter()
        interaction_integral(mesh, u, 0, E=SPECIMEN_E, nu=SPECIMEN_NU)
        t5 = time.perf_counter()
        ns = len(mesh.crack_fronts[0].points)
        print(
            f"{name:>13} {mesh.n_nodes:7d} {ns:8d} {t1 - t0:7.2f} {t2 - t1:8.2f} {t3 - t2:8.3f}"
            f" {t5 - t4:7.3f} {(t5 - t4) / (t2 - t1):8.3f}"
        )


if __name__ == "__main__":
    main()
