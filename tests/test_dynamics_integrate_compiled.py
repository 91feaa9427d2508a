"""The numba kernel (workbench.dynamics.compiled) reproduces the numpy reference model."""

from __future__ import annotations

import numpy as np
import pytest

from workbench.config import n1013
from workbench.dynamics.flexible import cage_body_from_reduced
from workbench.dynamics.model import BearingModel
from workbench.testing import SyntheticRingCage


def _state(model, rng):
    y, _ = model.quasi_static_state()
    lay = model.layout
    y[lay.pos("cage")] += [
        3e-5,
        -2.4e-4,
        0.0014,
    ]  # rollers on pocket walls, guide film closed (eps > 0.95)
    y[lay.vel("cage")][:2] = [0.01, -0.02]
    y[lay.vel("radius")] += rng.normal(size=model.n_rollers) * 0.01
    y[lay.vel("inner")] = [0.003, -0.004]
    if lay.n_modes:
        y[lay.pos("modal")] = rng.normal(size=lay.n_modes) * 1e-6
        y[lay.vel("modal")] = rng.normal(size=lay.n_modes) * 1e-3
    return y


VARIANTS = {
    "defaults": {},
    "hunt_crossley+ehl": {"damping_law": "hunt_crossley", "traction_law": "ehl"},
    "ehl_limited_shear": {"traction_law": "ehl_limited_shear"},
    "no film, no drag": {"eta": 0.0, "drag": False, "cage_drag": False},
    "no pocket friction": {"pocket_friction": False},
}


@pytest.mark.parametrize("flexible", [False, True])
@pytest.mark.parametrize("variant", list(VARIANTS))
def test_compiled_rhs_equals_numpy_reference(flexible, variant):
    cfg = n1013()
    cage = cage_body_from_reduced(SyntheticRingCage(cfg, n_pairs=3)) if flexible else None
    model = BearingModel.from_config(cfg, cage=cage)
    for k, v in VARIANTS[variant].items():
        setattr(model.laws, k, v)
    model.refresh()
    y = _state(model, np.random.default_rng(3))
    ref = model.evaluate(0.0, y)
    got = model.compiled.rhs(0.0, y)
    # same equations, different operation order: agreement to round-off
    assert np.max(np.abs(got - ref)) <= 1e-11 * np.max(np.abs(ref))
