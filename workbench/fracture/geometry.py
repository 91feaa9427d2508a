"""Geometry factors Y(a) of K = Y(a) σ √(πa): the paper's constant, Tada's edge-crack strips, a table.

SI: crack sizes and widths in m, stresses in Pa, K in Pa·√m. Choosing a factor is a
name (``make_geometry_factor``, ``FractureOptions.geometry_factor``).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from workbench.errors import ConfigError

PAPER_EDGE_FACTOR = 1.1215  # edge crack in a semi-infinite plate (Tada, Paris & Irwin 2000, 2.10)


def finite_positive(name: str, value: float) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ConfigError(name, value, "must be a positive finite number") from None
    if not (math.isfinite(v) and v > 0):
        raise ConfigError(name, value, "must be a positive finite number")
    return v


# --------------------------------------------------------------------------- geometry factors


@dataclass(frozen=True)
class ConstantY:
    """Y(a) = const; 1.1215 is the paper's edge crack in a semi-infinite plate."""

    value: float = PAPER_EDGE_FACTOR

    def __post_init__(self):
        finite_positive("geometry_factor", self.value)

    def __call__(self, a: float) -> float:
        return self.value

    @property
    def nodes(self) -> tuple:
        return ()

    def describe(self) -> str:
        return f"constant Y = {self.value:g}"


def edge_crack_strip_tension(alpha: float) -> float:
    """F(a/W) of a single-edge crack in a finite-width strip under remote tension.

    F = sqrt(2/(πα) tan(πα/2)) [0.752 + 2.02 α + 0.37 (1 - sin(πα/2))³] / cos(πα/2),
    K = F σ √(πa); better than 0.5 % for any α (Tada, Paris & Irwin, The Stress
    Analysis of Cracks Handbook, 3rd ed. 2000, p. 2.10; bending of the strip free).
    F(0) = 1.122.
    """
    if alpha <= 0:
        return 1.1215
    b = math.pi * alpha / 2
    return (
        math.sqrt(math.tan(b) / b)
        * (0.752 + 2.02 * alpha + 0.37 * (1 - math.sin(b)) ** 3)
        / math.cos(b)
    )


def edge_crack_strip_bending(alpha: float) -> float:
    """F(a/W) of a single-edge crack in a strip under pure bending (σ = 6M/W², outer fibre).

    F = sqrt(2/(πα) tan(πα/2)) [0.923 + 0.199 (1 - sin(πα/2))⁴] / cos(πα/2)
    (Tada, Paris & Irwin 2000, p. 2.13; better than 0.5 %). F(0) = 1.122.
    """
    if alpha <= 0:
        return 1.122
    b = math.pi * alpha / 2
    return math.sqrt(math.tan(b) / b) * (0.923 + 0.199 * (1 - math.sin(b)) ** 4) / math.cos(b)


@dataclass(frozen=True)
class EdgeCrackStripY:
    """Handbook Y(a) = F(a/W) of a single-edge crack in a strip of width W (m)."""

    width: float
    loading: str = "tension"

    def __post_init__(self):
        finite_positive("ligament (strip width)", self.width)
        if self.loading not in ("tension", "bending"):
            raise ConfigError(
                "geometry_factor.loading", self.loading, "must be 'tension' or 'bending'"
            )

    def __call__(self, a: float) -> float:
        alpha = a / self.width
        if alpha >= 1:
            return math.inf
        f = edge_crack_strip_tension if self.loading == "tension" else edge_crack_strip_bending
        return f(alpha)

    @property
    def nodes(self) -> tuple:
        return ()

    def describe(self) -> str:
        return f"edge crack in a {self.width * 1e3:g} mm strip, {self.loading} (Tada 2000)"


@dataclass(frozen=True)
class TabulatedY:
    """Y(a) interpolated linearly from a table (a in m), e.g. FE K at several depths.

    ``extrapolate``: "linear" (from the two end points, floored at 1e-6),
    "hold" (end values) or "error". Outside the table the result says so.
    """

    a: tuple
    Y: tuple
    extrapolate: str = "linear"

    def __post_init__(self):
        a = np.asarray(self.a, float)
        y = np.asarray(self.Y, float)
        if a.ndim != 1 or a.size < 1 or a.size != y.size:
            raise ConfigError(
                "geometry_factor.table",
                (a.size, y.size),
                "need equally many depths and Y values (>= 1)",
            )
        if not (np.all(np.isfinite(a)) and np.all(a > 0) and np.all(np.diff(a) > 0)):
            raise ConfigError(
                "geometry_factor.table.a", list(a), "depths must be positive, finite and increasing"
            )
        if not (np.all(np.isfinite(y)) and np.all(y > 0)):
            raise ConfigError(
                "geometry_factor.table.Y", list(y), "Y values must be positive and finite"
            )
        if self.extrapolate not in ("linear", "hold", "error"):
            raise ConfigError(
                "geometry_factor.extrapolate", self.extrapolate, "must be linear, hold or error"
            )
        object.__setattr__(self, "a", tuple(float(v) for v in a))
        object.__setattr__(self, "Y", tuple(float(v) for v in y))

    @classmethod
    def from_fe(
        cls, a: Sequence[float], K: Sequence[float], sigma: float | Sequence[float], **kw
    ) -> TabulatedY:
        """Y(a) = K_FE(a) / (σ √(πa)) from FE K (Pa·√m) at depths a (m) under nominal stress σ (Pa)."""
        a = np.asarray(a, float)
        K = np.asarray(K, float)
        s = np.broadcast_to(np.asarray(sigma, float), a.shape)
        if np.any(s <= 0):
            raise ConfigError("sigma", list(s), "the reference stress of Y(a) must be positive")
        return cls(tuple(a), tuple(K / (s * np.sqrt(np.pi * a))), **kw)

    @property
    def nodes(self) -> tuple:
        return self.a

    def __call__(self, a: float) -> float:
        xs, ys = self.a, self.Y
        if xs[0] <= a <= xs[-1] or len(xs) == 1:
            if len(xs) == 1:
                return ys[0]
            return float(np.interp(a, xs, ys))
        if self.extrapolate == "error":
            raise ConfigError(
                "crack size", a, f"outside the tabulated Y(a) range [{xs[0]}, {xs[-1]}] m"
            )
        if self.extrapolate == "hold":
            return ys[0] if a < xs[0] else ys[-1]
        i, j = (0, 1) if a < xs[0] else (-2, -1)
        slope = (ys[j] - ys[i]) / (xs[j] - xs[i])
        return max(ys[i] + slope * (a - xs[i]), 1e-6)

    def describe(self) -> str:
        return f"tabulated Y(a) at {len(self.a)} depths {self.a[0] * 1e3:g}-{self.a[-1] * 1e3:g} mm ({self.extrapolate} outside)"


GeometryFactor = ConstantY | EdgeCrackStripY | TabulatedY

GEOMETRY_FACTORS = ("constant", "edge_strip_tension", "edge_strip_bending", "tabulated")


def make_geometry_factor(
    mode: str = "constant",
    value: float = PAPER_EDGE_FACTOR,
    width: float | None = None,
    table_a: Sequence[float] | None = None,
    table_Y: Sequence[float] | None = None,
    extrapolate: str = "linear",
):
    """Registry of geometry factors by name (SI: width and table depths in m)."""
    if mode == "constant":
        return ConstantY(value)
    if mode in ("edge_strip_tension", "edge_strip_bending"):
        if width is None:
            raise ConfigError(
                "ligament", width, f"geometry factor {mode!r} needs the beam thickness (ligament)"
            )
        return EdgeCrackStripY(width, mode.rsplit("_", 1)[1])
    if mode == "tabulated":
        if table_a is None or table_Y is None:
            raise ConfigError("geometry_factor", mode, "tabulated Y(a) needs table_a and table_Y")
        return TabulatedY(tuple(table_a), tuple(table_Y), extrapolate)
    raise ConfigError(
        "geometry_factor", mode, f"unknown geometry factor; known: {list(GEOMETRY_FACTORS)}"
    )


def as_geometry(geometry) -> GeometryFactor:
    if geometry is None:
        return ConstantY()
    if isinstance(geometry, (int, float)):
        return ConstantY(float(geometry))
    return geometry


def nominal_K(sigma: float, a: float, Y: float = PAPER_EDGE_FACTOR) -> float:
    """K = Y σ √(πa) of the nominal stress σ (Pa·√m; σ in Pa, a in m). Irwin 1957; Yang et al.
    2025. (The K extracted from an FE field is ``workbench.fracture.sif.stress_intensity``.)"""
    return Y * sigma * math.sqrt(math.pi * a)


def strip_geometry_factor(sigma_m: float, sigma_b: float, a: float, W: float) -> float:
    """Y of K = Y sigma_s sqrt(pi a) referred to the surface stress sigma_s = sigma_m + sigma_b of
    a linearised section: (sigma_m F_t(a/W) + sigma_b F_b(a/W)) / sigma_s, F_t and F_b Tada's
    edge-crack strip factors in tension and bending (``fracture.geometry``)."""
    s_s = sigma_m + sigma_b
    if not (math.isfinite(s_s) and s_s != 0):
        raise ConfigError("sigma_m + sigma_b", s_s, "a nonzero surface stress")
    alpha = a / W
    return (
        sigma_m * edge_crack_strip_tension(alpha) + sigma_b * edge_crack_strip_bending(alpha)
    ) / s_s


def nominal_stress_from_K(K: float, sigma_m: float, sigma_b: float, a: float, W: float) -> float:
    """The surface nominal stress a crack's K implies, K / (Y sqrt(pi a)), with the Y of the
    uncracked section's stress distribution (``strip_geometry_factor``); to be compared with
    the uncracked section's own surface stress sigma_m + sigma_b."""
    return K / (strip_geometry_factor(sigma_m, sigma_b, a, W) * math.sqrt(math.pi * a))
