"""Crack growth loop: physics helpers, stop reasons, resume, and the verification cases."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import integrate

from workbench.errors import ConfigError
from workbench.fracture import growth as G
from workbench.fracture.life import mts_kink_angle
from workbench.verify.core import assert_case


def test_mts_kink_matches_life_and_pure_mode_two():
    for k1, k2 in ((1.0, 0.0), (1.0, 0.5), (0.3, -1.0), (0.0, 1.0)):
        assert G.mts_kink(k1, k2) == pytest.approx(mts_kink_angle(k1, k2), abs=1e-14)
    assert math.degrees(float(G.mts_kink(0.0, 1.0))) == pytest.approx(-70.53, abs=0.01)


def test_merr_close_to_mts_and_zero_in_mode_one():
    assert float(G.merr_kink(1.0, 0.0)[0]) == pytest.approx(0.0, abs=1e-12)
    # MERR and MTS differ by a few degrees in mixed mode (Nuismer 1975)
    t_mts, t_merr = G.mts_kink(1.0, 0.5), G.merr_kink(1.0, 0.5)[0]
    assert t_merr < 0 and abs(math.degrees(t_merr - t_mts)) < 5


def test_cycles_between_is_the_integral():
    C, m, da, k0, k1 = 1e-11, 3.2, 1e-4, 2e6, 2.6e6
    ref = integrate.quad(lambda a: 1 / (C * (k0 * (k1 / k0) ** (a / da)) ** m), 0, da)[0]
    assert G.cycles_between(da, k0, k1, C, m) == pytest.approx(ref, rel=1e-10)
    assert G.cycles_between(da, k0, k0, C, m) == pytest.approx(da / (C * k0**m), rel=1e-12)
    # the endpoint rate would be wrong by about m times the change of K
    assert da / (C * k0**m) / ref - 1 > 0.3


def test_paris_numeric_constant_F_matches_closed_form():
    C, m, ds, a0, a1 = 1e-11, 3.0, 1e8, 1e-3, 3e-3
    closed = (a0 ** (1 - m / 2) - a1 ** (1 - m / 2)) / (
        C * (1.12 * ds * math.sqrt(math.pi)) ** m * (m / 2 - 1)
    )
    assert G.paris_cycles_numeric(lambda a: 1.12, a0, a1, ds, C, m) == pytest.approx(
        closed, rel=1e-6
    )


def test_advance_front_follows_power_rule_and_kink():
    r = G.StepResult(
        0,
        front=np.zeros((3, 3)),
        e1=np.tile([1.0, 0, 0], (3, 1)),
        e2=np.tile([0, 1.0, 0], (3, 1)),
        K=np.zeros((1, 3, 3)),
        K_max=np.zeros((3, 3)),
        dK_eq=np.array([1.0, 0.5, 1.0]),
        kink=np.array([0.0, 0.0, math.radians(-30)]),
        size=0.0,
        ligament=1.0,
        seconds={},
    )
    new, da = G.advance_front(r, 1e-3, 3.0)
    np.testing.assert_allclose(da, [1e-3, 1.25e-4, 1e-3])
    np.testing.assert_allclose(new[2], [1e-3 * math.cos(math.radians(30)), -0.5e-3, 0], atol=1e-15)


def test_bad_options_are_named():
    with pytest.raises(ConfigError, match="da_max"):
        G.GrowthOptions(da_max=0.0, C=1e-11, m=3).validate()
    with pytest.raises(ConfigError, match="kink"):
        G.GrowthOptions(da_max=1e-4, C=1e-11, m=3, kink="sih").validate()
    with pytest.raises(ConfigError, match="load_block"):
        G.LoadBlock.constant().validate(2)


def _coarse_sent(calls):
    from workbench.fracture.specimen_solutions import sent_growth_problem

    p = sent_growth_problem(0.3, tip_over_a=0.1)
    mesher = p.mesher

    def counting(fronts):
        calls.append(len(fronts))
        return mesher(fronts)

    p.mesher = counting
    return p


def test_loop_stops_saves_and_resumes(tmp_path):
    """Coarse SENT (tip a/10): two steps of 0.5 mm, target, K_C and ligament stops, resume from files."""
    calls = []
    p = _coarse_sent(calls)
    opts = G.GrowthOptions(da_max=0.5e-3, C=1e-30, m=3.0, steps=2)
    r = G.grow(p, opts, workdir=tmp_path)
    assert r.stop_reason == "steps" and len(r.steps) == 3 and len(calls) == 3
    a = [s.size for s in r.steps]
    # the leading station advances da_max, the others (dK_i/dK_max)^m of it; a is the mean
    assert 0.25e-3 < a[1] - a[0] <= 0.5e-3 + 1e-12 and a[2] > a[1]
    assert np.all(np.diff(r.cycles) > 0)
    K = [float(np.max(s.K_max[:, 0])) for s in r.steps]
    assert K[2] > K[1] > K[0]  # K grows with a in a SENT
    assert (tmp_path / "path.npz").exists() and (tmp_path / "step_002.npz").exists()
    # resume: same key, no new meshes, same answer
    again = G.grow(p, opts, workdir=tmp_path)
    assert len(calls) == 3 and again.cycles == pytest.approx(r.cycles)
    # another option is another run key: the files are not reused
    other = G.GrowthOptions(da_max=0.4e-3, C=1e-30, m=3.0, steps=1)
    G.grow(p, other, workdir=tmp_path)
    assert len(calls) == 5
    # stops
    kc = G.grow(
        p,
        G.GrowthOptions(da_max=0.5e-3, C=1e-30, m=3.0, steps=3, K_C=K[1] * 0.999),
        workdir=tmp_path,
    )
    assert kc.stop_reason == "K_C" and len(kc.steps) == 2
    lig = G.grow(
        p,
        G.GrowthOptions(da_max=0.5e-3, C=1e-30, m=3.0, steps=3, min_ligament=20e-3 - a[1] - 1e-4),
        workdir=tmp_path,
    )
    assert lig.stop_reason == "ligament"
    tgt = G.grow(
        p,
        G.GrowthOptions(da_max=0.5e-3, C=1e-30, m=3.0, steps=5, target_size=6.3e-3),
        workdir=tmp_path,
    )
    assert tgt.stop_reason == "target" and tgt.steps[-1].size == pytest.approx(6.3e-3, rel=0.01)


def test_inclined_first_kink():
    assert_case("growth.inclined_first_kink")


@pytest.mark.slow
def test_sent_cycles_match_tada_integral():
    assert_case("growth.sent_cycles")


@pytest.mark.slow
def test_penny_stays_circular():
    assert_case("growth.penny_circular")


def test_smoothing_keeps_low_orders_and_removes_scatter():
    z = np.linspace(0, 1, 11)
    pts = np.stack([0 * z, 0 * z, z], 1)
    K = np.zeros((1, 11, 3))
    K[0, :, 0] = 1 + 0.2 * z**2 + 0.01 * np.sin(37 * z)
    sm = G.smooth_along_front(pts, K, 4)[0, :, 0]
    assert np.abs(sm - (1 + 0.2 * z**2)).max() < 0.005  # scatter of 1 % reduced
    phi = np.linspace(0, 2 * np.pi, 48, endpoint=False)
    ring = np.stack([np.cos(phi), 0 * phi, np.sin(phi)], 1)
    Kc = np.zeros((48, 3))
    Kc[:, 0] = 1 + 0.1 * np.cos(2 * phi)
    np.testing.assert_allclose(G.smooth_along_front(ring, Kc, 4)[:, 0], Kc[:, 0], atol=1e-12)


def test_smoothing_can_leave_out_free_surface_end_stations():
    """An 18x outlier at each end (the cage's bore and outer stations) bends the fit over the
    whole front unless the end stations are left out of it; then the quadratic is recovered
    at every station, the ends included (extrapolated)."""
    z = np.linspace(0, 1, 41)
    pts = np.stack([0 * z, 0 * z, z], 1)
    K = np.zeros((1, 41, 3))
    K[0, :, 0] = 1 + 0.2 * z**2
    K[0, [0, -1], 0] = 18.0
    with_ends = G.smooth_along_front(pts, K, 4)[0, :, 0]
    without = G.smooth_along_front(pts, K, 4, exclude_ends=1)[0, :, 0]
    assert np.abs(with_ends - (1 + 0.2 * z**2))[1:-1].max() > 0.3
    np.testing.assert_allclose(without, 1 + 0.2 * z**2, atol=1e-9)
    with pytest.raises(ConfigError, match="smooth_exclude_ends"):
        G.GrowthOptions(da_max=1e-3, C=1e-11, m=3.0, smooth_exclude_ends=-1).validate()


def test_distance_to_polyline():
    line = np.array([[0.0, 0, 0], [1.0, 0, 0], [1.0, 1.0, 0]])
    assert G.distance_to_polyline(np.array([0.5, -0.3, 0]), line) == pytest.approx(0.3)
    assert G.distance_to_polyline(np.array([2.0, 0.5, 0]), line) == pytest.approx(1.0)


@pytest.mark.slow
def test_surface_crack_aspect_follows_newman_raju():
    assert_case("growth.surface_aspect")


def test_newman_raju_trajectory_semicircle_in_thick_plate():
    """A shallow semicircle in a wide thick plate: K_C > K_A (g factor), so c grows faster than a."""
    from workbench.fracture.specimen_solutions import newman_raju_trajectory

    a, c = newman_raju_trajectory(1.0, 1.0, 1.5, 3.0, t_mm=100.0, b_mm=1000.0)
    assert c[-1] > 1.5 and np.all(np.diff(c) > 0)
