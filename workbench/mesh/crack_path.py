"""The surface of a grown (kinked, non-planar) sharp cage crack, from its sequence of fronts.

A grown crack is given by its fronts ``F_0, F_1, ..., F_k`` (polylines through
the cage wall, from the bore to the outer surface; ``F_0`` the initial straight
front, ``F_j`` the front after step j, each advanced along its own kinked
direction by ``workbench.fracture.growth.advance_front``). Its surface is the
initial planar crack (from the mouth on the pocket corner line to ``F_0``)
followed by one ruled strip between each pair of successive fronts: the
sections mouth, F_0, ..., F_k are lofted by OpenCASCADE with ruled faces
(``gmsh.model.occ.addThruSections(..., makeSolid=False, makeRuled=True)``,
gmsh API), then embedded and split like the planar crack (``occ.fragment`` +
gmsh's Crack plugin).

Each front is parametrised by h, its coordinate along the corner line from the
crack frame's origin (``CrackFrame.radial``), fitted by least squares with a
Legendre polynomial of degree <= ``FIT_DEGREE`` in h (the fronts are smooth:
the growth loop advances them with K smoothed along the front) and sampled at
``SAMPLES`` points over the oversize range h in [0, wall + 2 margins] (the
parts outside the solid are cut off by the fragment, as for the rectangle).

Checks (``ConfigError`` naming the front): every front runs through the wall
and advances from the previous one; two successive strips do not fold back
(angle between their advance directions < 90 deg); no strip crosses a strip
that is not its neighbour (segment-triangle tests on the sampled strips); and
the front points inside the wall lie inside the cage solid (gmsh
``model.isInside``): a front that leaves the beam is refused.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from workbench.errors import ConfigError

SAMPLES = 13  # points per front section of the lofted surface
FIT_DEGREE = 4  # Legendre degree of a front's fit in h
MIN_ADVANCE_MM = 1e-4  # a front must move at least this far from the previous one (mm)
FRONT_EDGE_TOL_MM = 5e-3  # distance (mm) within which a crack edge counts as the last front


def fit_front(points_mm: np.ndarray, origin: np.ndarray, axis: np.ndarray, field: str):
    """A front polyline (k, 3) mm as a function h -> (len(h), 3): least-squares Legendre fit in
    h = (x - origin) . axis (degree min(FIT_DEGREE, k // 4, k - 1), at least 1). Returns
    (F, h_min, h_max, max residual mm, the three Legendre fits)."""
    p = np.asarray(points_mm, dtype=float)
    if p.ndim != 2 or p.shape[1] != 3 or len(p) < 2 or not np.all(np.isfinite(p)):
        raise ConfigError(field, np.shape(p), "must be a finite (k >= 2, 3) front polyline")
    h = (p - origin) @ axis
    if np.ptp(h) <= 0:
        raise ConfigError(field, "front", "must run along the corner line (through the wall)")
    deg = max(1, min(FIT_DEGREE, len(p) // 4, len(p) - 1))
    fits = [np.polynomial.Legendre.fit(h, p[:, c], deg) for c in range(3)]

    def F(hq):
        hq = np.atleast_1d(np.asarray(hq, dtype=float))
        return np.stack([f(hq) for f in fits], axis=1)

    resid = float(np.max(np.linalg.norm(F(h) - p, axis=1)))
    return F, float(h.min()), float(h.max()), resid, fits


def _dF(fits, hq) -> np.ndarray:
    return np.stack([f.deriv()(hq) for f in fits], axis=1)


class CrackPathSurface:
    """The sampled sections (mouth, F_0, ..., F_k) of a grown crack (mm, model coordinates).

    ``sections``: (k + 2, SAMPLES, 3); ``H``: (SAMPLES,) the h of the samples;
    ``wall``: (h_lo, h_hi) of the wall along the corner line (where the checks apply).
    """

    def __init__(self, fronts_m: Sequence[np.ndarray], frame, height_mm: float, wall, field: str):
        if len(fronts_m) < 1:
            raise ConfigError(field, len(fronts_m), "needs at least one front")
        self.frame, self.field = frame, field
        self.H = np.linspace(0.0, float(height_mm), SAMPLES)
        self.wall = (float(wall[0]), float(wall[1]))
        mouth = frame.origin + np.outer(self.H, frame.radial)
        self.fits, sections, self.fit_residual_mm = [], [mouth], 0.0
        t = self.wall[1] - self.wall[0]
        for k, f in enumerate(fronts_m):
            name = f"{field}[{k}]"
            F, lo, hi, resid, fits = fit_front(
                np.asarray(f) * 1e3, frame.origin, frame.radial, name
            )
            if lo > self.wall[0] + 0.1 * t or hi < self.wall[1] - 0.1 * t:
                raise ConfigError(
                    name,
                    f"h in [{lo:.3f}, {hi:.3f}] mm",
                    f"must run through the wall, h in [{self.wall[0]:.3f}, {self.wall[1]:.3f}] mm"
                    " along the corner line (bore to outer surface)",
                )
            self.fits.append(fits)
            self.fit_residual_mm = max(self.fit_residual_mm, resid)
            sections.append(F(self.H))
        self.sections = np.array(sections)
        self._check_geometry()

    # ------------------------------------------------------------ geometry
    @property
    def n_fronts(self) -> int:
        return len(self.fits)

    def front(self, k: int, hq) -> np.ndarray:
        hq = np.atleast_1d(np.asarray(hq, dtype=float))
        return np.stack([f(hq) for f in self.fits[k]], axis=1)

    def previous(self, k: int, hq) -> np.ndarray:
        """The section before front k at h (the mouth line for k = 0)."""
        hq = np.atleast_1d(np.asarray(hq, dtype=float))
        if k == 0:
            return self.frame.origin + np.outer(hq, self.frame.radial)
        return self.front(k - 1, hq)

    def last_front_frame(self, points_mm: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(normal, advance direction) (s, 3) at points on the last front: the last strip's
        advance v = F_k(h) - F_(k-1)(h) and its normal F_k'(h) x v (= radial x d for a
        planar crack, the frame's normal)."""
        k = self.n_fronts - 1
        h = (np.asarray(points_mm) - self.frame.origin) @ self.frame.radial
        v = self.front(k, h) - self.previous(k, h)
        n = np.cross(_dF(self.fits[k], h), v)
        n /= np.linalg.norm(n, axis=1, keepdims=True)
        return n, v / np.linalg.norm(v, axis=1, keepdims=True)

    def strip_normal(self, point_mm: np.ndarray) -> np.ndarray:
        """Normal (oriented as the frame normal) of the strip nearest to ``point_mm``."""
        d = np.linalg.norm(
            0.5 * (self.sections[1:] + self.sections[:-1]) - np.asarray(point_mm), axis=2
        )
        j, i = np.unravel_index(int(np.argmin(d)), d.shape)
        i = min(max(i, 1), SAMPLES - 2)
        a, b = self.sections[j], self.sections[j + 1]
        t = (a[i + 1] - a[i - 1]) + (b[i + 1] - b[i - 1])
        n = np.cross(t, b[i] - a[i])
        return n / np.linalg.norm(n)

    def last_front_samples(self, n: int = 400) -> np.ndarray:
        return self.front(self.n_fronts - 1, np.linspace(self.H[0], self.H[-1], n))

    def depth_mm(self) -> float:
        """Distance (mm) of the last front's mid-wall point from the corner line (the mouth)."""
        x = self.front(self.n_fronts - 1, [0.5 * sum(self.wall)])[0] - self.frame.origin
        return float(np.linalg.norm(x - (x @ self.frame.radial) * self.frame.radial))

    # ------------------------------------------------------------ checks
    def _in_wall(self) -> np.ndarray:
        return (self.H >= self.wall[0]) & (self.H <= self.wall[1])

    def _check_geometry(self) -> None:
        S, inw = self.sections, self._in_wall()
        adv = S[1:] - S[:-1]  # (strips, SAMPLES, 3)
        step = np.linalg.norm(adv, axis=2)
        for j in range(len(adv)):
            if np.min(step[j][inw]) < MIN_ADVANCE_MM:
                raise ConfigError(
                    f"{self.field}[{j}]",
                    f"advance {np.min(step[j][inw]):.2e} mm",
                    f"each front must advance >= {MIN_ADVANCE_MM} mm from the previous one"
                    " (the mouth for front 0) at every point through the wall",
                )
        for j in range(1, len(adv)):
            cos = np.einsum("ij,ij->i", adv[j], adv[j - 1]) / (step[j] * step[j - 1])
            if np.min(cos[inw]) <= 0:
                raise ConfigError(
                    f"{self.field}[{j}]",
                    f"kink {np.degrees(np.arccos(np.clip(np.min(cos[inw]), -1, 1))):.1f} deg",
                    "the crack path folds back on itself: successive advances must turn by < 90 deg",
                )
        tris = [_strip_triangles(S[j], S[j + 1]) for j in range(len(adv))]
        for j in range(len(adv)):
            segs = _strip_segments(S[j], S[j + 1])
            for i in range(j - 1):  # strips that are not neighbours
                if _segments_hit_triangles(segs, tris[i]):
                    raise ConfigError(
                        f"{self.field}[{j}]",
                        f"strip {j} crosses strip {i}",
                        "the crack path must not intersect itself",
                    )

    def check_inside(self, gmsh, volume_tag: int) -> None:
        """Refuse a front whose points inside the wall lie outside the cage solid (gmsh isInside)."""
        inner = (self.H > self.wall[0] + 0.05 * np.ptp(self.wall)) & (
            self.H < self.wall[1] - 0.05 * np.ptp(self.wall)
        )
        for k in range(self.n_fronts):
            for x in self.sections[k + 1][inner]:
                if gmsh.model.isInside(3, volume_tag, x.tolist()) != 1:
                    raise ConfigError(
                        f"{self.field}[{k}]",
                        f"point {np.round(x, 4).tolist()} mm",
                        "lies outside the cage: the crack path must stay inside its beam"
                        " (stop the growth at the ligament limit before the front cuts through)",
                    )

    # ------------------------------------------------------------ gmsh
    def add_to_occ(self, occ) -> list[int]:
        """The ruled strips (surface tags) through the sections, lofted by OCC."""
        wires = []
        for sec in self.sections:
            pts = [occ.addPoint(*x) for x in sec]
            wires.append(occ.addWire([occ.addSpline(pts)]))
        out = occ.addThruSections(wires, makeSolid=False, makeRuled=True)
        return [t for d, t in out if d == 2]


def _strip_triangles(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(2 (n-1), 3, 3) triangles of the strip between sampled sections a and b."""
    t1 = np.stack([a[:-1], a[1:], b[:-1]], axis=1)
    t2 = np.stack([a[1:], b[1:], b[:-1]], axis=1)
    return np.concatenate([t1, t2])


def _strip_segments(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """(k, 2, 3) edges of the strip's triangles (along the sections, across and diagonal)."""
    return np.concatenate(
        [
            np.stack([a[:-1], a[1:]], axis=1),
            np.stack([b[:-1], b[1:]], axis=1),
            np.stack([a, b], axis=1),
            np.stack([a[1:], b[:-1]], axis=1),
        ]
    )


def _segments_hit_triangles(segs: np.ndarray, tris: np.ndarray, eps: float = 1e-12) -> bool:
    """Any segment crossing any triangle (Moller & Trumbore, J. Graphics Tools 2 (1997) 21)."""
    p0, d = segs[:, None, 0], (segs[:, 1] - segs[:, 0])[:, None]
    v0, e1, e2 = tris[None, :, 0], (tris[:, 1] - tris[:, 0])[None], (tris[:, 2] - tris[:, 0])[None]
    pv = np.cross(d, e2)
    det = np.einsum("stk,stk->st", e1, pv)
    ok = np.abs(det) > eps
    inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
    tv = p0 - v0
    u = np.einsum("stk,stk->st", tv, pv) * inv
    qv = np.cross(tv, e1)
    v = np.einsum("stk,stk->st", d, qv) * inv
    t = np.einsum("stk,stk->st", e2, qv) * inv
    hit = ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t >= 0) & (t <= 1)
    return bool(np.any(hit))
