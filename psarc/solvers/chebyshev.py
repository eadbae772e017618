r"""Chebyshev points, barycentric interpolation and differentiation: the one copy.

Both high-accuracy solvers use polynomial interpolation at Chebyshev points: the spectral
solver of the centred families (:mod:`psarc.solvers.spectral`) collocates across the arc at
the first-kind points, the method of characteristics (:mod:`psarc.solvers.characteristics`)
interpolates along the march at second-kind (Lobatto) points and across the arc at first-kind
points. The barycentric formula of the second kind (Berrut and Trefethen 2004, eq. 4.2),

.. math:: p(x) = \frac{\sum_k w_k f_k / (x - x_k)}{\sum_k w_k / (x - x_k)},

is evaluated with the simplified weights of the Chebyshev points (eqs. 5.1 and 5.3 of the same
paper): first kind :math:`w_k = (-1)^k \sin((2k+1)\pi/(2n))`, second kind
:math:`w_j = (-1)^j` halved at both ends.

References
----------
.. [1] J.-P. Berrut and L. N. Trefethen, "Barycentric Lagrange interpolation", SIAM Review
   46(3), 501-517 (2004).
"""
from __future__ import annotations

import functools

import numpy as np


def _frozen(*arrays):
    """The arrays made read-only: the cached results below are shared by every caller."""
    for a in arrays:
        a.flags.writeable = False
    return arrays if len(arrays) > 1 else arrays[0]


@functools.lru_cache(maxsize=64)
def first_kind(n: int):
    r"""The ``n`` first-kind Chebyshev points on [-1, 1] (descending) and their weights.

    .. math:: x_k = \cos\frac{(2k+1)\pi}{2n},\qquad w_k = (-1)^k \sin\frac{(2k+1)\pi}{2n}

    Parameters
    ----------
    n : int
        Number of points. [-]

    Returns
    -------
    x, w : ndarray
        Points (descending) and barycentric weights. [-]

    Examples
    --------
    >>> x, w = first_kind(2)
    >>> [round(float(v), 6) for v in x]
    [0.707107, -0.707107]
    """
    k = np.arange(n)
    angle = (2 * k + 1) * np.pi / (2 * n)
    return _frozen(np.cos(angle), (-1.0) ** k * np.sin(angle))


def half_nodes(m: int):
    """Positive half of the ``2m`` first-kind Chebyshev points on [-1, 1], descending.

    The collocation points of an even (or odd) function of ``eta`` on [-1, 1] known on [0, 1]
    (docs/theory.md section 6).

    Parameters
    ----------
    m : int
        Number of positive points (modes of an even function). [-]

    Returns
    -------
    nodes, full, weights : ndarray
        The ``m`` positive points, the full set of ``2m`` points and its barycentric weights
        (read-only: cached).
    """
    full, weights = first_kind(2 * m)
    return full[:m], full, weights


def unit_first_kind(m: int):
    """The ``m`` first-kind Chebyshev points mapped to (0, 1) (ascending, ends excluded).

    Parameters
    ----------
    m : int
        Number of points. [-]

    Returns
    -------
    x, w : ndarray
        Points ``(1 - cos((2k+1) pi / 2m)) / 2`` and their barycentric weights (an affine map
        leaves the weights unchanged). [-]
    """
    x, w = first_kind(m)
    return 0.5 * (1.0 - x), w


def second_kind(n: int, lo: float, hi: float):
    """The ``n`` second-kind Chebyshev (Lobatto) points on ``[lo, hi]`` and their weights.

    Parameters
    ----------
    n : int
        Number of points, at least 2 (both ends included). [-]
    lo, hi : float
        Ends of the interval (any unit; the points carry it).

    Returns
    -------
    x, w : ndarray
        Points ``(lo + hi)/2 - (hi - lo)/2 cos(pi j/(n - 1))`` (ascending) and weights
        ``(-1)^j``, halved at both ends.
    """
    j = np.arange(n)
    x = 0.5 * (lo + hi) - 0.5 * (hi - lo) * np.cos(np.pi * j / (n - 1))
    w = (-1.0) ** j
    w[0] *= 0.5
    w[-1] *= 0.5
    return x, w


def diff_matrix(x, w):
    """Barycentric differentiation matrix on the points ``x`` with weights ``w``.

    ``D[i, j] = (w_j / w_i) / (x_i - x_j)`` off the diagonal, rows summing to zero
    (Berrut and Trefethen 2004, eq. 9.4).

    Parameters
    ----------
    x, w : ndarray
        Points and their barycentric weights.

    Returns
    -------
    ndarray
        ``(n, n)`` matrix: the derivative of the interpolant at the points.
    """
    dx = x[:, None] - x[None, :]
    np.fill_diagonal(dx, 1.0)
    D = (w[None, :] / w[:, None]) / dx
    np.fill_diagonal(D, 0.0)
    np.fill_diagonal(D, -D.sum(axis=1))
    return D


@functools.lru_cache(maxsize=64)
def parity_diff_matrices(m: int):
    """Differentiation matrices on the ``m`` positive half nodes for even and for odd functions.

    Parameters
    ----------
    m : int
        Number of positive points (:func:`half_nodes`). [-]

    Returns
    -------
    D_even, D_odd : ndarray
        ``(m, m)``: the derivative at the nodes of an even (odd) function from its node values
        (read-only: cached).
    """
    _, full, w = half_nodes(m)
    D = diff_matrix(full, w)
    mirror = D[:m, m:][:, ::-1]
    return _frozen(D[:m, :m] + mirror, D[:m, :m] - mirror)


def barycentric(values, x, w, x_out):
    """Barycentric interpolation of ``values`` at ``x_out`` (exact where ``x_out`` is a node).

    Parameters
    ----------
    values : ndarray
        Values on the nodes along the last axis.
    x, w : ndarray
        Nodes and their barycentric weights.
    x_out : array_like
        Points to evaluate at.

    Returns
    -------
    ndarray
        ``values.shape[:-1] + (len(x_out),)``.
    """
    x_out = np.atleast_1d(np.asarray(x_out, dtype=float))
    diff = np.subtract.outer(x_out, x)
    exact = np.abs(diff) <= 1e-15
    hit = bool(exact.any())
    if hit:
        diff[exact] = 1.0
    c = np.divide(w, diff, out=diff)   # the weights over the distances, in place
    out = (values @ c.T) / c.sum(axis=1)
    if hit:
        for i, j in zip(*np.nonzero(exact), strict=True):
            out[..., i] = values[..., j]
    return out


def barycentric_rows(values, x, w, x_out):
    """Barycentric interpolation of each row of ``values`` at that row's own points.

    Parameters
    ----------
    values : ndarray
        ``(m, n)``: values on the nodes, one row per function.
    x, w : ndarray
        The ``n`` nodes and their barycentric weights.
    x_out : array_like
        ``(m, k)``: the points of each row (exact where a point is a node).

    Returns
    -------
    ndarray
        ``(m, k)``.
    """
    x_out = np.asarray(x_out, dtype=float)
    diff = x_out[..., None] - x                       # (m, k, n)
    exact = np.abs(diff) <= 1e-15
    hit = bool(exact.any())
    if hit:
        diff[exact] = 1.0
    c = np.divide(w, diff, out=diff)
    out = np.matmul(c, values[:, :, None])[..., 0] / c.sum(axis=-1)
    if hit:
        i, k, j = np.nonzero(exact)
        out[i, k] = values[i, j]
    return out


def interpolate_parity(values, m: int, eta, parity: int = 1):
    """Interpolant of an even (``parity=1``) or odd (``-1``) function known on the half nodes.

    ``values @ P`` with the ``(m, len(eta))`` matrix of :func:`parity_interpolation_matrix`:
    the barycentric interpolant (:func:`barycentric`) of the function mirrored about
    ``eta = 0``, folded onto the half nodes.

    Parameters
    ----------
    values : ndarray
        Values at the ``m`` positive half nodes (:func:`half_nodes`) along the last axis.
    m : int
        Number of half nodes. [-]
    eta : array_like
        Points in [-1, 1] to evaluate at. [-]
    parity : {1, -1}
        Symmetry of the function about ``eta = 0``.

    Returns
    -------
    ndarray
        The interpolant at ``eta``.
    """
    return np.asarray(values, dtype=float) @ parity_interpolation_matrix(m, eta, parity)


def parity_interpolation_matrix(m: int, eta, parity: int = 1):
    r"""The matrix ``P`` with ``values @ P`` the interpolant at ``eta`` of an even (``parity=1``)
    or odd (``-1``) function known at the ``m`` positive half nodes.

    .. math:: P_{kj} = \ell_k(\eta_j) + p\,\ell_{2m-1-k}(\eta_j)

    with :math:`\ell_k` the Lagrange basis of the ``2m`` first-kind points (barycentric form,
    :func:`barycentric`; a column of the identity where ``eta_j`` is a node) and the mirrored
    node :math:`x_{2m-1-k} = -x_k`. Cached on ``(m, eta, parity)``.

    Parameters
    ----------
    m : int
        Number of half nodes (:func:`half_nodes`). [-]
    eta : array_like
        Points in [-1, 1]. [-]
    parity : {1, -1}
        Symmetry of the function about ``eta = 0``.

    Returns
    -------
    ndarray
        ``(m, len(eta))``, read-only (cached up to 4096 points).
    """
    eta = np.atleast_1d(np.asarray(eta, dtype=float)).ravel()
    if eta.size > 4096:   # not cached: a one-off set of points
        return _parity_matrix.__wrapped__(int(m), eta.tobytes(), int(parity))
    return _parity_matrix(int(m), eta.tobytes(), int(parity))


@functools.lru_cache(maxsize=128)
def _parity_matrix(m: int, eta_bytes: bytes, parity: int):
    _, full, w = half_nodes(m)
    full_matrix = barycentric(np.eye(2 * m), full, w, np.frombuffer(eta_bytes))
    return _frozen(full_matrix[:m] + parity * full_matrix[m:][::-1])


def interpolate_even(values, m: int, eta):
    """The even Chebyshev interpolant of ``values`` (on the half nodes) at ``eta``.

    Parameters
    ----------
    values : ndarray
        Values at the ``m`` positive half nodes along the last axis.
    m : int
        Number of half nodes. [-]
    eta : array_like
        Points to evaluate at. [-]

    Returns
    -------
    ndarray
        The interpolant at ``eta``.
    """
    return interpolate_parity(values, m, eta, 1)
