"""Compiled (numba) per-step crack-root stress: forces, product, bound and measures in one call.

The root stress of the reduced cage is linear in x = [q, f_xy, omega^2] (the modal
coordinates, the in-plane interface forces, the squared cage speed; ``root_stress.
RootStressOperator``): sigma_e = B_e x for root element e, and its von Mises stress is the
seminorm vm_e(x) = |A_e x| with A_e = M B_e (M the square root of the von Mises quadratic
form). At every accepted integrator step ``record_step`` evaluates

* the interface forces of the state: with the compiled model, ``compiled.interface_kernel``
  (``interface_packed``) at the accepted state itself (the pocket-wall and bore-patch
  forces of ``rhs_kernel``'s work array ``fw`` by the same functions, without the rest of
  the right-hand side; x is built from ``fw`` directly, B's columns being permuted into
  ``fw``'s order);
* sigma_e exactly on a few candidate elements (the hottest);
* a rigorous bound for every other element, in groups of elements that each keep their own
  anchor state x_g (the state of the group's last exact evaluation) and its group maxima
  V_g = max_e vm_e(x_g), Lambda_g,b = max_e L_e,b over the blocks b of x (the modes, each
  interface node, the spin), L_e,b = ||A_e,b W_b^-1||_2 (spectral norm): by the triangle
  inequality and the definition of the operator norm

      vm_e(x) <= vm_e(x_g) + sum_b L_e,b |W_b (x - x_g)_b|                          (1)

  and, with a reference state x_r shared by all groups and d_g,b = |W_b (x_r - x_g)_b|,
  |W_b (x - x_g)_b| <= |W_b (x - x_r)_b| + d_g,b, so one product per group,

      max_(e in g) vm_e(x) <= C_g + Lambda_g . D,   C_g = V_g + Lambda_g . d_g,   (2)
      D_b = |W_b (x - x_r)_b|,

  clears most groups (superblocks of groups first, with their maxima of C_g and
  Lambda_g); a group that (2) does not clear is tested by (1) with its exact distance
  (group maxima, then its elements by decreasing vm_e(x_g)), and when an element's bound
  (1) exceeds the level the whole group is evaluated exactly and re-anchored at x (its
  bound is then tight again). x_r moves to x when groups are flagged by (2) alone too
  often; d_g then grows by D (triangle inequality) until the group's next exact distance;
* before that exact distance, a group that (2) flags is tried by its path bound: with the
  path lengths Pi_b(n) = sum over the steps i <= n of |W_b (x_i - x_i-1)_b| (zeroed every
  PATH_STEPS steps, each E_g taking the path so far) and its last exact distance at step c,
  |W_b (x_n - x_g)_b| <= |W_b (x_c - x_g)_b| + Pi_b(n) - Pi_b(c), so

      max_(e in g) vm_e(x_n) <= M_g + Lambda_g . (Pi(n) - Pi(c)) = V_g + E_g + Lambda_g . Pi(n)   (3)

  with M_g the largest bound (1) of the group's elements at step c (V_g + Lambda_g . Dg,
  or the element by element maximum when (1) cleared them one by one; E_g = M_g - V_g -
  Lambda_g . Pi(c), E_g = -Lambda_g . Pi(c) when the group is anchored at x_c). A group
  flagged at consecutive steps is then cleared by one product instead of an exact
  distance; (3) has a relative margin _PATH_ROUND against the rounding of Pi and E_g;
* the products skip the zero entries of x (the walls without contact: on average 59 of
  the 74 interface nodes at a step of the N1013 1.5 mm run), with each group's and the
  candidates' stress rows stored transposed;
* the level the bounds are checked against: max(the candidates' von Mises at this step,
  the largest value recorded so far in this cage revolution), so that every step whose
  maximum over *all* root elements reaches its revolution's level is recorded exactly
  (see ``root_stress.RootStressRecorder``);
* von Mises, the largest principal stress (Smith's closed form) and the signed opening
  stress n.sigma.n at the element of largest |opening| over the evaluated elements, the
  same formulas as ``fe.stress.von_mises`` and ``root_stress.max_principal``.

An evaluated element hotter than every candidate replaces the coolest candidate.
``tests/test_dynamics_root_stress_kernel.py`` checks the running and per-revolution maxima
against a dense evaluation of every root element with the numpy model's forces.
"""

from __future__ import annotations

import math

import numpy as np

from workbench.dynamics.compiled import inner_speed_of, interface_packed
from workbench.dynamics.laws._jit import njit, njit_options

# the products may be summed in any order (SIMD); nothing else relaxes IEEE semantics
njit_sum = njit_options(fastmath={"reassoc", "contract"})


def von_mises_root() -> np.ndarray:
    """M with vm(s)^2 = |M s|^2 for Voigt s (xx yy zz yz xz xy): the square root of
    Q = [[1, -1/2, -1/2], [-1/2, 1, -1/2], [-1/2, -1/2, 1]] (+) 3 I (shears)."""
    Q = np.zeros((6, 6))
    Q[:3, :3] = [[1.0, -0.5, -0.5], [-0.5, 1.0, -0.5], [-0.5, -0.5, 1.0]]
    Q[3:, 3:] = 3.0 * np.eye(3)
    w, V = np.linalg.eigh(Q)
    return (V * np.sqrt(np.clip(w, 0.0, None))) @ V.T


# owned here (the kernel module), used by ``root_stress.RootStressOperator`` too
VM_ROOT = von_mises_root()


# indices of the float state vector ``st`` of ``record_step``
(
    ST_T,  # time of the step (recorded time: the run's time + t_offset)
    ST_ANGLE,  # cage angle of the step
    ST_LEVEL,  # largest value recorded so far in this revolution (the run before settle_s)
    ST_HAS_REF,  # 1 once the reference angle (the angle at settle_s) is known
    ST_ANGLE_REF,
    ST_PROGRESS,  # running max of |angle - reference| (dynamics.peaks.revolution_boundaries)
    ST_REVOLUTION,  # revolution of the last step (-1 before settle_s)
    ST_NCAND,  # number of candidates
    ST_SPURIOUS,  # groups flagged only by the distance to x_r since its last move
    ST_RESET,  # spurious flags that move x_r
    ST_SETTLE,  # settle_s
    ST_HAS_LAST,  # 1 once a step was recorded
    ST_LAST_T,  # time and cage angle of the last step
    ST_LAST_ANGLE,
    ST_PATH_N,  # steps since the path lengths Pi were last set to zero
    ST_SIZE,
) = range(16)
# indices of the counters ``cnt``
(
    CNT_GROUP_EVALUATIONS,
    CNT_STEPS_WITH_GROUPS,
    CNT_OFF_CANDIDATES,
    CNT_RESETS,
    CNT_SUPER_FLAGGED,
    CNT_FLAGGED,
    CNT_ELEMENT_CHECKS,  # elements of flagged groups checked by (1) one by one
    CNT_PATH_CLEARED,  # groups (2) flagged and the path bound (3) cleared
    CNT_SIZE,
) = range(9)
# the path lengths of bound (3) are set to zero every PATH_STEPS steps (their rounding
# stays ~1e-13 relative); _PATH_ROUND: relative margin of (3) against that rounding
PATH_STEPS = 4096
_PATH_ROUND = 1e-9
# relative margin of the bound test against rounding of the products
_ROUND = 1e-12
# a step whose turned angle lies this close [rad] to a revolution boundary k 2 pi is
# evaluated exactly and kept out of both revolutions' levels (rounding of the angle)
_BOUNDARY_RAD = 1e-9
TWO_PI = 2.0 * math.pi


@njit
def element_measures(s, o, s1_floor):
    """(von Mises, max principal) of the Voigt row s[o:o+6] (xx yy zz yz xz xy); the max
    principal is -inf when it cannot exceed s1_floor (then it is not computed)."""
    xx, yy, zz, yz, xz, xy = s[o], s[o + 1], s[o + 2], s[o + 3], s[o + 4], s[o + 5]
    vm = math.sqrt(
        0.5 * ((xx - yy) ** 2 + (yy - zz) ** 2 + (zz - xx) ** 2)
        + 3.0 * (yz * yz + xz * xz + xy * xy)
    )
    m = (xx + yy + zz) / 3.0
    if m + (2.0 / 3.0) * vm * (1.0 + 1e-12) <= s1_floor:
        # sigma_1 = m + 2 sqrt(J2/3) cos(phi) <= m + (2/3) vm: below the running maximum
        return vm, -math.inf
    a, b, c = xx - m, yy - m, zz - m
    j2 = 0.5 * (a * a + b * b + c * c) + xy * xy + yz * yz + xz * xz
    if j2 > 0.0:
        j3 = a * (b * c - yz * yz) - xy * (xy * c - yz * xz) + xz * (xy * yz - b * xz)
        arg = min(1.0, max(-1.0, 1.5 * math.sqrt(3.0) * j3 / j2**1.5))
        s1 = m + 2.0 * math.sqrt(j2 / 3.0) * math.cos(math.acos(arg) / 3.0)
    else:
        s1 = m
    return vm, s1


@njit
def opening(s, o, normal):
    """n.sigma.n of the Voigt row s[o:o+6]."""
    xx, yy, zz, yz, xz, xy = s[o], s[o + 1], s[o + 2], s[o + 3], s[o + 4], s[o + 5]
    nx, ny, nz = normal[0], normal[1], normal[2]
    return (
        nx * (xx * nx + xy * ny + xz * nz)
        + ny * (xy * nx + yy * ny + yz * nz)
        + nz * (xz * nx + yz * ny + zz * nz)
    )


@njit_sum
def block_norms(x, x0, W, bstart, out):
    """out_b = |W_b (x - x0)_b| over the column blocks [bstart[b], bstart[b + 1])."""
    for b in range(bstart.size - 1):
        acc = 0.0
        for j in range(bstart[b], bstart[b + 1]):
            d = W[j] * (x[j] - x0[j])
            acc += d * d
        out[b] = math.sqrt(acc) if acc > 0.0 else 0.0  # most walls: no contact in either


@njit_sum
def sparse_matvec_t(AT, nz, nnz, x, out, rows):
    """out[:rows] = A x over the nonzero entries nz[:nnz] of x, from A's transpose AT (m, >=
    rows), C-contiguous: a zero entry of x (a wall without contact) costs no memory traffic."""
    for i in range(rows):
        out[i] = 0.0
    for t in range(nnz):
        j = nz[t]
        xj = x[j]
        for i in range(rows):
            out[i] += xj * AT[j, i]


@njit_sum
def _dot(a, b):
    acc = 0.0
    for i in range(a.size):
        acc += a[i] * b[i]
    return acc


@njit
def group_maxima(g, size, vm0, L, is_cand, V, Lam):
    """V_g and Lambda_g over the group's elements that are not candidates."""
    e0, e1 = g * size, min((g + 1) * size, vm0.size)
    v = 0.0
    for b in range(Lam.shape[1]):
        Lam[g, b] = 0.0
    for e in range(e0, e1):
        if is_cand[e]:
            continue
        v = max(v, vm0[e])
        for b in range(Lam.shape[1]):
            Lam[g, b] = max(Lam[g, b], L[e, b])
    V[g] = v


@njit
def sort_group(g, size, vm0, order):
    """order[g size : (g + 1) size]: the group's elements by decreasing vm0."""
    e0, e1 = g * size, min((g + 1) * size, vm0.size)
    idx = np.argsort(-vm0[e0:e1])
    for i in range(e1 - e0):
        order[e0 + i] = e0 + idx[i]


@njit
def super_maxima(s, sb, C, Lam, Cs, Lams):
    """The maxima of C_g and Lambda_g over the groups of superblock s (sb groups each)."""
    n_groups = C.size
    c = -math.inf
    for b in range(Lams.shape[1]):
        Lams[s, b] = 0.0
    for g in range(s * sb, min((s + 1) * sb, n_groups)):
        c = max(c, C[g])
        for b in range(Lams.shape[1]):
            Lams[s, b] = max(Lams[s, b], Lam[g, b])
    Cs[s] = c


@njit
def _set_step(st, t_rec, angle):
    """The step's time and angle; the reference angle at settle_s once a step reaches it,
    interpolated between the two steps around settle_s as ``numpy.interp`` does in
    ``dynamics.peaks.revolution_boundaries``."""
    settle = st[ST_SETTLE]
    if st[ST_HAS_REF] == 0.0 and t_rec >= settle:
        ref = angle
        t0, a0 = st[ST_LAST_T], st[ST_LAST_ANGLE]
        if st[ST_HAS_LAST] != 0.0 and t0 < settle < t_rec:
            ref = (angle - a0) / (t_rec - t0) * (settle - t0) + a0
        st[ST_ANGLE_REF], st[ST_HAS_REF] = ref, 1.0
    st[ST_LAST_T], st[ST_LAST_ANGLE], st[ST_HAS_LAST] = t_rec, angle, 1.0
    st[ST_T], st[ST_ANGLE] = t_rec, angle


@njit
def _level_of_step(vm_c, st):
    """The level of this step's bound check and whether the step may be folded into it.

    Before settle_s: the running max of the run. From settle_s: the largest value recorded so
    far in the step's cage revolution, revolution k holding the steps whose progress (running
    max of |angle - angle(settle_s)|) lies in [2 pi k, 2 pi (k + 1)), as
    ``dynamics.peaks.revolution_boundaries`` counts them. A step within _BOUNDARY_RAD of a
    boundary is checked against the candidates alone (so recorded exactly) and not folded."""
    fold = True
    if st[ST_HAS_REF] != 0.0:
        p = max(st[ST_PROGRESS], abs(st[ST_ANGLE] - st[ST_ANGLE_REF]))
        st[ST_PROGRESS] = p
        rev_lo = math.floor((p - _BOUNDARY_RAD) / TWO_PI)
        rev_hi = math.floor((p + _BOUNDARY_RAD) / TWO_PI)
        if rev_hi > st[ST_REVOLUTION]:
            st[ST_REVOLUTION], st[ST_LEVEL] = rev_hi, -math.inf
        fold = rev_lo == rev_hi
    return (max(vm_c, st[ST_LEVEL]) if fold else vm_c), fold


@njit
def record_step(
    y, q0, w_index, F, A2, W, bstart, L, size, vm0, order, is_cand, xg, V, Lam, dg, C, Cs,
    Lams, xr, cand, Bc, x, nz, D, Dg, sbuf, normal, has_normal, st, cnt, out, E, Pi, x_prev,
):  # fmt: skip
    """One accepted step (module docstring): x from y and the interface forces F (nf, c) in
    the column order of A2 ((G, m, 6 size): each group's stress rows, transposed), the
    candidates (Bc (m, 6 n_cand), transposed), the bound, the measures. Writes (von Mises,
    max principal, opening, position of the element of the maximum) to out."""
    k = vm0.size
    n_groups = V.size
    nf, c = F.shape
    n = x.size - c * nf - 1
    for i in range(n):
        x[i] = y[q0 + i]
    for i in range(nf):
        for j in range(c):
            x[n + c * i + j] = F[i, j]
    w = y[w_index]
    x[n + c * nf] = w * w
    nnz = 0
    for j in range(x.size):
        if x[j] != 0.0:
            nz[nnz] = j
            nnz += 1
    # the candidates, exactly
    nc = int(st[ST_NCAND])
    sparse_matvec_t(Bc, nz, nnz, x, sbuf, 6 * nc)
    vm_c = -1.0
    vm_cmin = math.inf
    i_cmin = 0
    s1_max = -math.inf
    op_best = 0.0
    best = -1
    for i in range(nc):
        vm, s1 = element_measures(sbuf, 6 * i, s1_max)
        if vm > vm_c:
            vm_c, best = vm, cand[i]
        if vm < vm_cmin:
            vm_cmin, i_cmin = vm, i
        s1_max = max(s1_max, s1)
        if has_normal:
            on = opening(sbuf, 6 * i, normal)
            if abs(on) > abs(op_best):
                op_best = on
    level, fold = _level_of_step(vm_c, st)
    thr = level - _ROUND * abs(level)
    vm_rec = vm_c
    groups_done = 0
    if n_groups > 0:
        # the path lengths since their last zero (bound (3)); zeroed every PATH_STEPS steps,
        # each group's E_g taking the path so far (E_g + Lambda_g . Pi is unchanged)
        block_norms(x, x_prev, W, bstart, Dg)
        for b in range(Dg.size):
            Pi[b] += Dg[b]
        for j in range(x.size):
            x_prev[j] = x[j]
        st[ST_PATH_N] += 1.0
        if st[ST_PATH_N] >= PATH_STEPS:
            for g in range(n_groups):
                if E[g] < math.inf:
                    E[g] += _dot(Lam[g], Pi)
            for b in range(Pi.size):
                Pi[b] = 0.0
            st[ST_PATH_N] = 0.0
        block_norms(x, xr, W, bstart, D)
        n_super = Cs.size
        sb = (n_groups + n_super - 1) // n_super
        for s_ in range(n_super):
            if Cs[s_] + _dot(Lams[s_], D) <= thr:  # (2), maxima over the superblock
                continue
            cnt[CNT_SUPER_FLAGGED] += 1
            for g in range(s_ * sb, min((s_ + 1) * sb, n_groups)):
                if C[g] + _dot(Lam[g], D) <= thr:  # (2)
                    continue
                lp = _dot(Lam[g], Pi)
                if V[g] + E[g] + lp + _PATH_ROUND * (abs(E[g]) + lp + abs(thr)) <= thr:  # (3)
                    cnt[CNT_PATH_CLEARED] += 1
                    continue
                cnt[CNT_FLAGGED] += 1
                block_norms(x, xg[g], W, bstart, Dg)
                slack = _dot(Lam[g], Dg)
                E[g] = slack - lp
                if V[g] + slack <= thr:  # (1), group maxima
                    # only the distance to x_r flagged it: its exact distance to x_r
                    st[ST_SPURIOUS] += 1.0
                    block_norms(xr, xg[g], W, bstart, Dg)
                    for b in range(D.size):
                        dg[g, b] = Dg[b]
                    C[g] = V[g] + _dot(Lam[g], Dg)
                    continue
                e0, e1 = g * size, min((g + 1) * size, k)
                hit = False
                mx = -math.inf  # max_e of vm_e(x_g) + L_e . Dg over the group's elements
                for i in range(e0, e1):  # (1), per element, by decreasing vm_e(x_g)
                    e = order[i]
                    if is_cand[e]:
                        continue
                    if vm0[e] + slack <= thr:
                        # this and every further element: vm_e(x_g) + L_e . Dg <= thr
                        mx = max(mx, vm0[e] + slack)
                        break
                    cnt[CNT_ELEMENT_CHECKS] += 1
                    b_e = vm0[e] + _dot(L[e], Dg)
                    if b_e > thr:
                        hit = True
                        break
                    mx = max(mx, b_e)
                if not hit:
                    # cleared element by element: the path bound (3) starts from their
                    # largest bound, not from V_g + slack
                    if mx > -math.inf:
                        E[g] = mx - V[g] - lp
                    continue
                # evaluate the group exactly and re-anchor it at x
                sparse_matvec_t(A2[g], nz, nnz, x, sbuf, 6 * (e1 - e0))
                for e in range(e0, e1):
                    vm, s1 = element_measures(sbuf, 6 * (e - e0), s1_max)
                    vm0[e] = vm
                    if is_cand[e]:
                        continue
                    if vm > vm_rec:
                        vm_rec, best = vm, e
                    s1_max = max(s1_max, s1)
                    if has_normal:
                        on = opening(sbuf, 6 * (e - e0), normal)
                        if abs(on) > abs(op_best):
                            op_best = on
                v = 0.0  # V_g at the new anchor (Lambda_g: same members, unchanged)
                for e in range(e0, e1):
                    if not is_cand[e]:
                        v = max(v, vm0[e])
                V[g] = v
                sort_group(g, size, vm0, order)
                for j in range(x.size):
                    xg[g, j] = x[j]
                for b in range(D.size):
                    dg[g, b] = D[b]
                E[g] = -lp  # anchored at x: |W (x_n - x_g)| <= Pi(n) - Pi(now)
                C[g] = V[g] + _dot(Lam[g], D)
                groups_done += 1
            super_maxima(s_, sb, C, Lam, Cs, Lams)
        if st[ST_SPURIOUS] > st[ST_RESET]:
            # x_r moves to x; each group's distance to it grows by at most D (triangle
            # inequality; tightened when the group is next flagged)
            for j in range(x.size):
                xr[j] = x[j]
            for g in range(n_groups):
                for b in range(D.size):
                    dg[g, b] += D[b]
                C[g] = V[g] + _dot(Lam[g], dg[g])
            for s_ in range(n_super):
                super_maxima(s_, sb, C, Lam, Cs, Lams)
            st[ST_SPURIOUS] = 0.0
            cnt[CNT_RESETS] += 1
    if groups_done:
        cnt[CNT_GROUP_EVALUATIONS] += groups_done
        cnt[CNT_STEPS_WITH_GROUPS] += 1
    if vm_rec > vm_c:
        # the maximum lay off the candidates: it replaces the coolest candidate, which
        # returns to its group with its value at the group's anchor
        cnt[CNT_OFF_CANDIDATES] += 1
        old = cand[i_cmin]
        g_old, g_new = old // size, best // size
        o_old = 6 * (old - g_old * size)
        for r in range(6):
            acc = 0.0
            for j in range(x.size):
                acc += A2[g_old, j, o_old + r] * xg[g_old, j]
            sbuf[r] = acc
        vm0[old], _ = element_measures(sbuf, 0, math.inf)
        is_cand[old] = 0
        is_cand[best] = 1
        cand[i_cmin] = best
        o_new = 6 * (best - g_new * size)
        for j in range(x.size):
            for r in range(6):
                Bc[j, 6 * i_cmin + r] = A2[g_new, j, o_new + r]
        sb = (n_groups + Cs.size - 1) // Cs.size
        sort_group(g_old, size, vm0, order)
        for g in (g_old, g_new):
            group_maxima(g, size, vm0, L, is_cand, V, Lam)
            E[g] = math.inf  # Lambda_g changed: no path bound until its next exact distance
            C[g] = V[g] + _dot(Lam[g], dg[g])
            super_maxima(g // sb, sb, C, Lam, Cs, Lams)
    if fold:
        st[ST_LEVEL] = max(st[ST_LEVEL], vm_rec)
    if not has_normal:
        op_best = s1_max
    out[0], out[1], out[2], out[3] = vm_rec, s1_max, op_best, best


# the packed layout of ``record_packed``: header of the int buffer ``ib``
(
    H_K,
    H_M,
    H_NB,
    H_G,
    H_NSUPER,
    H_SIZE,
    H_Q0,
    H_W,
    H_HAS_NORMAL,
    H_NF,
    H_C,
    H_NCAP,
    # offsets of the views into fb (float) and ib (int)
    H_W_OFF,
    H_VM0,
    H_XG,
    H_V,
    H_LAM,
    H_DG,
    H_CC,
    H_CS,
    H_LAMS,
    H_XR,
    H_X,
    H_D,
    H_DGB,
    H_SBUF,
    H_NORMAL,
    H_ST,
    H_OUT,
    H_F,
    H_BSTART,
    H_ORDER,
    H_CAND,
    H_CNT,
    H_ISCAND,
    H_NZ,
    H_E,
    H_PI,
    H_XPREV,
    H_SIZE_OF_HEADER,
) = range(40)


@njit
def record_packed(y, A2, L, Bc, fb, ib, t_rec, angle):
    """``record_step`` with its small arrays as views of one float and one int buffer (a
    numba call costs ~0.1 us per argument to dispatch; 30 arrays cost more than the bound)."""
    k, m, nb, G, ns = ib[H_K], ib[H_M], ib[H_NB], ib[H_G], ib[H_NSUPER]
    nf, c, ncap = ib[H_NF], ib[H_C], ib[H_NCAP]
    F = fb[ib[H_F] : ib[H_F] + nf * c].reshape((nf, c))
    _set_step(fb[ib[H_ST] : ib[H_ST] + ST_SIZE], t_rec, angle)
    record_step(
        y,
        ib[H_Q0],
        ib[H_W],
        F,
        A2,
        fb[ib[H_W_OFF] : ib[H_W_OFF] + m],
        ib[ib[H_BSTART] : ib[H_BSTART] + nb + 1],
        L,
        ib[H_SIZE],
        fb[ib[H_VM0] : ib[H_VM0] + k],
        ib[ib[H_ORDER] : ib[H_ORDER] + k],
        ib[ib[H_ISCAND] : ib[H_ISCAND] + k],
        fb[ib[H_XG] : ib[H_XG] + G * m].reshape((G, m)),
        fb[ib[H_V] : ib[H_V] + G],
        fb[ib[H_LAM] : ib[H_LAM] + G * nb].reshape((G, nb)),
        fb[ib[H_DG] : ib[H_DG] + G * nb].reshape((G, nb)),
        fb[ib[H_CC] : ib[H_CC] + G],
        fb[ib[H_CS] : ib[H_CS] + ns],
        fb[ib[H_LAMS] : ib[H_LAMS] + ns * nb].reshape((ns, nb)),
        fb[ib[H_XR] : ib[H_XR] + m],
        ib[ib[H_CAND] : ib[H_CAND] + ncap],
        Bc,
        fb[ib[H_X] : ib[H_X] + m],
        ib[ib[H_NZ] : ib[H_NZ] + m],
        fb[ib[H_D] : ib[H_D] + nb],
        fb[ib[H_DGB] : ib[H_DGB] + nb],
        fb[ib[H_SBUF] : ib[H_SBUF] + 6 * max(ncap, ib[H_SIZE], 1)],
        fb[ib[H_NORMAL] : ib[H_NORMAL] + 3],
        ib[H_HAS_NORMAL] != 0,
        fb[ib[H_ST] : ib[H_ST] + ST_SIZE],
        ib[ib[H_CNT] : ib[H_CNT] + CNT_SIZE],
        fb[ib[H_OUT] : ib[H_OUT] + 4],
        fb[ib[H_E] : ib[H_E] + G],
        fb[ib[H_PI] : ib[H_PI] + nb],
        fb[ib[H_XPREV] : ib[H_XPREV] + m],
    )


@njit
def record_packed_rhs(w_i, pf, pi, y, A2, L, Bc, fb, ib, t_rec, angle):
    """``record_packed`` with the interface forces of the compiled model at y:
    ``interface_packed(w_i, y, pf, pi, F)`` (``CompiledModel.packed_interface``) fills F
    with the forces on the pocket walls (plus, minus) and the bore patches."""
    nf, c = ib[H_NF], ib[H_C]
    F = fb[ib[H_F] : ib[H_F] + nf * c].reshape((nf, c))
    for i in range(nf):
        for j in range(c):
            F[i, j] = 0.0
    interface_packed(w_i, y, pf, pi, F)
    record_packed(y, A2, L, Bc, fb, ib, t_rec, angle)


@njit
def functional_row(x, KC, out):
    """out = x KC for KC (m, mk): each out[i] summed over j in order (x_j KC[j, i], a zero x_j
    skipped: the interface forces of the walls out of contact), so that a step gives the
    same bits on the batched and the per-call path; the inner loop runs along a row of KC."""
    mk = KC.shape[1]
    for i in range(mk):
        out[i] = 0.0
    for j in range(KC.shape[0]):
        xj = x[j]
        if xj != 0.0:
            for i in range(mk):
                out[i] += xj * KC[j, i]


@njit
def record_batch(
    ts, t_offset, Y, count, pf, pi, A2, L, Bc, fb, ib, series, row0, track, x_max, KC, kseries
):
    """``record_packed_rhs`` for the accepted states Y[:count] at the run's times ts[:count],
    in their order (the same arithmetic as one call per step): the inner ring's speed from
    ``compiled.inner_speed_of``, the cage angle y[6] of the compiled layout, t_rec = t +
    t_offset; (t_rec, von Mises, max principal, opening, cage angle) into series[row0 + b];
    the running maximum (track[0], its time track[1], x at it x_max) updated; the linear
    functionals KC (m, mk) of each step's x (the kernel's column order; e.g. K along the
    crack front) into kseries[row0 + b] by ``functional_row`` (mk = 0: none). A batch keeps
    the bound's arrays in cache between the steps, which the integrator evicts between two
    of its steps."""
    o = ib[H_OUT]
    ox = ib[H_X]
    m = ib[H_M]
    mk = KC.shape[1]
    for b in range(count):
        y = Y[b]
        t_rec = ts[b] + t_offset
        angle = y[6]
        record_packed_rhs(inner_speed_of(ts[b], pf, pi), pf, pi, y, A2, L, Bc, fb, ib, t_rec, angle)
        r = row0 + b
        series[r, 0] = t_rec
        series[r, 1] = fb[o]
        series[r, 2] = fb[o + 1]
        series[r, 3] = fb[o + 2]
        series[r, 4] = angle
        if mk:
            functional_row(fb[ox : ox + m], KC, kseries[r])
        if fb[o] > track[0]:
            track[0], track[1] = fb[o], t_rec
            for j in range(m):
                x_max[j] = fb[ox + j]


def rounded_up_float32(a: np.ndarray) -> np.ndarray:
    """a in float32, every entry rounded up (>= a): the bound's norms in half the memory,
    still upper bounds (the flagged groups' element checks read one row per element)."""
    a = np.asarray(a, dtype=float)
    b = np.ascontiguousarray(a, dtype=np.float32)
    low = b.astype(float) < a
    b[low] = np.nextafter(b[low], np.float32(np.inf))
    return b


def spectral_block_norms(A: np.ndarray, bstart: np.ndarray) -> np.ndarray:
    """(k, nb) ||A_e,b||_2 of the column blocks [bstart[b], bstart[b + 1]) of A (k, 6, m).

    One column: its length; two columns: the square root of the larger eigenvalue of the
    2 x 2 Gram matrix [[a, b], [b, c]], (a + c)/2 + sqrt(((a - c)/2)^2 + b^2), in closed form;
    wider blocks: ``numpy.linalg.eigvalsh`` of the smaller Gram matrix.
    """
    k = A.shape[0]
    widths = np.diff(bstart)
    out = np.empty((k, widths.size))
    for w in np.unique(widths):
        blocks = np.flatnonzero(widths == w)
        cols = bstart[blocks][:, None] + np.arange(w)  # (nbw, w)
        blk = A[:, :, cols]  # (k, 6, nbw, w)
        if w == 1:
            out[:, blocks] = np.sqrt(np.einsum("kib,kib->kb", blk[..., 0], blk[..., 0]))
        elif w == 2:
            a = np.einsum("kib,kib->kb", blk[..., 0], blk[..., 0])
            c = np.einsum("kib,kib->kb", blk[..., 1], blk[..., 1])
            b = np.einsum("kib,kib->kb", blk[..., 0], blk[..., 1])
            lam = 0.5 * (a + c) + np.sqrt((0.5 * (a - c)) ** 2 + b * b)
            out[:, blocks] = np.sqrt(lam)
        else:
            if w <= 6:
                gram = np.einsum("kiba,kibc->kbac", blk, blk)
            else:
                gram = np.einsum("kiba,kjba->kbij", blk, blk)
            out[:, blocks] = np.sqrt(np.clip(np.linalg.eigvalsh(gram)[..., -1], 0.0, None))
    return out


class StepEvaluator:
    """The arrays of ``record_step`` for one reduced cage and one run (module docstring).

    operator: ``root_stress.RootStressOperator`` (B (k, 6, n + 3 r + 1), x = [q, f, w^2]);
    force_rows: the interface row of each row of the force array F the kernel reads (the
    compiled model's ``fw``: plus walls, minus walls, bore patches; in-plane, 2 columns), or
    None for F = the (r, 3) ``interface_forces`` of the model; pool: (k,) bool, the elements
    the first candidates are chosen among; n_candidates: elements evaluated at every step
    (all of them, and no bound, when k <= n_candidates). Bound: groups of ``group_size``
    elements (sorted by von Mises at the first step; 256: with the path bound (3) fewer,
    larger groups cost less than 64, 1.5 mm and 0.5 mm meshes, docs/performance.md),
    ``groups_per_super`` groups per
    superblock of bound (2), each mode its own block of x and the forces in blocks of
    ``force_block`` rows; x_r moves after ``reset_after`` spurious flags (default: the
    number of groups, the cost of a move in group distances).
    """

    def __init__(
        self,
        operator,
        n_modes: int,
        q_start: int,
        w_index: int,
        normal: np.ndarray | None,
        settle_s: float,
        pool: np.ndarray,
        n_candidates: int,
        force_rows: np.ndarray | None = None,
        group_size: int = 256,
        groups_per_super: int = 8,
        force_block: int = 1,
        reset_after: int | None = None,
    ):
        n, r = int(n_modes), operator.n_interfaces
        self.operator = operator
        if force_rows is None:
            rows, c = np.arange(r), 3
        else:
            rows, c = np.asarray(force_rows, dtype=int), 2
        self.force_shape = (rows.size, c)
        cols = np.concatenate(
            (np.arange(n), (n + 3 * rows[:, None] + np.arange(c)).ravel(), [n + 3 * r])
        )
        self.columns = cols
        m = cols.size
        self._Bp = np.ascontiguousarray(operator.B[:, :, cols])
        self.W = np.ascontiguousarray(operator.W[cols])
        # blocks of x: each mode alone, the forces in runs of force_block rows, the spin
        edges = np.r_[np.arange(0, rows.size, force_block), rows.size]
        self.bstart = np.concatenate((np.arange(n), n + c * edges, [m])).astype(np.int64)
        self.k, self.m, self.n = self._Bp.shape[0], m, n
        # L_e,b = ||A_e,b W_b^-1||_2, A_e = M B_e (von Mises: vm_e(x) = |A_e x|)
        self.subset = self.k > int(n_candidates)
        nb = self.bstart.size - 1
        if self.subset:
            A = (VM_ROOT @ self._Bp) / self.W
            self._L = spectral_block_norms(A, self.bstart)
            del A
        else:
            self._L = np.zeros((self.k, nb))
        self.q_start, self.w_index = int(q_start), int(w_index)
        self.settle_s = float(settle_s)
        self.has_normal = normal is not None
        self.normal = np.asarray(normal if normal is not None else np.zeros(3), dtype=float)
        self.pool = np.asarray(pool, dtype=bool)
        self.n_cand = min(int(n_candidates), self.k)
        self.size = int(group_size)
        self.groups_per_super = int(groups_per_super)
        self.reset_after = reset_after
        self.st = np.zeros(ST_SIZE)
        self.st[ST_LEVEL] = -math.inf
        self.st[ST_REVOLUTION] = -1.0
        self.st[ST_NCAND] = self.n_cand
        self.st[ST_SETTLE] = self.settle_s
        self.cnt = np.zeros(CNT_SIZE, dtype=np.int64)
        self.out = np.zeros(4)
        self.x = np.zeros(m)
        self.F = np.zeros(self.force_shape)
        self.ready = False

    def x_of(self, y: np.ndarray, F: np.ndarray) -> np.ndarray:
        """x (the kernel's column order) of state y under forces F."""
        w = float(y[self.w_index])
        q = y[self.q_start : self.q_start + self.n]
        return np.concatenate((q, np.ravel(F), [w * w]))

    def full_x(self, x: np.ndarray) -> np.ndarray:
        """x in the operator's column order (the dropped columns are zero forces)."""
        out = np.zeros(self.operator.B.shape[2])
        out[self.columns] = x
        return out

    def start(self, x: np.ndarray) -> None:
        """Anchor every group at x: every element evaluated, sorted by von Mises; the first
        candidates are the hottest of the pool."""
        from workbench.fe.stress import von_mises

        k, m = self.k, self.m
        vm_all = von_mises((self._Bp.reshape(-1, m) @ x).reshape(k, 6))
        if self.subset:
            pool_vm = np.where(self.pool, vm_all, -np.inf)
            cands = np.argsort(-pool_vm, kind="stable")[: self.n_cand]
        else:
            cands = np.arange(k)
        perm = np.argsort(-vm_all, kind="stable")
        self.perm = perm
        inv = np.empty(k, dtype=np.int64)
        inv[perm] = np.arange(k)
        G = -(-k // self.size) if self.subset else 0
        # each group's rows transposed, (G, m, 6 size), the last group padded with zeros
        S = self.size
        padded = np.zeros((G * S, 6, m))
        Bperm = self._Bp[perm]
        padded[: min(k, G * S)] = Bperm[: G * S]
        self.A2 = np.ascontiguousarray(padded.reshape(G, S * 6, m).transpose(0, 2, 1))
        del padded
        nb = self.bstart.size - 1
        self.L = rounded_up_float32(self._L[perm])
        self.vm0 = vm_all[perm].copy()
        self.order = np.arange(k, dtype=np.int64)  # each group by decreasing vm0
        self.is_cand = np.zeros(k, dtype=np.int64)  # 0/1
        self.cand = np.ascontiguousarray(inv[cands])
        self.is_cand[self.cand] = 1
        self.xg = np.tile(x, (G, 1))
        self.xr = x.copy()
        self.dg = np.zeros((G, nb))
        # path bound (3): Pi_b = sum over the steps of |W_b (x_n - x_n-1)_b|, and per group
        # E_g = Lambda_g . (|W (x_c - x_g)| - Pi(c)) at its last exact distance (step c)
        self.E = np.zeros(G)  # every group is anchored at x, where Pi = 0
        self.Pi = np.zeros(nb)
        self.x_prev = x.copy()
        self.V = np.zeros(G)
        self.Lam = np.zeros((G, nb))
        for g in range(G):
            group_maxima(g, self.size, self.vm0, self.L, self.is_cand, self.V, self.Lam)
        self.C = self.V.copy()
        n_super = -(-G // self.groups_per_super) if G else 0
        sb = -(-G // n_super) if G else 1
        self.Cs = np.zeros(n_super)
        self.Lams = np.zeros((n_super, nb))
        for s in range(n_super):
            super_maxima(s, sb, self.C, self.Lam, self.Cs, self.Lams)
        self.Bc = np.ascontiguousarray(Bperm[self.cand].reshape(-1, m).T)
        del Bperm
        self.nz = np.zeros(m, dtype=np.int64)
        del self._Bp, self._L
        self.D = np.zeros(nb)
        self.Dg = np.zeros(nb)
        self.sbuf = np.zeros(6 * max(self.n_cand, self.size, 1))
        self.st[ST_RESET] = G if self.reset_after is None else self.reset_after
        self._pack(G, n_super, nb)
        self.ready = True

    _FLOAT_VIEWS = (
        (H_W_OFF, "W"),
        (H_VM0, "vm0"),
        (H_XG, "xg"),
        (H_V, "V"),
        (H_LAM, "Lam"),
        (H_DG, "dg"),
        (H_CC, "C"),
        (H_CS, "Cs"),
        (H_LAMS, "Lams"),
        (H_XR, "xr"),
        (H_X, "x"),
        (H_D, "D"),
        (H_DGB, "Dg"),
        (H_SBUF, "sbuf"),
        (H_NORMAL, "normal"),
        (H_ST, "st"),
        (H_OUT, "out"),
        (H_F, "F"),
        (H_E, "E"),
        (H_PI, "Pi"),
        (H_XPREV, "x_prev"),
    )
    _INT_VIEWS = (
        (H_BSTART, "bstart"),
        (H_ORDER, "order"),
        (H_CAND, "cand"),
        (H_CNT, "cnt"),
        (H_ISCAND, "is_cand"),
        (H_NZ, "nz"),
    )

    def _pack(self, G: int, n_super: int, nb: int) -> None:
        """Copy the small arrays into one float and one int buffer (``record_packed``) and
        make the attributes views of them."""
        head = np.zeros(H_SIZE_OF_HEADER, dtype=np.int64)
        head[[H_K, H_M, H_NB, H_G, H_NSUPER, H_SIZE, H_Q0, H_W]] = (
            self.k,
            self.m,
            nb,
            G,
            n_super,
            self.size,
            self.q_start,
            self.w_index,
        )
        head[H_HAS_NORMAL] = int(self.has_normal)
        head[H_NF], head[H_C] = self.force_shape
        head[H_NCAP] = self.cand.size
        f_arrays = [np.asarray(getattr(self, name), dtype=float) for _, name in self._FLOAT_VIEWS]
        i_arrays = [np.asarray(getattr(self, name)).astype(np.int64) for _, name in self._INT_VIEWS]
        fb = np.zeros(sum(a.size for a in f_arrays))
        ib = np.zeros(H_SIZE_OF_HEADER + sum(a.size for a in i_arrays), dtype=np.int64)
        ib[:H_SIZE_OF_HEADER] = head
        o = 0
        for (h, name), a in zip(self._FLOAT_VIEWS, f_arrays, strict=True):
            ib[h] = o
            fb[o : o + a.size] = a.ravel()
            setattr(self, name, fb[o : o + a.size].reshape(a.shape))
            o += a.size
        o = H_SIZE_OF_HEADER
        for (h, name), a in zip(self._INT_VIEWS, i_arrays, strict=True):
            ib[h] = o
            ib[o : o + a.size] = a.ravel()
            setattr(self, name, ib[o : o + a.size].reshape(a.shape))
            o += a.size
        self.fb, self.ib = fb, ib

    def step(self, y, F, t_rec: float, angle: float) -> np.ndarray:
        """``record_step`` with the given forces F (force_shape); returns ``out``."""
        self.F[...] = F
        record_packed(y, self.A2, self.L, self.Bc, self.fb, self.ib, t_rec, angle)
        return self.out

    def step_rhs(self, w_i, packed, y, t_rec: float, angle: float) -> np.ndarray:
        """``record_packed_rhs``: the forces from the compiled model's interface kernel at y
        (``packed``: ``CompiledModel.packed_interface``)."""
        pf, pi = packed
        record_packed_rhs(w_i, pf, pi, y, self.A2, self.L, self.Bc, self.fb, self.ib, t_rec, angle)
        return self.out

    @property
    def candidates(self) -> np.ndarray:
        """The candidate elements (indices of the operator's root elements)."""
        return np.sort(self.perm[self.cand[: int(self.st[ST_NCAND])]])
