"""Richardson extrapolation, observed order and Roache's grid convergence index.

Three solutions phi_1, phi_2, phi_3 on meshes of size h_1 < h_2 < h_3 (fine,
medium, coarse). Following Roache (1998, "Verification and Validation in
Computational Science and Engineering", ch. 5) in the form of Celik et al.
(2008, "Procedure for estimation and reporting of uncertainty due to
discretization in CFD applications", ASME J. Fluids Eng. 130, 078001):

    r21 = h2/h1,  r32 = h3/h2,  e21 = phi2 - phi1,  e32 = phi3 - phi2,
    s = sign(e32/e21)
    p = | ln|e32/e21| + q(p) | / ln r21,   q(p) = ln((r21^p - s)/(r32^p - s))
        (fixed-point iteration; q = 0 when r21 = r32, p = ln(e32/e21)/ln r)
    phi_ext = (r21^p phi1 - phi2) / (r21^p - 1)
    e_a21 = |(phi1 - phi2)/phi1|
    GCI_fine = Fs e_a21 / (r21^p - 1),  Fs = 1.25 (three grids)

``s < 0`` means oscillatory convergence: the order is then only indicative.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass


@dataclass
class RichardsonResult:
    h: tuple[float, float, float]  # fine, medium, coarse
    phi: tuple[float, float, float]
    order: float  # observed order p
    extrapolated: float  # phi at h -> 0
    gci_fine: float  # relative, on the finest mesh
    gci_medium: float  # relative, on the medium mesh
    oscillatory: bool
    asymptotic_ratio: float  # GCI32 / (r21^p GCI21); ~1 in the asymptotic range
    converged: bool  # monotone and the iteration for p converged
    note: str = ""

    def as_dict(self) -> dict:
        return asdict(self)


def extrapolate(
    f_fine: float, f_coarse: float, h_fine: float, h_coarse: float, order: float
) -> float:
    """Two-grid Richardson extrapolation at a known order:
    phi_ext = (r^p phi_fine - phi_coarse) / (r^p - 1), r = h_coarse / h_fine (Roache 1998)."""
    rp = (h_coarse / h_fine) ** order
    return (rp * f_fine - f_coarse) / (rp - 1.0)


def richardson(h, phi, safety_factor: float = 1.25, max_iter: int = 200) -> RichardsonResult:
    """Observed order, extrapolated value and GCI from three meshes (any order of input)."""
    pairs = sorted(zip(map(float, h), map(float, phi), strict=True))
    if len(pairs) != 3:
        raise ValueError(f"richardson needs exactly three (h, phi) pairs, got {len(pairs)}")
    (h1, f1), (h2, f2), (h3, f3) = pairs
    if not (0 < h1 < h2 < h3):
        raise ValueError(f"mesh sizes must be positive and distinct, got {h1}, {h2}, {h3}")
    r21, r32 = h2 / h1, h3 / h2
    e21, e32 = f2 - f1, f3 - f2
    note = ""
    if e21 == 0 or e32 == 0:
        return RichardsonResult(
            (h1, h2, h3),
            (f1, f2, f3),
            math.nan,
            f1,
            0.0,
            0.0,
            False,
            math.nan,
            False,
            "two meshes give the same value: no order can be observed",
        )
    ratio = e32 / e21
    s = 1.0 if ratio > 0 else -1.0
    p = abs(math.log(abs(ratio))) / math.log(r21)
    if p < 0.05:  # q(p) is 0/0 at p = 0: start the fixed point from a first-order guess
        p = 1.0
    converged = False
    for _ in range(max_iter):
        try:
            q = math.log((r21**p - s) / (r32**p - s))
        except (ValueError, ZeroDivisionError, OverflowError):
            note = "the fixed-point iteration for p left its domain"
            break
        p_new = abs(math.log(abs(ratio)) + q) / math.log(r21)
        if abs(p_new - p) < 1e-12 * max(1.0, p):
            p = p_new
            converged = True
            break
        p = p_new
    if not converged and not note:
        note = "the fixed-point iteration for p did not converge"
    rp21 = r21**p
    rp32 = r32**p
    if rp21 == 1.0 or rp32 == 1.0:
        return RichardsonResult(
            (h1, h2, h3),
            (f1, f2, f3),
            p,
            math.nan,
            math.nan,
            math.nan,
            s < 0,
            math.nan,
            False,
            note or "zero observed order",
        )
    f_ext = extrapolate(f1, f2, h1, h2, p)
    ea21 = abs((f1 - f2) / f1) if f1 else math.inf
    ea32 = abs((f2 - f3) / f2) if f2 else math.inf
    gci21 = safety_factor * ea21 / (rp21 - 1.0)
    gci32 = safety_factor * ea32 / (rp32 - 1.0)
    asym = gci32 / (rp21 * gci21) if gci21 else math.nan
    if s < 0:
        note = (
            note + "; " if note else ""
        ) + "oscillatory convergence (e32/e21 < 0): order is only indicative"
    return RichardsonResult(
        (h1, h2, h3), (f1, f2, f3), p, f_ext, gci21, gci32, s < 0, asym, converged and s > 0, note
    )


def resolved_by_ci(phi, ci95) -> dict:
    """Whether the mesh-to-mesh changes of a statistic exceed its sampling uncertainty.

    ``phi`` (fine, medium, coarse) and ``ci95`` their 95 % intervals [lo, hi] (None: not
    known). A difference e = phi_j - phi_i of two independent estimates with half-widths
    w_i, w_j is resolved when |e| > sqrt(w_i^2 + w_j^2) (the 95 % half-width of the
    difference of two independent normal estimates). A GCI built on unresolved differences
    measures the statistic's scatter, not the discretisation error.
    """
    if ci95 is None or len(ci95) != 3 or any(c is None for c in ci95):
        return {"half_widths": None, "e21_resolved": None, "e32_resolved": None, "resolved": None}
    w = [0.5 * abs(float(c[1]) - float(c[0])) for c in ci95]
    f = [float(x) for x in phi]
    r21 = abs(f[1] - f[0]) > math.hypot(w[0], w[1])
    r32 = abs(f[2] - f[1]) > math.hypot(w[1], w[2])
    return {"half_widths": w, "e21_resolved": r21, "e32_resolved": r32, "resolved": r21 and r32}
