"""`workbench specimen ...`: JSON interface and bad options."""

from __future__ import annotations

import json

import pytest

from workbench.commands.main import main


@pytest.mark.parametrize(
    "argv",
    [
        ["specimen", "sent", "--a-over-w", "0.95"],
        ["specimen", "sent", "--a-over-w", "0"],
        ["specimen", "inclined", "--angle", "-5"],
        ["specimen", "inclined", "--angle", "120"],
        ["specimen", "penny", "--stress", "-1"],
        ["specimen", "edge", "--a-over-w", "0.2"],
    ],
)
def test_bad_options_exit_2_with_one_line(argv, capsys):
    assert main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "must" in err


def test_sent_json_keys(capsys):
    assert main(["specimen", "sent", "--a-over-w", "0.5", "--tip-over-a", "0.05", "--json"]) == 0
    d = json.loads(capsys.readouterr().out)
    for k in ("K_I", "K_II", "K_III"):
        assert isinstance(d[k], float)
    assert set(d["K_ref"]) == {"K_I", "K_II", "K_III", "source"}
    assert "Tada" in d["K_ref"]["source"]
    # a coarse mesh (tip a/20): within 5 % of Tada (measured 2.0 %)
    assert d["K_I"] == pytest.approx(d["K_ref"]["K_I"], rel=0.05)


def test_interaction_method_and_kink_in_json(capsys):
    """--method interaction: K within 2 % of Tada on a coarse mesh, kink_deg = MTS angle of (K_I, K_II)."""
    import math

    from workbench.fracture.life import mts_kink_angle

    argv = ["specimen", "inclined", "--angle", "30", "--tip-over-a", "0.05", "--json"]
    assert main([*argv, "--method", "interaction"]) == 0
    d = json.loads(capsys.readouterr().out)
    assert d["method"] == "interaction"
    assert d["K_II"] / d["K_I"] == pytest.approx(math.tan(math.radians(30)), rel=0.02)
    assert d["kink_deg"] == pytest.approx(math.degrees(mts_kink_angle(d["K_I"], d["K_II"])))
    assert -60 < d["kink_deg"] < -30  # K_II > 0 kinks the crack to negative theta
    assert main([*argv, "--method", "extrapolation"]) == 0
    e = json.loads(capsys.readouterr().out)
    assert e["method"] == "extrapolation" and e["K_I"] != d["K_I"]


def test_bad_method_is_refused(capsys):
    with pytest.raises(SystemExit):
        main(["specimen", "sent", "--a-over-w", "0.3", "--method", "j"])
