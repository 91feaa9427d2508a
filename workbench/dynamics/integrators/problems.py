"""Problem records of the compiled BDF loop: one named record per right-hand side.

``problem_rhs(prob, t, y, dy)`` and ``problem_jac(prob, t, y, f0, J)`` are resolved at
compile time by the record's type (numba ``overload``), so the loop of ``bdf_kernel`` is
compiled once per problem kind and calls its right-hand side and Jacobian inline:

* ``BearingProblem``: the bearing model (``compiled.rhs_kernel`` / ``jac_kernel`` with the
  kernel arguments ``compiled.KernelArgs``, the inner-ring speed ramp of
  ``BearingModel.inner_omega``);
* ``LinearProblem``: y' = A y + g, Jacobian A (closed-form verification);
* ``RobertsonProblem``: Robertson's stiff chemical kinetics (Robertson 1966; Hairer and
  Wanner, *Solving ODEs II*, sec. IV.1), analytic Jacobian (a nonlinear stiff check).
"""

from __future__ import annotations

from collections import namedtuple

import numpy as np
from numba import types
from numba.extending import overload

from workbench.dynamics.compiled import jac_kernel, rhs_kernel

#: the bearing model: kernel arguments, inner-ring speed [rad/s] and its ramp time [s], the
#: Jacobian's difference scale (n,), the interface-force scratch (2 Z + G, 2), and
#: ``half``: the state is [positions, velocities] with x' = v (n / 2; ``bdf_kernel.
#: iteration_inverse`` solves the Newton system by its Schur complement)
BearingProblem = namedtuple(
    "BearingProblem", ["args", "inner_speed", "ramp_s", "scale", "fw", "half"]
)
#: y' = A y + g (half: as ``BearingProblem``'s, 0 for a general A)
LinearProblem = namedtuple("LinearProblem", ["A", "g", "half"])
#: y1' = -k1 y1 + k3 y2 y3, y2' = k1 y1 - k2 y2^2 - k3 y2 y3, y3' = k2 y2^2 (half = 0)
RobertsonProblem = namedtuple("RobertsonProblem", ["k1", "k2", "k3", "half"])


def linear_problem(A, g=None, second_order: bool = False) -> LinearProblem:
    """y' = A y + g; ``second_order``: A = [[0, I], [K, C]] (y = [x, v], x' = v), solved by
    the Schur complement as the bearing model is (checked)."""
    from workbench.errors import ConfigError

    A = np.ascontiguousarray(A, dtype=float)
    n = A.shape[0]
    if A.shape != (n, n):
        raise ConfigError("A", A.shape, "must be a square matrix")
    g = np.zeros(n) if g is None else np.ascontiguousarray(g, dtype=float)
    half = n // 2 if second_order else 0
    if second_order and not (
        n % 2 == 0
        and np.all(A[:half, :half] == 0.0)
        and np.array_equal(A[:half, half:], np.eye(half))
        and np.all(g[:half] == 0.0)
    ):
        raise ConfigError("A", "given", "second_order needs A = [[0, I], [K, C]] and g = [0, g2]")
    return LinearProblem(A, g, half)


def robertson_problem(k1=0.04, k2=3e7, k3=1e4) -> RobertsonProblem:
    return RobertsonProblem(float(k1), float(k2), float(k3), 0)


def problem_rhs(prob, t, y, dy):  # pragma: no cover - replaced in compiled code
    raise NotImplementedError


def problem_jac(prob, t, y, f0, J):  # pragma: no cover - replaced in compiled code
    raise NotImplementedError


def _kind(prob):
    return prob.instance_class if isinstance(prob, types.BaseNamedTuple) else None


@overload(problem_rhs, jit_options={"cache": True})
def _problem_rhs(prob, t, y, dy):
    kind = _kind(prob)
    if kind is BearingProblem:

        def impl(prob, t, y, dy):
            w = prob.inner_speed
            if prob.ramp_s > 0.0 and t < prob.ramp_s:
                w = prob.inner_speed * max(t, 0.0) / prob.ramp_s
            k = prob.args  # (numba unpacks a plain tuple with *, not a named one)
            rhs_kernel(
                w, y, k.P, k.K4, k.c4, k.wn, k.wt, k.wo, k.wp, k.wm, k.wb, k.kq, k.dq, k.a, k.Pm, k.G, k.cv, k.ga, k.gm, k.Z, k.n, k.frozen,
                dy, prob.fw,
            )  # fmt: skip

        return impl
    if kind is LinearProblem:

        def impl(prob, t, y, dy):
            n = y.size
            for i in range(n):
                acc = prob.g[i]
                for j in range(n):
                    acc += prob.A[i, j] * y[j]
                dy[i] = acc

        return impl
    if kind is RobertsonProblem:

        def impl(prob, t, y, dy):
            a = prob.k1 * y[0]
            b = prob.k2 * y[1] * y[1]
            c = prob.k3 * y[1] * y[2]
            dy[0] = -a + c
            dy[1] = a - b - c
            dy[2] = b

        return impl
    return None


@overload(problem_jac, jit_options={"cache": True})
def _problem_jac(prob, t, y, f0, J):
    kind = _kind(prob)
    if kind is BearingProblem:

        def impl(prob, t, y, f0, J):
            w = prob.inner_speed
            if prob.ramp_s > 0.0 and t < prob.ramp_s:
                w = prob.inner_speed * max(t, 0.0) / prob.ramp_s
            k = prob.args
            jac_kernel(
                w, y, f0, prob.scale, k.P, k.K4, k.c4, k.wn, k.wt, k.wo, k.wp, k.wm, k.wb, k.kq, k.dq, k.a, k.Pm, k.G, k.cv, k.ga, k.gm, k.Z, k.n, k.frozen,
                J,
            )  # fmt: skip

        return impl
    if kind is LinearProblem:

        def impl(prob, t, y, f0, J):
            J[:, :] = prob.A

        return impl
    if kind is RobertsonProblem:

        def impl(prob, t, y, f0, J):
            k1, k2, k3 = prob.k1, prob.k2, prob.k3
            J[0, 0], J[0, 1], J[0, 2] = -k1, k3 * y[2], k3 * y[1]
            J[1, 0] = k1
            J[1, 1] = -2.0 * k2 * y[1] - k3 * y[2]
            J[1, 2] = -k3 * y[1]
            J[2, 0], J[2, 1], J[2, 2] = 0.0, 2.0 * k2 * y[1], 0.0

        return impl
    return None
