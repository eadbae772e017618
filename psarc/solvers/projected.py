"""The spectral solution projected on the wall and the axis (docs/theory.md section 6).

What a design study needs of the spectral solver is the wall and axis stresses, not the whole
field: the same march as :func:`psarc.solvers.spectral.solve_nodes`, with the rows
``p^T E^k`` of the projections formed instead of the powers ``E^k`` (``n m`` products per
projection instead of ``n m^2``). On it, the wall of a centred design without its tables, by
either method (:func:`centred_wall_explicit`, :func:`centred_wall_accurate`,
:func:`spectral_wall_at_heights`), used by :func:`psarc.sweep.sweep`.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass, replace

import numpy as np
from scipy.linalg import expm

from ..geometry import SILO
from ..grid import check_courant
from ..material import wall_stresses
from ..params import resolutions
from ..scene import coefficients
from ..similarity import apex_meta
from . import spectral as acc
from .chebyshev import interpolate_even
from .march import explicit_march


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
    M, q, g_tau = acc.semi_discrete_system(scene.family, scene.k_ratio, scene.gamma, m)
    steps = steps if steps is not None else march_steps(scene)
    tau = steps.tau
    P, P_sums = _wall_axis_weights(m)                          # (m, 2): wall, axis weights
    sigma_top = np.full(m, scene.sigma_top_eff)
    shifted = g_tau * np.eye(m) - M
    if acc.split_is_conditioned(shifted):
        v = np.linalg.solve(shifted, q)
        growth = steps.growth
        hom, hom_last = _projected_march(M, steps, sigma_top - growth[0] * v, P, last=False)
        proj = growth[:, None] * (v @ P)[None, :] + hom
        p_max = np.max(growth) * np.max(np.abs(v))
        bound = max(np.max(np.abs(proj) / P_sums), np.max(np.abs(sigma_top)))
        # the largest stress at any node is at least max(bound, |last|): the last arc's nodes
        # are formed only when they are wanted or when the projections do not settle the test
        if want_last or not p_max <= acc._SPLIT_CANCEL_MAX * max(bound, 1e-300):
            last = growth[-1] * v + hom_last()
            bound = max(bound, np.max(np.abs(last)))
        if p_max <= acc._SPLIT_CANCEL_MAX * max(bound, 1e-300):
            return proj[:, 0], proj[:, 1], (last if want_last else None)
        particular = growth[:, None] * v[None, :]
        sigma = particular + acc._homogeneous_march(M, tau, sigma_top - particular[0])
        if np.max(np.abs(particular)) <= acc._SPLIT_CANCEL_MAX * max(np.max(np.abs(sigma)), 1e-300):
            proj = sigma @ P
            return proj[:, 0], proj[:, 1], sigma[-1]
    scale = max(np.max(np.abs(q)) / max(np.max(np.abs(M)), 1e-300), 1e-300)
    aug = np.zeros((m + 1, m + 1))
    aug[:m, :m] = M
    aug[:m, m] = q / scale
    aug[m, m] = g_tau
    y0 = np.concatenate([sigma_top, [scale * math.exp(g_tau * tau[0])]])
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
    tau = acc.march_variable(scene.family, scene.r)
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
        u = acc._homogeneous_march(M, tau, u0)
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


# ---- the wall of a centred design, without its tables ------------------------------------------
@dataclass(frozen=True)
class CentredWall:
    """The wall of a centred solution, top arc first: what a design study reads of it.

    ``x`` wall height [m], ``sigma_w`` and ``tau_w`` wall normal and shear stress [Pa] (arrays
    over the arcs), ``axis_last`` radial stress on the axis on the last arc [Pa],
    ``force_last`` vertical force on the last arc [N; N/m in 2D], ``meta`` the solver's facts
    (explicit: ``n_cells``, ``n_arcs``, ``max_courant``; accurate: ``n_modes``,
    ``error_estimate``; both: the apex facts of a hopper, :func:`psarc.similarity.apex_meta`).
    """

    x: np.ndarray
    sigma_w: np.ndarray
    tau_w: np.ndarray
    axis_last: float
    force_last: float
    meta: dict


def centred_wall_explicit(scene) -> CentredWall:
    r"""The wall of :func:`psarc.solve.solve_explicit` without its tables (bit for bit).

    The explicit march of docs/theory.md section 5 over the cells of every arc,
    :math:`\sigma_{i+1} = \sigma_i + \Delta r\,(W - B\sigma_i)/A` in the coefficient arrays of
    :func:`psarc.scene.coefficients`, then the wall stresses of the outer cell
    (:func:`psarc.material.wall_stresses`) and the vertical force
    :math:`F = f_v \sum_j A_j \sigma_j` on the last arc.

    Parameters
    ----------
    scene : psarc.scene.Scene
        A centred scene (silo or hopper, 2D or 3D); its grid must be stable
        (:func:`psarc.grid.check_courant` raises the ValueError otherwise).

    Returns
    -------
    CentredWall
        The wall on every arc and the solver's facts ``n_cells``, ``n_arcs``, ``max_courant``.

    References
    ----------
    .. [1] docs/theory.md, section 5 (the explicit march).
    """
    A, B, W, dr = coefficients(scene)
    nu = check_courant(scene, A, B, dr)
    sigma, _ = explicit_march(A, B, W, dr, np.full(scene.n_cells, scene.sigma_top_eff))
    sw = sigma[:, -1]
    sig_w, tau_w = wall_stresses(sw, scene.k_ratio * sw, scene.beta, scene.T)
    force_last = scene.vessel_factor * np.sum(A * sigma, axis=1)[-1]
    return CentredWall(scene.family.wall_height(scene.r), sig_w, tau_w, sigma[-1, 0] - scene.T,
                       force_last, {"n_cells": scene.n_cells, "n_arcs": int(dr.size),
                                    "max_courant": nu, **apex_meta(scene)})


def centred_wall_accurate(scene, n_modes=None) -> CentredWall:
    r"""The wall of :func:`psarc.solve.solve_accurate_result` without its tables.

    The wall and axis stresses on every arc at the two resolutions of
    :func:`psarc.params.resolutions` (:func:`spectral_wall_axis`), the error estimate
    :math:`\max|\sigma'_{w,m_2} - \sigma'_{w,m_1}| / \max|\sigma'_{w,m_2}|`, and the vertical force
    on the last arc from its nodes interpolated at the cell centres,
    :math:`F = f_v \sum_j A_j \sigma_j`. Equal to the Result's wall to round-off (1e-13 relative,
    tests/test_sweep.py).

    Parameters
    ----------
    scene : psarc.scene.Scene
        A centred scene (silo or hopper, 2D or 3D).
    n_modes : int, optional
        Chebyshev points of the coarser resolution (:func:`psarc.params.resolutions`; default
        :data:`psarc.solvers.spectral.DEFAULT_MODES`). [-]

    Returns
    -------
    CentredWall
        The wall at the finer resolution on every arc and the facts ``n_modes`` (the finer
        resolution) and ``error_estimate``.

    References
    ----------
    .. [1] docs/theory.md, section 6 (the high-accuracy solver).
    """
    m1, m2 = resolutions(n_modes, acc.DEFAULT_MODES)
    steps = march_steps(scene)
    coarse, _, _ = spectral_wall_axis(scene, m1, steps, want_last=False)
    fine, axis, last = spectral_wall_axis(scene, m2, steps)
    err = float(np.max(np.abs(fine - coarse)) / max(np.max(np.abs(fine)), 1e-300))
    centres_last = interpolate_even(last[None, :], m2, scene.eta_centres)
    A_last = scene.family.projected_area(scene.r[-1:], scene.eta_faces)
    force_last = scene.vessel_factor * np.sum(A_last * centres_last, axis=1)[0]
    sig_w, tau_w = wall_stresses(fine, scene.k_ratio * fine, scene.beta, scene.T)
    return CentredWall(scene.family.wall_height(scene.r), sig_w, tau_w, axis[-1] - scene.T,
                       force_last, {"n_modes": m2, "error_estimate": err, **apex_meta(scene)})


def spectral_wall_at_heights(scene, m: int, heights) -> np.ndarray:
    r"""Wall normal stress at given heights from the spectral solution itself.

    :func:`psarc.solvers.spectral.solve_nodes` on the top arc and the arcs through the heights
    (the wall height is linear in the arc label: :math:`x = r` in a silo,
    :math:`x = r\coslpha` in a hopper), interpolated at the wall :math:`\eta = 1`, then
    :func:`psarc.material.wall_stresses`.

    Parameters
    ----------
    scene : psarc.scene.Scene
        A centred scene.
    m : int
        Chebyshev points across the arc (:func:`psarc.solvers.chebyshev.half_nodes`). [-]
    heights : sequence of float
        Heights above the base (silo) or apex (hopper). [m]

    Returns
    -------
    numpy.ndarray
        Wall normal stress at each height, in the order given; NaN outside the scene's wall.
        [Pa]

    References
    ----------
    .. [1] docs/theory.md, section 6 (the high-accuracy solver).
    """
    x_top, x_end = (float(v) for v in scene.family.wall_height(scene.r[[0, -1]]))
    r_top, r_end = float(scene.r[0]), float(scene.r[-1])
    out = np.full(len(heights), math.nan)
    inside = sorted((k for k, h in enumerate(heights) if x_end <= h <= x_top),
                    key=lambda k: -heights[k])
    if inside:
        r_h = [r_end + (heights[k] - x_end) * (r_top - r_end) / (x_top - x_end)
               if x_top > x_end else r_top for k in inside]
        sub = replace(scene, r=np.array([r_top] + r_h))
        wall_eff = interpolate_even(acc.solve_nodes(sub, m), m, [1.0])[1:, 0]
        sig_w, _ = wall_stresses(wall_eff, scene.k_ratio * wall_eff, scene.beta, scene.T)
        out[inside] = sig_w
    return out
