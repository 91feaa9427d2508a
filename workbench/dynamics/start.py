"""The start of a flexible-cage run: an optional rigid warm-up, then quasi-static modes.

A flexible cage started with q = 0 feels its centrifugal load, the guide film and the
pocket forces as a step: the modes ring at their own frequencies and the crack-root
stress overshoots to about twice its static value (59.3 MPa = 2 x 29.6 MPa at 44.6 us on
the 1.5 mm mesh). Started instead from the quasi-static deformation, the modal
equation's rotating-frame equilibrium (q' = q'' = 0, theta'' = 0 in
``flexible.CageBody.accelerations``),

    (K - omega^2 P) q0 = Phi^T F(y0, q0) + omega^2 a,

there is nothing to ring: the stress starts at its quasi-static value (Shabana 2020 ch. 5
for the equation; the same start as the "static equilibrium" initial condition of
flexible-body codes, e.g. MSC Adams/Flex, Exudyn's static solver before a dynamic run).
The forces depend on q through the wall displacements, so q0 is the root of
r(q) = (K - omega^2 P) q - Phi^T F(q) - omega^2 a, started from the linear solution with
the forces of q = 0 (one Newton-free fixed point step is exact when no roller touches a
wall) and refined with scipy's ``root`` (hybr) when they do.

``warm_up``: before the flexible cage is switched on, the same model with the modes held at
zero (``BearingModel.freeze_modes``, the rigid cage) is integrated for ``warmup_s`` so the
cage reaches its running state (speed, film eccentricity, pocket contacts); q0 is then
the quasi-static deformation under the forces of that state.
"""

from __future__ import annotations

import numpy as np

from workbench.errors import ConfigError, SolverError


def orbit_perturbation(n_rollers: int, amplitude_rad: float, seed: int) -> np.ndarray:
    """(Z,) rad: amplitude * xi_j, xi_j ~ U(-1, 1) from numpy's default_rng(seed)."""
    if not (np.isfinite(amplitude_rad) and amplitude_rad >= 0):
        raise ConfigError("dynamics.initial_orbit_perturbation_urad", amplitude_rad * 1e6, ">= 0")
    return amplitude_rad * np.random.default_rng(int(seed)).uniform(-1.0, 1.0, n_rollers)


def perturb_orbit_angles(layout, y: np.ndarray, amplitude_rad: float, seed: int) -> np.ndarray:
    """A copy of state ``y`` whose roller orbit angles are moved by ``orbit_perturbation``
    (one realisation of the start; amplitude 0 returns y unchanged)."""
    y = np.array(y, dtype=float)
    if amplitude_rad:
        y[layout.pos("orbit")] += orbit_perturbation(layout.n_rollers, amplitude_rad, seed)
    return y


def realisation_of(opts) -> tuple[float, int]:
    """(amplitude rad, seed) of ``DynamicsOptions`` (None = 0 urad, seed 0)."""
    urad = opts.initial_orbit_perturbation_urad or 0.0
    return 1e-6 * float(urad), int(opts.realisation_seed or 0)


def quasi_static_modes(model, t: float, y: np.ndarray, tol: float = 1e-9) -> np.ndarray:
    """q0 of (K - omega^2 P) q0 = Phi^T F(y, q0) + omega^2 a at state y (module docstring)."""
    cage, lay = model.cage, model.layout
    n = lay.n_modes
    if n == 0:
        return np.zeros(0)
    omega = float(y[lay.vel("cage")][2])
    A = np.diag(cage.modal_stiffness) - omega**2 * cage.P
    yy = y.copy()
    yy[lay.vel("modal")] = 0.0
    frozen = model.freeze_modes
    model.freeze_modes = False
    try:

        def forces(q):
            yy[lay.pos("modal")] = q
            return model.modal_force(t, yy) + omega**2 * cage.a

        q = np.linalg.solve(A, forces(np.zeros(n)))
        scale = np.maximum(np.abs(np.diag(A)), 1.0)
        r = A @ q - forces(q)
        if np.max(np.abs(r) / scale) > tol * max(np.max(np.abs(q)), 1e-12):
            from scipy.optimize import root

            sol = root(
                lambda x: (A @ x - forces(x)) / scale, q, method="hybr", options={"xtol": 1e-13}
            )
            if not sol.success:
                raise SolverError(f"quasi-static modal start did not converge: {sol.message}")
            q = sol.x
    finally:
        model.freeze_modes = frozen
    return q


def flexible_start(model, t: float, y: np.ndarray) -> np.ndarray:
    """State y with the modal coordinates at their quasi-static values and q' = 0."""
    lay = model.layout
    y = np.array(y, dtype=float)
    if lay.n_modes:
        y[lay.vel("modal")] = 0.0
        y[lay.pos("modal")] = quasi_static_modes(model, t, y)
    return y


def warm_up(model, y0: np.ndarray, warmup_s: float, **integrate_kw) -> tuple[float, np.ndarray]:
    """Integrate the rigid cage (modes held at zero) over [0, warmup_s]; (t_end, y_end)."""
    from workbench.dynamics.integrate import integrate

    if warmup_s <= 0:
        return 0.0, np.asarray(y0, dtype=float)
    frozen = model.freeze_modes
    model.freeze_modes = True
    try:
        res = integrate(model, y0, (0.0, warmup_s), t_eval=np.array([warmup_s]), **integrate_kw)
    finally:
        model.freeze_modes = frozen
        model.refresh()
    y = res.y[-1].copy()
    lay = model.layout
    y[lay.pos("modal")] = 0.0
    y[lay.vel("modal")] = 0.0
    return float(res.t[-1]), y
