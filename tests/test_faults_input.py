"""Fault injection, bad input: size guards (class 2), silent wrong answers (5), names that are
paths (6), vague refusals (8). Each case runs the CLI in-process and needs a clear refusal: exit
code 2, one stderr line that names the option or field, no traceback, no internal error.
See docs/reliability.md for the classes and the counts."""

from __future__ import annotations

import os

import numpy as np
import pytest

from workbench.commands.main import main

COARSE = ["--size", "3", "--front-size", "0.3"]


@pytest.fixture(autouse=True)
def _own_cache(tmp_path_factory, monkeypatch):
    cache = tmp_path_factory.getbasetemp() / "faults_input_cache"
    monkeypatch.setenv("WORKBENCH_CACHE", str(cache))
    monkeypatch.delenv("WORKBENCH_FORCE", raising=False)
    monkeypatch.delenv("WORKBENCH_MEMORY_GIB", raising=False)


@pytest.fixture(scope="module")
def files(tmp_path_factory):
    d = tmp_path_factory.mktemp("fault_inputs")

    def w(name, data):
        p = d / name
        if isinstance(data, bytes):
            p.write_bytes(data)
        else:
            p.write_text(data, encoding="utf-8")
        return str(p)

    study = '[study]\nname = "{}"\nparameter = "cracks[0].depth_mm"\nvalues = [1.0]\n'
    out = {
        "h_text": w("h_text.txt", "stress\n10\nabc\n20\n30\n"),
        "h_two_col": w("h_two.csv", "0,10\n1,200\n2,10\n"),
        "h_bad_header": w("h_hdr.csv", "t,s\n0,10\n1,200\n"),
        "h_const": w("h_const.txt", "50\n50\n50\n"),
        "h_nan": w("h_nan.txt", "10\nnan\n20\n"),
        "h_one": w("h_one.txt", "10\n"),
        "h_ragged": w("h_rag.csv", "t,stress_mpa\n0,10\n1\n"),
        "bin": w("binary.toml", bytes(range(256)) * 4),
        "latin1": w("latin1.toml", '[study]\nname = "caf\xe9"\n'.encode("latin-1")),
        "nul": w("nul.toml", "[study]\x00\n"),
        "load0": w("load0.toml", "[operating]\nradial_load_n = 0.0\n"),
        "speed": w("speed.toml", "[operating]\ninner_speed_rpm = 1e9\n"),
        "partial": w("partial.toml", "[cage_material]\npoisson_ratio = 0.5\n"),
        "speed_out": w("speed_out.toml", "[operating]\nouter_speed_rpm = -1e9\n"),
        "paper": w(
            "paper.toml",
            study.format("p") + 'paper = "no_such_paper"\n',
        ),
        "dir": str(d),
    }
    np.save(d / "h2d.npy", np.ones((3, 2)))
    out["h_2d"] = str(d / "h2d.npy")
    (d / "hstr.npy").write_bytes(b"not an npy file at all")
    out["h_badnpy"] = str(d / "hstr.npy")
    for tag, name in {
        "dotdot": "..",
        "up": "../escape",
        "abs": "/tmp/abs",
        "hidden": ".hidden",
        "slash": "a/b",
        "backslash": "a\\\\b",
        "long": "x" * 200,
        "empty": "",
        "dots_inside": "a..b",
    }.items():
        out[f"name_{tag}"] = w(f"name_{tag}.toml", study.format(name))
    return out


CALIB = "tests/data/paper_tables.csv"

# (id, argv (with {file} placeholders), words the one-line message must contain)
REFUSALS = [
    # class 2: size guards, estimate in the message, --force offered
    ("mesh_size", ["mesh", "--size", "0.1"], ["--size", "GiB", "--force"]),
    ("mesh_front", ["mesh", "--size", "0.5", "--front-size", "0.001"], ["--front-size", "GiB"]),
    ("modes_size", ["modes", "--size", "0.05", "--front-size", "0.03"], ["--size", "GiB"]),
    (
        "simulate_rate",
        # 2e7 samples: inside the rate's range (<= 1e7 Hz), beyond the memory
        ["simulate", "--rigid-cage", "--duration", "2", "--rate", "1e7", "--no-progress"],
        ["--rate", "GiB", "samples"],
    ),
    (
        "simulate_warmup",
        ["simulate", "--rigid-cage", "--duration", "0.001", "--warmup", "100", "--no-progress"],
        ["--warmup", " h ", "--force"],
    ),
    (
        "simulate_duration",
        ["simulate", "--rigid-cage", "--duration", "1000", "--no-progress"],
        ["--duration", " h "],
    ),
    (
        "specimen_tip",
        ["specimen", "sent", "--a-over-w", "0.3", "--tip-over-a", "1e-7"],
        ["--tip-over-a", "GiB"],
    ),
    ("specimen_penny_tip", ["specimen", "penny", "--tip-over-a", "1e-6"], ["--tip-over-a"]),
    (
        "reduce_cutoff",
        ["reduce", *COARSE, "--fixed-interface-cutoff-hz", "1e9"],
        ["--fixed-interface-cutoff-hz", " h "],
    ),
    # class 5: silent wrong answers become refusals
    ("history_text", ["life", "--a0", "0.1", "--history", "{h_text}"], ["line 3", "'abc'"]),
    ("history_two_col", ["life", "--a0", "0.1", "--history", "{h_two_col}"], ["2 columns"]),
    ("history_header", ["life", "--a0", "0.1", "--history", "{h_bad_header}"], ["stress_mpa"]),
    ("history_ragged", ["life", "--a0", "0.1", "--history", "{h_ragged}"], ["line 3"]),
    ("history_const", ["life", "--a0", "0.1", "--history", "{h_const}"], ["constant", "50"]),
    ("history_nan", ["life", "--a0", "0.1", "--history", "{h_nan}"], ["finite"]),
    ("history_one", ["life", "--a0", "0.1", "--history", "{h_one}"], ["at least 2"]),
    ("history_2d", ["life", "--a0", "0.1", "--history", "{h_2d}"], ["1-D"]),
    ("history_badnpy", ["life", "--a0", "0.1", "--history", "{h_badnpy}"], [".npy"]),
    ("calibrate_kc0", ["life", "calibrate", CALIB, "--K-C", "0"], ["--K-C", "positive"]),
    ("calibrate_kcnan", ["life", "calibrate", CALIB, "--K-C", "nan"], ["--K-C"]),
    ("calibrate_kc_small", ["life", "calibrate", CALIB, "--K-C", "1"], ["no life", "rows"]),
    ("modes_sigma_pos", ["modes", *COARSE, "--sigma", "1e12"], ["--sigma", "negative"]),
    ("modes_sigma_nan", ["modes", *COARSE, "--sigma", "nan"], ["--sigma"]),
    ("modes_sigma_zero", ["modes", *COARSE, "--sigma", "0"], ["--sigma"]),
    ("modes_sigma_inf", ["modes", *COARSE, "--sigma=-inf"], ["--sigma"]),
    ("modes_rigid_neg", ["modes", *COARSE, "--rigid-below-hz", "-1"], ["--rigid-below-hz"]),
    ("modes_rigid_nan", ["modes", *COARSE, "--rigid-below-hz", "nan"], ["--rigid-below-hz"]),
    ("verify_only_empty", ["verify", "--only", ""], ["--only", "empty"]),
    ("verify_only_commas", ["verify", "--only", " , "], ["--only", "empty"]),
    ("study_paper", ["study", "{paper}"], ["study.paper", "no_such_paper", "known"]),
    # class 6: names from input files are not paths
    *[
        (f"study_name_{t}", ["study", f"{{name_{t}}}"], ["study.name", "plain name"])
        for t in ("dotdot", "up", "abs", "hidden", "slash", "backslash", "long", "empty")
    ],
    ("study_name_dots", ["study", "{name_dots_inside}"], ["study.name"]),
    # class 8: the message names the field that is wrong, and the file
    ("crack_width", ["mesh", "--crack-width", "5"], ["--crack-width", "width_mm"]),
    ("crack_width_reach", ["mesh", "--crack-width", "3"], ["--crack-width", "width_mm"]),
    ("crack_depth", ["mesh", "--crack-depth", "5"], ["--crack-depth", "depth_mm"]),
    ("config_binary", ["mesh", "{bin}"], ["not UTF-8", "binary.toml"]),
    ("study_latin1", ["study", "{latin1}"], ["not UTF-8", "latin1.toml", "offset 19"]),
    ("study_nul", ["study", "{nul}"], ["NUL", "nul.toml"]),
    ("study_folder", ["study", "{dir}"], ["is a folder"]),
    ("config_folder", ["mesh", "--config", "{dir}"], ["is a folder"]),
    ("load_zero", ["mesh", "{load0}"], ["operating.radial_load_n"]),
    ("partial_material", ["mesh", "{partial}"], ["cage_material.name", "required"]),
    ("speed_huge", ["mesh", "{speed}"], ["operating.inner_speed_rpm", "n*dm"]),
    ("speed_outer", ["mesh", "{speed_out}"], ["operating.outer_speed_rpm"]),
    (
        "life_ligament",
        ["life", "--a0", "0.1", "--sigma-max", "9", "--ligament", "-1"],
        ["--ligament"],
    ),
    (
        "life_geometry",
        ["life", "--a0", "0.1", "--sigma-max", "9", "--geometry-factor", "nan"],
        ["--geometry-factor"],
    ),
    (
        "life_paris_units_alone",
        ["life", "--a0", "0.1", "--sigma-max", "9", "--paris-units", "mm, MPa*sqrt(mm)"],
        ["--paris-units", "--paris-C"],
    ),
    (
        "life_paris_c",
        ["life", "--a0", "0.1", "--sigma-max", "9", "--paris-C", "-1", "--paris-m", "3"],
        ["--paris-C"],
    ),
]


def cli(argv) -> int:
    """``main(argv)``, with argparse's own refusals (SystemExit) returned as their code."""
    try:
        return main(argv)
    except SystemExit as exit_:
        return int(exit_.code or 0)


def _fill(argv, files):
    return [a.format(**files) if "{" in a else a for a in argv]


def assert_clear_refusal(rc, err, words):
    lines = err.strip().splitlines()
    assert rc == 2, err
    assert "Traceback" not in err and "internal error" not in err
    assert len(lines) == 1, err
    for w in words:
        assert w in lines[0], (w, lines[0])


@pytest.mark.parametrize("argv, words", [c[1:] for c in REFUSALS], ids=[c[0] for c in REFUSALS])
def test_clear_refusal(argv, words, files, capsys):
    rc = cli(_fill(argv, files))
    assert_clear_refusal(rc, capsys.readouterr().err, words)


# ------------------------------------------------------------------ force and estimates
def test_force_lets_a_refused_mesh_through(monkeypatch, capsys, tmp_path):
    monkeypatch.setenv("WORKBENCH_CACHE", str(tmp_path))  # a cold cache: the guard runs
    monkeypatch.setenv("WORKBENCH_MEMORY_GIB", "0.001")  # a 1 MiB machine
    rc = main(["mesh", *COARSE])
    assert_clear_refusal(rc, capsys.readouterr().err, ["--size", "GiB"])
    assert main(["mesh", *COARSE, "--force", "--json"]) == 0
    assert '"nodes"' in capsys.readouterr().out
    assert "WORKBENCH_FORCE" not in os.environ  # --force does not outlive its command


def test_mesh_estimate_within_a_factor_two_of_gmsh(monkeypatch):
    from dataclasses import replace

    from workbench.config.model import n1013
    from workbench.mesh.cache import build_cage_mesh
    from workbench.mesh.limits import estimate_mesh_tets

    cfg = n1013()
    cfg = replace(cfg, mesh=replace(cfg.mesh, size_mm=3.0, crack_front_size_mm=0.3))
    mesh, _ = build_cage_mesh(cfg)
    ratio = estimate_mesh_tets(cfg) / mesh.n_elements
    assert 0.5 < ratio < 2.0, ratio
    # the estimate moves with the option it guards
    finer = replace(cfg, mesh=replace(cfg.mesh, crack_front_size_mm=0.01))
    assert estimate_mesh_tets(finer) > 3 * estimate_mesh_tets(cfg)


def test_reduction_guard_counts_modes_and_time():
    from workbench.reduction.limits import check_reduction_size, shell_mode_count, weyl_mode_count

    brass = type("M", (), {"E": 1.06e11, "nu": 0.324, "rho": 8545.0})()
    # Weyl N ~ f^3 and the shell count ~ f: both grow with the cutoff
    assert weyl_mode_count(2e5, 6.8e-6, 1.06e11, 0.324, 8545) == pytest.approx(
        8 * weyl_mode_count(1e5, 6.8e-6, 1.06e11, 0.324, 8545)
    )
    assert shell_mode_count(2e5, 1.7e-3, 4e-3, brass) == pytest.approx(
        2 * shell_mode_count(1e5, 1.7e-3, 4e-3, brass)
    )
    mesh = type(
        "Mesh",
        (),
        {
            "n_nodes": 2000,
            "facet_sets": {str(i): None for i in range(58)},
            "points": np.array([[0.039, 0, 0], [0.043, 0, 0]]),
            "volume": lambda self: 6.8e-6,
        },
    )()
    from workbench.config.reduction import ReductionOptions
    from workbench.errors import ConfigError

    check_reduction_size(mesh, brass, ReductionOptions(cutoff_hz=1e5))  # fits
    with pytest.raises(ConfigError, match="cutoff"):
        check_reduction_size(mesh, brass, ReductionOptions(cutoff_hz=1e8))


# ------------------------------------------------------------------ warnings (class 5)
def test_absurd_paris_C_is_warned_with_the_number(capsys):
    argv = ["life", "--a0", "0.1", "--sigma-max", "100", "--paris-C", "1e300", "--paris-m", "3"]
    assert main([*argv, "--no-threshold", "--json"]) == 0
    cap = capsys.readouterr()
    assert "less than one" in cap.err and "1e+300" in cap.err
    import json

    assert json.loads(cap.out)["warnings"]


def test_coarse_mesh_volume_loss_is_warned(capsys, caplog):
    assert main(["mesh", "--size", "100", "--front-size", "3", "--json"]) == 0
    import json

    out = json.loads(capsys.readouterr().out)
    assert out["volume_error"] < -0.01
    assert "too coarse" in caplog.text and "% below" in caplog.text


def test_fine_mesh_has_no_volume_warning(capsys, caplog):
    assert main(["mesh", *COARSE, "--json"]) == 0
    import json

    assert abs(json.loads(capsys.readouterr().out)["volume_error"]) < 0.01
    assert "too coarse" not in caplog.text


def test_rigid_mode_count_is_warned(capsys):
    assert main(["modes", *COARSE, "--rigid-below-hz", "5000"]) == 0
    assert "a free cage has 6 rigid-body modes" in capsys.readouterr().err


@pytest.mark.parametrize("umask, mode", [(0o022, 0o644), (0o077, 0o600), (0o002, 0o664)])
def test_files_follow_the_umask(tmp_path, umask, mode):
    from workbench.storage import atomic_write_text

    old = os.umask(umask)
    try:
        atomic_write_text(tmp_path / "a.json", "{}")
    finally:
        os.umask(old)
    assert (tmp_path / "a.json").stat().st_mode & 0o777 == mode


def test_history_with_a_stress_column_header_is_read(tmp_path, capsys):
    p = tmp_path / "h.csv"
    p.write_text("time_s,stress_mpa\n0,10\n1,200\n2,10\n3,250\n")
    q = tmp_path / "h.txt"
    q.write_text("10\n200\n10\n250\n")
    assert main(["life", "--a0", "0.1", "--history", str(p), "--json"]) == 0
    a = capsys.readouterr().out
    assert main(["life", "--a0", "0.1", "--history", str(q), "--json"]) == 0
    assert a == capsys.readouterr().out  # the time column is not read as stress


def test_case_labels_become_plain_folder_names():
    from workbench.study.study import study_from_dict

    s = study_from_dict(
        {
            "study": {
                "name": "labels",
                "cases": [{"label": "../../etc", "set": {}}, {"label": "/abs/x", "set": {}}],
            }
        }
    )
    for c in s.cases:
        assert "/" not in c.case_id and ".." not in c.case_id


def test_require_inside_refuses_a_symlink_out(tmp_path):
    from workbench.errors import ConfigError
    from workbench.storage import require_inside

    (tmp_path / "results").mkdir()
    (tmp_path / "results" / "link").symlink_to(tmp_path)
    require_inside(tmp_path / "results", tmp_path / "results" / "a", "x")
    with pytest.raises(ConfigError, match="outside"):
        require_inside(tmp_path / "results", tmp_path / "results" / "link" / "b", "x")
