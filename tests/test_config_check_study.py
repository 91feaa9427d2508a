"""``workbench config check`` on a study file: loaded as ``workbench study`` loads it (full and
quick), every case checked, an invalid case named with its reason and exit 2."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from workbench.commands.main import main

# every study file `workbench study` runs; convergence.toml and tornado.toml are the input of
# their own scripts (studies/convergence.py, tornado.py: a protocol, a parameter list), not studies
OWN_FORMAT = {"convergence", "tornado"}
STUDIES = sorted(
    p
    for p in (Path(__file__).resolve().parents[1] / "studies").glob("*.toml")
    if p.stem not in OWN_FORMAT
)


@pytest.mark.parametrize("path", STUDIES, ids=[p.stem for p in STUDIES])
def test_every_study_file_passes_config_check(path, capsys):
    assert main(["config", "check", str(path), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["valid"] and out["study"]["full"]["cases"] >= 1
    assert out["study"]["quick"]["name"].endswith("_quick")


def test_a_study_with_a_crack_through_its_beam_is_named(tmp_path, capsys):
    bad = tmp_path / "bad.toml"
    bad.write_text(
        '[study]\nname = "x"\nparameter = "cracks[0].depth_mm"\nvalues = [0.5, 9.0]\n',
        encoding="utf-8",
    )
    assert main(["config", "check", str(bad)]) == 2
    text = capsys.readouterr().out
    assert "study file" in text and "depth_mm=9:" in text and "beam thickness" in text
    assert "depth_mm=0.5" not in text  # the valid case is not listed as invalid


def test_the_depth_study_counts_its_runs(capsys):
    depth = next(p for p in STUDIES if p.stem == "crack_depth")
    main(["config", "check", str(depth), "--json"])
    out = json.loads(capsys.readouterr().out)
    assert out["study"]["full"]["cases"] == 12  # 4 depths x 3 realisations
    assert out["study"]["quick"]["cases"] == 4
