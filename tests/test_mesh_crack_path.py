"""Grown (kinked, non-planar) cage cracks: the mesher builds the crack surface from its fronts.

Quick mesh: 1.0 mm elements, 0.06 mm at the front (the 1.5 mm mesh is 15 % stiff in the far
field and its mean K_I moves by 3 % between meshes of the same crack, measured 2026-12-15).
"""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from workbench.errors import ConfigError


def _cfg(size=1.0, angle=0.0, depth=1.0):
    from workbench.config import n1013

    cfg = n1013().with_crack(width_mm=0.0, depth_mm=depth, angle_deg=angle)
    mesh = dataclasses.replace(cfg.mesh, size_mm=size, crack_front_size_mm=0.06)
    return dataclasses.replace(cfg, mesh=mesh).validate()


def _opening_solver(cfg):
    """Push the walls of pocket 0 apart, the opposite pocket held (hoop tension opens the crack)."""
    from workbench.fe.model import FEModel

    Z = cfg.cage.n_pockets

    def solve(mesh):
        fe = FEModel(mesh, cfg.cage_material)
        u = fe.solve_static(
            loads={"pocket_0_wall_minus": [0, -100.0, 0], "pocket_0_wall_plus": [0, 100.0, 0]},
            fixed={f"pocket_{Z // 2}_wall_minus": "xyz", f"pocket_{Z // 2}_wall_plus": "xyz"},
        )
        return [np.asarray(u)]

    return solve


def _initial_front(cfg):
    from workbench.mesh.cage import mesh_cage

    return mesh_cage(cfg).crack_fronts[0]


def test_kinked_path_mesh_opens_the_whole_surface_and_frames_follow_the_last_strip():
    """Coarse 1.5 mm cage: a 0.3 mm strip kinked by 30 deg; the crack is open everywhere but
    at the front, the front lies on the last front and e1/e2 are the last strip's direction/normal."""
    from workbench.mesh import names
    from workbench.mesh.cage import mesh_cage

    cfg = _cfg(size=1.5)
    cf = _initial_front(cfg)
    t = np.radians(30.0)
    d = np.cos(t) * cf.e1 + np.sin(t) * cf.e2
    new = cf.points + 0.3e-3 * d
    mesh = mesh_cage(cfg, crack_paths={0: [cf.points, new]})
    front = mesh.crack_fronts[0]
    plus, minus = (mesh.node_sets[names.crack_face(0, s)] for s in ("plus", "minus"))
    shared = np.intersect1d(plus, minus)
    assert np.array_equal(np.sort(shared), np.sort(front.nodes))  # only the front is sealed
    # every front station on the planned front (the straight segment between its ends)
    a, b = new[0], new[-1]
    ab = (b - a) / np.linalg.norm(b - a)
    off = (front.points - a) - np.outer((front.points - a) @ ab, ab)
    assert np.max(np.linalg.norm(off, axis=1)) < 1e-6
    assert np.min(front.e1 @ d.mean(axis=0)) > np.cos(np.radians(1.0))
    n = np.cross(cf.e3.mean(axis=0), d.mean(axis=0))
    n /= np.linalg.norm(n)
    assert np.min(np.abs(front.e2 @ n)) > np.cos(np.radians(1.0))
    assert mesh.meta["crack_paths"]["0"]["n_fronts"] == 2


def test_path_errors_are_named():
    from workbench.mesh.cage import mesh_cage

    cfg = _cfg(size=1.5)
    cf = _initial_front(cfg)
    F0, e1, e2 = cf.points, cf.e1, cf.e2
    # folds back: the second advance points against the first
    with pytest.raises(ConfigError, match=r"crack_paths\[0\]\[2\].*folds back"):
        mesh_cage(cfg, crack_paths={0: [F0, F0 + 0.3e-3 * e1, F0 + 0.1e-3 * e1]})
    # a spiral of 80-degree turns whose sixth strip crosses the second
    fronts, x = [F0], F0
    for k in range(5):
        t = np.radians(80.0 * k)
        x = x + 0.3e-3 * (np.cos(t) * e1 + np.sin(t) * e2)
        fronts.append(x)
    with pytest.raises(ConfigError, match=r"crack_paths\[0\]\[5\].*intersect itself"):
        mesh_cage(cfg, crack_paths={0: fronts})
    # out of the beam: 2 mm further along a 2.35 mm side beam from a 1 mm crack
    with pytest.raises(ConfigError, match=r"crack_paths\[0\]\[1\].*outside the cage"):
        mesh_cage(cfg, crack_paths={0: [F0, F0 + 2.0e-3 * e1]})
    # a front that does not run through the wall
    half = F0[: len(F0) // 2] + 0.1e-3 * e1[: len(F0) // 2]
    with pytest.raises(ConfigError, match=r"crack_paths\[0\]\[1\].*through the wall"):
        mesh_cage(cfg, crack_paths={0: [F0, half]})
    with pytest.raises(ConfigError, match="does not advance|must advance"):
        mesh_cage(cfg, crack_paths={0: [F0, F0]})
    with pytest.raises(ConfigError, match="sharp crack"):
        mesh_cage(cfg.with_crack(width_mm=0.1).validate(), crack_paths={0: [F0]})


@pytest.mark.slow
def test_planar_path_reproduces_the_straight_crack():
    """Fronts 1.0, 1.1, 1.2 mm in the crack plane (three strips) vs the straight 1.2 mm crack:
    mean K_I over the stations within 2 % (measured -0.8 %; three straight meshes of the
    same crack moved 1.5 % among themselves), under the static pocket load case."""
    from workbench.fe.load_cases import pocket_load_case
    from workbench.fe.model import FEModel
    from workbench.fracture.interaction import interaction_integral
    from workbench.mesh.cage import mesh_cage

    cfg = _cfg()
    cf = _initial_front(cfg)

    def k_i(mesh):
        fe = FEModel(mesh, cfg.cage_material)
        u, _ = pocket_load_case(mesh, fe, cfg.cracks[0], 50.0, cfg.cage.n_pockets)
        mat = cfg.cage_material
        return interaction_integral(mesh, u, 0, E=mat.E, nu=mat.nu).K_I

    fronts = [cf.points + s * 1e-3 * cf.e1 for s in (0.0, 0.1, 0.2)]
    path = mesh_cage(cfg, crack_paths={0: fronts})
    straight = mesh_cage(cfg.with_crack(depth_mm=1.2).validate())
    assert path.meta["crack_paths"]["0"]["depth_mm"] == pytest.approx(1.2, abs=1e-9)
    kp, ks = k_i(path), k_i(straight)
    inner = slice(3, -3)
    assert np.mean(kp[inner]) == pytest.approx(np.mean(ks[inner]), rel=0.02)


@pytest.mark.slow
def test_mts_kinked_step_removes_mode_two_a_straight_step_keeps_it():
    """45-degree side-beam crack under the opening load: K_II/K_I = -0.26 at the start
    (median over the middle two thirds of the front); after one 0.2 mm step along the MTS
    kink (26 deg) measured -0.08, after the same step straight ahead -0.28."""
    from workbench.fracture.cage_growth import cage_growth_problem
    from workbench.fracture.growth import GrowthOptions, _evaluate, advance_front

    cfg = _cfg(angle=45.0)
    problem = cage_growth_problem(cfg, 50.0, solver=_opening_solver(cfg))
    opts = GrowthOptions(da_max=0.2e-3, C=1e-11, m=3.0)
    opts.validate()

    def mode_ratio(r):
        k = r.K[0]
        mid = slice(len(k) // 6, -(len(k) // 6))
        return float(np.median(k[mid, 1] / k[mid, 0]))

    r0 = _evaluate(problem, opts, [problem.initial_front], 0)
    assert np.degrees(np.median(r0.kink)) > 15.0  # a real kink to follow
    kinked, _ = advance_front(r0, 0.2e-3, 0.0)  # m = 0: the same 0.2 mm at every station
    straight, _ = advance_front(dataclasses.replace(r0, kink=0 * r0.kink), 0.2e-3, 0.0)
    rk = _evaluate(problem, opts, [r0.front, kinked], 1)
    rs = _evaluate(problem, opts, [r0.front, straight], 1)
    start = abs(mode_ratio(r0))
    assert start > 0.15
    assert abs(mode_ratio(rk)) < 0.45 * start
    assert abs(mode_ratio(rs)) > 0.85 * start


def test_growth_problem_follows_the_kink_unless_told_straight(tmp_path):
    """``cage_growth_problem``'s mesher: the kinked planned front gives a front frame turned by
    the kink (follow_kink=True) or the planar crack's frame (False); size and ligament of the
    straight crack are its depth and crack_ligament - depth."""
    from workbench.fracture.cage_growth import cage_crack_measures, cage_growth_problem
    from workbench.fracture.checks import crack_ligament

    cfg = _cfg(size=1.5)
    size, ligament = cage_crack_measures(cfg)
    kinked = {}
    for follow in (True, False):
        p = cage_growth_problem(cfg, 50.0, cache_dir=tmp_path, follow_kink=follow)
        f0 = p.mesher([p.initial_front]).crack_fronts[0]
        assert size(f0.points) == pytest.approx(1.0e-3, rel=1e-6)
        assert ligament(f0.points) == pytest.approx(crack_ligament(cfg) - 1.0e-3, rel=1e-6)
        t = np.radians(25.0)
        new = f0.points + 0.3e-3 * (np.cos(t) * f0.e1 + np.sin(t) * f0.e2)
        kinked[follow] = p.mesher([f0.points, new]).crack_fronts[0]
        turn = np.degrees(np.arccos(np.clip(kinked[follow].e2 @ f0.e2.mean(axis=0), -1, 1)))
        assert np.median(turn) == pytest.approx(25.0 if follow else 0.0, abs=1.0)
