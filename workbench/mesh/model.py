"""The mesh object every later stage consumes.

A ``Mesh`` is linear tetrahedra in SI units (metres) with named node sets,
named boundary-facet sets and the crack fronts as ordered polylines with a
local frame at each station. It saves to / loads from an NPZ file written
atomically and read with ``allow_pickle=False`` (plus a JSON metadata entry),
so a mesh from someone else never runs code.

Naming conventions of the sets (the cage mesher creates them):
    "guide"                    cage bore (centring surface on the inner-ring rib)
    "outer"                    cage outer cylinder
    "end_minus", "end_plus"    axial end faces (z < 0, z > 0)
    "pocket_{j}_wall_minus"    pocket j circumferential wall on the -theta side (roller contact)
    "pocket_{j}_wall_plus"     pocket j circumferential wall on the +theta side (roller contact)
    "pocket_{j}_end_minus"     pocket j axial end face on the -z side
    "pocket_{j}_end_plus"      pocket j axial end face on the +z side
    "crack_{i}_face_plus"      sharp crack i, face on the +normal side
    "crack_{i}_face_minus"     sharp crack i, face on the -normal side
    "crack_{i}_root"           slot i, the notch-root surface (semicircular end)
    "crack_{i}_faces"          slot i, both flanks
Node sets exist for every facet set (the nodes of its facets) and for
"crack_{i}_front" (the ordered front nodes, also in ``crack_fronts[i].nodes``).
"""

from __future__ import annotations

import json
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from workbench.errors import CacheError

MESH_FORMAT_VERSION = 1


@dataclass
class CrackFront:
    """Ordered crack-front polyline with a local frame at every station.

    ``e1`` points ahead of the crack in its plane, perpendicular to the front
    (propagation direction); ``e2`` is the crack-plane normal (from the minus
    face to the plus face); ``e3 = e1 x e2`` is the tangent along the front.
    Displacement jumps in (e1, e2, e3) are sliding (mode II), opening (mode I)
    and tearing (mode III).
    """

    nodes: np.ndarray  # (s,) int node indices, ordered along the front
    points: np.ndarray  # (s, 3) coordinates (m)
    e1: np.ndarray  # (s, 3)
    e2: np.ndarray  # (s, 3)
    e3: np.ndarray  # (s, 3)
    sharp: bool = True  # False for a slot (the "front" is the notch-root line)
    width: float = 0.0  # slot width (m), 0 for a sharp crack

    def local_frame(self) -> np.ndarray:
        """(s, 3, 3): rows are e1, e2, e3 at each station (global -> local rotation)."""
        return np.stack([self.e1, self.e2, self.e3], axis=1)


@dataclass
class Mesh:
    points: np.ndarray  # (n, 3) float64, metres
    tets: np.ndarray  # (m, 4) int64, positively oriented
    node_sets: dict[str, np.ndarray] = field(default_factory=dict)
    facet_sets: dict[str, np.ndarray] = field(default_factory=dict)  # name -> (k, 3) node indices
    crack_fronts: list[CrackFront] = field(default_factory=list)
    meta: dict = field(default_factory=dict)  # JSON-able: hash, config, timings, versions

    @property
    def n_nodes(self) -> int:
        return int(self.points.shape[0])

    @property
    def n_elements(self) -> int:
        return int(self.tets.shape[0])

    def element_volumes(self) -> np.ndarray:
        p = self.points[self.tets]
        d = np.einsum("ij,ij->i", np.cross(p[:, 1] - p[:, 0], p[:, 2] - p[:, 0]), p[:, 3] - p[:, 0])
        return d / 6.0

    def volume(self) -> float:
        return float(self.element_volumes().sum())

    def to_skfem(self):
        """The same mesh as a ``skfem.MeshTet`` (node order preserved)."""
        from skfem import MeshTet

        return MeshTet(np.ascontiguousarray(self.points.T), np.ascontiguousarray(self.tets.T))

    def nodes(self, name: str) -> np.ndarray:
        try:
            return self.node_sets[name]
        except KeyError:
            raise KeyError(
                f"mesh has no node set {name!r}; known: {sorted(self.node_sets)}"
            ) from None

    def facets(self, name: str) -> np.ndarray:
        try:
            return self.facet_sets[name]
        except KeyError:
            raise KeyError(
                f"mesh has no facet set {name!r}; known: {sorted(self.facet_sets)}"
            ) from None

    # ---------------------------------------------------------------- I/O
    def save(self, path: str | Path) -> Path:
        """Write atomically as NPZ (no pickles)."""
        import io

        from workbench.storage import atomic_write_bytes

        arrays: dict[str, np.ndarray] = {"points": self.points, "tets": self.tets}
        for k, v in self.node_sets.items():
            arrays[f"nodeset::{k}"] = np.asarray(v, dtype=np.int64)
        for k, v in self.facet_sets.items():
            arrays[f"facetset::{k}"] = np.asarray(v, dtype=np.int64).reshape(-1, 3)
        for i, cf in enumerate(self.crack_fronts):
            for attr in ("nodes", "points", "e1", "e2", "e3"):
                arrays[f"front{i}::{attr}"] = getattr(cf, attr)
        header = {
            "format_version": MESH_FORMAT_VERSION,
            "meta": self.meta,
            "fronts": [{"sharp": cf.sharp, "width": cf.width} for cf in self.crack_fronts],
        }
        arrays["header_json"] = np.frombuffer(json.dumps(header).encode(), dtype=np.uint8)
        buf = io.BytesIO()
        np.savez_compressed(buf, **arrays)
        path = Path(path)
        atomic_write_bytes(path, buf.getvalue())
        return path

    @classmethod
    def load(cls, path: str | Path) -> Mesh:
        """Read a mesh saved by ``save``; raise ``CacheError`` if it is corrupt."""
        path = Path(path)
        try:
            with np.load(path, allow_pickle=False) as z:
                data = {k: z[k] for k in z.files}
            header = json.loads(bytes(data.pop("header_json")).decode())
            if header.get("format_version") != MESH_FORMAT_VERSION:
                raise CacheError(
                    f"{path}: mesh format {header.get('format_version')} != {MESH_FORMAT_VERSION}"
                )
            points = data.pop("points").astype(np.float64)
            tets = data.pop("tets").astype(np.int64)
            node_sets, facet_sets, fronts = {}, {}, {}
            for k, v in data.items():
                kind, name = k.split("::", 1)
                if kind == "nodeset":
                    node_sets[name] = v
                elif kind == "facetset":
                    facet_sets[name] = v
                elif kind.startswith("front"):
                    fronts.setdefault(int(kind[5:]), {})[name] = v
            crack_fronts = [CrackFront(**fronts[i], **header["fronts"][i]) for i in sorted(fronts)]
            if tets.size and (tets.min() < 0 or tets.max() >= len(points)):
                raise CacheError(f"{path}: element connectivity refers to missing nodes")
        except CacheError:
            raise
        except (
            OSError,
            ValueError,
            KeyError,
            zipfile.BadZipFile,
            json.JSONDecodeError,
            EOFError,
        ) as err:
            raise CacheError(
                f"{path}: corrupt or unreadable mesh file ({type(err).__name__}: {err})"
            ) from err
        return cls(points, tets, node_sets, facet_sets, crack_fronts, header.get("meta", {}))
