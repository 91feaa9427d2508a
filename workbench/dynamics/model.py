"""Planar rigid-flexible dynamic model of a cylindrical roller bearing (N1013).

Bodies (all in the radial x-y plane; the paper's y-z plane is our x-y):

* inner ring: centre (x_i, y_i), rotation prescribed by the operating speed;
* outer ring: centre (x_o, y_o) on an equivalent support spring and damper;
* Z rollers: centre in polar form (r_j, phi_j) about the bearing axis, spin psi_j;
* cage: frame origin R_c = (x_c, y_c) at its centre of mass, frame angle theta_c,
  plus modal coordinates q of its elastic deformation (floating frame,
  mean-axis conditions; n = 0 is the rigid cage). See ``flexible.py``.

The equations of motion (derivation in docs/theory/dynamics.md):

roller j (Lagrange in polar coordinates; Harris & Kotzalas 2007 Vol. 2 ch. 8,
Gupta 1984 ch. 2)::

    m (r'' - r phi'^2)          = F_r          (centrifugal term r phi'^2)
    m (r phi'' + 2 r' phi')     = F_phi        (Coriolis term 2 r' phi')
    J psi''                     = M_z          (spin, absolute angular velocity)

inner / outer ring::

    m_i x_i'' = sum(-Q_i n_i - T_i t_i) - F_guide + F_load + m_i g
    m_o x_o'' = sum( Q_o n_o - T_o t_o) - k_s x_o - c_s x_o' + m_o g

cage (``flexible.CageBody.accelerations``)::

    m_c R_c''                        = F_c
    I(q) theta'' - (G q).q''         = M_c - 2 theta' (a + P q).q'
    q'' - theta'' G q - 2 theta' G q' - theta'^2 (a + P q) + D q' + K q = Phi^T F

Forces come from the laws in ``workbench.dynamics.laws`` (Hertz line contact
with damping, stepped Coulomb traction, short-bearing guidance, oil-air drag).

Sign conventions: angles positive counter-clockwise about +z; the inner ring
turns at +omega_i; the radial load pushes the inner ring towards -y by default
(load zone at phi = -90 deg).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from workbench.dynamics.equilibrium import QuasiStaticStart
from workbench.dynamics.flexible import CageBody, rigid_cage_body
from workbench.dynamics.invariants import ModelInvariants
from workbench.dynamics.laws.drag import cage_drag_torque, roller_drag, roller_spin_drag_torque
from workbench.dynamics.laws.guidance import (
    guide_patch_forces,
    land_contact_force,
    land_contact_friction,
    share_to_patches,
    short_bearing_guide,
)
from workbench.dynamics.parameters import (
    RPM,
    ContactLaws,
    DynamicsParameters,
    basic_static_load_rating_cylindrical,
    dynamics_parameters,
)
from workbench.dynamics.state import StateLayout
from workbench.dynamics.tolerances import ModelStructure

__all__ = ["RPM", "BearingModel", "basic_static_load_rating_cylindrical"]


@dataclass
class BearingModel(ModelStructure, QuasiStaticStart, ModelInvariants):
    """The assembled N1013 model: geometry and masses (SI), laws, the cage body, the state layout."""

    n_rollers: int
    roller_diameter: float
    roller_length: float
    pitch_radius: float
    inner_race_radius: float
    outer_race_radius: float
    clearance: float  # diametral Pd (m)
    pocket_clearance: float  # Cp (m), per side at the pitch circle
    roller_mass: float
    roller_inertia: float
    inner_mass: float
    outer_mass: float
    support_stiffness: float
    support_damping: float
    load: np.ndarray  # (2,) N on the inner ring
    inner_speed: float  # rad/s (after the ramp)
    outer_speed: float = 0.0
    speed_ramp_s: float = 0.0
    gravity: np.ndarray = field(default_factory=lambda: np.zeros(2))
    laws: ContactLaws | None = None
    cage: CageBody | None = None
    static_capacity: float = math.inf

    def __post_init__(self):
        self.layout = StateLayout(self.n_rollers, self.cage.n_modes if self.cage else 0)
        self.pocket_angles = 2.0 * math.pi * np.arange(self.n_rollers) / self.n_rollers
        self.freeze_modes = False
        # numba kernels for rhs/jac (compiled.py); False: the numpy reference ``evaluate``
        self.use_compiled = True
        self.refresh()

    def refresh(self) -> None:
        """Recompute the cached slices and per-contact constants (call after changing laws or geometry)."""
        lay = self.layout
        self._slices = {}
        for g in ("inner", "outer", "cage", "modal", "radius", "orbit", "spin"):
            self._slices["p_" + g] = lay.pos(g)
            self._slices["v_" + g] = lay.vel(g)
        L = self.laws
        self._Ri_eff = self.inner_race_radius - 0.25 * self.clearance
        self._Ro_eff = self.outer_race_radius + 0.25 * self.clearance
        self._K4 = np.array([L.K_inner, L.K_outer, L.K_pocket, L.K_pocket])[:, None]
        self._c4 = np.array([L.c_race, L.c_race, L.c_pocket, L.c_pocket])[:, None]
        self.compiled = None
        if self.use_compiled:
            from workbench.dynamics.compiled import CompiledModel

            self.compiled = CompiledModel(self)

    # ---------------------------------------------------------------- construction
    @classmethod
    def from_config(cls, cfg, cage: CageBody | None = None, **overrides) -> BearingModel:
        """Build the model from a validated WorkbenchConfig: its SI parameter record
        (``parameters.dynamics_parameters``, where mm, MPa, r/min are converted) ->
        ``from_parameters``."""
        return cls.from_parameters(dynamics_parameters(cfg), cage, **overrides)

    @classmethod
    def from_parameters(
        cls, params: DynamicsParameters, cage: CageBody | None = None, **overrides
    ) -> BearingModel:
        """Build the model from the SI parameter record; ``cage``: a flexible cage body
        (default: the rigid cage of ``params.cage``); ``overrides``: model fields to replace."""
        p = params.cage
        cage_body = (
            cage
            if cage is not None
            else rigid_cage_body(
                p.n_pockets, p.pitch_radius, p.pocket_half_width, p.pocket_walls, p.mass, p.inertia
            )
        )
        kw = dict(params.model_fields(), cage=cage_body)
        kw.update(overrides)
        return cls(**kw)

    # ---------------------------------------------------------------- kinematics
    def inner_omega(self, t: float) -> float:
        """Prescribed inner-ring speed [rad/s]: linear ramp from 0 over ``speed_ramp_s``, then constant."""
        if self.speed_ramp_s > 0.0 and t < self.speed_ramp_s:
            return self.inner_speed * max(t, 0.0) / self.speed_ramp_s
        return self.inner_speed

    @property
    def epicyclic_ratio(self) -> float:
        """Cage / inner-ring speed under pure rolling, (1 - Dw/dm)/2 (Harris & Kotzalas 2007 Vol. 1 ch. 9)."""
        return 0.5 * (1.0 - self.roller_diameter / (2.0 * self.pitch_radius))

    # ---------------------------------------------------------------- forces
    def _terms(self, t: float, y: np.ndarray, traction: bool | None = None) -> dict:
        """All roller contacts at once, per roller (vectorised over the 4 x Z contacts).

        Contact rows: 0 roller-inner race, 1 roller-outer race, 2 pocket +theta wall,
        3 pocket -theta wall. Deflections (m), positive in contact:

        * inner: delta = R_i + Dw/2 - Pd/4 - |p - O_i|; outer: delta = |p - O_o| + Dw/2 - R_o - Pd/4
          (the diametral clearance Pd gives Pd/2 radial play, shared equally by the races);
        * pocket walls, in the cage frame (p' = A^T (p - R_c), e = (p' - c_j).t_j the
          circumferential offset from the pocket centre line, u = Phi_wall q the wall
          displacement): delta+ = e - u+.t - Cp, delta- = -(e - u-.t) - Cp.

        Sliding speeds (m/s) for the traction: race surface minus roller surface speed at
        the contact along its tangent t = e_z x n (races), roller surface relative to the
        wall along n_j (pocket); rolling speeds ``roll`` (m/s) the mean of the two surface
        speeds, for the traction laws in the slide-roll ratio. Returns the per-roller contributions: roller accelerations
        (r'', phi'', psi''), the forces each roller exerts on the inner ring, the outer ring
        and the cage (inertial frame), its moment about the cage centre of mass and its modal
        forces, plus the contact quantities.
        """
        sl, L, cage = self._slices, self.laws, self.cage
        Z = self.n_rollers
        h = 0.5 * self.roller_diameter
        r, phi = y[sl["p_radius"]], y[sl["p_orbit"]]
        dr, dphi = y[sl["v_radius"]], y[sl["v_orbit"]]
        w = y[sl["v_spin"]]
        cphi, sphi = np.cos(phi), np.sin(phi)
        px, py = r * cphi, r * sphi
        vx = dr * cphi - r * dphi * sphi
        vy = dr * sphi + r * dphi * cphi
        Oi, dOi = y[sl["p_inner"]], y[sl["v_inner"]]
        Oo, dOo = y[sl["p_outer"]], y[sl["v_outer"]]
        cg, dcg = y[sl["p_cage"]], y[sl["v_cage"]]
        w_i, w_o, w_c = self.inner_omega(t), self.outer_speed, dcg[2]
        delta = np.empty((4, Z))
        ddelta = np.empty((4, Z))
        slip = np.empty((4, Z))
        # ---- races
        dix, diy = px - Oi[0], py - Oi[1]
        dist_i = np.sqrt(dix * dix + diy * diy)
        nix, niy = dix / dist_i, diy / dist_i
        dox, doy = px - Oo[0], py - Oo[1]
        dist_o = np.sqrt(dox * dox + doy * doy)
        nox, noy = dox / dist_o, doy / dist_o
        delta[0] = self._Ri_eff + h - dist_i
        delta[1] = dist_o + h - self._Ro_eff
        ddelta[0] = -((vx - dOi[0]) * nix + (vy - dOi[1]) * niy)
        ddelta[1] = (vx - dOo[0]) * nox + (vy - dOo[1]) * noy
        # tangents t = (-n_y, n_x)
        # surface speeds along t: race (u_race) and roller (u_roller); slip = u_race - u_roller,
        # rolling (entrainment) speed = (u_race + u_roller) / 2
        roll = np.empty((4, Z))
        u_race = (-dOi[0] * niy + dOi[1] * nix) + w_i * (dist_i - h)
        u_roller = (-vx * niy + vy * nix) - w * h
        slip[0] = u_race - u_roller
        roll[0] = 0.5 * (u_race + u_roller)
        u_race = (-dOo[0] * noy + dOo[1] * nox) + w_o * (dist_o + h)
        u_roller = (-vx * noy + vy * nox) + w * h
        slip[1] = u_race - u_roller
        roll[1] = 0.5 * (u_race + u_roller)
        # ---- pockets (cage frame)
        ct, st = math.cos(cg[2]), math.sin(cg[2])
        ax, ay = px - cg[0], py - cg[1]
        pbx, pby = ct * ax + st * ay, -st * ax + ct * ay
        bx, by = vx - dcg[0], vy - dcg[1]
        vbx = ct * bx + st * by + w_c * pby
        vby = -st * bx + ct * by - w_c * pbx
        tj = cage.pocket_t
        e = (pbx - cage.pocket_centre[:, 0]) * tj[:, 0] + (pby - cage.pocket_centre[:, 1]) * tj[
            :, 1
        ]
        # wall planes (cage frame): normal nw into the pocket, radial direction tw, offset
        nP, nM = cage.wall_normal["plus"], cage.wall_normal["minus"]
        tP, tM = cage.wall_tangent["plus"], cage.wall_tangent["minus"]
        oP, oM = cage.wall_offset["plus"], cage.wall_offset["minus"]
        n_modes = cage.n_modes and not self.freeze_modes
        if n_modes:
            q, dq = y[sl["p_modal"]], y[sl["v_modal"]]
            Pp, Pm = cage.wall_modes["plus"], cage.wall_modes["minus"]
            up, um, dup, dum = Pp @ q, Pm @ q, Pp @ dq, Pm @ dq
            un_p = np.einsum("ij,ij->i", up, nP)
            un_m = np.einsum("ij,ij->i", um, nM)
            dun_p = np.einsum("ij,ij->i", dup, nP)
            dun_m = np.einsum("ij,ij->i", dum, nM)
            dut_p = np.einsum("ij,ij->i", dup, tP)
            dut_m = np.einsum("ij,ij->i", dum, tM)
        else:
            un_p = un_m = dun_p = dun_m = dut_p = dut_m = 0.0
        # delta = h - (distance of the roller centre from the displaced wall plane)
        delta[2] = h - (pbx * nP[:, 0] + pby * nP[:, 1] - oP) + un_p
        delta[3] = h - (pbx * nM[:, 0] + pby * nM[:, 1] - oM) + un_m
        ddelta[2] = -(vbx * nP[:, 0] + vby * nP[:, 1]) + dun_p
        ddelta[3] = -(vbx * nM[:, 0] + vby * nM[:, 1]) + dun_m
        wrel = (w - w_c) * h
        # roller surface speed along the wall minus the wall's (modal) speed; rolling speed
        # is their mean
        u_roller = (vbx * tP[:, 0] + vby * tP[:, 1]) - wrel
        slip[2] = u_roller - dut_p
        roll[2] = 0.5 * (u_roller + dut_p)
        u_roller = (vbx * tM[:, 0] + vby * tM[:, 1]) + wrel
        slip[3] = u_roller - dut_m
        roll[3] = 0.5 * (u_roller + dut_m)
        # ---- laws, all 4 Z contacts in one call
        Q = L.normal_force(delta, ddelta, self._K4, self._c4)
        use_traction = L.traction if traction is None else traction
        if use_traction:
            mu = L.friction(slip, roll)
            if not L.pocket_friction:
                mu[2:] = 0.0
            T = mu * Q
        else:
            T = np.zeros_like(Q)
        # ---- forces on the roller
        # inner: +Q n_i + T t_i, moment -h T; outer: -Q n_o + T t_o, moment +h T
        Fix = Q[0] * nix - T[0] * niy
        Fiy = Q[0] * niy + T[0] * nix
        Fox = -Q[1] * nox - T[1] * noy
        Foy = -Q[1] * noy + T[1] * nox
        # pocket walls on the roller, cage frame: f = Q nw - T tw (contact point p' - h nw)
        f2x, f2y = Q[2] * nP[:, 0] - T[2] * tP[:, 0], Q[2] * nP[:, 1] - T[2] * tP[:, 1]
        f3x, f3y = Q[3] * nM[:, 0] - T[3] * tM[:, 0], Q[3] * nM[:, 1] - T[3] * tM[:, 1]
        fbx, fby = f2x + f3x, f2y + f3y
        fpx, fpy = ct * fbx - st * fby, st * fbx + ct * fby
        Mz = h * (T[1] - T[0] + T[2] - T[3])
        # moment of the reactions on the cage about its centre of mass
        Mc = -(
            (pbx - h * nP[:, 0]) * f2y
            - (pby - h * nP[:, 1]) * f2x
            + (pbx - h * nM[:, 0]) * f3y
            - (pby - h * nM[:, 1]) * f3x
        )
        # forces of the rollers on the pocket walls (cage frame): minus those on the rollers
        wall_plus = -np.column_stack((f2x, f2y))
        wall_minus = -np.column_stack((f3x, f3y))
        Qq = None
        if n_modes:
            Qq = np.einsum("ijk,ij->ik", Pp, wall_plus) + np.einsum("ijk,ij->ik", Pm, wall_minus)
        m = self.roller_mass
        Fx = Fix + Fox + fpx + m * self.gravity[0]
        Fy = Fiy + Foy + fpy + m * self.gravity[1]
        Fr = Fx * cphi + Fy * sphi
        Fphi = -Fx * sphi + Fy * cphi
        if L.drag:
            # oil-air drag against the orbital motion, F = 0.5 Cd rho V^2 Dw l (paper sec. 2.2.4),
            # and the viscous spin torque with the pocket clearance as shear gap (laws.drag)
            V = r * dphi
            Fphi = Fphi - roller_drag(
                V, L.drag_cd, L.drag_density, self.roller_diameter * self.roller_length
            )
            Mz = Mz - roller_spin_drag_torque(
                w - w_c,
                L.eta_mixture,
                self.roller_diameter,
                self.roller_length,
                self.pocket_clearance,
            )
        return dict(
            acc_r=Fr / m + r * dphi**2,
            acc_phi=(Fphi / m - 2.0 * dr * dphi) / r,
            acc_spin=Mz / self.roller_inertia,
            on_inner=np.column_stack((-Fix, -Fiy)),
            on_outer=np.column_stack((-Fox, -Foy)),
            on_cage=np.column_stack((-fpx, -fpy)),
            cage_moment=Mc,
            modal=Qq,
            wall_plus=wall_plus,
            wall_minus=wall_minus,
            Q=Q,
            T=T,
            delta=delta,
            slip=slip,
            roll=roll,
            offset=e,
        )

    def _guide(self, t, y):
        """Force of the inner-ring lands' film on the cage, its drag torque, and its patch loads.

        The cage bore and each land form a short journal bearing (Yang et al. 2025,
        sec. 2.2.3): ``laws.guidance.short_bearing_guide`` with the cage as the guided
        member, e = R_c - O_i, the whirl and squeeze terms included, summed over the
        ``n_lands`` lands (the force scales with the land width cubed, so two lands of
        2.35 mm carry 1/4 of one of 4.7 mm). Beyond eps_max the film is frozen and the bore
        bears on the lands (``dynamics.guide_contact``: a Hertz line contact with Coulomb
        friction at the contact point, or the former linear penalty; ramped damping). The drag torque is the guide film's
        Couette shear (``laws.drag.cage_drag_torque``) over the total land width. The inner
        ring receives the reaction -F. For a flexible cage with bore patches the same film is
        distributed over the patches (``laws.guidance.guide_patch_forces``, cage frame), so
        that it loads the modes. Returns (F (2,), M, patch forces (G, 2) or None).
        """
        lay, L = self.layout, self.laws
        Oi, Rc = y[lay.pos("inner")], y[lay.pos("cage")][:2]
        dOi, dRc = y[lay.vel("inner")], y[lay.vel("cage")][:2]
        theta_c, w_c = y[lay.pos("cage")][2], y[lay.vel("cage")][2]
        w_i = self.inner_omega(t)
        C = L.guide_clearance
        M = 0.0
        if L.cage_drag and L.eta > 0.0:
            area = 2.0 * math.pi * (L.guide_radius + C) * L.guide_width * L.n_lands
            M = float(cage_drag_torque(w_c, w_i, L.eta, area, 2.0 * (L.guide_radius + C), C))
        ex, ey = Rc[0] - Oi[0], Rc[1] - Oi[1]
        vx, vy = dRc[0] - dOi[0], dRc[1] - dOi[1]
        e = math.sqrt(ex * ex + ey * ey + (1e-9 * C) ** 2)
        erx, ery = ex / e, ey / e
        e_dot = (ex * vx + ey * vy) / e
        psi_dot = (ex * vy - ey * vx) / (e * e)
        w_eff = w_i + w_c - 2.0 * psi_dot
        Q = land_contact_force(
            e - L.guide_eps_max * C, e_dot, L.K_guide, L.guide_exponent, L.c_guide, L.damping_ramp_m
        )
        closed_r = -Q
        # friction at the contact point (angle psi + pi): +e_theta there is -e_t at psi
        friction = land_contact_friction(Q, L.mu_guide, w_i, w_c, L.guide_radius + C, L.v_s)
        M += friction * (L.guide_radius + C)
        Fr, Ft = closed_r, 0.0
        if L.eta > 0.0:
            Fh_r, Fh_t = short_bearing_guide(
                e, e_dot, w_eff, L.eta, L.guide_width, C, L.guide_radius, L.guide_eps_max
            )
            Fr += L.n_lands * float(Fh_r)
            Ft += L.n_lands * float(Fh_t)
        F = np.array([Fr * erx - Ft * ery, Fr * ery + Ft * erx])
        # the land friction on the cage, -friction e_t (see above), kept apart for the patches
        F_fric = np.array([friction * ery, -friction * erx])
        patches = None
        cage = self.cage
        if cage.n_guide_patches and cage.n_modes and not self.freeze_modes:
            P = L.n_lands * L.eta * L.guide_radius * L.guide_width**3 / (2.0 * C * C)
            patches = np.zeros((cage.n_guide_patches, 2))
            guide_patch_forces(
                F[0],
                F[1],
                math.atan2(ey, ex),
                min(e / C, L.guide_eps_max),
                e_dot / C,
                w_eff,
                P,
                closed_r,
                theta_c,
                cage.guide_angles,
                patches,
            )
            if friction != 0.0:
                share_to_patches(
                    math.atan2(ey, ex) + math.pi - theta_c,
                    math.cos(theta_c) * F_fric[0] + math.sin(theta_c) * F_fric[1],
                    -math.sin(theta_c) * F_fric[0] + math.cos(theta_c) * F_fric[1],
                    cage.guide_angles,
                    patches,
                )
        return F + F_fric, M, patches

    # ---------------------------------------------------------------- right-hand side
    def roller_kinematics(self, y):
        """Roller centres p (Z,2), velocities v (Z,2), r, phi, dr, dphi and the unit vectors e_r, e_phi."""
        lay = self.layout
        r, phi = y[lay.pos("radius")], y[lay.pos("orbit")]
        dr, dphi = y[lay.vel("radius")], y[lay.vel("orbit")]
        c, s = np.cos(phi), np.sin(phi)
        er = np.column_stack((c, s))
        ephi = np.column_stack((-s, c))
        p = r[:, None] * er
        v = dr[:, None] * er + (r * dphi)[:, None] * ephi
        return p, v, r, phi, dr, dphi, er, ephi

    def evaluate(self, t: float, y: np.ndarray, details: bool = False):
        """dy/dt, and with ``details=True`` also a dict of every contact quantity."""
        sl = self._slices
        terms = self._terms(t, y)
        Fg, Mdrag, guide_patches = self._guide(t, y)
        dy = np.empty_like(y)
        m_ = self.layout.n_coordinates
        dy[:m_] = y[m_:]
        dy[sl["v_radius"]] = terms["acc_r"]
        dy[sl["v_orbit"]] = terms["acc_phi"]
        dy[sl["v_spin"]] = terms["acc_spin"]
        Fi = terms["on_inner"].sum(axis=0) - Fg + self.load + self.inner_mass * self.gravity
        dy[sl["v_inner"]] = Fi / self.inner_mass
        xo, dxo = y[sl["p_outer"]], y[sl["v_outer"]]
        Fo = (
            terms["on_outer"].sum(axis=0) - self.support_stiffness * xo - self.support_damping * dxo
        )
        dy[sl["v_outer"]] = Fo / self.outer_mass + self.gravity
        Fc = terms["on_cage"].sum(axis=0) + Fg + self.cage.mass * self.gravity
        Mc = terms["cage_moment"].sum() + Mdrag
        Qq = (
            terms["modal"].sum(axis=0)
            if terms["modal"] is not None
            else np.zeros(self.layout.n_modes)
        )
        if guide_patches is not None:
            Qq = Qq + np.einsum("gcn,gc->n", self.cage.guide_modes, guide_patches)
        dcg = y[sl["v_cage"]]
        acc_c, acc_q = self.cage.accelerations(
            Fc, Mc, Qq, dcg[2], y[sl["p_modal"]], y[sl["v_modal"]], frozen=self.freeze_modes
        )
        dy[sl["v_cage"]] = acc_c
        dy[sl["v_modal"]] = acc_q
        if not details:
            return dy
        Q, T, d, s = terms["Q"], terms["T"], terms["delta"], terms["slip"]
        info = dict(
            inner_Q=Q[0],
            inner_T=T[0],
            inner_delta=d[0],
            inner_slip=s[0],
            outer_Q=Q[1],
            outer_T=T[1],
            outer_delta=d[1],
            outer_slip=s[1],
            pocket_plus_Q=Q[2],
            pocket_minus_Q=Q[3],
            pocket_plus_delta=d[2],
            pocket_minus_delta=d[3],
            pocket_offset=terms["offset"],
            guide_F=Fg,
            guide_patch_forces=guide_patches,
            cage_drag_torque=Mdrag,
            terms=terms,
        )
        return dy, info

    def modal_force(self, t: float, y: np.ndarray) -> np.ndarray:
        """Phi^T F [(n,)]: the modal force of the pocket walls and the guide film at state y."""
        terms = self._terms(t, y)
        n = self.layout.n_modes
        Qq = terms["modal"].sum(axis=0) if terms["modal"] is not None else np.zeros(n)
        _, _, patches = self._guide(t, y)
        if patches is not None:
            Qq = Qq + np.einsum("gcn,gc->n", self.cage.guide_modes, patches)
        return Qq

    def interface_forces(self, t: float, y: np.ndarray) -> np.ndarray:
        """(r, 3) forces on the reduced cage's interface reference nodes [N], cage frame, in the
        order of its ``interface_names``: the rollers on the pocket walls, the film on the bore
        patches (the f of ``ReducedCage.root_stress(q, f, omega)``). Compiled when available."""
        if self.compiled is not None:
            return self.compiled.interface_forces(t, y)
        terms = self._terms(t, y)
        _, _, patches = self._guide(t, y)
        return self.cage.interface_forces(terms["wall_plus"], terms["wall_minus"], patches)

    def rhs(self, t: float, y: np.ndarray) -> np.ndarray:
        """f(t, y) of y' = f(t, y): the compiled kernel, or ``evaluate`` (``use_compiled = False``)."""
        if self.compiled is not None:
            return self.compiled.rhs(t, y)
        return self.evaluate(t, y)

    def most_loaded_contact(self, t: float, y: np.ndarray) -> str:
        """One line naming the most penetrated contact and the largest force (for error messages)."""
        try:
            _, info = self.evaluate(t, y, details=True)
        except Exception as err:  # pragma: no cover - only on a state that is already broken
            return f"contacts could not be evaluated ({err})"
        best = ("", -np.inf, 0, 0.0)
        for key in ("inner", "outer", "pocket_plus", "pocket_minus"):
            d, Q = info[f"{key}_delta"], info[f"{key}_Q"]
            j = int(np.argmax(d))
            if d[j] > best[1]:
                best = (key, d[j], j, Q[j])
        key, dmax, j, Q = best
        return f"most penetrated contact: roller {j} {key} (delta = {dmax * 1e6:.3g} um, Q = {Q:.4g} N)"
