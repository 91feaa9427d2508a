"""Compiled (numba) right-hand side and finite-difference Jacobian of ``BearingModel``.

The same equations as ``BearingModel.evaluate`` (the numpy reference, which
calls the laws of ``workbench.dynamics.laws``) in one loop over the rollers:
the laws are restated here as scalar functions with the same equations
(Hertz K delta^n; linear-ramp or Hunt-Crossley damping; the stepped Coulomb
STEP law, the EHL curve or the limited-shear SRR law; the short-bearing guide film with whirl, squeeze
and closure; quadratic orbital drag, Couette spin and cage drag torques).
``tests/test_dynamics_integrate_compiled.py`` checks the kernel against the
numpy model to round-off on random states, so the two cannot drift apart.

``BearingModel.compiled`` (numba is a required dependency). The Jacobian is a
dense forward difference computed inside compiled code (one kernel call per
column, ~10 us each), the one Jacobian of every integrator
(``workbench.dynamics.integrators``). The kernels' arguments after the state
travel as one named record, ``KernelArgs``.
"""

from __future__ import annotations

import math
from collections import namedtuple

import numpy as np

from workbench.dynamics.laws._jit import njit, njit_options
from workbench.dynamics.laws.guidance import (
    guide_patch_forces,
    land_contact_force,
    land_contact_friction,
    share_to_patches,
)

# small per-roller helpers inlined into their callers (numba IR inlining): a call would pass
# every array argument as a struct of pointers and shapes, 25 rollers x 2 times per step
njit_inline = njit_options(inline="always")

# indices of the scalar parameter vector
(
    H,
    RI,
    RO,
    CP,
    MR,
    JR,
    MI,
    MO,
    KS,
    CS,
    LX,
    LY,
    GX,
    GY,
    WO,
    EXPO,
    DLAW,
    RAMP,
    HCA,
    TRAC,
    TLAW,
    MUS,
    MUD,
    VS,
    VD,
    EA,
    EB,
    EC,
    ED,
    PFRIC,
    ETA,
    GW,
    GC,
    GR,
    EPSM,
    KG,
    CG,
    DRAG,
    CD,
    RHO,
    ETAM,
    CDRAG,
    MC,
    IC,
    AREA,
    LEN,
    NLAND,
    SML,
    SG,
    SUF,
    GEXP,
    MUG,
    NPAR,
) = range(53)


def pack_parameters(model) -> dict:
    """Arrays the kernel needs, from a BearingModel (call again after changing the model)."""
    L, cage = model.laws, model.cage
    P = np.zeros(NPAR)
    P[H] = 0.5 * model.roller_diameter
    P[RI], P[RO] = model._Ri_eff, model._Ro_eff
    P[CP] = model.pocket_clearance
    P[MR], P[JR] = model.roller_mass, model.roller_inertia
    P[MI], P[MO] = model.inner_mass, model.outer_mass
    P[KS], P[CS] = model.support_stiffness, model.support_damping
    P[LX], P[LY] = model.load
    P[GX], P[GY] = model.gravity
    P[WO] = model.outer_speed
    P[EXPO] = L.exponent
    P[DLAW] = 1.0 if L.damping_law == "hunt_crossley" else 0.0
    P[RAMP], P[HCA] = L.damping_ramp_m, L.hc_alpha
    P[TRAC] = 1.0 if L.traction else 0.0
    P[TLAW] = {"ehl": 1.0, "ehl_limited_shear": 2.0}.get(L.traction_law, 0.0)
    P[MUS], P[MUD], P[VS], P[VD] = L.mu_s, L.mu_d, L.v_s, L.v_d
    P[EA], P[EB], P[EC], P[ED] = L.ehl
    P[SML], P[SG], P[SUF] = L.ehl_srr
    P[PFRIC] = 1.0 if L.pocket_friction else 0.0
    P[ETA], P[GW], P[GC], P[GR] = L.eta, L.guide_width, L.guide_clearance, L.guide_radius
    P[EPSM], P[KG], P[CG] = L.guide_eps_max, L.K_guide, L.c_guide
    P[GEXP], P[MUG] = L.guide_exponent, L.mu_guide
    P[DRAG] = 1.0 if L.drag else 0.0
    P[CD], P[RHO], P[ETAM] = L.drag_cd, L.drag_density, L.eta_mixture
    P[CDRAG] = 1.0 if L.cage_drag else 0.0
    P[MC], P[IC] = cage.mass, cage.inertia
    P[AREA] = model.roller_diameter * model.roller_length
    P[LEN] = model.roller_length
    P[NLAND] = L.n_lands
    n = cage.n_modes
    Z = model.n_rollers
    wp = cage.wall_modes.get("plus", np.zeros((Z, 2, 0))) if n else np.zeros((Z, 2, 0))
    wm = cage.wall_modes.get("minus", np.zeros((Z, 2, 0))) if n else np.zeros((Z, 2, 0))
    wn = np.ascontiguousarray(np.stack([cage.wall_normal[k] for k in ("plus", "minus")]))
    # ||phi_k . n||_2 over the modes, per pocket and wall (plus, minus): the bound of the
    # elastic approach in ``pocket_wall_forces``
    wb = np.stack(
        [
            np.linalg.norm(np.einsum("jck,jc->jk", w, wn[i]), axis=1) if w.shape[2] else np.zeros(Z)
            for i, w in enumerate((wp, wm))
        ],
        axis=1,
    )
    return dict(
        P=P,
        K4=np.ascontiguousarray(model._K4[:, 0]),
        c4=np.ascontiguousarray(model._c4[:, 0]),
        wn=wn,
        wb=np.ascontiguousarray(wb, dtype=float),
        wt=np.ascontiguousarray(np.stack([cage.wall_tangent[k] for k in ("plus", "minus")])),
        wo=np.ascontiguousarray(np.stack([cage.wall_offset[k] for k in ("plus", "minus")])),
        wp=np.ascontiguousarray(wp, dtype=float),
        wm=np.ascontiguousarray(wm, dtype=float),
        kq=np.ascontiguousarray(cage.modal_stiffness, dtype=float),
        dq=np.ascontiguousarray(cage.modal_damping, dtype=float),
        a=np.ascontiguousarray(cage.a if n else np.zeros(0), dtype=float),
        Pm=np.ascontiguousarray(cage.P if n else np.zeros((0, 0)), dtype=float),
        G=np.ascontiguousarray(cage.G if n else np.zeros((0, 0)), dtype=float),
        cv=np.ascontiguousarray(cage.c if n else np.zeros(0), dtype=float),
        ga=np.ascontiguousarray(cage.guide_angles if n else np.zeros(0), dtype=float),
        gm=np.ascontiguousarray(cage.guide_modes if n else np.zeros((0, 2, 0)), dtype=float),
    )


@njit
def step(x, x0, h0, x1, h1):
    d = (x - x0) / (x1 - x0)
    if d < 0.0:
        d = 0.0
    elif d > 1.0:
        d = 1.0
    return h0 + (h1 - h0) * d * d * (3.0 - 2.0 * d)


@njit
def friction(v, u, P):
    if P[TLAW] == 2.0:
        srr = v / math.sqrt(u * u + P[SUF] * P[SUF])
        return P[SML] * math.tanh(P[SG] * srr / P[SML])
    if P[TLAW] == 1.0:
        a = abs(v)
        s = 1.0 if v > 0 else (-1.0 if v < 0 else 0.0)
        return s * ((P[EA] + P[EB] * a) * math.exp(-P[EC] * a) + P[ED])
    a = abs(v)
    if a < P[VS]:
        return step(v, -P[VS], -P[MUS], P[VS], P[MUS])
    s = 1.0 if v > 0 else -1.0
    return s * step(a, P[VS], P[MUS], P[VD], P[MUD])


@njit
def normal(delta, ddelta, K, c, P):
    Q = K * delta ** P[EXPO] if delta > 0.0 else 0.0
    if P[DLAW] == 1.0:
        Q = Q * (1.0 + 1.5 * P[HCA] * ddelta)
        return Q if Q > 0.0 else 0.0
    if c == 0.0:
        return Q
    x = delta / P[RAMP]
    if x < 0.0:
        x = 0.0
    elif x > 1.0:
        x = 1.0
    Q = Q + c * x * x * (3.0 - 2.0 * x) * ddelta
    return Q if Q > 0.0 else 0.0


@njit
def modal_norm(y, n):
    """||q||_2 of the modal coordinates y[7 : 7 + n] (the bound of ``pocket_wall_forces``)."""
    acc = 0.0
    for k in range(n):
        acc += y[7 + k] * y[7 + k]
    return math.sqrt(acc)


@njit_inline
def wall_force(r, wj, nx, ny, tx, ty, vbx, vby, swrel, y, m_, n, modal, reach, K, c, use_f, P):  # fmt: skip
    """Contact force of a roller on one pocket wall (cage frame, on the roller): (fx, fy, T).

    r: the rigid approach h - (p_b . n - offset); wj (2, n): the wall node's modes; n, t: the
    wall's normal into the pocket and its radial direction; vbx, vby: the roller centre's
    velocity in the cage frame; swrel: -+(w - w_c) h (plus wall -, minus wall +); reach: the
    largest elastic approach the modes can give, ||phi . n||_2 ||q||_2 (Cauchy-Schwarz).

    A wall whose rigid gap exceeds its reach carries no force (the normal law is exactly 0
    for a non-positive approach), so its modal sums are skipped without changing a bit of
    the result (the factor 1 + 1e-10 covers the round-off of the sum); a wall the bound does
    not clear has u_n summed, and the rates' sums only when it is in contact.
    """
    un = dun = dut = 0.0
    if modal and r + reach * (1.0 + 1e-10) > 0.0:
        for k in range(n):
            un += (wj[0, k] * nx + wj[1, k] * ny) * y[7 + k]
    if not r + un > 0.0:
        return 0.0, 0.0, 0.0
    if modal:
        for k in range(n):
            dqk = y[m_ + 7 + k]
            dun += (wj[0, k] * nx + wj[1, k] * ny) * dqk
            dut += (wj[0, k] * tx + wj[1, k] * ty) * dqk
    Q = normal(r + un, -(vbx * nx + vby * ny) + dun, K, c, P)
    uw = (vbx * tx + vby * ty) + swrel
    T = friction(uw - dut, 0.5 * (uw + dut), P) * Q if use_f else 0.0
    return Q * nx - T * tx, Q * ny - T * ty, T


@njit_inline
def pocket_wall_forces(j, pbx, pby, vbx, vby, wrel, y, m_, n, modal, qn, wn, wt, wo, wp, wm, wb, K4, c4, P):  # fmt: skip
    """Contact forces of roller j on its pocket's two walls (cage frame, on the roller).

    pbx, pby / vbx, vby: the roller centre's position / velocity in the cage frame; wrel =
    (w - w_c) h; qn = ||q||_2, wb: ||phi . n||_2 per pocket and wall (``wall_force``).
    Returns (f2x, f2y, f3x, f3y, T2, T3): plus wall, minus wall, their traction.
    """
    h = P[H]
    use_f = P[TRAC] == 1.0 and P[PFRIC] == 1.0
    n2x, n2y, t2x, t2y = wn[0, j, 0], wn[0, j, 1], wt[0, j, 0], wt[0, j, 1]
    n3x, n3y, t3x, t3y = wn[1, j, 0], wn[1, j, 1], wt[1, j, 0], wt[1, j, 1]
    r2 = h - (pbx * n2x + pby * n2y - wo[0, j])
    r3 = h - (pbx * n3x + pby * n3y - wo[1, j])
    f2x, f2y, T2 = wall_force(
        r2, wp[j], n2x, n2y, t2x, t2y, vbx, vby, -wrel, y, m_, n, modal, wb[j, 0] * qn,
        K4[2], c4[2], use_f, P,
    )  # fmt: skip
    f3x, f3y, T3 = wall_force(
        r3, wm[j], n3x, n3y, t3x, t3y, vbx, vby, wrel, y, m_, n, modal, wb[j, 1] * qn,
        K4[3], c4[3], use_f, P,
    )  # fmt: skip
    return f2x, f2y, f3x, f3y, T2, T3


@njit_inline
def roller_in_cage(j, y, m_, n, Z, cx, cy, ct, st, dcx, dcy, w_c):
    """Roller j's centre in the cage frame: (px, py, vx, vy, cphi, sphi, pbx, pby, vbx, vby)
    with (px, py), (vx, vy) its inertial position and velocity."""
    o_r, o_p = 7 + n, 7 + n + Z
    r, phi = y[o_r + j], y[o_p + j]
    dr, dphi = y[m_ + o_r + j], y[m_ + o_p + j]
    cphi, sphi = math.cos(phi), math.sin(phi)
    px, py = r * cphi, r * sphi
    vx = dr * cphi - r * dphi * sphi
    vy = dr * sphi + r * dphi * cphi
    ax, ay = px - cx, py - cy
    pbx, pby = ct * ax + st * ay, -st * ax + ct * ay
    bx, by = vx - dcx, vy - dcy
    vbx = ct * bx + st * by + w_c * pby
    vby = -st * bx + ct * by - w_c * pbx
    return px, py, vx, vy, cphi, sphi, pbx, pby, vbx, vby


@njit
def guide_forces(w_i, y, m_, P, ga, fw, Z, modal):
    """The guide on the cage: (Fgx, Fgy, M): the film and land contact force (inertial frame,
    with the land friction) and the torque of the cage drag and the land friction; with a
    flexible cage (``modal``) and bore patches, their forces (cage frame) into fw[2 Z:]."""
    Oix, Oiy = y[0], y[1]
    dOix, dOiy = y[m_], y[m_ + 1]
    cx, cy, th = y[4], y[5], y[6]
    dcx, dcy, w_c = y[m_ + 4], y[m_ + 5], y[m_ + 6]
    C = P[GC]
    Mdrag = 0.0
    if P[CDRAG] == 1.0 and P[ETA] > 0.0:
        Rg = P[GR] + C
        area = 2.0 * math.pi * Rg * P[GW] * P[NLAND]
        kd = 0.5 * area * 2.0 * Rg * P[ETA] * Rg / C
        Mdrag = kd * (w_i - w_c)
    ex, ey = cx - Oix, cy - Oiy
    vxg, vyg = dcx - dOix, dcy - dOiy
    eg = math.sqrt(ex * ex + ey * ey + (1e-9 * C) ** 2)
    erx, ery = ex / eg, ey / eg
    e_dot = (ex * vxg + ey * vyg) / eg
    psi_dot = (ex * vyg - ey * vxg) / (eg * eg)
    epsm = P[EPSM]
    weff = w_i + w_c - 2.0 * psi_dot
    Qg = land_contact_force(eg - epsm * C, e_dot, P[KG], P[GEXP], P[CG], P[RAMP])
    closed_r = -Qg
    # land friction on the cage at the contact point (psi + pi), along -e_t of psi
    fric = land_contact_friction(Qg, P[MUG], w_i, w_c, P[GR] + C, P[VS])
    Mdrag += fric * (P[GR] + C)
    Fr_g = closed_r
    Ft_g = 0.0
    eh = min(eg / C, epsm)
    eps_dot = e_dot / C
    Pc = P[NLAND] * P[ETA] * P[GR] * P[GW] ** 3 / (2.0 * C * C)
    if P[ETA] > 0.0:
        sg = 1.0 if weff >= 0.0 else -1.0
        s = 1.0 - eh * eh
        Fr_g += -Pc * (
            2.0 * eh * eh * weff * sg / s**2 + math.pi * (1.0 + 2.0 * eh * eh) * eps_dot / s**2.5
        )
        Ft_g += Pc * (math.pi * eh * weff / (2.0 * s**1.5) + 4.0 * sg * eh * eps_dot / s**2)
    Fgx = Fr_g * erx - Ft_g * ery
    Fgy = Fr_g * ery + Ft_g * erx
    ng = ga.size
    if modal and ng > 0:
        gp = fw[2 * Z : 2 * Z + ng]
        guide_patch_forces(
            Fgx, Fgy, math.atan2(ey, ex), eh, eps_dot, weff, Pc, closed_r, th, ga, gp
        )
        if fric != 0.0:
            cth, sth = math.cos(th), math.sin(th)
            ffx, ffy = fric * ery, -fric * erx
            share_to_patches(
                math.atan2(ey, ex) + math.pi - th,
                cth * ffx + sth * ffy,
                -sth * ffx + cth * ffy,
                ga,
                gp,
            )
    Fgx += fric * ery
    Fgy -= fric * erx
    return Fgx, Fgy, Mdrag


@njit
def interface_kernel(w_i, y, P, K4, c4, wn, wt, wo, wp, wm, wb, ga, Z, n, frozen, fw):
    """The interface forces of ``rhs_kernel`` alone (its ``fw``: the forces on the pocket
    walls, plus then minus, and on the bore patches, cage frame), the same arithmetic by the
    same functions: what the per-step root stress needs, without the races, the modal
    projection and the equations of motion."""
    m_ = 7 + n + 3 * Z
    cx, cy, th = y[4], y[5], y[6]
    dcx, dcy, w_c = y[m_ + 4], y[m_ + 5], y[m_ + 6]
    ct, st = math.cos(th), math.sin(th)
    modal = n > 0 and not frozen
    qn = modal_norm(y, n) if modal else 0.0
    h = P[H]
    o_s = 7 + n + 2 * Z
    for j in range(Z):
        _, _, _, _, _, _, pbx, pby, vbx, vby = roller_in_cage(
            j, y, m_, n, Z, cx, cy, ct, st, dcx, dcy, w_c
        )
        wrel = (y[m_ + o_s + j] - w_c) * h
        f2x, f2y, f3x, f3y, _, _ = pocket_wall_forces(
            j, pbx, pby, vbx, vby, wrel, y, m_, n, modal, qn, wn, wt, wo, wp, wm, wb, K4, c4, P
        )
        fw[j, 0], fw[j, 1] = -f2x, -f2y
        fw[Z + j, 0], fw[Z + j, 1] = -f3x, -f3y
    guide_forces(w_i, y, m_, P, ga, fw, Z, modal)


# the arrays of ``interface_kernel`` as views of one float buffer: header of the int buffer
(I_P, I_K4, I_C4, I_WN, I_WT, I_WO, I_WP, I_WM, I_WB, I_GA, I_END, I_Z, I_N, I_FROZEN) = range(14)


def pack_interface(
    d: dict, Z: int, n: int, frozen: bool, inner_speed: float, ramp_s: float
) -> tuple[np.ndarray, np.ndarray]:
    """(pf, pi): ``interface_kernel``'s arrays of ``pack_parameters`` in one float buffer
    and their offsets (a numba call costs ~0.1 us per argument to dispatch, and a tuple of
    arrays as much per element; the per-step root stress calls it at every step), then the
    inner ring's speed and its ramp time (``inner_speed_of``)."""
    names = ("P", "K4", "c4", "wn", "wt", "wo", "wp", "wm", "wb", "ga")
    parts = [np.ascontiguousarray(d[k], dtype=float).ravel() for k in names]
    offsets = np.cumsum([0] + [a.size for a in parts])
    pi = np.zeros(I_FROZEN + 1, dtype=np.int64)
    pi[: I_END + 1] = offsets
    pi[I_Z], pi[I_N], pi[I_FROZEN] = Z, n, int(frozen)
    return np.concatenate(parts + [np.array([inner_speed, ramp_s], dtype=float)]), pi


@njit
def inner_speed_of(t, pf, pi):
    """``BearingModel.inner_omega``: the speed stored by ``pack_interface``, ramped in
    linearly from 0 over its ramp time."""
    w, ramp = pf[pi[I_END]], pf[pi[I_END] + 1]
    if ramp > 0.0 and t < ramp:
        return w * max(t, 0.0) / ramp
    return w


@njit
def interface_packed(w_i, y, pf, pi, fw):
    """``interface_kernel`` with its arrays unpacked from ``pack_interface``'s buffers."""
    Z, n = pi[I_Z], pi[I_N]
    ng = pi[I_END] - pi[I_GA]
    interface_kernel(
        w_i,
        y,
        pf[pi[I_P] : pi[I_K4]],
        pf[pi[I_K4] : pi[I_C4]],
        pf[pi[I_C4] : pi[I_WN]],
        pf[pi[I_WN] : pi[I_WT]].reshape((2, Z, 2)),
        pf[pi[I_WT] : pi[I_WO]].reshape((2, Z, 2)),
        pf[pi[I_WO] : pi[I_WP]].reshape((2, Z)),
        pf[pi[I_WP] : pi[I_WM]].reshape((Z, 2, n)),
        pf[pi[I_WM] : pi[I_WB]].reshape((Z, 2, n)),
        pf[pi[I_WB] : pi[I_GA]].reshape((Z, 2)),
        pf[pi[I_GA] : pi[I_GA] + ng],
        Z,
        n,
        pi[I_FROZEN] != 0,
        fw,
    )


@njit
def rhs_kernel(
    w_i, y, P, K4, c4, wn, wt, wo, wp, wm, wb, kq, dq, a, Pm, G, cv, ga, gm, Z, n, frozen, dy, fw
):
    h = P[H]
    m_ = 7 + n + 3 * Z
    for k in range(m_):
        dy[k] = y[m_ + k]
    o_r, o_p, o_s = 7 + n, 7 + n + Z, 7 + n + 2 * Z
    Oix, Oiy, Oox, Ooy = y[0], y[1], y[2], y[3]
    dOix, dOiy, dOox, dOoy = y[m_], y[m_ + 1], y[m_ + 2], y[m_ + 3]
    cx, cy, th = y[4], y[5], y[6]
    dcx, dcy, w_c = y[m_ + 4], y[m_ + 5], y[m_ + 6]
    ct, st = math.cos(th), math.sin(th)
    modal = n > 0 and not frozen
    qn = modal_norm(y, n) if modal else 0.0
    Fi_x = 0.0
    Fi_y = 0.0
    Fo_x = 0.0
    Fo_y = 0.0
    Fc_x = 0.0
    Fc_y = 0.0
    Mc = 0.0
    Qq = np.zeros(n)
    m = P[MR]
    use_t = P[TRAC] == 1.0
    for j in range(Z):
        r, dr, dphi = y[o_r + j], y[m_ + o_r + j], y[m_ + o_p + j]
        w = y[m_ + o_s + j]
        px, py, vx, vy, cphi, sphi, pbx, pby, vbx, vby = roller_in_cage(
            j, y, m_, n, Z, cx, cy, ct, st, dcx, dcy, w_c
        )
        # inner race
        dix, diy = px - Oix, py - Oiy
        di = math.sqrt(dix * dix + diy * diy)
        nix, niy = dix / di, diy / di
        d0 = P[RI] + h - di
        dd0 = -((vx - dOix) * nix + (vy - dOiy) * niy)
        ur0 = (-dOix * niy + dOiy * nix) + w_i * (di - h)
        uw0 = (-vx * niy + vy * nix) - w * h
        s0 = ur0 - uw0
        Q0 = normal(d0, dd0, K4[0], c4[0], P)
        T0 = friction(s0, 0.5 * (ur0 + uw0), P) * Q0 if use_t else 0.0
        # outer race
        dox, doy = px - Oox, py - Ooy
        do = math.sqrt(dox * dox + doy * doy)
        nox, noy = dox / do, doy / do
        d1 = do + h - P[RO]
        dd1 = (vx - dOox) * nox + (vy - dOoy) * noy
        ur1 = (-dOox * noy + dOoy * nox) + P[WO] * (do + h)
        uw1 = (-vx * noy + vy * nox) + w * h
        s1 = ur1 - uw1
        Q1 = normal(d1, dd1, K4[1], c4[1], P)
        T1 = friction(s1, 0.5 * (ur1 + uw1), P) * Q1 if use_t else 0.0
        # pockets (cage frame)
        Cp = P[CP]
        f2x, f2y, f3x, f3y, T2, T3 = pocket_wall_forces(
            j, pbx, pby, vbx, vby, (w - w_c) * h, y, m_, n, modal, qn, wn, wt, wo, wp, wm, wb,
            K4, c4, P,
        )  # fmt: skip
        n2x, n2y = wn[0, j, 0], wn[0, j, 1]
        n3x, n3y = wn[1, j, 0], wn[1, j, 1]
        # forces on the roller
        Fix = Q0 * nix - T0 * niy
        Fiy = Q0 * niy + T0 * nix
        Fox = -Q1 * nox - T1 * noy
        Foy = -Q1 * noy + T1 * nox
        fw[j, 0], fw[j, 1] = -f2x, -f2y
        fw[Z + j, 0], fw[Z + j, 1] = -f3x, -f3y
        fbx, fby = f2x + f3x, f2y + f3y
        fpx, fpy = ct * fbx - st * fby, st * fbx + ct * fby
        Mz = h * (T1 - T0 + T2 - T3)
        c2x, c2y = pbx - h * n2x, pby - h * n2y
        c3x, c3y = pbx - h * n3x, pby - h * n3y
        Mc -= (c2x * f2y - c2y * f2x) + (c3x * f3y - c3y * f3x)
        if modal and (f2x != 0.0 or f2y != 0.0 or f3x != 0.0 or f3y != 0.0):
            for k in range(n):
                Qq[k] -= (
                    wp[j, 0, k] * f2x + wp[j, 1, k] * f2y + wm[j, 0, k] * f3x + wm[j, 1, k] * f3y
                )
        Fx = Fix + Fox + fpx + m * P[GX]
        Fy = Fiy + Foy + fpy + m * P[GY]
        Fr = Fx * cphi + Fy * sphi
        Fphi = -Fx * sphi + Fy * cphi
        if P[DRAG] == 1.0:
            V = r * dphi
            Fphi -= 0.5 * P[CD] * P[RHO] * P[AREA] * V * abs(V)
            ksp = 0.5 * (math.pi * 2.0 * h * P[LEN]) * 2.0 * h * P[ETAM] * h / Cp
            Mz -= ksp * (w - w_c)
        dy[m_ + o_r + j] = Fr / m + r * dphi * dphi
        dy[m_ + o_p + j] = (Fphi / m - 2.0 * dr * dphi) / r
        dy[m_ + o_s + j] = Mz / P[JR]
        Fi_x -= Fix
        Fi_y -= Fiy
        Fo_x -= Fox
        Fo_y -= Foy
        Fc_x -= fpx
        Fc_y -= fpy
    # guide film on the cage (reaction on the inner ring)
    Fgx, Fgy, Mdrag = guide_forces(w_i, y, m_, P, ga, fw, Z, modal)
    ng = ga.size
    if modal and ng > 0:
        for g in range(ng):
            for k in range(n):
                Qq[k] += gm[g, 0, k] * fw[2 * Z + g, 0] + gm[g, 1, k] * fw[2 * Z + g, 1]
    # rings
    dy[m_] = (Fi_x - Fgx + P[LX]) / P[MI] + P[GX]
    dy[m_ + 1] = (Fi_y - Fgy + P[LY]) / P[MI] + P[GY]
    dy[m_ + 2] = (Fo_x - P[KS] * Oox - P[CS] * dOox) / P[MO] + P[GX]
    dy[m_ + 3] = (Fo_y - P[KS] * Ooy - P[CS] * dOoy) / P[MO] + P[GY]
    # cage, floating frame
    dy[m_ + 4] = (Fc_x + Fgx) / P[MC] + P[GX]
    dy[m_ + 5] = (Fc_y + Fgy) / P[MC] + P[GY]
    M = Mc + Mdrag
    if n == 0 or frozen:
        dy[m_ + 6] = M / P[IC]
        for k in range(n):
            dy[m_ + 7 + k] = 0.0
        return
    q = y[7 : 7 + n]
    dqv = y[m_ + 7 : m_ + 7 + n]
    Pq = a + Pm @ q
    hv = cv - G @ q
    b = Qq - kq * q - dq * dqv + 2.0 * w_c * (G @ dqv) + w_c * w_c * Pq
    Iq = P[IC] + 2.0 * (a @ q) + q @ (Pm @ q)
    rhs_t = M - 2.0 * w_c * (Pq @ dqv)
    thdd = (rhs_t - hv @ b) / (Iq - hv @ hv)
    dy[m_ + 6] = thdd
    for k in range(n):
        dy[m_ + 7 + k] = b[k] - thdd * hv[k]


@njit
def jac_kernel(
    w_i,
    y,
    f0,
    scale,
    P,
    K4,
    c4,
    wn,
    wt,
    wo,
    wp,
    wm,
    wb,
    kq,
    dq,
    a,
    Pm,
    G,
    cv,
    ga,
    gm,
    Z,
    n,
    frozen,
    J,
):
    N = y.size
    m_ = 7 + n + 3 * Z
    yy = y.copy()
    f = np.empty(N)
    fw = np.zeros((2 * Z + ga.size, 2))
    eps = 1.4901161193847656e-08
    for i in range(N):
        for c in range(N):
            J[i, c] = 0.0
    for k in range(m_):
        J[k, m_ + k] = 1.0
    o_s = 7 + n + 2 * Z
    for c in range(N):
        if o_s <= c < o_s + Z:
            continue  # spin angle: no force depends on it
        hs = eps * max(abs(y[c]), scale[c])
        yy[c] = y[c] + hs
        hs = yy[c] - y[c]
        rhs_kernel(
            w_i,
            yy,
            P,
            K4,
            c4,
            wn,
            wt,
            wo,
            wp,
            wm,
            wb,
            kq,
            dq,
            a,
            Pm,
            G,
            cv,
            ga,
            gm,
            Z,
            n,
            frozen,
            f,
            fw,
        )
        for i in range(m_, N):
            J[i, c] = (f[i] - f0[i]) / hs
        yy[c] = y[c]


#: the arguments of ``rhs_kernel`` / ``jac_kernel`` after the state, as one named record
KernelArgs = namedtuple(
    "KernelArgs",
    "P K4 c4 wn wt wo wp wm wb kq dq a Pm G cv ga gm Z n frozen".split(),
)


def kernel_args(d: dict, Z: int, n: int, frozen: bool) -> KernelArgs:
    """``KernelArgs`` from ``pack_parameters``'s arrays and the model's sizes."""
    names = KernelArgs._fields[:-3]
    return KernelArgs(*(d[k] for k in names), int(Z), int(n), bool(frozen))


def kernels():
    """(rhs_kernel, jac_kernel); compiled on first use, then loaded from numba's cache."""
    return rhs_kernel, jac_kernel


class CompiledModel:
    """rhs / jac of a BearingModel through the numba kernels (same signatures as the model's)."""

    def __init__(self, model):
        self.model = model
        self.refresh()

    def refresh(self):
        m = self.model
        d = pack_parameters(m)
        self.args = kernel_args(d, m.n_rollers, m.cage.n_modes, m.freeze_modes)
        self.packed_interface = pack_interface(
            d, m.n_rollers, m.cage.n_modes, m.freeze_modes, m.inner_speed, m.speed_ramp_s
        )
        self._scale = m.atol_vector() * 1e3
        self._fw = np.zeros((2 * m.n_rollers + d["ga"].size, 2))
        self._rhs, self._jac = kernels()

    @staticmethod
    def _writable(a):
        # CVODE hands read-only views; numba would compile a second specialisation for them
        a = np.ascontiguousarray(a, dtype=float)
        return a if a.flags.writeable else a.copy()

    def rhs(self, t, y, out=None, interface_out=None):
        """dy/dt; ``interface_out`` ((2 Z + G, 2), optional) receives the forces on the pocket
        walls (plus, then minus) and the bore patches, cage frame (see ``interface_forces``)."""
        out = np.empty(y.size) if out is None else out
        fw = self._fw if interface_out is None else interface_out
        self._rhs(self.model.inner_omega(t), self._writable(y), *self.args, out, fw)
        return out

    def interface_array(self, t, y, out=None) -> np.ndarray:
        """((2 Z + G, 2)) the forces on the pocket walls (plus, minus) and the bore patches,
        cage frame, by ``interface_kernel`` alone: ``rhs``'s ``interface_out``, bit for bit."""
        fw = np.zeros_like(self._fw) if out is None else out
        interface_packed(self.model.inner_omega(t), self._writable(y), *self.packed_interface, fw)
        return fw

    def interface_forces(self, t, y) -> np.ndarray:
        """(r, 3) interface forces [N] of state y, cage frame, in ``interface_names`` order."""
        cage, Z = self.model.cage, self.model.n_rollers
        fw = self.interface_array(t, y, out=self._fw)
        return cage.interface_forces(
            fw[:Z], fw[Z : 2 * Z], fw[2 * Z :] if cage.n_guide_patches else None
        )

    def jac(self, t, y, f0=None, out=None):
        y = self._writable(y)
        f0 = self.rhs(t, y) if f0 is None else self._writable(f0)
        J = np.empty((y.size, y.size)) if out is None else out
        self._jac(self.model.inner_omega(t), y, f0, self._scale, *self.args, J)
        return J
