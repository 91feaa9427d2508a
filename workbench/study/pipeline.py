"""The case pipeline: config -> mesh -> FE -> reduction -> dynamics -> crack loading -> K -> life.

One case of a study runs ``run_case``. Every stage result is cached by the hash of its
inputs (the config sections it reads, the upstream hashes and the package version), so a
re-run only recomputes what changed:

    stage      key                                                  cache
    mesh       cage, cracks, mesh options                           workbench.mesh (meshes/cache)
    reduction  mesh + cage material + reduction options             workbench.reduction.cache
    dynamics   reduction key + bearing, operating, ring material,   <cache>/dynamics/<key>.nc
               dynamics options, duration + the dynamics code
    static     mesh key + cage material + study.static              (the FE solve, not cached)
    post       dynamics / static key + fracture options, stress     <cache>/post/<key>.npz / .json
               measure, cycle, statistic + the post/fracture code

``<cache>`` is ``workbench.storage.study_cache_root()`` (``$WORKBENCH_CACHE/study`` or
``./.cache/study``). Every file is written atomically; an entry is read through
``workbench.storage.load_entry`` (a damaged one is a logged miss); the per-case
``result.json`` (a ``CaseResult``) is written last, so a case with a ``result.json`` of
status ``ok`` and the same case key is complete and is skipped on resume.

Chains
------
``dynamic`` (default, the paper's chain): the flexible-cage bearing simulation
(``workbench.dynamics.simulate``) gives the crack-root stress history; the crack loading
(``workbench.post.loading.dynamic_crack_loading``) takes σ_ref and the displacement field at
its instant from it; K along the front (``workbench.fracture.sif.cage_sif``) at that
instant; the nephogram field is the reduced model's stress operator times that field.

``static`` (a quick look without the dynamics): the pocket load case of
``workbench.fe.load_cases.pocket_load_case`` (the roller force ``study.static.pocket_force_n``
on the cracked pocket's wall, the opposite pocket held), one load cycle 0 -> F.

Both chains end in ``workbench.fracture.life.life_for_config(cfg, loading)``: the only way
to a life.
"""

from __future__ import annotations

import dataclasses
import logging
import time
import traceback
from pathlib import Path

import numpy as np

import workbench
from workbench.config import config_hash
from workbench.contracts import CrackLoading
from workbench.dynamics.results import SimulationResult
from workbench.dynamics.simulate import simulate
from workbench.errors import CacheError, ConfigError, WorkbenchError
from workbench.fe import FEModel
from workbench.fe.load_cases import pocket_load_case
from workbench.fe.stress import von_mises
from workbench.fracture.life import geometry_of_config, life_for_config
from workbench.fracture.materials import get_material
from workbench.fracture.sif import front_K_functional
from workbench.interop.paraview import write_case_fields_from_arrays
from workbench.mesh import build_cage_mesh, mesh_key
from workbench.post.k_loading import crack_loading_summary, k_crack_loading
from workbench.post.loading import dynamic_crack_loading, static_crack_loading
from workbench.post.nodal import nodal_averaged_root_stress
from workbench.post.statistics import loading_statistic
from workbench.reduction.cache import reduce_cached
from workbench.storage import (
    broken_case_files,
    code_fingerprint,
    copy_file,
    file_checksums,
    load_entry,
    load_json,
    load_npz,
    save_atomically,
    save_json,
    save_npz,
    study_cache_root,
    write_checksums,
)
from workbench.study.result import (
    POST_FIELDS,
    RESULT_FORMAT,
    CaseResult,
    dynamics_summary,
    fields_arrays,
    post_result,
    sif_summary,
)

log = logging.getLogger(__name__)

# the study settings that enter a case's keys (``stage_keys`` and ``case_key``; the static chain
# leaves out the dynamic ones, the dynamic chain the static load): each changes the result
CASE_SETTINGS = ("chain", "duration_s", "sigma_measure", "render", "static")
CASE_SETTINGS += ("stress_cycle", "statistic")


def duration_of(cfg, settings) -> float:
    """Simulated time of a case: the study's duration_s, else the config's dynamics.duration_s."""
    if settings.duration_s is not None:
        return float(settings.duration_s)
    return float(cfg.dynamics.duration_s)


def stage_keys(cfg, settings) -> dict[str, str]:
    """The cache key of every stage of one case (see the module table); the stages cached here
    also key on the source of the code that computes them (``code_fingerprint``)."""
    v = workbench.__version__
    mesh = config_hash("mesh", v, mesh_key(cfg), cfg.cage, cfg.cracks, cfg.mesh)
    reduction = config_hash("reduction", mesh, cfg.cage_material, cfg.reduction)
    if settings.chain == "dynamic":
        parts = (cfg.bearing, cfg.operating, cfg.ring_material, cfg.dynamics)
        # the K recorded at every step is the fracture stage's functional (fracture.sif)
        code = code_fingerprint("dynamics", "reduction", "fe", "fracture")
        dynamics = config_hash("dynamics", reduction, *parts, duration_of(cfg, settings), code)
    else:
        code = code_fingerprint("fe")
        dynamics = config_hash("static", mesh, cfg.cage_material, settings.static, code)
    loading = (settings.sigma_measure, settings.stress_cycle, settings.statistic, settings.chain)
    # the post stage is composed here (post_stage, crack_loading): the study code is keyed too
    code = code_fingerprint("post", "fracture", "fe", "study")
    post = config_hash("post", dynamics, cfg.fracture, *loading, code)
    return {"mesh": mesh, "reduction": reduction, "dynamics": dynamics, "post": post}


def case_key(case, settings) -> str:
    """Key of a case's complete result: its stage keys (everything that reaches the result)
    and whether it renders the nephograms (its files)."""
    keys = stage_keys(case.config, settings)
    return config_hash("case", workbench.__version__, keys, settings.render, RESULT_FORMAT)


class CaseContext:
    """The upstream objects of one case, built only when a stage must run; timings and hits."""

    def __init__(self, cfg, settings, progress: bool = False, on_step=None):
        self.cfg, self.settings, self.progress = cfg, settings, progress
        self.on_step = on_step  # called with each step's name as it starts (study progress)
        self.timings: dict[str, float] = {}
        self.cache_hits: dict[str, bool] = {}
        self._mesh = self._fe = self._reduced = None

    def timed(self, name: str, fn):
        if self.on_step is not None:
            self.on_step(name)
        t0 = time.perf_counter()
        out = fn()
        self.timings[name] = self.timings.get(name, 0.0) + time.perf_counter() - t0
        return out

    @property
    def mesh(self):
        if self._mesh is None:
            self._mesh, hit = self.timed(
                "mesh", lambda: build_cage_mesh(self.cfg, progress=self.progress)
            )
            self.cache_hits["mesh"] = bool(hit)
        return self._mesh

    @property
    def fe(self):
        if self._fe is None:
            self._fe = self.timed("fe", lambda: FEModel(self.mesh, self.cfg.cage_material))
        return self._fe

    @property
    def reduced(self):
        """The reduced cage from the reduction stage's own cache (as ``workbench reduce``)."""
        if self._reduced is None:
            self._reduced, hit = self.timed(
                "reduction", lambda: reduce_cached(self.mesh, self.fe, self.cfg.reduction)
            )
            self.cache_hits["reduction"] = bool(hit)
        return self._reduced


def stage_dynamics(ctx: CaseContext, key: str, root: Path) -> tuple[SimulationResult, Path]:
    """SimulationResult of the case, from the cache or simulated (netCDF written atomically)."""
    path = root / "dynamics" / f"{key}.nc"
    res = load_entry(path, SimulationResult.load, "dynamics", logger=log)
    if res is not None:
        ctx.cache_hits["dynamics"] = True
        return res, path
    duration = duration_of(ctx.cfg, ctx.settings)
    reduced = ctx.reduced
    front_K = None
    if ctx.mesh.crack_fronts:
        front_K = ctx.timed(
            "front_K_operator",
            lambda: front_K_functional(
                ctx.mesh, reduced, ctx.cfg.cage_material.E, ctx.cfg.cage_material.nu
            ),
        )
    res = ctx.timed(
        "dynamics",
        lambda: simulate(
            ctx.cfg, reduced=reduced, duration_s=duration, progress=ctx.progress, front_K=front_K
        ),
    )
    ctx.cache_hits["dynamics"] = False
    ctx.timed("save_dataset", lambda: save_atomically(path, res.save))
    write_checksums(path, [path])
    # downstream gets the stored form, as a hit would: the case's result is a function of its keys
    return SimulationResult.load(path), path


def crack_loading(ctx: CaseContext, sim) -> tuple[CrackLoading, np.ndarray, str]:
    """(loading, element stress field (m, 6) for the nephograms, what the field is)."""
    cfg, settings, mesh = ctx.cfg, ctx.settings, ctx.mesh
    if settings.chain == "dynamic":
        reduced = ctx.reduced
        loading = ctx.timed(
            "loading",
            lambda: dynamic_crack_loading(
                sim,
                reduced,
                mesh,
                settings.sigma_measure,
                settings.stress_cycle,
                settings.statistic,
            ),
        )
        # the modes' field (continuous over the mesh; K takes the statically corrected one)
        u = loading.displacement_m.get("t_max_modal", loading.displacement_m["t_max"])
        # sum_k Psi_k q_k with Psi = S Phi, evaluated as S (Phi q): the same product, cheaper order
        field = ctx.timed(
            "stress_field",
            lambda: np.asarray(reduced.stress_operator(np.arange(mesh.n_elements)) @ u),
        ).reshape(mesh.n_elements, 6)
        # the root elements carry the statically corrected tensors of the loading (the modes
        # alone miss the quasi-static part of the modes not integrated: at a 0.47 mm crack
        # S Phi q gave 70 MPa at the root where the corrected stress is 112 MPa)
        ids = loading.root_element_ids
        root = loading.root_tensors_pa.get("t_max")
        if ids is not None and root is not None and len(ids) == len(root):
            field[np.asarray(ids, dtype=np.int64)] = root
        return (
            loading,
            field,
            "reduced model: stress modes of the whole mesh x q(t_max), i.e. S (Phi q); at the "
            "crack-root elements the statically corrected root stress",
        )
    force = settings.static.pocket_force_n
    u, field = ctx.timed(
        "static",
        lambda: pocket_load_case(mesh, ctx.fe, cfg.cracks[0], force, cfg.cage.n_pockets),
    )
    loading = static_crack_loading(mesh, u, field, settings.sigma_measure)
    return loading, field, "FE static solve under the quasi-static pocket load"


def post_stage(ctx: CaseContext, sim) -> tuple[CaseResult, dict[str, np.ndarray]]:
    """The post-stage part of a case's result and its arrays (fields.npz)."""
    cfg, mesh = ctx.cfg, ctx.mesh
    loading, field, field_source = crack_loading(ctx, sim)
    u = loading.displacement_m["t_max"]
    # the notch-root stress of one field: the loading's root tensors (the dynamics' corrected
    # stress; u mixes corrected recovery nodes with the modal field elsewhere)
    root = None
    if loading.root_element_ids is not None and "t_max" in loading.root_tensors_pa:
        root = (loading.root_element_ids, loading.root_tensors_pa["t_max"])
    sif, K_stations = ctx.timed("sif", lambda: sif_summary(mesh, ctx.fe, u, root))
    k_loading = None
    if sim is not None and sim.front_K_steps is not None:
        steps = sim.root_stress_steps
        k_loading = ctx.timed(
            "k_loading",
            lambda: k_crack_loading(
                sim.front_K_steps, steps.cage_angle_rad, steps.settle_s, allow_short=True
            ),
        )
    life = ctx.timed("life", lambda: life_for_config(cfg, loading, k_loading=k_loading))
    dynamics = {} if sim is None else ctx.timed("dynamics_summary", lambda: dynamics_summary(sim))
    post = post_result(cfg, ctx.settings, loading, field_source, mesh, sif, life, dynamics)
    if k_loading is not None:
        post.crack_loading = case_crack_loading(cfg, k_loading, sim.root_stress_steps, life)
    post.cage_motion = None if sim is None else sim.cage_motion()  # the dynamics' own class
    nodal = ctx.timed(
        "nodal_average",
        lambda: nodal_averaged_root_stress(mesh, field, ctx.settings.sigma_measure),
    )
    post.root_nodal_average_mpa = nodal.nodal_max_pa / 1e6
    post.root_element_max_mpa = nodal.element_max_pa / 1e6
    return post, fields_arrays(loading, von_mises(field), mesh, K_stations, field)


def case_crack_loading(cfg, k_loading, steps, life):
    """The case's ``crack_loading`` block: the K statistics, the nominal stress through the
    life's Y(a0), the notch-root opening (the median per-revolution maximum of the signed
    per-step opening stress) and the LEFM checks against the fracture material's proof stress
    (the cage material's when the fracture material has none)."""
    a0 = cfg.cracks[0].depth_mm * 1e-3
    Y0 = geometry_of_config(cfg)(a0)
    mat = get_material(cfg.fracture.material)
    ys = mat.yield_strength
    if ys is None and cfg.cage_material.yield_strength_mpa is not None:
        ys = cfg.cage_material.yield_strength_mpa * 1e6
    opening = ci = None
    try:
        stat = loading_statistic(steps, "opening", "median_per_revolution_max")
        opening, ci = stat.value_pa, stat.ci95_pa
    except ConfigError:
        pass
    return crack_loading_summary(
        k_loading, Y0, a0, life.ligament_m, ys, cfg.cage_material.E, opening, ci
    )


def run_case(
    case, settings, case_dir: str | Path, progress: bool = False, on_step=None
) -> CaseResult:
    """Run (or resume) one case; its ``CaseResult`` is also written to ``case_dir/result.json``."""
    case_dir = Path(case_dir)
    result_path = case_dir / "result.json"
    key = case_key(case, settings)
    if result_path.is_file():
        try:
            old = CaseResult.load(result_path)
            broken = broken_case_files(case_dir, old) if old.status == "ok" else []
            if broken:
                log.warning("%s: %s damaged; recomputing the case", case_dir, ", ".join(broken))
            elif old.status == "ok" and old.case_key == key:
                old.resumed = True
                return old
        except (CacheError, AttributeError, KeyError, TypeError, ValueError):  # `[]`, `{}`, ...
            log.warning("%s is unreadable or of an older format: recomputing the case", result_path)
    t0 = time.perf_counter()
    result = CaseResult(case.case_id, case.index, case.label, case.params, key, settings.chain)
    ctx = CaseContext(case.config, settings, progress, on_step)
    try:
        if case.config_error:
            raise ConfigError("case", case.label, case.config_error)
        result = _compute(result, ctx, case_dir)
        result.status = "ok"
    except Exception as err:  # the failure of one case must not stop the study
        result.status, result.reason = "failed", f"{type(err).__name__}: {err}"
        expected = isinstance(err, (WorkbenchError, ValueError, ArithmeticError, RuntimeError))
        level = logging.INFO if expected else logging.WARNING
        log.log(level, "case %s failed:\n%s", case.case_id, traceback.format_exc())
    result.timings_s = {k: round(v, 3) for k, v in ctx.timings.items()}
    result.cache_hits = ctx.cache_hits
    result.wall_s = round(time.perf_counter() - t0, 3)
    if result.status == "ok":  # content checksums: a resume recomputes a damaged case
        result.checksums = file_checksums(case_dir, sorted(set(result.files.values())))
    result.save(result_path)  # last, atomically: its presence means the case is complete
    return result


def _compute(result: CaseResult, ctx: CaseContext, case_dir: Path) -> CaseResult:
    settings = ctx.settings
    root = study_cache_root()
    keys = stage_keys(ctx.cfg, settings)
    post_json = root / "post" / f"{keys['post']}.json"
    post_npz = root / "post" / f"{keys['post']}.npz"
    t_total = time.perf_counter()
    post = arrays = None
    entry = load_entry(
        post_npz,
        lambda npz: (CaseResult.from_json(load_json(post_json)), load_npz(npz)),
        "post",
        files=[post_npz, post_json],
        logger=log,
    )
    if entry is not None:
        post, arrays = entry
        ctx.cache_hits["post"] = True
    sim = sim_path = None
    if settings.chain == "dynamic":
        sim, sim_path = stage_dynamics(ctx, keys["dynamics"], root)
    if post is None:
        post, arrays = post_stage(ctx, sim)
        ctx.timed("save_post", lambda: save_npz(post_npz, **arrays))
        save_json(post_json, post.to_json())  # after the arrays: the JSON marks the entry complete
        write_checksums(post_npz, [post_npz, post_json])
        ctx.cache_hits["post"] = False
    result = dataclasses.replace(result, **{k: getattr(post, k) for k in POST_FIELDS})
    result.stage_keys = keys

    # per-case datasets in the results folder (reloadable, self-contained, no alias of a cache)
    case_dir.mkdir(parents=True, exist_ok=True)
    save_npz(case_dir / "fields.npz", **arrays)
    files = {"fields": "fields.npz"}
    # the same fields for ParaView: fields.vtu (displacement mm, stress MPa) and crack_front.vtp
    files.update(
        ctx.timed(
            "paraview",
            lambda: write_case_fields_from_arrays(ctx.mesh, arrays, case_dir / "fields.vtu"),
        )
    )
    if sim_path is not None:
        result.dataset_cache = str(sim_path)
        ctx.timed("copy_dataset", lambda: copy_file(sim_path, case_dir / "dataset.nc"))
        files["dataset"] = "dataset.nc"
    if settings.render:
        from workbench.study.render import render_case  # PyVista/VTK only when rendering

        images = ctx.timed(
            "render",
            lambda: render_case(
                ctx.mesh,
                arrays,
                case_dir,
                title=result.label,
                instant_s=result.t_max_s if settings.chain == "dynamic" else None,
                field_note="" if settings.chain == "dynamic" else "static pocket load",
            ),
        )
        files.update(images)
    result.files = files
    ctx.timings["total_compute"] = time.perf_counter() - t_total
    return result
