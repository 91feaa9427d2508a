"""Cache-state independence (issue 21, docs/reliability.md class 7): a case's result is a function
of its stage keys alone, whatever the caches held when it ran.

The same one-case study is run three ways, each in a fresh interpreter: cold (every stage
computed, the mesh by gmsh in the same process), with the mesh pre-built by ``workbench mesh``
in another process (the study reads it back), and resumed from the stored reduction (the
dynamics and post entries removed, the reduction read back from its cache). The bytes of the
results must agree: ``fields.npz``, every variable of ``dataset.nc``, ``table.csv``.

Before the fix they did not: gmsh loads GNU OpenMP and sets its thread count to 1, and MKL
PARDISO then ran on that runtime with 1 thread in a cold process, on Intel OpenMP with 2
threads in a warm one; the reduction basis differed by ~1e-10 and the impact dynamics made 8 %
of it on the quick study's stress. ``MKL_THREADING_LAYER=GNU`` restores that behaviour (the
second test shows it is what breaks the bits).
"""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parents[1]

CASE_TOML = """
[mesh]
size_mm = 3.0
crack_front_size_mm = 0.3
refinement_radius_mm = 1.0

[reduction]
n_modes = 6

[dynamics]
duration_s = 0.001
output_rate_hz = 20000.0
"""
STUDY_TOML = (
    """
[study]
name = "state"
parameter = "cracks[0].depth_mm"
values = [1.41]
render = false
"""
    + CASE_TOML
)


def _env(cache: Path, extra: dict | None = None) -> dict:
    env = dict(os.environ, PYTHONPATH=str(ROOT), WORKBENCH_CACHE=str(cache), MPLBACKEND="Agg")
    env.pop("MKL_THREADING_LAYER", None)
    env.update(extra or {})
    return env


def _run(argv, env):
    out = subprocess.run(
        [sys.executable, "-m", "workbench.commands", *map(str, argv)],
        env=env,
        capture_output=True,
        text=True,
        timeout=1800,
    )
    assert out.returncode == 0, out.stderr[-2000:]
    return out


def _arrays(results: Path) -> dict:
    from workbench.dynamics.results import SimulationResult

    folder = results / "state"
    case = next((folder / "cases").iterdir())
    out = {"fields.npz": (case / "fields.npz").read_bytes()}
    ds = SimulationResult.load(case / "dataset.nc").dataset
    for k in sorted(ds.variables):
        out[f"dataset/{k}"] = np.asarray(ds[k].values).tobytes()
    out["table.csv"] = (folder / "table.csv").read_bytes()
    return out


def _three_ways(tmp_path: Path, extra_env: dict | None = None) -> tuple[dict, dict, dict]:
    study = tmp_path / "state.toml"
    study.write_text(STUDY_TOML)
    case = tmp_path / "case.toml"
    case.write_text(CASE_TOML + "\n[[cracks]]\ndepth_mm = 1.41\nwidth_mm = 0.1\n")
    cold_cache, warm_cache = tmp_path / "cold", tmp_path / "warm"
    run = ["study", study, "--no-progress", "--results"]
    _run([*run, tmp_path / "A"], _env(cold_cache, extra_env))
    _run(["mesh", case, "--json"], _env(warm_cache, extra_env))  # the mesh built elsewhere
    _run([*run, tmp_path / "B"], _env(warm_cache, extra_env))
    # resumed from the stored reduction: the study's own entries (dynamics, post) removed
    shutil.rmtree(cold_cache / "study")
    _run([*run, tmp_path / "C"], _env(cold_cache, extra_env))
    return _arrays(tmp_path / "A"), _arrays(tmp_path / "B"), _arrays(tmp_path / "C")


@pytest.mark.slow
def test_cold_prebuilt_and_resumed_give_the_same_bytes(tmp_path):
    cold, prebuilt, resumed = _three_ways(tmp_path)
    assert cold.keys() == prebuilt.keys() == resumed.keys()
    assert [k for k in cold if cold[k] != prebuilt[k]] == []
    assert [k for k in cold if cold[k] != resumed[k]] == []


@pytest.mark.slow
def test_gnu_openmp_mkl_breaks_the_bits(tmp_path):
    """The mechanism: with MKL on gmsh's GNU OpenMP the cold and pre-built runs differ."""
    cold, prebuilt, _ = _three_ways(tmp_path, {"MKL_THREADING_LAYER": "GNU"})
    assert cold["fields.npz"] != prebuilt["fields.npz"]
