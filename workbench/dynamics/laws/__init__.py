"""Force laws of the bearing dynamics, each a small function with its equation and source.

Every law is vectorised over contacts and returns its value only: the model's Jacobian
is a finite difference of the compiled kernel (``compiled.py``, which inlines the same
equations for numba), so no analytic derivative is needed. Registries that the model
dispatches through:

* ``CONTACT_STIFFNESS``: ``"palmgren"``, ``"iso_ts16281"`` (roller-race K of Q = K delta^(10/9))
* ``TRACTION_LAWS``:     ``"stepped_coulomb"`` (the paper), ``"ehl"``, ``"ehl_limited_shear"`` (in the SRR)

The contact damping (``hunt_crossley_contact``, ``linear_ramp_damping``), the guide film
(``short_bearing_guide``, ``guide_patch_forces``) and the drag laws are called by name
from ``ContactLaws`` / ``BearingModel`` (one choice each in the config).

Equations, units and sources: docs/theory/dynamics-laws.md.
"""

from workbench.dynamics.laws.contact import (
    CONTACT_STIFFNESS,
    HERTZ_LINE_EXPONENT,
    hertz_line_contact,
    hunt_crossley_contact,
    line_contact_stiffness_iso_ts16281,
    line_contact_stiffness_palmgren,
    linear_ramp_damping,
    reduced_modulus,
    scale_stiffness_to_materials,
    series_stiffness,
)
from workbench.dynamics.laws.drag import (
    cage_drag_torque,
    roller_drag,
    roller_spin_drag_torque,
)
from workbench.dynamics.laws.guidance import (
    short_bearing_guide,
)
from workbench.dynamics.laws.traction import (
    ROLLING_SPEED_LAWS,
    TRACTION_LAWS,
    ehl_limited_shear,
    ehl_traction,
    step_blend,
    stepped_friction,
)

__all__ = [
    "CONTACT_STIFFNESS",
    "HERTZ_LINE_EXPONENT",
    "ROLLING_SPEED_LAWS",
    "TRACTION_LAWS",
    "cage_drag_torque",
    "ehl_limited_shear",
    "ehl_traction",
    "hertz_line_contact",
    "hunt_crossley_contact",
    "line_contact_stiffness_iso_ts16281",
    "line_contact_stiffness_palmgren",
    "linear_ramp_damping",
    "reduced_modulus",
    "roller_drag",
    "roller_spin_drag_torque",
    "scale_stiffness_to_materials",
    "series_stiffness",
    "short_bearing_guide",
    "step_blend",
    "stepped_friction",
]
