"""The compiled BDF (``bdf_kernel``) driven from Python per batch of accepted steps.

``integrate(..., method="bdf_compiled")``: scipy's variable-order BDF run inside numba with
the model's compiled right-hand side and Jacobian; Python sees the solver once per
``BATCH`` accepted steps (to hand them to ``on_step``, advance the progress bar and check
the step budget), not once per step. The output samples are the BDF interpolant at
``t_eval`` (scipy's dense output), evaluated in the loop.
"""

from __future__ import annotations

import time

import numpy as np

from workbench.dynamics.integrators import bdf_kernel as bk
from workbench.dynamics.integrators.base import IntegrationResult, Integrator, failure
from workbench.dynamics.integrators.problems import BearingProblem

#: accepted steps per return to Python
BATCH = 512
#: keep the LU factors while |c / c_LU - 1| <= LU_RTOL (``bdf_kernel``; CVODE's dgmax)
LU_RTOL = 0.3
#: the first Newton iteration may converge on the last measured rate (``bdf_kernel``)
CARRY_RATE = True

_WHY = {
    bk.TOO_SMALL_STEP: "step size below 10 ulp of t (required step size is less than spacing)",
    bk.TOO_MANY_STEPS: None,
    bk.NOT_FINITE: "non-finite state",
}


def bearing_problem(model) -> BearingProblem:
    """The bearing model's problem record (its compiled kernels' arguments, speed ramp)."""
    comp = model.compiled
    return BearingProblem(
        comp.args,
        float(model.inner_speed),
        float(model.speed_ramp_s),
        np.ascontiguousarray(comp._scale, dtype=float),
        np.zeros_like(comp._fw),
        model.layout.size // 2,
    )


def bdf_solve(
    prob,
    y0,
    t0,
    t1,
    rtol,
    atol,
    max_step=np.inf,
    t_eval=None,
    max_steps=5_000_000,
    first_step=None,
    on_step=None,
    progress=None,
    fail=None,
    lu_rtol=LU_RTOL,
    carry_rate=CARRY_RATE,
    batch=BATCH,
) -> IntegrationResult:
    """Integrate the problem record ``prob`` (``problems``) from ``y0`` over [t0, t1].

    As ``integrate``: samples at ``t_eval`` (None: every accepted step), ``on_step(t, y)``
    after every accepted step (not at t0), ``fail(t, h, y, why)`` -> the exception raised on
    a failure (default ``SolverError`` without a contact). ``stats``: LU factorisations,
    Newton and error-test failures, the highest order used.
    """
    from workbench.errors import SolverError

    if fail is None:

        def fail(t, h, y, why):
            return SolverError(f"integration failed at t = {t:.6g} s (step {h:.3g} s): {why}")

    y0 = np.ascontiguousarray(y0, dtype=float)
    n = y0.size
    atol = np.ascontiguousarray(np.broadcast_to(atol, (n,)), dtype=float)
    wall = time.perf_counter()
    fs = np.zeros(bk.NF)
    ist = np.zeros(bk.NI, dtype=np.int64)
    fs[bk.F_T], fs[bk.F_T_BOUND], fs[bk.F_RTOL] = t0, t1, rtol
    fs[bk.F_MAX_STEP] = max_step
    fs[bk.F_NEWTON_TOL] = max(10 * bk.EPS / rtol, min(0.03, rtol**0.5))
    fs[bk.F_LU_RTOL] = lu_rtol
    fs[bk.F_RATE] = -1.0  # no Newton rate measured yet
    fs[bk.F_CARRY] = 1.0 if carry_rate else 0.0
    ist[bk.I_MAX_STEPS] = max_steps
    D = np.zeros((bk.MAX_ORDER + 3, n))
    J = np.zeros((n, n))
    half = int(prob.half)
    W = np.zeros((half, half) if half else (n, n))
    M = np.zeros_like(W)
    A = np.zeros((half, half))
    bk.bdf_start(prob, fs, ist, y0, atol, D, J, float(first_step or 0.0))
    keep = on_step is not None or t_eval is None
    step_t = np.empty(batch if keep else 0)
    step_y = np.empty((batch if keep else 0, n))
    if t_eval is None:
        ts, ys = [np.array([t0])], [y0[None, :].copy()]
        te, ye = np.empty(0), np.empty((0, n))
    else:
        te = np.ascontiguousarray(t_eval, dtype=float)
        k0 = int(np.searchsorted(te, t0, side="right"))
        ye = np.empty((te.size, n))
        ist[bk.I_K_OUT] = k0
        head = te[0] <= t0
    while True:
        code = bk.bdf_advance(
            prob, fs, ist, atol, D, J, half, W, A, M, te, ye, step_t, step_y, batch, keep
        )
        m = int(ist[bk.I_N_STEP_BUF])
        if on_step is not None:
            for i in range(m):
                on_step(float(step_t[i]), step_y[i])
        if t_eval is None and m:
            ts.append(step_t[:m].copy())
            ys.append(step_y[:m].copy())
        if progress is not None:
            progress.update(float(fs[bk.F_T]))
        if code == bk.FINISHED:
            break
        if code < 0:
            t = float(fs[bk.F_T])
            why = _WHY[code] or f"more than {max_steps} steps"
            raise fail(t, float(fs[bk.F_H]), D[0].copy(), why)
    stats = {
        "nlu": int(ist[bk.I_NLU]),
        "newton_failures": int(ist[bk.I_NEWTON_FAIL]),
        "error_test_failures": int(ist[bk.I_ERROR_FAIL]),
        "max_order": int(ist[bk.I_ORDER_MAX_USED]),
        "last_step_s": float(fs[bk.F_H]),
    }
    if t_eval is None:
        t_out, y_out = np.concatenate(ts), np.concatenate(ys)
    else:
        k_end = int(ist[bk.I_K_OUT])
        t_out, y_out = te[k0:k_end], ye[k0:k_end]
        if head:
            t_out = np.r_[t0, t_out]
            y_out = np.vstack([y0[None, :], y_out])
    return IntegrationResult(
        t_out,
        y_out,
        "bdf_compiled",
        int(ist[bk.I_NSTEPS]),
        int(ist[bk.I_NFEV]),
        int(ist[bk.I_NJEV]),
        time.perf_counter() - wall,
        stats,
    )


class CompiledBDF(Integrator):
    name = "bdf_compiled"

    def run(self) -> IntegrationResult:
        model = self.model
        if model.compiled is None:
            from workbench.errors import ConfigError

            raise ConfigError(
                "dynamics.method", self.name, "needs the compiled model (model.use_compiled)"
            )
        return bdf_solve(
            bearing_problem(model),
            self.y0,
            self.t0,
            self.t1,
            self.rtol,
            self.atol,
            max_step=self.max_step,
            t_eval=self.t_eval,
            max_steps=self.max_steps,
            first_step=self.first_step,
            on_step=self.on_step,
            progress=self.progress,
            fail=lambda t, h, y, why: failure(model, t, h, y, why),
        )
