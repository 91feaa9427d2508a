"""Matplotlib figures of a study (Agg backend, PNG, written atomically).

Each function takes the finished cases ``[(case, result, case_dir)]`` and the
output folder and returns the file name it wrote (or ``None`` when the data it
needs is missing, e.g. no dynamics in the ``static`` chain).
"""

from __future__ import annotations

import io
import logging
import re
from pathlib import Path

import numpy as np

from workbench.fracture.fits import cubic_fit
from workbench.storage import atomic_write_bytes

log = logging.getLogger(__name__)


def _plt():
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    return plt


def _save(fig, path: Path) -> str:
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, bbox_inches="tight")
    _plt().close(fig)
    atomic_write_bytes(path, buf.getvalue())
    return path.name


def _figure(*args, **kw):
    """``plt.subplots`` with constrained layout (no overlapping labels between panels)."""
    return _plt().subplots(*args, layout="constrained", **kw)


def _ok(cases):
    return [(c, r, d) for c, r, d in cases if r.ok]


def _values(cases, name: str) -> np.ndarray:
    """A ``CaseResult`` attribute of every case as floats (None -> NaN)."""
    return np.array(
        [np.nan if getattr(r, name) is None else getattr(r, name) for _, r, _ in cases], dtype=float
    )


_MEASURE_NAMES = {
    "von_mises": "von Mises",
    "max_principal": "max principal",
    "opening": "opening, signed",
}
_UNIT_SUFFIXES = {
    "_mm": "mm",
    "_deg": "°",
    "_n": "N",
    "_rpm": "r/min",
    "_mpa": "MPa",
    "_s": "s",
    "_um": "µm",
    "_hz": "Hz",
}
_PREFIXES = {"cracks": "crack", "operating": "", "mesh": "mesh", "dynamics": "", "cage": "cage"}


def parameter_label(parameter: str) -> str:
    """A swept parameter's plain name with its unit: ``cracks[0].depth_mm`` -> ``crack depth (mm)``."""
    if not parameter:
        return "case"
    parts = [re.sub(r"\[\d+\]", "", x) for x in parameter.split(".")]
    leaf = parts[-1]
    unit = ""
    for suffix, u in _UNIT_SUFFIXES.items():
        if leaf.endswith(suffix):
            leaf, unit = leaf[: -len(suffix)], u
            break
    prefix = _PREFIXES.get(parts[0], parts[0].replace("_", " ")) if len(parts) > 1 else ""
    name = " ".join(x for x in (prefix, leaf.replace("_", " ")) if x)
    return f"{name} ({unit})" if unit else name


_GREEK = {"σ": r"\sigma", "Δ": r"\Delta"}
_SUBSCRIPT = re.compile(r"([σΔ]?[A-Za-z]?)_([A-Za-z0-9]+(?:,[A-Za-z0-9]+)?)")


def mathtext(text: str) -> str:
    """Subscripted names as matplotlib mathtext: ``σ_vM`` -> ``$\\sigma_{vM}$``, ``K_I,max`` ->
    ``$K_{I,max}$``, ``ΔK_th`` -> ``$\\Delta K_{th}$`` (no raw underscore reaches a figure)."""

    def repl(m):
        base = "".join(
            _GREEK.get(ch, ch) + (" " if ch in _GREEK and len(m.group(1)) > 1 else "")
            for ch in m.group(1)
        )
        return f"${base.strip()}_{{{m.group(2)}}}$"

    return _SUBSCRIPT.sub(repl, text)


def _ordered_legend(ax, **kw):
    """The axes' legend with the cases first and the reference lines after them."""
    handles, labels = ax.get_legend_handles_labels()
    refs = [i for i, lab in enumerate(labels) if lab in _REFERENCE_LABELS]
    order = [i for i in range(len(labels)) if i not in refs] + refs
    ax.legend([handles[i] for i in order], [labels[i] for i in order], **kw)


_REFERENCE_LABELS = {"epicyclic (no-slip) speed"}


def _legend_below(ax, ncol: int = 2):
    """The axes' legend under the plot, outside the data (no entry hides a point)."""
    handles, labels = ax.get_legend_handles_labels()
    if handles:
        ax.legend(
            handles,
            labels,
            loc="upper center",
            bbox_to_anchor=(0.5, -0.18),
            fontsize=8,
            ncol=ncol,
            frameon=False,
        )


def numeric_axis(cases, parameter: str):
    """x values of the sweep: the parameter if numeric, else the case positions."""
    xs = []
    for c, _, _ in cases:
        v = c.params.get(parameter) if parameter else None
        if isinstance(v, (int, float)) and not isinstance(v, bool):
            xs.append(float(v))
        else:
            return np.arange(len(cases), dtype=float), [c.label for c, _, _ in cases], False
    return np.array(xs), [c.label for c, _, _ in cases], True


def _ci_errors(values, cis):
    """(2, n) asymmetric error bars of ``values`` from their CIs (NaN where none)."""
    lo, hi = [], []
    for v, ci in zip(values, cis, strict=True):
        if ci and np.isfinite(v) and ci[0] is not None and ci[1] is not None:
            lo.append(max(v - float(ci[0]), 0.0))
            hi.append(max(float(ci[1]) - v, 0.0))
        else:
            lo.append(np.nan)
            hi.append(np.nan)
    return np.array([lo, hi])


def plot_sigma_and_life(
    cases,
    out: Path,
    parameter: str,
    xlabel: str,
    paper_rows: list[dict] | None = None,
    title: str = "",
):
    """The crack loading and the life against the swept parameter, ours beside the paper's.

    Panels: K_I,max with its 95 % CI and ΔK_th (where the K-based loading is computed); the
    stresses (nominal σ_nom, the root stress under its own name with its CI, the paper's
    σmax); the lives (governing, paper form, the paper's). ``paper_rows``: ``table_rows`` of
    every case (failed ones too), in the order of ``cases``.
    """
    rows = paper_rows or [{} for _ in cases]
    pairs = [(cr, row) for cr, row in zip(cases, rows, strict=False) if cr[1].ok]
    if not pairs:
        return None
    cases = [cr for cr, _ in pairs]
    rows = [row for _, row in pairs]
    x, labels, numeric = numeric_axis(cases, parameter)

    def col(key):
        return np.array([np.nan if row.get(key) is None else row[key] for row in rows], float)

    k_max = col("K_I_max_mpa_sqrt_m")
    has_k = bool(np.isfinite(k_max).any())
    fig, axes = _figure(1, 3 if has_k else 2, figsize=(13 if has_k else 9.5, 4.2))
    axes = list(axes)
    if has_k:
        ak = axes.pop(0)
        kci = [
            (row.get("K_I_max_ci95_lo_mpa_sqrt_m"), row.get("K_I_max_ci95_hi_mpa_sqrt_m"))
            for row in rows
        ]
        ak.errorbar(
            x,
            k_max,
            yerr=_ci_errors(k_max, kci),
            fmt="o-",
            capsize=3,
            label=mathtext("K_I,max, 95 % CI"),
        )
        th = col("delta_K_th_mpa_sqrt_m")
        if np.isfinite(th).any():
            ak.axhline(np.nanmax(th), ls="--", color="C3", lw=1, label=mathtext("ΔK_th"))
        ak.set_ylabel(mathtext("K_I,max (MPa√m)"))
        ak.set_title("K-based crack loading", fontsize=10)
    a1, a2 = axes
    sig_nom = col("sigma_nominal_mpa")
    if np.isfinite(sig_nom).any():
        a1.plot(x, sig_nom, "D-", label=mathtext("σ_nom (from K)"))
    root = _values(cases, "sigma_max_mpa")
    name = str(rows[0].get("root_stress_name") or "root stress")
    root_ci = [r.sigma_ci95_mpa for _, r, _ in cases]
    a1.errorbar(
        x,
        root,
        yerr=_ci_errors(root, root_ci),
        fmt="o-",
        capsize=3,
        label=mathtext(f"{name}, 95 % CI"),
    )
    ps = col("paper_sigma_max_mpa")
    if np.isfinite(ps).any():
        a1.plot(x, ps, "s--", color="k", label="Yang et al. 2025 σmax")
    a1.set_ylabel("stress (MPa)")
    a1.set_title("stresses", fontsize=10)
    life = _values(cases, "cycles")
    life_pf = _values(cases, "cycles_paper_form")
    if np.isfinite(life_pf).any():
        a2.semilogy(x, life_pf, "o-", label="paper form (f = 1.1215, no threshold)")
    if np.isfinite(life).any():
        a2.semilogy(x, life, "^:", label="governing (ligament, threshold)")
    pl = col("paper_cycles")
    if np.isfinite(pl).any():
        a2.semilogy(x, pl, "s--", color="k", label="Yang et al. 2025")
    a2.set_ylabel("propagation life (load cycles)")
    mats = {r.life.material for _, r, _ in cases if r.life is not None}
    fitted = bool(mats) and mats <= {"brass", "brass_yang2025_calibrated"}
    a2.set_title(
        "life (Paris constants fitted to the paper's lives)" if fitted else "life", fontsize=10
    )
    for a in fig.axes:
        a.set_xlabel(parameter_label(parameter) if parameter else xlabel)
        a.grid(True, alpha=0.3)
        if not numeric:
            a.set_xticks(x, labels)
        _legend_below(a, ncol=1)
    fig.suptitle(title or f"Crack loading and life against {parameter_label(parameter)}")
    return _save(fig, out / "sigma_and_life.png")


def cubic_life_fit(x: np.ndarray, cycles: np.ndarray) -> dict | None:
    """The paper's cubic N(x) = A x^3 + B x^2 + C x + D (``workbench.fracture.fits.cubic_fit``;
    a lower-degree polynomial through fewer than four points). With four points or fewer the
    polynomial interpolates them exactly (``exact``: no residual degree of freedom, R² = 1 says
    nothing); ``log_linear`` is the two-parameter fit ln N = a + b x beside it, with its R² on
    ln N, which has residual freedom from three points on."""
    good = np.isfinite(x) & np.isfinite(cycles) & (cycles > 0)
    x, cycles = x[good], cycles[good]
    if len(x) < 2:
        return None
    deg = min(3, len(x) - 1)
    if deg == 3:
        fit = cubic_fit(x, cycles)
        coeffs, r2 = list(fit.coefficients), fit.r2
        source = "workbench.fracture.fits.cubic_fit"
    else:
        coeffs = list(np.polyfit(x, cycles, deg))
        coeffs = [0.0] * (4 - len(coeffs)) + coeffs
        pred = np.polyval(coeffs, x)
        ss = float(((cycles - cycles.mean()) ** 2).sum())
        r2 = 1.0 - float(((cycles - pred) ** 2).sum()) / ss if ss > 0 else 1.0
        source = f"numpy.polyfit degree {deg}"
    b, a = np.polyfit(x, np.log(cycles), 1)
    pred = a + b * x
    ln = np.log(cycles)
    ss = float(((ln - ln.mean()) ** 2).sum())
    r2_log = 1.0 - float(((ln - pred) ** 2).sum()) / ss if ss > 0 else 1.0
    return {
        "A": coeffs[0],
        "B": coeffs[1],
        "C": coeffs[2],
        "D": coeffs[3],
        "r2": r2,
        "n_points": int(len(x)),
        "exact": bool(len(x) <= deg + 1),
        "source": source,
        "form": "N(x) = A x^3 + B x^2 + C x + D",
        "log_linear": {
            "a": float(a),
            "b": float(b),
            "r2_ln": float(r2_log),
            "form": "ln N(x) = a + b x",
            "dof": int(len(x) - 2),
        },
    }


def plot_life_fit(cases, out: Path, parameter: str, xlabel: str):
    """The paper-form lives against the parameter with the two-parameter fit ln N = a + b x.

    The paper's cubic is drawn only when it has residual freedom (more than four points): through
    four points it interpolates exactly, and its R² = 1 would pass for a fit it is not.
    """
    cases = _ok(cases)
    x, _, numeric = numeric_axis(cases, parameter)
    if not numeric or len(cases) < 2:
        return None, None
    # the paper fits its tabulated lives: the Paris life in the paper's own form
    cycles = _values(cases, "cycles_paper_form")
    fit = cubic_life_fit(x, cycles)
    if fit is None:
        return None, None
    fig, ax = _figure(figsize=(6.5, 4.4))
    ax.semilogy(x, cycles, "o", label="workbench, Paris life in the paper's form")
    xx = np.linspace(np.nanmin(x), np.nanmax(x), 200)
    ll = fit["log_linear"]
    ax.semilogy(
        xx,
        np.exp(ll["a"] + ll["b"] * xx),
        "-",
        label=f"fit ln N = a + b x ({fit['n_points']} points, R² on ln N = {ll['r2_ln']:.3f})",
    )
    if not fit["exact"]:
        ax.semilogy(
            xx,
            np.polyval([fit["A"], fit["B"], fit["C"], fit["D"]], xx),
            "--",
            label=f"cubic fit (the paper's form), R² = {fit['r2']:.3f}",
        )
    ax.set_xlabel(parameter_label(parameter) if parameter else xlabel)
    ax.set_ylabel("propagation life (load cycles)")
    ax.set_title(
        "Life against "
        + parameter_label(parameter)
        + (
            "\n(the paper's cubic through 4 points interpolates exactly: not drawn)"
            if fit["exact"]
            else ""
        ),
        fontsize=10,
    )
    ax.grid(True, alpha=0.3, which="both")
    _legend_below(ax, ncol=1)
    return _save(fig, out / "life_fit.png"), fit


def plot_root_stress(cases, out: Path):
    """Root-stress time curves of every case (from the per-case fields.npz)."""
    fig, ax = _figure(figsize=(8, 4.2))
    n = 0
    measure = "von_mises"
    for c, r, d in _ok(cases):
        p = Path(d) / "fields.npz"
        if not p.is_file() or r.chain == "static":
            continue
        with np.load(p, allow_pickle=False) as z:
            t, s = z["time_s"], z["root_sigma_pa"]
        measure = r.sigma_measure or measure
        ax.plot(t * 1e3, s / 1e6, lw=0.8, label=c.label)
        n += 1
    if not n:
        _plt().close(fig)
        return None
    from workbench.study.report import _MEASURE_SYMBOL

    ax.set_xlabel("time (ms)")
    ax.set_ylabel(mathtext(f"crack-root {_MEASURE_SYMBOL.get(measure, measure)} (MPa)"))
    ax.set_title(
        f"Crack-root stress at the output samples ({_MEASURE_NAMES.get(measure, measure)},"
        " max over the root elements)",
        fontsize=10,
    )
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return _save(fig, out / "root_stress.png")


def _load_sims(cases):
    from workbench.dynamics.results import SimulationResult

    sims = []
    for c, _, d in _ok(cases):
        p = Path(d) / "dataset.nc"
        if p.is_file():
            try:
                sims.append((c, SimulationResult.load(p)))
            except Exception as err:  # a plot is not worth a failed study
                log.warning("cannot reload %s: %s", p, err)
    return sims


def plot_dynamics(cases, out: Path) -> dict[str, str]:
    """Cage speed, radial displacement and spectrum overlaid (one legend entry per case, each
    reference line once); the centre orbits one panel per case with one legend."""
    sims = _load_sims(cases)
    if not sims:
        return {}
    from workbench.dynamics import plots as dplots

    plt = _plt()
    files = {}

    def overlay(fname, title, draw):
        fig, ax = _figure(figsize=(8, 4.2))
        try:
            for k, (c, s) in enumerate(sims):
                draw(s, ax, c.label, k == 0)
            ax.set_title(title, fontsize=10)
            _ordered_legend(ax, fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
            files[fname.removesuffix(".png")] = _save(fig, out / fname)
        except Exception as err:  # a plot is not worth a failed study
            log.warning("%s failed: %s", fname, err)
            plt.close(fig)

    overlay(
        "cage_speed.png",
        "Cage speed",
        lambda s, ax, label, first: dplots.plot_cage_speed(s, ax, label=label, reference=True),
    )
    overlay(
        "radial_displacement.png",
        "Elastic radial displacement of the pocket interfaces (largest over the pockets)",
        lambda s, ax, label, first: dplots.plot_radial_displacement(s, ax, label=label),
    )
    f_max = None
    try:
        tops = []
        for _, s in sims:
            f, a = s.spectrum("centroid_x")
            if len(f):
                tops.append(1.5 * dplots.spectrum_content_limit(f, a))
        f_max = max(tops) if tops else None
    except Exception as err:
        log.warning("spectrum range: %s", err)
    overlay(
        "spectrum.png",
        "Spectrum of the cage centre motion (settled window)",
        lambda s, ax, label, first: dplots.plot_spectrum(
            s, ax, label=label, references=first, f_max=f_max
        ),
    )
    # orbits: one panel per case, one legend for the figure
    ncol = min(len(sims), 4)
    nrow = int(np.ceil(len(sims) / ncol))
    fig, axs = _figure(nrow, ncol, figsize=(3.3 * ncol, 3.5 * nrow + 0.6), squeeze=False)
    axes = list(axs.ravel())
    for a in axes[len(sims) :]:
        a.set_visible(False)
    try:
        for (c, s), ax in zip(sims, axes, strict=False):
            dplots.plot_orbit(s, ax=ax, legend=False)
            ax.set_title(f"{c.label}: {ax.get_title().removeprefix('orbit: ')}", fontsize=9)
        handles, labels = axes[0].get_legend_handles_labels()
        fig.legend(handles, labels, loc="outside lower center", ncol=len(labels), fontsize=8)
        fig.suptitle("Cage centre orbits (µm, fixed frame)")
        files["orbit"] = _save(fig, out / "orbit.png")
    except Exception as err:
        log.warning("orbit plot failed: %s", err)
        plt.close(fig)
    return files


def plot_convergence(h, phi, rich, out: Path, name: str, ylabel: str):
    fig, ax = _figure(figsize=(5.5, 4.2))
    ax.plot(h, phi, "o-", label="workbench")
    if rich is not None and np.isfinite(rich.extrapolated):
        ax.axhline(
            rich.extrapolated,
            ls="--",
            color="gray",
            label=f"Richardson h→0: {rich.extrapolated:.4g}",
        )
    ax.set_xlabel("element size (mm)")
    ax.set_ylabel(ylabel)
    ax.set_title(f"Mesh convergence of {ylabel.split(' (')[0]}", fontsize=10)
    ax.grid(True, alpha=0.3)
    _legend_below(ax, ncol=1)
    return _save(fig, out / f"{name}.png")


def crack_loading_figures(
    labelled_steps, out: Path, measure: str = "von_mises", statistic: str = "max"
) -> dict[str, str]:
    """Per case (label, ``RootStressSteps``): the per-revolution maxima after the settle window
    with the statistic and its 95 % CI band (``revolution_maxima.png``), and the rainflow
    matrix of the signed opening stress (``rainflow_matrix.png``). Cases without a complete
    revolution after settling are left out; ``statistic = "max"`` (the paper's σmax) draws
    the median of the per-revolution maxima as the band instead."""
    from workbench.errors import WorkbenchError
    from workbench.post.cycles import spectrum_of_steps
    from workbench.post.plots import plot_rainflow_matrix, plot_revolution_maxima, statistic_label
    from workbench.post.statistics import loading_statistic, revolution_extremes

    stat_name = "median_per_revolution_max" if statistic == "max" else statistic
    items = []
    for label, steps in labelled_steps:
        if steps is None or steps.samples < 2:
            continue
        try:
            ext = revolution_extremes(
                steps.time_s, steps.measure(measure), steps.cage_angle_rad, steps.settle_s
            )
        except (WorkbenchError, ValueError):  # e.g. a run that ends inside its settle window
            continue
        if ext.n_revolutions == 0:
            continue
        try:
            stat = loading_statistic(steps, measure, stat_name)
        except (WorkbenchError, ValueError):  # e.g. fewer revolutions than a CI needs
            stat = None
        try:
            spectrum = spectrum_of_steps(steps, "opening", steps.settle_s)
        except (WorkbenchError, ValueError):
            spectrum = None
        items.append((label, ext, stat, spectrum))
    if not items:
        return {}
    from workbench.study.report import _MEASURE_SYMBOL

    plt = _plt()
    files = {}
    n = len(items)
    ncol = min(n, 4)
    nrow = int(np.ceil(n / ncol))
    titles = {
        "revolution_maxima": "Per-revolution maxima of the crack-root "
        f"{mathtext(_MEASURE_SYMBOL.get(measure, measure))} after settling, with "
        f"{statistic_label(stat_name)} and its 95 % CI",
        "rainflow": "Rainflow matrix of the signed crack-root opening stress (one block)",
    }
    for key, fname in (
        ("revolution_maxima", "revolution_maxima.png"),
        ("rainflow", "rainflow_matrix.png"),
    ):
        share = key == "revolution_maxima"
        fig, axs = _figure(
            nrow,
            ncol,
            figsize=(3.9 * ncol, 3.3 * nrow + 0.8),
            squeeze=False,
            sharey=share,
        )
        axes = list(axs.ravel())
        for a in axes[n:]:
            a.set_visible(False)
        drawn = 0
        for j, ((label, ext, stat, spectrum), ax) in enumerate(zip(items, axes, strict=False)):
            if key == "revolution_maxima":
                plot_revolution_maxima(ext, stat, ax=ax, legend=False)
                ax.set_title(f"{label}: {ext.n_revolutions} revolutions", fontsize=9)
                if j % ncol:
                    ax.set_ylabel("")
            elif spectrum is not None and spectrum.n_cycles > 0:
                plot_rainflow_matrix(spectrum, ax=ax)
                ax.set_title(f"{label}: {ax.get_title()}", fontsize=9)
                if j % ncol:
                    ax.set_ylabel("")
            else:
                ax.set_visible(False)
                continue
            drawn += 1
        if drawn:
            if key == "revolution_maxima":
                handles, labels = {}, []
                for ax in axes[:n]:
                    for h, lab in zip(*ax.get_legend_handles_labels(), strict=True):
                        if lab not in handles:
                            handles[lab] = h
                            labels.append(lab)
                fig.legend(
                    [handles[lab] for lab in labels],
                    labels,
                    loc="outside lower center",
                    ncol=len(labels),
                    fontsize=8,
                )
            fig.suptitle(titles[key], fontsize=10)
            files[key if key != "rainflow" else "rainflow_matrix"] = _save(fig, out / fname)
        else:
            plt.close(fig)
    return files


def plot_crack_loading(cases, out: Path, measure: str, statistic: str) -> dict[str, str]:
    """``crack_loading_figures`` of the cases' reloaded simulations (dynamic chain)."""
    sims = _load_sims(cases)
    return crack_loading_figures(
        [(c.label, s.root_stress_steps) for c, s in sims], out, measure, statistic
    )
