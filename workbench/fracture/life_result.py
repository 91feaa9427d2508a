"""``LifeResult``: the outcome of a crack-growth life assessment, shared by every life function.

``life.crack_growth_life`` (constant amplitude), ``spectrum_life.block_loading_life`` (a
counted block) and ``life.life_for_config`` return it; it sits below both modules so that
``life`` imports ``spectrum_life`` and not the other way round. Re-exported as
``workbench.fracture.life.LifeResult``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from workbench.errors import CacheError
from workbench.fracture.materials import ParisLaw


@dataclass
class LifeResult:
    """Outcome of a crack-growth life assessment (SI inside; ``to_dict`` gives mm / MPa)."""

    cycles: float  # to the governing critical size; inf when the crack does not grow
    cycles_paris: float  # Paris-law life ignoring the threshold (what the paper tabulates)
    propagates: bool
    a0: float
    a_critical: float
    governed_by: str
    a_c_toughness: float
    ligament: float | None
    a_net_section: float | None
    sigma_max: float
    sigma_min: float
    delta_sigma: float
    R: float
    delta_K_initial: float
    K_max_initial: float
    delta_K_th: float
    geometry: str
    method: str
    material: str
    paris: ParisLaw
    blocks: float | None = None
    cycles_per_block: float | None = None
    notes: list = field(default_factory=list)
    # where the life's K comes from: "fe" (the FE K of the case, K-based block loading) or
    # "paper_form" (K = f sigma sqrt(pi a) of a stress); "" for a plain stress-based life
    K_source: str = ""
    K_max: float | None = None  # the K the life used (Pa sqrt m): the loading's K_I statistic
    hours: float | None = None  # the life in hours of operation (None: unknown or no growth)

    def to_dict(self) -> dict:
        """JSON-ready dict in engineering units; infinities become None (null)."""

        def fin(x, scale=1.0):
            if x is None or not math.isfinite(x):
                return None
            return x * scale

        p = self.paris.in_units(self.paris.units)
        return {
            "cycles": fin(self.cycles),
            "cycles_paris": fin(self.cycles_paris),
            "propagates": self.propagates,
            "a0_mm": fin(self.a0, 1e3),
            "a_critical_mm": fin(self.a_critical, 1e3),
            "governed_by": self.governed_by,
            "a_c_toughness_mm": fin(self.a_c_toughness, 1e3),
            "ligament_mm": fin(self.ligament, 1e3),
            "a_net_section_mm": fin(self.a_net_section, 1e3),
            "sigma_max_mpa": self.sigma_max / 1e6,
            "sigma_min_mpa": self.sigma_min / 1e6,
            "delta_sigma_mpa": self.delta_sigma / 1e6,
            "R": self.R,
            "delta_K_initial_mpa_sqrt_m": self.delta_K_initial / 1e6,
            "K_max_initial_mpa_sqrt_m": self.K_max_initial / 1e6,
            "delta_K_th_mpa_sqrt_m": self.delta_K_th / 1e6,
            "geometry_factor": self.geometry,
            "method": self.method,
            "material": self.material,
            "paris_C": p.C,
            "paris_m": p.m,
            "paris_units": str(p.units),
            "blocks": fin(self.blocks) if self.blocks is not None else None,
            "cycles_per_block": self.cycles_per_block,
            "notes": list(self.notes),
            "K_source": self.K_source,
            "K_max_mpa_sqrt_m": fin(self.K_max, 1e-6) if self.K_max is not None else None,
            "hours": fin(self.hours) if self.hours is not None else None,
        }

    def save(self, path) -> None:
        """Write the result as JSON (atomically; infinities as null) with the package version."""
        import json

        import workbench
        from workbench.storage import atomic_write_text

        d = {"format": "workbench.life/1", "version": workbench.__version__, **self.to_dict()}
        atomic_write_text(path, json.dumps(d, indent=2, allow_nan=False))

    @classmethod
    def from_dict(cls, d: dict) -> LifeResult:
        """The inverse of :meth:`to_dict` (engineering units in, SI inside; null = inf)."""
        from workbench.fracture.materials import ParisUnits

        def num(key, scale=1.0, none=math.inf):
            v = d.get(key)
            return none if v is None else float(v) * scale

        length, sif = (x.strip() for x in d["paris_units"].replace("/cycle", "").split(","))
        return cls(
            cycles=num("cycles"),
            cycles_paris=num("cycles_paris"),
            propagates=bool(d["propagates"]),
            a0=num("a0_mm", 1e-3),
            a_critical=num("a_critical_mm", 1e-3),
            governed_by=d["governed_by"],
            a_c_toughness=num("a_c_toughness_mm", 1e-3),
            ligament=num("ligament_mm", 1e-3, None),
            a_net_section=num("a_net_section_mm", 1e-3, None),
            sigma_max=num("sigma_max_mpa", 1e6),
            sigma_min=num("sigma_min_mpa", 1e6),
            delta_sigma=num("delta_sigma_mpa", 1e6),
            R=float(d["R"]),
            delta_K_initial=num("delta_K_initial_mpa_sqrt_m", 1e6),
            K_max_initial=num("K_max_initial_mpa_sqrt_m", 1e6),
            delta_K_th=num("delta_K_th_mpa_sqrt_m", 1e6),
            geometry=d["geometry_factor"],
            method=d["method"],
            material=d["material"],
            paris=ParisLaw(float(d["paris_C"]), float(d["paris_m"]), ParisUnits(length, sif)),
            blocks=None if d.get("cycles_per_block") is None else num("blocks"),
            cycles_per_block=d.get("cycles_per_block"),
            notes=list(d.get("notes", [])),
            K_source=str(d.get("K_source", "")),
            K_max=None if d.get("K_max_mpa_sqrt_m") is None else num("K_max_mpa_sqrt_m", 1e6),
            hours=None if d.get("hours") is None else float(d["hours"]),
        )

    @classmethod
    def load(cls, path) -> LifeResult:
        """Read a result written by :meth:`save` (no pickle)."""
        import json
        from pathlib import Path

        try:
            d = json.loads(Path(path).read_text())
            if d.get("format") != "workbench.life/1":
                raise CacheError(
                    f"{path}: not a workbench life result (format {d.get('format')!r})"
                )
            return cls.from_dict(d)
        except (OSError, ValueError, KeyError, TypeError) as err:
            raise CacheError(
                f"{path}: cannot read a life result ({type(err).__name__}: {err})"
            ) from None
