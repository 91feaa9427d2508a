"""The cage as a body in a floating frame of reference: rigid motion plus modal deformation.

Planar floating-frame equations (Shabana, Dynamics of Multibody Systems, 4th ed.
2020, ch. 5, specialised to rotation about z; derivation in
docs/theory/dynamics.md). A material point is at r = R + A(theta) (s + Phi q),
the frame origin R is the centre of mass and the modes satisfy the mean-axis
conditions (int rho Phi dV = 0, int rho s x Phi dV = 0: the reduction's elastic
modes are mass-orthogonal to the rigid modes), so translation decouples. With
the planar inertia invariants

    I(q) = I0 + 2 a.q + q^T P q,   a_k  = int rho (s_x Phi_kx + s_y Phi_ky) dV,
                                   P_kl = int rho (Phi_kx Phi_lx + Phi_ky Phi_ly) dV,
    G_kl = int rho (Phi_k x Phi_l)_z dV  (skew),    h(q) = c - G q,
    c_l  = int rho (s x Phi_l)_z dV  (zero for mean axes),

the kinetic energy is T = 1/2 m R'^2 + 1/2 I(q) theta'^2 + theta' h.q' + 1/2 q'.q'
(mass-orthonormal modes), and Lagrange's equations give

    m R''                          = F
    I(q) theta'' + h.q''           = M - 2 theta' (a + P q).q'
    q'' + theta'' h - 2 theta' G q' - theta'^2 (a + P q) + D q' + K q = Phi^T F_body

with K = diag(omega^2), D = diag(2 zeta omega). The (theta, q) block is solved
exactly by its Schur complement. The angular momentum about the centre of mass,
H = I(q) theta' + h.q', and the energy T + 1/2 q^T K q are conserved when no
force acts and D = 0 (checked by the verification cases).

A ``CageBody`` is built either from the cage geometry (rigid, n = 0) or from a
reduced cage (``contracts.ReducedCageLike``: a ``ReducedCage`` of the reduction stage, or
the test double ``workbench.testing.SyntheticRingCage``): pocket-wall reference nodes and
their mode shapes.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from workbench.errors import ConfigError
from workbench.mesh import names


@dataclass
class CageBody:
    """Mass properties, pocket geometry and (optionally) modal data of the cage, SI, cage frame."""

    mass: float
    inertia: float  # I0 about the centre of mass, z axis (kg m^2)
    pocket_centre: np.ndarray  # (Z, 2) pocket centres in the cage frame (m)
    pocket_n: np.ndarray  # (Z, 2) outward radial unit vector of each pocket centre line
    wall_positions: dict = field(default_factory=dict)  # {"plus"/"minus": (Z, 2)}
    wall_modes: dict = field(default_factory=dict)  # {"plus"/"minus": (Z, 2, n)}
    modal_stiffness: np.ndarray = field(default_factory=lambda: np.zeros(0))
    modal_damping: np.ndarray = field(default_factory=lambda: np.zeros(0))
    a: np.ndarray = field(default_factory=lambda: np.zeros(0))
    P: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    G: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    c: np.ndarray = field(default_factory=lambda: np.zeros(0))
    reduced: object = None  # the ReducedCage it came from (for root stress recovery)
    # bore (guide) patches: centre angles in the cage frame, ascending, and their in-plane
    # reference-node mode shapes (G, 2, n); none for a rigid cage
    guide_angles: np.ndarray = field(default_factory=lambda: np.zeros(0))
    guide_modes: np.ndarray = field(default_factory=lambda: np.zeros((0, 2, 0)))
    # rows of the reduced cage's interface_names: walls {"plus"/"minus": (Z,)}, guide (G,)
    wall_index: dict = field(default_factory=dict)
    guide_index: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=int))
    n_interfaces: int = 0

    # pocket wall planes in the cage frame: unit normal pointing into the pocket, the wall's
    # outward radial direction along it, and the plane offset n.x of its points;
    # {"plus"/"minus": (Z, 2) / (Z, 2) / (Z,)}. Default: walls parallel to the centre line.
    wall_normal: dict = field(default_factory=dict)
    wall_tangent: dict = field(default_factory=dict)
    wall_offset: dict = field(default_factory=dict)

    def __post_init__(self):
        self.pocket_t = np.column_stack((-self.pocket_n[:, 1], self.pocket_n[:, 0]))
        if not self.wall_normal and self.wall_positions:
            self.set_wall_planes("parallel")

    def set_wall_planes(self, kind: str, axis: np.ndarray | None = None) -> None:
        """Wall planes from the wall reference points: ``"radial"`` (planes through the cage
        axis ``axis`` (2,) and the wall point: a milled pocket, the FE geometry's default
        ``cage.pocket_walls``) or ``"parallel"`` (planes parallel to the pocket centre line)."""
        axis = np.zeros(2) if axis is None else np.asarray(axis, dtype=float)
        for side, sgn in (("plus", 1.0), ("minus", -1.0)):
            w = np.asarray(self.wall_positions[side], dtype=float)
            if kind == "radial":
                u = w - axis
                u = u / np.linalg.norm(u, axis=1)[:, None]
                n = -sgn * np.column_stack((-u[:, 1], u[:, 0]))  # into the pocket
            elif kind == "parallel":
                n = -sgn * self.pocket_t
                u = self.pocket_n.copy()
            else:
                raise ConfigError("cage.pocket_walls", kind, "must be 'radial' or 'parallel'")
            self.wall_normal[side] = n
            self.wall_tangent[side] = u
            self.wall_offset[side] = np.einsum("ij,ij->i", w, n)

    @property
    def n_modes(self) -> int:
        return int(np.size(self.modal_stiffness))

    @property
    def n_guide_patches(self) -> int:
        return int(np.size(self.guide_angles))

    def interface_forces(self, wall_plus, wall_minus, guide=None) -> np.ndarray:
        """(r, 3) forces on the interface reference nodes [N], cage frame, in the order of the
        reduced cage's ``interface_names`` (what ``ReducedCage.root_stress`` takes).

        wall_plus / wall_minus: (Z, 2) forces of the rollers on the +/- theta walls; guide:
        (G, 2) film forces on the bore patches (ascending angle order) or None.
        """
        f = np.zeros((self.n_interfaces, 3))
        f[self.wall_index["plus"], :2] = wall_plus
        f[self.wall_index["minus"], :2] = wall_minus
        if guide is not None and self.n_guide_patches:
            f[self.guide_index, :2] = guide
        return f

    def max_wall_mode_amplitude(self) -> float:
        if not self.n_modes:
            return 0.0
        return float(
            max(np.abs(self.wall_modes["plus"]).max(), np.abs(self.wall_modes["minus"]).max())
        )

    def inertia_of(self, q: np.ndarray) -> float:
        """I(q) = I0 + 2 a.q + q^T P q  [kg m^2]."""
        if not self.n_modes:
            return self.inertia
        return self.inertia + 2.0 * self.a @ q + q @ (self.P @ q)

    def accelerations(self, F, M, Qq, omega, q, dq, frozen: bool = False):
        """(R'', theta'') and q'' from the floating-frame equations (module docstring).

        F: (2,) inertial-frame resultant force [N]; M: moment about the centre of mass [N m];
        Qq: (n,) modal forces Phi^T F_body [N m^0.5 kg^0.5 ... in mass-normalised units].
        ``frozen``: modes held at zero (q'' = 0), the rigid-cage answer.
        """
        acc = np.empty(3)
        acc[:2] = np.asarray(F) / self.mass
        n = self.n_modes
        if n == 0 or frozen:
            acc[2] = M / self.inertia
            return acc, np.zeros(n)
        Pq = self.a + self.P @ q
        h = self.c - self.G @ q
        b = (
            Qq
            - self.modal_stiffness * q
            - self.modal_damping * dq
            + 2.0 * omega * (self.G @ dq)
            + omega**2 * Pq
        )
        rhs = M - 2.0 * omega * (Pq @ dq)
        theta_dd = (rhs - h @ b) / (self.inertia_of(q) - h @ h)
        acc[2] = theta_dd
        return acc, b - theta_dd * h

    def angular_momentum(self, omega: float, q: np.ndarray, dq: np.ndarray) -> float:
        """H = I(q) theta' + h(q).q' about the centre of mass [kg m^2/s]."""
        if not self.n_modes:
            return self.inertia * omega
        return self.inertia_of(q) * omega + (self.c - self.G @ q) @ dq

    def energy(self, V: np.ndarray, omega: float, q: np.ndarray, dq: np.ndarray) -> float:
        """Kinetic + strain energy 1/2 m V^2 + 1/2 I(q) w^2 + w h.q' + 1/2 q'^2 + 1/2 q^T K q [J]."""
        e = 0.5 * self.mass * float(V @ V) + 0.5 * self.inertia_of(q) * omega**2
        if self.n_modes:
            e += (
                omega * (self.c - self.G @ q) @ dq
                + 0.5 * dq @ dq
                + 0.5 * self.modal_stiffness @ q**2
            )
        return e


def _pocket_frame(n_pockets: int, pitch_radius: float):
    ang = 2.0 * math.pi * np.arange(n_pockets) / n_pockets
    n = np.column_stack((np.cos(ang), np.sin(ang)))
    return ang, n, pitch_radius * n


def rigid_cage_body(
    n_pockets: int,
    pitch_radius: float,
    pocket_half_width: float,
    pocket_walls: str,
    mass: float,
    inertia: float,
) -> CageBody:
    """Rigid cage: pockets centred at 2 pi j / Z on the pitch circle (radius [m]), walls at
    +-``pocket_half_width`` [m] (``pocket_walls`` "radial": planes through the axis at the
    angle half_w / r, the FE geometry; "parallel": parallel to the centre line); ``mass``
    [kg] and ``inertia`` [kg m^2] about the axis (``parameters.cage_mass_properties``)."""
    r = pitch_radius
    ang, n, centre = _pocket_frame(n_pockets, r)
    t = np.column_stack((-n[:, 1], n[:, 0]))
    half_w = pocket_half_width
    if pocket_walls == "radial":  # walls at +-half_w / r from the centre line
        beta = half_w / r  # the FE wall angle (mesh.cage: width at the pitch circle)
        walls = {
            side: r * np.column_stack((np.cos(ang + sgn * beta), np.sin(ang + sgn * beta)))
            for side, sgn in (("plus", 1.0), ("minus", -1.0))
        }
    else:
        walls = {"plus": centre + half_w * t, "minus": centre - half_w * t}
    body = CageBody(
        mass=mass, inertia=inertia, pocket_centre=centre, pocket_n=n, wall_positions=walls
    )
    body.set_wall_planes(pocket_walls)
    return body


def cage_body_from_reduced(reduced, pocket_walls: str = "radial") -> CageBody:
    """CageBody of a reduced cage (``contracts.ReducedCageLike``) in its mean-axis frame.

    Pocket-wall reference nodes ``pocket_{j}_wall_minus/plus``: positions relative to the
    centre of mass, in-plane mode shapes ``interface_modes[:, :2, :]``. The planar
    invariants a, P, G, c (module docstring) are the reduced cage's
    ``planar_invariants()``: for a ``ReducedCage`` from its volume integrals (Shabana 2020
    ch. 5), a_k = modal_moment[x,x,k] + modal_moment[y,y,k], P_kl = modal_cross[x,x,k,l] +
    modal_cross[y,y,k,l], G_kl = (int rho phi_k x phi_l dV)_z, c_l =
    modal_rotation_coupling[z, l]. ``pocket_walls``: "radial" (the FE geometry) or
    "parallel" (``DynamicsParameters.cage.pocket_walls``).
    """
    iface = list(reduced.interface_names)
    pos = np.asarray(reduced.interface_positions, dtype=float)
    modes = np.asarray(reduced.interface_modes, dtype=float)
    com = np.asarray(reduced.center_of_mass, dtype=float)
    Z = sum(1 for s in iface if s.startswith("pocket_") and s.endswith("_wall_plus"))
    if Z < 3:
        raise ConfigError(
            "reduced.interface_names",
            iface[:4],
            "needs pocket_{j}_wall_minus/plus for >= 3 pockets",
        )
    walls, wmodes, windex = {}, {}, {}
    for side in ("plus", "minus"):
        idx = [iface.index(names.pocket_wall(j, side)) for j in range(Z)]
        walls[side] = pos[idx, :2] - com[:2]
        wmodes[side] = modes[idx, :2, :]
        windex[side] = np.array(idx, dtype=int)
    gidx = np.array([i for i, s in enumerate(iface) if s.startswith("guide_")], dtype=int)
    gang = np.arctan2(pos[gidx, 1] - com[1], pos[gidx, 0] - com[0]) if gidx.size else np.zeros(0)
    order = np.argsort(gang)
    gidx, gang = gidx[order], gang[order]
    centre = 0.5 * (walls["plus"] + walls["minus"])
    n = centre / np.linalg.norm(centre, axis=1)[:, None]
    inv = reduced.planar_invariants()
    inertia = np.asarray(reduced.inertia, dtype=float)
    body = CageBody(
        mass=float(reduced.mass),
        inertia=float(inertia[2, 2]),
        pocket_centre=centre,
        pocket_n=n,
        wall_positions=walls,
        wall_modes=wmodes,
        modal_stiffness=np.asarray(reduced.modal_stiffness, dtype=float),
        modal_damping=np.asarray(reduced.modal_damping, dtype=float),
        a=np.asarray(inv["a"], dtype=float),
        P=np.asarray(inv["P"], dtype=float),
        G=np.asarray(inv["G"], dtype=float),
        c=np.asarray(inv["c"], dtype=float),
        reduced=reduced,
        guide_angles=gang,
        guide_modes=modes[gidx, :2, :] if gidx.size else np.zeros((0, 2, int(reduced.n_modes))),
        wall_index=windex,
        guide_index=gidx,
        n_interfaces=len(iface),
    )
    # the FE pocket walls: radial planes through the cage axis (at -com in this frame) unless
    # the pockets are milled with parallel walls (``cage.pocket_walls``, via the parameters)
    body.set_wall_planes(pocket_walls, axis=-com[:2])
    return body
