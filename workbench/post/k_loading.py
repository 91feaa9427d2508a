"""The crack loading from K: per-revolution K_I extremes, ΔK with closure, R, a ΔK spectrum.

The dynamics records K_I, K_II, K_III along the crack front at every accepted step
(``contracts.KSteps``: the fracture stage's displacement-extrapolation functional applied
to the reduced state, ``fracture.sif.front_K_functional``). This module turns that history
into the crack loading the life needs, on the quantity the growth law takes (K, not a
stress):

* the driving series: the front maximum of K_I at each step (``front="max"``) or the front
  average (``front="mean"``); signed: K_I <= 0 is a closed crack.
* per complete cage revolution after the settle window (``statistics.revolution_extremes``):
  K_max and K_min of that series;
  ΔK = K_max - max(K_min, 0) when K_max > 0, else 0 (the closed part of a cycle does not
  grow the crack: Elber 1971; a cycle with K_max <= 0 is closed and counts nothing);
  R = K_min / K_max when both are positive, else 0.
* the statistic: the median over revolutions with its bootstrap 95 % CI (the same
  ``median_with_ci`` as the stress statistics, Efron & Tibshirani 1993).
* the spectrum: a rainflow count (ASTM E1049-85, ``cycles.rainflow_spectrum``) of the
  driving series after the settle window as a closed repeated block, in Pa sqrt m.
* the mode mix at the instant of the revolution peaks: K_II and K_III at the station and
  step of each per-revolution K_I maximum, for an equivalent ΔK (Tanaka 1974, in
  ``fracture.life``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from workbench.contracts import CycleSpectrum, KSteps
from workbench.errors import ConfigError
from workbench.post.cycles import rainflow_spectrum
from workbench.post.statistics import (
    DEFAULT_N_BOOT,
    MIN_REVOLUTIONS,
    median_with_ci,
    revolution_extremes,
)

FRONT_MEASURES = ("max", "mean")


def closed_delta_K(K_max, K_min):
    """ΔK with closure (any unit of K): K_max - max(K_min, 0) where K_max > 0, else 0.

    A cycle whose maximum is <= 0 never opens the crack and does not grow it; the
    compressive part of a cycle that opens it does not count (Elber 1971, crack closure;
    the same rule as ``fracture.spectrum_life.effective_ranges`` for stresses)."""
    K_max = np.asarray(K_max, dtype=float)
    K_min = np.asarray(K_min, dtype=float)
    return np.where(K_max > 0.0, K_max - np.maximum(K_min, 0.0), 0.0)


def load_ratio_closed(K_max, K_min):
    """R = K_min / K_max where both are positive, else 0 (a closed minimum is R = 0)."""
    K_max = np.asarray(K_max, dtype=float)
    K_min = np.asarray(K_min, dtype=float)
    ok = (K_max > 0.0) & (K_min > 0.0)
    return np.where(ok, K_min / np.where(ok, K_max, 1.0), 0.0)


@dataclass
class KLoading:
    """The K-based crack loading of one run (SI: Pa sqrt m, s).

    front                "max" or "mean": which front series drives the statistics
    K_max_pa, K_min_pa   (nr,) per-revolution extremes of that series (signed)
    t_of_max_s           (nr,) the instant of each K_max
    delta_K_pa, R        (nr,) per revolution, with closure
    n_closed             revolutions whose K_max <= 0 (closed: no growth)
    K_max_stat_pa, K_max_ci95_pa   median over revolutions of K_max, its bootstrap 95 % CI
    delta_K_stat_pa, delta_K_ci95_pa  the same of ΔK
    R_stat               median of R
    K_mean_front_max_stat_pa  the median of the per-revolution maxima of the front average
    K_II_at_max_pa, K_III_at_max_pa (nr,) K_II, K_III at the station and step of each K_max
    spectrum             rainflow ΔK spectrum (CycleSpectrum in Pa sqrt m)
    settle_s, n_revolutions
    """

    front: str
    K_max_pa: np.ndarray
    K_min_pa: np.ndarray
    t_of_max_s: np.ndarray
    delta_K_pa: np.ndarray
    R: np.ndarray
    n_closed: int
    K_max_stat_pa: float
    K_max_ci95_pa: tuple[float, float]
    delta_K_stat_pa: float
    delta_K_ci95_pa: tuple[float, float]
    R_stat: float
    K_mean_front_max_stat_pa: float
    K_II_at_max_pa: np.ndarray
    K_III_at_max_pa: np.ndarray
    spectrum: CycleSpectrum
    settle_s: float
    revolution_span_s: float = math.nan
    extra: dict = field(default_factory=dict)

    @property
    def n_revolutions(self) -> int:
        return int(self.K_max_pa.size)

    def per_revolution_spectrum(self, R: float = 0.0) -> CycleSpectrum:
        """One cycle per revolution from R K_max to K_max (``study.stress_cycle =
        "zero_to_max"``: the paper's form of a cycle, on K), the revolutions as the block; a
        revolution with K_max <= 0 is a closed cycle of zero range."""
        if not (math.isfinite(R) and R < 1):
            raise ConfigError("fracture.load_ratio", R, "must be a finite number below 1")
        k = np.asarray(self.K_max_pa, dtype=float)
        open_ = k > 0.0
        ranges = np.where(open_, (1.0 - R) * k, 0.0)
        means = np.where(open_, 0.5 * (1.0 + R) * k, k)
        return CycleSpectrum(
            ranges,
            means,
            np.ones_like(k),
            float(self.revolution_span_s),
            f"one cycle R = {R:g} per cage revolution to its K_I maximum (front {self.front})",
        )


def front_series(k: KSteps, front: str = "max") -> np.ndarray:
    """(ns,) the front maximum or front average of K_I at each step (Pa sqrt m)."""
    if front == "max":
        return k.K_I_front_max_pa
    if front == "mean":
        return k.K_I_front_mean_pa
    raise ConfigError("front", front, f"one of {list(FRONT_MEASURES)}")


def k_crack_loading(
    k: KSteps,
    cage_angle_rad: np.ndarray,
    settle_s: float,
    front: str = "max",
    n_boot: int = DEFAULT_N_BOOT,
    seed: int = 0,
    allow_short: bool = False,
) -> KLoading:
    """The K-based crack loading of the history ``k`` (module docstring).

    ``cage_angle_rad``: the cage angle at the same steps (``RootStressSteps.cage_angle_rad``)
    that counts the revolutions; ``settle_s``: start of the counted window. Fewer than
    ``MIN_REVOLUTIONS`` complete revolutions: an error, or with ``allow_short`` the record
    after ``settle_s`` as one block (statistic ``max_over_record``, no CI: a check of the
    chain, not a result).
    """
    t = np.asarray(k.time_s, dtype=float)
    a = np.asarray(cage_angle_rad, dtype=float)
    if a.shape != t.shape:
        raise ConfigError(
            "cage_angle_rad", a.shape, f"one angle per K step ({t.size}): the same steps"
        )
    if not np.all(np.isfinite(k.K_I_pa)):
        raise ConfigError("K_I", "non-finite values", "finite K at every recorded step")
    series = front_series(k, front)
    ext = revolution_extremes(t, series, a, settle_s)
    statistic = "median_per_revolution_max"
    mean_ext = revolution_extremes(t, k.K_I_front_mean_pa, a, settle_s)
    if ext.n_revolutions < MIN_REVOLUTIONS:
        if not allow_short:
            raise ConfigError(
                "duration_s",
                f"{ext.n_revolutions} complete cage revolutions after settle_s = {settle_s:.4g} s",
                f"at least {MIN_REVOLUTIONS} revolutions for a K statistic with a confidence"
                " interval",
            )
        # a check of the chain, not a statistic: the whole record after settle_s as one block
        ext = _whole_record(t, series, settle_s)
        mean_ext = _whole_record(t, k.K_I_front_mean_pa, settle_s)
        statistic = "max_over_record"
    dK = closed_delta_K(ext.max_pa, ext.min_pa)
    R = load_ratio_closed(ext.max_pa, ext.min_pa)
    if statistic == "max_over_record":
        K_stat, K_ci = float(ext.max_pa[0]), (math.nan, math.nan)
        dK_stat, dK_ci = float(dK[0]), (math.nan, math.nan)
    else:
        K_stat, K_ci = median_with_ci(ext.max_pa, n_boot, seed)
        dK_stat, dK_ci = median_with_ci(dK, n_boot, seed)
    # the mode mix at each revolution's K_I maximum: the step and the station of it
    steps_at = np.searchsorted(t, ext.t_of_max_s)
    if front == "max":
        st = np.argmax(k.K_I_pa[steps_at], axis=1)
        K2 = k.K_II_pa[steps_at, st]
        K3 = k.K_III_pa[steps_at, st]
    else:
        K2 = np.mean(k.K_II_pa[steps_at], axis=1)
        K3 = np.mean(k.K_III_pa[steps_at], axis=1)
    spectrum = rainflow_spectrum(t, series, settle_s)
    spectrum.source = spectrum.source.replace(
        "the opening stress", f"K_I (front {front}, Pa sqrt m)"
    )
    out = KLoading(
        front=front,
        K_max_pa=ext.max_pa,
        K_min_pa=ext.min_pa,
        t_of_max_s=ext.t_of_max_s,
        delta_K_pa=dK,
        R=R,
        n_closed=int(np.sum(ext.max_pa <= 0.0)),
        K_max_stat_pa=float(K_stat),
        K_max_ci95_pa=(float(K_ci[0]), float(K_ci[1])),
        delta_K_stat_pa=float(dK_stat),
        delta_K_ci95_pa=(float(dK_ci[0]), float(dK_ci[1])),
        R_stat=float(np.median(R)),
        K_mean_front_max_stat_pa=float(np.median(mean_ext.max_pa)),
        K_II_at_max_pa=np.asarray(K2, dtype=float),
        K_III_at_max_pa=np.asarray(K3, dtype=float),
        spectrum=spectrum,
        settle_s=float(settle_s),
        revolution_span_s=float(ext.t_end_s[-1] - ext.t_start_s[0]),
    )
    out.extra["statistic"] = statistic
    return out


def _whole_record(t: np.ndarray, s: np.ndarray, settle_s: float):
    """The extremes of s over t >= settle_s as one block (``RevolutionExtremes`` of one)."""
    from workbench.post.statistics import RevolutionExtremes

    keep = t >= settle_s
    tt, ss = t[keep], s[keep]
    if tt.size < 2:
        raise ConfigError("settle_s", settle_s, f"inside the record [{t[0]:.6g}, {t[-1]:.6g}) s")
    i, j = int(np.argmax(ss)), int(np.argmin(ss))
    return RevolutionExtremes(
        np.array([tt[0]]),
        np.array([tt[-1]]),
        np.array([ss[i]]),
        np.array([ss[j]]),
        np.array([tt[i]]),
        np.array([tt[j]]),
        float(settle_s),
    )


def plastic_zone_m(K_max: float, yield_strength: float) -> float:
    """Irwin's plastic-zone size r_p = (1 / 2 pi) (K_max / sigma_y)^2 (m; plane stress,
    Anderson, Fracture Mechanics, 4th ed. 2017, eq. 2.81)."""
    if not yield_strength > 0:
        raise ConfigError("yield_strength", yield_strength, "must be > 0 (Pa)")
    return (max(K_max, 0.0) / yield_strength) ** 2 / (2.0 * math.pi)


# LEFM holds where the plastic zone is small against the crack and the ligament: the ASTM
# E399 size requirement a, (W - a) >= 2.5 (K / sigma_y)^2 = 5 pi r_p (Anderson 2017, sec. 7.1.3)
LEFM_SIZE_FACTOR = 2.5


def lefm_valid(K_max: float, yield_strength: float, depth_m: float, ligament_m: float) -> bool:
    """a and the remaining ligament both >= 2.5 (K_max / sigma_y)^2 (ASTM E399)."""
    need = LEFM_SIZE_FACTOR * (max(K_max, 0.0) / yield_strength) ** 2
    return bool(depth_m >= need and (ligament_m - depth_m) >= need)


def neuber_notch(sigma_elastic: float, E: float, yield_strength: float) -> tuple[float, float]:
    """(local stress, local strain) at a notch root by Neuber's rule sigma eps = sigma_e^2 / E
    (Neuber 1961; Dowling, Mechanical Behavior of Materials, 4th ed. 2013, sec. 14.4) on an
    elastic-perfectly plastic curve at the proof stress: below sigma_y the elastic values,
    above it sigma = sigma_y and eps = sigma_e^2 / (E sigma_y). Signed as the elastic value.
    Needs no hardening law (the paper gives none); a hardening material sits between the
    elastic value and this bound."""
    s_e = float(sigma_elastic)
    if not (E > 0 and yield_strength > 0):
        raise ConfigError("E/yield_strength", (E, yield_strength), "must both be > 0 (Pa)")
    if abs(s_e) <= yield_strength:
        return s_e, s_e / E
    return math.copysign(yield_strength, s_e), math.copysign(s_e * s_e / (E * yield_strength), s_e)


def crack_loading_summary(
    k: KLoading,
    Y0: float,
    a0_m: float,
    ligament_m: float,
    yield_strength_pa: float,
    E_pa: float,
    notch_opening_pa: float | None,
    notch_opening_ci_pa: tuple[float, float] | None = None,
):
    """The public ``crack_loading`` block (``contracts.CrackLoadingSummary``) of a case.

    sigma_nominal = K_I,max / (Y(a0) sqrt(pi a0)): the nominal stress at the crack site that
    the FE K implies through the life's geometry factor (the quantity the paper's
    K = f sigma sqrt(pi a) takes); the notch-root opening stress (signed, elastic, the
    statistic of the per-step opening stress) with its Neuber bound at the proof stress;
    the plastic zone of K_max and the LEFM size check against depth and ligament.
    """
    from workbench.contracts import CrackLoadingSummary

    c = 1e-6
    K_max = k.K_max_stat_pa
    has_ys = yield_strength_pa is not None
    rp = plastic_zone_m(K_max, yield_strength_pa) if has_ys else None
    extra = {
        "statistic": k.extra.get("statistic", "median_per_revolution_max"),
        "front": k.front,
        "n_revolutions": k.n_revolutions,
        "n_closed_revolutions": k.n_closed,
        "settle_s": k.settle_s,
        "K_I_per_revolution_max_mpa_sqrt_m": [float(v) * c for v in k.K_max_pa],
        "K_I_max_per_revolution_range_mpa_sqrt_m": [
            float(np.min(k.K_max_pa)) * c,
            float(np.max(k.K_max_pa)) * c,
        ],
        "K_I_per_revolution_min_mpa_sqrt_m": [float(v) * c for v in k.K_min_pa],
        "delta_K_ci95_mpa_sqrt_m": [k.delta_K_ci95_pa[0] * c, k.delta_K_ci95_pa[1] * c],
        "K_I_front_mean_max_mpa_sqrt_m": k.K_mean_front_max_stat_pa * c,
        "K_II_at_max_mpa_sqrt_m": float(np.median(k.K_II_at_max_pa)) * c,
        "K_III_at_max_mpa_sqrt_m": float(np.median(k.K_III_at_max_pa)) * c,
        "Y_a0": float(Y0),
        "sigma_nominal_source": "K_I,max / (Y(a0) sqrt(pi a0)), Y of fracture.geometry_factor",
        "yield_strength_mpa": yield_strength_pa * c if has_ys else None,
        "spectrum_cycles": float(k.spectrum.n_cycles),
        "spectrum_block_s": float(k.spectrum.block_s),
    }
    opening = None
    if notch_opening_pa is not None and math.isfinite(notch_opening_pa) and has_ys:
        opening = notch_opening_pa * c
        s_loc, e_loc = neuber_notch(notch_opening_pa, E_pa, yield_strength_pa)
        extra["notch_root_opening_neuber_mpa"] = s_loc * c
        extra["notch_root_strain_neuber"] = e_loc
        extra["notch_root_yields"] = bool(abs(notch_opening_pa) > yield_strength_pa)
        if notch_opening_ci_pa is not None:
            extra["notch_root_opening_ci95_mpa"] = [v * c for v in notch_opening_ci_pa]
    return CrackLoadingSummary(
        K_I_max_mpa_sqrt_m=K_max * c,
        K_I_max_ci95_mpa_sqrt_m=[k.K_max_ci95_pa[0] * c, k.K_max_ci95_pa[1] * c],
        delta_K_mpa_sqrt_m=k.delta_K_stat_pa * c,
        R=k.R_stat,
        sigma_nominal_mpa=K_max / (Y0 * math.sqrt(math.pi * a0_m)) * c,
        notch_root_opening_mpa=opening,
        plastic_zone_mm=None if rp is None else rp * 1e3,
        lefm_valid=lefm_valid(K_max, yield_strength_pa, a0_m, ligament_m) if has_ys else None,
        extra=extra,
    )


# ----------------------------------------------------------------- the nominal stress at the crack site
def section_stress(
    mesh,
    element_stress: np.ndarray,
    start,
    direction,
    normal,
    length: float,
    n: int = 41,
) -> tuple[np.ndarray, np.ndarray]:
    """(x (n,), sigma_nn (n,)): the stress normal to the would-be crack plane, n . sigma . n, of an
    element stress field (m, 6 Voigt, Pa; P1: constant per element) at n points start + x
    direction, x in [0, length] (m): the through-section stress at the crack site of a body
    without the crack. Points outside the body give NaN."""
    from scipy.spatial import cKDTree

    from workbench.fe.stress import voigt_to_tensor

    if not (math.isfinite(length) and length > 0):
        raise ConfigError("length", length, "the section length must be > 0 (m)")
    d = np.asarray(direction, float) / np.linalg.norm(direction)
    nrm = np.asarray(normal, float) / np.linalg.norm(normal)
    # the section's ends sit on the surfaces: sample a hair inside them
    x = np.linspace(0.0, length, n)
    x = np.clip(x, 1e-6 * length, (1 - 1e-6) * length)
    pts = np.asarray(start, float)[None, :] + x[:, None] * d[None, :]
    P, T = mesh.points, mesh.tets
    cent = P[T].mean(axis=1)
    _, cand = cKDTree(cent).query(pts, k=min(48, len(T)))
    out = np.full(n, np.nan)
    S = voigt_to_tensor(np.asarray(element_stress, float))
    for i, (p, cs) in enumerate(zip(pts, np.atleast_2d(cand), strict=True)):
        X = P[T[cs]]  # (k, 4, 3)
        A = np.transpose(X[:, 1:] - X[:, :1], (0, 2, 1))  # (k, 3, 3)
        ok = np.abs(np.linalg.det(A)) > 0
        lam = np.full((len(cs), 3), -1.0)
        lam[ok] = np.linalg.solve(A[ok], (p - X[ok, 0])[..., None])[..., 0]
        inside = ok & (lam.min(axis=1) >= -1e-9) & (lam.sum(axis=1) <= 1 + 1e-9)
        if inside.any():
            e = cs[np.flatnonzero(inside)[0]]
            out[i] = nrm @ S[e] @ nrm
    return np.linspace(0.0, length, n), out


def linearised_section(x: np.ndarray, sigma: np.ndarray, W: float) -> tuple[float, float]:
    """(sigma_m, sigma_b): the membrane and bending parts of a through-section stress,
    sigma(x) = sigma_m + sigma_b (1 - 2 x / W), x from the cracked surface (least squares on
    the finite samples; the stress linearisation of BS 7910:2019 annex M / API 579-1 5.B)."""
    x = np.asarray(x, float)
    s = np.asarray(sigma, float)
    ok = np.isfinite(s)
    if ok.sum() < 3:
        raise ConfigError("section", f"{int(ok.sum())} samples in the body", "at least 3")
    A = np.stack([np.ones(ok.sum()), 1.0 - 2.0 * x[ok] / W], axis=1)
    (sm, sb), *_ = np.linalg.lstsq(A, s[ok], rcond=None)
    return float(sm), float(sb)
