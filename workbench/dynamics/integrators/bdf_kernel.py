"""The compiled BDF loop: scipy's variable-order (1-5) NDF/BDF in numba, many steps per call.

A port of ``scipy.integrate._ivp.bdf`` (scipy 1.17): the difference array D of the
interpolating polynomial, the NDF coefficients (kappa of Shampine and Reichelt, 1997), the
quasi-constant step size (D rescaled by ``change_D`` at every step-size change), the error
estimate ``error_const[k] d`` against the RMS norm of rtol |y| + atol, order and step
selection among k - 1, k, k + 1 after k + 1 equal steps, and the modified Newton iteration
(at most 4 iterations, its rate test, the Jacobian kept while Newton converges and
re-evaluated once per step when it does not). One change to scipy's algorithm, switchable:

* ``lu_rtol`` > 0 keeps the LU factors of I - c J over a step-size change while
  |c / c_LU - 1| <= lu_rtol (c = h / alpha_k), as CVODE does (its dgmax 0.3), scaling the
  Newton correction by 2 / (1 + c / c_LU) (CVODE's BDF correction for a stale gamma); a
  Newton failure with stale factors first refactors at the current c. 0: scipy's rule, new
  factors at every step-size change. Either way the residual of every Newton iteration is
  exact, so a stale matrix changes the convergence rate, not the solution it converges to.
* ``carry_rate`` lets the first Newton iteration converge on the rate of the last
  measured iteration (rate / (1 - rate) |dy| < newton_tol, the test scipy applies from the
  second iteration on), as RADAU5 (Hairer and Wanner, *Solving ODEs II*, sec. IV.8, its
  ``faccon``) and CVODE (its ``crate``) carry the rate over steps: one right-hand side per
  step where the predictor is already within the Newton tolerance, instead of at least two.

The right-hand side and Jacobian are those of the problem record (``problems``), called
inside compiled code; ``bdf_advance`` returns after ``max_batch`` accepted steps, at
``t_bound``, or on failure, with the accepted steps (for the per-step recorder) and the
dense-output samples of ``t_eval`` it passed (scipy's ``BdfDenseOutput``, evaluated after
the step's order and step-size update as scipy's ``dense_output`` is).
"""

from __future__ import annotations

import math

import numpy as np

from workbench.dynamics.integrators.problems import problem_jac, problem_rhs
from workbench.dynamics.laws._jit import njit

MAX_ORDER = 5
NEWTON_MAXITER = 4
MIN_FACTOR = 0.2
MAX_FACTOR = 10.0
# CVODE's Newton test (cvode_nls.c): its rate decay CRDOWN and the share NLS_COEF of the
# local error tolerance left to the Newton error
CRDOWN = 0.3
NLS_COEF = 0.1
EPS = float(np.finfo(float).eps)

_KAPPA = np.array([0.0, -0.1850, -1.0 / 9.0, -0.0823, -0.0415, 0.0])
GAMMA = np.hstack((0.0, np.cumsum(1.0 / np.arange(1, MAX_ORDER + 1))))
ALPHA = (1.0 - _KAPPA) * GAMMA
ERROR_CONST = _KAPPA * GAMMA + 1.0 / np.arange(1, MAX_ORDER + 2)

# slots of the float state ``fs``
(
    F_T,
    F_H,
    F_C_LU,
    F_RTOL,
    F_NEWTON_TOL,
    F_T_BOUND,
    F_MAX_STEP,
    F_T_OLD,
    F_LU_RTOL,
    F_RATE,
    F_CARRY,
    NF,
) = range(12)
# slots of the int state ``ist``
(
    I_ORDER,
    I_EQUAL,
    I_LU_OK,
    I_NFEV,
    I_NJEV,
    I_NLU,
    I_NSTEPS,
    I_MAX_STEPS,
    I_NEWTON_FAIL,
    I_ERROR_FAIL,
    I_K_OUT,
    I_N_STEP_BUF,
    I_ORDER_MAX_USED,
    NI,
) = range(14)

# return codes of ``bdf_advance``
RUNNING, FINISHED, TOO_SMALL_STEP, TOO_MANY_STEPS, NOT_FINITE = 0, 1, -1, -2, -3


@njit
def rms_norm(x, scale):
    acc = 0.0
    for i in range(x.size):
        v = x[i] / scale[i]
        acc += v * v
    return math.sqrt(acc / x.size)


@njit
def compute_R(order, factor):
    """scipy's ``compute_R``: the matrix changing the difference array for a step ratio."""
    M = np.zeros((order + 1, order + 1))
    for j in range(order + 1):
        M[0, j] = 1.0
    for i in range(1, order + 1):
        for j in range(1, order + 1):
            M[i, j] = (i - 1 - factor * j) / i
    for i in range(1, order + 1):
        for j in range(order + 1):
            M[i, j] *= M[i - 1, j]
    return M


@njit
def change_D(D, order, factor, tmp):
    """scipy's ``change_D``: D[:order + 1] = (R U)^T D[:order + 1], in place."""
    R = compute_R(order, factor)
    U = compute_R(order, 1.0)
    RU = R @ U
    n = D.shape[1]
    for i in range(order + 1):
        for k in range(n):
            tmp[i, k] = 0.0
        for j in range(order + 1):
            c = RU[j, i]
            for k in range(n):
                tmp[i, k] += c * D[j, k]
    for i in range(order + 1):
        for k in range(n):
            D[i, k] = tmp[i, k]


@njit
def iteration_inverse(J, c, half, W, A, M):
    """The Newton matrix I - c J in the form ``newton_solve`` applies (numba's LAPACK inverse).

    half = 0: W <- (I - c J)^-1 (n, n). half = m > 0, a first-order form of a second-order
    system (y = [x, v], x' = v: J = [[0, I], [A, B]] with m x m blocks): the Schur complement
    S = I - c B - c^2 A of the position block, W <- S^-1 (m, m), A <- A (contiguous). M:
    scratch of W's shape. The correction is then one (half = 0) or two (m x m) matrix-vector
    products (BLAS gemv) instead of triangular solves written as loops; the inverse is formed
    only when the Newton matrix is renewed."""
    if half == 0:
        n = J.shape[0]
        for i in range(n):
            for j in range(n):
                M[i, j] = -c * J[i, j]
            M[i, i] += 1.0
    else:
        m = half
        c2 = c * c
        for i in range(m):
            for j in range(m):
                a = J[m + i, j]
                A[i, j] = a
                M[i, j] = -c * J[m + i, m + j] - c2 * a
            M[i, i] += 1.0
    W[:, :] = np.linalg.inv(M)


@njit
def newton_solve(W, A, c, half, r, out):
    """out <- (I - c J)^-1 r with the matrices of ``iteration_inverse`` (formed at this c,
    ``c_LU``, also when the step has changed since: the stale matrix as a whole): for half = m,
    (I - c J) [dx, dv] = [r1, r2] gives S dv = r2 + c A r1 and dx = r1 + c dv (exact)."""
    if half == 0:
        out[:] = np.dot(W, r)
        return
    m = half
    r1 = r[:m]
    t = np.dot(A, r1)
    for i in range(m):
        t[i] = r[m + i] + c * t[i]
    dv = np.dot(W, t)
    for i in range(m):
        out[m + i] = dv[i]
        out[i] = r1[i] + c * dv[i]


@njit
def dense_eval(tk, t, h, order, D, out):
    """scipy's ``BdfDenseOutput`` at tk: D[0] + sum_j D[j] prod_{i<j} (tk - (t - i h)) / ((i + 1) h)."""
    n = D.shape[1]
    for k in range(n):
        out[k] = D[0, k]
    p = 1.0
    for j in range(1, order + 1):
        p *= (tk - (t - h * (j - 1))) / (h * j)
        for k in range(n):
            out[k] += D[j, k] * p


@njit
def initial_step(prob, t0, y0, f0, t_bound, max_step, rtol, atol, work):
    """scipy's ``select_initial_step`` (Hairer, Norsett, Wanner, sec. II.4), error order 1."""
    n = y0.size
    interval = abs(t_bound - t0)
    if interval == 0.0:
        return 0.0
    scale = np.empty(n)
    for i in range(n):
        scale[i] = atol[i] + abs(y0[i]) * rtol
    d0 = rms_norm(y0, scale)
    d1 = rms_norm(f0, scale)
    h0 = 1e-6 if (d0 < 1e-5 or d1 < 1e-5) else 0.01 * d0 / d1
    h0 = min(h0, interval)
    y1 = y0 + h0 * f0
    f1 = work
    problem_rhs(prob, t0 + h0, y1, f1)
    diff = f1 - f0
    d2 = rms_norm(diff, scale) / h0
    if d1 <= 1e-15 and d2 <= 1e-15:
        h1 = max(1e-6, h0 * 1e-3)
    else:
        h1 = (0.01 / max(d1, d2)) ** 0.5
    return min(100.0 * h0, h1, interval, max_step)


@njit
def bdf_advance(
    prob, fs, ist, atol, D, J, half, W, A, M, t_eval, y_eval, step_t, step_y, max_batch, keep_steps
):
    """Accepted BDF steps until ``max_batch`` of them, ``t_bound`` or a failure.

    fs / ist: the float and int state (``F_*``, ``I_*``), updated in place; D (MAX_ORDER + 3,
    n): the difference array (D[0] the state); J (n, n) the Jacobian at hand; half, W, A, M: the
    Newton matrix I - c J as ``iteration_inverse`` forms it. Samples: y_eval[k] for t_eval[k], k from
    ist[I_K_OUT] on, every t_eval in (t_old, t] of an accepted step; with ``keep_steps``,
    step_t / step_y receive the accepted steps (ist[I_N_STEP_BUF] of them this call).
    Returns RUNNING (batch full), FINISHED or a failure code (< 0).
    """
    n = D.shape[1]
    y_predict = np.empty(n)
    psi = np.empty(n)
    y_new = np.empty(n)
    d = np.empty(n)
    dy = np.empty(n)
    res = np.empty(n)
    f = np.empty(n)
    scale = np.empty(n)
    tmp = np.empty((MAX_ORDER + 1, n))
    rtol = fs[F_RTOL]
    newton_tol = fs[F_NEWTON_TOL]
    t_bound = fs[F_T_BOUND]
    max_step = fs[F_MAX_STEP]
    lu_rtol = fs[F_LU_RTOL]
    carry = fs[F_CARRY] != 0.0
    ist[I_N_STEP_BUF] = 0
    n_eval = t_eval.size
    accepted = 0
    while accepted < max_batch:
        t = fs[F_T]
        if t >= t_bound:
            return FINISHED
        if ist[I_NSTEPS] >= ist[I_MAX_STEPS]:
            return TOO_MANY_STEPS
        order = ist[I_ORDER]
        h_abs = fs[F_H]
        min_step = 10.0 * abs(np.nextafter(t, np.inf) - t)
        if h_abs > max_step:
            change_D(D, order, max_step / h_abs, tmp)
            h_abs = max_step
            ist[I_EQUAL] = 0
        elif h_abs < min_step:
            change_D(D, order, min_step / h_abs, tmp)
            h_abs = min_step
            ist[I_EQUAL] = 0
        current_jac = False
        step_accepted = False
        n_iter = 0
        t_new = t
        while not step_accepted:
            if h_abs < min_step:
                fs[F_H] = h_abs
                return TOO_SMALL_STEP
            h = h_abs
            t_new = t + h
            if t_new - t_bound > 0.0:
                t_new = t_bound
                change_D(D, order, abs(t_new - t) / h_abs, tmp)
                ist[I_EQUAL] = 0
                if lu_rtol == 0.0:
                    ist[I_LU_OK] = 0
            h = t_new - t
            h_abs = abs(h)
            for k in range(n):
                acc = 0.0
                for i in range(order + 1):
                    acc += D[i, k]
                y_predict[k] = acc
                scale[k] = atol[k] + rtol * abs(acc)
                acc = 0.0
                for i in range(1, order + 1):
                    acc += D[i, k] * GAMMA[i]
                psi[k] = acc / ALPHA[order]
            c = h / ALPHA[order]
            tol = NLS_COEF / ERROR_CONST[order] if carry else newton_tol
            converged = False
            while not converged:
                if ist[I_LU_OK] == 1 and fs[F_C_LU] != c:
                    if abs(c / fs[F_C_LU] - 1.0) > lu_rtol:
                        ist[I_LU_OK] = 0
                if ist[I_LU_OK] == 0:
                    iteration_inverse(J, c, half, W, A, M)
                    ist[I_NLU] += 1
                    fs[F_C_LU] = c
                    fs[F_RATE] = 1.0
                    ist[I_LU_OK] = 1
                gamrat = c / fs[F_C_LU]
                corr = 2.0 / (1.0 + gamrat) if gamrat != 1.0 else 1.0
                # solve_bdf_system
                for k in range(n):
                    y_new[k] = y_predict[k]
                    d[k] = 0.0
                dy_norm_old = -1.0
                converged = False
                n_iter = 0
                for it in range(NEWTON_MAXITER):
                    n_iter = it + 1
                    problem_rhs(prob, t_new, y_new, f)
                    ist[I_NFEV] += 1
                    finite = True
                    for k in range(n):
                        if not np.isfinite(f[k]):
                            finite = False
                            break
                    if not finite:
                        break
                    for k in range(n):
                        res[k] = c * f[k] - psi[k] - d[k]
                    newton_solve(W, A, fs[F_C_LU], half, res, dy)
                    if corr != 1.0:
                        for k in range(n):
                            dy[k] *= corr
                    dy_norm = rms_norm(dy, scale)
                    rate = -1.0
                    if dy_norm_old >= 0.0:
                        rate = dy_norm / dy_norm_old
                        fs[F_RATE] = max(CRDOWN * fs[F_RATE], rate)
                    if rate >= 0.0 and (
                        rate >= 1.0 or rate ** (NEWTON_MAXITER - it) / (1.0 - rate) * dy_norm > tol
                    ):
                        break
                    for k in range(n):
                        y_new[k] += dy[k]
                        d[k] += dy[k]
                    if dy_norm == 0.0 or (rate >= 0.0 and rate / (1.0 - rate) * dy_norm < tol):
                        converged = True
                        break
                    # CVODE's test, with the rate carried over the steps of one Newton matrix
                    if carry and dy_norm * min(1.0, fs[F_RATE]) <= tol:
                        converged = True
                        break
                    dy_norm_old = dy_norm
                if not converged:
                    if fs[F_C_LU] != c:  # stale factors first: refactor at this c
                        ist[I_LU_OK] = 0
                        continue
                    if current_jac:
                        break
                    problem_rhs(prob, t_new, y_predict, f)
                    ist[I_NFEV] += 1
                    problem_jac(prob, t_new, y_predict, f, J)
                    ist[I_NJEV] += 1
                    ist[I_LU_OK] = 0
                    current_jac = True
            if not converged:
                ist[I_NEWTON_FAIL] += 1
                h_abs *= 0.5
                change_D(D, order, 0.5, tmp)
                ist[I_EQUAL] = 0
                if lu_rtol == 0.0:
                    ist[I_LU_OK] = 0
                continue
            safety = 0.9 * (2 * NEWTON_MAXITER + 1) / (2 * NEWTON_MAXITER + n_iter)
            for k in range(n):
                scale[k] = atol[k] + rtol * abs(y_new[k])
            error_norm = ERROR_CONST[order] * rms_norm(d, scale)
            if error_norm > 1.0:
                ist[I_ERROR_FAIL] += 1
                factor = max(MIN_FACTOR, safety * error_norm ** (-1.0 / (order + 1)))
                h_abs *= factor
                change_D(D, order, factor, tmp)
                ist[I_EQUAL] = 0
            else:
                step_accepted = True
        # accepted
        ist[I_EQUAL] += 1
        ist[I_NSTEPS] += 1
        fs[F_T_OLD] = t
        fs[F_T] = t_new
        fs[F_H] = h_abs
        for k in range(n):
            D[order + 2, k] = d[k] - D[order + 1, k]
            D[order + 1, k] = d[k]
        for i in range(order, -1, -1):
            for k in range(n):
                D[i, k] += D[i + 1, k]
        for k in range(n):
            if not np.isfinite(D[0, k]):
                return NOT_FINITE
        if ist[I_EQUAL] >= order + 1:
            if order > 1:
                em = ERROR_CONST[order - 1] * rms_norm(D[order], scale)
            else:
                em = np.inf
            if order < MAX_ORDER:
                ep = ERROR_CONST[order + 1] * rms_norm(D[order + 2], scale)
            else:
                ep = np.inf
            fm = em ** (-1.0 / order) if em > 0.0 else np.inf
            f0_ = error_norm ** (-1.0 / (order + 1)) if error_norm > 0.0 else np.inf
            fp = ep ** (-1.0 / (order + 2)) if ep > 0.0 else np.inf
            # np.argmax: the first maximum
            delta = -1
            best = fm
            if f0_ > best:
                delta, best = 0, f0_
            if fp > best:
                delta, best = 1, fp
            order += delta
            ist[I_ORDER] = order
            if order > ist[I_ORDER_MAX_USED]:
                ist[I_ORDER_MAX_USED] = order
            factor = min(MAX_FACTOR, safety * best)
            fs[F_H] = h_abs * factor
            change_D(D, order, factor, tmp)
            ist[I_EQUAL] = 0
            if lu_rtol == 0.0:
                ist[I_LU_OK] = 0
        accepted += 1
        if keep_steps:
            m = ist[I_N_STEP_BUF]
            step_t[m] = t_new
            for k in range(n):
                step_y[m, k] = D[0, k]
            ist[I_N_STEP_BUF] = m + 1
        # dense output of the samples inside (t, t_new]
        ko = ist[I_K_OUT]
        while ko < n_eval and t_eval[ko] <= t_new:
            dense_eval(t_eval[ko], t_new, fs[F_H], ist[I_ORDER], D, y_eval[ko])
            ko += 1
        ist[I_K_OUT] = ko
        if t_new >= t_bound:
            return FINISHED
    return RUNNING


@njit
def bdf_start(prob, fs, ist, y0, atol, D, J, first_step):
    """scipy's ``BDF.__init__``: f(t0, y0), the first step (``initial_step`` unless
    ``first_step`` > 0), J at (t0, y0), D[0] = y0, D[1] = h f, order 1."""
    n = y0.size
    f0 = np.empty(n)
    t0 = fs[F_T]
    problem_rhs(prob, t0, y0, f0)
    ist[I_NFEV] += 1
    if first_step > 0.0:
        h = first_step
    else:
        h = initial_step(
            prob, t0, y0, f0, fs[F_T_BOUND], fs[F_MAX_STEP], fs[F_RTOL], atol, np.empty(n)
        )
        ist[I_NFEV] += 1
    fs[F_H] = h
    problem_jac(prob, t0, y0, f0, J)
    ist[I_NJEV] += 1
    for k in range(n):
        D[0, k] = y0[k]
        D[1, k] = f0[k] * h
    ist[I_ORDER] = 1
    ist[I_ORDER_MAX_USED] = 1
    ist[I_EQUAL] = 0
    ist[I_LU_OK] = 0
