"""`workbench grow specimen sent`: JSON interface, resume and bad options."""

from __future__ import annotations

import json

import pytest

from workbench.commands.main import main


def test_grow_sent_json_keys_and_resume(tmp_path, capsys):
    argv = ["grow", "specimen", "sent", "--a-over-w", "0.3", "--to", "0.33", "--da", "0.3"]
    argv += ["--tip-over-a", "0.05", "--workdir", str(tmp_path), "--json"]
    assert main(argv) == 0
    d = json.loads(capsys.readouterr().out)
    for k in ("a_mm", "cycles", "K_I_max", "kink_deg"):
        assert isinstance(d[k], list) and len(d[k]) == len(d["a_mm"]) >= 2
    assert d["stop_reason"] == "target"
    assert d["a_mm"][0] == pytest.approx(6.0) and d["a_mm"][-1] == pytest.approx(6.6, rel=1e-3)
    assert d["cycles"][0] == 0 and all(
        b > a for a, b in zip(d["cycles"], d["cycles"][1:], strict=False)
    )
    assert all(abs(k) < 1.0 for k in d["kink_deg"])  # mode I: no kink
    assert (tmp_path / "path.npz").exists() and d["path_file"].endswith("path.npz")
    # coarse mesh (tip a/20): within 10 % of the Tada integral (measured +4.2 %)
    assert d["cycles"][-1] == pytest.approx(d["cycles_reference"], rel=0.10)
    assert main(argv) == 0  # resumed from the step files
    assert json.loads(capsys.readouterr().out)["cycles"] == pytest.approx(d["cycles"])


@pytest.mark.parametrize(
    "extra",
    [
        ["--a-over-w", "0.3", "--to", "0.2"],
        ["--a-over-w", "0.95", "--to", "0.97"],
        ["--a-over-w", "0.3", "--to", "0.4", "--da", "-1"],
        ["--a-over-w", "0.3", "--to", "0.4", "--stress", "0"],
    ],
)
def test_bad_options_exit_2_with_one_line(extra, capsys):
    assert main(["grow", "specimen", "sent", *extra]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "must" in err


@pytest.mark.parametrize(
    "extra",
    [
        ["--da", "0"],
        ["--pocket-force", "-5"],
        ["--steps", "0"],
        ["--no-crack"],
        ["--front-zone", "-1"],
    ],
)
def test_cage_bad_options_exit_2_before_meshing(extra, capsys):
    assert main(["grow", "cage", *extra]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1


@pytest.mark.slow
def test_cage_growth_json_and_image(tmp_path, capsys):
    """Coarse cage (1.5 mm, front 0.06 mm), sharp 1.0 mm crack, two steps of 0.2 mm."""
    argv = ["grow", "cage", "--size", "1.5", "--front-size", "0.06", "--crack-depth", "1.0"]
    argv += ["--da", "0.2", "--steps", "2", "--workdir", str(tmp_path), "--render", "--json"]
    assert main(argv) == 0
    d = json.loads(capsys.readouterr().out)
    for k in ("a_mm", "cycles", "K_I_max", "kink_deg", "Y_fe", "Y_tada_tension", "Y_tada_bending"):
        assert isinstance(d[k], list) and len(d[k]) == len(d["a_mm"]) == 3
    assert d["stop_reason"] == "steps" and "static pocket load case" in d["loads"]
    assert d["a_mm"][2] > d["a_mm"][1] > d["a_mm"][0] == pytest.approx(1.0)
    assert all(y > 0 for y in d["Y_fe"]) and d["Y_paper"] == 1.1215
    assert d["life_paper_form_cycles"] > 0 and d["sigma_ref_mpa"] > 0
    assert (tmp_path / "fronts.png").stat().st_size > 1000
    assert (tmp_path / "Y_a.png").exists() and (tmp_path / "cage_growth.json").exists()


def test_growth_front_zone_defaults_to_ten_front_sizes_within_the_mesher_cap():
    """The growth mesh keeps the M-integral tube (6 h) inside a 10 h zone; the mesher's cap
    min(20 h, a/4) still applies to a shallow crack; a case or option value wins; the zone
    changes the mesh key (and the mesh: tests/test_mesh_front_zone.py)."""
    from workbench.config import n1013
    from workbench.fracture.cage_growth import growth_mesh_config
    from workbench.mesh.cache import mesh_key

    cfg = n1013().with_crack(width_mm=0.0).validate()  # 1.88 mm, h = 0.03 mm
    assert growth_mesh_config(cfg).mesh.front_zone_radius_mm == pytest.approx(0.30)
    shallow = cfg.with_crack(depth_mm=0.47).validate()
    assert growth_mesh_config(shallow).mesh.front_zone_radius_mm == pytest.approx(0.1175)
    assert growth_mesh_config(cfg, 0.2).mesh.front_zone_radius_mm == 0.2
    assert mesh_key(growth_mesh_config(cfg)) != mesh_key(cfg)


@pytest.mark.slow
def test_cage_growth_paper_mesh_one_kinked_step(tmp_path, capsys):
    """The paper's mesh (0.5 mm, 0.03 mm at the front, 10 h front zone), the 1.88 mm crack, one
    0.1 mm step along the MTS kink (several minutes, ~3.5 GB): the path-following front turns
    the lead station's kink toward zero, the crack deepens by at most Delta a_max and the
    interaction integral stays a small part of the solve."""
    argv = ["grow", "cage", "--crack-depth", "1.88", "--da", "0.1", "--steps", "1"]
    argv += ["--workdir", str(tmp_path), "--json"]
    assert main(argv) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["load_source"] == "static" and "kinked path" in d["front_model"]
    a0, a1 = d["a_mm"]
    assert 0 < a1 - a0 <= 0.1 + 1e-9
    k0, k1 = d["kink_deg"]
    assert abs(k0) > 5.0 and abs(k1) < 0.5 * abs(k0)
    for s in d["seconds"]:
        assert s["sif"] < 0.10 * s["solve"]
