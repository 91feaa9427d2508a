"""Variants of a study: the same base config and settings, an explicit list of cases.

The discriminating experiments (realisations, tornado: docs/studies.md) each turn one study file
into a list of cases (``{"label": ..., "set": {dotted.path: value}}``) and run them as one
study (``runner.run_study``: the stage caches, ``--jobs``, the report); this module only joins
them: ``variant_study`` builds the Study, ``case_statistics`` reads back per case the statistic
(``sigma_max_mpa`` = σ_ref, the configured ``study.statistic``), its CI and the paper's value.
"""

from __future__ import annotations

import copy
import csv
from pathlib import Path

from workbench.study.study import Study, study_from_dict

# what a variant drops from the [study] table: the one-parameter sweep it replaces
SWEEP_KEYS = ("parameter", "values", "labels", "cases")


def variant_study(
    data: dict, cases: list[dict], name: str, quick: bool = False, source: str = ""
) -> Study:
    """A Study of ``data`` (a study file's tables) whose cases are ``cases``, named ``name``,
    without nephograms (``render = false``) or mesh-independence section."""
    data = copy.deepcopy(data)
    for table in (data.setdefault("study", {}), data.get("quick", {}).get("study", {})):
        for k in (*SWEEP_KEYS, "realisations"):  # a variant's case list is explicit
            table.pop(k, None)
    data["study"].update({"name": name, "cases": cases, "render": False, "richardson": False})
    return study_from_dict(data, quick=quick, source=source)


def case_statistics(summary: dict) -> list[dict]:
    """Per case of a ``run_study`` summary: label, params, status, the statistic (MPa), its CI
    and the paper's σmax of the matching row (None when the paper has no such case)."""
    out = Path(summary["results_dir"])
    paper = {}
    table = out / "table.csv"
    if table.is_file():
        for row in csv.DictReader(table.open()):
            v = row.get("paper_sigma_max_mpa")
            paper[row.get("label", row.get("case", ""))] = float(v) if v not in (None, "") else None
    return [
        {
            "label": c["label"],
            "params": c["params"],
            "status": c["status"],
            "reason": c.get("reason", ""),
            "value_mpa": c["sigma_max_mpa"],
            "ci95_mpa": c.get("sigma_ci95_mpa"),
            "statistic": c.get("statistic"),
            "paper_mpa": paper.get(c["label"]),
        }
        for c in summary["cases"]
    ]
