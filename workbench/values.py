"""Checks of single values, shared by every layer: a number in a range, an integer in a range,
an environment variable as a bounded number. Each refusal is a ``ConfigError`` naming the
field, the value and the allowed range. Imports only ``workbench.errors`` (the base layer:
the storage layer reads its environment variables through it, the config re-exports it)."""

from __future__ import annotations

import math
import os

from workbench.errors import ConfigError

__all__ = ["env_number", "require_int_range", "require_range"]


def require_range(
    name: str,
    value,
    low: float,
    high: float,
    unit: str = "",
    low_open: bool = False,
    why: str = "",
) -> None:
    """Raise ConfigError unless ``value`` is a finite number in [low, high] ((low, high] with
    ``low_open``); the message gives the range, its unit and, if given, where it comes from."""
    lo_b = "(" if low_open else "["
    span = f"{lo_b}{low:g}, {high:g}]" + (f" {unit}" if unit else "")
    why = f" ({why})" if why else ""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ConfigError(name, value, f"must be a finite number in {span}{why}")
    if value <= 0 and low >= 0 and (low > 0 or low_open):
        raise ConfigError(name, value, f"must be a positive finite number, in {span}{why}")
    if value < 0 and low >= 0:
        raise ConfigError(name, value, f"must be a non-negative finite number, in {span}{why}")
    if value < low or value > high or (low_open and value == low):
        raise ConfigError(name, value, f"must lie in {span}{why}")


def require_int_range(name: str, value, low: int, high: int, why: str = "") -> None:
    """Raise ConfigError unless ``value`` is an integer (not a bool) in [low, high]."""
    if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
        raise ConfigError(
            name, value, f"must be an integer in [{low}, {high}]" + (f" ({why})" if why else "")
        )


def env_number(name: str, default: float, low: float, high: float, unit: str = "") -> float:
    """The environment variable ``name`` as a number in [low, high], ``default`` when unset or empty.

    A value that is not a number (``abc``), not finite (``nan``, ``inf``) or out of range is a
    ``ConfigError`` naming the variable: a guard must never be switched off by a typo.
    """
    raw = os.environ.get(name, "")
    if raw.strip() == "":
        return float(default)
    try:
        value = float(raw)
    except ValueError:
        raise ConfigError(
            name,
            raw,
            f"environment variable must be a number in [{low:g}, {high:g}] {unit}".rstrip(),
        ) from None
    require_range(f"{name} (environment variable)", value, low, high, unit)
    return value
