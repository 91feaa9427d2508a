"""Mesh cache (hit, corrupt file rebuilt, errors) and the ``workbench mesh`` command."""

import json
import logging
from dataclasses import replace

import numpy as np
import pytest

from workbench.commands.main import build_parser, main
from workbench.commands.options import config_from_args
from workbench.config.model import MeshOptions, n1013
from workbench.errors import ConfigError, MeshError
from workbench.mesh import build_cage_mesh, cache_file, mesh_cage, mesh_key

COARSE = MeshOptions(
    size_mm=2.0, crack_front_size_mm=0.2, refinement_radius_mm=1.0, threads=1
)  # 1 thread: deterministic


def _uncracked():
    return replace(n1013(), cracks=[], mesh=COARSE).validate()


def test_second_call_is_a_cache_hit(tmp_path, caplog):
    cfg = _uncracked()
    m1, hit1 = build_cage_mesh(cfg, cache_dir=tmp_path)
    assert not hit1 and cache_file(cfg, tmp_path).is_file()
    with caplog.at_level(logging.INFO, logger="workbench.mesh.cache"):
        m2, hit2 = build_cage_mesh(cfg, cache_dir=tmp_path)
    assert hit2 and "cache hit" in caplog.text
    np.testing.assert_array_equal(m1.tets, m2.tets)
    np.testing.assert_array_equal(m1.points, m2.points)
    assert m2.facet_sets.keys() == m1.facet_sets.keys()
    assert m2.meta["hash"] == mesh_key(cfg)
    assert m2.meta["config"]["cage"]["n_pockets"] == 25 and m2.meta["config"]["cracks"] == []
    # another crack (or mesh option) is another key; so is a multi-thread (non-reproducible) mesh
    assert mesh_key(replace(cfg, mesh=replace(COARSE, size_mm=1.9))) != mesh_key(cfg)
    assert mesh_key(replace(cfg, mesh=replace(COARSE, threads=1))) != mesh_key(
        replace(cfg, mesh=replace(COARSE, threads=2))
    )
    assert mesh_key(n1013()) != mesh_key(n1013().with_crack(depth_mm=1.0))


@pytest.mark.parametrize("damage", ["truncate", "garbage"])
def test_corrupt_cache_file_is_rebuilt(tmp_path, caplog, damage):
    cfg = _uncracked()
    mesh, _ = build_cage_mesh(cfg, cache_dir=tmp_path)
    path = cache_file(cfg, tmp_path)
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 3] if damage == "truncate" else b"not a mesh at all")
    with caplog.at_level(logging.WARNING, logger="workbench.mesh.cache"):
        again, hit = build_cage_mesh(cfg, cache_dir=tmp_path)
    assert not hit and "rebuilding" in caplog.text
    assert again.n_elements == mesh.n_elements
    _, hit = build_cage_mesh(cfg, cache_dir=tmp_path)
    assert hit


def test_cache_dir_from_environment(tmp_path, monkeypatch):
    monkeypatch.setenv("WORKBENCH_CACHE", str(tmp_path))
    cfg = _uncracked()
    assert cache_file(cfg).parent == tmp_path / "meshes"


def test_impossible_geometry_is_a_clear_error(tmp_path):
    with pytest.raises(ConfigError, match=r"cracks\[0\]\.depth_mm"):
        build_cage_mesh(n1013().with_crack(depth_mm=3.0), cache_dir=tmp_path)
    with pytest.raises(ConfigError, match="cage.pocket_width_mm"):
        cfg = n1013()
        cfg.cage = replace(cfg.cage, pocket_width_mm=11.0)
        build_cage_mesh(cfg, cache_dir=tmp_path)
    ring = replace(_uncracked(), cracks=n1013().cracks)
    ring.cage = replace(ring.cage, n_pockets=0)
    with pytest.raises(MeshError, match="plain ring"):
        mesh_cage(ring)


def test_gmsh_failure_is_a_mesh_error_with_the_cause(monkeypatch):
    import gmsh

    def boom(dim=3):
        raise Exception("no memory left (simulated)")

    monkeypatch.setattr(gmsh.model.mesh, "generate", boom)
    with pytest.raises(MeshError, match=r"meshing the cage: no memory left \(simulated\)"):
        mesh_cage(_uncracked())
    assert not gmsh.isInitialized()


def test_cli_mesh_json(tmp_path, capsys):
    argv = [
        "mesh",
        "--no-crack",
        "--size",
        "2",
        "--front-size",
        "0.2",
        "--cache-dir",
        str(tmp_path),
        "--json",
    ]
    assert main(argv) == 0
    out = json.loads(capsys.readouterr().out)
    assert set(out) == {
        "nodes",
        "elements",
        "volume_mm3",
        "volume_error",
        "mesh_file",
        "seconds",
        "cache_hit",
    }
    assert out["cache_hit"] is False and out["nodes"] > 1000
    assert out["volume_mm3"] == pytest.approx(6821.93, rel=5e-3)
    assert main(argv) == 0
    again = json.loads(capsys.readouterr().out)
    assert again["cache_hit"] is True and again["mesh_file"] == out["mesh_file"]


def test_cli_export_for_viewing(tmp_path, capsys):
    import meshio

    vtu = tmp_path / "view" / "cage.vtu"
    argv = [
        "mesh",
        "--no-crack",
        "--size",
        "2",
        "--front-size",
        "0.2",
        "--cache-dir",
        str(tmp_path),
        "--export",
        str(vtu),
        "--json",
    ]
    assert main(argv) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["export"] == str(vtu)
    m = meshio.read(vtu)
    names = json.loads((tmp_path / "view" / "cage.vtu.groups.json").read_text())
    assert names[0] == "cage" and "guide" in names
    assert len(m.cells_dict["tetra"]) == out["elements"]
    assert not list((tmp_path / "view").glob(".*tmp*"))


def test_cli_bad_option_is_one_line(capsys):
    assert main(["mesh", "--crack-depth", "3", "--json"]) == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err and "cracks[0].depth_mm" in err and "3.0" in err
    assert main(["mesh", "--no-crack", "--crack-angle", "10"]) == 2
    assert "--crack-angle" in capsys.readouterr().err


def test_config_from_args_applies_overrides(tmp_path):
    from workbench.config.core import save_toml

    parser = build_parser()
    args = parser.parse_args(
        [
            "mesh",
            "--crack-depth",
            "0.94",
            "--crack-angle",
            "15",
            "--crack-location",
            "cross_beam",
            "--crack-pocket",
            "4",
            "--crack-corner",
            "2",
            "--size",
            "0.8",
        ]
    )
    cfg = config_from_args(args)
    c = cfg.cracks[0]
    assert (c.depth_mm, c.angle_deg, c.location, c.pocket, c.corner) == (
        0.94,
        15.0,
        "cross_beam",
        4,
        2,
    )
    assert cfg.mesh.size_mm == 0.8
    path = tmp_path / "case.toml"
    save_toml(cfg, path)
    again = config_from_args(parser.parse_args(["mesh", str(path)]))
    assert again.cracks[0].pocket == 4 and again.mesh.size_mm == 0.8
    again = config_from_args(
        parser.parse_args(["mesh", "--config", str(path), "--crack-width", "0"])
    )
    assert again.cracks[0].sharp
