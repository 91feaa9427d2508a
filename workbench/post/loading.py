"""The crack loading of one case (``contracts.CrackLoading``), from the static or the dynamic chain.

``static_crack_loading``: the FE solve of ``fe.load_cases.pocket_load_case`` is one load
cycle 0 -> F: σ_ref is the peak of the stress measure over the crack-root elements, no
cycle spectrum (the fracture stage then applies R = ``fracture.load_ratio``).

``dynamic_crack_loading``: the simulation's crack-root stress tensors at its output times
(``dataset["root_stress"]``, the mode-acceleration form of the dynamics), the stress
measure maximised over the root elements; σ_ref by ``study.statistic``: ``"max"`` (its
maximum over the output samples, the paper's σmax) or a statistic of the per-step record
(``SimulationResult.root_stress_steps``: median of the per-revolution maxima, a
time-weighted quantile, a Gumbel return level, with a bootstrap CI; by
``steps_crack_loading``); the displacement field at the instant of σ_ref recovered from the
modal coordinates ``dataset["modal_q"]``; and the cycles by ``study.stress_cycle``:

    zero_to_max  none (one cycle 0 -> σ_ref, R = fracture.load_ratio; the paper's form)
    rainflow     the signed opening stress of the per-step record after its settle time as
                 a closed repeated block, rainflow counted (ASTM E1049-85,
                 ``workbench.post.cycles.spectrum_of_steps``)

(A third form, one cycle from the history's minimum to its maximum, was removed: the
history starts from zero stress at the quasi-static start, so it was always zero_to_max.)

``steps_crack_loading(steps, measure, statistic)`` builds the loading of the dynamic chain from
the per-step record (``contracts.RootStressSteps``): the statistic with its CI
(``statistics.loading_statistic``), the rainflow spectrum of the signed opening stress
(``cycles.spectrum_of_steps``) and the instants ``t_max`` (the peak of the revolution whose
maximum is closest to the statistic: K is evaluated at a load the statistic stands for) and
``t_peak`` (the largest per-revolution maximum). The caller fills the tensors, displacement
fields and interface loads at those instants.
"""

from __future__ import annotations

import numpy as np

from workbench.contracts import CrackLoading
from workbench.errors import ConfigError, WorkbenchError
from workbench.fe.stress import stress_measure
from workbench.mesh import names
from workbench.post.cycles import spectrum_of_steps
from workbench.post.statistics import DEFAULT_N_BOOT, loading_statistic, revolution_extremes
from workbench.post.statistics import STATISTICS as STATISTICS_OF_STEPS

STRESS_CYCLES = ("zero_to_max", "rainflow")
STATISTIC_MAX = "max"  # σ_ref = the largest root stress over the output samples (the paper's σmax)
STATISTICS = (STATISTIC_MAX, *STATISTICS_OF_STEPS)
MODAL_Q = "modal_q"  # the dataset variable of the cage modal coordinates (time, mode)
ROOT_STRESS = "root_stress"  # (time, root_element, component) Pa, Voigt
INTERFACE_FORCE = "interface_force"  # (time, interface, xyz) N, cage frame


def root_element_ids(mesh, crack_index: int = 0) -> np.ndarray:
    """Elements touching the crack root: the notch-root surface of a slot, else the front of a
    sharp crack (its node set, or the nodes of ``mesh.crack_fronts``)."""
    nodes = None
    for name in (names.crack_root(crack_index), names.crack_front(crack_index)):
        if name in mesh.node_sets:
            nodes = np.asarray(mesh.node_sets[name])
            break
    if nodes is None and len(mesh.crack_fronts) > crack_index:
        nodes = np.asarray(mesh.crack_fronts[crack_index].nodes)
    if nodes is None or nodes.size == 0:
        raise WorkbenchError(f"mesh has no crack root / front node set for crack {crack_index}")
    mark = np.zeros(mesh.n_nodes, dtype=bool)
    mark[nodes] = True
    return np.flatnonzero(mark[mesh.tets].any(axis=1))


def crack_plane_normal(mesh, crack_index: int = 0) -> np.ndarray:
    """Unit normal (3,) of the crack plane: the mean of the front's e2 (``CrackFront``)."""
    if len(mesh.crack_fronts) <= crack_index:
        raise WorkbenchError(f"mesh has no crack front {crack_index}: no crack-plane normal")
    n = np.asarray(mesh.crack_fronts[crack_index].e2, dtype=float).mean(axis=0)
    return n / np.linalg.norm(n)


def root_measure_history(tensors: np.ndarray, measure: str, normal: np.ndarray) -> np.ndarray:
    """σ(t) (nt,) = max over the root elements of the stress measure of tensors (nt, k, 6)."""
    return stress_measure(np.asarray(tensors, dtype=float), measure, normal).max(axis=1)


def static_crack_loading(
    mesh, u: np.ndarray, element_stress: np.ndarray, measure: str, crack_index: int = 0
) -> CrackLoading:
    """One load cycle 0 -> F of the static chain: σ(t) = [0, σ_peak, 0] at t = [0, 0.5, 1]."""
    root_ids = root_element_ids(mesh, crack_index)
    normal = crack_plane_normal(mesh, crack_index)
    s_root = np.asarray(element_stress, dtype=float)[root_ids]
    per_element = stress_measure(s_root, measure, normal)
    peak = float(per_element.max())
    zeros = np.zeros(6)
    return CrackLoading(
        time_s=np.array([0.0, 0.5, 1.0]),
        sigma_pa=np.array([0.0, peak, 0.0]),
        measure=measure,
        sigma_ref_pa=peak,
        source="static: FE solve of the pocket load case, one cycle 0 -> F",
        instants_s={"t_max": 0.5, "static": 0.5},
        root_tensors_pa={"t_max": s_root, "static": s_root},
        displacement_m={"t_max": np.asarray(u, dtype=float).reshape(-1)},
        root_element_ids=root_ids,
        peak_element_voigt_pa=np.stack([zeros, s_root[int(per_element.argmax())], zeros]),
    )


def _nearest_sample(t: np.ndarray, instant: float) -> int:
    return int(np.argmin(np.abs(np.asarray(t) - instant)))


def dynamic_crack_loading(
    sim,
    reduced,
    mesh,
    measure: str,
    stress_cycle: str = "zero_to_max",
    statistic: str = STATISTIC_MAX,
    crack_index: int = 0,
) -> CrackLoading:
    """The crack loading of a flexible-cage simulation (``dynamics.SimulationResult``).

    σ_ref: ``statistic = "max"``, the largest value of the measure over the output samples
    (the paper's σmax); any statistic of ``post.statistics.STATISTICS``, that statistic of
    the per-step record (``sim.root_stress_steps``) with its CI, by
    :func:`steps_crack_loading`. The tensors and the displacement field (recovered by
    ``reduced`` from the modal coordinates ``modal_q``, for K along the front) are those of
    the output sample at (or nearest to) the instant of σ_ref. ``stress_cycle =
    "rainflow"``: the cycles of the signed opening stress of the per-step record after its
    settle time (``post.cycles.spectrum_of_steps``).

    The interface forces (``dataset["interface_force"]``, cage frame) and the cage speed at
    the instant of σ_ref fill ``interface_loads_n["t_max"]``, ``interface_names`` and
    ``cage_speed_rad_s["t_max"]`` when the dataset has them (the loads of the growth loop,
    which remeshes). ``reduced=None`` skips the displacement recovery
    (``displacement_m`` then empty).
    """
    if stress_cycle not in STRESS_CYCLES:
        raise ConfigError("study.stress_cycle", stress_cycle, f"one of {list(STRESS_CYCLES)}")
    ds = sim.dataset
    if ROOT_STRESS not in ds:
        raise WorkbenchError(
            "the simulation has no crack-root stress (a rigid or uncracked cage): "
            "the crack loading needs the flexible cracked cage"
        )
    t = np.asarray(ds["time"].values, dtype=float)
    tensors = np.asarray(ds[ROOT_STRESS].values, dtype=float)
    normal = crack_plane_normal(mesh, crack_index)
    sigma = root_measure_history(tensors, measure, normal)
    steps = None
    if statistic != STATISTIC_MAX or stress_cycle == "rainflow":
        steps = sim.root_stress_steps
        if steps is None or steps.samples == 0:
            raise WorkbenchError(
                f"statistic {statistic!r} / stress_cycle {stress_cycle!r} need the per-step "
                "root-stress record of the simulation (SimulationResult.root_stress_steps)"
            )
    cycles = None
    if stress_cycle == "rainflow":
        cycles = spectrum_of_steps(steps, "opening", steps.settle_s)
    ids = _root_element_ids(ds, reduced)
    k_peak = None
    if statistic == STATISTIC_MAX:
        i_ref = int(np.nanargmax(sigma))
        sigma_ref, stat, time_s, sigma_pa = float(sigma[i_ref]), None, t, sigma
        source = "dynamic: max of the crack-root stress over the output samples"
    else:
        sl = steps_crack_loading(steps, measure, statistic)
        i_ref = _nearest_sample(t, sl.instants_s["t_max"])
        sigma_ref, stat, time_s, sigma_pa = sl.sigma_ref_pa, sl.statistic, sl.time_s, sl.sigma_pa
        k_peak = _peak_of(ds, sl.instants_s["t_max"])
        if k_peak is None:
            source = sl.source + f"; fields at the output sample t = {t[i_ref]:.6g} s"
        else:
            source = sl.source + (
                f"; fields at that revolution's peak t = {float(ds['peak_time'][k_peak]):.6g} s "
                "(state re-integrated from the sample before it, static correction included)"
            )
    displacement = {}
    iface, iface_names = {}, ()
    if INTERFACE_FORCE in ds:
        if "interface" in ds[INTERFACE_FORCE].coords:
            iface_names = tuple(str(x) for x in ds[INTERFACE_FORCE].coords["interface"].values)
        elif reduced is not None:
            iface_names = tuple(reduced.interface_names)
    if k_peak is None:
        instant = float(t[i_ref])
        root_now = tensors[i_ref]
        if reduced is not None:
            q_ref = np.asarray(ds[MODAL_Q].values[i_ref], dtype=float)
            u = np.asarray(reduced.recover_displacement(q_ref, np.arange(mesh.n_nodes)))
            displacement = {"t_max": u.reshape(-1)}
        if INTERFACE_FORCE in ds:
            iface = {"t_max": np.asarray(ds[INTERFACE_FORCE].values[i_ref], dtype=float)}
        speed = {"t_max": float(ds["cage_speed"].values[i_ref])} if "cage_speed" in ds else {}
    else:
        instant, root_now, u, u_modal = _fields_at_peak(ds, reduced, mesh, ids, k_peak)
        if u is not None:
            displacement = {"t_max": u, "t_max_modal": u_modal}
        iface = {"t_max": np.asarray(ds["peak_interface_force"].values[k_peak], dtype=float)}
        speed = {"t_max": float(ds["peak_cage_speed"].values[k_peak])}
    peak = int(np.nanargmax(stress_measure(root_now, measure, normal)))
    return CrackLoading(
        time_s=np.asarray(time_s, dtype=float),
        sigma_pa=np.asarray(sigma_pa, dtype=float),
        measure=measure,
        sigma_ref_pa=sigma_ref,
        source=source,
        statistic=stat,
        cycles=cycles,
        settle_s=0.0 if steps is None else float(steps.settle_s),
        instants_s={"t_max": instant},
        root_tensors_pa={"t_max": root_now},
        displacement_m=displacement,
        interface_loads_n=iface,
        interface_names=iface_names,
        cage_speed_rad_s=speed,
        root_element_ids=ids,
        peak_element_voigt_pa=tensors[:, peak],
    )


PEAK_TIME = "peak_time"  # dynamics.peaks: the exact state at each revolution's peak


def _peak_of(ds, t_max: float) -> int | None:
    """The revolution peak of the dataset at ``t_max`` (the same step), else None."""
    if PEAK_TIME not in ds:
        return None
    tp = np.asarray(ds[PEAK_TIME].values, dtype=float)
    k = int(np.argmin(np.abs(tp - t_max)))
    return k if abs(tp[k] - t_max) <= 1e-12 * max(1.0, abs(t_max)) else None


def _fields_at_peak(ds, reduced, mesh, ids: np.ndarray, k: int):
    """(instant, root tensors of ``ids``, displacement for K, modal displacement) at peak k.

    The root tensors and the displacement at the recovery nodes (crack faces, front, root)
    are the dynamics stage's, with the static correction of the modes it did not
    integrate; elsewhere the displacement is the modes' (Phi q), which is also the field
    of the nephograms (``t_max_modal``: continuous over the whole mesh)."""
    all_ids = np.asarray(ds["root_element_all"].values, dtype=np.int64)
    pos = {int(e): i for i, e in enumerate(all_ids)}
    root = np.asarray(ds["peak_root_stress"].values[k], dtype=float)[[pos[int(e)] for e in ids]]
    instant = float(ds[PEAK_TIME].values[k])
    if reduced is None:
        return instant, root, None, None
    q = np.asarray(ds["peak_modal_q"].values[k], dtype=float)
    u_modal = np.asarray(reduced.recover_displacement(q, np.arange(mesh.n_nodes)), dtype=float)
    u_modal = u_modal.reshape(-1, 3)
    u = u_modal.copy()
    rec_nodes = np.asarray(ds["recovery_node"].values, dtype=np.int64)
    u[rec_nodes] = np.asarray(ds["peak_recovery_displacement"].values[k], dtype=float)
    return instant, root, u.reshape(-1), u_modal.reshape(-1)


def _root_element_ids(ds, reduced) -> np.ndarray:
    """Mesh element ids of the root-stress history's elements: the dataset's ``root_element``
    coordinate (a long run keeps only the candidate elements of the running maximum), else
    all the reduced model's root elements."""
    if "root_element" in ds[ROOT_STRESS].coords:
        return np.asarray(ds[ROOT_STRESS].coords["root_element"].values, dtype=np.int64)
    if reduced is None:
        return None
    return np.asarray(reduced.root_element_ids, dtype=np.int64)


# ---- from the per-step record (RootStressSteps): the statistic, its CI, the cycles, the instants
def representative_instants(
    steps, measure: str, value_pa: float, settle_s: float | None = None
) -> dict[str, float]:
    """``{"t_max": ..., "t_peak": ...}``: see the module docstring."""
    settle = float(steps.settle_s if settle_s is None else settle_s)
    ext = revolution_extremes(steps.time_s, steps.measure(measure), steps.cage_angle_rad, settle)
    k_rep = int(np.argmin(np.abs(ext.max_pa - value_pa)))
    k_peak = int(np.argmax(ext.max_pa))
    return {"t_max": float(ext.t_of_max_s[k_rep]), "t_peak": float(ext.t_of_max_s[k_peak])}


def steps_crack_loading(
    steps,
    measure: str = "von_mises",
    statistic: str = "median_per_revolution_max",
    n_boot: int = DEFAULT_N_BOOT,
    seed: int = 0,
    settle_s: float | None = None,
    cycles_measure: str = "opening",
    closed_block: bool = True,
) -> CrackLoading:
    """CrackLoading of one dynamic run: sigma_ref = the statistic of ``measure`` (Pa), its CI,
    the rainflow spectrum of ``cycles_measure`` (signed opening stress) after the settle
    window, and the instants ``t_max`` / ``t_peak``."""
    settle = float(steps.settle_s if settle_s is None else settle_s)
    stat = loading_statistic(steps, measure, statistic, n_boot=n_boot, seed=seed, settle_s=settle)
    cycles = spectrum_of_steps(steps, cycles_measure, settle, closed_block)
    return CrackLoading(
        time_s=np.asarray(steps.time_s, dtype=float),
        sigma_pa=np.asarray(steps.measure(measure), dtype=float),
        measure=measure,
        sigma_ref_pa=float(stat.value_pa),
        source=f"dynamic: {statistic} of {measure} over {stat.n_revolutions} revolutions after {settle:.4g} s",
        statistic=stat,
        cycles=cycles,
        settle_s=settle,
        instants_s=representative_instants(steps, measure, stat.value_pa, settle),
    )
