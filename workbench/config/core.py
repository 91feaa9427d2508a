"""Generic dataclass <-> dict <-> TOML machinery and stable hashing.

Config objects are plain (nested) dataclasses. ``from_dict`` rebuilds them from
TOML tables with a clear error for unknown or ill-typed keys; ``config_hash``
gives a stable SHA-256 of any dataclass (used as cache keys by every stage).
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import math
import os
import types
import typing
from pathlib import Path
from typing import Any, TypeVar

import tomllib

from workbench.errors import ConfigError
from workbench.storage.atomic import atomic_write_text

# the value checks live in the base layer (the storage layer uses them too); re-exported here
from workbench.values import env_number as env_number
from workbench.values import require_int_range as require_int_range
from workbench.values import require_range as require_range

T = TypeVar("T")


def asdict_clean(obj: Any) -> Any:
    """Dataclass -> plain dict/list/scalars (tuples become lists, None dropped)."""
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        out = {}
        for f in dataclasses.fields(obj):
            v = getattr(obj, f.name)
            if v is None:
                continue
            out[f.name] = asdict_clean(v)
        return out
    if isinstance(obj, (list, tuple)):
        return [asdict_clean(v) for v in obj]
    if isinstance(obj, dict):
        return {str(k): asdict_clean(v) for k, v in obj.items()}
    if hasattr(obj, "item") and callable(obj.item):  # numpy scalar
        return obj.item()
    return obj


def _convert(tp: Any, value: Any, field: str) -> Any:
    origin = typing.get_origin(tp)
    args = typing.get_args(tp)
    if origin in (typing.Union, types.UnionType):
        if value is None and type(None) in args:
            return None
        non_none = [a for a in args if a is not type(None)]
        last_err = None
        for a in non_none:
            try:
                return _convert(a, value, field)
            except ConfigError as err:
                last_err = err
        raise last_err  # type: ignore[misc]
    if origin is typing.Literal:
        if value not in args:
            raise ConfigError(field, value, f"must be one of {list(args)}")
        return value
    if origin in (list, tuple):
        if not isinstance(value, (list, tuple)):
            raise ConfigError(field, value, "must be a list")
        inner = args[0] if args else Any
        items = [_convert(inner, v, f"{field}[{i}]") for i, v in enumerate(value)]
        return items if origin is list else tuple(items)
    if origin is dict:
        if not isinstance(value, dict):
            raise ConfigError(field, value, "must be a table")
        vt = args[1] if len(args) == 2 else Any
        return {k: _convert(vt, v, f"{field}.{k}") for k, v in value.items()}
    if dataclasses.is_dataclass(tp):
        if not isinstance(value, dict):
            raise ConfigError(field, value, f"must be a table of {tp.__name__} fields")
        return from_dict(tp, value, prefix=field)
    if tp is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ConfigError(field, value, "must be a number")
        try:
            return float(value)
        except OverflowError:  # an integer beyond double precision
            raise ConfigError(field, value, "must be a number below 1.8e308") from None
    if tp is int:
        if isinstance(value, bool) or not isinstance(value, int):
            # a whole float (TOML 4.0, 1e3); its range is the field's validate() check, which
            # shows a huge value compactly (show_value), not as its 309 digits
            if isinstance(value, float) and value.is_integer():
                return int(value)
            raise ConfigError(field, value, "must be an integer")
        return value
    if tp is bool:
        if not isinstance(value, bool):
            raise ConfigError(field, value, "must be true or false")
        return value
    if tp is str:
        if not isinstance(value, str):
            raise ConfigError(field, value, "must be a string")
        return value
    return value


# Fields that moved: a config that still sets one is told where its meaning went.
MOVED_FIELDS = {
    "reduction.damping_ratio": "dynamics.modal_damping_ratio (the reduction is undamped; the "
    "dynamics sets the modal damping of the modes it integrates)",
}


def from_dict(cls: type[T], data: dict, prefix: str = "") -> T:
    """Build dataclass ``cls`` from a (TOML) dict; unknown keys are an error."""
    hints = typing.get_type_hints(cls)
    names = {f.name for f in dataclasses.fields(cls)}
    unknown = set(data) - names
    if unknown:
        key = sorted(unknown)[0]
        where = f"{prefix}.{key}" if prefix else key
        if where in MOVED_FIELDS:
            raise ConfigError(where, data[key], f"this field moved to {MOVED_FIELDS[where]}")
        raise ConfigError(where, data[key], f"unknown field; allowed: {sorted(names)}")
    kwargs = {}
    for name, value in data.items():
        where = f"{prefix}.{name}" if prefix else name
        kwargs[name] = _convert(hints[name], value, where)
    required = [
        f.name
        for f in dataclasses.fields(cls)
        if f.init
        and f.default is dataclasses.MISSING
        and f.default_factory is dataclasses.MISSING
        and f.name not in kwargs
    ]
    if required:
        where = f"{prefix}.{required[0]}" if prefix else required[0]
        raise ConfigError(
            where,
            None,
            f"required: a [{prefix or cls.__name__}] table must give {required}"
            " (a table replaces the preset's, it does not amend it)",
        )
    return cls(**kwargs)


def require_finite(name: str, value) -> None:
    """Raise ConfigError unless ``value`` is a finite real number (bool is not a number)."""
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise ConfigError(name, value, "must be a finite number")


def require_positive(name: str, value) -> None:
    """Raise ConfigError unless ``value`` is a positive finite number."""
    require_finite(name, value)
    if value <= 0:
        raise ConfigError(name, value, "must be a positive finite number")


def require_non_negative(name: str, value) -> None:
    """Raise ConfigError unless ``value`` is a non-negative finite number."""
    require_finite(name, value)
    if value < 0:
        raise ConfigError(name, value, "must be a non-negative finite number")


def canonical_json(obj: Any) -> str:
    return json.dumps(asdict_clean(obj), sort_keys=True, separators=(",", ":"))


def config_hash(*parts: Any, length: int = 16) -> str:
    """Stable hex digest of any mix of dataclasses and JSON-able values."""
    h = hashlib.sha256()
    for p in parts:
        h.update(canonical_json(p).encode())
        h.update(b"\x00")
    return h.hexdigest()[:length]


def save_toml(obj: Any, path: str | os.PathLike) -> None:
    """Save a config dataclass as TOML (atomically)."""
    import tomli_w

    atomic_write_text(path, tomli_w.dumps(asdict_clean(obj)))


def read_toml_file(path: str | os.PathLike, field: str = "config") -> dict:
    """The table of a TOML file; ``ConfigError`` naming ``field`` and the file otherwise.

    A missing file, a folder, an unreadable file, bytes that are not UTF-8 (a
    binary or Latin-1 file: the offset of the first bad byte is given) and
    invalid TOML each get one message with the path.
    """
    path = Path(path)
    if path.is_dir():
        raise ConfigError(field, str(path), "is a folder, not a TOML file")
    if not path.is_file():
        raise ConfigError(field, str(path), "file does not exist")
    try:
        raw = path.read_bytes()
    except OSError as err:
        raise ConfigError(field, str(path), f"cannot be read ({err.strerror})") from err
    try:
        text = raw.decode("utf-8")
    except UnicodeDecodeError as err:
        raise ConfigError(
            field,
            str(path),
            f"is not UTF-8 text (byte 0x{raw[err.start]:02x} at offset {err.start}); TOML files"
            " must be UTF-8 (a binary file, or saved as Latin-1?)",
        ) from None
    if "\x00" in text:
        raise ConfigError(field, str(path), "contains NUL bytes: a binary file, not TOML")
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as err:
        raise ConfigError(field, str(path), f"is not valid TOML ({err})") from err


def load_toml(cls: type[T], path: str | os.PathLike) -> T:
    """Load a config dataclass from TOML; the result is validated if it has ``validate()``."""
    data = read_toml_file(path, "config")
    obj = from_dict(cls, data)
    if hasattr(obj, "validate"):
        obj.validate()
    return obj
