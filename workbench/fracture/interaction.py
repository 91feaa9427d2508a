"""Stress intensity factors along a 3D crack front by the interaction (M-) integral.

For two equilibrium states of the same linear-elastic body, the actual one
(u, eps, sigma) and an auxiliary one (u^a, eps^a, sigma^a), the J-integral of
their superposition contains the interaction integral (Yau, Wang & Corten
1980; Moran & Shih 1987; Nakamura & Parks 1989)

    M = integral over the domain of  P_1j q_{,j} dV,
    P_1j = sigma_ij u^a_{i,1} + sigma^a_ij u_{i,1} - sigma^a_ik eps_ik delta_1j,

(equivalent-domain form, local front frame: x1 = e1 ahead of the crack, x2 =
e2 the crack normal, x3 = e3 along the front; q a smooth weight, 1 at the
front and 0 on the outer surface of a tube around it). Divided by the
"virtual crack advance" area A_q = integral of q along the front, it is the
point value (Shih, Moran & Nakamura 1986; Gosz & Moran 2002)

    M(s) = M / A_q = 2/E* (K_I K_I^a + K_II K_II^a) + K_III K_III^a / mu,

E* = E/(1 - nu^2) in plane strain, E in plane stress, mu = E/2(1 + nu). With
the auxiliary field of a unit K of one mode at a time (the plane-strain
Williams field, Anderson 2017, Table 2.2 and 2.3)

    K_I = E*/2 M(s; K_I^a = 1),  K_II = E*/2 M(s; K_II^a = 1),  K_III = mu M(s; K_III^a = 1).

Domain at station k (``tube``): q(x) = q_r(r) q_s(x3), in the station's
fixed frame, r = sqrt(x1^2 + x2^2) the distance from the front tangent;
q_r = 1 for r <= r_in, 0.5 (1 + cos(pi (r - r_in)/(r_out - r_in))) up to
r_out (smooth), 0 beyond; q_s a hat along the front, 1 at the station and 0
at the ``span``-th neighbour station on either side (a plateau at a free
end). q is interpolated from its nodal values by the P1 shape functions, so
A_q is the exact integral of that interpolant along the front edges.

The auxiliary field is written in the station's fixed Cartesian frame: it
satisfies equilibrium and compatibility exactly (the 2D plane-strain field is
a 3D solution), so no extra volume terms arise (Walters, Paulino & Dodds
2005 add them for the curvilinear frame of large domains on curved fronts;
with the slab of one or two stations along the front used here, the
difference between the front and its tangent, L^2 / 2 rho, is a small
fraction of the element size). The integrand is evaluated at the points of
a Gauss rule of each tetrahedron (actual fields constant on P1 elements;
the r^-1/2 auxiliary fields vary inside, so elements near the front take a
higher-order rule). The integrand, with the Williams fields, is written once, in the
compiled station kernel (``interaction_kernel.station_integral``); this module plans the
domains and the virtual advance area A_q.
"""

from __future__ import annotations

import math
import time

import numpy as np

from workbench.errors import ConfigError
from workbench.fracture.sif import (
    SIF_METHODS,
    SIFResult,
    _local_size,
    checked_sif_inputs,
    crack_faces,
)
from workbench.mesh.model import Mesh

# Default tube: q = 1 within 2 front element sizes h, falling smoothly to 0 at 6 h
# (docs/theory/fracture.md: domain independence measured over (1, 4) ... (3, 10) h).
DEFAULT_TUBE = (2.0, 6.0)


# ----------------------------------------------------------------- quadrature
def _tet_rule(order: int) -> tuple[np.ndarray, np.ndarray]:
    """Barycentric points (g, 4) and weights (g,) (sum 1) of a Gauss rule on the tetrahedron.

    order 1: centroid; 2: the 4-point rule (Zienkiewicz & Taylor, The FEM, vol. 1,
    Table 5.4); 3: the 4-point rule applied on the 8 sub-tetrahedra of one
    midpoint subdivision (32 points, for elements touching the front).
    """
    if order == 1:
        return np.full((1, 4), 0.25), np.ones(1)
    a, b = 0.5854101966249685, 0.1381966011250105
    p4 = np.full((4, 4), b) + np.eye(4) * (a - b)
    w4 = np.full(4, 0.25)
    if order == 2:
        return p4, w4
    if order == 3:
        # vertices (barycentric) of the 8 children of a midpoint subdivision
        V = np.eye(4)
        m = {(i, j): 0.5 * (V[i] + V[j]) for i in range(4) for j in range(i + 1, 4)}

        def M(i, j):
            return m[(min(i, j), max(i, j))]

        children = [
            [V[0], M(0, 1), M(0, 2), M(0, 3)],
            [V[1], M(0, 1), M(1, 2), M(1, 3)],
            [V[2], M(0, 2), M(1, 2), M(2, 3)],
            [V[3], M(0, 3), M(1, 3), M(2, 3)],
            [M(0, 1), M(0, 2), M(0, 3), M(1, 3)],
            [M(0, 1), M(0, 2), M(1, 2), M(1, 3)],
            [M(0, 2), M(0, 3), M(1, 3), M(2, 3)],
            [M(0, 2), M(1, 2), M(1, 3), M(2, 3)],
        ]
        pts = np.concatenate([p4 @ np.array(c) for c in children])
        return pts, np.full(len(pts), 0.25 / 8)
    raise ConfigError("quadrature", order, "must be 1, 2 or 3")


# ----------------------------------------------------------------- q-function
def q_radial(r: np.ndarray, r_in: float, r_out: float) -> tuple[np.ndarray, np.ndarray]:
    """Smooth radial weight and its derivative d q_r / d r.

    q_r = 1 for r <= r_in, 0.5 (1 + cos(pi x)) with x = (r - r_in)/(r_out - r_in), 0 for r >= r_out
    (C1: zero slope at both radii).
    """
    d = r_out - r_in
    x = np.clip((r - r_in) / d, 0.0, 1.0)
    return 0.5 * (1.0 + np.cos(math.pi * x)), -0.5 * math.pi / d * np.sin(math.pi * x)


def q_along(x3: np.ndarray, left: float | None, right: float | None):
    """Smooth bell along the front and its derivative: 1 at x3 = 0, 0 at -left and +right.

    q_s = 0.5 (1 + cos(pi x3 / L)) with L = right (x3 > 0) or left (x3 < 0); a plateau
    q_s = 1 on a side given as None (the free end of an open front).
    """
    q = np.ones_like(x3)
    dq = np.zeros_like(x3)
    for L, side in ((right, x3 > 0), (left, x3 < 0)):
        if L is None:
            continue
        x = np.clip(np.abs(x3) / L, 0.0, 1.0)
        q = np.where(side, 0.5 * (1.0 + np.cos(math.pi * x)), q)
        dq = np.where(side, -0.5 * math.pi / L * np.sin(math.pi * x) * np.sign(x3), dq)
    return q, dq


def _is_closed(points: np.ndarray) -> bool:
    """A front is closed (a penny crack) when its ends are as close as neighbouring stations."""
    if len(points) < 4:
        return False
    seg = np.linalg.norm(np.diff(points, axis=0), axis=1)
    return float(np.linalg.norm(points[-1] - points[0])) < 2.0 * float(np.median(seg))


def _node_to_tets(tets: np.ndarray, n_nodes: int):
    import scipy.sparse as sp

    m = len(tets)
    rows = tets.ravel()
    cols = np.repeat(np.arange(m), 4)
    return sp.csr_matrix((np.ones(4 * m, dtype=np.int8), (rows, cols)), shape=(n_nodes, m))


# ----------------------------------------------------------------- main entry
def interaction_integral(
    mesh: Mesh,
    u: np.ndarray,
    front_index: int = 0,
    E: float | None = None,
    nu: float | None = None,
    tube: tuple[float, float] = DEFAULT_TUBE,
    tube_units: str = "h",
    span: int = 1,
    along: float = 4.0,
    plane: str = "strain",
    quadrature: int = 2,
    near_quadrature: int = 3,
    stations: np.ndarray | None = None,
    **ignored,
) -> SIFResult:
    """K_I, K_II, K_III at the stations of ``mesh.crack_fronts[front_index]`` by the M-integral.

    Parameters
    ----------
    mesh, u:     the cracked mesh and a displacement vector (3n,) (m).
    E, nu:       Young's modulus (Pa) and Poisson's ratio.
    tube:        (r_in, r_out) of the q-function: in multiples of the front element
                 size h at the station (``tube_units="h"``, default (2, 6)) or in m
                 (``tube_units="m"``). Keep r_out inside the crack's near region
                 (r_out < ligament and < crack size), where only traction-free crack
                 faces cut the tube.
    span:        stations on each side over which q falls to 0 along the front.
    plane:       "strain" (interior of a 3D front) or "stress".
    quadrature:  Gauss rule of the elements (1, 2 or 3, ``_tet_rule``);
                 ``near_quadrature`` for elements with a node within h of the front.
    stations:    indices of the stations to evaluate (default: all).
    ignored:     options of the displacement extrapolation (``window``, ``fit``, ...)
                 are accepted and ignored, so that callers can switch methods.

    Returns a ``SIFResult`` (Pa sqrt m) with ``meta["method"] = "interaction_integral"``;
    ``window`` holds (r_in, r_out) in m, ``n_samples`` the elements of each domain.
    """
    t0 = time.perf_counter()
    u = checked_sif_inputs(mesh, u, E, nu, front_index)
    try:
        r_in_f, r_out_f = (float(v) for v in tube)
    except (TypeError, ValueError):
        raise ConfigError("tube", tube, "must be (r_in, r_out)") from None
    if not (0 <= r_in_f < r_out_f and math.isfinite(r_out_f)):
        raise ConfigError("tube", tube, "need 0 <= r_in < r_out")
    if tube_units not in ("h", "m"):
        raise ConfigError("tube_units", tube_units, "must be 'h' (front element sizes) or 'm'")
    if not (isinstance(span, (int, np.integer)) and span >= 1):
        raise ConfigError("span", span, "must be an integer >= 1")
    if plane not in ("strain", "stress"):
        raise ConfigError("plane", plane, "must be 'strain' or 'stress'")
    _tet_rule(quadrature), _tet_rule(near_quadrature)  # validate

    from scipy.spatial import cKDTree

    from workbench.fe.assembly import lame_parameters, tet_gradients
    from workbench.fracture.interaction_kernel import station_integral_global
    from workbench.fracture.sif import effective_modulus, kolosov_kappa

    lam, mu = lame_parameters(E, nu)
    kappa = kolosov_kappa(nu, plane)
    nu33 = nu if plane == "strain" else 0.0
    E_star = effective_modulus(E, nu, plane)
    cf = mesh.crack_fronts[front_index]
    P = mesh.points
    U = u.reshape(-1, 3)
    ns = len(cf.points)
    closed = _is_closed(cf.points)
    plus, minus = crack_faces(mesh, front_index)
    faces = np.concatenate([plus, minus])
    tree = cKDTree(P)
    n2t = _node_to_tets(mesh.tets, mesh.n_nodes)
    R_all = cf.local_frame()
    idx = np.arange(ns) if stations is None else np.asarray(stations, dtype=np.int64)
    K = np.full((ns, 3), np.nan)
    win = np.full((ns, 2), np.nan)
    nel = np.zeros(ns, dtype=np.int64)
    rules = {o: _tet_rule(o) for o in {quadrature, near_quadrature}}
    front_pts = cf.points
    plan: dict[int, tuple] = {}
    for k in idx:
        x_s, R = front_pts[k], R_all[k]
        h = _local_size(P, faces, int(cf.nodes[k]))
        r_in, r_out = (r_in_f * h, r_out_f * h) if tube_units == "h" else (r_in_f, r_out_f)
        # neighbours along the front (indices k - span ... k + span)
        lo, hi = k - span, k + span
        if closed:
            left_i, right_i = lo % ns, hi % ns
        else:
            left_i = lo if lo >= 0 else None
            right_i = hi if hi < ns else None
        left = None if left_i is None else float(-(front_pts[left_i] - x_s) @ R[2])
        right = None if right_i is None else float((front_pts[right_i] - x_s) @ R[2])
        # at least ``along`` x h each side, but not past the ends of an open front
        L_min = along * h if tube_units == "h" else along
        to_end = (
            (np.inf, np.inf)
            if closed
            else (
                float(-(front_pts[0] - x_s) @ R[2]),
                float((front_pts[-1] - x_s) @ R[2]),
            )
        )
        if left is not None:
            left = max(left, min(L_min, to_end[0]))
        if right is not None:
            right = max(right, min(L_min, to_end[1]))
        if (left is not None and left <= 0) or (right is not None and right <= 0):
            continue  # the front folds back on itself here: no slab can be set
        reach = math.hypot(r_out, max(left or 0.0, right or 0.0, r_out))
        cand = np.asarray(tree.query_ball_point(x_s, 1.001 * reach + 2 * h), dtype=np.int64)
        xl = (P[cand] - x_s) @ R.T
        inside = (np.hypot(xl[:, 0], xl[:, 1]) < r_out + h) & (xl[:, 2] < (right or np.inf) + h)
        inside &= xl[:, 2] > -(left or np.inf) - h
        if not inside.any():
            continue
        el = np.unique(n2t[cand[inside]].indices)
        plan[k] = (h, r_in, r_out, left, right, el)
    # the elements of all domains: gradients, volumes and displacement gradients once
    all_el = np.unique(np.concatenate([p[-1] for p in plan.values()])) if plan else np.zeros(0, int)
    where = np.full(mesh.n_elements, -1, dtype=np.int64)
    where[all_el] = np.arange(len(all_el))
    G_all, V_all = tet_gradients(P, mesh.tets[all_el])
    grad_u_all = np.einsum("mai,maj->mij", U[mesh.tets[all_el]], G_all)  # du_i/dx_j (global)
    for k, (h, r_in, r_out, left, right, el) in plan.items():
        x_s, R = front_pts[k], R_all[k]
        qpar = np.array(
            [r_in, r_out, -1.0 if left is None else left, -1.0 if right is None else right]
        )
        pos = where[el]
        M, n_used = station_integral_global(
            P,
            mesh.tets[el],
            grad_u_all[pos],
            V_all[pos],
            np.ascontiguousarray(R),
            np.ascontiguousarray(x_s),
            h,
            *rules[quadrature],
            *rules[near_quadrature],
            qpar,
            lam,
            mu,
            nu,
            kappa,
            nu33,
        )
        # virtual advance area: the integral of q along the front polyline (a fine sampling)
        tt = np.linspace(0.0, 1.0, 41)
        seg_a = np.arange(ns - 1) if not closed else np.arange(ns)
        seg_b = (seg_a + 1) % ns
        pa, pb = front_pts[seg_a], front_pts[seg_b]
        xs = pa[:, None] + tt[None, :, None] * (pb - pa)[:, None]  # (segments, 41, 3)
        xsl = (xs - x_s) @ R.T
        qf = q_radial(np.hypot(xsl[..., 0], xsl[..., 1]), r_in, r_out)[0]
        qf = qf * q_along(xsl[..., 2], left, right)[0]
        L = np.linalg.norm(pb - pa, axis=1)
        A_q = float(np.sum(L * np.trapezoid(qf, tt, axis=1)))
        if A_q <= 0:
            continue
        Ms = M / A_q
        K[k] = (0.5 * E_star * Ms[0], 0.5 * E_star * Ms[1], mu * Ms[2])
        win[k] = (r_in, r_out)
        nel[k] = n_used
    seg = np.linalg.norm(np.diff(front_pts, axis=0), axis=1)
    s = np.concatenate([[0.0], np.cumsum(seg)])
    return SIFResult(
        s=s,
        points=front_pts.copy(),
        K_I=K[:, 0],
        K_II=K[:, 1],
        K_III=K[:, 2],
        residual=np.full((ns, 3), np.nan),
        slope=np.full((ns, 3), np.nan),
        window=win,
        n_samples=nel,
        sharp=bool(cf.sharp),
        plane=plane,
        jump_factor=2.0,
        meta={
            "method": "interaction_integral",
            "front_index": front_index,
            "tube": [r_in_f, r_out_f],
            "tube_units": tube_units,
            "span": int(span),
            "closed_front": bool(closed),
            "quadrature": [int(quadrature), int(near_quadrature)],
            "seconds": time.perf_counter() - t0,
        },
    )


SIF_METHODS["interaction_integral"] = interaction_integral
