"""The checks of one study case, made for every case before any case runs.

The study joins the stages' own checks (``mesh.limits``, ``dynamics.limits``, the operating
point of ``dynamics.quasistatic``) with the study's settings (its duration, its statistic).
"""

from __future__ import annotations

import math

from workbench.dynamics.limits import check_simulation_size
from workbench.errors import ConfigError
from workbench.mesh.limits import check_mesh_size


def check_study_case(cfg, settings) -> None:
    """The checks ``workbench simulate`` makes, for one case of a study, before any case runs.

    The dynamic chain: the dynamics options at the study's duration (``study.duration_s``
    replaces ``dynamics.duration_s``: its range, at least 2 output samples), the operating
    point (load below C0r, a non-zero epicyclic cage speed: ``inner_speed_rpm = 0`` is refused),
    a speed ramp within the run, the run-time and output-size guards, and enough complete cage
    revolutions for a statistic other than ``max`` (counted at the epicyclic cage speed, an
    upper bound of the real count). Both chains: the mesh-size guard. ``ConfigError`` names
    the field, the value and the rule.
    """
    from dataclasses import replace

    check_mesh_size(cfg)
    if settings.chain != "dynamic":
        return
    duration = float(
        settings.duration_s if settings.duration_s is not None else cfg.dynamics.duration_s
    )
    field = "study.duration_s" if settings.duration_s is not None else "dynamics.duration_s"
    dyn = replace(cfg.dynamics, duration_s=duration)
    try:
        dyn.validate("dynamics")
    except ConfigError as err:
        if err.field.startswith("dynamics.duration_s") or err.field == "dynamics.output_rate_hz":
            raise ConfigError(
                f"{err.field} (with {field} = {duration:g})", err.value, err.limit
            ) from None
        raise
    cfg = replace(cfg, dynamics=dyn)
    from workbench.dynamics.quasistatic import check_operating_for_dynamics

    check_operating_for_dynamics(cfg)
    run_s = duration + dyn.warmup_s
    if cfg.operating.speed_ramp_s > run_s:
        raise ConfigError(
            "operating.speed_ramp_s",
            cfg.operating.speed_ramp_s,
            f"must not exceed the simulated time ({field} + warmup_s = {run_s:g} s): the inner"
            " ring would never reach its speed",
        )
    check_simulation_size(cfg, rigid_cage=False, n_modes=cfg.reduction.n_modes)
    if settings.statistic != "max":
        from workbench.post.statistics import MIN_REVOLUTIONS

        b, op = cfg.bearing, cfg.operating
        g = b.roller_diameter_mm / b.pitch_diameter_mm
        n_epi = abs(0.5 * (op.inner_speed_rpm * (1 - g) + op.outer_speed_rpm * (1 + g)))
        revolutions = duration * n_epi / 60.0
        if math.floor(revolutions * 1.02) < MIN_REVOLUTIONS:
            raise ConfigError(
                field,
                duration,
                f"gives {revolutions:.2f} cage revolutions at the epicyclic {n_epi:.0f} r/min;"
                f" study.statistic = {settings.statistic!r} needs at least {MIN_REVOLUTIONS}"
                f" complete revolutions (duration >= {MIN_REVOLUTIONS * 60 / n_epi:.4g} s)",
            )
