"""Statistics of the crack-root stress history over cage revolutions.

The dynamics records the root stress at every accepted integrator step
(``contracts.RootStressSteps``). A single sample maximum of a chaotic run is not
reproducible; what is, is a statistic over many revolutions of the cage after
the settle window, with its confidence interval. The revolution is the natural
block: the pocket loads repeat (statistically) once per cage turn.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

# the revolutions are counted by the one rule the dynamics stage also uses for its peaks
from workbench.dynamics.peaks import revolution_boundaries
from workbench.errors import ConfigError

TWO_PI = 2.0 * math.pi


@dataclass
class RevolutionExtremes:
    """Per-revolution extremes of a stress history (complete revolutions after the settle time).

    t_start_s   (nr,) time the revolution starts (the cage has turned k * 2 pi since settle_s)
    t_end_s     (nr,) time it ends
    max_pa      (nr,) largest sample in [t_start, t_end)
    min_pa      (nr,) smallest sample in [t_start, t_end)
    t_of_max_s  (nr,) time of that largest sample
    t_of_min_s  (nr,) time of that smallest sample
    settle_s    the settle time the revolutions are counted from
    """

    t_start_s: np.ndarray
    t_end_s: np.ndarray
    max_pa: np.ndarray
    min_pa: np.ndarray
    t_of_max_s: np.ndarray
    t_of_min_s: np.ndarray
    settle_s: float

    @property
    def n_revolutions(self) -> int:
        return int(self.max_pa.size)

    def as_dict(self) -> dict:
        """JSON-able form (lists of floats, SI)."""
        return {
            "settle_s": float(self.settle_s),
            "n_revolutions": self.n_revolutions,
            "t_start_s": self.t_start_s.tolist(),
            "t_end_s": self.t_end_s.tolist(),
            "max_pa": self.max_pa.tolist(),
            "min_pa": self.min_pa.tolist(),
            "t_of_max_s": self.t_of_max_s.tolist(),
            "t_of_min_s": self.t_of_min_s.tolist(),
        }


def _check_history(time_s, sigma_pa, cage_angle_rad) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    t = np.asarray(time_s, dtype=float).ravel()
    s = np.asarray(sigma_pa, dtype=float).ravel()
    a = np.asarray(cage_angle_rad, dtype=float).ravel()
    if not (t.size == s.size == a.size):
        raise ConfigError(
            "time_s/sigma_pa/cage_angle_rad",
            (t.size, s.size, a.size),
            "the three series must have the same length",
        )
    if t.size < 2:
        raise ConfigError("time_s", t.size, "at least 2 samples")
    if not np.all(np.isfinite(t)) or np.any(np.diff(t) <= 0.0):
        raise ConfigError("time_s", "not strictly increasing", "strictly increasing finite times")
    if not np.all(np.isfinite(s)):
        raise ConfigError("sigma_pa", "non-finite values", "finite stresses")
    if not np.all(np.isfinite(a)):
        raise ConfigError("cage_angle_rad", "non-finite values", "finite angles")
    return t, s, a


def revolution_extremes(time_s, sigma_pa, cage_angle_rad, settle_s: float) -> RevolutionExtremes:
    """Maximum and minimum of ``sigma_pa`` in each complete cage revolution after ``settle_s``.

    Revolution k spans [t_k, t_{k+1}) with t_k from ``revolution_boundaries``; its
    extremes are taken over the recorded samples in that interval (samples at the
    integrator's accepted steps: no interpolation invents a peak). A trailing partial
    revolution is dropped. A revolution that holds no sample (steps longer than a
    revolution) is an error: the record is too coarse for per-revolution statistics.
    """
    t, s, a = _check_history(time_s, sigma_pa, cage_angle_rad)
    bounds = revolution_boundaries(t, a, float(settle_s))
    n = bounds.size - 1
    max_pa, min_pa = np.empty(n), np.empty(n)
    t_max, t_min = np.empty(n), np.empty(n)
    for k in range(n):
        lo = int(np.searchsorted(t, bounds[k], side="left"))
        hi = int(np.searchsorted(t, bounds[k + 1], side="left"))
        if hi <= lo:
            raise ConfigError(
                "time_s",
                f"no sample in revolution {k} [{bounds[k]:.6g}, {bounds[k + 1]:.6g}) s",
                "at least one sample per cage revolution",
            )
        seg = s[lo:hi]
        i_max, i_min = lo + int(np.argmax(seg)), lo + int(np.argmin(seg))
        max_pa[k], min_pa[k] = s[i_max], s[i_min]
        t_max[k], t_min[k] = t[i_max], t[i_min]
    return RevolutionExtremes(
        t_start_s=bounds[:-1].copy(),
        t_end_s=bounds[1:].copy(),
        max_pa=max_pa,
        min_pa=min_pa,
        t_of_max_s=t_max,
        t_of_min_s=t_min,
        settle_s=float(settle_s),
    )


# --------------------------------------------------------------------------------------
# Loading statistics with bootstrap confidence intervals
# --------------------------------------------------------------------------------------

EULER_GAMMA = 0.5772156649015329
MIN_REVOLUTIONS = 3  # the fewest complete revolutions a statistic with a CI is formed from
DEFAULT_N_BOOT = (
    2000  # Efron & Tibshirani (1993): ~1000 or more replications for percentile-interval endpoints
)
DEFAULT_RETURN_REVOLUTIONS = (
    1000  # N of the Gumbel return level (a parameter; about 15-30 s of service)
)
DEFAULT_QUANTILE = 0.999

STATISTICS = (
    "median_per_revolution_max",
    "median_per_revolution_min",
    "p99.9",
    "gumbel_return_level",
)


def time_weights(time_s: np.ndarray, t_lo: float, t_hi: float) -> np.ndarray:
    """The time each sample represents inside [t_lo, t_hi] (midpoint rule).

    Sample i stands for [(t_{i-1} + t_i) / 2, (t_i + t_{i+1}) / 2] clipped to the
    window, so a steady-state stress weighted this way gives the fraction of *time*
    spent below a level, not the fraction of integrator steps (an adaptive integrator
    crowds its steps into the impacts, which an unweighted quantile would over-count).
    """
    t = np.asarray(time_s, dtype=float)
    mid = 0.5 * (t[1:] + t[:-1])
    left = np.concatenate([[t[0]], mid])
    right = np.concatenate([mid, [t[-1]]])
    return np.clip(np.minimum(right, t_hi) - np.maximum(left, t_lo), 0.0, None)


def weighted_quantile(values: np.ndarray, weights: np.ndarray, q: float) -> float:
    """Inverse of the weighted empirical distribution: the smallest x with W(X <= x) >= q W."""
    order = np.argsort(values, kind="stable")
    cw = np.cumsum(np.asarray(weights, dtype=float)[order])
    i = int(np.searchsorted(cw, q * cw[-1], side="left"))
    return float(np.asarray(values)[order][min(i, order.size - 1)])


def gumbel_fit(maxima: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Maximum-likelihood Gumbel location mu and scale beta, row-wise for (..., n) samples.

    Likelihood equations of F(x) = exp(-exp(-(x - mu) / beta)) (Gumbel 1958, ch. 6;
    Coles 2001, An Introduction to Statistical Modeling of Extreme Values, ch. 3):

        beta = mean(x) - sum(x e^{-x/beta}) / sum(e^{-x/beta})
        mu   = -beta ln( mean(e^{-x/beta}) )

    The first equation g(beta) = 0 has g increasing in beta (g' = 1 + var_w(x)/beta^2),
    g(0+) = min x - mean x < 0 and g(inf) > 0: solved by vectorised bisection on the
    standardised sample (scale-equivariant), so every bootstrap row gets its own fit.
    A sample with zero spread gets beta = 0 and mu = the common value.
    """
    x = np.asarray(maxima, dtype=float)
    centre = x.mean(axis=-1, keepdims=True)
    spread = x.std(axis=-1, keepdims=True)
    flat = spread[..., 0] <= 1e-300
    z = (x - centre) / np.where(spread > 1e-300, spread, 1.0)

    def g(beta):
        b = beta[..., None]
        e = np.exp(-(z - z.min(axis=-1, keepdims=True)) / b)  # shifted for overflow safety
        return beta + (z * e).sum(axis=-1) / e.sum(axis=-1)  # mean(z) = 0

    lo = np.full(z.shape[:-1], 1e-4)
    hi = np.full(z.shape[:-1], 20.0)
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        pos = g(mid) > 0.0
        hi = np.where(pos, mid, hi)
        lo = np.where(pos, lo, mid)
    beta_z = 0.5 * (lo + hi)
    zmin = z.min(axis=-1)
    mu_z = zmin - beta_z * np.log(
        np.mean(np.exp(-(z - zmin[..., None]) / beta_z[..., None]), axis=-1)
    )
    s = spread[..., 0]
    c = centre[..., 0]
    beta = np.where(flat, 0.0, beta_z * s)
    mu = np.where(flat, c, c + mu_z * s)
    return mu, beta


def gumbel_return_level(mu, beta, n_revolutions: float):
    """The level exceeded on average once in N revolutions (Coles 2001, ch. 3, the GEV return level with xi = 0):

    x_N = mu - beta ln( -ln(1 - 1/N) )
    """
    if not n_revolutions > 1:
        raise ConfigError("return_revolutions", n_revolutions, "> 1")
    return mu - beta * math.log(-math.log1p(-1.0 / n_revolutions))


def bootstrap_indices(n: int, n_boot: int, seed: int) -> np.ndarray:
    """(n_boot, n) resampling indices with replacement, seeded and reproducible."""
    if n_boot < 100:
        raise ConfigError("n_boot", n_boot, ">= 100 bootstrap resamples for a 95 % interval")
    return np.random.default_rng(seed).integers(0, n, size=(int(n_boot), n))


def percentile_interval(replicates: np.ndarray, level: float = 0.95) -> tuple[float, float]:
    """Bootstrap percentile interval (Efron & Tibshirani 1993, ch. 13)."""
    a = 0.5 * (1.0 - level)
    lo, hi = np.quantile(np.asarray(replicates, dtype=float), [a, 1.0 - a])
    return float(lo), float(hi)


def median_with_ci(values, n_boot: int = DEFAULT_N_BOOT, seed: int = 0) -> tuple[float, tuple]:
    """Sample median and its bootstrap percentile 95 % interval (resampling the values)."""
    v = np.asarray(values, dtype=float)
    idx = bootstrap_indices(v.size, n_boot, seed)
    return float(np.median(v)), percentile_interval(np.median(v[idx], axis=1))


def gumbel_return_level_with_ci(
    maxima, n_revolutions: float, n_boot: int = DEFAULT_N_BOOT, seed: int = 0
) -> tuple[float, tuple]:
    """ML Gumbel return level for N revolutions and its bootstrap 95 % interval."""
    v = np.asarray(maxima, dtype=float)
    mu, beta = gumbel_fit(v)
    value = float(gumbel_return_level(mu, beta, n_revolutions))
    idx = bootstrap_indices(v.size, n_boot, seed)
    mu_b, beta_b = gumbel_fit(v[idx])
    return value, percentile_interval(gumbel_return_level(mu_b, beta_b, n_revolutions))


def time_quantile_with_ci(
    time_s,
    sigma_pa,
    bounds,
    q: float = DEFAULT_QUANTILE,
    n_boot: int = DEFAULT_N_BOOT,
    seed: int = 0,
) -> tuple[float, tuple]:
    """Time-weighted q-quantile of sigma(t) over the complete revolutions [bounds[0], bounds[-1]),
    and its 95 % interval from a block bootstrap over revolutions (each resample draws whole
    revolutions with replacement: the weights of a revolution's samples are multiplied by
    how often it was drawn)."""
    if not 0.0 < q < 1.0:
        raise ConfigError("quantile", q, "0 < q < 1")
    t = np.asarray(time_s, dtype=float)
    s = np.asarray(sigma_pa, dtype=float)
    w = time_weights(t, bounds[0], bounds[-1])
    keep = w > 0.0
    t, s, w = t[keep], s[keep], w[keep]
    rev = np.clip(np.searchsorted(bounds, t, side="right") - 1, 0, bounds.size - 2)
    order = np.argsort(s, kind="stable")
    s_sorted, w_sorted, rev_sorted = s[order], w[order], rev[order]
    n_rev = bounds.size - 1

    def quantile(weights_sorted):
        cw = np.cumsum(weights_sorted)
        return s_sorted[min(int(np.searchsorted(cw, q * cw[-1], side="left")), s_sorted.size - 1)]

    value = float(quantile(w_sorted))
    idx = bootstrap_indices(n_rev, n_boot, seed)
    mult = np.stack([np.bincount(row, minlength=n_rev) for row in idx]).astype(float)
    return value, percentile_interval(
        _resampled_quantiles(s_sorted, w_sorted, rev_sorted, mult, q, quantile)
    )


def _resampled_quantiles(s_sorted, w_sorted, rev_sorted, mult, q, quantile, chunk: int = 200):
    """The weighted q-quantile of each resample (row of ``mult``: draws per revolution).

    Fast path: the quantile of a resample lies among the largest samples unless the drawn
    revolutions are unusually quiet, so the cumulative weight is formed only over the top
    block (the samples holding 20 (1 - q) of the time, at least 1000) on top of the weight
    below it; a row whose crossing is not inside the block is recomputed in full. Same
    definition as ``quantile`` (smallest x with W(X <= x) >= q W); a central quantile
    (the block would exceed a quarter of the samples) takes the plain loop."""
    n = s_sorted.size
    tail = np.cumsum(w_sorted[::-1])
    m_top = min(n, max(1000, int(np.searchsorted(tail, 20.0 * (1.0 - q) * tail[-1])) + 1))
    if 4 * m_top > n:  # a central quantile: no tail to exploit, one cumulative sum per row
        return np.array([quantile(w_sorted * row[rev_sorted]) for row in mult])
    top = slice(n - m_top, n)
    w_rev = np.bincount(rev_sorted, weights=w_sorted, minlength=mult.shape[1])
    reps = np.empty(mult.shape[0])
    for c0 in range(0, mult.shape[0], chunk):
        mb = mult[c0 : c0 + chunk]
        total = mb @ w_rev
        wb_top = w_sorted[top][None, :] * mb[:, rev_sorted[top]]
        below = total - wb_top.sum(axis=1)
        target = q * total
        j = np.sum(below[:, None] + np.cumsum(wb_top, axis=1) < target[:, None], axis=1)
        reps[c0 : c0 + chunk] = s_sorted[top][np.minimum(j, m_top - 1)]
        for r in np.nonzero(below >= target)[0]:  # crossing below the block: in full
            reps[c0 + r] = quantile(w_sorted * mb[r][rev_sorted])
    return reps


def _quantile_of_name(statistic: str) -> float | None:
    if statistic.startswith("p"):
        try:
            pct = float(statistic[1:])
        except ValueError:
            return None
        return pct / 100.0 if 0.0 < pct < 100.0 else None
    return None


def loading_statistic(
    steps,
    measure: str,
    statistic: str = "median_per_revolution_max",
    n_boot: int = DEFAULT_N_BOOT,
    seed: int = 0,
    settle_s: float | None = None,
    return_revolutions: float = DEFAULT_RETURN_REVOLUTIONS,
):
    """One statistic of the root stress after the settle window, with its bootstrap 95 % CI.

    ``steps``: a ``contracts.RootStressSteps``; ``measure``: ``von_mises``,
    ``max_principal`` or ``opening`` (signed); ``statistic``:

    ``median_per_revolution_max`` / ``_min``  median over complete revolutions of the
        per-revolution maximum / minimum; CI: bootstrap over revolutions.
    ``p99.9`` (any ``pXX.X``)  time-weighted quantile of sigma(t) over the complete
        revolutions (``time_weights``); CI: block bootstrap over revolutions.
    ``gumbel_return_level``  level exceeded once in ``return_revolutions`` revolutions,
        ML Gumbel fit to the per-revolution maxima (``gumbel_fit``); CI: bootstrap.

    All CIs are percentile intervals from ``n_boot`` resamples drawn with ``seed``
    (Efron & Tibshirani 1993), so a result is reproducible. Returns a
    ``contracts.StressStatistic`` (Pa).
    """
    from workbench.contracts import StressStatistic

    sigma = steps.measure(measure)
    settle = float(steps.settle_s if settle_s is None else settle_s)
    ext = revolution_extremes(steps.time_s, sigma, steps.cage_angle_rad, settle)
    if ext.n_revolutions < MIN_REVOLUTIONS:
        raise ConfigError(
            "duration_s",
            f"{ext.n_revolutions} complete cage revolutions after settle_s = {settle:.4g} s",
            f"at least {MIN_REVOLUTIONS} revolutions for a statistic with a confidence interval",
        )
    q = _quantile_of_name(statistic)
    if statistic == "median_per_revolution_max":
        value, ci = median_with_ci(ext.max_pa, n_boot, seed)
    elif statistic == "median_per_revolution_min":
        value, ci = median_with_ci(ext.min_pa, n_boot, seed)
    elif statistic == "gumbel_return_level":
        value, ci = gumbel_return_level_with_ci(ext.max_pa, return_revolutions, n_boot, seed)
    elif q is not None:
        bounds = np.append(ext.t_start_s, ext.t_end_s[-1])
        value, ci = time_quantile_with_ci(steps.time_s, sigma, bounds, q, n_boot, seed)
    else:
        raise ConfigError("statistic", statistic, f"one of {list(STATISTICS)} or pXX.X")
    return StressStatistic(
        name=statistic,
        value_pa=float(value),
        ci95_pa=(float(ci[0]), float(ci[1])),
        n_revolutions=ext.n_revolutions,
        settle_s=settle,
        measure=measure,
    )


def statistic_as_dict(stat) -> dict:
    """JSON-able form of a ``StressStatistic`` in MPa (the report's unit)."""
    return {
        "name": stat.name,
        "measure": stat.measure,
        "value_mpa": stat.value_pa / 1e6,
        "ci95_mpa": [stat.ci95_pa[0] / 1e6, stat.ci95_pa[1] / 1e6],
        "n_revolutions": int(stat.n_revolutions),
        "settle_s": float(stat.settle_s),
    }


def statistics_summary(
    steps,
    measure: str,
    n_boot: int = DEFAULT_N_BOOT,
    seed: int = 0,
    settle_s: float | None = None,
    return_revolutions: float = DEFAULT_RETURN_REVOLUTIONS,
) -> dict:
    """Every statistic of ``STATISTICS`` with its CI, and the per-revolution extremes (JSON-able).

    Keys: ``measure``, ``settle_s``, ``n_revolutions``, ``revolution_s`` (mean period),
    ``max_mpa`` / ``t_of_max_s`` (largest sample over the counted revolutions),
    ``return_revolutions``, ``statistics`` (name -> ``statistic_as_dict``),
    ``per_revolution`` (``RevolutionExtremes.as_dict``).
    """
    settle = float(steps.settle_s if settle_s is None else settle_s)
    sigma = steps.measure(measure)
    ext = revolution_extremes(steps.time_s, sigma, steps.cage_angle_rad, settle)
    stats = {
        name: statistic_as_dict(
            loading_statistic(
                steps, measure, name, n_boot, seed, settle, return_revolutions=return_revolutions
            )
        )
        for name in STATISTICS
    }
    i = int(np.argmax(ext.max_pa))
    return {
        "measure": measure,
        "settle_s": settle,
        "n_revolutions": ext.n_revolutions,
        "revolution_s": float(np.mean(ext.t_end_s - ext.t_start_s)),
        "max_mpa": float(ext.max_pa[i]) / 1e6,
        "t_of_max_s": float(ext.t_of_max_s[i]),
        "return_revolutions": float(return_revolutions),
        "statistics": stats,
        "per_revolution": ext.as_dict(),
    }
