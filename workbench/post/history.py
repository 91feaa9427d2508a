"""A ``contracts.RootStressSteps`` from a dynamics result.

The dynamics records the crack-root stress at every accepted step as
``SimulationResult.root_stress_steps`` (preferred: adaptive steps resolve the
impacts). A result without it (an older result file, or a dynamics build before
that record) still carries the dense output history: the root-stress tensors at
the output times and the cage angle. ``steps_from_result`` takes the per-step
record when there is one, else builds the same contract from the dense history
(then the opening stress is the largest principal stress, signed, because the
crack-plane normal is not in the result; its ``source`` says so).
"""

from __future__ import annotations

import numpy as np

from workbench.contracts import RootStressSteps
from workbench.errors import ConfigError
from workbench.fe.stress import max_principal, von_mises


def cage_angle_of(time_s: np.ndarray, dataset) -> np.ndarray:
    """The cage angle record, or the trapezoidal integral of the cage speed when absent."""
    if "cage_angle" in dataset:
        return np.asarray(dataset["cage_angle"].values, dtype=float)
    if "cage_speed" not in dataset:
        raise ConfigError(
            "result", "no cage_angle or cage_speed", "a dynamics result of a running cage"
        )
    w = np.asarray(dataset["cage_speed"].values, dtype=float)
    return np.concatenate([[0.0], np.cumsum(0.5 * (w[1:] + w[:-1]) * np.diff(time_s))])


def steps_from_history(
    time_s, root_stress_voigt, cage_angle_rad, settle_s: float = 0.0
) -> RootStressSteps:
    """RootStressSteps from root-element tensors (nt, k, 6) Pa: max over the elements of the
    von Mises and max principal stresses; opening = max principal (signed) as a stand-in."""
    t = np.asarray(time_s, dtype=float)
    s = np.asarray(root_stress_voigt, dtype=float)
    if s.ndim != 3 or s.shape[0] != t.size or s.shape[2] != 6 or s.shape[1] == 0:
        raise ConfigError(
            "root_stress", s.shape, "(n_times, n_root_elements >= 1, 6) Voigt tensors"
        )
    vm = von_mises(s).max(axis=1)
    p1 = max_principal(s).max(axis=1)
    return RootStressSteps(
        time_s=t,
        von_mises_pa=vm,
        max_principal_pa=p1,
        opening_pa=p1.copy(),
        cage_angle_rad=np.asarray(cage_angle_rad, dtype=float),
        settle_s=float(settle_s),
    )


def steps_from_result(result, settle_s: float | None = None) -> tuple[RootStressSteps, str]:
    """(RootStressSteps, source) of a ``SimulationResult``.

    ``source`` is ``"steps"`` when the result carries the per-step record
    (``root_stress_steps``), ``"dense_history"`` when it was rebuilt from the output
    samples. ``settle_s`` overrides the record's settle time (needed for the dense
    history, whose record has none: then it defaults to 0).
    """
    steps = result.root_stress_steps  # None: the run kept no per-step record
    if steps is not None:
        if settle_s is not None:
            steps = RootStressSteps(
                steps.time_s,
                steps.von_mises_pa,
                steps.max_principal_pa,
                steps.opening_pa,
                steps.cage_angle_rad,
                float(settle_s),
            )
        return steps, "steps"
    ds = result.dataset
    if "root_stress" not in ds or ds["root_stress"].shape[1] == 0:
        raise ConfigError("result", "no crack-root stress", "a flexible, cracked cage run")
    t = np.asarray(ds["time"].values, dtype=float)
    out = steps_from_history(
        t, ds["root_stress"].values, cage_angle_of(t, ds), 0.0 if settle_s is None else settle_s
    )
    return out, "dense_history"


def root_stress_summary(result) -> dict | None:
    """The ``root_stress`` block of ``workbench simulate --json`` (MPa, s), from the steps of a
    ``dynamics.SimulationResult`` (None without a per-step record).

    max_mpa / t_of_max_s: running maximum of the von Mises root stress over every step;
    initial_mpa: its quasi-static value at the start; samples: instants evaluated;
    revolutions / per_revolution_max_mpa / median_per_revolution_max_mpa: complete cage
    revolutions after ``settle_s`` and the maximum in each (``statistics.revolution_extremes``).
    """
    from workbench.post.statistics import revolution_extremes

    st = result.root_stress_steps
    if st is None or st.samples == 0:
        return None
    vm = st.von_mises_pa
    k = int(np.argmax(vm))
    rev = revolution_extremes(st.time_s, vm, st.cage_angle_rad, st.settle_s)
    per = [float(v) * 1e-6 for v in rev.max_pa]
    return {
        "max_mpa": float(vm[k]) * 1e-6,
        "t_of_max_s": float(st.time_s[k]),
        "initial_mpa": float(vm[0]) * 1e-6,
        "samples": int(result.dataset.attrs.get("root_stress_samples", st.samples)),
        "settle_s": float(st.settle_s),
        "revolutions": len(per),
        "per_revolution_max_mpa": per,
        "median_per_revolution_max_mpa": float(np.median(per)) if per else None,
    }


def K_summary(result) -> dict | None:
    """The ``K`` block of ``workbench simulate --json`` (MPa sqrt m, s): the front maximum of
    K_I over every recorded step (signed), its instant, the per-revolution maxima after
    ``settle_s`` and their median, the front stations (None without a K history)."""
    from workbench.post.statistics import revolution_extremes

    k = result.front_K_steps
    st = result.root_stress_steps
    if k is None or st is None or st.samples == 0:
        return None
    front = k.K_I_front_max_pa
    i = int(np.argmax(front))
    try:
        rev = revolution_extremes(st.time_s, front, st.cage_angle_rad, st.settle_s)
        per = [float(v) * 1e-6 for v in rev.max_pa]
        per_min = [float(v) * 1e-6 for v in rev.min_pa]
    except ConfigError:
        per, per_min = [], []
    return {
        "K_I_max_mpa_sqrt_m": float(front[i]) * 1e-6,
        "t_of_max_s": float(k.time_s[i]),
        "K_I_min_mpa_sqrt_m": float(np.min(front)) * 1e-6,
        "stations": int(k.K_I_pa.shape[1]),
        "settle_s": float(st.settle_s),
        "revolutions": len(per),
        "per_revolution_K_I_max_mpa_sqrt_m": per,
        "per_revolution_K_I_min_mpa_sqrt_m": per_min,
        "median_per_revolution_K_I_max_mpa_sqrt_m": float(np.median(per)) if per else None,
        "measure": "front maximum of the signed K_I (displacement extrapolation, every step)",
    }
