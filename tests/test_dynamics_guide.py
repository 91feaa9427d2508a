"""The guide film on the flexible cage: pressure field, patch loads, modal force, two lands."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from scipy.integrate import quad

from workbench.config import n1013
from workbench.dynamics.flexible import cage_body_from_reduced
from workbench.dynamics.laws.guidance import (
    guide_patch_forces,
    short_bearing_angular_pressure,
    short_bearing_guide,
)
from workbench.dynamics.model import BearingModel
from workbench.testing import SyntheticRingCage

CASES = [(0.3, 0.0, 800.0), (0.8, 0.0, -600.0), (0.6, 40.0, 700.0), (0.93, -25.0, 900.0)]


@pytest.mark.parametrize("eps, eps_dot, w", CASES)
def test_pressure_field_integrates_to_the_closed_form_forces(eps, eps_dot, w):
    # the angular pressure of the Reynolds short-bearing solution, integrated over the active
    # half-film, must give Ocvirk's closed-form radial and tangential forces (Childs 1993 ch. 3)
    C, L, R, eta = 2.5e-4, 2.35e-3, 0.039, 0.0136
    P = eta * R * L**3 / (2 * C**2)
    a, b = (0.0, math.pi) if w >= 0 else (-math.pi, 0.0)
    Fr = (
        P
        * quad(lambda t: short_bearing_angular_pressure(t, eps, eps_dot, w) * math.cos(t), a, b)[0]
    )
    Ft = (
        P
        * quad(lambda t: short_bearing_angular_pressure(t, eps, eps_dot, w) * math.sin(t), a, b)[0]
    )
    ref_r, ref_t = short_bearing_guide(eps * C, eps_dot * C, w, eta, L, C, R, 0.99)
    assert Fr == pytest.approx(float(ref_r), rel=1e-9)
    assert Ft == pytest.approx(float(ref_t), rel=1e-9)


@pytest.mark.parametrize("eps, eps_dot, w", CASES)
def test_patch_forces_sum_to_the_film_force_and_load_the_thin_side(eps, eps_dot, w):
    C, L, R, eta = 2.5e-4, 2.35e-3, 0.039, 0.0136
    P = eta * R * L**3 / (2 * C**2)
    psi, theta_c = 0.7, 0.3
    Fr, Ft = (float(v) for v in short_bearing_guide(eps * C, eps_dot * C, w, eta, L, C, R, 0.99))
    er, et = np.array([math.cos(psi), math.sin(psi)]), np.array([-math.sin(psi), math.cos(psi)])
    F = Fr * er + Ft * et
    angles = 2 * math.pi * np.arange(8) / 8
    out = np.zeros((8, 2))
    guide_patch_forces(F[0], F[1], psi, eps, eps_dot, w, P, 0.0, theta_c, angles, out)
    ct, st = math.cos(theta_c), math.sin(theta_c)
    total = np.array(
        [ct * out[:, 0].sum() - st * out[:, 1].sum(), st * out[:, 0].sum() + ct * out[:, 1].sum()]
    )
    assert np.allclose(total, F, rtol=1e-12, atol=1e-12 * np.abs(F).max())
    # the most loaded patch faces the thin film (angle psi + pi +- 90 deg in the cage frame)
    k = int(np.argmax(np.hypot(out[:, 0], out[:, 1])))
    gap = (angles[k] - (psi + math.pi - theta_c) + math.pi) % (2 * math.pi) - math.pi
    assert abs(gap) < math.pi / 2
    # the patch forces point outwards (pressure pushes the bore): f_k . e(angle_k) > 0 at the peak
    assert out[k] @ np.array([math.cos(angles[k]), math.sin(angles[k])]) > 0


def _model(cfg, **dyn):
    cfg = dataclasses.replace(cfg, dynamics=dataclasses.replace(cfg.dynamics, **dyn))
    body = cage_body_from_reduced(SyntheticRingCage(cfg, n_pairs=4), cfg.cage.pocket_walls)
    model = BearingModel.from_config(cfg, cage=body)
    return model


def _centred_state(model, ecc_ratio=0.2):
    y, _ = model.quasi_static_state()
    lay = model.layout
    C = model.laws.guide_clearance
    y[lay.pos("cage")][:2] = y[lay.pos("inner")] + ecc_ratio * C * np.array([0.6, -0.8])
    return y


def test_guide_film_loads_the_modes():
    # rollers in the pocket centres (no pocket contact), cage off-centre on its film:
    # the only modal force is the film's, Phi_g^T f_g, and it must not vanish
    cfg = n1013()
    model = _model(cfg)
    y = _centred_state(model)
    dy, info = model.evaluate(0.0, y, details=True)
    assert np.all(info["pocket_plus_Q"] == 0) and np.all(info["pocket_minus_Q"] == 0)
    patches = info["guide_patch_forces"]
    assert patches is not None and np.abs(patches).max() > 1e-3
    Qq = np.einsum("gcn,gc->n", model.cage.guide_modes, patches)
    assert np.linalg.norm(Qq) > 0.0
    # q = q' = 0, a = c = 0 (ring): q'' = Phi^T F exactly
    assert np.allclose(dy[model.layout.vel("modal")], Qq, rtol=1e-12, atol=0)
    # the compiled kernel applies the same modal force
    if model.compiled is not None:
        assert np.allclose(model.compiled.rhs(0.0, y)[model.layout.vel("modal")], Qq, rtol=1e-10)


def test_two_side_beam_lands_carry_a_quarter_of_one_wide_land():
    # short-bearing force ~ L^3: 2 (L/2)^3 = L^3/4 (Ocvirk); the option must change the answer
    cfg = n1013()
    two, one = _model(cfg, guide_lands="side_beams"), _model(cfg, guide_lands="single")
    assert two.laws.n_lands == 2 and one.laws.n_lands == 1
    assert two.laws.guide_width == pytest.approx(0.5 * one.laws.guide_width)
    y = _centred_state(two, 0.5)
    F2, M2, _ = two._guide(0.0, y)
    F1, M1, _ = one._guide(0.0, y)
    assert np.allclose(F2, 0.25 * F1, rtol=1e-12)
    assert M2 == pytest.approx(M1, rel=1e-12)  # Couette drag ~ total land area: unchanged


def test_film_modal_force_matches_the_continuous_pressure_and_can_fail():
    from workbench.verify.core import assert_case, run_case

    assert_case("dynamics.guide_film_on_the_bore")
    assert not all(r.passed for r in run_case("dynamics.guide_film_on_the_bore", lumping="uniform"))
