"""Case study: axisymmetric cone hopper with a stable conical rat hole (thesis chapter 6).

The rat hole is a cone coaxial with the hopper that starts at the outlet edge and widens
upward (half-angle ``0 < a_r < alpha``; a vertical hole, ``a_r = 0``, is a characteristic of the
march and cannot carry the free-surface condition). Its surface is traction-free, hence a
principal plane: the arcs meet it at right angles, the arc stress is the normal stress and
vanishes, ``sigma_theta' = T``, so ``sigma_R' = T / k`` there (docs/theory-insert.md I-6).
Cohesion is required: a cohesionless solid cannot stand at a free surface steeper than its
angle of repose.
"""
from __future__ import annotations

import math

import numpy as np

from .. import material as mat
from ..annular import rathole_family
from ..annular_arcs import LINE, line_radius
from ..geometry import turning_angle
from ..grid import (
    MIN_PIECE_STEPS,
    check_cost,
    check_normal_cells,
    courant_integral,
    split_integral,
)
from ..params import ANNULAR_GRID_PARAMS, select
from ..scene import Scene
from ..solvers.march import courant_numbers

NAME = "rathole3d"
TITLE = "3D (axisymmetric) cone hopper with a conical rat hole"
PARAMS = select(
    "phi_deg", "phi_w_deg", "rho_kg_m3", "surcharge_Pa", "J", "g", "state", "cohesion_Pa",
    "alpha_deg", "height_m", "outlet_half_width_m", "rathole_half_angle_deg",
    "rathole_top_diameter_m", "apex_cutoff",
    state={"description": "stress state of the stagnant annulus: active (after filling) only; "
                          "passive would put the stress along the free surface in tension",
           "default": "active", "choices": ("active",)},
    cohesion_Pa={"description": "cohesion c (required, > 0); T = c / tan(phi)", "default": None,
                 "lo_open": True},
    outlet_half_width_m={"description": "outlet radius (the rat hole starts at the outlet edge)",
                         "default": 0.2, "lo_open": True},
    apex_cutoff={"description": "stop at this fraction of the wall length above the outlet edge"},
) + ANNULAR_GRID_PARAMS


def rathole_half_angle(p) -> float:
    """Half-angle of the rat hole [rad] from ``rathole_half_angle_deg`` or
    ``rathole_top_diameter_m``."""
    a, dia = p["rathole_half_angle_deg"], p["rathole_top_diameter_m"]
    if a is not None:
        return math.radians(a)
    alpha = math.radians(p["alpha_deg"])
    b_o, H = p["outlet_half_width_m"], p["height_m"]
    x_o = b_o / math.tan(alpha)
    if not 2.0 * b_o < dia < 2.0 * H * math.tan(alpha):
        raise ValueError(
            f"rathole_top_diameter_m must lie between the outlet diameter {2 * b_o:.6g} m and the "
            f"top diameter of the hopper {2 * H * math.tan(alpha):.6g} m; got {dia}"
        )
    return math.atan((0.5 * dia - b_o) / (H - x_o))


def build_scene(p):
    """Scene of the rat-hole case from validated parameters (docs/theory-insert.md I-6)."""
    state = p["state"]
    J = p["J"] if p["J"] is not None else mat.material_ratio_mohr_coulomb(p["phi_deg"])
    k = mat.ratio_theta_to_R(J, state)
    beta = mat.contact_angle(p["phi_deg"], p["phi_w_deg"], state)
    T = mat.tensile_parameter(p["cohesion_Pa"], p["phi_deg"])
    alpha = math.radians(p["alpha_deg"])
    psi_w = turning_angle(alpha, beta, state)
    if psi_w < 0.0:
        raise ValueError(
            f"the rat-hole case needs concave-down arcs (alpha above beta_a); got alpha_deg="
            f"{p['alpha_deg']} and beta={math.degrees(beta):.4g} deg ({state} state)"
        )
    if not (math.sin(alpha) > 0.0 and math.isfinite(p["outlet_half_width_m"] / math.sin(alpha))):
        raise ValueError(
            f"the outlet's wall label outlet_half_width_m / sin(alpha) = "
            f"{p['outlet_half_width_m']} / sin({p['alpha_deg']!r} deg) would underflow to 0 or "
            "overflow in double precision: use a larger alpha_deg"
        )
    r_top = p["height_m"] / math.cos(alpha)
    r_o = p["outlet_half_width_m"] / math.sin(alpha)
    if r_o >= r_top:
        raise ValueError(
            f"outlet_half_width_m must be below the top radius {r_top * math.sin(alpha):.6g} m; "
            f"got {p['outlet_half_width_m']}"
        )
    r_end = r_o + p["apex_cutoff"] * (r_top - r_o)
    if not r_top - r_end > 1e-9 * r_top:
        raise ValueError(
            f"apex_cutoff={p['apex_cutoff']!r} leaves no wall between the top arc and the last arc "
            f"({r_top - r_end:.3g} m of wall): use apex_cutoff below "
            f"{1.0 - 1e-9 * r_top / (r_top - r_o):.10g}"
        )
    if not r_end - r_o > 1e-12 * r_o:  # the similar arcs about the outlet edge shrink to nothing
        raise ValueError(
            f"the last arc's wall length underflows: apex_cutoff={p['apex_cutoff']!r} puts it "
            f"within {r_end - r_o:.3g} m of the outlet edge (label {r_o:.6g} m); "
            f"use apex_cutoff >= "
            f"{1e-12 * r_o / (r_top - r_o):.3g}"
        )
    fam = rathole_family(
        alpha, psi_w, p["outlet_half_width_m"], rathole_half_angle(p), r_top, r_end
    )
    # faces of equal crossing time, steps that keep the corner's jump on a face (I-11)
    eta_faces = equal_time_faces(fam, k, r_top, p["n_cells"])
    t = jump_grid(fam, eta_faces, k, r_o, p["n_arcs"])
    # the traction-free surface: sigma_theta = 0, so sigma_R' = T / k (docs/theory-insert.md I-6)
    return Scene(case=NAME, family=fam, r=t, eta_faces=eta_faces, J=J, k_ratio=k, beta=beta, T=T,
                 gamma=p["rho_kg_m3"] * p["g"], sigma_top_eff=p["surcharge_Pa"] + T, state=state,
                 inputs=dict(p), inner="rathole", inner_sigma_eff=T / k)


FACE_SAMPLES = 2000   # sub-intervals of the crossing-time integral on the top arc


def equal_time_faces(family, k_ratio, r_top, n_cells, n_samples=FACE_SAMPLES):
    r"""Cell faces of equal crossing time of the characteristics on the top arc. [-]

    .. math:: w(\eta) = \frac{R\,(\theta_w - \theta_a)\cos\theta(\eta)}{-\hat b(\eta)},
        \qquad \int_0^{\eta_j} w\,d\eta = \frac{j}{N}\int_0^1 w\,d\eta

    (``a / (-b)`` of docs/theory-insert.md I-11: the ``z`` of both cancels), the integral by the
    trapezoidal rule on ``n_samples`` equal sub-intervals, its inverse by linear interpolation.

    Parameters
    ----------
    family : psarc.annular.AnnularFamily
        The rat hole's arc family.
    k_ratio : float
        ``sigma_theta' / sigma_R'``. [-]
    r_top : float
        Label of the top arc. [m]
    n_cells : int
        Number of cells ``N``. [-]
    n_samples : int
        Sub-intervals of the integral. [-]

    Returns
    -------
    numpy.ndarray
        ``N + 1`` faces from 0 to 1. [-]

    Raises
    ------
    ValueError
        A characteristic of the top arc does not move towards the wall (``b_hat >= 0``).
    """
    eta = np.linspace(0.0, 1.0, n_samples + 1)
    p, _ = family.arc(r_top)   # by Newton-Raphson, as the legacy ports: their faces, to the bit
    R, th_a = float(p[2]), float(p[3])
    b_hat = family.flux_coefficient_2d(np.array([r_top]), eta, k_ratio)[0]
    if not np.all(b_hat < 0.0):
        raise ValueError("the rat hole's characteristics must all move towards the wall on the "
                         f"top arc (b_hat < 0); got b_hat up to {float(np.max(b_hat)):.3g}")
    w = R * (family.theta_w - th_a) * np.cos(th_a + eta * (family.theta_w - th_a)) / -b_hat
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (w[1:] + w[:-1]) / n_samples)])
    faces = np.interp(np.arange(n_cells + 1) * (cum[-1] / n_cells), cum, eta)
    faces[0], faces[-1] = 0.0, 1.0
    return faces


class _JumpCoefficients:
    """``A_i`` and ``B_{i+1}`` of single arcs ``t`` (:meth:`AnnularFamily.coefficients`).

    On a line piece every arc in closed form (I-3c) has ``theta_a = theta_c`` and the same
    t-derivatives, hence the same face angles and ``b_hat``: from the second arc on only
    ``z = z_c + R sin(theta)`` is evaluated, ``z_c`` and ``R`` in Python floats by
    :func:`psarc.annular_arcs.line_radius` (the arithmetic of the family's closed form, the
    same values, without its per-call array overhead; an arc it would refuse is asked of the
    family, which refuses it); the first (the top arc, by Newton-Raphson) is evaluated
    whole."""

    def __init__(self, family, eta_faces, k_ratio):
        self.args, self.shared = (family, eta_faces, k_ratio), None
        self.line = len(family.pieces) == 1 and family.pieces[0].kind == LINE

    def __call__(self, t, i, first):
        family, eta_faces, k_ratio = self.args
        r = np.array([t])
        if first or not self.line:
            A, B = family.coefficients(r, eta_faces, k_ratio)
            return A[0, i], B[0, i + 1]
        if self.shared is None:   # sin(theta) and b_hat at the faces, as coefficients() has them
            self.shared = (np.sin(family.theta(eta_faces, r))[0].tolist(),
                           family.flux_coefficient_2d(r, eta_faces, k_ratio)[0].tolist())
        st, b_hat = self.shared
        piece = family.pieces[0]
        # (under jump_grid's numpy.errstate(all="ignore"): inf or NaN radii where det vanishes)
        r_w, R, _, _ = line_radius(t, piece, family.alpha, family.theta_w, family.s)
        zc = float(r_w * math.sin(family.alpha) - R * math.sin(family.theta_w))
        R = float(R)
        if not (R > 0.0 and math.isfinite(R) and math.isfinite(zc)):
            p, _ = family.arcs(r)   # raises the family's refusal of this arc
            zc, R = float(p[0, 0]), float(p[0, 2])
        z0, z1 = zc + R * st[i], zc + R * st[i + 1]
        return 0.5 * z1 * z1 - 0.5 * z0 * z0, z1 * b_hat[i + 1]


def jump_grid(family, eta_faces, k_ratio, r_o, n_arcs=None):
    r"""March labels that keep the jump from the top corner on a cell face.

    The corner characteristic (top arc against the free surface) carries a jump of the stress.
    Step ``i`` gives the cell it crosses, cell ``i``, the Courant number 1,

    .. math:: t_{i+1} = t_i - \frac{A_i(t_i)}{-B_{i+1}(t_i)}, \qquad i = 0 \dots N - 1,

    so that the jump is on face ``i`` at arc ``i`` and on the wall face at arc ``N``, the
    arrival arc. Below it, :func:`psarc.grid.piece_grid` from the arrival arc to the last arc
    (Courant numbers equidistributed, 0.8 each); a given ``n_arcs`` is the total number of
    steps. If those labels reach the last arc before the wall (no arrival: the wall sees no
    jump), the grid is :func:`psarc.grid.piece_grid` from the top arc (docs/theory-insert.md
    I-11).

    Parameters
    ----------
    family : psarc.annular.AnnularFamily
        The rat hole's arc family (one line piece).
    eta_faces : ndarray
        Cell faces (:func:`equal_time_faces`). [-]
    k_ratio : float
        ``sigma_theta' / sigma_R'``. [-]
    r_o : float
        Label of the outlet edge, where the Courant number per unit step grows without
        bound. [m]
    n_arcs : int, optional
        Total number of steps; default automatic.

    Returns
    -------
    numpy.ndarray
        March labels, top down. [m]

    Raises
    ------
    ValueError
        ``n_arcs`` leaves no step below the arrival arc or makes those steps unstable (largest
        Courant number above 1); a face that does not carry flux towards the wall.
    """
    piece = family.pieces[0]
    n = eta_faces.size - 1
    if n_arcs is not None:   # before the arcs: a given grid too large for memory
        check_cost(n_arcs, n)
    t = [float(piece.t_hi)]
    r_end = float(piece.t_lo)
    # the narrowest cells of the equal-time faces vanish first towards the outlet edge
    check_normal_cells(family, eta_faces, [t[0], r_end], [r_end], [t[0]], t[0], r_end)
    coefficients = _JumpCoefficients(family, eta_faces, k_ratio)
    with np.errstate(all="ignore"):   # the closed form's radii: not finite (refused) at det = 0
        for i in range(n):
            A, B = coefficients(t[-1], i, i == 0)
            step = A / -B
            if not step > 0.0:
                raise ValueError(
                    f"the rat hole's characteristics must move towards the wall (B < 0) on "
                    f"every arc; got B={B:.3g} m on face {i + 1} of the arc t={t[-1]:.6g} m")
            t.append(t[-1] - step)
            if t[-1] <= r_end:   # no arrival: the corner characteristic leaves through the last
                t = t[:1]        # arc, the wall sees no jump; equidistributed steps from the top
                break
    n = len(t) - 1
    samples, cum = courant_integral(family, t[-1], r_end, r_o, eta_faces, k_ratio)
    auto = n + max(MIN_PIECE_STEPS, math.ceil(float(cum[-1]) / 0.8))
    check_cost(auto if n_arcs is None else n_arcs, eta_faces.size - 1,
               what="the stable grid needs" if n_arcs is None else "the grid has")
    n_below = auto - n if n_arcs is None else n_arcs - n
    below = split_integral(samples, cum, t[-1], r_end, n_steps=max(n_below, 1))
    if n_arcs is not None:
        A, B = family.coefficients(below[:-1], eta_faces, k_ratio)
        nu = float(np.max(courant_numbers(A, B, (below[:-1] - below[1:])[:, None])))
        if n_below < 1 or nu > 1.0 + 1e-12:
            raise ValueError(
                f"n_arcs={n_arcs} makes the explicit march unstable (the jump-following grid "
                f"takes {n} steps to the arrival of the corner characteristic, and the rest must "
                f"keep the Courant number at most 1); use n_arcs={auto} or n_arcs=None "
                "(automatic)")
    return np.concatenate([t, below[1:]])


def jump_arc(scene: Scene):
    """Index of the arrival arc of the jump from the top corner on a grid of :func:`jump_grid`
    (docs/theory-insert.md I-11); ``None`` if the labels reach the last arc first, or if the
    grid does not follow the jump (cell ``i`` of step ``i`` not at Courant number 1).

    Parameters
    ----------
    scene : psarc.scene.Scene
        A rat-hole scene.

    Returns
    -------
    int or None
        Index of the arc whose wall face the jump reaches. [-]
    """
    n, t = scene.n_cells, scene.r
    if t.size <= n + 1:
        return None
    fam, ef = scene.family, scene.eta_faces
    A = fam.projected_area(t[:n], ef)
    B = fam.flux_coefficient(t[:n], ef, scene.k_ratio)
    i = np.arange(n)
    nu = (t[:n] - t[1:n + 1]) * -B[i, i + 1] / A[i, i]
    return n if np.all(np.abs(nu - 1.0) <= 1e-9) else None


def free_surface_stress(scene: Scene) -> float:
    """Effective radial stress on the rat-hole surface, ``sigma_R' = T / k`` (sigma_theta = 0).
    [Pa]"""
    return scene.T / scene.k_ratio
