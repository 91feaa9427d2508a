"""Guide to pocket clearance ratio study: `python studies/clearance_ratio.py [--quick] [--jobs N] [--results DIR]`.

Runs `studies/clearance_ratio.toml` (``workbench.study.runner.run_study``: resumable, the stage
caches shared with every other study), then writes into its results folder
``clearance_ratio.json`` (per ratio: the cage-motion class, eccentricity ratio, whirl-to-cage
ratio, orbit ratio and the root-stress statistic with its CI) and ``clearance_ratio.png``
(statistic and motion against the ratio). docs/theory/guidance.md records a run.
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

TOML = Path(__file__).with_suffix(".toml")
POCKET_CLEARANCE_MM = 0.1  # per side, the n1013() preset: (8.2 - 8.0) / 2
CAGE_BORE_MM = 78.4
MARKERS = {"land_guided": "o", "whirl": "s", "circling": "^", "unsettled": "x"}


def ratio_of(land_diameter_mm: float) -> float:
    """C_g / C_p of a guide land diameter (cage bore 78.4 mm, C_p 0.1 mm)."""
    return (CAGE_BORE_MM - land_diameter_mm) / 2.0 / POCKET_CLEARANCE_MM


def rows_of(summary: dict) -> list[dict]:
    """One row per case of a ``run_study`` summary."""
    rows = []
    for c in summary["cases"]:
        cm = c.get("cage_motion") or {}
        d = c["params"]["cage.guide_land_diameter_mm"]
        rows.append(
            {
                "label": c["label"],
                "guide_land_diameter_mm": d,
                "guide_clearance_mm": round((CAGE_BORE_MM - d) / 2.0, 6),
                "ratio": round(ratio_of(d), 6),
                "status": c["status"],
                "class": cm.get("class"),
                "eccentricity_ratio": cm.get("eccentricity_ratio"),
                "whirl_to_cage": cm.get("whirl_to_cage"),
                "orbit_ratio": cm.get("orbit_ratio"),
                "statistic": c.get("statistic"),
                "sigma_mpa": c.get("sigma_max_mpa"),
                "sigma_ci95_mpa": c.get("sigma_ci95_mpa"),
            }
        )
    return rows


def plot(rows: list[dict], path: Path) -> Path:
    import matplotlib.pyplot as plt

    fig, (a1, a2) = plt.subplots(2, 1, figsize=(6.4, 6.4), sharex=True)
    for r in rows:
        if r["sigma_mpa"] is None:
            continue
        m = MARKERS.get(r["class"], "x")
        ci = r["sigma_ci95_mpa"]
        if ci:
            a1.plot([r["ratio"]] * 2, ci, color="0.6", lw=1)
        a1.plot(r["ratio"], r["sigma_mpa"], m, color="C0", ms=7)
        if r["eccentricity_ratio"] is not None:
            a2.plot(r["ratio"], r["eccentricity_ratio"], m, color="C1", ms=7)
        if r["whirl_to_cage"] is not None:
            a2.plot(r["ratio"], r["whirl_to_cage"], m, color="C2", ms=7, mfc="none")
    for cls, m in MARKERS.items():
        a1.plot([], [], m, color="k", label=cls.replace("_", "-"))
    a1.legend(fontsize=8, title="cage motion", title_fontsize=8)
    stat = next((r["statistic"] for r in rows if r["statistic"]), "")
    a1.set_ylabel(f"root stress {stat} [MPa]")
    a2.plot([], [], "o", color="C1", label="eccentricity ratio |e|/C_g")
    a2.plot([], [], "o", color="C2", mfc="none", label="whirl / cage frequency")
    a2.legend(fontsize=8)
    a2.axvline(1.0, color="0.7", ls="--", lw=1)
    a1.axvline(1.0, color="0.7", ls="--", lw=1)
    a2.set_xlabel("guide / pocket clearance ratio C_g / C_p")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--quick", action="store_true")
    p.add_argument("--jobs", type=int, default=1)
    p.add_argument("--results", default="results")
    p.add_argument("--json", action="store_true")
    a = p.parse_args(argv)
    from workbench.storage import atomic_write_text
    from workbench.study import load_study
    from workbench.study.runner import run_study

    study = load_study(TOML, quick=a.quick)
    summary = run_study(study, results_root=a.results, jobs=a.jobs, progress=not a.json)
    out = Path(summary["results_dir"])
    rows = rows_of(summary)
    doc = {"study": str(TOML.name), "pocket_clearance_mm": POCKET_CLEARANCE_MM, "rows": rows}
    atomic_write_text(out / "clearance_ratio.json", json.dumps(doc, indent=2) + "\n")
    plot(rows, out / "clearance_ratio.png")
    if a.json:
        print(json.dumps(doc))
    else:
        for r in rows:
            print(
                f"C_g/C_p {r['ratio']:<5} {r['class'] or '-':<12} eps {r['eccentricity_ratio']}"
                f"  whirl/cage {r['whirl_to_cage']}  {r['statistic']} {r['sigma_mpa']} MPa"
            )
        print(f"wrote {out / 'clearance_ratio.json'} and clearance_ratio.png")
    return 0


if __name__ == "__main__":
    sys.exit(main())
