"""The crack-root stress at every accepted integrator step (dynamics -> post).

At each step the recorder evaluates the root stress of the reduced cage in its
mode-acceleration form (contract ``ReducedCageLike.root_stress``)

    sigma_root = Psi q + S_res f_iface + omega^2 sigma_cf,res

with the interface forces f_iface of that very state (the rollers on the pocket walls,
the film on the bore patches: ``BearingModel.interface_forces``) and the cage speed
omega, and keeps the von Mises and maximum principal stress (max over the root elements),
the signed opening stress n.sigma.n normal to the crack plane (at the root element of
largest |opening|), the cage angle, and a running maximum. Impacts last ~15 us, so a 20 kHz
output alone sees about a third of them (issue 11); the integrator's steps, which resolve
the contacts, see them all. The per-step evaluation itself (forces from the compiled
right-hand side, candidate elements, the bound for the others, the measures) is compiled:
``root_stress_kernel``.
"""

from __future__ import annotations

import math
import time

import numpy as np

from workbench.contracts import RootStressSteps
from workbench.dynamics import root_stress_kernel as rk
from workbench.dynamics.laws._jit import njit
from workbench.dynamics.root_stress_kernel import (
    VM_ROOT,
    StepEvaluator,
    element_measures,
    functional_row,
    record_batch,
)
from workbench.errors import ConfigError
from workbench.fe.stress import von_mises


def crack_normal_of(reduced) -> np.ndarray | None:
    """The crack-plane normal (3,) of the reduced cage (cage frame); None without a crack."""
    n = np.asarray(reduced.crack_normal, dtype=float)
    norm = float(np.linalg.norm(n))
    return n / norm if norm > 0 else None


def max_principal(sig: np.ndarray) -> np.ndarray:
    """Largest principal stress of Voigt tensors (..., 6) [Pa], closed form.

    Trigonometric solution of the characteristic cubic of a symmetric 3x3 tensor
    (Smith, Commun. ACM 4 (1961) 168): with m = tr/3, the deviator s, J2 = s:s/2 and
    J3 = det s, sigma_1 = m + 2 sqrt(J2/3) cos(phi), cos(3 phi) = (3 sqrt 3 / 2) J3 / J2^1.5.
    Vectorised, about 30x cheaper than ``numpy.linalg.eigvalsh`` on 8822 elements.
    """
    s = np.asarray(sig, dtype=float)
    xx, yy, zz, yz, xz, xy = (s[..., i] for i in range(6))
    m = (xx + yy + zz) / 3.0
    a, b, c = xx - m, yy - m, zz - m
    j2 = 0.5 * (a * a + b * b + c * c) + xy * xy + yz * yz + xz * xz
    j3 = a * (b * c - yz * yz) - xy * (xy * c - yz * xz) + xz * (xy * yz - b * xz)
    safe = np.where(j2 > 0, j2, 1.0)
    arg = np.clip(1.5 * np.sqrt(3.0) * j3 / safe**1.5, -1.0, 1.0)
    phi = np.arccos(arg) / 3.0
    return np.where(j2 > 0, m + 2.0 * np.sqrt(safe / 3.0) * np.cos(phi), m)


@njit
def _measures_kernel(sig, normal, has_normal):
    """(max von Mises, max principal, signed opening at max |opening|) of (k, 6) Voigt rows;
    the same formulas as ``fe.stress.von_mises``, ``max_principal`` and n.sigma.n, in one loop
    (the numpy versions cost ~100 us of call overhead on 64 elements, per step); the element's
    two measures are the compiled kernel's (``root_stress_kernel.element_measures``)."""
    vm_max = -1.0
    s1_max = -np.inf
    op_best = 0.0
    nx, ny, nz = normal[0], normal[1], normal[2]
    flat = sig.ravel()
    for e in range(sig.shape[0]):
        xx, yy, zz, yz, xz, xy = sig[e, 0], sig[e, 1], sig[e, 2], sig[e, 3], sig[e, 4], sig[e, 5]
        vm, s1 = element_measures(flat, 6 * e, -np.inf)  # no floor: both always computed
        vm_max = max(vm_max, vm)
        s1_max = max(s1_max, s1)
        if has_normal:
            on = (
                nx * (xx * nx + xy * ny + xz * nz)
                + ny * (xy * nx + yy * ny + yz * nz)
                + nz * (xz * nx + yz * ny + zz * nz)
            )
            if abs(on) > abs(op_best):
                op_best = on
    if not has_normal:
        op_best = s1_max
    return vm_max, s1_max, op_best


def stress_measures(sig: np.ndarray, normal: np.ndarray | None) -> tuple[float, float, float]:
    """(von Mises, max principal, signed opening) of root-element stresses (k, 6) [Pa].

    Opening: n.sigma.n at the element of largest |n.sigma.n| (the max principal stress
    when the crack normal is unknown).
    """
    sig = np.ascontiguousarray(sig, dtype=float)
    has = normal is not None
    n = np.asarray(normal, dtype=float) if has else np.zeros(3)
    vm, s1, op = _measures_kernel(sig, n, has)
    return float(vm), float(s1), float(op)


# Largest crack-root stress history (time x all root elements x 6 float64) kept in a dataset;
# beyond it the history holds the hottest elements only (8822 elements x 5001 samples of a
# 0.25 s run on the 1.5 mm mesh would be 2.1 GB).
HISTORY_BYTES = 256 * 2**20
# initial rows of the recorder's step series (doubled when full)
SERIES_ROWS = 1 << 14
# accepted steps recorded per compiled call (``RootStressRecorder._flush``)
BATCH_STEPS = 64
_NO_FUNCTIONALS = np.zeros((1, 0))  # record_batch: no functionals (mk = 0)


class RootStressOperator:
    """sigma_root = B x with x = [q, f_iface.ravel(), omega^2]: the reduced cage's
    ``root_stress`` as one matrix, so that a subset of the root elements costs a subset of
    its rows (the crack-root region of the 1.5 mm mesh has 8822 elements: all of them at
    every step cost 50-80 ms, 50x an integrator step).

    Built from the reduced cage's ``root_stress_modes`` (k, 6, n), ``root_stress_residual``
    (k, 6, r, 3) and ``root_stress_centrifugal_residual`` (k, 6) (``reduction.ReducedCage``);
    ``of`` gives ``None`` when the reduced cage has no matrix form of them (the contract's
    ``None``; then ``root_stress`` is called).
    """

    def __init__(self, reduced):
        psi = np.asarray(reduced.root_stress_modes, dtype=float)
        k, _, n = psi.shape
        r = len(reduced.interface_names)
        s_res = np.asarray(reduced.root_stress_residual, dtype=float).reshape(k, 6, 3 * r)
        c_res = np.asarray(reduced.root_stress_centrifugal_residual, dtype=float)[..., None]
        self.B = np.ascontiguousarray(np.concatenate((psi, s_res, c_res), axis=2))
        self.n_elements, self.n_modes, self.n_interfaces = k, n, r
        # von Mises is the seminorm vm(s) = |M s|_2 (M = Q^(1/2) of the quadratic form); the
        # bound of the per-step evaluation (root_stress_kernel) measures a change of x in the
        # units W_j = max_e |M B_e[:, j]|
        MB = np.einsum("ij,kjm->kim", VM_ROOT, self.B)
        col = np.sqrt(np.einsum("kim,kim->km", MB, MB))  # (k, m) |M B_e[:, j]|
        self.W = np.maximum(col.max(axis=0), 1e-300)

    @classmethod
    def of(cls, reduced):
        """The operator of a reduced cage, None when it has no matrix form of the residual
        (``ReducedCageLike.root_stress_residual`` is None: ``root_stress`` is called)."""
        if reduced.root_stress_residual is None or reduced.root_stress_centrifugal_residual is None:
            return None
        return cls(reduced)

    def vector(self, q, interface_forces, omega) -> np.ndarray:
        return np.concatenate((np.asarray(q), np.ravel(interface_forces), [omega * omega]))

    def stress(self, x, elements=None) -> np.ndarray:
        """(k or len(elements), 6) root stress [Pa]."""
        B = self.B if elements is None else self.B[elements]
        return B @ x


class RootStressRecorder:
    """``on_step`` callback of ``integrate``: the root stress of every accepted step.

    With a ``RootStressOperator`` (a ReducedCage) the step is evaluated in compiled code
    (``root_stress_kernel.record_step``): the interface forces of the step from the compiled
    model's interface kernel at the accepted state itself (``model.compiled``; else
    ``model.interface_forces``), the exact stress of ``n_candidates`` candidate elements
    (first the hottest of the ``front`` elements, default ``reduced.root_front_mask``: where
    the reduction found the maxima of von Mises, |opening| and max principal of random load
    combinations), and for every other root element a rigorous bound (von Mises is a
    seminorm of x = [q, f, omega^2]; groups of elements with their own anchor states,
    ``root_stress_kernel``); the groups whose bound reaches the *level* are evaluated
    exactly (``partial_evaluations`` steps, ``group_evaluations`` groups) and an evaluated
    element hotter than every candidate replaces the coolest candidate
    (``off_front_maxima`` counts those steps). Root regions of at most ``n_candidates``
    elements are evaluated whole at every step. The level is max(candidates' maximum at
    this step, largest value recorded so far in this cage revolution), revolutions counted
    from ``settle_s`` as ``dynamics.peaks.revolution_boundaries`` counts them (before
    ``settle_s``: the running maximum of the run).

    What is exact: the recorded von Mises value of a step is the maximum over *all* root
    elements whenever that maximum reaches the largest value recorded so far in its cage
    revolution. Hence the running maximum, its time, the tensor at it and every
    per-revolution maximum (and its time) are exact over all root elements; at the other
    steps the value is the maximum over the candidates and the evaluated groups, a lower
    bound. The maximum principal and opening stress are taken over the same evaluated
    elements. Without an operator (no matrix form, e.g. ``testing.SyntheticRingCage``)
    every step calls ``reduced.root_stress``. ``bound_options`` go to
    ``root_stress_kernel.StepEvaluator`` (group_size, groups_per_super, force_block,
    reset_after). ``model``: a ``BearingModel``, or what the recorder reads of one:
    ``layout``, ``interface_forces(t, y)``, ``compiled`` (None: no compiled kernel), ``cage``
    and ``inner_omega(t)`` (with a kernel). ``setup_s`` is the time of the first step (every element evaluated, the
    bound's data), which ``integrate`` spends before its clock starts.
    """

    def __init__(
        self,
        model,
        reduced,
        settle_s: float = 0.0,
        t_offset: float = 0.0,
        n_candidates: int = 16,
        front: np.ndarray | None = None,
        functional: np.ndarray | None = None,
        **bound_options,
    ):
        self.model, self.reduced = model, reduced
        self._sigma = reduced.root_stress
        self._normal = crack_normal_of(reduced)
        self.settle_s = float(settle_s)
        self.t_offset = float(t_offset)
        lay = model.layout
        self._q, self._w, self._th = (
            lay.pos("modal"),
            lay.vel("cage").start + 2,
            lay.pos("cage").start + 2,
        )
        # one row per recorded step: time, von Mises, max principal, opening, cage angle
        self._series = np.empty((SERIES_ROWS, 5))
        self._n = 0
        self._max_pa = -math.inf
        self._t_of_max_s = math.nan
        self._tensor_at_max = self._x_at_max = None
        # accepted states waiting for one compiled call (``_flush``), with the compiled
        # model they belong to
        self._batch_t = np.empty(BATCH_STEPS)
        self._batch_y = None
        self._pending = 0
        self._batch_comp = None
        self._track = np.array([-math.inf, math.nan])
        self._x_track = None
        self.wall_s = 0.0  # time spent in the per-step evaluation (benchmark)
        self.setup_s = 0.0  # of which the first step's (every element, the bound's data)
        self.operator = RootStressOperator.of(reduced)
        # linear functionals of the recovery-node displacement recorded at every step beside
        # the stress (K along the crack front: ``fracture.sif.SIFOperator`` restricted to the
        # recovery nodes), as one matrix of x = [q, f, omega^2]
        self._kfull = None
        if functional is not None:
            if self.operator is None:
                raise ConfigError(
                    "functional", "given", "needs a reduced cage with recovery operators"
                )
            G = np.asarray(functional, dtype=float)
            U = reduced.recovery_operator()
            if G.ndim != 2 or G.shape[1] != U.shape[0]:
                raise ConfigError(
                    "functional", G.shape, f"must be (m, {U.shape[0]}): the recovery-node DOFs"
                )
            self._kfull = np.ascontiguousarray(G @ U)  # (mk, n + 3r + 1)
        self._mk = 0 if self._kfull is None else self._kfull.shape[0]
        self._kseries = np.empty((SERIES_ROWS, self._mk))
        self._KC = None  # (m, mk) the functionals in the kernel's columns (after the first step)
        self.functional_coords = None  # what the functionals' rows are (set by the caller)
        k = self.operator.n_elements if self.operator is not None else 0
        self.n_candidates = int(n_candidates)
        if self.n_candidates < 1:
            raise ConfigError("n_candidates", n_candidates, "must be >= 1")
        if front is None:
            front = reduced.root_front_mask
        pool = np.ones(k, dtype=bool)
        if front is not None and k:
            front = np.asarray(front)
            if front.dtype == bool:
                if front.shape != (k,):
                    raise ValueError(f"front mask has shape {front.shape}, root region ({k},)")
                pool = front.copy()
            else:
                pool[:] = False
                pool[front.astype(int)] = True
            if pool.sum() < min(self.n_candidates, k):  # too few: fill from all elements
                pool[:] = True
        self._pool = pool
        self._subset = self.operator is not None and k > self.n_candidates
        self._fast = None
        self._use_compiled = False  # forces from model.compiled (read at each step: integrate
        # refreshes the model, which builds a new CompiledModel)
        if self.operator is not None:
            comp, cage = model.compiled, model.cage
            rows = None
            if comp is not None and cage is not None:
                # the compiled kernel's wall/patch force array, in its row order
                guide = cage.guide_index if cage.n_guide_patches else np.zeros(0, dtype=int)
                rows = np.concatenate(
                    (cage.wall_index["plus"], cage.wall_index["minus"], guide)
                ).astype(int)
            self._use_compiled = rows is not None
            self._fast = StepEvaluator(
                self.operator,
                self.operator.n_modes,
                self._q.start,
                self._w,
                self._normal,
                self.settle_s,
                pool,
                self.n_candidates,
                force_rows=rows,
                **bound_options,
            )

    @property
    def front(self) -> np.ndarray | None:
        """The elements among which the candidates are chosen (indices), None when all are."""
        return None if self._pool.all() else np.flatnonzero(self._pool)

    @property
    def candidates(self) -> np.ndarray | None:
        """The elements evaluated at every step (indices of the root elements)."""
        self._flush()
        if self._fast is None or not self._fast.ready or not self._subset:
            return None
        return self._fast.candidates

    def _count(self, which: int) -> int:
        """The kernel's counter ``which`` (``root_stress_kernel.CNT_*``)."""
        if self._fast is None:
            return 0
        self._flush()
        return int(self._fast.cnt[which])

    @property
    def full_evaluations(self) -> int:
        """Evaluations of every root element (the first step)."""
        return int(self._fast is not None and self._fast.ready and self._subset)

    @property
    def partial_evaluations(self) -> int:
        """Steps at which groups of elements outside the candidates were evaluated."""
        return self._count(rk.CNT_STEPS_WITH_GROUPS)

    @property
    def group_evaluations(self) -> int:
        return self._count(rk.CNT_GROUP_EVALUATIONS)

    @property
    def off_front_maxima(self) -> int:
        """Steps whose maximum lay on an element outside the candidates."""
        return self._count(rk.CNT_OFF_CANDIDATES)

    def stress(self, t: float, y: np.ndarray) -> np.ndarray:
        """(k, 6) root stress [Pa] of state y (Psi q + S_res f + omega^2 sigma_cf,res)."""
        return self.stress_of(y, self.model.interface_forces(t, y))

    def stress_of(self, y: np.ndarray, interface_forces: np.ndarray, elements=None) -> np.ndarray:
        """(k, 6) root stress [Pa] of state y under the given interface forces (r, 3), at
        the root elements ``elements`` (indices; None: all)."""
        q = np.asarray(y[self._q])
        if elements is not None:
            x = self.operator.vector(q, interface_forces, float(y[self._w]))
            return self.operator.stress(x, elements)
        return np.asarray(self._sigma(q, interface_forces, float(y[self._w])), dtype=float)

    def history_elements(self, n_samples: int = 0) -> np.ndarray | None:
        """Root elements kept in the output history of ``n_samples`` samples: None (all) when
        the whole region fits in ``HISTORY_BYTES``, else the candidates (the hottest) and the
        element of the running maximum (the dataset's ``root_element`` coordinate names them)."""
        k = self.operator.n_elements if self.operator is not None else 0
        cands = self.candidates  # (after the waiting steps are recorded)
        if cands is None or n_samples * k * 48 <= HISTORY_BYTES:
            return None
        idx = set(cands.tolist())
        if self._x_at_max is not None:
            idx.add(int(np.argmax(von_mises(self.tensor_at_max))))
        return np.array(sorted(idx))

    def _step_fast(self, t: float, y: np.ndarray, t_rec: float, angle: float) -> np.ndarray:
        ev = self._fast
        y = np.ascontiguousarray(y, dtype=float)
        if not y.flags.writeable:  # CVODE's read-only view: one numba specialisation only
            y = y.copy()
        comp = self.model.compiled if self._use_compiled else None
        if comp is not None:
            if not ev.ready:
                comp.interface_array(t, y, out=ev.F)
                ev.start(ev.x_of(y, ev.F))
                out = ev.step_rhs(self.model.inner_omega(t), comp.packed_interface, y, t_rec, angle)
                ev.cnt[rk.CNT_GROUP_EVALUATIONS] = ev.cnt[rk.CNT_STEPS_WITH_GROUPS] = 0
                return out
            return ev.step_rhs(self.model.inner_omega(t), comp.packed_interface, y, t_rec, angle)
        f = np.asarray(self.model.interface_forces(t, y), dtype=float)[:, : ev.force_shape[1]]
        f = np.ascontiguousarray(f)
        if not ev.ready:
            ev.start(ev.x_of(y, f))
            out = ev.step(y, f, t_rec, angle)
            # the first step's groups belong to the evaluation of every element
            ev.cnt[rk.CNT_GROUP_EVALUATIONS] = ev.cnt[rk.CNT_STEPS_WITH_GROUPS] = 0
            return out
        return ev.step(y, f, t_rec, angle)

    def __call__(self, t: float, y: np.ndarray) -> None:
        start = time.perf_counter()
        ev = self._fast
        comp = self.model.compiled if self._use_compiled else None
        if comp is not None and ev.ready:  # the common case: the state waits for its batch
            if self._pending == BATCH_STEPS or comp is not self._batch_comp:
                self._flush(timed=False)  # (inside this call's own time)
                self._batch_comp = comp
            k = self._pending
            self._batch_y[k] = y
            self._batch_t[k] = t
            self._pending = k + 1
            self.wall_s += time.perf_counter() - start
            return
        self._flush(timed=False)  # waiting states first: the series stays in step order
        angle = float(y[self._th])
        t_rec = t + self.t_offset
        if self._fast is not None:
            first = not self._fast.ready
            out = self._step_fast(t, y, t_rec, angle)
            if first:
                self.setup_s = time.perf_counter() - start
                self._batch_y = np.empty((BATCH_STEPS, y.size))
            vm, s1, op = float(out[0]), float(out[1]), float(out[2])
            if vm > self._max_pa:
                self._x_at_max = self._fast.x.copy()
            if self._mk:
                if self._KC is None:  # the functionals in the kernel's columns, transposed
                    self._KC = np.ascontiguousarray(self._kfull[:, self._fast.columns].T)
                kvals = np.empty(self._mk)
                functional_row(np.ascontiguousarray(self._fast.x), self._KC, kvals)
        else:
            sig = self.stress(t, y)
            if sig.size == 0:
                return
            vm, s1, op = stress_measures(sig, self._normal)
            if vm > self._max_pa:
                self._tensor_at_max = sig
        self.wall_s += time.perf_counter() - start
        if self._n == self._series.shape[0]:
            self._grow()
        self._series[self._n] = (t_rec, vm, s1, op, angle)
        if self._mk:
            self._kseries[self._n] = kvals
        self._n += 1
        if vm > self._max_pa:
            self._max_pa, self._t_of_max_s = vm, t_rec

    def _flush(self, timed: bool = True) -> None:
        """Record the waiting states in one compiled call (``root_stress_kernel.
        record_batch``), in their order: the same values as one call per step. ``timed``:
        add its time to ``wall_s`` (False when the caller times it)."""
        k = self._pending
        if not k:
            return
        start = time.perf_counter()
        ev, comp = self._fast, self._batch_comp
        while self._n + k > self._series.shape[0]:
            self._grow()
        track = self._track
        track[0], track[1] = self._max_pa, self._t_of_max_s
        if self._x_track is None:
            self._x_track = np.empty(ev.x.size)
        pf, pi = comp.packed_interface
        KC = self._KC if self._mk else _NO_FUNCTIONALS
        record_batch(
            self._batch_t,
            self.t_offset,
            self._batch_y,
            k,
            pf,
            pi,
            ev.A2,
            ev.L,
            ev.Bc,
            ev.fb,
            ev.ib,
            self._series,
            self._n,
            track,
            self._x_track,
            KC,
            self._kseries,
        )
        self._n += k
        self._pending = 0
        if track[0] > self._max_pa:
            self._max_pa, self._t_of_max_s = float(track[0]), float(track[1])
            self._x_at_max = self._x_track.copy()
        if timed:
            self.wall_s += time.perf_counter() - start

    @property
    def max_pa(self) -> float:
        """Running maximum of the von Mises root stress over every recorded step [Pa]."""
        self._flush()
        return self._max_pa

    @property
    def t_of_max_s(self) -> float:
        """Time of ``max_pa`` [s] (recorded time: the run's time + t_offset)."""
        self._flush()
        return self._t_of_max_s

    def _grow(self) -> None:
        """Double the series buffer (t, von Mises, max principal, opening, cage angle)."""
        grown = np.empty((2 * self._series.shape[0], 5))
        grown[: self._n] = self._series[: self._n]
        self._series = grown
        kgrown = np.empty((grown.shape[0], self._mk))
        kgrown[: self._n] = self._kseries[: self._n]
        self._kseries = kgrown

    @property
    def tensor_at_max(self) -> np.ndarray | None:
        """(k, 6) root stress of every root element at the running maximum."""
        self._flush()
        if self._x_at_max is not None:
            return self.operator.stress(self._fast.full_x(self._x_at_max))
        return self._tensor_at_max

    @property
    def samples(self) -> int:
        self._flush()
        return self._n

    def _kept_rows(self) -> np.ndarray:
        """The recorded rows kept: a step repeated at the same time (t0 of a restart) once."""
        return np.r_[True, np.diff(self._series[: self._n, 0]) > 0]

    def functional_steps(self) -> np.ndarray | None:
        """(ns, mk) the recorded functionals (``functional``) at the steps of ``steps()``."""
        self._flush()
        if not self._n or not self._mk:
            return None
        return self._kseries[: self._n][self._kept_rows()].copy()

    def steps(self) -> RootStressSteps | None:
        self._flush()
        if not self._n:
            return None
        a = self._series[: self._n][self._kept_rows()]
        return RootStressSteps(
            time_s=a[:, 0],
            von_mises_pa=a[:, 1],
            max_principal_pa=a[:, 2],
            opening_pa=a[:, 3],
            cage_angle_rad=a[:, 4],
            settle_s=self.settle_s,
        )
