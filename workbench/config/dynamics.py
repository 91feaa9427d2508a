"""Options of the bearing dynamics (owned by workbench.dynamics).

Every default the paper (Yang et al., Lubricants 2025, 13(1), 25) leaves open
is marked ASSUMED with the source it is taken from; docs/theory/dynamics-laws.md
tabulates them. Units are in the field names; the dynamics converts to SI once
(``*_si`` properties).
"""

from __future__ import annotations

import dataclasses
import typing
from dataclasses import dataclass
from typing import Literal

from workbench.config.core import require_finite as _finite
from workbench.config.core import require_non_negative as _non_negative
from workbench.config.core import require_positive as _positive
from workbench.config.core import require_range as _range
from workbench.errors import ConfigError

# Upper bounds of the absolute tolerances: a tolerance above them switches error control off
# (issue 21: atol = 1e308 was taken). Each is ~1e3-1e5 times its default and far above the
# state it controls: 1 mm against the 3 um roller deflection, 10 m/s against ~0.1 m/s contact
# speeds, 0.1 rad, 100 rad/s against the 628 rad/s ring, 1e-3 for mass-normalised modes.
ATOL_MAX = {
    "atol_displacement_m": (1e-3, "m"),
    "atol_velocity_m_s": (10.0, "m/s"),
    "atol_angle_rad": (0.1, "rad"),
    "atol_angular_speed_rad_s": (100.0, "rad/s"),
    "atol_modal": (1e-3, "m kg^0.5"),
}
ATOL_WHY = "larger values switch the error control off"
MIN_MAX_STEP_S = 1e-9  # 1 ns: 1/15,000 of a roller-pocket impact
MAX_SIMULATED_S = 3600.0  # 1 h of simulated time
MAX_OUTPUT_RATE_HZ = 1e7


@dataclass
class DynamicsOptions:
    """Force laws, their parameters, the support, and the integrator."""

    # ---- roller-race and roller-pocket normal contact --------------------------------
    # Q = K delta^(10/9) (paper, section 2.2.1); K from Palmgren 1959 (Harris & Kotzalas
    # 2007 eq. 6.54) or ISO/TS 16281:2008.
    contact_stiffness: Literal["palmgren", "iso_ts16281"] = "palmgren"
    # ASSUMED: effective contact length / roller length. Rollers have end chamfers
    # r_s ~ 0.4 mm for Dw = 8 mm (ISO 15:2017 chamfer tables), l_we ~ l - 2 r_s = 0.9 l.
    effective_length_ratio: float = 0.9
    # Contact damping law: viscous damping ramped in over the first ``damping_ramp_um`` of
    # deflection (MSC Adams IMPACT style, what the paper's Adams model uses; default) or
    # Hunt & Crossley 1975 (damping proportional to the Hertz force).
    contact_damping: Literal["linear_ramp", "hunt_crossley"] = "linear_ramp"
    # Viscous contact damping [N s/m] of a roller-race and a roller-pocket contact;
    # 0: the model's default rule (a damping ratio of the linearised contact, see
    # workbench/dynamics/model.py and docs/theory/dynamics.md).
    contact_damping_race_ns_m: float = 0.0
    contact_damping_pocket_ns_m: float = 0.0
    # ASSUMED: damping reaches its full value at 1 um deflection (about 1/3 of the
    # roller-race deflection at the most loaded roller; Adams IMPACT d_max guidance).
    damping_ramp_um: float = 1.0
    # ASSUMED: Hunt-Crossley alpha [s/m]; Lankarani & Nikravesh 1990 give
    # alpha = 3 (1 - e^2) / (4 v); e ~ 0.95 at v ~ 0.3 m/s gives ~0.25 s/m.
    hunt_crossley_alpha_s_m: float = 0.2

    # ---- traction ---------------------------------------------------------------------
    # The paper's stepped Coulomb law (STEP between (v_s, mu_s) and (v_d, mu_d)) or an EHL curve.
    # Default: the paper's STEP law, so runs stay comparable with the paper's tables.
    traction_law: Literal["stepped_coulomb", "ehl", "ehl_limited_shear"] = "stepped_coulomb"
    # ASSUMED: lubricated steel-steel, boundary/mixed friction 0.1 and dynamic 0.05
    # (Harris & Kotzalas 2007, Vol. 2 ch. 4: traction coefficients 0.02-0.1).
    mu_static: float = 0.1
    mu_dynamic: float = 0.05
    # ASSUMED: MSC Adams contact defaults, stiction transition 100 mm/s and friction
    # transition 1000 mm/s (Adams/View CONTACT statement defaults).
    v_static_m_s: float = 0.1
    v_dynamic_m_s: float = 1.0
    # EHL curve mu = (A + B s) exp(-C s) + D, s = sliding speed [m/s] (Gupta 1984 form);
    # ASSUMED coefficients with A = -D (mu(0) = 0), peak ~0.07 near 0.25 m/s.
    ehl_a: float = -0.03
    ehl_b_s_m: float = 0.7
    ehl_c_s_m: float = 5.0
    ehl_d: float = 0.03
    # Limited-shear EHL traction in the slide-roll ratio s = du / u_bar (traction_law =
    # "ehl_limited_shear"): mu = mu_lim tanh(G s / mu_lim) (Johnson & Tevaarwerk, Proc. R.
    # Soc. A 356 (1977) 215; Evans & Johnson, Proc. IMechE C 200 (1986) 303).
    # mu_lim = tau_L / p: Evans & Johnson 1986 measure limiting-shear ratios of mineral
    # oils ~0.03-0.08 at ~1 GPa; 0.05 is mid-range (ASSUMED value in the sourced range).
    ehl_mu_limit: float = 0.05
    # ASSUMED initial slope G per unit SRR: measured mineral-oil curves (Johnson &
    # Tevaarwerk 1977 figs.) leave the linear region at SRR ~1-3 %; G = 4 puts
    # mu = 0.76 mu_lim at 1.25 % and 0.96 mu_lim at 2.5 % SRR.
    ehl_initial_slope: float = 4.0
    # ASSUMED rolling-speed floor [m/s] in s = du / sqrt(u_bar^2 + u_f^2): keeps s finite
    # at start-up and in the (near pure-sliding) pocket contacts; 0.4 % of the paper
    # point's inner-race rolling speed (23.4 m/s, measured), so the race SRR is unchanged.
    ehl_rolling_speed_floor_m_s: float = 0.1

    # ---- lubricant and oil-air mixture -------------------------------------------------
    # ASSUMED: ISO VG 32 turbine oil at 60 C: nu ~ 16 mm^2/s (ISO 3448 grade, VI ~ 100,
    # ASTM D341 Walther chart) times rho ~ 850 kg/m^3 -> 13.6 mPa s.
    oil_viscosity_mpa_s: float = 13.6
    # ASSUMED: ISO VG 32 mineral turbine oil density ~ 860 kg/m^3 at 15 C (~850 at 60 C).
    oil_density_kg_m3: float = 850.0
    # ASSUMED: oil volume fraction of the oil-air mixture inside the bearing, a few %
    # for jet/splash lubrication (Harris & Kotzalas 2007, Vol. 2 ch. 5; Gupta 1984).
    oil_volume_fraction: float = 0.03
    # Air at 20-60 C (handbook values).
    air_density_kg_m3: float = 1.2
    air_viscosity_mpa_s: float = 0.018
    # Drag on rollers F = 0.5 Cd rho V^2 A (paper, section 2.2.4), or no drag.
    drag_law: Literal["quadratic", "none"] = "quadratic"
    # Cd of a circular cylinder in cross flow, ~1.0 for 1e3 < Re < 2e5
    # (Schlichting, Boundary-Layer Theory, Fig. 1.12; Hoerner, Fluid-Dynamic Drag, 1965).
    drag_coefficient: float = 1.0

    # ---- cage guidance (inner-ring land) ----------------------------------------------
    # Short-bearing (Ocvirk) film of the paper, section 2.2.3.
    guidance_law: Literal["short_bearing"] = "short_bearing"
    # Land layout of the cage bore. The pockets (8.56 mm long in a 13.26 mm wide cage) cut
    # the bore into two side beams of (13.26 - 8.56)/2 = 2.35 mm: two short bearings of
    # 2.35 mm in parallel, not one of 4.7 mm (the cage drawing, Yang et al. 2025 Fig. 2 and
    # Table 2; the short-bearing force scales with L^3, so two lands carry 2 (1/2)^3 = 1/4 of
    # the single land's force: Ocvirk, NACA TN 2808, 1952). "single": one land of 4.7 mm.
    guide_lands: Literal["side_beams", "single"] = "side_beams"
    # What holds the cage when the guide film gets thin (laws.guidance, docs/theory/dynamics.md
    # "The cage on its land"):
    # "hertz" (default): the film carries the cage down to the minimum film thickness
    #   h_lim = guide_film_parameter_min * sqrt(Rq_cage^2 + Rq_land^2) (the film parameter
    #   Lambda = h/sigma below which asperities touch), i.e. up to eps_max = 1 - h_lim/C; deeper,
    #   the bore bears on the lands as a Hertz line contact of brass on steel (Palmgren's
    #   Q = K delta^(10/9), K scaled to E*(brass, steel) as the pocket contact, one contact per
    #   land of the land width) with Coulomb friction guide_contact_friction at the contact.
    # "penalty": the former closure: the film frozen at guide_eps_max and a linear penalty
    #   guide_contact_stiffness_n_m, no friction (kept to reproduce earlier results).
    guide_contact: Literal["hertz", "penalty"] = "hertz"
    # Rq of the cage bore: finish-turned brass, Ra 0.4-1.6 um (Machinery's Handbook, 30th ed.,
    # "Surface texture": roughness produced by common production methods); ASSUMED Ra 0.63 um,
    # Rq = 1.25 Ra (Gaussian heights) = 0.8 um.
    guide_roughness_cage_um: float = 0.8
    # Rq of the inner-ring rib (land): ground bearing steel, Ra 0.1-0.3 um (Harris & Kotzalas,
    # Rolling Bearing Analysis, 5th ed., 2007, Vol. 1 ch. 12, ground ring surfaces); ASSUMED
    # Ra 0.16 um, Rq 0.2 um.
    guide_roughness_land_um: float = 0.2
    # Film parameter Lambda = h_min / sigma at which the full film ends and asperities carry
    # load: 3 (Hamrock, Schmid & Jacobson, Fundamentals of Machine Elements, 2nd ed., 2004,
    # sec. 8.7: full film for Lambda > 3, mixed for 1 < Lambda < 3; Patir & Cheng 1978).
    guide_film_parameter_min: float = 3.0
    # Coulomb friction of the brass bore on the steel land where they touch, boundary
    # lubricated: 0.1 (copper alloys on steel, boundary lubrication 0.05-0.15: Rabinowicz,
    # Friction and Wear of Materials, 2nd ed., 1995, ch. 4; Bowden & Tabor 1950). ASSUMED.
    guide_contact_friction: float = 0.1
    # guide_contact = "penalty" only (a changed value is refused under "hertz"): eccentricity
    # ratio at which the film is taken as closed
    # (ASSUMED 0.95) and the linear penalty stiffness [N/m] beyond it (a penalty, not a
    # physical value; Adams IMPACT practice).
    guide_eps_max: float = 0.95
    guide_contact_stiffness_n_m: float = 1.0e8
    # ASSUMED: contact damping [N s/m] of the cage on its land (both closures), ramped in over
    # damping_ramp_um; small beside the squeeze film's own damping near closure (~5e4 N s/m
    # at eps = 0.99).
    guide_contact_damping_ns_m: float = 200.0

    # ---- outer ring support -----------------------------------------------------------
    # ASSUMED: radial housing stiffness 5e8 N/m (typical of rigid pedestals, 1e8-1e9 N/m;
    # e.g. Sopanen & Mikkola, Proc. IMechE K 217 (2003) 201) and damping 2e3 N s/m
    # (damping ratio ~0.1 for the ~0.2 kg outer ring).
    housing_stiffness_n_m: float = 5.0e8
    housing_damping_ns_m: float = 2.0e3
    # Gravity along -y on every body (the radial load also acts along -y on the inner ring).
    gravity: bool = True

    # ---- flexible cage ----------------------------------------------------------------
    # ASSUMED: modal damping ratio zeta of every kept cage mode, D = diag(2 zeta omega). Brass
    # itself has a loss factor of ~1e-3 (Cremer, Heckl & Petersson, Structure-Borne Sound,
    # 3rd ed. 2005, Table 2.1); a cage running in oil with roller and land contacts is damped
    # far more; 1-2 % is the usual assumption for flexible cages in bearing dynamics (e.g.
    # Sopanen & Mikkola 2003; Adams/Flex modal damping practice). The dynamics uses this
    # value (the reduction is undamped; ``reduction.damping_ratio`` was removed); 1/2/5 % are
    # compared in docs/theory/dynamics.md.
    modal_damping_ratio: float = 0.02
    # Modes integrated: those below modes_cutoff_hz [Hz] when > 0, else the lowest max_modes.
    # The dropped modes respond quasi-statically through the reduced cage's residual
    # flexibility (static correction), so a static load is exact whatever the cut; the modes
    # far above the contact time scale (~15 us impacts, ~30 kHz) only add stiff, lightly
    # damped coordinates that shrink the BDF steps (docs/theory/dynamics.md "Stiff modes").
    modes_cutoff_hz: float = 0.0
    max_modes: int = 30
    # Rigid-cage warm-up [s] before the flexible cage is switched on from its quasi-static
    # deformation (0: the flexible cage from t = 0, also from its quasi-static deformation).
    warmup_s: float = 0.0

    # ---- integrator -------------------------------------------------------------------
    method: Literal["bdf", "cvode", "bdf_compiled"] = "cvode"
    # Tolerances per state group (rtol and atol; set by the model engineer from measured runs,
    # see docs/theory/dynamics.md "Tolerances"): 1e-8 m is ~0.3 % of the 3 um deflection of the
    # most loaded roller; velocities are that over a 100 us contact time scale. Tighter values
    # (1e-10 m) cost ~10x the steps for a 0.1 % change of the mean cage speed.
    rtol: float = 1e-5
    atol_displacement_m: float = 1e-8
    atol_velocity_m_s: float = 1e-4
    atol_angle_rad: float = 1e-7
    atol_angular_speed_rad_s: float = 1e-3
    # modal coordinates (mass-normalised, m kg^0.5): ~1e-8 m of pocket-wall motion for wall
    # mode amplitudes of ~5 kg^-0.5 (thin-ring cage); the model rescales it by the actual
    # largest wall-mode amplitude when it is given as 0 < value (see BearingModel.atol_vector).
    atol_modal: float = 2e-9
    # Largest step [s]; 0: no limit beyond the sampling interval.
    max_step_s: float = 1e-4
    # Simulated time [s]: 0.1 s is 10 inner-ring and ~4.5 cage revolutions at 6000 r/min.
    duration_s: float = 0.1
    # Output sampling rate [Hz] (> 2x BPFI ~ 1.4 kHz with margin for its harmonics).
    output_rate_hz: float = 20000.0
    # Fraction of the run (its end) used for steady-state figures (mean cage speed, slip, regime).
    steady_fraction: float = 0.5
    # REMOVED (issue 19): every run starts from the quasi-static equilibrium of the rings and
    # rollers with the cage on its film (``BearingModel.quasi_static_state``, then
    # ``start.flexible_start``); the switch was never read, yet entered the cache key. Any value
    # is refused (``validate``); None (unset) is left out of the cache keys and the JSON.
    start_from_quasistatic: bool | None = None
    # ---- realisations (issue 12, item 5) ------------------------------------------------
    # The paper's sigma_max is one draw of a chaotic cage whirl. A realisation perturbs the
    # initial roller orbit angles: phi_j += 1e-6 * initial_orbit_perturbation_urad * xi_j,
    # xi_j ~ U(-1, 1) from numpy's default_rng(realisation_seed) (start.perturb_orbit_angles).
    # None (default) = 0 urad / seed 0: the unperturbed start, left out of the cache keys.
    # The protocol: 1 urad, seeds 0..4.
    initial_orbit_perturbation_urad: float | None = None
    realisation_seed: int | None = None

    # ---- SI views ---------------------------------------------------------------------
    @property
    def oil_viscosity_pa_s(self) -> float:
        return self.oil_viscosity_mpa_s * 1e-3

    @property
    def air_viscosity_pa_s(self) -> float:
        return self.air_viscosity_mpa_s * 1e-3

    @property
    def mixture_density_kg_m3(self) -> float:
        """rho = X rho_oil + (1 - X) rho_air (volume-fraction rule)."""
        x = self.oil_volume_fraction
        return x * self.oil_density_kg_m3 + (1 - x) * self.air_density_kg_m3

    @property
    def mixture_viscosity_pa_s(self) -> float:
        """eta = X eta_oil + (1 - X) eta_air (ASSUMED linear rule)."""
        x = self.oil_volume_fraction
        return x * self.oil_viscosity_pa_s + (1 - x) * self.air_viscosity_pa_s

    @property
    def damping_ramp_m(self) -> float:
        return self.damping_ramp_um * 1e-6

    def validate(self, prefix: str = "dynamics") -> None:
        p = prefix
        hints = typing.get_type_hints(type(self))
        for f in dataclasses.fields(self):
            if typing.get_origin(hints[f.name]) is Literal:
                allowed = typing.get_args(hints[f.name])
                if getattr(self, f.name) not in allowed:
                    raise ConfigError(
                        f"{p}.{f.name}", getattr(self, f.name), f"must be one of {list(allowed)}"
                    )
        if not isinstance(self.gravity, bool):
            raise ConfigError(f"{p}.gravity", self.gravity, "must be true or false")
        if self.start_from_quasistatic is not None:
            raise ConfigError(
                f"{p}.start_from_quasistatic",
                self.start_from_quasistatic,
                "was removed: every run starts from the quasi-static equilibrium of the rings"
                " and rollers with the cage on its film (a rigid warm-up is dynamics.warmup_s);"
                " delete this key",
            )
        if not (
            isinstance(self.effective_length_ratio, (int, float))
            and 0 < self.effective_length_ratio <= 1
        ):
            raise ConfigError(
                f"{p}.effective_length_ratio", self.effective_length_ratio, "must lie in (0, 1]"
            )
        _non_negative(f"{p}.hunt_crossley_alpha_s_m", self.hunt_crossley_alpha_s_m)
        _non_negative(f"{p}.contact_damping_race_ns_m", self.contact_damping_race_ns_m)
        _non_negative(f"{p}.contact_damping_pocket_ns_m", self.contact_damping_pocket_ns_m)
        _positive(f"{p}.damping_ramp_um", self.damping_ramp_um)
        _non_negative(f"{p}.mu_static", self.mu_static)
        _non_negative(f"{p}.mu_dynamic", self.mu_dynamic)
        _positive(f"{p}.v_static_m_s", self.v_static_m_s)
        _positive(f"{p}.v_dynamic_m_s", self.v_dynamic_m_s)
        if self.v_dynamic_m_s <= self.v_static_m_s:
            raise ConfigError(
                f"{p}.v_dynamic_m_s",
                self.v_dynamic_m_s,
                f"must exceed v_static_m_s = {self.v_static_m_s} (STEP needs v_s < v_d)",
            )
        for name in ("ehl_a", "ehl_b_s_m", "ehl_d"):
            _finite(f"{p}.{name}", getattr(self, name))
        _non_negative(f"{p}.ehl_c_s_m", self.ehl_c_s_m)
        if abs(self.ehl_a + self.ehl_d) > 1e-12:
            raise ConfigError(
                f"{p}.ehl_a",
                self.ehl_a,
                f"must equal -ehl_d = {-self.ehl_d}: otherwise mu jumps at zero slip",
            )
        for name in ("ehl_mu_limit", "ehl_initial_slope", "ehl_rolling_speed_floor_m_s"):
            _positive(f"{p}.{name}", getattr(self, name))
        _positive(f"{p}.oil_viscosity_mpa_s", self.oil_viscosity_mpa_s)
        _positive(f"{p}.oil_density_kg_m3", self.oil_density_kg_m3)
        if not (
            isinstance(self.oil_volume_fraction, (int, float))
            and 0 <= self.oil_volume_fraction <= 1
        ):
            raise ConfigError(
                f"{p}.oil_volume_fraction", self.oil_volume_fraction, "must lie in [0, 1]"
            )
        _positive(f"{p}.air_density_kg_m3", self.air_density_kg_m3)
        _positive(f"{p}.air_viscosity_mpa_s", self.air_viscosity_mpa_s)
        _non_negative(f"{p}.drag_coefficient", self.drag_coefficient)
        if not (isinstance(self.guide_eps_max, (int, float)) and 0 < self.guide_eps_max < 1):
            raise ConfigError(f"{p}.guide_eps_max", self.guide_eps_max, "must lie in (0, 1)")
        _positive(f"{p}.guide_contact_stiffness_n_m", self.guide_contact_stiffness_n_m)
        if self.guide_contact != "penalty":
            # an option that does nothing must not be taken: it would enter the cache key
            # and the report without changing the answer
            for name in ("guide_eps_max", "guide_contact_stiffness_n_m"):
                default = type(self).__dataclass_fields__[name].default
                if getattr(self, name) != default:
                    raise ConfigError(
                        f"{p}.{name}",
                        getattr(self, name),
                        f'acts only with guide_contact = "penalty" (here "{self.guide_contact}",'
                        f" whose film limit follows from the roughness and the film parameter"
                        f" and whose land contact is Hertzian); leave it at {default:g} or set"
                        f' guide_contact = "penalty"',
                    )
        _non_negative(f"{p}.guide_roughness_cage_um", self.guide_roughness_cage_um)
        _non_negative(f"{p}.guide_roughness_land_um", self.guide_roughness_land_um)
        _positive(f"{p}.guide_film_parameter_min", self.guide_film_parameter_min)
        _non_negative(f"{p}.guide_contact_friction", self.guide_contact_friction)
        _non_negative(f"{p}.guide_contact_damping_ns_m", self.guide_contact_damping_ns_m)
        z = self.modal_damping_ratio
        if not (isinstance(z, (int, float)) and 0 <= z < 1):
            raise ConfigError(f"{p}.modal_damping_ratio", z, "must lie in [0, 1)")
        _non_negative(f"{p}.modes_cutoff_hz", self.modes_cutoff_hz)
        if (
            isinstance(self.max_modes, bool)
            or not isinstance(self.max_modes, int)
            or not 1 <= self.max_modes <= 2000
        ):
            raise ConfigError(
                f"{p}.max_modes", self.max_modes, "must be an integer in [1, 2000] (as n_modes)"
            )
        _range(f"{p}.warmup_s", self.warmup_s, 0.0, MAX_SIMULATED_S, "s")
        if self.initial_orbit_perturbation_urad is not None:
            _non_negative(
                f"{p}.initial_orbit_perturbation_urad", self.initial_orbit_perturbation_urad
            )
            if self.initial_orbit_perturbation_urad > 1e5:
                raise ConfigError(
                    f"{p}.initial_orbit_perturbation_urad",
                    self.initial_orbit_perturbation_urad,
                    "must lie in [0, 1e5] urad (0.1 rad; a realisation is a small perturbation)",
                )
        if self.realisation_seed is not None and (
            isinstance(self.realisation_seed, bool)
            or not isinstance(self.realisation_seed, int)
            or not 0 <= self.realisation_seed < 2**63
        ):
            raise ConfigError(
                f"{p}.realisation_seed",
                self.realisation_seed,
                "must be an integer in [0, 2^63) (a numpy seed)",
            )
        _positive(f"{p}.housing_stiffness_n_m", self.housing_stiffness_n_m)
        _non_negative(f"{p}.housing_damping_ns_m", self.housing_damping_ns_m)
        if not (isinstance(self.rtol, (int, float)) and 1e-12 <= self.rtol <= 1e-2):
            raise ConfigError(f"{p}.rtol", self.rtol, "must lie in [1e-12, 1e-2]")
        for name, (high, unit) in ATOL_MAX.items():
            _range(f"{p}.{name}", getattr(self, name), 0.0, high, unit, True, ATOL_WHY)
        if self.max_step_s != 0:
            _range(
                f"{p}.max_step_s",
                self.max_step_s,
                MIN_MAX_STEP_S,
                1.0,
                "s (or 0: no limit)",
                why="the shortest roller-pocket impact lasts ~15 us; 1e-12 s never ended",
            )
        _range(
            f"{p}.duration_s",
            self.duration_s,
            0.0,
            MAX_SIMULATED_S,
            "s",
            True,
            "longer runs are refused by the time guard anyway",
        )
        _range(
            f"{p}.output_rate_hz",
            self.output_rate_hz,
            0.0,
            MAX_OUTPUT_RATE_HZ,
            "Hz",
            True,
            "10 MHz samples a 15 us impact 150 times",
        )
        if self.duration_s * self.output_rate_hz < 2:
            raise ConfigError(
                f"{p}.output_rate_hz",
                self.output_rate_hz,
                f"gives fewer than 2 samples in duration_s = {self.duration_s}",
            )
        if not (isinstance(self.steady_fraction, (int, float)) and 0 < self.steady_fraction <= 1):
            raise ConfigError(f"{p}.steady_fraction", self.steady_fraction, "must lie in (0, 1]")
