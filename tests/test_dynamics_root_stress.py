"""The per-step root-stress evaluation: one operator, candidate elements, closed-form principal."""

from __future__ import annotations

import copy
import types

import numpy as np
import pytest

from workbench.config import n1013
from workbench.config.reduction import ReductionOptions
from workbench.dynamics.root_stress import (
    RootStressOperator,
    RootStressRecorder,
    max_principal,
)
from workbench.fe import FEModel
from workbench.fe.stress import principal_stresses, von_mises
from workbench.reduction import reduce_cage
from workbench.testing import synthetic_cage


@pytest.fixture(scope="module")
def reduced():
    mesh = synthetic_cage(n_pockets=6)
    opts = ReductionOptions(n_modes=8, n_guide_patches=4)
    return reduce_cage(mesh, FEModel(mesh, n1013().cage_material), opts).select(count=10)


@pytest.fixture(scope="module")
def bearing_cage():
    """A synthetic cage with one pocket per roller of the N1013 preset (the integrations)."""
    cfg = n1013()
    mesh = synthetic_cage(n_pockets=cfg.bearing.n_rollers)
    opts = ReductionOptions(n_modes=8, n_guide_patches=8)
    return reduce_cage(mesh, FEModel(mesh, cfg.cage_material), opts).select(count=10)


def test_max_principal_closed_form_matches_eigvalsh():
    rng = np.random.default_rng(0)
    s = rng.normal(size=(2000, 6)) * 1e7
    s[0] = [1e6, 1e6, 1e6, 0, 0, 0]  # hydrostatic: J2 = 0
    s[1] = [5e6, -2e6, 0, 0, 0, 0]
    assert np.allclose(max_principal(s), principal_stresses(s)[:, 0], rtol=0, atol=1e-7 * 1e7)


def test_operator_is_the_reduced_cages_root_stress(reduced):
    # B x with x = [q, f, omega^2] reproduces Psi q + S_res f + omega^2 sigma_cf,res
    op = RootStressOperator(reduced)
    rng = np.random.default_rng(1)
    q = rng.normal(size=reduced.n_modes) * 1e-6
    f = rng.normal(size=(len(reduced.interface_names), 3)) * 10.0
    ref = reduced.root_stress(q, f, 300.0)
    got = op.stress(op.vector(q, f, 300.0))
    assert np.allclose(got, ref, rtol=1e-12, atol=1e-9 * np.abs(ref).max())
    idx = np.array([0, 3, 5])
    assert np.allclose(op.stress(op.vector(q, f, 300.0), idx), ref[idx], rtol=1e-12)


class _Model:
    """The recorder's view of a model: the state layout and the interface forces of a state."""

    compiled = cage = None  # no compiled kernel, no cage body (the recorder's numpy path)

    def __init__(self, reduced, forces):
        n = reduced.n_modes
        self.layout = types.SimpleNamespace(
            pos=lambda g: {"modal": slice(0, n), "cage": slice(n, n + 3)}[g],
            vel=lambda g: {"cage": slice(n + 3, n + 6)}[g],
        )
        self.forces = forces

    def interface_forces(self, t, y):
        return self.forces[int(round(t))]


def test_candidates_with_the_bound_keep_the_running_and_revolution_maxima_exact(reduced):
    # 300 random states, the cage turning 2 pi in 50 steps; with only 3 candidate elements
    # (among a front that does not hold the max) the step values are a lower bound, but
    # every step that reaches its revolution's max so far is exact: the running maximum, its
    # time, the tensor at it and the per-revolution maxima equal those over every element
    from workbench.post.statistics import revolution_extremes

    rng = np.random.default_rng(2)
    n, r = reduced.n_modes, len(reduced.interface_names)
    q0, f0 = rng.normal(size=n) * 1e-6, rng.normal(size=(r, 3)) * 20.0
    # one load case, weaker by 10 % each revolution, with a 0.2 % wobble from step to step
    wobble = (1 - 0.1 * (np.arange(300) // 50))[:, None] * (
        1 + 0.002 * rng.normal(size=(300, n + 3 * r))
    )
    states = [
        np.r_[q0 * wobble[k, :n], 0, 0, 2 * np.pi * k / 50 + 0.01, 0, 0, 300.0] for k in range(300)
    ]
    forces = [f0 * wobble[k, n:].reshape(r, 3) for k in range(300)]
    model = _Model(reduced, forces)
    coolest = np.argsort(von_mises(reduced.root_stress(q0, f0, 300.0)))[:6]
    rec = RootStressRecorder(model, reduced, n_candidates=3, front=coolest)
    assert rec._subset
    exact = []
    for k, y in enumerate(states):
        rec(float(k), y)
        exact.append(von_mises(reduced.root_stress(y[:n], forces[k], 300.0)).max())
    exact = np.array(exact)
    st = rec.steps()
    got = st.von_mises_pa
    assert np.all(got <= exact * (1 + 1e-12))
    assert rec.max_pa == pytest.approx(exact.max(), rel=1e-12)
    assert rec.t_of_max_s == float(np.argmax(exact))
    assert rec.off_front_maxima > 0
    per_got = revolution_extremes(st.time_s, got, st.cage_angle_rad, 0.0)
    per_exact = revolution_extremes(st.time_s, exact, st.cage_angle_rad, 0.0)
    assert per_got.max_pa.size == 5
    assert np.allclose(per_got.max_pa, per_exact.max_pa, rtol=1e-12, atol=0)
    assert np.array_equal(per_got.t_of_max_s, per_exact.t_of_max_s)
    k_max = int(np.argmax(exact))
    ref = reduced.root_stress(states[k_max][:n], forces[k_max], 300.0)
    assert np.allclose(rec.tensor_at_max, ref, rtol=1e-12, atol=1e-9 * np.abs(ref).max())
    # small changes of the state stay inside the bound: no further full evaluation
    quiet = RootStressRecorder(_Model(reduced, [forces[0]] * 50), reduced, n_candidates=3)
    for k in range(50):
        y = states[0].copy()
        y[:n] *= 1 + 1e-6 * k
        quiet(float(k), y)
    assert quiet.full_evaluations == 1 and quiet.partial_evaluations == 0
    # the full evaluation at every step (no subset) gives the exact series
    full = RootStressRecorder(model, reduced, n_candidates=10**6)
    assert not full._subset
    for k, y in enumerate(states):
        full(float(k), y)
    assert np.allclose(full.steps().von_mises_pa, exact, rtol=1e-12)


def test_front_evaluation_gives_the_full_running_max_on_a_short_run(monkeypatch, bearing_cage):
    # a real integration (synthetic Z-pocket cage, Craig-Bampton, 0.3 ms): the recorder on
    # 4 candidates among a front of the 6 elements coolest at the maximum gives the same running maximum,
    # at the same step, as the evaluation of every element at every step
    from workbench.dynamics.simulate import simulate

    cfg = n1013()
    red = copy.deepcopy(bearing_cage)  # a test may change its root_front_mask
    made = []
    init = RootStressRecorder.__init__

    def record(self, *a, **kw):
        kw.setdefault("n_candidates", n_candidates)
        init(self, *a, **kw)
        made.append(self)

    monkeypatch.setattr(RootStressRecorder, "__init__", record)
    k = len(red.root_element_ids)
    n_candidates = 10**6
    red.root_front_mask = np.ones(k, dtype=bool)
    simulate(cfg, reduced=red, duration_s=3e-4, progress=False)
    full = made[-1]
    assert not full._subset
    coolest = np.argsort(von_mises(full.tensor_at_max))[:6]
    red.root_front_mask = np.isin(np.arange(k), coolest)
    n_candidates = 4
    simulate(cfg, reduced=red, duration_s=3e-4, progress=False)
    cheap = made[-1]
    assert cheap._subset and cheap.samples == full.samples
    assert cheap.max_pa == pytest.approx(full.max_pa, rel=1e-12)
    assert cheap.t_of_max_s == full.t_of_max_s
    assert np.allclose(cheap.tensor_at_max, full.tensor_at_max, rtol=1e-10)
    assert cheap.off_front_maxima > 0  # the max lay off this front: the bound caught it


def test_stress_measures_kernel_matches_numpy():
    from workbench.dynamics.root_stress import stress_measures
    from workbench.fe.stress import voigt_to_tensor

    rng = np.random.default_rng(4)
    s = rng.normal(size=(64, 6)) * 1e7
    n = np.array([0.3, -0.8, 0.2])
    n /= np.linalg.norm(n)
    vm, s1, op = stress_measures(s, n)
    on = np.einsum("i,kij,j->k", n, voigt_to_tensor(s), n)
    assert vm == pytest.approx(von_mises(s).max(), rel=1e-13)
    assert s1 == pytest.approx(principal_stresses(s)[:, 0].max(), rel=1e-12)
    assert op == pytest.approx(on[np.argmax(np.abs(on))], rel=1e-13)
    assert stress_measures(s, None)[2] == pytest.approx(s1, rel=1e-12)  # no crack normal


def test_state_at_a_peak_between_samples_is_recovered_by_reintegration(monkeypatch, bearing_cage):
    """The running maximum at an accepted step between two output samples: the state there,
    re-integrated from the sample before it (dynamics.peaks.state_at), gives back the
    recorded root stress (an independent record of the main integration) to the
    integrators' tolerance, while the nearest output sample does not."""
    import importlib

    from workbench.dynamics.peaks import revolution_peak_steps, state_at

    sim_mod = importlib.import_module("workbench.dynamics.simulate")  # the module, not the function

    cfg = n1013()
    red = copy.deepcopy(bearing_cage)  # a test may change its root_front_mask
    seen = {}
    dataset_of = sim_mod.simulation_dataset

    def capture(model, res, recorder=None, attrs=None):
        seen.update(model=model, res=res, rec=recorder)
        return dataset_of(model, res, recorder, attrs)

    monkeypatch.setattr(sim_mod, "simulation_dataset", capture)
    sim_mod.simulate(cfg, reduced=red, duration_s=5e-4, output_rate_hz=1e4, progress=False)
    model, res, rec = seen["model"], seen["res"], seen["rec"]
    assert rec.samples > 3 * res.t.size  # steps between the samples
    t_max = rec.t_of_max_s - rec.t_offset
    assert np.min(np.abs(res.t - t_max)) > 1e-6  # the maximum lies between samples
    lay = model.layout

    def root_vm(t, y):
        f = model.interface_forces(t, y)
        return von_mises(red.root_stress(y[lay.pos("modal")], f, y[lay.vel("cage")][2])).max()

    y = state_at(model, res.t, res.y, t_max, model.atol_from_options(cfg.dynamics))
    again = root_vm(t_max, y)
    assert again == pytest.approx(rec.max_pa, rel=2e-3)
    i = int(np.argmin(np.abs(res.t - t_max)))
    at_sample = root_vm(res.t[i], res.y[i])
    assert abs(at_sample - rec.max_pa) > 10 * abs(again - rec.max_pa)
    # no complete cage revolution in 0.5 ms: no revolution peaks
    assert revolution_peak_steps(rec.steps()).size == 0


def test_revolution_peaks_are_the_largest_step_of_each_complete_revolution():
    from workbench.contracts import RootStressSteps
    from workbench.dynamics.peaks import revolution_peak_steps

    t = np.linspace(0.0, 1.0, 4001)
    angle = 2 * np.pi * 3.5 * t  # 3.5 turns: 3 complete ones after settle 0
    vm = 1e6 * (1.0 + 0.1 * np.sin(40 * t))
    hot = [500, 1700, 2600, 3900]  # the last one is in the partial revolution
    vm[hot] = [5e6, 6e6, 7e6, 9e6]
    steps = RootStressSteps(
        time_s=t,
        von_mises_pa=vm,
        max_principal_pa=vm,
        opening_pa=vm,
        cage_angle_rad=angle,
        settle_s=0.0,
    )
    assert revolution_peak_steps(steps).tolist() == hot[:3]
