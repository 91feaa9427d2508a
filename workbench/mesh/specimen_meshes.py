"""gmsh builders of the fracture verification specimens (cracked boxes).

Every specimen is a box with a planar crack surface embedded by
``occ.fragment`` and opened by gmsh's Crack plugin, the same machinery as the
cracked cage: the plugin duplicates the nodes of the crack surface, the curves
of the crack boundary that lie on a free surface of the box (an edge crack's
mouth, a through crack's ends on the plate faces) are named as its open
boundary, and the remaining boundary curves, the crack front, stay sealed.
The front is refined with a Distance/Threshold field.

Builders take lengths in mm (the gmsh model is in mm, read back through
``gmsh_tools.mesh_from_gmsh(scale=1e-3)``). The result is a
``workbench.mesh.model.Mesh`` (metres) with the standard sets:

    "crack_{i}_face_plus" / "crack_{i}_face_minus"  (facets and nodes)
    "crack_{i}_front"                               (ordered front nodes)
    "x_min", "x_max", "y_min", "y_max", "z_min", "z_max"  box faces (facets, nodes)
    "pin_xyz", "pin_yz", "pin_y" (one node each)     a statically determinate
        3-2-1 support: with self-equilibrated loads its reactions vanish, so it
        removes the rigid-body modes without disturbing the solution.

Crack fronts carry the local frame of ``CrackFront`` (e1 ahead of the crack,
e2 the crack normal from the minus to the plus face, e3 = e1 x e2).

Specimen coordinates: the load acts along y (the crack plane is y = 0 for the
edge, SENT, surface and penny cracks), x runs across the plate width, z
through its thickness.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from workbench.errors import ConfigError, MeshError
from workbench.mesh import names
from workbench.mesh.model import CrackFront, Mesh


@dataclass
class MeshSizes:
    """Element sizes of a specimen mesh (mm, the units of the gmsh model).

    tip:    element size at the crack front.
    far:    element size far from the crack.
    radius: radius of the tube around the front meshed at ``tip``; the size
            grows linearly to ``far`` at ``5 * radius`` (Distance/Threshold field).
    """

    tip: float
    far: float
    radius: float

    def validate(self, prefix: str = "mesh") -> None:
        for name in ("tip", "far", "radius"):
            v = getattr(self, name)
            if not (math.isfinite(v) and v > 0):
                raise ConfigError(f"{prefix}.{name}", v, "must be a positive length")
        if self.tip > self.far:
            raise ConfigError(f"{prefix}.tip", self.tip, f"must not exceed far = {self.far}")


# --------------------------------------------------------------------- helpers
def _on_box_face(bbox, box, tol) -> str | None:
    """Name of the box face ("x_min", ...) an entity with bounding box ``bbox`` lies on."""
    lo, hi = np.asarray(bbox[:3]), np.asarray(bbox[3:])
    for k, axis in enumerate("xyz"):
        for side, val in (("min", box[0][k]), ("max", box[1][k])):
            if abs(lo[k] - val) < tol and abs(hi[k] - val) < tol:
                return f"{axis}_{side}"
    return None


@dataclass
class FrontSpec:
    """How to find and orient one crack front of a specimen (model units: mm).

    select(center) -> bool picks the front curves by their centre of mass;
    order(points) -> keys sorts the stations along the front; normal is the
    crack-plane normal (e2, from the minus to the plus face); ahead(points) is
    a direction ahead of the crack at each station (sign of e1).
    """

    select: Callable[[np.ndarray], bool]
    order: Callable[[np.ndarray], np.ndarray]
    normal: np.ndarray
    ahead: Callable[[np.ndarray], np.ndarray]


def _build_cracked_box(
    name: str,
    box: tuple[tuple[float, float, float], tuple[float, float, float]],
    make_crack: Callable,
    fronts: list[FrontSpec],
    sizes: MeshSizes,
    algorithm: str = "delaunay",
) -> Mesh:
    """Mesh a box (mm) with one planar crack surface, open it, return a ``Mesh`` in metres.

    make_crack(gmsh) adds the crack surface(s) to the OCC kernel and returns
    their tags. Crack-boundary curves lying on a box face are the plugin's open
    boundary; the others are the front(s), split among ``fronts``. The faces of
    all fronts are named from front 0's normal: "crack_0_face_plus" /
    "crack_0_face_minus"; a front i > 0 whose normal is opposite gets the two
    sets swapped, so that each front's e2 points from its minus to its plus face.
    """
    from workbench.mesh.gmsh_tools import (
        apply_crack_plugin,
        front_frames,
        gmsh_failure,
        gmsh_session,
        mesh_from_gmsh,
        mesh_quiet_options,
        name_crack_faces,
        refine_near,
        use_background_fields,
    )

    sizes.validate()
    (x0, y0, z0), (x1, y1, z1) = box
    tol = 1e-3 * min(x1 - x0, y1 - y0, z1 - z0)  # OCC bounding boxes are padded by ~1e-7
    with gmsh_session(name=name) as gmsh:
        occ = gmsh.model.occ
        vol = occ.addBox(x0, y0, z0, x1 - x0, y1 - y0, z1 - z0)
        crack = make_crack(gmsh)
        _, fmap = occ.fragment([(3, vol)], [(2, s) for s in crack])
        occ.synchronize()
        vols = [t for d, t in fmap[0] if d == 3]
        crack_surfs = sorted({t for m in fmap[1:] for d, t in m if d == 2})
        if len(vols) != 1 or not crack_surfs:
            raise MeshError(
                f"{name}: fragment gave volumes {vols} and crack surfaces {crack_surfs}"
            )
        curves = gmsh.model.getBoundary(
            [(2, s) for s in crack_surfs], combined=True, oriented=False
        )
        front_curves: list[list[int]] = [[] for _ in fronts]
        open_curves = []
        for _, c in curves:
            c = abs(c)
            if _on_box_face(gmsh.model.getBoundingBox(1, c), box, tol) is not None:
                open_curves.append(c)
                continue
            centre = np.asarray(occ.getCenterOfMass(1, c))
            hits = [i for i, f in enumerate(fronts) if f.select(centre)]
            if len(hits) != 1:
                raise MeshError(f"{name}: front curve {c} at {centre} matches fronts {hits}")
            front_curves[hits[0]].append(c)
        if not all(front_curves):
            raise MeshError(f"{name}: no front curve found for some front: {front_curves}")
        gmsh.model.addPhysicalGroup(3, vols, name="solid")
        crack_group = gmsh.model.addPhysicalGroup(2, crack_surfs, name="_crack")
        open_group = (
            gmsh.model.addPhysicalGroup(1, open_curves, name="_crack_open") if open_curves else None
        )
        faces: dict[str, list[int]] = {}
        for _, s in gmsh.model.getEntities(2):
            if s in crack_surfs:
                continue
            where = _on_box_face(gmsh.model.getBoundingBox(2, s), box, tol)
            if where is None:
                raise MeshError(f"{name}: surface {s} is neither a box face nor the crack")
            faces.setdefault(where, []).append(s)
        for where, tags in faces.items():
            gmsh.model.addPhysicalGroup(2, tags, name=where)
        for i, cs in enumerate(front_curves):
            gmsh.model.addPhysicalGroup(1, cs, name=names.crack_front(i))

        all_front = [c for cs in front_curves for c in cs]
        thr = refine_near(
            sizes.tip, sizes.far, sizes.radius, 5.0 * sizes.radius, curves=all_front, sampling=400
        )
        use_background_fields([thr], sizes.far)
        mesh_quiet_options(sizes.far, algorithm=algorithm)
        try:
            gmsh.model.mesh.generate(3)
        except Exception as err:  # gmsh raises a bare Exception
            raise gmsh_failure(f"meshing the {name} specimen", err) from err
        plug = apply_crack_plugin(crack_group, open_group)
        name_crack_faces(plug, fronts[0].normal, "crack_0_face_plus", "crack_0_face_minus")
        mesh = mesh_from_gmsh(
            scale=1e-3,
            meta={
                "specimen": name,
                "sizes_mm": {"tip": sizes.tip, "far": sizes.far, "radius": sizes.radius},
            },
        )

    for i, f in enumerate(fronts):
        key = names.crack_front(i)
        nodes = mesh.node_sets[key]
        pts_mm = mesh.points[nodes] * 1e3
        order = np.argsort(f.order(pts_mm), kind="stable")
        nodes = nodes[order]
        pts = mesh.points[nodes]
        e1, e2, e3 = front_frames(pts, f.normal, f.ahead(pts * 1e3))
        mesh.node_sets[key] = nodes
        mesh.crack_fronts.append(
            CrackFront(nodes.copy(), pts.copy(), e1, e2, e3, sharp=True, width=0.0)
        )
        if i > 0:
            same = float(np.dot(f.normal, fronts[0].normal)) > 0
            a, b = ("plus", "minus") if same else ("minus", "plus")
            for kind, src in (("plus", a), ("minus", b)):
                mesh.facet_sets[names.crack_face(i, kind)] = mesh.facet_sets[
                    names.crack_face(0, src)
                ]
                mesh.node_sets[names.crack_face(i, kind)] = mesh.node_sets[names.crack_face(0, src)]
    _add_pins(mesh)
    return mesh


def _add_pins(mesh: Mesh) -> None:
    """3-2-1 statically determinate support at three box-corner nodes.

    pin_xyz at A fixes the translations; pin_yz at B (B - A along x) the
    rotations about y and z; pin_y at C (C - A along z) the rotation about x.
    With self-equilibrated loads the reactions of such a support vanish, so
    where the pins sit does not change the solution.
    """
    p = mesh.points
    lo, hi = p.min(0), p.max(0)
    targets = [lo, np.array([hi[0], lo[1], lo[2]]), np.array([lo[0], lo[1], hi[2]])]
    for name, t in zip(("pin_xyz", "pin_yz", "pin_y"), targets, strict=True):
        mesh.node_sets[name] = np.array([int(np.argmin(np.linalg.norm(p - t, axis=1)))])


def _along(axis: np.ndarray):
    return lambda pts: pts @ axis


# ------------------------------------------------------------------- specimens
# All builders take lengths in mm (the gmsh model is in mm) and return a Mesh in m.
def sent_mesh(
    width: float, height: float, thickness: float, crack_length: float, sizes: MeshSizes
) -> Mesh:
    """Single-edge-cracked plate: x in [0, W], y in [-H/2, H/2], z in [-B/2, B/2] (mm).

    The crack is the rectangle 0 <= x <= a, y = 0 through the whole thickness;
    its mouth (x = 0) and its ends on the faces z = +-B/2 are open, the front
    is the line x = a, e1 = +x, e2 = +y, e3 = +z. Load by tractions on
    "y_min" / "y_max".
    """
    W, H, B, a = width, height, thickness, crack_length
    if not 0 < a < W:
        raise ConfigError("crack_length", a, f"must lie in (0, W = {W}) mm")

    def crack(gmsh):
        occ = gmsh.model.occ
        pts = [
            occ.addPoint(0, 0, -B / 2),
            occ.addPoint(a, 0, -B / 2),
            occ.addPoint(a, 0, B / 2),
            occ.addPoint(0, 0, B / 2),
        ]
        lines = [occ.addLine(pts[k], pts[(k + 1) % 4]) for k in range(4)]
        return [occ.addPlaneSurface([occ.addCurveLoop(lines)])]

    ez = np.array([0.0, 0.0, 1.0])
    front = FrontSpec(
        lambda c: True, _along(ez), np.array([0.0, 1.0, 0.0]), lambda p: np.array([1.0, 0.0, 0.0])
    )
    return _build_cracked_box(
        "sent", ((0, -H / 2, -B / 2), (W, H / 2, B / 2)), crack, [front], sizes
    )


def center_crack_mesh(
    width: float,
    height: float,
    thickness: float,
    half_length: float,
    angle_deg: float,
    sizes: MeshSizes,
) -> Mesh:
    """Plate x in [-W/2, W/2], y in [-H/2, H/2], z in [-B/2, B/2] (mm), central through crack.

    The crack of length 2a runs along t = (cos beta, sin beta, 0): beta is the
    angle between the crack and the x axis, the plane normal to the y load
    (beta = 0: pure mode I). Front 0 is the tip at +a t, front 1 the tip at
    -a t. Front 0 has e1 = t, e2 = n = (-sin beta, cos beta, 0), e3 = +z;
    front 1 has e1 = -t, e2 = -n, e3 = +z: the 180-degree symmetry of the
    plate maps one tip's frame onto the other's, so both carry the same K.
    """
    W, H, B, a = width, height, thickness, half_length
    if not 0 < 2 * a * abs(math.cos(math.radians(angle_deg))) < W:
        raise ConfigError("half_length", a, f"the crack must fit in the plate width {W} mm")
    beta = math.radians(angle_deg)
    t = np.array([math.cos(beta), math.sin(beta), 0.0])
    n = np.array([-math.sin(beta), math.cos(beta), 0.0])

    def crack(gmsh):
        occ = gmsh.model.occ
        c = [(-a * t[0], -a * t[1]), (a * t[0], a * t[1])]
        pts = [
            occ.addPoint(c[0][0], c[0][1], -B / 2),
            occ.addPoint(c[1][0], c[1][1], -B / 2),
            occ.addPoint(c[1][0], c[1][1], B / 2),
            occ.addPoint(c[0][0], c[0][1], B / 2),
        ]
        lines = [occ.addLine(pts[k], pts[(k + 1) % 4]) for k in range(4)]
        return [occ.addPlaneSurface([occ.addCurveLoop(lines)])]

    ez = np.array([0.0, 0.0, 1.0])
    fronts = [
        FrontSpec(lambda c: c @ t > 0, _along(ez), n, lambda p: t),
        FrontSpec(lambda c: c @ t < 0, _along(ez), -n, lambda p: -t),
    ]
    return _build_cracked_box(
        "center_crack", ((-W / 2, -H / 2, -B / 2), (W / 2, H / 2, B / 2)), crack, fronts, sizes
    )


def penny_mesh(radius: float, block: float, sizes: MeshSizes) -> Mesh:
    """Cube of side ``block`` (mm) centred at the origin, circular crack of ``radius`` in y = 0.

    The front is the whole circle (sealed, no open boundary), ordered by the
    angle phi = atan2(z, x); e1 is radial outwards, e2 = +y.
    """
    a, L = radius, block
    if not 0 < 2 * a < L:
        raise ConfigError("radius", a, f"the crack must fit in the block (2a < {L} mm)")

    def crack(gmsh):
        occ = gmsh.model.occ
        d = occ.addDisk(0, 0, 0, a, a)
        occ.rotate([(2, d)], 0, 0, 0, 1, 0, 0, math.pi / 2)  # x-y plane -> x-z plane
        return [d]

    front = FrontSpec(
        lambda c: True,
        lambda p: np.arctan2(p[:, 2], p[:, 0]),
        np.array([0.0, 1.0, 0.0]),
        lambda p: p * np.array([1.0, 0.0, 1.0]),
    )
    return _build_cracked_box(
        "penny", ((-L / 2, -L / 2, -L / 2), (L / 2, L / 2, L / 2)), crack, [front], sizes
    )


def surface_crack_mesh(
    depth: float,
    half_length: float,
    thickness: float,
    width: float,
    height: float,
    sizes: MeshSizes,
) -> Mesh:
    """Plate x in [-W/2, W/2], y in [-H/2, H/2], z in [0, t] (mm), semi-elliptical surface crack.

    The crack lies in y = 0 and opens on the surface z = t: depth ``a`` along
    -z, half-length ``c`` along x (Newman & Raju 1981; parametric angle phi
    from the free surface: x = c cos(phi), z = t - a sin(phi)). Stations are
    ordered by increasing x: from the -x surface point through the deepest
    point (x = 0) to the +x surface point.
    """
    a, c, t, W, H = depth, half_length, thickness, width, height
    if not 0 < a < t:
        raise ConfigError("depth", a, f"must lie in (0, t = {t}) mm")
    if a > c:
        raise ConfigError("depth", a, f"must not exceed the half-length c = {c} mm (a/c <= 1)")
    if not 2 * c < W:
        raise ConfigError("half_length", c, f"the crack must fit in the plate width {W} mm")

    def crack(gmsh):
        occ = gmsh.model.occ
        d = occ.addDisk(0, 0, 0, c, a)  # x-y plane, radii c (x) and a (y)
        half = occ.addRectangle(-2 * c, -2 * a, 0, 4 * c, 2 * a)  # y <= 0
        out, _ = occ.intersect([(2, d)], [(2, half)])
        tags = [(2, s) for dim, s in out if dim == 2]
        occ.rotate(tags, 0, 0, 0, 1, 0, 0, math.pi / 2)  # y -> z: the half disk hangs below z = 0
        occ.translate(tags, 0, 0, t)
        return [s for _, s in tags]

    front = FrontSpec(
        lambda c_: True,
        lambda p: p[:, 0],
        np.array([0.0, 1.0, 0.0]),
        lambda p: (p - np.array([0.0, 0.0, t])) * np.array([1.0 / c**2, 0.0, 1.0 / a**2]),
    )
    return _build_cracked_box(
        "surface_crack", ((-W / 2, -H / 2, 0.0), (W / 2, H / 2, t)), crack, [front], sizes
    )


def planar_crack_mesh_from_front(
    front: np.ndarray, block: float, sizes: MeshSizes, name: str = "penny_grown"
) -> Mesh:
    """Cube of side ``block`` (mm) centred at the origin with a planar crack in y = 0 bounded by ``front``.

    ``front`` (k, 3) in mm: a closed polyline in the plane y = 0 (its y
    coordinates are ignored), e.g. a grown penny crack's front. The crack
    surface is the plane region inside a periodic B-spline through the points
    (gmsh ``occ.addBSpline`` with the first point repeated), so the regenerated
    front is smooth. Stations are ordered by the angle atan2(z, x); e1 points
    away from the centroid of the front, e2 = +y. For the crack-growth loop
    (``workbench.fracture.growth``).
    """
    pts = np.asarray(front, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != 3 or len(pts) < 8:
        raise ConfigError("front", getattr(pts, "shape", None), "need a (k >= 8, 3) polyline in mm")
    L = block
    centre = pts.mean(axis=0) * np.array([1.0, 0.0, 1.0])
    if np.abs(pts[:, [0, 2]]).max() >= L / 2:
        raise ConfigError(
            "front", float(np.abs(pts).max()), f"the crack must fit in the block {L} mm"
        )
    order = np.argsort(np.arctan2(pts[:, 2] - centre[2], pts[:, 0] - centre[0]))
    pts = pts[order]
    # drop points closer than a tenth of the mean spacing (a B-spline needs distinct points)
    seg = np.linalg.norm(np.diff(np.vstack([pts, pts[:1]]), axis=0), axis=1)
    pts = pts[seg > 0.1 * seg.mean()]

    def crack(gmsh):
        occ = gmsh.model.occ
        tags = [occ.addPoint(float(p[0]), 0.0, float(p[2])) for p in pts]
        curve = occ.addBSpline([*tags, tags[0]])
        return [occ.addPlaneSurface([occ.addCurveLoop([curve])])]

    front_spec = FrontSpec(
        lambda c: True,
        lambda p: np.arctan2(p[:, 2] - centre[2], p[:, 0] - centre[0]),
        np.array([0.0, 1.0, 0.0]),
        lambda p: (p - centre) * np.array([1.0, 0.0, 1.0]),
    )
    return _build_cracked_box(
        name, ((-L / 2, -L / 2, -L / 2), (L / 2, L / 2, L / 2)), crack, [front_spec], sizes
    )
