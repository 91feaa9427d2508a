"""``simulate(cfg, reduced=None, ...)``: one dynamic run of the bearing, returned as a dataset.

Builds the model from the config (rigid cage, or the flexible cage of a
``ReducedCage``), starts from the quasi-static equilibrium, integrates with the
configured BDF method and records every output sample: body motions, roller
speeds, every contact force and slip, modal coordinates and the crack-root
stress at every accepted step (``reduced.root_stress(q, f, omega)``, static correction
included).
"""

from __future__ import annotations

import time

import numpy as np

from workbench.dynamics.flexible import cage_body_from_reduced
from workbench.dynamics.integrate import integrate
from workbench.dynamics.model import BearingModel
from workbench.dynamics.parameters import DynamicsParameters, dynamics_parameters
from workbench.dynamics.root_stress import RootStressRecorder
from workbench.dynamics.start import (
    flexible_start,
    perturb_orbit_angles,
    warm_up,
)
from workbench.errors import ConfigError


def build_model(
    cfg, reduced=None, rigid_cage: bool = False, damping_ratio: float | None = None
) -> BearingModel:
    """The BearingModel of ``cfg`` (its ``dynamics_parameters``, read once); flexible cage
    from ``reduced`` unless ``rigid_cage`` (``model_of_parameters``)."""
    return model_of_parameters(dynamics_parameters(cfg), reduced, rigid_cage, damping_ratio)


def model_of_parameters(
    params: DynamicsParameters,
    reduced=None,
    rigid_cage: bool = False,
    damping_ratio: float | None = None,
) -> BearingModel:
    """The BearingModel of the SI record ``params``; flexible cage from ``reduced`` unless
    ``rigid_cage``. ``damping_ratio``: modal damping ratio zeta of every kept mode,
    D = diag(2 zeta omega) (default ``params.modal_damping_ratio``, i.e.
    ``dynamics.modal_damping_ratio``; the reduction's own value is replaced).
    """
    cage = None
    if reduced is not None and not rigid_cage:
        cage = cage_body_from_reduced(reduced, params.cage.pocket_walls)
        zeta = params.modal_damping_ratio if damping_ratio is None else damping_ratio
        cage.modal_damping = 2.0 * zeta * np.sqrt(cage.modal_stiffness)
    return BearingModel.from_parameters(params, cage=cage)


_DETAIL_KEYS = {
    "inner_Q": "inner_contact_force",
    "outer_Q": "outer_contact_force",
    "inner_T": "inner_traction",
    "outer_T": "outer_traction",
    "inner_slip": "inner_slip_velocity",
    "outer_slip": "outer_slip_velocity",
}


def simulation_dataset(
    model: BearingModel,
    res,
    recorder: RootStressRecorder | None = None,
    attrs: dict | None = None,
):
    """xarray Dataset of a run in the result schema (``results.VARIABLES``), SI units.

    Dims time, xy, roller, side, mode, root_element, component and step (the root stress
    at every accepted integrator step, from ``recorder``).
    """
    import xarray as xr

    from workbench.dynamics.results import STORAGE_DTYPES, VARIABLES, VOIGT

    lay = model.layout
    Y = res.y
    nt = Y.shape[0]
    Z = model.n_rollers
    det = {k: np.empty((nt, Z)) for k in _DETAIL_KEYS}
    pocket = np.empty((nt, Z, 2))
    guide = np.empty((nt, 2))
    for i in range(nt):
        _, info = model.evaluate(res.t[i], Y[i], details=True)
        for k in _DETAIL_KEYS:
            det[k][i] = info[k]
        pocket[i, :, 0], pocket[i, :, 1] = info["pocket_plus_Q"], info["pocket_minus_Q"]
        guide[i] = info["guide_F"]
    cage_p, cage_v = Y[:, lay.pos("cage")], Y[:, lay.vel("cage")]
    arrays = {
        "inner_position": Y[:, lay.pos("inner")],
        "outer_position": Y[:, lay.pos("outer")],
        "cage_position": cage_p[:, :2],
        "cage_angle": cage_p[:, 2],
        "cage_speed": cage_v[:, 2],
        "roller_radius": Y[:, lay.pos("radius")],
        "roller_orbit_speed": Y[:, lay.vel("orbit")],
        "roller_spin_speed": Y[:, lay.vel("spin")],
        "pocket_force": pocket,
        "guide_force": guide,
    }
    arrays.update({new: det[old] for old, new in _DETAIL_KEYS.items()})
    if lay.n_modes:
        arrays["modal_q"] = Y[:, lay.pos("modal")]
        f_iface = np.stack([model.interface_forces(t, y) for t, y in zip(res.t, Y, strict=True)])
        arrays["interface_force"] = f_iface
        if recorder is not None:
            elements = recorder.history_elements(nt)
            sig = np.stack(
                [recorder.stress_of(y, f, elements) for y, f in zip(Y, f_iface, strict=True)]
            )
            if sig.shape[1]:
                arrays["root_stress"] = sig
    data = {}
    for name, a in arrays.items():
        dims, units, desc = VARIABLES[name]
        dtype = STORAGE_DTYPES.get(name, float)  # (results.STORAGE_DTYPES: the stored precision)
        data[name] = xr.Variable(
            dims, np.asarray(a, dtype=dtype), {"units": units, "long_name": desc}
        )
    coords = {
        "time": ("time", np.asarray(res.t), {"units": "s"}),
        "xy": ["x", "y"],
        "side": ["plus", "minus"],
    }
    if recorder is not None:
        coords["interface"] = list(recorder.reduced.interface_names)
        coords["xyz"] = ["x", "y", "z"]
    if "root_stress" in data:
        coords["component"] = list(VOIGT)
        ids = np.asarray(recorder.reduced.root_element_ids)
        elements = recorder.history_elements(nt)
        coords["root_element"] = ids if elements is None else ids[elements]
        if recorder.tensor_at_max is not None and elements is not None:
            # the full crack-root region at the instant of the running maximum
            data["root_stress_at_max"] = xr.Variable(
                ("root_element_all", "component"),
                np.asarray(recorder.tensor_at_max),
                {"units": "Pa", "long_name": "root stress of every root element at t_of_max"},
            )
            coords["root_element_all"] = ids
    steps = recorder.steps() if recorder is not None else None
    if steps is not None:
        for name, a in (
            ("step_time", steps.time_s),
            ("step_root_von_mises", steps.von_mises_pa),
            ("step_root_max_principal", steps.max_principal_pa),
            ("step_root_opening", steps.opening_pa),
            ("step_cage_angle", steps.cage_angle_rad),
        ):
            dims, units, desc = VARIABLES[name]
            data[name] = xr.Variable(dims, a, {"units": units, "long_name": desc})
        K = recorder.functional_steps()
        if K is not None:
            dims, units, desc = VARIABLES["step_front_K"]
            K = K.reshape(K.shape[0], -1, 3).astype(STORAGE_DTYPES.get("step_front_K", float))
            data["step_front_K"] = xr.Variable(dims, K, {"units": units, "long_name": desc})
            coords["K_mode"] = ["I", "II", "III"]
            if recorder.functional_coords is not None:
                coords["front_station"] = ("front_station", recorder.functional_coords)
    a = dict(
        method=res.method,
        steps=int(res.nsteps),
        nfev=int(res.nfev),
        wall_s=float(res.wall_s),
        simulated_s=float(res.simulated_s),
        n_rollers=model.n_rollers,
        pitch_diameter_m=2.0 * model.pitch_radius,
        roller_diameter_m=model.roller_diameter,
        inner_speed_rpm=model.inner_speed * 60.0 / (2.0 * np.pi),
        outer_speed_rpm=model.outer_speed * 60.0 / (2.0 * np.pi),
        epicyclic_ratio=model.epicyclic_ratio,
        rigid_cage=int(lay.n_modes == 0),
        n_modes=lay.n_modes,
    )
    if steps is not None:
        a["settle_s"] = float(steps.settle_s)
        a["root_stress_samples"] = int(recorder.samples)
        a["root_stress_wall_s"] = float(recorder.wall_s)
    a.update(attrs or {})
    return xr.Dataset(data, coords=coords, attrs=a)


def simulate(
    cfg,
    reduced=None,
    duration_s: float | None = None,
    method: str | None = None,
    progress: bool = True,
    rigid_cage: bool = False,
    rtol: float | None = None,
    output_rate_hz: float | None = None,
    n_modes: int | None = None,
    max_hz: float | None = None,
    damping: float | None = None,
    warmup_s: float | None = None,
    front_K=None,
):
    """Run the bearing dynamics of ``cfg`` and return a ``SimulationResult``.

    duration_s, method, rtol, output_rate_hz, damping (modal damping ratio), warmup_s (rigid
    warm-up before the flexible cage is switched on) default to ``cfg.dynamics`` (read once,
    with the rest of the config, into ``parameters.dynamics_parameters(cfg)``). With
    ``reduced`` (a ReducedCage) the cage is flexible: it starts from its quasi-static
    deformation (``start.flexible_start``) and the crack-root stress is evaluated at every
    accepted integrator step (``root_stress.RootStressRecorder``). Modes kept: those below
    ``max_hz`` and/or the lowest ``n_modes`` (``reduced.select``, which keeps the dropped
    modes' residual flexibility in the root stress); by default
    ``cfg.dynamics.modes_cutoff_hz`` if it is > 0, else the lowest ``cfg.dynamics.max_modes``.
    The recorded run covers [warmup_s, warmup_s + duration_s].

    ``front_K``: (matrix (3 ns, 3 p), station_s (ns,)) K along the crack front as a linear map
    of the displacement of the reduced cage's p recovery nodes (the fracture stage's
    ``SIFOperator.restricted(reduced.recovery_nodes)``, joined by the study pipeline):
    recorded at every accepted step beside the root stress (``step_front_K``).
    """
    params = dynamics_parameters(cfg)  # the config read once, SI from here on
    run = params.run
    full = reduced
    kept = None
    if reduced is not None and not rigid_cage:
        if n_modes is None and max_hz is None:
            if run.modes_cutoff_hz > 0:
                max_hz = run.modes_cutoff_hz
            else:
                n_modes = run.max_modes
        if n_modes is not None and n_modes < 1:
            raise ConfigError("n_modes", n_modes, "must be >= 1")
        if (n_modes is not None and n_modes < reduced.n_modes) or max_hz is not None:
            reduced = reduced.select(max_hz=max_hz, count=n_modes)
            if reduced.n_modes < 1:
                raise ConfigError("modes_cutoff_hz", max_hz, "keeps no elastic mode: raise it")
            kept = _kept_modes(full, reduced)
    duration_s = float(duration_s if duration_s is not None else run.duration_s)
    if not duration_s > 0:
        raise ConfigError("duration_s", duration_s, "must be positive")
    warmup_s = float(run.warmup_s if warmup_s is None else warmup_s)
    if not (np.isfinite(warmup_s) and warmup_s >= 0):
        raise ConfigError("warmup_s", warmup_s, "must be a non-negative number of seconds")
    if damping is not None and not (np.isfinite(damping) and 0 <= damping < 1):
        raise ConfigError("damping", damping, "must lie in [0, 1)")
    method = method or run.method
    rate = output_rate_hz or run.output_rate_hz
    rtol = rtol or run.rtol
    model = model_of_parameters(params, reduced, rigid_cage, damping)
    wall = time.perf_counter()
    y0, _ = model.quasi_static_state(cage_on_film=True)
    y0 = perturb_orbit_angles(model.layout, y0, run.orbit_perturbation_rad, run.realisation_seed)
    common = dict(
        method=method,
        rtol=rtol,
        atol=model.atol_from_options(run),  # the atol_* fields of DynamicsOptions
        max_step=run.max_step_s or np.inf,
    )
    t_start, y0 = warm_up(model, y0, warmup_s, **common)
    flexible = model.layout.n_modes > 0
    recorder = None
    if flexible:
        y0 = flexible_start(model, t_start, y0)
        functional, stations = (None, None) if front_K is None else front_K
        recorder = RootStressRecorder(model, reduced, settle_s=t_start, functional=functional)
        recorder.functional_coords = None if stations is None else np.asarray(stations)
    n_out = max(int(round(duration_s * rate)) + 1, 2)
    t_eval = np.linspace(t_start, t_start + duration_s, n_out)
    res = integrate(
        model,
        y0,
        (t_start, t_start + duration_s),
        t_eval=t_eval,
        progress=progress,
        on_step=recorder,
        **common,
    )
    try:
        from workbench.config import config_hash

        h = config_hash(cfg)
    except Exception:  # pragma: no cover - hashing is informative only
        h = ""
    attrs = {"config_hash": h, "warmup_s": warmup_s}
    if flexible:
        attrs["modal_damping_ratio"] = float(
            params.modal_damping_ratio if damping is None else damping
        )
        attrs["modes_cutoff_hz"] = float(max_hz) if max_hz is not None else 0.0
    ds = simulation_dataset(model, res, recorder, attrs)
    if flexible:
        ds = _with_peaks(ds, model, reduced, res, recorder, common["atol"], method)
    ds.attrs["total_wall_s"] = time.perf_counter() - wall
    cage = model.cage if flexible else None
    if kept is not None:
        # modal coordinates in the basis of the ReducedCage the caller passed (the dropped,
        # higher modes are zero: their quasi-static part is in root_stress, not in modal_q)
        ds = _to_full_basis(ds, kept, full.n_modes)
        cage = cage_body_from_reduced(full, params.cage.pocket_walls)
    from workbench.dynamics.results import SimulationResult

    return SimulationResult.from_dataset(ds, cfg=cfg, cage=cage, parameters=params)


def _with_peaks(ds, model, reduced, res, recorder, atol, method):
    """``ds`` with the exact state at each revolution's root-stress peak (``dynamics.peaks``)."""
    import xarray as xr

    from workbench.dynamics.peaks import peak_arrays
    from workbench.dynamics.results import VARIABLES

    t0 = time.perf_counter()
    arrays = peak_arrays(model, reduced, res, recorder, atol, method)
    if arrays is None:
        return ds
    data = {}
    for name, a in arrays.items():
        dims, units, desc = VARIABLES[name]
        data[name] = xr.Variable(dims, a, {"units": units, "long_name": desc})
    ds = ds.assign(data)
    if "root_element_all" not in ds.coords:
        ds = ds.assign_coords(root_element_all=np.asarray(reduced.root_element_ids))
    ds = ds.assign_coords(recovery_node=np.asarray(reduced.recovery_nodes))
    rec, vm = arrays["peak_step_von_mises"], arrays["peak_root_von_mises"]
    ds.attrs["peak_reconstruction_max_rel_error"] = float(np.max(np.abs(vm - rec) / rec))
    ds.attrs["peak_reconstruction_wall_s"] = time.perf_counter() - t0
    return ds


def _kept_modes(full, sel) -> np.ndarray:
    """Indices of the selected modes in the full reduced cage (matched by frequency)."""
    f_full = np.asarray(full.frequencies_hz, dtype=float)
    f_sel = np.asarray(sel.frequencies_hz, dtype=float)
    if np.array_equal(f_full[: f_sel.size], f_sel):  # select() keeps the lowest modes: a prefix
        return np.arange(f_sel.size)
    idx = np.array(
        [int(np.argmin(np.abs(f_full - f))) for f in np.asarray(sel.frequencies_hz, dtype=float)]
    )
    if len(set(idx.tolist())) != idx.size:
        raise ConfigError(
            "n_modes",
            sel.n_modes,
            "selected modes could not be matched to the reduced cage's modes",
        )
    return idx


def _to_full_basis(ds, kept: np.ndarray, n_full: int):
    import xarray as xr

    # every variable on the mode dimension is dropped before any comes back with n_full
    # modes (one at a time, the second clashed with the first's new mode length)
    full = {}
    for name, dim in (("modal_q", "time"), ("peak_modal_q", "revolution")):
        if name not in ds:
            continue
        q = ds[name].values
        qf = np.zeros((q.shape[0], n_full))
        qf[:, kept] = q
        attrs = dict(
            ds[name].attrs,
            modes_integrated=int(kept.size),
            note="modes not integrated (above the selection) are zero",
        )
        full[name] = xr.Variable((dim, "mode"), qf, attrs)
    ds = ds.drop_vars(list(full))
    for name, var in full.items():
        ds[name] = var
    ds.attrs["n_modes"] = int(n_full)
    ds.attrs["n_modes_integrated"] = int(kept.size)
    return ds
