"""Stress intensity factors along a 3D crack front by displacement extrapolation.

Near the front of a crack in a linear-elastic solid the displacement JUMP
across the faces, Delta u = u(+) - u(-), at a distance r behind the front in
the plane normal to it is (Williams 1957; Irwin 1957; Anderson, Fracture
Mechanics, 4th ed., 2017, Table 2.2, evaluated at theta = +-pi)::

    Delta u_2 = (kappa + 1)/mu * K_I   * sqrt(r / 2 pi)      (opening,  e2)
    Delta u_1 = (kappa + 1)/mu * K_II  * sqrt(r / 2 pi)      (sliding,  e1)
    Delta u_3 = 4/mu           * K_III * sqrt(r / 2 pi)      (tearing,  e3)

with mu = E / 2(1 + nu) and kappa = 3 - 4 nu (plane strain) or
(3 - nu)/(1 + nu) (plane stress). Hence the apparent factors

    K_I*(r)   = mu/(kappa + 1) * sqrt(2 pi / r) * Delta u_2
              = E / (8 (1 - nu^2)) * sqrt(2 pi / r) * Delta u_2     (plane strain)
    K_II*(r)  = mu/(kappa + 1) * sqrt(2 pi / r) * Delta u_1
    K_III*(r) = mu/4           * sqrt(2 pi / r) * Delta u_3

and K = lim_{r -> 0} K*(r), found by a least-squares line K*(r) = K + b r over
a window of distances behind the front (Chan, Tuba & Wilson, Eng. Fract.
Mech. 2 (1970) 1-17; the ANSYS KCALC procedure).

**This module uses the jump**, u(+) - u(-), which is twice the displacement of
one face. The formulas written for one face's displacement carry twice the
factor above; applying them to the jump doubles K, the classic error. The
factor is explicit: ``jump_factor`` (= 2, the ratio of the jump to one face's
displacement) divides the one-face formula K = 2 mu/(kappa + 1) sqrt(2 pi/r) u;
``jump_factor=1`` reproduces the error, which the verification suite uses to
prove that it can fail.

Sampling: each face's displacement is interpolated (linearly, on its own
triangles) at points x_s - r e1 on the line through the station along -e1,
i.e. in the plane normal to the front, and the jump is taken between the two
interpolated values. With linear tetrahedra the r^(1/2) field is represented
poorly in the first element behind the front (the displacement is linear
there, so K*(r) -> 0 as r -> 0). On a sharp front the default window starts at one element
(r = h) and the fit's c h/r term models that deficit; it ends at n elements or at half the
ligament ahead of the station, whichever is nearer (``ligament_fraction``,
``front_ligament``): measured against the interaction integral on the cage's 0.47 mm
ligament (docs/theory/crack_loading.md). On a slot it starts at two elements
(``exclude_first``) and has no ligament bound (the window of before).

Slots (``CrackFront.sharp == False``): the faces are the flanks of a notch of
finite width and the "front" is the notch-root line. The same formula applied
to the flank displacements measures a *notch apparent K*: it tends to the
crack's K only where r >> width, and has no r -> 0 limit of its own (a notch
has no singularity). ``cage_sif`` therefore always also reports the notch-root
stress (``notch_root_stress``), which is what a slot's fatigue actually follows.
"""

from __future__ import annotations

import logging
import math
from dataclasses import dataclass, field

import numpy as np

from workbench.errors import ConfigError
from workbench.mesh import names
from workbench.mesh.model import Mesh

MPA_SQRT_M = 1e6  # Pa*sqrt(m) per MPa*sqrt(m)
# Smallest r / h(r) at the far end of the fit window (h(r) the face-element size
# there) for which the extrapolation was verified: 4.8-9 on the specimens (K within
# 2.5 %); 3.5 on a SENT graded like the cage (K 9 % low), 1.4 on the cage mesh
# (docs/theory/fracture.md). Below it a warning is logged and kept in ``meta``.
MIN_R_OVER_H = 4.0
# Sharp fronts, integer window: the far end of the fit window at most this fraction of the
# ligament ahead of the station (the distance along e1 to the body's surface), but at least
# MIN_FIT_SPAN_ELEMENTS element sizes beyond its start (three fitted terms need three
# elements of data). The near-tip expansion K + b r + ... holds over a fraction of the
# shorter of crack and ligament; on the cage's 0.47 mm ligament K*(r) bends away from it
# beyond about half of it (measured against the interaction integral for fractions 0.4-1.0:
# docs/theory/crack_loading.md, "The extraction checked by the interaction integral").
LIGAMENT_FRACTION = 0.5
# face elements at the window's far end at most this multiple of the front size: a
# constant-size zone (a short window there is the ligament's bound, not a graded mesh)
GRADED_FAR_END = 1.5
MIN_FIT_SPAN_ELEMENTS = 3.0

log = logging.getLogger(__name__)


# ----------------------------------------------------------------- physics
def kolosov_kappa(nu: float, plane: str = "strain") -> float:
    """Kolosov constant: kappa = 3 - 4 nu (plane strain), (3 - nu)/(1 + nu) (plane stress).

    Source: Anderson, Fracture Mechanics (2017), Table 2.2. Dimensionless.
    """
    if plane == "strain":
        return 3.0 - 4.0 * nu
    if plane == "stress":
        return (3.0 - nu) / (1.0 + nu)
    raise ConfigError("plane", plane, "must be 'strain' or 'stress'")


def effective_modulus(E: float, nu: float, plane: str = "strain") -> float:
    """E' = E / (1 - nu^2) (plane strain) or E (plane stress), Pa; G = K_I^2 / E' (Irwin)."""
    return E / (1.0 - nu**2) if plane == "strain" else E


def jump_coefficients(
    E: float, nu: float, plane: str = "strain", jump_factor: float = 2.0
) -> np.ndarray:
    """Coefficients c (modes II, I, III) with K*(r) = c * sqrt(2 pi / r) * Delta u (Pa/m -> Pa sqrt m).

    One face:  K_I = 2 mu/(kappa+1) sqrt(2 pi/r) u_2,  K_III = mu/2 sqrt(2 pi/r) u_3.
    Jump:      divide by ``jump_factor`` = Delta u / u_face = 2 (Williams field is
    antisymmetric in theta = +-pi). E in Pa; returns (c_II, c_I, c_III) in Pa.
    """
    if not (math.isfinite(jump_factor) and jump_factor > 0):
        raise ConfigError("jump_factor", jump_factor, "must be a positive number (2 for the jump)")
    mu = E / (2.0 * (1.0 + nu))
    kappa = kolosov_kappa(nu, plane)
    c_in_plane = 2.0 * mu / (kappa + 1.0) / jump_factor
    c_tear = 0.5 * mu / jump_factor
    return np.array([c_in_plane, c_in_plane, c_tear])


# ----------------------------------------------------------------- result
@dataclass
class SIFResult:
    """K_I, K_II, K_III (Pa sqrt m) at every station of one crack front.

    s:        arc length along the front (m), from its first station.
    points:   (ns, 3) station coordinates (m).
    K_I, K_II, K_III: (ns,) extrapolated factors (Pa sqrt m); NaN where no
              sample could be taken.
    residual: (ns, 3) rms misfit of the line K*(r) = K + b r over the window,
              relative to max(|K_I|, |K_II|, |K_III|) at the station.
    slope:    (ns, 3) b of that line (Pa sqrt m / m).
    window:   (ns, 2) r_min, r_max used (m).
    n_samples:(ns,) samples in the fit.
    sharp:    False for a slot: the K are then a notch apparent K.
    """

    s: np.ndarray
    points: np.ndarray
    K_I: np.ndarray
    K_II: np.ndarray
    K_III: np.ndarray
    residual: np.ndarray
    slope: np.ndarray
    window: np.ndarray
    n_samples: np.ndarray
    sharp: bool = True
    plane: str = "strain"
    jump_factor: float = 2.0
    meta: dict = field(default_factory=dict)

    def _interior(self, margin: float = 0.0) -> np.ndarray:
        L = self.s[-1] if len(self.s) else 0.0
        keep = (self.s >= margin * L) & (self.s <= (1 - margin) * L)
        return keep & np.isfinite(self.K_I)

    def mean(self, margin: float = 0.0) -> np.ndarray:
        """Front mean of (K_I, K_II, K_III), stations within ``margin`` (fraction of length) of the ends left out."""
        k = self._interior(margin)
        return np.array([np.mean(self.K_I[k]), np.mean(self.K_II[k]), np.mean(self.K_III[k])])

    def max(self, margin: float = 0.0) -> np.ndarray:
        """Front maximum of |K| per mode, signed as at the station where it occurs."""
        k = self._interior(margin)
        out = []
        for arr in (self.K_I[k], self.K_II[k], self.K_III[k]):
            out.append(arr[np.argmax(np.abs(arr))] if arr.size else math.nan)
        return np.array(out)

    def at(self, fraction: float = 0.5) -> np.ndarray:
        """(K_I, K_II, K_III) interpolated at a fraction of the front length (0.5 = mid-front)."""
        k = np.isfinite(self.K_I)
        target = fraction * self.s[-1]
        return np.array(
            [np.interp(target, self.s[k], arr[k]) for arr in (self.K_I, self.K_II, self.K_III)]
        )

    _ARRAYS = ("s", "points", "K_I", "K_II", "K_III", "residual", "slope", "window", "n_samples")

    def save(self, path) -> None:
        """Write atomically as NPZ (arrays) + a JSON header; no pickles."""
        import io
        import json

        from workbench.storage import atomic_write_bytes

        header = {
            "format": "workbench.SIFResult",
            "version": 1,
            "sharp": self.sharp,
            "plane": self.plane,
            "jump_factor": self.jump_factor,
            "meta": self.meta,
        }
        buf = io.BytesIO()
        np.savez_compressed(
            buf,
            header_json=np.frombuffer(json.dumps(header).encode(), dtype=np.uint8),
            **{k: getattr(self, k) for k in self._ARRAYS},
        )
        atomic_write_bytes(path, buf.getvalue())

    @classmethod
    def load(cls, path) -> SIFResult:
        """Read a result written by ``save`` (``CacheError`` if it is not one)."""
        import json
        import zipfile

        from workbench.errors import CacheError

        try:
            with np.load(path, allow_pickle=False) as z:
                header = json.loads(bytes(z["header_json"]).decode())
                arrays = {k: z[k] for k in cls._ARRAYS}
        except (OSError, KeyError, ValueError, zipfile.BadZipFile) as err:
            raise CacheError(f"{path}: not a SIF result ({type(err).__name__}: {err})") from err
        if header.get("format") != "workbench.SIFResult":
            raise CacheError(f"{path}: not a SIF result (format {header.get('format')!r})")
        return cls(
            **arrays,
            sharp=header["sharp"],
            plane=header["plane"],
            jump_factor=header["jump_factor"],
            meta=header.get("meta", {}),
        )

    def plot_front(self, ax=None):
        """K_I, K_II, K_III (MPa sqrt m) against the position along the front (mm); returns the axes."""
        if ax is None:
            import matplotlib.pyplot as plt

            _, ax = plt.subplots(figsize=(6, 3.5))
        for name in ("K_I", "K_II", "K_III"):
            ax.plot(self.s * 1e3, getattr(self, name) / MPA_SQRT_M, marker=".", label=name)
        ax.set_xlabel("position along the front (mm)")
        ax.set_ylabel("K (MPa$\\sqrt{m}$)" if self.sharp else "notch apparent K (MPa$\\sqrt{m}$)")
        ax.legend()
        return ax

    def as_dict(self) -> dict:
        """JSON-able summary in MPa sqrt m (per-station arrays as lists)."""
        c = 1.0 / MPA_SQRT_M
        mid, mean, mx = self.at(0.5) * c, self.mean() * c, self.max() * c
        return {
            "units": "MPa*sqrt(m)",
            "method": self.meta.get("method", "displacement_extrapolation"),
            "displacement": "jump u(+)-u(-)",
            "jump_factor": self.jump_factor,
            "plane": self.plane,
            "sharp": self.sharp,
            "mid": {"K_I": mid[0], "K_II": mid[1], "K_III": mid[2]},
            "mean": {"K_I": mean[0], "K_II": mean[1], "K_III": mean[2]},
            "max": {"K_I": mx[0], "K_II": mx[1], "K_III": mx[2]},
            "stations": {
                "s_mm": (self.s * 1e3).tolist(),
                "K_I": (self.K_I * c).tolist(),
                "K_II": (self.K_II * c).tolist(),
                "K_III": (self.K_III * c).tolist(),
                "fit_residual": self.residual.max(axis=1).tolist(),
            },
            **({"meta": self.meta} if self.meta else {}),
        }


# ----------------------------------------------------------------- sampling
def _face_sampler(points: np.ndarray, tris: np.ndarray):
    """Return f(origin, R, xi, radius) -> (nodes (k, 3), weights (k, 3)) of face points.

    The face is projected on the plane (e1, e3) of the frame R (rows e1, e2, e3)
    through ``origin``; each query point (xi_k, 0) is located in a projected
    triangle by its barycentric coordinates.
    """
    from scipy.spatial import cKDTree

    centroids = points[tris].mean(axis=1)
    tree = cKDTree(centroids)
    ext = np.linalg.norm(points[tris] - centroids[:, None, :], axis=2).max()

    def sample(origin, R, xi, radius):
        cand = np.asarray(tree.query_ball_point(origin, radius + ext), dtype=np.int64)
        nodes = np.full((len(xi), 3), -1, dtype=np.int64)
        weights = np.zeros((len(xi), 3))
        if cand.size == 0:
            return nodes, weights
        P = (points[tris[cand]] - origin) @ R.T  # (c, 3, 3) local coords
        a, b, c = P[:, 0, [0, 2]], P[:, 1, [0, 2]], P[:, 2, [0, 2]]
        v0, v1 = b - a, c - a
        det = v0[:, 0] * v1[:, 1] - v0[:, 1] * v1[:, 0]
        good = np.abs(det) > 1e-30
        for k, x in enumerate(xi):
            q = np.array([x, 0.0]) - a
            l1 = (q[:, 0] * v1[:, 1] - q[:, 1] * v1[:, 0]) / np.where(good, det, 1.0)
            l2 = (v0[:, 0] * q[:, 1] - v0[:, 1] * q[:, 0]) / np.where(good, det, 1.0)
            l0 = 1.0 - l1 - l2
            lam = np.stack([l0, l1, l2], axis=1)
            inside = good & (lam.min(axis=1) >= -1e-9)
            if not inside.any():
                continue
            j = np.flatnonzero(inside)
            j = j[np.argmax(lam[j].min(axis=1))]  # the most interior candidate
            nodes[k] = tris[cand[j]]
            weights[k] = lam[j]
        return nodes, weights

    return sample


def _local_size(points: np.ndarray, tris: np.ndarray, node: int) -> float:
    """Mean edge length of the face triangles touching ``node`` (m).

    A slot's front node lies on the root, not on the flanks: then the eight
    flank triangles nearest to it are used.
    """
    t = tris[np.any(tris == node, axis=1)]
    if t.size == 0:
        d = np.linalg.norm(points[tris].mean(axis=1) - points[node], axis=1)
        t = tris[np.argsort(d)[:8]]
    p = points[t]
    e = np.concatenate([p[:, 1] - p[:, 0], p[:, 2] - p[:, 1], p[:, 0] - p[:, 2]])
    return float(np.linalg.norm(e, axis=1).mean())


def _split_flanks(points, tris, e2_mean, origin):
    """Split a slot's flank facets into the +e2 and -e2 flanks."""
    side = (points[tris].mean(axis=1) - origin) @ e2_mean
    return tris[side > 0], tris[side <= 0]


def crack_faces(mesh: Mesh, front_index: int) -> tuple[np.ndarray, np.ndarray]:
    """Facets (plus, minus) of crack ``front_index`` (sharp crack or slot flanks)."""
    i = front_index
    cf = mesh.crack_fronts[i]
    if cf.sharp:
        return mesh.facets(names.crack_face(i, "plus")), mesh.facets(names.crack_face(i, "minus"))
    flanks = mesh.facets(names.crack_faces(i))
    return _split_flanks(mesh.points, flanks, cf.e2.mean(axis=0), cf.points.mean(axis=0))


@dataclass
class _StationSamples:
    """The sample points of one front station: distances r behind the front, for each face
    the nodes and barycentric weights of each sample, which samples both faces hold (ok),
    the local size h, the station frame R (rows e1, e2, e3) and the grading diagnostics."""

    r: np.ndarray
    faces: tuple  # ((nodes (s, 3), weights (s, 3)) plus, (nodes, weights) minus)
    ok: np.ndarray
    h: float
    R: np.ndarray
    grading: float = math.nan
    r_over_h: float = math.nan


def _station_samples(
    mesh, cf, k, R, samplers, all_faces, window, exclude_first, samples, r_cap=math.inf
):
    """Where station ``k`` samples the face jump (``stress_intensity``, ``sif_operator``).

    ``r_cap``: the far end an integer window may reach at most (m; ``ligament_fraction`` x
    the ligament ahead of the station, inf: no bound), kept at least
    ``MIN_FIT_SPAN_ELEMENTS`` element sizes beyond the window's start."""
    x_s = cf.points[k]
    if isinstance(window, (int, np.integer)):
        h = _local_size(mesh.points, all_faces, int(cf.nodes[k]))
        r_lo, r_hi = (2.0 * h if exclude_first else h), window * h
        if math.isfinite(r_cap):
            r_hi = min(r_hi, max(r_cap, r_lo + MIN_FIT_SPAN_ELEMENTS * h))
    else:
        r_lo, r_hi = window
        h = r_lo
    r = np.linspace(r_lo, r_hi, samples)
    ok = np.ones(samples, bool)
    faces = []
    grading = r_over_h = math.nan
    for sign, sampler in zip((1.0, -1.0), samplers, strict=True):
        nodes, w = sampler(x_s, R, -r, r_hi)
        ok &= nodes[:, 0] >= 0
        faces.append((nodes, w))
        if sign > 0 and ok.any():  # element size at the far end of the window
            tri = nodes[np.flatnonzero(ok)[-1]]
            q = mesh.points[tri]
            h_far = float(np.mean(np.linalg.norm(q - np.roll(q, 1, axis=0), axis=1)))
            h_near = _local_size(mesh.points, all_faces, int(cf.nodes[k]))
            grading = h_far / h_near
            r_over_h = r[np.flatnonzero(ok)[-1]] / h_far
    return _StationSamples(r, tuple(faces), ok, h, R, grading, r_over_h)


def _boundary_triangles(tets: np.ndarray) -> np.ndarray:
    """(k, 3) the faces of ``tets`` that belong to one tetrahedron only (its boundary)."""
    f = np.concatenate(
        [tets[:, [1, 2, 3]], tets[:, [0, 3, 2]], tets[:, [0, 1, 3]], tets[:, [0, 2, 1]]]
    )
    key = np.sort(f, axis=1)
    order = np.lexsort(key.T[::-1])
    key = key[order]
    new = np.ones(len(key) + 1, dtype=bool)
    new[1:-1] = np.any(key[1:] != key[:-1], axis=1)
    start = np.flatnonzero(new[:-1])
    counts = np.diff(np.flatnonzero(new))
    return f[order[start[counts == 1]]]


def front_ligament(mesh: Mesh, front_index: int = 0, reach: float | None = None) -> np.ndarray:
    """(ns,) the ligament ahead of each station of front ``front_index``: the distance along
    its e1 (the direction of crack advance) from the station to the first boundary surface of
    the body (m), inf where none lies within ``reach`` (m; default: the whole body).

    A ray cast (Moller & Trumbore 1997) against the boundary triangles of the elements near
    the front; hits closer than half the station's element size (the front's own faces, a
    free surface the end stations lie on) are ignored."""
    cf = mesh.crack_fronts[front_index]
    P, tets = mesh.points, mesh.tets
    if reach is None:
        sel = tets
    else:
        from scipy.spatial import cKDTree

        d, _ = cKDTree(cf.points).query(P, distance_upper_bound=2.0 * reach)
        sel = tets[np.any(np.isfinite(d)[tets], axis=1)]
    tri = _boundary_triangles(sel)
    a, b, c = P[tri[:, 0]], P[tri[:, 1]], P[tri[:, 2]]
    e1, e2 = b - a, c - a
    seg = np.linalg.norm(np.diff(cf.points, axis=0), axis=1)
    h_min = 0.5 * float(np.median(seg)) if seg.size else 0.0
    out = np.full(len(cf.points), np.inf)
    for k, (x, d) in enumerate(zip(cf.points, cf.e1, strict=True)):
        pv = np.cross(d, e2)
        det = np.einsum("ij,ij->i", e1, pv)
        ok = np.abs(det) > 1e-12 * np.einsum("ij,ij->i", e1, e1)
        inv = np.where(ok, 1.0 / np.where(ok, det, 1.0), 0.0)
        tv = x - a
        u = np.einsum("ij,ij->i", tv, pv) * inv
        qv = np.cross(tv, e1)
        v = (qv @ d) * inv
        t = np.einsum("ij,ij->i", e2, qv) * inv
        hit = ok & (u >= 0) & (v >= 0) & (u + v <= 1) & (t > h_min)
        if reach is not None:
            hit &= t <= reach
        if hit.any():
            out[k] = float(t[hit].min())
    return out


def _window_plan(mesh, front_index, window, exclude_first, ligament_fraction):
    """(exclude_first, r_cap (ns,)) of an extraction: ``exclude_first`` None = True for a slot,
    False for a sharp front (its c h/r term models the first element's deficit); r_cap =
    ``ligament_fraction`` x the ligament ahead of each station for a sharp front and an
    integer window, else inf."""
    cf = mesh.crack_fronts[front_index]
    excl = (not cf.sharp) if exclude_first is None else bool(exclude_first)
    ns = len(cf.points)
    if ligament_fraction is None or not cf.sharp or not isinstance(window, (int, np.integer)):
        return excl, np.full(ns, np.inf)
    if not (math.isfinite(ligament_fraction) and ligament_fraction > 0):
        raise ConfigError(
            "ligament_fraction", ligament_fraction, "must be a positive number or None"
        )
    seg = np.linalg.norm(np.diff(cf.points, axis=0), axis=1)
    h = float(np.max(seg)) if seg.size else 0.0
    # the bound matters only where fraction x ligament < window x h
    reach = 2.0 * window * max(h, 1e-12) / ligament_fraction
    return excl, ligament_fraction * front_ligament(mesh, front_index, reach)


def _arc_length(points: np.ndarray) -> np.ndarray:
    """(ns,) arc length of the stations along the front from its first one (m)."""
    seg = np.linalg.norm(np.diff(points, axis=0), axis=1)
    return np.concatenate([[0.0], np.cumsum(seg)])


def _check_window_fit(window, fit: str) -> None:
    if isinstance(window, (int, np.integer)) and not isinstance(window, bool):
        if window < 2:
            raise ConfigError("window", window, "an element count must be >= 2")
    else:
        r0, r1 = window
        if not (0 < r0 < r1):
            raise ConfigError("window", window, "need 0 < r_min < r_max (m)")
    if fit not in ("linear", "linear+1/r"):
        raise ConfigError("fit", fit, "must be 'linear' or 'linear+1/r'")


def _fit_matrix(rr: np.ndarray, h: float, fit: str) -> np.ndarray:
    """Columns of the least-squares line K*(r) = K + b r (+ c h / r)."""
    cols = [np.ones_like(rr), rr] + ([h / rr] if fit == "linear+1/r" else [])
    return np.stack(cols, axis=1)


@dataclass
class SIFOperator:
    """K along one crack front as a linear map of the displacement: K = G u.

    The displacement extrapolation of ``stress_intensity`` is linear in u: the sample
    points, their barycentric weights, the fit window and the least-squares line are set
    by the mesh alone. ``matrix`` (3 ns, 3 n_nodes) gives, for station j, the rows 3 j + 0,
    1, 2 = K_I, K_II, K_III (Pa sqrt m per m); ``valid`` (ns,) the stations with a fit
    (others give rows of zeros and should be read as NaN); ``nodes`` the mesh nodes the map
    reads (the crack-face nodes near the front).
    """

    matrix: object  # scipy.sparse.csr_matrix
    station_s: np.ndarray
    valid: np.ndarray
    nodes: np.ndarray
    sharp: bool
    meta: dict = field(default_factory=dict)

    @property
    def n_stations(self) -> int:
        return int(self.valid.size)

    def apply(self, u: np.ndarray) -> np.ndarray:
        """(ns, 3) K_I, K_II, K_III (Pa sqrt m) of the displacement u (3 n_nodes,) or
        (ns, 3, m) of u (3 n_nodes, m); NaN at the stations without a fit."""
        K = np.asarray(self.matrix @ u)
        K = K.reshape((self.n_stations, 3) + K.shape[1:])
        K[~self.valid] = np.nan
        return K

    def restricted(self, nodes: np.ndarray) -> np.ndarray:
        """(3 ns, 3 len(nodes)) dense: the columns of ``matrix`` of the given nodes' DOFs, in
        their order. Raises when the map reads a node not in ``nodes``."""
        nodes = np.asarray(nodes, dtype=np.int64)
        missing = np.setdiff1d(self.nodes, nodes)
        if missing.size:
            raise ConfigError(
                "nodes",
                f"{missing.size} of the {self.nodes.size} nodes K reads",
                "must hold every crack-face node near the front (the reduction's recovery nodes)",
            )
        cols = (3 * nodes[:, None] + np.arange(3)).ravel()
        return np.asarray(self.matrix[:, cols].todense())


def sif_operator(
    mesh: Mesh,
    front_index: int = 0,
    E: float | None = None,
    nu: float | None = None,
    window: tuple[float, float] | int = 20,
    exclude_first: bool | None = None,
    plane: str = "strain",
    jump_factor: float = 2.0,
    fit: str = "linear+1/r",
    samples: int = 24,
    ligament_fraction: float | None = LIGAMENT_FRACTION,
) -> SIFOperator:
    """The ``SIFOperator`` G of ``stress_intensity`` with the same options: G u equals
    ``stress_intensity(mesh, u, ...)``'s K at every station with a fit.

    Row of station j, mode c: sum over the samples s, the faces (sign +-1) and their
    triangle nodes n of  P[0, s] c_c sqrt(2 pi / r_s) sign w_sn R_c,  with P the pseudo-inverse
    of the fit matrix (``_fit_matrix``), c_c the jump coefficients and R_c the row of the
    station frame of mode c (e1 sliding II, e2 opening I, e3 tearing III).
    """
    import scipy.sparse as sp

    checked_sif_inputs(mesh, np.zeros(3 * mesh.n_nodes), E, nu, front_index)
    _check_window_fit(window, fit)
    coef = jump_coefficients(E, nu, plane, jump_factor)
    cf = mesh.crack_fronts[front_index]
    plus, minus = crack_faces(mesh, front_index)
    samplers = (_face_sampler(mesh.points, plus), _face_sampler(mesh.points, minus))
    all_faces = np.concatenate([plus, minus])
    R_all = cf.local_frame()
    ns = len(cf.points)
    rows, cols, vals = [], [], []
    valid = np.zeros(ns, dtype=bool)
    # output row order (K_I, K_II, K_III) = local axes (e2, e1, e3)
    out_of_axis = {1: 0, 0: 1, 2: 2}
    exclude_first, r_cap = _window_plan(mesh, front_index, window, exclude_first, ligament_fraction)
    for k in range(ns):
        smp = _station_samples(
            mesh, cf, k, R_all[k], samplers, all_faces, window, exclude_first, samples, r_cap[k]
        )
        ok = smp.ok
        if ok.sum() < 4:
            continue
        valid[k] = True
        rr = smp.r[ok]
        P0 = np.linalg.pinv(_fit_matrix(rr, smp.h, fit))[0]  # (s_ok,) K = P0 . K*
        amp = P0 * np.sqrt(2.0 * math.pi / rr)  # (s_ok,)
        for sign, (nodes, w) in zip((1.0, -1.0), smp.faces, strict=True):
            nd, ww = nodes[ok], w[ok]  # (s_ok, 3)
            for axis in range(3):
                c = coef[axis] * sign * amp[:, None] * ww  # (s_ok, 3) per node
                for d in range(3):
                    rows.append(np.full(nd.size, 3 * k + out_of_axis[axis]))
                    cols.append((3 * nd + d).ravel())
                    vals.append((c * smp.R[axis, d]).ravel())
    n_dof = 3 * mesh.n_nodes
    if rows:
        M = sp.coo_matrix(
            (np.concatenate(vals), (np.concatenate(rows), np.concatenate(cols))),
            shape=(3 * ns, n_dof),
        ).tocsr()  # (duplicates summed)
    else:
        M = sp.csr_matrix((3 * ns, n_dof))
    M.eliminate_zeros()
    nodes = np.unique(M.indices // 3)
    s = _arc_length(cf.points)
    meta = {
        "front_index": front_index,
        "window": window if not isinstance(window, tuple) else list(window),
        "exclude_first": exclude_first,
        "ligament_fraction": ligament_fraction,
        "fit": fit,
        "plane": plane,
        "jump_factor": float(jump_factor),
        "samples": int(samples),
    }
    return SIFOperator(M, s, valid, nodes, bool(cf.sharp), meta)


# ----------------------------------------------------------------- main entry
def checked_sif_inputs(mesh, u, E, nu, front_index: int) -> np.ndarray:
    """The checks every K extraction makes of its inputs; returns ``u`` as a float array.

    E > 0 (Pa) and -1 < nu < 0.5 given, ``front_index`` a front of the mesh, ``u`` of shape
    (3 n_nodes,).
    """
    if E is None or nu is None:
        raise ConfigError(
            "E/nu", (E, nu), "give the material's Young's modulus (Pa) and Poisson's ratio"
        )
    if not (E > 0 and -1 < nu < 0.5):
        raise ConfigError("E/nu", (E, nu), "need E > 0 (Pa) and -1 < nu < 0.5")
    if not 0 <= front_index < len(mesh.crack_fronts):
        raise ConfigError(
            "front_index", front_index, f"mesh has {len(mesh.crack_fronts)} crack fronts"
        )
    u = np.asarray(u, dtype=float)
    if u.shape != (3 * mesh.n_nodes,):
        raise ConfigError("u", u.shape, f"must have shape ({3 * mesh.n_nodes},)")
    return u


def stress_intensity(
    mesh: Mesh,
    u: np.ndarray,
    front_index: int = 0,
    E: float | None = None,
    nu: float | None = None,
    window: tuple[float, float] | int = 20,
    exclude_first: bool | None = None,
    plane: str = "strain",
    jump_factor: float = 2.0,
    fit: str = "linear+1/r",
    samples: int = 24,
    ligament_fraction: float | None = LIGAMENT_FRACTION,
    stations: np.ndarray | None = None,
) -> SIFResult:
    """K_I, K_II, K_III at every station of ``mesh.crack_fronts[front_index]``.

    Parameters
    ----------
    mesh, u:       the cracked mesh and a displacement vector (3n,) (m), dof = 3 node + comp.
    E, nu:         Young's modulus (Pa) and Poisson's ratio of the material at the front.
    window:        (r_min, r_max) in m, or an integer n: r in [2h, n h] (``exclude_first``)
                   or [h, n h], h = the mean length of the face edges at the station's
                   front node. ``samples`` points are spread evenly over it. Keep n h
                   below about a/2 (a = crack size): the line K + b r only describes
                   the near field.
    exclude_first: with an integer window, leave the first element behind the front out
                   of the fit (its linear displacement cannot follow r^(1/2)). None
                   (default): False for a sharp front, whose c h/r term models that
                   element's deficit (measured against the interaction integral on the
                   cage, docs/theory/crack_loading.md); True for a slot (no singularity).
    ligament_fraction: sharp front and integer window: the window ends at most at this
                   fraction of the ligament ahead of the station (``front_ligament``), and
                   at least ``MIN_FIT_SPAN_ELEMENTS`` elements beyond its start; None: no
                   bound (the window of before).
    fit:           "linear": K*(r) = K + b r (Chan, Tuba & Wilson 1970), or
                   "linear+1/r" (default): K*(r) = K + b r + c h/r. With linear
                   tetrahedra the computed K*(r) falls short of the exact one by a
                   fraction close to 0.5 h/r (measured on the SENT specimen at three
                   mesh sizes, docs/theory/fracture.md); the c h/r term absorbs this
                   discretization error instead of biasing K low.
    plane:         "strain" (interior of a 3D front) or "stress".
    jump_factor:   Delta u / u_face in the near-tip field, 2 (see the module docstring);
                   1 reproduces the classic face-displacement error (K doubled).
    stations:      indices of the front stations to evaluate (default: all).

    Returns a ``SIFResult`` in Pa sqrt m.
    """
    u = checked_sif_inputs(mesh, u, E, nu, front_index)
    _check_window_fit(window, fit)
    coef = jump_coefficients(E, nu, plane, jump_factor)
    cf = mesh.crack_fronts[front_index]
    plus, minus = crack_faces(mesh, front_index)
    U = u.reshape(-1, 3)
    samplers = (_face_sampler(mesh.points, plus), _face_sampler(mesh.points, minus))
    all_faces = np.concatenate([plus, minus])
    R_all = cf.local_frame()
    ns = len(cf.points)
    idx = np.arange(ns) if stations is None else np.asarray(stations, dtype=np.int64)
    K = np.full((ns, 3), np.nan)
    res = np.full((ns, 3), np.nan)
    slope = np.full((ns, 3), np.nan)
    win = np.full((ns, 2), np.nan)
    nsamp = np.zeros(ns, dtype=np.int64)
    grading = np.full(ns, np.nan)
    r_over_h = np.full(ns, np.nan)
    exclude_first, r_cap = _window_plan(mesh, front_index, window, exclude_first, ligament_fraction)
    for k in idx:
        smp = _station_samples(
            mesh, cf, k, R_all[k], samplers, all_faces, window, exclude_first, samples, r_cap[k]
        )
        r, ok, h, R = smp.r, smp.ok, smp.h, smp.R
        jump = np.zeros((samples, 3))
        for sign, (nodes, w) in zip((1.0, -1.0), smp.faces, strict=True):
            disp = np.einsum("kj,kjc->kc", w, U[np.maximum(nodes, 0)])  # global
            jump += sign * disp @ R.T  # local (e1, e2, e3)
        grading[k], r_over_h[k] = smp.grading, smp.r_over_h
        if ok.sum() < 4:
            continue
        rr, jj = r[ok], jump[ok]
        Kstar = coef[None, :] * np.sqrt(2.0 * math.pi / rr)[:, None] * jj  # (k, 3): II, I, III
        A = _fit_matrix(rr, h, fit)
        sol, *_ = np.linalg.lstsq(A, Kstar, rcond=None)
        model = A @ sol
        scale = max(np.abs(sol[0]).max(), 1e-300)
        K[k] = sol[0]
        slope[k] = sol[1]
        res[k] = np.sqrt(np.mean((Kstar - model) ** 2, axis=0)) / scale
        win[k] = (rr.min(), rr.max())
        nsamp[k] = ok.sum()
    s = _arc_length(cf.points)
    g = float(np.nanmedian(grading)) if np.isfinite(grading).any() else math.nan
    rh = float(np.nanmedian(r_over_h)) if np.isfinite(r_over_h).any() else math.nan
    meta_extra = {"mesh_grading": g, "r_over_h_at_window_end": rh}
    if rh < MIN_R_OVER_H and g <= GRADED_FAR_END:
        msg = (
            f"front {front_index}: the fit window spans only {rh:.1f} elements (face elements of"
            f" the front size; verified for >= {MIN_R_OVER_H}): a short window (its element"
            " count or the ligament ahead, ligament_fraction); a finer front gives the fit"
            " more data"
        )
        meta_extra["warning"] = msg
        log.warning(msg)
    elif rh < MIN_R_OVER_H:
        msg = (
            f"front {front_index}: only {rh:.1f} elements across the fit window at its far end"
            f" (face elements {g:.1f} x the front size; verified for >= {MIN_R_OVER_H}): the mesh"
            " has no constant-size tube around the front and the extrapolated K is unreliable"
            " (docs/theory/fracture.md)"
        )
        meta_extra["warning"] = msg
        log.warning(msg)
    # columns of K are (e1, e2, e3) = (II, I, III)
    return SIFResult(
        s=s,
        points=cf.points.copy(),
        K_I=K[:, 1],
        K_II=K[:, 0],
        K_III=K[:, 2],
        residual=res[:, [1, 0, 2]],
        slope=slope[:, [1, 0, 2]],
        window=win,
        n_samples=nsamp,
        sharp=bool(cf.sharp),
        plane=plane,
        jump_factor=float(jump_factor),
        meta={
            "front_index": front_index,
            "window": window if not isinstance(window, tuple) else list(window),
            "exclude_first": exclude_first,
            "ligament_fraction": ligament_fraction,
            "fit": fit,
            **meta_extra,
        },
    )


# ----------------------------------------------------------------- notch root and cage
@dataclass
class NotchRootStress:
    """Stress at the root surface of a slot ("crack_{i}_root"), Pa.

    Nodal values are the volume-weighted averages of the elements around each
    root node (``FEModel.nodal_stress``: a smoothing that lowers the peak);
    the element peak is given as well. ``opening`` is e2 . sigma . e2 with the
    frame of the nearest front station: at the root apex this is the hoop
    stress of the notch surface, the one that opens it.
    """

    nodes: np.ndarray
    max_principal: np.ndarray
    von_mises: np.ndarray
    opening: np.ndarray
    element_peak_max_principal: float

    def summary(self) -> dict:
        return {
            "max_principal_mpa": float(np.nanmax(self.max_principal) / 1e6),
            "von_mises_mpa": float(np.nanmax(self.von_mises) / 1e6),
            "opening_mpa": float(np.nanmax(self.opening) / 1e6),
            "element_peak_max_principal_mpa": float(self.element_peak_max_principal / 1e6),
            "nodes": int(len(self.nodes)),
        }


def notch_root_stress(
    mesh: Mesh,
    fe,
    u: np.ndarray | None,
    front_index: int = 0,
    root_set: str | None = None,
    element_tensors: tuple[np.ndarray, np.ndarray] | None = None,
) -> NotchRootStress:
    """Max principal, von Mises and opening (hoop) stress at the notch-root nodes of crack ``front_index``.

    ``fe`` is a ``workbench.fe.FEModel`` of ``mesh``. For a sharp crack (no root
    surface) the front nodes are used: their stress is mesh dependent (it grows
    without bound as the mesh is refined) and is reported only for comparison.

    The stress is that of ONE field: the element stresses of ``u`` or, given
    ``element_tensors = (element ids, (k, 6) Voigt tensors)``, those tensors (e.g. the
    dynamics' statically corrected root stress, whose displacement is not a field that
    exists everywhere: a displacement that mixes the corrected recovery nodes with the
    modal field elsewhere gives elements that belong to neither and a spurious peak).
    Then only the given elements enter the nodal averages.
    """
    from workbench.fe.stress import nodal_average, principal_stresses, von_mises

    i = front_index
    cf = mesh.crack_fronts[i]
    name = root_set or (names.crack_root(i) if not cf.sharp else names.crack_front(i))
    nodes = mesh.nodes(name)
    touch = np.flatnonzero(np.isin(mesh.tets, nodes).any(axis=1))
    if element_tensors is None:
        s_nodes = fe.nodal_stress(u, elements=touch)[nodes]
        s_elem = fe.element_stress(u)[touch]
    else:
        ids, T = (np.asarray(a) for a in element_tensors)
        full = np.zeros((mesh.n_elements, 6))
        full[ids.astype(np.int64)] = T
        touch = touch[np.isin(touch, ids)]
        if touch.size == 0:
            raise ConfigError(
                "element_tensors", f"{ids.size} elements", "must hold the notch-root elements"
            )
        s_nodes = nodal_average(full, mesh.tets, fe.volumes, mesh.n_nodes, touch)[nodes]
        nodes = nodes[np.isfinite(s_nodes[:, 0])]
        s_nodes = s_nodes[np.isfinite(s_nodes[:, 0])]
        s_elem = full[touch]
    from scipy.spatial import cKDTree

    _, k = cKDTree(cf.points).query(mesh.points[nodes])
    e2 = cf.e2[k]
    from workbench.fe.stress import voigt_to_tensor

    T = voigt_to_tensor(s_nodes)
    opening = np.einsum("ni,nij,nj->n", e2, T, e2)
    return NotchRootStress(
        nodes,
        principal_stresses(s_nodes)[:, 0],
        von_mises(s_nodes),
        opening,
        float(principal_stresses(s_elem)[:, 0].max()),
    )


@dataclass
class CageSIF:
    """K along a cage crack front and the notch-root stress (a slot's fatigue driver)."""

    sif: SIFResult
    root: NotchRootStress | None

    def as_dict(self) -> dict:
        d = {
            "sif": self.sif.as_dict(),
            "meaning": (
                "K of a sharp crack"
                if self.sif.sharp
                else "notch apparent K from the slot flanks (no r -> 0 limit; see docs/theory/fracture.md)"
            ),
        }
        if self.root is not None:
            d["root_stress"] = self.root.summary()
        return d


def cage_sif(
    mesh: Mesh,
    fe,
    u: np.ndarray,
    crack_index: int = 0,
    element_tensors: tuple[np.ndarray, np.ndarray] | None = None,
    **options,
) -> CageSIF:
    """K along crack ``crack_index`` of the cage and, for a slot, the notch-root stress.

    E and nu come from ``fe`` (a ``FEModel``). The default window is 20 elements
    behind the front (the crack must be at least ~0.5 mm deep on the default
    0.03 mm front mesh, see ``stress_intensity``); options go to
    ``stress_intensity``. A sharp crack gives K; a slot gives the notch apparent
    K and ``root`` (max principal / von Mises / opening stress at the root);
    for a sharp crack ``root`` holds the (mesh-dependent) front-node stress.
    ``element_tensors``: the root stress from these (ids, tensors) instead of from ``u``
    (``notch_root_stress``).
    """
    opts = {"window": 20, **options}
    sif = stress_intensity(mesh, u, crack_index, E=fe.E, nu=fe.nu, **opts)
    root = notch_root_stress(mesh, fe, u, crack_index, element_tensors=element_tensors)
    return CageSIF(sif, root)


# Methods by name (``sif="displacement_extrapolation"``). A method of a later module registers
# itself here when that module is imported (``fracture.interaction`` adds "interaction_integral");
# the package ``workbench.fracture`` imports those modules, so the registry is complete as soon as
# any fracture module is imported, and this module imports none of them (imports flow one way).
SIF_METHODS = {"displacement_extrapolation": stress_intensity}


def sif_method(name: str):
    """The K-extraction function registered as ``name``."""
    try:
        return SIF_METHODS[name]
    except KeyError:
        raise ConfigError("sif", name, f"must be one of {sorted(SIF_METHODS)}") from None


def reduced_sif_operator(op: SIFOperator, reduced) -> np.ndarray:
    """(3 ns, n + 3 r + 1) K of the reduced state x = [q, f_iface.ravel(), Omega^2].

    The face displacement of the reduced cage in its mode-acceleration form
    (``ReducedCage.recovery_operator``) put through G: K(t) = G (Phi_f q + U_res f +
    Omega^2 u_cf,res), in the column order of ``ReducedCage.root_stress_operator``. Rows
    3 j + (0, 1, 2) = K_I, K_II, K_III of station j (Pa sqrt m); the rows of stations
    without a fit are zero (``op.valid``).
    """
    return np.ascontiguousarray(op.restricted(reduced.recovery_nodes) @ reduced.recovery_operator())


# the extraction options of the K recorded at every step (``front_K_functional``): the study's
# ``cage_sif`` defaults, so that the K history and the K at an instant are the same functional
FRONT_K_OPTIONS = {"window": 20}


def front_K_functional(mesh: Mesh, reduced, E: float, nu: float, crack_index: int = 0):
    """(matrix (3 nv, 3 p), station_s (nv,)): K_I, K_II, K_III at the nv stations with a fit
    as a linear map of the displacement of the reduced cage's p recovery nodes (node-major,
    x y z). What the dynamics records at every step (``dynamics.simulate(front_K=...)``)."""
    op = sif_operator(mesh, crack_index, E=E, nu=nu, **FRONT_K_OPTIONS)
    G = op.restricted(reduced.recovery_nodes)
    rows = (3 * np.flatnonzero(op.valid)[:, None] + np.arange(3)).ravel()
    return np.ascontiguousarray(G[rows]), op.station_s[op.valid]
