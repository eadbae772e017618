"""The reference explicit march of the PSA method (docs/theory.md section 5).

This is the scheme that the QBasic programs (``legacy_qb64/``) and the spreadsheets
(``spreadsheets/``) implement, row by row: one row per arc from the top down, one column per
cell between the crown and the wall. It is kept as one small function over coefficient
arrays so that every case study (2D, 3D, insert, rat hole) marches through the same lines.

For each step ``i -> i+1`` (arc ``r_i`` to the arc below it, step ``dr_i = r_i - r_{i+1} > 0``)::

    flux[f] = B[i, f] * sigma[upwind(f)]          (f = 0..N, faces; upwind by the sign of B)
    F[j]    = A[i, j] * sigma[j]                  (vertical force the cell carries)
    F[j]   += dr_i * (flux[j+1] - flux[j]) + W[i, j]
    sigma[j] = F[j] / A[i+1, j]

``A`` are the projected cell areas, ``B`` the side-flux coefficients at the faces (evaluated on
the upper arc ``r_i``), ``W`` the exact weight of each cell between the two arcs.

:func:`locally_implicit_march` (the rat hole, whose grid puts the cell that the corner's jump
crosses at Courant number 1 and others slightly above) is the same update where the Courant
number is at most 1, and takes the outflow beyond a cell's content from its new value above 1.
"""
from __future__ import annotations

import numpy as np


def courant_numbers(A_row, B_row, dr):
    r"""Courant number of every cell of one step. [-]

    .. math:: \nu_j = \frac{\Delta r\,\left(\max(0, -B_{j+1}) + \max(0, B_j)\right)}{A_j}

    i.e. the fraction of the cell's force that leaves through its outflow faces in one step.
    The explicit march keeps every stress non-negative, and is stable, while ``nu <= 1``.
    Works on one row or, with ``dr`` of shape (n, 1), on all rows at once.

    Parameters
    ----------
    A_row : ndarray, shape (..., N)
        Projected cell areas of the upper arc (2D [m], 3D [m2/rad]).
    B_row : ndarray, shape (..., N + 1)
        Side-flux coefficients at the faces (2D [-], 3D [m]).
    dr : float or ndarray, shape (n, 1)
        Step length(s). [m]

    Returns
    -------
    ndarray, shape (..., N)
        The Courant number of every cell. [-]
    """
    out = np.maximum(0.0, -B_row[..., 1:]) + np.maximum(0.0, B_row[..., :-1])
    return dr * out / A_row


def face_fluxes(B_row, sigma):
    """Side fluxes ``B sigma_upwind`` at the N+1 faces of a row.

    The upwind cell of a face is the one the characteristics come from going down: the cell on
    the smaller-eta side where ``B <= 0`` and the larger-eta side where ``B > 0``. A boundary
    face whose upwind side lies outside the domain carries no flux (inflow is only allowed
    where ``B = 0``, the crown of a centred family).

    Parameters
    ----------
    B_row : ndarray, shape (N + 1,)
        Side-flux coefficients at the faces.
    sigma : ndarray, shape (N,)
        Effective radial stress of the cells of the row. [Pa]

    Returns
    -------
    ndarray, shape (N + 1,)
        ``B sigma_upwind`` at every face (2D [N/m2], 3D [N/m/rad]).
    """
    left = np.concatenate(([0.0], sigma))      # cell below face f on the small-eta side
    right = np.concatenate((sigma, [0.0]))     # cell on the large-eta side
    upwind = np.where(B_row <= 0.0, left, right)
    return B_row * upwind


def explicit_march(A, B, W, dr, sigma_top):
    """March the effective radial stress down the arcs with the explicit upwind scheme.

    Parameters
    ----------
    A : ndarray, shape (n_rows, N)
        Projected area of each cell on each arc (2D [m], 3D [m2/rad]).
    B : ndarray, shape (n_rows - 1, N + 1)
        Side-flux coefficients at the faces, on the upper arc of each step.
    W : ndarray, shape (n_rows - 1, N)
        Weight of each cell between the arcs of each step (2D [N/m], 3D [N/rad]).
    dr : ndarray, shape (n_rows - 1,)
        Step lengths, positive going down. [m]
    sigma_top : ndarray, shape (N,)
        Effective radial stress on the first arc. [Pa]

    Returns
    -------
    sigma : ndarray, shape (n_rows, N)
        Effective radial stress at every cell of every arc. [Pa]
    wall_flux : ndarray, shape (n_rows - 1,)
        Net flux through the boundary faces of each step, ``dr (flux[N] - flux[0])``: minus
        the vertical support from the walls (and insert) over the step (2D [N/m], 3D [N/rad]).
    """
    n_rows, n = A.shape
    sigma = np.empty((n_rows, n))
    sigma[0] = sigma_top
    wall_flux = np.empty(n_rows - 1)
    downwind = B > 0.0           # faces whose upwind cell is on the large-eta side
    ext = np.zeros(n + 2)        # sigma with an empty cell beyond each boundary face
    for i in range(n_rows - 1):
        ext[1:-1] = sigma[i]
        flux = B[i] * np.where(downwind[i], ext[1:], ext[:-1])
        force = A[i] * sigma[i] + dr[i] * (flux[1:] - flux[:-1]) + W[i]
        sigma[i + 1] = force / A[i + 1]
        wall_flux[i] = dr[i] * (flux[-1] - flux[0])
    return sigma, wall_flux


def explicit_march_inner(A, B, W, dr, sigma_top, inner_sigma_eff=None):
    """:func:`explicit_march` of an annular family, with the fluxes of both boundaries.

    The inner boundary (insert or rat-hole surface, docs/theory-insert.md I-6) carries flux
    only where it is an outflow face, unless ``inner_sigma_eff`` prescribes its stress (a
    traction-free rat hole: ``T / k``); then it must be an inflow face (``B_0 <= 0``) and its
    flux ``dr B_0 sigma_b`` enters cell 0 as a known boundary term, added to the cell weight.

    Parameters
    ----------
    A, B, W, dr, sigma_top
        As :func:`explicit_march`.
    inner_sigma_eff : float, optional
        Prescribed effective radial stress on the inner boundary. [Pa]

    Returns
    -------
    sigma : ndarray, shape (n_rows, N)
        Effective radial stress at every cell of every arc. [Pa]
    wall_flux, inner_flux : ndarray, shape (n_rows - 1,)
        Flux ``dr B sigma`` through the wall face and through the inner face of each step
        (N/rad).

    Raises
    ------
    ValueError
        A prescribed inner stress on an outflow inner face.
    """
    W_in = np.array(W, dtype=float, copy=True)
    if inner_sigma_eff is not None:
        if np.any(B[:, 0] > 0.0):
            raise ValueError("a prescribed inner-boundary stress needs an inflow inner face "
                             "(B_0 <= 0)")
        W_in[:, 0] -= dr * B[:, 0] * inner_sigma_eff
    sigma, _ = explicit_march(A, B, W_in, dr, sigma_top)
    b_wall, b_inner = B[:, -1], B[:, 0]
    wall_flux = dr * b_wall * np.where(b_wall <= 0.0, sigma[:-1, -1], 0.0)
    if inner_sigma_eff is not None:
        inner_flux = dr * b_inner * inner_sigma_eff
    else:
        inner_flux = dr * b_inner * np.where(b_inner > 0.0, sigma[:-1, 0], 0.0)
    return sigma, wall_flux, inner_flux


def locally_implicit_march(A, B, W, dr, sigma_top, inner_sigma_eff=None):
    r"""Upwind march of a family whose faces all carry flux towards the wall (``B <= 0``),
    explicit where the Courant number is at most 1 and minimally implicit where it exceeds 1.

    Per step, with ``D_j = dr (-B_{j+1})`` (Courant number ``nu_j = D_j / A_j``), sweeping from
    the inner face to the wall:

    .. math::
        \sigma_j' = \frac{\max(0, A_j - D_j)\,\sigma_j + \Phi_j + W_j}{A'_j + \max(0, D_j - A_j)},
        \qquad \Phi_{j+1} = \min(D_j, A_j)\,\sigma_j + \max(0, D_j - A_j)\,\sigma_j'

    (``Phi_j`` the force entering cell ``j`` through face ``j`` over the step, ``Phi_0 =
    dr (-B_0) sigma_b``). Where ``nu_j <= 1`` this is :func:`explicit_march`'s update; above 1
    it is the theta-scheme with ``theta = 1 - 1/nu_j``, the smallest implicit part that keeps
    every coefficient non-negative: conservative, monotone and stable at any Courant number,
    and at ``nu_j = 1`` exactly the whole old content leaves the cell (a jump on a face moves
    one cell without smearing; docs/theory-insert.md I-11).

    Parameters
    ----------
    A : ndarray, shape (n_rows, N)
        Projected area of each cell on each arc. [m2/rad]
    B : ndarray, shape (n_rows - 1, N + 1)
        Side-flux coefficients at the faces, on the upper arc of each step; all <= 0. [m]
    W : ndarray, shape (n_rows - 1, N)
        Weight of each cell between the arcs of each step. [N/rad]
    dr : ndarray, shape (n_rows - 1,)
        Step lengths, positive going down. [m]
    sigma_top : ndarray, shape (N,)
        Effective radial stress on the first arc. [Pa]
    inner_sigma_eff : float, optional
        Prescribed effective radial stress on the inner face (a rat hole's ``T / k``); none:
        the inner face carries no flux. [Pa]

    Returns
    -------
    sigma : ndarray, shape (n_rows, N)
        Effective radial stress at every cell of every arc. [Pa]
    wall_flux, inner_flux : ndarray, shape (n_rows - 1,)
        Flux ``dr B sigma`` through the wall face and the inner face of each step. [N/rad]

    Raises
    ------
    ValueError
        A face with ``B > 0`` (flux towards the inner face).
    """
    if np.any(B > 0.0):
        raise ValueError("the locally implicit march needs every face to carry flux towards the "
                         f"wall (B <= 0); got B up to {float(np.max(B)):.3g} m")
    n_rows, n = A.shape
    sb = 0.0 if inner_sigma_eff is None else float(inner_sigma_eff)
    D = dr[:, None] * -B[:, 1:]
    keep = np.maximum(0.0, A[:-1] - D)
    out = np.minimum(D, A[:-1])
    imp = np.maximum(0.0, D - A[:-1])
    den = A[1:] + imp
    phi0 = dr * -B[:, 0] * sb
    sigma = np.empty((n_rows, n))
    sigma[0] = sigma_top
    wall_flux = np.empty(n_rows - 1)
    for i in range(n_rows - 1):
        s = sigma[i]
        base = keep[i] * s + W[i]
        phi = np.empty(n + 1)
        phi[0] = phi0[i]
        phi[1:] = out[i] * s                  # final where the cell is explicit (imp = 0)
        implicit = np.flatnonzero(imp[i] > 0.0).tolist()
        if implicit:                          # the implicit cells, in sweep order
            o, g, b, d = out[i], imp[i], base, den[i]
            for j in implicit:
                phi[j + 1] = o[j] * s[j] + g[j] * (b[j] + phi[j]) / d[j]
        sigma[i + 1] = (base + phi[:-1]) / den[i]
        wall_flux[i] = -phi[n]
    return sigma, wall_flux, -phi0
