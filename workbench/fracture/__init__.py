"""Stage: fracture."""

# Stress intensity (sif: displacement extrapolation, notch-root stress; compliance: energy check).
# Life (Paris law, critical size, threshold, rainflow, mixed mode), materials, calibration, fits.
from workbench.fracture.calibration import CalibrationResult, calibrate_paris, read_life_table
from workbench.fracture.compliance import ComplianceCheck, energy_release_rate, k_from_g
from workbench.fracture.fits import CubicFit, cubic_fit

# imported for its registration in sif.SIF_METHODS ("interaction_integral"; see sif.sif_method)
from workbench.fracture.interaction import interaction_integral
from workbench.fracture.life import (
    PAPER_EDGE_FACTOR,
    ConstantY,
    EdgeCrackStripY,
    LifeResult,
    TabulatedY,
    crack_growth_life,
    critical_crack_size,
    history_life,
    life_for_config,
    life_mm_mpa,
    make_geometry_factor,
    mts_kink_angle,
    paris_life_closed_form,
    paris_life_numeric,
    rainflow_cycles,
    tanaka_equivalent_delta_K,
)
from workbench.fracture.materials import (
    FractureMaterial,
    ParisLaw,
    ParisUnits,
    get_material,
    material_library,
)
from workbench.fracture.sif import (
    CageSIF,
    NotchRootStress,
    SIFResult,
    cage_sif,
    notch_root_stress,
    stress_intensity,
)

__all__ = [
    "CageSIF",
    "ComplianceCheck",
    "NotchRootStress",
    "SIFResult",
    "cage_sif",
    "energy_release_rate",
    "interaction_integral",
    "k_from_g",
    "notch_root_stress",
    "stress_intensity",
    "PAPER_EDGE_FACTOR",
    "CalibrationResult",
    "ConstantY",
    "CubicFit",
    "EdgeCrackStripY",
    "FractureMaterial",
    "LifeResult",
    "ParisLaw",
    "ParisUnits",
    "TabulatedY",
    "calibrate_paris",
    "crack_growth_life",
    "critical_crack_size",
    "cubic_fit",
    "get_material",
    "history_life",
    "life_for_config",
    "life_mm_mpa",
    "make_geometry_factor",
    "material_library",
    "mts_kink_angle",
    "paris_life_closed_form",
    "paris_life_numeric",
    "rainflow_cycles",
    "read_life_table",
    "tanaka_equivalent_delta_K",
]
