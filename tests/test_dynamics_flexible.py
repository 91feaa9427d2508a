"""Floating-frame flexible cage: conservation laws, synthetic ring cage, contract checks."""

from __future__ import annotations

import math

import numpy as np
import pytest

from workbench.config import n1013
from workbench.dynamics.flexible import cage_body_from_reduced
from workbench.errors import ConfigError
from workbench.testing import SyntheticRingCage
from workbench.verify.core import assert_case, run_case


def test_free_cage_conserves_angular_momentum():
    assert_case("dynamics.cage_angular_momentum")


def test_angular_momentum_case_fails_without_coriolis_terms():
    assert not all(r.passed for r in run_case("dynamics.cage_angular_momentum", drop_coriolis=True))


def test_synthetic_ring_modes_are_mass_normalised_and_inextensional():
    cfg = n1013()
    red = SyntheticRingCage(cfg, n_pairs=3)
    th = np.linspace(0, 2 * math.pi, 4001)[:-1]
    modes = red._modes_at(th)  # (nt, 3, n)
    R = cfg.bearing.pitch_diameter_mm * 1e-3 / 2
    mu = red.mass / (2 * math.pi * R)
    M = mu * R * (2 * math.pi / th.size) * np.einsum("tik,til->kl", modes[:, :2], modes[:, :2])
    assert np.allclose(M, np.eye(red.n_modes), atol=1e-9)
    # frequency ratio of the n = 3 and n = 2 free-ring modes (Blevins table 9-1)
    f2, f3 = red.frequencies_hz[0], red.frequencies_hz[2]
    assert f3 / f2 == pytest.approx((3 * 8 / math.sqrt(10)) / (2 * 3 / math.sqrt(5)), rel=1e-12)


def test_cage_body_needs_pocket_interfaces():
    cfg = n1013()
    red = SyntheticRingCage(cfg, n_pairs=2)
    red.interface_names = [f"guide_{k}" for k in range(len(red.interface_names))]
    with pytest.raises(ConfigError, match="interface_names"):
        cage_body_from_reduced(red, cfg.cage.pocket_walls)


def test_select_keeps_a_consistent_subset():
    red = SyntheticRingCage(n1013(), n_pairs=10).select(count=6)
    body = cage_body_from_reduced(red)
    assert body.n_modes == 6 and body.wall_modes["plus"].shape == (25, 2, 6)
    assert red.root_stress(np.zeros(6)).shape == (1, 6)


def test_pocket_reaction_opens_the_gap_through_the_modes():
    # Static modal response q = Q_q / omega^2 to the pocket reaction must move the loaded wall
    # away from the roller (positive compliance): a sign error in Phi^T F or in the gap would
    # make the wall move into the roller and the coupling unstable.
    from workbench.dynamics.model import BearingModel

    cfg = n1013()
    body = cage_body_from_reduced(SyntheticRingCage(cfg, n_pairs=10), cfg.cage.pocket_walls)
    model = BearingModel.from_config(cfg, cage=body)
    y, _ = model.quasi_static_state()
    lay = model.layout
    y[lay.pos("cage")] += [
        0.0,
        0.0,
        -0.003,
    ]  # cage lags 124 um > Cp: rollers press on the +theta walls
    terms = model._terms(0.0, y)
    assert np.count_nonzero(terms["Q"][2]) > 3
    for j in np.flatnonzero(terms["Q"][2] > 0)[:5]:
        # the static response to the reaction of this one contact alone (self-compliance)
        yq = y.copy()
        yq[lay.pos("modal")] = terms["modal"][j] / body.modal_stiffness
        opened = model._terms(0.0, yq)["delta"][2, j]
        assert opened < terms["delta"][2, j]
