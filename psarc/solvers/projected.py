"""The wall of a centred design without its tables (docs/theory.md section 6).

What a design study needs of the spectral solver is the wall and axis stresses, not the whole
field: the march projected on them as it goes
(:func:`psarc.solvers.spectral.spectral_wall_axis`, the rows ``p^T E^k`` of the projections
formed instead of the powers ``E^k``: ``n m`` products per projection instead of ``n m^2``).
On it, the wall of a centred design by either method (:func:`centred_wall_explicit`,
:func:`centred_wall_accurate`, :func:`spectral_wall_at_heights`), used by
:func:`psarc.sweep.sweep`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ..grid import check_courant
from ..material import wall_stresses
from ..params import resolutions
from ..scene import coefficients
from ..similarity import apex_meta
from . import spectral as acc
from .chebyshev import interpolate_even
from .march import explicit_march
from .spectral import march_steps, spectral_wall_axis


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
