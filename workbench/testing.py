"""Test support: hand-made stand-ins for stage results, in one place (like ``numpy.testing``).

Used by the tests, the verification cases and the benchmarks, never by the stages:

``SyntheticRingCage``
    A reduced cage (the whole ``contracts.ReducedCageLike``) built by hand: the cage as a
    thin ring with its inextensional bending modes, so that the dynamics can run, and be
    checked against closed forms, without a mesh or a reduction.
``TwoModeCage``
    A reduced cage (the whole contract) of two modes, three interfaces and one root element
    with hand numbers, for hand calculations of static influence coefficients.
``synthetic_cage``
    A structured tetrahedral cage (ring with radial-walled pockets) with the mesher's set
    names, for tests and verification cases of the reduction that must not depend on gmsh.
``missing_contract_names``
    The names of a contract an object lacks (``tests/test_contracts.py`` holds both the real
    classes and the doubles against the contract, so that neither can drift from it).
"""

from __future__ import annotations

import copy
import itertools
import math

import numpy as np

from workbench.contracts import REDUCED_CAGE_NAMES
from workbench.dynamics.parameters import cage_mass_properties
from workbench.errors import ConfigError
from workbench.mesh import names
from workbench.mesh.model import CrackFront, Mesh


def missing_contract_names(obj, declared: tuple[str, ...] = REDUCED_CAGE_NAMES) -> list[str]:
    """The declared names ``obj`` lacks (empty: it implements the whole contract)."""
    return [n for n in declared if not hasattr(obj, n)]


# --------------------------------------------------------------------- the thin-ring cage
class SyntheticRingCage:
    """ReducedCage-like model of the cage as a thin ring with its inextensional bending modes.

    Mode (n, cos): u_r = A cos n theta, u_theta = -(A/n) sin n theta; (n, sin) rotated by
    pi/(2n); n = 2 .. 1 + n_pairs. Mass normalisation: A^2 = 1/(mu R pi (1 + 1/n^2)),
    mu the mass per unit length. Frequencies of a free ring (Hoppe 1871; Blevins,
    Formulas for Natural Frequency and Mode Shape, table 9-1):
        omega_n = sqrt(EI/(mu R^4)) n (n^2 - 1)/sqrt(n^2 + 1).
    The exact planar invariants of these modes: a = 0, P = identity, and the Coriolis
    coupling of each (cos, sin) pair G = +-2n/(n^2 + 1) (Bryan's gyroscopic effect).
    Root stress: hoop bending stress E (t/2) dkappa at the crack pocket's corner, with
    dkappa = (n^2 - 1) A cos(n theta)/R^2 per unit modal coordinate; the crack normal is the
    hoop direction there. EI uses the two side beams (the cross-section through a pocket),
    mu the whole cage. Interfaces: the 2 Z pocket walls and ``n_guide`` bore patches centred
    at 2 pi k / n_guide (all on the ring's centre line, where the modes are known).

    ``select`` keeps the residual flexibility of the dropped modes, so that
    ``root_stress(q, f)`` = Psi q + S_res f with S_res = sum_dropped psi_k phi_k^T / omega_k^2
    (mode acceleration, Craig & Kurdila 2006 sec. 14.5) reproduces the static stress of the
    full mode set whatever the cut (the ring's inextensional modes have a = 0, so there is
    no centrifugal residual).
    """

    def __init__(self, cfg, n_pairs: int = 10, damping_ratio: float = 0.02, n_guide: int = 8):
        c = cfg.cage
        mm = 1e-3
        Z = cfg.bearing.n_rollers
        m, I0 = cage_mass_properties(cfg)
        R = cfg.bearing.pitch_diameter_mm * mm / 2
        t = c.radial_thickness_mm * mm
        E = cfg.cage_material.E
        EI = E * (c.guide_land_width_mm * mm) * t**3 / 12.0
        mu = m / (2 * math.pi * R)
        self.mass = m
        self.center_of_mass = np.zeros(3)
        self.inertia = np.diag([I0 / 2, I0 / 2, I0])
        orders = np.repeat(np.arange(2, 2 + n_pairs), 2)
        kinds = np.tile([0, 1], n_pairs)
        self._orders, self._kinds = orders, kinds
        self._w0 = math.sqrt(EI / (mu * R**4))
        omega = self._w0 * orders * (orders**2 - 1) / np.sqrt(orders**2 + 1)
        self.frequencies_hz = omega / (2 * math.pi)
        self.n_modes = orders.size
        self.modal_stiffness = omega**2
        self.modal_damping = 2 * damping_ratio * omega
        self._amp = 1.0 / np.sqrt(mu * R * math.pi * (1 + 1.0 / orders**2))
        self._R, self._t, self._E = R, t, E
        half_w = c.pocket_width_mm * mm / 2
        ang = 2 * math.pi * np.arange(Z) / Z
        iface, angles = [], []
        for j in range(Z):
            for side, sgn in (("minus", -1), ("plus", 1)):
                iface.append(names.pocket_wall(j, side))
                angles.append(ang[j] + sgn * half_w / R)
        for k in range(n_guide):
            iface.append(names.guide_patch(k))
            angles.append(2 * math.pi * k / n_guide)
        angles = np.array(angles)
        self.interface_names = iface
        self.interface_positions = np.column_stack(
            (R * np.cos(angles), R * np.sin(angles), np.zeros(angles.size))
        )
        self._iface_angles = angles
        self.interface_modes = self._modes_at(angles)
        crack = cfg.cracks[0] if cfg.cracks else None
        pocket = crack.pocket if crack else 0
        side = -1 if (crack is None or crack.corner % 2 == 0) else 1
        self.root_angles = np.array([ang[pocket] + side * half_w / R])
        th = self.root_angles[0]
        self.crack_normal = np.array([-math.sin(th), math.cos(th), 0.0])  # hoop direction
        self.root_element_ids = np.arange(self.root_angles.size)
        self.root_front_mask = np.ones(self.root_angles.size, dtype=bool)  # the one corner
        # no matrix form of the residual (``root_stress`` evaluates it), no centrifugal
        # stress known (the inextensional modes have a = 0), no recovery nodes (no mesh)
        self.root_stress_residual = None
        self.root_stress_centrifugal_residual = None
        self.root_stress_centrifugal = None
        self.recovery_nodes = np.zeros(0, dtype=np.int64)
        # residual (dropped) modes: none until select()
        self._res = None

    @property
    def guide_patch_index(self) -> np.ndarray:
        """(g,) rows of ``guide_0``, ``guide_1``, ... in ``interface_names``."""
        idx, k = [], 0
        while names.guide_patch(k) in self.interface_names:
            idx.append(self.interface_names.index(names.guide_patch(k)))
            k += 1
        return np.asarray(idx, dtype=np.int64)

    def recover_displacement(self, q, nodes=None, interface_forces=None, omega=0.0) -> np.ndarray:
        """(0, 3): the ring has no recovery nodes (no mesh); ``nodes`` must be empty."""
        if nodes is not None and np.size(nodes):
            raise ConfigError("nodes", np.ravel(nodes)[:5].tolist(), "the ring has no mesh nodes")
        return np.zeros((0, 3) + np.shape(q)[1:])

    def recovery_operator(self, dtype=np.float64) -> np.ndarray:
        """(0, n + 3r + 1): no recovery nodes."""
        return np.zeros((0, self.n_modes + 3 * len(self.interface_names) + 1), dtype=dtype)

    def _modes_at(self, theta: np.ndarray, orders=None, kinds=None, amp=None) -> np.ndarray:
        n = self._orders if orders is None else orders
        k = self._kinds if kinds is None else kinds
        A = self._amp if amp is None else amp
        phase = np.where(k == 0, 0.0, -math.pi / 2)  # sin n theta = cos(n theta - pi/2)
        arg = n[None, :] * theta[:, None] + phase[None, :]
        ur = A * np.cos(arg)
        ut = -(A / n) * np.sin(arg)
        c, s = np.cos(theta)[:, None], np.sin(theta)[:, None]
        out = np.zeros((theta.size, 3, n.size))
        out[:, 0, :] = ur * c - ut * s
        out[:, 1, :] = ur * s + ut * c
        return out

    def planar_invariants(self) -> dict:
        n = self.n_modes
        G = np.zeros((n, n))
        for i in range(n - 1):
            if (
                self._orders[i] == self._orders[i + 1]
                and self._kinds[i] == 0
                and self._kinds[i + 1] == 1
            ):
                order = self._orders[i]
                g = 2 * order / (order**2 + 1)
                G[i, i + 1], G[i + 1, i] = g, -g
        return {"a": np.zeros(n), "P": np.eye(n), "G": G, "c": np.zeros(n)}

    def _hoop_stress_modes(self, orders, kinds, amp) -> np.ndarray:
        """(k_root, n) hoop bending stress [Pa] per unit modal coordinate."""
        phase = np.where(kinds == 0, 0.0, -math.pi / 2)
        th = self.root_angles
        dk = (orders**2 - 1) * amp * np.cos(orders[None, :] * th[:, None] + phase[None, :])
        return self._E * 0.5 * self._t * dk / self._R**2

    def _voigt(self, sig: np.ndarray) -> np.ndarray:
        th = self.root_angles
        out = np.zeros((th.size, 6))
        s, c = np.sin(th), np.cos(th)
        out[:, 0], out[:, 1], out[:, 5] = sig * s**2, sig * c**2, -sig * s * c
        return out

    @property
    def root_stress_modes(self) -> np.ndarray:
        """(k, 6, n) Psi: the Voigt stress of each mode at the root."""
        h = self._hoop_stress_modes(self._orders, self._kinds, self._amp)
        return np.stack([self._voigt(h[:, k]) for k in range(self.n_modes)], axis=-1)

    def root_stress(
        self,
        q: np.ndarray,
        interface_forces: np.ndarray | None = None,
        omega: float = 0.0,
    ) -> np.ndarray:
        """(k, 6) stress [Pa] at the crack-root element(s), Voigt (xx, yy, zz, yz, xz, xy):
        Psi q + S_res f (the dropped modes' quasi-static response to the interface forces)."""
        sig = self._hoop_stress_modes(self._orders, self._kinds, self._amp) @ np.asarray(q)
        if interface_forces is not None and self._res is not None:
            o, k, a = self._res
            w2 = self._stiffness_of(o)
            phi = self._modes_at(self._iface_angles, o, k, a)  # (r, 3, m)
            qs = np.einsum("rcm,rc->m", phi, np.asarray(interface_forces, dtype=float)) / w2
            sig = sig + self._hoop_stress_modes(o, k, a) @ qs
        return self._voigt(sig)

    def _stiffness_of(self, orders) -> np.ndarray:
        w = self._w0 * orders * (orders**2 - 1) / np.sqrt(orders**2 + 1)
        return w**2

    def select(self, max_hz: float | None = None, count: int | None = None) -> SyntheticRingCage:
        keep = np.arange(self.n_modes)
        if max_hz is not None:
            keep = keep[self.frequencies_hz[keep] <= max_hz]
        if count is not None:
            keep = keep[:count]
        drop = np.setdiff1d(np.arange(self.n_modes), keep)
        new = copy.copy(self)
        for name in (
            "frequencies_hz",
            "modal_stiffness",
            "modal_damping",
            "_orders",
            "_kinds",
            "_amp",
        ):
            setattr(new, name, getattr(self, name)[keep])
        if drop.size:
            res = (self._orders[drop], self._kinds[drop], self._amp[drop])
            if self._res is not None:
                res = tuple(np.concatenate((a, b)) for a, b in zip(self._res, res, strict=True))
            new._res = res
        new.interface_modes = self.interface_modes[:, :, keep]
        new.n_modes = keep.size
        return new


# -------------------------------------------------------------- a two-mode hand-number cage
class TwoModeCage:
    """Two elastic modes, three interfaces, one root element, no residual until ``select``:
    sigma = Psi q, and a static load f gives q_s,k = phi_k . f / omega_k^2 (hand numbers).

    Interfaces ``pocket_0_wall_minus`` / ``_plus`` at (40, -+4, 0) mm and ``guide_0`` at
    (43, 0, 0) mm; omega^2 = (4, 25); mode 0 moves the minus wall 2 m/q in y, mode 1 the plus
    wall 5 m/q in y, both move ``guide_0`` 1 m/q in x; Psi_xx = (100, 1000) Pa/q at the root,
    crack normal x. Mass properties are unit placeholders and the planar invariants the
    mean-axis in-plane ones (a = c = 0, P = I, G = 0): a cage for statics, not for the dynamics.
    ``select`` moves the dropped modes into S_res = sum psi_k phi_k^T / omega_k^2 (mode
    acceleration), so that the static stress stays exact.
    """

    def __init__(self):
        self.mass = 1.0
        self.center_of_mass = np.zeros(3)
        self.inertia = np.eye(3)
        self.interface_names = ["pocket_0_wall_minus", "pocket_0_wall_plus", "guide_0"]
        self.interface_positions = np.array(
            [[0.04, -0.004, 0.0], [0.04, 0.004, 0.0], [0.043, 0.0, 0.0]]
        )
        self.modal_stiffness = np.array([4.0, 25.0])
        self.frequencies_hz = np.sqrt(self.modal_stiffness) / (2 * math.pi)
        self.modal_damping = np.zeros(2)
        m = np.zeros((3, 3, 2))
        m[0, 1, 0] = 2.0  # mode 0: wall_minus moves 2 m/q in y
        m[1, 1, 1] = 5.0  # mode 1: wall_plus moves 5 m/q in y
        m[2, 0, :] = [1.0, 1.0]
        self.interface_modes = m
        self.root_element_ids = np.array([0])
        self.root_front_mask = np.array([True])
        self.root_stress_modes = np.zeros((1, 6, 2))
        self.root_stress_modes[0, 0] = [100.0, 1000.0]  # sigma_xx per unit q
        self.crack_normal = np.array([1.0, 0.0, 0.0])
        self.root_stress_residual = None  # none until select() drops a mode
        self.root_stress_centrifugal_residual = None
        self.root_stress_centrifugal = None  # not known
        self.recovery_nodes = np.zeros(0, dtype=np.int64)

    @property
    def n_modes(self) -> int:
        return int(self.modal_stiffness.size)

    @property
    def guide_patch_index(self) -> np.ndarray:
        return np.array([2])

    def planar_invariants(self) -> dict[str, np.ndarray]:
        n = self.n_modes
        return {"a": np.zeros(n), "P": np.eye(n), "G": np.zeros((n, n)), "c": np.zeros(n)}

    def root_stress(self, q, interface_forces=None, omega=0.0) -> np.ndarray:
        sig = self.root_stress_modes @ np.asarray(q, dtype=float)
        if interface_forces is not None and self.root_stress_residual is not None:
            f = np.asarray(interface_forces, dtype=float)
            sig = sig + np.einsum("ecpd,pd->ec", self.root_stress_residual, f)
        return sig

    def recover_displacement(self, q, nodes=None, interface_forces=None, omega=0.0) -> np.ndarray:
        if nodes is not None and np.size(nodes):
            raise ConfigError("nodes", np.ravel(nodes)[:5].tolist(), "the cage has no mesh nodes")
        return np.zeros((0, 3) + np.shape(q)[1:])

    def recovery_operator(self, dtype=np.float64) -> np.ndarray:
        return np.zeros((0, self.n_modes + 3 * len(self.interface_names) + 1), dtype=dtype)

    def select(self, max_hz: float | None = None, count: int | None = None) -> TwoModeCage:
        keep = np.arange(self.n_modes)
        if max_hz is not None:
            keep = keep[self.frequencies_hz[keep] <= max_hz]
        if count is not None:
            keep = keep[:count]
        drop = np.setdiff1d(np.arange(self.n_modes), keep)
        new = copy.copy(self)
        res = np.einsum(
            "eck,pdk->ecpd",
            self.root_stress_modes[..., drop] / self.modal_stiffness[drop],
            self.interface_modes[..., drop],
        )
        if self.root_stress_residual is not None:
            res = res + self.root_stress_residual
        new.root_stress_residual = res
        new.root_stress_centrifugal_residual = np.zeros(res.shape[:2])
        for name in ("modal_stiffness", "frequencies_hz", "modal_damping"):
            setattr(new, name, getattr(self, name)[keep])
        new.interface_modes = self.interface_modes[..., keep]
        new.root_stress_modes = self.root_stress_modes[..., keep]
        return new


# ------------------------------------------------------------- a structured tetrahedral cage


def synthetic_cage(
    n_pockets: int = 6,
    r_in: float = 39.2e-3,
    r_out: float = 43.26e-3,
    width: float = 13.26e-3,
    pocket_length: float = 8.56e-3,
    n_radial: int = 2,
    cells_per_pitch: int = 6,
    pocket_cells: int = 4,
    n_side: int = 1,
    n_pocket_z: int = 4,
    n_ring_theta: int = 48,
    notch: bool = True,
) -> Mesh:
    """A structured tetrahedral cage (ring with radial-walled pockets) with the mesher's set names.

    A grid in (r, theta, z), hexahedra split into six Kuhn tetrahedra (a conforming split),
    the cells of each pocket removed. Pocket j is centred at 2*pi*j/Z. Sets follow
    ``workbench.mesh.model``: "guide", "outer", "pocket_{j}_wall_minus/plus",
    "pocket_{j}_end_minus/plus"; with ``notch=True`` a fake notch root along the radial edge
    of pocket 0's corner 0 ("crack_0_root", "crack_0_faces" and a ``CrackFront``) so that
    crack-root recovery can be exercised without a real crack.
    """
    if n_pockets:
        nt = cells_per_pitch * n_pockets
        zs = np.concatenate(
            [
                np.linspace(-width / 2, -pocket_length / 2, n_side + 1),
                np.linspace(-pocket_length / 2, pocket_length / 2, n_pocket_z + 1)[1:],
                np.linspace(pocket_length / 2, width / 2, n_side + 1)[1:],
            ]
        )
    else:
        nt = n_ring_theta
        zs = np.linspace(-width / 2, width / 2, 2 * n_side + n_pocket_z + 1)
    rs = np.linspace(r_in, r_out, n_radial + 1)
    nr, nz = len(rs), len(zs)
    dtheta = 2 * np.pi / nt
    half = pocket_cells // 2

    def nid(ir, it, iz):
        return (ir * nt + (it % nt)) * nz + iz

    ir, it, iz = np.meshgrid(np.arange(nr), np.arange(nt), np.arange(nz), indexing="ij")
    th = it * dtheta
    pts = np.stack([rs[ir] * np.cos(th), rs[ir] * np.sin(th), zs[iz]], axis=-1).reshape(-1, 3)

    def in_pocket(ct, cz):  # cell (theta index ct, z index cz)
        if not n_pockets:
            return False
        rel = (ct + half) % cells_per_pitch
        return rel < pocket_cells and n_side <= cz < n_side + n_pocket_z

    tets = []
    for a, b, c in itertools.product(range(nr - 1), range(nt), range(nz - 1)):
        if in_pocket(b, c):
            continue
        v = {
            bits: nid(a + bits[0], b + bits[1], c + bits[2])
            for bits in itertools.product((0, 1), repeat=3)
        }
        for perm in itertools.permutations(range(3)):
            cur = [0, 0, 0]
            chain = [v[tuple(cur)]]
            for axis in perm:
                cur[axis] = 1
                chain.append(v[tuple(cur)])
            tets.append(chain)
    tets = np.array(tets, dtype=np.int64)
    used = np.unique(tets)
    remap = -np.ones(len(pts), dtype=np.int64)
    remap[used] = np.arange(len(used))
    ijk = np.stack([g.ravel() for g in (ir, it, iz)], axis=1)[used]
    pts, tets = pts[used], remap[tets]
    p = pts[tets]
    det = np.einsum("ij,ij->i", np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), p[:, 3] - p[:, 0])
    tets[det < 0] = tets[det < 0][:, [0, 2, 1, 3]]

    faces = np.concatenate(
        [tets[:, [0, 1, 2]], tets[:, [0, 1, 3]], tets[:, [0, 2, 3]], tets[:, [1, 2, 3]]]
    )
    key = np.sort(faces, axis=1)
    _, idx, cnt = np.unique(key, axis=0, return_index=True, return_counts=True)
    bnd = faces[idx[cnt == 1]]
    fi = ijk[bnd]  # (f, 3 nodes, 3 indices)
    facet_sets: dict[str, list] = {}

    def add(name, mask):
        facet_sets[name] = bnd[mask]

    same = lambda k: np.all(fi[:, :, k] == fi[:, :1, k], axis=1)  # noqa: E731
    add("guide", same(0) & (fi[:, 0, 0] == 0))
    add("outer", same(0) & (fi[:, 0, 0] == nr - 1))
    add("end_minus", same(2) & (fi[:, 0, 2] == 0))
    add("end_plus", same(2) & (fi[:, 0, 2] == nz - 1))
    for j in range(n_pockets):
        t_minus = (cells_per_pitch * j - half) % nt
        t_plus = (cells_per_pitch * j - half + pocket_cells) % nt
        zin = (fi[:, :, 2] >= n_side).all(axis=1) & (fi[:, :, 2] <= n_side + n_pocket_z).all(axis=1)
        add(names.pocket_wall(j, "minus"), same(1) & (fi[:, 0, 1] == t_minus) & zin)
        add(names.pocket_wall(j, "plus"), same(1) & (fi[:, 0, 1] == t_plus) & zin)
        rel = (fi[:, :, 1] - t_minus) % nt
        tin = (rel <= pocket_cells).all(axis=1)
        add(names.pocket_end(j, "minus"), same(2) & (fi[:, 0, 2] == n_side) & tin)
        add(names.pocket_end(j, "plus"), same(2) & (fi[:, 0, 2] == n_side + n_pocket_z) & tin)
    node_sets = {k: np.unique(v) for k, v in facet_sets.items()}
    fronts = []
    if notch and n_pockets:
        t0 = (-half) % nt
        line = np.flatnonzero((ijk[:, 1] == t0) & (ijk[:, 2] == n_side))
        line = line[np.argsort(ijk[line, 0])]
        node_sets["crack_0_root"] = line
        node_sets["crack_0_faces"] = np.flatnonzero(
            (np.abs(ijk[:, 1] - t0) <= 1) & (np.abs(ijk[:, 2] - n_side) <= 1)
        )
        P = pts[line]
        e3 = np.tile((P[-1] - P[0]) / np.linalg.norm(P[-1] - P[0]), (len(line), 1))
        e1 = np.tile([0.0, 0.0, -1.0], (len(line), 1))
        fronts.append(CrackFront(line, P, e1, np.cross(e3, e1), e3, sharp=False, width=0.0))
    return Mesh(
        pts, tets, node_sets, facet_sets, fronts, {"hash": "synthetic", "kind": "synthetic_cage"}
    )
