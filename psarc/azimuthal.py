"""Azimuthal (hoop) stress of the axisymmetric PSA field, and the closures it is compared with.

The vertical balance that the march solves does not contain the hoop stress ``sigma_phi``. The
horizontal (radial) balance of the axisymmetric field (docs/theory-3d.md section 1)

    d(sigma_zz)/dz + d(sigma_zx)/dx + (sigma_zz - sigma_phi)/z = 0

then fixes it from the computed in-plane field: ``sigma_phi = sigma_zz + z (d sigma_zz/dz +
d sigma_zx/dx)``, with ``sigma_zz = sigma_theta cos^2(theta) + sigma_R sin^2(theta)`` and
``sigma_zx = s sin(theta) cos(theta) (sigma_R - sigma_theta)`` in the arc geometry. On the axis
(``z = 0``) regularity gives ``sigma_phi = sigma_zz = sigma_theta``.

The closures the thesis compared (its eqs. 62-68), selectable by name in :func:`closure`:
``"haar_von_karman"``, ``"rankine"``, ``"mean"``, ``"conical_yield"``; and the material ratio
from the conical yield function (the analogue of its eq. 70), :func:`J_conical_yield`.

All stress functions take and return *effective* stresses (``s' = s + T``) unless they say
otherwise; the hoop balance is unchanged by the shift because ``T`` is uniform.
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

from .geometry import SILO, CentredFamily
from .material import check_state
from .scene import Differences
from .solvers.chebyshev import (
    interpolate_parity,
    parity_diff_matrices,
)
from .solvers.spectral import (
    DEFAULT_MODES,
    horizontal_balance_operators,
    semi_discrete_system,
    solve_nodes,
    stress_rotation_coefficients,
)

CLOSURES = ("haar_von_karman", "rankine", "mean", "conical_yield")


# ---- the equilibrium value -----------------------------------------------------------------
def cartesian_in_plane(sigma_R, sigma_theta, theta, s):
    r"""Cartesian components of the in-plane stress of an arc field. [Pa]

    .. math::
        \sigma_{zz} = \sigma_\theta\cos^2\theta + \sigma_R\sin^2\theta,\quad
        \sigma_{xx} = \sigma_\theta\sin^2\theta + \sigma_R\cos^2\theta,\quad
        \sigma_{zx} = s\sin\theta\cos\theta\,(\sigma_R - \sigma_\theta)

    from ``sigma = sigma_theta t t + sigma_R n n`` with the arc normal ``n = (s sin, cos)`` and
    tangent ``t = (cos, -s sin)`` (``s = +1`` concave down, ``-1`` concave up;
    docs/theory-3d.md eq. 1.2). Compressive-positive.

    Parameters
    ----------
    sigma_R, sigma_theta : array_like
        Radial and tangential stress of the arcs (real or effective, the same for all). [Pa]
    theta : array_like
        Angle of the arc normal from the vertical. [rad]
    s : {1, -1}
        Arc orientation.

    Returns
    -------
    (sigma_zz, sigma_xx, sigma_zx) : tuple of ndarray [Pa]
    """
    st, ct = np.sin(theta), np.cos(theta)
    sR, sT = np.asarray(sigma_R, dtype=float), np.asarray(sigma_theta, dtype=float)
    return sT * ct * ct + sR * st * st, sT * st * st + sR * ct * ct, s * st * ct * (sR - sT)


def sigma_phi_equilibrium(family: CentredFamily, k_ratio: float, r, eta, sigma, dsigma_dr,
                          dsigma_deta):
    r"""Hoop stress from the horizontal balance of an axisymmetric arc field. [Pa]

    .. math::
        \sigma_\phi = \sigma_{zz} + z\left(\frac{\partial\sigma_{zz}}{\partial z}
            + \frac{\partial\sigma_{zx}}{\partial x}\right),\qquad
        \frac{\partial f}{\partial z} = \frac{f_r x_\eta - f_\eta x_r}{\mathcal J},\quad
        \frac{\partial f}{\partial x} = \frac{f_\eta z_r - f_r z_\eta}{\mathcal J},\quad
        \mathcal J = z_r x_\eta - z_\eta x_r

    with ``sigma_zz = a(eta) sigma_R'``, ``sigma_zx = c(eta) sigma_R'``,
    ``a = k cos^2 theta + sin^2 theta``, ``c = s (1 - k) sin theta cos theta``
    (docs/theory-3d.md eqs. 1.3-1.5). On the axis ``z = 0`` it returns ``sigma_zz =
    sigma_theta`` exactly (regularity).

    Parameters
    ----------
    family : CentredFamily
        The arc family (the geometry; ``axisymmetric`` is not consulted).
    k_ratio : float
        ``sigma_theta' / sigma_R'`` (J passive, 1/J active). [-]
    r : array_like, shape (n_rows,)
        Arc labels. [m]
    eta : array_like, shape (n,)
        Points along the arcs, 0 (axis) to 1 (wall). [-]
    sigma, dsigma_dr, dsigma_deta : ndarray, shape (n_rows, n)
        Effective radial stress and its derivatives along the theta-lines (``d/dr`` at fixed
        eta) and along the arcs (``d/deta`` at fixed r). [Pa], [Pa/m], [Pa]

    Returns
    -------
    ndarray, shape (n_rows, n)
        Effective hoop stress ``sigma_phi'``. [Pa]
    """
    r = np.atleast_1d(np.asarray(r, dtype=float))
    eta = np.asarray(eta, dtype=float)
    th = family.theta(eta)
    a = k_ratio * np.cos(th) ** 2 + np.sin(th) ** 2
    z, _ = family.points(r, eta)
    return a * sigma + z * horizontal_divergence(family, k_ratio, r, eta, sigma, dsigma_dr,
                                                 dsigma_deta)


def horizontal_divergence(family: CentredFamily, k_ratio: float, r, eta, sigma, dsigma_dr,
                          dsigma_deta):
    r"""``d(sigma_zz)/dz + d(sigma_zx)/dx`` of an arc field, by the chain rule (1.5). [Pa/m]

    In plane strain the horizontal balance requires it to vanish; the march does not impose
    it, so its value is the model's residual there (docs/theory-3d.md section 1.7a), a
    measure of the approximation, not an error of the code. In 3D it equals
    ``(sigma_phi - sigma_zz)/z``.

    Parameters
    ----------
    family, k_ratio, r, eta, sigma, dsigma_dr, dsigma_deta
        As in :func:`sigma_phi_equilibrium`: the arc family, ``k`` [-], the labels [m] and
        positions [-] of the values, the effective radial stress [Pa] and its derivatives
        along the labels [Pa/m] and across the arcs [Pa].

    Returns
    -------
    ndarray
        The divergence at every point. [Pa/m]
    """
    r = np.atleast_1d(np.asarray(r, dtype=float))
    eta = np.asarray(eta, dtype=float)
    k = k_ratio
    a, c, a_eta, c_eta = stress_rotation_coefficients(family, k, eta)
    z_eta, x_eta = family.eta_derivatives(r, eta)
    z_r, x_r = family.r_derivatives(eta)
    jac = z_r * x_eta - z_eta * x_r
    zz_r, zz_eta = a * dsigma_dr, a_eta * sigma + a * dsigma_deta
    zx_r, zx_eta = c * dsigma_dr, c_eta * sigma + c * dsigma_deta
    return (zz_r * x_eta - zz_eta * x_r) / jac + (zx_eta * z_r - zx_r * z_eta) / jac


def horizontal_residual_spectral(scene, eta, n_modes: int | None = None, nodes=None, out=None,
                                 system=None):
    """Plane-strain horizontal-balance residual on every arc of a scene, spectral. [Pa/m]

    :func:`horizontal_divergence` of the spectral solution (:func:`spectral_derivatives`),
    evaluated as one matrix product of the node values
    (:func:`psarc.solvers.spectral.horizontal_balance_operators`).

    Parameters
    ----------
    scene : psarc.scene.Scene
        A plane-strain centred scene.
    eta : array_like
        Positions across the arcs. [-]
    n_modes : int, optional
        Modes of the spectral solution (default 24). [-]
    nodes : ndarray, optional
        Node values already computed with ``n_modes`` modes (as :func:`sigma_phi_spectral`).
    out : ndarray, shape (n_arcs + 1, len(eta)), optional
        C-contiguous array to write the result into. [Pa/m]
    system : tuple, optional
        The scene's :func:`psarc.solvers.spectral.semi_discrete_system` at the nodes' count,
        if already formed (``solve_accurate(...)["system"]``).

    Returns
    -------
    ndarray, shape (n_arcs + 1, len(eta))
        The residual (``out`` if given). [Pa/m]
    """
    m = DEFAULT_MODES + max(4, DEFAULT_MODES // 2) if n_modes is None else int(n_modes)
    nodes = solve_nodes(scene, m) if nodes is None else nodes
    ops = horizontal_balance_operators(scene.family, scene.k_ratio, scene.gamma, scene.r,
                                       nodes.shape[1], eta, system)
    out = _applied(nodes, ops, "div", out)
    out /= ops["L"][:, None]
    return out


#: Rows per block of an element-wise update of a field-sized array (a few tens of kB: the
#: temporaries stay in the cache and no field-sized temporary is made).
ROWS_PER_BLOCK = 256


def _applied(nodes, ops, name, out=None):
    """``nodes @ ops[name]`` plus its rank-one forcing ``g f^T``, in one array (``out`` if
    given), the forcing added by blocks of rows. [Pa or Pa]"""
    out = np.matmul(nodes, ops[name], out=out)
    g, f = ops[f"{name}_forcing"]
    for i in range(0, out.shape[0], ROWS_PER_BLOCK):
        out[i:i + ROWS_PER_BLOCK] += np.multiply.outer(g[i:i + ROWS_PER_BLOCK], f)
    return out


def spectral_derivatives(family: CentredFamily, k_ratio: float, gamma: float, r, nodes, eta):
    """``(sigma, d sigma/dr, d sigma/deta)`` at ``eta`` from the accurate solver's node values.

    ``nodes`` (shape ``(n_rows, m)``) are the effective radial stresses at the ``m`` positive
    Chebyshev nodes of every arc ``r`` (:func:`psarc.solvers.spectral.solve_nodes`). The ``eta``
    derivative is that of the even interpolant; the ``r`` derivative is the right side of the
    semi-discrete system itself, ``d sigma/d tau = M sigma + exp(gamma_tau tau) q``
    (``tau = r`` silo, ``ln r`` hopper), so it is as accurate as the solution (docs/theory-3d.md
    section 1.4).

    Parameters
    ----------
    family : psarc.geometry.CentredFamily
        The family of the scene the nodes were solved on.
    k_ratio, gamma : float
        Its ``sigma_theta' / sigma_R'`` [-] and unit weight ``rho g`` [N/m3].
    r : array_like
        Arc labels of the rows of ``nodes``. [m]
    nodes : ndarray, shape (n_rows, m)
        Effective radial stress at the half nodes of every arc. [Pa]
    eta : array_like
        Positions across the arcs to evaluate at. [-]

    Returns
    -------
    sigma, dsigma_dr, dsigma_deta : ndarray, shape (n_rows, len(eta))
        [Pa], [Pa/m], [Pa].
    """
    nodes = np.atleast_2d(nodes)
    m = nodes.shape[1]
    r = np.atleast_1d(np.asarray(r, dtype=float))
    M, q, _ = semi_discrete_system(family, k_ratio, gamma, m)
    D_even, _ = parity_diff_matrices(m)
    if family.kind == SILO:
        d_dr = nodes @ M.T + q[None, :]
    else:
        d_dr = (nodes @ M.T + r[:, None] * q[None, :]) / r[:, None]
    d_deta = nodes @ D_even.T
    return (interpolate_parity(nodes, m, eta, 1), interpolate_parity(d_dr, m, eta, 1),
            interpolate_parity(d_deta, m, eta, -1))


def sigma_phi_spectral(scene, eta, n_modes: int | None = None, nodes=None, out=None,
                       system=None):
    """Effective hoop stress on every arc of a scene at ``eta``, from the spectral solution. [Pa]

    ``nodes`` may pass node values already computed with ``n_modes`` modes (e.g. a
    non-uniform top condition, :mod:`psarc.vessel`); otherwise the scene is solved here.

    Parameters
    ----------
    scene : psarc.scene.Scene
        An axisymmetric centred scene.
    eta : array_like
        Positions across the arcs. [-]
    n_modes : int, optional
        Modes of the spectral solution (default 24). [-]
    nodes : ndarray, optional
        Node values computed with ``n_modes`` modes. [Pa]
    out : ndarray, shape (n_arcs + 1, len(eta)), optional
        C-contiguous array to write the result into. [Pa]
    system : tuple, optional
        The scene's :func:`psarc.solvers.spectral.semi_discrete_system` at the nodes' count,
        if already formed (``solve_accurate(...)["system"]``).

    Returns
    -------
    ndarray, shape (n_arcs + 1, len(eta))
        Effective hoop stress (``out`` if given). [Pa]
    """
    m = DEFAULT_MODES + max(4, DEFAULT_MODES // 2) if n_modes is None else int(n_modes)
    nodes = solve_nodes(scene, m) if nodes is None else nodes
    ops = horizontal_balance_operators(scene.family, scene.k_ratio, scene.gamma, scene.r,
                                       nodes.shape[1], eta, system)
    return _applied(nodes, ops, "hoop", out)


def sigma_phi_finite_difference(scene, eta, sigma):
    """Effective hoop stress from a cell-centred explicit field by finite differences. [Pa]

    ``d/dr`` by second-order differences on the (possibly non-uniform) arc labels, ``d/deta``
    by central differences with the field mirrored about the axis (it is even in eta), one-sided
    second order at the wall (docs/theory-3d.md section 1.5). First order overall, as the
    explicit field it differentiates.

    Parameters
    ----------
    scene : psarc.scene.Scene
        An axisymmetric centred scene.
    eta : array_like
        The cell centres of the field. [-]
    sigma : ndarray, shape (n_arcs + 1, n_cells)
        Effective radial stress of the explicit march. [Pa]

    Returns
    -------
    ndarray, shape (n_arcs + 1, n_cells)
        Effective hoop stress. [Pa]
    """
    eta = np.asarray(eta, dtype=float)
    rows = sigma.shape[0]
    d_dr = np.gradient(sigma, scene.r, axis=0, edge_order=2 if rows > 2 else 1)
    ext_eta = np.concatenate([-eta[:1], eta])
    ext = np.concatenate([sigma[:, :1], sigma], axis=1)
    d_deta = np.gradient(ext, ext_eta, axis=1, edge_order=2 if eta.size > 1 else 1)[:, 1:]
    return sigma_phi_equilibrium(scene.family, scene.k_ratio, scene.r, eta, sigma, d_dr, d_deta)


# ---- closures --------------------------------------------------------------------------------
def hoop_stress_equilibrium(scene, sigma_eff, geometry=None, out=None, inner=False):
    r"""Hoop stress from the horizontal (radial) balance, at every cell centre. [Pa, real]

    .. math:: \sigma_\phi = \sigma_{zz} + z\left(\partial_z\sigma_{zz} +
    \partial_x\sigma_{zx}\right)

    with the in-plane Cartesian stresses from ``sigma_R``, ``sigma_theta`` and the arc angle;
    derivatives in the (label, eta) grid by second-order finite differences (also at the
    ends) and the chain rule. It is the equilibrium value the march does not use (the march is
    the vertical balance): a post-processed estimate, first-order accurate like the field.
    Computed by blocks of arcs (each with the neighbours of its differences: the values of
    one pass, without field-sized temporaries).

    Parameters
    ----------
    scene : psarc.scene.Scene
        An annular scene (insert, rat hole).
    sigma_eff : ndarray, shape (n_arcs + 1, n_cells)
        Effective radial stress at the cell centres. [Pa]
    geometry : tuple of ndarray, optional
        ``(theta, z, x)`` at the cell centres (``scene.family.theta`` and ``.points``), if
        already computed. [rad], [m], [m]
    out : ndarray, shape (n_arcs + 1, n_cells), optional
        Array to write the result into. [Pa]
    inner : bool, optional
        Only the innermost cells (the first column), from the three innermost ones (its
        differences): shape ``(n_arcs + 1,)``.

    Returns
    -------
    ndarray, shape (n_arcs + 1, n_cells)
        The real hoop stress (``out`` if given). [Pa]
    """
    fam, t = scene.family, scene.r
    eta, sigma = (scene.eta_centres[:3], sigma_eff[:, :3]) if inner else (scene.eta_centres,
                                                                           sigma_eff)
    th, z, x = (fam.theta(eta, t), *fam.points(t, eta)) if geometry is None else geometry
    out = np.empty(sigma.shape) if out is None else out
    d_t, d_eta = Differences(t), Differences(eta)
    for i0, i1, lo, hi in d_t.blocks(ROWS_PER_BLOCK):
        rows, own = slice(lo, hi), slice(i0 - lo, i1 - lo)
        sR, sT = sigma[rows], scene.k_ratio * sigma[rows]
        st, ct = np.sin(th[rows]), np.cos(th[rows])
        # n = (sin th, s cos th) carries sigma_R, tangent (cos th, -s sin th) sigma_theta.
        s_zz = sR * st * st + sT * ct * ct
        s_zx = fam.s * (sR - sT) * st * ct

        def grad(f, lo=lo, i0=i0, i1=i1, own=own):  # d/dt and d/deta at the block's arcs
            return d_t.rows(f, lo, i0, i1), d_eta.columns(f[own])

        (z_t, z_e), (x_t, x_e) = grad(z[rows]), grad(x[rows])
        jac = z_t * x_e - z_e * x_t
        (a_t, a_e), (c_t, c_e) = grad(s_zz), grad(s_zx)
        # d(s_zz)/dz + d(s_zx)/dx by the chain rule
        hoop = s_zz[own] + z[i0:i1] * ((a_t * x_e - a_e * x_t) / jac
                                       + (-c_t * z_e + c_e * z_t) / jac)
        np.subtract(hoop, scene.T, out=out[i0:i1])
    return out[:, 0] if inner else out


def haar_von_karman(sigma_R_eff, sigma_theta_eff, state: str):
    r"""Haar-von Karman closure: the hoop stress equals one in-plane principal stress. [Pa]

    .. math:: \sigma_\phi' = \sigma_\theta'\ \text{(both states)}

    Passive: the arc stress is the major principal stress, so this is Jenike's converging-flow
    choice ``sigma_phi = sigma_1``; active: the arc stress is the minor one, ``sigma_phi =
    sigma_3``. In both states it is the stress that regularity imposes on the axis
    (``sigma_phi = sigma_zz = sigma_theta`` at ``z = 0``), which is why it is chosen per state
    this way (docs/theory-3d.md section 2.1).

    Parameters
    ----------
    sigma_R_eff, sigma_theta_eff : array_like
        Effective in-plane stresses. [Pa]
    state : {"passive", "active"}
        Flow state.

    Returns
    -------
    ndarray
        Effective hoop stress. [Pa]
    """
    check_state(state)
    return np.broadcast_arrays(np.asarray(sigma_theta_eff, dtype=float),
                               np.asarray(sigma_R_eff, dtype=float))[0].copy()


def rankine(sigma_R_eff, ratio: float):
    r"""Rankine-type closure: a fixed ratio of the hoop to the radial (arc-normal) stress. [Pa]

    .. math:: \sigma_\phi' = K\,\sigma_R'

    Parameters
    ----------
    sigma_R_eff : array_like
        Effective radial stress. [Pa]
    ratio : float
        ``K > 0``. With the state's Rankine ratio ``K = k`` (J passive, 1/J active) it equals
        the Haar-von Karman choice; the option exists for a measured or assumed K. [-]
    """
    if not (ratio > 0.0 and math.isfinite(ratio)):
        raise ValueError(
            f"ratio must be positive and finite (sigma_phi = ratio * sigma_R), got {ratio!r}"
        )
    return ratio * np.asarray(sigma_R_eff, dtype=float)


def mean_in_plane(sigma_R_eff, sigma_theta_eff):
    r"""Mean closure: ``sigma_phi' = (sigma_R' + sigma_theta')/2``. [Pa]

    Parameters
    ----------
    sigma_R_eff, sigma_theta_eff : array_like
        Effective in-plane stresses. [Pa]

    Returns
    -------
    ndarray
        Effective hoop stress. [Pa]
    """
    return 0.5 * (np.asarray(sigma_R_eff, dtype=float) + np.asarray(sigma_theta_eff, dtype=float))


def cone_slope(phi_deg: float) -> float:
    r"""Slope ``M`` of the conical yield function, plane-strain normalisation. [-]

    .. math:: M = \sqrt{3}\,\sin\phi

    The cone ``q = M p'`` (``q = sqrt(3 J_2)``, ``p' = I_1'/3``) then coincides with the
    Mohr-Coulomb relation of the same ``phi`` when the intermediate stress is the mean of the
    other two, the plane state on which the model's in-plane ratio ``J`` is built, so the 2D
    model and the 3D closure share one angle of friction (docs/theory-3d.md section 2.4).
    It lies between the triaxial-extension (``6 sin/(3 + sin)``) and triaxial-compression
    (``6 sin/(3 - sin)``) matches.

    Parameters
    ----------
    phi_deg : float
        Effective angle of internal friction. [deg]

    Examples
    --------
    >>> round(cone_slope(30.0), 12)
    0.866025403784
    """
    if not 0.0 <= phi_deg < 90.0:
        raise ValueError(f"phi_deg must be in [0, 90), got {phi_deg!r}")
    return math.sqrt(3.0) * math.sin(math.radians(phi_deg))


def conical_yield(sigma_R_eff, sigma_theta_eff, phi_deg: float, M: float | None = None):
    r"""Conical (extended von Mises / Drucker-Prager) closure: ``sigma_phi`` on the cone. [Pa]

    .. math::
        q^2 = M^2 p'^2,\quad q^2 = a^2 + b^2 + y^2 - ab - by - ya,\quad p' = (a + b + y)/3

    with ``a = sigma_R'``, ``b = sigma_theta'``, ``y = sigma_phi'``: the quadratic
    ``(1 - m) y^2 - (1 + 2m)(a + b) y + a^2 + b^2 - ab - m (a + b)^2 = 0``, ``m = M^2/9``.
    Of its roots, those between the in-plane principal stresses are admissible (outside,
    ``sigma_phi`` would become the major or minor stress and break the in-plane Mohr-Coulomb
    ratio); the one nearest ``sigma_theta'`` (the axis value) is returned.

    Parameters
    ----------
    sigma_R_eff, sigma_theta_eff : array_like
        Effective in-plane principal stresses. [Pa]
    phi_deg : float
        Angle of internal friction, for the default slope :func:`cone_slope`. [deg]
    M : float, optional
        Slope of the cone, ``0 < M < 3``; default ``sqrt(3) sin(phi)``. [-]

    Notes
    -----
    With the default slope and the Mohr-Coulomb ratio the admissible root is the mean of the
    in-plane stresses exactly (the normalisation is chosen so); with ``J`` from
    :func:`J_conical_yield` it is ``sigma_theta'`` (Haar-von Karman). Other slopes give other
    fixed ratios.

    Raises
    ------
    ValueError
        If no admissible root exists: the in-plane ratio lies outside the cone.
    """
    M = cone_slope(phi_deg) if M is None else float(M)
    if not 0.0 < M < 3.0:
        raise ValueError(
            f"M must be in (0, 3) (the cone must contain the hydrostatic axis only), got {M!r}"
        )
    a = np.asarray(sigma_R_eff, dtype=float)
    b = np.asarray(sigma_theta_eff, dtype=float)
    m = M * M / 9.0
    qa, qb, qc = 1.0 - m, -(1.0 + 2.0 * m) * (a + b), a * a + b * b - a * b - m * (a + b) ** 2
    disc = qb * qb - 4.0 * qa * qc
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    tol = 1e-9 * np.maximum(np.abs(hi), 1e-300)
    root_disc = np.sqrt(np.where(disc >= -tol * tol, np.maximum(disc, 0.0), np.nan))
    best = np.full(np.broadcast(a, b).shape, np.nan)
    best_gap = np.full(best.shape, np.inf)
    for sign in (-1.0, 1.0):
        y = (-qb + sign * root_disc) / (2.0 * qa)
        ok = (y >= lo - tol) & (y <= hi + tol)
        gap = np.abs(y - b)
        take = ok & (gap < best_gap)
        best = np.where(take, np.clip(y, lo, hi), best)
        best_gap = np.where(take, gap, best_gap)
    if np.any(np.isnan(best)):
        ratio = float(np.max(hi / np.maximum(lo, 1e-300)))
        raise ValueError(f"no hoop stress between the in-plane principal stresses lies on the cone "
                         f"M={M:.6g} for the in-plane ratio {ratio:.6g}: the ratio lies outside "
                         f"the cone (use J from J_conical_yield or a larger M)")
    return best


def J_conical_yield(phi_deg: float, state: str = "passive", M: float | None = None) -> float:
    r"""Material ratio ``J`` from the conical yield function (analogue of thesis eq. 70). [-]

    The in-plane ratio at which the stress state with ``sigma_phi = sigma_theta`` (the
    Haar-von Karman choice, exact on the axis by regularity) lies on the cone ``q = M p'``:

    .. math::
        J_{passive} = \frac{3 + M}{3 - 2M}\ (\sigma_1 = \sigma_2 = J\sigma_3),\qquad
        J_{active} = \frac{3 + 2M}{3 - M}\ (\sigma_1 = J\sigma_2 = J\sigma_3)

    with ``M = sqrt(3) sin(phi)`` by default (:func:`cone_slope`). Pass it as ``J=`` to
    :func:`psarc.solve` as the alternative to the Mohr-Coulomb value.

    Parameters
    ----------
    phi_deg : float
        Angle of internal friction, 0 <= phi < 90. [deg]
    state : {"passive", "active"}
    M : float, optional
        Cone slope; default :func:`cone_slope`. [-]

    Raises
    ------
    ValueError
        Passive with ``M >= 3/2`` (``phi >= 60 deg`` with the default slope): the cone has no
        triaxial-extension state of that kind and no finite J.

    Examples
    --------
    >>> round(J_conical_yield(30.0, "passive"), 6)
    3.049038
    >>> round(J_conical_yield(0.0, "active"), 12)
    1.0
    """
    check_state(state)
    M = cone_slope(phi_deg) if M is None else float(M)
    if not 0.0 <= M < 3.0:
        raise ValueError(f"M must be in [0, 3), got {M!r}")
    if state == "passive":
        if M >= 1.5:
            raise ValueError(f"no passive conical-yield J for M={M:.6g} >= 1.5 (phi_deg={phi_deg}; "
                             "default slope needs phi_deg < 60)")
        return (3.0 + M) / (3.0 - 2.0 * M)
    return (3.0 + 2.0 * M) / (3.0 - M)


def closure(name: str, sigma_R_eff, sigma_theta_eff, *, state: str, phi_deg: float,
            ratio: float | None = None, M: float | None = None):
    """Hoop stress by a named closure (one of :data:`CLOSURES`). [Pa]

    ``ratio`` is required by ``"rankine"`` (:func:`closure_table` passes the state's
    ``k = sigma_theta'/sigma_R'`` by default); ``M`` (conical_yield) defaults to
    :func:`cone_slope`.

    Parameters
    ----------
    name : str
        One of :data:`CLOSURES`.
    sigma_R_eff, sigma_theta_eff : array_like
        Effective in-plane stresses. [Pa]
    state : {"passive", "active"}
        Flow state.
    phi_deg : float
        Effective angle of internal friction. [deg]
    ratio : float, optional
        The Rankine ratio of ``"rankine"``. [-]
    M : float, optional
        The cone slope of ``"conical_yield"``. [-]

    Returns
    -------
    ndarray
        Effective hoop stress. [Pa]
    """
    if name == "haar_von_karman":
        return haar_von_karman(sigma_R_eff, sigma_theta_eff, state)
    if name == "rankine":
        if ratio is None:
            raise ValueError(
                "closure 'rankine' needs ratio (sigma_phi' = ratio * sigma_R'), got None"
            )
        return rankine(sigma_R_eff, ratio)
    if name == "mean":
        return mean_in_plane(sigma_R_eff, sigma_theta_eff)
    if name == "conical_yield":
        return conical_yield(sigma_R_eff, sigma_theta_eff, phi_deg, M)
    raise ValueError(f"closure must be one of {', '.join(CLOSURES)}; got {name!r}")


# ---- tables and plots -------------------------------------------------------------------------
def _arc_index(result, arc: int) -> int:
    n = int(result.field["arc"].max()) + 1
    if not -n <= arc < n:
        raise ValueError(f"arc must be in [{-n}, {n - 1}] (the result has {n} arcs), got {arc!r}")
    return arc % n


def closure_table(result, arc: int = -1, *, ratio: float | None = None,
                  M: float | None = None) -> pd.DataFrame:
    """The closures beside the equilibrium hoop stress across one arc of a 3D result.

    Columns: ``eta``, ``z_m``, ``x_m``, ``sigma_R_Pa``, ``sigma_theta_Pa``, ``sigma_phi_Pa``
    (equilibrium, from ``Result.field``), ``sigma_phi_<closure>_Pa`` for every closure in
    :data:`CLOSURES`, all real (not effective) stresses, and ``sigma_phi_within_yield``
    (:func:`within_in_plane_range` of the equilibrium value).

    Parameters
    ----------
    result : psarc.Result
        A 3D result.
    arc : int
        The arc (negative: from the bottom).
    ratio, M : float, optional
        As in :func:`closure`.

    Returns
    -------
    pandas.DataFrame
        The columns above, one row per cell of the arc.

    Raises
    ------
    ValueError
        For a result without ``sigma_phi_Pa`` (2D) or an arc out of range.
    """
    if "sigma_phi_Pa" not in result.field:
        raise ValueError(f"closure_table needs a 3D (axisymmetric) result with sigma_phi_Pa; "
                         f"case {result.case!r} has none")
    i = _arc_index(result, arc)
    rows = result.field[result.field["arc"] == i]
    inputs = result.inputs
    T = float(result.scene.T)
    ratio = float(result.scene.k_ratio) if ratio is None else ratio
    sR, sT = rows["sigma_R_Pa"].to_numpy() + T, rows["sigma_theta_Pa"].to_numpy() + T
    out = pd.DataFrame({c: rows[c].to_numpy() for c in
                        ("eta", "z_m", "x_m", "sigma_R_Pa", "sigma_theta_Pa", "sigma_phi_Pa")})
    for name in CLOSURES:
        out[f"sigma_phi_{name}_Pa"] = closure(name, sR, sT, state=inputs["state"],
                                              phi_deg=inputs["phi_deg"], ratio=ratio, M=M) - T
    out["sigma_phi_within_yield"] = within_in_plane_range(
        sR, sT, out["sigma_phi_Pa"].to_numpy() + T
    )
    return out


def within_in_plane_range(sigma_R_eff, sigma_theta_eff, sigma_phi_eff, rtol: float = 1e-9):
    """True where the hoop stress lies between the in-plane principal stresses. [-]

    There the in-plane pair stays the major and minor stress and the state is on the
    Mohr-Coulomb pyramid; elsewhere the equilibrium hoop stress (not constrained by the march)
    would make ``sigma_phi'/sigma_3'`` or ``sigma_1'/sigma_phi'`` exceed ``J``: the field is
    then not at yield in the model's sense (docs/theory-3d.md section 1.8).

    Parameters
    ----------
    sigma_R_eff, sigma_theta_eff, sigma_phi_eff : array_like
        Effective radial, tangential and hoop stress. [Pa]
    rtol : float
        Relative tolerance of the comparison. [-]

    Returns
    -------
    ndarray of bool
    """
    a, b = np.asarray(sigma_R_eff, dtype=float), np.asarray(sigma_theta_eff, dtype=float)
    y = np.asarray(sigma_phi_eff, dtype=float)
    lo, hi = np.minimum(a, b), np.maximum(a, b)
    tol = rtol * np.abs(hi)
    return (y >= lo - tol) & (y <= hi + tol)
