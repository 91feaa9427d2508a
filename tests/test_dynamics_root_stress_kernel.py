"""The compiled per-step root stress (``root_stress_kernel``) against a dense evaluation of
every root element: running and per-revolution maxima, and the forces it takes from the
compiled right-hand side against the numpy model's."""

from __future__ import annotations

import math
import types

import numpy as np
import pytest

from workbench.config import n1013
from workbench.config.reduction import ReductionOptions
from workbench.dynamics.root_stress import RootStressRecorder
from workbench.dynamics.root_stress_kernel import CNT_PATH_CLEARED, spectral_block_norms
from workbench.fe import FEModel
from workbench.fe.stress import von_mises
from workbench.post.statistics import revolution_extremes
from workbench.reduction import reduce_cage
from workbench.testing import synthetic_cage


@pytest.fixture(scope="module")
def reduced():
    mesh = synthetic_cage(n_pockets=6)
    opts = ReductionOptions(n_modes=8, n_guide_patches=4)
    return reduce_cage(mesh, FEModel(mesh, n1013().cage_material), opts).select(count=10)


class _Model:
    """The recorder's view of a model without a compiled kernel: the state layout and the
    interface forces of a state (looked up by its time)."""

    compiled = cage = None  # no compiled kernel, no cage body (the recorder's numpy path)

    def __init__(self, n, forces_at):
        self.layout = types.SimpleNamespace(
            pos=lambda g: {"modal": slice(0, n), "cage": slice(n, n + 3)}[g],
            vel=lambda g: {"cage": slice(n + 3, n + 6)}[g],
        )
        self.forces_at = forces_at

    def interface_forces(self, t, y):
        return self.forces_at[t]


def test_spectral_block_norms_are_the_block_operator_norms():
    rng = np.random.default_rng(0)
    A = rng.normal(size=(40, 6, 21))
    bstart = np.array([0, 1, 2, 4, 6, 9, 12, 21])  # widths 1, 1, 2, 2, 3, 3, 9
    got = spectral_block_norms(A, bstart)
    ref = [
        [np.linalg.norm(A[e, :, bstart[b] : bstart[b + 1]], 2) for b in range(bstart.size - 1)]
        for e in range(A.shape[0])
    ]
    assert np.allclose(got, ref, rtol=1e-12, atol=0)


@pytest.mark.parametrize("settle", [2.0, 2.5])
def test_revolution_maxima_are_exact_across_a_spike_just_before_a_boundary(reduced, settle):
    # 5 revolutions of 40 load states each (a smooth swing, 0.2 % noise, each revolution
    # 15 % weaker), turned from a settle time at a step or between two (then the reference
    # angle is interpolated, as dynamics.peaks.revolution_boundaries does); 0.008 rad before the ends of
    # revolutions 0 and 2 a spike 9x the load, so close to the boundary that a level
    # restarted a little early or late would mix it into the next revolution. Revolutions 1
    # and 3 carry another load pattern (maximum on other elements), below the spikes: every
    # per-revolution maximum must equal the dense one. Candidates: 2 of the coolest elements.
    rng = np.random.default_rng(5)
    n, r = reduced.n_modes, len(reduced.interface_names)
    q0, f0 = rng.normal(size=n) * 1e-6, rng.normal(size=(r, 3)) * 20.0
    q1, f1 = rng.normal(size=n) * 1e-6, rng.normal(size=(r, 3)) * 20.0
    per_rev, step_rad = 40, 2 * math.pi / 40
    times = [float(i) for i in range(5 * per_rev + 6)]
    spikes = [settle + per_rev * k - 0.05 for k in (1, 3)]
    times = sorted(times + spikes)
    states, forces_at, exact = [], {}, []
    for t in times:
        rev = max(0.0, t - settle) // per_rev
        scale = (1 + 0.3 * math.sin(1.7 * step_rad * t + rev)) * 0.85**rev
        if t in spikes:
            scale = 9.0 * 0.85 ** (rev - 1)  # the spike belongs to revolution rev - 1
        wob = 1 + 0.002 * rng.normal(size=n + 3 * r)
        angle = 0.3 + step_rad * (t - settle)
        qa, fa = (q1, f1) if rev % 2 == 1 and t not in spikes else (q0, f0)
        y = np.r_[qa * scale * wob[:n], 0, 0, angle, 0, 0, 300.0]
        f = fa * scale * wob[n:].reshape(r, 3)
        states.append(y)
        forces_at[t] = f
        exact.append(von_mises(reduced.root_stress(y[:n], f, 300.0)).max())
    exact = np.array(exact)
    angles = np.array([y[n + 2] for y in states])
    coolest = np.argsort(von_mises(reduced.root_stress(q0, f0, 300.0)))[:4]
    rec = RootStressRecorder(
        _Model(n, forces_at), reduced, settle_s=settle, n_candidates=2, front=coolest
    )
    assert rec._subset
    for t, y in zip(times, states, strict=True):
        rec(t, y)
    st = rec.steps()
    assert np.all(st.von_mises_pa <= exact * (1 + 1e-12))
    assert rec.max_pa == pytest.approx(exact.max(), rel=1e-12)
    assert rec.t_of_max_s == times[int(np.argmax(exact))]
    got = revolution_extremes(st.time_s, st.von_mises_pa, st.cage_angle_rad, settle)
    ref = revolution_extremes(np.array(times), exact, angles, settle)
    assert ref.max_pa.size == 5
    assert np.allclose(got.max_pa, ref.max_pa, rtol=1e-12, atol=0)
    assert np.array_equal(got.t_of_max_s, ref.t_of_max_s)
    # the case is the one it claims: each spike is its revolution's maximum and larger than
    # the next revolution's maximum
    assert np.array_equal(ref.t_of_max_s[[0, 2]], np.array(spikes))
    assert ref.max_pa[1] < ref.max_pa[0] and ref.max_pa[3] < ref.max_pa[2]
    assert rec.partial_evaluations > 0


def _dense_root_vm(model_np, reduced, t, y):
    """max over every root element of von Mises, with the numpy model's interface forces."""
    lay = model_np.layout
    f = model_np.interface_forces(t, y)
    sig = reduced.root_stress(y[lay.pos("modal")], f, float(y[lay.vel("cage").start + 2]))
    return float(von_mises(sig).max()), sig


def _synthetic_run(t_end):
    """(cfg, reduced, model, accepted states (t, y)) of an integration over [0, t_end] of the
    N1013 preset with a synthetic Z-pocket cage (Craig-Bampton, 10 modes), compiled model."""
    from workbench.dynamics.integrate import integrate
    from workbench.dynamics.simulate import build_model
    from workbench.dynamics.start import flexible_start

    cfg = n1013()
    mesh = synthetic_cage(n_pockets=cfg.bearing.n_rollers)
    opts = ReductionOptions(n_modes=8, n_guide_patches=8)
    red = reduce_cage(mesh, FEModel(mesh, cfg.cage_material), opts).select(count=10)
    model = build_model(cfg, red)
    y0, _ = model.quasi_static_state(cage_on_film=True)
    y0 = flexible_start(model, 0.0, y0)
    states = []
    integrate(
        model,
        y0,
        (0.0, t_end),
        rtol=cfg.dynamics.rtol,
        atol=model.atol_from_options(cfg.dynamics),
        on_step=lambda t, y: states.append((t, np.array(y))),
    )
    return cfg, red, model, states


def test_compiled_fast_path_matches_a_dense_evaluation_of_every_element():
    # a real integration (synthetic Z-pocket cage, Craig-Bampton, 0.3 ms) with the compiled
    # model: the recorder (forces from the compiled kernel at each accepted state, 3
    # candidates among a front of the coolest elements) against the evaluation of every
    # root element at every step with the numpy model's forces (use_compiled = False)
    from workbench.dynamics.simulate import build_model

    cfg, red, model, states = _synthetic_run(3e-4)
    assert model.compiled is not None
    k = len(red.root_element_ids)
    model_np = build_model(cfg, red)
    model_np.use_compiled = False
    model_np.refresh()
    dense = [_dense_root_vm(model_np, red, t, y) for t, y in states]
    exact = np.array([d[0] for d in dense])
    coolest = np.argsort(von_mises(dense[-1][1]))[:6]
    rec = RootStressRecorder(
        model, red, n_candidates=3, front=np.isin(np.arange(k), coolest), group_size=8
    )
    assert rec._subset and rec._use_compiled
    for t, y in states:
        rec(t, y)
    st = rec.steps()
    times = np.array([t for t, _ in states])
    keep_idx = np.r_[True, np.diff(times) > 0]
    exact, times = exact[keep_idx], times[keep_idx]
    assert st.samples == exact.size
    assert np.all(st.von_mises_pa <= exact * (1 + 1e-9))
    assert rec.max_pa == pytest.approx(exact.max(), rel=1e-9)
    assert rec.t_of_max_s == times[int(np.argmax(exact))]
    i_max = int(np.argmax(exact))
    ref_tensor = dense[int(np.flatnonzero(keep_idx)[i_max])][1]
    assert np.allclose(rec.tensor_at_max, ref_tensor, rtol=1e-9, atol=1e-9 * abs(ref_tensor).max())
    # every step that sets a new running maximum is exact
    record = exact >= np.maximum.accumulate(np.r_[-np.inf, exact[:-1]])
    assert np.allclose(st.von_mises_pa[record], exact[record], rtol=1e-9, atol=0)
    assert rec.off_front_maxima > 0  # the max lay off this front: the bound caught it
    assert rec._count(CNT_PATH_CLEARED) > 0  # the path bound (3) cleared groups here
    # every element a candidate (no bound): the series of all three measures is the dense
    # one at every step (von Mises, max principal in closed form, signed opening)
    from workbench.dynamics.root_stress import crack_normal_of, max_principal
    from workbench.fe.stress import voigt_to_tensor

    full = RootStressRecorder(model, red, n_candidates=10**6)
    assert not full._subset
    for t, y in states:
        full(t, y)
    sf = full.steps()
    sigs = [dense[i][1] for i in np.flatnonzero(keep_idx)]
    nrm = crack_normal_of(red)
    s1_ref = np.array([max_principal(sg).max() for sg in sigs])
    on = [np.einsum("i,kij,j->k", nrm, voigt_to_tensor(sg), nrm) for sg in sigs]
    op_ref = np.array([o[np.argmax(np.abs(o))] for o in on])
    assert np.allclose(sf.von_mises_pa, exact, rtol=1e-9, atol=0)
    assert np.allclose(sf.max_principal_pa, s1_ref, rtol=1e-9, atol=1e-9 * np.abs(s1_ref).max())
    assert np.allclose(sf.opening_pa, op_ref, rtol=1e-9, atol=1e-9 * np.abs(op_ref).max())


def test_batched_recording_gives_the_one_call_per_step_values_bit_for_bit(monkeypatch):
    # the recorder keeps accepted states for one compiled call per BATCH_STEPS steps; with
    # a batch of one it makes one call per step: the two must record the same numbers
    import workbench.dynamics.root_stress as rs

    _, red, model, states = _synthetic_run(2e-4)
    assert len(states) > 3 * rs.BATCH_STEPS  # several full batches and a partial one

    def record(batch):
        monkeypatch.setattr(rs, "BATCH_STEPS", batch)
        rec = RootStressRecorder(model, red, n_candidates=3, group_size=8, t_offset=1e-3)
        for t, y in states:
            y = y.copy()
            y.flags.writeable = False  # as CVODE hands them
            rec(t, y)
        return rec

    one, many = record(1), record(rs.BATCH_STEPS)
    a, b = one.steps(), many.steps()
    for name in ("time_s", "von_mises_pa", "max_principal_pa", "opening_pa", "cage_angle_rad"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert (one.max_pa, one.t_of_max_s) == (many.max_pa, many.t_of_max_s)
    assert np.array_equal(one.tensor_at_max, many.tensor_at_max)
    assert one.group_evaluations == many.group_evaluations > 0
    assert a.time_s[0] == pytest.approx(states[0][0] + 1e-3)


def test_a_step_off_the_batched_path_keeps_the_series_in_step_order():
    # states waiting for their batch are recorded before a step that takes the per-call
    # path (here: the compiled forces switched off for one step)
    _, red, model, states = _synthetic_run(1e-4)
    rec = RootStressRecorder(model, red, n_candidates=3, group_size=8)
    for t, y in states[:10]:
        rec(t, y)
    assert rec._pending > 0
    rec._use_compiled = False
    rec(*states[10])
    rec._use_compiled = True
    for t, y in states[11:20]:
        rec(t, y)
    st = rec.steps()
    assert np.all(np.diff(st.time_s) > 0)
    assert st.samples == len({t for t, _ in states[:20]})


def test_recorded_functionals_are_the_functional_of_each_steps_recovery_displacement(monkeypatch):
    # the K history: a linear functional G of the recovery-node displacement, recorded at every
    # accepted step beside the stress (batched, compiled forces). It must equal G applied to
    # the reduced cage's displacement of that very state (modes + residual of the numpy
    # model's interface forces + spin), and batches of 1 and 64 must give the same bits
    import workbench.dynamics.root_stress as rs
    from workbench.dynamics.simulate import build_model

    cfg, red, model, states = _synthetic_run(2e-4)
    p = len(red.recovery_nodes)
    G = np.random.default_rng(5).normal(size=(6, 3 * p)) * 1e6

    def record(batch):
        monkeypatch.setattr(rs, "BATCH_STEPS", batch)
        rec = RootStressRecorder(model, red, n_candidates=3, group_size=8, functional=G)
        for t, y in states:
            rec(t, y)
        return rec

    many = record(rs.BATCH_STEPS)
    K = many.functional_steps()
    times = np.array([t for t, _ in states])
    keep = np.flatnonzero(np.r_[True, np.diff(times) > 0])
    assert K.shape == (keep.size, 6)
    model_np = build_model(cfg, red)
    model_np.use_compiled = False
    model_np.refresh()
    lay = model_np.layout
    ref = []
    for i in keep:
        t, y = states[i]
        f = model_np.interface_forces(t, y)
        u = red.recover_displacement(
            y[lay.pos("modal")], None, f, float(y[lay.vel("cage").start + 2])
        )
        ref.append(G @ np.asarray(u).ravel())
    ref = np.array(ref)
    assert np.allclose(K, ref, rtol=1e-9, atol=1e-9 * np.abs(ref).max())
    one = record(1)
    assert np.array_equal(one.functional_steps(), K)
    # a wrong shape is refused with the field named
    with pytest.raises(Exception, match="functional"):
        RootStressRecorder(model, red, functional=G[:, :-1])
