"""The published results the study report compares with (``studies/data/paper_results.json``).

Read by the study loader (a study's ``paper`` key must name one of its studies) and by the
report (the paper's rows beside ours); neither imports the other.
"""

from __future__ import annotations

import json
from pathlib import Path

REPO_ROOT = Path(__file__).resolve().parents[2]


def paper_results_path(study_source: str = "") -> Path | None:
    """``data/paper_results.json`` beside the study file, else the repository's; None if neither."""
    cands = []
    if study_source:
        cands.append(Path(study_source).resolve().parent / "data" / "paper_results.json")
    cands.append(REPO_ROOT / "studies" / "data" / "paper_results.json")
    for p in cands:
        if p.is_file():
            return p
    return None


def load_paper(study_source: str = "") -> dict:
    """The published-results file's content (``{}`` when there is none)."""
    p = paper_results_path(study_source)
    if p is None:
        return {}
    return json.loads(p.read_text(encoding="utf-8"))
