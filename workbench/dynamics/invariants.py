"""Invariants of the bearing model: the mechanical energy and the conservative copy."""

from __future__ import annotations

import math

import numpy as np


class ModelInvariants:
    """Mixin of ``BearingModel``: the energy and the dissipation-free copy (verification)."""

    def mechanical_energy(self, t: float, y: np.ndarray) -> float:
        """Kinetic + elastic + load potential energy [J] (conserved without dissipation).

        Kinetic: rollers 1/2 m (r'^2 + r^2 phi'^2) + 1/2 J psi'^2, rings 1/2 m v^2, cage
        ``CageBody.energy``. Elastic: every Hertz contact K delta^(n+1)/(n+1), the housing
        spring 1/2 k x_o^2, the closed-film land contact k_g pen^(n+1)/(n+1). Potential of the
        constant load and gravity: -F.x.
        """
        lay, L = self.layout, self.laws
        p, v, r, phi, dr, dphi, er, ephi = self.roller_kinematics(y)
        w = y[lay.vel("spin")]
        n1 = L.exponent + 1.0
        E = float(
            np.sum(
                0.5 * self.roller_mass * (dr**2 + (r * dphi) ** 2)
                + 0.5 * self.roller_inertia * w**2
            )
        )
        vi, vo = y[lay.vel("inner")], y[lay.vel("outer")]
        E += 0.5 * self.inner_mass * vi @ vi + 0.5 * self.outer_mass * vo @ vo
        cv = y[lay.vel("cage")]
        E += self.cage.energy(cv[:2], cv[2], y[lay.pos("modal")], y[lay.vel("modal")])
        d = self._terms(t, y)["delta"]
        E += float(np.sum(self._K4 * np.maximum(d, 0.0) ** n1 / n1))
        xo, xi, xc = y[lay.pos("outer")], y[lay.pos("inner")], y[lay.pos("cage")][:2]
        E += 0.5 * self.support_stiffness * xo @ xo
        e = math.hypot(*(xc - xi))
        pen = e - L.guide_eps_max * L.guide_clearance
        if pen > 0:
            ng = L.guide_exponent + 1.0
            E += L.K_guide * pen**ng / ng
        E -= self.load @ xi
        E -= self.gravity @ (
            self.inner_mass * xi
            + self.outer_mass * xo
            + self.cage.mass * xc
            + self.roller_mass * p.sum(axis=0)
        )
        return E

    def conservative(self):
        """Copy without dissipation: no traction, contact and support damping, drag, guide film."""
        import copy

        m = copy.deepcopy(self)
        L = m.laws
        L.traction = False
        L.pocket_friction = False
        L.damping_law = "linear_ramp"
        L.c_race = L.c_pocket = L.c_guide = 0.0
        L.mu_guide = 0.0
        L.drag = False
        L.cage_drag = False
        L.eta = 0.0
        m.support_damping = 0.0
        if m.cage.n_modes:
            m.cage.modal_damping = np.zeros_like(m.cage.modal_damping)
        m.refresh()
        return m
