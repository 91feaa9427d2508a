"""Signal analysis of a simulation: spectra, the 0-1 test for chaos, the orbit regime."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


def amplitude_spectrum(t, x):
    """One-sided amplitude spectrum (Hann window, mean removed, coherent-gain corrected).

    A sine of amplitude A at a bin frequency shows a peak of height ~A.
    Returns (frequencies [Hz], amplitudes [unit of x]).
    """
    t = np.asarray(t, dtype=float)
    x = np.asarray(x, dtype=float)
    n = len(t)
    if n < 4:
        return np.zeros(0), np.zeros(0)
    dt = (t[-1] - t[0]) / (n - 1)
    w = np.hanning(n)
    X = np.fft.rfft((x - x.mean()) * w)
    amp = 2.0 * np.abs(X) / w.sum()
    return np.fft.rfftfreq(n, dt), amp


def zero_one_test(x, n_c: int = 50, seed: int = 0) -> float:
    """Gottwald-Melbourne 0-1 test for chaos: K ~ 0 regular, K ~ 1 chaotic.

    Modified mean-square displacement with the oscillatory term removed and the
    correlation method, median over n_c random c in (pi/5, 4pi/5) (Gottwald &
    Melbourne, SIAM J. Appl. Dyn. Syst. 8 (2009) 129). Sample ``x`` coarsely
    (a few samples per dominant period); oversampled signals bias K towards 0.
    """
    x = np.asarray(x, dtype=float)
    N = len(x)
    if N < 40 or np.std(x) == 0:
        return 0.0
    x = x - x.mean()
    rng = np.random.default_rng(seed)
    j = np.arange(1, N + 1)
    ncut = N // 10
    n = np.arange(1, ncut + 1)
    Ks = []
    for c in rng.uniform(np.pi / 5, 4 * np.pi / 5, n_c):
        p = np.cumsum(x * np.cos(j * c))
        s = np.cumsum(x * np.sin(j * c))
        M = np.array([np.mean((p[k:] - p[:-k]) ** 2 + (s[k:] - s[:-k]) ** 2) for k in n])
        D = M - np.mean(x) ** 2 * (1 - np.cos(n * c)) / (1 - np.cos(c))
        if np.std(D) == 0:
            Ks.append(0.0)
            continue
        Ks.append(float(np.corrcoef(n, D)[0, 1]))
    return float(np.median(Ks))


def pocket_radial_displacement(q, cage) -> np.ndarray:
    """Radial displacement [m] of each pocket's wall reference nodes, (nt, Z).

    u_r,j = n_j . (Phi_plus,j + Phi_minus,j) q / 2 with the wall mode shapes of a
    CageBody (``wall_modes[side]`` (Z, 2, n), cage frame) and the pocket's outward
    radial unit vector n_j (``pocket_n``).
    """
    q = np.atleast_2d(np.asarray(q, dtype=float))
    if not cage.wall_modes or q.shape[1] == 0:  # a rigid CageBody: no wall modes
        return np.zeros((q.shape[0], len(cage.pocket_n)))
    Phi = 0.5 * (cage.wall_modes["plus"] + cage.wall_modes["minus"])  # (Z, 2, n)
    Phi_r = np.einsum("jc,jcn->jn", cage.pocket_n, Phi)  # (Z, n)
    return q @ Phi_r.T


@dataclass(frozen=True)
class OrbitRegime:
    """Regime of the cage centroid orbit and the measures behind it."""

    regime: str  # "stable" | "periodic whirl" | "chaotic" | "undetermined"
    radius_mean_m: float  # mean distance of the centroid from the guide-land centre
    radius_spread_m: float  # max - min of that distance
    spectral_concentration: float  # power share of the 3 strongest lines of x + i y
    whirl_frequency_hz: float  # dominant line (signed: > 0 forward whirl)
    whirl_to_ftf: float  # |whirl frequency| / FTF (nan without FTF)
    zero_one_k: float  # Gottwald-Melbourne K of the centroid x (information)

    def as_dict(self) -> dict:
        return {
            k: (None if isinstance(v, float) and not math.isfinite(v) else v)
            for k, v in self.__dict__.items()
        }


def classify_orbit(
    t: np.ndarray,
    c: np.ndarray,
    centre: np.ndarray | None,
    C: float,
    ftf: float,
    stable_fraction: float = 0.02,
    concentration_min: float = 0.8,
    min_periods: float = 3.0,
    circular_cv_max: float = 0.25,
    phase_rms_max: float = 0.5,
) -> OrbitRegime:
    """Regime of a cage centroid orbit c(t) (nt, 2) [m] about ``centre`` (nt, 2) (the
    guide-land centre; None: the mean position); C the guide clearance [m] (0: unknown),
    ftf the cage frequency [Hz] (nan: unknown).

    Measures, with c(t) the centroid:
    * "stable" if max |c - mean(c)| < ``stable_fraction`` x guide clearance
      (0.1 um without a clearance attribute): the cage sits at a fixed place;
    * "periodic whirl" if the centroid, seen from the guide-land centre (the
      inner-ring centre when recorded, else mean(c)), turns at least once
      around it at a steady rate on a near-circular path: unwrapped angle
      theta(t) with |theta_end - theta_0| >= 2 pi, radius coefficient of
      variation <= ``circular_cv_max`` and rms deviation of theta from its
      straight-line fit <= ``phase_rms_max`` rad. The whirl frequency is then
      (theta_end - theta_0) / (2 pi T) (signed: > 0 forward);
    * otherwise by the spectrum of x + i y (about mean(c)): "undetermined" if the
      window holds fewer than ``min_periods`` periods of its dominant line (a
      transient drift, a run too short to tell), "periodic whirl" if the 3
      strongest lines (+-2 bins each) hold >= ``concentration_min`` of the power
      (a discrete spectrum: periodic or quasi-periodic), else "chaotic" (broadband).
    The Gottwald-Melbourne 0-1 test K of the centroid x is reported alongside.
    """
    d = c - c.mean(axis=0)
    dev = np.hypot(d[:, 0], d[:, 1])
    threshold = stable_fraction * C if C > 0 else 1e-7
    if len(t) < 8 or dev.max() < threshold:
        return OrbitRegime("stable", float(dev.mean()), float(np.ptp(dev)), 1.0, 0.0, 0.0, 0.0)
    T = float(t[-1] - t[0])
    # whirl about the guide-land centre
    rel = d if centre is None else c - centre
    rho = np.hypot(rel[:, 0], rel[:, 1])
    theta = np.unwrap(np.arctan2(rel[:, 1], rel[:, 0]))
    turns = (theta[-1] - theta[0]) / (2.0 * np.pi)
    fit = np.polyval(np.polyfit(t - t[0], theta, 1), t - t[0])
    phase_rms = float(np.sqrt(np.mean((theta - fit) ** 2)))
    cv = float(np.std(rho) / np.mean(rho)) if np.mean(rho) > 0 else math.inf
    # spectrum about the mean position
    z = (d[:, 0] + 1j * d[:, 1]) * np.hanning(len(t))
    P = np.abs(np.fft.fft(z)) ** 2
    total = P.sum()
    Pw = P.copy()
    captured = 0.0
    for _ in range(3):
        k = int(np.argmax(Pw))
        idx = np.arange(k - 2, k + 3) % len(Pw)
        captured += Pw[idx].sum()
        Pw[idx] = 0.0
    conc = float(captured / total) if total > 0 else 1.0
    n_pad = 16 * len(t)  # dominant line on a 16x zero-padded transform
    Pp = np.abs(np.fft.fft(z, n_pad)) ** 2
    f_line = float(np.fft.fftfreq(n_pad, T / (len(t) - 1))[int(np.argmax(Pp))])
    if abs(turns) >= 1.0 and cv <= circular_cv_max and phase_rms <= phase_rms_max:
        regime, f_whirl = "periodic whirl", float(turns / T)
    elif abs(f_line) * T < min_periods:
        regime, f_whirl = "undetermined", f_line
    else:
        regime, f_whirl = ("periodic whirl" if conc >= concentration_min else "chaotic"), f_line
    # 0-1 test on x sampled ~10 times per dominant period
    step = max(1, int(round(len(t) / max(abs(f_whirl) * T * 10, 1))))
    K = zero_one_test(d[::step, 0])
    ratio = abs(f_whirl) / ftf if ftf and math.isfinite(ftf) else math.nan
    return OrbitRegime(regime, float(rho.mean()), float(np.ptp(rho)), conc, f_whirl, ratio, K)
