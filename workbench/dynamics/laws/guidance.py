"""Cage guidance by the inner-ring land: short-bearing (Ocvirk) hydrodynamic film.

The cage bore and the inner-ring guide land are treated as a short journal
bearing (Yang et al. 2025, section 2.2.3, after their ref. [30]). With the
guided member (cage) displaced by e = eps*C from the guide centre in the
direction e_r, and e_t = z x e_r, the pi-film (half-Sommerfeld) short-bearing
force ON THE GUIDED MEMBER is, with P = eta R L^3 / (2 C^2):

    F_r = -P [ 2 eps^2 |w| / (1-eps^2)^2 + pi (1 + 2 eps^2) eps_dot / (1-eps^2)^(5/2) ]
    F_t =  P [ pi eps w / (2 (1-eps^2)^(3/2)) + 4 sign(w) eps eps_dot / (1-eps^2)^2 ]

with w = omega_guide + omega_member - 2 psi_dot (sum of the surface angular
speeds minus twice the whirl speed) and eps_dot = de/dt / C. For a steady
eccentricity these are the paper's equations
    F_cz = eta u L^3 eps^2 / (C^2 (1-eps^2)^2)   (the paper's text lost the L^3),
    F_cy = pi eta u L^3 eps / (4 C^2 (1-eps^2)^(3/2)),
with u = R w, i.e. u is the SUM of the two surface speeds (twice the mean
entrainment speed). Sources: Ocvirk, NACA TN 2808 (1952); Childs,
Turbomachinery Rotordynamics, Wiley 1993, ch. 3 (short-bearing forces with
whirl and squeeze); the cavitated half of the film is fixed by the rotation
(the usual pi-film approximation: with eps_dot < 0 the squeeze term can pull).

Film closure (``dynamics.guide_contact``): for eps >= eps_max the hydrodynamic part is
frozen at eps_max and a contact force -Q e_r acts at the thinnest film, so the force
stays finite and continuous as the film closes.
* "hertz": eps_max = 1 - Lambda_min sigma / C (``film_limit_eps``), where the film
  parameter Lambda = h_min / sigma, sigma = sqrt(Rq_1^2 + Rq_2^2), falls to the
  full-film limit (Lambda_min = 3: Hamrock, Schmid & Jacobson, Fundamentals of Machine
  Elements, 2004, sec. 8.7; Patir & Cheng, ASME J. Lubr. Technol. 100 (1978) 12).
  Deeper, Q = K delta^(10/9) (``land_contact_force``): the bore on each land is a line
  contact of the land width, with Palmgren's stiffness (Harris & Kotzalas 2007, eq. 6.54)
  scaled to E*(brass, steel) as the pocket contact (``laws.contact``); the asperity
  layer Lambda_min sigma is taken into the approach (delta counts from h = h_lim, not
  from h = 0: a stiffer contact by at most that layer, 2.5 um by default). The bore
  slides on the land at R (omega_land - omega_cage): Coulomb friction mu Q
  (``land_contact_friction``) acts on the cage at the contact point.
* "penalty": eps_max given, Q = k_c (e - eps_max C), no friction (the former closure).

SI units: e, C, R, L in m; eta in Pa s; angular speeds in rad/s; forces in N.
"""

from __future__ import annotations

import math

import numpy as np

from workbench.dynamics.laws._jit import njit


def short_bearing_guide(
    ecc,
    ecc_dot,
    omega_eff,
    eta: float,
    L: float,
    C: float,
    R: float,
    eps_max: float = 0.95,
    k_contact: float = 0.0,
):
    """Short-bearing force on the guided member in polar components (F_r, F_t) [N].

    ecc = e [m] (>= 0), ecc_dot = de/dt [m/s], omega_eff = omega_guide +
    omega_member - 2 psi_dot [rad/s]; eta [Pa s], land width L, radial
    clearance C and radius R [m]; k_contact [N/m] the closed-film penalty.
    F_r < 0 is restoring. See the module
    docstring for the equations and sources. Written with analytic operations
    only so that complex-step differentiation is exact (branches on the real part).
    """
    ecc = np.asarray(ecc)
    ecc_dot = np.asarray(ecc_dot)
    omega_eff = np.asarray(omega_eff)
    eps = ecc / C
    eps_dot = ecc_dot / C
    closed = np.real(eps) > eps_max
    eps_h = np.where(closed, eps_max, eps)
    sgn = np.where(np.real(omega_eff) >= 0.0, 1.0, -1.0)
    w_abs = omega_eff * sgn
    P = eta * R * L**3 / (2.0 * C**2)
    s = 1.0 - eps_h**2
    F_r = -P * (2.0 * eps_h**2 * w_abs / s**2 + np.pi * (1.0 + 2.0 * eps_h**2) * eps_dot / s**2.5)
    F_t = P * (np.pi * eps_h * omega_eff / (2.0 * s**1.5) + 4.0 * sgn * eps_h * eps_dot / s**2)
    if k_contact:
        pen = np.where(closed, ecc - eps_max * C, 0.0)
        F_r = F_r - k_contact * pen
    return F_r, F_t


def film_limit_eps(clearance: float, rq_1: float, rq_2: float, film_parameter: float) -> float:
    """Eccentricity ratio at which the full film ends: eps_max = 1 - Lambda sigma / C.

    The minimum film thickness of the journal is h_min = C (1 - eps); asperities begin to
    carry load when h_min = Lambda sigma with sigma = sqrt(Rq_1^2 + Rq_2^2) the composite
    roughness (Hamrock, Schmid & Jacobson 2004, sec. 8.7). clearance C, Rq_1, Rq_2 [m];
    film_parameter Lambda [-]. Raises ValueError when the limit leaves no film (h_lim >= C).
    """
    h_lim = film_parameter * math.hypot(rq_1, rq_2)
    if not h_lim < clearance:
        raise ValueError(
            f"minimum film thickness {h_lim * 1e6:.3g} um (Lambda x composite roughness) is not "
            f"below the guide clearance {clearance * 1e6:.3g} um"
        )
    return 1.0 - h_lim / clearance


@njit
def land_contact_force(pen, pen_dot, K, exponent, c, ramp):
    """Normal force [N] of the cage bore on its land, >= 0: K pen^n plus ramped damping.

    pen = e - eps_max C [m] (> 0 when the film has closed), pen_dot = de/dt [m/s]; K [N/m^n],
    n = 10/9 (Hertz line contact, "hertz") or 1 ("penalty"); c [N s/m] ramped in over the
    first ``ramp`` m of approach (``contact.linear_ramp_damping``). Zero for pen <= 0.
    """
    if pen <= 0.0:
        return 0.0
    Q = K * pen**exponent
    if c != 0.0:
        Q += c * min(1.0, pen / ramp) * pen_dot
    return max(Q, 0.0)


@njit
def land_contact_friction(Q, mu, omega_land, omega_cage, radius, v_reg):
    """Tangential friction [N] on the cage at its contact with the land, along +e_theta there.

    The land surface moves at radius * omega_land, the bore at radius * omega_cage; the
    friction on the cage follows the land's relative motion: F = mu Q tanh(v / v_reg),
    v = radius (omega_land - omega_cage) (a regularised Coulomb law; v_reg [m/s] the
    regularisation speed, the stepped law's v_s). Positive F accelerates the cage.
    """
    if Q == 0.0 or mu == 0.0:
        return 0.0
    return mu * Q * math.tanh(radius * (omega_land - omega_cage) / v_reg)


# ---------------------------------------------------------------- the film on the flexible cage
# Quadrature points of the active (pressurised) half-film for the patch distribution.
FILM_SAMPLES = 96
# cos and sin of the sample angles (m + 1/2) pi / FILM_SAMPLES of the half (0, pi); the half
# (-pi, 0) is their negatives
_FILM_COS = np.cos((np.arange(FILM_SAMPLES) + 0.5) * math.pi / FILM_SAMPLES)
_FILM_SIN = np.sin((np.arange(FILM_SAMPLES) + 0.5) * math.pi / FILM_SAMPLES)


@njit
def short_bearing_angular_pressure(theta, eps, eps_dot, omega_eff):
    """Angular shape g(theta) of the axially integrated short-bearing pressure.

    Reynolds' equation without circumferential pressure flow (Ocvirk, NACA TN 2808, 1952),
    film h = C (1 + eps cos theta), theta from the thickest point (the direction of the
    member's eccentricity), surface speed sum R omega_eff, squeeze eps_dot:

        p(theta, z) = 3 eta / C^2 (L^2/4 - z^2) (omega_eff eps sin theta - 2 eps_dot cos theta)
                      / (1 + eps cos theta)^3,

    so the force per unit angle on the member is  P g(theta)  along the outward normal of its
    bore, with P = eta R L^3 / (2 C^2) and

        g(theta) = (omega_eff eps sin theta - 2 eps_dot cos theta) / (1 + eps cos theta)^3.

    Integrated over the active half (0, pi) (omega_eff >= 0) or (-pi, 0), g gives exactly the
    closed-form forces of ``short_bearing_guide`` (the same pi-film).
    """
    return (omega_eff * eps * math.sin(theta) - 2.0 * eps_dot * math.cos(theta)) / (
        1.0 + eps * math.cos(theta)
    ) ** 3


@njit
def share_to_patches(alpha, fx, fy, patch_angles, out):
    """Add the force (fx, fy) acting at the bore angle alpha (cage frame) to the two patches
    whose centres bracket alpha, in proportion to the angular distance (linear hat functions
    on the sorted patch angles: consistent lumping, continuous as the load moves)."""
    G = patch_angles.size
    two_pi = 2.0 * math.pi
    if G == 1:
        out[0, 0] += fx
        out[0, 1] += fy
        return
    a = (alpha - patch_angles[0]) % two_pi
    k = G - 1
    for i in range(G - 1):
        if a < (patch_angles[i + 1] - patch_angles[0]):
            k = i
            break
    lo = patch_angles[k] - patch_angles[0]
    hi = patch_angles[k + 1] - patch_angles[0] if k < G - 1 else two_pi
    w = (a - lo) / (hi - lo)
    k2 = (k + 1) % G
    out[k, 0] += (1.0 - w) * fx
    out[k, 1] += (1.0 - w) * fy
    out[k2, 0] += w * fx
    out[k2, 1] += w * fy


@njit
def guide_patch_forces(
    Fx, Fy, psi, eps_h, eps_dot, omega_eff, P, closed_r, theta_cage, patch_angles, out
):
    """Distribute the guide film's force on the cage over the bore patches (cage frame) [N].

    Fx, Fy: the total film force on the cage (inertial frame, what the rigid body feels:
    ``short_bearing_guide`` for all lands plus the closure penalty); psi: direction of the
    cage centre's eccentricity from the land centre (inertial); eps_h, eps_dot, omega_eff,
    P = n_lands eta R L^3/(2 C^2): the film's parameters; closed_r: the radial closure force
    (penalty and its damping, <= 0), which acts at the closure point (the thinnest film,
    angle psi + pi); theta_cage: cage frame angle; patch_angles: (G,) sorted centre angles
    of the bore patches in the cage frame; out: (G, 2) patch forces in the cage frame.

    The pressure P g(theta) (``short_bearing_angular_pressure``) is sampled at FILM_SAMPLES
    midpoints of the active half and each sample's force P g dtheta e(psi + theta) is shared
    by the two patches that bracket it. The sampled resultant differs from the closed form
    by the quadrature error only; that residual is spread in proportion to the patch loads,
    so that the patch forces sum exactly to (Fx, Fy): the modal load and the rigid-body load
    are the same film. The samples' cos and sin come from a table and their bore angles
    increase by a constant step, so the bracketing patch is found by walking forward (no
    transcendental function and no search inside the loop; ``share_to_patches``'s hats).
    """
    G = patch_angles.size
    for k in range(G):
        out[k, 0] = 0.0
        out[k, 1] = 0.0
    ct, st = math.cos(theta_cage), math.sin(theta_cage)
    # the active half starts at 0 (omega_eff >= 0) or -pi: cos, sin of theta from the table
    sign = 1.0 if omega_eff >= 0.0 else -1.0
    start = 0.0 if omega_eff >= 0.0 else -math.pi
    d = math.pi / FILM_SAMPLES
    sx = 0.0
    sy = 0.0
    if P != 0.0:
        cp, sp = math.cos(psi), math.sin(psi)
        two_pi = 2.0 * math.pi
        pa0 = patch_angles[0]
        # bore angle of the samples in the cage frame, from the first patch, increasing by d
        rel0 = (psi + start + 0.5 * d - theta_cage - pa0) % two_pi
        k = 0
        lo = 0.0
        hi = patch_angles[1] - pa0 if G > 1 else two_pi
        while rel0 >= hi and k < G - 1:
            k += 1
            lo = hi
            hi = patch_angles[k + 1] - pa0 if k < G - 1 else two_pi
        wrapped = False
        for m in range(FILM_SAMPLES):
            cth, sth = sign * _FILM_COS[m], sign * _FILM_SIN[m]
            f = P * d * (omega_eff * eps_h * sth - 2.0 * eps_dot * cth) / (1.0 + eps_h * cth) ** 3
            fx, fy = f * (cp * cth - sp * sth), f * (sp * cth + cp * sth)
            sx += fx
            sy += fy
            # to the cage frame, shared by the two patches that bracket the sample
            fbx, fby = ct * fx + st * fy, -st * fx + ct * fy
            if G == 1:
                out[0, 0] += fbx
                out[0, 1] += fby
                continue
            r = rel0 + m * d
            if r >= two_pi:
                r -= two_pi
                if not wrapped:
                    wrapped = True
                    k, lo, hi = 0, 0.0, patch_angles[1] - pa0
            while r >= hi and k < G - 1:
                k += 1
                lo = hi
                hi = patch_angles[k + 1] - pa0 if k < G - 1 else two_pi
            w = (r - lo) / (hi - lo)
            k2 = k + 1 if k < G - 1 else 0
            out[k, 0] += (1.0 - w) * fbx
            out[k, 1] += (1.0 - w) * fby
            out[k2, 0] += w * fbx
            out[k2, 1] += w * fby
    if closed_r != 0.0:
        a = psi + math.pi
        fx, fy = -closed_r * math.cos(a), -closed_r * math.sin(a)
        sx += fx
        sy += fy
        share_to_patches(a - theta_cage, ct * fx + st * fy, -st * fx + ct * fy, patch_angles, out)
    # residual of the quadrature, in proportion to |patch load|
    rx, ry = Fx - sx, Fy - sy
    if rx == 0.0 and ry == 0.0:
        return
    rbx, rby = ct * rx + st * ry, -st * rx + ct * ry
    total = 0.0
    for k in range(G):
        total += math.hypot(out[k, 0], out[k, 1])
    if total == 0.0:
        share_to_patches(psi + math.pi - theta_cage, rbx, rby, patch_angles, out)
        return
    for k in range(G):
        w = math.hypot(out[k, 0], out[k, 1]) / total
        out[k, 0] += w * rbx
        out[k, 1] += w * rby
