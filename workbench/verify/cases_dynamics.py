"""Verification cases of the dynamic bearing model (workbench.dynamics model, integrate, flexible).

Each case returns ``Check`` objects with its reference, source and tolerance;
tests/test_dynamics_model*.py and test_dynamics_flexible*.py call them through
``assert_case``. Keyword options let a test inject a wrong input to prove the
case can fail.
"""

from __future__ import annotations

import copy
import math

import numpy as np

from workbench.verify.core import Check, case


def _cfg(gravity: bool = False):
    from workbench.config import n1013

    cfg = n1013()
    cfg.dynamics.gravity = gravity
    return cfg


@case("dynamics.quasi_static_load_distribution", stage="dynamics", quick=True)
def quasi_static_load_distribution(clearance_scale: float = 1.0, **_) -> list[Check]:
    """Roller loads and radial stiffness of the dynamic model's equilibrium vs Stribeck/Harris.

    The dynamic model's own force balance (``BearingModel.quasi_static_state``: rollers
    balanced radially with their centrifugal force, rings by the load and the support)
    against the independent quasi-static solution of ``workbench.dynamics.quasistatic``
    (rigid rings, I_j = delta_r cos psi_j - Pd/2, contacts in series). Radial stiffness:
    central difference of the model's equilibrium (load +-5 %) against the analytic
    k_r = sum cos^2 psi dQ/dI. ``clearance_scale`` != 1 perturbs only the model (a test
    uses it to show the case fails).
    """
    from workbench.dynamics.model import BearingModel
    from workbench.dynamics.quasistatic import load_distribution

    cfg = _cfg()
    model = BearingModel.from_config(cfg)
    model.clearance *= clearance_scale
    model.refresh()
    F = float(np.linalg.norm(model.load))
    _, info = model.quasi_static_state()
    w_c, _ = model.rolling_speeds()
    Fc = model.roller_mass * model.pitch_radius * w_c**2
    ref = load_distribution(
        F,
        model.n_rollers,
        cfg.bearing.radial_clearance_mm * 1e-3,
        model.laws.K_inner,
        model.laws.K_outer,
        centrifugal_force=Fc,
        phase=math.pi / 2,
        exponent=model.laws.exponent,
    )
    Qmax_ref = float(np.max(ref.Q_inner))
    err = float(np.max(np.abs(info["inner_Q"] - ref.Q_inner)) / Qmax_ref)
    d = info["inner_displacement"] - info["outer_displacement"]
    delta_r = float(-d[1])

    def displacement(load):
        m = copy.deepcopy(model)
        m.load = model.load * load / F
        _, inf = m.quasi_static_state()
        dd = inf["inner_displacement"] - inf["outer_displacement"]
        return float(-dd[1])

    dF = 0.05 * F
    k_model = 2 * dF / (displacement(F + dF) - displacement(F - dF))
    src = "Harris & Kotzalas 2007 Vol. 1 ch. 7 (workbench.dynamics.quasistatic.load_distribution)"
    return [
        Check("max |Q_model - Q_ref| / Q_max (roller-inner loads)", err, 0.0, src, 0.03, "abs"),
        Check("Q_max of the model (N)", float(np.max(info["inner_Q"])), Qmax_ref, src, 0.03),
        Check("inner-ring displacement along the load (m)", delta_r, ref.delta_r, src, 0.03),
        Check(
            "radial stiffness dFr/ddelta_r (N/m)",
            k_model,
            ref.stiffness,
            src + ", analytic derivative",
            0.03,
        ),
    ]


def _run(model, y0, T, rtol=1e-6, n=41, method="cvode", atol=None):
    from workbench.dynamics.integrate import integrate

    return integrate(
        model, y0, (0.0, T), method=method, rtol=rtol, atol=atol, t_eval=np.linspace(0, T, n)
    )


@case("dynamics.pure_rolling_cage_speed", stage="dynamics", quick=True)
def pure_rolling_cage_speed(
    speed_error: float = 0.02, duration_s: float = 2e-2, traction: bool = True, **_
) -> list[Check]:
    """High traction, no drag: the cage settles at the epicyclic speed n_i (1 - Dw/dm)/2.

    Start from the quasi-static state with cage and rollers ``speed_error`` (2 %) too
    slow; traction (mu_s = mu_d = 0.3, v_s = 1 mm/s) drives them to rolling. Mean cage
    speed over the last half of the 20 ms run (the cage whirls on its guide land, so the
    mean needs several whirl periods) vs n_i (1 - Dw/dm)/2 (1 %); the loaded rollers'
    spin vs pure rolling on the outer race, omega_r = -2 r omega_orbit / Dw (1 %).
    ``traction=False`` removes the drive (the cage then stays 2 % slow: the case fails).
    """
    from workbench.dynamics.model import BearingModel

    cfg = _cfg()
    model = BearingModel.from_config(cfg)
    L = model.laws
    L.mu_s = L.mu_d = 0.3
    L.v_s, L.v_d = 1e-2, 2e-2
    L.drag = L.cage_drag = False
    L.eta = 0.0
    L.traction = traction
    y0, info = model.quasi_static_state()
    lay = model.layout
    for g in ("orbit", "spin"):
        y0[lay.vel(g)] *= 1.0 - speed_error
    y0[lay.vel("cage")][2] *= 1.0 - speed_error
    res = _run(model, y0, duration_s, rtol=1e-5)
    half = res.t >= 0.5 * duration_s
    w_cage = float(np.mean(res.y[half][:, lay.vel("cage")][:, 2]))
    ref = model.inner_speed * 0.5 * (1 - model.roller_diameter / (2 * model.pitch_radius))
    loaded = np.argmax(info["inner_Q"])
    orbit = res.y[half][:, lay.vel("orbit")][:, loaded]
    spin = res.y[half][:, lay.vel("spin")][:, loaded]
    r = res.y[half][:, lay.pos("radius")][:, loaded]
    spin_ref = float(np.mean(-2 * r * orbit / model.roller_diameter))
    src = "epicyclic kinematics, Harris & Kotzalas 2007 Vol. 1 ch. 9"
    return [
        Check("mean cage speed (rad/s)", w_cage, ref, src, 0.01),
        Check("spin of the most loaded roller (rad/s)", float(np.mean(spin)), spin_ref, src, 0.01),
    ]


@case("dynamics.energy_conservation", stage="dynamics", quick=True)
def energy_conservation(dissipation: bool = False, duration_s: float = 5e-4, **_) -> list[Check]:
    """Without dissipation the mechanical energy is conserved to the integrator tolerance.

    Conservative copy of the N1013 model (no traction, damping, drag or film), gravity on,
    running at speed; the inner ring is kicked with 0.05 m/s so that rollers, rings and
    cage vibrate. Energy drift max |E(t) - E(0)| relative to the injected kinetic energy
    must stay below 1 % (rtol 1e-9, atol 1e-11 m on positions; BDF's own numerical
    dissipation is ~0.1 % here). ``dissipation=True`` keeps the contact damping (fails).
    """
    from workbench.dynamics.model import BearingModel

    model = BearingModel.from_config(_cfg(gravity=True))
    y0, _ = model.quasi_static_state()
    cons = model.conservative()
    if dissipation:
        cons.laws.c_race = model.laws.c_race
        cons.refresh()
    lay = model.layout
    v0 = 0.05
    y0[lay.vel("inner")] = [0.0, -v0]
    res = _run(cons, y0, duration_s, rtol=1e-9, atol=cons.atol_vector(length_m=1e-11))
    E = np.array([cons.mechanical_energy(t, y) for t, y in zip(res.t, res.y, strict=True)])
    injected = 0.5 * cons.inner_mass * v0**2
    drift = float(np.max(np.abs(E - E[0])) / injected)
    return [
        Check(
            "max |E - E0| / injected energy",
            drift,
            0.0,
            "Lagrangian mechanics: conservative system (no dissipative force)",
            0.01,
            "abs",
        )
    ]


@case("dynamics.cage_angular_momentum", stage="dynamics", quick=True)
def cage_angular_momentum(drop_coriolis: bool = False, **_) -> list[Check]:
    """A free flexible cage (floating frame, 20 ring modes) conserves H = I(q) w + h(q).q' and E.

    Synthetic ring cage spinning at 284 rad/s with all modes excited, no damping, no
    force; 2 ms with DOP853 (rtol 1e-11). ``drop_coriolis=True`` zeroes the Coriolis
    matrix G in the equations but not in H (the case must then fail).
    """
    from scipy.integrate import solve_ivp

    from workbench.dynamics.flexible import cage_body_from_reduced
    from workbench.testing import SyntheticRingCage

    cfg = _cfg()
    red = SyntheticRingCage(cfg, n_pairs=10, damping_ratio=0.0)
    body = cage_body_from_reduced(red, cfg.cage.pocket_walls)
    n = body.n_modes
    eq_body = copy.deepcopy(body)
    if drop_coriolis:
        eq_body.G = np.zeros_like(body.G)
    rng = np.random.default_rng(1)
    q0 = 1e-4 * rng.standard_normal(n) / np.sqrt(np.arange(1, n + 1))
    dq0 = q0 * np.sqrt(body.modal_stiffness) * 0.5

    def f(t, s):
        w, q, dq = s[0], s[2 : 2 + n], s[2 + n :]
        acc, qdd = eq_body.accelerations(np.zeros(2), 0.0, np.zeros(n), w, q, dq)
        return np.concatenate(([acc[2], w], dq, qdd))

    s0 = np.concatenate(([284.0, 0.0], q0, dq0))
    period = 2 * math.pi / math.sqrt(body.modal_stiffness.max())
    sol = solve_ivp(f, (0, 2e-3), s0, method="DOP853", rtol=1e-11, atol=1e-16, max_step=period / 4)
    H = np.array([body.angular_momentum(s[0], s[2 : 2 + n], s[2 + n :]) for s in sol.y.T])
    E = np.array([body.energy(np.zeros(2), s[0], s[2 : 2 + n], s[2 + n :]) for s in sol.y.T])
    E_el = 0.5 * np.sum(dq0**2 + body.modal_stiffness * q0**2)
    # scale of the deformation part of H, h(q).q', so that the check sees the coupling terms
    H_def = max(abs((body.c - body.G @ s[2 : 2 + n]) @ s[2 + n :]) for s in sol.y.T)
    return [
        Check(
            "max |H - H0| / max |h(q).q'|",
            float(np.max(np.abs(H - H[0])) / H_def),
            0.0,
            "conservation of angular momentum (Shabana 2020 ch. 5 floating frame)",
            1e-6,
            "abs",
        ),
        Check(
            "max |E - E0| / E_elastic",
            float(np.max(np.abs(E - E[0])) / E_el),
            0.0,
            "conservation of energy",
            1e-5,
            "abs",
        ),
    ]


@case("dynamics.frozen_modes_equal_rigid", stage="dynamics", quick=True)
def frozen_modes_equal_rigid(mass_scale: float = 1.0, **_) -> list[Check]:
    """The flexible cage with its modes frozen gives the rigid-cage right-hand side.

    Rigid model vs flexible model (20 synthetic ring modes, ``freeze_modes``) at the same
    rigid state (quasi-static start, the cage shifted 40 um and turned so that rollers
    press on pocket walls): max relative difference of every rigid-body derivative.
    ``mass_scale`` perturbs the flexible cage's mass (the case must then fail).
    """
    from workbench.dynamics.flexible import cage_body_from_reduced
    from workbench.dynamics.model import BearingModel
    from workbench.testing import SyntheticRingCage

    cfg = _cfg(gravity=True)
    rigid = BearingModel.from_config(cfg)
    body = cage_body_from_reduced(SyntheticRingCage(cfg, n_pairs=10), cfg.cage.pocket_walls)
    body.mass *= mass_scale
    flex = BearingModel.from_config(cfg, cage=body)
    flex.freeze_modes = True
    y_r, _ = rigid.quasi_static_state()
    lr, lf = rigid.layout, flex.layout
    y_r[lr.pos("cage")] += [4e-5, -1e-5, 0.0015]
    y_f = np.zeros(lf.size)
    for g in ("inner", "outer", "cage", "radius", "orbit", "spin"):
        y_f[lf.pos(g)] = y_r[lr.pos(g)]
        y_f[lf.vel(g)] = y_r[lr.vel(g)]
    d_r, info = rigid.evaluate(0.0, y_r, details=True)
    d_f = flex.evaluate(0.0, y_f)
    worst = 0.0
    for g in ("inner", "outer", "cage", "radius", "orbit", "spin"):
        a, b = d_r[lr.vel(g)], d_f[lf.vel(g)]
        worst = max(worst, float(np.max(np.abs(a - b)) / max(np.max(np.abs(a)), 1e-30)))
    pocket_force = float(np.max(info["pocket_plus_Q"] + info["pocket_minus_Q"]))
    return [
        Check(
            "max relative difference of the accelerations",
            worst,
            0.0,
            "identical equations for q = 0",
            1e-12,
            "abs",
        ),
        Check(
            "largest pocket force in the test state (N), must be loaded",
            pocket_force,
            1.0,
            "test-state sanity",
            0.0,
            "ge",
        ),
        Check(
            "modal accelerations when frozen",
            float(np.max(np.abs(d_f[lf.vel("modal")]))),
            0.0,
            "frozen modes",
            0.0,
            "abs",
        ),
    ]
