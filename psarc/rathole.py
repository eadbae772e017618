r"""Rat-hole stability from the hoop stress at the free face (docs/rathole.md).

The principal stress arc model of a rat hole (case ``rathole3d``, docs/theory-insert.md I-6)
fixes the stress along the free face through the ratio closure: ``sigma_theta = 0`` and
``sigma_R = (J - 1) T``, which for the Mohr-Coulomb ``J`` is the unconfined yield strength
``sigma_c``. An index built on it is 1 by construction. What the boundary condition leaves free
is the hoop stress ``sigma_phi``. At the face both balances hold with the face data, and they
give it in closed form (docs/rathole.md R-2):

.. math::

    \sigma_\phi = f_m \left(1 + \frac{z}{R \sin a_r}\right) + \frac{\rho g z}{\tan a_r},
    \qquad f_m = (J_m - 1)\,T

(``z`` the radius of the face point, ``R`` the radius of the arc that meets the face there, ``a_r``
the hole half-angle, ``J_m`` the ratio of the field). The face state ``(0, f_m, sigma_phi)`` lies
inside the Mohr-Coulomb pyramid only if ``sigma_phi <= sigma_c``. For the model's own field
(``J_m = J_MC``, ``f_m = sigma_c``) this never holds. Among all fields of the model's form (any
ratio ``1 <= J_m <= J_MC``, any top data) the smallest face hoop stress belongs to ``J_m = 1``,
so **a stress field of the PSA form below yield at the face exists if and only if**

.. math::

    U = \max_{face} \frac{\rho g z}{\sigma_c \tan a_r}
      = \frac{\rho g D}{2 \sigma_c \tan a_r} \le 1

(``D`` the diameter at the top of the face). :func:`critical_diameter` solves ``U = 1``.

All functions are pure; SI units; angles in degrees where the name says ``_deg``.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
from scipy.optimize import brentq

from . import material as mat
from .annular_arcs import MIN_TURN
from .loads import unconfined_yield_strength

__all__ = [
    "face_hoop_stress",
    "stability_index",
    "face_table",
    "critical_diameter",
    "largest_half_angle_deg",
    "face_top_diameter",
    "assess",
    "jenike_G_leung_2019",
    "jenike_critical_diameter",
    "EXAMPLE",
]

#: The reference rat-hole example of docs/rathole.md (a process engineer's hopper: phi 40, phi_w
#: 20, alpha 20 deg, H 3 m, outlet diameter 0.2 m, c 2 kPa, a hole of top diameter 1 m), the
#: inputs of :func:`psarc.solve` for ``"rathole3d"``.
EXAMPLE = dict(
    phi_deg=40.0,
    phi_w_deg=20.0,
    alpha_deg=20.0,
    height_m=3.0,
    outlet_half_width_m=0.1,
    rho_kg_m3=1000.0,
    cohesion_Pa=2000.0,
    rathole_top_diameter_m=1.0,
)


def face_hoop_stress(z_m, arc_radius_m, half_angle_rad, face_stress_Pa, rho_kg_m3, g=9.81):
    r"""Hoop stress at the free face of a PSA rat-hole field, from both balances (docs/rathole.md
    R-2).

    .. math::

        \sigma_\phi = f_m \left(1 + \frac{z}{R \sin a_r}\right) + \frac{\rho g z}{\tan a_r}

    Exact for any field of the model's form at a face point below the corner (the top arc's jump
    travels into the field, not along the face): the face is traction-free, the arcs meet it at
    right angles, the stress along it is ``f_m`` (constant) and the ratio of the field is fixed.

    Parameters
    ----------
    z_m : float or array_like
        Radius of the face point, half the local hole diameter. [m]
    arc_radius_m : float or array_like
        Radius ``R`` of the arc meeting the face there (concave down, centre below). [m]
    half_angle_rad : float
        Half-angle ``a_r`` of the conical hole from the vertical, in (0, pi/2). [rad]
    face_stress_Pa : float
        Stress along the face ``f_m = (J_m - 1) T``: ``sigma_c`` for the model's Mohr-Coulomb
        ratio, 0 for the isotropic field ``J_m = 1``. [Pa]
    rho_kg_m3 : float
        Bulk density. [kg/m3]
    g : float
        Gravitational acceleration; 9.81 as in the rest of psarc. [m/s2]

    Returns
    -------
    float or ndarray
        Hoop stress, compressive positive. [Pa]

    Notes
    -----
    The weight term ``rho g z / tan(a_r)`` is ``z`` times the horizontal gradient of the horizontal
    stress that the vertical balance forces at a face carrying no shear and a constant
    meridional stress; it grows without bound for a vertical hole (``a_r -> 0``, refused by the
    case for the same reason: the face would be a characteristic).

    Examples
    --------
    >>> import math
    >>> round(float(face_hoop_stress(0.5, 1.0, math.radians(10.0), 0.0, 1000.0)), 3)
    27817.637

    References
    ----------
    docs/rathole.md, equations (R-1) and (R-2); docs/theory-insert.md I-6 (the face condition).
    """
    if not 0.0 < half_angle_rad < 0.5 * math.pi:
        raise ValueError(f"half_angle_rad must be in (0, pi/2), got {half_angle_rad}")
    z = np.asarray(z_m, dtype=float)
    R = np.asarray(arc_radius_m, dtype=float)
    if np.any(R <= 0.0):
        raise ValueError(f"arc_radius_m must be positive (concave-down arcs), got {arc_radius_m}")
    return face_stress_Pa * (
        1.0 + z / (R * math.sin(half_angle_rad))
    ) + rho_kg_m3 * g * z / math.tan(half_angle_rad)


def stability_index(top_diameter_m, half_angle_rad, sigma_c_Pa, rho_kg_m3, g=9.81):
    r"""Rat-hole stability index: the least face hoop stress of a PSA field over ``sigma_c``. [-]

    .. math:: U = \frac{\rho g D}{2 \sigma_c \tan a_r}

    ``U <= 1``: a field of the model's form exists whose state at the whole face lies inside
    the Mohr-Coulomb pyramid (the isotropic member ``J_m = 1``; its hoop stress is largest at
    the top of the face, ``z = D/2``); ``U > 1``: none does. Invariant under the model's scaling
    (lengths and ``sigma_c`` times ``L``).

    Parameters
    ----------
    top_diameter_m : float or array_like
        Hole diameter at the top of the face ``D``. [m]
    half_angle_rad : float or array_like
        Hole half-angle ``a_r``, in (0, pi/2). [rad]
    sigma_c_Pa : float
        Unconfined yield strength, ``2 c cos(phi)/(1 - sin(phi))``; > 0. [Pa]
    rho_kg_m3 : float
        Bulk density, >= 0. [kg/m3]
    g : float
        Gravitational acceleration. [m/s2]

    Returns
    -------
    float or numpy.ndarray
        Stability index :math:`U`; a hole stands by the criterion where ``U <= 1``. [-]

    Examples
    --------
    >>> import math
    >>> round(float(stability_index(1.0, math.radians(10.0), 8580.0, 1000.0)), 4)
    3.2421

    References
    ----------
    docs/rathole.md, equation (R-4).
    """
    a = np.asarray(half_angle_rad, dtype=float)
    if np.any(~(a > 0.0)) or np.any(~(a < 0.5 * math.pi)):
        raise ValueError(f"half_angle_rad must be in (0, pi/2), got {half_angle_rad}")
    if not sigma_c_Pa > 0.0:
        raise ValueError(f"sigma_c_Pa must be positive (a cohesive solid), got {sigma_c_Pa}")
    if not rho_kg_m3 >= 0.0:
        raise ValueError(f"rho_kg_m3 must be >= 0, got {rho_kg_m3}")
    return rho_kg_m3 * g * np.asarray(top_diameter_m, dtype=float) / (2.0 * sigma_c_Pa * np.tan(a))


def face_table(result) -> pd.DataFrame:
    r"""Face hoop stress of a solved ``rathole3d`` result: closed form beside the solved field.

    .. math::

        \sigma_{\phi,exact} = f_m \left(1 + \frac{z}{R \sin a_r}\right)
            + \frac{\rho g z}{\tan a_r}, \qquad f_m = (J - 1) T, \qquad
        \sigma_{\phi,lower} = \frac{\rho g z}{\tan a_r}

    Parameters
    ----------
    result : psarc.result.Result
        A solved ``rathole3d`` result, with its field table.

    Returns
    -------
    pandas.DataFrame
        One row per arc (as ``result.tables["rathole"]``): ``arc`` [-], ``z_m`` (radius of the
        face point) [m], ``arc_radius_m`` [m], ``sigma_phi_exact_Pa`` (:func:`face_hoop_stress`
        with the result's own ratio ``J``) [Pa], ``sigma_phi_field_Pa`` (the solved field's
        equilibrium hoop stress extrapolated linearly from the two innermost cells to the face)
        [Pa], ``sigma_phi_lower_Pa`` (the ``J_m = 1`` member) [Pa], ``index_model``
        (``sigma_phi_exact / sigma_c``: the model's own field, always above 1) [-] and ``index``
        (``sigma_phi_lower / sigma_c``, :func:`stability_index` along the face) [-].

    Raises
    ------
    ValueError
        ``result`` is not of the case ``rathole3d``.

    Notes
    -----
    The field column is a first-order estimate (it converges to the exact column with the grid,
    docs/rathole.md Table R-3); rows at and above the corner characteristic's reach of the face
    (the first arcs) carry the top arc's jump.

    References
    ----------
    docs/rathole.md R-2, R-3 and R-4.
    """
    sc = result.scene
    if sc.case != "rathole3d":
        raise ValueError(f"face_table needs a rathole3d result, got case {sc.case!r}")
    p = result.inputs
    fam = sc.family
    a_r = abs(fam.pieces[0].theta_c)
    arcs, _ = fam.arcs(sc.r)
    R = arcs[:, 2]
    z, _ = fam.points(sc.r, np.array([0.0]))
    z = z[:, 0]
    sigma_c = unconfined_yield_strength(p["cohesion_Pa"], p["phi_deg"])
    f_m = sc.T / sc.k_ratio - sc.T
    exact = face_hoop_stress(z, R, a_r, f_m, p["rho_kg_m3"], p["g"])
    lower = face_hoop_stress(z, R, a_r, 0.0, p["rho_kg_m3"], p["g"])
    fld = result.field
    hoop = fld["sigma_phi_Pa"].to_numpy().reshape(sc.r.size, sc.n_cells)
    e = sc.eta_centres
    w = e[0] / (e[1] - e[0])  # linear extrapolation of cells 0 and 1 to eta = 0
    field_face = hoop[:, 0] - w * (hoop[:, 1] - hoop[:, 0])
    return pd.DataFrame(
        {
            "arc": np.arange(sc.r.size),
            "z_m": z,
            "arc_radius_m": R,
            "sigma_phi_exact_Pa": exact,
            "sigma_phi_field_Pa": field_face,
            "sigma_phi_lower_Pa": lower,
            "index_model": exact / sigma_c,
            "index": lower / sigma_c,
        }
    )


def largest_half_angle_deg(phi_deg, phi_w_deg, alpha_deg):
    r"""Steepest-sided limit of the model: the largest rat-hole half-angle it supports. [deg]

    .. math:: a_{r,max} = \alpha - \beta_a - 10^{-3}\ \text{rad}

    The arcs must turn downward from the hole to the wall by at least ``MIN_TURN`` (1e-3 rad):
    ``a_r < alpha - beta_a`` (docs/theory-insert.md I-0), ``beta_a`` the active contact angle.

    Parameters
    ----------
    phi_deg : float
        Effective angle of internal friction :math:`\phi`. [deg]
    phi_w_deg : float
        Wall friction angle :math:`\phi_w`. [deg]
    alpha_deg : float
        Hopper half-angle :math:`\alpha` from the vertical. [deg]

    Returns
    -------
    float
        Largest half-angle :math:`a_{r,max}` of a conical rat hole from the vertical. [deg]

    Raises
    ------
    ValueError
        No hole is supported (``alpha <= beta_a + MIN_TURN``).

    References
    ----------
    docs/rathole.md R-5; docs/theory-insert.md I-0.
    """
    beta_a = mat.contact_angle(phi_deg, phi_w_deg, "active")
    a_max = math.radians(alpha_deg) - beta_a - MIN_TURN
    if not a_max > 0.0:
        raise ValueError(
            f"no conical rat hole is supported: alpha_deg={alpha_deg} must exceed the active "
            f"contact angle beta_a={math.degrees(beta_a):.4g} deg (concave-down arcs)"
        )
    return math.degrees(a_max)


def face_top_diameter(
    top_diameter_m, half_angle_rad, outlet_half_width_m, alpha_rad, theta_w_rad, height_m
):
    r"""Diameter of the hole where the top arc meets it (the top of the free face). [m]

    .. math:: D_{face} = 2 (b_o + l \sin a_r)

    The arcs are concave down and rise from the wall to the hole, so the face reaches above the
    top of the wall, where ``top_diameter_m`` (the case's ``rathole_top_diameter_m``) is measured:
    the top arc through the top of the wall, ``(l, R)`` from the closed form of the contact
    conditions (docs/theory-insert.md I-3c, :func:`psarc.annular_arcs.closed_form_line_arc`).

    Parameters
    ----------
    top_diameter_m : float
        Hole diameter ``D`` at the height of the top of the wall. Not used in the computation:
        the hole is fixed by ``half_angle_rad`` and the outlet edge. [m]
    half_angle_rad : float
        Half-angle :math:`a_r` of the hole from the vertical. [rad]
    outlet_half_width_m : float
        Outlet radius :math:`b_o`; the hole starts at the outlet edge. [m]
    alpha_rad : float
        Hopper half-angle :math:`\alpha` from the vertical. [rad]
    theta_w_rad : float
        Angle :math:`\theta_w` of the arc normal to the vertical at the wall
        (``alpha - beta_a``). [rad]
    height_m : float
        Height :math:`H` of the top of the wall above the hopper apex. [m]

    Returns
    -------
    float
        Diameter of the hole at the top of the free face. [m]

    References
    ----------
    docs/rathole.md R-5.
    """
    from .annular_arcs import closed_form_line_arc

    origin = (outlet_half_width_m, outlet_half_width_m / math.tan(alpha_rad))
    direction = (math.sin(half_angle_rad), math.cos(half_angle_rad))
    l, _ = closed_form_line_arc(
        height_m / math.cos(alpha_rad), alpha_rad, theta_w_rad, origin, direction, half_angle_rad
    )
    return 2.0 * (outlet_half_width_m + l * direction[0])


def critical_diameter(
    *,
    phi_deg,
    phi_w_deg,
    rho_kg_m3,
    cohesion_Pa,
    alpha_deg,
    rathole_half_angle_deg=None,
    height_m=None,
    outlet_half_width_m=None,
    g=9.81,
):
    r"""Critical rat-hole diameter ``D_crit`` from :func:`stability_index` ``= 1``. [m]

    Two questions, by the arguments given:

    * ``rathole_half_angle_deg`` (hole shape fixed, size varied): the index grows with ``D``;
      holes narrower than ``D_crit`` stand,

      .. math:: D_{crit} = \frac{2 \sigma_c \tan a_r}{\rho g};

    * ``height_m`` and ``outlet_half_width_m`` (a given hopper, the hole from the outlet edge
      through the diameter ``D`` at the height of the top of the wall, the case's
      ``rathole_top_diameter_m``): ``tan a_r = (D/2 - b_o)/(H - b_o/tan(alpha))`` flattens as
      ``D`` grows and the index (at the top of the face, :func:`face_top_diameter`) falls; holes
      **wider** than ``D_crit`` stand.

    Both are found by a bracketing root-find (``scipy.optimize.brentq`` on ``ln U`` against
    ``ln D``) over the top diameter, within the range where the model applies
    (``0 < a_r < alpha - beta_a``).

    Parameters
    ----------
    phi_deg, phi_w_deg : float
        Effective angle of internal friction and wall friction angle. [deg]
    rho_kg_m3 : float
        Bulk density, > 0. [kg/m3]
    cohesion_Pa : float
        Cohesion ``c``, > 0; ``sigma_c = 2 c cos(phi)/(1 - sin(phi))``. [Pa]
    alpha_deg : float
        Hopper half-angle. [deg]
    rathole_half_angle_deg : float, optional
        Hole half-angle, in (0, alpha - beta_a). [deg]
    height_m, outlet_half_width_m : float, optional
        Height of the top of the wall above the apex and outlet radius (instead of the
        half-angle). [m]
    g : float
        Gravitational acceleration. [m/s2]

    Returns
    -------
    float
        ``D_crit``. [m]

    Raises
    ------
    ValueError
        Bad or inconsistent arguments; no ``D_crit`` in the range where the model applies (the
        message gives the index at the ends of the range).

    Examples
    --------
    >>> d = critical_diameter(phi_deg=40, phi_w_deg=20, rho_kg_m3=1000, cohesion_Pa=2000,
    ...                       alpha_deg=20, rathole_half_angle_deg=5)
    >>> round(d, 4)
    0.153

    References
    ----------
    docs/rathole.md, equations (R-4) and (R-6).
    """
    for name, v in (("rho_kg_m3", rho_kg_m3), ("cohesion_Pa", cohesion_Pa), ("g", g)):
        if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0.0):
            raise ValueError(f"{name} must be a positive finite number, got {v!r}")
    if not 0.0 <= phi_w_deg <= phi_deg < 90.0:
        raise ValueError(
            f"need 0 <= phi_w_deg <= phi_deg < 90; got phi_deg={phi_deg}, phi_w_deg={phi_w_deg}"
        )
    sigma_c = unconfined_yield_strength(cohesion_Pa, phi_deg)
    a_max = math.radians(largest_half_angle_deg(phi_deg, phi_w_deg, alpha_deg))
    by_angle = rathole_half_angle_deg is not None
    if by_angle == (height_m is not None or outlet_half_width_m is not None):
        raise ValueError(
            "give either rathole_half_angle_deg, or height_m and outlet_half_width_m; got "
            f"rathole_half_angle_deg={rathole_half_angle_deg!r}, height_m={height_m!r}, "
            f"outlet_half_width_m={outlet_half_width_m!r}"
        )
    if by_angle:
        a_r = math.radians(rathole_half_angle_deg)
        if not 0.0 < a_r < a_max:
            raise ValueError(
                f"rathole_half_angle_deg must be in (0, {math.degrees(a_max):.6g}) "
                f"(alpha - beta_a: concave-down arcs), got {rathole_half_angle_deg}"
            )
        lo, hi = 1e-6 * sigma_c / (rho_kg_m3 * g), 1e6 * sigma_c / (rho_kg_m3 * g)

        def log_index(d):
            return math.log(float(stability_index(d, a_r, sigma_c, rho_kg_m3, g)))
    else:
        if height_m is None or outlet_half_width_m is None:
            raise ValueError(
                f"give both height_m and outlet_half_width_m; got height_m={height_m!r}, "
                f"outlet_half_width_m={outlet_half_width_m!r}"
            )
        alpha = math.radians(alpha_deg)
        b_o, H = float(outlet_half_width_m), float(height_m)
        depth = H - b_o / math.tan(alpha)  # height of the outlet edge below the top of the wall
        if not (b_o > 0.0 and depth > 0.0):
            raise ValueError(
                f"need 0 < outlet_half_width_m < height_m tan(alpha); got {b_o}, height_m={H}"
            )
        theta_w = math.radians(alpha_deg) - mat.contact_angle(phi_deg, phi_w_deg, "active")
        lo = 2.0 * b_o * (1.0 + 1e-9)
        hi = 2.0 * (b_o + depth * math.tan(a_max))

        def log_index(d):
            a_r = math.atan((0.5 * d - b_o) / depth)
            return math.log(
                float(
                    stability_index(
                        face_top_diameter(d, a_r, b_o, alpha, theta_w, H),
                        a_r,
                        sigma_c,
                        rho_kg_m3,
                        g,
                    )
                )
            )

    f_lo, f_hi = log_index(lo), log_index(hi)
    if f_lo * f_hi > 0.0:
        raise ValueError(
            f"no critical diameter where the model applies: the stability index is "
            f"{math.exp(f_lo):.4g} at D = {lo:.6g} m and {math.exp(f_hi):.4g} at D = {hi:.6g} m "
            f"({'all stable' if f_lo < 0.0 else 'none stable'}; sigma_c = {sigma_c:.6g} Pa)"
        )
    # root in ln D: the bracket spans decades in the fixed-shape case
    return math.exp(
        brentq(lambda u: log_index(math.exp(u)), math.log(lo), math.log(hi), xtol=1e-15, rtol=1e-15)
    )


def assess(result) -> dict:
    r"""Verdict on a solved ``rathole3d`` result: the criterion beside the model's own field and
    Jenike.

    .. math:: U = \frac{\rho g D}{2 \sigma_c \tan a_r} \le 1 \quad \text{(stable)}

    with ``D`` the diameter at the top of the face.

    Parameters
    ----------
    result : psarc.result.Result
        A solved ``rathole3d`` result.

    Returns
    -------
    dict
        ``stable`` (bool, :func:`stability_index` at the top of the face ``<= 1``),
        ``stability_index`` [-], ``index_model_min`` [-] (the model's own field,
        :func:`face_table`; above 1), ``face_top_diameter_m`` [m], ``rathole_half_angle_deg``
        [deg], ``sigma_c_Pa`` [Pa], ``critical_top_diameter_m`` [m] (:func:`critical_diameter`
        for the result's hopper: holes wider than it stand; ``None`` when there is no critical
        diameter in the range where the model applies), ``jenike_D_f_m`` [m]
        (:func:`jenike_critical_diameter`; ``None`` outside the fit's range of phi, 30 to 70 deg)
        and ``D_over_D_f`` [-] (``None`` with it).

    Raises
    ------
    ValueError
        ``result`` is not of the case ``rathole3d`` (:func:`face_table`).

    References
    ----------
    docs/rathole.md R-4, R-5 and R-6.
    """
    ft = face_table(result)
    p = result.inputs
    sc = unconfined_yield_strength(p["cohesion_Pa"], p["phi_deg"])
    a_r = abs(result.scene.family.pieces[0].theta_c)
    d_top = 2.0 * float(ft["z_m"].iloc[0])
    try:
        d_crit = critical_diameter(
            phi_deg=p["phi_deg"],
            phi_w_deg=p["phi_w_deg"],
            rho_kg_m3=p["rho_kg_m3"],
            cohesion_Pa=p["cohesion_Pa"],
            alpha_deg=p["alpha_deg"],
            height_m=p["height_m"],
            outlet_half_width_m=p["outlet_half_width_m"],
            g=p["g"],
        )
    except ValueError:
        d_crit = None
    d_f = (
        jenike_critical_diameter(p["phi_deg"], p["cohesion_Pa"], p["rho_kg_m3"], p["g"])
        if 30.0 <= p["phi_deg"] <= 70.0
        else None
    )
    u = float(stability_index(d_top, a_r, sc, p["rho_kg_m3"], p["g"]))
    return {
        "stable": u <= 1.0,
        "stability_index": u,
        "index_model_min": float(ft["index_model"].min()),
        "face_top_diameter_m": d_top,
        "rathole_half_angle_deg": math.degrees(a_r),
        "sigma_c_Pa": sc,
        "critical_top_diameter_m": d_crit,
        "jenike_D_f_m": d_f,
        "D_over_D_f": None if d_f is None else d_top / d_f,
    }


# Jenike (1964) gives G(phi_t) as a chart; this cubic is the fit of that chart used by Leung et al.
# (2019), coefficients per degree.
_G_CUBIC = (-6.86712, 0.58911, -0.012966, 0.00011939)


def jenike_G_leung_2019(phi_deg):
    r"""Jenike's rat-hole function ``G(phi_t)``, cubic fit of the chart [1]_ as used in [2]_. [-]

    .. math:: G = -6.86712 + 0.58911\,\phi - 0.012966\,\phi^2 + 0.00011939\,\phi^3
              \quad (\phi \text{ in degrees})

    Parameters
    ----------
    phi_deg : float or array_like
        Angle of internal friction (Jenike's static angle ``phi_t``), in [30, 70]: the range of
        the chart the fit is checked against (tests). [deg]

    Returns
    -------
    float or numpy.ndarray
        Jenike's rat-hole function :math:`G`. [-]

    Raises
    ------
    ValueError
        ``phi_deg`` outside [30, 70].

    Examples
    --------
    >>> round(float(jenike_G_leung_2019(40.0)), 3)
    3.593

    References
    ----------
    .. [1] A. W. Jenike, *Storage and flow of solids*, Bulletin 123, Utah Engineering Experiment
       Station, 1964 (rathole function chart, p. 67).
    .. [2] L. Y. Leung et al., "A proposed complete methodology to predict gravity flow
       obstruction of pharmaceutical powders in drug product manufacturing", J. Pharm. Sci.
       108 (2019) 464-475 (rathole diameter, Eq. 22, with this fit of G).
    """
    phi = np.asarray(phi_deg, dtype=float)
    if np.any(phi < 30.0) or np.any(phi > 70.0):
        raise ValueError(f"phi_deg must be in [30, 70] for the cubic fit of G, got {phi_deg}")
    c0, c1, c2, c3 = _G_CUBIC
    return c0 + phi * (c1 + phi * (c2 + phi * c3))


def jenike_critical_diameter(phi_deg, cohesion_Pa, rho_kg_m3, g=9.81):
    r"""Jenike's critical rat-hole diameter, with :func:`jenike_G_leung_2019`. [m]

    .. math:: D_f = \frac{G(\phi)\, \sigma_c}{\rho g}, \qquad
              \sigma_c = \frac{2 c \cos\phi}{1 - \sin\phi}

    Parameters
    ----------
    phi_deg : float
        Angle of internal friction (Jenike's static angle ``phi_t``), in [30, 70]. [deg]
    cohesion_Pa : float
        Cohesion :math:`c`. [Pa]
    rho_kg_m3 : float
        Bulk density :math:`\rho`, > 0. [kg/m3]
    g : float, default 9.81
        Gravitational acceleration. [m/s2]

    Returns
    -------
    float
        :math:`D_f`: holes wider than it collapse by Jenike's criterion. [m]

    Raises
    ------
    ValueError
        ``phi_deg`` outside [30, 70] (:func:`jenike_G_leung_2019`).

    References
    ----------
    docs/rathole.md R-6 and R-7; A. W. Jenike, Bulletin 123, Utah Engineering Experiment
    Station, 1964.

    Examples
    --------
    >>> round(jenike_critical_diameter(40.0, 2000.0, 1000.0), 3)
    3.141
    """
    return (
        float(jenike_G_leung_2019(phi_deg))
        * unconfined_yield_strength(cohesion_Pa, phi_deg)
        / (rho_kg_m3 * g)
    )
