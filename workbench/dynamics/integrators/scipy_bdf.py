"""scipy's ``BDF`` (``scipy.integrate._ivp.bdf``) stepped from Python, compiled right-hand
side and Jacobian (scipy's own dense finite differences on a model without them)."""

from __future__ import annotations

import time

import numpy as np

from workbench.dynamics.integrators.base import IntegrationResult, Integrator, failure


class ScipyBDF(Integrator):
    name = "bdf"

    def run(self) -> IntegrationResult:
        from scipy.integrate import BDF

        model, t0, y0, t_eval, on_step = self.model, self.t0, self.y0, self.t_eval, self.on_step
        nfev = [0]

        def fun(t, y):
            nfev[0] += 1
            return model.rhs(t, y)

        kw = {}
        if model.compiled is not None:
            kw["jac"] = lambda t, y: model.compiled.jac(t, y)
        if self.first_step:
            kw["first_step"] = self.first_step
        wall = time.perf_counter()
        solver = BDF(
            fun, t0, y0, self.t1, rtol=self.rtol, atol=self.atol, max_step=self.max_step, **kw
        )
        ts, ys = [t0], [y0.copy()]
        bar = self.progress
        k_eval = 0 if t_eval is None else int(np.searchsorted(t_eval, t0, side="right"))
        if t_eval is not None:
            ts, ys = ([t0], [y0.copy()]) if t_eval[0] <= t0 else ([], [])
        steps = 0
        while solver.status == "running":
            t_prev = solver.t
            msg = solver.step()
            steps += 1
            if solver.status == "failed" or not np.all(np.isfinite(solver.y)):
                raise failure(
                    model, solver.t, solver.step_size or 0.0, solver.y, msg or "non-finite state"
                )
            if steps > self.max_steps:
                raise failure(
                    model, solver.t, solver.step_size, solver.y, f"more than {self.max_steps} steps"
                )
            if on_step is not None:
                on_step(solver.t, solver.y)
            if t_eval is None:
                ts.append(solver.t)
                ys.append(solver.y.copy())
            else:
                k_end = int(np.searchsorted(t_eval, solver.t, side="right"))
                if k_end > k_eval:
                    dense = solver.dense_output()
                    for tk in t_eval[k_eval:k_end]:
                        if tk >= t_prev:
                            ts.append(tk)
                            ys.append(dense(tk))
                    k_eval = k_end
            bar.update(solver.t)
        return IntegrationResult(
            np.asarray(ts),
            np.asarray(ys),
            self.name,
            steps,
            nfev[0],
            solver.njev,
            time.perf_counter() - wall,
            {"nlu": solver.nlu},
        )
