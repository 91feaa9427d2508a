"""The compiled BDF (``method="bdf_compiled"``) against closed forms, literature values and
CVODE; its statistics and failures.

* linear stiff systems with the exact solution exp(A t) y0: a second-order system of
  lightly damped slow modes and overdamped fast ones (1 Hz to 100 kHz), in its first-order
  form solved by the Schur complement (the bearing model's path) and as a general matrix;
* Robertson's stiff kinetics at t = 40 against the values of Hairer and Wanner, *Solving
  ODEs II* (2nd ed., sec. IV.10, table 10.1 reference solution);
* the rigid and the flexible bearing model against CVODE at tight tolerances: two
  independent BDF codes that must converge to the same trajectory.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.linalg import expm

from workbench.config import n1013
from workbench.dynamics.flexible import cage_body_from_reduced
from workbench.dynamics.integrate import integrate
from workbench.dynamics.integrators.compiled_bdf import bdf_solve
from workbench.dynamics.integrators.problems import linear_problem, robertson_problem
from workbench.dynamics.model import BearingModel
from workbench.errors import ConfigError, SolverError
from workbench.testing import SyntheticRingCage

#: (lu_rtol, carry_rate): scipy's own rules, and the defaults (LU kept over small step
#: changes, CVODE's Newton test)
MODES = [(0.0, False), (0.3, True)]


def _oscillators():
    rng = np.random.default_rng(1)
    m = 6
    Q, _ = np.linalg.qr(rng.normal(size=(m, m)))
    w = 2 * np.pi * np.array([1.0, 3.0, 1e2, 1e3, 1e4, 1e5])
    zeta = np.array([0.05, 0.05, 2.0, 2.0, 2.0, 2.0])
    K = Q @ np.diag(w**2) @ Q.T
    C = Q @ np.diag(2 * zeta * w) @ Q.T
    A = np.block([[np.zeros((m, m)), np.eye(m)], [-K, -C]])
    y0 = np.r_[rng.normal(size=m), np.zeros(m)]
    return A, y0, m


@pytest.mark.parametrize("mode", MODES)
@pytest.mark.parametrize("second_order", [True, False])
def test_stiff_linear_system_within_tolerance_of_exp_At(second_order, mode):
    A, y0, m = _oscillators()
    T = 1.0
    te = np.linspace(0.0, T, 51)
    exact = np.array([expm(A * t) @ y0 for t in te])
    prob = linear_problem(A, second_order=second_order)
    errors = []
    for rtol in (1e-5, 1e-7):
        r = bdf_solve(prob, y0, 0.0, T, rtol, rtol * 1e-3, t_eval=te, lu_rtol=mode[0],
                      carry_rate=mode[1])  # fmt: skip
        assert r.t.shape == te.shape and np.array_equal(r.t, te)
        ex, ev = np.abs(r.y - exact)[:, :m].max(), np.abs(r.y - exact)[:, m:].max()
        # global error within the tolerance order: <= 20 rtol of each half's largest value
        assert ex <= 20 * rtol * np.abs(exact[:, :m]).max()
        assert ev <= 20 * rtol * np.abs(exact[:, m:]).max()
        errors.append(ex)
        assert r.stats["max_order"] == 5  # a smooth solution: the highest order is reached
    # and it converges: 100x tighter tolerance, >= 10x smaller error
    assert errors[1] < errors[0] / 10


def test_second_order_form_is_checked():
    A, _, _ = _oscillators()
    B = A.copy()
    B[0, 0] = 1.0
    with pytest.raises(ConfigError, match="second_order"):
        linear_problem(B, second_order=True)


@pytest.mark.parametrize("mode", MODES)
def test_robertson_matches_the_reference_solution(mode):
    # Hairer & Wanner, Solving ODEs II, sec. IV.10: y(40) of Robertson's problem
    ref = np.array([0.7158270687, 9.185534764e-6, 0.2841637457])
    for rtol in (1e-4, 1e-6, 1e-8):
        atol = np.array([1e-8, 1e-14, 1e-8]) * rtol / 1e-4
        r = bdf_solve(robertson_problem(), np.array([1.0, 0.0, 0.0]), 0.0, 40.0, rtol, atol,
                      t_eval=np.array([40.0]), lu_rtol=mode[0], carry_rate=mode[1])  # fmt: skip
        assert np.all(np.abs(r.y[-1] / ref - 1.0) < 10 * rtol)
        # sane statistics: a stiff problem in a few hundred steps, a handful of Jacobians
        assert 20 < r.nsteps < 2000
        assert 1 <= r.njev <= 20
        assert r.stats["max_order"] >= 4


def test_every_step_output_and_step_budget():
    prob = robertson_problem()
    y0 = np.array([1.0, 0.0, 0.0])
    seen = []
    r = bdf_solve(prob, y0, 0.0, 1.0, 1e-6, 1e-10, on_step=lambda t, y: seen.append(t))
    assert r.t.size == r.nsteps + 1 and r.t[0] == 0.0 and r.t[-1] == 1.0
    assert np.all(np.diff(r.t) > 0)
    assert np.array_equal(np.asarray(seen), r.t[1:])  # on_step at every accepted step
    assert np.allclose(r.y.sum(axis=1), 1.0, atol=1e-9)  # mass conservation of the scheme
    with pytest.raises(SolverError, match="more than 7 steps"):
        bdf_solve(prob, y0, 0.0, 1.0, 1e-6, 1e-10, max_steps=7)


def _model(flexible):
    cfg = n1013()
    cage = cage_body_from_reduced(SyntheticRingCage(cfg, n_pairs=3)) if flexible else None
    return BearingModel.from_config(cfg, cage=cage)


@pytest.mark.parametrize("flexible", [False, True])
def test_bearing_trajectory_agrees_with_cvode(flexible):
    model = _model(flexible)
    lay = model.layout
    y0, _ = model.quasi_static_state(cage_on_film=True)
    T = 1e-3
    te = np.linspace(0.0, T, 11)
    groups = ["inner", "cage", "radius", "orbit"] + (["modal"] if flexible else [])
    dev = {}
    for rtol in (1e-6, 1e-8):
        atol = model.atol_vector() * rtol / 1e-5
        a = integrate(model, y0, (0, T), method="cvode", rtol=rtol, atol=atol, t_eval=te)
        b = integrate(model, y0, (0, T), method="bdf_compiled", rtol=rtol, atol=atol, t_eval=te)
        assert b.method == "bdf_compiled" and np.array_equal(b.t, te)
        assert not np.array_equal(a.y[1:], b.y[1:])  # the method choice changes the answer
        for g in groups:
            s = lay.pos(g)
            dev[g, rtol] = np.abs(a.y[:, s] - b.y[:, s]).max() / np.abs(a.y[:, s]).max()
        w_a, w_b = a.y[-1, lay.vel("cage")][2], b.y[-1, lay.vel("cage")][2]
        assert abs(w_a - w_b) < 100 * rtol * abs(w_a)
        # the step counts of two BDF codes on the same problem: within a factor 1.5
        assert 1 / 1.5 < b.nsteps / a.nsteps < 1.5
    for g in groups:
        # at rtol 1e-8 within 1e-5 of each group's largest value (modal: 1e-4, the synthetic
        # cage's modal coordinates pass through zero), and converging with the tolerance
        assert dev[g, 1e-8] < (1e-4 if g == "modal" else 1e-5), (g, dev[g, 1e-8])
        assert dev[g, 1e-8] < dev[g, 1e-6] / 10, g


def test_bearing_failure_names_time_step_and_contact():
    model = _model(False)
    y0, _ = model.quasi_static_state()
    with pytest.raises(
        SolverError, match=r"t = .*more than 5 steps.*most penetrated contact: roller \d+"
    ):
        integrate(model, y0, (0, 1e-3), method="bdf_compiled", max_steps=5)


def test_bearing_needs_the_compiled_model():
    model = _model(False)
    model.use_compiled = False
    with pytest.raises(ConfigError, match="bdf_compiled"):
        integrate(model, np.zeros(model.layout.size), (0, 1e-3), method="bdf_compiled")


def test_method_enters_the_config_hash():
    import dataclasses

    from workbench.config import config_hash

    cfg = n1013()
    other = dataclasses.replace(
        cfg, dynamics=dataclasses.replace(cfg.dynamics, method="bdf_compiled")
    )
    assert config_hash(cfg) != config_hash(other)


def test_simulate_offers_every_integrator_of_the_config():
    import typing

    from workbench.commands.simulate import INTEGRATORS
    from workbench.config.dynamics import DynamicsOptions

    hints = typing.get_type_hints(DynamicsOptions)
    assert set(INTEGRATORS) == set(typing.get_args(hints["method"]))
