"""The quick studies stay meaningful (issue 12, item 7).

``workbench study studies/crack_depth.toml --quick`` is the README's main job. It runs on a
coarse mesh with few modes, but its statistic must come from the steady running: after a
settle window (a rigid-cage warm-up while the cage whirl settles) and over at least three
complete cage revolutions. A 2 ms run ends before the cage has turned once.

Fast: the quick configs of every study give at least three revolutions after the settle
window at the configured speeds (epicyclic cage speed written out here), and share their
quick settings. Slow: the quick depth study end to end through the CLI (``--json``): every
case takes its statistic after the settle window, over at least three revolutions, and the
statistic rises with depth.
"""

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from workbench.study import load_study
from workbench.study.pipeline import duration_of

REPO = Path(__file__).resolve().parents[1]
QUICK_STUDIES = (
    "crack_depth",
    "crack_angle",
    "crack_location",
    "radial_load",
    "sharp_vs_slot",
    "mesh_independence",
)
REVOLUTIONS = 3  # issue 12, item 7: the quick statistic spans at least three cage revolutions
# The cage whirl of the N1013 case settles after 30-40 ms (issue 12, measured on the 1.5 mm
# mesh): the settle window of a quick run is at least that long.
WHIRL_SETTLE_S = 0.04
# The cage runs slower than epicyclic by its slip: 0.26 % measured at the paper's operating
# point (docs/theory/dynamics.md); the revolutions are counted at a speed 2 % below epicyclic.
SLIP_ALLOWANCE = 0.02


def epicyclic_cage_speed_rpm(inner_rpm: float, roller_d_mm: float, pitch_d_mm: float) -> float:
    """Cage speed of a rolling bearing, outer ring fixed, pure rolling:

    n_c = n_i (1 - Dw / dm) / 2        (Harris & Kotzalas, Rolling Bearing Analysis, ch. 8)
    """
    return 0.5 * inner_rpm * (1.0 - roller_d_mm / pitch_d_mm)


def revolutions_after_settle(cfg, settings) -> float:
    """Cage revolutions between the settle time (the rigid warm-up's end, where the flexible
    cage starts and its record begins) and the end of the run, at the slowest plausible speed."""
    n_c = epicyclic_cage_speed_rpm(
        cfg.operating.inner_speed_rpm,
        cfg.bearing.roller_diameter_mm,
        cfg.bearing.pitch_diameter_mm,
    )
    settle = cfg.dynamics.warmup_s
    end = cfg.dynamics.warmup_s + duration_of(cfg, settings)
    return (end - settle) * n_c * (1.0 - SLIP_ALLOWANCE) / 60.0


def test_epicyclic_cage_speed_of_the_paper_bearing():
    # N1013: Dw = 8 mm, dm = 82.46 mm at 6000 r/min -> 2708.9 r/min, 22.1 ms per revolution
    assert epicyclic_cage_speed_rpm(6000.0, 8.0, 82.46) == pytest.approx(2708.9, abs=0.05)


@pytest.mark.parametrize("name", QUICK_STUDIES)
def test_quick_run_covers_three_revolutions_after_its_settle_window(name):
    study = load_study(REPO / "studies" / f"{name}.toml", quick=True)
    assert study.settings.chain == "dynamic"
    # a statistic of the per-step record after the settle window, not the sample maximum
    assert study.settings.statistic != "max", study.settings.statistic
    for case in study.cases:
        cfg = case.config
        assert cfg.dynamics.warmup_s >= WHIRL_SETTLE_S, (name, case.label)
        revs = revolutions_after_settle(cfg, study.settings)
        assert revs >= REVOLUTIONS, (name, case.label, revs)


def test_the_old_two_millisecond_quick_run_is_refused_by_this_check():
    study = load_study(REPO / "studies" / "crack_depth.toml", quick=True)
    case = study.cases[0]
    short = type(study.settings)(**{**vars(study.settings), "duration_s": 0.002})
    assert revolutions_after_settle(case.config, short) < 1.0


def test_quick_studies_share_their_quick_settings():
    """The quick dynamics, reduction and statistic are the same in every study (the quick
    mesh too, except the mesh-independence study, which sweeps it)."""
    ref = load_study(REPO / "studies" / "crack_depth.toml", quick=True)
    ref_cfg = ref.cases[0].config
    for name in QUICK_STUDIES:
        study = load_study(REPO / "studies" / f"{name}.toml", quick=True)
        assert study.settings.statistic == ref.settings.statistic, name
        assert study.settings.duration_s == ref.settings.duration_s, name
        for case in study.cases:
            cfg = case.config
            assert cfg.dynamics == ref_cfg.dynamics, (name, case.label)
            assert cfg.reduction == ref_cfg.reduction, (name, case.label)
            mesh, ref_mesh = cfg.mesh, ref_cfg.mesh
            if name == "mesh_independence":
                mesh = type(mesh)(**{**vars(mesh), "size_mm": ref_mesh.size_mm})
            assert mesh == ref_mesh, (name, case.label)


@pytest.mark.slow
def test_quick_depth_study_statistic_after_settle_over_three_revolutions(tmp_path):
    """The README's main job, end to end through the CLI from a cold cache."""
    env = dict(
        os.environ,
        PYTHONPATH=os.pathsep.join([str(REPO), os.environ.get("PYTHONPATH", "")]),
        WORKBENCH_CACHE=str(tmp_path / "cache"),
        MPLBACKEND="Agg",
    )
    cmd = [sys.executable, "-m", "workbench.commands", "study", "studies/crack_depth.toml"]
    cmd += ["--quick", "--json", "--no-progress", "--results", str(tmp_path / "results")]
    proc = subprocess.run(cmd, cwd=REPO, env=env, capture_output=True, text=True, timeout=3600)
    assert proc.returncode == 0, proc.stderr[-2000:]
    summary = json.loads(proc.stdout)
    cases = summary["cases"]
    assert [c["params"]["cracks[0].depth_mm"] for c in cases] == [0.47, 0.94, 1.41, 1.88]
    for c in cases:
        assert c["status"] == "ok", (c["label"], c["reason"])
        assert c["t_of_max_s"] >= c["settle_s"], c
        assert c["n_revolutions"] >= REVOLUTIONS, c
    sigma = [c["sigma_max_mpa"] for c in cases]
    assert all(b > a for a, b in zip(sigma, sigma[1:], strict=False)), sigma
