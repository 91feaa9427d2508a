"""Size estimate of the dynamics stage, checked before the integrator runs
(``workbench.guards``): run time from the simulated time and the step bound, output memory.
"""

from __future__ import annotations

from workbench.guards import check_memory, check_time, safe_estimate

# Wall seconds per simulated second, a lower bound: the rigid cage at 6000 r/min runs 0.008 s in
# 0.8 s (cvode, 7,708 - 1,427 steps) on this machine; the flexible cage is slower still.
SIMULATED_WALL_PER_SECOND = 100.0
# Wall seconds per accepted step, a lower bound: the same rigid-cage run, 0.8 s / 7,708 steps.
WALL_SECONDS_PER_STEP = 1e-4


def check_simulation_size(cfg, rigid_cage: bool, n_modes: int | None = None) -> None:
    """Refuse a simulation that would outlast the time limit, or whose output the machine cannot hold.

    Time: (duration + warm-up) x ``SIMULATED_WALL_PER_SECOND`` (a lower bound).
    Memory: duration x rate output samples; bytes per sample: 8 x (40 per roller + 3 per modal coordinate + 64 cage and
    ring states), times 4 for the integrator output, the dataset and its copy
    in the writer. Without a rate (every solver step), the solver's step count
    is bounded by its own options and not estimated here.
    """
    d = cfg.dynamics
    simulated = float(d.duration_s) + float(getattr(d, "warmup_s", 0.0) or 0.0)
    if d.max_step_s > 0:  # at least simulated / max_step steps, each ~0.1 ms of wall
        steps = safe_estimate(lambda: simulated / d.max_step_s)
        check_time(
            steps * WALL_SECONDS_PER_STEP,
            f"at least {steps:.3g} integrator steps (simulated {simulated:.3g} s, max_step_s"
            f" {d.max_step_s:g} s)",
            "dynamics.max_step_s",
            d.max_step_s,
            "raise max_step_s (0: no limit) or simulate a shorter time",
        )
    check_time(
        simulated * SIMULATED_WALL_PER_SECOND,
        f"simulating {simulated:.3g} s (duration {d.duration_s} s + warm-up"
        f" {getattr(d, 'warmup_s', 0.0)} s)",
        "dynamics.duration_s / warmup_s (--duration / --warmup)",
        (d.duration_s, getattr(d, "warmup_s", 0.0)),
        "simulate a shorter time",
    )
    rate = getattr(d, "output_rate_hz", None)
    if rate is None:
        return
    samples = safe_estimate(lambda: float(d.duration_s) * float(rate))
    modes = 0 if rigid_cage else (n_modes if n_modes is not None else 60)
    per_sample = 8.0 * (40 * cfg.bearing.n_rollers + 3 * modes + 64) * 4
    check_memory(
        samples * per_sample,
        f"{samples:.3g} output samples ({d.duration_s} s x {rate} Hz)",
        "dynamics.output_rate_hz (--rate)",
        rate,
        "lower --rate or --duration",
    )
