"""The exact state of the bearing at each cage revolution's crack-root stress peak.

The per-step record (``root_stress.RootStressRecorder``) finds every revolution's largest
root stress at an accepted integrator step, but the saved history holds the state only at
the output samples (20 kHz by default), while a roller-pocket impact lasts about 15 us:
the output sample nearest a peak can sit well down the impact's flank (measured at the
paper's mesh, 0.47 mm crack: 25.9 MPa at the sample against the per-step peak it stands
for). Fields and K taken at a sample then do not belong to the statistic they are meant
to represent.

``revolution_peak_states`` re-integrates from the output sample before each peak to the
peak's step time (``integrate`` with the run's method, a tighter tolerance, a short window) and returns
the state there; ``peak_arrays`` turns those states into what the post stage needs, with
the static correction of the modes not integrated: the root-stress tensors of every root
element (``reduced.root_stress(q, f, Omega)``) and the elastic displacement at the recovery
nodes (``reduced.recover_displacement(q, None, f, Omega)``), the modal coordinates, the
interface forces and the cage speed. The re-integrated root stress is compared with the
recorded peak (``peak_root_von_mises`` against ``step_root_von_mises``): the difference is
the reconstruction's error, stored so that the user sees it.

Revolutions are counted as the post stage counts them (``revolution_boundaries``): from
``settle_s``, complete revolutions only.
"""

from __future__ import annotations

import math

import numpy as np

from workbench.errors import ConfigError

TWO_PI = 2.0 * math.pi
# tolerance of the short re-integration to a peak (the run's rtol is 1e-5 by default)
PEAK_RTOL = 1e-8
# the dynamics default rtol, which the run's atol belongs to (DynamicsOptions.rtol)
RUN_RTOL = 1e-5


def cumulative_angle(angle: np.ndarray) -> np.ndarray:
    """The angle as a cumulative record: a wrapped one (inside one turn, with jumps of
    about 2 pi) is unwrapped; a cumulative one is returned unchanged (unwrapping it would
    corrupt steps longer than pi)."""
    wrapped = (
        angle.min() >= -math.pi - 1e-9
        and angle.max() <= TWO_PI + 1e-9
        and np.any(np.abs(np.diff(angle)) > math.pi)
    )
    return np.unwrap(angle) if wrapped else angle


def revolution_boundaries(time_s, cage_angle_rad, settle_s: float) -> np.ndarray:
    """Times at which the cage has turned k * 2 pi (k = 0, 1, ...) since ``settle_s``.

    The angle may be cumulative or wrapped into one turn (then it is unwrapped), referred to its value at ``settle_s`` (linear interpolation between steps),
    and taken in absolute value so either sense of rotation counts. Crossing times
    are linearly interpolated between the samples that bracket them. Returns the
    boundaries t_0 = settle_s < t_1 < ... < t_n of the n complete revolutions.
    """
    t = np.asarray(time_s, dtype=float).ravel()
    a = cumulative_angle(np.asarray(cage_angle_rad, dtype=float).ravel())
    if not (t[0] <= settle_s < t[-1]):
        raise ConfigError("settle_s", settle_s, f"inside the record [{t[0]:.6g}, {t[-1]:.6g}) s")
    turned = np.abs(a - np.interp(settle_s, t, a))
    # Running maximum: a backward jitter does not un-count a revolution.
    after = t >= settle_s
    progress = np.maximum.accumulate(np.where(after, turned, 0.0))
    n_rev = int(math.floor(progress[-1] / TWO_PI + 1e-12))
    bounds = [float(settle_s)]
    for k in range(1, n_rev + 1):
        target = k * TWO_PI
        i = int(
            np.searchsorted(progress, target, side="left")
        )  # first sample with progress >= target
        i = min(max(i, 1), t.size - 1)
        p0, p1 = progress[i - 1], progress[i]
        frac = 1.0 if p1 <= p0 else (target - p0) / (p1 - p0)
        bounds.append(float(t[i - 1] + min(max(frac, 0.0), 1.0) * (t[i] - t[i - 1])))
    return np.asarray(bounds)


def revolution_peak_steps(steps, settle_s: float | None = None) -> np.ndarray:
    """Indices into ``steps`` (``contracts.RootStressSteps``) of each complete revolution's
    largest von Mises root stress after ``settle_s`` (default ``steps.settle_s``)."""
    settle = float(steps.settle_s if settle_s is None else settle_s)
    t = np.asarray(steps.time_s, dtype=float)
    vm = np.asarray(steps.von_mises_pa, dtype=float)
    if t.size < 2 or not (t[0] <= settle < t[-1]):
        return np.zeros(0, dtype=np.int64)
    bounds = revolution_boundaries(t, steps.cage_angle_rad, settle)
    out = []
    for lo, hi in zip(bounds[:-1], bounds[1:], strict=True):
        idx = np.flatnonzero((t >= lo) & (t < hi))
        if idx.size:
            out.append(int(idx[np.argmax(vm[idx])]))
    return np.asarray(out, dtype=np.int64)


def state_at(
    model, t_samples: np.ndarray, Y: np.ndarray, t: float, atol, method: str = "cvode"
) -> np.ndarray:
    """The state at time ``t``: re-integrated from the last output sample at or before ``t``
    (``method``, rtol ``PEAK_RTOL`` and the run's atol scaled by the same factor; when that
    fails, once more at the run's default rtol 1e-5); the sample itself when ``t`` is one."""
    from workbench.dynamics.integrate import integrate
    from workbench.errors import SolverError

    t_samples = np.asarray(t_samples, dtype=float)
    i = int(np.searchsorted(t_samples, t, side="right")) - 1
    if i < 0:
        raise ConfigError("t", t, f"at or after the first output sample {t_samples[0]:.6g} s")
    t0 = float(t_samples[i])
    if t - t0 <= 1e-15 * max(1.0, abs(t)):
        return np.array(Y[i], dtype=float)
    atol = np.asarray(atol, dtype=float)

    def to_t(rtol: float) -> np.ndarray:
        res = integrate(
            model,
            np.array(Y[i], dtype=float),
            (t0, float(t)),
            t_eval=np.array([float(t)]),
            method=method,
            rtol=rtol,
            atol=atol * (rtol / RUN_RTOL),
            progress=False,
        )
        return np.array(res.y[-1], dtype=float)

    try:
        return to_t(PEAK_RTOL)
    except SolverError:
        return to_t(RUN_RTOL)


def peak_arrays(
    model, reduced, res, recorder, atol, method: str = "cvode"
) -> dict[str, np.ndarray] | None:
    """The dataset arrays of the revolution peaks of one flexible run (see the module
    docstring), or None when the run has no complete revolution after its settle time.

    ``peak_time`` (revolution,), ``peak_step_von_mises`` (revolution,) the recorded peak,
    ``peak_root_von_mises`` (revolution,) the root stress of the re-integrated state,
    ``peak_modal_q`` (revolution, mode) in the integrated basis, ``peak_interface_force``
    (revolution, interface, xyz), ``peak_cage_speed`` (revolution,), ``peak_root_stress``
    (revolution, root_element_all, component) and ``peak_recovery_displacement``
    (revolution, recovery_node, xyz).
    """
    from workbench.fe.stress import von_mises

    steps = recorder.steps() if recorder is not None else None
    if steps is None:
        return None
    idx = revolution_peak_steps(steps)
    if idx.size == 0:
        return None
    lay = model.layout
    t_rec = np.asarray(steps.time_s, dtype=float)[idx]
    t_model = t_rec - recorder.t_offset
    out = {k: [] for k in ("q", "f", "w", "sig", "u", "vm")}
    for t in t_model:
        y = state_at(model, res.t, res.y, float(t), atol, method)
        q = y[lay.pos("modal")]
        f = np.asarray(model.interface_forces(float(t), y), dtype=float)
        w = float(y[lay.vel("cage")][2])
        sig = np.asarray(reduced.root_stress(q, f, w), dtype=float)
        out["q"].append(q)
        out["f"].append(f)
        out["w"].append(w)
        out["sig"].append(sig)
        out["u"].append(np.asarray(reduced.recover_displacement(q, None, f, w)).reshape(-1, 3))
        out["vm"].append(float(np.max(von_mises(sig))))
    return {
        "peak_time": t_rec,
        "peak_step_von_mises": np.asarray(steps.von_mises_pa, dtype=float)[idx],
        "peak_root_von_mises": np.asarray(out["vm"]),
        "peak_modal_q": np.asarray(out["q"]),
        "peak_interface_force": np.asarray(out["f"]),
        "peak_cage_speed": np.asarray(out["w"]),
        "peak_root_stress": np.asarray(out["sig"]),
        "peak_recovery_displacement": np.asarray(out["u"]),
    }
