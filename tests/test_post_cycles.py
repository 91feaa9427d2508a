"""Rainflow spectrum of the signed opening stress (ASTM E1049-85)."""

from __future__ import annotations

import numpy as np
import pytest

from workbench.contracts import RootStressSteps
from workbench.errors import ConfigError
from workbench.post.cycles import (
    rainflow_cycles_of,
    rainflow_matrix,
    rainflow_spectrum,
    spectrum_of_steps,
    spectrum_table,
)


def _as_table(ranges, means, counts):
    out = {}
    for r, m, n in zip(ranges, means, counts, strict=True):
        out[(round(float(r), 9), round(float(m), 9))] = out.get((round(r, 9), round(m, 9)), 0) + n
    return out


def test_astm_e1049_worked_example():
    """ASTM E1049-85 Fig. 6 / Table: history -2 1 -3 5 -1 3 -4 4 -2, single pass:
    range 3: 0.5, 4: 1.5, 6: 0.5, 8: 1.0, 9: 0.5 cycles."""
    r, m, n = rainflow_cycles_of([-2, 1, -3, 5, -1, 3, -4, 4, -2], closed_block=False)
    by_range = {}
    for ri, ni in zip(r, n, strict=True):
        by_range[ri] = by_range.get(ri, 0.0) + ni
    assert by_range == {3.0: 0.5, 4.0: 1.5, 6.0: 0.5, 8.0: 1.0, 9.0: 0.5}


def test_a_life_history_is_counted_by_the_same_rainflow_into_the_same_record():
    """``fracture.cycles.rainflow_cycles`` (a ``life --history`` block) gives the ASTM E1049-85
    counts as a ``CycleSpectrum``, the record of the post stage's spectra."""
    from workbench.contracts import CycleSpectrum
    from workbench.fracture.cycles import rainflow_cycles

    spec = rainflow_cycles([-2, 1, -3, 5, -1, 3, -4, 4, -2])
    assert isinstance(spec, CycleSpectrum)
    by_range = {}
    for ri, ni in zip(spec.ranges_pa, spec.counts, strict=True):
        by_range[ri] = by_range.get(ri, 0.0) + ni
    assert by_range == {3.0: 0.5, 4.0: 1.5, 6.0: 0.5, 8.0: 1.0, 9.0: 0.5}
    assert spec.n_cycles == 4.0 and spec.maxima_pa.max() == 5.0 and spec.minima_pa.min() == -4.0
    for bad in ([], [0.0, np.nan]):
        with pytest.raises(ConfigError, match="history"):
            rainflow_cycles(bad)


def _piecewise_history(reversals_per_block, n_blocks, dt_per_unit=1e-6, mean=0.0):
    """A piecewise-linear history through the given reversal values, repeated, sampled
    non-uniformly with every vertex on a sample (a rainflow count must see the vertices)."""
    vals = np.concatenate([np.tile(reversals_per_block, n_blocks), [reversals_per_block[0]]]) + mean
    t_v = np.concatenate([[0.0], np.cumsum(np.abs(np.diff(vals)) * dt_per_unit + 1e-5)])
    rng = np.random.default_rng(0)
    ts, ss = [], []
    for k in range(vals.size - 1):
        frac = np.sort(rng.uniform(0, 1, size=rng.integers(3, 12)))
        seg_t = t_v[k] + frac * (t_v[k + 1] - t_v[k])
        ts += [t_v[k], *seg_t]
        ss += [vals[k], *(vals[k] + frac * (vals[k + 1] - vals[k]))]
    ts.append(t_v[-1])
    ss.append(vals[-1])
    return np.asarray(ts), np.asarray(ss)


def test_known_spectrum_is_recovered_exactly_and_the_mean_is_kept():
    """Per block (one revolution): a 10 -> 130 MPa excursion with two 60 <-> 80 MPa cycles
    in its descent. Known spectrum per block: 1 x (range 120, mean 70), 2 x (20, 70)."""
    block = np.array([10.0, 130.0, 60.0, 80.0, 60.0, 80.0, 60.0]) * 1e6
    n_blocks = 9
    for mean in (0.0, 45e6):  # a centrifugal mean shifts the means, never the ranges
        t, s = _piecewise_history(block, n_blocks, mean=mean)
        spec = rainflow_spectrum(t, s, settle_s=0.0)
        got = spectrum_table(spec)
        m = 70.0 + mean / 1e6
        assert got == [
            {"range_mpa": 120.0, "mean_mpa": m, "count": float(n_blocks)},
            {"range_mpa": 20.0, "mean_mpa": m, "count": float(2 * n_blocks)},
        ]
        assert spec.n_cycles == 3 * n_blocks
        assert spec.block_s == pytest.approx(t[-1])
        np.testing.assert_allclose(spec.maxima_pa.max(), 130e6 + mean)


def test_settle_window_is_excluded():
    block = np.array([10.0, 130.0, 60.0, 80.0]) * 1e6
    t, s = _piecewise_history(block, 6)
    s = s.copy()
    s[3] = 900e6  # a start-up transient
    t_settle = t[20]
    spec = rainflow_spectrum(t, s, settle_s=t_settle)
    assert spec.maxima_pa.max() <= 130e6
    assert spec.block_s == pytest.approx(t[-1] - t_settle)


def test_closed_block_vs_single_pass():
    """A single pass leaves the largest excursion as half cycles at the ends; the closed
    block (a repeated history counted from its largest peak) closes them."""
    block = np.array([0.0, 100.0, 40.0, 60.0]) * 1e6
    t, s = _piecewise_history(block, 1)
    closed = rainflow_spectrum(t, s, 0.0, closed_block=True)
    single = rainflow_spectrum(t, s, 0.0, closed_block=False)
    assert {(r["range_mpa"], r["count"]) for r in spectrum_table(closed)} == {
        (100.0, 1.0),
        (20.0, 1.0),
    }
    assert any(c == 0.5 for c in single.counts)


def test_steps_and_matrix():
    block = np.array([-20.0, 130.0, 60.0, 80.0]) * 1e6
    t, s = _piecewise_history(block, 4)
    steps = RootStressSteps(t, np.abs(s), np.abs(s), s, 100.0 * t, settle_s=0.0)
    spec = spectrum_of_steps(steps)
    assert spec.minima_pa.min() == pytest.approx(-20e6)  # signed: opening keeps its sign
    h, r_edges, m_edges = rainflow_matrix(spec, bins=8)
    assert h.sum() == pytest.approx(spec.n_cycles)
    assert h.shape == (8, 8) and r_edges.size == 9 and m_edges.size == 9


def test_bad_input():
    t = np.linspace(0, 1, 10)
    with pytest.raises(ConfigError, match="settle_s"):
        rainflow_spectrum(t, t, 2.0)
    with pytest.raises(ConfigError, match="same length"):
        rainflow_spectrum(t, t[:-1], 0.0)
    with pytest.raises(ConfigError, match="opening_pa"):
        rainflow_spectrum(t, t * np.nan, 0.0)
    assert rainflow_spectrum(t, np.ones(10), 0.0).n_cycles == 0
