"""Verification cases: one registry, used by ``workbench verify`` and by the tests.

A case is a function decorated with ``@case(...)`` that computes one or more
quantities and returns a list of ``Check`` (reference value with its source,
computed value, tolerance). The test suite calls the same functions (no
second copy), so the table in docs/verification.md and the tests cannot drift.

Writing a case::

    from workbench.verify.core import Check, case

    @case("fe.patch_test", stage="fe", quick=True)
    def patch_test(**opts) -> list[Check]:
        err = ...
        return [Check("max |u - u_exact|/|u|", computed=err, reference=0.0,
                      source="Irons patch test (exact for linear fields)",
                      tol=1e-10, mode="abs")]

``mode="rel"`` compares |computed - reference| / |reference| with ``tol``;
``mode="abs"`` compares |computed - reference|; ``mode="le"`` requires
computed <= reference (bounds); ``mode="ge"`` requires computed >= reference.
Keyword options let a test inject a deliberately wrong input and prove that
the case can fail.
"""

from __future__ import annotations

import fnmatch
import math
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field


@dataclass
class Check:
    quantity: str
    computed: float
    reference: float
    source: str
    tol: float
    mode: str = "rel"  # rel | abs | le | ge

    @property
    def error(self) -> float:
        if self.mode == "rel":
            denom = abs(self.reference) if self.reference != 0 else 1.0
            return abs(self.computed - self.reference) / denom
        if self.mode == "abs":
            return abs(self.computed - self.reference)
        if self.mode == "le":
            return max(0.0, self.computed - self.reference)
        if self.mode == "ge":
            return max(0.0, self.reference - self.computed)
        raise ValueError(f"unknown check mode {self.mode!r}")

    @property
    def passed(self) -> bool:
        e = self.error
        if not math.isfinite(self.computed) or not math.isfinite(e):
            return False
        if self.mode in ("le", "ge"):
            return e <= self.tol
        return e <= self.tol


class CaseSkipped(Exception):
    """Raised by a case whose optional dependency is missing: reported as skipped, with the reason."""


@dataclass
class CaseResult:
    case: str
    stage: str
    quantity: str
    reference: float
    source: str
    computed: float
    error: float
    mode: str
    tol: float
    passed: bool
    seconds: float
    message: str = ""

    def as_dict(self) -> dict:
        return asdict(self)


@dataclass
class Case:
    name: str
    stage: str
    func: Callable[..., list[Check]]
    quick: bool = True
    description: str = ""
    tags: list[str] = field(default_factory=list)

    def run(self, **opts) -> list[CaseResult]:
        t0 = time.perf_counter()
        try:
            checks = self.func(**opts)
            msg = ""
        except CaseSkipped as err:  # an optional dependency is missing: not a failure of the code
            nan = math.nan
            return [
                CaseResult(
                    self.name,
                    self.stage,
                    "(skipped)",
                    nan,
                    "",
                    nan,
                    nan,
                    "abs",
                    0.0,
                    True,
                    time.perf_counter() - t0,
                    f"skipped: {err}",
                )
            ]
        except Exception as err:  # a crashing case is a failing case, reported as such
            checks = None
            msg = f"{type(err).__name__}: {err}"
        dt = time.perf_counter() - t0
        if checks is None:
            return [
                CaseResult(
                    self.name,
                    self.stage,
                    "(case raised)",
                    math.nan,
                    "",
                    math.nan,
                    math.nan,
                    "abs",
                    0.0,
                    False,
                    dt,
                    msg,
                )
            ]
        out = []
        for c in checks:
            out.append(
                CaseResult(
                    self.name,
                    self.stage,
                    c.quantity,
                    float(c.reference),
                    c.source,
                    float(c.computed),
                    float(c.error),
                    c.mode,
                    float(c.tol),
                    bool(c.passed),
                    dt / max(len(checks), 1),
                )
            )
        return out


REGISTRY: dict[str, Case] = {}


def case(name: str, stage: str, quick: bool = True, description: str = ""):
    """Register a verification case (``quick=False``: only in the full run)."""

    def deco(func):
        if name in REGISTRY:
            raise ValueError(f"verification case {name!r} registered twice")
        REGISTRY[name] = Case(name, stage, func, quick, description or (func.__doc__ or "").strip())
        return func

    return deco


# Every case module, in the order ``workbench verify`` lists their cases; one function each,
# a plain import: a missing module is an ImportError (tests/test_verify_modules.py checks the
# list against the folder).


def _cases_fe():
    from workbench.verify import cases_fe as m

    return m


def _cases_mesh():
    from workbench.verify import cases_mesh as m

    return m


def _cases_fracture():
    from workbench.verify import cases_fracture as m

    return m


def _cases_growth():
    from workbench.verify import cases_growth as m

    return m


def _cases_fracture_cage():
    from workbench.verify import cases_fracture_cage as m

    return m


def _cases_fracture_methods():
    from workbench.verify import cases_fracture_methods as m

    return m


def _cases_life():
    from workbench.verify import cases_life as m

    return m


def _cases_reduction():
    from workbench.verify import cases_reduction as m

    return m


def _cases_dynamics():
    from workbench.verify import cases_dynamics as m

    return m


def _cases_dynamics_laws():
    from workbench.verify import cases_dynamics_laws as m

    return m


def _cases_post():
    from workbench.verify import cases_post as m

    return m


def _cases_interop():
    from workbench.verify import cases_interop as m

    return m


def _cases_validation():
    from workbench.verify import cases_validation as m

    return m


def _cases_validation_motion():
    from workbench.verify import cases_validation_motion as m

    return m


CASE_IMPORTS = (
    _cases_fe,
    _cases_mesh,
    _cases_fracture,
    _cases_growth,
    _cases_fracture_cage,
    _cases_fracture_methods,
    _cases_life,
    _cases_reduction,
    _cases_dynamics,
    _cases_dynamics_laws,
    _cases_post,
    _cases_interop,
    _cases_validation,
    _cases_validation_motion,
)


def case_modules() -> list[str]:
    """The names of the case modules (each imported)."""
    return [load().__name__ for load in CASE_IMPORTS]


def load_cases() -> dict[str, Case]:
    """Import every case module (each registers its cases with ``@case``)."""
    for load in CASE_IMPORTS:
        load()
    return REGISTRY


def select(pattern: str | None = None, quick: bool = False) -> list[Case]:
    cases = load_cases().values()
    out = []
    for c in cases:
        if quick and not c.quick:
            continue
        # validation cases compare with measured bearings and their failures are findings
        # (docs/validation.md): they run only when a pattern selects them (--only validation)
        if pattern is None and c.stage == "validation":
            continue
        if pattern and not (fnmatch.fnmatch(c.name, pattern) or pattern in c.name):
            continue
        out.append(c)
    return out


def run_case(name: str, **opts) -> list[CaseResult]:
    """Run one case by name (what the tests call)."""
    load_cases()
    return REGISTRY[name].run(**opts)


def assert_case(name: str, **opts) -> list[CaseResult]:
    """Run a case and raise AssertionError listing every failing check (for pytest)."""
    results = run_case(name, **opts)
    bad = [r for r in results if not r.passed]
    if bad:
        lines = [
            f"{r.case}: {r.quantity}: computed {r.computed!r} vs reference {r.reference!r}"
            f" ({r.mode} error {r.error:.3g} > tol {r.tol:g}) {r.message}"
            for r in bad
        ]
        raise AssertionError("\n".join(lines))
    return results
