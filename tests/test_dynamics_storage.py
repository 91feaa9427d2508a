"""The result dataset at the size it needs: the dense root-stress history in float32, the rest
in float64, and the per-step numbers the same from the reloaded file as from the run."""

from __future__ import annotations

import numpy as np
import pytest

from workbench.config import n1013
from workbench.config.reduction import ReductionOptions
from workbench.dynamics.results import STORAGE_DTYPES, SimulationResult
from workbench.fe import FEModel
from workbench.post.history import steps_from_result
from workbench.reduction import reduce_cage
from workbench.testing import synthetic_cage


@pytest.fixture(scope="module")
def run():
    from workbench.dynamics.simulate import simulate

    cfg = n1013()
    mesh = synthetic_cage(n_pockets=cfg.bearing.n_rollers)
    opts = ReductionOptions(n_modes=8, n_guide_patches=8)
    red = reduce_cage(mesh, FEModel(mesh, cfg.cage_material), opts).select(count=10)
    return simulate(cfg, reduced=red, duration_s=3e-4, warmup_s=0.0, progress=False)


def test_only_the_dense_histories_are_single_precision(run, tmp_path):
    assert set(STORAGE_DTYPES) == {"root_stress", "step_front_K"}
    ds = run.dataset
    assert ds["root_stress"].dtype == np.float32  # as built, so fresh and reloaded agree
    back = SimulationResult.load(run.save(tmp_path / "r.nc")).dataset
    for name, var in back.data_vars.items():
        if var.dtype.kind == "f":
            want = np.float32 if name in STORAGE_DTYPES else np.float64
            assert var.dtype == want, name
            # every value is stored as it was in memory: nothing is rounded on the way
            assert np.array_equal(var.values, ds[name].values), name


def test_post_reads_the_same_numbers_from_the_file(run, tmp_path):
    back = SimulationResult.load(run.save(tmp_path / "r.nc"))
    a, src_a = steps_from_result(run)
    b, src_b = steps_from_result(back)
    assert src_a == src_b == "steps"
    for field in ("time_s", "von_mises_pa", "max_principal_pa", "opening_pa", "cage_angle_rad"):
        x, y = getattr(a, field), getattr(b, field)
        assert x.dtype == np.float64 and np.array_equal(x, y), field
    for name in ("modal_q", "interface_force", "peak_root_stress"):
        if name in run.dataset:
            assert back.dataset[name].dtype == np.float64
    assert back.max_root_stress_mpa() == run.max_root_stress_mpa()


def test_the_K_history_is_stored_in_single_precision_as_built(tmp_path):
    """step_front_K (step x station x mode) is the largest variable of a flexible run: stored
    in float32, built in float32 so a fresh result and its file agree."""
    from workbench.dynamics.simulate import simulate

    cfg = n1013()
    mesh = synthetic_cage(n_pockets=cfg.bearing.n_rollers)
    opts = ReductionOptions(n_modes=8, n_guide_patches=8)
    red = reduce_cage(mesh, FEModel(mesh, cfg.cage_material), opts).select(count=10)
    n_dof = red.recovery_operator().shape[0]
    G = np.random.default_rng(3).standard_normal((3 * 4, n_dof)) * 1e9  # 4 stations, K in Pa m^.5
    run = simulate(
        cfg,
        reduced=red,
        duration_s=3e-4,
        warmup_s=0.0,
        progress=False,
        front_K=(G, np.linspace(0.0, 1.0, 4)),
    )
    K = run.dataset["step_front_K"]
    assert K.dtype == np.float32 and K.shape[1:] == (4, 3)
    back = SimulationResult.load(run.save(tmp_path / "k.nc"))
    assert back.dataset["step_front_K"].dtype == np.float32
    assert np.array_equal(back.dataset["step_front_K"].values, K.values)
    ks = back.front_K_steps
    assert ks is not None and np.abs(ks.K_I_pa).max() > 0
