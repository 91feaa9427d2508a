"""Stiff time integration of the bearing model: one entry point over the integrators.

``integrate(model, y0, t_span, method=...)`` with ``method`` one of
``workbench.dynamics.integrators.METHODS``: ``"cvode"`` (SUNDIALS CVODE), ``"bdf"`` (scipy's
BDF) or ``"bdf_compiled"`` (scipy's BDF algorithm in numba, the whole step loop compiled).
All are variable-order (1-5), variable-step BDF methods with a (modified) Newton
iteration, the method the paper names. The Jacobian df/dy is the model's compiled dense
forward difference (``workbench.dynamics.compiled.jac_kernel``); a model without its
compiled kernels (``use_compiled = False``, the numpy reference right-hand side) gets the
integrator's own dense finite differences (scipy's ``num_jac``, CVODE's difference
quotients), the benchmark's baseline.

Tolerances: the local error of each state y_k is kept below rtol |y_k| + atol_k. The
per-group ``atol_k`` come from ``BearingModel.atol_vector``: positions to a fraction of
the micron contact deflections, angles, modal coordinates to the equivalent wall
displacement, velocities to the position tolerance over a contact time scale.

A failing integration raises ``SolverError`` with the time, the last step size and
the most penetrated contact.
"""

from __future__ import annotations

import math

import numpy as np

from workbench.dynamics.integrators import INTEGRATORS, METHODS, IntegrationResult, Progress

__all__ = ["METHODS", "IntegrationResult", "integrate"]


def integrate(
    model,
    y0: np.ndarray,
    t_span: tuple[float, float],
    method: str = "cvode",
    rtol: float = 1e-5,
    atol: np.ndarray | float | None = None,
    max_step: float = math.inf,
    t_eval: np.ndarray | None = None,
    progress: bool = False,
    max_steps: int = 5_000_000,
    first_step: float | None = None,
    on_step=None,
) -> IntegrationResult:
    """Integrate ``model.rhs`` from ``y0`` over ``t_span``; samples at ``t_eval`` (default: every step).

    method: see the module docstring. rtol, atol: see the module docstring; ``atol=None``
    takes ``model.atol_vector()``. ``on_step(t, y)``: called at t0 and after every accepted
    internal step (every method), e.g. to evaluate the crack-root stress at every step.
    The samples at ``t_eval`` come from the integrator's interpolant (the BDF dense output,
    CVODE's CVodeGetDky through a 'normal' step behind the last internal step): the output
    times do not cut the steps (no tstop at every output time).
    """
    if method not in METHODS:
        from workbench.errors import ConfigError

        raise ConfigError("dynamics.method", method, f"must be one of {list(METHODS)}")
    model.refresh()  # pick up any change of the laws or flags made since construction
    y0 = np.asarray(y0, dtype=float)
    if atol is None:
        atol = model.atol_vector()
    atol = np.broadcast_to(np.asarray(atol, dtype=float), y0.shape).copy()
    t0, t1 = float(t_span[0]), float(t_span[1])
    if t_eval is not None:
        t_eval = np.asarray(t_eval, dtype=float)
    # The Newton matrices are small (~200 x 200): a multi-threaded BLAS only adds
    # synchronisation, and on a shared machine its spinning threads made scipy's
    # lu_factor 30x slower (0.23 s per 164 x 164 LU). One thread for the integration.
    from threadpoolctl import threadpool_limits

    with threadpool_limits(limits=1, user_api="blas"):
        if on_step is not None:
            on_step(t0, y0)
        bar = Progress(t0, t1, progress)
        try:
            solver = INTEGRATORS[method](
                model, y0, t0, t1, rtol, atol, max_step, t_eval, max_steps, first_step, on_step,
                bar,
            )  # fmt: skip
            return solver.run()
        finally:
            bar.close()
