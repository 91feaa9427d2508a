"""Compiled (numba) station integral of the interaction integral: the one implementation of
its integrand.

M_n = sum_e V_e sum_g w_g P_1j(x_g) q_,j(x_g) for the unit auxiliary fields of modes
n = I, II, III: the plane-strain (or plane-stress) Williams fields (Anderson 2017, Tables
2.1-2.3) and the q-function of ``interaction.q_radial`` / ``q_along``, written out point by
point. numba is a requirement of the package; a numpy form of the same sum lives only in
the tests, as their oracle (``tests/interaction_oracle.py``).
"""

from __future__ import annotations

import math

import numba
import numpy as np

njit = numba.njit(cache=True, fastmath=False)


@njit
def station_integral(
    X, sig, eps, du1, V, near, bary_far, w_far, bary_near, w_near, qpar, mu, nu, kappa, nu33
):
    """M (3,) at one station; X (m, 4, 3) local node coordinates, qpar = (r_in, r_out, left, right) (<0: none)."""
    r_in, r_out, left, right = qpar[0], qpar[1], qpar[2], qpar[3]
    dr = r_out - r_in
    c = 1.0 / (2.0 * mu * math.sqrt(2.0 * math.pi))
    c3m = 2.0 / (mu * math.sqrt(2.0 * math.pi))
    M = np.zeros(3)
    xg = np.zeros(3)
    for e in range(X.shape[0]):
        if near[e]:
            bary, w = bary_near, w_near
        else:
            bary, w = bary_far, w_far
        s = sig[e]
        ep = eps[e]
        d1 = du1[e]
        for g in range(bary.shape[0]):
            for k in range(3):
                xg[k] = (
                    bary[g, 0] * X[e, 0, k]
                    + bary[g, 1] * X[e, 1, k]
                    + bary[g, 2] * X[e, 2, k]
                    + bary[g, 3] * X[e, 3, k]
                )
            r = math.hypot(xg[0], xg[1])
            # q-function and its gradient
            x = min(max((r - r_in) / dr, 0.0), 1.0)
            qr = 0.5 * (1.0 + math.cos(math.pi * x))
            dqr = -0.5 * math.pi / dr * math.sin(math.pi * x)
            x3 = xg[2]
            qs, dqs = 1.0, 0.0
            if x3 > 0 and right > 0:
                y = min(x3 / right, 1.0)
                qs = 0.5 * (1.0 + math.cos(math.pi * y))
                dqs = -0.5 * math.pi / right * math.sin(math.pi * y)
            elif x3 < 0 and left > 0:
                y = min(-x3 / left, 1.0)
                qs = 0.5 * (1.0 + math.cos(math.pi * y))
                dqs = 0.5 * math.pi / left * math.sin(math.pi * y)
            if qs == 0.0 or (qr == 0.0 and dqr == 0.0):
                continue
            rr = max(r, 1e-300)
            gq0 = qs * dqr * xg[0] / rr
            gq1 = qs * dqr * xg[1] / rr
            gq2 = qr * dqs
            if gq0 == 0.0 and gq1 == 0.0 and gq2 == 0.0:
                continue
            # a = sigma grad q; C = sym(u_,1 x grad q) - eps q_,1
            a0 = s[0, 0] * gq0 + s[0, 1] * gq1 + s[0, 2] * gq2
            a1 = s[1, 0] * gq0 + s[1, 1] * gq1 + s[1, 2] * gq2
            a2 = s[2, 0] * gq0 + s[2, 1] * gq1 + s[2, 2] * gq2
            C11 = d1[0] * gq0 - ep[0, 0] * gq0
            C22 = d1[1] * gq1 - ep[1, 1] * gq0
            C33 = d1[2] * gq2 - ep[2, 2] * gq0
            C12 = 0.5 * (d1[0] * gq1 + d1[1] * gq0) - ep[0, 1] * gq0
            C13 = 0.5 * (d1[0] * gq2 + d1[2] * gq0) - ep[0, 2] * gq0
            C23 = 0.5 * (d1[1] * gq2 + d1[2] * gq1) - ep[1, 2] * gq0
            t = math.atan2(xg[1], xg[0])
            ch, sh = math.cos(0.5 * t), math.sin(0.5 * t)
            ct, st = math.cos(t), math.sin(t)
            c3, s3 = math.cos(1.5 * t), math.sin(1.5 * t)
            pref = 1.0 / math.sqrt(2.0 * math.pi * rr)
            rs = 1.0 / math.sqrt(rr)
            wv = w[g] * V[e]
            # mode I
            s11 = pref * ch * (1 - sh * s3)
            s22 = pref * ch * (1 + sh * s3)
            s12 = pref * ch * sh * c3
            f1, f2 = c * ch * (kappa - ct), c * sh * (kappa - ct)
            g1 = c * (-0.5 * sh * (kappa - ct) + ch * st)
            g2 = c * (0.5 * ch * (kappa - ct) + sh * st)
            u1 = rs * (ct * f1 / 2 - st * g1)
            u2 = rs * (ct * f2 / 2 - st * g2)
            M[0] += wv * (
                u1 * a0 + u2 * a1 + s11 * C11 + s22 * C22 + nu33 * (s11 + s22) * C33 + 2 * s12 * C12
            )
            # mode II
            s11 = -pref * sh * (2 + ch * c3)
            s22 = pref * sh * ch * c3
            s12 = pref * ch * (1 - sh * s3)
            f1, f2 = c * sh * (kappa + 2 + ct), -c * ch * (kappa - 2 + ct)
            g1 = c * (0.5 * ch * (kappa + 2 + ct) - sh * st)
            g2 = c * (0.5 * sh * (kappa - 2 + ct) + ch * st)
            u1 = rs * (ct * f1 / 2 - st * g1)
            u2 = rs * (ct * f2 / 2 - st * g2)
            M[1] += wv * (
                u1 * a0 + u2 * a1 + s11 * C11 + s22 * C22 + nu33 * (s11 + s22) * C33 + 2 * s12 * C12
            )
            # mode III
            u3 = rs * (ct * c3m * sh / 2 - st * 0.5 * c3m * ch)
            M[2] += wv * (u3 * a2 - 2 * pref * sh * C13 + 2 * pref * ch * C23)
    return M


@njit
def station_integral_global(
    P,
    tets,
    grad_u,
    V,
    R,
    x_s,
    h,
    bary_far,
    w_far,
    bary_near,
    w_near,
    qpar,
    lam,
    mu,
    nu,
    kappa,
    nu33,
):
    """``station_integral`` from global data: node coordinates P (n, 3), the elements' nodes
    tets (m, 4), displacement gradients du_i/dx_j (m, 3, 3) in the global frame, volumes V,
    the station frame R (rows e1, e2, e3) and origin x_s; near = a node within 1.01 h of
    the front line; elements with every node outside the support of q are skipped."""
    m = tets.shape[0]
    r_out, left, right = qpar[1], qpar[2], qpar[3]
    X = np.empty((m, 4, 3))
    near = np.zeros(m, dtype=np.bool_)
    keep = np.zeros(m, dtype=np.bool_)
    for e in range(m):
        rmin, zmin, zmax = 1e300, 1e300, -1e300
        for a in range(4):
            n = tets[e, a]
            for i in range(3):
                X[e, a, i] = (
                    R[i, 0] * (P[n, 0] - x_s[0])
                    + R[i, 1] * (P[n, 1] - x_s[1])
                    + R[i, 2] * (P[n, 2] - x_s[2])
                )
            rr = math.hypot(X[e, a, 0], X[e, a, 1])
            rmin = min(rmin, rr)
            zmin = min(zmin, X[e, a, 2])
            zmax = max(zmax, X[e, a, 2])
        near[e] = rmin <= 1.01 * h
        supp = rmin < r_out
        if right > 0:
            supp = supp and zmin < right
        if left > 0:
            supp = supp and zmax > -left
        keep[e] = near[e] or supp
    idx = np.flatnonzero(keep)
    k = idx.shape[0]
    Xk = np.empty((k, 4, 3))
    sig = np.empty((k, 3, 3))
    eps = np.empty((k, 3, 3))
    du1 = np.empty((k, 3))
    Vk = np.empty(k)
    nk = np.empty(k, dtype=np.bool_)
    G = np.empty((3, 3))
    for j in range(k):
        e = idx[j]
        Xk[j] = X[e]
        Vk[j] = V[e]
        nk[j] = near[e]
        # local gradient R grad_u R^T
        for i in range(3):
            for l in range(3):
                acc = 0.0
                for p in range(3):
                    for q in range(3):
                        acc += R[i, p] * grad_u[e, p, q] * R[l, q]
                G[i, l] = acc
        tr = G[0, 0] + G[1, 1] + G[2, 2]
        for i in range(3):
            du1[j, i] = G[i, 0]
            for l in range(3):
                eps[j, i, l] = 0.5 * (G[i, l] + G[l, i])
                sig[j, i, l] = 2.0 * mu * eps[j, i, l]
            sig[j, i, i] += lam * tr
    return station_integral(
        Xk, sig, eps, du1, Vk, nk, bary_far, w_far, bary_near, w_near, qpar, mu, nu, kappa, nu33
    ), k
