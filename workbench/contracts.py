"""Typed contracts between the stages: what one stage hands the next.

Data flows one way::

    config -> mesh -> fe -> reduction -> dynamics -> post (statistics, cycles) -> fracture -> study

Each contract below is the *only* shape in which its data crosses a stage
boundary; a consumer reads attributes by name, never guesses them. SI units
inside (m, N, Pa, s, rad); conversions to mm / MPa / r/min happen at the edges
(CLI, report) and the field names say so.

``ReducedCageLike``
    Everything the dynamics and the post stage use of a reduced flexible cage
    (``reduction.ReducedCage`` and the test double ``workbench.testing.SyntheticRingCage``
    implement all of it; ``tests/test_contracts.py`` checks both, every declared name).
    What a cage may lack is declared as such (``None``, an empty array), never probed.
    The root stress is the *mode-acceleration* (static-correction) form

        sigma_root = Psi q + S_res f_iface + omega^2 sigma_cf,res

    so that a static interface load is reproduced whatever the mode cutoff
    (Craig & Kurdila, Fundamentals of Structural Dynamics, 2nd ed. 2006, sec. 14.5;
    Dickens, Nakagawa & Wittbrodt, Int. J. Anal. Exp. Modal Anal. 12 (1997) 1).

``RootStressSteps``
    The crack-root stress evaluated by the dynamics at *every accepted
    integrator step* (not only at output times): what ``post`` turns into
    statistics and cycles.

``CycleSpectrum``
    Rainflow-counted stress cycles (block loading) of the signed opening stress.

``CrackLoading``
    What the fracture stage needs of one case's loading, produced alike by the
    dynamic chain (from ``RootStressSteps`` + the dense history) and the static
    chain (one 0 -> F cycle): the root-stress history, its statistic, the
    cycles, and the tensors / displacement / interface loads at the instants
    that matter (``"t_max"``, and for the static chain ``"static"``).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol, runtime_checkable

import numpy as np

# Names of the stress measures a study may select (``fe.stress.stress_measure``).
STRESS_MEASURES = ("von_mises", "max_principal", "opening")


# The planar inertia invariants of the floating-frame cage (``dynamics.flexible``): a (n,),
# P (n, n), G (n, n) skew, c (n,); keys of ``ReducedCageLike.planar_invariants()``.
PLANAR_INVARIANTS = ("a", "P", "G", "c")


@runtime_checkable
class ReducedCageLike(Protocol):
    """The reduced flexible cage as the floating-frame dynamics and the post stage consume it
    (SI, cage frame). Every name a consumer reads is declared here (``REDUCED_CAGE_NAMES``)."""

    mass: float
    center_of_mass: np.ndarray  # (3,)
    inertia: np.ndarray  # (3, 3) about the centre of mass
    frequencies_hz: np.ndarray  # (n,) kept elastic modes, ascending
    modal_stiffness: np.ndarray  # (n,) omega_k^2
    modal_damping: np.ndarray  # (n,) 2 zeta_k omega_k
    interface_names: list[str]  # pocket_{j}_wall_minus/plus, guide_{k}
    interface_positions: np.ndarray  # (r, 3)
    interface_modes: np.ndarray  # (r, 3, n) reference-node translation per unit q
    root_element_ids: np.ndarray  # (k,)
    root_stress_modes: np.ndarray  # (k, 6, n) Psi
    crack_normal: np.ndarray  # (3,) unit crack-plane normal at the root; zeros: no crack
    root_front_mask: np.ndarray  # (k,) bool: root elements on the crack front / notch root
    # the mode-acceleration terms as matrices: S_res (k, 6, r, 3) and sigma_cf,res (k, 6); both
    # None when the cage has no matrix form (then ``root_stress`` is called at every step)
    root_stress_residual: np.ndarray | None
    root_stress_centrifugal_residual: np.ndarray | None
    # (k, 6) static root stress of the free spinning cage per unit Omega^2; None: not known
    root_stress_centrifugal: np.ndarray | None
    recovery_nodes: np.ndarray  # (p,) mesh nodes of the displacement recovery (p may be 0)

    @property
    def n_modes(self) -> int: ...

    @property
    def guide_patch_index(self) -> np.ndarray:
        """(g,) rows of ``interface_names`` of ``guide_0``, ``guide_1``, ... (k order)."""
        ...

    def planar_invariants(self) -> dict[str, np.ndarray]:
        """The planar inertia invariants ``PLANAR_INVARIANTS`` (a, P, G, c) of the kept modes."""
        ...

    def root_stress(
        self,
        q: np.ndarray,
        interface_forces: np.ndarray | None = None,
        omega: float = 0.0,
    ) -> np.ndarray:
        """(k, 6) Pa: Psi q + S_res f + omega^2 sigma_cf,res.

        ``interface_forces``: (r, 3) N at the interface reference nodes, cage frame
        (None: no static correction, Psi q only). ``omega``: cage speed (rad/s) for
        the centrifugal residual.
        """
        ...

    def recover_displacement(
        self,
        q: np.ndarray,
        nodes: np.ndarray | None = None,
        interface_forces: np.ndarray | None = None,
        omega: float = 0.0,
    ) -> np.ndarray:
        """(p, 3) m: elastic displacement at the recovery nodes (or ``nodes``), with the
        static residual of the dropped modes as in ``root_stress``."""
        ...

    def recovery_operator(self, dtype=np.float64) -> np.ndarray:
        """(3p, n + 3r + 1) U with U @ [q; f.ravel(); Omega^2] = the recovery displacement."""
        ...

    def select(self, max_hz: float | None = None, count: int | None = None) -> ReducedCageLike:
        """The lowest modes (below ``max_hz`` and/or the first ``count``), with the residual
        flexibility of the dropped modes kept, so the static correction stays exact."""
        ...


def _protocol_names(protocol) -> tuple[str, ...]:
    names = set(protocol.__annotations__)
    names |= {k for k, v in vars(protocol).items() if not k.startswith("_") and callable(v)}
    names |= {k for k, v in vars(protocol).items() if isinstance(v, property)}
    return tuple(sorted(names))


# Every name of the reduced-cage contract (attributes, properties, methods): what a
# conforming object must have (``workbench.testing.missing_contract_names``).
REDUCED_CAGE_NAMES = _protocol_names(ReducedCageLike)


@dataclass
class RootStressSteps:
    """Crack-root stress at every accepted integrator step of one run (dynamics -> post).

    time_s        (ns,) step times, strictly increasing
    von_mises_pa  (ns,) max over the root elements of the von Mises stress
    max_principal_pa (ns,) max over the root elements of the max principal stress
    opening_pa    (ns,) signed opening stress n.sigma.n normal to the crack plane, at the
                  root element of largest |opening| at the instant of the running max
                  (signed: negative = closing), for rainflow counting
    cage_angle_rad (ns,) cage rotation angle, for per-revolution windows
    settle_s      start of the window statistics may use (warm-up + settling)
    """

    time_s: np.ndarray
    von_mises_pa: np.ndarray
    max_principal_pa: np.ndarray
    opening_pa: np.ndarray
    cage_angle_rad: np.ndarray
    settle_s: float = 0.0

    def measure(self, name: str) -> np.ndarray:
        """The series of a stress measure by name (``STRESS_MEASURES``)."""
        series = {
            "von_mises": self.von_mises_pa,
            "max_principal": self.max_principal_pa,
            "opening": self.opening_pa,
        }
        if name not in series:
            from workbench.errors import ConfigError

            raise ConfigError("sigma_measure", name, f"one of {list(series)}")
        return series[name]

    @property
    def samples(self) -> int:
        return int(np.size(self.time_s))


@dataclass
class CycleSpectrum:
    """Rainflow cycles (block loading): ranges and means (Pa), counts (1 or 0.5 per cycle).

    ``block_s`` is the duration of the counted block, so that cycles per second of
    service = counts.sum() / block_s; ``source`` says how the block was obtained.
    """

    ranges_pa: np.ndarray
    means_pa: np.ndarray
    counts: np.ndarray
    block_s: float
    source: str = ""

    @property
    def maxima_pa(self) -> np.ndarray:
        return self.means_pa + 0.5 * self.ranges_pa

    @property
    def minima_pa(self) -> np.ndarray:
        return self.means_pa - 0.5 * self.ranges_pa

    @property
    def n_cycles(self) -> float:
        return float(np.sum(self.counts))


@dataclass
class StressStatistic:
    """One statistic of the root stress with its bootstrap 95 % confidence interval (Pa)."""

    name: str  # e.g. "median_per_revolution_max", "p99.9", "gumbel_return_level"
    value_pa: float
    ci95_pa: tuple[float, float]
    n_revolutions: int
    settle_s: float
    measure: str


@dataclass
class CrackLoading:
    """The loading of the crack of one case, as the fracture stage consumes it.

    time_s, sigma_pa   the root-stress history of the selected measure (Pa) the report plots
    measure            its name (``STRESS_MEASURES``)
    sigma_ref_pa       the stress the paper-form life uses (the statistic in the dynamic chain,
                       the static peak in the static chain)
    statistic          the statistic behind ``sigma_ref_pa`` with its CI (None for static)
    cycles             rainflow spectrum of the signed opening stress (None: one 0 -> sigma_ref cycle)
    instants_s         name -> time of the instants that matter ("t_max", ...)
    root_tensors_pa    name -> (k, 6) root-element stress at that instant
    displacement_m     name -> (3 n_nodes,) displacement field at that instant (for K)
    interface_loads_n  name -> (r, 3) interface forces at that instant (for the growth loop),
                       cage frame, rows in the order of ``interface_names``
    interface_names    (r,) the interface patch names (``reduction.interfaces.find_interfaces``)
    cage_speed_rad_s   name -> cage angular speed at that instant (the centrifugal load)
    source             "dynamic" or "static", and what produced it
    root_element_ids   (k,) the mesh elements of the rows of ``root_tensors_pa``
    peak_element_voigt_pa (nt, 6) history of the root element that peaks at "t_max" (None: not kept)
    """

    time_s: np.ndarray
    sigma_pa: np.ndarray
    measure: str
    sigma_ref_pa: float
    source: str
    statistic: StressStatistic | None = None
    cycles: CycleSpectrum | None = None
    settle_s: float = 0.0
    instants_s: dict[str, float] = field(default_factory=dict)
    root_tensors_pa: dict[str, np.ndarray] = field(default_factory=dict)
    displacement_m: dict[str, np.ndarray] = field(default_factory=dict)
    interface_loads_n: dict[str, np.ndarray] = field(default_factory=dict)
    interface_names: tuple[str, ...] = ()
    cage_speed_rad_s: dict[str, float] = field(default_factory=dict)
    root_element_ids: np.ndarray | None = None
    peak_element_voigt_pa: np.ndarray | None = None


# ----------------------------------------------------------------- issue 19 contracts
# The public JSON keys of ``study --json`` cases and ``result.json`` (kept stable): the
# K-based crack loading, the cage-motion class, and the life built from that K.

CAGE_MOTION_CLASSES = ("land_guided", "whirl", "circling", "unsettled")


@dataclass
class KSteps:
    """K_I, K_II, K_III (Pa sqrt m) along the crack front at every accepted integrator step.

    Each is a linear functional of the reduced state (mode-acceleration form), evaluated
    beside the root stress on the same ``step`` dimension:

        K(t) = K_q q(t) + K_f f_iface(t) + Omega(t)^2 K_cf

    time_s     (ns,) the step times (those of ``RootStressSteps``)
    K_I_pa     (ns, nf) signed K_I at each of the nf front stations (K_I <= 0: closed)
    K_II_pa    (ns, nf), K_III_pa (ns, nf)
    station_s_m (nf,) arc length of the stations along the front
    """

    time_s: np.ndarray
    K_I_pa: np.ndarray
    K_II_pa: np.ndarray
    K_III_pa: np.ndarray
    station_s_m: np.ndarray

    @property
    def K_I_front_max_pa(self) -> np.ndarray:
        """(ns,) the front maximum of K_I at each step."""
        return np.max(self.K_I_pa, axis=1)

    @property
    def K_I_front_mean_pa(self) -> np.ndarray:
        """(ns,) the front average of K_I at each step."""
        return np.mean(self.K_I_pa, axis=1)


@dataclass
class CrackLoadingSummary:
    """The crack loading of one case from K (public JSON ``crack_loading``; MPa, MPa sqrt m, mm).

    K_I_max_mpa_sqrt_m      the statistic (median over revolutions) of the per-revolution
                            maximum of the front-maximum K_I
    K_I_max_ci95_mpa_sqrt_m its bootstrap 95 % CI
    delta_K_mpa_sqrt_m      the per-revolution Delta K with closure: K_max - max(K_min, 0)
    R                       K_min / K_max (0 where K_min <= 0: the closed part does not count)
    sigma_nominal_mpa       the nominal stress at the crack site K / (Y sqrt(pi a))
    notch_root_opening_mpa  the signed opening stress at the notch root (initiation)
    plastic_zone_mm         (1 / 2 pi) (K_max / sigma_y)^2
    lefm_valid              plastic zone small against depth and ligament
    """

    K_I_max_mpa_sqrt_m: float | None = None
    K_I_max_ci95_mpa_sqrt_m: list[float] | None = None
    delta_K_mpa_sqrt_m: float | None = None
    R: float | None = None
    sigma_nominal_mpa: float | None = None
    notch_root_opening_mpa: float | None = None
    plastic_zone_mm: float | None = None
    lefm_valid: bool | None = None
    extra: dict = field(default_factory=dict)


@dataclass
class CageMotion:
    """The cage's motion class over the settled window (public JSON ``cage_motion``).

    class_              one of ``CAGE_MOTION_CLASSES`` (JSON key ``class``)
    eccentricity_ratio  median |e| / guide clearance of the cage centre
    whirl_to_cage       whirl frequency of the centre orbit / cage rotation frequency
    """

    class_: str = "unsettled"
    eccentricity_ratio: float | None = None
    whirl_to_cage: float | None = None
    extra: dict = field(default_factory=dict)

    def to_json(self) -> dict:
        return {
            "class": self.class_,
            "eccentricity_ratio": self.eccentricity_ratio,
            "whirl_to_cage": self.whirl_to_cage,
            **self.extra,
        }
