"""Static influence coefficients of the crack-root stress (root stress per unit interface load).

For a reduced cage in the mode-acceleration form (``contracts.ReducedCageLike``), the static
root stress of a (self-equilibrated or inertia-relieved) interface load f is the
full elastic static solution

    sigma = Psi q_s + S_res f,     q_s,k = (phi_k(iface) . f) / omega_k^2

(every elastic mode responds quasi-statically; the dropped ones are in S_res;
Craig & Kurdila 2006, sec. 14.5). Dividing by |f| gives an influence coefficient
(Pa/N): how strongly a pocket or guide load reaches the crack root, independent of
the dynamics. Ratios of these between crack cases tell whether a case-to-case
stress ratio is already in the statics.
"""

from __future__ import annotations

import math

import numpy as np

from workbench.errors import ConfigError
from workbench.fe.stress import von_mises
from workbench.mesh import names as setnames


def static_root_stress(reduced, interface_forces: np.ndarray) -> np.ndarray:
    """(k, 6) Pa: static root stress of interface forces (r, 3) N (cage frame)."""
    f = np.asarray(interface_forces, dtype=float)
    r = len(reduced.interface_names)
    if f.shape != (r, 3):
        raise ConfigError("interface_forces", f.shape, f"({r}, 3) newtons at the interface nodes")
    q_s = np.einsum("rcn,rc->n", np.asarray(reduced.interface_modes), f) / np.asarray(
        reduced.modal_stiffness
    )
    return np.asarray(reduced.root_stress(q_s, f, 0.0))


def unit_load(reduced, name: str, direction: np.ndarray) -> np.ndarray:
    """(r, 3) forces: 1 N at interface ``name`` along ``direction`` (normalised)."""
    names = list(reduced.interface_names)
    if name not in names:
        raise ConfigError(
            "interface", name, f"one of the {len(names)} interfaces, e.g. {names[:2]}"
        )
    d = np.asarray(direction, dtype=float)
    f = np.zeros((len(names), 3))
    f[names.index(name)] = d / np.linalg.norm(d)
    return f


def tangential(position: np.ndarray) -> np.ndarray:
    """Unit circumferential direction (-sin t, cos t, 0) at a point of angle t = atan2(y, x)."""
    t = math.atan2(position[1], position[0])
    return np.array([-math.sin(t), math.cos(t), 0.0])


def radial(position: np.ndarray) -> np.ndarray:
    t = math.atan2(position[1], position[0])
    return np.array([math.cos(t), math.sin(t), 0.0])


def root_measures(reduced, sigma: np.ndarray) -> dict[str, float]:
    """Max over the root elements of von Mises, and the opening stress n.sigma.n of largest |.|
    (signed) with the reduced cage's crack normal (Pa)."""
    vm = float(np.max(von_mises(sigma)))
    n = np.asarray(reduced.crack_normal, dtype=float)
    if not np.any(n):
        return {"von_mises": vm, "opening": math.nan}
    s = sigma
    nsn = (
        s[:, 0] * n[0] ** 2
        + s[:, 1] * n[1] ** 2
        + s[:, 2] * n[2] ** 2
        + 2 * (s[:, 3] * n[1] * n[2] + s[:, 4] * n[0] * n[2] + s[:, 5] * n[0] * n[1])
    )
    i = int(np.argmax(np.abs(nsn)))
    return {"von_mises": vm, "opening": float(nsn[i])}


def pocket_and_guide_influence(reduced, pocket: int) -> dict[str, dict[str, float]]:
    """Influence coefficients (Pa/N) at the crack root of: a unit circumferential push on each
    wall of pocket ``pocket`` (outward, as a roller loads it), and a unit radial force on the
    guide patch nearest that pocket; plus the centrifugal root stress per (rad/s)^2 when known."""
    names = list(reduced.interface_names)
    pos = np.asarray(reduced.interface_positions, dtype=float)
    out = {}
    for side, sign in (("minus", -1.0), ("plus", 1.0)):
        name = setnames.pocket_wall(pocket, side)
        j = names.index(name)
        out[f"pocket_wall_{side}"] = root_measures(
            reduced,
            static_root_stress(reduced, unit_load(reduced, name, sign * tangential(pos[j]))),
        )
    guides = [int(k) for k in np.ravel(reduced.guide_patch_index)]
    if guides:
        wall = pos[names.index(setnames.pocket_wall(pocket, "minus"))]
        wall2 = pos[names.index(setnames.pocket_wall(pocket, "plus"))]
        p_angle = math.atan2(wall[1] + wall2[1], wall[0] + wall2[0])  # the pocket centre
        ang = np.array([math.atan2(pos[k][1], pos[k][0]) for k in guides])
        k = guides[int(np.argmin(np.abs(np.angle(np.exp(1j * (ang - p_angle))))))]
        out["guide_radial"] = root_measures(
            reduced, static_root_stress(reduced, unit_load(reduced, names[k], radial(pos[k])))
        )
    cf = reduced.root_stress_centrifugal  # None: not known (contracts.ReducedCageLike)
    if cf is not None:
        out["centrifugal_per_omega2"] = root_measures(reduced, np.asarray(cf, dtype=float))
    return out
