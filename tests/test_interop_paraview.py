"""ParaView fields of a case: written by meshio / PyVista, read back by both, equal to the source arrays."""

from __future__ import annotations

import io

import meshio
import numpy as np
import pytest
import pyvista as pv

from workbench.errors import ConfigError
from workbench.interop.paraview import (
    STRESS_COMPONENTS,
    write_case_fields,
    write_case_fields_from_npz,
)
from workbench.testing import synthetic_cage


@pytest.fixture(scope="module")
def mesh():
    return synthetic_cage(n_pockets=4, cells_per_pitch=4, n_ring_theta=16, n_pocket_z=2)


@pytest.fixture(scope="module")
def fields(mesh):
    rng = np.random.default_rng(7)
    u = rng.normal(scale=1e-5, size=(mesh.n_nodes, 3))
    s = rng.normal(scale=50e6, size=(mesh.n_elements, 6))
    # two cells with closed-form invariants: uniaxial 120 MPa (von Mises = s1 = 120 MPa) and pure
    # shear 40 MPa in xy (von Mises = sqrt(3) 40 MPa, s1 = 40 MPa)
    s[0] = [120e6, 0, 0, 0, 0, 0]
    s[1] = [0, 0, 0, 0, 0, 40e6]
    return u, s


def _pipeline_like_npz(path, mesh, u, s, root_ids, with_components: bool):
    """The arrays ``workbench.study.pipeline._post`` writes into ``fields.npz`` (same names, dtypes)."""
    from workbench.fe.stress import von_mises

    arrays = {
        "time_s": np.linspace(0, 1e-3, 5),
        "element_von_mises_pa": von_mises(s).astype(np.float32),
        "root_element_ids": np.asarray(root_ids, dtype=np.int64),
        "front_points_m": mesh.crack_fronts[0].points,
        "u_tmax_m": u.reshape(-1).astype(np.float32),
    }
    if with_components:
        arrays["element_stress_voigt_pa"] = s.astype(np.float32)
    buf = io.BytesIO()
    np.savez_compressed(buf, **arrays)
    path.write_bytes(buf.getvalue())
    return arrays


def test_one_instant_vtu_reads_back_equal_in_meshio_and_pyvista(tmp_path, mesh, fields):
    u, s = fields
    root = np.array([3, 5, 8])
    files = write_case_fields(
        mesh,
        tmp_path / "fields.vtu",
        displacement_m=u,
        element_stress_pa=s,
        crack_fronts=mesh.crack_fronts,
        root_element_ids=root,
    )
    assert files == {"paraview_fields": "fields.vtu", "paraview_front": "crack_front.vtp"}
    assert sorted(p.name for p in tmp_path.iterdir()) == ["crack_front.vtp", "fields.vtu"]

    m = meshio.read(tmp_path / "fields.vtu")
    np.testing.assert_allclose(m.points, mesh.points * 1e3, rtol=1e-12)
    np.testing.assert_array_equal(m.cells_dict["tetra"], mesh.tets)
    np.testing.assert_allclose(m.point_data["displacement_mm"], u * 1e3, rtol=1e-12)
    for j, c in enumerate(STRESS_COMPONENTS):
        np.testing.assert_allclose(m.cell_data[f"stress_{c}_mpa"][0], s[:, j] / 1e6, rtol=1e-12)
    vm = m.cell_data["von_mises_mpa"][0]
    s1 = m.cell_data["max_principal_mpa"][0]
    assert vm[0] == pytest.approx(120.0, rel=1e-12) and s1[0] == pytest.approx(120.0, rel=1e-12)
    assert vm[1] == pytest.approx(np.sqrt(3) * 40.0, rel=1e-12)
    assert s1[1] == pytest.approx(40.0, rel=1e-12)
    assert np.flatnonzero(m.cell_data["crack_root"][0]).tolist() == root.tolist()

    g = pv.read(tmp_path / "fields.vtu")
    assert g.n_points == mesh.n_nodes and g.n_cells == mesh.n_elements
    np.testing.assert_allclose(g.point_data["displacement_mm"], u * 1e3, rtol=1e-12)
    np.testing.assert_allclose(g.cell_data["von_mises_mpa"], vm, rtol=1e-12)
    np.testing.assert_allclose(g.cell_data["stress_yz_mpa"], s[:, 3] / 1e6, rtol=1e-12)

    front = pv.read(tmp_path / "crack_front.vtp")
    cf = mesh.crack_fronts[0]
    np.testing.assert_allclose(front.points, cf.points * 1e3, rtol=1e-6)
    assert front.n_lines == 1  # one polyline through all the stations, in order
    assert front.lines.tolist() == [len(cf.points)] + list(range(len(cf.points)))
    np.testing.assert_allclose(front.point_data["e2"], cf.e2, rtol=1e-12)


def test_fields_npz_of_a_case_round_trips(tmp_path, mesh, fields):
    u, s = fields
    root = np.array([0, 1, 2, 10])
    src = _pipeline_like_npz(tmp_path / "fields.npz", mesh, u, s, root, with_components=False)
    write_case_fields_from_npz(mesh, tmp_path / "fields.npz", tmp_path / "fields.vtu")
    for reader in (
        lambda: meshio.read(tmp_path / "fields.vtu").cell_data["von_mises_mpa"][0],
        lambda: pv.read(tmp_path / "fields.vtu").cell_data["von_mises_mpa"],
    ):
        np.testing.assert_allclose(
            reader(), src["element_von_mises_pa"].astype(float) / 1e6, rtol=1e-12
        )
    m = meshio.read(tmp_path / "fields.vtu")
    np.testing.assert_allclose(
        m.point_data["displacement_mm"].reshape(-1), src["u_tmax_m"].astype(float) * 1e3, rtol=1e-12
    )
    assert "stress_xx_mpa" not in m.cell_data  # the npz holds no components: none invented
    assert np.flatnonzero(m.cell_data["crack_root"][0]).tolist() == root.tolist()

    # with the components stored, von Mises and s1 come from them
    src = _pipeline_like_npz(tmp_path / "fields.npz", mesh, u, s, root, with_components=True)
    write_case_fields_from_npz(mesh, tmp_path / "fields.npz", tmp_path / "fields.vtu")
    m = meshio.read(tmp_path / "fields.vtu")
    s32 = src["element_stress_voigt_pa"].astype(float)
    np.testing.assert_allclose(m.cell_data["stress_xy_mpa"][0], s32[:, 5] / 1e6, rtol=1e-12)
    assert m.cell_data["max_principal_mpa"][0][0] == pytest.approx(120.0, rel=1e-6)


def test_time_series_xdmf_hdf5_reads_back_at_each_instant(tmp_path, mesh, fields, monkeypatch):
    u, s = fields
    times = np.array([0.0, 1e-4, 2.5e-4])
    us = np.stack([u * (k + 1) for k in range(3)])
    ss = np.stack([s * (1 - 0.5 * k) for k in range(3)])
    elsewhere = tmp_path / "cwd"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)  # meshio would put the HDF5 in the working directory
    files = write_case_fields(
        mesh,
        tmp_path / "out" / "fields.vtu",
        displacement_m=us,
        element_stress_pa=ss,
        instants=times,
        crack_fronts=mesh.crack_fronts,
    )
    assert files["paraview_fields"] == "fields.xdmf" and files["paraview_heavy"] == "fields.h5"
    assert not list(elsewhere.iterdir())
    out = tmp_path / "out"
    assert sorted(p.name for p in out.iterdir()) == ["crack_front.vtp", "fields.h5", "fields.xdmf"]

    with meshio.xdmf.TimeSeriesReader(out / "fields.xdmf") as reader:
        points, cells = reader.read_points_cells()
        np.testing.assert_allclose(points, mesh.points * 1e3, rtol=1e-12)
        assert reader.num_steps == 3
        for k in range(3):
            t, pd, cd = reader.read_data(k)
            assert t == pytest.approx(times[k])
            np.testing.assert_allclose(pd["displacement_mm"], us[k] * 1e3, rtol=1e-12)
            np.testing.assert_allclose(cd["stress_zz_mpa"][0], ss[k][:, 2] / 1e6, rtol=1e-12)

    r = pv.get_reader(str(out / "fields.xdmf"))
    assert np.allclose(r.time_values, times)
    r.set_active_time_value(times[2])
    g = r.read()
    g = g[0] if isinstance(g, pv.MultiBlock) else g
    np.testing.assert_allclose(g.point_data["displacement_mm"], us[2] * 1e3, rtol=1e-12)
    np.testing.assert_allclose(g.cell_data["stress_xx_mpa"], ss[2][:, 0] / 1e6, rtol=1e-12)


def test_bad_shapes_are_refused_with_the_field_named(tmp_path, mesh, fields):
    u, s = fields
    with pytest.raises(ConfigError, match="displacement_m"):
        write_case_fields(mesh, tmp_path / "fields.vtu", displacement_m=u[:-1])
    with pytest.raises(ConfigError, match="element_stress_pa"):
        write_case_fields(mesh, tmp_path / "fields.vtu", element_stress_pa=s[:, :3])
    with pytest.raises(ConfigError, match="instants"):
        write_case_fields(
            mesh, tmp_path / "f.xdmf", displacement_m=np.stack([u, u]), instants=[0.0, 1.0, 2.0]
        )
    with pytest.raises(ConfigError, match="path"):
        write_case_fields(mesh, tmp_path / "fields.vtk", displacement_m=u)
    assert not list(tmp_path.iterdir())


@pytest.mark.slow
def test_a_cracked_gmsh_cage_under_a_pocket_load_round_trips(tmp_path):
    """The coarse gmsh cage with its sharp crack: a static pocket load, its fields and front in ParaView."""
    from workbench.mesh import names
    from workbench.verify.cases_reduction import coarse_mesh

    mesh, fe, cfg = coarse_mesh()
    z = cfg.cage.n_pockets
    wall = names.pocket_wall(0, "minus")
    fixed = {names.pocket_wall(z // 2, side): "xyz" for side in ("minus", "plus")}
    u = np.asarray(fe.solve_static(loads={wall: np.array([0.0, -100.0, 0.0])}, fixed=fixed))
    s = np.asarray(fe.element_stress(u))
    files = write_case_fields(
        mesh,
        tmp_path / "fields.vtu",
        displacement_m=u,
        element_stress_pa=s,
        crack_fronts=mesh.crack_fronts,
    )
    assert files["paraview_front"] == "crack_front.vtp"
    m = meshio.read(tmp_path / "fields.vtu")
    g = pv.read(tmp_path / "fields.vtu")
    np.testing.assert_allclose(m.point_data["displacement_mm"], u.reshape(-1, 3) * 1e3, rtol=1e-12)
    np.testing.assert_allclose(g.cell_data["stress_xx_mpa"], s[:, 0] / 1e6, rtol=1e-12)
    assert g.volume == pytest.approx(mesh.volume() * 1e9, rel=1e-9)  # mm^3: the grid is the mesh
    front = pv.read(tmp_path / "crack_front.vtp")
    cf = mesh.crack_fronts[0]
    np.testing.assert_allclose(front.points, cf.points * 1e3, rtol=1e-6)
    # consecutive stations are neighbours along the front: the polyline never jumps across it
    steps = np.linalg.norm(np.diff(cf.points, axis=0), axis=1)
    assert steps.max() < 5 * np.median(steps)
