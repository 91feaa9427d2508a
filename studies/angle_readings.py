"""Discriminating experiment: three readings of the crack angle (issue 12, item 5).

The paper's angle is "the angle between the crack and the cage axis" (Yang et al. 2025,
Fig. 8) without the plane it turns in. For each reading of ``CrackSpec.angle_reading``
(toward_cross_beam, toward_pocket, r_z_plane; docs/geometry.md) and each angle, the static
pocket load case (``fe.load_cases.pocket_load_case``: the roller pushes the cracked pocket's
wall, the opposite pocket held) is solved on the full FE model, and the crack-root stress is
read two ways (``post.nodal``): the element maximum (the workbench's σ) and the nodal
average (volume-weighted patch average, as post-processors show). Each is divided by the
same reading's 0 deg value and printed beside the paper's σmax ratio (Table 6: 91.15 / 38.58
/ 27.19 over 107.04 MPa at 15 / 45 / 75 deg). The dynamics does not enter: the case-to-case
ratios of the dynamic runs follow the static pocket-load ratios (docs/studies.md,
influence ratios), so a reading that cannot give 0.85 at 15 deg here will not give it there.

    python studies/angle_readings.py [--size MM] [--front-size MM] [--angles 15 30 ...]
                                     [--readings ...] [--json] [--output DIR]

Writes ``DIR/angle_readings.json`` and ``DIR/angle_readings.md`` (default
``results/angle_readings_<size>mm``). Cost: one mesh (cached) and one static solve per
(reading, angle): 18 at 1.5 mm take a few minutes.
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
import time
from dataclasses import replace
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
READINGS = ("toward_cross_beam", "toward_pocket", "r_z_plane")
ANGLES = (15.0, 30.0, 45.0, 60.0, 75.0)
NUDGE_DEG = 0.5  # see root_stress_nudged
POCKET_FORCE_N = 100.0  # any force: the ratios of a linear static solve do not depend on it


def paper_angle_ratios() -> dict[float, float]:
    """Angle (deg) -> the paper's σmax(angle) / σmax(0 deg) (tests/data/paper_tables.csv)."""
    rows = (ROOT / "tests" / "data" / "paper_tables.csv").read_text().splitlines()
    sigma = {
        r["case"]: float(r["sigma_max_mpa"])
        for r in csv.DictReader(r for r in rows if not r.startswith("#"))
    }
    ref = sigma["depth_1.88mm"]
    return {a: sigma[f"angle_{a:g}deg"] / ref for a in (15.0, 45.0, 75.0)}


def case_config(size_mm: float, front_mm: float, angle_deg: float, reading: str):
    from workbench.config import n1013

    cfg = n1013().with_crack(
        depth_mm=1.88,
        width_mm=0.1,
        location="side_beam",
        angle_deg=angle_deg,
        angle_reading=reading,
    )
    mesh = replace(cfg.mesh, size_mm=size_mm, crack_front_size_mm=front_mm, threads=1)
    return replace(cfg, mesh=mesh).validate()


def root_stress(cfg) -> dict:
    """Element-max and nodal-averaged von Mises root stress (MPa) of the static pocket load."""
    from workbench.fe import FEModel
    from workbench.fe.load_cases import pocket_load_case
    from workbench.mesh import build_cage_mesh
    from workbench.post.nodal import nodal_averaged_root_stress

    t0 = time.perf_counter()
    mesh, _ = build_cage_mesh(cfg)
    fe = FEModel(mesh, cfg.cage_material)
    _, stress = pocket_load_case(mesh, fe, cfg.cracks[0], POCKET_FORCE_N, cfg.cage.n_pockets)
    r = nodal_averaged_root_stress(mesh, stress, "von_mises")
    return {
        "element_max_mpa": r.element_max_pa / 1e6,
        "nodal_average_mpa": r.nodal_max_pa / 1e6,
        "nodal_over_element": r.ratio,
        "n_nodes": int(mesh.n_nodes),
        "wall_s": time.perf_counter() - t0,
    }


def root_stress_nudged(size_mm: float, front_mm: float, angle_deg: float, reading: str) -> dict:
    """``root_stress`` at ``angle_deg``; if gmsh cannot mesh that geometry (the slot tilted
    60 deg toward the pocket leaves overlapping facets at 1.0 and 1.5 mm), at the nearest of
    angle +- NUDGE_DEG, 2 NUDGE_DEG that meshes, recorded as ``angle_used_deg``."""
    from workbench.errors import MeshError

    for used in (angle_deg, *(angle_deg + k * NUDGE_DEG for k in (1, -1, 2, -2))):
        try:
            row = root_stress(case_config(size_mm, front_mm, used, reading))
        except MeshError as err:
            print(f"{reading} {used:g} deg: {str(err).splitlines()[0]}", file=sys.stderr)
            continue
        return {**row, "angle_used_deg": used}
    raise RuntimeError(f"{reading} at {angle_deg:g} deg +- {2 * NUDGE_DEG:g}: no mesh")


def run(size_mm: float, front_mm: float, angles, readings) -> dict:
    paper = paper_angle_ratios()
    out = {
        "size_mm": size_mm,
        "crack_front_size_mm": front_mm,
        "pocket_force_n": POCKET_FORCE_N,
        "measure": "von_mises",
        "paper_ratio": {f"{a:g}": v for a, v in paper.items()},
        "readings": {},
    }
    for reading in readings:
        rows = {}
        for a in (0.0, *angles):
            rows[f"{a:g}"] = r = root_stress_nudged(size_mm, front_mm, a, reading)
            print(
                f"{reading:<18} {a:5g} deg  elem {r['element_max_mpa']:8.3f}  nodal"
                f" {r['nodal_average_mpa']:8.3f} MPa  ({r['n_nodes']} nodes, {r['wall_s']:.1f} s)",
                file=sys.stderr,
                flush=True,
            )
        ref = rows["0"]
        for a, r in rows.items():
            r["ratio_element"] = r["element_max_mpa"] / ref["element_max_mpa"]
            r["ratio_nodal"] = r["nodal_average_mpa"] / ref["nodal_average_mpa"]
            r["paper_ratio"] = paper.get(float(a))
        out["readings"][reading] = rows
    return out


def table_markdown(out: dict) -> str:
    """The ratio table: one row per angle, element / nodal ratio per reading, the paper."""
    readings = list(out["readings"])
    head = "| angle | " + " | ".join(f"{r} (elem / nodal)" for r in readings) + " | paper |"
    lines = [head, "|---" * (len(readings) + 2) + "|"]
    for a in out["readings"][readings[0]]:
        cells = []
        for r in readings:
            row = out["readings"][r][a]
            nudged = (
                "" if row["angle_used_deg"] == float(a) else f" (at {row['angle_used_deg']:g}°)"
            )
            cells.append(f"{row['ratio_element']:.3f} / {row['ratio_nodal']:.3f}{nudged}")
        p = out["readings"][readings[0]][a]["paper_ratio"]
        lines.append(f"| {a}° | " + " | ".join(cells) + f" | {'' if p is None else f'{p:.3f}'} |")
    lines.append("")
    lines.append(
        "0° root stress (MPa per 100 N, elem / nodal): "
        + "; ".join(
            f"{r} {out['readings'][r]['0']['element_max_mpa']:.3f} / "
            f"{out['readings'][r]['0']['nodal_average_mpa']:.3f}"
            for r in readings
        )
    )
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--size", type=float, default=1.5, help="global element size (mm); paper 0.5")
    p.add_argument("--front-size", type=float, default=0.05, help="size at the slot root (mm)")
    p.add_argument("--angles", type=float, nargs="+", default=list(ANGLES))
    p.add_argument("--readings", nargs="+", default=list(READINGS), choices=READINGS)
    p.add_argument("--json", action="store_true")
    p.add_argument("--output", default=None, help="results folder")
    args = p.parse_args(argv)
    from workbench.storage import atomic_write_text

    out = run(args.size, args.front_size, args.angles, args.readings)
    folder = Path(args.output or ROOT / "results" / f"angle_readings_{args.size:g}mm")
    atomic_write_text(folder / "angle_readings.json", json.dumps(out, indent=2))
    md = table_markdown(out)
    atomic_write_text(folder / "angle_readings.md", md)
    if args.json:
        print(json.dumps(out))
    else:
        print(f"root stress ratio vs 0 deg, static pocket load, mesh {args.size:g} mm")
        print(md)
        print(f"wrote {folder}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
