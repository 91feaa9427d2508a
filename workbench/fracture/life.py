"""Fatigue-crack-growth life: the assessment of one crack under a cycle, a block or a config.

Everything here is SI: crack sizes in m, stresses in Pa, K in Pa·√m, C in
m/cycle/(Pa·√m)^m (``ParisLaw.C_si``). Conversions from mm / MPa happen in
the CLI and in :func:`life_mm_mpa` only.

The concepts live in their own modules, re-exported here under the names they always had:

* ``geometry``: Y(a) of K = Y(a) σ √(πa) (constant, Tada's edge-crack strips, a table)
* ``paris``:    the Paris law integrated in closed form and numerically; Tanaka's ΔK_eq, MTS
* ``cycles``:   load ratio, the range that grows a crack, rainflow counting
* ``checks``:   the critical size (toughness, ligament, net-section yield), the ligament
* ``life_result``: ``LifeResult``, the outcome of every life below (and of ``spectrum_life``)
* this module:  ``crack_growth_life`` (constant amplitude), ``history_life``
  (a repeated stress history, by ``spectrum_life.block_loading_life``); and
  ``life_for_config`` (a case config and its ``CrackLoading``): the one way from a study
  case to a life.

Equations (sources in each docstring; summary in docs/theory/life.md):

* K = Y(a) σ √(πa)                                (Irwin; Y = geometry factor)
* a_c = (1/π) (K_C / (Y σ_max))²                  (Yang et al. 2025, eq. for a_C)
* N = [a0^(1-m/2) - a_c^(1-m/2)] / [C (Y Δσ √π)^m (m/2 - 1)],  m ≠ 2
  N = ln(a_c / a0) / [C (Y Δσ √π)²],                            m = 2
                                                  (Yang et al. 2025, closed form)
* N = ∫ da / (C (Y(a) Δσ √(πa))^m), integrated in ln a by adaptive quadrature
* ΔK_eq = (ΔK_I⁴ + 8 ΔK_II⁴ + 8 ΔK_III⁴/(1-ν))^¼   (Tanaka 1974)
* θ_0 = 2 atan[(K_I - √(K_I² + 8 K_II²)) / (4 K_II)]  (Erdogan & Sih 1963)
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from workbench.contracts import CrackLoading, CycleSpectrum
from workbench.errors import ConfigError
from workbench.fracture.checks import (
    crack_ligament,
    critical_crack_size,
    critical_crack_size_varying,
    critical_size,
    net_section_yield_size,
)
from workbench.fracture.cycles import load_ratio, rainflow_cycles, stress_range
from workbench.fracture.geometry import (
    GEOMETRY_FACTORS,
    PAPER_EDGE_FACTOR,
    ConstantY,
    EdgeCrackStripY,
    GeometryFactor,
    TabulatedY,
    as_geometry,
    edge_crack_strip_bending,
    edge_crack_strip_tension,
    finite_positive,
    make_geometry_factor,
    nominal_K,
)
from workbench.fracture.life_result import LifeResult
from workbench.fracture.materials import FractureMaterial, ParisLaw, get_material
from workbench.fracture.paris import (
    mts_equivalent_K,
    mts_kink_angle,
    paris_life_closed_form,
    paris_life_numeric,
    tanaka_equivalent_delta_K,
)
from workbench.fracture.spectrum_life import block_loading_life

__all__ = [
    "GEOMETRY_FACTORS",
    "PAPER_EDGE_FACTOR",
    "ConfigLife",
    "ConstantY",
    "EdgeCrackStripY",
    "GeometryFactor",
    "LifeResult",
    "ParisLaw",
    "TabulatedY",
    "crack_growth_life",
    "crack_ligament",
    "critical_crack_size",
    "critical_crack_size_varying",
    "edge_crack_strip_bending",
    "edge_crack_strip_tension",
    "fe_equivalent_delta_K",
    "fe_geometry_factor",
    "history_life",
    "life_for_config",
    "life_mm_mpa",
    "load_ratio",
    "make_geometry_factor",
    "mts_equivalent_K",
    "mts_kink_angle",
    "net_section_yield_size",
    "paper_form_life",
    "paris_life_closed_form",
    "paris_life_numeric",
    "rainflow_cycles",
    "nominal_K",
    "stress_range",
    "tanaka_equivalent_delta_K",
]


def _resolve_material(material) -> FractureMaterial:
    if isinstance(material, FractureMaterial):
        return material
    return get_material(material)


def crack_growth_life(
    a0: float,
    sigma_max: float,
    sigma_min: float | None = None,
    R: float | None = None,
    material="brass",
    geometry=None,
    ligament: float | None = None,
    yield_strength: float | None = None,
    include_compression: bool = False,
    method: str = "auto",
    apply_threshold: bool = True,
) -> LifeResult:
    """Life of a crack of size a0 (m) under a constant-amplitude stress cycle (Pa).

    Δσ and R come from (σ_max, σ_min) or (σ_max, R); neither given means R = 0
    (the paper's Δσ = σ_max). The critical size is the smallest of the
    toughness size (K_max = K_C), the ligament (beam thickness, if given) and
    the net-section-yield size (if a yield strength is given). Below the
    threshold (ΔK(a0) < ΔK_th) the crack does not grow: ``propagates = False``
    and ``cycles = inf`` (``cycles_paris`` still gives the Paris value).
    ``method``: "closed_form" (constant Y only), "numeric" or "auto".
    """
    mat = _resolve_material(material)
    a0 = finite_positive("a0", a0)
    sigma_max = finite_positive("sigma_max", sigma_max)
    if sigma_min is not None and R is not None:
        raise ConfigError("R", R, "give either sigma_min or R, not both")
    if R is not None:
        if not (math.isfinite(R) and R < 1):
            raise ConfigError("R", R, "the load ratio must be finite and below 1")
        sigma_min = R * sigma_max
    if sigma_min is None:
        sigma_min = 0.0
    if not math.isfinite(sigma_min) or sigma_min >= sigma_max:
        raise ConfigError(
            "sigma_min", sigma_min, f"must be finite and below sigma_max = {sigma_max}"
        )
    if ligament is not None:
        ligament = finite_positive("ligament", ligament)
        if a0 >= ligament:
            raise ConfigError(
                "a0",
                a0,
                f"must be smaller than the ligament (beam thickness) {ligament:.6g} m = {ligament * 1e3:.6g} mm",
            )
    if yield_strength is not None:
        yield_strength = finite_positive("yield_strength", yield_strength)
        if sigma_max >= yield_strength:
            raise ConfigError(
                "sigma_max",
                sigma_max,
                f"reaches the yield strength {yield_strength} Pa: gross yield, LEFM does not apply",
            )
    if method not in ("auto", "closed_form", "numeric"):
        raise ConfigError("method", method, "must be auto, closed_form or numeric")
    geometry = as_geometry(geometry)
    notes = []

    d_sigma = stress_range(sigma_max, sigma_min, include_compression)
    Rv = load_ratio(sigma_max, sigma_min)
    a_c, governed, a_ct, a_ns = critical_size(
        mat, sigma_max, geometry, a0, ligament, yield_strength
    )
    if a0 >= a_c:
        raise ConfigError(
            "a0",
            a0,
            f"must be smaller than the critical size a_c = {a_c:.6g} m = {a_c * 1e3:.6g} mm (governed by {governed})",
        )
    if governed == "ligament" and a_ct > 10 * ligament:
        notes.append(
            f"toughness alone would allow a_c = {a_ct * 1e3:.4g} mm, far beyond the {ligament * 1e3:g} mm ligament"
        )
    Y0 = geometry(a0)
    dK0 = nominal_K(d_sigma, a0, Y0)
    Kmax0 = nominal_K(sigma_max, a0, Y0)

    use_closed = method == "closed_form" or (method == "auto" and isinstance(geometry, ConstantY))
    if use_closed and not isinstance(geometry, ConstantY):
        raise ConfigError("method", method, "the closed form needs a constant geometry factor")
    if use_closed:
        n_paris = paris_life_closed_form(
            a0, a_c, d_sigma, mat.paris.C_si, mat.paris.m, geometry.value
        )
        used = "closed_form"
    else:
        n_paris = paris_life_numeric(a0, a_c, d_sigma, mat.paris, geometry)
        used = "numeric"
    if isinstance(geometry, TabulatedY) and (a0 < geometry.a[0] or a_c > geometry.a[-1]):
        notes.append(f"Y(a) extrapolated ({geometry.extrapolate}) outside its table")

    propagates = True
    if apply_threshold and dK0 < mat.delta_K_th:
        propagates = False
        notes.append(
            f"dK(a0) = {dK0 / 1e6:.4g} MPa*sqrt(m) below the threshold {mat.delta_K_th / 1e6:.4g}: no growth"
        )
    elif apply_threshold and not isinstance(geometry, ConstantY):
        grid = np.geomspace(a0, a_c, 200)
        if any(nominal_K(d_sigma, a, geometry(a)) < mat.delta_K_th for a in grid):
            propagates = False
            notes.append("dK falls below the threshold before a_c: the crack arrests")
    if mat.delta_K_th > 0 and abs(Rv - mat.delta_K_th_R) > 1e-9:
        notes.append(
            f"threshold measured at R = {mat.delta_K_th_R:g}, applied at R = {Rv:.3g} without correction"
        )
    return LifeResult(
        cycles=n_paris if propagates else math.inf,
        cycles_paris=n_paris,
        propagates=propagates,
        a0=a0,
        a_critical=a_c,
        governed_by=governed,
        a_c_toughness=a_ct,
        ligament=ligament,
        a_net_section=a_ns,
        sigma_max=sigma_max,
        sigma_min=sigma_min,
        delta_sigma=d_sigma,
        R=Rv,
        delta_K_initial=dK0,
        K_max_initial=Kmax0,
        delta_K_th=mat.delta_K_th,
        geometry=geometry.describe(),
        method=used,
        material=mat.name,
        paris=mat.paris,
        notes=notes,
    )


def history_life(
    history: Sequence[float],
    a0: float,
    material="brass",
    geometry=None,
    ligament: float | None = None,
    yield_strength: float | None = None,
    include_compression: bool = False,
    apply_threshold: bool = True,
    rtol: float = 1e-8,
) -> LifeResult:
    """Life under a repeated block of a variable stress history (Pa): the history is rainflow
    counted (ASTM E1049-85, :func:`rainflow_cycles`) and its cycles go to
    ``workbench.fracture.spectrum_life.block_loading_life`` (the one block-loading life)."""
    counted = rainflow_cycles(history)
    h = np.asarray(history, float).ravel()
    if counted.n_cycles == 0 or float(h.max()) <= 0:
        raise ConfigError(
            "history", f"max {float(h.max())}", "the history has no tensile cycle to grow a crack"
        )
    return block_loading_life(
        counted,
        a0,
        material=material,
        geometry=geometry,
        ligament=ligament,
        yield_strength=yield_strength,
        include_compression=include_compression,
        apply_threshold=apply_threshold,
        rtol=rtol,
    )


def life_mm_mpa(
    a0_mm: float,
    sigma_max_mpa: float,
    sigma_min_mpa: float | None = None,
    R: float | None = None,
    ligament_mm: float | None = None,
    yield_strength_mpa: float | None = None,
    **kw,
) -> LifeResult:
    """:func:`crack_growth_life` with mm / MPa inputs (the one conversion at the edge)."""

    def conv(v, s):
        return None if v is None else v * s

    return crack_growth_life(
        a0=finite_positive("a0_mm", a0_mm) * 1e-3,
        sigma_max=finite_positive("sigma_max_mpa", sigma_max_mpa) * 1e6,
        sigma_min=conv(sigma_min_mpa, 1e6),
        R=R,
        ligament=conv(ligament_mm, 1e-3),
        yield_strength=conv(yield_strength_mpa, 1e6),
        **kw,
    )


# --------------------------------------------------------------------------- a case config's life


BLOCK_LOADING = "block_loading (workbench.fracture.spectrum_life.block_loading_life)"


@dataclass
class ConfigLife:
    """The life of a case: the governing life under the config's fracture options, and beside it
    the paper's own form of it (so that the comparison with the paper's tables isolates σ).

    ``path`` says how the loading became a life: ``"constant_amplitude"`` (one cycle σ_ref,
    R = fracture.load_ratio) or ``BLOCK_LOADING`` (the loading's cycles as a repeated block).
    """

    life: LifeResult
    paper_form: LifeResult | None
    paper_form_note: str
    ligament_m: float
    path: str


def paper_form_life(a0: float, sigma_ref: float, material) -> LifeResult:
    """The paper's form of the life: Δσ = σ_ref, R = 0, constant f = 1.1215, a_c from K_C alone
    (no ligament, no net section), no threshold (Yang et al. 2025, section 2.3.4)."""
    return crack_growth_life(
        a0,
        sigma_ref,
        material=material,
        geometry=ConstantY(PAPER_EDGE_FACTOR),
        ligament=None,
        apply_threshold=False,
    )


def geometry_of_config(cfg, y_table: TabulatedY | None = None, crack_index: int = 0):
    """The geometry factor Y(a) of ``cfg.fracture`` (``geometry_factor`` and its value, table
    or the beam ligament as the strip width) for crack ``crack_index``."""
    opts = cfg.fracture
    if opts.geometry_factor == "tabulated":
        return y_table or TabulatedY(
            tuple(d * 1e-3 for d in opts.geometry_factor_table_depths_mm),
            tuple(opts.geometry_factor_table_Y),
        )
    return make_geometry_factor(
        opts.geometry_factor,
        value=opts.geometry_factor_value,
        width=crack_ligament(cfg, crack_index),
    )


def life_for_config(
    cfg,
    loading: CrackLoading,
    y_table: TabulatedY | None = None,
    crack_index: int = 0,
    k_loading=None,
    fe_geometry: GeometryFactor | None = None,
) -> ConfigLife:
    """Life of crack ``crack_index`` of a WorkbenchConfig under its ``fracture`` options and its
    ``CrackLoading``: the one way from a case to a life.

    ``cfg.fracture`` gives the material, the geometry factor (``geometry_factor`` and, for
    "constant", ``geometry_factor_value``; for "tabulated", the config's table
    ``geometry_factor_table_depths_mm`` / ``_Y``, or ``y_table`` given here, e.g.
    ``TabulatedY.from_fe`` of the crack-depth study), whether the ligament and net-section
    yield bound a_c (``check_ligament``, ``check_net_section``, ``yield_strength_mpa``),
    ``include_compression`` and ``apply_threshold``. The loading gives σ_ref and, when it
    carries ``cycles``, the block of cycles (block loading); without cycles the loading is
    one cycle σ_ref with R = ``fracture.load_ratio``.

    ``k_loading`` (a ``post.k_loading.KLoading``: the FE K history's loading): the governing
    life is then :func:`K_block_life` (``K_source = "fe"``, the path ``K_BLOCK_LOADING``) of
    its rainflow ΔK spectrum when the loading carries cycles (``study.stress_cycle =
    "rainflow"``), else of one cycle R K_max -> K_max per revolution (R =
    ``fracture.load_ratio``; ``"zero_to_max"``); the stress-based paths above are for the static chain and a
    loading without a K history. The paper's form (f = 1.1215 on σ_ref) is always beside it,
    labelled ``K_source = "paper_form"``.

    ``fe_geometry``: the FE geometry factor Y(a) of the growth stage
    (``growth.geometry_factor_of_path`` of ``workbench grow cage``'s path): with ``k_loading``
    the K-based life carries the FE K from a0 to a by its shape instead of the configured
    factor's (the paper's constant f = 1.1215 then stays only in the ``paper_form`` column).
    """
    opts = cfg.fracture
    opts.validate("fracture", table_given=y_table is not None)
    mat = get_material(opts.material)
    a0 = cfg.cracks[crack_index].depth_mm * 1e-3
    lig = crack_ligament(cfg, crack_index)
    geometry = geometry_of_config(cfg, y_table, crack_index)
    ys = None
    if opts.check_net_section:
        ys = (
            opts.yield_strength_mpa * 1e6
            if opts.yield_strength_mpa is not None
            else mat.yield_strength
        )
        if ys is None:
            raise ConfigError(
                "fracture.yield_strength_mpa", None, f"material {mat.name!r} has no yield strength"
            )
    kw = dict(
        material=mat,
        geometry=geometry,
        ligament=lig if opts.check_ligament else None,
        yield_strength=ys,
        include_compression=opts.include_compression,
        apply_threshold=opts.apply_threshold,
    )
    sigma_ref = finite_positive("loading.sigma_ref_pa", loading.sigma_ref_pa)
    if k_loading is not None:
        mix = mode_mix_ratio(
            k_loading.K_max_pa,
            k_loading.K_II_at_max_pa,
            k_loading.K_III_at_max_pa,
            cfg.cage_material.poisson_ratio,
        )
        # study.stress_cycle: "rainflow" -> the rainflow ΔK spectrum of K_I(t); "zero_to_max"
        # (no stress cycles in the loading) -> one cycle R K_max -> K_max per revolution
        if loading.cycles is None:
            spectrum = k_loading.per_revolution_spectrum(opts.load_ratio)
        else:
            spectrum = k_loading.spectrum
        if fe_geometry is not None:
            kw = {**kw, "geometry": as_geometry(fe_geometry)}
        life = K_block_life(spectrum, a0, k_loading.K_max_stat_pa, mode_mix=mix, **kw)
        if fe_geometry is not None:
            life.notes.append("Y(a): the FE geometry factor of the growth stage (fe_geometry)")
        path = K_BLOCK_LOADING
    elif loading.cycles is not None:
        life, path = block_loading_life(loading.cycles, a0, **kw), BLOCK_LOADING
    else:
        life = crack_growth_life(a0, sigma_ref, R=opts.load_ratio, **kw)
        path = "constant_amplitude"
    try:
        paper, note = paper_form_life(a0, sigma_ref, mat), ""
        paper.K_source = "paper_form"
        paper.K_max = nominal_K(sigma_ref, a0, PAPER_EDGE_FACTOR)
        paper.hours = _hours_one_cycle_per_revolution(cfg, paper.cycles)
    except ConfigError as err:  # e.g. a0 beyond the toughness size: the governing life stands
        paper, note = None, str(err)
    if life.hours is None and life.K_source != "fe":
        life.hours = _hours_one_cycle_per_revolution(cfg, life.cycles)
    return ConfigLife(life, paper, note, lig, path)


def _hours_one_cycle_per_revolution(cfg, cycles: float) -> float | None:
    """Hours of operation for a life counted as one load cycle per cage revolution (the
    paper's σmax is one per revolution) at the epicyclic cage speed
    (``dynamics.frequencies.epicyclic_speeds``: pure rolling, both rings' speeds)."""
    from workbench.dynamics.frequencies import epicyclic_speeds

    if not math.isfinite(cycles):
        return None
    b, op = cfg.bearing, cfg.operating
    n_c = abs(
        epicyclic_speeds(
            op.inner_speed_rpm, op.outer_speed_rpm, b.roller_diameter_mm, b.pitch_diameter_mm
        )[0]
    )  # r/min (the formula is linear in the speeds)
    return cycles / (n_c * 60.0) if n_c > 0 else None


K_BLOCK_LOADING = "K_block_loading (workbench.fracture.life.K_block_life)"


def mode_mix_ratio(K_I, K_II, K_III, nu: float) -> float:
    """ΔK_eq / ΔK_I of Tanaka's equivalent ΔK at the revolution peaks (median over them):
    (K_I^4 + 8 K_II^4 + 8 K_III^4 / (1 - nu))^(1/4) / K_I (Tanaka 1974), 1 for pure mode I.
    The life scales every ΔK_I of the spectrum by it (the mode mix of the peak stands for the
    whole cycle: the statement of the K-based life)."""
    K1 = np.abs(np.asarray(K_I, dtype=float))
    ok = K1 > 0
    if not ok.any():
        return 1.0
    eq = np.array(
        [
            tanaka_equivalent_delta_K(a, abs(b), abs(c), nu)
            for a, b, c in zip(K1[ok], np.asarray(K_II)[ok], np.asarray(K_III)[ok], strict=True)
        ]
    )
    return float(np.median(eq / K1[ok]))


def K_block_life(
    K_spectrum: CycleSpectrum,
    a0: float,
    K_max: float,
    material="brass",
    geometry=None,
    ligament: float | None = None,
    yield_strength: float | None = None,
    include_compression: bool = False,
    apply_threshold: bool = True,
    mode_mix: float = 1.0,
    rtol: float = 1e-9,
) -> LifeResult:
    """Life under a repeated block of K cycles computed by the FE at the initial depth a0.

    ``K_spectrum``: rainflow cycles of K_I(t) (ranges and means in Pa sqrt m, the FE K at a0);
    ``K_max``: the K_I statistic the loading reports (Pa sqrt m), kept as ``K_max``;
    ``geometry``: Y(a) whose shape carries K from a0 to a: K_i(a) = K_i(a0) Y(a) sqrt(a) /
    (Y(a0) sqrt(a0)), so that ΔK at a0 is the FE's exactly; ``mode_mix``: ΔK_eq / ΔK_I
    (``mode_mix_ratio``), applied to every cycle. Equivalently the block of nominal
    stresses sigma_i = mode_mix K_i / (Y(a0) sqrt(pi a0)) under ``block_loading_life``
    (threshold, ligament, closure as there). A block whose every K_max <= 0 is closed:
    no growth (cycles inf).
    """
    a0 = finite_positive("a0", a0)
    geometry = ConstantY() if geometry is None else geometry
    if not (math.isfinite(mode_mix) and mode_mix >= 1.0 - 1e-12):
        raise ConfigError("mode_mix", mode_mix, "ΔK_eq / ΔK_I must be finite and >= 1")
    to_sigma = mode_mix / (geometry(a0) * math.sqrt(math.pi * a0))
    maxima = np.asarray(K_spectrum.maxima_pa, dtype=float)
    if maxima.size == 0 or float(maxima.max()) <= 0.0:
        raise ConfigError(
            "K spectrum",
            "every K_I maximum <= 0",
            "a tensile K_I to grow the crack (a closed crack does not grow)",
        )
    stress_block = CycleSpectrum(
        np.asarray(K_spectrum.ranges_pa, dtype=float) * to_sigma,
        np.asarray(K_spectrum.means_pa, dtype=float) * to_sigma,
        np.asarray(K_spectrum.counts, dtype=float),
        K_spectrum.block_s,
        K_spectrum.source,
    )
    life = block_loading_life(
        stress_block,
        a0,
        material=material,
        geometry=geometry,
        ligament=ligament,
        include_compression=include_compression,
        apply_threshold=apply_threshold,
        yield_strength=yield_strength,
        rtol=rtol,
    )
    life.method = "K_block_loading"
    life.K_source = "fe"
    life.K_max = float(K_max)
    if life.blocks is not None and math.isfinite(life.blocks):
        life.hours = life.blocks * float(K_spectrum.block_s) / 3600.0
    life.notes.append(
        f"K from the FE at a0 (rainflow of K_I(t)); carried to a by the shape of {geometry.describe()};"
        f" mode mix ΔK_eq/ΔK_I = {mode_mix:.4g} (Tanaka 1974); sigma fields are the nominal"
        " stresses K / (Y(a0) sqrt(pi a0))"
    )
    return life


def fe_equivalent_delta_K(K_I: float, K_II: float, K_III: float, R: float, nu: float) -> float:
    """Tanaka's ΔK_eq of the FE K at σ_max (any unit of K): ΔK_j = (1 - max(R, 0)) |K_j|
    (the compressive part of a cycle closes the crack), then :func:`tanaka_equivalent_delta_K`."""
    scale = 1.0 - max(0.0, R)
    return tanaka_equivalent_delta_K(abs(K_I) * scale, abs(K_II) * scale, abs(K_III) * scale, nu)


def fe_geometry_factor(K_I: float, sigma: float, a: float) -> float:
    """Y_FE = K_I / (σ √(πa)): the geometry factor an FE K implies (SI; K = Y σ √(πa), Irwin)."""
    return K_I / (finite_positive("sigma", sigma) * math.sqrt(math.pi * finite_positive("a", a)))
