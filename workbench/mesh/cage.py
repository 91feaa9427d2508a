"""gmsh (OpenCASCADE) model and mesh of the machined cage with pocket cracks.

The solid is built in millimetres and read into a ``Mesh`` in metres:

1. ring = cylinder(ro) - cylinder(ri), z in [-W/2, W/2];
2. one tool per pocket (a cylinder sector of angle 2*pocket_half_angle() for
   radial walls, a box of the pocket width for parallel walls), z in
   [-L/2, L/2], plus one slot prism per slot crack (width > 0); one
   ``occ.cut`` removes them all;
3. every sharp crack (width = 0) is a planar rectangle embedded with
   ``occ.fragment`` (the parts sticking out of the solid are removed), and is
   opened after meshing by gmsh's Crack plugin, its mouth and its edges on the
   bore and outer cylinder being the open boundary;
4. the boundary surfaces are classified once, right after the booleans, from
   their type, vertices, centre of mass and normal, and put into the physical
   groups named in ``workbench/mesh/model.py``;
5. Distance/Threshold fields refine the mesh around every crack front / notch
   root (``MeshOptions.crack_front_size_mm`` at the front, ``size_mm`` at
   ``refinement_radius_mm`` from it); around a SHARP crack front the size is
   constant up to ``front_zone_radius`` (``front_zone_radius_mm``, by default
   20 front elements, at most a quarter of the depth) and grows beyond it, so the
   displacement-extrapolation window lies in elements of the front size.

Crack geometry (see docs/geometry.md): each crack starts on the corner line
of its pocket (the straight line where the pocket wall meets the pocket end
face; radial for radial walls) and lies in the plane containing that line and
the crack direction d. Side beam: d = cos(a) * axially-outward + sin(a) *
circumferentially-away-from-the-pocket; cross beam: d = cos(a) *
circumferentially-into-the-bar + sin(a) * axially-toward-the-pocket-centre.
The circumferential direction is the tangent at the corner (a planar
development of the cylinder, exact at a = 0 for a side-beam crack, otherwise
off the true arc by at most (depth*sin a)^2 / (2 r), 0.04 mm for a 1.88 mm
crack). A slot's flanks run ``depth_mm`` along d and end in a semicircle of
radius width/2, so its root apex lies at depth + width/2 (consistent with
``CrackSpec.validate``); a sharp crack's front lies at ``depth_mm``.
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass

import numpy as np

from workbench.config.core import asdict_clean
from workbench.config.model import CageGeometry, CrackSpec, WorkbenchConfig
from workbench.errors import ConfigError, MeshError
from workbench.mesh import gmsh_tools as gt
from workbench.mesh import names
from workbench.mesh.model import Mesh

log = logging.getLogger(__name__)

# Bump when the geometry or the meshing changes so cached meshes are rebuilt.
MESHER_VERSION = "cage-2"

# Default radius of the constant-size zone around a SHARP crack front
# (MeshOptions.front_zone_radius_mm = None): FRONT_ZONE_FACTOR front elements, so
# that the SIF window [2h, 20h] lies in elements of the front size, but at most
# FRONT_ZONE_MAX_OVER_DEPTH x the crack depth (the specimens' tube, a/4; K is
# fitted only where r << a). docs/theory/mesh.md, fracture.md.
FRONT_ZONE_FACTOR = 20.0
FRONT_ZONE_MAX_OVER_DEPTH = 0.25

MARGIN_MM = 0.5  # tools overshoot the solid radially by this much (mm)
# r_z_plane cracks (CrackSpec.angle_reading): the sweep starts this far inside the bore, so that
# the tool's tilted bottom face starts in the bore's air (not tangent to the bore cylinder)
RZ_BORE_OFFSET_MM = 0.02
GEOM_TOL_MM = 1e-4  # tolerance of the surface classification (mm)


# ---------------------------------------------------------------- crack frames
@dataclass
class CrackFrame:
    """Where a crack starts and which way it runs (mm, model coordinates).

    ``origin`` is on the pocket corner line at the bore radius minus the tool
    margin; ``radial`` is the corner line's direction (outward); ``d`` the
    crack direction; ``normal`` = radial x d (e2, the crack-plane normal).
    ``axial_out`` and ``circ_away`` are the two in-plane reference directions.
    """

    origin: np.ndarray
    radial: np.ndarray
    d: np.ndarray
    normal: np.ndarray
    axial_out: np.ndarray
    circ_away: np.ndarray
    corner_angle: float

    def plane_coords(self, p: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(s, t): coordinates of points ``p`` (k, 3) along d and along the normal.

        p = origin + s d + t normal + h radial; d need not be orthogonal to the corner line
        (an ``r_z_plane`` crack), so s solves the 2x2 system of v - t normal = s d + h radial:
        s = (v.d - (v.r)(r.d)) / (1 - (r.d)^2), which is v.d when d is orthogonal to r.
        """
        v = np.atleast_2d(p) - self.origin
        rd = float(self.radial @ self.d)
        s = (v @ self.d - (v @ self.radial) * rd) / (1.0 - rd * rd)
        return s, v @ self.normal


def _unit(v) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def crack_frame(cage: CageGeometry, crack: CrackSpec) -> CrackFrame:
    """Corner line and crack direction of ``crack`` (see the module docstring)."""
    Z = cage.n_pockets
    ri = cage.inner_diameter_mm / 2
    phi = 2 * math.pi * crack.pocket / Z
    sigma = 1.0 if crack.corner & 1 else -1.0  # +theta wall or -theta wall
    zc = (0.5 if crack.corner & 2 else -0.5) * cage.pocket_length_mm
    axial_out = np.array([0.0, 0.0, math.copysign(1.0, zc)])
    if cage.pocket_walls == "radial":
        theta = phi + sigma * cage.pocket_half_angle()
        radial = np.array([math.cos(theta), math.sin(theta), 0.0])
        circ_away = sigma * np.array([-math.sin(theta), math.cos(theta), 0.0])
        origin = (ri - MARGIN_MM) * radial
    else:
        half = cage.pocket_width_mm / 2
        radial = np.array([math.cos(phi), math.sin(phi), 0.0])
        tangent = np.array([-math.sin(phi), math.cos(phi), 0.0])
        circ_away = sigma * tangent
        rho = math.sqrt(max((ri - MARGIN_MM) ** 2 - half**2, 0.0))
        origin = rho * radial + sigma * half * tangent
        theta = math.atan2(origin[1], origin[0])
    origin = origin + np.array([0.0, 0.0, zc])
    a = math.radians(crack.angle_deg)
    reading = crack.reading
    if crack.location == "cross_beam":
        d = math.cos(a) * circ_away - math.sin(a) * axial_out
    elif reading == "toward_cross_beam":
        d = math.cos(a) * axial_out + math.sin(a) * circ_away
    elif reading == "toward_pocket":
        d = math.cos(a) * axial_out - math.sin(a) * circ_away
    elif reading == "r_z_plane":
        d = math.cos(a) * axial_out + math.sin(a) * radial
        # swept from the corner line just inside the bore (not MARGIN_MM below it): the crack
        # starts at the bore corner, its front (radial) lies depth*sin(a) above the bore
        origin = origin + (MARGIN_MM - RZ_BORE_OFFSET_MM) * radial
    else:
        raise ConfigError("crack.angle_reading", crack.angle_reading, "see CRACK_ANGLE_READINGS")
    d = _unit(d)
    normal = _unit(np.cross(radial, d))
    return CrackFrame(origin, radial, d, normal, axial_out, circ_away, theta)


def _segment_distance(p0, p1, q0, q1, samples: int = 201) -> float:
    """Smallest distance between two 3D segments (dense sampling; mm)."""
    t = np.linspace(0.0, 1.0, samples)[:, None]
    a = p0 + t * (p1 - p0)
    b = q0 + t * (q1 - q0)
    return float(np.min(np.linalg.norm(a[:, None, :] - b[None, :, :], axis=2)))


def check_cracks_apart(cage: CageGeometry, cracks: list[CrackSpec], gap_mm: float = 0.05) -> None:
    """Refuse two cracks that touch or cross: the distance between their centre
    lines (at the mid radius, through the wall) must exceed the half-widths plus ``gap_mm``."""
    if len(cracks) < 2:
        return
    r_mid = (cage.inner_diameter_mm + cage.outer_diameter_mm) / 4
    ri = cage.inner_diameter_mm / 2
    segs = []
    for c in cracks:
        f = crack_frame(cage, c)
        base = f.origin + (r_mid - ri + MARGIN_MM) * f.radial
        segs.append((base, base + (c.depth_mm + c.width_mm / 2) * f.d))
    for i in range(len(cracks)):
        for k in range(i + 1, len(cracks)):
            dist = _segment_distance(*segs[i], *segs[k])
            need = (cracks[i].width_mm + cracks[k].width_mm) / 2 + gap_mm
            if dist <= need:
                raise ConfigError(
                    f"cracks[{k}]",
                    asdict_clean(cracks[k]),
                    f"comes within {dist:.3f} mm of cracks[{i}] (needs > {need:.3f} mm:"
                    " cracks must not touch)",
                )


# ---------------------------------------------------------------- geometry
def _ring(occ, cage: CageGeometry) -> int:
    ro, ri, w = cage.outer_diameter_mm / 2, cage.inner_diameter_mm / 2, cage.width_mm
    outer = occ.addCylinder(0, 0, -w / 2, 0, 0, w, ro)
    inner = occ.addCylinder(0, 0, -w / 2 - 1, 0, 0, w + 2, ri)
    out, _ = occ.cut([(3, outer)], [(3, inner)])
    return out[0][1]


def _pocket_tools(occ, cage: CageGeometry) -> list[tuple[int, int]]:
    ro, L, Z = cage.outer_diameter_mm / 2, cage.pocket_length_mm, cage.n_pockets
    R = ro + MARGIN_MM
    if cage.pocket_walls == "radial":
        half = cage.pocket_half_angle()
        first = occ.addCylinder(0, 0, -L / 2, 0, 0, L, R, angle=2 * half)
        occ.rotate([(3, first)], 0, 0, 0, 0, 0, 1, -half)
    else:
        wp = cage.pocket_width_mm
        first = occ.addBox(0, -wp / 2, -L / 2, R, wp, L)
    tools = [(3, first)]
    for j in range(1, Z):
        copy = occ.copy([(3, first)])
        occ.rotate(copy, 0, 0, 0, 0, 0, 1, 2 * math.pi * j / Z)
        tools += copy
    return tools


def _slot_tool(occ, cage: CageGeometry, crack: CrackSpec, fr: CrackFrame) -> tuple[int, int]:
    """Prism of the slot profile (flanks of length depth, semicircular end)
    extruded along the corner line through the whole radial wall."""
    w, depth = crack.width_mm, crack.depth_mm
    P = lambda s, t: fr.origin + s * fr.d + t * fr.normal  # noqa: E731
    pts = [
        occ.addPoint(*P(s, t))
        for s, t in (
            (0, -w / 2),
            (depth, -w / 2),
            (depth + w / 2, 0),
            (depth, w / 2),
            (0, w / 2),
            (depth, 0),
        )
    ]
    a, b, apex, c, e, centre = pts
    curves = [
        occ.addLine(a, b),
        occ.addCircleArc(b, centre, apex),
        occ.addCircleArc(apex, centre, c),
        occ.addLine(c, e),
        occ.addLine(e, a),
    ]
    loop = occ.addCurveLoop(curves)
    surf = occ.addPlaneSurface([loop])
    height = cage.radial_thickness_mm + 2 * MARGIN_MM
    ext = occ.extrude([(2, surf)], *(height * fr.radial))
    vols = [dt for dt in ext if dt[0] == 3]
    occ.remove([(0, centre)])
    return vols[0]


def _crack_rectangle(occ, cage: CageGeometry, crack: CrackSpec, fr: CrackFrame) -> int:
    """Planar sharp-crack surface: depth along d, oversize along the corner line."""
    height = cage.radial_thickness_mm + 2 * MARGIN_MM
    P = lambda s, h: fr.origin + s * fr.d + h * fr.radial  # noqa: E731
    pts = [
        occ.addPoint(*P(s, h))
        for s, h in ((0, 0), (crack.depth_mm, 0), (crack.depth_mm, height), (0, height))
    ]
    lines = [occ.addLine(pts[i], pts[(i + 1) % 4]) for i in range(4)]
    return occ.addPlaneSurface([occ.addCurveLoop(lines)])


# ---------------------------------------------------------------- classification
def _vertices(gmsh, dim: int, tag: int) -> np.ndarray:
    pts = gmsh.model.getBoundary([(dim, tag)], combined=False, oriented=False, recursive=True)
    xyz = [gmsh.model.getValue(0, t, []) for d, t in pts if d == 0]
    return np.array(xyz).reshape(-1, 3)


def _in_slot(xyz: np.ndarray, crack: CrackSpec, fr: CrackFrame, tol: float) -> bool:
    """All points inside the slot's profile (extended by tol)."""
    s, t = fr.plane_coords(xyz)
    w, depth = crack.width_mm, crack.depth_mm
    inside_band = (s >= -tol) & (s <= depth + tol) & (np.abs(t) <= w / 2 + tol)
    inside_cap = np.hypot(s - depth, t) <= w / 2 + tol
    return bool(np.all(inside_band | inside_cap))


def _on_line(xyz: np.ndarray, point: np.ndarray, direction: np.ndarray, tol: float) -> bool:
    v = xyz - point
    perp = v - np.outer(v @ direction, direction)
    return bool(len(xyz) and np.all(np.linalg.norm(perp, axis=1) <= tol))


def _plane_normal(gmsh, tag: int) -> np.ndarray:
    lo, hi = gmsh.model.getParametrizationBounds(2, tag)
    n = gmsh.model.getNormal(tag, [(lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2])
    return _unit(n)


def _classify_surfaces(
    gmsh,
    cage: CageGeometry,
    cracks: list[CrackSpec],
    frames: list[CrackFrame],
    surfaces: list[int],
    skip: set[int],
) -> dict[str, list[int]]:
    """Physical-group name -> surface tags, from geometry (done once after the booleans)."""
    ro, ri = cage.outer_diameter_mm / 2, cage.inner_diameter_mm / 2
    W, L, Z = cage.width_mm, cage.pocket_length_mm, cage.n_pockets
    tol = max(GEOM_TOL_MM, 1e-6 * ro)
    groups: dict[str, list[int]] = {}

    def add(name, tag):
        groups.setdefault(name, []).append(tag)

    for tag in surfaces:
        if tag in skip:
            continue
        kind = gmsh.model.getType(2, tag)
        xyz = _vertices(gmsh, 2, tag)
        r = np.hypot(xyz[:, 0], xyz[:, 1]) if len(xyz) else np.zeros(0)
        com = np.array(gmsh.model.occ.getCenterOfMass(2, tag))
        slot = next(
            (
                i
                for i, (c, f) in enumerate(zip(cracks, frames, strict=True))
                if not c.sharp and len(xyz) and _in_slot(xyz, c, f, 10 * tol)
            ),
            None,
        )
        if slot is not None:
            add(names.crack_root(slot) if kind != "Plane" else names.crack_faces(slot), tag)
            continue
        if kind != "Plane":
            if len(r) and np.all(np.abs(r - ri) < 10 * tol):
                add("guide", tag)
            elif len(r) and np.all(np.abs(r - ro) < 10 * tol):
                add("outer", tag)
            else:
                raise MeshError(
                    f"unclassified {kind} surface {tag} (centre {com.round(4).tolist()} mm)"
                )
            continue
        n = _plane_normal(gmsh, tag)
        z = com[2]
        if abs(abs(n[2]) - 1) < 1e-6:
            if abs(abs(z) - W / 2) < 10 * tol:
                add("end_plus" if z > 0 else "end_minus", tag)
                continue
            if Z and abs(abs(z) - L / 2) < 10 * tol:
                j = int(round(math.atan2(com[1], com[0]) / (2 * math.pi / Z))) % Z
                add(names.pocket_end(j, "plus" if z > 0 else "minus"), tag)
                continue
        elif Z and abs(n[2]) < 1e-6 and abs(z) < L / 2 + 10 * tol:
            ang = math.atan2(com[1], com[0])
            j = int(round(ang / (2 * math.pi / Z))) % Z
            rel = math.remainder(ang - 2 * math.pi * j / Z, 2 * math.pi)
            add(names.pocket_wall(j, "plus" if rel > 0 else "minus"), tag)
            continue
        raise MeshError(
            f"unclassified plane surface {tag} (centre {com.round(4).tolist()} mm, normal {n.round(4).tolist()})"
        )
    return groups


def _front_edges_near(gmsh, edges, samples_mm: np.ndarray) -> list[int]:
    """Edges whose end points and mid point lie within ``FRONT_EDGE_TOL_MM`` of the polyline ``samples_mm``."""
    from workbench.mesh.crack_path import FRONT_EDGE_TOL_MM

    def near(x):
        a, b = samples_mm[:-1], samples_mm[1:]
        ab = b - a
        t = np.clip(np.einsum("ij,ij->i", x - a, ab) / np.einsum("ij,ij->i", ab, ab), 0, 1)
        return float(np.min(np.linalg.norm(a + t[:, None] * ab - x, axis=1))) <= FRONT_EDGE_TOL_MM

    out = []
    for e in sorted(edges):
        lo, hi = gmsh.model.getParametrizationBounds(1, e)
        mid = np.array(gmsh.model.getValue(1, e, [(lo[0] + hi[0]) / 2]))
        if all(near(x) for x in [*_vertices(gmsh, 1, e), mid]):
            out.append(e)
    return out


def _orient_crack_surfaces(gmsh, tags: list[int], path) -> None:
    """Reverse the mesh of every crack surface whose triangles face against its strip's normal,
    so that the Crack plugin sees one positive side over all the strips."""
    for t in tags:
        n = gt._surface_mean_normal([t])
        com = np.array(gmsh.model.occ.getCenterOfMass(2, t))
        if float(n @ path.strip_normal(com)) < 0:
            gmsh.model.mesh.reverse([(2, t)])


# ---------------------------------------------------------------- builder
def _stage(progress: bool, msg: str, t0: float) -> None:
    line = f"[mesh {time.perf_counter() - t0:6.2f} s] {msg}"
    log.info(line)
    if progress:
        print(line, flush=True)


def front_zone_radius(opts, depth_mm: float) -> float:
    """Radius (mm) of the constant-size zone around the front of a sharp crack ``depth_mm`` deep.

    ``opts.front_zone_radius_mm`` (``MeshOptions``) if set, else
    min(``FRONT_ZONE_FACTOR`` * crack_front_size_mm, ``FRONT_ZONE_MAX_OVER_DEPTH`` * depth_mm).
    """
    if opts.front_zone_radius_mm is not None:
        return float(opts.front_zone_radius_mm)
    return min(FRONT_ZONE_FACTOR * opts.crack_front_size_mm, FRONT_ZONE_MAX_OVER_DEPTH * depth_mm)


def wall_range_along_corner(cage: CageGeometry, fr: CrackFrame) -> tuple[float, float]:
    """(h_bore, h_outer) mm: where the corner line origin + h radial meets the bore and the outer cylinder."""
    o, r = fr.origin[:2], fr.radial[:2]
    b = float(o @ r)
    return tuple(
        -b + math.sqrt(b * b - (float(o @ o) - R * R))
        for R in (cage.inner_diameter_mm / 2, cage.outer_diameter_mm / 2)
    )


def _crack_paths(cage, cracks, frames, crack_paths) -> dict:
    """``crack_paths`` (crack index -> fronts in m) as ``CrackPathSurface`` objects, checked."""
    from workbench.mesh.crack_path import CrackPathSurface

    out = {}
    for i, fronts in dict(crack_paths or {}).items():
        field = f"crack_paths[{i}]"
        if not (isinstance(i, int) and 0 <= i < len(cracks)):
            raise ConfigError(field, i, f"must name a crack index in [0, {len(cracks) - 1}]")
        if not cracks[i].sharp:
            raise ConfigError(
                field, cracks[i].width_mm, "a grown path needs a sharp crack (width 0)"
            )
        height = cage.radial_thickness_mm + 2 * MARGIN_MM
        wall = wall_range_along_corner(cage, frames[i])
        out[i] = CrackPathSurface(list(fronts), frames[i], height, wall, field)
    return out


def mesh_cage(cfg: WorkbenchConfig, progress: bool = False, crack_paths=None) -> Mesh:
    """Build the gmsh model of ``cfg``'s cage and cracks and mesh it (no cache).

    ``crack_paths``: optional {crack index: [F_0, F_1, ..., F_k]}, the fronts (m, (s, 3)
    each, from the bore to the outer surface) of a grown sharp crack: its surface is
    the planar crack up to F_0 and ruled strips between successive fronts
    (``workbench.mesh.crack_path``); the front and its refinement are at F_k. Without
    it every sharp crack is the planar rectangle of its ``CrackSpec``.

    Raises ``MeshError`` (with gmsh's message) if the booleans or the mesher fail,
    ``ConfigError`` for a path that crosses itself, folds back or leaves the cage.
    """
    cage, cracks, opts = cfg.cage, list(cfg.cracks), cfg.mesh
    if cage.n_pockets == 0 and cracks:
        raise MeshError("a plain ring (cage.n_pockets = 0) cannot carry cracks; set cracks = []")
    for i, c in enumerate(cracks):
        c.validate(cage, f"cracks[{i}]")
    check_cracks_apart(cage, cracks)
    paths = _crack_paths(cage, cracks, [crack_frame(cage, c) for c in cracks], crack_paths)
    t0 = time.perf_counter()
    timings: dict[str, float] = {}
    with gt.gmsh_session(threads=opts.threads, verbose=False, name="cage") as gmsh:
        occ = gmsh.model.occ
        frames = [crack_frame(cage, c) for c in cracks] if cage.n_pockets else []
        try:
            vol = _ring(occ, cage)
            tools = _pocket_tools(occ, cage) if cage.n_pockets else []
            tools += [
                _slot_tool(occ, cage, c, f)
                for c, f in zip(cracks, frames, strict=True)
                if not c.sharp
            ]
            if tools:
                out, _ = occ.cut([(3, vol)], tools)
                vols = [t for d, t in out if d == 3]
                if len(vols) != 1:
                    raise MeshError(f"cutting the pockets left {len(vols)} volumes, expected one")
                vol = vols[0]
            sharp = [
                (i, c, f) for i, (c, f) in enumerate(zip(cracks, frames, strict=True)) if c.sharp
            ]
            crack_surfs: dict[int, list[int]] = {}
            if paths:
                occ.synchronize()
                for p in paths.values():
                    p.check_inside(gmsh, vol)
            if sharp:
                tools, owner = [], []
                for i, c, f in sharp:
                    tags = (
                        paths[i].add_to_occ(occ)
                        if i in paths
                        else [_crack_rectangle(occ, cage, c, f)]
                    )
                    tools += [(2, t) for t in tags]
                    owner += [i] * len(tags)
                out, out_map = occ.fragment([(3, vol)], tools)
                vols = [t for d, t in out_map[0] if d == 3]
                if len(vols) != 1:
                    raise MeshError(f"embedding the cracks left {len(vols)} volumes, expected one")
                vol = vols[0]
                ri, ro = cage.inner_diameter_mm / 2, cage.outer_diameter_mm / 2
                by_crack: dict[int, list] = {}
                for i, pieces in zip(owner, out_map[1:], strict=True):
                    by_crack.setdefault(i, []).extend(pieces)
                for i, pieces in by_crack.items():
                    keep, drop = [], []
                    for d, t in dict.fromkeys(pieces):
                        x, y, _ = occ.getCenterOfMass(d, t)
                        (keep if ri < math.hypot(x, y) < ro else drop).append((d, t))
                    if not keep:
                        raise MeshError(f"crack {i} does not lie inside the cage")
                    crack_surfs[i] = [t for _, t in keep]
                    if drop:
                        occ.remove(drop, recursive=True)

            occ.synchronize()
        except (MeshError, ConfigError):
            raise
        except Exception as err:
            raise gt.gmsh_failure("building the cage geometry", err) from err
        timings["geometry"] = time.perf_counter() - t0
        _stage(progress, "geometry built", t0)

        volumes = gmsh.model.getEntities(3)
        if len(volumes) != 1:
            raise MeshError(f"the cage model has {len(volumes)} volumes, expected one")
        bnd = [t for _, t in gmsh.model.getBoundary(volumes, combined=False, oriented=False)]
        embedded = {t for ts in crack_surfs.values() for t in ts}
        groups = _classify_surfaces(gmsh, cage, cracks, frames, sorted(set(bnd)), embedded)
        gmsh.model.addPhysicalGroup(3, [volumes[0][1]], name="cage")
        for name in sorted(groups):
            gmsh.model.addPhysicalGroup(2, groups[name], name=name)

        # fronts: curves and the refinement around them
        fields, front_curves, crack_groups, zones = [], {}, {}, []
        for i, (c, f) in enumerate(zip(cracks, frames, strict=True)):
            if c.sharp:
                edges = {
                    t
                    for _, t in gmsh.model.getBoundary(
                        [(2, s) for s in crack_surfs[i]], combined=True, oriented=False
                    )
                }
                if i in paths:
                    fc = _front_edges_near(gmsh, edges, paths[i].last_front_samples())
                else:
                    tip = f.origin + c.depth_mm * f.d
                    fc = [e for e in edges if _on_line(_vertices(gmsh, 1, e), tip, f.radial, 1e-3)]
                open_edges = sorted(edges - set(fc))
                pg = gmsh.model.addPhysicalGroup(2, crack_surfs[i], name=f"_crack_{i}_surface")
                ob = gmsh.model.addPhysicalGroup(1, open_edges, name=f"_crack_{i}_open")
                crack_groups[i] = (pg, ob)
                refine_surfs = []
            else:
                apex = f.origin + (c.depth_mm + c.width_mm / 2) * f.d
                root = groups.get(names.crack_root(i), [])
                if not root:
                    raise MeshError(f"crack {i}: the slot root surface was not found")
                cand = {
                    t
                    for _, t in gmsh.model.getBoundary(
                        [(2, s) for s in root], combined=False, oriented=False
                    )
                }
                fc = [e for e in cand if _on_line(_vertices(gmsh, 1, e), apex, f.radial, 1e-3)]
                refine_surfs = root
            if not fc:
                raise MeshError(f"crack {i}: the front curve was not found")
            front_curves[i] = fc
            gmsh.model.addPhysicalGroup(1, fc, name=names.crack_front(i))
            depth = paths[i].depth_mm() if i in paths else c.depth_mm
            zone = front_zone_radius(opts, depth) if c.sharp else 0.0  # slots: DistMin 0
            zones.append(zone)
            fields.append(
                gt.refine_near(
                    opts.crack_front_size_mm,
                    opts.size_mm,
                    zone,
                    zone + opts.refinement_radius_mm,
                    curves=fc,
                    surfaces=refine_surfs,
                )
            )
        gt.mesh_quiet_options(
            opts.size_mm, algorithm=opts.algorithm, algorithm_2d=opts.algorithm_2d
        )
        if fields:
            gt.use_background_fields(fields, opts.size_mm)
        try:
            gmsh.model.mesh.generate(3)
        except Exception as err:
            raise gt.gmsh_failure("meshing the cage", err) from err
        timings["mesh"] = time.perf_counter() - t0 - timings["geometry"]
        _stage(progress, "3D mesh generated", t0)

        for i, p in paths.items():  # one orientation over the strips (the Crack plugin's sides)
            _orient_crack_surfaces(gmsh, crack_surfs[i], p)
        for i, (pg, ob) in crack_groups.items():
            res = gt.apply_crack_plugin(pg, ob)
            gt.name_crack_faces(
                res, frames[i].normal, names.crack_face(i, "plus"), names.crack_face(i, "minus")
            )
        mesh = gt.mesh_from_gmsh(scale=1e-3)
        gmsh_version = gmsh.__version__
    # the fronts are straight (radial) lines or gently curved ones (grown paths):
    # stations are ordered by projection on the principal axis
    for i, c in enumerate(cracks):
        f = frames[i]
        nodes = mesh.node_sets[names.crack_front(i)]
        normal, hint = f.normal, f.d
        if i in paths:  # the last strip's normal and advance at each station
            order = gt.order_polyline(nodes, mesh.points)
            normal, hint = paths[i].last_front_frame(mesh.points[order] * 1e3)
        cf = gt.crack_front(
            mesh, nodes, normal=normal, inward_hint=hint, sharp=c.sharp, width=c.width_mm * 1e-3
        )
        mesh.crack_fronts.append(cf)
        mesh.node_sets[names.crack_front(i)] = cf.nodes.copy()
    timings["total"] = time.perf_counter() - t0
    mesh.meta.update(
        {
            "mesher_version": MESHER_VERSION,
            "gmsh_version": gmsh_version,
            "timings_s": timings,
            "n_nodes": mesh.n_nodes,
            "n_elements": mesh.n_elements,
            "front_zone_radius_mm": zones,
        }
    )
    if paths:
        mesh.meta["crack_paths"] = {
            str(i): {
                "n_fronts": p.n_fronts,
                "depth_mm": p.depth_mm(),
                "fit_residual_mm": p.fit_residual_mm,
            }
            for i, p in paths.items()
        }
    _stage(progress, f"{mesh.n_nodes} nodes, {mesh.n_elements} tetrahedra", t0)
    return mesh


def analytic_cage_volume_mm3(cage: CageGeometry) -> float:
    """Exact volume (mm^3) of the uncracked cage: annulus minus the pockets.

    Annulus: pi (ro^2 - ri^2) W. A radial-wall pocket is the sector of angle
    2*alpha (alpha = ``pocket_half_angle()``) of the annulus over the length L:
    alpha (ro^2 - ri^2) L. A parallel-wall pocket of half-width h is the part
    of the annulus with |y'| < h, x' > 0 in the pocket frame; with
    S(R) = h sqrt(R^2 - h^2) + R^2 asin(h/R) (area of the half disc R inside the strip)
    it removes (S(ro) - S(ri)) L.
    """
    ro, ri = cage.outer_diameter_mm / 2, cage.inner_diameter_mm / 2
    annulus = math.pi * (ro**2 - ri**2) * cage.width_mm
    if not cage.n_pockets:
        return annulus
    L = cage.pocket_length_mm
    if cage.pocket_walls == "radial":
        pocket = cage.pocket_half_angle() * (ro**2 - ri**2) * L
    else:
        h = cage.pocket_width_mm / 2
        S = lambda R: h * math.sqrt(R * R - h * h) + R * R * math.asin(h / R)  # noqa: E731
        pocket = (S(ro) - S(ri)) * L
    return annulus - cage.n_pockets * pocket
