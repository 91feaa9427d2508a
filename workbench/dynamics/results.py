"""Result of a bearing simulation: an xarray Dataset that saves, reloads and plots itself.

The schema (variables, dims, units, attributes) is ``dynamics.schema``; signal analysis
(spectra, the 0-1 test, the orbit regime) is ``dynamics.signals``; plots are
``dynamics.plots``. Derived figures (all on the steady window, the last
``steady_fraction`` of the run): mean cage speed and cage slip 1 - n_c / n_c,epicyclic;
roller orbital and spin slip ratios; the orbit regime; amplitude spectra of the centroid
motion and of the root stress; the crack-root stress at every integrator step and its
per-revolution maxima.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import xarray as xr

from workbench.contracts import CageMotion, KSteps, RootStressSteps
from workbench.dynamics import plots
from workbench.dynamics.cage_motion import cage_motion_of
from workbench.dynamics.frequencies import CharacteristicFrequencies, characteristic_frequencies
from workbench.dynamics.schema import REQUIRED, RESULT_FORMAT, VARIABLES, VOIGT
from workbench.dynamics.signals import (
    OrbitRegime,
    amplitude_spectrum,
    classify_orbit,
    pocket_radial_displacement,
)
from workbench.errors import CacheError, ConfigError
from workbench.fe.stress import von_mises

# Stored in single precision; every other variable in double. The dense crack-root stress
# history (output sample x root element x 6) is nine tenths of a flexible run's dataset (78 of
# 89 MB on the quick 1.5 mm case: 1501 samples x 1083 elements). The statistics over
# revolutions (p90, median of the per-revolution maxima) take sigma_ref, its instant and the
# fields from the per-step series (``step_*``) and the peak states (``peak_*``), kept in
# double with ``modal_q`` and ``interface_force``: their tables are unchanged (the quick depth
# study's table.csv byte for byte). What reads this history: the plots and spectra, the
# sigma(t) and peak-element series of ``post.loading.dynamic_crack_loading`` (fields.npz),
# and sigma_ref itself under ``statistic = "max"``, which move by float32's rounding (<= 6e-8
# relative; 18.730213871 -> 18.730214130 MPa in tests/test_study_options.py's 1 ms case).
# An empty dict stores everything in double again. ``simulate`` builds the history in
# float32 too, so a fresh result and its reloaded file hold the same values.
# ``step_front_K`` (accepted step x front station x mode, issue 19) is the other large variable
# (79 of 125 MB on the quick 1.88 mm case: 43k steps x 76 stations x 3): single precision
# (7 significant digits) is far below the K extraction's own error (about 1 %, the
# interaction-integral check) and the statistics' CIs (issue 22 item 3: the history stored
# at the size it needs).
STORAGE_DTYPES = {"root_stress": np.float32, "step_front_K": np.float32}

__all__ = [
    "REQUIRED",
    "STORAGE_DTYPES",
    "RESULT_FORMAT",
    "VARIABLES",
    "VOIGT",
    "OrbitRegime",
    "SimulationResult",
    "pocket_radial_displacement",
]


class SimulationResult:
    """A simulation's xarray Dataset with its derived figures and plots."""

    def __init__(self, dataset: xr.Dataset):
        missing = [v for v in REQUIRED if v not in dataset]
        if missing:
            raise CacheError(f"simulation dataset lacks {missing}")
        self.dataset = dataset

    # ------------------------------------------------------------ construction
    @classmethod
    def from_arrays(
        cls, time, arrays: dict, attrs: dict | None = None, cfg=None, root_elements=None
    ) -> SimulationResult:
        """Build from numpy arrays named as in ``VARIABLES`` (time first in every array).

        ``cfg`` (a WorkbenchConfig) fills the attributes the derived figures need
        (speeds, Dw, dm, guide clearance, config hash and JSON). Unknown names or
        wrong shapes raise ConfigError naming the variable.
        """
        from workbench import __version__

        time = np.asarray(time, dtype=float)
        nt = len(time)
        data_vars = {}
        sizes: dict[str, int] = {"time": nt}
        for name, value in arrays.items():
            if value is None:
                continue
            if name not in VARIABLES:
                raise ConfigError(
                    f"result.{name}",
                    "<array>",
                    f"unknown result variable; known: {sorted(VARIABLES)}",
                )
            dims, units, desc = VARIABLES[name]
            a = np.asarray(value, dtype=STORAGE_DTYPES.get(name, float))  # the stored precision
            if a.ndim != len(dims) or a.shape[0] != nt:
                raise ConfigError(
                    f"result.{name}", a.shape, f"must have dims {dims} with {nt} time samples"
                )
            for d, n in zip(dims, a.shape, strict=True):
                if sizes.setdefault(d, n) != n:
                    raise ConfigError(
                        f"result.{name}", a.shape, f"dimension {d} has {sizes[d]} entries elsewhere"
                    )
            data_vars[name] = xr.Variable(dims, a, attrs={"units": units, "long_name": desc})
        coords = {"time": ("time", time, {"units": "s"})}
        if "xy" in sizes:
            coords["xy"] = ("xy", np.array(["x", "y"]))
        if "side" in sizes:
            coords["side"] = ("side", np.array(["plus", "minus"]))
        if "component" in sizes:
            coords["component"] = ("component", np.array(VOIGT))
        for d in ("roller", "mode"):
            if d in sizes:
                coords[d] = (d, np.arange(sizes[d]))
        if "root_element" in sizes:
            ids = (
                np.arange(sizes["root_element"])
                if root_elements is None
                else np.asarray(root_elements)
            )
            coords["root_element"] = ("root_element", ids)
        a = {"result_format": RESULT_FORMAT, "workbench_version": __version__}
        a.update(attrs or {})
        a = {k: (int(v) if isinstance(v, bool) else v) for k, v in a.items() if v is not None}
        res = cls(xr.Dataset(data_vars, coords=coords, attrs=a))
        if cfg is not None:
            res.attach_config(cfg)
            res.dataset.attrs.update({k: v for k, v in a.items() if k in (attrs or {})})
        return res

    @classmethod
    def from_dataset(cls, ds: xr.Dataset, cfg=None, cage=None, parameters=None) -> SimulationResult:
        """Wrap a dataset already in this schema (``simulate.simulation_dataset`` writes it).

        ``cfg`` fills the attributes the derived figures need (its SI ones from
        ``parameters``, the ``DynamicsParameters`` of ``cfg`` the run used, when given);
        ``cage`` (a CageBody) adds ``cage_radial_displacement`` from the modal coordinates.
        """
        from workbench import __version__

        a = ds.attrs
        a.setdefault("outer_speed_rpm", 0.0)
        a.setdefault("result_format", RESULT_FORMAT)
        a.setdefault("workbench_version", __version__)
        res = cls(ds)
        if cfg is not None:
            res.attach_config(cfg, parameters)
        if cage is not None and "modal_q" in ds and "cage_radial_displacement" not in ds:
            res.dataset["cage_radial_displacement"] = xr.Variable(
                ("time", "roller"),
                pocket_radial_displacement(ds["modal_q"].values, cage),
                attrs={"units": "m", "long_name": VARIABLES["cage_radial_displacement"][2]},
            )
        return res

    def attach_config(self, cfg, parameters=None) -> SimulationResult:
        """Set the attributes that come from the config (speeds, Dw, dm, clearance, hash, JSON);
        the SI lengths from its ``DynamicsParameters`` (``parameters``, else built here)."""
        from workbench.config import asdict_clean, config_hash
        from workbench.dynamics.parameters import dynamics_parameters

        p = dynamics_parameters(cfg) if parameters is None else parameters
        op = cfg.operating
        self.dataset.attrs.update(
            config_hash=config_hash(cfg),
            config_json=json.dumps(asdict_clean(cfg), sort_keys=True),
            n_rollers=p.n_rollers,
            inner_speed_rpm=float(op.inner_speed_rpm),
            outer_speed_rpm=float(op.outer_speed_rpm),
            roller_diameter_m=p.roller_diameter,
            pitch_diameter_m=p.pitch_diameter,
            guide_clearance_m=p.guide_clearance,
            steady_fraction=float(cfg.dynamics.steady_fraction),
        )
        slips = self.roller_slip_ratios()
        for src, name in (("orbit_slip", "roller_orbit_slip"), ("spin_slip", "roller_spin_slip")):
            if src in slips:
                self.dataset[name] = xr.Variable(
                    ("time", "roller"),
                    np.asarray(slips[src].values),
                    attrs={"units": "1", "long_name": VARIABLES[name][2]},
                )
        return self

    # ------------------------------------------------------------ persistence
    def save(self, path) -> Path:
        """Write netCDF-4 (h5netcdf engine) atomically: built in memory, then temp file + rename.

        In memory first: HDF5 writing straight to a full disk segfaults (ENOSPC inside
        libhdf5); ``atomic_write_bytes`` turns it into an ``OSError`` naming the path.
        """
        from workbench.storage import atomic_write_bytes

        path = Path(path)
        ds = self.dataset
        encoding = {
            name: {"dtype": np.dtype(dt).name} for name, dt in STORAGE_DTYPES.items() if name in ds
        }
        atomic_write_bytes(path, bytes(ds.to_netcdf(engine="h5netcdf", encoding=encoding)))
        return path

    @classmethod
    def load(cls, path) -> SimulationResult:
        """Read a saved result (no pickle); CacheError if it is not one."""
        path = Path(path)
        if not path.is_file():
            raise CacheError(f"{path}: no such result file")
        try:
            ds = xr.load_dataset(path, engine="h5netcdf")
        except Exception as err:
            raise CacheError(f"{path}: not a readable netCDF file ({err})") from err
        if ds.attrs.get("result_format") != RESULT_FORMAT:
            raise CacheError(
                f"{path}: result_format {ds.attrs.get('result_format')!r}, expected {RESULT_FORMAT!r}"
            )
        return cls(ds)

    # ------------------------------------------------------------ basic views
    @property
    def time(self) -> np.ndarray:
        return np.asarray(self.dataset["time"].values)

    @property
    def rigid_cage(self) -> bool:
        if "rigid_cage" in self.dataset.attrs:
            return bool(self.dataset.attrs["rigid_cage"])
        return "modal_q" not in self.dataset or self.dataset.sizes.get("mode", 0) == 0

    def steady(self) -> np.ndarray:
        """Boolean mask of the steady window (the last ``steady_fraction`` of the run)."""
        t = self.time
        f = float(self.dataset.attrs.get("steady_fraction", 0.5))
        return t >= t[-1] - f * (t[-1] - t[0])

    @property
    def cage_speed_rpm(self) -> np.ndarray:
        return np.asarray(self.dataset["cage_speed"].values) * 60.0 / (2.0 * math.pi)

    def frequencies(self) -> CharacteristicFrequencies | None:
        a = self.dataset.attrs
        try:
            return characteristic_frequencies(
                float(a["inner_speed_rpm"]),
                float(a["outer_speed_rpm"]),
                float(a["roller_diameter_m"]),
                float(a["pitch_diameter_m"]),
                int(a["n_rollers"]),
            )
        except KeyError:
            return None

    @property
    def epicyclic_cage_speed_rpm(self) -> float:
        """n_c,epi = [n_i (1 - Dw/dm) + n_o (1 + Dw/dm)] / 2 (pure rolling); nan without the attributes."""
        f = self.frequencies()
        if f is None:
            return math.nan
        a = self.dataset.attrs
        g = float(a["roller_diameter_m"]) / float(a["pitch_diameter_m"])
        return 0.5 * (float(a["inner_speed_rpm"]) * (1 - g) + float(a["outer_speed_rpm"]) * (1 + g))

    # ------------------------------------------------------------ derived figures
    def mean_cage_speed_rpm(self) -> float:
        return float(np.mean(self.cage_speed_rpm[self.steady()]))

    def cage_slip(self) -> float | None:
        """1 - n_c / n_c,epicyclic on the steady window (None if the epicyclic speed is 0 or unknown)."""
        n_epi = self.epicyclic_cage_speed_rpm
        if not math.isfinite(n_epi) or n_epi == 0.0:
            return None
        return 1.0 - self.mean_cage_speed_rpm() / n_epi

    def roller_slip_ratios(self) -> xr.Dataset:
        """Per-roller slip ratios vs pure rolling: orbital 1 - phi'/omega_c,epi, spin 1 - omega_r/omega_r,epi."""
        from workbench.dynamics.frequencies import epicyclic_speeds

        a = self.dataset.attrs
        rpm = 2 * math.pi / 60
        w_c, w_r = epicyclic_speeds(
            float(a["inner_speed_rpm"]) * rpm,
            float(a["outer_speed_rpm"]) * rpm,
            float(a["roller_diameter_m"]),
            float(a["pitch_diameter_m"]),
        )
        out = {}
        if "roller_orbit_speed" in self.dataset and w_c != 0:
            out["orbit_slip"] = 1.0 - self.dataset["roller_orbit_speed"] / w_c
        if "roller_spin_speed" in self.dataset and w_r != 0:
            out["spin_slip"] = 1.0 - self.dataset["roller_spin_speed"] / w_r
        return xr.Dataset(out)

    def root_von_mises(self) -> np.ndarray | None:
        """Crack-root von Mises stress [Pa], max over the root elements, per time sample.

        None when the result has no crack-root stress: a rigid cage, or a
        flexible cage without a crack (zero root elements).
        """
        if "root_stress" not in self.dataset:
            return None
        root = self.dataset["root_stress"].values
        if root.ndim < 2 or root.shape[1] == 0:
            return None
        return von_mises(root).max(axis=1)

    def max_root_stress_mpa(self) -> float | None:
        """Largest crack-root von Mises stress over the whole run [MPa] (None for a rigid cage):
        over every integrator step when they were recorded, else over the output samples."""
        if self.rigid_cage:
            return None
        st = self.root_stress_steps
        if st is not None and st.samples:
            return float(np.max(st.von_mises_pa)) * 1e-6
        s = self.root_von_mises()
        if s is None:
            return None
        return float(np.max(s)) * 1e-6

    @property
    def root_stress_steps(self) -> RootStressSteps | None:
        """The crack-root stress at every accepted integrator step (None without one)."""
        ds = self.dataset
        if "step_time" not in ds:
            return None
        return RootStressSteps(
            time_s=np.asarray(ds["step_time"].values),
            von_mises_pa=np.asarray(ds["step_root_von_mises"].values),
            max_principal_pa=np.asarray(ds["step_root_max_principal"].values),
            opening_pa=np.asarray(ds["step_root_opening"].values),
            cage_angle_rad=np.asarray(ds["step_cage_angle"].values),
            settle_s=float(ds.attrs.get("settle_s", 0.0)),
        )

    @property
    def front_K_steps(self) -> KSteps | None:
        """K_I, K_II, K_III along the crack front at every accepted step (None: not recorded)."""
        ds = self.dataset
        if "step_front_K" not in ds:
            return None
        K = np.asarray(ds["step_front_K"].values, dtype=float)
        s = (
            np.asarray(ds["front_station"].values, dtype=float)
            if "front_station" in ds.coords
            else np.arange(K.shape[1], dtype=float)
        )
        return KSteps(
            time_s=np.asarray(ds["step_time"].values),
            K_I_pa=K[:, :, 0],
            K_II_pa=K[:, :, 1],
            K_III_pa=K[:, :, 2],
            station_s_m=s,
        )

    def radial_displacement(self) -> np.ndarray | None:
        """Largest |radial displacement| of the pocket reference nodes per sample [m]."""
        if "cage_radial_displacement" not in self.dataset:
            return None
        return np.max(np.abs(self.dataset["cage_radial_displacement"].values), axis=1)

    def centroid(self, relative_to: str | None = None) -> np.ndarray:
        """Cage centroid (nt, 2) [m], optionally relative to ``inner_position`` or ``outer_position``."""
        c = np.asarray(self.dataset["cage_position"].values, dtype=float)
        if relative_to:
            c = c - np.asarray(self.dataset[relative_to].values, dtype=float)
        return c

    def orbit_regime(self, **thresholds) -> OrbitRegime:
        """Regime of the cage centroid orbit on the steady window (``signals.classify_orbit``;
        keyword arguments: its thresholds)."""
        mask = self.steady()
        centre = (
            np.asarray(self.dataset["inner_position"].values)[mask]
            if "inner_position" in self.dataset
            else None
        )
        f = self.frequencies()
        return classify_orbit(
            self.time[mask],
            self.centroid()[mask],
            centre,
            float(self.dataset.attrs.get("guide_clearance_m", 0.0)),
            f.ftf_hz if f else math.nan,
            **thresholds,
        )

    def spectrum(self, signal: str = "centroid_x"):
        """(frequencies [Hz], amplitude) on the steady window.

        signal: ``centroid_x``, ``centroid_y`` [m], ``root_stress`` [Pa] (max von Mises),
        ``cage_speed`` [rad/s].
        """
        mask = self.steady()
        t = self.time[mask]
        if signal in ("centroid_x", "centroid_y"):
            x = self.centroid()[mask, 0 if signal.endswith("x") else 1]
        elif signal == "root_stress":
            s = self.root_von_mises()
            if s is None:
                raise ConfigError("signal", signal, "this result has no crack-root stress")
            x = s[mask]
        elif signal == "cage_speed":
            x = np.asarray(self.dataset["cage_speed"].values)[mask]
        else:
            raise ConfigError(
                "signal", signal, "must be centroid_x, centroid_y, root_stress or cage_speed"
            )
        return amplitude_spectrum(t, x)

    def cage_motion(self, **thresholds) -> CageMotion:
        """The cage's motion class over the settled window (``dynamics.cage_motion``; keyword
        arguments: its thresholds)."""
        return cage_motion_of(self, **thresholds)

    def summary(self) -> dict:
        """The CLI's JSON figures (without timing keys)."""
        reg = self.orbit_regime()
        return {
            "cage_speed_rpm": self.mean_cage_speed_rpm(),
            "epicyclic_cage_speed_rpm": self.epicyclic_cage_speed_rpm,
            "cage_slip": self.cage_slip(),
            "max_root_stress_mpa": self.max_root_stress_mpa(),
            "orbit_regime": reg.regime,
            "orbit": reg.as_dict(),
            "cage_motion": self.cage_motion().to_json(),
            "simulated_s": float(self.time[-1] - self.time[0]),
        }

    # ------------------------------------------------------------ plots (dynamics.plots)
    def plot_cage_speed(self, ax=None):
        return plots.plot_cage_speed(self, ax)

    def plot_orbit(self, ax=None, relative_to: str | None = None):
        return plots.plot_orbit(self, ax, relative_to)

    def plot_root_stress(self, ax=None):
        return plots.plot_root_stress(self, ax)

    def plot_radial_displacement(self, ax=None):
        return plots.plot_radial_displacement(self, ax)

    def plot_spectrum(self, ax=None, signal: str = "centroid_x"):
        return plots.plot_spectrum(self, ax, signal)
