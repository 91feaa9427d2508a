"""Fracture verification specimens: mesh (workbench.mesh.specimen_meshes), solve, K vs handbook.

Each ``solve_*`` builds the cracked specimen with the same gmsh/Crack-plugin
machinery as the cage, solves the linear-elastic problem under a remote
uniform traction, extracts K along the front by displacement extrapolation
(``workbench.fracture.sif``, default) or by the interaction integral
(``method="interaction"``, ``workbench.fracture.interaction``) and returns it
with the handbook reference and its source. ``*_growth_problem`` build the
``growth.GrowthProblem`` of the SENT, penny, inclined and surface cracks
(mesher and solver functions for the growth loop).

Through-thickness cracks (SENT, shallow edge, inclined centre crack) are
solved in **plane strain** by default: u_z = 0 on both faces z = +-B/2, so the
3D model is exactly the 2D plane-strain problem of the handbook and K is
uniform along the front (``lateral="free"`` leaves the faces free: K then
varies through the thickness, and at the free surfaces the singularity is
no longer r^(-1/2) -- the corner singularity, Bazant & Estenssoro 1979; the
default plates are thin, B <= a, so K is then extracted in plane stress).
K is reported at mid-front (mid-thickness) in both cases.

Loads are self-equilibrated tractions on the ends; rigid-body modes are
removed by the 3-2-1 pins of the specimen mesh, whose reactions vanish.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from workbench.errors import ConfigError
from workbench.fracture.sif import MPA_SQRT_M, SIFResult, stress_intensity
from workbench.mesh.model import Mesh

# K-extraction methods of the specimens by short name (``--method``); the
# displacement extrapolation is the default, the interaction integral the cross-check.
SPECIMEN_METHODS = ("extrapolation", "interaction")

# Generic steel-like elastic constants of the specimens: K under load control
# does not depend on E, and nu = 0.3 is typical of metals (assumed).
SPECIMEN_E = 210e9  # Pa
SPECIMEN_NU = 0.3


# ------------------------------------------------------------- handbook K
def tada_sent_factor(a_over_w: float) -> float:
    """F(a/W) of a single-edge-cracked strip in tension, K_I = F sigma sqrt(pi a).

    F = sqrt(2/(pi b) tan(pi b/2)) [0.752 + 2.02 b + 0.37 (1 - sin(pi b/2))^3] / cos(pi b/2),
    b = a/W; better than 0.5 % for any a/W (ends free to rotate, long strip).
    Source: Tada, Paris & Irwin, The Stress Analysis of Cracks Handbook, 3rd ed.
    (2000), p. 52. F -> 1.1215 as a/W -> 0.
    """
    b = a_over_w
    x = math.pi * b / 2
    return (
        math.sqrt(math.tan(x) / x)
        * (0.752 + 2.02 * b + 0.37 * (1 - math.sin(x)) ** 3)
        / math.cos(x)
    )


def inclined_crack_K(sigma: float, a: float, beta_deg: float, width: float | None = None):
    """K_I, K_II (Pa sqrt m) of a central crack of length 2a at angle beta to the plane normal to sigma.

    K_I = sigma sqrt(pi a) cos^2(beta), K_II = sigma sqrt(pi a) sin(beta) cos(beta)
    (infinite plate; Anderson, Fracture Mechanics, 2017, eq. 2.66), times the
    Feddersen width correction sqrt(sec(pi a' / W)) with a' = a cos(beta) the
    crack's projection on the net section (Tada et al. 2000, p. 39; applying it
    to an inclined crack is an approximation, < 1 % here for 2a/W <= 0.1).
    """
    b = math.radians(beta_deg)
    k0 = sigma * math.sqrt(math.pi * a)
    fw = 1.0 if width is None else math.sqrt(1.0 / math.cos(math.pi * a * math.cos(b) / width))
    return k0 * math.cos(b) ** 2 * fw, k0 * math.sin(b) * math.cos(b) * fw


def penny_crack_K(sigma: float, a: float) -> float:
    """K_I = 2 sigma sqrt(a / pi) of a penny-shaped crack of radius a in an infinite solid (Sneddon 1946), Pa sqrt m."""
    return 2.0 * sigma * math.sqrt(a / math.pi)


def newman_raju_K(sigma: float, a: float, c: float, t: float, b: float, phi: float) -> float:
    """K_I of a semi-elliptical surface crack in a plate in tension (Newman & Raju 1981), Pa sqrt m.

    K = sigma sqrt(pi a / Q) F(a/c, a/t, c/b, phi), a <= c, with
    Q = 1 + 1.464 (a/c)^1.65, F = [M1 + M2 (a/t)^2 + M3 (a/t)^4] g f_phi f_w,
    M1 = 1.13 - 0.09 a/c, M2 = -0.54 + 0.89/(0.2 + a/c),
    M3 = 0.5 - 1/(0.65 + a/c) + 14 (1 - a/c)^24,
    g = 1 + [0.1 + 0.35 (a/t)^2] (1 - sin phi)^2,
    f_phi = [(a/c)^2 cos^2 phi + sin^2 phi]^(1/4),
    f_w = [sec(pi c / (2 b) sqrt(a/t))]^(1/2), b = half-width of the plate.
    phi = pi/2 at the deepest point, 0 at the surface. Stated accuracy +-5 %.
    Source: Newman & Raju, Eng. Fract. Mech. 15 (1981) 185-192.
    """
    ac, at = a / c, a / t
    Q = 1 + 1.464 * ac**1.65
    M1 = 1.13 - 0.09 * ac
    M2 = -0.54 + 0.89 / (0.2 + ac)
    M3 = 0.5 - 1 / (0.65 + ac) + 14 * (1 - ac) ** 24
    g = 1 + (0.1 + 0.35 * at**2) * (1 - math.sin(phi)) ** 2
    fphi = (ac**2 * math.cos(phi) ** 2 + math.sin(phi) ** 2) ** 0.25
    fw = math.sqrt(1 / math.cos(math.pi * c / (2 * b) * math.sqrt(at)))
    F = (M1 + M2 * at**2 + M3 * at**4) * g * fphi * fw
    return sigma * math.sqrt(math.pi * a / Q) * F


# ------------------------------------------------------------- solving
def traction_loads(mesh: Mesh, tractions: dict[str, np.ndarray]) -> np.ndarray:
    """Consistent nodal forces (3n,) N of uniform tractions (Pa, global vector) on facet sets.

    For linear triangles a uniform traction t on a facet of area A gives t A / 3
    to each of its nodes (exact integral of the P1 shape functions).
    """
    f = np.zeros((mesh.n_nodes, 3))
    for name, t in tractions.items():
        tri = mesh.facets(name)
        p = mesh.points[tri]
        area = 0.5 * np.linalg.norm(np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), axis=1)
        for k in range(3):
            np.add.at(f, tri[:, k], (area / 3.0)[:, None] * np.asarray(t, float)[None, :])
    return f.ravel()


def solve_linear_static(
    mesh: Mesh, E: float, nu: float, forces: np.ndarray, fixed: dict[str, str]
) -> np.ndarray:
    """u (3n,) of K u = f with the components ``fixed[name]`` ("xyz" letters) of node sets clamped."""
    from workbench.fe.assembly import assemble_stiffness

    K = assemble_stiffness(mesh.points, mesh.tets, E, nu)
    mask = np.zeros(3 * mesh.n_nodes, bool)
    for name, comps in fixed.items():
        nodes = mesh.nodes(name)
        for ch in comps:
            mask[3 * nodes + "xyz".index(ch)] = True
    free = np.flatnonzero(~mask)
    Kff = K[free][:, free].tocsr()
    u = np.zeros(3 * mesh.n_nodes)
    u[free] = _spsolve(Kff, forces[free])
    return u


def _spsolve(A, b):
    from workbench.fe.solver import factorize

    return factorize(A).solve(b)


def extract_sif(
    mesh: Mesh,
    u: np.ndarray,
    front_index: int,
    method: str = "extrapolation",
    defaults: dict | None = None,
    options: dict | None = None,
) -> SIFResult:
    """K along front ``front_index`` by ``method`` ("extrapolation" or "interaction").

    ``defaults`` are the specimen's extrapolation defaults (window, plane); only
    ``plane`` carries over to the interaction integral, whose own options
    (``tube``, ``along``, ...) come in ``options``.
    """
    defaults = dict(defaults or {})
    options = dict(options or {})
    if method == "extrapolation":
        return stress_intensity(
            mesh, u, front_index, E=SPECIMEN_E, nu=SPECIMEN_NU, **{**defaults, **options}
        )
    if method == "interaction":
        from workbench.fracture.interaction import interaction_integral

        opts = {"plane": defaults.get("plane", "strain"), **options}
        return interaction_integral(mesh, u, front_index, E=SPECIMEN_E, nu=SPECIMEN_NU, **opts)
    raise ConfigError("method", method, f"must be one of {list(SPECIMEN_METHODS)}")


# ------------------------------------------------------------- results
@dataclass
class SpecimenResult:
    """K of a specimen at its reporting point(s) against the handbook.

    K:      (K_I, K_II, K_III) in Pa sqrt m at mid-front (mid-thickness).
    K_ref:  {"K_I", "K_II", "K_III"} in Pa sqrt m and "source".
    sif:    the per-station results (one per front).
    extra:  specimen-specific values (e.g. deepest and surface points).
    """

    name: str
    K: np.ndarray
    K_ref: dict
    sif: list[SIFResult]
    mesh_info: dict
    params: dict
    extra: dict = field(default_factory=dict)
    seconds: float = 0.0
    mesh: Mesh | None = field(default=None, repr=False)
    u: np.ndarray | None = field(default=None, repr=False)

    def error(self, mode: str = "K_I") -> float:
        i = ("K_I", "K_II", "K_III").index(mode)
        return abs(self.K[i] - self.K_ref[mode]) / abs(self.K_ref[mode])

    def as_dict(self) -> dict:
        from workbench.fracture.life import mts_kink_angle

        c = 1.0 / MPA_SQRT_M
        ref = {k: (v * c if k != "source" else v) for k, v in self.K_ref.items()}
        return {
            "specimen": self.name,
            "method": self.params.get("method", "extrapolation"),
            "units": "MPa*sqrt(m)",
            # maximum-tangential-stress kink angle at the reporting point (Erdogan & Sih 1963)
            "kink_deg": float(math.degrees(mts_kink_angle(float(self.K[0]), float(self.K[1])))),
            "K_I": float(self.K[0] * c),
            "K_II": float(self.K[1] * c),
            "K_III": float(self.K[2] * c),
            "K_ref": ref,
            "rel_error_K_I": float(abs(self.K[0] - self.K_ref["K_I"]) / abs(self.K_ref["K_I"])),
            "params": self.params,
            "mesh": self.mesh_info,
            "extra": {
                k: (float(v) if isinstance(v, (float, np.floating)) else v)
                for k, v in self.extra.items()
            },
            "seconds": self.seconds,
        }


def _check_method(method: str) -> None:
    if method not in SPECIMEN_METHODS:
        raise ConfigError("method", method, f"must be one of {list(SPECIMEN_METHODS)}")


def _positive(name: str, v: float) -> None:
    if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0):
        raise ConfigError(name, v, "must be a positive finite number")


def _mesh_info(mesh: Mesh, sizes) -> dict:
    return {
        "nodes": mesh.n_nodes,
        "elements": mesh.n_elements,
        "tip_mm": sizes.tip,
        "far_mm": sizes.far,
        "radius_mm": sizes.radius,
    }


def _through_crack_fixed(lateral: str) -> dict[str, str]:
    if lateral == "plane_strain":
        return {"z_min": "z", "z_max": "z", "pin_xyz": "xy", "pin_yz": "y"}
    if lateral == "free":
        return {"pin_xyz": "xyz", "pin_yz": "yz", "pin_y": "y"}
    raise ConfigError("lateral", lateral, "must be 'plane_strain' or 'free'")


def _through_crack_sizes(a: float, ligament: float, B: float, tip_over_a: float):
    """Tip size tip_over_a * a in a tube of radius min(a, ligament)/4, far size B (mm).

    The far size equals the plate thickness so that no element is a flat sliver.
    """
    from workbench.mesh.specimen_meshes import MeshSizes

    tip = tip_over_a * a
    return MeshSizes(tip=tip, far=max(B, tip), radius=max(0.25 * min(a, ligament), 2 * tip))


def solve_sent(
    a_over_w: float = 0.3,
    stress_mpa: float = 100.0,
    width_mm: float = 20.0,
    height_over_width: float = 3.0,
    thickness_mm: float | None = None,
    tip_over_a: float = 1 / 40,
    lateral: str = "plane_strain",
    sif_options: dict | None = None,
    mesh: Mesh | None = None,
    far_over_thickness: float = 1.0,
    method: str = "extrapolation",
) -> SpecimenResult:
    """Single-edge-cracked plate in tension vs Tada's F(a/W).

    Uniform traction sigma on the ends y = +-H/2 (ends free to rotate), plate
    W x H x B; plane strain by default. The near-tip element size is
    ``tip_over_a * a``.
    """
    from workbench.mesh.specimen_meshes import sent_mesh

    t0 = time.perf_counter()
    _check_method(method)
    if not (isinstance(a_over_w, (int, float)) and 0 < a_over_w < 0.9):
        raise ConfigError("a_over_w", a_over_w, "must lie in (0, 0.9)")
    for name, v in (("stress_mpa", stress_mpa), ("width_mm", width_mm), ("tip_over_a", tip_over_a)):
        _positive(name, v)
    # Tada's F is the long-strip solution: the crack must lie about a width from the loaded
    # ends (H/W = 1 gave K 10 % above F, issue 21); a shallow crack (a/W <= 0.05, solve_edge's
    # verified 1.5) feels the ends less. Above 20 the mesh only grows.
    low = 1.5 if a_over_w <= 0.05 else 2.0
    if not (isinstance(height_over_width, (int, float)) and low <= height_over_width <= 20.0):
        raise ConfigError(
            "height_over_width",
            height_over_width,
            f"must lie in [{low:g}, 20] at a/W = {a_over_w:g}: Tada's F is the long-strip"
            " solution (H/W = 1 gave K 10 % above it)",
        )
    W = width_mm
    a = a_over_w * W
    B = thickness_mm if thickness_mm is not None else 0.05 * W
    sizes = _through_crack_sizes(a, W - a, B, tip_over_a)
    sizes.far = max(far_over_thickness * B, sizes.tip)
    if mesh is None:
        mesh = sent_mesh(W, height_over_width * W, B, a, sizes)
    sigma = stress_mpa * 1e6
    f = traction_loads(mesh, {"y_max": np.array([0, sigma, 0]), "y_min": np.array([0, -sigma, 0])})
    u = solve_linear_static(mesh, SPECIMEN_E, SPECIMEN_NU, f, _through_crack_fixed(lateral))
    # free faces on this thin plate (B <= a): plane stress; plane strain otherwise (see module doc)
    plane = "stress" if lateral == "free" and B <= a else "strain"
    sif = extract_sif(mesh, u, 0, method, {"plane": plane}, sif_options)
    K = sif.at(0.5)
    F = tada_sent_factor(a_over_w)
    ref = {
        "K_I": F * sigma * math.sqrt(math.pi * a * 1e-3),
        "K_II": 0.0,
        "K_III": 0.0,
        "source": f"Tada, Paris & Irwin (2000) p. 52: F(a/W={a_over_w:g}) = {F:.4f}",
    }
    return SpecimenResult(
        "sent",
        K,
        ref,
        [sif],
        _mesh_info(mesh, sizes),
        {
            "a_over_w": a_over_w,
            "stress_mpa": stress_mpa,
            "width_mm": W,
            "height_mm": height_over_width * W,
            "thickness_mm": B,
            "lateral": lateral,
            "method": method,
            "sif_defaults": {"plane": plane},
        },
        extra={
            "F_fe": K[0] / (sigma * math.sqrt(math.pi * a * 1e-3)),
            "F_ref": F,
            "work_J": float(f @ u),
        },
        seconds=time.perf_counter() - t0,
        mesh=mesh,
        u=u,
    )


def solve_edge(
    a_over_w: float = 0.05,
    stress_mpa: float = 100.0,
    tip_over_a: float = 1 / 40,
    sif_options: dict | None = None,
    method: str = "extrapolation",
) -> SpecimenResult:
    """Shallow edge crack in a wide plate (a/W <= 0.05) vs the semi-infinite value F = 1.1215.

    The same builder as the SENT; the reference is 1.1215 sigma sqrt(pi a)
    (Tada et al. 2000, p. 52, a/W -> 0) and ``extra["F_tada"]`` gives Tada's
    F at the modelled a/W (1.147 at 0.05), i.e. the finite-width part.
    """
    if not (isinstance(a_over_w, (int, float)) and 0 < a_over_w <= 0.05):
        raise ConfigError("a_over_w", a_over_w, "a shallow edge crack needs 0 < a/W <= 0.05")
    W = 40.0
    a = a_over_w * W
    r = solve_sent(
        a_over_w,
        stress_mpa,
        width_mm=W,
        height_over_width=1.5,
        thickness_mm=a / 6,
        tip_over_a=tip_over_a,
        sif_options=sif_options,
        far_over_thickness=4.0,
        method=method,
    )
    sigma = stress_mpa * 1e6
    k0 = sigma * math.sqrt(math.pi * a * 1e-3)
    r.name = "edge"
    r.K_ref = {
        "K_I": 1.1215 * k0,
        "K_II": 0.0,
        "K_III": 0.0,
        "source": "edge crack in a semi-infinite plate, F = 1.1215 (Tada et al. 2000, p. 52)",
    }
    r.extra.update({"F_fe": r.K[0] / k0, "F_ref": 1.1215, "F_tada": tada_sent_factor(a_over_w)})
    return r


def solve_inclined(
    angle_deg: float = 30.0,
    stress_mpa: float = 100.0,
    tip_over_a: float = 1 / 40,
    sif_options: dict | None = None,
    mirror: bool = False,
    method: str = "extrapolation",
) -> SpecimenResult:
    """Central through crack inclined by beta to the plane normal to the load (mixed mode I/II).

    Half-length a = 2 mm in a 40 x 40 mm plate (2a/W = 0.1), thickness a/6,
    plane strain; K at mid-thickness of tip 0 (at +a t). ``mirror`` builds the
    crack at -beta: K_II changes sign, K_I does not.
    """
    from workbench.mesh.specimen_meshes import center_crack_mesh

    t0 = time.perf_counter()
    _check_method(method)
    if not (isinstance(angle_deg, (int, float)) and 0 <= angle_deg <= 90):
        raise ConfigError("angle_deg", angle_deg, "must lie in [0, 90] degrees")
    if angle_deg >= 89.0:
        raise ConfigError(
            "angle_deg",
            angle_deg,
            "a crack parallel to the load (beta > 89 deg) carries no K to verify",
        )
    a, W = 2.0, 40.0
    B = a / 6
    sizes = _through_crack_sizes(a, W / 2 - a, B, tip_over_a)
    sizes.far = 4 * B
    beta = -angle_deg if mirror else angle_deg
    mesh = center_crack_mesh(W, W, B, a, beta, sizes)
    sigma = stress_mpa * 1e6
    f = traction_loads(mesh, {"y_max": np.array([0, sigma, 0]), "y_min": np.array([0, -sigma, 0])})
    u = solve_linear_static(mesh, SPECIMEN_E, SPECIMEN_NU, f, _through_crack_fixed("plane_strain"))
    sifs = [extract_sif(mesh, u, i, method, {"window": 20}, sif_options) for i in (0, 1)]
    K = sifs[0].at(0.5)
    kI, kII = inclined_crack_K(sigma, a * 1e-3, beta, W * 1e-3)
    ref = {
        "K_I": kI,
        "K_II": kII,
        "K_III": 0.0,
        "source": "sigma sqrt(pi a) (cos^2 b, sin b cos b) (Anderson 2017, eq. 2.66)"
        " x sqrt(sec(pi a cos b / W)) (Feddersen; Tada et al. 2000 p. 39)",
    }
    return SpecimenResult(
        "inclined",
        K,
        ref,
        sifs,
        _mesh_info(mesh, sizes),
        {
            "angle_deg": beta,
            "stress_mpa": stress_mpa,
            "half_length_mm": a,
            "width_mm": W,
            "thickness_mm": B,
            "lateral": "plane_strain",
            "method": method,
            "sif_defaults": {"window": 20},
        },
        extra={"K_tip1": sifs[1].at(0.5).tolist()},
        seconds=time.perf_counter() - t0,
        mesh=mesh,
        u=u,
    )


def solve_penny(
    stress_mpa: float = 100.0,
    tip_over_a: float = 1 / 20,
    block_over_a: float = 8.0,
    sif_options: dict | None = None,
    method: str = "extrapolation",
) -> SpecimenResult:
    """Penny-shaped crack of radius a = 2 mm in a cube of side 8a under remote tension.

    Reference 2 sigma sqrt(a/pi) (Sneddon 1946, infinite solid); the finite
    block adds about +1 % (assumed from the cylinder solutions in Tada et al.
    2000, p. 355, for a/R = 0.25). K should be uniform along the front:
    ``extra["max_dev"]`` is max |K_I - mean| / mean over the stations.
    """
    from workbench.mesh.specimen_meshes import MeshSizes, penny_mesh

    t0 = time.perf_counter()
    _check_method(method)
    a = 2.0
    tip = tip_over_a * a
    sizes = MeshSizes(tip=tip, far=a / 3, radius=max(0.25 * a, 2 * tip))
    mesh = penny_mesh(a, block_over_a * a, sizes)
    sigma = stress_mpa * 1e6
    f = traction_loads(mesh, {"y_max": np.array([0, sigma, 0]), "y_min": np.array([0, -sigma, 0])})
    u = solve_linear_static(mesh, SPECIMEN_E, SPECIMEN_NU, f, _through_crack_fixed("free"))
    n = max(4, int(0.5 / tip_over_a))  # window up to a/2
    sif = extract_sif(mesh, u, 0, method, {"window": n}, sif_options)
    mean = sif.mean()
    dev = float(np.nanmax(np.abs(sif.K_I - mean[0])) / mean[0])
    ref = {
        "K_I": penny_crack_K(sigma, a * 1e-3),
        "K_II": 0.0,
        "K_III": 0.0,
        "source": "2 sigma sqrt(a/pi), penny crack in an infinite solid (Sneddon 1946)",
    }
    return SpecimenResult(
        "penny",
        mean,
        ref,
        [sif],
        _mesh_info(mesh, sizes),
        {
            "stress_mpa": stress_mpa,
            "radius_mm": a,
            "block_mm": block_over_a * a,
            "method": method,
            "sif_defaults": {"window": n},
        },
        extra={
            "max_dev": dev,
            "K_I_min": float(np.nanmin(sif.K_I)),
            "K_I_max": float(np.nanmax(sif.K_I)),
        },
        seconds=time.perf_counter() - t0,
        mesh=mesh,
        u=u,
    )


def solve_surface_crack(
    stress_mpa: float = 100.0,
    tip_over_a: float = 1 / 30,
    sif_options: dict | None = None,
    method: str = "extrapolation",
) -> SpecimenResult:
    """Semicircular surface crack (a = c = 2 mm) in a plate t = 10 mm, 2b = 16 mm, in tension.

    a/t = 0.2, a/c = 1, c/b = 0.25; free faces. K_I at the deepest point
    (phi = 90 deg) and near the free surface against Newman & Raju (1981).
    The FE value "at the surface" is taken at phi = 10 deg: at phi = 0 the
    front meets the free surface, where the singularity is not r^(-1/2)
    (corner singularity) and displacement extrapolation is not meaningful;
    ``extra`` also gives the Newman-Raju value at 10 deg.
    """
    from workbench.mesh.specimen_meshes import MeshSizes, surface_crack_mesh

    t0 = time.perf_counter()
    _check_method(method)
    a = c = 2.0
    t, W, H = 10.0, 16.0, 16.0
    tip = tip_over_a * a
    sizes = MeshSizes(tip=tip, far=a / 2, radius=max(0.25 * a, 2 * tip))
    mesh = surface_crack_mesh(a, c, t, W, H, sizes)
    sigma = stress_mpa * 1e6
    f = traction_loads(mesh, {"y_max": np.array([0, sigma, 0]), "y_min": np.array([0, -sigma, 0])})
    u = solve_linear_static(mesh, SPECIMEN_E, SPECIMEN_NU, f, _through_crack_fixed("free"))
    n = max(4, int(0.5 / tip_over_a))
    sif = extract_sif(mesh, u, 0, method, {"window": n}, sif_options)
    p = sif.points * 1e3
    phi = np.degrees(np.arctan2((t - p[:, 2]) / a, np.abs(p[:, 0]) / c))
    ok = np.isfinite(sif.K_I)
    order = np.argsort(phi[ok])
    k_deep = float(np.interp(90.0 - 1e-9, phi[ok][order], sif.K_I[ok][order]))
    k_surf = float(np.interp(10.0, phi[ok][order], sif.K_I[ok][order]))
    b = W / 2
    ref_deep = newman_raju_K(sigma, a * 1e-3, c * 1e-3, t * 1e-3, b * 1e-3, math.pi / 2)
    ref_surf0 = newman_raju_K(sigma, a * 1e-3, c * 1e-3, t * 1e-3, b * 1e-3, 0.0)
    ref_surf10 = newman_raju_K(sigma, a * 1e-3, c * 1e-3, t * 1e-3, b * 1e-3, math.radians(10.0))
    ref = {
        "K_I": ref_deep,
        "K_II": 0.0,
        "K_III": 0.0,
        "source": "Newman & Raju, Eng. Fract. Mech. 15 (1981) 185, deepest point (stated accuracy 5 %)",
    }
    K = np.array(
        [
            k_deep,
            float(np.interp(90.0, phi[ok][order], sif.K_II[ok][order])),
            float(np.interp(90.0, phi[ok][order], sif.K_III[ok][order])),
        ]
    )
    return SpecimenResult(
        "surface",
        K,
        ref,
        [sif],
        _mesh_info(mesh, sizes),
        {
            "stress_mpa": stress_mpa,
            "a_mm": a,
            "c_mm": c,
            "t_mm": t,
            "width_mm": W,
            "method": method,
            "sif_defaults": {"window": n},
        },
        extra={
            "K_surface_10deg": k_surf,
            "K_ref_surface_10deg": ref_surf10,
            "K_ref_surface_0deg": ref_surf0,
            "phi_deg": phi.tolist(),
        },
        seconds=time.perf_counter() - t0,
        mesh=mesh,
        u=u,
    )


# ------------------------------------------------------------- growth problems
def _tension_solver(sigma: float, constraint: str):
    """The one load pattern of a growth specimen: uniform tension sigma (Pa) on the y faces,
    ``_through_crack_fixed(constraint)`` against rigid motion; returns [u]."""

    def solver(mesh):
        f = traction_loads(
            mesh, {"y_max": np.array([0, sigma, 0]), "y_min": np.array([0, -sigma, 0])}
        )
        return [
            solve_linear_static(mesh, SPECIMEN_E, SPECIMEN_NU, f, _through_crack_fixed(constraint))
        ]

    return solver


def sent_growth_problem(
    a_over_w: float,
    stress_mpa: float = 100.0,
    width_mm: float = 20.0,
    height_over_width: float = 3.0,
    thickness_mm: float | None = None,
    tip_over_a: float = 1 / 40,
):
    """A ``growth.GrowthProblem`` of the plane-strain SENT (``solve_sent``'s plate and mesh sizes).

    The mesher rebuilds the SENT at the crack length a = mean x of the front
    (the front stays straight under mode I); one load pattern, the traction
    ``stress_mpa`` on the ends. crack_size = a, ligament = W - max x (m).
    """
    from workbench.fracture.growth import GrowthProblem
    from workbench.mesh.specimen_meshes import sent_mesh

    if not (isinstance(a_over_w, (int, float)) and 0 < a_over_w < 0.9):
        raise ConfigError("a_over_w", a_over_w, "must lie in (0, 0.9)")
    W = width_mm
    B = thickness_mm if thickness_mm is not None else 0.05 * W
    sigma = stress_mpa * 1e6
    z = np.linspace(-B / 2, B / 2, 9) * 1e-3
    front0 = np.stack([np.full_like(z, a_over_w * W * 1e-3), np.zeros_like(z), z], axis=1)

    def mesher(fronts):
        a = float(np.mean(fronts[-1][:, 0])) * 1e3
        if not 0 < a < W:
            raise ConfigError("crack_length", a, f"must lie in (0, W = {W}) mm")
        sizes = _through_crack_sizes(a, W - a, B, tip_over_a)
        sizes.far = max(B, sizes.tip)
        return sent_mesh(W, height_over_width * W, B, a, sizes)

    solver = _tension_solver(sigma, "plane_strain")

    return GrowthProblem(
        front0,
        mesher,
        solver,
        crack_size=lambda f: float(np.mean(f[:, 0])),
        ligament=lambda f: W * 1e-3 - float(np.max(f[:, 0])),
        E=SPECIMEN_E,
        nu=SPECIMEN_NU,
        name=f"sent_W{W:g}_B{B:g}_a{a_over_w:g}_t{tip_over_a:g}_s{stress_mpa:g}",
    )


def penny_growth_problem(
    radius_mm: float = 2.0,
    stress_mpa: float = 100.0,
    block_over_a: float = 8.0,
    tip_over_a: float = 1 / 15,
    stations: int = 48,
):
    """A ``growth.GrowthProblem`` of a penny crack in a cube under remote tension (free faces).

    The mesher resamples the front (the radius as a function of the angle, at
    ``stations`` even angles) and rebuilds the cube with the planar crack inside
    it (``mesh.specimen_meshes.planar_crack_mesh_from_front``). crack_size = mean
    radius; ligament = block/2 - max radius (m).
    """
    from workbench.fracture.growth import GrowthProblem
    from workbench.mesh.specimen_meshes import MeshSizes, planar_crack_mesh_from_front

    a0 = radius_mm
    L = block_over_a * a0
    sigma = stress_mpa * 1e6
    phi = np.linspace(-np.pi, np.pi, stations, endpoint=False)
    front0 = np.stack([a0 * np.cos(phi), 0 * phi, a0 * np.sin(phi)], axis=1) * 1e-3

    def mesher(fronts):
        f = fronts[-1] * 1e3
        ang = np.arctan2(f[:, 2], f[:, 0])
        o = np.argsort(ang)
        r = np.interp(phi, ang[o], np.hypot(f[o, 0], f[o, 2]), period=2 * np.pi)
        a = float(r.mean())
        pts = np.stack([r * np.cos(phi), 0 * phi, r * np.sin(phi)], axis=1)
        tip = tip_over_a * a
        sizes = MeshSizes(tip=tip, far=a / 3, radius=max(0.25 * a, 2 * tip))
        return planar_crack_mesh_from_front(pts, L, sizes)

    solver = _tension_solver(sigma, "free")

    def size(f):
        return float(np.mean(np.hypot(f[:, 0], f[:, 2])))

    return GrowthProblem(
        front0,
        mesher,
        solver,
        crack_size=size,
        ligament=lambda f: L / 2 * 1e-3 - float(np.max(np.hypot(f[:, 0], f[:, 2]))),
        E=SPECIMEN_E,
        nu=SPECIMEN_NU,
        name=f"penny_a{a0:g}_L{L:g}_t{tip_over_a:g}_s{stress_mpa:g}_n{stations}",
    )


def inclined_growth_problem(
    angle_deg: float = 30.0, stress_mpa: float = 100.0, tip_over_a: float = 1 / 40
):
    """A ``growth.GrowthProblem`` of ``solve_inclined``'s plate for its first step (the kink).

    Only the initial crack can be meshed (the mesher does not build kinked
    cracks): use it with ``GrowthOptions(steps=0)``.
    """
    from workbench.fracture.growth import GrowthProblem
    from workbench.mesh.specimen_meshes import center_crack_mesh

    a, W = 2.0, 40.0
    B = a / 6
    sigma = stress_mpa * 1e6
    t = np.array([math.cos(math.radians(angle_deg)), math.sin(math.radians(angle_deg)), 0.0])
    z = np.linspace(-B / 2, B / 2, 5) * 1e-3
    front0 = a * 1e-3 * t[None, :] + np.stack([0 * z, 0 * z, z], axis=1)

    def mesher(fronts):
        if len(fronts) > 1:
            raise ConfigError(
                "steps",
                len(fronts) - 1,
                "the inclined specimen only meshes its first step (steps = 0)",
            )
        sizes = _through_crack_sizes(a, W / 2 - a, B, tip_over_a)
        sizes.far = 4 * B
        return center_crack_mesh(W, W, B, a, angle_deg, sizes)

    solver = _tension_solver(sigma, "plane_strain")

    return GrowthProblem(
        front0,
        mesher,
        solver,
        crack_size=lambda f: float(np.mean(f @ t)),
        ligament=lambda f: W / 2 * 1e-3 - float(np.max(np.abs(f[:, 0]))),
        E=SPECIMEN_E,
        nu=SPECIMEN_NU,
        name=f"inclined_b{angle_deg:g}_t{tip_over_a:g}",
    )


def surface_growth_problem(
    depth_mm: float = 1.5,
    half_length_mm: float = 2.5,
    stress_mpa: float = 100.0,
    thickness_mm: float = 10.0,
    width_mm: float = 16.0,
    tip_over_a: float = 1 / 25,
    phi_min_deg: float = 15.0,
):
    """A ``growth.GrowthProblem`` of a semi-elliptical surface crack in a plate in tension.

    The mesher regularises the planned front to a semi-ellipse x^2/c^2 + (t - z)^2/a^2 = 1,
    fitted by least squares (in 1/c^2, 1/a^2) to the stations at parametric angles
    phi >= ``phi_min_deg`` (the stations at the free surface are corner points, not
    stress intensity factors), and rebuilds ``surface_crack_mesh`` with that (a, c).
    crack_size = a (depth); ligament = t - a (m).
    """
    from workbench.errors import MeshError
    from workbench.fracture.growth import GrowthProblem
    from workbench.mesh.specimen_meshes import MeshSizes, surface_crack_mesh

    t, W = thickness_mm, width_mm
    sigma = stress_mpa * 1e6
    state = {"a": depth_mm, "c": half_length_mm}
    phi = np.linspace(0, np.pi, 41)
    front0 = (
        np.stack([half_length_mm * np.cos(phi), 0 * phi, t - depth_mm * np.sin(phi)], axis=1) * 1e-3
    )

    def fit(front_mm):
        a, c = state["a"], state["c"]
        x, d = front_mm[:, 0], t - front_mm[:, 2]
        ph = np.degrees(np.arctan2(d / a, np.abs(x) / c))
        use = ph >= phi_min_deg
        A = np.stack([x[use] ** 2, d[use] ** 2], axis=1)
        sol, *_ = np.linalg.lstsq(A, np.ones(int(use.sum())), rcond=None)
        if not (sol[0] > 0 and sol[1] > 0):
            raise MeshError(f"the grown front is not a semi-ellipse (fit {sol})")
        return 1 / math.sqrt(sol[1]), 1 / math.sqrt(sol[0])

    def mesher(fronts):
        if len(fronts) > 1:
            state["a"], state["c"] = fit(fronts[-1] * 1e3)
        a, c = state["a"], state["c"]
        tip = tip_over_a * min(a, c)
        sizes = MeshSizes(tip=tip, far=a / 2, radius=max(0.25 * a, 2 * tip))
        return surface_crack_mesh(a, c, t, W, W, sizes)

    solver = _tension_solver(sigma, "free")

    def size(front):
        return t * 1e-3 - float(np.min(front[:, 2]))

    p = GrowthProblem(
        front0,
        mesher,
        solver,
        crack_size=size,
        ligament=lambda f: t * 1e-3 - size(f),
        E=SPECIMEN_E,
        nu=SPECIMEN_NU,
        name=f"surface_a{depth_mm:g}_c{half_length_mm:g}_t{t:g}_W{W:g}_{tip_over_a:g}_{phi_min_deg:g}",
    )
    p.shape = state  # the fitted (a, c) of the last mesh, mm
    return p


def newman_raju_trajectory(
    a0_mm: float, c0_mm: float, a1_mm: float, m: float, t_mm: float = 10.0, b_mm: float = 8.0
):
    """c(a) of a surface crack grown by da/dN = C dK_A^m, dc/dN = C dK_C^m with Newman-Raju's
    K at the deepest point (phi = 90 deg) and at the surface (phi = 0): dc/da = (K_C/K_A)^m,
    integrated by scipy's RK45 (Newman & Raju 1981's own procedure). Returns (a, c) arrays in mm."""
    from scipy.integrate import solve_ivp

    def rhs(a, c):
        kA = newman_raju_K(1.0, a, c[0], t_mm, b_mm, math.pi / 2)
        kC = newman_raju_K(1.0, a, c[0], t_mm, b_mm, 0.0)
        return [(kC / kA) ** m]

    sol = solve_ivp(rhs, (a0_mm, a1_mm), [c0_mm], rtol=1e-9, atol=1e-12, dense_output=True)
    a = np.linspace(a0_mm, a1_mm, 51)
    return a, sol.sol(a)[0]
