"""Convergence protocol (workbench converge) on synthetic runners with known behaviour."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pytest

from workbench.contracts import RootStressSteps, StressStatistic
from workbench.errors import ConfigError
from workbench.study.convergence import (
    ProtocolOptions,
    ProtocolSettings,
    load_protocol,
    refinement_converged,
    run_protocol,
)

ROOT = Path(__file__).resolve().parents[1]
OMEGA = 283.0  # rad/s, the N1013 cage at 2705 r/min
PERIOD = 2 * math.pi / OMEGA


def _synthetic_runner(calls):
    """Per-revolution maxima = 100 MPa (1 + 3000 rtol + 20 Hz / cutoff) + small Gumbel scatter.

    rtol 1e-4 -> +30 %, 1e-5 -> +3 %, 1e-6 -> +0.3 %: the protocol must refine rtol twice.
    The cutoff bias (2 % at 1 kHz) and the duration (sampling only) are already converged."""

    def run(s: ProtocolSettings) -> RootStressSteps:
        calls.append(s)
        n_rev = int(s.duration_s / PERIOD)
        rng = np.random.default_rng(int(1e6 * s.duration_s) + int(1e9 * s.rtol))
        level = 100e6 * (1 + 3000 * s.rtol + 20.0 / s.modes_cutoff_hz)
        maxima = level + 0.3e6 * rng.gumbel(size=n_rev)
        t = np.linspace(0.0, n_rev * PERIOD, n_rev * 50 + 1)
        sigma = 0.5 * level + 0.1 * level * np.sin(3 * OMEGA * t)
        for k in range(n_rev):
            sigma[k * 50 + 17] = maxima[k]
        return RootStressSteps(t, sigma, sigma, sigma, OMEGA * t, settle_s=0.0)

    return run


def _defaults(rtol=1e-4):
    return ProtocolSettings(rtol=rtol, duration_s=0.3, modes_cutoff_hz=1000.0, settle_s=0.0)


def test_protocol_refines_until_the_statistic_stops_moving():
    calls = []
    res = run_protocol(_synthetic_runner(calls), _defaults(), n_boot=300)
    assert res.converged
    d = res.as_dict()
    json.dumps(d)
    settings = [s["setting"] for s in d["steps"]]
    # rtol: 1e-4 -> 1e-5 moves 21 % (not converged), 1e-5 -> 1e-6 moves 2.6 % (converged)
    assert settings == ["defaults", "rtol", "rtol", "duration_s", "modes_cutoff_hz"]
    rt = [s for s in d["steps"] if s["setting"] == "rtol"]
    assert rt[0]["converged"] is False and rt[1]["converged"] is True
    expected = (100 * (1 + 3000e-6 + 0.02) - 100 * (1 + 3000e-5 + 0.02)) / (100 * (1 + 0.03 + 0.02))
    assert rt[1]["change"] == pytest.approx(expected, abs=0.005)
    assert rt[0]["setting_value"] == pytest.approx(1e-5) and rt[1][
        "setting_value"
    ] == pytest.approx(1e-6)
    # the accepted rtol (1e-5: its refinement did not move the statistic) is carried on
    assert res.converged_settings.rtol == pytest.approx(1e-5)
    assert calls[3].rtol == pytest.approx(1e-5) and calls[3].duration_s == pytest.approx(0.6)
    assert calls[4].modes_cutoff_hz == pytest.approx(1500.0) and calls[
        4
    ].duration_s == pytest.approx(0.3)
    assert set(d) >= {"converged", "statistic", "steps", "defaults"}
    for s in d["steps"]:
        assert {"setting", "value_mpa", "ci95_mpa", "change"} <= set(s)
    assert "rtol" in res.table() and "converged: yes" in res.table()


def test_protocol_reports_not_converged_when_refinements_run_out():
    res = run_protocol(_synthetic_runner([]), _defaults(), max_refinements=1, n_boot=300)
    assert not res.converged
    assert res.per_setting == {"rtol": False, "duration_s": True, "modes_cutoff_hz": True}


def _stat(v, lo, hi):
    return StressStatistic(
        "median_per_revolution_max", v * 1e6, (lo * 1e6, hi * 1e6), 10, 0.0, "von_mises"
    )


def test_criterion_is_ci_or_tolerance():
    cur = _stat(100.0, 90.0, 112.0)
    assert refinement_converged(cur, _stat(108.0, 0, 0), 0.05) == (
        True,
        pytest.approx(0.08),
    )  # inside CI
    assert refinement_converged(cur, _stat(113.0, 0, 0), 0.05)[0] is False  # outside CI, 13 %
    narrow = _stat(100.0, 99.5, 100.5)
    assert refinement_converged(narrow, _stat(104.0, 0, 0), 0.05)[0] is True  # 4 % < 5 %
    assert refinement_converged(narrow, _stat(94.0, 0, 0), 0.05)[0] is False  # -6 %


def test_protocol_file_and_options():
    opts, case = load_protocol(ROOT / "studies" / "convergence.toml")
    assert opts.statistic == "median_per_revolution_max" and opts.duration_s == pytest.approx(0.3)
    assert case["size_mm"] == pytest.approx(1.5)
    with pytest.raises(ConfigError, match="convergence.tolerance"):
        ProtocolOptions(tolerance=1.5).validate()
    with pytest.raises(ConfigError, match="convergence.statistic"):
        ProtocolOptions(statistic="max").validate()
    with pytest.raises(ConfigError, match="setting"):
        _defaults().refined("mesh")


def test_converge_command_is_registered(tmp_path):
    from workbench.commands.main import build_parser

    args = build_parser().parse_args(
        ["converge", "--size", "1.5", "--rtol", "1e-6", "--json", "-o", str(tmp_path / "c.json")]
    )
    assert args.func.__name__ == "cmd_converge" and args.rtol == 1e-6 and args.size == 1.5


def test_bad_protocol_option_is_one_line_error(capsys):
    from workbench.commands.main import main

    assert main(["converge", "--tolerance", "2"]) == 2
    assert "convergence.tolerance" in capsys.readouterr().err


def test_converge_command_writes_convergence_json(tmp_path, monkeypatch, capsys):
    """The command's plumbing (options, defaults from the case, JSON file and stdout) with the
    mesh/reduction and the dynamics replaced by fast stand-ins."""
    import workbench.reduction.cache as red_cache
    import workbench.study.convergence as conv
    from workbench.commands.main import main

    class _Reduced:
        frequencies_hz = np.linspace(1e3, 60e3, 40)

    seen = {}

    def fake_runner(cfg, reduced, record=None):
        seen["cutoff_default"] = conv.default_cutoff_hz(cfg, reduced)
        if record is not None:
            record["history_source"] = "dense_history"
        return _synthetic_runner([])

    monkeypatch.setattr(red_cache, "reduced_cage_for_config", lambda *a, **k: (None, _Reduced()))
    monkeypatch.setattr(conv, "simulate_runner", fake_runner)
    out = tmp_path / "convergence.json"
    rc = main(
        [
            "converge",
            "--rtol",
            "1e-4",
            "--duration",
            "0.3",
            "--settle",
            "0",
            "--n-boot",
            "200",
            "--json",
            "-o",
            str(out),
        ]
    )
    assert rc == 0
    printed = json.loads(capsys.readouterr().out)
    written = json.loads(out.read_text())
    assert printed == written and written["converged"] is True
    assert written["defaults"]["rtol"] == 1e-4 and written["defaults"]["duration_s"] == 0.3
    # the 30th of the 40 modes: simulate's default basis
    assert written["defaults"]["modes_cutoff_hz"] == pytest.approx(
        _Reduced.frequencies_hz[29], rel=1e-6
    )
    assert written["history_source"] == "dense_history" and written["notes"]
    assert [s["setting"] for s in written["steps"]][:3] == ["defaults", "rtol", "rtol"]
