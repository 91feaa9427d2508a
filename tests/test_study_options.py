"""Every option that enters a cache key reaches the result (issue 10).

For each fracture option (``FractureOptions``) and each study setting of ``CASE_SETTINGS``
(and so of ``stage_keys``), one case of the quick crack-depth study at 1.88 mm is run with
the option at a base value and at a changed one, and the result must move: the life, the
cycles, the stress, K or the files. The static chain on the quick mesh (the coarsest the
study tests use) keeps this fast; the mesh is built once for the module. The options that
act only in the dynamic chain (``duration_s``, ``stress_cycle``) run one 1 ms dynamic case.

The demonstration the issue asks for: the geometry factor reaches the study's life
(``geometry_factor = "constant"`` and ``"edge_strip_tension"`` give lives that differ by
the ratio of their Paris integrals, computed here from the handbook formula).
"""

from __future__ import annotations

import dataclasses
import math
import os
from pathlib import Path

import numpy as np
import pytest
import tomllib
from scipy import integrate, optimize

from workbench.config.fracture import FractureOptions
from workbench.errors import ConfigError
from workbench.fracture.materials import get_material
from workbench.study.pipeline import CASE_SETTINGS, case_key, run_case, stage_keys
from workbench.study.study import StaticLoad, StudySettings, set_param, study_from_dict

REPO = Path(__file__).resolve().parents[1]
A0, W = 1.88e-3, 2.35e-3  # crack depth and its ligament (the beam thickness) (m)


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    """One cache (meshes, reduced models, stages) for every case of this module."""
    d = tmp_path_factory.mktemp("options_cache")
    old = os.environ.get("WORKBENCH_CACHE")
    os.environ["WORKBENCH_CACHE"] = str(d)
    yield d
    if old is None:
        os.environ.pop("WORKBENCH_CACHE", None)
    else:
        os.environ["WORKBENCH_CACHE"] = old


def one_case_study(chain: str = "static", **study):
    data = tomllib.loads((REPO / "studies" / "crack_depth.toml").read_text())
    # one short run or one static cycle: its maximum, not a statistic over cage revolutions
    data["study"]["statistic"] = "max"
    data["study"].update(chain=chain, values=[1.88], labels=["1.88 mm"], render=False, **study)
    # the study settings are this test's: not the quick statistic over cage revolutions
    data["quick"].get("study", {}).pop("statistic", None)
    if chain == "dynamic":
        # 1 ms from t = 0 (no warm-up): a check of the chain, not a statistic over revolutions
        data["quick"]["dynamics"].update(duration_s=0.001, warmup_s=0.0)
        data["quick"]["reduction"]["n_modes"] = 8
    return study_from_dict(data, quick=True)


_RUNS = iter(range(10**6))


def run(
    tmp_path_factory,
    study,
    fracture: dict | None = None,
    static_force_n: float | None = None,
    **settings,
):
    """One case of ``study`` with fracture options and study settings changed."""
    case = study.cases[0]
    cfg = case.config
    for k, v in (fracture or {}).items():
        cfg = set_param(cfg, f"fracture.{k}", v)
    case = dataclasses.replace(case, config=cfg)
    s = dataclasses.replace(study.settings, **settings)
    if static_force_n is not None:
        s = dataclasses.replace(s, static=StaticLoad(static_force_n))
    out = tmp_path_factory.mktemp(f"case{next(_RUNS)}")
    res = run_case(case, s, out)
    assert res.status == "ok", res.reason
    return res


def paris(a0, a_c, d_sigma, C, m, Y):
    """Paris closed form at constant Y (Yang et al. 2025), m != 2."""
    return (a0 ** (1 - m / 2) - a_c ** (1 - m / 2)) / (
        C * (Y * d_sigma * math.sqrt(math.pi)) ** m * (m / 2 - 1)
    )


def tada_tension(alpha):
    """F(a/W), single-edge crack in a strip under tension (Tada, Paris & Irwin 2000, p. 2.10)."""
    b = math.pi * alpha / 2
    return (
        math.sqrt(2 / (math.pi * alpha) * math.tan(b))
        * (0.752 + 2.02 * alpha + 0.37 * (1 - math.sin(b)) ** 3)
        / math.cos(b)
    )


def test_geometry_factor_reaches_the_life_of_a_one_case_quick_static_study(cache, tmp_path_factory):
    study = one_case_study()
    off = {"apply_threshold": False}
    const = run(tmp_path_factory, study, {"geometry_factor": "constant", **off})
    tada = run(tmp_path_factory, study, {"geometry_factor": "edge_strip_tension", **off})
    sigma = const.sigma_max_mpa * 1e6
    assert tada.sigma_max_mpa == pytest.approx(const.sigma_max_mpa, rel=1e-9)  # same loading
    brass = get_material("brass")
    C, m, K_C = brass.paris.C_si, brass.paris.m, brass.K_C
    n_const = paris(A0, W, sigma, C, m, 1.1215)  # the ligament governs
    a_c = min(
        W,
        optimize.brentq(
            lambda a: tada_tension(a / W) * sigma * math.sqrt(math.pi * a) - K_C,
            A0,
            W * (1 - 1e-12),
        ),
    )
    n_tada = integrate.quad(
        lambda a: 1 / (C * (tada_tension(a / W) * sigma * math.sqrt(math.pi * a)) ** m),
        A0,
        a_c,
        epsrel=1e-12,
        limit=200,
    )[0]
    assert const.cycles == pytest.approx(n_const, rel=1e-9)
    assert tada.cycles == pytest.approx(n_tada, rel=1e-6)
    assert abs(tada.cycles / const.cycles - 1) > 0.10  # the demonstration
    print(
        f"sigma {sigma / 1e6:.3f} MPa: constant {const.cycles:.4g}, Tada {tada.cycles:.4g} cycles"
    )
    # with the threshold (the default): the constant f leaves dK(a0) below dK_th, Tada's does not
    const_th = run(tmp_path_factory, study, {"geometry_factor": "constant"})
    tada_th = run(tmp_path_factory, study, {"geometry_factor": "edge_strip_tension"})
    assert (1.1215 * sigma * math.sqrt(math.pi * A0) < brass.delta_K_th) == (
        not const_th.propagates
    )
    assert tada_th.propagates and tada_th.cycles == pytest.approx(n_tada, rel=1e-6)


def _signature(r):
    life, paper = r.life, r.paper_form
    return {
        "sigma_max_mpa": r.sigma_max_mpa,
        "K_I": r.K_I,
        "cycles": life.cycles,
        "cycles_paris": life.cycles_paris,
        "a_critical": life.a_critical,
        "delta_sigma": life.delta_sigma,
        "paper_form": paper.cycles if paper else None,
        "files": tuple(sorted(r.files)),
        "simulated_s": r.dynamics.get("simulated_s"),
    }


def _moved(a, b) -> list[str]:
    out = []
    for k in a:
        x, y = a[k], b[k]
        if isinstance(x, float) and isinstance(y, float) and math.isfinite(x) and math.isfinite(y):
            if not math.isclose(x, y, rel_tol=1e-6):
                out.append(k)
        elif x != y:
            out.append(k)
    return out


TABLE = {"geometry_factor_table_depths_mm": [1.0, 2.35], "geometry_factor_table_Y": [1.0, 3.0]}
# (option, base fracture options, changed value, a base pocket force): the base is where the
# option acts (e.g. include_compression needs R < 0, apply_threshold a crack below dK_th)
FRACTURE_CASES = [
    ("material", {}, "steel_ferrite_pearlite_barsom", 100.0),
    ("load_ratio", {}, 0.5, 100.0),
    ("geometry_factor", {}, "edge_strip_tension", 100.0),
    ("geometry_factor", {}, "edge_strip_bending", 100.0),
    ("geometry_factor_value", {}, 2.0, 100.0),
    ("geometry_factor", TABLE, "tabulated", 100.0),
    ("geometry_factor_table_Y", {**TABLE, "geometry_factor": "tabulated"}, [1.5, 3.0], 100.0),
    (
        "geometry_factor_table_depths_mm",
        {**TABLE, "geometry_factor": "tabulated"},
        [1.5, 2.35],
        100.0,
    ),
    ("check_ligament", {}, False, 100.0),
    ("check_net_section", {"yield_strength_mpa": 500.0}, True, 100.0),
    ("yield_strength_mpa", {"check_net_section": True, "yield_strength_mpa": 500.0}, 700.0, 100.0),
    ("include_compression", {"load_ratio": -0.5}, True, 100.0),
    ("apply_threshold", {}, False, 50.0),
]


def test_every_fracture_option_is_in_the_parametrised_test():
    tested = {c[0] for c in FRACTURE_CASES}
    assert tested == {f.name for f in dataclasses.fields(FractureOptions)}


@pytest.mark.parametrize(
    "option, base, value, force", FRACTURE_CASES, ids=[f"{c[0]}={c[2]}" for c in FRACTURE_CASES]
)
def test_a_fracture_option_moves_the_result(cache, tmp_path_factory, option, base, value, force):
    study = one_case_study()
    a = run(tmp_path_factory, study, base, static_force_n=force)
    b = run(tmp_path_factory, study, {**base, option: value}, static_force_n=force)
    moved = _moved(_signature(a), _signature(b))
    assert moved, (option, _signature(a))
    assert stage_keys(a_cfg(study, base), study.settings) != stage_keys(
        a_cfg(study, {**base, option: value}), study.settings
    )


def a_cfg(study, fracture):
    cfg = study.cases[0].config
    for k, v in fracture.items():
        cfg = set_param(cfg, f"fracture.{k}", v)
    return cfg


STATIC_STUDY_CASES = [
    ("sigma_measure", "max_principal", {"sigma_max_mpa"}),
    ("sigma_measure", "opening", {"sigma_max_mpa"}),
    ("static", StaticLoad(80.0), {"sigma_max_mpa", "K_I"}),
    ("render", True, {"files"}),
    ("chain", "dynamic", {"sigma_max_mpa", "K_I", "files"}),
]
DYNAMIC_STUDY_CASES = [
    # the peak falls in the start transient (docs/studies.md): the simulated time moves, not σmax
    ("duration_s", 0.0005, {"simulated_s"}),
    ("stress_cycle", "rainflow", {"cycles_paris"}),
]


def test_a_case_key_holds_only_what_acts_on_its_chain():
    static, dynamic = one_case_study(), one_case_study("dynamic")
    for study in (static, dynamic):
        case, s = study.cases[0], study.settings
        key = case_key(case, s)
        assert case_key(case, dataclasses.replace(s, render=not s.render)) != key
        assert case_key(case, dataclasses.replace(s, sigma_measure="opening")) != key
        # the study's name, title and the mesh-independence switch do not act on a case
        same = dataclasses.replace(s, name="other", title="t", richardson=not s.richardson)
        assert case_key(case, same) == key
    case, s = static.cases[0], static.settings
    assert case_key(case, dataclasses.replace(s, duration_s=0.5)) == case_key(case, s)
    dyn_cfg = set_param(case.config, "dynamics.duration_s", 0.5)
    assert case_key(dataclasses.replace(case, config=dyn_cfg), s) == case_key(case, s)
    case, s = dynamic.cases[0], dynamic.settings
    assert case_key(case, dataclasses.replace(s, duration_s=0.5)) != case_key(case, s)
    assert case_key(case, dataclasses.replace(s, static=StaticLoad(80.0))) == case_key(case, s)


def test_every_case_setting_is_in_the_parametrised_test():
    # study.statistic needs complete cage revolutions (22 ms each): it is shown to move sigma_ref
    # and the life on a synthetic five-revolution record in tests/test_study_loading.py
    tested = {c[0] for c in STATIC_STUDY_CASES + DYNAMIC_STUDY_CASES} | {"statistic"}
    assert tested == set(CASE_SETTINGS)
    study = one_case_study("dynamic")
    other = dataclasses.replace(study.settings, statistic="median_per_revolution_max")
    cfg = study.cases[0].config
    assert stage_keys(cfg, other)["post"] != stage_keys(cfg, study.settings)["post"]
    assert set(CASE_SETTINGS) <= {f.name for f in dataclasses.fields(StudySettings)}


@pytest.mark.parametrize(
    "option, value, fields",
    STATIC_STUDY_CASES,
    ids=[f"{c[0]}={c[1]}" for c in STATIC_STUDY_CASES],
)
def test_a_study_setting_moves_the_static_result(cache, tmp_path_factory, option, value, fields):
    study = one_case_study()
    a = run(tmp_path_factory, study)
    changed = {option: value}
    if option == "chain":  # the dynamic chain's own quick settings (1 ms, 8 modes)
        study_b = one_case_study("dynamic")
        b = run(tmp_path_factory, study_b)
        settings_b = study_b.settings
    else:
        b = run(tmp_path_factory, study, **changed)
        settings_b = dataclasses.replace(study.settings, **changed)
    moved = set(_moved(_signature(a), _signature(b)))
    assert fields <= moved, (option, moved)
    assert case_key(study.cases[0], study.settings) != case_key(study.cases[0], settings_b)


@pytest.mark.parametrize(
    "option, value, fields",
    DYNAMIC_STUDY_CASES,
    ids=[f"{c[0]}={c[1]}" for c in DYNAMIC_STUDY_CASES],
)
def test_a_study_setting_moves_the_dynamic_result(cache, tmp_path_factory, option, value, fields):
    study = one_case_study("dynamic")
    a = run(tmp_path_factory, study, {"apply_threshold": False})
    b = run(tmp_path_factory, study, {"apply_threshold": False}, **{option: value})
    moved = set(_moved(_signature(a), _signature(b)))
    assert fields <= moved, (option, moved, _signature(a))
    settings_b = dataclasses.replace(study.settings, **{option: value})
    assert stage_keys(study.cases[0].config, study.settings) != stage_keys(
        study.cases[0].config, settings_b
    )


@pytest.mark.parametrize(
    "name, value",
    [
        ("material", "cheese"),
        ("material", "brass"),
        ("ligament_check", False),
        ("rigid_cage", True),
    ],
)
def test_removed_study_settings_are_refused_with_where_they_went(name, value):
    data = tomllib.loads((REPO / "studies" / "crack_depth.toml").read_text())
    data["study"][name] = value
    with pytest.raises(ConfigError, match=rf"study\.{name}.*no longer a study setting") as err:
        study_from_dict(data)
    if name == "material":
        assert "[fracture]" in str(err.value) and "brass" in str(err.value)


def test_the_fracture_material_is_validated_by_name():
    data = tomllib.loads((REPO / "studies" / "crack_depth.toml").read_text())
    data["fracture"] = {"material": "cheese"}
    with pytest.raises(ConfigError, match="fracture.material.*cheese.*known"):
        study_from_dict(data)


def test_the_static_chain_refuses_a_stress_cycle_or_statistic_it_cannot_have():
    with pytest.raises(ConfigError, match="study.stress_cycle"):
        one_case_study(stress_cycle="rainflow")
    with pytest.raises(ConfigError, match="study.statistic"):
        one_case_study(statistic="p99.9")
    with pytest.raises(ConfigError, match="study.statistic.*pXX.X"):
        one_case_study("dynamic", statistic="mean")
    assert one_case_study("dynamic", statistic="p99.5").settings.statistic == "p99.5"


def test_the_root_stress_history_of_the_dynamic_case_is_the_measure_of_its_dataset(
    cache, tmp_path_factory
):
    """σ(t) of the loading against the dataset's root tensors, with the measures written here."""
    from workbench.dynamics.results import SimulationResult

    study = one_case_study("dynamic")
    res = run(tmp_path_factory, study, {"apply_threshold": False}, render=False)
    ds = SimulationResult.load(res.dataset_cache).dataset
    # stored in float32 (dynamics.results.STORAGE_DTYPES): equal up to that rounding
    stored = ds["root_stress"].dtype
    s = np.asarray(ds["root_stress"].values, dtype=float)  # (nt, k, 6)
    xx, yy, zz, yz, xz, xy = (s[..., i] for i in range(6))
    vm = np.sqrt(
        0.5 * ((xx - yy) ** 2 + (yy - zz) ** 2 + (zz - xx) ** 2) + 3 * (yz**2 + xz**2 + xy**2)
    )
    tol = 1e-12 if stored == np.float64 else float(np.finfo(stored).eps)
    assert res.sigma_max_mpa == pytest.approx(vm.max(axis=1).max() / 1e6, rel=tol)
    i = int(vm.max(axis=1).argmax())
    assert res.t_max_s == pytest.approx(float(ds["time"].values[i]))


def test_the_stage_keys_carry_the_fingerprint_of_the_code(tmp_path, monkeypatch):
    from workbench.storage import source_digest
    from workbench.study import pipeline

    pkg = tmp_path / "dynamics"
    pkg.mkdir()
    (pkg / "law.py").write_text("K = 1.0\n")
    before = source_digest(tmp_path, ("dynamics",))
    assert source_digest(tmp_path, ("dynamics",)) == before
    (pkg / "law.py").write_text("K = 2.0\n")  # an edited force law
    assert source_digest(tmp_path, ("dynamics",)) != before
    study = one_case_study("dynamic")
    cfg, s = study.cases[0].config, study.settings
    keys = stage_keys(cfg, s)
    monkeypatch.setattr(pipeline, "code_fingerprint", lambda *names: "edited:" + ",".join(names))
    edited = stage_keys(cfg, s)
    assert edited["dynamics"] != keys["dynamics"] and edited["post"] != keys["post"]
    assert edited["mesh"] == keys["mesh"]  # the mesh has its own mesher key
    # the post stage is composed in the study package (pipeline.post_stage): an edit there
    # must not serve an older post result
    only_study = lambda *names: "edited" if "study" in names else "same"  # noqa: E731
    monkeypatch.setattr(pipeline, "code_fingerprint", only_study)
    a = stage_keys(cfg, s)
    monkeypatch.setattr(pipeline, "code_fingerprint", lambda *names: "same")
    b = stage_keys(cfg, s)
    assert a["post"] != b["post"] and a["dynamics"] == b["dynamics"]


def test_the_nephogram_root_carries_the_loadings_root_stress(cache, tmp_path_factory):
    # the crack-root elements of the field (nephograms, element max, nodal average) are the
    # loading's statically corrected tensors, so their largest von Mises value is sigma_ref
    # (statistic "max" of the von Mises measure); S Phi q alone misses the residual part
    r = run(tmp_path_factory, one_case_study("dynamic"))
    assert r.root_element_max_mpa == pytest.approx(r.sigma_max_mpa, rel=1e-9)
