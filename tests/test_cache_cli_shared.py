"""One reduction cache: ``workbench reduce`` and ``simulate``'s flexible cage use the same entry."""

from __future__ import annotations

import json

import pytest

from workbench.commands.main import main
from workbench.storage import cache_info
from workbench.testing import synthetic_cage


@pytest.fixture()
def counted(tmp_path, monkeypatch):
    """A cache root, the synthetic cage in place of gmsh, and a count of the reductions computed."""
    import workbench.mesh as mesh_pkg
    import workbench.mesh.cache as mesh_cache
    import workbench.reduction.cache as red_cache

    monkeypatch.setenv("WORKBENCH_CACHE", str(tmp_path / "cache"))
    mesh = synthetic_cage(n_pockets=4)
    for mod in (mesh_pkg, mesh_cache):
        monkeypatch.setattr(mod, "build_cage_mesh", lambda cfg, **kw: (mesh, True))
    calls = []
    real = red_cache.reduce_cage

    def counting(*a, **kw):
        calls.append(1)
        return real(*a, **kw)

    monkeypatch.setattr(red_cache, "reduce_cage", counting)
    return calls


def _reduction_entries() -> int:
    return {f["name"]: f for f in cache_info()["folders"]}["reduction"]["entries"]


def test_reduce_and_simulate_share_one_entry_and_an_option_makes_another(counted, capsys):
    from workbench.config import n1013
    from workbench.reduction.cache import reduced_cage_for_config

    assert main(["reduce", "--json"]) == 0
    first = json.loads(capsys.readouterr().out)
    assert not first["cache_hit"] and len(counted) == 1 and _reduction_entries() == 1
    _, reduced = reduced_cage_for_config(n1013())  # what `workbench simulate` (flexible cage) loads
    assert len(counted) == 1, "simulate recomputed the reduction instead of reusing reduce's"
    assert reduced.meta["file"] == first["file"]
    assert main(["reduce", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["cache_hit"]
    # an option of the reduction is in the key: a new entry, a new computation
    assert main(["reduce", "--json", "--guide-patches", "16"]) == 0
    other = json.loads(capsys.readouterr().out)
    assert not other["cache_hit"] and other["file"] != first["file"]
    assert len(counted) == 2 and _reduction_entries() == 2
