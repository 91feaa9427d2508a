"""The typed result of one study case (``CaseResult``).

``CaseResult`` is what the pipeline writes to ``cases/<id>/result.json`` (``to_json``) and
what the report, the tables and the plots read back (``from_json``) by attribute. SI
inside the stage objects; the study's record is in the units its field names say (MPa,
MPa√m, mm), like the public ``workbench study --json`` (``summary``).
"""

from __future__ import annotations

import dataclasses
import logging
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

import workbench
from workbench.contracts import CageMotion, CrackLoadingSummary
from workbench.errors import CacheError
from workbench.fracture.life import LifeResult
from workbench.storage import load_json, save_json

RESULT_FORMAT = 3
_MPA = 1e6  # Pa (or Pa*sqrt(m)) per MPa (MPa*sqrt(m))


def finite_or_none(x) -> float | None:
    try:
        x = float(x)
    except (TypeError, ValueError):
        return None
    return x if math.isfinite(x) else None


@dataclass
class SifSummary:
    """K along the front at the instant of σ_ref (MPa√m): at the station of max |K_I| (which
    governs growth), the front means and max |K|, and for a slot the notch-root stress (MPa)."""

    K_I: float | None
    K_II: float | None
    K_III: float | None
    K_I_mean: float | None = None
    K_II_mean: float | None = None
    K_III_mean: float | None = None
    K_I_maxabs: float | None = None
    K_II_maxabs: float | None = None
    K_III_maxabs: float | None = None
    sharp: bool = True
    warning: str = ""
    notch_root: dict[str, float | None] = field(default_factory=dict)
    method: str = "displacement extrapolation of the face jump (workbench.fracture.sif.cage_sif)"

    @property
    def meaning(self) -> str:
        return "K of a sharp crack" if self.sharp else "notch-apparent K of the slot flanks"

    @classmethod
    def from_cage_sif(cls, res) -> tuple[SifSummary, dict[str, np.ndarray]]:
        """(summary, K per station in Pa√m) of a ``workbench.fracture.sif.CageSIF``."""
        r = res.sif
        stations = {k: np.atleast_1d(np.asarray(getattr(r, k), dtype=float)) for k in _K}
        kw: dict[str, Any] = {}
        for k, v in stations.items():
            good = v[np.isfinite(v)]
            kw[f"{k}_mean"] = float(good.mean()) / _MPA if good.size else None
            kw[f"{k}_maxabs"] = float(np.abs(good).max()) / _MPA if good.size else None
        ki = np.abs(stations["K_I"])
        j = int(np.nanargmax(ki)) if np.isfinite(ki).any() else None
        for k, v in stations.items():
            kw[k] = None if j is None else finite_or_none(v[j] / _MPA)
        root = {}
        if res.root is not None:
            root = {k: finite_or_none(v) for k, v in res.root.summary().items() if k != "nodes"}
        summary = cls(
            sharp=bool(r.sharp), warning=str(r.meta.get("warning", "")), notch_root=root, **kw
        )
        return summary, stations


_K = ("K_I", "K_II", "K_III")


@dataclass
class CaseResult:
    """One case of a study: who it is, how it ran, and what it gave."""

    case_id: str
    index: int
    label: str
    params: dict[str, Any]
    case_key: str
    chain: str
    status: str = "running"  # running | ok | failed
    reason: str = ""
    version: str = workbench.__version__
    format: int = RESULT_FORMAT
    # the crack loading
    sigma_max_mpa: float | None = None  # σ_ref: the stress the paper-form life uses
    sigma_min_mpa: float | None = None
    sigma_measure: str = ""
    statistic: str = "max"  # what sigma_max is (study.statistic)
    sigma_ci95_mpa: list[float] | None = None  # its bootstrap 95 % CI (a statistic of the steps)
    t_max_s: float | None = None  # the instant of sigma_max (the statistic's instant)
    settle_s: float | None = None  # start of the window the statistic is taken from
    n_revolutions: int | None = None  # complete cage revolutions after settle_s (a statistic)
    loading_source: str = ""
    stress_cycle: str = ""
    field_source: str = ""
    n_root_elements: int = 0
    # the root stress of the element field at t_max (the nephogram's field, sigma_measure):
    # nodal-averaged (volume-weighted patch average, as post-processors show) and the element
    # maximum of the same field (``post.nodal.nodal_averaged_root_stress``)
    root_nodal_average_mpa: float | None = None
    root_element_max_mpa: float | None = None
    mesh_nodes: int = 0
    mesh_elements: int = 0
    # K and the life
    sif: SifSummary | None = None
    life: LifeResult | None = None
    paper_form: LifeResult | None = None
    paper_form_note: str = ""
    life_path: str = ""
    ligament_mm: float | None = None
    delta_K_eq: float | None = None
    delta_K_eq_source: str = ""
    Y_fe: float | None = None
    dynamics: dict[str, Any] = field(default_factory=dict)  # SimulationResult.summary()
    # the K-based crack loading and the cage-motion class (public keys, contracts.py)
    crack_loading: CrackLoadingSummary | None = None
    cage_motion: CageMotion | None = None
    # bookkeeping
    stage_keys: dict[str, str] = field(default_factory=dict)
    dataset_cache: str = ""
    files: dict[str, str] = field(default_factory=dict)
    checksums: dict[str, str] = field(default_factory=dict)  # SHA-256 of files (workbench.storage)
    timings_s: dict[str, float] = field(default_factory=dict)
    cache_hits: dict[str, bool] = field(default_factory=dict)
    wall_s: float | None = None
    resumed: bool = False

    # ------------------------------------------------------------ derived figures
    @property
    def ok(self) -> bool:
        return self.status == "ok"

    @property
    def K_I(self) -> float | None:
        return self.sif.K_I if self.sif else None

    @property
    def K_II(self) -> float | None:
        return self.sif.K_II if self.sif else None

    @property
    def K_III(self) -> float | None:
        return self.sif.K_III if self.sif else None

    @property
    def cycles(self) -> float | None:
        """The governing life (None: the crack does not grow, or no life)."""
        return finite_or_none(self.life.cycles) if self.life else None

    @property
    def cycles_paper_form(self) -> float | None:
        return finite_or_none(self.paper_form.cycles) if self.paper_form else None

    @property
    def a_critical_mm(self) -> float | None:
        return finite_or_none(self.life.a_critical * 1e3) if self.life else None

    @property
    def governed_by(self) -> str | None:
        return self.life.governed_by if self.life else None

    @property
    def propagates(self) -> bool | None:
        return self.life.propagates if self.life else None

    @property
    def R(self) -> float | None:
        return self.life.R if self.life else None

    # ------------------------------------------------------------ JSON
    def to_json(self) -> dict[str, Any]:
        """JSON-ready dict: every field, the stage objects as their own dicts, and the derived
        figures (K_I, cycles, ...) beside them for readers of the file."""
        d = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        d["sif"] = dataclasses.asdict(self.sif) if self.sif else None
        d["life"] = self.life.to_dict() if self.life else None
        d["paper_form"] = self.paper_form.to_dict() if self.paper_form else None
        d["crack_loading"] = crack_loading_json(self.crack_loading)
        d["cage_motion"] = self.cage_motion.to_json() if self.cage_motion else None
        for k in _DERIVED:
            d[k] = getattr(self, k)
        return d

    @classmethod
    def from_json(cls, d: dict[str, Any]) -> CaseResult:
        names = {f.name for f in dataclasses.fields(cls)}
        kw = {k: v for k, v in d.items() if k in names}
        if d.get("format") != RESULT_FORMAT:
            raise CacheError(f"case result format {d.get('format')!r}, expected {RESULT_FORMAT}")
        kw["sif"] = SifSummary(**d["sif"]) if d.get("sif") else None
        kw["life"] = LifeResult.from_dict(d["life"]) if d.get("life") else None
        kw["paper_form"] = LifeResult.from_dict(d["paper_form"]) if d.get("paper_form") else None
        kw["crack_loading"] = crack_loading_from_json(d.get("crack_loading"))
        kw["cage_motion"] = cage_motion_from_json(d.get("cage_motion"))
        return cls(**kw)

    def save(self, path: Path) -> None:
        save_json(path, self.to_json())

    @classmethod
    def load(cls, path: Path) -> CaseResult:
        try:
            return cls.from_json(load_json(path))
        except (KeyError, TypeError, ValueError) as err:
            raise CacheError(f"{path}: not a case result ({type(err).__name__}: {err})") from err

    def summary(self) -> dict[str, Any]:
        """The public per-case JSON of ``workbench study --json``."""
        return {
            "case_id": self.case_id,
            "label": self.label,
            "params": self.params,
            "status": self.status,
            "reason": self.reason,
            "sigma_max_mpa": finite_or_none(self.sigma_max_mpa),
            "statistic": self.statistic,
            "sigma_ci95_mpa": self.sigma_ci95_mpa,
            "root_nodal_average_mpa": finite_or_none(self.root_nodal_average_mpa),
            "root_element_max_mpa": finite_or_none(self.root_element_max_mpa),
            "t_of_max_s": finite_or_none(self.t_max_s),
            "settle_s": finite_or_none(self.settle_s),
            "n_revolutions": self.n_revolutions,
            "K_I": finite_or_none(self.K_I),
            "K_II": finite_or_none(self.K_II),
            "K_III": finite_or_none(self.K_III),
            "cycles": self.cycles,
            "cycles_paper_form": self.cycles_paper_form,
            "propagates": self.propagates,
            "crack_loading": crack_loading_json(self.crack_loading),
            "cage_motion": self.cage_motion.to_json() if self.cage_motion else None,
            "life": self.life.to_dict() if self.life else None,
            "wall_s": self.wall_s,
        }


def crack_loading_json(c: CrackLoadingSummary | None) -> dict[str, Any] | None:
    """The public ``crack_loading`` block (contracts.CrackLoadingSummary), ``extra`` flattened."""
    if c is None:
        return None
    d = {f.name: getattr(c, f.name) for f in dataclasses.fields(c) if f.name != "extra"}
    return {**d, **c.extra}


def crack_loading_from_json(d: dict[str, Any] | None) -> CrackLoadingSummary | None:
    if not d:
        return None
    names = {f.name for f in dataclasses.fields(CrackLoadingSummary)} - {"extra"}
    return CrackLoadingSummary(
        **{k: v for k, v in d.items() if k in names},
        extra={k: v for k, v in d.items() if k not in names},
    )


def cage_motion_from_json(d: dict[str, Any] | None) -> CageMotion | None:
    if not d:
        return None
    known = ("class", "eccentricity_ratio", "whirl_to_cage")
    return CageMotion(
        class_=str(d.get("class", "unsettled")),
        eccentricity_ratio=d.get("eccentricity_ratio"),
        whirl_to_cage=d.get("whirl_to_cage"),
        extra={k: v for k, v in d.items() if k not in known},
    )


_DERIVED = (
    "K_I",
    "K_II",
    "K_III",
    "cycles",
    "cycles_paper_form",
    "a_critical_mm",
    "governed_by",
    "propagates",
    "R",
)
# the fields a case shares with the post-stage cache entry (the rest is the case's own)
POST_FIELDS = tuple(
    f.name
    for f in dataclasses.fields(CaseResult)
    if f.name
    not in {
        "case_id",
        "index",
        "label",
        "params",
        "case_key",
        "chain",
        "status",
        "reason",
        "version",
        "format",
        "stage_keys",
        "dataset_cache",
        "files",
        "timings_s",
        "cache_hits",
        "wall_s",
        "resumed",
    }
)


def sif_summary(
    mesh, fe, u: np.ndarray, element_tensors=None
) -> tuple[SifSummary, dict[str, np.ndarray]]:
    """K along the front of crack 0 for the displacement ``u`` (``fracture.sif.cage_sif``);
    the notch-root stress from ``element_tensors`` (ids, tensors) when given (one field).

    The fracture stage warns when the mesh is too coarse for a reliable K: the warning is
    kept in the result and the report, and printed only with --verbose.
    """
    from workbench.fracture.sif import cage_sif

    sif_log = logging.getLogger("workbench.fracture.sif")
    old_level = sif_log.level
    if not logging.getLogger("workbench.study").isEnabledFor(logging.INFO):
        sif_log.setLevel(logging.ERROR)
    try:
        return SifSummary.from_cage_sif(
            cage_sif(mesh, fe, u, crack_index=0, element_tensors=element_tensors)
        )
    finally:
        sif_log.setLevel(old_level)


def dynamics_summary(sim) -> dict[str, Any]:
    """``SimulationResult.summary()`` without the orbit details (informative figures: an
    error here is recorded, not raised; the stress history is what counts)."""
    try:
        return {k: v for k, v in sim.summary().items() if k != "orbit"}
    except Exception as err:
        return {"summary_error": f"{type(err).__name__}: {err}"}


def post_result(cfg, settings, loading, field_source: str, mesh, sif, life, dynamics) -> CaseResult:
    """The post-stage part of a case's result (the rest is filled by ``run_case``), with the
    mixed-mode ΔK_eq (Tanaka) and the Y that the FE K implies at σ_ref."""
    from workbench.fracture.life import fe_equivalent_delta_K, fe_geometry_factor

    if sif.K_I is not None:
        nu = cfg.cage_material.poisson_ratio
        dk_eq = fe_equivalent_delta_K(sif.K_I, sif.K_II or 0.0, sif.K_III or 0.0, life.life.R, nu)
        dk_source = "Tanaka (1974) from the FE K_I, K_II, K_III at the station of max K_I"
        y_fe = fe_geometry_factor(abs(sif.K_I) * 1e6, loading.sigma_ref_pa, life.life.a0)
    else:
        dk_eq, dk_source, y_fe = life.life.delta_K_initial / 1e6, "mode I only (no FE K)", None
    return CaseResult(
        case_id="",
        index=-1,
        label="",
        params={},
        case_key="",
        chain=settings.chain,
        sigma_max_mpa=loading.sigma_ref_pa / 1e6,
        sigma_min_mpa=float(np.nanmin(loading.sigma_pa)) / 1e6,
        sigma_measure=loading.measure,
        statistic=settings.statistic,
        sigma_ci95_mpa=None
        if loading.statistic is None
        else [v / 1e6 for v in loading.statistic.ci95_pa],
        t_max_s=loading.instants_s["t_max"],
        settle_s=float(loading.settle_s),
        n_revolutions=None if loading.statistic is None else int(loading.statistic.n_revolutions),
        loading_source=loading.source,
        stress_cycle=settings.stress_cycle,
        field_source=field_source,
        n_root_elements=len(loading.root_element_ids),
        mesh_nodes=int(mesh.n_nodes),
        mesh_elements=int(mesh.n_elements),
        sif=sif,
        life=life.life,
        paper_form=life.paper_form,
        paper_form_note=life.paper_form_note,
        life_path=life.path,
        ligament_mm=life.ligament_m * 1e3,
        delta_K_eq=dk_eq,
        delta_K_eq_source=dk_source,
        Y_fe=y_fe,
        dynamics=dynamics,
    )


def fields_arrays(
    loading, element_von_mises_pa, mesh, K_stations, element_stress_voigt_pa=None
) -> dict[str, np.ndarray]:
    """The arrays of ``cases/<id>/fields.npz``: the root-stress history, the root tensors at
    t_max (k, 6) and the history of the element that peaks (nt, 6) (the full (nt, k, 6)
    history is in the dynamics dataset: hundreds of MB at the paper's mesh), the element
    von Mises field at t_max (and its six stress components, for ParaView), the front, the
    displacement at t_max and K per station."""
    front = mesh.crack_fronts[0].points if mesh.crack_fronts else np.zeros((0, 3))
    return {
        "time_s": np.asarray(loading.time_s, dtype=float),
        "root_sigma_pa": np.asarray(loading.sigma_pa, dtype=float),
        "root_stress_tmax_voigt_pa": np.asarray(loading.root_tensors_pa["t_max"], dtype=float),
        "root_stress_peak_element_voigt_pa": np.asarray(loading.peak_element_voigt_pa, dtype=float),
        "element_von_mises_pa": np.asarray(element_von_mises_pa).astype(np.float32),
        "root_element_ids": np.asarray(loading.root_element_ids, dtype=np.int64),
        "front_points_m": np.asarray(front, dtype=float),
        "u_tmax_m": np.asarray(loading.displacement_m["t_max"], dtype=np.float32),
        **{f"{k}_stations": v for k, v in K_stations.items()},
        **(
            {}
            if element_stress_voigt_pa is None
            else {"element_stress_voigt_pa": np.asarray(element_stress_voigt_pa, dtype=np.float32)}
        ),
    }
