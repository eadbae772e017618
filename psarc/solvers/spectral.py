"""High-accuracy solver of the continuous PSA equations (docs/theory.md section 6).

Method of lines: Chebyshev collocation across the arcs, exact integration along the march.

* Across an arc the radial stress of a centred family is an even function of ``theta``
  (symmetry about the axis), so it is expanded in even Chebyshev polynomials of ``eta`` on
  [-1, 1] and collocated at the positive half of the first-kind Chebyshev points. No
  collocation point lies on the axis, where the 3D equation has a removable singularity, and
  none is needed at the wall: both ends are outflow or characteristic boundaries.
* Along the march the semi-discrete system is linear with constant coefficients in the march
  variable ``tau`` (silo: ``tau = r``, translation invariance; hopper: ``tau = ln r``,
  similarity of the arcs), ``d sigma/d tau = M sigma + exp(gamma tau) q``, and is integrated
  exactly: particular solution ``exp(gamma tau) v`` plus the homogeneous part marched with one
  matrix exponential per distinct step (:func:`solve_nodes`; docs/numerics.md section 3 on why
  the homogeneous part is marched on its own).

The only error left is the spectral truncation across the arc, which falls exponentially with
the number of modes; it is estimated by comparing the wall stress of two resolutions, the
coarser marched projected on the wall and the axis alone (:func:`spectral_wall_axis`).
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from scipy.linalg import expm

from ..geometry import SILO, CentredFamily, _theta_over_sin
from ..params import resolutions
from ..scene import Scene
from .chebyshev import (
    half_nodes,
    interpolate_even,
    parity_diff_matrices,
    parity_interpolation_matrix,
)

DEFAULT_MODES = 24

#: Rows per block of an element-wise update of the node values (the temporaries stay in the
#: cache).
ROWS_PER_BLOCK = 512


def semi_discrete_system(family: CentredFamily, k_ratio: float, gamma: float, m: int):
    """``(M, q, gamma_tau)`` of ``d sigma/d tau = M sigma + exp(gamma_tau tau) q`` at the nodes.

    Built from the conservation law divided by the weight ``w`` (docs/theory.md eq. 6.2)::

        z_eta sigma_r = -(b_hat sigma)_eta - c sigma - rho g (x_r z_eta - z_r x_eta)
        c = (z_eta)_r + [3D] (z_eta/z b_hat + z_r/z z_eta)

    evaluated on the arc ``r = 1`` for a hopper (then ``M`` is ``r`` times the r-derivative
    matrix and ``tau = ln r``) and on any arc for a silo (``tau = r``).

    Parameters
    ----------
    family : psarc.geometry.CentredFamily
        The arc family (silo or hopper, 2D or 3D).
    k_ratio : float
        ``sigma_theta' / sigma_R'`` (docs/theory.md 2.1). [-]
    gamma : float
        Unit weight ``rho g``. [N/m3]
    m : int
        Number of collocation nodes (:func:`psarc.solvers.chebyshev.half_nodes`). [-]

    Returns
    -------
    M : ndarray, shape (m, m)
        The semi-discrete operator. [1/m (silo) or -]
    q : ndarray, shape (m,)
        The weight term. [Pa/m or Pa]
    gamma_tau : float
        0 (silo) or 1 (hopper): the forcing grows like ``exp(gamma_tau tau)``.
    """
    eta, _, _ = half_nodes(m)
    _, D_odd = parity_diff_matrices(m)
    r_ref = 1.0
    z = family._z(r_ref, eta)   # the z of family.points alone
    z_eta, x_eta = family.eta_derivatives(r_ref, eta)
    z_r, x_r = family.r_derivatives(eta)
    b_hat = family.flux_coefficient_2d(eta, k_ratio)
    cos_t = np.cos(family.theta(eta))
    dscale_dr = 0.0 if family.kind == SILO else math.sin(family.alpha)
    c = dscale_dr * _theta_over_sin(family.theta_w) * cos_t
    if family.axisymmetric:
        c = c + z_eta / z * b_hat + z_r / z * z_eta
    M = -(D_odd * b_hat[None, :] + np.diag(c)) / z_eta[:, None]
    q = -gamma * (x_r * z_eta - z_r * x_eta) / z_eta
    return M, q, (0.0 if family.kind == SILO else 1.0)


def march_variable(family: CentredFamily, r):
    """``tau = r`` (silo) or ``ln r`` (hopper).

    Parameters
    ----------
    family : psarc.geometry.CentredFamily
        The arc family.
    r : array_like
        Arc labels. [m]

    Returns
    -------
    ndarray
        ``tau`` on every arc ([m] for a silo, [-] for a hopper).
    """
    r = np.asarray(r, dtype=float)
    return r.copy() if family.kind == SILO else np.log(r)


def _powers_applied(E, u0, n: int):
    """``[E^i u0 for i in range(n)]`` as an ``(n, m)`` array, by blocks of powers.

    With ``K ~ sqrt(n)`` the powers ``E^0..E^(K-1)`` and the block starts ``(E^K)^j u0`` are
    formed once; every state is then one product of a stored power and a block start, so no
    state is more than ``2 sqrt(n)`` products away from ``u0`` and the work is vectorised.
    """
    m = u0.size
    K = max(1, int(math.ceil(math.sqrt(n))))
    powers = np.empty((K, m, m))
    powers[0] = np.eye(m)
    for k in range(1, K):
        E.dot(powers[k - 1], out=powers[k])
    big = E @ powers[K - 1]
    n_blocks = -(-n // K)
    starts = np.empty((n_blocks, m))
    starts[0] = u0
    for j in range(1, n_blocks):
        big.dot(starts[j - 1], out=starts[j])
    # state j K + k is E^k (E^K)^j u0: one matrix product of the starts and the stacked powers
    out = starts @ powers.transpose(2, 0, 1).reshape(m, K * m)     # (n_blocks, K m), C order
    return out.reshape(n_blocks * K, m)[:n]


def _homogeneous_march(M, tau, u0):
    """``u(tau_i) = exp(M (tau_i - tau_0)) u0`` on every arc.

    Steps that are equal up to round-off (uniform silo grids, geometric hopper grids) use one
    matrix exponential and its powers (:func:`_powers_applied`), with the first-order
    correction ``eps_i M u_i`` for the round-off offsets ``eps_i`` of the arcs from the exact
    uniform positions, formed on the arcs whose offset is not 0 (elsewhere it is 0). Other
    grids use one exponential per distinct step, marched in turn.
    """
    n = tau.size
    if n == 1:
        return u0[None, :].copy()
    h = (tau[-1] - tau[0]) / (n - 1)
    eps = (tau - tau[0]) - h * np.arange(n)
    if np.max(np.abs(eps)) <= 1e-8 * abs(h):
        u = _powers_applied(expm(M * h), u0, n)
        off = np.flatnonzero(eps)   # the arcs off the uniform positions (elsewhere eps_i = 0)
        if off.size:
            correction = u[off] @ M.T
            correction *= eps[off, None]
            u[off] += correction
        return u
    out = np.empty((n, u0.size))
    out[0] = u0
    steps, which = np.unique(np.diff(tau), return_inverse=True)
    exps = expm(M[None, :, :] * steps[:, None, None])   # one per distinct step
    for i, j in enumerate(which.tolist()):
        exps[j].dot(out[i], out=out[i + 1])   # (ndarray.dot: the least overhead)
    return out


#: Largest condition number of ``gamma_tau I - M`` for which the forced part is split off as
#: a particular solution; above it the augmented exponential is used. The condition number of
#: the collocation matrices grows like m^4 without harm (active hoppers: 1e8 at 36 modes, and
#: the split march still agrees with a 40-digit march to 1e-13, the augmented one to 1e-10);
#: the guard is against a (nearly) singular system, whose large particular solution the
#: cancellation test below also catches.
_SPLIT_COND_MAX = 1e10
#: Largest ratio of the particular solution to the stress it helps to form: above it the
#: split would cancel digits (e.g. nearly frictionless walls, where the deep-silo stress
#: ``rho g b / tan(phi_w)`` is never approached), and the augmented exponential is used.
_SPLIT_CANCEL_MAX = 1e3


def split_is_conditioned(shifted) -> bool:
    """Whether ``cond(gamma_tau I - M) <= _SPLIT_COND_MAX`` (2-norm, finite): the test of the
    split march.

    The 2-norm condition number is at most ``||A||_F ||A^-1||_F`` (within a factor 2 of it for
    the collocation matrices); where that bound from the inverse is below a tenth of the limit
    (the inverse then accurate to far better than that factor) the answer is yes without the
    SVD of ``numpy.linalg.cond``, which decides every other case (singular or nearly singular
    matrices, non-finite entries), so the decision is that of the condition number itself.

    Parameters
    ----------
    shifted : ndarray, shape (m, m)
        ``gamma_tau I - M`` (:func:`semi_discrete_system`). [1/m (silo) or -]

    Returns
    -------
    bool
    """
    try:
        a, b = shifted.ravel(), np.linalg.inv(shifted).ravel()
        with np.errstate(all="ignore"):   # an inverse beyond double range: the SVD decides
            squares = float(a @ a), float(b @ b)
        if math.sqrt(squares[0]) * math.sqrt(squares[1]) <= 0.1 * _SPLIT_COND_MAX:
            return True
    except np.linalg.LinAlgError:   # singular: the condition number decides (inf)
        pass
    cond = np.linalg.cond(shifted)
    return bool(np.isfinite(cond) and cond <= _SPLIT_COND_MAX)


def solve_nodes(scene: Scene, m: int, sigma_top=None, system=None):
    """Radial stress (effective) at the collocation nodes of every arc of the scene.

    ``sigma_top``: effective radial stress on the first arc at the ``m`` nodes (descending
    ``eta``, :func:`psarc.solvers.chebyshev.half_nodes`); default the uniform
    ``scene.sigma_top_eff``.
    [Pa]

    The forced system ``d sigma/d tau = M sigma + exp(g tau) q`` is split into its particular
    solution ``p(tau) = exp(g tau) v`` with ``(g I - M) v = q`` (silo: the deep-silo steady
    state; hopper: the apex similarity field) and a homogeneous part that decays down the
    march. Marching only the decaying part keeps the round-off of the matrix exponential from
    accumulating (the collocation matrix is strongly non-normal: an error of 1e-14 in a
    one-step exponential of the forced augmented system grows to ~1e-9 over a few hundred
    steps). When ``g I - M`` is ill conditioned, or the particular solution is much larger
    than the stress (so that the split would cancel digits), the augmented matrix
    ``[[M, q], [0, g]]`` is marched instead, scaled so that its last column is of the size
    of ``M``.

    Parameters
    ----------
    scene : psarc.scene.Scene
        A centred scene.
    m : int
        Number of collocation nodes across the arc. [-]
    sigma_top : array_like, optional
        Effective radial stress on the first arc at the ``m`` nodes (descending ``eta``);
        default the uniform ``scene.sigma_top_eff``. [Pa]
    system : tuple, optional
        ``(M, q, gamma_tau)`` of the scene at ``m`` nodes (:func:`semi_discrete_system`), if
        already formed.

    Returns
    -------
    ndarray, shape (n_arcs + 1, m)
        Effective radial stress at the nodes of every arc. [Pa]
    """
    M, q, g_tau = (semi_discrete_system(scene.family, scene.k_ratio, scene.gamma, m)
                   if system is None else system)
    tau = march_variable(scene.family, scene.r)
    sigma_top = (np.full(m, scene.sigma_top_eff) if sigma_top is None
                 else np.asarray(sigma_top, dtype=float).reshape(m))
    shifted = g_tau * np.eye(m) - M
    if split_is_conditioned(shifted):
        v = np.linalg.solve(shifted, q)
        growth = np.exp(g_tau * tau)
        sigma = _homogeneous_march(M, tau, sigma_top - growth[0] * v)
        for i in range(0, sigma.shape[0], ROWS_PER_BLOCK):   # the particular solution
            sigma[i:i + ROWS_PER_BLOCK] += np.multiply.outer(growth[i:i + ROWS_PER_BLOCK], v)
        # the largest |particular| is the product of the largest factors (rounding is monotone);
        # the largest stress is at least that of the end arcs, which mostly settles the test
        p_max = np.max(growth) * np.max(np.abs(v))
        if any(p_max <= _SPLIT_CANCEL_MAX * max(np.max(np.abs(part)), 1e-300)
               for part in (sigma[[0, -1]], sigma)):
            return sigma
    aug, y0 = _augmented(M, q, g_tau, sigma_top, tau[0])
    return _homogeneous_march(aug, tau, y0)[:, :m]


def _augmented(M, q, g_tau, sigma_top, tau0):
    """The forced system as one homogeneous system of size ``m + 1`` (the source ``q exp(g tau)``
    carried as an extra unknown, scaled to the size of ``M``), and its state on the top arc."""
    m = M.shape[0]
    scale = max(np.max(np.abs(q)) / max(np.max(np.abs(M)), 1e-300), 1e-300)
    aug = np.zeros((m + 1, m + 1))
    aug[:m, :m] = M
    aug[:m, m] = q / scale
    aug[m, m] = g_tau
    return aug, np.concatenate([sigma_top, [scale * math.exp(g_tau * tau0)]])


# ---- the march projected on the wall and the axis ---------------------------------------------
def spectral_wall_axis(scene, m: int, steps=None, want_last: bool = True):
    r"""Effective radial stress at the wall and on the axis on every arc of a centred scene.

    :func:`psarc.solvers.spectral.solve_nodes` projected as it goes. The semi-discrete system
    of docs/theory.md section 6,

    .. math::

        \frac{d\sigma}{d\tau} = M \sigma + e^{g\tau} q, \qquad
        \sigma(\tau_i) = e^{g\tau_i} v + E^i \left(\sigma_0 - e^{g\tau_0} v\right), \qquad
        (g I - M)\, v = q, \qquad E = e^{M h},

    (``tau = r``, ``g = 0`` for a silo; ``tau = ln r``, ``g = 1`` for a hopper) is marched
    with the same split into a particular solution and a homogeneous part and the same matrix
    exponential ``E`` of the uniform step ``h``; but only the rows ``p^T E^i`` are formed
    (``p`` the interpolation weights of the wall, ``eta = 1``, and the axis, ``eta = 0``),
    not the powers ``E^i``, so the march costs ``n m`` products per projection instead of
    ``n m^2``.

    Parameters
    ----------
    scene : psarc.scene.Scene
        A centred scene (silo or hopper, 2D or 3D): its ``family``, ``k_ratio``, ``gamma``,
        arc labels ``r`` (top arc first) and top stress ``sigma_top_eff`` are used.
    m : int
        Number of collocation nodes across the arc (the positive first-kind Chebyshev points,
        :func:`psarc.solvers.chebyshev.half_nodes`); the solvers use at least 4
        (:func:`psarc.params.resolutions`). [-]
    steps : MarchSteps, optional
        The scene's :func:`march_steps` (the same at every resolution); default formed here.
    want_last : bool
        Whether the last arc's nodes are wanted (default True); if False, ``last_nodes`` may be
        None (they are formed only where the choice of the march needs them).

    Returns
    -------
    wall : numpy.ndarray
        Effective radial stress :math:`\sigma_R' = \sigma_R + T` at the wall on every arc,
        shape ``(len(scene.r),)``. [Pa]
    axis : numpy.ndarray
        Effective radial stress on the axis on every arc, of the same shape. [Pa]
    last_nodes : numpy.ndarray or None
        Effective radial stress at the ``m`` nodes of the last arc (descending ``eta``),
        shape ``(m,)``; None if not wanted (``want_last=False``) and not formed. [Pa]

    Notes
    -----
    The choice between the split and the augmented march
    ``[sigma; e^{g tau}]' = [[M, q], [0, g]] [sigma; e^{g tau}]`` is that of ``solve_nodes``:
    its test needs the largest stress at any node, for which a lower bound from the
    projections is used, and the whole state only when the bound does not settle it. Arcs
    that are not uniform in ``tau`` are marched by the whole state
    (:func:`psarc.solvers.spectral._homogeneous_march`), then projected. The numbers are those
    of ``solve_nodes`` interpolated at ``eta = 1`` and ``0``; only the round-off differs
    (1e-13 relative, tests/test_sweep.py).

    References
    ----------
    .. [1] docs/theory.md, section 6 (the high-accuracy solver).
    """
    M, q, g_tau = semi_discrete_system(scene.family, scene.k_ratio, scene.gamma, m)
    steps = steps if steps is not None else march_steps(scene)
    tau = steps.tau
    P, P_sums = _wall_axis_weights(m)                          # (m, 2): wall, axis weights
    sigma_top = np.full(m, scene.sigma_top_eff)
    shifted = g_tau * np.eye(m) - M
    if split_is_conditioned(shifted):
        v = np.linalg.solve(shifted, q)
        growth = steps.growth
        hom, hom_last = _projected_march(M, steps, sigma_top - growth[0] * v, P, last=False)
        proj = growth[:, None] * (v @ P)[None, :] + hom
        p_max = np.max(growth) * np.max(np.abs(v))
        bound = max(np.max(np.abs(proj) / P_sums), np.max(np.abs(sigma_top)))
        # the largest stress at any node is at least max(bound, |last|): the last arc's nodes
        # are formed only when they are wanted or when the projections do not settle the test
        if want_last or not p_max <= _SPLIT_CANCEL_MAX * max(bound, 1e-300):
            last = growth[-1] * v + hom_last()
            bound = max(bound, np.max(np.abs(last)))
        if p_max <= _SPLIT_CANCEL_MAX * max(bound, 1e-300):
            return proj[:, 0], proj[:, 1], (last if want_last else None)
        particular = growth[:, None] * v[None, :]
        sigma = particular + _homogeneous_march(M, tau, sigma_top - particular[0])
        if np.max(np.abs(particular)) <= _SPLIT_CANCEL_MAX * max(np.max(np.abs(sigma)), 1e-300):
            proj = sigma @ P
            return proj[:, 0], proj[:, 1], sigma[-1]
    aug, y0 = _augmented(M, q, g_tau, sigma_top, tau[0])
    proj, last = _projected_march(aug, steps, y0, np.vstack([P, np.zeros((1, 2))]))
    return proj[:, 0], proj[:, 1], last[:m]


@dataclass(frozen=True)
class MarchSteps:
    """The march variable of a centred scene's arcs and what the projected march reads of it:
    ``tau`` (:func:`psarc.solvers.spectral.march_variable`), ``growth = exp(gamma_tau tau)``,
    the uniform step ``h``, the offsets ``eps`` of the arcs from the uniform positions, and
    ``uniform`` (the offsets are round-off: one exponential serves every step)."""

    tau: np.ndarray
    growth: np.ndarray
    h: float
    eps: np.ndarray
    uniform: bool


def march_steps(scene) -> MarchSteps:
    """The :class:`MarchSteps` of a centred scene (the same for every resolution).

    Parameters
    ----------
    scene : psarc.scene.Scene
        A centred scene: its ``family`` and arc labels ``r`` are used.

    Returns
    -------
    MarchSteps
    """
    tau = march_variable(scene.family, scene.r)
    n = tau.size
    h = (tau[-1] - tau[0]) / max(n - 1, 1)
    eps = (tau - tau[0]) - h * np.arange(n)
    g_tau = 0.0 if scene.family.kind == SILO else 1.0      # as semi_discrete_system
    return MarchSteps(tau, np.exp(g_tau * tau), h, eps,
                      not (n == 1 or np.max(np.abs(eps)) > 1e-8 * abs(h)))


@functools.lru_cache(maxsize=16)
def _wall_axis_weights(m: int):
    """``P`` (m, 2) with ``nodes @ P`` the even interpolant at ``eta = 1`` and ``eta = 0``, and
    its columns' sums of magnitudes (the largest node value is at least ``|p^T u| / sum|p|``)."""
    P = interpolate_even(np.eye(m), m, [1.0, 0.0])
    sums = np.sum(np.abs(P), axis=0)
    P.flags.writeable = sums.flags.writeable = False
    return P, sums


def _projected_march(M, steps: MarchSteps, u0, P, last: bool = True):
    """``(P^T u_i for every arc i, u_last)`` with ``u_i = exp(M (tau_i - tau_0)) u0``, as
    :func:`psarc.solvers.spectral._homogeneous_march` (blocks of ``K ~ sqrt(n)`` powers, first-order
    correction ``eps_i M u_i`` for the round-off offsets of the arcs from a uniform grid).
    With ``last=False`` the second item is a function that forms ``u_last`` when called."""
    tau, h, eps = steps.tau, steps.h, steps.eps
    n = tau.size
    if not steps.uniform:
        u = _homogeneous_march(M, tau, u0)
        return u @ P, (u[-1] if last else lambda: u[-1])
    E = expm(M * h)
    K = max(1, int(math.ceil(math.sqrt(n))))
    J = -(-n // K)
    squares = [E]                                     # E^(2^i), shared by the powers below
    rows = _doubling(P.T, squares, K)                 # block k: P^T E^k (k < K)
    big = _matrix_power(squares, K)
    starts = _doubling(u0[None, :], [big.T], J)       # row j: (E^K)^j u0
    k_out = P.shape[1]
    proj = (starts @ rows.T).reshape(J * K, k_out)[:n]
    proj_m = (starts @ (rows @ M).T).reshape(J * K, k_out)[:n]   # P^T E^k M = P^T M E^k

    def last_state():
        u = _matrix_power(squares, (n - 1) % K) @ starts[(n - 1) // K]
        return u + eps[-1] * (M @ u)

    return proj + eps[:, None] * proj_m, (last_state() if last else last_state)


def _doubling(R0, squares: list, count: int):
    """``R0 E^k`` for ``k < count``, stacked as ``count`` blocks of the rows of ``R0``, by
    doubling: ``log2(count)`` matrix products of growing stacks instead of ``count`` small ones.
    ``squares`` holds ``E^(2^i)`` (at least ``E``); the squares formed are appended to it."""
    rows = R0.shape[0]
    out = np.empty((count * rows, R0.shape[1]))
    out[:rows] = R0
    have, i = 1, 0                                    # squares[i] = E^have
    while have < count:
        take = min(have, count - have)
        out[have * rows:(have + take) * rows] = out[:take * rows] @ squares[i]
        have += take
        i += 1
        if have < count and i == len(squares):
            squares.append(squares[-1] @ squares[-1])
    return out


def _matrix_power(squares: list, k: int):
    """``numpy.linalg.matrix_power(E, k)`` (the same products in the same order, bit for bit)
    from the squares ``E^(2^i)`` (at least ``E``; the squares formed are appended)."""
    E = squares[0]
    if k == 0:
        return np.eye(E.shape[0])
    if k == 1:
        return E
    if len(squares) == 1:
        squares.append(E @ E)
    if k <= 3:
        return squares[1] if k == 2 else squares[1] @ E
    result, i = None, 0
    while k > 0:
        if i == len(squares):
            squares.append(squares[-1] @ squares[-1])
        k, bit = divmod(k, 2)
        if bit:
            result = squares[i] if result is None else result @ squares[i]
        i += 1
    return result


def solve_accurate(scene: Scene, n_modes: int | None = None, eta_out=None):
    """Solve a scene with the spectral solver at two resolutions.

    Parameters
    ----------
    scene : psarc.scene.Scene
        A centred scene.
    n_modes : int, optional
        The coarser resolution (:func:`psarc.params.resolutions`; default 24). [-]
    eta_out : array_like, optional
        Where to report the field (default the cell centres). [-]

    Returns
    -------
    dict with ``sigma`` (effective radial stress at ``eta_out`` on every arc), ``wall`` (at
    ``eta = 1``), ``axis`` (at ``eta = 0``), ``n_modes``, ``error_estimate`` (largest
    difference of the wall stress between the two resolutions, relative to its largest
    magnitude; the coarser wall from :func:`spectral_wall_axis`, which differs from the
    interpolated nodes of :func:`solve_nodes` by round-off alone), ``nodes`` (the node values
    at the finer resolution, :func:`solve_nodes`) and ``system`` (its
    :func:`semi_discrete_system`).
    """
    m1, m2 = resolutions(n_modes, DEFAULT_MODES)
    eta_out = scene.eta_centres if eta_out is None else np.asarray(eta_out, dtype=float)
    coarse_wall = spectral_wall_axis(scene, m1, want_last=False)[0]   # for the estimate
    system = semi_discrete_system(scene.family, scene.k_ratio, scene.gamma, m2)
    nodes = solve_nodes(scene, m2, system=system)
    ends = interpolate_even(nodes, m2, [1.0, 0.0])
    wall, axis = ends[:, 0], ends[:, 1]
    scale = max(np.max(np.abs(wall)), 1e-300)
    err = float(np.max(np.abs(wall - coarse_wall)) / scale)
    return {"sigma": interpolate_even(nodes, m2, eta_out), "wall": wall, "axis": axis,
            "n_modes": m2, "error_estimate": err, "nodes": nodes, "system": system}


def stress_rotation_coefficients(family: CentredFamily, k_ratio: float, eta):
    r"""The coefficients of ``sigma_zz`` and ``sigma_zx`` in the radial stress on an arc, and
    their derivatives across the arcs.

    With ``theta(eta)`` the direction of the major principal stress (docs/theory.md section 1)
    and ``k`` the ratio of the minor to the major principal stress:

    ``sigma_zz = a sigma_R``, ``a = k cos^2(theta) + sin^2(theta)``;
    ``sigma_zx = c sigma_R``, ``c = s (1 - k) sin(theta) cos(theta)``,

    with ``s`` the side of the family, and ``a_eta = theta_w (1 - k) sin(2 theta)``,
    ``c_eta = s theta_w (1 - k) cos(2 theta)`` their ``eta``-derivatives.

    Parameters
    ----------
    family : CentredFamily
        The arc family (``theta``, ``theta_w``, ``s``).
    k_ratio : float
        ``k = sigma_minor / sigma_R``. [-]
    eta : array_like
        Positions across the arc, 0 at the axis and 1 at the wall. [-]

    Returns
    -------
    tuple of ndarray
        ``a``, ``c``, ``a_eta``, ``c_eta``. [-]
    """
    k, tw = k_ratio, family.theta_w
    th = family.theta(eta)
    st, ct = np.sin(th), np.cos(th)
    return (k * ct * ct + st * st, family.s * (1.0 - k) * st * ct,
            tw * (1.0 - k) * np.sin(2.0 * th), family.s * tw * (1.0 - k) * np.cos(2.0 * th))


def horizontal_balance_operators(family: CentredFamily, k_ratio: float, gamma: float, r, m: int,
                                 eta, system=None):
    r"""The horizontal balance of the spectral solution as matrices acting on its node values.

    With :math:`z = L(r)\,\hat z(\eta)`, :math:`z_\eta = L \hat z_\eta`,
    :math:`x_\eta = L \hat x_\eta` (:math:`L` the scale of the arc,
    :meth:`psarc.geometry.CentredFamily.scale`) and :math:`z_r, x_r` independent of :math:`r`,
    the chain rule of :func:`psarc.azimuthal.horizontal_divergence` is

    .. math::
        L\,\mathrm{div} = (L\sigma_r)\,P + \sigma Q + \sigma_\eta R,\qquad
        P = \frac{a \hat x_\eta - c \hat z_\eta}{\hat{\mathcal J}},\quad
        Q = \frac{c_\eta z_r - a_\eta x_r}{\hat{\mathcal J}},\quad
        R = \frac{c z_r - a x_r}{\hat{\mathcal J}},\quad
        \hat{\mathcal J} = z_r \hat x_\eta - \hat z_\eta x_r

    and :math:`\sigma'_\phi = a\sigma + z\,\mathrm{div} = \sigma (a + \hat z Q)
    + \sigma_\eta \hat z R + (L\sigma_r)\hat z P` (docs/theory-3d.md eqs. 1.3-1.5). Each of
    :math:`\sigma, \sigma_\eta, L\sigma_r` is the node values times a fixed matrix
    (:func:`psarc.azimuthal.spectral_derivatives`: the even and odd interpolants and the right
    side of the semi-discrete system, :math:`L\sigma_r = \lambda(\sigma M^T + g(r)\,q)` with
    :math:`\lambda = b, g = 1` in a silo and :math:`\lambda = \sin\alpha, g = r` in a hopper),
    so both are one product ``nodes @ H`` plus a rank-one forcing term.

    Parameters
    ----------
    family : psarc.geometry.CentredFamily
        The family of the scene.
    k_ratio, gamma : float
        ``sigma_theta' / sigma_R'`` [-] and the unit weight ``rho g`` [N/m3].
    r : array_like
        Arc labels of the rows of the node values. [m]
    m : int
        Number of nodes (:func:`psarc.solvers.chebyshev.half_nodes`). [-]
    eta : array_like
        Positions across the arcs. [-]
    system : tuple, optional
        ``(M, q, gamma_tau)`` at ``m`` nodes (:func:`semi_discrete_system`), if already formed.

    Returns
    -------
    dict
        ``hoop`` and ``div`` (``(m, len(eta))`` matrices), ``hoop_forcing`` and
        ``div_forcing`` (pairs ``(g, f)`` of the rank-one terms) and ``L`` (the scale of every
        arc [m]): ``nodes @ hoop + outer(g, f)`` is the effective hoop stress [Pa],
        ``(nodes @ div + outer(g, f)) / L[:, None]`` the divergence of the horizontal balance
        [Pa/m].

    References
    ----------
    .. [1] docs/theory-3d.md, section 1 (the hoop stress from the horizontal balance).
    """
    r = np.atleast_1d(np.asarray(r, dtype=float))
    eta = np.atleast_1d(np.asarray(eta, dtype=float))
    k = k_ratio
    M, q, _ = semi_discrete_system(family, k_ratio, gamma, m) if system is None else system
    D_even, _ = parity_diff_matrices(m)
    I_even = parity_interpolation_matrix(m, eta, 1)
    I_odd = parity_interpolation_matrix(m, eta, -1)
    a, c, a_eta, c_eta = stress_rotation_coefficients(family, k, eta)
    L1 = float(family.scale(1.0))          # the scale of the arc r = 1 (silo: any arc)
    zh = family._z(1.0, eta) / L1          # the z of family.points alone
    zh_eta, xh_eta = (v / L1 for v in family.eta_derivatives(1.0, eta))
    z_r, x_r = family.r_derivatives(eta)
    jac = z_r * xh_eta - zh_eta * x_r
    P = (a * xh_eta - c * zh_eta) / jac
    Q = (c_eta * z_r - a_eta * x_r) / jac
    R = (c * z_r - a * x_r) / jac
    lam, g = (L1, np.ones_like(r)) if family.kind == SILO else (math.sin(family.alpha), r)
    Lr = family.scale(r)
    s_r = lam * (M.T @ I_even)            # nodes @ s_r + lam g q_e: L sigma_r at eta
    q_e = lam * (q @ I_even)
    s_eta = D_even.T @ I_odd
    div = s_r * P + I_even * Q + s_eta * R
    hoop = I_even * (a + zh * Q) + s_eta * (zh * R) + s_r * (zh * P)
    return {"hoop": hoop, "hoop_forcing": (g, q_e * zh * P), "div": div,
            "div_forcing": (g, q_e * P), "L": Lr}
