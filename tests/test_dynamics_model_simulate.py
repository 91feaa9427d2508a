"""simulate(): a short run end to end, rigid and flexible, into a SimulationResult."""

from __future__ import annotations

import numpy as np

from workbench.config import n1013
from workbench.dynamics.results import SimulationResult
from workbench.dynamics.simulate import simulate
from workbench.testing import SyntheticRingCage


def test_simulate_flexible_round_trip(tmp_path):
    cfg = n1013()
    red = SyntheticRingCage(cfg, n_pairs=3)
    res = simulate(cfg, reduced=red, duration_s=5e-4, progress=False, output_rate_hz=10000)
    ds = res.dataset
    assert ds.sizes["time"] == 6 and ds.sizes["mode"] == 6
    # the root stress is what the reduced cage recovers from the recorded modal coordinates
    q = ds["modal_q"].values
    expected = np.stack([red.root_stress(qk) for qk in q])
    assert np.allclose(ds["root_stress"].values, expected)
    # a loaded roller carries its quasi-static load (hundreds of N) throughout
    assert 300 < float(ds["inner_contact_force"].max()) < 2000
    back = SimulationResult.load(res.save(tmp_path / "run.nc"))
    assert np.array_equal(back.dataset["cage_speed"].values, ds["cage_speed"].values)


def test_simulate_rigid_cage_has_no_modes():
    cfg = n1013()
    res = simulate(
        cfg,
        reduced=SyntheticRingCage(cfg, n_pairs=2),
        rigid_cage=True,
        duration_s=3e-4,
        progress=False,
        output_rate_hz=10000,
    )
    assert "modal_q" not in res.dataset and res.dataset.attrs["rigid_cage"] == 1
    w = res.dataset["cage_speed"].values
    assert abs(w[-1] / w[0] - 1) < 0.01  # started at the epicyclic speed, stays near it


def test_selected_modes_are_reported_in_the_callers_basis():
    cfg = n1013()
    full = SyntheticRingCage(cfg, n_pairs=5)  # 10 modes
    res = simulate(
        cfg, reduced=full, n_modes=4, duration_s=4e-3, progress=False, output_rate_hz=2000
    )
    ds = res.dataset
    q = ds["modal_q"].values
    assert q.shape[1] == 10 and ds.attrs["n_modes_integrated"] == 4
    assert np.all(q[:, 4:] == 0.0) and np.any(q[:, :4] != 0.0)
    # the root stress carries the dropped modes' quasi-static part (S_res f) under the
    # recorded interface forces: not Psi q of the integrated modes alone
    sel = full.select(count=4)
    f, w = ds["interface_force"].values, ds["cage_speed"].values
    expected = np.stack(
        [sel.root_stress(qk[:4], fk, wk) for qk, fk, wk in zip(q, f, w, strict=True)]
    )
    # exact up to the stored precision (float32: dynamics.results.STORAGE_DTYPES, rounding <= eps/2)
    tol = np.finfo(ds["root_stress"].dtype).eps
    assert np.allclose(ds["root_stress"].values, expected, rtol=tol, atol=0)
    psi_only = np.stack([full.root_stress(qk) for qk in q])
    assert not np.allclose(ds["root_stress"].values, psi_only, rtol=1e-6)


def test_zero_speed_is_a_valid_static_run():
    # no law divides by a speed (drag ~ V|V|, Couette ~ omega, film ~ omega_sum), so a bearing
    # at rest is accepted: it carries the load with the quasi-static distribution
    cfg = n1013()
    cfg.operating.inner_speed_rpm = 0.0
    res = simulate(cfg, duration_s=1e-3, progress=False, output_rate_hz=5000)
    ds = res.dataset
    assert np.all(np.isfinite(ds["cage_speed"].values))
    assert abs(float(ds["cage_speed"].values[-1])) < 1.0
    assert 700 < float(ds["inner_contact_force"].values[-1].max()) < 1000


def test_full_basis_expands_every_mode_variable_together():
    # modal_q and peak_modal_q both go from the integrated modes to the reduced cage's;
    # expanded one at a time the second clashed with the first's new 'mode' length
    import xarray as xr

    from workbench.dynamics.simulate import _to_full_basis

    ds = xr.Dataset(
        {
            "modal_q": (("time", "mode"), np.arange(6.0).reshape(2, 3)),
            "peak_modal_q": (("revolution", "mode"), np.ones((1, 3))),
        }
    )
    out = _to_full_basis(ds, np.array([0, 2, 4]), 5)
    assert out["modal_q"].shape == (2, 5) and out["peak_modal_q"].shape == (1, 5)
    assert np.array_equal(out["modal_q"].values[:, [0, 2, 4]], ds["modal_q"].values)
    assert np.all(out["peak_modal_q"].values[:, [1, 3]] == 0)
    assert out.attrs["n_modes"] == 5 and out.attrs["n_modes_integrated"] == 3
