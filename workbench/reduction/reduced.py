"""The reduced flexible cage: what the floating-frame dynamics and the fracture stage consume."""

from __future__ import annotations

import io
import json
import logging
import time
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import scipy.sparse as sp

from workbench.errors import CacheError, ConfigError

log = logging.getLogger(__name__)

# 2: residual flexibility (mode acceleration), centrifugal static part, crack normal,
#    interface areas and guide-patch angles
REDUCED_FORMAT_VERSION = 2

# arrays whose LAST axis (or last two, for modal_cross/modal_mass) runs over the elastic modes
_MODAL_LAST = (
    "frequencies_hz",
    "modal_stiffness",
    "modal_damping",
    "interface_modes",
    "interface_rotation_modes",
    "modal_first_moment",
    "modal_rotation_coupling",
    "modal_moment",
    "root_stress_modes",
    "recovery_modes",
)
_MODAL_TWO = ("modal_mass", "modal_cross")
_ARRAYS = (
    _MODAL_LAST
    + _MODAL_TWO
    + (
        "center_of_mass",
        "inertia",
        "inertia_origin",
        "interface_positions",
        "rigid_interface_modes",
        "rigid_eigenvalues",
        "root_element_ids",
        "root_centroids",
        "recovery_nodes",
        "recovery_positions",
        "points",
        "tets",
        "root_stress_residual",
        "root_stress_centrifugal",
        "root_stress_centrifugal_residual",
        "recovery_residual",
        "recovery_centrifugal_residual",
        "crack_normal",
        "interface_areas",
        "guide_patch_angles",
        "guide_patch_areas",
        "root_front_mask",
    )
)


@dataclass
class ReducedCage:
    """Craig-Bampton model of the cage in its mean-axis floating frame.

    Contract (used by the dynamics and fracture stages); SI units throughout,
    positions in the undeformed cage frame (the FE frame: cage axis z, origin
    on the axis in the mid-plane, pocket j centred at 2*pi*j/Z from x):

    mass                  total mass (kg)
    center_of_mass        (3,) m
    inertia               (3, 3) kg m^2 about the centre of mass
    inertia_origin        (3, 3) kg m^2 about the frame origin
    frequencies_hz        (n,) elastic free-free frequencies, ascending
    n_modes               n
    modal_stiffness       (n,) omega^2 (the basis is mass-orthonormal, modal mass 1)
    modal_damping         (n,) 2 zeta omega; zero from the reduction (undamped): the dynamics
                          sets zeta = dynamics.modal_damping_ratio
    interface_names       ["pocket_{j}_wall_minus", "pocket_{j}_wall_plus", ..., "guide_{k}", ...]
    interface_positions   (r, 3) reference-node positions (patch centroids), m
    interface_modes       (r, 3, n) reference-node translations of each elastic mode (m per unit q)
    interface_rotation_modes (r, 3, n) their rotations (rad per unit q), only with dofs = "full"
    rigid_interface_modes (r, 3, 6) the six mass-normalised rigid modes at the reference nodes
    Inertia invariants (Shabana, Dynamics of Multibody Systems, 4th ed., 2020,
    ch. 5; MSC Adams/Flex MNF invariants 1-9), s the undeformed position,
    phi_k the k-th elastic mode, integrals over the cage volume:
        mass                     I1 = int rho dV
        mass * center_of_mass    I2 = int rho s dV
        modal_first_moment       I3 = int rho phi_k dV                 (3, n)   (= 0: mean axes)
        modal_rotation_coupling  I4 = int rho s x phi_k dV             (3, n)   (= 0: mean axes)
        modal_moment             [a, b, k] = int rho s_a phi_kb dV     (3, 3, n) (Adams I5/I8 are
                                 linear combinations of it)
        modal_mass               I6 = int rho phi_j . phi_k dV         (n, n)   (= identity)
        inertia_origin           I7 = int rho (|s|^2 1 - s s^T) dV
        modal_cross              [a, b, j, k] = int rho phi_ja phi_kb dV (3, 3, n, n) (Adams I9:
                                 int rho phi_j x phi_k dV is its antisymmetric part, see
                                 ``modal_cross_product``)
    root_element_ids      (k,) elements of the crack-root region
    root_stress_modes     (k, 6, n) stress modes Psi there: sigma = Psi q (Pa, Voigt xx yy zz yz xz xy)
    recovery_nodes        (p,) crack-face / front / root nodes; ``recovery_sets`` name -> positions
    recovery_modes        (p, 3, n) their mode shapes
    Static completeness (mode acceleration; Craig & Kurdila, Fundamentals of Structural
    Dynamics, 2nd ed., 2006, sec. 14.5; Dickens, Nakagawa & Wittbrodt 1997), with D the
    elastic modes dropped (above ``modes_cutoff_hz`` or by ``select``) from the full
    Craig-Bampton model, which is static-complete for interface loads and the spin:
    root_stress_residual  (k, 6, r, 3) S_res = sum_D psi_k phi_b,k^T / omega_k^2: root stress
                          (Pa) per newton at each interface reference node and direction
    root_stress_centrifugal (k, 6) sigma_cf: static root stress (Pa) of the free spinning
                          cage per unit Omega^2 (rad^2/s^2), body load rho (s_x, s_y, 0),
                          inertia relief (= the full-FE static solution, case
                          reduction.centrifugal_vs_full)
    root_stress_centrifugal_residual (k, 6) sigma_cf,res = sum_D psi_k a_k / omega_k^2
                          = sigma_cf - Psi q_cf with q_cf,k = a_k / omega_k^2 (kept modes),
                          a_k = ``centrifugal_modal_force`` (the dynamics' K q = Omega^2 a + ...)
    recovery_residual     (p, 3, r, 3), recovery_centrifugal_residual (p, 3): the same for
                          the displacement (m) of the recovery nodes
    crack_normal          (3,) unit crack-plane normal at the root (crack front 0's e2,
                          minus -> plus face, mean over its stations; zeros without crack)
    interface_areas       (r,) m^2 patch areas (sum of the tributary areas)
    root_front_mask       (k,) bool: root element touching a crack-front / notch-root node (the
                          maximum of the root stress lies among them; a cheaper per-step subset)
    guide_patch_angles    (g,) rad angle atan2(y, x) of the reference node of guide patch k
                          (``mesh.names.guide_patch(k)``, k = 0..g-1); guide_patch_areas (g,) m^2
    Methods: ``planar_invariants()``, ``root_stress(q, interface_forces=None, omega=0.0)``,
    ``recover_displacement(q, nodes=None, interface_forces=None, omega=0.0)``,
    ``stress_modes(element_ids)`` (needs the basis, kept in memory and saved
    beside the NPZ as ``<name>.basis.npy``), ``select(max_hz, count)``,
    ``save(path)`` / ``load(path)``.
    """

    mass: float
    center_of_mass: np.ndarray
    inertia: np.ndarray
    inertia_origin: np.ndarray
    frequencies_hz: np.ndarray
    modal_stiffness: np.ndarray
    modal_damping: np.ndarray
    damping_ratio: float
    interface_names: list[str]
    interface_positions: np.ndarray
    interface_modes: np.ndarray
    interface_rotation_modes: np.ndarray
    rigid_interface_modes: np.ndarray
    rigid_eigenvalues: np.ndarray
    modal_first_moment: np.ndarray
    modal_rotation_coupling: np.ndarray
    modal_moment: np.ndarray
    modal_mass: np.ndarray
    modal_cross: np.ndarray
    root_element_ids: np.ndarray
    root_centroids: np.ndarray
    root_stress_modes: np.ndarray
    recovery_nodes: np.ndarray
    recovery_positions: np.ndarray
    recovery_modes: np.ndarray
    recovery_sets: dict[str, np.ndarray]
    points: np.ndarray
    tets: np.ndarray
    youngs_modulus: float
    poisson_ratio: float
    meta: dict = field(default_factory=dict)
    basis: np.ndarray | None = None  # (3 n_nodes, n) elastic modes on the whole mesh, optional
    root_stress_residual: np.ndarray | None = None  # (k, 6, r, 3); None: zeros
    root_stress_centrifugal: np.ndarray | None = None  # (k, 6); None: Psi a / omega^2
    root_stress_centrifugal_residual: np.ndarray | None = None  # (k, 6); None: zeros
    recovery_residual: np.ndarray | None = None  # (p, 3, r, 3); None: zeros
    recovery_centrifugal_residual: np.ndarray | None = None  # (p, 3); None: zeros
    crack_normal: np.ndarray | None = None  # (3,); None: zeros
    interface_areas: np.ndarray | None = None  # (r,); None: NaN (unknown)
    guide_patch_angles: np.ndarray | None = None  # (g,); None: from interface_positions
    guide_patch_areas: np.ndarray | None = None  # (g,)
    root_front_mask: np.ndarray | None = None  # (k,) bool; None: all True

    def __post_init__(self):
        k = len(self.root_element_ids)
        r = len(self.interface_names)
        p = len(self.recovery_nodes)
        n = self.n_modes
        if self.root_stress_residual is None:
            self.root_stress_residual = np.zeros((k, 6, r, 3))
        if self.root_stress_centrifugal_residual is None:
            self.root_stress_centrifugal_residual = np.zeros((k, 6))
        if self.root_stress_centrifugal is None:
            a = self.centrifugal_modal_force
            lam = np.where(self.modal_stiffness > 0, self.modal_stiffness, np.inf)
            self.root_stress_centrifugal = (
                self.root_stress_modes.reshape(-1, n) @ (a / lam)
            ).reshape(k, 6) + self.root_stress_centrifugal_residual
        if self.recovery_residual is None:
            self.recovery_residual = np.zeros((p, 3, r, 3))
        if self.recovery_centrifugal_residual is None:
            self.recovery_centrifugal_residual = np.zeros((p, 3))
        if self.crack_normal is None:
            self.crack_normal = np.zeros(3)
        if self.interface_areas is None:
            self.interface_areas = np.full(r, np.nan)
        guide = self.guide_patch_index
        if self.guide_patch_angles is None:
            pos = np.asarray(self.interface_positions)[guide]
            self.guide_patch_angles = (
                np.arctan2(pos[:, 1], pos[:, 0]) if len(guide) else np.zeros(0)
            )
        if self.guide_patch_areas is None:
            self.guide_patch_areas = np.asarray(self.interface_areas)[guide]
        if self.root_front_mask is None:
            self.root_front_mask = np.ones(k, dtype=bool)

    # ------------------------------------------------------------ queries
    @property
    def n_modes(self) -> int:
        return int(self.frequencies_hz.shape[0])

    @property
    def first_moment(self) -> np.ndarray:
        return self.mass * self.center_of_mass

    def modal_cross_product(self) -> np.ndarray:
        """(3, n, n): int rho phi_j x phi_k dV (the Adams I9 / Shabana S-bar_kl terms)."""
        C = self.modal_cross
        return np.stack([C[1, 2] - C[2, 1], C[2, 0] - C[0, 2], C[0, 1] - C[1, 0]])

    def planar_invariants(self) -> dict[str, np.ndarray]:
        """The planar inertia invariants of the floating-frame cage (``dynamics.flexible``):
        a_k = int rho (s_x phi_kx + s_y phi_ky) dV, P_kl = int rho (phi_kx phi_lx + phi_ky
        phi_ly) dV, G_kl = (int rho phi_k x phi_l dV)_z, c_l = (int rho s x phi_l dV)_z."""
        mm, mc = np.asarray(self.modal_moment), np.asarray(self.modal_cross)
        return {
            "a": mm[0, 0] + mm[1, 1],
            "P": mc[0, 0] + mc[1, 1],
            "G": self.modal_cross_product()[2],
            "c": np.asarray(self.modal_rotation_coupling)[2],
        }

    @property
    def centrifugal_modal_force(self) -> np.ndarray:
        """(n,) a_k = int rho (s_x phi_kx + s_y phi_ky) dV: modal force per unit Omega^2 of the spin."""
        return self.modal_moment[0, 0] + self.modal_moment[1, 1]

    @property
    def guide_patch_index(self) -> np.ndarray:
        """(g,) positions in ``interface_names`` of ``guide_0``, ``guide_1``, ... (in k order)."""
        from workbench.mesh import names as mesh_names

        idx = []
        k = 0
        while mesh_names.guide_patch(k) in self.interface_names:
            idx.append(self.interface_names.index(mesh_names.guide_patch(k)))
            k += 1
        return np.asarray(idx, dtype=np.int64)

    def guide_patch_forces(self, pressure, n_quad: int = 16) -> np.ndarray:
        """(r, 3) N: the guide-patch forces of a land film pressure p(theta) (Pa), cage frame.

        Sector k spans 2 pi k / g +- pi / g (``interfaces.guide_patches``) and holds the land
        area A_k (``guide_patch_areas``); a pressure that depends on the angle only gives

            F_k = (A_k / dtheta) int_sector p(theta) e_r(theta) dtheta,   dtheta = 2 pi / g,

        (Gauss-Legendre, ``n_quad`` points per sector), e_r the outward radial unit vector:
        the film pushes the cage bore outwards. ``pressure``: callable theta (m,) -> (m,) Pa.
        Rows of the other interfaces are zero.
        """
        g = len(self.guide_patch_index)
        out = np.zeros((len(self.interface_names), 3))
        if g == 0:
            return out
        x, w = np.polynomial.legendre.leggauss(int(n_quad))
        dth = 2 * np.pi / g
        centres = dth * np.arange(g)
        theta = centres[:, None] + 0.5 * dth * x[None, :]  # (g, n_quad)
        p = np.asarray(pressure(theta.ravel()), dtype=float).reshape(theta.shape)
        wq = 0.5 * dth * w[None, :] * p  # int p dtheta weights
        force = np.stack([(wq * np.cos(theta)).sum(1), (wq * np.sin(theta)).sum(1)], axis=1)
        out[self.guide_patch_index, :2] = (self.guide_patch_areas / dth)[:, None] * force
        return out

    def root_stress(
        self,
        q: np.ndarray,
        interface_forces: np.ndarray | None = None,
        omega: float | np.ndarray = 0.0,
    ) -> np.ndarray:
        """Stress (k, 6) Pa at the crack-root elements: Psi q + S_res f + Omega^2 sigma_cf,res.

        Mode-acceleration form (Craig & Kurdila 2006, sec. 14.5): the dropped modes respond
        quasi-statically to the interface forces ``interface_forces`` (r, 3) N at the
        reference nodes, cage frame (None: no interface residual), and to the spin
        ``omega`` rad/s (the centrifugal residual). For a history, q (n, t), forces
        (r, 3, t) and omega (t,) give (k, 6, t).
        """
        q = self._check_q(q)
        sig = self.root_stress_modes @ q
        return sig + self._residual(
            self.root_stress_residual,
            self.root_stress_centrifugal_residual,
            q,
            interface_forces,
            omega,
        )

    def root_stress_operator(
        self, elements: np.ndarray | None = None, dtype=np.float64
    ) -> np.ndarray:
        """(6k', n + 3r + 1) matrix C = [Psi | S_res | sigma_cf,res], rows (element, component).

        C @ [q; f.ravel(); Omega^2] is ``root_stress(q, f, Omega)`` flattened: one matrix-vector
        product per integrator step (f the (r, 3) interface forces, row-major). ``elements``:
        positions into ``root_element_ids`` (or a (k,) bool mask such as ``root_front_mask``)
        to keep; default all.
        """
        sel = slice(None) if elements is None else np.asarray(elements)
        r, n = len(self.interface_names), self.n_modes
        psi = self.root_stress_modes[sel]
        k = psi.shape[0]
        return np.ascontiguousarray(
            np.hstack(
                [
                    psi.reshape(6 * k, n),
                    self.root_stress_residual[sel].reshape(6 * k, 3 * r),
                    self.root_stress_centrifugal_residual[sel].reshape(6 * k, 1),
                ]
            ),
            dtype=dtype,
        )

    def recovery_operator(self, dtype=np.float64) -> np.ndarray:
        """(3p, n + 3r + 1) matrix U = [Phi_rec | U_res | u_cf,res] of the recovery nodes.

        U @ [q; f.ravel(); Omega^2] is ``recover_displacement(q, None, f, Omega)`` flattened
        (rows node-major, x y z): a linear functional of the recovery-node displacement (e.g.
        K along the crack front, ``fracture.sif.SIFOperator``) becomes one matrix of the
        reduced state, in the column order of ``root_stress_operator``.
        """
        p, n, r = len(self.recovery_nodes), self.n_modes, len(self.interface_names)
        return np.ascontiguousarray(
            np.hstack(
                [
                    np.asarray(self.recovery_modes).reshape(3 * p, n),
                    np.asarray(self.recovery_residual).reshape(3 * p, 3 * r),
                    np.asarray(self.recovery_centrifugal_residual).reshape(3 * p, 1),
                ]
            ),
            dtype=dtype,
        )

    def _residual(self, S_res, c_res, q, interface_forces, omega):
        """S_res f + Omega^2 c_res, shaped like (..., t) when q is (n, t)."""
        lead = S_res.shape[:2]
        out = 0.0
        if interface_forces is not None:
            f = np.asarray(interface_forces, dtype=float)
            r = len(self.interface_names)
            if f.shape[:2] != (r, 3) or f.ndim != q.ndim + 1:
                raise ConfigError(
                    "interface_forces",
                    f.shape,
                    f"must be ({r}, 3) for q (n,), or ({r}, 3, t) for q (n, t)",
                )
            out = (S_res.reshape(-1, 3 * r) @ f.reshape((3 * r,) + f.shape[2:])).reshape(
                lead + f.shape[2:]
            )
        w2 = np.square(np.asarray(omega, dtype=float))
        if w2.ndim > (q.ndim - 1) or (w2.ndim == 1 and w2.shape[0] != q.shape[1]):
            raise ConfigError(
                "omega", w2.shape, "must be a scalar for q (n,), or a scalar or (t,) for q (n, t)"
            )
        if np.any(w2 != 0):
            out = out + (c_res[..., None] * w2 if q.ndim == 2 else c_res * w2)
        return out

    def recover_displacement(
        self,
        q: np.ndarray,
        nodes: np.ndarray | None = None,
        interface_forces: np.ndarray | None = None,
        omega: float | np.ndarray = 0.0,
    ) -> np.ndarray:
        """Elastic displacement (m) in the floating frame at ``nodes`` (default: all recovery nodes).

        With ``interface_forces`` / ``omega`` the static residual of the dropped modes is
        added as in ``root_stress`` (recovery nodes only: elsewhere it is not stored).
        """
        q = self._check_q(q)
        corrected = interface_forces is not None or np.any(np.asarray(omega) != 0)
        if nodes is None:
            return self.recovery_modes @ q + self._residual(
                self.recovery_residual,
                self.recovery_centrifugal_residual,
                q,
                interface_forces,
                omega,
            )
        nodes = np.asarray(nodes, dtype=np.int64)
        pos = np.searchsorted(self.recovery_nodes, nodes)
        pos = np.minimum(pos, len(self.recovery_nodes) - 1) if len(self.recovery_nodes) else pos
        if len(self.recovery_nodes) and np.all(self.recovery_nodes[pos] == nodes):
            return self.recovery_modes[pos] @ q + self._residual(
                self.recovery_residual[pos],
                self.recovery_centrifugal_residual[pos],
                q,
                interface_forces,
                omega,
            )
        if corrected:
            raise ConfigError(
                "nodes",
                nodes[:5].tolist(),
                "the static residual is stored only at the recovery nodes",
            )
        if self.basis is None:
            raise ConfigError(
                "nodes", nodes[:5].tolist(), "not all are recovery nodes and no basis is stored"
            )
        rows = (3 * nodes[:, None] + np.arange(3)).ravel()
        return (np.asarray(self.basis[rows]) @ q).reshape((len(nodes), 3) + q.shape[1:])

    def nodes_of(self, name: str) -> np.ndarray:
        """Mesh node ids of a recovery set (e.g. ``crack_0_face_plus``)."""
        if name not in self.recovery_sets:
            raise ConfigError("recovery set", name, f"known: {sorted(self.recovery_sets)}")
        return self.recovery_nodes[self.recovery_sets[name]]

    def interface_patches(self, mesh, options) -> list:
        """The ``InterfacePatch`` list (nodes, RBE3 weights, reference point) of this model's
        interfaces, found again from ``mesh`` and the ``ReductionOptions`` that made it
        (``reduction.interfaces.find_interfaces``; the model stores only their reference points).
        """
        from workbench.reduction.interfaces import find_interfaces

        return find_interfaces(mesh, options)

    def stress_operator(self, element_ids: np.ndarray) -> sp.csr_matrix:
        """Sparse S (6k x 3n) of the FE model: S @ u = element stresses (Pa) of ``element_ids``."""
        from workbench.fe.stress import element_stress_operator

        return element_stress_operator(
            self.points, self.tets, self.youngs_modulus, self.poisson_ratio, element_ids
        )

    def stress_modes(self, element_ids: np.ndarray | None = None, chunk: int = 20000) -> np.ndarray:
        """Stress modes (k, 6, n) at any elements (default: the whole mesh; beware, 6 k n doubles)."""
        if self.basis is None:
            raise CacheError(
                "this reduced model carries no basis (saved without it): rebuild it to get"
                " stress modes beyond the crack-root region"
            )
        ids = (
            np.arange(len(self.tets))
            if element_ids is None
            else np.asarray(element_ids, dtype=np.int64)
        )
        out = np.empty((len(ids), 6, self.n_modes))
        basis = (
            np.asarray(self.basis[:, : self.n_modes])
            if self.basis.shape[1] != self.n_modes
            else self.basis
        )
        for s in range(0, len(ids), chunk):
            part = ids[s : s + chunk]
            out[s : s + len(part)] = (self.stress_operator(part) @ basis).reshape(
                len(part), 6, self.n_modes
            )
        return out

    def _check_q(self, q):
        q = np.asarray(q, dtype=float)
        if q.shape[0] != self.n_modes:
            raise ConfigError(
                "q", q.shape, f"must have {self.n_modes} modal coordinates on its first axis"
            )
        return q

    # ------------------------------------------------------------ selection
    def select(self, max_hz: float | None = None, count: int | None = None) -> ReducedCage:
        """Copy keeping the lowest elastic modes (below ``max_hz`` and/or the first ``count``)."""
        n = self.n_modes
        if max_hz is not None:
            if not max_hz > 0:
                raise ConfigError("max_hz", max_hz, "must be a positive frequency (Hz)")
            n = int(np.searchsorted(self.frequencies_hz, max_hz, side="right"))
            own = self.meta.get("modes_cutoff_hz")
            if own is not None and max_hz > own and self.meta.get("n_modes_dropped", 0):
                log.warning(
                    "select(max_hz=%g): the reduced model keeps only the modes below its own"
                    " cutoff %g Hz (reduction.modes_cutoff_hz); rebuild it with a higher cutoff"
                    " to integrate more modes",
                    max_hz,
                    own,
                )
        if count is not None:
            if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count < 0:
                raise ConfigError("count", count, "must be a non-negative integer")
            if count > self.n_modes:
                raise ConfigError(
                    "count", count, f"the model has only {self.n_modes} elastic modes"
                )
            n = min(n, int(count))
        kw = {}
        for name in _MODAL_LAST:
            kw[name] = getattr(self, name)[..., :n]
        kw["modal_mass"] = self.modal_mass[:n, :n]
        kw["modal_cross"] = self.modal_cross[:, :, :n, :n]
        # the newly dropped modes n.. join the static residual (mode acceleration)
        drop = slice(n, self.n_modes)
        inv_lam = 1.0 / self.modal_stiffness[drop]
        a_drop = self.centrifugal_modal_force[drop] * inv_lam
        phi_b = self.interface_modes[..., drop]
        kw["root_stress_residual"] = self.root_stress_residual + np.einsum(
            "eck,pdk->ecpd", self.root_stress_modes[..., drop] * inv_lam, phi_b
        )
        kw["root_stress_centrifugal_residual"] = (
            self.root_stress_centrifugal_residual + self.root_stress_modes[..., drop] @ a_drop
        )
        kw["recovery_residual"] = self.recovery_residual + np.einsum(
            "eck,pdk->ecpd", self.recovery_modes[..., drop] * inv_lam, phi_b
        )
        kw["recovery_centrifugal_residual"] = (
            self.recovery_centrifugal_residual + self.recovery_modes[..., drop] @ a_drop
        )
        other = {k: getattr(self, k) for k in self.__dataclass_fields__ if k not in kw}
        other["basis"] = None if self.basis is None else self.basis[:, :n]
        dropped = self.meta.get("n_modes_dropped", 0) + self.n_modes - n
        other["meta"] = dict(
            self.meta,
            selected={"max_hz": max_hz, "count": count, "n_modes": n},
            n_modes_dropped=int(dropped),
        )
        return ReducedCage(**other, **kw)

    # ------------------------------------------------------------ I/O
    def save(self, path: str | Path, with_basis: bool = True) -> Path:
        """Write atomically: NPZ of arrays + JSON header (no pickles); the basis as ``<stem>.basis.npy``."""
        from workbench.storage import atomic_write_bytes, atomic_write_stream

        path = Path(path)
        arrays = {k: np.asarray(getattr(self, k)) for k in _ARRAYS}
        for name, idx in self.recovery_sets.items():
            arrays[f"recset::{name}"] = np.asarray(idx, dtype=np.int64)
        header = {
            "format_version": REDUCED_FORMAT_VERSION,
            "mass": float(self.mass),
            "damping_ratio": float(self.damping_ratio),
            "interface_names": list(self.interface_names),
            "youngs_modulus": float(self.youngs_modulus),
            "poisson_ratio": float(self.poisson_ratio),
            "meta": self.meta,
            "has_basis": bool(with_basis and self.basis is not None),
        }
        arrays["header_json"] = np.frombuffer(json.dumps(header).encode(), dtype=np.uint8)
        if header["has_basis"]:
            basis = np.asarray(self.basis)  # streamed: the basis of a fine mesh is GBs
            atomic_write_stream(basis_path(path), lambda fh: np.save(fh, basis, allow_pickle=False))
        buf = io.BytesIO()
        np.savez(buf, **arrays)
        atomic_write_bytes(path, buf.getvalue())
        return path

    @classmethod
    def load(cls, path: str | Path, mmap_basis: bool = True) -> ReducedCage:
        """Read a model written by ``save``; ``CacheError`` if it is missing, corrupt or of another version."""
        path = Path(path)
        try:
            with np.load(path, allow_pickle=False) as z:
                data = {k: z[k] for k in z.files}
            header = json.loads(bytes(data.pop("header_json")).decode())
            if header.get("format_version") != REDUCED_FORMAT_VERSION:
                raise CacheError(
                    f"{path}: reduced-model format {header.get('format_version')}"
                    f" != {REDUCED_FORMAT_VERSION}"
                )
            sets = {
                k.split("::", 1)[1]: data.pop(k) for k in list(data) if k.startswith("recset::")
            }
            kw = {k: data[k] for k in _ARRAYS}
            basis = None
            if header.get("has_basis"):
                basis = np.load(
                    basis_path(path), mmap_mode="r" if mmap_basis else None, allow_pickle=False
                )
                if basis.shape != (3 * len(kw["points"]), kw["frequencies_hz"].shape[0]):
                    raise CacheError(
                        f"{basis_path(path)}: basis shape {basis.shape} does not fit the model"
                    )
            n = kw["frequencies_hz"].shape[0]
            if kw["interface_modes"].shape[-1] != n or kw["root_stress_modes"].shape[-1] != n:
                raise CacheError(f"{path}: inconsistent mode counts")
            k, r = len(kw["root_element_ids"]), len(header["interface_names"])
            if kw["root_stress_residual"].shape != (k, 6, r, 3):
                raise CacheError(
                    f"{path}: residual flexibility of shape {kw['root_stress_residual'].shape}"
                )
        except CacheError:
            raise
        except (
            OSError,
            ValueError,
            KeyError,
            zipfile.BadZipFile,
            json.JSONDecodeError,
            EOFError,
        ) as err:
            raise CacheError(
                f"{path}: corrupt or unreadable reduced model ({type(err).__name__}: {err})"
            ) from err
        return cls(
            mass=header["mass"],
            damping_ratio=header["damping_ratio"],
            interface_names=header["interface_names"],
            youngs_modulus=header["youngs_modulus"],
            poisson_ratio=header["poisson_ratio"],
            meta=header.get("meta", {}),
            recovery_sets=sets,
            basis=basis,
            **kw,
        )


def basis_path(path: str | Path) -> Path:
    path = Path(path)
    return path.with_name(path.stem + ".basis.npy")


# ---------------------------------------------------------------------- building
def rigid_cb_coordinates(cons, positions: np.ndarray, n_cb: int) -> np.ndarray:
    """(n_cb, 6) CB coordinates of the unit rigid motions t_x, t_y, t_z, w_x, w_y, w_z (about the origin)."""
    R = np.zeros((n_cb, 6))
    for p, x in enumerate(positions):
        for c in range(3):
            e = np.eye(3)[c]
            R[cons.translation_index[p], c] = e
            R[cons.translation_index[p], 3 + c] = np.cross(e, x)
            if cons.rotation_index[p, 0] >= 0:
                R[cons.rotation_index[p], 3 + c] = e
    return R


def mass_properties_from_rigid(M_rr: np.ndarray) -> tuple[float, np.ndarray, np.ndarray]:
    """mass, first moment S = int rho s dV, inertia about the origin from the 6x6 rigid mass matrix."""
    mass = float(np.trace(M_rr[:3, :3]) / 3.0)
    S = np.array([M_rr[1, 5], M_rr[2, 3], M_rr[0, 4]])
    J = 0.5 * (M_rr[3:, 3:] + M_rr[3:, 3:].T)
    return mass, S, J


def scalar_mass(M: sp.spmatrix) -> sp.csr_matrix:
    """M_s with M = M_s (x) I_3 (dof = 3*node + comp); raises if M is not of that form."""
    M = sp.csr_matrix(M)
    Ms = M[0::3, 0::3]
    off = abs(M[0::3, 1::3]).sum() + abs(M[0::3, 2::3]).sum() + abs(M[1::3, 2::3]).sum()
    diff = abs(M[1::3, 1::3] - Ms).sum() + abs(M[2::3, 2::3] - Ms).sum()
    if off > 1e-12 * abs(Ms).sum() or diff > 1e-12 * abs(Ms).sum():
        raise ConfigError(
            "fe.M", "coupled components", "the invariants need a mass matrix M_s (x) I_3"
        )
    return Ms.tocsr()


def modal_invariants(M: sp.spmatrix, points: np.ndarray, Phi: np.ndarray) -> dict[str, np.ndarray]:
    """Inertia invariants I3, I4, I5 (modal_moment), I6, I9 (modal_cross) of the basis Phi (3n, m)."""
    n_nodes = len(points)
    Ms = scalar_mass(M)
    P = Phi.reshape(n_nodes, 3, -1)
    MsP = [Ms @ P[:, b, :] for b in range(3)]  # (n_nodes, m) each: int rho N_p phi_b
    I3 = np.stack([MsP[b].sum(axis=0) for b in range(3)])
    I5 = np.stack(
        [np.stack([points[:, a] @ MsP[b] for b in range(3)]) for a in range(3)]
    )  # [a, b, k]
    I4 = np.stack([I5[1, 2] - I5[2, 1], I5[2, 0] - I5[0, 2], I5[0, 1] - I5[1, 0]])
    m = Phi.shape[1]
    C = np.empty((3, 3, m, m))
    for a in range(3):
        for b in range(a, 3):
            C[a, b] = P[:, a, :].T @ MsP[b]
            if b != a:
                C[b, a] = C[a, b].T
    I6 = C[0, 0] + C[1, 1] + C[2, 2]
    return {
        "modal_first_moment": I3,
        "modal_rotation_coupling": I4,
        "modal_moment": I5,
        "modal_mass": I6,
        "modal_cross": C,
    }


def reduce_cage(mesh, fe, options=None, progress: bool = False) -> ReducedCage:
    """Craig-Bampton reduction of ``mesh`` with the FE model ``fe`` (``.K``, ``.M``, ``.material``).

    Steps: interface patches and RBE2/RBE3 constraints (``interfaces``),
    constraint + fixed-interface modes and the second eigen-solution
    (``craig_bampton``), rigid modes separated, mass properties from the
    reduced matrices, invariants, stress modes at the crack root and mode
    shapes at the crack-face nodes.
    """
    from workbench.config.reduction import ReductionOptions
    from workbench.reduction.craig_bampton import craig_bampton
    from workbench.reduction.interfaces import build_constraints, find_interfaces
    from workbench.reduction.recovery import (
        crack_recovery_sets,
        crack_root_elements,
        touches_front,
    )

    options = options or ReductionOptions()
    options.validate()
    t0 = time.perf_counter()
    patches = find_interfaces(mesh, options)
    cons = build_constraints(mesh.points, patches, options.interface, options.dofs)
    loads = residual_body_loads(fe.M, mesh.points) if options.residual_vectors else None
    cb = craig_bampton(fe.K, fe.M, cons, options.n_modes, options.cutoff_hz, residual_loads=loads)
    del loads
    positions = np.array([p.position for p in patches])
    n_cb = cb.K_cb.shape[0]

    t = time.perf_counter()
    R = rigid_cb_coordinates(cons, positions, n_cb)
    mass, S1, J_o = mass_properties_from_rigid(R.T @ cb.M_cb @ R)
    com = S1 / mass
    J_c = J_o - mass * (np.dot(com, com) * np.eye(3) - np.outer(com, com))

    V_el = cb.V[:, 6:]
    lam = np.clip(cb.eigenvalues[6:], 0.0, None)
    omega = np.sqrt(lam)
    Phi = cb.T @ V_el
    cb.T = None
    inv = modal_invariants(fe.M, mesh.points, Phi)

    def at_ref(Vsub, index):
        return np.stack([Vsub[index[p]] for p in range(len(patches))])  # (r, 3, m)

    interface_modes = at_ref(V_el, cons.translation_index)
    rot = (
        at_ref(V_el, cons.rotation_index)
        if options.dofs == "full"
        else np.zeros((len(patches), 3, 0))
    )
    rigid_if = at_ref(cb.V[:, :6], cons.translation_index)

    E, nu = float(fe.material.E), float(fe.material.nu)  # Pa, config.model.Material
    from workbench.fe.stress import element_stress_operator

    root = crack_root_elements(mesh, options.root_radius_mm * 1e-3)
    S_root = element_stress_operator(mesh.points, mesh.tets, E, nu, root)
    root_modes = (S_root @ Phi).reshape(len(root), 6, Phi.shape[1])
    sets = crack_recovery_sets(mesh)
    rec_nodes = np.unique(np.concatenate(list(sets.values()))) if sets else np.zeros(0, np.int64)
    rec_sets = {k: np.searchsorted(rec_nodes, v) for k, v in sets.items()}
    rec_modes = Phi.reshape(mesh.n_nodes, 3, -1)[rec_nodes]
    timings = dict(cb.timings, postprocess=time.perf_counter() - t, total=time.perf_counter() - t0)
    from workbench import __version__
    from workbench.config.core import asdict_clean

    meta = {
        "mesh_hash": mesh.meta.get("hash", ""),
        "options": asdict_clean(options),
        "version": __version__,
        "n_dof": int(3 * mesh.n_nodes),
        "n_boundary": int(cb.n_boundary),
        "n_fixed_interface_modes": int(n_cb - cb.n_boundary - cb.n_residual_vectors),
        "n_residual_vectors": int(cb.n_residual_vectors),
        "n_modes_full": int(len(lam)),
        "modes_cutoff_hz": options.modes_cutoff_hz,
        "fixed_interface_hz": cb.fixed_interface_hz.tolist(),
        "rigid_gap": float(np.abs(cb.eigenvalues[:6]).max() / cb.eigenvalues[6]),
        "timings": timings,
        "solver": cb.backend,
    }
    areas = np.array([p.weights.sum() for p in patches])
    full = ReducedCage(
        mass=mass,
        center_of_mass=com,
        inertia=J_c,
        inertia_origin=J_o,
        frequencies_hz=omega / (2 * np.pi),
        modal_stiffness=lam,
        # undamped: the dynamics sets the modal damping (dynamics.modal_damping_ratio)
        modal_damping=np.zeros_like(omega),
        damping_ratio=0.0,
        interface_names=[p.name for p in patches],
        interface_positions=positions,
        interface_modes=interface_modes,
        interface_rotation_modes=rot,
        rigid_interface_modes=rigid_if,
        rigid_eigenvalues=cb.eigenvalues[:6].copy(),
        root_element_ids=root,
        root_centroids=mesh.points[mesh.tets[root]].mean(axis=1),
        root_stress_modes=root_modes,
        recovery_nodes=rec_nodes,
        recovery_positions=mesh.points[rec_nodes],
        recovery_modes=rec_modes,
        recovery_sets=rec_sets,
        points=mesh.points,
        tets=mesh.tets,
        youngs_modulus=E,
        poisson_ratio=nu,
        meta=meta,
        basis=Phi,
        crack_normal=crack_plane_normal(mesh),
        root_front_mask=touches_front(mesh, root),
        interface_areas=areas,
        **inv,
    )
    if options.modes_cutoff_hz is None:
        return full
    red = full.select(max_hz=options.modes_cutoff_hz)
    red.meta.pop("selected", None)
    return red


def residual_body_loads(M: sp.spmatrix, points: np.ndarray) -> np.ndarray:
    """(3n, 7) body loads of the residual vectors: M R (the six unit rigid accelerations
    t_x, t_y, t_z, e_x x s, e_y x s, e_z x s: the inertia-relief loads) and the unit
    centrifugal load M (s_x, s_y, 0) (rho Omega^2 r_perp per unit Omega^2 about the z axis)."""
    from workbench.reduction.statics import rigid_body_modes

    R = np.zeros((3 * len(points), 7))
    R[:, :6] = rigid_body_modes(points)
    R[0::3, 6] = points[:, 0]
    R[1::3, 6] = points[:, 1]
    return np.asarray(M @ R)


def crack_plane_normal(mesh) -> np.ndarray:
    """(3,) unit normal of the crack plane at the root: mean of crack front 0's e2 (zeros without crack)."""
    if not mesh.crack_fronts:
        return np.zeros(3)
    e2 = np.asarray(mesh.crack_fronts[0].e2, dtype=float).reshape(-1, 3).mean(axis=0)
    norm = np.linalg.norm(e2)
    return e2 / norm if norm > 0 else np.zeros(3)
