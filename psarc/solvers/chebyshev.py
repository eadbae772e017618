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

The method of characteristics also integrates along its characteristics here
(:func:`dop853`): scipy's DOP853 (Hairer, Norsett and Wanner 1993, sec. II.5; its tableau, initial
step, error norm and step control, with Gustafsson's predictive factor of Hairer's RADAU5 where
it is smaller) applied to many independent systems at once, each with its own step size.

References
----------
.. [1] J.-P. Berrut and L. N. Trefethen, "Barycentric Lagrange interpolation", SIAM Review
   46(3), 501-517 (2004).
.. [2] E. Hairer, S. P. Norsett and G. Wanner, "Solving Ordinary Differential Equations I:
   Nonstiff Problems", 2nd ed., Springer (1993).
.. [3] E. Hairer and G. Wanner, "Solving Ordinary Differential Equations II: Stiff and
   Differential-Algebraic Problems", 2nd ed., Springer (1996).
"""
from __future__ import annotations

import functools

import numpy as np
from scipy.integrate._ivp import dop853_coefficients as _DOP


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
    diff = x_out[:, None] - x[None, :]
    exact = np.abs(diff) <= 1e-15
    diff[exact] = 1.0
    c = w[None, :] / diff
    out = (values @ c.T) / c.sum(axis=1)
    for i, j in zip(*np.nonzero(exact), strict=True):
        out[..., i] = values[..., j]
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


_NS = _DOP.N_STAGES   # scipy's DOP853 tableau (Hairer's coefficients)
_A, _B, _C = _DOP.A[:_NS, :_NS], _DOP.B, _DOP.C[:_NS]
_TOO_SMALL = "Required step size is less than spacing between numbers."


def _rms(x):
    return np.sqrt(np.einsum("ij,ij->j", x, x) / x.shape[0])


def dop853(make, y0, rtol: float, atol):
    """Integrate ``n`` independent systems ``dy/dtau = f(tau, y)`` from ``tau = 0`` to 1, each
    with its own step size: scipy's DOP853 (its tableau, initial step, error norm and step
    control: ``solve_ivp(..., method="DOP853")``) applied to every system on its own, all
    advanced together, a finished one dropped (docs/theory-insert.md I-11).

    After two accepted steps the next step is the smaller of scipy's and Gustafsson's
    predictive one (Hairer and Wanner 1996, sec. IV.8; their RADAU5),
    ``h_n+1 = 0.9 h_n (h_n / h_n-1) (err_n-1 / err_n^2)^(1/8)`` with ``err_n-1 >= 0.01``: where
    the error at a fixed step grows from step to step (a step that must shrink step by step)
    it shrinks the step before it fails, instead of every other step failing. A step is
    accepted, as in scipy, where its error norm is below 1.

    Parameters
    ----------
    make : callable
        ``make(idx)`` returns ``f(tau, y)`` of the systems ``idx`` (``tau`` shape ``(m,)``,
        ``y`` and the result shape ``(k, m)``).
    y0 : numpy.ndarray
        Start values, shape ``(k, n)``. [units of y]
    rtol : float
        Relative tolerance. [-]
    atol : numpy.ndarray
        Absolute tolerance of each of the ``k`` components. [units of y]

    Returns
    -------
    numpy.ndarray
        ``y`` at ``tau = 1``, shape ``(k, n)``.
    """
    k, n = y0.shape
    out = np.empty((k, n))
    idx = np.arange(n)
    fun, y, atol = make(idx), np.array(y0, dtype=float), np.asarray(atol, float)[:, None]
    tau = np.zeros(n)
    f = fun(tau, y)
    with np.errstate(divide="ignore", invalid="ignore"):   # scipy's select_initial_step
        scale = atol + np.abs(y) * rtol
        d0, d1 = _rms(y / scale), _rms(f / scale)
        h0 = np.where((d0 < 1e-5) | (d1 < 1e-5), 1e-6, 0.01 * d0 / d1)
        h0 = np.minimum(h0, 1.0)
        d2 = _rms((fun(h0, y + h0 * f) - f) / scale) / h0
        h1 = np.where((d1 <= 1e-15) & (d2 <= 1e-15), np.maximum(1e-6, h0 * 1e-3),
                      (0.01 / np.maximum(d1, d2)) ** (1.0 / 8.0))
    h_abs = np.minimum(np.minimum(100.0 * h0, h1), 1.0)
    buf = np.empty((_NS + 1) * k * n)
    h_acc, e_acc = np.zeros(n), np.ones(n)   # the last accepted step and its error
    retry = None    # the systems whose last attempt was rejected (None: none)
    while True:
        min_step = 10.0 * np.spacing(tau)    # scipy's 10 |nextafter(t, inf) - t|, t >= 0
        if retry is None:
            h_abs = np.maximum(h_abs, min_step)
        else:
            if (retry & (h_abs < min_step)).any():
                raise ValueError(f"the characteristic solver failed: {_TOO_SMALL}")
            h_abs = np.where(retry, h_abs, np.maximum(h_abs, min_step))
        t_new = np.minimum(tau + h_abs, 1.0)
        h = t_new - tau
        m = tau.size
        K = buf[:(_NS + 1) * k * m].reshape(_NS + 1, k * m)   # the stages
        K[0] = f.reshape(-1)
        at = np.multiply.outer(_C, h)
        at += tau     # the stages' tau
        for st in range(1, _NS):
            dy = (_A[st, :st] @ K[:st]).reshape(k, m)
            dy *= h
            dy += y
            K[st] = fun(at[st], dy).reshape(-1)
        y_new = (_B @ K[:_NS]).reshape(k, m)
        y_new *= h
        y_new += y
        f_new = fun(tau + h, y_new)
        K[_NS] = f_new.reshape(-1)
        scale = np.maximum(np.abs(y), np.abs(y_new))
        scale *= rtol
        scale += atol
        e5, e3 = (((E @ K).reshape(k, m) / scale) ** 2 for E in (_DOP.E5, _DOP.E3))
        e5, e3 = e5.sum(axis=0), e3.sum(axis=0)
        denom = 0.01 * e3 + e5
        with np.errstate(divide="ignore", invalid="ignore"):
            err = np.where(denom > 0.0, h * e5 / np.sqrt(denom * k), 0.0)
            fac = 0.9 * err ** (-1.0 / 8.0)
        ok = err < 1.0
        grow = np.minimum(10.0, fac)
        if retry is not None:
            grow = np.where(retry, np.minimum(1.0, grow), grow)
        # Gustafsson's predictive factor after two accepted steps (as in Hairer's RADAU5), when
        # smaller: an error growing from step to step shrinks the next step before it fails
        with np.errstate(divide="ignore", invalid="ignore"):
            pred = 0.9 * (h / h_acc) * (e_acc / (err * err)) ** (1.0 / 8.0)
        grow = np.where(h_acc > 0.0, np.minimum(grow, np.clip(pred, 0.2, 10.0)), grow)
        if ok.all():
            h_acc, e_acc = h, np.maximum(err, 1e-2)
            h_abs, tau, y, f, retry = h * grow, t_new, y_new, f_new, None
        else:
            h_acc, e_acc = np.where(ok, h, h_acc), np.where(ok, np.maximum(err, 1e-2), e_acc)
            h_abs = h * np.where(ok, grow, np.fmax(0.2, fac))
            tau = np.where(ok, t_new, tau)
            y, f, retry = np.where(ok, y_new, y), np.where(ok, f_new, f), ~ok
        done = tau >= 1.0
        if done.any():
            out[:, idx[done]] = y[:, done]
            keep = ~done
            if not keep.any():
                return out
            idx, tau, h_abs, y, f = idx[keep], tau[keep], h_abs[keep], y[:, keep], f[:, keep]
            h_acc, e_acc = h_acc[keep], e_acc[keep]
            retry = None if retry is None else retry[keep]
            fun = make(idx)
