"""The shared mechanics of the size guards: the machine's limits, ``--force``, the refusal.

A size guard estimates the memory (or run time) a request needs *before* the allocation
and refuses (``ConfigError`` with the estimate in the message) what the machine cannot
hold; ``--force`` (or ``WORKBENCH_FORCE=1``, which the CLI sets for the worker processes
too) lets the request through. The machine's memory is ``/proc/meminfo`` MemTotal, or
``WORKBENCH_MEMORY_GIB`` when set (tests); the run-time limit ``WORKBENCH_TIME_LIMIT_H``.

The estimates themselves live in their stages (``mesh.limits``, ``reduction.limits``,
``dynamics.limits``, ``fracture.limits``; the study's per-case checks in
``study.case_checks``): deliberately simple formulas fitted to measured runs on this
machine (docs/reliability.md), meant to be right within a factor of about two, which is
what separates "fits" from "is killed by the kernel". Output paths and names are checked
by ``workbench.storage``.
"""

from __future__ import annotations

import math
import os

from workbench.errors import ConfigError

FORCE_ENV = "WORKBENCH_FORCE"
MEMORY_ENV = "WORKBENCH_MEMORY_GIB"
TIME_ENV = "WORKBENCH_TIME_LIMIT_H"
GIB = 1024.0**3


def force_enabled() -> bool:
    """True when the user asked to skip the size guards (``--force`` / ``WORKBENCH_FORCE=1``).

    Only ``1`` and ``0`` (or unset / empty) are accepted: any other value is refused naming the
    variable, so that ``WORKBENCH_FORCE=yes`` neither forces silently nor is ignored silently.
    """
    raw = os.environ.get(FORCE_ENV, "").strip()
    if raw not in ("", "0", "1"):
        raise ConfigError(FORCE_ENV, raw, "environment variable must be 1 (force) or 0 / unset")
    return raw == "1"


def machine_memory_bytes() -> float:
    """Physical memory of the machine (``WORKBENCH_MEMORY_GIB`` overrides: a number of GiB in
    (0, 1e6]; ``nan``, ``abc`` or ``-1`` are refused naming the variable, never ignored)."""
    from workbench.config.core import env_number

    if os.environ.get(MEMORY_ENV, "").strip():
        gib = env_number(MEMORY_ENV, 0.0, 1e-6, 1e6, "GiB")
        return gib * GIB
    try:
        with open("/proc/meminfo") as fh:
            for line in fh:
                if line.startswith("MemTotal:"):
                    return float(line.split()[1]) * 1024.0
    except OSError:  # pragma: no cover - not Linux
        pass
    return 24 * GIB  # pragma: no cover


def safe_estimate(fn, *args) -> float:
    """``fn(*args)`` as a float; ``inf`` where its arithmetic overflows or divides by zero (an
    extreme request is then refused as unbounded instead of ending in an internal error)."""
    try:
        value = float(fn(*args))
    except (OverflowError, ZeroDivisionError):
        return math.inf
    return value if not math.isnan(value) else math.inf


def check_memory(estimate_bytes: float, what: str, field: str, value, hint: str = "") -> None:
    """Refuse ``what`` when ``estimate_bytes`` exceeds the machine's memory, unless forced."""
    forced = force_enabled()  # read first: a bad WORKBENCH_FORCE is refused whatever the estimate
    limit = machine_memory_bytes()
    if math.isnan(estimate_bytes):
        estimate_bytes = math.inf
    if not (estimate_bytes > limit) or forced:
        return
    est = f"{estimate_bytes / GIB:.3g} GiB" if math.isfinite(estimate_bytes) else "unbounded memory"
    raise ConfigError(
        field,
        value,
        f"{what} needs about {est} (estimate), more than this machine's {limit / GIB:.3g} GiB"
        + (f"; {hint}" if hint else "")
        + "; add --force to try anyway",
    )


def time_limit_seconds() -> float:
    """Run time above which a request is refused without --force (``WORKBENCH_TIME_LIMIT_H``, 2 h)."""
    from workbench.config.core import env_number

    return env_number(TIME_ENV, 2.0, 1e-6, 1e5, "h") * 3600.0


def check_time(estimate_s: float, what: str, field: str, value, hint: str = "") -> None:
    """Refuse ``what`` when its estimated run time exceeds ``time_limit_seconds()``, unless forced."""
    forced = force_enabled()
    limit = time_limit_seconds()
    if math.isnan(estimate_s):
        estimate_s = math.inf
    if not (estimate_s > limit) or forced:
        return
    raise ConfigError(
        field,
        value,
        f"{what} takes about {estimate_s / 3600:.3g} h on this machine (estimate), more than the"
        f" {limit / 3600:.3g} h limit"
        + (f"; {hint}" if hint else "")
        + "; add --force to run anyway",
    )
