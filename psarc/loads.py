"""Loads on a hopper insert and the stress state at a rat-hole surface (docs/theory-insert.md I-7,
I-8).

Pure functions over a solved annular scene (:mod:`psarc.cases.insert3d`,
:mod:`psarc.cases.rathole3d`): stresses in Pa, forces in N for the whole (axisymmetric) vessel.
:func:`surface_loads` is the one place that chooses the tables of a scene's inner surface
(``Scene.inner``); :func:`psarc.solve.solve_scene` adds them to the result. The comparisons
with the projected-area estimate and with Jenike's rat-hole criterion are in
:mod:`psarc.compare`, the figures in :mod:`psarc.output.plotting`.
"""
from __future__ import annotations

import functools
import math

import numpy as np
import pandas as pd

from . import material as mat
from .annular_arcs import LINE, unit_normal
from .azimuthal import haar_von_karman, hoop_stress_equilibrium
from .solvers.characteristics import ODE_ERROR_FACTOR, RTOL
from .solvers.chebyshev import barycentric

# ---- insert ------------------------------------------------------------------------------
INSERT_PIECES = ("apex zone", "insert")


def _piece_index(fam, t):
    """Index into ``fam.pieces`` of the piece of each label (at a shared end the lower piece,
    as :meth:`psarc.annular.AnnularFamily.piece_of`), vectorised."""
    t = np.asarray(t, dtype=float)
    out = np.full(t.shape, -1)
    for j, p in enumerate(fam.pieces):   # later (lower) pieces take precedence at shared ends
        tol = 1e-12 * max(1.0, abs(p.t_hi))
        out[(t >= p.t_lo - tol) & (t <= p.t_hi + tol)] = j
    if np.any(out < 0):
        fam.piece_of(float(t[np.argmax(out < 0)]))   # raises the ValueError naming the label
    return out


def _insert_rows(scene):
    """Arcs whose inner end lies on the insert (apex zone and insert pieces)."""
    on = np.array([p.name in INSERT_PIECES for p in scene.family.pieces])
    return on[_piece_index(scene.family, scene.r)]


def _inner_ends(fam, t):
    r"""Inner end ``(z, x)`` and inner angle ``theta_a`` of the arcs ``t``, in closed form on the
    insert's pieces (docs/theory-insert.md I-3).

    On a line piece the arc meets the line ``Q0 + l d`` at the fixed angle ``theta_c``:
    ``r e_w - l d - R (n(theta_w) - n(theta_c)) = Q0`` is linear in ``(l, R)``
    (:func:`psarc.annular_arcs.closed_form_line_arc`). On the pencil of the apex zone the arc
    passes through the wall point ``W = r_p e_w`` with the wall angle and meets the line at
    ``l = t_hi - t``: with ``D = Q - W`` the circle through both has
    :math:`R = -|D|^2 / (2\,n_w \cdot D)` and the inner normal ``n(theta_a) = D / R + n_w``.
    The same numbers as the family's arcs (:meth:`psarc.annular.AnnularFamily.points` at
    ``eta = 0``) to rounding, without a Newton solve per label; other pieces are the family's.
    """
    t = np.atleast_1d(np.asarray(t, dtype=float))
    z, x, th = np.empty(t.shape), np.empty(t.shape), np.empty(t.shape)
    e_w = np.array([math.sin(fam.alpha), math.cos(fam.alpha)])
    n_w = unit_normal(fam.theta_w, fam.s)
    index = _piece_index(fam, t)
    for j, p in enumerate(fam.pieces):
        sel = index == j
        if not np.any(sel):
            continue
        if p.name not in INSERT_PIECES:
            zp, xp = fam.points(t[sel], np.array([0.0]))
            z[sel], x[sel] = zp[:, 0], xp[:, 0]
            th[sel] = fam.theta(np.array([0.0]), t[sel])[:, 0]
            continue
        q0, d = np.asarray(p.origin, dtype=float), np.asarray(p.direction, dtype=float)
        if p.kind == LINE:
            A = np.column_stack([d, n_w - unit_normal(p.theta_c, fam.s)])
            l = np.linalg.solve(A, (p.wall_label(t[sel])[:, None] * e_w - q0).T)[0]
            th[sel] = p.theta_c
        else:
            l = p.t_hi - t[sel]
            D = q0 + l[:, None] * d - p.shift * e_w
            R = -np.sum(D * D, axis=1) / (2.0 * (D @ n_w))
            n = D / R[:, None] + n_w
            th[sel] = np.arctan2(n[:, 0], fam.s * n[:, 1])
        z[sel], x[sel] = q0[0] + l * d[0], q0[1] + l * d[1]
    return z, x, th


def insert_stresses(sigma_R_eff, sigma_theta_eff, contact_rad, T=0.0):
    r"""Normal and shear stress on a surface met by an arc at the signed angle ``psi``. [Pa]

    .. math::
        \sigma_n = \sigma_\theta' \cos^2\psi + \sigma_R' \sin^2\psi - T,\qquad
        \tau = (\sigma_\theta' - \sigma_R') \sin\psi \cos\psi

    ``psi`` is the angle from the surface normal (into the solid) to the arc tangent, positive
    towards the up-slope direction; ``tau > 0`` acts on the solid up the slope (friction
    resisting the solid sliding down). On the insert piece ``psi = beta_i`` (passive) or
    ``-beta_ia`` (active), so ``tau = tan(phi_wi) (sigma_n + T)`` there; in the apex zone ``psi``
    is whatever the geometry gives (friction only partly mobilised).

    Parameters
    ----------
    sigma_R_eff, sigma_theta_eff : array_like
        Effective radial and tangential stress at the surface. [Pa]
    contact_rad : array_like
        The signed angle ``psi`` between the surface normal and the arc tangent. [rad]
    T : float
        Tensile parameter ``c / tan(phi)``. [Pa]

    Returns
    -------
    sigma_n, tau : ndarray
        Normal and shear stress on the surface (real, not effective). [Pa]
    """
    sr, st = np.asarray(sigma_R_eff, float), np.asarray(sigma_theta_eff, float)
    return _stresses(sr, st, np.cos(contact_rad), np.sin(contact_rad), T)


def _stresses(sr, st, c, s, T):   # insert_stresses from cos(psi) and sin(psi)
    return st * c * c + sr * s * s - T, (st - sr) * s * c


def _insert_line(scene):
    """Origin, unit direction (down the slope) and half-angle ``a_i`` of the insert surface."""
    ins = [p for p in scene.family.pieces if p.name in ("apex zone", "insert")][0]
    d = np.asarray(ins.direction)
    return np.asarray(ins.origin), d, math.atan2(d[0], -d[1])


def _contacts(scene, t) -> dict:
    """Contact points of the arcs ``t`` on the insert: ``l_m``, ``z_m``, ``x_m``, ``psi_rad``
    of :func:`insert_surface`, ``cos_psi`` and ``sin_psi``, and the insert's half-angle ``a_i``.
    [m], [rad], [-]"""
    q_a, d, a_i = _insert_line(scene)
    zq, xq, theta_a = _inner_ends(scene.family, t)
    psi = -theta_a - a_i
    return {"l_m": (zq - q_a[0]) * d[0] + (xq - q_a[1]) * d[1], "z_m": zq, "x_m": xq,
            "psi_rad": psi, "cos_psi": np.cos(psi), "sin_psi": np.sin(psi), "a_i": a_i}


def insert_surface(scene, t, sigma_R_eff, contacts=None) -> dict:
    r"""Contact point and surface loads of the arcs ``t`` on the insert. [m], [Pa]

    .. math::
        p_v = \sigma_n \sin a_i + \tau \cos a_i,\qquad
        p_h = \sigma_n \cos a_i - \tau \sin a_i

    with ``sigma_n``, ``tau`` from :func:`insert_stresses` at the contact angle
    ``psi = -theta(0) - a_i`` of each arc (docs/theory-insert.md I-7).

    Parameters
    ----------
    scene : psarc.scene.Scene
        An insert3d scene.
    t : array_like
        March labels of arcs whose inner end lies on the insert (apex zone, insert piece). [m]
    sigma_R_eff : array_like
        Effective radial stress at the insert, per label. [Pa]
    contacts : dict, optional
        The contact points of the labels ``t``, if already computed (:func:`_contacts`).

    Returns
    -------
    dict of ndarray
        ``l_m`` (slant distance from the insert apex), ``z_m``, ``x_m``, ``psi_rad``,
        ``sigma_n_Pa``, ``tau_Pa``, ``p_v_Pa`` (downward), ``p_h_Pa`` (inward).
    """
    c = _contacts(scene, t) if contacts is None else contacts
    a_i = c["a_i"]
    sr = np.asarray(sigma_R_eff, dtype=float)
    sig_n, tau = _stresses(sr, scene.k_ratio * sr, c["cos_psi"], c["sin_psi"], scene.T)
    return {"l_m": c["l_m"], "z_m": c["z_m"], "x_m": c["x_m"],
            "psi_rad": c["psi_rad"], "sigma_n_Pa": sig_n, "tau_Pa": tau,
            "p_v_Pa": sig_n * math.sin(a_i) + tau * math.cos(a_i),
            "p_h_Pa": sig_n * math.cos(a_i) - tau * math.sin(a_i)}


#: Gauss-Legendre points per sub-interval, and the fewest sub-intervals per smooth region, of
#: the insert-force quadrature: 8 x 12 points on a region's Chebyshev interpolant (at most 60
#: points) integrate it to rounding.
FORCE_GAUSS_POINTS = 12
FORCE_MIN_SUBINTERVALS = 8
#: Gauss-Legendre points on a sub-interval at most a quarter as long as those (between two
#: arcs): Gauss's error falls as the sub-interval's length to the power 2 m, so 6 points
#: there integrate to rounding what 12 do on the long ones (tests/test_insert_forces.py).
FORCE_GAUSS_POINTS_SHORT = 6


#: Points per block of the interpolation at the quadrature points (a power of two: the blocks
#: of the matrix products divide it, so the values are those of one product).
POINTS_PER_BLOCK = 1024


@functools.lru_cache(maxsize=8)
def _gauss_legendre(m: int):
    """``numpy.polynomial.legendre.leggauss(m)``, computed once per ``m`` (an eigenvalue
    problem: a millisecond a call), read-only."""
    x, w = np.polynomial.legendre.leggauss(m)
    x.flags.writeable = w.flags.writeable = False
    return x, w


def _interpolated(values, x, w, x_out):
    """:func:`psarc.solvers.chebyshev.barycentric` of ``values`` at ``x_out``, by blocks of
    points (its matrices stay in the cache)."""
    return np.concatenate([barycentric(values, x, w, x_out[i:i + POINTS_PER_BLOCK])
                           for i in range(0, x_out.size, POINTS_PER_BLOCK)])


def insert_forces_accurate(scene, inner_regions) -> dict:
    r"""Insert loads integrated on the accurate solver's interpolants, with an error estimate.

    .. math::
        F_v(l) = 2\pi\int_0^l p_v\,z\,dl',\qquad
        F_{h,half} = 2\int_0^{L} p_h\,z\,dl

    On every smooth region of the method of characteristics whose inner end is the insert,
    the inner-end stress is the region's Chebyshev interpolant (:func:`psarc.solvers.
    characteristics.solve_characteristics`, ``inner_regions``); the integrals are Gauss-Legendre
    sums in the region's variable, on sub-intervals that end at the arcs and the regions' ends
    (the stress is smooth inside a region only). ``dl/dt`` is constant on each piece (the
    inner end moves along the insert line with the label). The quadrature is exact to rounding
    for the interpolant, so the error is that of the interpolant: the difference between the
    forces from the coarse and the fine interpolants, at least ``2 RTOL`` (the integration
    error of the traced characteristics, which both share; as the solver's own estimate).

    Parameters
    ----------
    scene : psarc.scene.Scene
        An insert3d scene.
    inner_regions : list of (Region, coarse, fine)
        From ``solve_characteristics(...)["inner_regions"]``.

    Returns
    -------
    dict
        ``cumulative_N`` (vertical force from the insert apex down to each insert arc of
        ``scene.r``, whole vessel), ``vertical_force_N``, ``horizontal_force_half_N`` [N]
        and ``force_error_estimate`` (largest difference of the two forces between the
        resolutions, relative to each force). [-]
    """
    fam = scene.family
    regs = [item for item in inner_regions
            if fam.pieces[item[0].j].name in ("apex zone", "insert")]
    arcs = scene.r[np.nonzero(_insert_rows(scene))[0]]
    rules = {m: _gauss_legendre(m) for m in (FORCE_GAUSS_POINTS, FORCE_GAUSS_POINTS_SHORT)}
    quadrature = []   # per region and rule: points, contacts and weights (both levels' own)
    for i, (reg, _, _) in enumerate(regs):
        piece = fam.pieces[reg.j]
        l_ends = _contacts(scene, [piece.t_lo, piece.t_hi])["l_m"]
        dl_dt = abs(l_ends[1] - l_ends[0]) / (piece.t_hi - piece.t_lo)
        inside = arcs[(arcs > reg.lo) & (arcs < reg.hi)]
        cuts = np.unique(np.concatenate([
            np.linspace(float(reg.var(reg.lo)), float(reg.var(reg.hi)),
                        FORCE_MIN_SUBINTERVALS + 1), reg.var(inside)]))
        short = np.diff(cuts) <= (cuts[-1] - cuts[0]) / (4 * FORCE_MIN_SUBINTERVALS)
        for m, sub in ((FORCE_GAUSS_POINTS, ~short), (FORCE_GAUSS_POINTS_SHORT, short)):
            if not sub.any():
                continue
            xg, wg = rules[m]
            a, b = cuts[:-1][sub, None], cuts[1:][sub, None]
            xq = 0.5 * (b - a) * xg[None, :] + 0.5 * (a + b)
            tq = reg.label(xq.ravel())
            wgt = (0.5 * (b - a) * wg[None, :]).ravel()
            wgt = (wgt if reg.t_sing is None else wgt * (tq - reg.t_sing)) * dl_dt
            quadrature.append([i, xq, tq, wgt, reg.label(cuts[:-1][sub])])
    # the contact points of all the quadrature points in one evaluation (element-wise: the
    # same values as one set at a time), then each set's own
    every = _contacts(scene, np.concatenate([q[2] for q in quadrature]))
    start = np.cumsum([0] + [q[2].size for q in quadrature])
    for q, lo, hi in zip(quadrature, start[:-1], start[1:], strict=True):
        q[2] = {k: v if k == "a_i" else v[lo:hi] for k, v in every.items()}
        q[3] = q[3] * q[2]["z_m"]
    results = []
    for level in (1, 2):   # 1: the coarse interpolants, 2: the fine ones
        lows, fv, fh = [], [], 0.0
        for i, xq, contacts, wgt, low in quadrature:
            x_n, w_n, vals = regs[i][1] if level == 1 else regs[i][2]
            surf = insert_surface(scene, None, _interpolated(vals, x_n, w_n, xq.ravel()),
                                  contacts)
            fv.append(scene.vessel_factor * (surf["p_v_Pa"] * wgt).reshape(xq.shape).sum(axis=1))
            lows.append(low)
            fh += 2.0 * float(np.sum(surf["p_h_Pa"] * wgt))
        results.append((np.concatenate(lows), np.concatenate(fv), fh))
    (_, fv1, h1), (lows, fv2, h2) = results
    v1, v2 = float(np.sum(fv1)), float(np.sum(fv2))
    # cumulative from the apex (the highest label) down to each arc: the sub-intervals above it
    tol = 1e-12 * max(1.0, float(np.max(np.abs(arcs))))
    order = np.argsort(lows, kind="stable")[::-1]                 # highest sub-interval first
    running = np.concatenate([[0.0], np.cumsum(fv2[order])])
    above = lows.size - np.searchsorted(lows[order][::-1], arcs - tol, side="left")
    cumulative = running[above]
    err = max(abs(v2 - v1) / max(abs(v2), 1e-300), abs(h2 - h1) / max(abs(h2), 1e-300))
    # the two interpolants share the tracer's tolerance: the same floor as the wall estimate
    err = max(err, ODE_ERROR_FACTOR * RTOL)
    return {"cumulative_N": cumulative, "vertical_force_N": v2, "horizontal_force_half_N": h2,
            "force_error_estimate": float(err)}


def insert_table(scene, sigma_eff, slices, inner_eff=None) -> pd.DataFrame:
    """Stresses along the insert surface and the cumulative loads, one row per arc on the insert.

    Columns: ``arc``, ``l_m`` (slant distance from the insert apex), ``z_m``, ``x_m`` (contact
    point), ``piece``, ``contact_deg`` (``psi``), ``sigma_R_Pa``, ``sigma_theta_Pa`` (innermost
    cell), ``sigma_n_Pa``, ``tau_Pa``, ``mobilised_friction_deg`` (``atan(tau/(sigma_n + T))``),
    ``p_vertical_Pa`` (downward load per unit surface: ``sigma_n sin a_i + tau cos a_i``),
    ``p_horizontal_Pa`` (inward: ``sigma_n cos a_i - tau sin a_i``), ``vertical_force_N``
    (cumulative from the apex, from the march's boundary fluxes: exact in the slice balance).

    ``inner_eff`` (accurate solver): the effective radial stress at the insert itself, one
    value per arc, used instead of the innermost cell; with ``slices=None`` the cumulative force
    is the trapezoidal integral ``2 pi int p_v z dl``.

    Parameters
    ----------
    scene : psarc.scene.Scene
        An insert3d scene.
    sigma_eff : ndarray, shape (n_arcs + 1, n_cells)
        Effective radial stress at the cell centres; its innermost column gives the insert
        stresses unless ``inner_eff`` is given. [Pa]
    slices : pandas.DataFrame or None
        The explicit march's slice table (its ``insert_support_N`` gives the force exactly).
    inner_eff : array_like, optional
        Effective radial stress at the insert itself, per arc (accurate solver). [Pa]

    Returns
    -------
    pandas.DataFrame
        The columns above; stresses in Pa, forces in N (whole vessel).
    """
    return pd.DataFrame(_insert_columns(scene, sigma_eff, slices, inner_eff))


def _insert_columns(scene, sigma_eff, slices, inner_eff):
    """The columns of :func:`insert_table`, a dict of arrays."""
    rows = np.nonzero(_insert_rows(scene))[0]
    t = scene.r[rows]
    sr = sigma_eff[rows, 0] if inner_eff is None else np.asarray(inner_eff, float)[rows]
    st = scene.k_ratio * sr
    surf = insert_surface(scene, t, sr)
    l, zq, xq, psi = surf["l_m"], surf["z_m"], surf["x_m"], surf["psi_rad"]
    sig_n, tau, pv, ph = surf["sigma_n_Pa"], surf["tau_Pa"], surf["p_v_Pa"], surf["p_h_Pa"]
    fam = scene.family
    names = [p.name for p in fam.pieces]
    # Cumulative vertical force: effective boundary flux of each step on the insert, minus the
    # isotropic part T over the projected area of the contact strip (docs/theory-insert.md I-7).
    if slices is not None:
        support_eff = slices["insert_support_N"].to_numpy()
        steps = rows[:-1]
        strip = scene.vessel_factor * 0.5 * (zq[1:] ** 2 - zq[:-1] ** 2)
        vf = np.concatenate([[0.0], np.cumsum(support_eff[steps] - scene.T * strip)])
    else:
        f = pv * zq
        vf = scene.vessel_factor * np.concatenate(
            [[0.0], np.cumsum(0.5 * (f[1:] + f[:-1]) * np.diff(l))]
        )
    return {
        "arc": rows, "l_m": l, "z_m": zq, "x_m": xq,
        "piece": [names[j] for j in _piece_index(fam, t).tolist()],
        "contact_deg": np.degrees(psi),
        "sigma_R_Pa": sr - scene.T, "sigma_theta_Pa": st - scene.T,
        "sigma_n_Pa": sig_n, "tau_Pa": tau,
        "mobilised_friction_deg": np.degrees(np.arctan2(tau, sig_n + scene.T)),
        "p_vertical_Pa": pv, "p_horizontal_Pa": ph,
        "vertical_force_N": vf,
    }


def insert_forces(table: pd.DataFrame, vessel_factor: float = 2.0 * math.pi) -> dict:
    """Total loads on the insert from its surface table. [N]

    * ``vertical_force_N``: from the march's boundary fluxes (last cumulative value);
    * ``vertical_force_trapz_N``: ``2 pi int p_v z dl`` by the trapezoidal rule (an independent
      check; the two differ by the first-order discretisation error);
    * ``horizontal_force_net_N``: 0 by axial symmetry;
    * ``horizontal_force_half_N``: resultant horizontal force on one half of the insert,
      ``2 int p_h z dl`` (what splits the insert into halves; a design value).

    Parameters
    ----------
    table : pandas.DataFrame or dict of array_like
        :func:`insert_table` (or its columns).
    vessel_factor : float
        From one radian to the whole vessel, ``2 pi``. [-]

    Returns
    -------
    dict
        The forces above. [N]
    """
    l, z, pv, ph, vf = (np.asarray(table[k], dtype=float) for k in (
        "l_m", "z_m", "p_vertical_Pa", "p_horizontal_Pa", "vertical_force_N"))
    return {
        "vertical_force_N": float(vf[-1]),
        "vertical_force_trapz_N": float(vessel_factor * np.trapezoid(pv * z, l)),
        "horizontal_force_net_N": 0.0,
        "horizontal_force_half_N": float(2.0 * np.trapezoid(ph * z, l)),
    }


def projected_area_estimate(mean_vertical_stress_Pa: float, base_radius_m: float) -> float:
    r"""Simplest insert load: the vertical stress at the insert level on its projected area. [N]

    .. math:: F_v \approx \sigma_v \,\pi b_i^2

    The estimate of the classical slice methods (a rigid plug over the insert, no arching
    onto it, no friction on its surface): e.g. Schulze, *Powders and Bulk Solids* (2008), the
    section on loads on inserts, where it is the starting point before arching corrections.

    Parameters
    ----------
    mean_vertical_stress_Pa : float
        Mean vertical stress at the insert level. [Pa]
    base_radius_m : float
        Radius of the insert base ``b_i``. [m]

    Returns
    -------
    float
        The vertical force on the insert. [N]
    """
    return mean_vertical_stress_Pa * math.pi * base_radius_m ** 2


def plain_cone_mean_vertical_stress(cone_result, height_m: float) -> float:
    """Mean vertical stress of a plain cone (``psarc.solve('cone3d')``) on the arc whose wall
    contact is at ``height_m``: total vertical force / (pi z_w^2). [Pa]

    Parameters
    ----------
    cone_result : psarc.Result
        A ``cone3d`` result.
    height_m : float
        Height of the wall contact of the arc above the apex. [m]

    Returns
    -------
    float
        The mean vertical stress. [Pa]
    """
    w = cone_result.wall.sort_values("x_m")
    force = np.interp(height_m, w["x_m"], w["vertical_force_N"])
    z_w = height_m * math.tan(math.radians(cone_result.inputs["alpha_deg"]))
    return float(force / (math.pi * z_w ** 2))


def insert_summary(scene, table, slices) -> dict:
    """Totals for ``Result.meta``: insert forces and the contact range.

    Parameters
    ----------
    scene : psarc.scene.Scene
        An insert3d scene.
    table : pandas.DataFrame or dict of array_like
        :func:`insert_table` (or its columns).
    slices : pandas.DataFrame or None
        The explicit march's slice table.

    Returns
    -------
    dict
        ``insert_*`` forces [N] and the end of the apex zone ``insert_apex_zone_end_l_m`` [m].
    """
    out = {f"insert_{k}": v for k, v in insert_forces(table, scene.vessel_factor).items()}
    zone = [p for p in scene.family.pieces if p.name == "apex zone"][0]
    out["insert_apex_zone_end_l_m"] = float(zone.t_hi - zone.t_lo)  # l = t_hi - t in the zone
    return out


# ---- rat hole ----------------------------------------------------------------------------
def unconfined_yield_strength(cohesion_Pa: float, phi_deg: float) -> float:
    r"""Unconfined yield strength of a Mohr-Coulomb solid. [Pa]

    .. math:: \sigma_c = \frac{2 c \cos\phi}{1 - \sin\phi} = (J - 1)\,T

    (``J`` Mohr-Coulomb, ``T = c/tan(phi)``).

    Parameters
    ----------
    cohesion_Pa, phi_deg : float
        Cohesion ``c`` [Pa] and effective angle of internal friction [deg] of the
        Mohr-Coulomb yield locus.

    Returns
    -------
    float
        ``sigma_c``. [Pa]

    Examples
    --------
    >>> round(unconfined_yield_strength(1000.0, 30.0), 6)
    3464.101615
    """
    ph = math.radians(phi_deg)
    return 2.0 * cohesion_Pa * math.cos(ph) / (1.0 - math.sin(ph))


def jenike_rathole_diameter(sigma_c_Pa: float, rho_kg_m3: float, g: float, G: float) -> float:
    r"""Jenike's critical rat-hole diameter ``D_f = G(phi) sigma_c / (rho g)``. [m]

    Rat holes narrower than ``D_f`` can be stable (Jenike 1964, Bulletin 123, Utah Engineering
    Experiment Station: the rathole function ``G(phi_t)`` is given there as a chart of the
    effective angle of internal friction). ``G`` is an input here because the chart is not
    reproduced in this project: read it from the source.

    Parameters
    ----------
    sigma_c_Pa : float
        Unconfined yield strength (:func:`unconfined_yield_strength`). [Pa]
    rho_kg_m3 : float
        Bulk density. [kg/m3]
    g : float
        Gravitational acceleration. [m/s2]
    G : float
        Jenike's rathole function ``G(phi_t)``, read from his chart. [-]

    Returns
    -------
    float
        ``D_f``. [m]
    """
    if G <= 0.0:
        raise ValueError(f"G must be positive (Jenike's rathole function), got {G}")
    return G * sigma_c_Pa / (rho_kg_m3 * g)


def rathole_table(scene, sigma_eff, inner_sigma_eff) -> pd.DataFrame:
    """Stress state at the rat-hole (free) surface, one row per arc.

    Columns: ``arc``, ``l_m`` (distance from the outlet edge along the surface), ``z_m``,
    ``x_m``, ``diameter_m``, ``angle_to_normal_deg`` (angle between the arc tangent and the
    surface normal: 0 by the free-surface condition), ``sigma_normal_Pa`` (= sigma_theta at the
    surface: 0), ``tau_Pa`` (0: a principal plane), ``sigma_along_Pa`` (= sigma_R at the
    surface), ``sigma_phi_eq_Pa`` (hoop stress from the horizontal balance, innermost cells),
    ``sigma_phi_hvk_Pa`` (Haar-von Karman closure of :mod:`psarc.azimuthal`, ``sigma_phi =
    sigma_theta``: 0 at a free surface),
    ``sigma_R_cell_Pa`` (the innermost cell), ``stability_index`` (:func:`stress_ratio_utilisation`
    of the surface state ``(0, sigma_R, sigma_phi_eq)``: > 1, the surface cannot carry it).

    Parameters
    ----------
    scene : psarc.scene.Scene
        A rathole3d scene.
    sigma_eff : ndarray, shape (n_arcs + 1, n_cells)
        Effective radial stress at the cell centres, for the hoop stress next to the
        surface. [Pa]
    inner_sigma_eff : float
        The free-surface value ``T / k``. [Pa]

    Returns
    -------
    pandas.DataFrame
        The columns above, one row per arc.
    """
    fam = scene.family
    piece = fam.pieces[0]
    o = np.asarray(piece.origin)
    d = np.asarray(piece.direction)
    zq, xq = fam.points(scene.r, np.array([0.0]))
    zq, xq = zq[:, 0], xq[:, 0]
    tz, tx = fam.eta_derivatives(scene.r, np.array([0.0]))
    tang = np.stack([tz[:, 0], tx[:, 0]], axis=1)
    tang /= np.linalg.norm(tang, axis=1)[:, None]
    normal = np.array([d[1], -d[0]])  # into the solid (away from the axis)
    cross = tang[:, 0] * normal[1] - tang[:, 1] * normal[0]
    ang = np.degrees(np.arctan2(np.abs(cross), np.abs(tang @ normal)))
    s_theta_b = scene.k_ratio * inner_sigma_eff - scene.T
    s_R_b = inner_sigma_eff - scene.T
    hoop = hoop_stress_equilibrium(scene, sigma_eff, inner=True)
    hvk = (
        float(haar_von_karman(inner_sigma_eff, scene.k_ratio * inner_sigma_eff, scene.state))
        - scene.T
    )
    J_mc = mat.material_ratio_mohr_coulomb(scene.inputs["phi_deg"])
    return pd.DataFrame(
        {
            "arc": np.arange(scene.r.size),
            "l_m": (zq - o[0]) * d[0] + (xq - o[1]) * d[1],
            "z_m": zq,
            "x_m": xq,
            "diameter_m": 2.0 * zq,
            "angle_to_normal_deg": ang,
            "sigma_normal_Pa": np.full(scene.r.size, s_theta_b),
            "tau_Pa": np.zeros(scene.r.size),
            "sigma_along_Pa": np.full(scene.r.size, s_R_b),
            "sigma_phi_eq_Pa": hoop,
            "sigma_phi_hvk_Pa": np.full(scene.r.size, hvk),
            "sigma_R_cell_Pa": sigma_eff[:, 0] - scene.T,
            "stability_index": stress_ratio_utilisation(
                np.full(scene.r.size, s_theta_b), np.full(scene.r.size, s_R_b), hoop, J_mc, scene.T
            ),
        }
    )


def stress_ratio_utilisation(s1, s2, s3, J_mc: float, T: float):
    r"""Mohr-Coulomb utilisation of a stress state from the ratio of its principal stresses. [-]

    .. math:: U = \frac{\sigma_{max} + T}{J_{MC} (\sigma_{min} + T)}

    ``U = 1`` at yield, ``U < 1`` below, ``U > 1`` beyond (inf when ``sigma_min + T <= 0``: tension
    beyond the tensile strength). For a free surface ``sigma_min = 0`` and ``U <= 1`` is
    ``sigma_max <= sigma_c`` (``(J - 1) T = sigma_c``). Stresses in Pa (real), ``T`` in Pa.

    Parameters
    ----------
    s1, s2, s3 : array_like
        The principal stresses (real, in any order). [Pa]
    J_mc : float
        Mohr-Coulomb material ratio ``(1 + sin phi)/(1 - sin phi)``. [-]
    T : float
        Tensile parameter. [Pa]

    Returns
    -------
    ndarray
        ``U``. [-]
    """
    st = np.stack([np.asarray(s1, float), np.asarray(s2, float), np.asarray(s3, float)])
    lo, hi = st.min(axis=0) + T, st.max(axis=0) + T
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(lo > 0.0, hi / (J_mc * np.where(lo > 0.0, lo, 1.0)), np.inf)


def stability_index(s1, s2, s3, J_mc: float, T: float):
    """Deprecated name of :func:`stress_ratio_utilisation` (the rat-hole stability index of
    docs/rathole.md is :func:`psarc.rathole.stability_index`). [-]

    Parameters
    ----------
    s1, s2, s3, J_mc, T
        As :func:`stress_ratio_utilisation` ([Pa], [Pa], [Pa], [-], [Pa]).
    """
    import warnings

    warnings.warn("psarc.loads.stability_index is deprecated: use "
                  "psarc.loads.stress_ratio_utilisation", DeprecationWarning, stacklevel=2)
    return stress_ratio_utilisation(s1, s2, s3, J_mc, T)


# ---- the tables of a scene's inner surface ----------------------------------------------------
def _insert_loads(scene, sigma_eff, slices, inner_eff, inner_regions=None):
    columns = _insert_columns(scene, sigma_eff, slices, inner_eff)   # one table, built once
    meta = insert_summary(scene, columns, slices)
    if inner_regions is not None:   # accurate: integrate the solver's interpolants
        acc = insert_forces_accurate(scene, inner_regions)
        columns["vertical_force_N"] = acc["cumulative_N"]
        meta.update({"insert_vertical_force_N": acc["vertical_force_N"],
                     "insert_horizontal_force_half_N": acc["horizontal_force_half_N"],
                     "insert_force_error_estimate": acc["force_error_estimate"]})
    return {"insert": pd.DataFrame(columns)}, meta


def _rathole_loads(scene, sigma_eff, slices, inner_eff, inner_regions=None):
    table = rathole_table(scene, sigma_eff, scene.inner_sigma_eff)
    p = scene.inputs
    meta = {"sigma_c_Pa": unconfined_yield_strength(p["cohesion_Pa"], p["phi_deg"]),
            "max_stability_index": float(table["stability_index"].max()),
            "rathole_half_angle_deg": math.degrees(abs(scene.family.pieces[0].theta_c)),
            "arc_orientation": "concave down" if scene.family.s == 1 else "concave up"}
    return {"rathole": table}, meta


#: Tables of each kind of inner surface (``Scene.inner``): the axis of a centred family has none.
SURFACES = {"insert": _insert_loads, "rathole": _rathole_loads}


def surface_loads(scene, sigma_eff, slices=None, inner_eff=None, inner_regions=None):
    """The tables and totals of the scene's inner surface (insert or rat hole).

    Parameters
    ----------
    scene : psarc.scene.Scene
        An annular scene; ``scene.inner`` names its inner surface.
    sigma_eff : ndarray, shape (n_arcs + 1, n_cells)
        Effective radial stress at the cell centres. [Pa]
    slices : pandas.DataFrame, optional
        The explicit march's slice balance (its boundary fluxes give the insert force exactly).
    inner_eff : ndarray, optional
        Accurate solver: the effective radial stress at the inner surface itself, per arc. [Pa]
    inner_regions : list, optional
        Accurate solver: its interpolants of the inner-end stress (``solve_characteristics``);
        an insert's forces are then integrated on them (:func:`insert_forces_accurate`).

    Returns
    -------
    tables : dict of str -> pandas.DataFrame
        ``{"insert": insert_table}`` or ``{"rathole": rathole_table}``.
    meta : dict
        Totals for ``Result.meta``.
    """
    make = SURFACES.get(scene.inner)
    if make is None:
        return {}, {}
    return make(scene, sigma_eff, slices, inner_eff, inner_regions)
