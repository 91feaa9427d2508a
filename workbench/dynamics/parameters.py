"""The dynamics stage's door: the config read once into an SI parameter record.

``dynamics_parameters(cfg)`` is the one place where the dynamics reads the config: it
converts every length, speed and modulus to SI (m, rad/s, Pa, N s/m) and returns a
``DynamicsParameters``, from which ``BearingModel.from_parameters`` builds the model, the
cage bodies (``flexible.rigid_cage_body``, ``flexible.cage_body_from_reduced``) take their
numbers and ``results.SimulationResult`` its SI attributes. The laws
(``workbench.dynamics.laws``) take numbers only. ``ContactLaws`` holds no defaults of its
own: every field comes from ``DynamicsOptions`` (the one source of defaults, each with its
source).

A parameter's walk, e.g. the guide clearance: ``cfg.cage.guide_clearance_mm`` -> (here, x 1e-3)
``DynamicsParameters.laws.guide_clearance`` [m] -> ``BearingModel.laws`` -> the guide law
(``laws.guidance.short_bearing_guide``, the compiled kernel's parameter vector) and the
result's ``guide_clearance_m`` attribute.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from workbench.dynamics.laws.contact import (
    CONTACT_STIFFNESS,
    HERTZ_LINE_EXPONENT,
    bearing_contact_stiffnesses,
    hertz_line_contact,
    hunt_crossley_contact,
    linear_ramp_damping,
    scale_stiffness_to_materials,
)
from workbench.dynamics.laws.guidance import film_limit_eps
from workbench.dynamics.laws.traction import ROLLING_SPEED_LAWS, TRACTION_LAWS
from workbench.dynamics.quasistatic import check_static_capacity
from workbench.dynamics.quasistatic import (
    static_load_rating_c0r as basic_static_load_rating_cylindrical,
)
from workbench.dynamics.start import realisation_of
from workbench.errors import ConfigError

RPM = 2.0 * math.pi / 60.0  # rad/s per r/min
MM = 1e-3  # m per mm

__all__ = [
    "CageParameters",
    "ContactLaws",
    "DynamicsParameters",
    "RunParameters",
    "basic_static_load_rating_cylindrical",
    "cage_mass_properties",
    "dynamics_parameters",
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


def guide_contact_laws(
    opts, ring, cage, clearance: float, n_lands: int, land_width: float
) -> dict[str, float]:
    """The cage-on-land closure of ``dynamics.guide_contact`` as ContactLaws fields.

    ``opts`` the ``DynamicsOptions``, ``ring`` / ``cage`` the ring and cage materials,
    ``clearance`` the guide clearance C [m]. "hertz": eps_max = 1 - Lambda_min sigma / C
    (``laws.guidance.film_limit_eps``); the stiffness of the bore on the lands is
    ``n_lands`` line contacts of ``land_width`` with the configured race law (Palmgren by
    default) scaled to E*(cage, ring materials) as the roller-pocket contact, exponent
    10/9; friction ``guide_contact_friction``. "penalty": ``guide_eps_max``, the linear
    ``guide_contact_stiffness_n_m``, no friction. Returns guide_eps_max, K_guide,
    guide_exponent, mu_guide.
    """
    if opts.guide_contact == "penalty":
        return dict(
            guide_eps_max=opts.guide_eps_max,
            K_guide=opts.guide_contact_stiffness_n_m,
            guide_exponent=1.0,
            mu_guide=0.0,
        )
    try:
        eps_max = film_limit_eps(
            clearance,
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
    K_land = float(scale_stiffness_to_materials(K_one, ring.E, ring.nu, cage.E, cage.nu))
    return dict(
        guide_eps_max=eps_max,
        K_guide=n_lands * K_land,
        guide_exponent=HERTZ_LINE_EXPONENT,
        mu_guide=opts.guide_contact_friction,
    )


def cage_mass_properties(cfg) -> tuple[float, float]:
    """Mass [kg] and polar moment of inertia about the axis [kg m^2] of the machined cage.

    Ring rho pi/4 (Do^2 - Di^2) w minus Z rectangular pockets (length x width x radial
    thickness); the pockets remove material at the mean radius, so
    I = m_ring (Ro^2 + Ri^2)/2 - m_pockets (Ro^2 + Ri^2)/2 (thin-wall approximation).
    """
    c = cfg.cage
    mm = MM
    rho = cfg.cage_material.rho
    Ro, Ri, w = c.outer_diameter_mm * mm / 2, c.inner_diameter_mm * mm / 2, c.width_mm * mm
    m_ring = rho * math.pi * (Ro**2 - Ri**2) * w
    m_pockets = rho * c.n_pockets * c.pocket_length_mm * mm * c.pocket_width_mm * mm * (Ro - Ri)
    m = m_ring - m_pockets
    return m, m * (Ro**2 + Ri**2) / 2.0


@dataclass
class ContactLaws:
    """Law parameters of the model (SI). No defaults here: ``dynamics_parameters`` fills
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


@dataclass(frozen=True)
class CageParameters:
    """What the rigid cage body takes (``flexible.rigid_cage_body``), SI."""

    n_pockets: int
    pitch_radius: float  # m, the pocket centres' circle
    pocket_half_width: float  # m, half the pocket width at the pitch circle
    pocket_walls: str  # "radial" (the FE geometry) or "parallel" (``cage.pocket_walls``)
    mass: float  # kg (``cage_mass_properties``)
    inertia: float  # kg m^2 about the axis


@dataclass(frozen=True)
class RunParameters:
    """How a run is integrated and recorded (``DynamicsOptions``' run fields, SI, same names):
    the modes kept, the durations, the integrator and its tolerances (the ``atol_*`` names of
    ``tolerances.ModelStructure.atol_from_options``), the start's perturbation."""

    modes_cutoff_hz: float
    max_modes: int
    duration_s: float
    warmup_s: float
    method: str
    output_rate_hz: float
    rtol: float
    max_step_s: float
    atol_displacement_m: float
    atol_velocity_m_s: float
    atol_angle_rad: float
    atol_angular_speed_rad_s: float
    atol_modal: float
    orbit_perturbation_rad: float  # amplitude of the initial orbit-angle perturbation
    realisation_seed: int


@dataclass(frozen=True)
class DynamicsParameters:
    """The dynamics stage's parameters, SI, read from the config once (``dynamics_parameters``).

    The bearing fields are ``BearingModel``'s (same names and units); ``laws`` the contact,
    traction, guidance and drag laws' parameters; ``cage`` the rigid cage body's;
    ``modal_damping_ratio`` the zeta of the flexible cage's modes; ``run`` how the run is
    integrated; ``pitch_diameter`` and ``guide_clearance`` (= ``laws.guide_clearance``) for
    the result's SI attributes.
    """

    n_rollers: int
    roller_diameter: float  # Dw (m)
    roller_length: float  # effective contact length l_we (m)
    pitch_radius: float  # m
    pitch_diameter: float  # m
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
    outer_speed: float
    speed_ramp_s: float
    gravity: np.ndarray  # (2,) m/s^2
    static_capacity: float  # C0r (N, ISO 76)
    laws: ContactLaws
    cage: CageParameters
    modal_damping_ratio: float
    run: RunParameters

    @property
    def guide_clearance(self) -> float:
        """The guide clearance C [m] (the one conversion from ``cage.guide_clearance_mm``)."""
        return self.laws.guide_clearance

    def model_fields(self) -> dict:
        """The ``BearingModel`` fields of this record (the laws and arrays copies of their own,
        so that a model that switches a law off or moves its load does not change the record)."""
        names = {f.name for f in dataclasses.fields(self)} - {"cage", "pitch_diameter"}
        names -= {"modal_damping_ratio", "run"}
        out = {n: getattr(self, n) for n in names}
        out["laws"] = dataclasses.replace(self.laws)
        out["load"], out["gravity"] = np.array(self.load), np.array(self.gravity)
        return out


def dynamics_parameters(cfg) -> DynamicsParameters:
    """The dynamics parameters of a validated WorkbenchConfig in SI (mm, MPa, r/min converted
    here, once). ``ConfigError`` for a negative clearance or a radial load above C0r."""
    b, c, op = cfg.bearing, cfg.cage, cfg.operating
    opts = cfg.dynamics
    mm = MM
    Dw, L = b.roller_diameter_mm * mm, b.roller_length_mm * mm
    rho_s = cfg.ring_material.rho
    Z = b.n_rollers
    if b.radial_clearance_mm < 0:
        raise ConfigError("bearing.radial_clearance_mm", b.radial_clearance_mm, "must be >= 0")
    C0 = check_static_capacity(cfg)  # ConfigError above C0r (ISO 76)
    # race K from the configured law at the effective length; the roller (steel) on the
    # brass pocket wall: the same K scaled by the contact moduli (laws.contact)
    ring, cage_material = cfg.ring_material, cfg.cage_material
    K = bearing_contact_stiffnesses(
        opts.contact_stiffness,
        L,
        opts.effective_length_ratio,
        ring.E,
        ring.nu,
        cage_material.E,
        cage_material.nu,
    )
    L_eff, K_race, K_pocket = K["length_m"], K["inner"], K["pocket"]
    n_lands, land_width = guide_land_layout(cfg)
    guide_clearance = c.guide_clearance_mm * mm
    laws = ContactLaws(
        exponent=HERTZ_LINE_EXPONENT,
        K_inner=K_race,
        K_outer=K_race,
        K_pocket=K_pocket,
        damping_law=opts.contact_damping,
        c_race=opts.contact_damping_race_ns_m,
        c_pocket=opts.contact_damping_pocket_ns_m,
        damping_ramp_m=opts.damping_ramp_m,
        hc_alpha=opts.hunt_crossley_alpha_s_m,
        traction_law=opts.traction_law,
        mu_s=opts.mu_static,
        mu_d=opts.mu_dynamic,
        v_s=opts.v_static_m_s,
        v_d=opts.v_dynamic_m_s,
        ehl=(opts.ehl_a, opts.ehl_b_s_m, opts.ehl_c_s_m, opts.ehl_d),
        ehl_srr=(opts.ehl_mu_limit, opts.ehl_initial_slope, opts.ehl_rolling_speed_floor_m_s),
        eta=opts.oil_viscosity_pa_s,
        guide_width=land_width,
        n_lands=n_lands,
        guide_clearance=guide_clearance,
        guide_radius=c.guide_land_diameter_mm * mm / 2.0,
        **guide_contact_laws(opts, ring, cage_material, guide_clearance, n_lands, land_width),
        c_guide=opts.guide_contact_damping_ns_m,
        drag=opts.drag_law != "none",
        drag_cd=opts.drag_coefficient,
        drag_density=opts.mixture_density_kg_m3,
        eta_mixture=opts.mixture_viscosity_pa_s,
    )
    m_r = rho_s * math.pi / 4.0 * Dw**2 * L
    # ASSUMED: contact damping c = 2 zeta sqrt(k m_roller), zeta = 0.1, with k = dQ/ddelta
    # at 1 kN (race) and 100 N (pocket). Damping ratios of lubricated (EHL) contacts of
    # 0.05-0.15 are typical (Wijnant et al., Tribol. Int. 32 (1999) 695; Harris & Kotzalas
    # 2007, Vol. 2 ch. 8 quote c = (0.25-2.5)e-5 k s for the contact damping).
    zeta = 0.1
    if laws.c_race == 0.0:
        k1 = laws.exponent * K_race * (1000.0 / K_race) ** ((laws.exponent - 1) / laws.exponent)
        laws.c_race = 2 * zeta * math.sqrt(k1 * m_r)
    if laws.c_pocket == 0.0:
        k1 = laws.exponent * K_pocket * (100.0 / K_pocket) ** ((laws.exponent - 1) / laws.exponent)
        laws.c_pocket = 2 * zeta * math.sqrt(k1 * m_r)
    width = b.width_mm * mm
    pitch_radius = b.pitch_diameter_mm * mm / 2.0
    cage_mass, cage_inertia = cage_mass_properties(cfg)
    load_dir = np.array([0.0, -1.0])
    orbit_amplitude, seed = realisation_of(opts)
    return DynamicsParameters(
        n_rollers=Z,
        roller_diameter=Dw,
        roller_length=L_eff,
        pitch_radius=pitch_radius,
        pitch_diameter=b.pitch_diameter_mm * mm,
        inner_race_radius=b.inner_raceway_diameter_mm * mm / 2.0,
        outer_race_radius=b.outer_raceway_diameter_mm * mm / 2.0,
        clearance=b.radial_clearance_mm * mm,
        pocket_clearance=(c.pocket_width_mm - b.roller_diameter_mm) * mm / 2.0,
        roller_mass=m_r,
        roller_inertia=m_r * Dw**2 / 8.0,
        inner_mass=ring_mass(rho_s, b.inner_raceway_diameter_mm * mm, b.bore_mm * mm, width),
        outer_mass=ring_mass(
            rho_s, b.outer_diameter_mm * mm, b.outer_raceway_diameter_mm * mm, width
        ),
        support_stiffness=opts.housing_stiffness_n_m,
        support_damping=opts.housing_damping_ns_m,
        load=op.radial_load_n * load_dir,
        inner_speed=op.inner_speed_rpm * RPM,
        outer_speed=op.outer_speed_rpm * RPM,
        speed_ramp_s=op.speed_ramp_s,
        gravity=np.array([0.0, -9.81]) if opts.gravity else np.zeros(2),
        static_capacity=C0,
        laws=laws,
        cage=CageParameters(
            n_pockets=Z,
            pitch_radius=pitch_radius,
            pocket_half_width=c.pocket_width_mm * mm / 2,
            pocket_walls=c.pocket_walls,
            mass=cage_mass,
            inertia=cage_inertia,
        ),
        modal_damping_ratio=opts.modal_damping_ratio,
        run=RunParameters(
            modes_cutoff_hz=opts.modes_cutoff_hz,
            max_modes=opts.max_modes,
            duration_s=opts.duration_s,
            warmup_s=opts.warmup_s,
            method=opts.method,
            output_rate_hz=opts.output_rate_hz,
            rtol=opts.rtol,
            max_step_s=opts.max_step_s,
            atol_displacement_m=opts.atol_displacement_m,
            atol_velocity_m_s=opts.atol_velocity_m_s,
            atol_angle_rad=opts.atol_angle_rad,
            atol_angular_speed_rad_s=opts.atol_angular_speed_rad_s,
            atol_modal=opts.atol_modal,
            orbit_perturbation_rad=orbit_amplitude,
            realisation_seed=seed,
        ),
    )
