"""Validation against published cage-motion findings (docs/validation.md): the guide / pocket clearance ratio.

Data, sources, how each was read and the pass criterion (fixed before the case ran):
``tests/data/validation/clearance_ratio.json``. The case runs the rigid-cage N1013 model at a
guide / pocket clearance ratio of 0.5 and 2.5 and classifies the cage motion
(``workbench.dynamics.cage_motion``): the published finding is that a guide clearance below the
pocket clearance lets the land locate the cage, and one above it lets the rollers locate it so
that its centre whirls round the land.
"""

from __future__ import annotations

import json
from pathlib import Path

from workbench.verify.core import Check, case

DATA = (
    Path(__file__).resolve().parents[2] / "tests" / "data" / "validation" / "clearance_ratio.json"
)


def _g(x: float | None) -> str:
    return "n/a" if x is None else f"{x:.3g}"


def said(m) -> str:
    """The class and the two public measures of a ``CageMotion``, for a check's label."""
    return f"class {m.class_}, eps {_g(m.eccentricity_ratio)}, whirl/cage {_g(m.whirl_to_cage)}"


def load_data(path: Path = DATA) -> dict:
    return json.loads(Path(path).read_text())


def motion_at(land_diameter_mm: float, duration_s: float, steady_fraction: float):
    """``CageMotion`` of the rigid-cage preset with the given guide land diameter."""
    from workbench.config import n1013
    from workbench.dynamics.simulate import simulate

    cfg = n1013()
    cfg.cage.guide_land_diameter_mm = float(land_diameter_mm)
    cfg.dynamics.steady_fraction = float(steady_fraction)
    cfg.validate()
    res = simulate(cfg, rigid_cage=True, duration_s=duration_s, progress=False)
    return res.cage_motion()


@case("validation.clearance_ratio_cage_motion", stage="validation", quick=False)
def clearance_ratio_cage_motion(data_path: Path = DATA, swap: bool = False, **_) -> list[Check]:
    """Guide / pocket clearance ratio sets the cage motion (Ghaisas et al. 2004; Wen et al. 2021).

    Ratio 0.5 (the preset): land-guided; ratio 2.5: the centre runs round the land (whirl or
    circling); the orbit ratio grows by at least half the clearance between them. ``swap``
    exchanges the two clearances (a test uses it to show the case fails).
    """
    d = load_data(data_path)
    cond = d["conditions"]
    low, high = sorted(cond["cases"], key=lambda c: c["ratio"])
    if swap:
        low, high = high, low
    src = f"Ghaisas et al. 2004; Wen et al. 2021; Liu et al. 2011 (criterion: {data_path.name})"
    m_low = motion_at(low["guide_land_diameter_mm"], cond["duration_s"], cond["steady_fraction"])
    m_high = motion_at(high["guide_land_diameter_mm"], cond["duration_s"], cond["steady_fraction"])
    rho_low, rho_high = m_low.extra.get("orbit_ratio"), m_high.extra.get("orbit_ratio")
    nan = float("nan")

    return [
        Check(
            f"land_guided at guide/pocket {low['ratio']} ({said(m_low)})",
            float(m_low.class_ == "land_guided"),
            1.0,
            src,
            0.0,
            "abs",
        ),
        Check(
            f"centre runs round the land at guide/pocket {high['ratio']} ({said(m_high)})",
            float(m_high.class_ in ("whirl", "circling")),
            1.0,
            src,
            0.0,
            "abs",
        ),
        Check(
            f"orbit ratio grows from {low['ratio']} to {high['ratio']}: rho_high - rho_low",
            nan if rho_low is None or rho_high is None else float(rho_high - rho_low),
            0.5,
            src,
            0.0,
            "ge",
        ),
    ]
