"""The forces-only kernel, the pocket-wall skip and the tabled film sampling change no result.

``compiled.interface_kernel`` gives the per-step root stress the interface forces of a state
without the rest of the right-hand side; ``pocket_wall_forces`` skips the modal sums of a
wall whose rigid gap exceeds the largest elastic approach ||phi . n|| ||q|| (Cauchy-Schwarz);
``guide_patch_forces`` takes the samples' cos / sin from a table and walks the patches.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from workbench.config import n1013
from workbench.dynamics.flexible import cage_body_from_reduced
from workbench.dynamics.laws.guidance import (
    FILM_SAMPLES,
    guide_patch_forces,
    short_bearing_angular_pressure,
)
from workbench.dynamics.model import BearingModel
from workbench.testing import SyntheticRingCage

pytest.importorskip("numba")


def _model():
    cfg = n1013()
    return BearingModel.from_config(
        cfg, cage=cage_body_from_reduced(SyntheticRingCage(cfg, n_pairs=3))
    )


def _state(model, q_scale, rng):
    y, _ = model.quasi_static_state()
    lay = model.layout
    y[lay.pos("cage")] += [3e-5, -2.4e-4, 0.0014]  # rollers on pocket walls, film closed
    y[lay.vel("cage")][:2] = [0.01, -0.02]
    y[lay.vel("radius")] += rng.normal(size=model.n_rollers) * 0.01
    y[lay.pos("modal")] = rng.normal(size=lay.n_modes) * q_scale
    y[lay.vel("modal")] = rng.normal(size=lay.n_modes) * 1e-3
    return y


def _rhs(model, y, wb=None):
    from workbench.dynamics.compiled import rhs_kernel

    comp = model.compiled
    args = comp.args if wb is None else comp.args._replace(wb=wb)
    dy = np.empty(y.size)
    fw = np.zeros_like(comp._fw)
    rhs_kernel(model.inner_omega(0.0), y, *args, dy, fw)
    return dy, fw


def _walls(model, y):
    """Per pocket and wall: (rigid gap r, elastic approach u_n, bound ||phi.n|| ||q||)."""
    from workbench.dynamics.compiled import pack_parameters

    d = pack_parameters(model)
    lay, cage, Z = model.layout, model.cage, model.n_rollers
    h = 0.5 * model.roller_diameter
    cx, cy, th = y[lay.pos("cage")]
    r, phi = y[lay.pos("radius")], y[lay.pos("orbit")]
    px, py = r * np.cos(phi) - cx, r * np.sin(phi) - cy
    pb = np.stack([np.cos(th) * px + np.sin(th) * py, -np.sin(th) * px + np.cos(th) * py], 1)
    q = y[lay.pos("modal")]
    out = []
    for i, side in enumerate(("plus", "minus")):
        n = d["wn"][i]
        rigid = h - (np.sum(pb * n, axis=1) - d["wo"][i])
        un = np.einsum("jck,jc,k->j", cage.wall_modes[side], n, q)
        out.append((rigid, un, d["wb"][:, i] * np.linalg.norm(q)))
    return out, Z


def test_interface_kernel_gives_the_rhs_forces_bit_for_bit():
    model = _model()
    for seed in range(3):
        y = _state(model, 1e-6, np.random.default_rng(seed))
        _, fw = _rhs(model, y)
        got = model.compiled.interface_array(0.0, y)  # the packed call the recorder makes
        assert np.abs(fw).max() > 0
        assert np.array_equal(got, fw)


@pytest.mark.parametrize("q_scale", [1e-6, 3e-5])
def test_the_wall_skip_changes_no_bit_of_the_right_hand_side(q_scale):
    model = _model()
    y = _state(model, q_scale, np.random.default_rng(7))
    walls, Z = _walls(model, y)
    skipped = sum(int(np.sum(r + b <= 0)) for r, _, b in walls)
    assert 0 < skipped < 2 * Z  # the skip is exercised, and so are the computed walls
    # the bound holds: |u_n| <= ||phi . n|| ||q||
    for _, un, b in walls:
        assert np.all(np.abs(un) <= b * (1 + 1e-12))
    dy, fw = _rhs(model, y)
    wb_never = np.full_like(model.compiled.args.wb, np.inf)  # no wall is ever skipped
    dy_ref, fw_ref = _rhs(model, y, wb=wb_never)
    assert np.array_equal(dy, dy_ref) and np.array_equal(fw, fw_ref)


def test_a_wrong_bound_would_be_seen():
    # the check above can fail: with a zero bound, a wall whose rigid gap is open but whose
    # elastic approach closes it is skipped, and the forces change
    model = _model()
    lay = model.layout
    y = _state(model, 0.0, np.random.default_rng(1))
    walls, Z = _walls(model, y)
    rigid = walls[0][0]
    j = int(np.argmin(np.where(rigid < 0, -rigid, np.inf)))  # the open wall nearest contact
    assert rigid[j] < 0
    phin = np.einsum("ck,c->k", model.cage.wall_modes["plus"][j], model.compiled.args.wn[0, j])
    # modal coordinates that close that wall by 2 um more than its rigid gap
    y[lay.pos("modal")] = phin / (phin @ phin) * (-rigid[j] + 2e-6)
    _, fw_ok = _rhs(model, y)
    _, fw_ref = _rhs(model, y, wb=np.full_like(model.compiled.args.wb, np.inf))
    _, fw_bad = _rhs(model, y, wb=np.zeros_like(model.compiled.args.wb))
    assert np.array_equal(fw_ok, fw_ref)
    assert np.abs(fw_ok[j]).max() > 0 and not np.array_equal(fw_bad, fw_ref)


def _patch_forces_reference(Fx, Fy, psi, eps, eps_dot, w, P, closed_r, theta_c, angles):
    """The sampling of ``guide_patch_forces`` written out with cos / sin and hat functions."""
    G = angles.size
    out = np.zeros((G, 2))
    ct, st = math.cos(theta_c), math.sin(theta_c)
    start = 0.0 if w >= 0 else -math.pi
    d = math.pi / FILM_SAMPLES
    sx = sy = 0.0

    def share(alpha, fx, fy):
        a = (alpha - angles[0]) % (2 * math.pi)
        rel = np.append(angles - angles[0], 2 * math.pi)
        k = min(int(np.searchsorted(rel, a, side="right")) - 1, G - 1)
        t = (a - rel[k]) / (rel[k + 1] - rel[k])
        out[k] += (1 - t) * np.array([fx, fy])
        out[(k + 1) % G] += t * np.array([fx, fy])

    for m in range(FILM_SAMPLES):
        th = start + (m + 0.5) * d
        f = P * d * short_bearing_angular_pressure(th, eps, eps_dot, w)
        fx, fy = f * math.cos(psi + th), f * math.sin(psi + th)
        sx, sy = sx + fx, sy + fy
        share(psi + th - theta_c, ct * fx + st * fy, -st * fx + ct * fy)
    if closed_r:
        a = psi + math.pi
        fx, fy = -closed_r * math.cos(a), -closed_r * math.sin(a)
        sx, sy = sx + fx, sy + fy
        share(a - theta_c, ct * fx + st * fy, -st * fx + ct * fy)
    rx, ry = Fx - sx, Fy - sy
    rb = np.array([ct * rx + st * ry, -st * rx + ct * ry])
    wts = np.hypot(out[:, 0], out[:, 1])
    return out + np.outer(wts / wts.sum(), rb)


@pytest.mark.parametrize(
    "angles",
    [
        2 * math.pi * np.arange(24) / 24,
        np.sort(np.r_[0.05, 0.9, 1.0, 2.5, 4.0, 6.2]),  # uneven, across the 2 pi wrap
    ],
)
@pytest.mark.parametrize(
    "psi, theta_c, w", [(0.7, 0.3, 800.0), (5.9, -2.0, -600.0), (3.1, 6.0, 700.0)]
)
def test_tabled_film_sampling_equals_the_written_out_quadrature(angles, psi, theta_c, w):
    eps, eps_dot, P = 0.93, -25.0, 3.0e-4
    Fx, Fy, closed_r = 40.0, -15.0, -2.0
    out = np.zeros((angles.size, 2))
    guide_patch_forces(Fx, Fy, psi, eps, eps_dot, w, P, closed_r, theta_c, angles, out)
    ref = _patch_forces_reference(Fx, Fy, psi, eps, eps_dot, w, P, closed_r, theta_c, angles)
    assert np.allclose(out, ref, rtol=1e-12, atol=1e-12 * np.abs(ref).max())
