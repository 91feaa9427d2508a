"""``workbench config init`` writes a commented template that loads back; an edit takes effect."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from workbench.config import WorkbenchConfig, load_toml, n1013
from workbench.config.template import changed_fields, template_toml
from workbench.errors import ConfigError


def _workbench(*argv, **kw):
    return subprocess.run(
        [sys.executable, "-m", "workbench.commands", *argv], capture_output=True, text=True, **kw
    )


def test_config_init_edit_and_load(tmp_path):
    r = _workbench("config", "init", "--preset", "n1013")
    assert r.returncode == 0, r.stderr
    text = r.stdout
    # commented: the sources beside the fields, and every table of a case
    assert "ASSUMED" in text and "Yang et al. 2025, Table 1" in text
    for table in ("[bearing]", "[cage]", "[[cracks]]", "[mesh]", "[dynamics]", "[fracture]"):
        assert table in text, table
    # an engineer edits the bearing: another load and speed, a shallower crack
    edited = (
        text.replace("radial_load_n = 3000.0", "radial_load_n = 4500.0")
        .replace("inner_speed_rpm = 6000.0", "inner_speed_rpm = 3000.0")
        .replace("depth_mm = 1.88", "depth_mm = 0.94")
    )
    assert edited.count("4500.0") == 1 and edited != text
    my = tmp_path / "my.toml"
    my.write_text(edited)
    cfg = load_toml(WorkbenchConfig, my)
    assert cfg.operating.radial_load_n == 4500.0 and cfg.operating.inner_speed_rpm == 3000.0
    assert cfg.cracks[0].depth_mm == 0.94
    # everything not edited is the preset's value
    diff = {name for name, _, _ in changed_fields(cfg, n1013())}
    assert diff == {"operating.radial_load_n", "operating.inner_speed_rpm", "cracks[0].depth_mm"}
    r = _workbench("config", "check", str(my), "--json")
    assert r.returncode == 0, r.stderr
    assert {c[0] for c in json.loads(r.stdout)["changed"]} == diff


def test_unedited_template_is_the_preset(tmp_path):
    p = tmp_path / "t.toml"
    p.write_text(template_toml(n1013()))
    assert changed_fields(load_toml(WorkbenchConfig, p), n1013()) == []


def test_a_bad_edit_is_named(tmp_path):
    p = tmp_path / "bad.toml"
    p.write_text(template_toml(n1013()).replace("n_rollers = 25", "n_rollers = 24"))
    with pytest.raises(ConfigError, match="n_pockets"):
        load_toml(WorkbenchConfig, p)
    r = _workbench("config", "check", str(p))
    assert r.returncode == 2 and "n_pockets" in r.stderr and "Traceback" not in r.stderr


def test_config_init_to_a_file_and_unknown_preset(tmp_path):
    out = tmp_path / "c.toml"
    r = _workbench("config", "init", "-o", str(out))
    assert r.returncode == 0 and out.read_text().startswith("# A workbench case")
    r = _workbench("config", "init", "--preset", "nu999")
    assert r.returncode == 2 and "nu999" in r.stderr
