"""Convergence protocol of the crack-loading statistic (the ``workbench converge`` command:
``workbench.commands.converge``).

Starting from the defaults, each numerical setting is refined one at a time:

=================  ===========  =============================================
setting            refinement   why it can move the statistic
=================  ===========  =============================================
rtol               x 0.1        integrator error in the impacts
duration_s         x 2          sampling error: more revolutions after settle
modes_cutoff_hz    x 1.5        truncated modal basis (static correction kept)
=================  ===========  =============================================

A refinement S -> S' is *accepted as converged* when the statistic moves by
less than its 95 % confidence interval (the refined value lies inside the CI of
the run it refines) **or** by less than ``tolerance`` (5 %) of its value. If it
moves more, S' becomes the current setting and is refined again, up to
``max_refinements`` times; a setting still moving then is *not converged*. The
settings found are carried into the next setting's check, so the final
``converged_settings`` are the protocol's answer and the defaults for the paper
studies. Physics stays in the stages: this module only runs
``dynamics.simulate`` and ``post.statistics.loading_statistic`` and compares.

JSON (``convergence.json``, a stable interface): ``converged`` (bool),
``statistic`` ({name, measure}), ``steps`` (list of {setting, setting_value,
value_mpa, ci95_mpa, change, converged, n_revolutions, wall_s}), ``defaults``,
``converged_settings``, ``criterion``, ``history_source``.
"""

from __future__ import annotations

import dataclasses
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field, replace
from pathlib import Path

import tomllib

from workbench.errors import ConfigError

SETTINGS = ("rtol", "duration_s", "modes_cutoff_hz")
REFINEMENT = {"rtol": 0.1, "duration_s": 2.0, "modes_cutoff_hz": 1.5}
# The cage motion of the N1013 case settles after 30-40 ms (docs/theory/statistics.md, "Why a
# statistic"): statistics start after 40 ms unless the run's record says otherwise.
DEFAULT_SETTLE_S = 0.04
# The dynamics' default modal basis is the 30 lowest elastic modes (dynamics.simulate).
DEFAULT_MODE_COUNT = 30


@dataclass
class ProtocolOptions:
    """Options of the convergence protocol (a ``[convergence]`` table of a TOML file)."""

    statistic: str = "median_per_revolution_max"
    measure: str = "von_mises"
    tolerance: float = 0.05  # relative change accepted as converged (docs/theory/statistics.md)
    max_refinements: int = 2
    rtol: float = 0.0  # 0: dynamics.rtol of the case
    # 0.3 s: about 13 cage revolutions at 2705 r/min, 11 after the 0.04 s settle window (at
    # least 10, docs/theory/statistics.md; studies/convergence.toml has the same); 0: the
    # case's own dynamics.duration_s.
    duration_s: float = 0.3
    modes_cutoff_hz: float = 0.0  # 0: dynamics.modes_cutoff_hz, else the max_modes-th mode
    settle_s: float = -1.0  # < 0: the run's own settle time (its warm-up), at least 0.04 s
    n_boot: int = 2000
    seed: int = 0

    def validate(self, p: str = "convergence") -> ProtocolOptions:
        from workbench.contracts import STRESS_MEASURES
        from workbench.post.statistics import STATISTICS

        if self.statistic not in STATISTICS:
            raise ConfigError(f"{p}.statistic", self.statistic, f"one of {list(STATISTICS)}")
        if self.measure not in STRESS_MEASURES:
            raise ConfigError(f"{p}.measure", self.measure, f"one of {list(STRESS_MEASURES)}")
        if not (0.0 < self.tolerance < 1.0):
            raise ConfigError(f"{p}.tolerance", self.tolerance, "a fraction in (0, 1)")
        if not (isinstance(self.max_refinements, int) and 1 <= self.max_refinements <= 5):
            raise ConfigError(f"{p}.max_refinements", self.max_refinements, "an integer 1..5")
        for name in ("rtol", "duration_s", "modes_cutoff_hz"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v >= 0):
                raise ConfigError(f"{p}.{name}", v, ">= 0 (0: the case's value)")
        if self.rtol and not (1e-12 <= self.rtol <= 1e-2):
            raise ConfigError(f"{p}.rtol", self.rtol, "in [1e-12, 1e-2]")
        if not math.isfinite(self.settle_s):
            raise ConfigError(f"{p}.settle_s", self.settle_s, "finite (< 0: the run's own)")
        if self.n_boot < 100:
            raise ConfigError(f"{p}.n_boot", self.n_boot, ">= 100")
        return self


@dataclass(frozen=True)
class ProtocolSettings:
    """The numerical settings one run uses (SI)."""

    rtol: float
    duration_s: float
    modes_cutoff_hz: float | None
    settle_s: float | None = None  # None: the run's own (its warm-up), at least DEFAULT_SETTLE_S

    def refined(self, setting: str) -> ProtocolSettings:
        if setting not in REFINEMENT:
            raise ConfigError("setting", setting, f"one of {list(REFINEMENT)}")
        value = getattr(self, setting)
        if value is None:
            raise ConfigError(setting, None, "a value to refine")
        return replace(self, **{setting: value * REFINEMENT[setting]})

    def as_dict(self) -> dict:
        return dataclasses.asdict(self)


@dataclass
class ConvergenceStep:
    setting: str  # "defaults" for the first run, else the refined setting
    setting_value: float | None
    statistic: object  # contracts.StressStatistic
    change: float | None  # (refined - current) / |current|; None for the first run
    converged: bool | None
    wall_s: float

    def as_dict(self) -> dict:
        s = self.statistic
        return {
            "setting": self.setting,
            "setting_value": self.setting_value,
            "value_mpa": s.value_pa / 1e6,
            "ci95_mpa": [s.ci95_pa[0] / 1e6, s.ci95_pa[1] / 1e6],
            "change": self.change
            if self.change is not None and math.isfinite(self.change)
            else None,
            "converged": self.converged,
            "n_revolutions": int(s.n_revolutions),
            "settle_s": float(s.settle_s),
            "wall_s": self.wall_s,
        }


@dataclass
class ConvergenceResult:
    converged: bool
    statistic: str
    measure: str
    defaults: ProtocolSettings
    converged_settings: ProtocolSettings
    steps: list[ConvergenceStep]
    per_setting: dict[str, bool]
    tolerance: float
    history_source: str = ""
    notes: list[str] = field(default_factory=list)

    def as_dict(self) -> dict:
        return {
            "converged": bool(self.converged),
            "statistic": {"name": self.statistic, "measure": self.measure},
            "steps": [s.as_dict() for s in self.steps],
            "defaults": self.defaults.as_dict(),
            "converged_settings": self.converged_settings.as_dict(),
            "per_setting": dict(self.per_setting),
            "criterion": {
                "refinement": dict(REFINEMENT),
                "tolerance": self.tolerance,
                "rule": "refined value inside the 95 % CI of the run it refines, or |change| < tolerance",
            },
            "history_source": self.history_source,
            "notes": list(self.notes),
        }

    def table(self) -> str:
        """The steps as a fixed-width text table (MPa)."""
        head = f"{'setting':<16} {'value':>11} {'statistic':>10} {'95 % CI':>19} {'change':>8} {'rev':>4}  ok"
        lines = [head, "-" * len(head)]
        for s in self.steps:
            d = s.as_dict()
            val = "" if d["setting_value"] is None else f"{d['setting_value']:.4g}"
            ch = "" if d["change"] is None else f"{100 * d['change']:+.1f} %"
            ok = "" if d["converged"] is None else ("yes" if d["converged"] else "no")
            ci = f"[{d['ci95_mpa'][0]:.2f}, {d['ci95_mpa'][1]:.2f}]"
            lines.append(
                f"{d['setting']:<16} {val:>11} {d['value_mpa']:>10.2f} {ci:>19} {ch:>8} {d['n_revolutions']:>4}  {ok}"
            )
        lines.append(
            f"converged: {'yes' if self.converged else 'no'}  ({self.statistic} of {self.measure};"
            f" settings {self.converged_settings.as_dict()})"
        )
        return "\n".join(lines)


def refinement_converged(current, refined, tolerance: float) -> tuple[bool, float]:
    """(converged, relative change) of a refinement: refined value inside the current CI,
    or |refined - current| < tolerance |current|."""
    v0, v1 = current.value_pa, refined.value_pa
    change = (v1 - v0) / abs(v0) if v0 != 0 else math.inf
    inside = current.ci95_pa[0] <= v1 <= current.ci95_pa[1]
    return bool(inside or abs(change) < tolerance), float(change)


Runner = Callable[[ProtocolSettings], object]  # settings -> contracts.RootStressSteps


def run_protocol(
    runner: Runner,
    defaults: ProtocolSettings,
    statistic: str = "median_per_revolution_max",
    measure: str = "von_mises",
    tolerance: float = 0.05,
    max_refinements: int = 2,
    n_boot: int = 2000,
    seed: int = 0,
    settings: tuple[str, ...] = SETTINGS,
    log: Callable[[str], None] | None = None,
) -> ConvergenceResult:
    """Run the protocol with ``runner`` (settings -> RootStressSteps); see the module docstring."""
    from workbench.post.statistics import loading_statistic

    def evaluate(s: ProtocolSettings):
        t0 = time.perf_counter()
        steps = runner(s)
        stat = loading_statistic(
            steps, measure, statistic, n_boot=n_boot, seed=seed, settle_s=s.settle_s
        )
        return stat, time.perf_counter() - t0

    current = defaults
    stat, wall = evaluate(current)
    steps = [ConvergenceStep("defaults", None, stat, None, None, wall)]
    if log:
        log(f"defaults: {stat.value_pa / 1e6:.2f} MPa over {stat.n_revolutions} revolutions")
    per_setting: dict[str, bool] = {}
    for name in settings:
        if getattr(current, name) is None:
            raise ConfigError(name, None, "the protocol needs a value to refine")
        ok = False
        for _ in range(max_refinements):
            trial = current.refined(name)
            t_stat, wall = evaluate(trial)
            ok, change = refinement_converged(stat, t_stat, tolerance)
            steps.append(
                ConvergenceStep(name, float(getattr(trial, name)), t_stat, change, ok, wall)
            )
            if log:
                log(
                    f"{name} -> {getattr(trial, name):.4g}: {t_stat.value_pa / 1e6:.2f} MPa ({100 * change:+.1f} %)"
                )
            if ok:
                break
            current, stat = trial, t_stat
        per_setting[name] = ok
    return ConvergenceResult(
        converged=all(per_setting.values()),
        statistic=statistic,
        measure=measure,
        defaults=defaults,
        converged_settings=current,
        steps=steps,
        per_setting=per_setting,
        tolerance=tolerance,
    )


# ----------------------------------------------------------------- the dynamics runner


def default_cutoff_hz(cfg, reduced) -> float:
    """The case's mode cutoff: ``dynamics.modes_cutoff_hz`` if > 0, else just above the
    frequency of the ``dynamics.max_modes``-th mode (what ``simulate`` keeps by default)."""
    v = getattr(cfg.dynamics, "modes_cutoff_hz", None)
    if v:
        return float(v)
    count = int(getattr(cfg.dynamics, "max_modes", DEFAULT_MODE_COUNT) or DEFAULT_MODE_COUNT)
    f = list(reduced.frequencies_hz)
    return float(f[min(count, len(f)) - 1]) * (1 + 1e-9)


def simulate_runner(cfg, reduced, record: dict | None = None) -> Runner:
    """A runner that calls ``dynamics.simulate`` with the settings and returns RootStressSteps.

    Passes the cutoff as ``modes_cutoff_hz`` if ``simulate`` takes it, else as ``max_hz`` with
    no mode count. ``record`` (a dict) receives ``history_source`` of the last run
    ("steps": the dynamics' per-step record; "dense_history": rebuilt from output samples).
    """
    import inspect

    from workbench.dynamics.simulate import simulate
    from workbench.post.history import steps_from_result

    params = inspect.signature(simulate).parameters

    def run(s: ProtocolSettings):
        kw = {"duration_s": s.duration_s, "rtol": s.rtol, "progress": False}
        if "modes_cutoff_hz" in params:
            kw["modes_cutoff_hz"] = s.modes_cutoff_hz
        else:
            kw["max_hz"], kw["n_modes"] = s.modes_cutoff_hz, None
        res = simulate(cfg, reduced, **kw)
        settle = s.settle_s
        if settle is None:
            own = res.root_stress_steps
            settle = max(DEFAULT_SETTLE_S, 0.0 if own is None else float(own.settle_s))
        steps, source = steps_from_result(res, settle)
        if record is not None:
            record["history_source"] = source
        return steps

    return run


def load_protocol(path) -> tuple[ProtocolOptions, dict]:
    """(ProtocolOptions, case table) from a TOML with ``[convergence]`` and optional ``[case]``
    (``config``: a case TOML relative to the file, ``size_mm``: global element size)."""
    from workbench.config.core import from_dict

    p = Path(path)
    if not p.is_file():
        raise ConfigError("--protocol", str(p), "file does not exist")
    try:
        data = tomllib.loads(p.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as err:
        raise ConfigError("--protocol", str(p), f"is not valid TOML ({err})") from err
    unknown = set(data) - {"convergence", "case"}
    if unknown:
        raise ConfigError(sorted(unknown)[0], "table", "allowed tables: [convergence], [case]")
    opts = from_dict(ProtocolOptions, data.get("convergence", {}), "convergence").validate()
    case = dict(data.get("case", {}))
    bad = set(case) - {"config", "size_mm"}
    if bad:
        raise ConfigError(
            f"case.{sorted(bad)[0]}", case[sorted(bad)[0]], "allowed: config, size_mm"
        )
    if case.get("config"):
        case["config"] = str((p.parent / case["config"]).resolve())
    return opts, case
