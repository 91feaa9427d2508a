"""Integration plumbing: the compiled Jacobian, CVODE vs BDF, failures reported clearly."""

from __future__ import annotations

import numpy as np
import pytest

from workbench.config import n1013
from workbench.dynamics.flexible import cage_body_from_reduced
from workbench.dynamics.integrate import integrate
from workbench.dynamics.model import BearingModel
from workbench.errors import ConfigError, SolverError
from workbench.testing import SyntheticRingCage


def _perturbed_state(model, rng):
    y, _ = model.quasi_static_state()
    lay = model.layout
    y[lay.pos("cage")] += [3e-5, -2e-5, 0.0014]  # rollers on pocket walls
    y[lay.vel("radius")] += rng.normal(size=model.n_rollers) * 0.01
    if lay.n_modes:
        y[lay.pos("modal")] = rng.normal(size=lay.n_modes) * 1e-6
        y[lay.vel("modal")] = rng.normal(size=lay.n_modes) * 1e-3
    return y


@pytest.mark.parametrize("flexible", [False, True])
def test_compiled_jacobian_matches_central_differences(flexible):
    cfg = n1013()
    cage = cage_body_from_reduced(SyntheticRingCage(cfg, n_pairs=3)) if flexible else None
    model = BearingModel.from_config(cfg, cage=cage)
    y = _perturbed_state(model, np.random.default_rng(0))
    J = model.compiled.jac(0.0, y)
    scale = model.atol_vector() * 1e2
    ref = np.zeros_like(J)
    for c in range(y.size):
        h = 1e-6 * max(abs(y[c]), scale[c])
        yp, ym = y.copy(), y.copy()
        yp[c] += h
        ym[c] -= h
        # central differences of the numpy reference model (BearingModel.evaluate)
        ref[:, c] = (model.evaluate(0.0, yp) - model.evaluate(0.0, ym)) / (2 * h)
    row_scale = np.abs(ref).max(axis=1, keepdims=True) + 1e-30
    # forward (compiled) vs central differences: agreement to 2 % of each row's largest entry
    assert np.max(np.abs(J - ref) / row_scale) < 0.02
    # and the same structure: every entry the reference sees is present
    assert np.all((np.abs(ref) > 1e-6 * row_scale) <= (J != 0))


def test_cvode_and_scipy_bdf_agree():
    model = BearingModel.from_config(n1013())
    y0, _ = model.quasi_static_state()
    T = 2e-4
    t_eval = np.linspace(0, T, 5)
    a = integrate(model, y0, (0, T), method="cvode", rtol=1e-6, t_eval=t_eval)
    b = integrate(model, y0, (0, T), method="bdf", rtol=1e-6, t_eval=t_eval)
    lay = model.layout
    assert a.t.shape == b.t.shape == (5,)
    # inner-ring centre within 1 % of its displacement, cage speed within 1e-5 relative
    di = np.abs(a.y[:, lay.pos("inner")] - b.y[:, lay.pos("inner")]).max()
    assert di < 0.01 * np.abs(b.y[:, lay.pos("inner")]).max()
    wa, wb = a.y[-1, lay.vel("cage")][2], b.y[-1, lay.vel("cage")][2]
    assert abs(wa - wb) < 1e-5 * abs(wb)


def test_failure_names_time_step_and_contact():
    model = BearingModel.from_config(n1013())
    y0, _ = model.quasi_static_state()
    for t_eval in (None, np.array([0.0, 1e-3])):  # one-step mode and CVODE's own step limit
        with pytest.raises(SolverError, match=r"t = .* most penetrated contact: roller \d+"):
            integrate(model, y0, (0, 1e-3), method="cvode", max_steps=5, t_eval=t_eval)
    with pytest.raises(SolverError, match=r"more than 5 steps"):
        integrate(model, y0, (0, 1e-3), method="bdf", max_steps=5)


def test_unknown_method_is_refused():
    model = BearingModel.from_config(n1013())
    with pytest.raises(ConfigError, match="dynamics.method"):
        integrate(model, np.zeros(model.layout.size), (0, 1e-3), method="rk4")
