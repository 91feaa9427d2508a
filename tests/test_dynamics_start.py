"""Start of a flexible-cage run (quasi-static modes, warm-up, damping) and the root stress
evaluated at every accepted integrator step."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from workbench.config import n1013
from workbench.dynamics.integrate import integrate
from workbench.dynamics.root_stress import RootStressRecorder
from workbench.dynamics.simulate import build_model, simulate
from workbench.dynamics.start import flexible_start, quasi_static_modes
from workbench.fe.stress import von_mises
from workbench.post.history import root_stress_summary
from workbench.testing import SyntheticRingCage


def _ring_model(cfg=None, n_pairs=4):
    cfg = cfg or n1013()
    red = SyntheticRingCage(cfg, n_pairs=n_pairs)
    return cfg, red, build_model(cfg, red)


def test_quasi_static_modes_solve_the_rotating_frame_equilibrium():
    # (K - w^2 P) q0 = Phi^T F(y, q0) + w^2 a, also when rollers press on the walls (the
    # forces then depend on q0 through the wall displacements)
    cfg, red, model = _ring_model()
    lay = model.layout
    y, _ = model.quasi_static_state(cage_on_film=True)
    y[lay.pos("cage")][2] -= 0.003  # cage lags: rollers press on the +theta walls
    q0 = quasi_static_modes(model, 0.0, y)
    yq = y.copy()
    yq[lay.pos("modal")] = q0
    w = y[lay.vel("cage")][2]
    A = np.diag(model.cage.modal_stiffness) - w**2 * model.cage.P
    residual = A @ q0 - model.modal_force(0.0, yq) - w**2 * model.cage.a
    assert np.count_nonzero(model._terms(0.0, yq)["Q"][2]) > 3
    assert np.max(np.abs(residual)) <= 1e-8 * np.max(np.abs(A @ q0))
    # and the linear guess with the forces of q = 0 is not that solution (the contact matters)
    q_lin = np.linalg.solve(A, model.modal_force(0.0, y))
    assert np.max(np.abs(q_lin - q0)) > 1e-3 * np.max(np.abs(q0))


def _stress_vs_quasi_static(model, red, y0, t1=5e-4):
    opts = n1013().dynamics
    out = integrate(
        model,
        y0,
        (0.0, t1),
        t_eval=np.linspace(0.0, t1, 26),
        atol=model.atol_from_options(opts),
        max_step=1e-4,
    )
    rec = RootStressRecorder(model, red)
    lay = model.layout
    dev = []
    for t, y in zip(out.t, out.y, strict=True):
        yq = y.copy()
        yq[lay.pos("modal")] = quasi_static_modes(model, t, y)
        yq[lay.vel("modal")] = 0.0
        dev.append(von_mises(rec.stress(t, y)).max() / von_mises(rec.stress(t, yq)).max() - 1)
    return np.max(np.abs(dev))


def _whirl_profile():
    """The n1013 preset at the whirl profile's guide land (studies/profiles/whirl.toml)."""
    from workbench.config import load_toml
    from workbench.config.model import WorkbenchConfig

    return load_toml(WorkbenchConfig, Path(__file__).parents[1] / "studies/profiles/whirl.toml")


def test_flexible_start_has_no_start_transient():
    # started from its quasi-static deformation the cage's root stress follows the
    # quasi-static stress of the current loads (within 10 % over 0.5 ms); started from q = 0
    # (the former start) it is 100 % off at t = 0 and rings. Measured in the whirl regime
    # (0.25 mm guide clearance), where this bound was set; the land-guided default is below.
    cfg, red, model = _ring_model(_whirl_profile())
    y0, _ = model.quasi_static_state(cage_on_film=True)
    assert _stress_vs_quasi_static(model, red, flexible_start(model, 0.0, y0)) < 0.10
    assert _stress_vs_quasi_static(model, red, y0) > 0.5


@pytest.mark.xfail(
    strict=True,
    reason="issue 19 finding: in the land-guided default (0.05 mm guide clearance) the root "
    "stress starts at its quasi-static value (deviation 0 at t = 0) but departs by up to 13.7 % "
    "within 20 us and oscillates with a ~0.4 ms period over the first 0.5 ms (whirl profile: "
    "4 %). The guide film's x force rises from 0 to 0.12 N within 20 us of the start (0.57 N "
    "carries the weight; at 0.25 mm it stays 0): the cage is not at rest on the 25x stiffer "
    "film it starts on, and the load change rings the cage modes. Not yet fixed.",
)
def test_flexible_start_has_no_start_transient_in_the_land_guided_default():
    cfg, red, model = _ring_model()
    y0, _ = model.quasi_static_state(cage_on_film=True)
    assert _stress_vs_quasi_static(model, red, flexible_start(model, 0.0, y0)) < 0.10


def test_damping_and_warmup_options_change_the_run():
    cfg = n1013()
    red = SyntheticRingCage(cfg, n_pairs=3)
    for zeta in (0.01, 0.02, 0.05):
        body = build_model(cfg, red, damping_ratio=zeta).cage
        assert np.allclose(body.modal_damping, 2 * zeta * np.sqrt(body.modal_stiffness))
    cfg_w = dataclasses.replace(cfg, dynamics=dataclasses.replace(cfg.dynamics, warmup_s=2e-4))
    kw = dict(reduced=red, duration_s=2e-4, progress=False, output_rate_hz=20000)
    warm, cold = simulate(cfg_w, **kw), simulate(cfg, **kw)
    assert warm.time[0] == pytest.approx(2e-4) and warm.root_stress_steps.settle_s == 2e-4
    assert cold.time[0] == 0.0
    assert not np.allclose(
        warm.dataset["modal_q"].values, cold.dataset["modal_q"].values, rtol=1e-3, atol=0
    )
    d1 = simulate(cfg, damping=0.01, **kw).dataset["modal_q"].values
    d5 = simulate(cfg, damping=0.05, **kw).dataset["modal_q"].values
    assert not np.allclose(d1, d5, rtol=1e-6, atol=0)


def test_root_stress_is_evaluated_at_every_step():
    cfg = n1013()
    res = simulate(cfg, reduced=SyntheticRingCage(cfg, n_pairs=3), duration_s=5e-4, progress=False)
    st = res.root_stress_steps
    assert st.samples >= res.dataset.attrs["steps"]
    assert np.all(np.diff(st.time_s) > 0)
    summary = root_stress_summary(res)
    assert summary["samples"] >= res.dataset.attrs["steps"]
    assert summary["max_mpa"] == pytest.approx(st.von_mises_pa.max() * 1e-6)
    assert summary["initial_mpa"] > 0
    # the stored output history is interpolated, not cut: its root stress never exceeds
    # the running max over the steps by more than the interpolation error
    assert res.root_von_mises().max() <= 1.01 * st.von_mises_pa.max()


class _Impact:
    """A unit mass at 1 m/s hits a wall spring at x = d and bounces: a contact of
    pi sqrt(m/k) = 10 us from t = 102 us, between the 20 kHz output samples at 100 and 150 us
    (the bearing's impacts last ~15 us). Peak penetration v0 sqrt(m/k) = 3.18 um."""

    compiled = None
    d, v0 = 1.02e-4, 1.0
    k = (math.pi / 1e-5) ** 2

    def refresh(self):
        pass

    def rhs(self, t, y):
        return np.array([y[1], -self.k * max(y[0] - self.d, 0.0)])

    def atol_vector(self):
        return np.array([1e-9, 1e-4])

    def most_loaded_contact(self, t, y):
        return ""


@pytest.mark.parametrize("method", ["cvode", "bdf"])
def test_running_max_catches_an_impact_between_output_times(method):
    model = _Impact()
    seen = {"max": 0.0, "n": 0}

    def on_step(t, y):
        seen["max"] = max(seen["max"], y[0] - model.d)
        seen["n"] += 1

    t_out = np.linspace(0.0, 3e-4, 7)  # 20 kHz: samples at 100 and 150 us
    res = integrate(
        model,
        np.array([0.0, model.v0]),
        (0.0, 3e-4),
        method=method,
        rtol=1e-6,
        t_eval=t_out,
        on_step=on_step,
        max_step=5e-5,
    )
    true_peak = model.v0 / math.sqrt(model.k)
    assert seen["max"] >= 0.9 * true_peak  # the steps see the impact
    assert np.max(res.y[:, 0] - model.d) < 0.0  # every 20 kHz sample misses it
    assert seen["n"] >= res.nsteps
    assert np.allclose(res.t, t_out)
    # the interpolated outputs are the solution: after the bounce x = d - v0 (t - 112 us)
    assert res.y[-1, 0] == pytest.approx(model.d - model.v0 * (3e-4 - 1.12e-4), rel=2e-3)


@pytest.mark.slow
def test_initial_root_stress_is_the_static_solution_of_the_same_loads():
    """1.5 mm mesh, 1.88 mm crack, 30 of the reduced cage's modes (mesh + reduction ~1 min):
    the quasi-static start's root stress equals the static solution of the same film,
    wall and centrifugal loads with every mode quasi-static (which the reduction verifies
    against the full-FE free-body solve): measured 36.0918 vs 36.0906 MPa (3e-5, the spin
    softening omega^2 P of the start)."""
    from workbench.post.influence import static_root_stress
    from workbench.reduction.cache import reduced_cage_for_config

    cfg = n1013()
    cfg = dataclasses.replace(cfg, mesh=dataclasses.replace(cfg.mesh, size_mm=1.5))
    _, full = reduced_cage_for_config(cfg)
    sel = full.select(count=30)
    model = build_model(cfg, sel)
    y, _ = model.quasi_static_state(cage_on_film=True)
    y = flexible_start(model, 0.0, y)
    initial = von_mises(RootStressRecorder(model, sel).stress(0.0, y)).max()
    f = model.interface_forces(0.0, y)
    w = y[model.layout.vel("cage")][2]
    static = static_root_stress(full, f) + w**2 * np.asarray(full.root_stress_centrifugal)
    assert initial == pytest.approx(von_mises(static).max(), rel=0.02)
    assert np.abs(f[model.cage.guide_index]).sum() > 0.1  # the film load is in it


def test_orbit_perturbation_is_seeded_and_bounded():
    from workbench.dynamics.start import orbit_perturbation

    a = orbit_perturbation(13, 1e-6, 0)
    assert np.array_equal(a, orbit_perturbation(13, 1e-6, 0))  # the seed fixes the draw
    assert not np.allclose(a, orbit_perturbation(13, 1e-6, 1), rtol=0, atol=1e-9)
    assert np.all(np.abs(a) <= 1e-6) and np.abs(a).max() > 0.5e-6 and a.min() < 0 < a.max()
    assert np.array_equal(orbit_perturbation(13, 0.0, 3), np.zeros(13))


def test_initial_orbit_perturbation_changes_the_run():
    """dynamics.initial_orbit_perturbation_urad / realisation_seed move the start's orbit
    angles by exactly the seeded draw and change the run; the same seed repeats it."""
    from workbench.dynamics.start import orbit_perturbation, perturb_orbit_angles, realisation_of
    from workbench.errors import ConfigError

    cfg = n1013()
    red = SyntheticRingCage(cfg, n_pairs=3)
    model = build_model(cfg, red)
    y0, _ = model.quasi_static_state(cage_on_film=True)
    lay = model.layout
    y1 = perturb_orbit_angles(lay, y0, 1e-6, 2)
    np.testing.assert_allclose(  # to the rounding of angles up to 2 pi (ulp 9e-16)
        y1[lay.pos("orbit")] - y0[lay.pos("orbit")],
        orbit_perturbation(lay.n_rollers, 1e-6, 2),
        rtol=0,
        atol=4e-15,
    )
    others = np.ones(lay.size, dtype=bool)
    others[lay.pos("orbit")] = False
    np.testing.assert_array_equal(y1[others], y0[others])
    assert realisation_of(cfg.dynamics) == (0.0, 0)  # unset: the unperturbed start

    def run(**kw):
        c = dataclasses.replace(cfg, dynamics=dataclasses.replace(cfg.dynamics, **kw)).validate()
        return simulate(c, reduced=red, duration_s=2e-4, progress=False, output_rate_hz=20000)

    base, r0, r1 = (
        run(),
        run(initial_orbit_perturbation_urad=50.0, realisation_seed=0),
        run(initial_orbit_perturbation_urad=50.0, realisation_seed=1),
    )
    for key in ("modal_q", "guide_force"):
        b, p0, p1 = (np.asarray(r.dataset[key].values) for r in (base, r0, r1))
        assert not np.allclose(b, p0, rtol=1e-6, atol=0), key
        assert not np.allclose(p0, p1, rtol=1e-6, atol=0), key
    for bad in ({"initial_orbit_perturbation_urad": -1.0}, {"realisation_seed": -2}):
        with pytest.raises(ConfigError) as info:
            dataclasses.replace(cfg, dynamics=dataclasses.replace(cfg.dynamics, **bad)).validate()
        assert info.value.field == f"dynamics.{next(iter(bad))}"
