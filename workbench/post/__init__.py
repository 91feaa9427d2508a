"""Stage: post-processing of the crack-root stress history (dynamics -> post -> fracture).

``statistics``  per-revolution extremes and the loading statistics with bootstrap 95 %
                confidence intervals (median of per-revolution maxima / minima,
                time-weighted p99.9, ML Gumbel return level)
``cycles``      rainflow counting (ASTM E1049-85) of the signed opening stress into a
                ``contracts.CycleSpectrum`` for block-loading life
``history``     a ``contracts.RootStressSteps`` from a dynamics result
``loading``     the ``contracts.CrackLoading`` of a case: static chain, dynamic chain, per-step record
``nodal``       the nodal-averaged crack-root stress (as post-processors show) beside the
                element maximum
``plots``       report figures (per-revolution maxima with band, rainflow matrix, tornado)

Definitions, estimators and sources: docs/theory/statistics.md.
"""

from __future__ import annotations

from workbench.post.cycles import (
    rainflow_matrix,
    rainflow_spectrum,
    spectrum_of_steps,
    spectrum_table,
)
from workbench.post.history import steps_from_history, steps_from_result
from workbench.post.loading import (
    dynamic_crack_loading,
    representative_instants,
    static_crack_loading,
    steps_crack_loading,
)
from workbench.post.nodal import NodalRootStress, nodal_averaged_root_stress, patch_average
from workbench.post.plots import plot_rainflow_matrix, plot_revolution_maxima, plot_tornado
from workbench.post.statistics import (
    STATISTICS,
    RevolutionExtremes,
    loading_statistic,
    revolution_extremes,
    statistic_as_dict,
    statistics_summary,
)

__all__ = [
    "NodalRootStress",
    "nodal_averaged_root_stress",
    "patch_average",
    "STATISTICS",
    "RevolutionExtremes",
    "dynamic_crack_loading",
    "loading_statistic",
    "plot_rainflow_matrix",
    "plot_revolution_maxima",
    "plot_tornado",
    "rainflow_matrix",
    "rainflow_spectrum",
    "representative_instants",
    "revolution_extremes",
    "spectrum_of_steps",
    "spectrum_table",
    "static_crack_loading",
    "steps_crack_loading",
    "statistic_as_dict",
    "statistics_summary",
    "steps_from_history",
    "steps_from_result",
]
