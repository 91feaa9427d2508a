"""The convergence protocol on the real dynamics (slow: a synthetic ring cage, a few minutes)."""

from __future__ import annotations

import pytest

from workbench.config import n1013
from workbench.study.convergence import ProtocolSettings, run_protocol, simulate_runner


@pytest.mark.slow
def test_protocol_runs_on_simulate_with_a_ring_cage():
    from workbench.testing import SyntheticRingCage

    cfg = n1013()
    reduced = SyntheticRingCage(cfg, n_pairs=3)
    record: dict = {}
    runner = simulate_runner(cfg, reduced, record)
    # 3.3 cage revolutions after a 5 ms settle; only the rtol refinement (cost)
    defaults = ProtocolSettings(rtol=1e-4, duration_s=0.08, modes_cutoff_hz=1e5, settle_s=0.005)
    res = run_protocol(runner, defaults, max_refinements=1, n_boot=200, settings=("rtol",))
    d = res.as_dict()
    assert record["history_source"] in ("steps", "dense_history")
    assert len(d["steps"]) == 2 and d["steps"][0]["n_revolutions"] >= 3
    v0, v1 = d["steps"][0]["value_mpa"], d["steps"][1]["value_mpa"]
    assert v0 > 0 and v1 > 0
    assert d["steps"][1]["change"] == pytest.approx((v1 - v0) / v0)
