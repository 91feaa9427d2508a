"""Verification of the workbench against another code: the reduced cage rebuilt in Exudyn.

``interop.exudyn`` exports the coarse cage's reduced model
(``workbench.interop.exudyn.export_reduced_cage``, what ``workbench reduce
--export DIR`` writes), loads it into Exudyn's ``FEMinterface``, builds the
free cage as an ``ObjectFFRFreducedOrder`` (``ObjectFFRFreducedOrderInterface``
computes the reduced matrices and the inertia terms from the exported M, K and
mode basis) and checks, against the workbench's own reduced model:

- the mass Exudyn integrates from the exported mass matrix;
- the free-free eigenfrequencies of the Exudyn body (``ComputeODE2Eigenvalues``
  of the assembled system: six zero rigid-body frequencies, then the elastic
  ones);
- the static response to a force on a pocket-wall interface patch (an Exudyn
  ``MarkerSuperElementPosition`` with the exported RBE3 weights, the floating
  frame held by a generic joint): the patch displacement and the modal
  coordinates, against q = Phi_p^T F / omega^2, u_p = Phi_p q of the reduced model;
- and, as a check of the reduction by an independent eigen-solver, Exudyn's
  own free-free eigen-solution of the exported full FE matrices
  (``FEMinterface.ComputeEigenmodes``): the Craig-Bampton frequencies are upper
  bounds within 1 % on the first 10
  (Rayleigh-Ritz).

Exudyn is the optional extra ``interop`` (``pip install exudyn``); without it
the case is skipped with that message. Keyword options inject a wrong input
(``stiffness_scale``) so that a test proves the case can fail.
"""

from __future__ import annotations

import tempfile
from functools import lru_cache

import numpy as np

from workbench.verify.core import CaseSkipped, Check, case

N_FREQUENCIES = 20
# the 1 % level of the Craig-Bampton frequencies is checked on the first 10 elastic modes here (the
# synthetic cage's coarse 594-node model reaches 1.8 % at its 19th); the reduction's own case checks
# the first 20 on the gmsh cage
N_BOUND_1PCT = 10
LOADED_PATCH = "pocket_0_wall_minus"
FORCE_N = 100.0  # a roller force of the order of the paper's pocket loads (tens to hundreds of N)


@lru_cache(maxsize=2)
def _synthetic_reduced():
    from workbench.config.model import brass_paper
    from workbench.config.reduction import ReductionOptions
    from workbench.fe import FEModel
    from workbench.reduction.reduced import reduce_cage
    from workbench.testing import synthetic_cage

    mesh = synthetic_cage(n_pockets=6)
    fe = FEModel(mesh, brass_paper())
    opts = ReductionOptions()  # the defaults: the 1 % frequency criterion is theirs
    return mesh, fe, opts, reduce_cage(mesh, fe, opts)


def model_for(mesh_kind: str):
    """(mesh, FE model, reduction options, reduced model) of the coarse gmsh cage or the synthetic one."""
    if mesh_kind == "synthetic":
        return _synthetic_reduced()
    if mesh_kind != "coarse":
        from workbench.errors import ConfigError

        raise ConfigError("mesh", mesh_kind, "'coarse' (gmsh, 2 mm) or 'synthetic'")
    from workbench.verify.cases_reduction import coarse_mesh, coarse_reduced

    mesh, fe, cfg = coarse_mesh()
    return mesh, fe, cfg.reduction, coarse_reduced("rbe3")


def static_patch_response(reduced, patch: str, force: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(q, u_patch) of the reduced model under ``force`` (N) on ``patch``, frame held.

    K_q q = Phi_p^T F with K_q = diag(omega^2) (mass-orthonormal modes), u_p = Phi_p q.
    """
    p = list(reduced.interface_names).index(patch)
    Phi_p = np.asarray(reduced.interface_modes[p])  # (3, n)
    q = Phi_p.T @ force / np.asarray(reduced.modal_stiffness)
    return q, Phi_p @ q


def exudyn_free_cage(fem):
    """A new Exudyn system holding the free cage; returns (container, mbs, cms, body dict).

    The ``SystemContainer`` is returned so that the caller keeps it alive while using ``mbs``.
    """
    import exudyn as exu
    from exudyn.FEM import ObjectFFRFreducedOrderInterface

    cms = ObjectFFRFreducedOrderInterface(fem)
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    body = cms.AddObjectFFRFreducedOrder(mbs)
    return SC, mbs, cms, body


def exudyn_static_patch_load(fem, export, patch: str, force: np.ndarray):
    """Exudyn's static solution: (modal coordinates, patch displacement) under ``force`` on ``patch``."""
    import exudyn as exu
    import exudyn.itemInterface as eii

    _container, mbs, _, body = exudyn_free_cage(fem)
    ground = mbs.AddObject(eii.ObjectGround())
    m_ground = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=ground, localPosition=[0.0, 0.0, 0.0]))
    m_frame = mbs.AddMarker(eii.MarkerNodeRigid(nodeNumber=body["nRigidBody"]))
    mbs.AddObject(
        eii.ObjectJointGeneric(markerNumbers=[m_ground, m_frame], constrainedAxes=[1] * 6)
    )
    nodes, weights = export.interface(patch)
    m_patch = mbs.AddMarker(
        eii.MarkerSuperElementPosition(
            bodyNumber=body["oFFRFreducedOrder"],
            meshNodeNumbers=[int(i) for i in nodes],
            weightingFactors=[float(w) for w in weights],
        )
    )
    mbs.AddLoad(eii.LoadForceVector(markerNumber=m_patch, loadVector=[float(f) for f in force]))
    sensor = mbs.AddSensor(
        eii.SensorMarker(
            markerNumber=m_patch,
            outputVariableType=exu.OutputVariableType.Position,
            storeInternal=True,
        )
    )
    mbs.Assemble()
    settings = exu.SimulationSettings()
    settings.staticSolver.verboseMode = 0
    settings.displayComputationTime = False
    settings.displayStatistics = False
    settings.staticSolver.newton.relativeTolerance = 1e-12
    settings.solutionSettings.writeSolutionToFile = False  # Exudyn's default writes solution/*.txt
    if not mbs.SolveStatic(settings):
        raise RuntimeError("Exudyn's static solver did not converge")
    x_ref = (weights[:, None] * export.arrays["nodes_m"][nodes]).sum(axis=0)
    u = np.asarray(mbs.GetSensorValues(sensor), dtype=float) - x_ref
    q = np.asarray(mbs.GetNodeOutput(body["nGenericODE2"], exu.OutputVariableType.Coordinates))
    return q, u


@case("interop.exudyn", stage="interop", quick=True)
def exudyn_client(mesh: str = "coarse", stiffness_scale: float = 1.0, **_) -> list[Check]:
    """The exported reduced cage, rebuilt in Exudyn as ObjectFFRFreducedOrder, has our mass, free-free
    frequencies and static patch response; Exudyn's full-FE eigen-solution bounds ours from below."""
    from workbench.interop.exudyn import (
        export_reduced_cage,
        exudyn_available,
        load_export,
        load_fem_interface,
    )

    ok, why = exudyn_available()
    if not ok:
        raise CaseSkipped(why)
    import exudyn as exu

    mesh_obj, fe, opts, red = model_for(mesh)
    n = min(N_FREQUENCIES, red.n_modes)
    src_ours = "the workbench's reduced model (Craig-Bampton, second eigen-solution)"
    with tempfile.TemporaryDirectory(prefix="workbench-exudyn-") as tmp:
        export_reduced_cage(red, mesh_obj, fe, opts, tmp)
        export = load_export(tmp)
        fem = load_fem_interface(tmp)
    fem.stiffnessMatrix = fem.stiffnessMatrix * float(stiffness_scale)

    _container, mbs, cms, _ = exudyn_free_cage(fem)
    mbs.Assemble()
    f_exu, _ = exu.solver.ComputeODE2Eigenvalues(mbs, convert2Frequencies=True)
    f_exu = np.sort(np.asarray(f_exu, dtype=float))
    f1 = float(red.frequencies_hz[0])
    n_rigid = int(np.sum(f_exu < 1e-3 * f1))
    f_el = f_exu[n_rigid : n_rigid + n]
    f_ours = np.asarray(red.frequencies_hz[:n])

    pos = red.interface_positions[list(red.interface_names).index(LOADED_PATCH)]
    theta = np.arctan2(pos[1], pos[0])
    force = FORCE_N * np.array(
        [np.sin(theta), -np.cos(theta), 0.0]
    )  # the roller pushes the -theta wall
    q_exu, u_exu = exudyn_static_patch_load(fem, export, LOADED_PATCH, force)
    q_ours, u_ours = static_patch_response(red, LOADED_PATCH, force)

    full = load_fem_interface_copy(fem)
    full.ComputeEigenmodes(n + 6, excludeRigidBodyModes=6, useSparseSolver=True)
    f_full = np.asarray(full.GetEigenFrequenciesHz(), dtype=float)[:n]
    bound = (f_ours - f_full) / f_full
    nb = min(N_BOUND_1PCT, n)

    return [
        Check(
            "Exudyn mass from the exported M (kg)",
            float(cms.totalMass),
            float(red.mass),
            src_ours,
            1e-10,
            "rel",
        ),
        Check(
            "rigid-body frequencies of the free Exudyn body (< 1e-3 f1)",
            n_rigid,
            6,
            "a free body has six rigid-body motions",
            0,
            "abs",
        ),
        Check(
            f"max over the first {n} elastic modes |f_Exudyn - f| / f",
            float(np.max(np.abs(f_el - f_ours) / f_ours)),
            0.0,
            f"{src_ours}; Exudyn: ComputeODE2Eigenvalues of ObjectFFRFreducedOrder",
            1e-7,
            "abs",
        ),
        Check(
            f"|u_Exudyn - u| / |u| at {LOADED_PATCH}, {FORCE_N:g} N, frame held",
            float(np.linalg.norm(u_exu - u_ours) / np.linalg.norm(u_ours)),
            0.0,
            f"{src_ours}: q = Phi_p^T F / omega^2; Exudyn: SolveStatic, MarkerSuperElementPosition",
            1e-7,
            "abs",
        ),
        Check(
            "max |q_Exudyn - q| / max |q| (modal coordinates of the static load)",
            float(np.max(np.abs(q_exu - q_ours)) / np.max(np.abs(q_ours))),
            0.0,
            src_ours,
            1e-7,
            "abs",
        ),
        Check(
            f"min over the first {n} of (f - f_full)/f_full, f_full by Exudyn's eigen-solver",
            float(bound.min()),
            0.0,
            "Exudyn FEMinterface.ComputeEigenmodes of the exported full M, K (free-free);"
            " Rayleigh-Ritz: reduced frequencies are upper bounds",
            1e-7,
            "ge",
        ),
        Check(
            f"max over the first {nb} of (f - f_full)/f_full, f_full by Exudyn's eigen-solver",
            float(bound[:nb].max()),
            0.01,
            "as above; the reduction's own criterion (reduction.frequencies_vs_full)",
            0.0,
            "le",
        ),
    ]


def load_fem_interface_copy(fem):
    """A second ``FEMinterface`` with the same nodes and matrices (ComputeEigenmodes overwrites the modes)."""
    from exudyn.FEM import FEMinterface

    other = FEMinterface()
    other.nodes = fem.nodes
    other.elements = fem.elements
    other.surface = fem.surface
    other.massMatrix = fem.massMatrix
    other.stiffnessMatrix = fem.stiffnessMatrix
    return other
