"""``workbench life``: the plain form, calibrate, materials, JSON keys and clear errors."""

import json
from pathlib import Path

import numpy as np
import pytest

from workbench.commands.main import main

TABLES = str(Path(__file__).parent / "data" / "paper_tables.csv")


def _json(capsys, argv):
    rc = main(argv)
    out = capsys.readouterr().out
    assert rc == 0, out
    return json.loads(out)


def test_life_json_keys_and_paper_value(capsys):
    d = _json(capsys, ["life", "--sigma-max", "107.04", "--a0", "1.88", "--json"])
    assert {"cycles", "a_critical_mm", "governed_by", "propagates"} <= set(d)
    assert d["cycles"] == pytest.approx(6.2995e5, rel=1e-4)
    assert d["governed_by"] == "toughness" and d["propagates"] is True


def test_life_ligament_and_below_threshold(capsys):
    d = _json(
        capsys, ["life", "--sigma-max", "107.04", "--a0", "1.88", "--ligament", "2.35", "--json"]
    )
    assert d["governed_by"] == "ligament" and d["a_critical_mm"] == pytest.approx(2.35)
    d = _json(capsys, ["life", "--sigma-max", "15.31", "--a0", "1.88", "--json"])
    assert d["propagates"] is False and d["cycles"] is None


def test_life_load_ratio_options(capsys):
    a = _json(capsys, ["life", "--sigma-max", "100", "--a0", "1", "--R", "0.5", "--json"])
    b = _json(capsys, ["life", "--sigma-max", "100", "--a0", "1", "--sigma-min", "50", "--json"])
    assert a["cycles"] == pytest.approx(b["cycles"]) and a["R"] == pytest.approx(0.5)
    with pytest.raises(SystemExit) as info:  # argparse: mutually exclusive options
        main(["life", "--sigma-max", "100", "--a0", "1", "--R", "0.5", "--sigma-min", "50"])
    assert info.value.code == 2


def test_life_history_and_y_table(capsys, tmp_path):
    h = tmp_path / "h.csv"
    h.write_text("sigma_mpa\n" + "\n".join(["0", "100", "0", "100", "0"]) + "\n")
    d = _json(capsys, ["life", "--a0", "1", "--history", str(h), "--json"])
    assert d["cycles_per_block"] == 2 and d["method"] == "block_loading"
    ref = _json(capsys, ["life", "--sigma-max", "100", "--a0", "1", "--json"])
    assert d["cycles"] == pytest.approx(ref["cycles"], rel=1e-6)
    y = tmp_path / "y.csv"
    a = np.array([0.5, 1.0, 2.0])
    y.write_text(
        "a_mm,K_mpa_sqrt_m,sigma_mpa\n"
        + "".join(f"{ai},{1.1215 * 100 * np.sqrt(np.pi * ai * 1e-3)},100\n" for ai in a)
    )
    t = _json(
        capsys,
        [
            "life",
            "--sigma-max",
            "100",
            "--a0",
            "1",
            "--y-table",
            str(y),
            "--ligament",
            "2",
            "--json",
        ],
    )
    c = _json(capsys, ["life", "--sigma-max", "100", "--a0", "1", "--ligament", "2", "--json"])
    assert t["method"] == "numeric" and t["cycles"] == pytest.approx(c["cycles"], rel=1e-6)


def test_calibrate_json(capsys):
    d = _json(capsys, ["life", "calibrate", TABLES, "--fit-kc", "--json"])
    assert {"C", "m", "K_C", "units", "max_rel_error"} <= set(d)
    assert d["m"] == pytest.approx(3.0, rel=1e-4) and d["K_C"] == pytest.approx(100, rel=2e-3)
    assert d["max_rel_error"] < 5e-5
    d = _json(capsys, ["life", "calibrate", TABLES, "--units", "mm, MPa*sqrt(mm)", "--json"])
    # 6.9e-12 m/cycle/(MPa√m)^3 in mm/cycle/(MPa√mm)^3: x 1e3 mm/m / (√(1000) MPa√mm per MPa√m)^3
    assert d["C"] == pytest.approx(6.9e-12 * 1e3 / 1000**1.5, rel=1e-3) and d["units"].startswith(
        "mm"
    )


def test_user_paris_constants_in_any_units_give_the_same_life(capsys):
    base = ["life", "--sigma-max", "100", "--a0", "1", "--json"]
    a = _json(capsys, base + ["--paris-C", "6.9e-12", "--paris-m", "3"])
    b = _json(
        capsys,
        base
        + [
            "--paris-C",
            str(6.9e-12 * 1e3 / 1000**1.5),
            "--paris-m",
            "3",
            "--paris-units",
            "mm, MPa*sqrt(mm)",
        ],
    )
    brass = _json(capsys, base)
    assert (
        a["cycles"]
        == pytest.approx(b["cycles"], rel=1e-12)
        == pytest.approx(brass["cycles"], rel=1e-12)
    )
    tough = _json(capsys, base + ["--K-C", "50"])
    assert tough["a_critical_mm"] == pytest.approx(brass["a_critical_mm"] / 4, rel=1e-12)
    low = _json(
        capsys, ["life", "--sigma-max", "15.31", "--a0", "1.88", "--delta-K-th", "1", "--json"]
    )
    assert low["propagates"] is True


def test_materials_listing(capsys):
    d = _json(capsys, ["life", "materials", "--json"])
    assert "brass" in d and d["brass"]["m"] == 3.0


@pytest.mark.parametrize(
    "argv, word",
    [
        (["life", "--sigma-max", "100", "--a0", "-1"], "--a0"),
        (["life", "--sigma-max", "107.04", "--a0", "300"], "critical size"),
        (["life", "--sigma-max", "100", "--a0", "1", "--material", "unobtainium"], "unobtainium"),
        (["life", "--a0", "1"], "--sigma-max"),
        (["life", "frob"], "frob"),
        (["life", "calibrate"], "calibrate"),
        (["life", "calibrate", "/nonexistent.csv"], "no such"),
        (
            ["life", "--sigma-max", "100", "--a0", "1", "--paris-C", "1e-11", "--paris-m", "0"],
            "paris.m",
        ),
        (
            ["life", "--sigma-max", "100", "--a0", "1", "--paris-C", "1e-11", "--paris-m", "-3"],
            "paris.m",
        ),
        (["life", "--sigma-max", "100", "--a0", "1", "--paris-C", "1e-11"], "both"),
        (
            [
                "life",
                "--sigma-max",
                "100",
                "--a0",
                "1",
                "--paris-C",
                "1",
                "--paris-m",
                "3",
                "--paris-units",
                "mm, MPa*sqrt(furlong)",
            ],
            "furlong",
        ),
    ],
)
def test_bad_input_one_line_error(capsys, argv, word):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert word in err and "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_empty_history_error(capsys, tmp_path):
    h = tmp_path / "empty.csv"
    h.write_text("sigma_mpa\n")
    assert main(["life", "--a0", "1", "--history", str(h)]) == 2
    assert "empty" in capsys.readouterr().err
