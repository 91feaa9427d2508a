"""Study files: a WorkbenchConfig TOML plus a ``[study]`` table that sweeps parameters.

A study TOML is the same format as a case TOML (``workbench.config``), every
table optional (missing fields take the ``n1013()`` defaults), plus::

    [study]
    name = "crack_depth"                  # results go to results/<name>[_quick]/
    title = "Crack depth"                 # for the report
    parameter = "cracks[0].depth_mm"      # dotted path into WorkbenchConfig
    values = [0.47, 0.94, 1.41, 1.88]
    labels = ["0.47 mm", ...]             # optional, one per value
    paper = "crack_depth"                 # key of studies/data/paper_results.json (optional)
    chain = "dynamic"                     # "dynamic" (full chain) or "static" (see pipeline)
    duration_s = 0.02                     # simulated time (default: the config's dynamics.duration_s)
    sigma_measure = "von_mises"           # von_mises | max_principal | opening (the root-stress measure)
    stress_cycle = "zero_to_max"          # zero_to_max | rainflow (workbench.post.loading)
    statistic = "max"                     # max | median_per_revolution_max | p99.9 | ... (the root stress)
    richardson = false                    # mesh-independence analysis (needs 3 mesh sizes)

    # instead of parameter/values, explicit cases that set several fields:
    [[study.cases]]
    label = "side beam"
    set = { "cracks[0].location" = "side_beam" }

    [quick]                               # deep-merged over the file for --quick
    mesh = { size_mm = 2.0, crack_front_size_mm = 0.15 }
    dynamics = { duration_s = 0.004 }

The quick table may override anything, including ``study.values``. The headline of every study
is the K-based crack loading (``crack_loading``, the same statistic under the same name in the
main job and the paper tables); ``statistic`` names the root-stress column beside it
(``workbench.study.report.root_stress_name``). The fracture material,
the geometry factor and the checks of the life are the config's ``[fracture]`` table
(``FractureOptions``), not study settings.
"""

from __future__ import annotations

import copy
import dataclasses
import re
import typing
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

from workbench.config import WorkbenchConfig, asdict_clean, from_dict, n1013
from workbench.config.fracture import FRACTURE_MATERIALS
from workbench.contracts import STRESS_MEASURES
from workbench.errors import ConfigError
from workbench.post.loading import STATISTICS, STRESS_CYCLES

CHAINS = ("dynamic", "static")
MAX_REALISATIONS = 50
# the perturbation of a realisation when the config sets none: 1 urad on each roller's initial
# orbit angle (issue 12's protocol; a small perturbation of a chaotic whirl, far below any
# physical tolerance of a roller set)
REALISATION_PERTURBATION_URAD = 1.0
REALISATION_AMPLITUDE_PATH = "dynamics.initial_orbit_perturbation_urad"
REALISATION_SEED_PATH = "dynamics.realisation_seed"
SIGMA_MEASURES = STRESS_MEASURES
# study settings that were removed, and where their meaning lives now
REMOVED_SETTINGS = {
    "material": "set the fracture material in the [fracture] table: material = one of "
    f"{list(FRACTURE_MATERIALS)}",
    "ligament_check": "set [fracture] check_ligament = true/false",
    "rigid_cage": "a rigid cage has no crack-root stress: a study needs the flexible cage",
}


@dataclass
class StaticLoad:
    """Quasi-static roller-pocket load of the ``static`` chain (see pipeline docs).

    ``pocket_force_n``: force of the roller on the cracked pocket's contact wall.
    ASSUMED default 50 N: the order of the peak roller-pocket forces of a
    cylindrical roller bearing at a few thousand r/min (Ghaisas et al., J. Tribol.
    126, 2004; Sakaguchi & Harada, J. Tribol. 128, 2006 report tens of N).
    """

    pocket_force_n: float = 50.0


@dataclass
class StudySettings:
    name: str
    title: str = ""
    parameter: str = ""
    values: list[Any] = field(default_factory=list)
    labels: list[str] = field(default_factory=list)
    cases: list[dict] = field(default_factory=list)
    paper: str = ""
    chain: Literal["dynamic", "static"] = "dynamic"
    duration_s: float | None = None  # None: the config's dynamics.duration_s
    sigma_measure: Literal["von_mises", "max_principal", "opening"] = "von_mises"
    richardson: bool = False
    render: bool = True
    # the cycles of the dynamic chain's root-stress history (workbench.post.loading): none
    # (zero_to_max: one cycle 0 -> sigma_ref, R = fracture.load_ratio, the paper's form) or
    # the history as a rainflow-counted repeated block (rainflow). The static chain is one
    # cycle 0 -> F: it accepts only zero_to_max.
    stress_cycle: Literal["zero_to_max", "rainflow"] = "zero_to_max"
    # what sigma_ref (the root stress of the tables, JSON ``root_stress_mpa`` with its alias
    # ``sigma_max_mpa``, and the stress of the paper-form life) is in the dynamic chain
    # (workbench.post.loading): "max" over the output samples (by default) or a statistic of
    # the per-step root stress with its bootstrap CI
    # (workbench.post.statistics: median_per_revolution_max, p99.9 or any pXX.X,
    # gumbel_return_level; they need complete cage revolutions). The static chain: "max" only.
    statistic: str = "max"
    # runs per case from perturbed starts (issue 21: a chaotic quantity's spread over
    # realisations beside its CI over revolutions). 1 (default): the case alone, and the tables
    # say the spread was not measured. N > 1: the case (realisation 0, its own start) and N - 1
    # runs whose initial roller orbit angles are perturbed by
    # dynamics.initial_orbit_perturbation_urad (REALISATION_PERTURBATION_URAD when unset, the
    # protocol of issue 12) with dynamics.realisation_seed = 1 .. N - 1; the table shows the
    # range of K_I,max and of the root stress over the N runs. Cost: N times the dynamics.
    realisations: int = 1
    static: StaticLoad = field(default_factory=StaticLoad)

    def validate(self) -> None:
        from workbench.storage import require_plain_name

        require_plain_name("study.name", self.name)  # it names the results folder
        if self.chain not in CHAINS:
            raise ConfigError("study.chain", self.chain, f"must be one of {list(CHAINS)}")
        if self.sigma_measure not in SIGMA_MEASURES:
            raise ConfigError(
                "study.sigma_measure", self.sigma_measure, f"must be one of {list(SIGMA_MEASURES)}"
            )
        if self.duration_s is not None:
            from workbench.config.core import require_range
            from workbench.config.dynamics import MAX_SIMULATED_S

            require_range("study.duration_s", self.duration_s, 0.0, MAX_SIMULATED_S, "s", True)
        if self.cases and self.values:
            raise ConfigError(
                "study.cases", "...", "give either parameter/values or cases, not both"
            )
        if not self.cases and not self.values:
            raise ConfigError(
                "study.values", self.values, "a study needs at least one value (or [[study.cases]])"
            )
        if self.values and not self.parameter:
            raise ConfigError("study.parameter", self.parameter, "required with study.values")
        if self.labels and len(self.labels) != len(self.values):
            raise ConfigError(
                "study.labels", self.labels, f"need one label per value ({len(self.values)})"
            )
        if self.stress_cycle not in STRESS_CYCLES:
            raise ConfigError(
                "study.stress_cycle", self.stress_cycle, f"must be one of {list(STRESS_CYCLES)}"
            )
        if not (self.statistic in STATISTICS or re.fullmatch(r"p\d+(\.\d+)?", self.statistic)):
            raise ConfigError(
                "study.statistic", self.statistic, f"one of {list(STATISTICS)} or pXX.X"
            )
        if self.chain == "static" and self.statistic != "max":
            raise ConfigError(
                "study.statistic",
                self.statistic,
                "the static chain has one load cycle: only 'max'",
            )
        if self.chain == "static" and self.stress_cycle != "zero_to_max":
            raise ConfigError(
                "study.stress_cycle",
                self.stress_cycle,
                "the static chain is one load cycle 0 -> F: only 'zero_to_max' (set "
                "[fracture] load_ratio for another R)",
            )
        if (
            isinstance(self.realisations, bool)
            or not isinstance(self.realisations, int)
            or not 1 <= self.realisations <= MAX_REALISATIONS
        ):
            raise ConfigError(
                "study.realisations",
                self.realisations,
                f"must be a whole number of runs per case in [1, {MAX_REALISATIONS}]",
            )
        if self.chain == "static" and self.realisations != 1:
            raise ConfigError(
                "study.realisations",
                self.realisations,
                "the static chain has no chaotic dynamics to realise: only 1",
            )
        if not (self.static.pocket_force_n > 0):
            raise ConfigError(
                "study.static.pocket_force_n", self.static.pocket_force_n, "must be > 0 N"
            )


@dataclass
class CaseSpec:
    """One case of a study: its label, the parameters it sets and its full config."""

    index: int
    label: str
    params: dict[str, Any]
    config: WorkbenchConfig
    config_error: str = ""  # the validation message of an invalid config (the case then fails)
    realisation_of: int | None = (
        None  # the index of the case this run realises again (None: a case)
    )

    @property
    def case_id(self) -> str:
        slug = re.sub(r"[^A-Za-z0-9]+", "_", self.label).strip("_").lower() or "case"
        return f"{self.index:02d}_{slug}"


@dataclass
class Study:
    settings: StudySettings
    base: WorkbenchConfig
    cases: list[CaseSpec]
    quick: bool
    source: str = ""

    @property
    def results_name(self) -> str:
        return self.settings.name + ("_quick" if self.quick else "")


# ------------------------------------------------------------------ dotted paths
_TOKEN = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)(?:\[(\d+)\])?")


def _split_path(path: str) -> list[tuple[str, int | None]]:
    parts = []
    for piece in path.split("."):
        m = _TOKEN.fullmatch(piece)
        if not m:
            raise ConfigError(
                "study.parameter", path, "must be a dotted path like 'cracks[0].depth_mm'"
            )
        parts.append((m.group(1), int(m.group(2)) if m.group(2) is not None else None))
    return parts


def get_param(cfg: Any, path: str) -> Any:
    obj = cfg
    for name, idx in _split_path(path):
        if not hasattr(obj, name):
            raise ConfigError(
                "study.parameter", path, f"{type(obj).__name__} has no field {name!r}"
            )
        obj = getattr(obj, name)
        if idx is not None:
            obj = obj[idx]
    return obj


def set_param(cfg: Any, path: str, value: Any) -> Any:
    """Copy of ``cfg`` with the field at ``path`` (e.g. ``cracks[0].depth_mm``) set to ``value``.

    The value is converted to the field's declared type (so 1 becomes 1.0 for a float).
    """
    parts = _split_path(path)
    return _set(cfg, parts, value, path)


def _set(obj: Any, parts: list, value: Any, path: str) -> Any:
    name, idx = parts[0]
    if not dataclasses.is_dataclass(obj) or name not in {f.name for f in dataclasses.fields(obj)}:
        raise ConfigError("study.parameter", path, f"{type(obj).__name__} has no field {name!r}")
    current = getattr(obj, name)
    hint = typing.get_type_hints(type(obj))[name]
    if idx is not None:
        if not isinstance(current, (list, tuple)) or not 0 <= idx < len(current):
            raise ConfigError("study.parameter", path, f"{name} has no item [{idx}]")
        seq = list(current)
        if len(parts) > 1:
            seq[idx] = _set(seq[idx], parts[1:], value, path)
        else:  # the item's declared type, as a TOML file's [[cracks]] item is read
            inner = (typing.get_args(hint) or (Any,))[0]
            seq[idx] = typed_value(inner, value, path)
        new = seq if isinstance(current, list) else tuple(seq)
    elif len(parts) > 1:
        new = _set(current, parts[1:], value, path)
    else:
        new = typed_value(hint, value, path)
    return dataclasses.replace(obj, **{name: new})


def typed_value(hint: Any, value: Any, path: str) -> Any:
    """``value`` converted to the declared type ``hint`` with the checks of a TOML file
    (``workbench.config.core.from_dict``: numbers, integers, allowed values, tables, lists):
    a study's parameter passes the same typed checks as the file it could be written in."""
    from workbench.config.core import _convert

    return _convert(hint, value, path)


# ------------------------------------------------------------------ loading
def deep_merge(base: dict, over: dict) -> dict:
    out = copy.deepcopy(base)
    for k, v in over.items():
        if isinstance(v, dict) and isinstance(out.get(k), dict):
            out[k] = deep_merge(out[k], v)
        else:
            out[k] = copy.deepcopy(v)
    return out


def _format_value(v: Any) -> str:
    if isinstance(v, float):
        return f"{v:g}"
    return str(v)


def study_from_dict(data: dict, quick: bool = False, source: str = "") -> Study:
    data = copy.deepcopy(data)
    quick_over = data.pop("quick", {})
    if not isinstance(quick_over, dict):
        raise ConfigError("quick", quick_over, "must be a table")
    if quick:
        data = deep_merge(data, quick_over)
    study_raw = data.pop("study", None)
    if not isinstance(study_raw, dict):
        raise ConfigError("study", study_raw, "a study file needs a [study] table")
    static_raw = study_raw.pop("static", {})
    for name, where in REMOVED_SETTINGS.items():
        if name in study_raw:
            raise ConfigError(
                f"study.{name}", study_raw[name], f"no longer a study setting: {where}"
            )
    try:
        settings = from_dict(StudySettings, study_raw, prefix="study")
    except TypeError as err:  # missing required field (name)
        raise ConfigError("study.name", None, f"required ({err})") from err
    settings.static = from_dict(StaticLoad, static_raw, prefix="study.static")
    settings.validate()
    base_dict = deep_merge(asdict_clean(n1013()), data)
    base = from_dict(WorkbenchConfig, base_dict)
    base.validate()

    cases: list[CaseSpec] = []
    if settings.values:
        for i, v in enumerate(settings.values):
            label = (
                settings.labels[i]
                if settings.labels
                else f"{settings.parameter.split('.')[-1]}={_format_value(v)}"
            )
            cfg = set_param(base, settings.parameter, v)
            cases.append(CaseSpec(i, label, {settings.parameter: v}, cfg))
    else:
        for i, c in enumerate(settings.cases):
            if not isinstance(c, dict) or not isinstance(c.get("set", {}), dict):
                raise ConfigError(
                    f"study.cases[{i}]", c, "must be a table with 'label' and a 'set' table"
                )
            sets = dict(c.get("set", {}))
            cfg = base
            for path, v in sets.items():
                cfg = set_param(cfg, path, v)
            label = str(
                c.get("label") or ", ".join(f"{k}={_format_value(v)}" for k, v in sets.items())
            )
            cases.append(CaseSpec(i, label, sets, cfg))
    cases += realisation_cases(cases, settings.realisations)
    from workbench.study.case_checks import check_study_case

    for c in cases:
        try:
            c.config.validate()
            check_study_case(c.config, settings)  # the checks `simulate` makes, before any work
        except ConfigError as err:
            # keep the error for the case: the pipeline records it as a failed case
            c.config_error = str(err)
    return Study(settings, base, cases, quick, source)


def realisation_cases(cases: list[CaseSpec], n: int) -> list[CaseSpec]:
    """The runs 1 .. n - 1 of every case from a perturbed start (``StudySettings.realisations``):
    the case's config with ``dynamics.realisation_seed = k`` and its perturbation amplitude (or
    ``REALISATION_PERTURBATION_URAD`` when it sets none), indexed after the cases."""
    out: list[CaseSpec] = []
    for c in cases:
        amp = c.config.dynamics.initial_orbit_perturbation_urad
        amp = REALISATION_PERTURBATION_URAD if amp is None else amp
        for k in range(1, n):
            params = {**c.params, REALISATION_AMPLITUDE_PATH: amp, REALISATION_SEED_PATH: k}
            cfg = set_param(c.config, REALISATION_AMPLITUDE_PATH, amp)
            cfg = set_param(cfg, REALISATION_SEED_PATH, k)
            index = len(cases) + len(out)
            label = f"{c.label} · realisation {k}"
            out.append(CaseSpec(index, label, params, cfg, realisation_of=c.index))
    return out


def load_study(path: str | Path, quick: bool = False) -> Study:
    """Read a study TOML; ``quick=True`` applies its ``[quick]`` overrides."""
    from workbench.config.core import read_toml_file

    path = Path(path)
    data = read_toml_file(path, "study")
    study = study_from_dict(data, quick=quick, source=str(path))

    check_paper_key(study.settings.paper, str(path))
    return study


def check_paper_key(paper: str, study_source: str) -> None:
    """A study's ``paper`` key must name a study of the published-results file (or be empty)."""
    if not paper:
        return
    from workbench.study.paper import load_paper, paper_results_path

    known = sorted(load_paper(study_source).get("studies", {}))
    if paper not in known:
        where = paper_results_path(study_source)
        raise ConfigError(
            "study.paper",
            paper,
            f"no such study in {where or 'studies/data/paper_results.json (not found)'};"
            f" known: {known}",
        )
