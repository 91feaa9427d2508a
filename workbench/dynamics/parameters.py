"""Parameters of the bearing model: ring masses, the static rating, the guide lands, the laws' set.

``ContactLaws`` holds no defaults of its own: ``BearingModel.from_config`` fills every field
from ``DynamicsOptions`` (the one source of defaults, each with its source).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from workbench.dynamics.laws.contact import (
    CONTACT_STIFFNESS,
    HERTZ_LINE_EXPONENT,
    hertz_line_contact,
    hunt_crossley_contact,
    linear_ramp_damping,
    scale_stiffness_to_materials,
)
from workbench.dynamics.laws.guidance import film_limit_eps
from workbench.dynamics.laws.traction import ROLLING_SPEED_LAWS, TRACTION_LAWS
from workbench.dynamics.quasistatic import (
    static_load_rating_c0r as basic_static_load_rating_cylindrical,
)
from workbench.errors import ConfigError

__all__ = [
    "ContactLaws",
    "basic_static_load_rating_cylindrical",
    "guide_contact_laws",
    "guide_land_layout",
    "ring_mass",
]


def ring_mass(rho: float, d_outer: float, d_inner: float, width: float) -> float:
    """Mass of a plain ring rho*pi/4*(D^2 - d^2)*w  [kg] (SI lengths)."""
    return rho * math.pi / 4.0 * (d_outer**2 - d_inner**2) * width


def guide_land_layout(cfg) -> tuple[int, float]:
    """(number of guide lands, width of one land [m]) of the cage bore.

    ``dynamics.guide_lands = "side_beams"``: the pockets interrupt the bore, so it guides on
    the two side beams, each (width - pocket length)/2 wide (2.35 mm for N1013); ``"single"``:
    one land of the whole guide width (the former model). A plain ring (no pockets) has one
    land of its full width.
    """
    c = cfg.cage
    if cfg.dynamics.guide_lands == "side_beams" and c.n_pockets:
        return 2, c.side_beam_thickness_mm * 1e-3
    return 1, c.guide_land_width_mm * 1e-3


def guide_contact_laws(cfg, n_lands: int, land_width: float) -> dict[str, float]:
    """The cage-on-land closure of ``dynamics.guide_contact`` as ContactLaws fields.

    "hertz": eps_max = 1 - Lambda_min sigma / C (``laws.guidance.film_limit_eps``); the
    stiffness of the bore on the lands is ``n_lands`` line contacts of ``land_width`` with
    the configured race law (Palmgren by default) scaled to E*(cage, ring materials) as the
    roller-pocket contact, exponent 10/9; friction ``guide_contact_friction``.
    "penalty": ``guide_eps_max``, the linear ``guide_contact_stiffness_n_m``, no friction.
    Returns guide_eps_max, K_guide, guide_exponent, mu_guide.
    """
    opts = cfg.dynamics
    if opts.guide_contact == "penalty":
        return dict(
            guide_eps_max=opts.guide_eps_max,
            K_guide=opts.guide_contact_stiffness_n_m,
            guide_exponent=1.0,
            mu_guide=0.0,
        )
    C = cfg.cage.guide_clearance_mm * 1e-3
    try:
        eps_max = film_limit_eps(
            C,
            opts.guide_roughness_cage_um * 1e-6,
            opts.guide_roughness_land_um * 1e-6,
            opts.guide_film_parameter_min,
        )
    except ValueError as exc:
        raise ConfigError(
            "dynamics.guide_film_parameter_min",
            opts.guide_film_parameter_min,
            f"with the guide roughnesses gives {exc}",
        ) from None
    K_one = float(CONTACT_STIFFNESS[opts.contact_stiffness](land_width))
    ring, cage = cfg.ring_material, cfg.cage_material
    K_land = float(scale_stiffness_to_materials(K_one, ring.E, ring.nu, cage.E, cage.nu))
    return dict(
        guide_eps_max=eps_max,
        K_guide=n_lands * K_land,
        guide_exponent=HERTZ_LINE_EXPONENT,
        mu_guide=opts.guide_contact_friction,
    )


@dataclass
class ContactLaws:
    """Law parameters of the model (SI). No defaults here: ``BearingModel.from_config`` fills
    every field from ``DynamicsOptions`` (the one source of the defaults and their sources)."""

    exponent: float
    K_inner: float  # N/m^(10/9)
    K_outer: float
    K_pocket: float
    damping_law: str  # "linear_ramp" | "hunt_crossley"
    c_race: float  # N s/m (linear_ramp)
    c_pocket: float
    damping_ramp_m: float
    hc_alpha: float  # s/m (hunt_crossley)
    traction_law: str  # "stepped_coulomb" | "ehl" | "ehl_limited_shear"
    mu_s: float
    mu_d: float
    v_s: float
    v_d: float
    ehl: tuple
    # cage guidance (short-bearing film) by the inner-ring lands
    eta: float  # Pa s, guide film (oil)
    guide_width: float  # width of one land
    n_lands: int
    guide_clearance: float
    guide_radius: float
    guide_eps_max: float  # where the film ends (dynamics.guide_contact)
    K_guide: float  # N/m^guide_exponent, the bore on its lands once the film has closed
    c_guide: float
    guide_exponent: float  # 10/9 (Hertz line contact) or 1 (penalty)
    mu_guide: float  # Coulomb friction where the bore touches the land (0 for "penalty")
    # oil-air drag
    drag: bool
    drag_cd: float
    drag_density: float  # kg/m^3 of the oil-air mixture
    eta_mixture: float  # Pa s, roller spin drag
    # switches that ``BearingModel.conservative`` turns off (verification cases)
    traction: bool = True
    pocket_friction: bool = True
    cage_drag: bool = True
    # (mu_lim, G per unit SRR, rolling-speed floor u_f [m/s]) of "ehl_limited_shear"
    # (config defaults: DynamicsOptions.ehl_mu_limit, ehl_initial_slope, ...floor_m_s)
    ehl_srr: tuple = (0.05, 4.0, 0.1)

    def friction(self, v, u=None, scale: float = 1.0):
        """Friction coefficient mu (odd in the sliding speed v) of the chosen traction law.

        v [m/s] the sliding speed; u [m/s] the mean rolling speed of the two surfaces,
        needed by the laws in the slide-roll ratio (``ROLLING_SPEED_LAWS``).
        """
        if not self.traction:
            return np.zeros_like(v)
        law = TRACTION_LAWS[self.traction_law]
        if self.traction_law in ROLLING_SPEED_LAWS:
            if u is None:
                raise ValueError(f"traction law {self.traction_law!r} needs the rolling speed u")
            return scale * law(v, u, *self.ehl_srr)
        params = {
            "stepped_coulomb": (self.mu_s, self.mu_d, self.v_s, self.v_d),
            "ehl": tuple(self.ehl),
        }[self.traction_law]
        return scale * law(v, *params)

    def normal_force(self, delta, ddelta, K, c):
        """Hertz force K delta^n plus contact damping, clipped at zero (no adhesion)."""
        if self.damping_law == "hunt_crossley":
            return hunt_crossley_contact(delta, ddelta, K, self.hc_alpha, self.exponent)
        Q = hertz_line_contact(delta, K, self.exponent)
        if np.all(np.asarray(c) == 0.0):
            return Q
        return np.maximum(Q + linear_ramp_damping(delta, ddelta, c, self.damping_ramp_m), 0.0)
