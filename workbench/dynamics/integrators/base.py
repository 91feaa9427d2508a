"""The integrators' common part: the result record, the progress bar, the failure message, and
the base class each method subclasses (the pattern of ``scipy.integrate._ivp``'s
``OdeSolver``: one constructor for the problem, one ``run`` per method)."""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from workbench.errors import SolverError


@dataclass
class IntegrationResult:
    """Sampled solution: ``t`` (nt,), ``y`` (nt, n_states) and solver statistics."""

    t: np.ndarray
    y: np.ndarray
    method: str
    nsteps: int
    nfev: int
    njev: int
    wall_s: float
    stats: dict = field(default_factory=dict)

    @property
    def simulated_s(self) -> float:
        return float(self.t[-1] - self.t[0])


class Progress:
    """tqdm bar on simulated time (in ms), updated at most every 0.2 s of wall time."""

    def __init__(self, t0, t1, enabled):
        self.t0, self.t1, self.bar, self.last, self.shown = t0, t1, None, time.perf_counter(), t0
        if enabled:
            from tqdm.auto import tqdm

            self.bar = tqdm(
                total=round((t1 - t0) * 1e3, 3), unit="ms", desc="simulate", leave=False
            )

    def update(self, t):
        if self.bar is None:
            return
        now = time.perf_counter()
        if now - self.last > 0.2 or t >= self.t1:
            self.bar.update(round((t - self.shown) * 1e3, 3))
            self.shown, self.last = t, now

    def close(self):
        if self.bar is not None:
            self.bar.close()


def failure(model, t, h, y, why) -> SolverError:
    """``SolverError`` naming the time, the last step and the most penetrated contact."""
    where = model.most_loaded_contact(t, y) if y is not None else ""
    return SolverError(f"integration failed at t = {t:.6g} s (step {h:.3g} s): {why}; {where}")


class Integrator:
    """One integration of ``model.rhs`` from ``y0`` over [t0, t1]; ``run()`` returns the
    ``IntegrationResult``. Subclasses set ``name`` and implement ``run``.

    Arguments as ``integrate``'s: rtol, atol (n,) the local error bound rtol |y| + atol;
    max_step; t_eval (sorted output times, None: every step); max_steps; first_step (None:
    the method's own choice); on_step(t, y) after every accepted step (``integrate`` calls
    it at t0 itself); progress (a ``Progress``).
    """

    name = ""

    def __init__(
        self, model, y0, t0, t1, rtol, atol, max_step, t_eval, max_steps, first_step, on_step,
        progress,
    ):  # fmt: skip
        self.model, self.y0, self.t0, self.t1 = model, y0, t0, t1
        self.rtol, self.atol, self.max_step = rtol, atol, max_step
        self.t_eval, self.max_steps, self.first_step = t_eval, max_steps, first_step
        self.on_step, self.progress = on_step, progress

    def run(self) -> IntegrationResult:  # pragma: no cover - abstract
        raise NotImplementedError
