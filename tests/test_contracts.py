"""The reduced-cage contract is complete: the real class and the test double implement every
declared name, every name the consumers read is declared, and a missing name fails."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

from workbench.config import n1013
from workbench.config.reduction import ReductionOptions
from workbench.contracts import REDUCED_CAGE_NAMES, ReducedCageLike
from workbench.fe import FEModel
from workbench.reduction import reduce_cage
from workbench.testing import (
    SyntheticRingCage,
    TwoModeCage,
    missing_contract_names,
    synthetic_cage,
)

PACKAGE = Path(__file__).resolve().parents[1] / "workbench"
# the modules that receive a reduced cage through the contract (a ReducedCage or the double)
CONSUMERS = sorted(PACKAGE.glob("dynamics/*.py")) + [PACKAGE / "post" / "influence.py"]


@pytest.fixture(scope="module")
def reduced():
    mesh = synthetic_cage(n_pockets=6)
    opts = ReductionOptions(n_modes=8, n_guide_patches=4)
    return reduce_cage(mesh, FEModel(mesh, n1013().cage_material), opts)


@pytest.fixture(scope="module")
def ring():
    return SyntheticRingCage(n1013(), n_pairs=3, n_guide=4)


def test_the_contract_names_what_the_protocol_declares():
    # attributes, properties and methods all count (a property or method left out of the
    # list would let a double lack it unnoticed)
    for name in ("crack_normal", "n_modes", "guide_patch_index", "root_stress", "select"):
        assert name in REDUCED_CAGE_NAMES
    assert len(REDUCED_CAGE_NAMES) == len(set(REDUCED_CAGE_NAMES)) >= 20


DOUBLES = ["reduced", "reduced_selected", "ring", "ring_selected", "two_mode", "two_mode_selected"]


@pytest.mark.parametrize("which", DOUBLES)
def test_real_class_and_doubles_implement_the_whole_contract(which, reduced, ring):
    obj = {
        "reduced": lambda: reduced,
        "reduced_selected": lambda: reduced.select(count=4),
        "ring": lambda: ring,
        "ring_selected": lambda: ring.select(count=3),
        "two_mode": TwoModeCage,
        "two_mode_selected": lambda: TwoModeCage().select(count=1),
    }[which]()
    assert missing_contract_names(obj) == []
    assert isinstance(obj, ReducedCageLike)
    inv = obj.planar_invariants()
    n = obj.n_modes
    assert {k: np.shape(v) for k, v in inv.items()} == {
        "a": (n,),
        "P": (n, n),
        "G": (n, n),
        "c": (n,),
    }
    assert np.allclose(inv["G"], -inv["G"].T)  # skew (module docstring of dynamics.flexible)
    k = len(obj.root_element_ids)
    assert np.asarray(obj.root_front_mask).shape == (k,)
    assert np.asarray(obj.crack_normal).shape == (3,)
    p = len(obj.recovery_nodes)
    u = obj.recover_displacement(np.zeros(n))
    assert np.shape(u) == (p, 3)
    assert obj.recovery_operator().shape == (3 * p, n + 3 * len(obj.interface_names) + 1)


def test_guide_patch_index_of_the_double_lists_its_guide_patches_in_order(ring):
    names = list(ring.interface_names)
    assert [names[i] for i in ring.guide_patch_index] == [f"guide_{k}" for k in range(4)]


def test_every_name_a_consumer_reads_of_a_reduced_cage_is_declared():
    # `reduced.X` in the modules that take a reduced cage through the contract: X must be
    # a declared name, so that a consumer cannot start reading an undeclared one
    read = set()
    for path in CONSUMERS:
        read |= set(re.findall(r"\breduced\.([A-Za-z_]\w*)", path.read_text()))
    assert read, "no consumer found: the pattern no longer matches the code"
    assert sorted(read - set(REDUCED_CAGE_NAMES)) == []


def test_no_consumer_probes_a_reduced_cage_with_hasattr_or_getattr():
    probes = [
        f"{path.name}: {line.strip()}"
        for path in CONSUMERS
        for line in path.read_text().splitlines()
        if re.search(r"(hasattr|getattr)\((reduced|red|cage)\b", line)
    ]
    assert probes == []


def test_a_missing_name_fails_instead_of_falling_back(ring):
    from workbench.dynamics.flexible import cage_body_from_reduced
    from workbench.post.influence import root_measures

    class Lacking:
        """The ring without its crack normal and its planar invariants (a misspelt name)."""

        def __init__(self, inner):
            self._inner = inner

        def __getattr__(self, name):
            if name in ("crack_normal", "planar_invariants"):
                raise AttributeError(name)
            return getattr(self._inner, name)

    lacking = Lacking(ring)
    assert missing_contract_names(lacking) == ["crack_normal", "planar_invariants"]
    with pytest.raises(AttributeError, match="crack_normal"):
        root_measures(lacking, np.zeros((1, 6)))
    with pytest.raises(AttributeError, match="planar_invariants"):
        cage_body_from_reduced(lacking)
