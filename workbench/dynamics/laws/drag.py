"""Oil-air drag on the rollers and the cage.

Sources: Yang et al., Lubricants 2025, 13(1), 25, section 2.2.4
(F_D = 0.5 C_D rho V^2 A on a roller, M_lc = 0.5 A_cage tau d_c on the cage,
M_lr = 0.5 A_roller tau d on a roller); the shear stress tau of a thin film is
taken as Couette flow tau = eta * dU / h (Petroff; Hamrock, Schmid & Jacobson,
Fundamentals of Fluid Film Lubrication, 2nd ed., 2004, ch. 3).

Every force or torque here has the SIGN OF ITS VELOCITY ARGUMENT; the model
applies it against the motion (or, for the guide film, in the direction of
the land's speed relative to the cage). SI units.
"""

from __future__ import annotations

import numpy as np


def roller_drag(V, Cd: float, rho: float, area: float):
    """Drag force of the oil-air mixture on an orbiting roller, F = 0.5 Cd rho V|V| A.

    V [m/s] orbital speed of the roller relative to the mixture, Cd [-] drag
    coefficient of a cylinder in cross flow (~1 for 1e4 < Re < 2e5,
    Schlichting, Boundary-Layer Theory; Hoerner, Fluid-Dynamic Drag, 1965),
    rho [kg/m^3] mixture density, area [m^2] frontal area Dw * l.
    Returns F [N], with the sign of V (odd, C1 at V = 0).
    """
    V = np.asarray(V, dtype=float)
    k = 0.5 * Cd * rho * area
    return k * V * np.abs(V)


def cage_drag_torque(omega_cage, omega_guide, eta: float, area: float, diameter: float, gap: float):
    """Viscous torque of the guide film on the cage, M = 0.5 A tau d_c (paper, section 2.2.4).

    tau = eta (omega_guide - omega_cage) (d_c / 2) / h: Couette shear of the
    guide film of thickness h (the guide clearance) between the land and the
    cage bore of diameter d_c and area A = pi d_c L_c. M [N m] acts on the cage
    about z; it drags the cage towards the land's speed.
    Returns M [N m].
    """
    omega_cage = np.asarray(omega_cage, dtype=float)
    k = 0.5 * area * diameter * eta * (0.5 * diameter) / gap
    return k * (omega_guide - omega_cage)


def roller_spin_drag_torque(omega_spin, eta: float, diameter: float, length: float, gap: float):
    """Viscous resisting torque on a spinning roller, M = 0.5 A_roller tau Dw.

    tau = eta omega (Dw/2) / h over the roller's cylindrical surface A = pi Dw l
    with an effective shear gap h (ASSUMED: the pocket clearance). The paper
    writes the lever arm as d_m; a torque about the roller's own axis has the
    roller radius as its arm, used here. omega [rad/s] spin relative to the
    cage; returns M [N m], with the sign of omega.
    """
    omega_spin = np.asarray(omega_spin, dtype=float)
    area = np.pi * diameter * length
    k = 0.5 * area * diameter * eta * (0.5 * diameter) / gap
    return k * omega_spin
