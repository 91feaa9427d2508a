"""Run the validation cases and plot each against its published value or trend.

    python studies/validation/plot_validation.py [--only NAME[,NAME...]] [--replot]

Runs every ``validation.*`` case of ``workbench verify`` (the same functions, no second copy)
with a ``record`` dict that receives its series, writes the figures and outcomes to
``studies/validation/results.json`` (atomically) and one PNG per finding to
``docs/images/validation/``. ``--replot`` redraws the PNGs from the JSON without running.
docs/validation.md quotes the numbers of the JSON.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
RESULTS = HERE / "results.json"
IMAGES = HERE.parents[1] / "docs" / "images" / "validation"


def run(names: list[str]) -> dict:
    from workbench.verify.core import load_cases, run_case

    cases = [n for n in load_cases() if n.startswith("validation.")]
    out = json.loads(RESULTS.read_text()) if RESULTS.exists() else {}
    for name in cases:
        if names and name.split(".", 1)[1] not in names and name not in names:
            continue
        rec: dict = {}
        t0 = time.perf_counter()
        checks = run_case(name, record=rec)
        rec["seconds"] = time.perf_counter() - t0
        rec["checks"] = [c.as_dict() for c in checks]
        rec["passed"] = all(c.passed for c in checks)
        out[name] = rec
        print(f"{name}: {'pass' if rec['passed'] else 'FAIL'} ({rec['seconds']:.0f} s)", flush=True)
        for c in checks:
            print(f"   {c.quantity}: {c.computed:.4g} vs {c.mode} {c.reference:.4g} {c.message}")
    from workbench.storage import atomic_write_text

    atomic_write_text(RESULTS, json.dumps(out, indent=1, default=float))
    return out


def n1013_context(out: dict) -> dict:
    """The N1013 preset at the paper's point (3000 N, 6000 r/min), rigid cage: the same figures.

    Not a validation case (no published value for the N1013): the docs set its pocket and land
    forces, slip and orbit regime beside the validated NU215 figures.
    """
    from workbench.config import n1013
    from workbench.verify.cases_validation import run_figures, run_rigid

    t0 = time.perf_counter()
    r = run_rigid(n1013(), 6.0, rate_hz=20000.0)
    fig = run_figures(r)
    fig["orbit_regime"] = r.orbit_regime().regime
    fig["seconds"] = time.perf_counter() - t0
    out["context.n1013_paper_point"] = {"runs": [fig]}
    return out


def _slip_pct(rec):
    return [100 * r["cage_slip"] for r in rec["runs"]]


def _outcome(rec) -> str:
    return "criterion met" if rec.get("passed") else "criterion NOT met"


def plot(out: dict) -> list[Path]:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    IMAGES.mkdir(parents=True, exist_ok=True)
    written = []

    def save(fig, name):
        p = IMAGES / f"{name}.png"
        fig.tight_layout()
        fig.savefig(p, dpi=110)
        plt.close(fig)
        written.append(p)

    rec = out.get("validation.cage_forces_1979")
    if rec and rec.get("runs"):
        r = rec["runs"][0]
        fig, ax = plt.subplots(figsize=(6, 3.6))
        labels = ["cage element (pocket)", "guide land"]
        pub = [25.0, 20.0]
        ours99 = [r["pocket_force_p99_n"], r["land_force_p99_n"]]
        oursmax = [r["pocket_force_max_n"], r["land_force_max_n"]]
        x = range(2)
        ax.bar([i - 0.27 for i in x], pub, 0.27, label="measured max (1979, ball bearing)")
        ax.bar(list(x), ours99, 0.27, label="ours, p99 (NU215 rigid cage)")
        ax.bar([i + 0.27 for i in x], oursmax, 0.27, label="ours, sampled max")
        ctx = out.get("context.n1013_paper_point")
        if ctx:
            k = ctx["runs"][0]
            ax.plot(
                list(x),
                [k["pocket_force_p99_n"], k["land_force_p99_n"]],
                "kv",
                label="N1013 at 3000 N, 6000 r/min, p99",
            )
        tc = out.get("validation.dawoud_tight_clearance")
        if tc and tc.get("runs"):
            k = tc["runs"][0]
            ax.plot(
                list(x),
                [k["pocket_force_p99_n"], k["land_force_p99_n"]],
                "k^",
                label="NU215 preloaded (-10 um), 6000 r/min, p99",
            )
        for i, p in enumerate(pub):
            ax.plot([i - 0.45, i + 0.45], [3 * p, 3 * p], "k--", lw=0.8)
        ax.set_yscale("log")
        ax.set_xticks(list(x), labels)
        ax.set_ylabel("force (N)")
        c = rec["conditions"]
        ax.set_title(
            f"Cage forces, {c['inner_speed_rpm']:.0f} r/min, {c['radial_load_n']:.0f} N"
            f" ({_outcome(rec)}; dashed: 3x band top)",
            fontsize=9,
        )
        ax.legend(fontsize=7)
        save(fig, "cage_forces_1979")

    def trend(name, xkey, xlabel, title, logx=False):
        rec = out.get(name)
        if not rec or not rec.get("runs"):
            return
        xs = [r["value"] for r in rec["runs"]]
        fig, ax = plt.subplots(figsize=(5.5, 3.6))
        ax.plot(xs, _slip_pct(rec), "o-", label="ours (NU215, rigid cage)")
        ax.axhline(0.0, color="k", lw=0.6)
        if logx:
            ax.set_xscale("log")
        ax.set_xlabel(xlabel)
        ax.set_ylabel("roller-set (cage) slip (%)")
        ax.set_title(f"{title}\n({_outcome(rec)})", fontsize=9)
        ax.legend(fontsize=8)
        return fig, ax

    r = trend(
        "validation.dawoud_slip_load",
        "radial_load_n",
        "radial load (N)",
        "Slip vs load; published: slip-free only above the minimum load",
        logx=True,
    )
    if r:
        fig, ax = r
        ax.axhspan(-0.5, 0.5, color="g", alpha=0.1, label="slip-free band (criterion)")
        ax.annotate(
            "published trend: slip falls with load\n(>= 0.5 pp over the range, criterion)",
            xy=(0.8, 0.25),
            xytext=(0.05, 0.8),
            xycoords="axes fraction",
            arrowprops={"arrowstyle": "->", "color": "tab:red"},
            color="tab:red",
            fontsize=8,
        )
        ax.legend(fontsize=8)
        save(fig, "dawoud_slip_load")
    for name, xlabel, title in (
        (
            "validation.dawoud_slip_speed",
            "inner-ring speed (r/min)",
            "Slip vs speed; published: rises",
        ),
        (
            "validation.dawoud_slip_oil_flow",
            "oil volume fraction of the mixture (-)",
            "Slip vs oil supply; published: rises with oil flow",
        ),
        (
            "validation.dawoud_slip_viscosity",
            "oil viscosity (mPa s)",
            "Slip vs viscosity; published (as summarised): more oil, more slip",
        ),
        (
            "validation.skidding_speed_nasa1975",
            "inner-ring speed (r/min)",
            "Skidding vs speed; NASA TN D-7870: rises, 6 % at 25,000 r/min",
        ),
    ):
        r = trend(name, None, xlabel, title)
        if r:
            fig, ax = r
            if name.endswith("nasa1975"):
                ax.errorbar(
                    [25000], [6.0], yerr=[[4.0], [12.0]], fmt="ks", label="published 6 % (3x band)"
                )
                ax.legend(fontsize=8)
            save(fig, name.split(".", 1)[1])

    rec = out.get("validation.dawoud_tight_clearance")
    if rec and rec.get("runs"):
        fig, ax = plt.subplots(figsize=(5, 3.4))
        labels = [f"{r['value'].upper()} ({1000 * r['clearance_mm']:+.0f} um)" for r in rec["runs"]]
        ax.bar(labels, _slip_pct(rec), color=["tab:green", "tab:orange"])
        ax.axhline(0.1, color="k", ls="--", lw=0.8)
        ax.axhline(-0.1, color="k", ls="--", lw=0.8)
        ax.set_ylabel("roller-set (cage) slip (%)")
        ax.set_title(f"Tight clearance: published no set slip\n({_outcome(rec)})", fontsize=9)
        save(fig, "dawoud_tight_clearance")

    rec = out.get("validation.dawoud_polyamide_mc")
    if rec and rec.get("runs"):
        fig, ax = plt.subplots(figsize=(5, 3.4))
        ax.bar([r["value"] for r in rec["runs"]], _slip_pct(rec), color=["tab:olive", "tab:blue"])
        ax.set_ylabel("roller-set (cage) slip (%)")
        ax.set_title(
            f"Brass vs polyamide cage, MC clearance: published PA66 slips less\n({_outcome(rec)})",
            fontsize=9,
        )
        save(fig, "dawoud_polyamide_mc")

    rec = out.get("validation.traction_peak_1974")
    if rec and rec.get("runs"):
        import numpy as np

        from workbench.dynamics.laws.traction import ehl_traction

        fig, (a1, a2) = plt.subplots(1, 2, figsize=(8, 3.4))
        v = np.linspace(0, 2, 400)
        for r in rec["runs"]:
            k = r["coefficients"]
            a1.plot(
                v,
                ehl_traction(v, k["ehl_a"], k["ehl_b_s_m"], k["ehl_c_s_m"], k["ehl_d"]),
                label=r["value"],
            )
        a1.set_xlabel("sliding speed (m/s)")
        a1.set_ylabel("traction coefficient")
        a1.legend(fontsize=8)
        a2.bar([r["value"] for r in rec["runs"]], [100 * r["cage_speed_cv"] for r in rec["runs"]])
        a2.set_ylabel("cage speed std / mean (%)")
        a2.set_title(f"published: the peaked curve is unstable ({_outcome(rec)})", fontsize=9)
        save(fig, "traction_peak_1974")
    return written


def main(argv=None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--only", default="", help="comma-separated case names (without 'validation.')")
    p.add_argument("--replot", action="store_true", help="only redraw the PNGs from the JSON")
    p.add_argument(
        "--context", action="store_true", help="only (re)run the N1013 context run and replot"
    )
    a = p.parse_args(argv)
    if a.replot or a.context:
        out = json.loads(RESULTS.read_text())
        if a.context:
            from workbench.storage import atomic_write_text

            out = n1013_context(out)
            atomic_write_text(RESULTS, json.dumps(out, indent=1, default=float))
    else:
        out = run([s.strip() for s in a.only.split(",") if s.strip()])
    for path in plot(out):
        print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
