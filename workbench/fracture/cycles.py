"""Stress cycles of a life: load ratio, the range that grows a crack, and the rainflow count of a
stress history (Pa) as a ``contracts.CycleSpectrum``.

The count itself is the post stage's one rainflow (``workbench.post.cycles.rainflow_cycles_of``,
ASTM E1049-85 sec. 5.4.4 via the ``rainflow`` package); this module adds the checks a
user-given history needs and returns the one cycle record.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from workbench.contracts import CycleSpectrum
from workbench.errors import ConfigError
from workbench.post.cycles import rainflow_cycles_of


def load_ratio(sigma_max: float, sigma_min: float) -> float:
    """R = σ_min / σ_max."""
    return sigma_min / sigma_max


def stress_range(sigma_max: float, sigma_min: float, include_compression: bool = False) -> float:
    """Δσ of a cycle. With ``include_compression=False`` the compressive part is dropped
    (Δσ = σ_max - max(σ_min, 0)): a closed crack does not grow (usual LEFM practice for
    non-welded metal, e.g. NASGRO's ΔK for R < 0 with zero closure; assumed)."""
    if include_compression:
        return sigma_max - sigma_min
    return max(sigma_max, 0.0) - max(sigma_min, 0.0)


def rainflow_cycles(
    history: Sequence[float], block_s: float = 0.0, source: str = "rainflow of a stress history"
) -> CycleSpectrum:
    """Rainflow cycles (ASTM E1049-85 §5.4.4, one pass, the residue as half cycles) of a stress
    history (Pa): ``ConfigError`` for an empty history or a non-finite sample."""
    h = np.asarray(history, float).ravel()
    if h.size == 0:
        raise ConfigError("history", "[]", "the stress history is empty")
    if not np.all(np.isfinite(h)):
        raise ConfigError("history", "non-finite samples", "every stress sample must be finite")
    ranges, means, counts = rainflow_cycles_of(h, closed_block=False)
    return CycleSpectrum(ranges, means, counts, block_s, source)
