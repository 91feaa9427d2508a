"""Fault suite of issue 21: one validation path for every input (docs/reliability.md, class 9).

Every bad value below, whether it comes from a TOML file, a command-line flag, a study's
``parameter`` / ``[[study.cases]]`` value or an environment variable, must end before any work
(no gmsh, PARDISO, dynamics) in a refusal that names the field (or option or variable), shows
the value compactly and gives the allowed range or rule; values that are valid must be taken.
A property-based part (hypothesis) draws any number for any numeric field of the config
schema: validation and the size/time guards either accept it or raise ``ConfigError`` naming
the field, never another exception.
"""

from __future__ import annotations

import dataclasses
import math
import types
import typing

import pytest

from workbench.commands.main import main
from workbench.config import WorkbenchConfig, asdict_clean, from_dict, n1013
from workbench.errors import ConfigError, show_value


@pytest.fixture(autouse=True)
def _own_cache(tmp_path_factory, monkeypatch):
    cache = tmp_path_factory.getbasetemp() / "faults_validation_cache"
    monkeypatch.setenv("WORKBENCH_CACHE", str(cache))
    for v in ("WORKBENCH_FORCE", "WORKBENCH_MEMORY_GIB", "WORKBENCH_TIME_LIMIT_H"):
        monkeypatch.delenv(v, raising=False)
    monkeypatch.delenv("WORKBENCH_STALE_TMP_S", raising=False)


def cli(argv) -> int:
    try:
        return main([str(a) for a in argv])
    except SystemExit as exit_:  # argparse
        return int(exit_.code or 0)


def refused(capsys, argv, *words) -> str:
    """Run the CLI; it must refuse (exit 2) with one line holding every word."""
    rc = cli(argv)
    err = capsys.readouterr().err
    lines = err.strip().splitlines()
    assert rc == 2, err
    assert "Traceback" not in err and "internal error" not in err, err
    assert len(lines) == 1, err
    for w in words:
        assert w in lines[0], (w, lines[0])
    return lines[0]


def toml_value(v) -> str:
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, str):
        return f'"{v}"'
    if isinstance(v, float):
        return "nan" if math.isnan(v) else ("inf" if v == math.inf else repr(v))
    if isinstance(v, list):
        return "[" + ", ".join(toml_value(x) for x in v) + "]"
    return str(v)


def config_from_toml_text(text: str) -> WorkbenchConfig:
    """The TOML path of a case file: parse, overlay the preset, type-convert, validate."""
    import tomllib

    from workbench.study.study import deep_merge

    data = deep_merge(asdict_clean(n1013()), tomllib.loads(text))
    return from_dict(WorkbenchConfig, data).validate()


# ------------------------------------------------------------------ 1. the config schema (TOML)
# (table, field, value, words the refusal must hold)
BAD_FIELDS = [
    *[
        (table, "youngs_modulus_mpa", v, ["youngs_modulus_mpa", "1.25e+06"])
        for table in ("cage_material", "ring_material")
        for v in (1e308, 0.0, -1.0, math.inf, math.nan, 1e-300, 1e7)
    ],
    *[
        (table, "density_kg_m3", v, ["density_kg_m3", "25000"])
        for table in ("cage_material", "ring_material")
        for v in (1e-300, 0.0, 1e308, math.nan, 1e5)
    ],
    *[
        ("cage_material", "poisson_ratio", v, ["poisson_ratio", "(-1, 0.5)"])
        for v in (0.5, -1.0, math.nan, 1e308)
    ],
    ("cage_material", "yield_strength_mpa", 1e308, ["yield_strength_mpa", "10000"]),
    ("mesh", "size_mm", 1e308, ["mesh.size_mm", "1e+308", "10000"]),
    ("mesh", "size_mm", 1e-300, ["mesh.size_mm", "0.0001"]),
    ("mesh", "size_mm", math.inf, ["mesh.size_mm", "finite"]),
    ("mesh", "crack_front_size_mm", 1e-300, ["crack_front_size_mm", "0.0001"]),
    ("mesh", "refinement_radius_mm", 1e308, ["refinement_radius_mm", "10000"]),
    ("mesh", "front_zone_radius_mm", 1e308, ["front_zone_radius_mm", "10000"]),
    ("mesh", "threads", 1e308, ["mesh.threads", "1e+308", "[1, 256]"]),
    ("mesh", "threads", 0, ["mesh.threads", "[1, 256]"]),
    ("mesh", "threads", 257, ["mesh.threads", "[1, 256]"]),
    ("mesh", "threads", 2.5, ["mesh.threads", "integer"]),
    ("mesh", "threads", "4", ["mesh.threads", "integer"]),
    ("mesh", "threads", True, ["mesh.threads", "integer"]),
    ("mesh", "algorithm", "magic", ["mesh.algorithm", "hxt"]),
    ("mesh", "algorithm_2d", "magic", ["mesh.algorithm_2d", "frontal-delaunay"]),
    *[
        ("dynamics", name, 1e308, [f"dynamics.{name}", "error control"])
        for name in (
            "atol_displacement_m",
            "atol_velocity_m_s",
            "atol_angle_rad",
            "atol_angular_speed_rad_s",
            "atol_modal",
        )
    ],
    ("dynamics", "max_step_s", 1e-12, ["dynamics.max_step_s", "1e-09"]),
    ("dynamics", "max_step_s", math.nan, ["dynamics.max_step_s", "finite"]),
    ("dynamics", "duration_s", 1e-300, ["dynamics.output_rate_hz", "2 samples"]),
    ("dynamics", "duration_s", 1e6, ["dynamics.duration_s", "3600"]),
    ("dynamics", "duration_s", math.nan, ["dynamics.duration_s", "finite"]),
    ("dynamics", "output_rate_hz", 1e12, ["dynamics.output_rate_hz", "1e+07"]),
    ("dynamics", "warmup_s", 1e308, ["dynamics.warmup_s", "3600"]),
    ("dynamics", "rtol", 1.0, ["dynamics.rtol", "1e-2"]),
    ("dynamics", "method", "euler", ["dynamics.method", "cvode"]),
    ("operating", "inner_speed_rpm", math.nan, ["operating.inner_speed_rpm", "finite"]),
    ("operating", "inner_speed_rpm", 1e308, ["operating.inner_speed_rpm", "n*dm"]),
    ("operating", "speed_ramp_s", 1e308, ["operating.speed_ramp_s", "never reach"]),
    ("operating", "radial_load_n", 0.0, ["operating.radial_load_n", "positive"]),
    ("bearing", "roller_diameter_mm", 1e308, ["bearing.roller_diameter_mm", "10000"]),
    ("bearing", "radial_clearance_mm", 1e308, ["bearing.radial_clearance_mm", "10"]),
    ("cage", "pocket_walls", "bogus", ["cage.pocket_walls", "parallel"]),
    ("cage", "guide", "outer_ring", ["cage.guide", "inner_ring"]),
    ("cage", "n_pockets", 1e308, ["cage.n_pockets", "1e+308", "integer"]),
    ("cage", "outer_diameter_mm", 1e308, ["cage.outer_diameter_mm", "10000"]),
    ("reduction", "n_modes", 1e308, ["reduction.n_modes", "[0, 2000]"]),
    ("reduction", "interface", "rbe9", ["reduction.interface", "rbe3"]),
]


@pytest.mark.parametrize(
    "table, name, value, words",
    BAD_FIELDS,
    ids=[f"{t}.{n}={show_value(v)}" for t, n, v, _ in BAD_FIELDS],
)
def test_toml_field_refused_with_field_value_and_range(table, name, value, words):
    with pytest.raises(ConfigError) as err:
        config_from_toml_text(f"[{table}]\n{name} = {toml_value(value)}\n")
    msg = str(err.value)
    assert len(msg.splitlines()) == 1 and len(msg) < 400, msg  # one compact line
    assert "e+308" not in msg or "1e+308" in msg  # never 309 digits
    for w in words:
        assert w in msg, (w, msg)


def test_physical_values_inside_the_bounds_are_taken():
    cfg = config_from_toml_text(
        "[cage_material]\nname='steel'\ndensity_kg_m3 = 7850.0\nyoungs_modulus_mpa = 2.1e5\n"
        "poisson_ratio = 0.3\n[mesh]\nthreads = 2\nsize_mm = 2.0\n"
    )
    assert cfg.mesh.threads == 2 and cfg.cage_material.youngs_modulus_mpa == 2.1e5


# ------------------------------------------------------------------ 2. a study's parameter values
STUDY_HEAD = '[study]\nname = "s"\nrender = false\n'


def study_of(text: str):
    import tomllib

    from workbench.study.study import study_from_dict

    return study_from_dict(tomllib.loads(STUDY_HEAD + text))


# (parameter, value, words): refused at load (a type or an allowed value) or, for a range, the
# case carries the refusal and runs nothing
BAD_PARAMETERS = [
    ("cage.pocket_walls", "bogus", ["cage.pocket_walls", "parallel"]),
    ("cage.guide", "outer_ring", ["cage.guide", "inner_ring"]),
    ("mesh.algorithm", "magic", ["mesh.algorithm", "hxt"]),
    ("cracks", [[]], ["cracks[0]", "table of CrackSpec"]),
    ("cracks[0]", 1, ["cracks[0]", "table of CrackSpec"]),
    ("mesh", 1, ["mesh", "table of MeshOptions"]),
    ("mesh.threads", 1e308, ["mesh.threads", "[1, 256]"]),
    ("mesh.threads", 1000, ["mesh.threads", "[1, 256]"]),
    ("cage_material.youngs_modulus_mpa", 1e308, ["youngs_modulus_mpa", "1.25e+06"]),
    ("cracks[0].depth_mm", "deep", ["cracks[0].depth_mm", "number"]),
    ("cracks[0].location", "middle", ["cracks[0].location", "side_beam"]),
    ("cracks[0].depth_mm", True, ["cracks[0].depth_mm", "number"]),
    ("dynamics.gravity", 1, ["dynamics.gravity", "true or false"]),
    ("dynamics.atol_modal", 1e308, ["dynamics.atol_modal", "error control"]),
    ("operating.inner_speed_rpm", 0.0, ["operating.inner_speed_rpm", "epicyclic"]),
    ("mesh.size_mm", 1e308, ["mesh.size_mm", "10000"]),
    ("cracks[5].depth_mm", 1.0, ["study.parameter", "no item [5]"]),
    ("cage.nonsense", 1.0, ["study.parameter", "no field 'nonsense'"]),
]


def _refusal_of_study(text: str) -> str:
    try:
        study = study_of(text)
    except ConfigError as err:
        return str(err)
    errors = [c.config_error for c in study.cases if c.config_error]
    assert errors, "the study was accepted"
    return errors[0]


@pytest.mark.parametrize(
    "parameter, value, words", BAD_PARAMETERS, ids=[f"{p}={v!r}" for p, v, _ in BAD_PARAMETERS]
)
def test_study_parameter_gets_the_checks_of_a_toml_file(parameter, value, words):
    msg = _refusal_of_study(f'parameter = "{parameter}"\nvalues = [{toml_value(value)}]\n')
    for w in words:
        assert w in msg, (w, msg)


@pytest.mark.parametrize(
    "parameter, value, words", BAD_PARAMETERS[:8], ids=[f"{p}" for p, _, _ in BAD_PARAMETERS[:8]]
)
def test_study_cases_set_gets_the_same_checks(parameter, value, words):
    text = f'[[study.cases]]\nlabel = "x"\nset = {{ "{parameter}" = {toml_value(value)} }}\n'
    msg = _refusal_of_study(text)
    for w in words:
        assert w in msg, (w, msg)


def test_valid_parameter_values_are_converted_as_in_a_file():
    study = study_of('parameter = "mesh.threads"\nvalues = [2.0]\n')
    assert study.cases[0].config.mesh.threads == 2 and not study.cases[0].config_error
    study = study_of('parameter = "cracks[0].depth_mm"\nvalues = [1]\n')
    assert study.cases[0].config.cracks[0].depth_mm == 1.0
    assert isinstance(study.cases[0].config.cracks[0].depth_mm, float)


# ------------------------------------------------------------------ 3. study pre-flight (= simulate's)
# study settings / config tables that `simulate` refuses: each case is refused before any work
PREFLIGHT = [
    ("duration_s = 100.0\n", "", ["h limit"]),
    ("duration_s = 1e6\n", "", ["study.duration_s", "3600"]),
    ("duration_s = 1e-300\n", "", ["output_rate_hz", "2 samples"]),
    ("duration_s = nan\n", "", ["study.duration_s", "finite"]),
    ("duration_s = inf\n", "", ["study.duration_s", "finite"]),
    ("", "[dynamics]\noutput_rate_hz = 1e12\n", ["output_rate_hz", "1e+07"]),
    ("", "[dynamics]\nmax_step_s = 1e-12\n", ["max_step_s", "1e-09"]),
    ("", "[dynamics]\nmax_step_s = 1e-9\nduration_s = 1.0\n", ["integrator steps"]),
    ("", "[operating]\ninner_speed_rpm = 0.0\n", ["inner_speed_rpm", "epicyclic"]),
    ('statistic = "p90"\nduration_s = 0.02\n', "", ["revolutions", "p90"]),
    (
        'statistic = "median_per_revolution_max"\nduration_s = 0.03\n',
        "",
        ["complete revolutions"],
    ),
    ("duration_s = 0.01\n", "[operating]\nspeed_ramp_s = 0.5\n", ["speed_ramp_s", "never reach"]),
    ("", "[mesh]\nsize_mm = 0.001\ncrack_front_size_mm = 0.001\n", ["tetrahedra", "--force"]),
]


@pytest.mark.parametrize(
    "settings, tables, words", PREFLIGHT, ids=[f"preflight{i}" for i in range(len(PREFLIGHT))]
)
def test_study_refuses_what_simulate_refuses_before_any_case(settings, tables, words):
    msg = _refusal_of_study(
        settings + 'parameter = "cracks[0].depth_mm"\nvalues = [1.0]\n' + tables
    )
    for w in words:
        assert w in msg, (w, msg)


def test_study_preflight_accepts_the_shipped_quick_study():
    from workbench.study.study import load_study

    study = load_study("studies/crack_depth.toml", quick=True)
    assert not [c.config_error for c in study.cases if c.config_error]


# ------------------------------------------------------------------ 4. environment variables
ENV_CASES = [
    ("WORKBENCH_MEMORY_GIB", "nan"),
    ("WORKBENCH_MEMORY_GIB", "abc"),
    ("WORKBENCH_MEMORY_GIB", "-1"),
    ("WORKBENCH_MEMORY_GIB", "inf"),
    ("WORKBENCH_MEMORY_GIB", "1e308"),
    ("WORKBENCH_TIME_LIMIT_H", "nan"),
    ("WORKBENCH_TIME_LIMIT_H", "abc"),
    ("WORKBENCH_TIME_LIMIT_H", "0"),
    ("WORKBENCH_FORCE", "yes"),
]


@pytest.mark.parametrize("var, value", ENV_CASES, ids=[f"{v}={x}" for v, x in ENV_CASES])
def test_env_var_refused_by_name_before_the_work(var, value, monkeypatch, capsys):
    monkeypatch.setenv(var, value)
    # the guards run before gmsh for `mesh` and before the integrator for `simulate`
    argv = ["simulate", "--rigid-cage", "--duration", "0.001", "--no-progress"]
    refused(capsys, argv, var)


def test_env_var_stale_temp_refused_by_name(monkeypatch, tmp_path):
    from workbench.storage import clean_stale_temp_files

    monkeypatch.setenv("WORKBENCH_STALE_TMP_S", "abc")
    with pytest.raises(ConfigError, match="WORKBENCH_STALE_TMP_S"):
        clean_stale_temp_files(tmp_path)


def test_env_var_valid_values_are_used(monkeypatch):
    from workbench.guards import GIB, machine_memory_bytes, time_limit_seconds

    monkeypatch.setenv("WORKBENCH_MEMORY_GIB", "3.5")
    monkeypatch.setenv("WORKBENCH_TIME_LIMIT_H", " ")
    assert machine_memory_bytes() == 3.5 * GIB and time_limit_seconds() == 7200.0


# ------------------------------------------------------------------ 5. command-line flags
CLI_REFUSALS = [
    # negative numbers in scientific notation reach the check (not "expected one argument")
    (["modes", "--sigma", "-1e8", "--size", "1e308"], ["--size", "1e+308", "10000"]),
    (["mesh", "--crack-depth", "-1e-3"], ["--crack-depth", "-0.001", "positive"]),
    (["mesh", "--crack-depth", "-inf"], ["--crack-depth", "finite"]),
    (["mesh", "--crack-angle", "-1E+1"], ["--crack-angle", "-10.0"]),
    (["mesh", "--size", "-.5"], ["--size", "-0.5"]),
    # guard arithmetic: refusals, not OverflowError / ZeroDivisionError
    (["mesh", "--size", "1e308"], ["--size", "10000"]),
    (["mesh", "--front-size", "1e-300"], ["--front-size", "0.0001"]),
    (["mesh", "--size", "1e-4", "--front-size", "1e-4"], ["tetrahedra", "--force"]),
    (["simulate", "--rigid-cage", "--duration", "1e308"], ["--duration", "3600"]),
    (["simulate", "--rigid-cage", "--duration", "100"], ["h limit"]),
    (["simulate", "--rigid-cage", "--rate", "1e308"], ["--rate", "1e+07"]),
    (["simulate", "--rigid-cage", "--warmup", "1e308"], ["--warmup", "3600"]),
    (["simulate", "--rigid-cage", "--duration", "-1e-3"], ["--duration", "positive"]),
    (["reduce", "--fixed-interface-cutoff-hz", "1e308", "--size", "1e308"], ["--size"]),
    (["specimen", "sent", "--a-over-w", "0.3", "--tip-over-a", "1e-300"], ["--tip-over-a"]),
    (["study", "studies/crack_depth.toml", "--jobs", "100000"], ["--jobs", "[1, 256]"]),
    # life: bounds, flags that do nothing, overflow
    (
        ["life", "--sigma-max", "100", "--a0", "1", "--paris-C", "1e-11", "--paris-m", "1e308"],
        ["--paris-m", "1e+308", "20"],
    ),
    (["life", "--sigma-max", "1e-300", "--a0", "1", "--no-threshold"], ["--sigma-max", "0.001"]),
    (["life", "--sigma-max", "1e308", "--a0", "1"], ["--sigma-max", "100000"]),
    (["life", "--sigma-max", "100", "--a0", "1e308"], ["--a0", "10000"]),
    (["life", "--sigma-max", "100", "--a0", "1", "--fit-kc"], ["--fit-kc", "does nothing"]),
    (
        ["life", "--sigma-max", "100", "--a0", "1", "--units", "mm, MPa*sqrt(mm)"],
        ["--units", "does nothing"],
    ),
    (
        [
            "life",
            "--sigma-max",
            "100",
            "--a0",
            "1",
            "--geometry",
            "edge_strip_tension",
            "--ligament",
            "2",
            "--geometry-factor",
            "2",
        ],
        ["--geometry-factor", "constant only"],
    ),
    (
        [
            "life",
            "--sigma-max",
            "100",
            "--a0",
            "1",
            "--geometry",
            "edge_strip_bending",
            "--ligament",
            "2",
            "--geometry-factor",
            "1.1215",
        ],
        ["--geometry-factor"],
    ),
    (["life", "--sigma-max", "100", "--a0", "1", "--K-C", "1e308"], ["--K-C", "10000"]),
    (["life", "--sigma-max", "100", "--a0", "1", "--delta-K-th", "1e308"], ["--delta-K-th"]),
    (["life", "--sigma-max", "100", "--a0", "1", "--R", "nan"], ["--R", "finite"]),
    (["life", "--sigma-max", "100", "--a0", "1", "--sigma-min", "-inf"], ["--sigma-min"]),
    (["grow", "cage", "--front-size", "0.1"], ["--front-size", "cannot grow", "0.067"]),
    (["grow", "cage", "--min-ligament", "5"], ["--min-ligament", "cannot grow"]),
]


@pytest.mark.parametrize(
    "argv, words", CLI_REFUSALS, ids=[" ".join(a[:4]) for a, _ in CLI_REFUSALS]
)
def test_cli_flag_refused_in_one_line(argv, words, capsys):
    refused(capsys, argv, *words)


def test_negative_scientific_value_is_a_value(capsys):
    rc = cli(["life", "--sigma-max", "100", "--a0", "1", "--sigma-min", "-1e1", "--json"])
    out = capsys.readouterr()
    assert rc == 0, out.err
    import json

    d = json.loads(out.out)
    assert d["sigma_min_mpa"] == -10.0 and d["R"] == pytest.approx(-0.1)


@pytest.fixture()
def y_tables(tmp_path):
    tables = {
        "decreasing": "a_mm,Y\n0.5,1.1\n0.4,1.2\n",
        "negative": "a_mm,Y\n0.5,1.1\n0.6,-1.2\n",
        "inf": "a_mm,Y\n0.5,1.1\n0.6,inf\n",
        "text": "a_mm,Y\n0.5,1.1\n0.6,abc\n",
        "columns": "depth,Y\n0.5,1.1\n",
        "K_negative_sigma": "a_mm,K_mpa_sqrt_m,sigma_mpa\n0.5,1.0,-3\n",
    }
    out = {}
    for name, text in tables.items():
        p = tmp_path / f"{name}.csv"
        p.write_text(text)
        out[name] = str(p)
    return out


@pytest.mark.parametrize(
    "name, words",
    [
        ("decreasing", ["row 3", "a_mm", "increase"]),
        ("negative", ["row 3", "column Y", "-1.2", "positive"]),
        ("inf", ["row 3", "column Y", "inf", "finite"]),
        ("text", ["row 3", "column Y", "'abc'", "number"]),
        ("columns", ["a_mm,Y", "depth"]),
        ("K_negative_sigma", ["row 2", "sigma_mpa", "positive"]),
    ],
)
def test_y_table_faults_are_reported_as_what_they_are(name, words, y_tables, capsys):
    refused(
        capsys, ["life", "--sigma-max", "100", "--a0", "0.5", "--y-table", y_tables[name]], *words
    )


def test_calibrate_refuses_life_only_flags(tmp_path, capsys):
    refused(
        capsys, ["life", "calibrate", str(tmp_path / "x.csv"), "--a0", "1"], "--a0", "does nothing"
    )
    refused(
        capsys,
        ["life", "calibrate", str(tmp_path / "x.csv"), "--geometry", "edge_strip_tension"],
        "--geometry",
        "constant",
    )


# ------------------------------------------------------------------ 6. output paths before the work
@pytest.mark.parametrize(
    "output, words",
    [
        ("/proc/nope/convergence.json", ["--output", "/proc/nope", "ENOENT"]),
        ("{tmp}", ["--output", "folder"]),
        ("{tmp}/c.txt", ["--output", "extension"]),
        ("{tmp}/file.json/c.json", ["--output", "file"]),
    ],
)
def test_converge_output_checked_before_simulating(output, words, tmp_path, capsys, monkeypatch):
    (tmp_path / "file.json").write_text("{}")
    import workbench.reduction.cache as red_cache

    def no_work(*a, **k):  # the refusal must come before the model is built
        raise AssertionError("the reduction ran before the output was checked")

    monkeypatch.setattr(red_cache, "reduced_cage_for_config", no_work)
    refused(capsys, ["converge", "--size", "3", "--output", output.format(tmp=tmp_path)], *words)


def test_probe_catches_what_os_access_lets_through(tmp_path):
    from workbench.storage import check_output_dir, check_output_file

    with pytest.raises(ConfigError, match="ENOENT"):
        check_output_file("/proc/nope/x.json", "--output")
    made = tmp_path / "a" / "b"
    check_output_dir(made, "--results")
    assert not (tmp_path / "a").exists()  # the probe removes the folders it made


def test_file_where_a_case_folder_goes_is_refused_before_any_case(tmp_path, capsys):
    study = tmp_path / "s.toml"
    study.write_text(STUDY_HEAD + 'parameter = "cracks[0].depth_mm"\nvalues = [1.0]\n')
    cases = tmp_path / "res" / "s" / "cases"
    cases.mkdir(parents=True)
    (cases / "00_depth_mm_1").write_text("in the way")
    refused(capsys, ["study", study, "--results", tmp_path / "res"], "00_depth_mm_1", "is a file")


@pytest.mark.parametrize("content", ["[]", "{}", "null", "3", '"x"', '{"case_id": 1}'])
def test_resume_recomputes_a_case_whose_result_is_not_a_result(content, tmp_path, monkeypatch):
    from workbench.study import pipeline
    from workbench.study.study import study_from_dict

    study = study_from_dict(
        {"study": {"name": "r", "parameter": "cracks[0].depth_mm", "values": [1.0]}}
    )
    case_dir = tmp_path / "case"
    case_dir.mkdir()
    (case_dir / "result.json").write_text(content)
    ran = []

    def fake_compute(result, ctx, folder):
        ran.append(folder)
        return result

    monkeypatch.setattr(pipeline, "_compute", fake_compute)
    out = pipeline.run_case(study.cases[0], study.settings, case_dir)
    assert ran and out.status == "ok"


# ------------------------------------------------------------------ 7. messages
@pytest.mark.parametrize(
    "value, shown",
    [
        (1e308, "1e+308"),
        (int(1e308), "1e+308"),
        (10**400, "an integer of 401 digits"),
        (-1e-300, "-1e-300"),
        ("x" * 500, "..."),
    ],
)
def test_refusals_print_values_compactly(value, shown):
    msg = str(ConfigError("f", value, "rule"))
    assert shown in msg and len(msg) < (320 if isinstance(value, str) else 120)


# ------------------------------------------------------------------ 8. fracture inputs
def test_sent_height_outside_tada_refused_before_meshing():
    from workbench.fracture.specimen_solutions import solve_sent

    for hw in (1.0, 1.5, 25.0, math.nan):
        with pytest.raises(ConfigError, match="height_over_width"):
            solve_sent(0.6, height_over_width=hw)


def test_front_discretisation_warnings():
    from workbench.fracture.limits import front_discretisation_warnings as w

    assert w("extrapolation", 1 / 40) == []  # the window ends at a/2
    assert "past a/2" in w("extrapolation", 0.05)[0]
    # the case: a/W 0.6 of a 20 mm SENT, tip 0.05 a, 1 mm slab: ~2.7 stations
    assert "stations" in w("interaction", 0.05, a_mm=12.0, slab_mm=1.0)[0]
    assert w("interaction", 1 / 80, a_mm=12.0, slab_mm=1.0) == []


def test_specimen_command_warns_on_a_coarse_front(capsys, monkeypatch):
    from workbench.fracture import specimen_solutions as specimens

    def stop(*a, **k):
        raise ConfigError("test", "stop", "no solve in the fault suite")

    monkeypatch.setattr(specimens, "solve_sent", stop)
    cli(
        ["specimen", "sent", "--a-over-w", "0.6", "--tip-over-a", "0.05", "--method", "interaction"]
    )
    err = capsys.readouterr().err
    assert "warning:" in err and "stations" in err


class _FakeFront:
    def __init__(self, n=5):
        import numpy as np

        self.points = np.c_[np.linspace(0, 1e-3, n), np.zeros(n), np.zeros(n)]
        self.e1 = np.tile([1.0, 0, 0], (n, 1))
        self.e2 = np.tile([0, 1.0, 0], (n, 1))


def _problem(K_of_step):
    """A growth problem whose K at every station is ``K_of_step(step)`` (Pa sqrt m): no mesh."""
    from workbench.fracture.growth import GrowthProblem

    class FakeMesh:
        n_nodes = 1

        def __init__(self, front):
            self.crack_fronts = [_FakeFront()]
            self.crack_fronts[0].points = front  # the planned front, as a mesher realises it

    return GrowthProblem(
        initial_front=_FakeFront().points,
        mesher=lambda fronts: FakeMesh(fronts[-1]),
        solver=lambda mesh: [None],
        crack_size=lambda f: float(f[0, 0] + 1e-3),
        ligament=lambda f: 1.0,
        E=1e11,
        nu=0.3,
    )


def _fake_sif(monkeypatch, K):
    import numpy as np

    import workbench.fracture.interaction as inter

    class S:
        K_I = np.full(5, K[0])
        K_II = np.full(5, K[1])
        K_III = np.full(5, K[2])

    monkeypatch.setattr(inter, "interaction_integral", lambda *a, **k: S())


def test_growth_equivalent_range_takes_K_III_as_tanaka(monkeypatch):
    from workbench.fracture.growth import GrowthOptions, grow

    K = (2e6, 0.5e6, 1e6)
    _fake_sif(monkeypatch, K)
    opts = dict(da_max=1e-5, C=1e-11, m=3.0, steps=0, smooth=0)
    tanaka = grow(_problem(None), GrowthOptions(**opts, equivalent="tanaka"))
    mts = grow(_problem(None), GrowthOptions(**opts))
    exact = (K[0] ** 4 + 8 * K[1] ** 4 + 8 * K[2] ** 4 / (1 - 0.3)) ** 0.25  # Tanaka 1974
    assert tanaka.steps[0].dK_eq == pytest.approx(exact, rel=1e-12)
    assert mts.steps[0].dK_eq[0] < exact  # MTS leaves K_III out


def test_growth_below_threshold_does_not_grow(monkeypatch):
    from workbench.fracture.growth import GrowthOptions, grow

    _fake_sif(monkeypatch, (1e6, 0.0, 0.0))
    res = grow(_problem(None), GrowthOptions(1e-5, 1e-11, 3.0, steps=3, smooth=0, delta_K_th=2e6))
    assert res.stop_reason == "threshold" and res.cycles == [0.0] and len(res.steps) == 1
    res = grow(_problem(None), GrowthOptions(1e-5, 1e-11, 3.0, steps=3, smooth=0, delta_K_th=5e5))
    assert res.stop_reason != "threshold" and res.cycles[-1] > 0


@pytest.mark.parametrize(
    "field, value", [("equivalent", "vm"), ("delta_K_th", -1.0), ("delta_K_th", math.nan)]
)
def test_growth_options_refused(field, value):
    from workbench.fracture.growth import GrowthOptions

    with pytest.raises(ConfigError, match=field):
        GrowthOptions(1e-5, 1e-11, 3.0, **{field: value}).validate()


# ------------------------------------------------------------------ 9. property: the whole schema
def _numeric_fields():
    """(table, field, type) of every int / float field of the config's tables."""
    out = []
    cfg = n1013()
    for f in dataclasses.fields(cfg):
        sec = getattr(cfg, f.name)
        if not dataclasses.is_dataclass(sec):
            continue
        hints = typing.get_type_hints(type(sec))
        for g in dataclasses.fields(sec):
            tp = hints[g.name]
            base = tp
            if typing.get_origin(tp) in (typing.Union, types.UnionType):  # X | None
                args = [a for a in typing.get_args(tp) if a is not type(None)]
                base = args[0] if len(args) == 1 else tp
            if base in (int, float):
                out.append((f.name, g.name, base))
    return out


NUMERIC_FIELDS = _numeric_fields()


def test_the_property_covers_the_schema():
    assert len(NUMERIC_FIELDS) > 80


try:
    from hypothesis import HealthCheck, given, settings
    from hypothesis import strategies as st
except ImportError:  # pragma: no cover - hypothesis is in the test extra
    given = None

if given is not None:
    ANY_NUMBER = st.one_of(
        st.floats(allow_nan=True, allow_infinity=True),
        st.integers(min_value=-(10**400), max_value=10**400),
        st.sampled_from([0.0, -0.0, 1e308, -1e308, 1e-300, 5e-324, 2.0**53 + 1]),
    )

    @settings(
        max_examples=400, deadline=None, database=None, suppress_health_check=[HealthCheck.too_slow]
    )
    @given(field=st.sampled_from(NUMERIC_FIELDS), value=ANY_NUMBER)
    def test_any_number_in_any_field_is_refused_by_name_or_accepted(field, value):
        from workbench.dynamics.limits import check_simulation_size
        from workbench.mesh.limits import check_mesh_size

        table, name, _ = field
        data = asdict_clean(n1013())
        data[table][name] = value
        try:
            cfg = from_dict(WorkbenchConfig, data).validate()
            check_mesh_size(cfg)
            check_simulation_size(cfg, rigid_cage=False)
        except ConfigError as err:
            msg = str(err)
            assert len(msg) < 600 and "\n" not in msg
            # the refusal names the field (or the guard's fields / a cross-field rule's)
            assert name in msg or "." in err.field, msg
            return
        got = getattr(getattr(cfg, table), name)
        assert isinstance(got, (int, float)) and math.isfinite(got)

    @settings(max_examples=150, deadline=None, database=None)
    @given(
        parameter=st.sampled_from([f"{t}.{n}" for t, n, _ in NUMERIC_FIELDS]),
        value=st.one_of(ANY_NUMBER, st.text(max_size=5), st.booleans(), st.lists(st.integers())),
    )
    def test_any_study_parameter_value_is_refused_or_taken_typed(parameter, value):
        from workbench.study.study import study_from_dict

        data = {"study": {"name": "p", "parameter": parameter, "values": [value]}}
        try:
            study = study_from_dict(data)
        except ConfigError as err:
            assert parameter.split(".")[-1] in str(err) or "study." in err.field
            return
        case = study.cases[0]
        if not case.config_error:
            table, name = parameter.split(".")
            got = getattr(getattr(case.config, table), name)
            assert isinstance(got, (int, float)) and not isinstance(got, bool)
