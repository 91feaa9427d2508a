"""Incremental fatigue-crack growth with remeshing: K along the front, kink, advance, remesh.

One step (FRANC3D-style; Paris & Erdogan 1963, Erdogan & Sih 1963):

1. mesh the body with the crack whose front is the current polyline
   (``GrowthProblem.mesher``, a function given by the caller: this module does
   not import the mesher);
2. solve each load pattern once (``GrowthProblem.solver``); K is linear in the
   load, so the K of a cycle class with pattern coefficients c is sum_p c_p K_p;
3. K_I, K_II, K_III at every station by the interaction integral
   (``workbench.fracture.interaction``);
4. per station and cycle class j: Delta K_eq,ij = the MTS equivalent of
   (Delta K_I, Delta K_II) (Erdogan & Sih 1963), closure ignored for
   Delta K_I < 0; the block-equivalent range for the Paris law is
   Delta K_i = (sum_j n_j Delta K_eq,ij^m / sum_j n_j)^(1/m);
5. kink angle theta_i per station from K at the maximum load of the largest
   class: MTS, theta = 2 atan[(K_I - sqrt(K_I^2 + 8 K_II^2)) / (4 K_II)], or
   the maximum energy release rate (``kink="merr"``, first-order kinked-crack
   factors of Cotterell & Rice 1980) or none;
6. advance station i by Delta a_i = Delta a_max (Delta K_i / max Delta K)^m
   along cos(theta_i) e1_i + sin(theta_i) e2_i (the same power-law rule as
   FRANC3D's "median" scheme);
7. cycles of the step from the growth law between the two fronts, at the
   station that leads: dN = integral_0^Delta a da / (C Delta K(a)^m) with
   Delta K interpolated geometrically between its values on the two fronts
   (exact for Delta K growing exponentially in a; the endpoint rate would
   over- or under-count by m times the relative change of K over the step).

Stops (``stop_reason``): "K_C" (max K_I at the maximum load >= K_C), "threshold" (the
largest equivalent range below ``GrowthOptions.delta_K_th``: the crack does not grow),
"ligament" (the remaining ligament given by ``GrowthProblem.ligament`` below
``min_ligament``), "target" (``target_size`` reached; the last step is
shortened to land on it) or "steps" (the step limit).

Every step is written as ``step_{k:03d}.npz`` (front, K per pattern, kink,
Delta K, advance) in ``workdir`` atomically; ``grow`` resumes from the steps
that are there when the run key (stored in each file) matches.
"""

from __future__ import annotations

import hashlib
import io
import json
import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from workbench.errors import ConfigError
from workbench.fracture.paris import (  # noqa: F401  (the growth laws, re-exported for the loop's users)
    mts_equivalent_K,
    mts_kink_angle,
    paris_life_closed_form,
    paris_life_numeric,
    tanaka_equivalent_delta_K,
)

_MPA_SQRT_M = 1e6  # Pa sqrt(m) per MPa sqrt(m) (as fracture.sif.MPA_SQRT_M)
KINK_CRITERIA = ("mts", "merr", "none")
EQUIVALENT_RANGES = ("mts", "tanaka")


# ----------------------------------------------------------------- physics
def mts_kink(K_I: np.ndarray, K_II: np.ndarray) -> np.ndarray:
    """MTS kink angle (rad), vectorised: 2 atan[(K_I - sqrt(K_I^2 + 8 K_II^2)) / (4 K_II)], 0 where K_II = 0.

    Erdogan & Sih, J. Basic Eng. 85 (1963) 519 (as ``fracture.life.mts_kink_angle``).
    """
    K_I, K_II = np.asarray(K_I, float), np.asarray(K_II, float)
    safe = np.where(K_II == 0, 1.0, K_II)
    t = 2.0 * np.arctan((K_I - np.sqrt(K_I**2 + 8 * K_II**2)) / (4 * safe))
    return np.where(K_II == 0, 0.0, t)


def kinked_factors(K_I, K_II, theta):
    """First-order K of a small kink at theta: (k_1, k_2) (Cotterell & Rice, Int. J. Fract. 16 (1980) 155).

    k_1 = cos(t/2) [K_I cos^2(t/2) - 3/2 K_II sin t],
    k_2 = 1/2 cos(t/2) [K_I sin t + K_II (3 cos t - 1)].
    """
    c = np.cos(theta / 2)
    k1 = c * (K_I * c**2 - 1.5 * K_II * np.sin(theta))
    k2 = 0.5 * c * (K_I * np.sin(theta) + K_II * (3 * np.cos(theta) - 1))
    return k1, k2


def merr_kink(K_I: np.ndarray, K_II: np.ndarray, n: int = 721) -> np.ndarray:
    """Kink angle (rad) maximising G(theta) ~ k_1^2 + k_2^2 of ``kinked_factors`` over |theta| < 80 deg."""
    th = np.radians(np.linspace(-80, 80, n))
    K_I, K_II = np.atleast_1d(K_I).astype(float), np.atleast_1d(K_II).astype(float)
    k1, k2 = kinked_factors(K_I[:, None], K_II[:, None], th[None, :])
    G = np.where(k1 > 0, k1**2, 0.0) + k2**2  # a closing kink (k_1 < 0) gets no mode-I part
    return th[np.argmax(G, axis=1)]


def mts_equivalent(K_I: np.ndarray, K_II: np.ndarray) -> np.ndarray:
    """K_eq = k_1 at the MTS angle = cos(t/2) [K_I cos^2(t/2) - 3/2 K_II sin t] (Erdogan & Sih 1963)."""
    t = mts_kink(K_I, K_II)
    return kinked_factors(K_I, K_II, t)[0]


def cycles_between(da: float, dK0: float, dK1: float, C: float, m: float) -> float:
    """dN = integral_0^da da' / (C dK(a')^m) with dK(a') = dK0 (dK1/dK0)^(a'/da).

    = da / (C dK0^m) (1 - rho^-m) / (m ln rho), rho = dK1/dK0 (-> da/(C dK0^m) as rho -> 1).
    """
    if da <= 0:
        return 0.0
    if not (dK0 > 0 and dK1 > 0):
        return math.inf
    rho = dK1 / dK0
    base = da / (C * dK0**m)
    x = m * math.log(rho)
    if abs(x) < 1e-8:
        return base * (1 - x / 2)
    return base * (1 - math.exp(-x)) / x


# ----------------------------------------------------------------- problem and options
@dataclass
class LoadBlock:
    """Cycle classes of one load block: K = sum_p c_p K_p at each extreme.

    c_max, c_min: (classes, patterns) coefficients of the load patterns at the
    maximum and minimum of each class; counts: (classes,) cycles per block.
    A constant amplitude with one pattern solved at the maximum load and R = 0:
    ``LoadBlock.constant(1.0, 0.0)``.
    """

    c_max: np.ndarray
    c_min: np.ndarray
    counts: np.ndarray

    @classmethod
    def constant(cls, c_max: float = 1.0, c_min: float = 0.0) -> LoadBlock:
        return cls(np.array([[c_max]]), np.array([[c_min]]), np.array([1.0]))

    def validate(self, n_patterns: int) -> None:
        self.c_max = np.atleast_2d(np.asarray(self.c_max, float))
        self.c_min = np.atleast_2d(np.asarray(self.c_min, float))
        self.counts = np.atleast_1d(np.asarray(self.counts, float))
        nc = len(self.counts)
        if self.c_max.shape != (nc, n_patterns) or self.c_min.shape != (nc, n_patterns):
            raise ConfigError(
                "load_block",
                (self.c_max.shape, self.c_min.shape),
                f"coefficients must have shape ({nc}, {n_patterns}) (classes, load patterns)",
            )
        if not (np.all(self.counts > 0) and np.all(np.isfinite(self.counts))):
            raise ConfigError("load_block.counts", self.counts.tolist(), "must be positive")


@dataclass
class GrowthProblem:
    """What the growth loop needs from the caller (SI units).

    initial_front: (ns, 3) front polyline of the initial crack (m).
    mesher(fronts) -> Mesh: the cracked body whose crack is bounded by
        ``fronts[-1]`` (``fronts`` is the whole history, for meshers that
        build the crack surface from it); must define ``crack_fronts[0]``.
    solver(mesh) -> list of displacement vectors, one per load pattern.
    crack_size(front) -> a (m), the size reported per step (e.g. the depth).
    ligament(front) -> remaining ligament (m) ahead of the front.
    E, nu: elastic constants (Pa, -).
    """

    initial_front: np.ndarray
    mesher: Callable
    solver: Callable
    crack_size: Callable[[np.ndarray], float]
    ligament: Callable[[np.ndarray], float]
    E: float
    nu: float
    name: str = "crack"


@dataclass
class GrowthOptions:
    """Options of the loop; lengths in m, K in Pa sqrt m, C in m/cycle/(Pa sqrt m)^m."""

    da_max: float
    C: float
    m: float
    K_C: float = math.inf
    steps: int = 10
    load: LoadBlock = field(default_factory=LoadBlock.constant)
    kink: str = "mts"
    min_ligament: float = 0.0
    target_size: float | None = None
    sif_options: dict = field(default_factory=dict)
    # least-squares smoothing of K along the front before the advance: a polynomial of this
    # degree in the arc length (open front) or Fourier harmonics up to it (closed front);
    # 0 = none. FRANC3D fits K along the front the same way: the station-to-station
    # scatter of K on an unstructured tet mesh (about +-1 %) would otherwise make the
    # leading station a noise maximum (docs/theory/fracture.md).
    smooth: int = 4
    # open fronts: stations left out of that fit at each end, their K taken from the fit's
    # extrapolation. The M-integral's domain is cut by the free surface at a front that ends
    # on one (the cage's through crack: 18x the interior K_I at the bore station, measured),
    # and one such outlier would bend a degree-4 fit over the whole front. 0 = fit all.
    smooth_exclude_ends: int = 0
    # The equivalent range that drives the advance and the cycles: "mts" (Erdogan & Sih 1963,
    # modes I and II; K_III left out, the loop's original law) or "tanaka" (Tanaka 1974,
    # (dK_I^4 + 8 dK_II^4 + 8 dK_III^4 / (1 - nu))^(1/4): K_III enters;
    # workbench.fracture.life.fe_equivalent_delta_K).
    equivalent: str = "mts"
    # Threshold of that range (Pa sqrt m): a front whose largest equivalent range is below it
    # does not grow (stop "threshold", no cycles counted beyond it). 0 = none.
    delta_K_th: float = 0.0

    def validate(self) -> None:
        for name in ("da_max", "C", "m"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
                raise ConfigError(name, v, "must be a positive finite number")
        if not (isinstance(self.steps, int) and self.steps >= 0):
            raise ConfigError("steps", self.steps, "must be an integer >= 0")
        if self.kink not in KINK_CRITERIA:
            raise ConfigError("kink", self.kink, f"must be one of {list(KINK_CRITERIA)}")
        if not (isinstance(self.smooth, int) and self.smooth >= 0):
            raise ConfigError("smooth", self.smooth, "must be an integer >= 0 (0 = no smoothing)")
        if not (isinstance(self.smooth_exclude_ends, int) and self.smooth_exclude_ends >= 0):
            raise ConfigError(
                "smooth_exclude_ends", self.smooth_exclude_ends, "must be an integer >= 0"
            )
        if not (self.K_C > 0):
            raise ConfigError("K_C", self.K_C, "must be positive (Pa sqrt m)")
        if self.equivalent not in EQUIVALENT_RANGES:
            raise ConfigError(
                "equivalent", self.equivalent, f"must be one of {list(EQUIVALENT_RANGES)}"
            )
        v = self.delta_K_th
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v >= 0):
            raise ConfigError("delta_K_th", v, "must be a non-negative finite number (Pa sqrt m)")

    def key(self) -> str:
        d = {
            "da_max": self.da_max,
            "C": self.C,
            "m": self.m,
            "K_C": None if math.isinf(self.K_C) else self.K_C,
            "kink": self.kink,
            "load": [self.load.c_max.tolist(), self.load.c_min.tolist(), self.load.counts.tolist()],
            "sif": {
                k: (list(v) if isinstance(v, tuple) else v) for k, v in self.sif_options.items()
            },
            "min_ligament": self.min_ligament,
            "smooth": self.smooth,
            **(
                {"smooth_exclude_ends": self.smooth_exclude_ends}
                if self.smooth_exclude_ends
                else {}
            ),
            # the keys of runs without them stay those of before the options
            **({"equivalent": self.equivalent} if self.equivalent != "mts" else {}),
        }
        return json.dumps(d, sort_keys=True)


# ----------------------------------------------------------------- one step's physics
def smooth_along_front(
    points: np.ndarray, K: np.ndarray, degree: int, exclude_ends: int = 0
) -> np.ndarray:
    """K (..., ns, 3) fitted along the front by least squares.

    Open front: a polynomial of ``degree`` in the normalised arc length
    (Legendre basis on [-1, 1]), fitted to the stations without ``exclude_ends``
    at each end and evaluated at all of them; closed front (``interaction._is_closed``):
    a Fourier series in the arc-length angle with harmonics up to ``degree``.
    The degree is capped so that the fit keeps at least twice as many stations as terms.
    """
    from workbench.fracture.interaction import _is_closed

    ns = len(points)
    seg = np.linalg.norm(np.diff(points, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    if _is_closed(points):
        total = s[-1] + float(np.linalg.norm(points[0] - points[-1]))
        phi = 2 * np.pi * s / total
        n = max(0, min(degree, (ns // 2 - 1) // 2))
        cols = [np.ones(ns)]
        for j in range(1, n + 1):
            cols += [np.cos(j * phi), np.sin(j * phi)]
        A = np.stack(cols, axis=1)
    else:
        x = 2 * s / s[-1] - 1 if s[-1] > 0 else np.zeros(ns)
        e = min(int(exclude_ends), max(0, (ns - 2) // 2))
        n = max(0, min(degree, (ns - 2 * e) // 2 - 1))
        A = np.polynomial.legendre.legvander(x, n)
        fit = slice(e, ns - e)
    flat = np.moveaxis(K, -2, 0).reshape(ns, -1)
    if not _is_closed(points):
        coef, *_ = np.linalg.lstsq(A[fit], flat[fit], rcond=None)
    else:
        coef, *_ = np.linalg.lstsq(A, flat, rcond=None)
    return np.moveaxis((A @ coef).reshape(np.moveaxis(K, -2, 0).shape), 0, -2)


def distance_to_polyline(x: np.ndarray, polyline: np.ndarray) -> float:
    """Shortest distance from point ``x`` to the segments of ``polyline`` (k, 3)."""
    a, b = polyline[:-1], polyline[1:]
    ab = b - a
    t = np.clip(
        np.einsum("ij,ij->i", x - a, ab) / np.maximum(np.einsum("ij,ij->i", ab, ab), 1e-300), 0, 1
    )
    return float(np.min(np.linalg.norm(a + t[:, None] * ab - x, axis=1)))


def _interp_closed_or_open(points: np.ndarray, values: np.ndarray, query: np.ndarray) -> np.ndarray:
    """Values at the stations nearest to ``query`` (a front-to-front transfer)."""
    from scipy.spatial import cKDTree

    _, k = cKDTree(points).query(query)
    return values[k]


@dataclass
class StepResult:
    """K and the advance at one front (SI); arrays per station."""

    step: int
    front: np.ndarray  # (ns, 3) m
    e1: np.ndarray
    e2: np.ndarray
    K: np.ndarray  # (patterns, ns, 3) K_I, K_II, K_III per load pattern
    K_max: np.ndarray  # (ns, 3) at the maximum of the largest class
    dK_eq: np.ndarray  # (ns,) block-equivalent range for the Paris law
    kink: np.ndarray  # (ns,) rad
    size: float
    ligament: float
    seconds: dict

    def save(self, path: Path, key: str) -> None:
        from workbench.storage import atomic_write_bytes

        buf = io.BytesIO()
        header = {"format": "workbench.GrowthStep", "version": 1, "key": key, "step": self.step}
        header.update({"size": self.size, "ligament": self.ligament, "seconds": self.seconds})
        np.savez_compressed(
            buf,
            header_json=np.frombuffer(json.dumps(header).encode(), dtype=np.uint8),
            front=self.front,
            e1=self.e1,
            e2=self.e2,
            K=self.K,
            K_max=self.K_max,
            dK_eq=self.dK_eq,
            kink=self.kink,
        )
        atomic_write_bytes(path, buf.getvalue())

    @classmethod
    def load(cls, path: Path, key: str) -> StepResult | None:
        """The step stored at ``path`` if it was made with the same run key, else None."""
        import zipfile

        try:
            with np.load(path, allow_pickle=False) as z:
                header = json.loads(bytes(z["header_json"]).decode())
                arrays = {k: z[k] for k in ("front", "e1", "e2", "K", "K_max", "dK_eq", "kink")}
        except (OSError, KeyError, ValueError, zipfile.BadZipFile):
            return None
        if header.get("format") != "workbench.GrowthStep" or header.get("key") != key:
            return None
        return cls(
            header["step"],
            size=header["size"],
            ligament=header["ligament"],
            seconds=header["seconds"],
            **arrays,
        )


def _evaluate(problem: GrowthProblem, opts: GrowthOptions, fronts: list, step: int) -> StepResult:
    """Mesh, solve and K at the front ``fronts[-1]``."""
    from workbench.fracture.interaction import interaction_integral

    t0 = time.perf_counter()
    mesh = problem.mesher(fronts)
    t1 = time.perf_counter()
    us = problem.solver(mesh)
    t2 = time.perf_counter()
    opts.load.validate(len(us))
    Ks = []
    for u in us:
        s = interaction_integral(mesh, u, 0, E=problem.E, nu=problem.nu, **opts.sif_options)
        Ks.append(np.stack([s.K_I, s.K_II, s.K_III], axis=1))
    t3 = time.perf_counter()
    K = np.array(Ks)  # (p, ns, 3)
    # NaN stations (no domain) take their neighbours' values
    for p in range(K.shape[0]):
        for c in range(3):
            v = K[p, :, c]
            bad = ~np.isfinite(v)
            if bad.all():
                raise ConfigError("front", step, "no station of the front carries a K")
            if bad.any():
                idx = np.arange(len(v))
                v[bad] = np.interp(idx[bad], idx[~bad], v[~bad])
    cf = mesh.crack_fronts[0]
    Ksm = (
        smooth_along_front(cf.points, K, opts.smooth, opts.smooth_exclude_ends)
        if opts.smooth > 0
        else K
    )
    Kmax_j = np.einsum("jp,pnc->jnc", opts.load.c_max, Ksm)  # (classes, ns, 3)
    Kmin_j = np.einsum("jp,pnc->jnc", opts.load.c_min, Ksm)
    dKI = Kmax_j[..., 0] - np.maximum(Kmin_j[..., 0], 0.0)  # closure below K_I = 0
    dKII = Kmax_j[..., 1] - Kmin_j[..., 1]
    if opts.equivalent == "tanaka":
        from workbench.fracture.life import fe_equivalent_delta_K

        dKIII = Kmax_j[..., 2] - Kmin_j[..., 2]
        # the ranges given as K at sigma_max with R = 0 (closure already taken in dKI)
        dKeq = fe_equivalent_delta_K(np.maximum(dKI, 0.0), dKII, dKIII, 0.0, problem.nu)
    else:
        dKeq = np.maximum(mts_equivalent(np.maximum(dKI, 0.0), dKII), 0.0)  # (classes, ns)
    w = opts.load.counts / opts.load.counts.sum()
    dK_block = (w @ dKeq**opts.m) ** (1.0 / opts.m)
    big = int(np.argmax(np.abs(opts.load.c_max).sum(axis=1) * opts.load.counts))
    K_max = Kmax_j[big]
    if opts.kink == "mts":
        kink = mts_kink(K_max[:, 0], K_max[:, 1])
    elif opts.kink == "merr":
        kink = merr_kink(K_max[:, 0], K_max[:, 1])
    else:
        kink = np.zeros(len(K_max))
    front = cf.points.copy()
    return StepResult(
        step,
        front,
        cf.e1.copy(),
        cf.e2.copy(),
        K,
        K_max,
        dK_block,
        kink,
        float(problem.crack_size(front)),
        float(problem.ligament(front)),
        {"mesh": t1 - t0, "solve": t2 - t1, "sif": t3 - t2, "nodes": mesh.n_nodes},
    )


def advance_front(r: StepResult, da_max: float, m: float) -> tuple[np.ndarray, np.ndarray]:
    """New front x_i + Delta a_i (cos t_i e1_i + sin t_i e2_i), Delta a_i = da_max (dK_i/max dK)^m; returns (front, da)."""
    rel = r.dK_eq / np.max(r.dK_eq)
    da = da_max * np.clip(rel, 0.0, None) ** m
    direction = np.cos(r.kink)[:, None] * r.e1 + np.sin(r.kink)[:, None] * r.e2
    return r.front + da[:, None] * direction, da


# ----------------------------------------------------------------- the loop
@dataclass
class GrowthResult:
    """The grown path: per step the front, K, kink, size and cumulative cycles."""

    steps: list[StepResult]
    cycles: list[float]
    stop_reason: str
    name: str = "crack"
    meta: dict = field(default_factory=dict)

    def as_dict(self) -> dict:
        """JSON-able summary (mm, MPa sqrt m, degrees)."""
        lead = [int(np.argmax(s.dK_eq)) for s in self.steps]
        return {
            "name": self.name,
            "a_mm": [s.size * 1e3 for s in self.steps],
            "cycles": list(self.cycles),
            "K_I_max": [float(np.max(s.K_max[:, 0]) / _MPA_SQRT_M) for s in self.steps],
            "dK_eq_max": [float(np.max(s.dK_eq) / _MPA_SQRT_M) for s in self.steps],
            "kink_deg": [
                float(math.degrees(s.kink[i])) for s, i in zip(self.steps, lead, strict=True)
            ],
            "ligament_mm": [s.ligament * 1e3 for s in self.steps],
            "stop_reason": self.stop_reason,
            "seconds": [s.seconds for s in self.steps],
            **({"meta": self.meta} if self.meta else {}),
        }

    def save(self, path: Path) -> Path:
        """Fronts and K of every step in one NPZ (+ JSON header), atomically."""
        from workbench.storage import atomic_write_bytes

        buf = io.BytesIO()
        arrays = {}
        for s in self.steps:
            arrays[f"front_{s.step:03d}"] = s.front
            arrays[f"K_{s.step:03d}"] = s.K
            arrays[f"kink_{s.step:03d}"] = s.kink
            arrays[f"dK_eq_{s.step:03d}"] = s.dK_eq
        header = {"format": "workbench.GrowthResult", "version": 1, **self.as_dict()}
        arrays["header_json"] = np.frombuffer(json.dumps(header).encode(), dtype=np.uint8)
        np.savez_compressed(buf, **arrays)
        path = Path(path)
        atomic_write_bytes(path, buf.getvalue())
        return path


def material_growth_options(da_mm: float, steps: int, material, **extra):
    """``GrowthOptions`` of a ``workbench grow`` run: the largest advance (mm), the step limit and the
    material's Paris law and toughness, plus the run's own fields."""
    return GrowthOptions(
        da_max=da_mm * 1e-3,
        C=material.paris.C_si,
        m=material.paris.m,
        K_C=material.K_C,
        steps=steps,
        **extra,
    )


def growth_workdir(name: str, workdir: str | Path | None = None) -> Path:
    """The folder of a growth's per-step files: ``workdir`` if given, else
    ``$WORKBENCH_CACHE/grow/<name>``, else ``./grow/<name>`` (``workbench grow``)."""
    import os

    if workdir is not None:
        return Path(workdir)
    root = os.environ.get("WORKBENCH_CACHE")
    return (Path(root) if root else Path(".")) / "grow" / name


def grow(
    problem: GrowthProblem, opts: GrowthOptions, workdir: str | Path | None = None
) -> GrowthResult:
    """Grow the crack of ``problem`` step by step (module docstring); resumable through ``workdir``."""
    opts.validate()
    key = hashlib.sha256((problem.name + opts.key()).encode()).hexdigest()[:16]
    key_full = key + json.dumps(np.asarray(problem.initial_front).round(12).tolist())
    wd = Path(workdir) if workdir is not None else None
    if wd is not None:
        wd.mkdir(parents=True, exist_ok=True)
    fronts = [np.asarray(problem.initial_front, float)]
    steps: list[StepResult] = []
    cycles = [0.0]
    stop = "steps"
    for k in range(opts.steps + 1):
        r = None
        path = wd / f"step_{k:03d}.npz" if wd is not None else None
        if path is not None and path.exists():
            r = StepResult.load(path, key_full)
        if r is None:
            r = _evaluate(problem, opts, fronts, k)
            if path is not None:
                r.save(path, key_full)
        if steps:  # cycles from the previous front to this one, at the leading station
            prev = steps[-1]
            i = int(np.argmax(prev.dK_eq))
            # the advance the remeshed front realised there (a mesher may regularise the
            # planned front, e.g. the SENT's straight front at the mean depth)
            da_lead = distance_to_polyline(prev.front[i], r.front)
            dK1 = float(_interp_closed_or_open(r.front, r.dK_eq, fronts[-1][i : i + 1])[0])
            cycles.append(cycles[-1] + cycles_between(da_lead, prev.dK_eq[i], dK1, opts.C, opts.m))
        steps.append(r)
        fronts[-1] = r.front  # the mesh's own stations
        if np.max(r.K_max[:, 0]) >= opts.K_C:
            stop = "K_C"
            break
        if opts.delta_K_th > 0 and np.max(r.dK_eq) < opts.delta_K_th:
            stop = "threshold"  # the front does not grow: no advance, no further cycles
            break
        if r.ligament <= opts.min_ligament:
            stop = "ligament"
            break
        if opts.target_size is not None and r.size >= opts.target_size * (1 - 1e-9):
            stop = "target"
            break
        if k == opts.steps:
            stop = "steps"
            break
        new, _ = advance_front(r, opts.da_max, opts.m)
        if opts.target_size is not None:
            size_new = float(problem.crack_size(new))
            if size_new > opts.target_size > r.size:  # land on the target
                f = (opts.target_size - r.size) / (size_new - r.size)
                new, _ = advance_front(r, f * opts.da_max, opts.m)
        fronts.append(new)
    res = GrowthResult(steps, cycles, stop, problem.name, {"key": key})
    if wd is not None:
        res.save(wd / "path.npz")
        from workbench.storage import atomic_write_text

        atomic_write_text(wd / "path.json", json.dumps(res.as_dict(), indent=1))
    return res


# ----------------------------------------------------------------- the FE geometry factor
def geometry_factor_of_path(path, sigma_ref: float, extrapolate: str = "linear"):
    """Y(a) = K_I,max(a) / (sigma_ref sqrt(pi a)) along a grown path: the FE geometry factor of
    the growth stage (a ``geometry.TabulatedY`` over the path's crack sizes).

    ``path``: a ``GrowthResult``, its ``as_dict()``, or the ``path.npz`` / ``path.json`` that
    ``grow`` writes; K_I,max is the front maximum of K_I at the maximum of the block's largest
    class, at each step (Pa sqrt m), ``sigma_ref`` (Pa) the nominal stress of the load the path
    was grown under. A life that starts from an FE K at a0 (``life.K_block_life``) uses only the
    shape Y(a) sqrt(a) / (Y(a0) sqrt(a0)), in which sigma_ref cancels. Beyond the path Y is
    extrapolated (``extrapolate``: linear, hold or error; ``TabulatedY``).
    """
    from workbench.fracture.geometry import TabulatedY

    d = _path_dict(path)
    a = np.asarray(d["a_mm"], dtype=float) * 1e-3
    K = np.asarray(d["K_I_max"], dtype=float) * _MPA_SQRT_M
    if a.size < 2:
        raise ConfigError("growth path", f"{a.size} step(s)", "at least two fronts for a Y(a)")
    if not np.all(np.diff(a) > 0):
        raise ConfigError("growth path a_mm", a.tolist(), "crack sizes must increase step by step")
    if not np.all(K > 0):
        raise ConfigError("growth path K_I_max", K.tolist(), "a tensile K_I at every step")
    return TabulatedY.from_fe(a, K, sigma_ref, extrapolate=extrapolate)


def _path_dict(path) -> dict:
    if isinstance(path, GrowthResult):
        return path.as_dict()
    if isinstance(path, dict):
        return path
    p = Path(path)
    try:
        if p.suffix == ".json":
            return json.loads(p.read_text())
        with np.load(p, allow_pickle=False) as z:
            d = json.loads(bytes(z["header_json"]).decode())
    except (OSError, KeyError, ValueError) as err:
        raise ConfigError("growth path", str(p), f"a grow path.npz / path.json ({err})") from err
    if d.get("format") != "workbench.GrowthResult":
        raise ConfigError("growth path", str(p), "a grow path.npz (format workbench.GrowthResult)")
    return d


# ----------------------------------------------------------------- references
def paris_cycles_numeric(
    F: Callable[[float], float],
    a0: float,
    a1: float,
    d_sigma: float,
    C: float,
    m: float,
    n: int = 2001,
) -> float:
    """N = integral_{a0}^{a1} da / (C (F(a) d_sigma sqrt(pi a))^m) by the composite Simpson rule on n points."""
    from scipy.integrate import simpson

    a = np.linspace(a0, a1, n)
    g = 1.0 / (C * (np.array([F(x) for x in a]) * d_sigma * np.sqrt(np.pi * a)) ** m)
    return float(simpson(g, x=a))


def fronts_aspect(front: np.ndarray, centre: Sequence[float], plane_normal: int = 1) -> float:
    """max / min distance of the front's stations from ``centre`` in the crack plane (1 for a circle)."""
    d = np.asarray(front) - np.asarray(centre)
    d[:, plane_normal] = 0
    r = np.linalg.norm(d, axis=1)
    return float(r.max() / r.min())
