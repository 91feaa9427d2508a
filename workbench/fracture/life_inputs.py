"""The inputs of a crack-growth life (``workbench life``): files, material, geometry factor.

- ``read_stress_history(path)``: a stress history (MPa per line, a CSV column, or ``.npy``), Pa;
- ``read_y_table(path)``: a tabulated Y(a) (``a_mm,Y`` or ``a_mm,K_mpa_sqrt_m,sigma_mpa``);
- ``geometry_factor_model``: the Y(a) of a life (constant, edge strip, table);
- ``material_with_overrides``: a library material with a user Paris law, K_C or threshold;
- ``life_warnings``: the warnings of a life that is a number but not a plausible one.

Every fault is a ``ConfigError`` naming the ``workbench life`` option that gives the input, its
value (the file and row for a file) and what is allowed; nothing is skipped.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path

import numpy as np

from workbench.errors import ConfigError

DEFAULT_Y = 1.1215  # the paper's edge crack (Tada, Paris & Irwin, The Stress Analysis of Cracks)
DEFAULT_UNITS = "m, MPa*sqrt(m)"
HISTORY_COLUMNS = ("stress_mpa", "sigma_mpa", "stress", "sigma")


def read_stress_history(path: str) -> np.ndarray:
    """Stress history (Pa) from ``.npy`` or text: one value (MPa) per line, or a CSV whose header names
    a ``stress_mpa`` (or ``sigma_mpa``) column. Every other line must be numeric: a line that is
    not is an error naming it, never skipped. At least two finite values with a non-zero range.
    """
    p = Path(path)
    if not p.is_file():
        raise ConfigError("--history", path, "no such file")
    if p.suffix == ".npy":
        try:
            h = np.load(p, allow_pickle=False)
        except (ValueError, OSError) as err:
            raise ConfigError("--history", path, f"is not a readable .npy array ({err})") from None
        if h.dtype.kind not in "iuf":
            raise ConfigError("--history", path, f"holds {h.dtype} values, not numbers")
        if h.ndim != 1:
            raise ConfigError("--history", path, f"must be a 1-D array (got shape {h.shape})")
    else:
        h = np.array(_history_values(p, path))
    h = np.asarray(h, float).ravel()
    bad = np.flatnonzero(~np.isfinite(h))
    if bad.size:
        raise ConfigError(
            "--history", path, f"value {bad[0] + 1} is {h[bad[0]]}: every stress must be finite"
        )
    if h.size < 2:
        raise ConfigError("--history", path, f"holds {h.size} value(s); a history needs at least 2")
    if np.ptp(h) == 0:
        raise ConfigError(
            "--history",
            path,
            f"is constant ({h[0]:g} MPa in all {h.size} values): no stress range, no fatigue cycle",
        )
    return h * 1e6


def _history_values(p: Path, path: str) -> list[float]:
    try:
        text = p.read_text(encoding="utf-8")
    except UnicodeDecodeError as err:
        raise ConfigError("--history", path, f"is not UTF-8 text (offset {err.start})") from None
    column = None
    vals: list[float] = []
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        cells = [c.strip() for c in line.replace(";", ",").split(",")]
        if column is None and not vals:
            names = [c.lower() for c in cells]
            if not _all_numbers(cells):  # a header
                hits = [i for i, c in enumerate(names) if c in HISTORY_COLUMNS]
                if not hits:
                    raise ConfigError(
                        "--history",
                        path,
                        f"line {number} {line!r} is not a number; a CSV needs a header column named"
                        f" one of {list(HISTORY_COLUMNS)}",
                    )
                column = (hits[0], len(cells))
                continue
            if len(cells) > 1:
                raise ConfigError(
                    "--history",
                    path,
                    f"line {number} has {len(cells)} columns and no header: give one stress (MPa)"
                    f" per line, or a header naming the stress column ({HISTORY_COLUMNS[0]})",
                )
            column = (0, 1)
        idx, width = column
        if len(cells) != width or not _all_numbers([cells[idx]]):
            raise ConfigError(
                "--history",
                path,
                f"line {number} {line!r} is not {'a number' if width == 1 else f'{width} columns'}",
            )
        vals.append(float(cells[idx]))
    return vals


def _all_numbers(cells) -> bool:
    try:
        [float(c) for c in cells]
    except ValueError:
        return False
    return True


def read_y_table(path: str):
    """Y(a) of a CSV (a_mm,Y or a_mm,K_mpa_sqrt_m,sigma_mpa); each fault is named with its row:
    a cell that is not a number, depths not increasing, a depth or Y that is not positive and
    finite."""
    from workbench.fracture.life import TabulatedY

    p = Path(path)
    if not p.is_file():
        raise ConfigError("--y-table", path, "no such file")
    with p.open(newline="") as fh:
        rows = list(csv.DictReader(r for r in fh if not r.lstrip().startswith("#")))
    if not rows:
        raise ConfigError("--y-table", path, "no rows")
    cols = set(rows[0])
    need = ["a_mm", "Y"] if "Y" in cols else ["a_mm", "K_mpa_sqrt_m", "sigma_mpa"]
    missing = [c for c in need if c not in cols]
    if missing:
        raise ConfigError(
            "--y-table",
            path,
            f"has columns {sorted(c for c in cols if c)}; need a_mm,Y or a_mm,K_mpa_sqrt_m,sigma_mpa",
        )
    table = {c: [] for c in need}
    for n, r in enumerate(rows, start=2):  # row 1 is the header
        for c in need:
            try:
                v = float(r[c])
            except (TypeError, ValueError):
                raise ConfigError(
                    f"--y-table {path} row {n} column {c}", r[c], "must be a number"
                ) from None
            if not (math.isfinite(v) and v > 0):
                raise ConfigError(
                    f"--y-table {path} row {n} column {c}", v, "must be a positive finite number"
                )
            table[c].append(v)
    a = np.array(table["a_mm"])
    bad = np.flatnonzero(np.diff(a) <= 0)
    if bad.size:
        k = int(bad[0])
        raise ConfigError(
            f"--y-table {path} row {k + 3} column a_mm",
            float(a[k + 1]),
            f"depths must increase from row to row (the row before has {a[k]:g} mm)",
        )
    if "Y" in table:
        return TabulatedY(tuple(a * 1e-3), tuple(table["Y"]))
    K = np.array(table["K_mpa_sqrt_m"]) * 1e6
    sig = np.array(table["sigma_mpa"]) * 1e6
    return TabulatedY.from_fe(a * 1e-3, K, sig)


def geometry_factor_model(
    geometry: str = "constant",
    value: float | None = None,
    y_table: str | None = None,
    ligament_mm: float | None = None,
):
    """The geometry factor Y(a) of a life: a constant ``value`` (default ``DEFAULT_Y``), an
    edge-strip model with the ligament as strip width, or a ``y_table`` CSV (``read_y_table``).
    Refused: a constant given with another model, ``tabulated`` without a table."""
    from workbench.fracture.life import make_geometry_factor

    if value is not None and (y_table or geometry != "constant"):
        given = "--y-table" if y_table else f"--geometry {geometry}"
        raise ConfigError(
            "--geometry-factor",
            value,
            f"applies to --geometry constant only; {given} computes its own Y(a)",
        )
    if value is None:
        value = DEFAULT_Y
    if y_table:
        return read_y_table(y_table)
    width = None if ligament_mm is None else ligament_mm * 1e-3
    if geometry == "tabulated":
        raise ConfigError("--geometry", "tabulated", "give the table with --y-table FILE")
    return make_geometry_factor(geometry, value=value, width=width)


def material_with_overrides(
    name: str,
    paris_C: float | None = None,
    paris_m: float | None = None,
    paris_units: str = DEFAULT_UNITS,
    K_C: float | None = None,
    delta_K_th: float | None = None,
):
    """The library material ``name`` with the given Paris law (C in ``paris_units``, m; both or
    neither), toughness ``K_C`` and threshold ``delta_K_th`` (MPa sqrt m) in its place."""
    from workbench.fracture.materials import ParisLaw, ParisUnits, get_material

    mat = get_material(name)
    if paris_C is None and paris_units != "m, MPa*sqrt(m)":
        raise ConfigError("--paris-units", paris_units, "applies to --paris-C, which is not given")
    if paris_C is not None or paris_m is not None:
        units = ParisUnits.parse(paris_units)
        if paris_C is None or paris_m is None:
            raise ConfigError("--paris-C/--paris-m", (paris_C, paris_m), "give both C and m")
        mat = mat.with_(paris=ParisLaw(paris_C, paris_m, units), name=mat.name + " (user C, m)")
    if K_C is not None:
        if not (math.isfinite(K_C) and K_C > 0):
            raise ConfigError("--K-C", K_C, "must be a positive toughness in MPa*sqrt(m)")
        mat = mat.with_(K_C=K_C * 1e6)
    if delta_K_th is not None:
        if not (math.isfinite(delta_K_th) and delta_K_th >= 0):
            raise ConfigError("--delta-K-th", delta_K_th, "must be >= 0 MPa*sqrt(m)")
        mat = mat.with_(delta_K_th=delta_K_th * 1e6)
    return mat


def life_warnings(d: dict) -> list[str]:
    """Warnings for a life that is a number but not a plausible one (printed, and in the JSON)."""
    out = []
    cyc = d.get("cycles")
    if cyc is not None and cyc < 1:
        out.append(
            f"the crack reaches its critical size in {cyc:.3g} cycles (less than one):"
            f" check the Paris C = {d.get('paris_C'):.3g} {d.get('paris_units')} and its units"
        )
    return out


def life_of_inputs(
    a0_mm: float | None,
    material,
    sigma_max_mpa: float | None = None,
    sigma_min_mpa: float | None = None,
    R: float | None = None,
    history: str | None = None,
    geometry: str = "constant",
    geometry_factor: float | None = None,
    y_table: str | None = None,
    ligament_mm: float | None = None,
    yield_strength_mpa: float | None = None,
    net_section: bool = False,
    include_compression: bool = False,
    method: str = "auto",
    apply_threshold: bool = True,
):
    """The ``LifeResult`` of a crack ``a0_mm`` in ``material``: under the cycle
    ``sigma_max_mpa`` / (``sigma_min_mpa`` or ``R``) (``life.crack_growth_life``) or under the
    repeated stress ``history`` file (``read_stress_history``, ``life.history_life``), with the
    geometry factor of ``geometry_factor_model``. ``net_section``: the net-section yield check
    with the material's strength (``yield_strength_mpa``: with that one)."""
    from workbench.fracture.life import crack_growth_life, history_life

    if a0_mm is None:
        raise ConfigError("--a0", None, "the initial crack size (mm) is required")
    if not (math.isfinite(a0_mm) and a0_mm > 0):
        raise ConfigError("--a0", a0_mm, "must be a positive crack size in mm")
    ligament = None if ligament_mm is None else ligament_mm * 1e-3
    ys = yield_strength_mpa * 1e6 if yield_strength_mpa is not None else None
    if net_section:
        if material.yield_strength is None:
            raise ConfigError(
                "--net-section",
                material.name,
                "this material has no yield strength; give --yield-strength",
            )
        ys = material.yield_strength
    geometry = geometry_factor_model(geometry, geometry_factor, y_table, ligament_mm)
    if history:
        if sigma_max_mpa is not None or sigma_min_mpa is not None or R is not None:
            raise ConfigError(
                "--history", history, "give either a history or --sigma-max/--sigma-min/--R"
            )
        res = history_life(
            read_stress_history(history),
            a0_mm * 1e-3,
            material=material,
            geometry=geometry,
            ligament=ligament,
            yield_strength=ys,
            include_compression=include_compression,
            apply_threshold=apply_threshold,
        )
    else:
        if sigma_max_mpa is None:
            raise ConfigError(
                "--sigma-max", None, "the maximum stress (MPa) is required (or --history FILE)"
            )
        if not (math.isfinite(sigma_max_mpa) and sigma_max_mpa > 0):
            raise ConfigError("--sigma-max", sigma_max_mpa, "must be a positive stress in MPa")
        res = crack_growth_life(
            a0_mm * 1e-3,
            sigma_max_mpa * 1e6,
            sigma_min=None if sigma_min_mpa is None else sigma_min_mpa * 1e6,
            R=R,
            material=material,
            geometry=geometry,
            ligament=ligament,
            yield_strength=ys,
            include_compression=include_compression,
            method=method,
            apply_threshold=apply_threshold,
        )
    return res
