"""Discriminating experiment: static influence ratios of the crack root (issue 12, item 5).

For each crack case of the paper's Tables 4, 6 and 8, the root stress per unit load (MPa/N) of
a circumferential push on each wall of the cracked pocket and of a radial force on the guide
patch next to it, and the centrifugal root stress at the epicyclic cage speed, from the
(cached) reduced cage: ``workbench.post.influence``. Each is divided by its value for the
1.88 mm / 0 deg / side-beam case and printed beside the paper's sigma_max ratio. If the
static ratios already reproduce the paper's case-to-case ratios, the differences are in the
statics (geometry, mesh, stress measure), not in the dynamics.

    python studies/influence_ratios.py [--size MM] [--json] [--output FILE]

Cost: one mesh + Craig-Bampton reduction per case (cached; ~25 s each at 1.5 mm).
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import sys
from dataclasses import replace
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
CASES = {  # name -> crack overrides (the paper's 1.88 mm / 0 deg / side beam is the reference)
    "depth_0.47mm": {"depth_mm": 0.47},
    "depth_0.94mm": {"depth_mm": 0.94},
    "depth_1.41mm": {"depth_mm": 1.41},
    "depth_1.88mm": {},
    "angle_15deg": {"angle_deg": 15.0},
    "angle_45deg": {"angle_deg": 45.0},
    "angle_75deg": {"angle_deg": 75.0},
    "location_cross_beam": {"location": "cross_beam"},
}
REFERENCE = "depth_1.88mm"


def paper_sigma() -> dict[str, float]:
    rows = (ROOT / "tests" / "data" / "paper_tables.csv").read_text().splitlines()
    reader = csv.DictReader(r for r in rows if not r.startswith("#"))
    return {r["case"]: float(r["sigma_max_mpa"]) for r in reader}


def case_config(size_mm: float, overrides: dict):
    from workbench.config import n1013

    cfg = n1013()
    base = dict(depth_mm=1.88, angle_deg=0.0, width_mm=0.1, location="side_beam")
    cfg = cfg.with_crack(**{**base, **overrides})
    return replace(cfg, mesh=replace(cfg.mesh, size_mm=size_mm)).validate()


def influence_of(cfg) -> dict:
    from workbench.post.influence import pocket_and_guide_influence
    from workbench.reduction.cache import reduced_cage_for_config

    _, reduced = reduced_cage_for_config(cfg)
    b, op = cfg.bearing, cfg.operating
    g = b.roller_diameter_mm / b.pitch_diameter_mm
    n_epi = 0.5 * (op.inner_speed_rpm * (1 - g) + op.outer_speed_rpm * (1 + g))
    w = n_epi * 2 * math.pi / 60
    inf = pocket_and_guide_influence(reduced, cfg.cracks[0].pocket)
    wall = max(inf["pocket_wall_minus"]["von_mises"], inf["pocket_wall_plus"]["von_mises"])
    return {
        "pocket_wall_mpa_per_n": wall / 1e6,
        "guide_radial_mpa_per_n": inf["guide_radial"]["von_mises"] / 1e6,
        "centrifugal_mpa": inf["centrifugal_per_omega2"]["von_mises"] * w**2 / 1e6,
        "cage_speed_rpm": n_epi,
        "raw_pa_per_n": inf,
    }


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--size", type=float, default=1.5, help="global element size (mm); paper 0.5")
    p.add_argument("--json", action="store_true")
    p.add_argument(
        "--output", default=None, help="JSON file (default results/influence_ratios_<size>mm.json)"
    )
    args = p.parse_args(argv)
    from workbench.storage import atomic_write_text

    paper = paper_sigma()
    rows = {name: influence_of(case_config(args.size, ov)) for name, ov in CASES.items()}
    ref = rows[REFERENCE]
    keys = ("pocket_wall_mpa_per_n", "guide_radial_mpa_per_n", "centrifugal_mpa")
    for name, r in rows.items():
        r["ratio"] = {k: r[k] / ref[k] for k in keys}
        r["paper_ratio"] = paper[name] / paper[REFERENCE] if name in paper else None
    out = {"size_mm": args.size, "reference": REFERENCE, "cases": rows}
    path = Path(args.output or ROOT / "results" / f"influence_ratios_{args.size:g}mm.json")
    atomic_write_text(path, json.dumps(out, indent=2))
    if args.json:
        print(json.dumps(out))
        return 0
    print(f"static influence ratios at the crack root, mesh {args.size:g} mm (vs {REFERENCE})")
    print(f"{'case':<22}{'pocket':>9}{'guide':>9}{'centrif.':>10}{'paper':>9}")
    for name, r in rows.items():
        q = r["ratio"]
        pr = "" if r["paper_ratio"] is None else f"{r['paper_ratio']:.3f}"
        print(
            f"{name:<22}{q['pocket_wall_mpa_per_n']:>9.3f}{q['guide_radial_mpa_per_n']:>9.3f}{q['centrifugal_mpa']:>10.3f}{pr:>9}"
        )
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
