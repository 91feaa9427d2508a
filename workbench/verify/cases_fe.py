"""Verification cases of the FE stage (P1 tetrahedra): closed-form references.

Every case takes keyword options so that a test can inject a wrong input and
prove that the case can fail (e.g. ``youngs_scale=1.1`` in the cantilever).
"""

from __future__ import annotations

import math

import numpy as np

from workbench.config.model import Material, brass_paper
from workbench.study.richardson import extrapolate
from workbench.verify.core import Check, case


def _brass() -> Material:
    return brass_paper()


# ----------------------------------------------------------------- matrices
@case("fe.assembly_vs_skfem", stage="fe", quick=True)
def assembly_vs_skfem(jitter: float = 0.24, perturb: float = 0.0, **_) -> list[Check]:
    """Fast K and M equal scikit-fem's plain asm(linear_elasticity) and mass form."""
    from workbench.fe.assembly import (
        assemble_mass,
        assemble_skfem_reference,
        assemble_stiffness,
        relative_difference,
    )
    from workbench.mesh.primitives import box_mesh

    mat = _brass()
    mesh = box_mesh(0.01, 0.008, 0.006, 6, 5, 4, jitter=jitter)
    K = assemble_stiffness(mesh.points, mesh.tets, mat.E * (1 + perturb), mat.nu)
    M = assemble_mass(mesh.points, mesh.tets, mat.rho)
    Kr, Mr = assemble_skfem_reference(mesh.points, mesh.tets, mat.E, mat.nu, mat.rho)
    src = "scikit-fem asm(linear_elasticity(*lame_parameters(E, nu))) and asm(rho*dot(u, v))"
    return [
        Check(
            "max|K - K_skfem| / max|K_skfem|", relative_difference(K, Kr), 0.0, src, 1e-10, "abs"
        ),
        Check(
            "max|M - M_skfem| / max|M_skfem|", relative_difference(M, Mr), 0.0, src, 1e-10, "abs"
        ),
    ]


@case("fe.mass", stage="fe", quick=True)
def total_mass(density_scale: float = 1.0, **_) -> list[Check]:
    """Total mass 1^T M 1 (per component) equals rho V of the mesh."""
    from workbench.fe.model import FEModel
    from workbench.mesh.primitives import box_mesh

    mat = _brass()
    mesh = box_mesh(0.012, 0.01, 0.008, 6, 5, 4, jitter=0.24)
    fe = FEModel(mesh, mat)
    M = fe.M * density_scale
    ones = np.zeros(fe.n_dofs)
    out = []
    rho_v = mat.rho * 0.012 * 0.01 * 0.008
    for c, name in enumerate("xyz"):
        ones[:] = 0.0
        ones[c::3] = 1.0
        out.append(
            Check(
                f"1_{name}^T M 1_{name} (kg)",
                float(ones @ (M @ ones)),
                rho_v,
                "rho * V of the box (exact: P1 consistent mass integrates rho exactly)",
                1e-10,
            )
        )
    return out


@case("fe.patch_test", stage="fe", quick=True)
def patch_test(jitter: float = 0.24, field_error: float = 0.0, **_) -> list[Check]:
    """A linear displacement imposed on the boundary of an irregular mesh is reproduced exactly."""
    from workbench.fe.model import FEModel
    from workbench.fe.stress import hooke, tensor_to_voigt
    from workbench.mesh.primitives import box_mesh

    mat = _brass()
    mesh = box_mesh(0.01, 0.008, 0.006, 5, 4, 4, jitter=jitter, seed=3)
    fe = FEModel(mesh, mat)
    A = 1e-4 * np.array([[1.0, 2.0, -1.0], [3.0, -2.0, 1.0], [0.5, 1.0, 2.0]])
    c = np.array([1e-5, 2e-5, -1e-5])
    u_exact = fe.points @ A.T + c
    bnd = mesh.nodes("boundary")
    imposed = u_exact[bnd] * (1.0 + field_error)
    u = fe.solve_static(prescribed=[(bnd, imposed)]).reshape(-1, 3)
    inner = mesh.nodes("interior")
    s = fe.element_stress(u.ravel())
    s_exact = hooke(tensor_to_voigt(0.5 * (A + A.T)), mat.E, mat.nu)
    ref = (
        "Irons patch test: P1 reproduces linear fields exactly (Zienkiewicz et al. 2013, sect. 9.3)"
    )
    return [
        Check(
            "max |u - u_exact| / max |u_exact| (interior nodes)",
            float(np.abs(u[inner] - u_exact[inner]).max() / np.abs(u_exact).max()),
            0.0,
            ref,
            1e-10,
            "abs",
        ),
        Check(
            "max |sigma - sigma_exact| / max |sigma_exact| (all elements)",
            float(np.abs(s - s_exact).max() / np.abs(s_exact).max()),
            0.0,
            ref,
            1e-10,
            "abs",
        ),
        Check(
            "max |S u - sigma| / max |sigma| (stress operator)",
            float(
                np.abs((fe.stress_operator() @ u.ravel()).reshape(-1, 6) - s).max()
                / np.abs(s).max()
            ),
            0.0,
            "element_stress_operator equals element_stress",
            1e-12,
            "abs",
        ),
    ]


@case("fe.rigid_modes", stage="fe", quick=True)
def rigid_modes(count: int = 10, **_) -> list[Check]:
    """A free-free body has exactly six modes below 1 Hz (first elastic mode tens of kHz here)."""
    from workbench.fe.model import FEModel
    from workbench.mesh.primitives import box_mesh

    fe = FEModel(box_mesh(0.02, 0.012, 0.008, 6, 4, 3, jitter=0.2), _brass())
    f, phi = fe.modes(count)
    n_rigid = int(np.sum(f < 1.0))
    ortho = float(np.abs(phi.T @ (fe.M @ phi) - np.eye(count)).max())
    return [
        Check(
            "number of modes below 1 Hz",
            n_rigid,
            6,
            "six rigid-body motions of a free body",
            0,
            "abs",
        ),
        Check(
            "first elastic frequency (Hz) >= 1 kHz",
            float(f[6]),
            1000.0,
            "bound: a 20 mm brass block's first mode is tens of kHz",
            0.0,
            "ge",
        ),
        Check("max |Phi^T M Phi - I|", ortho, 0.0, "mass normalisation of the modes", 1e-8, "abs"),
    ]


# ----------------------------------------------------------------- beams
def _cantilever_pure_bending(
    n_side: int, ratio: int, mat: Material, moment: float, youngs_scale=1.0
):
    """Tip deflection of a beam [0, ratio*b] x [-b/2, b/2]^2 under an end moment (statically determinate supports)."""
    from workbench.fe.model import FEModel
    from workbench.mesh.primitives import cantilever_mesh

    b = 0.01
    L = ratio * b
    I = b**4 / 12.0
    mesh = cantilever_mesh(L, b, ratio * n_side, n_side)
    m2 = Material(
        mat.name, mat.density_kg_m3, mat.youngs_modulus_mpa * youngs_scale, mat.poisson_ratio
    )
    fe = FEModel(mesh, m2)
    P = fe.points

    def at(x, y, z):
        return np.flatnonzero(np.all(np.abs(P - [x, y, z]) < 1e-9 * L, axis=1))

    # linear bending traction sigma_xx = M y / I on the end face x = L (resultant: moment M about z)
    f = fe.traction_load(
        "x_max", lambda x: np.stack([moment * x[:, 1] / I, 0 * x[:, 0], 0 * x[:, 0]], axis=1)
    )
    # x = 0 stays plane (u_x = 0), rigid motion removed at (0,0,0) and (0, b/2, 0): the exact
    # Saint-Venant pure-bending field satisfies these supports, so the 3D reference is exact.
    u = fe.solve_static(
        force=f, fixed=[("x_min", "x"), (at(0, 0, 0), "yz"), (at(0, b / 2, 0), "z")]
    )
    tip = float(-u.reshape(-1, 3)[at(L, 0, 0)[0], 1])
    return tip, moment * L**2 / (2 * mat.E * I), b / n_side


@case("fe.cantilever", stage="fe", quick=True)
def cantilever(
    divisions=(4, 6, 8, 12), ratio: int = 4, youngs_scale: float = 1.0, **_
) -> list[Check]:
    """End-moment cantilever: tip deflection -> Euler-Bernoulli M L^2/(2EI) at rate ~2 in h."""
    mat = _brass()
    res = [_cantilever_pure_bending(n, ratio, mat, 10.0, youngs_scale) for n in divisions]
    tips = np.array([r[0] for r in res])
    ref = res[0][1]
    h = np.array([r[2] for r in res])
    err = np.abs(tips / ref - 1.0)
    rate = float(np.polyfit(np.log(h), np.log(err), 1)[0])
    src = (
        "Euler-Bernoulli pure bending, tip deflection M L^2/(2 E I); exact 3D elasticity for an end"
        " moment (Saint-Venant), no shear correction"
    )
    return [
        Check(
            f"tip deflection (m), finest mesh b/h = {divisions[-1]}",
            float(tips[-1]),
            ref,
            src,
            0.04,
        ),
        Check(
            "convergence rate of the tip deflection in h (polyfit log err vs log h)",
            rate,
            2.0,
            "P1 displacement error O(h^2) (Ciarlet 1978; scikit-fem tests/test_convergence.py);"
            " pre-asymptotic (shear locking) below 2 on coarse meshes",
            0.3,
            "abs",
        ),
    ]


@case("fe.cantilever_shear", stage="fe", quick=False)
def cantilever_shear(
    n_side: int = 12, ratio: int = 10, youngs_scale: float = 1.0, **_
) -> list[Check]:
    """End-loaded clamped cantilever: tip deflection against Timoshenko P L^3/(3EI) + P L/(kappa G A)."""
    from workbench.fe.model import FEModel
    from workbench.mesh.primitives import cantilever_mesh

    mat = _brass()
    E, nu = mat.E * youngs_scale, mat.nu
    b, P = 0.01, 100.0
    L = ratio * b
    I, A = b**4 / 12.0, b * b
    G = mat.E / (2 * (1 + nu))
    kappa = 10 * (1 + nu) / (12 + 11 * nu)
    d_eb = P * L**3 / (3 * mat.E * I)
    d_timo = d_eb + P * L / (kappa * G * A)
    mesh = cantilever_mesh(L, b, ratio * n_side, n_side)
    m2 = Material(mat.name, mat.density_kg_m3, E / 1e6, nu)
    fe = FEModel(mesh, m2)
    u = fe.solve_static(loads={"x_max": [0.0, -P, 0.0]}, fixed={"x_min": "xyz"})
    tip = float(-u.reshape(-1, 3)[mesh.nodes("x_max"), 1].mean())
    return [
        Check(
            f"tip deflection (m), b/h = {n_side}, L/b = {ratio}",
            tip,
            d_timo,
            f"Timoshenko beam with Cowper's kappa = 10(1+nu)/(12+11nu) = {kappa:.3f}"
            f" (Euler-Bernoulli {d_eb:.4e} m; shear adds {d_timo / d_eb - 1:.2%}); tolerance covers"
            " the P1 locking error at 12 elements through the section",
            0.06,
        )
    ]


# ----------------------------------------------------------------- rings and the cage
def _plain_ring_config(size_mm: float):
    from dataclasses import replace

    from workbench.config.model import n1013

    cfg = n1013()
    return replace(
        cfg, cage=replace(cfg.cage, n_pockets=0), cracks=[], mesh=replace(cfg.mesh, size_mm=size_mm)
    ).validate()


def classify_ring_modes(
    points: np.ndarray, shapes: np.ndarray, weights: np.ndarray, max_order: int = 8
):
    """(kind, n) of each ring mode: "in" (radial/tangential) or "out" (axial) and the harmonic order n.

    The kinetic-energy share of the in-plane components decides the kind; n is
    the dominant Fourier harmonic cos/sin(n theta) of u_r (in-plane) or u_z.
    """
    th = np.arctan2(points[:, 1], points[:, 0])
    c, s = np.cos(th), np.sin(th)
    out = []
    for k in range(shapes.shape[1]):
        u = shapes[:, k].reshape(-1, 3)
        ur = u[:, 0] * c + u[:, 1] * s
        ut = -u[:, 0] * s + u[:, 1] * c
        e_in = np.sum(weights * (ur**2 + ut**2))
        e_out = np.sum(weights * u[:, 2] ** 2)
        comp = ur if e_in > e_out else u[:, 2]
        amp = [
            np.hypot(
                np.sum(weights * comp * np.cos(n * th)), np.sum(weights * comp * np.sin(n * th))
            )
            for n in range(max_order + 1)
        ]
        out.append(("in" if e_in > e_out else "out", int(np.argmax(amp))))
    return out


_RING_CACHE: dict = {}


def _ring_frequencies(sizes_mm: tuple[float, ...], count: int = 22):
    """For each mesh size: (h_mean (m), {(kind, n): lowest frequency Hz}) of the free plain ring."""
    from workbench.fe.model import FEModel
    from workbench.mesh.cache import build_cage_mesh

    out = []
    for size in sizes_mm:
        if size not in _RING_CACHE:
            cfg = _plain_ring_config(size)
            mesh, _ = build_cage_mesh(cfg)
            fe = FEModel(mesh, cfg.cage_material)
            f, phi = fe.modes(count)
            kinds = classify_ring_modes(fe.points, phi[:, 6:], fe.M.diagonal()[0::3])
            table: dict = {}
            for fk, key in zip(f[6:], kinds, strict=True):
                table.setdefault(key, float(fk))
            h = float(
                (fe.volumes.mean() * 6 * np.sqrt(2)) ** (1 / 3)
            )  # edge of the regular tet of mean volume
            _RING_CACHE[size] = (h, table)
        out.append(_RING_CACHE[size])
    return out


def ring_section(cfg):
    """(R, radial thickness t, axial width w) of the plain cage ring, m."""
    c = cfg.cage
    ro, ri = c.outer_diameter_mm / 2e3, c.inner_diameter_mm / 2e3
    return 0.5 * (ro + ri), ro - ri, c.width_mm * 1e-3


def ring_inplane_hz(n: int, E: float, rho: float, R: float, t: float) -> float:
    """In-plane flexural frequency of a free thin ring (Hz):

    omega_n = sqrt(E I / (rho A R^4)) n (n^2 - 1) / sqrt(n^2 + 1), I/A = t^2/12 with t the
    radial thickness (bending in the ring plane). Hoppe (1871); Blevins, Formulas for Natural
    Frequency and Mode Shape (1979), ch. 9 (circular rings, in-plane); thin ring, no shear or
    rotary inertia.
    """
    return (
        math.sqrt(E * t**2 / 12.0 / (rho * R**4))
        * n
        * (n * n - 1)
        / math.sqrt(n * n + 1)
        / (2 * math.pi)
    )


def rect_torsion_constant(a: float, b: float) -> float:
    """Saint-Venant torsion constant of an a x b rectangle (a >= b), m^4:
    J = a b^3 [1/3 - 0.21 (b/a)(1 - b^4/(12 a^4))]  (Roark's Formulas for Stress and Strain, Table 10.7)."""
    a, b = max(a, b), min(a, b)
    return a * b**3 * (1.0 / 3.0 - 0.21 * (b / a) * (1.0 - b**4 / (12.0 * a**4)))


def ring_outofplane_hz(
    n: int, E: float, nu: float, rho: float, R: float, t: float, w: float
) -> float:
    """Out-of-plane (bending-torsion) frequency of a free thin ring (Hz):

    omega_n^2 = E I n^2 (n^2 - 1)^2 / (rho A R^4 (n^2 + E I/(G J))), I = t w^3/12 (bending out of
    the plane, w the axial width), J the torsion constant. Blevins (1979) ch. 9 (rings, out-of-plane,
    after Love's Treatise sect. 291); no shear deformation, no rotary or torsional inertia.
    """
    A = t * w
    I = t * w**3 / 12.0
    G = E / (2.0 * (1.0 + nu))
    J = rect_torsion_constant(w, t)
    om2 = E * I * n**2 * (n * n - 1) ** 2 / (rho * A * R**4 * (n * n + E * I / (G * J)))
    return math.sqrt(om2) / (2 * math.pi)


def timoshenko_factor(n: int, nu: float, R: float, depth: float) -> float:
    """Approximate frequency factor of shear and rotary inertia for a flexural wave of order n:

    omega / omega_EB ~ 1 / sqrt(1 + k^2 r^2 (1 + E/(kappa G))), k = n/R, r^2 = depth^2/12,
    kappa = 10(1+nu)/(12+11nu) (first-order Timoshenko-beam correction, Timoshenko 1921;
    Cowper 1966 for kappa). Applied here to the ring's out-of-plane modes as an estimate:
    ASSUMED (no published thick-ring closed form used).
    """
    kappa = 10 * (1 + nu) / (12 + 11 * nu)
    k2r2 = (n / R) ** 2 * depth**2 / 12.0
    return 1.0 / math.sqrt(1.0 + k2r2 * (1.0 + 2.0 * (1.0 + nu) / kappa))


@case("fe.ring_inplane", stage="fe", quick=False)
def ring_inplane(
    sizes_mm=(1.0, 0.7), orders=(2, 3, 4), youngs_scale: float = 1.0, **_
) -> list[Check]:
    """Plain cage ring (4.06 x 13.26 mm): in-plane n = 2..4 frequencies against the thin-ring formula."""
    cfg = _plain_ring_config(sizes_mm[-1])
    mat = cfg.cage_material
    R, t, _w = ring_section(cfg)
    (h1, f1), (h2, f2) = _ring_frequencies(tuple(sizes_mm))
    out = []
    for n in orders:
        f_ext = extrapolate(f2[("in", n)], f1[("in", n)], h2, h1, order=2.0) * math.sqrt(
            youngs_scale
        )
        out.append(
            Check(
                f"in-plane n={n} (Hz), Richardson p=2 of meshes {sizes_mm[0]}/{sizes_mm[1]} mm"
                f" (finest raw {f2[('in', n)]:.0f})",
                f_ext,
                ring_inplane_hz(n, mat.E, mat.rho, R, t),
                "thin ring omega = sqrt(EI/(rho A R^4)) n(n^2-1)/sqrt(n^2+1), I/A = t_radial^2/12"
                " (Hoppe 1871; Blevins 1979 ch. 9)",
                0.02,
            )
        )
    return out


@case("fe.ring_outofplane", stage="fe", quick=False)
def ring_outofplane(
    sizes_mm=(1.0, 0.7), orders=(2, 3, 4), youngs_scale: float = 1.0, **_
) -> list[Check]:
    """Plain cage ring: out-of-plane n = 2..4 against the thin-ring formula with torsion (and its shear estimate)."""
    cfg = _plain_ring_config(sizes_mm[-1])
    mat = cfg.cage_material
    R, t, w = ring_section(cfg)
    (h1, f1), (h2, f2) = _ring_frequencies(tuple(sizes_mm))
    out = []
    for n in orders:
        f_ext = extrapolate(f2[("out", n)], f1[("out", n)], h2, h1, order=2.0) * math.sqrt(
            youngs_scale
        )
        thin = ring_outofplane_hz(n, mat.E, mat.nu, mat.rho, R, t, w)
        fac = timoshenko_factor(n, mat.nu, R, w)
        out.append(
            Check(
                f"out-of-plane n={n} (Hz) <= thin-ring value (+2 %)",
                f_ext,
                thin * 1.02,
                "Blevins 1979 ch. 9: omega^2 = EI n^2(n^2-1)^2/(rho A R^4 (n^2 + EI/GJ)), I = t w^3/12;"
                " shear and rotary inertia, neglected there, only lower it",
                0.0,
                "le",
            )
        )
        out.append(
            Check(
                f"out-of-plane n={n} (Hz) vs thin ring x shear/rotary-inertia estimate {fac:.3f}",
                f_ext,
                thin * fac,
                "thin ring (Blevins) x first-order Timoshenko factor 1/sqrt(1 + (nr/R)^2 (1 + E/kappa G)),"
                " r^2 = w^2/12 (an estimate, assumed: the section is deep, w/R = 0.32)",
                0.05,
            )
        )
    return out


@case("fe.rotating_ring", stage="fe", quick=True)
def rotating_ring(omega: float = 1000.0, load_scale: float = 1.0, **_) -> list[Check]:
    """Free spinning ring: mean hoop stress from a static solve with the centrifugal load vs rho Omega^2 R^2."""
    from workbench.fe.model import FEModel
    from workbench.fe.stress import to_cylindrical
    from workbench.mesh.primitives import ring_mesh

    mat = _brass()
    ri, ro, w = 39.2e-3, 43.26e-3, 13.26e-3
    mesh = ring_mesh(ri, ro, w, 2.0e-3)
    fe = FEModel(mesh, mat)
    P = fe.points

    def nearest(x, y):
        return np.array([int(np.argmin(np.sum((P - [x, y, 0.0]) ** 2, axis=1)))])

    R = 0.5 * (ri + ro)
    # 3-2-1 supports: the centrifugal load is self-equilibrated, so the reactions vanish
    fixed = [(nearest(R, 0), "xyz"), (nearest(-R, 0), "yz"), (nearest(0, R), "z")]
    f = fe.centrifugal_load(omega) * load_scale
    u = fe.solve_static(force=f, fixed=fixed)
    s = to_cylindrical(fe.element_stress(u), fe.element_centroids())
    V = fe.volumes
    mean_hoop = float((V * s[:, 1]).sum() / V.sum())
    th = np.arctan2(P[:, 1], P[:, 0])
    ur = u.reshape(-1, 3)[:, 0] * np.cos(th) + u.reshape(-1, 3)[:, 1] * np.sin(th)
    mean_ur = float(ur[mesh.nodes("guide")].mean() + ur[mesh.nodes("outer")].mean()) / 2
    src = (
        "thin spinning ring sigma = rho Omega^2 R^2, u_r = rho Omega^2 R^3 / E (Timoshenko & Goodier,"
        " Theory of Elasticity, 3rd ed. 1970, sect. 32); for b - a = 4 mm the exact section mean"
        " rho Omega^2 (a^2 + ab + b^2)/3 differs by 0.1 %"
    )
    return [
        Check("volume-mean hoop stress (Pa)", mean_hoop, mat.rho * omega**2 * R**2, src, 0.02),
        Check(
            "mean radial displacement of bore and outer surface (m)",
            mean_ur,
            mat.rho * omega**2 * R**3 / mat.E,
            src,
            0.02,
        ),
    ]


@case("fe.cage_mass_inertia", stage="fe", quick=True)
def cage_mass_inertia(size_mm: float = 1.0, density_scale: float = 1.0, **_) -> list[Check]:
    """Mass and polar/diametral inertia of the uncracked cage (from M) against annulus-minus-pockets integrals."""
    from dataclasses import replace

    from workbench.config.model import n1013
    from workbench.fe.model import FEModel
    from workbench.mesh.cache import build_cage_mesh

    cfg = n1013()
    cfg = replace(cfg, cracks=[], mesh=replace(cfg.mesh, size_mm=size_mm)).validate()
    mesh, _ = build_cage_mesh(cfg)
    fe = FEModel(mesh, cfg.cage_material)
    M = fe.M * density_scale
    P = fe.points
    n = fe.n_nodes

    def field(vec_of_points):
        return np.ascontiguousarray(vec_of_points).ravel()

    tx = field(np.tile([1.0, 0, 0], (n, 1)))
    mass = float(tx @ (M @ tx))
    com = np.array([field(np.tile(e, (n, 1))) @ (M @ P.ravel()) for e in np.eye(3)]) / mass
    d = P - com
    rot_z = field(np.cross([0.0, 0.0, 1.0], d))
    rot_x = field(np.cross([1.0, 0.0, 0.0], d))
    rot_y = field(np.cross([0.0, 1.0, 0.0], d))
    Izz, Ixx, Iyy = (float(v @ (M @ v)) for v in (rot_z, rot_x, rot_y))
    ref = cage_inertia_analytic(cfg)
    src = (
        "annulus minus Z sector pockets: m = rho [pi(ro^2-ri^2)W - Z alpha(ro^2-ri^2)L], I_zz = rho [pi(ro^4-ri^4)W/2"
        " - Z alpha(ro^4-ri^4)L/2], I_xx = I_zz/2 + rho[pi(ro^2-ri^2)W^3/12 - Z alpha(ro^2-ri^2)L^3/12]"
    )
    tol = 0.005  # facetted cylinders: the mesh volume test allows 0.5 % (tests/test_mesh_cache_cli.py)
    return [
        Check("mass (kg)", mass, ref["mass"], src, tol),
        Check("polar inertia I_zz (kg m^2)", Izz, ref["Izz"], src, tol),
        Check("diametral inertia I_xx (kg m^2)", Ixx, ref["Ixx"], src, tol),
        Check("diametral inertia I_yy (kg m^2)", Iyy, ref["Ixx"], src, tol),
        Check("|centre of mass| (m)", float(np.linalg.norm(com)), 0.0, "symmetry", 1e-5, "abs"),
    ]


def cage_inertia_analytic(cfg) -> dict:
    """Mass (kg) and inertia (kg m^2) about the centre of the uncracked radial-wall cage.

    Pocket j is the sector |theta - theta_j| <= alpha, ri <= r <= ro, |z| <= L/2. For Z >= 3
    equally spaced pockets sum_j cos(2 theta_j) = 0, so the pockets remove y^2 and x^2 equally:
    I_xx = (1/2) rho int r^2 dV + rho int z^2 dV.
    """
    c = cfg.cage
    if c.n_pockets and c.pocket_walls != "radial":
        raise ValueError("analytic cage inertia is written for radial pocket walls only")
    rho = cfg.cage_material.rho
    ro, ri = c.outer_diameter_mm / 2e3, c.inner_diameter_mm / 2e3
    W, L = c.width_mm * 1e-3, c.pocket_length_mm * 1e-3
    Z = c.n_pockets
    alpha = c.pocket_half_angle() if Z else 0.0
    area2 = ro**2 - ri**2
    area4 = ro**4 - ri**4
    vol = math.pi * area2 * W - Z * alpha * area2 * L
    r2 = math.pi * area4 / 2 * W - Z * alpha * area4 / 2 * L
    z2 = math.pi * area2 * W**3 / 12 - Z * alpha * area2 * L**3 / 12
    return {"mass": rho * vol, "Izz": rho * r2, "Ixx": rho * (0.5 * r2 + z2), "volume": vol}
