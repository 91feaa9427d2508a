"""Crack-growth life under a counted cycle spectrum repeated as blocks (block loading).

The spectrum (``contracts.CycleSpectrum``, rainflow cycles of the signed opening
stress over one block of service) is applied block after block, without load-
sequence effects (no retardation: linear summation of the Paris increments of
the cycles, as in NASGRO's non-interaction option and Schijve, Fatigue of
Structures and Materials, 2nd ed. 2009, sec. 11.3):

    da/dB (a) = sum_i n_i C (Y(a) dsigma_i sqrt(pi a))^m  [dK_i(a) >= dK_th]

    B = integral_{a0}^{a_c} da / (da/dB),          N = B * sum_i n_i

with the threshold applied *per cycle* (a cycle below dK_th does not grow the
crack at that size; it starts to once the crack has grown enough). dsigma_i is
the cycle's range, its compressive part dropped unless ``include_compression``
(``life.stress_range``). The critical size is the smallest of the toughness size
of the block's largest peak (K_max = K_C), the ligament and the net-section-yield
size, as in ``life.crack_growth_life``. B is integrated in u = ln a by adaptive
Gauss-Kronrod quadrature with the threshold crossing sizes as break points.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import integrate

from workbench.errors import ConfigError
from workbench.fracture.checks import critical_size
from workbench.fracture.geometry import ConstantY, TabulatedY, finite_positive, nominal_K
from workbench.fracture.life_result import LifeResult
from workbench.fracture.materials import FractureMaterial, get_material


def effective_ranges(spectrum, include_compression: bool = False) -> np.ndarray:
    """Δσ_i of each cycle (Pa): the full range, or without its compressive part
    (Δσ = max(σ_max, 0) - max(σ_min, 0): a closed crack does not grow; ``life.stress_range``)."""
    if include_compression:
        return np.asarray(spectrum.ranges_pa, dtype=float).copy()
    return np.maximum(spectrum.maxima_pa, 0.0) - np.maximum(spectrum.minima_pa, 0.0)


def growth_per_block(
    a: float, d_sigma, counts, C: float, m: float, Y: float, dK_th: float = 0.0
) -> float:
    """da/dB = Σ n_i C (Y Δσ_i √(πa))^m over the cycles with ΔK_i >= ΔK_th (m per block)."""
    dK = nominal_K(1.0, a, Y) * np.asarray(d_sigma, dtype=float)
    return float(np.sum(np.asarray(counts) * C * dK**m * (dK >= dK_th)))


def block_loading_life(
    spectrum,
    a0: float,
    material="brass",
    geometry=None,
    ligament: float | None = None,
    include_compression: bool = False,
    apply_threshold: bool = True,
    yield_strength: float | None = None,
    rtol: float = 1e-9,
) -> LifeResult:
    """Life (cycles, blocks) of a crack of size a0 (m) under ``spectrum`` repeated as blocks.

    ``material``: a ``FractureMaterial`` or a library name; ``geometry``: a geometry factor
    (``life.ConstantY`` / ``EdgeCrackStripY`` / ``TabulatedY``; None: the paper's 1.1215);
    ``ligament`` (m): the beam the crack runs through, a critical-size bound;
    ``yield_strength`` (Pa): adds the net-section-yield bound. See the module docstring
    for the equations. ``cycles`` = blocks x cycles per block (inf when every cycle stays
    below the threshold somewhere on [a0, a_c]); ``cycles_paris`` = the same without
    threshold. The service time is ``blocks * spectrum.block_s`` (``service_life_s``).
    """
    mat = material if isinstance(material, FractureMaterial) else get_material(material)
    a0 = finite_positive("a0", a0)
    geometry = ConstantY() if geometry is None else geometry
    if isinstance(geometry, (int, float)):
        geometry = ConstantY(float(geometry))
    counts = np.asarray(spectrum.counts, dtype=float)
    if counts.size == 0 or spectrum.n_cycles <= 0:
        raise ConfigError("spectrum", "no cycles", "a counted spectrum with at least one cycle")
    if np.any(counts < 0) or not np.all(np.isfinite(spectrum.ranges_pa)):
        raise ConfigError(
            "spectrum", "negative counts or non-finite ranges", "finite ranges, counts >= 0"
        )
    sigma_max = float(np.max(spectrum.maxima_pa))
    sigma_min = float(np.min(spectrum.minima_pa))
    if sigma_max <= 0:
        raise ConfigError(
            "spectrum", f"largest peak {sigma_max} Pa", "a tensile peak to grow a crack"
        )
    if ligament is not None:
        ligament = finite_positive("ligament", ligament)
        if a0 >= ligament:
            raise ConfigError(
                "a0", a0, f"must be smaller than the ligament {ligament * 1e3:.6g} mm"
            )
    if yield_strength is not None:
        yield_strength = finite_positive("yield_strength", yield_strength)
        if sigma_max >= yield_strength:
            raise ConfigError(
                "spectrum",
                f"largest peak {sigma_max} Pa",
                f"below the yield strength {yield_strength} Pa",
            )

    # critical size of the block's largest peak
    a_c, governed, a_ct, a_ns = critical_size(
        mat, sigma_max, geometry, a0, ligament, yield_strength
    )
    if a0 >= a_c:
        raise ConfigError(
            "a0", a0, f"must be smaller than the critical size {a_c * 1e3:.6g} mm ({governed})"
        )

    d_sigma = effective_ranges(spectrum, include_compression)
    keep = d_sigma > 0
    d_sigma, n = d_sigma[keep], counts[keep]
    if d_sigma.size == 0:
        raise ConfigError("spectrum", "no tensile range", "at least one cycle with a tensile range")
    C, m = mat.paris.C_si, mat.paris.m
    th = mat.delta_K_th if apply_threshold else 0.0

    def rate(a, dk_th):
        return growth_per_block(a, d_sigma, n, C, m, geometry(a), dk_th)

    u0, u1 = math.log(a0), math.log(a_c)
    pts = [math.log(x) for x in getattr(geometry, "nodes", ()) if a0 < x < a_c]
    blocks_paris = integrate.quad(
        lambda u: math.exp(u) / rate(math.exp(u), 0.0),
        u0,
        u1,
        points=pts or None,
        epsrel=rtol,
        epsabs=0.0,
        limit=500,
    )[0]
    notes = []
    grid = np.geomspace(a0, a_c, 400)
    arrested = th > 0 and any(rate(a, th) == 0.0 for a in grid)
    if arrested:
        blocks = math.inf
        notes.append(
            "every cycle of the block is below the threshold somewhere on [a0, a_c]: no growth"
        )
    else:
        th_pts = list(pts)
        if th > 0 and isinstance(geometry, ConstantY):
            # a_th,i = (dK_th / (Y dsigma_i))^2 / pi: cycle i starts to grow the crack
            a_th = (th / (geometry.value * d_sigma)) ** 2 / math.pi
            th_pts += [math.log(x) for x in a_th if a0 < x < a_c]
        blocks = integrate.quad(
            lambda u: math.exp(u) / rate(math.exp(u), th),
            u0,
            u1,
            points=sorted(set(th_pts)) or None,
            epsrel=rtol,
            epsabs=0.0,
            limit=1000,
        )[0]
        if th > 0:
            below = float(np.sum(n[nominal_K(1.0, a0, geometry(a0)) * d_sigma < th]))
            if below > 0:
                notes.append(
                    f"{below:g} of {float(n.sum()):g} cycles per block below the threshold at a0"
                )
    if mat.delta_K_th > 0 and apply_threshold:
        notes.append(
            f"threshold measured at R = {mat.delta_K_th_R:g}, applied to every cycle's R without correction"
        )
    if isinstance(geometry, TabulatedY) and (a0 < geometry.a[0] or a_c > geometry.a[-1]):
        notes.append(f"Y(a) extrapolated ({geometry.extrapolate}) outside its table")
    per_block = float(spectrum.n_cycles)
    notes.append(f"block of {spectrum.block_s:.6g} s, {per_block:g} cycles ({spectrum.source})")
    i_big = int(np.argmax(d_sigma))
    big_max = float(spectrum.maxima_pa[keep][i_big])
    big_min = float(spectrum.minima_pa[keep][i_big])
    Y0 = geometry(a0)
    return LifeResult(
        cycles=blocks * per_block,
        cycles_paris=blocks_paris * per_block,
        propagates=not arrested,
        a0=a0,
        a_critical=a_c,
        governed_by=governed,
        a_c_toughness=a_ct,
        ligament=ligament,
        a_net_section=a_ns,
        sigma_max=sigma_max,
        sigma_min=sigma_min,
        delta_sigma=float(d_sigma[i_big]),
        R=big_min / big_max if big_max > 0 else 0.0,
        delta_K_initial=nominal_K(float(d_sigma[i_big]), a0, Y0),
        K_max_initial=nominal_K(sigma_max, a0, Y0),
        delta_K_th=mat.delta_K_th,
        geometry=geometry.describe(),
        method="block_loading",
        material=mat.name,
        paris=mat.paris,
        blocks=blocks,
        cycles_per_block=per_block,
        notes=notes,
    )


def service_life_s(result: LifeResult, spectrum) -> float:
    """Service time to failure (s): blocks x the duration of one counted block."""
    if result.blocks is None:
        raise ConfigError("result", result.method, "a block-loading life (with blocks)")
    return float(result.blocks) * float(spectrum.block_s)
