"""Loads of the cage growth from the bearing chain (``fracture.cage_loads``) vs the static case."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest

from workbench.errors import ConfigError, WorkbenchError


def _cfg():
    from workbench.config import n1013

    cfg = n1013().with_crack(width_mm=0.0, depth_mm=1.0)
    mesh = dataclasses.replace(cfg.mesh, size_mm=1.5, crack_front_size_mm=0.06)
    return dataclasses.replace(cfg, mesh=mesh).validate()


@pytest.fixture(scope="module")
def cage():
    from workbench.mesh.cage import mesh_cage

    cfg = _cfg()
    return cfg, mesh_cage(cfg)


def _interface_forces(mesh, cfg, push_n=50.0):
    """A roller's push on pocket 0's -theta wall, the guide film on two bore patches (unbalanced)."""
    from workbench.fe.load_cases import pocket_push_direction
    from workbench.reduction.interfaces import find_interfaces

    names = [p.name for p in find_interfaces(mesh, cfg.reduction)]
    F = np.zeros((len(names), 3))
    F[names.index("pocket_0_wall_minus")] = push_n * pocket_push_direction(mesh, 0, "minus")
    F[names.index("guide_2")] = [0.0, -20.0, 0.0]
    F[names.index("guide_5")] = [15.0, 5.0, 0.0]
    return names, F


def test_balanced_solve_on_three_two_one_support_is_the_inertia_relief_solution(cage):
    """Unbalanced patch forces + 300 rad/s spin: the stresses of the balanced load on the 3-2-1
    support equal the saddle-point inertia relief (reduction.statics.FreeBodyStatics) to 1e-9."""
    from workbench.fe.model import FEModel
    from workbench.fracture.cage_loads import interface_load_solve
    from workbench.reduction.interfaces import find_interfaces
    from workbench.reduction.statics import FreeBodyStatics, patch_load_vector

    cfg, mesh = cage
    names, F = _interface_forces(mesh, cfg)
    u = interface_load_solve(mesh, cfg, F, names, 300.0)
    fe = FEModel(mesh, cfg.cage_material)
    patches = {p.name: p for p in find_interfaces(mesh, cfg.reduction)}
    f = patch_load_vector([patches[n] for n in names], F, fe.n_dofs) + fe.centrifugal_load(300.0)
    ref = FreeBodyStatics(fe.K, fe.M, fe.points).solve(f)
    s, s_ref = fe.element_stress(u), fe.element_stress(ref)
    assert np.linalg.norm(s - s_ref) / np.linalg.norm(s_ref) < 1e-9
    with pytest.raises(ConfigError, match="interface_names"):
        interface_load_solve(mesh, cfg, F[:2], ["pocket_0_wall_minus", "nowhere"], 0.0)


def test_rainflow_classes_are_scaled_by_the_opening_stress_at_t_max():
    from workbench.contracts import CrackLoading, CycleSpectrum
    from workbench.fracture.cage_loads import chain_load_block

    normal = np.array([0.0, 1.0, 0.0])
    tensors = np.zeros((2, 6))
    tensors[:, 1] = [40e6, 25e6]  # sigma_yy: opening 40 MPa at t_max
    cyc = CycleSpectrum(np.array([20e6, 8e6]), np.array([30e6, 36e6]), np.array([1.0, 0.5]), 1.0)
    lo = CrackLoading(
        np.zeros(3), np.zeros(3), "opening", 40e6, "dynamic", cycles=cyc,
        root_tensors_pa={"t_max": tensors},
    )  # fmt: skip
    b = chain_load_block(lo, normal)
    np.testing.assert_allclose(b.c_max[:, 0], [40 / 40, 40 / 40])
    np.testing.assert_allclose(b.c_min[:, 0], [20 / 40, 32 / 40])
    np.testing.assert_allclose(b.counts, [1.0, 0.5])
    lo.cycles = None
    assert chain_load_block(lo, normal).c_max[0, 0] == pytest.approx(1.0)
    tensors[:, 1] = -1e6
    lo.cycles = cyc
    with pytest.raises(WorkbenchError, match="does not open"):
        chain_load_block(lo, normal)


def _synthetic_dataset(tmp_path, cfg, mesh, push_n=50.0):
    """Three output samples; the interface forces of ``_interface_forces`` at the middle one,
    where the root stress peaks; 300 rad/s."""
    from workbench.dynamics.results import SimulationResult
    from workbench.post.loading import root_element_ids

    names, F = _interface_forces(mesh, cfg, push_n)
    ids = root_element_ids(mesh)
    root = np.zeros((3, len(ids), 6))
    root[1, :, 1] = 30e6
    root[0, :, 1] = root[2, :, 1] = 5e6
    arrays = {
        "cage_speed": np.full(3, 300.0),
        "cage_position": np.zeros((3, 2)),
        "interface_force": np.stack([0.1 * F, F, 0.1 * F]),
        "root_stress": root,
    }
    sim = SimulationResult.from_arrays(np.array([0.0, 1e-3, 2e-3]), arrays, root_elements=ids)
    sim.dataset = sim.dataset.assign_coords(interface=("interface", names))
    sim.dataset.attrs["config_json"] = json.dumps(
        {"cage": dataclasses.asdict(cfg.cage), "reduction": dataclasses.asdict(cfg.reduction)}
    )
    return sim, sim.save(tmp_path / "dataset.nc")


def test_chain_loads_change_the_growth_answer(cage, tmp_path):
    """The same 50 N roller push on pocket 0's wall: from the chain (free cage, guide film,
    spin, inertia relief) or the static case (opposite pocket held) gives another K; the
    instant is the root-stress peak; the pattern moves with the push. Measured: mean K_I
    chain / static = 1.44 on this 1.5 mm mesh."""
    from workbench.fracture.cage_loads import chain_growth_loading, static_growth_loading
    from workbench.fracture.interaction import interaction_integral

    cfg, mesh = cage
    sim, _ = _synthetic_dataset(tmp_path, cfg, mesh)
    chain = chain_growth_loading(cfg, sim, mesh, stress_cycle="zero_to_max")
    assert chain.source == "dynamic" and chain.meta["t_max_s"] == pytest.approx(1e-3)
    static = static_growth_loading(cfg, 50.0)
    mat = cfg.cage_material
    k = {}
    for name, lo in (("chain", chain), ("static", static)):
        (u,) = lo.solver(mesh)
        k[name] = interaction_integral(mesh, u, 0, E=mat.E, nu=mat.nu).K_I[5:-5].mean()
    assert abs(k["chain"] / k["static"] - 1) > 0.05
    sim2, _ = _synthetic_dataset(tmp_path, cfg, mesh, push_n=100.0)
    (u2,) = chain_growth_loading(cfg, sim2, mesh, stress_cycle="zero_to_max").solver(mesh)
    (u1,) = chain.solver(mesh)
    # push doubled, guide and spin unchanged: the response is affine in the push
    assert np.linalg.norm(u2 - u1) > 0.01 * np.linalg.norm(u1)


@pytest.mark.slow
def test_grow_cage_json_says_which_loads(tmp_path, capsys):
    from workbench.commands.main import main
    from workbench.mesh.cage import mesh_cage

    cfg = _cfg()
    _, path = _synthetic_dataset(tmp_path, cfg, mesh_cage(cfg))
    base = ["grow", "cage", "--size", "1.5", "--front-size", "0.06", "--crack-depth", "1.0"]
    base += ["--da", "0.2", "--steps", "1", "--json"]
    out = {}
    for src, extra in (("static", []), ("dynamic", ["--dataset", str(path)])):
        extra += ["--stress-cycle", "zero_to_max"] if extra else []
        assert main([*base, *extra, "--workdir", str(tmp_path / src)]) == 0
        out[src] = json.loads(capsys.readouterr().out)
        assert out[src]["load_source"] == src
    assert out["dynamic"]["K_I_max"][0] != pytest.approx(out["static"]["K_I_max"][0], rel=0.05)
    assert main([*base, "--dataset", str(tmp_path / "none.nc")]) == 2
