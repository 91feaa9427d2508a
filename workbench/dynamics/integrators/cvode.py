"""SUNDIALS CVODE (scikit-sundae: BDF orders 1-5, Newton, dense LU) stepped one internal step
at a time from Python, compiled right-hand side and Jacobian (CVODE's own dense difference
quotients on a model without them)."""

from __future__ import annotations

import math
import time

import numpy as np

from workbench.dynamics.integrators.base import IntegrationResult, Integrator, failure


class CVODE(Integrator):
    name = "cvode"

    def run(self) -> IntegrationResult:
        from sksundae.cvode import CVODE as _CVODE

        model, t0, t1, y0 = self.model, self.t0, self.t1, self.y0
        t_eval, on_step, max_steps = self.t_eval, self.on_step, self.max_steps
        nfev = [0]
        comp = model.compiled
        if comp is not None:

            def rhsfn(t, y, yp):
                nfev[0] += 1
                comp.rhs(t, y, out=yp)
        else:

            def rhsfn(t, y, yp):
                nfev[0] += 1
                yp[:] = model.rhs(t, y)

        opts = dict(
            method="BDF",
            rtol=self.rtol,
            atol=self.atol,
            max_num_steps=max_steps,
            max_step=0.0 if math.isinf(self.max_step) else self.max_step,
            linsolver="dense",
        )
        if self.first_step:
            opts["first_step"] = self.first_step
        if comp is not None:

            def jacfn(t, y, yp, JJ):
                comp.jac(t, y, yp, out=JJ)

            opts["jacfn"] = jacfn
        wall = time.perf_counter()
        solver = _CVODE(rhsfn, **opts)
        solver.init_step(t0, y0)
        bar = self.progress
        ts, ys = [t0], [y0.copy()]
        if t_eval is not None and t_eval[0] > t0:
            ts, ys = [], []
        outs = t_eval[t_eval > t0] if t_eval is not None else None
        steps = 0
        t = t0
        h_last = 0.0
        k_out = 0
        while t < t1:
            res = solver.step(t1, method="onestep", tstop=t1)
            if not res.success:
                raise failure(model, float(res.t), h_last, np.asarray(res.y), res.message)
            if float(res.t) <= t:
                # after an interpolating 'normal' call CVODE first returns t_n once more
                continue
            h_last = float(res.t) - t
            t = float(res.t)
            steps += 1
            if steps > max_steps:
                raise failure(model, t, h_last, np.asarray(res.y), f"more than {max_steps} steps")
            y_t = np.asarray(res.y)
            if on_step is not None:
                on_step(t, y_t)
            if outs is None:
                ts.append(t)
                ys.append(y_t.copy())
            else:
                # outputs inside the last step: CVODE interpolates (t_k <= t_n, no step taken)
                while k_out < outs.size and outs[k_out] <= t:
                    tk = float(outs[k_out])
                    if tk == t:
                        yk = y_t.copy()
                    else:
                        out = solver.step(tk)
                        if not out.success:
                            raise failure(model, tk, h_last, y_t, out.message)
                        yk = np.asarray(out.y).copy()
                    ts.append(tk)
                    ys.append(yk)
                    k_out += 1
            bar.update(t)
        stats = {k: v for k, v in getattr(res, "__dict__", {}).items() if np.isscalar(v)}
        return IntegrationResult(
            np.asarray(ts),
            np.asarray(ys),
            self.name,
            steps,
            nfev[0],
            int(stats.get("njev", -1)),
            time.perf_counter() - wall,
            stats,
        )
