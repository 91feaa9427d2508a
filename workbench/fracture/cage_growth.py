"""The cage-crack growth use case (``workbench grow cage``): set-up, loads, run, figures.

``grow_cage_crack(cfg, CageGrowthRequest(...))`` grows the cage's sharp crack
(``cage_growth_problem``) with ``fracture.growth.grow`` under the bearing chain's loads
(``dataset``: pocket and guide forces at the instant of the extreme root stress, cycles from
the rainflow spectrum; ``fracture.cage_loads``) or, without it, the static pocket load case;
``load_source`` says which. The crack surface is rebuilt from every front so that the path
follows the kinks (``straight``: a planar crack remeshed at the grown depth). The record
(``CageGrowth.record``, the JSON of ``workbench grow cage``, a public interface) holds the
keys of ``GrowthResult.as_dict`` plus Y_fe (K_I/(sigma_ref sqrt(pi a)) per step), Tada's
edge-strip tension and bending factors, the paper's 1.1215, sigma_ref and the paper-form life.
``write_cage_growth`` adds the figures (``plot_cage_growth``, optionally ``render_fronts``) and
writes ``cage_growth.json`` in the growth's folder.

Refusals name the ``workbench grow cage`` option that sets the offending request field.
"""

from __future__ import annotations

import json
import math
from dataclasses import dataclass
from pathlib import Path

from workbench.errors import ConfigError

# Stations at each end of the cage front (on the bore and the outer surface) left out of the
# K fit along the front (GrowthOptions.smooth_exclude_ends): the M-integral's domain is cut by
# the free surface there (the measurement: docs/theory/fracture.md, "K along the front").
CAGE_SMOOTH_EXCLUDE_ENDS = 2
# Constant-size zone around the growing cage front: GROWTH_FRONT_ZONE_FACTOR front sizes
# (MeshOptions.front_zone_radius_mm, unless the case or the request sets it), capped by the
# mesher's default min(20 h, a/4). The M-integral tube ends at 6 h (interaction.DEFAULT_TUBE),
# inside the zone; the default 20 h zone serves the displacement extrapolation's [2h, 20h]
# window and holds most of the nodes. The zone study behind 10 h (K_I and node counts for
# 20 / 12 / 10 / 8 h): docs/notes/performance-history.md.
GROWTH_FRONT_ZONE_FACTOR = 10.0
CAGE_FORCE_N = 50.0  # N, the static chain's default roller push (study.StaticLoad, ASSUMED there)
Y_PAPER = 1.1215  # the paper's geometry factor of its life formula (Tada's edge crack)


@dataclass(frozen=True)
class CageGrowthRequest:
    """What ``grow_cage_crack`` grows, in the units of the ``grow cage`` options."""

    da_mm: float = 0.1  # largest advance per step (--da)
    steps: int = 8  # step limit (--steps)
    pocket_force_n: float = CAGE_FORCE_N  # static roller push, one cycle 0 -> F (--pocket-force)
    min_ligament_mm: float | None = None  # stop ligament; None: 7 front sizes (--min-ligament)
    dataset: Path | None = None  # simulation dataset of the chain's loads (--dataset)
    stress_cycle: str = "rainflow"  # with dataset: "rainflow" or "zero_to_max" (--stress-cycle)
    statistic: str = "max"  # with dataset: the root stress that picks the instant (--statistic)
    measure: str = "von_mises"  # with dataset: the root-stress measure (--measure)
    front_zone_mm: float | None = None  # constant-size zone radius (--front-zone)
    straight: bool = False  # remesh the planar crack instead of following the kinks (--straight)
    workdir: Path | None = None  # folder of the per-step files (--workdir)
    cache_dir: str | None = None  # mesh cache folder (--cache-dir)

    def validate(self) -> CageGrowthRequest:
        for name, v in (("--da", self.da_mm), ("--pocket-force", self.pocket_force_n)):
            if not (math.isfinite(v) and v > 0):
                raise ConfigError(name, v, "must be positive")
        if self.steps < 1:
            raise ConfigError("--steps", self.steps, "must be >= 1")
        return self


@dataclass
class CageGrowth:
    """A grown cage crack: the JSON record, the growth result, its folder and the case grown."""

    record: dict
    result: object  # fracture.growth.GrowthResult
    workdir: Path
    cfg: object  # the case as grown (sharp crack, growth mesh zone)


def cage_crack_measures(cfg, crack_index: int = 0):
    """(size(front), ligament(front)) in m for a (possibly kinked) sharp cage crack.

    size: distance of the front's mean point from the corner line (the crack mouth),
    = the depth for a straight crack. ligament: the remaining beam thickness ahead
    of the deepest station along the beam's through-thickness direction (the cage
    axis for a side beam, the circumferential direction for a cross beam), divided
    by cos(angle) so that a straight crack gets ``crack_ligament - depth``.
    """
    import numpy as np

    from workbench.mesh.cage import crack_frame

    crack = cfg.cracks[crack_index]
    fr = crack_frame(cfg.cage, crack)
    origin, radial = fr.origin * 1e-3, fr.radial
    through = fr.axial_out if crack.location == "side_beam" else fr.circ_away
    t = crack.beam_thickness_mm(cfg.cage) * 1e-3
    cos_a = max(math.cos(math.radians(crack.angle_deg)), 1e-6)

    def size(front):
        x = np.asarray(front).mean(axis=0) - origin
        return float(np.linalg.norm(x - (x @ radial) * radial))

    def ligament(front):
        return float((t - np.max((np.asarray(front) - origin) @ through)) / cos_a)

    return size, ligament


def growth_mesh_config(cfg, front_zone_mm: float | None = None):
    """``cfg`` with the growth's constant-size front zone: ``front_zone_mm`` if given, else the
    case's ``mesh.front_zone_radius_mm`` if set, else min(``GROWTH_FRONT_ZONE_FACTOR`` h, the
    mesher's default ``front_zone_radius``)."""
    import dataclasses

    from workbench.mesh.cage import front_zone_radius

    if front_zone_mm is None:
        if cfg.mesh.front_zone_radius_mm is not None:
            return cfg
        h = cfg.mesh.crack_front_size_mm
        front_zone_mm = min(
            GROWTH_FRONT_ZONE_FACTOR * h, front_zone_radius(cfg.mesh, cfg.cracks[0].depth_mm)
        )
    if not (math.isfinite(front_zone_mm) and front_zone_mm >= 0):
        raise ConfigError("--front-zone", front_zone_mm, "must be a length >= 0 mm")
    mesh = dataclasses.replace(cfg.mesh, front_zone_radius_mm=float(front_zone_mm))
    return dataclasses.replace(cfg, mesh=mesh).validate()


def growth_loading(cfg, request: CageGrowthRequest):
    """The ``cage_loads.GrowthLoading`` of a cage growth: the bearing chain's loads when
    ``request.dataset`` is given (its reduction options define the interface patches; its cage
    must be the case's), else the static pocket load case."""
    import hashlib

    from workbench.fracture.cage_loads import chain_growth_loading, static_growth_loading

    if request.dataset is None:
        return static_growth_loading(cfg, request.pocket_force_n)
    from workbench.dynamics.results import SimulationResult
    from workbench.errors import CacheError
    from workbench.mesh.cache import build_cage_mesh

    path = Path(request.dataset)
    if not path.is_file():
        raise ConfigError("--dataset", str(path), "must be a simulation dataset file (dataset.nc)")
    try:
        sim = SimulationResult.load(path)
    except (CacheError, OSError, ValueError) as err:
        raise ConfigError(
            "--dataset", str(path), f"must be a readable simulation ({err})"
        ) from None
    cfg = chain_config(cfg, sim, str(path))
    mesh0, _ = build_cage_mesh(cfg, request.cache_dir)
    loading = chain_growth_loading(
        cfg,
        sim,
        mesh0,
        measure=request.measure,
        stress_cycle=request.stress_cycle,
        statistic=request.statistic,
    )
    digest = hashlib.sha256(path.read_bytes()).hexdigest()[:10]
    loading.meta.update({"dataset": str(path), "key": digest})
    return loading


def chain_config(cfg, sim, where: str):
    """``cfg`` with the reduction options of the simulation ``sim`` (they define its interface
    patches); ``ConfigError`` if ``sim`` was run for another cage geometry."""
    import dataclasses

    from workbench.config.core import asdict_clean

    raw = sim.dataset.attrs.get("config_json")
    if not raw:
        return cfg
    d = json.loads(raw)
    if "cage" in d and d["cage"] != asdict_clean(cfg.cage):
        raise ConfigError(
            "--dataset", where, "was simulated for another cage geometry than the case's"
        )
    red = d.get("reduction") or {}
    known = {f.name for f in dataclasses.fields(cfg.reduction)}
    changes = {k: v for k, v in red.items() if k in known}
    return dataclasses.replace(cfg, reduction=dataclasses.replace(cfg.reduction, **changes))


def cage_growth_problem(
    cfg,
    pocket_force_n: float,
    cache_dir=None,
    follow_kink: bool = True,
    solver=None,
    load_tag: str = "custom",
):
    """A ``growth.GrowthProblem`` of the sharp cage crack of ``cfg`` under the static pocket load case.

    follow_kink=True (default): the mesher builds the crack surface from the whole
    front history, the initial straight front and every grown front advanced along
    its kinked direction (``mesh_cage(..., crack_paths=...)``, ruled strips between
    successive fronts, refined at the last one): the path follows the kinks.
    follow_kink=False: the mesher remeshes the straight crack family at the depth
    ``size(front)`` (the kink is reported, not followed).
    Load: ``fe.load_cases.pocket_load_case`` with ``pocket_force_n`` (one cycle
    0 -> F, R = 0), or ``solver(mesh) -> [u, ...]`` if given (e.g. the bearing chain's,
    ``cage_loads.chain_growth_loading``; ``load_tag`` then joins the problem's name).
    size / ligament: ``cage_crack_measures``.
    """
    import dataclasses

    from workbench.fracture.cage_loads import static_growth_loading
    from workbench.fracture.growth import GrowthProblem
    from workbench.mesh.cache import build_cage_mesh

    mesh0, _ = build_cage_mesh(cfg, cache_dir)
    cf0 = mesh0.crack_fronts[0]
    size, ligament = cage_crack_measures(cfg)

    def mesher(fronts):
        if len(fronts) == 1:
            return mesh0
        if follow_kink:
            return build_cage_mesh(cfg, cache_dir, crack_paths={0: list(fronts)})[0]
        c = cfg.with_crack(depth_mm=size(fronts[-1]) * 1e3)
        return build_cage_mesh(dataclasses.replace(c).validate(), cache_dir)[0]

    tag = "path" if follow_kink else "straight"
    if solver is None:
        solver = static_growth_loading(cfg, pocket_force_n).solver
    else:
        tag += f"_{load_tag}"
    return GrowthProblem(
        cf0.points.copy(),
        mesher,
        solver,
        crack_size=size,
        ligament=ligament,
        E=cfg.cage_material.E,
        nu=cfg.cage_material.nu,
        name=f"cage_{mesh0.meta.get('hash', 'nohash')}_F{pocket_force_n:g}_{tag}",
    )


def slot_root_stress(cfg, pocket_force_n: float, cache_dir=None) -> float:
    """sigma_ref (Pa): max principal stress at the root of the paper's 0.1 mm slot of the same depth
    under the same load (the stress the paper's life formula takes, with Y = 1.1215)."""
    from workbench.fe.load_cases import pocket_load_case
    from workbench.fe.model import FEModel
    from workbench.fracture.sif import notch_root_stress
    from workbench.mesh.cache import build_cage_mesh

    c = cfg.with_crack(width_mm=0.1).validate()
    mesh, _ = build_cage_mesh(c, cache_dir)
    fe = FEModel(mesh, c.cage_material)
    u, _ = pocket_load_case(mesh, fe, c.cracks[0], pocket_force_n, c.cage.n_pockets)
    return float(notch_root_stress(mesh, fe, u, 0).summary()["max_principal_mpa"] * 1e6)


EQUIVALENT_STATEMENT = (
    "Tanaka 1974: dK_eq = (dK_I^4 + 8 dK_II^4 + 8 dK_III^4 / (1 - nu))^(1/4) per station, closure"
    " below K_I = 0 (workbench.fracture.life.fe_equivalent_delta_K); it sets the advance, the"
    " cycles and the threshold check"
)


def why_stopped(d: dict, threshold: float, min_lig: float, K_C: float) -> str:
    """One sentence on why the growth ended, with the numbers."""
    stop = d["stop_reason"]
    dk = d["dK_eq_max"][-1]
    if stop == "threshold":
        return (
            f"the largest equivalent range dK_eq = {dk:.4g} MPa*sqrt(m) is below the threshold"
            f" {threshold / 1e6:.4g} MPa*sqrt(m) ({threshold / 1e6 / dk:.3g} x): the crack does"
            " not grow; the cycles stop there"
            + (" (no growth at all: infinite life)" if len(d["a_mm"]) == 1 else "")
        )
    if stop == "ligament":
        return (
            f"the ligament ahead of the front {d['ligament_mm'][-1]:.4g} mm reached the stop"
            f" ligament {min_lig * 1e3:.4g} mm"
        )
    if stop == "K_C":
        return f"K_I max {d['K_I_max'][-1]:.4g} reached K_C = {K_C / 1e6:.4g} MPa*sqrt(m)"
    if stop == "target":
        return "the target size was reached"
    return f"the step limit ({len(d['a_mm']) - 1} steps) was reached; dK_eq = {dk:.4g} MPa*sqrt(m)"


def grow_cage_crack(cfg, request: CageGrowthRequest) -> CageGrowth:
    """Grow the crack of ``cfg`` (module docstring); resumable through the request's folder.

    A slot is grown as a sharp crack of the same depth (``note`` says so). Refused before any
    work: a case without a crack, a request out of range, a front whose ligament is already
    below the stop ligament (it would stop at step 0 with 0 cycles, issue 21).
    """
    import numpy as np

    from workbench.fracture.checks import crack_ligament
    from workbench.fracture.geometry import edge_crack_strip_bending
    from workbench.fracture.growth import grow, growth_workdir, material_growth_options
    from workbench.fracture.life import EdgeCrackStripY, paper_form_life
    from workbench.fracture.materials import get_material

    if not cfg.cracks:
        raise ConfigError("--no-crack", True, "crack growth needs a crack")
    note = ""
    if not cfg.cracks[0].sharp:
        note = f"the {cfg.cracks[0].width_mm} mm slot is grown as a sharp crack of the same depth"
        cfg = cfg.with_crack(width_mm=0.0).validate()
    request.validate()
    cfg = growth_mesh_config(cfg, request.front_zone_mm)
    mat = get_material(cfg.fracture.material)
    h = cfg.mesh.crack_front_size_mm
    given = request.min_ligament_mm
    min_lig = (given if given is not None else 7 * h) * 1e-3
    c0 = cfg.cracks[0]
    lig0 = crack_ligament(cfg) - c0.depth_mm * 1e-3 * math.cos(math.radians(c0.angle_deg))
    if lig0 <= min_lig:
        why = (
            f"--min-ligament = {given:g} mm"
            if given is not None
            else f"7 front sizes of {h:g} mm = {7 * h:.4g} mm (--front-size too coarse: at most"
            f" {lig0 * 1e3 / 7:.4g} mm, or give --min-ligament)"
        )
        raise ConfigError(
            "--front-size" if given is None else "--min-ligament",
            h if given is None else given,
            f"the crack cannot grow: its ligament {lig0 * 1e3:.4g} mm is already below the stop"
            f" ligament {why}",
        )
    loading = growth_loading(cfg, request)
    problem = cage_growth_problem(
        cfg,
        request.pocket_force_n,
        request.cache_dir,
        follow_kink=not request.straight,
        solver=loading.solver if loading.source == "dynamic" else None,
        load_tag=f"{loading.source}_{loading.meta.get('key', '')}",
    )
    # K_III enters through Tanaka's equivalent range, and the material's threshold applies
    # unless the case's [fracture] apply_threshold is off
    threshold = float(mat.delta_K_th) if cfg.fracture.apply_threshold else 0.0
    opts = material_growth_options(
        request.da_mm,
        request.steps,
        mat,
        min_ligament=min_lig,
        smooth_exclude_ends=CAGE_SMOOTH_EXCLUDE_ENDS,
        load=loading.block,
        equivalent="tanaka",
        delta_K_th=threshold,
    )
    wd = growth_workdir(problem.name + f"_da{request.da_mm:g}_n{request.steps}", request.workdir)
    res = grow(problem, opts, workdir=wd)
    d = res.as_dict()
    if loading.source == "dynamic":  # the chain's sigma_max at the paper's 0.1 mm slot root
        sigma_ref = loading.meta["sigma_ref_mpa"] * 1e6
    else:
        sigma_ref = slot_root_stress(cfg, request.pocket_force_n, request.cache_dir)
    a = np.array(d["a_mm"]) * 1e-3
    K = np.array(d["K_I_max"]) * 1e6
    W = crack_ligament(cfg)
    Y_fe = (K / (sigma_ref * np.sqrt(np.pi * a))).tolist()
    strip = EdgeCrackStripY(W)
    paper = paper_form_life(float(a[0]), sigma_ref, mat)
    d.update(
        {
            "path_file": str(wd / "path.npz"),
            "load_source": loading.source,
            "loads": loading.description,
            "load_meta": loading.meta,
            "front_model": (
                "kinked path: the crack surface is rebuilt from every front, each advanced along"
                " its MTS-kinked direction (ruled strips between successive fronts)"
                if not request.straight
                else "straight through crack remeshed at the grown depth; kink angles are"
                " reported, not followed"
            ),
            "note": note,
            "sigma_ref_mpa": sigma_ref / 1e6,
            "sigma_ref": (
                f"the chain's sigma_ref ({loading.meta.get('statistic')} of the"
                f" {loading.meta.get('measure')} root stress of its case)"
                if loading.source == "dynamic"
                else "max principal stress at the root of the 0.1 mm slot of the initial depth"
            ),
            "Y_fe": Y_fe,
            "Y_tada_tension": [float(strip(x)) for x in a],
            "Y_tada_bending": [float(edge_crack_strip_bending(x / W)) for x in a],
            "Y_paper": Y_PAPER,
            "ligament_width_mm": W * 1e3,
            "life_paper_form_cycles": float(paper.cycles),
            "material": mat.name,
            "equivalent_delta_K": EQUIVALENT_STATEMENT,
            "delta_K_th_mpa_sqrt_m": threshold / 1e6,
            "grows": d["stop_reason"] != "threshold" or len(d["a_mm"]) > 1,
            "why_stopped": why_stopped(d, threshold, min_lig, opts.K_C),
        }
    )
    return CageGrowth(d, res, wd, cfg)


def write_cage_growth(growth: CageGrowth, render: bool = False) -> dict:
    """The figures of ``growth`` in its folder (``render``: also the front polylines, PyVista)
    and ``cage_growth.json`` (atomically): the record with ``image`` and ``plots``."""
    from workbench.storage import atomic_write_text

    d, cfg = growth.record, growth.cfg
    if render:
        from workbench.mesh.cage import crack_frame, wall_range_along_corner

        fr = crack_frame(cfg.cage, cfg.cracks[0])
        mid = 0.5 * sum(wall_range_along_corner(cfg.cage, fr))
        d["image"] = str(
            render_fronts(
                growth.result, growth.workdir / "fronts.png", (fr.origin + mid * fr.radial) * 1e-3
            )
        )
    d["plots"] = [str(p) for p in plot_cage_growth(d, growth.workdir)]
    atomic_write_text(growth.workdir / "cage_growth.json", json.dumps(d, indent=1))
    return d


def render_fronts(res, path: Path, mouth=None) -> Path:
    """The crack path, rendered off-screen with PyVista (``pv.Plotter(off_screen=True)``).

    Left: the front polylines of every step seen along the initial crack normal e2
    (the crack plane faces the camera), e1 up. Right: the path seen along the front
    (the initial tangent e3): each front is nearly a point there, so the kinks show;
    ``mouth`` (3,) m, if given, starts the path. Blue = the initial front, red = the last.
    """
    import numpy as np
    import pyvista as pv

    fronts = [s.front * 1e3 for s in res.steps]
    e1 = res.steps[0].e1.mean(axis=0)
    e2 = res.steps[0].e2.mean(axis=0)
    e3 = np.cross(e1, e2)
    pl = pv.Plotter(off_screen=True, window_size=(1400, 650), shape=(1, 2))
    n = len(fronts)
    centre = np.concatenate(fronts).mean(axis=0)
    mids = [f[len(f) // 2] for f in fronts]
    if mouth is not None:
        mids = [np.asarray(mouth) * 1e3, *mids]
    for view, (normal, title) in enumerate(
        ((e2, "fronts seen along the crack normal (mm)"), (e3, "path seen along the front (mm)"))
    ):
        pl.subplot(0, view)
        for k, pts in enumerate(fronts):
            c = k / max(n - 1, 1)
            pl.add_mesh(pv.lines_from_points(pts), color=(c, 0.2, 1 - c), line_width=5)
        if view == 1 and len(mids) > 1:
            pl.add_mesh(pv.lines_from_points(np.array(mids)), color="black", line_width=2)
        pl.add_text(title, font_size=10)
        pl.show_bounds(xtitle="x (mm)", ytitle="y (mm)", ztitle="z (mm)", font_size=8)
        pl.camera.focal_point = centre
        pl.camera.position = centre + 10.0 * normal / np.linalg.norm(normal)
        pl.camera.up = e1 / np.linalg.norm(e1) if view == 0 else e2 / np.linalg.norm(e2)
        pl.enable_parallel_projection()
        pl.reset_camera()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    pl.screenshot(str(path))
    pl.close()
    return path


def plot_cage_growth(d: dict, folder: Path) -> list[Path]:
    """Y(a) beside Tada's edge-strip tension and bending factors and 1.1215, and a(N), as PNGs in ``folder``."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    a = d["a_mm"]
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(a, d["Y_fe"], "o-", label="FE (interaction integral), K_I / (sigma_ref sqrt(pi a))")
    ax.plot(a, d["Y_tada_tension"], "--", label="Tada edge strip, tension")
    ax.plot(a, d["Y_tada_bending"], ":", label="Tada edge strip, bending")
    ax.axhline(d["Y_paper"], color="k", lw=0.8, label="paper, 1.1215")
    ax.set_xlabel("crack depth a (mm)")
    ax.set_ylabel("Y(a)")
    ax.set_yscale("log")
    ax.legend(fontsize=7)
    p1 = folder / "Y_a.png"
    fig.tight_layout()
    fig.savefig(p1, dpi=120)
    plt.close(fig)
    fig, ax = plt.subplots(figsize=(6, 4))
    ax.plot(d["cycles"], a, "o-", label=f"FE growth ({d.get('load_source', 'static')} loads)")
    ax.set_xlabel("cycles N")
    ax.set_ylabel("crack depth a (mm)")
    ax.set_title(f"paper-form life {d['life_paper_form_cycles']:.3g} cycles", fontsize=9)
    ax.legend(fontsize=7)
    p2 = folder / "a_N.png"
    fig.tight_layout()
    fig.savefig(p2, dpi=120)
    plt.close(fig)
    return [p1, p2]
