"""Configuration templates: the presets, a commented TOML of a whole case, and a case's
differences from a preset (``workbench config init`` / ``check``, the study report).

``template_toml(cfg)`` writes every table and field of ``WorkbenchConfig`` with its value and,
above it, the note written beside the field in ``workbench/config/*.py`` (its source, or
``ASSUMED: ...``); ``PRESET_SOURCES`` names where a preset's uncommented fields come from.
"""

from __future__ import annotations

import dataclasses
import inspect
import re


# the presets a template can start from (name -> factory); one bearing for now
def _n1013():
    from workbench.config.model import n1013  # deferred: `config --help` starts at once

    return n1013()


PRESETS = {"n1013": _n1013}  # preset name -> the function that builds its config

# where the preset's uncommented fields come from (workbench/config/model.py module docstring)
PRESET_SOURCES = {
    "BearingGeometry": "Yang et al. 2025, Table 1 (consistent reading: docs/geometry.md)",
    "CageGeometry": "Yang et al. 2025, Table 1 (consistent reading: docs/geometry.md)",
    "OperatingPoint": "Yang et al. 2025, section 3 (3000 N, 6000 r/min)",
    "CrackSpec": "Yang et al. 2025, Tables 3, 5, 7",
    "MeshOptions": "Yang et al. 2025, section 3.1 (0.5 mm baseline)",
}

_FIELD = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)\s*:")


def preset(name: str):
    """The ``WorkbenchConfig`` of a preset by name (``PRESETS``)."""
    from workbench.errors import ConfigError

    if name not in PRESETS:
        raise ConfigError("--preset", name, f"one of {sorted(PRESETS)}")
    return PRESETS[name]()


def field_comments(cls) -> dict[str, list[str]]:
    """The comment lines written directly above each field of a dataclass (its source)."""
    try:
        src = inspect.getsource(cls)
    except (OSError, TypeError):
        return {}
    out: dict[str, list[str]] = {}
    pending: list[str] = []
    for line in src.splitlines():
        s = line.strip()
        if s.startswith("#"):
            pending.append(s)
            continue
        m = _FIELD.match(s)
        if m and pending:
            out[m.group(1)] = pending
        if s:
            pending = []
    return out


def _toml_value(v) -> str:
    import tomli_w

    return tomli_w.dumps({"x": v}).split("=", 1)[1].strip()


def _doc_line(cls) -> str:
    doc = inspect.getdoc(cls) or ""
    return doc.strip().splitlines()[0] if doc.strip() else ""


def _table(obj, header: str) -> list[str]:
    lines = [""]
    lines.append(header)
    doc = _doc_line(type(obj))
    if doc:
        lines.append(f"# {doc}")
    source = PRESET_SOURCES.get(type(obj).__name__)
    if source:
        lines.append(f"# Uncommented values of the preset: {source}.")
    comments = field_comments(type(obj))
    for f in dataclasses.fields(obj):
        v = getattr(obj, f.name)
        if dataclasses.is_dataclass(v):
            continue  # nested tables follow
        lines.extend(comments.get(f.name, []))
        if v is None:
            lines.append(f"# {f.name} =   (unset: give a value to set it)")
        else:
            lines.append(f"{f.name} = {_toml_value(v)}")
    for f in dataclasses.fields(obj):
        v = getattr(obj, f.name)
        if dataclasses.is_dataclass(v):
            lines.extend(_table(v, header[:-1] + f".{f.name}]"))
    return lines


def template_toml(cfg, preset_name: str = "n1013") -> str:
    """A commented TOML of ``cfg``: every field with its value and its documented source."""
    import workbench

    lines = [
        f"# A workbench case: the {preset_name} preset, every field with the note of its source.",
        f"# Written by `workbench config init --preset {preset_name}` (workbench "
        f"{workbench.__version__}).",
        "# Units are in the field names (mm, MPa, r/min, N, s). Edit the values of your bearing;",
        "# 'ASSUMED' marks a value the paper leaves open. Check the file with",
        "# `workbench config check FILE`; use it as a case (`workbench simulate --config FILE`)",
        "# or as the base of a study (add a [study] table): docs/your_bearing.md.",
    ]
    for f in dataclasses.fields(cfg):
        v = getattr(cfg, f.name)
        if dataclasses.is_dataclass(v):
            lines.extend(_table(v, f"[{f.name}]"))
        elif isinstance(v, list) and v and dataclasses.is_dataclass(v[0]):
            for item in v:
                lines.extend(_table(item, f"[[{f.name}]]"))
        else:
            lines.append("")
            lines.extend(field_comments(type(cfg)).get(f.name, []))
            lines.append(f"{f.name} = {_toml_value(v)}")
    # TOML: top-level keys must come before the first table (WorkbenchConfig.name is first)
    return "\n".join(lines) + "\n"


def changed_fields(cfg, base, prefix: str = "") -> list[tuple[str, object, object]]:
    """(dotted name, value, preset value) of every leaf field that differs from ``base``."""
    out = []
    for f in dataclasses.fields(cfg):
        v, b = getattr(cfg, f.name), getattr(base, f.name, None)
        name = f"{prefix}{f.name}"
        if dataclasses.is_dataclass(v) and dataclasses.is_dataclass(b):
            out.extend(changed_fields(v, b, name + "."))
        elif isinstance(v, list) and v and dataclasses.is_dataclass(v[0]):
            bl = list(b or [])
            for i, item in enumerate(v):
                if i < len(bl):
                    out.extend(changed_fields(item, bl[i], f"{name}[{i}]."))
                else:
                    out.append((f"{name}[{i}]", "added", None))
        elif v != b:
            out.append((name, v, b))
    return out
