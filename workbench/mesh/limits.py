"""Size estimates of the mesh stage, checked before gmsh allocates (``workbench.guards``).

``check_mesh_size`` refuses a cage mesh, ``check_specimen_size`` a specimen mesh, whose
estimated memory (mesh + FE) exceeds the machine, unless forced.
"""

from __future__ import annotations

import math

from workbench.guards import check_memory, safe_estimate

# Measured on this machine (2 cores, 24 GiB): a paper-mesh case (0.5 mm, 366k tets) peaks at
# about 5 GB through mesh -> FE -> modes, i.e. ~14 kB per tetrahedron.
BYTES_PER_TET = 14e3
# gmsh + assembly throughput measured at 97k tets in 8.8 s (size 2 / front 0.005 mm).
TETS_PER_SECOND = 1.1e4


def front_refinement_integral(size_mm: float, front_mm: float, radius_mm: float) -> float:
    """Integral over a tube around a front line of 1/h(r)^3 - 1/h^3, per mm of front.

    h(r) = front + (size - front) r / R grows linearly to ``size`` at R (the gmsh
    Threshold field of ``workbench.mesh.cage``):
    I = int_0^R 2 pi r (h(r)^-3 - size^-3) dr, in closed form.
    """
    R, h0, h1 = radius_mm, front_mm, size_mm
    g = (h1 - h0) / R
    if g <= 0:
        return 0.0
    # int_0^R r/(h0 + g r)^3 dr = [-(h0 + 2 g r) / (2 g^2 (h0 + g r)^2)]_0^R
    prim = lambda r: -(h0 + 2 * g * r) / (2 * g * g * (h0 + g * r) ** 2)  # noqa: E731
    return 2 * math.pi * ((prim(R) - prim(0.0)) - R * R / (2 * h1**3))


def estimate_mesh_tets(cfg) -> float:
    """Tetrahedra gmsh makes for ``cfg``'s cage: N = 1300 + 3.66 V/h^3 + 9.3 L I(h, h_f, R).

    V is the cage volume (mm^3), L the radial wall thickness per crack (the
    front length), I ``front_refinement_integral``. Coefficients fitted to six
    measured meshes (sizes 100, 3, 2, 1, 0.5 mm; fronts 3 to 0.005 mm), within
    a factor 0.56-1.2 of the measured counts.
    """
    c, m = cfg.cage, cfg.mesh
    ro, ri = c.outer_diameter_mm / 2, c.inner_diameter_mm / 2
    volume = math.pi * (ro * ro - ri * ri) * c.width_mm
    if c.n_pockets:
        volume -= c.n_pockets * c.pocket_length_mm * c.pocket_width_mm * (ro - ri)
    volume = max(volume, 0.0)
    n = 1300 + 3.66 * volume / m.size_mm**3
    front = front_refinement_integral(m.size_mm, m.crack_front_size_mm, m.refinement_radius_mm)
    n += 9.3 * (ro - ri) * len(cfg.cracks) * front
    # the constant-size zone around a sharp front (workbench.mesh.cage.front_zone_radius): a
    # tube of radius R_z along the front, at most the cage's volume, filled at the front size
    from workbench.mesh.cage import front_zone_radius

    for crack in cfg.cracks:
        if crack.sharp:
            rz = front_zone_radius(m, crack.depth_mm)
            tube = min(math.pi * rz * rz * (ro - ri), volume)
            n += 3.66 * tube / m.crack_front_size_mm**3
    return n


def check_mesh_size(cfg) -> None:
    """Refuse a cage mesh whose estimated memory (mesh + FE) exceeds the machine."""
    n = safe_estimate(estimate_mesh_tets, cfg)
    hours = n / TETS_PER_SECOND / 3600
    check_memory(
        n * BYTES_PER_TET,
        f"a mesh of about {n:.3g} tetrahedra (size {cfg.mesh.size_mm} mm, front"
        f" {cfg.mesh.crack_front_size_mm} mm; about {hours:.2g} h to build)",
        "mesh.size_mm / mesh.crack_front_size_mm (--size / --front-size)",
        (cfg.mesh.size_mm, cfg.mesh.crack_front_size_mm),
        "use a larger --size or --front-size",
    )


# Tetrahedra of each specimen mesh (``mesh.specimen_meshes``) at its default near-tip size
# (measured: sent 29,768 at tip/a = 1/40, penny 158,253 at 1/20); the count grows as 1/tip
# along a front line.
_SPECIMEN_TETS = {"sent": (29768, 1 / 40), "penny": (158253, 1 / 20)}


def check_specimen_size(kind: str, tip_over_a: float) -> None:
    """Refuse a specimen mesh whose near-tip size ``tip_over_a`` would exceed the machine."""
    n0, t0 = _SPECIMEN_TETS.get(kind, _SPECIMEN_TETS["penny"])
    n = safe_estimate(lambda: n0 * t0 / tip_over_a)
    check_memory(
        n * BYTES_PER_TET,
        f"a specimen mesh of about {n:.3g} tetrahedra",
        "--tip-over-a",
        tip_over_a,
        "use a larger --tip-over-a",
    )
