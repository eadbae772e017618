r"""Piecewise polynomials of the autonomous flows of the characteristics (docs/theory-insert.md
I-11, I-12): :class:`Branch`, a function as polynomials of low degree on adaptive pieces,
:func:`piecewise`, which builds one, and :func:`branch`, the inverse of a flow's coordinate
(``eta`` of ``v``, :class:`psarc.solvers.lineflow.Flow`) by Newton-Raphson, with ``H`` and the
fit of the flow evaluated on equal pieces of degree 12 (:func:`time_pieces`; their Chebyshev
series have degree up to 256), as is the coordinate itself.
"""
from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from numpy.polynomial import chebyshev as _cheb

#: Degree of the pieces of :class:`Branch`. [-]
BRANCH_DEGREE = 8
#: Most equal cells of the lookup of a :class:`Branch`'s pieces. [-]
CELLS = 4096
#: Points of the table of the coordinate that starts the inversion. [-]
START_TABLE = 257
#: Degree and fewest equal pieces of the piecewise form of ``H`` and the fit. [-]
TIME_DEGREE, TIME_PIECES = 12, 32
#: Tolerance of that form's last two Chebyshev coefficients, relative to the largest value of
#: each function. [-]
TIME_TOL = 2e-16


@dataclass
class Branch:
    """A function as piecewise polynomials (the pieces ``[edges[k], edges[k + 1]]``, the
    monomial coefficients ``coef[k]`` of piece ``k`` in its variable on [-1, 1], highest
    first), such as ``eta`` of the
    coordinate ``v`` of a characteristic on one side of the zero: ``v = T(eta)`` (no zero; it
    advances by the time travelled) or ``v = |eta - z| exp(F'(z) H(eta))`` (multiplied by
    ``exp(F'(z) time)``)."""
    coef: np.ndarray
    edges: np.ndarray

    def __post_init__(self):
        self.lo, self.hi = float(self.edges[0]), float(self.edges[-1])
        # a column per piece: its start, 2 / its width and its coefficients
        self.table = np.vstack([self.edges[:-1], 2.0 / np.diff(self.edges), self.coef.T])
        # the pieces halved from equal ones: the piece of each of m equal cells whose edges
        # hold all the pieces' (None: more than CELLS needed)
        # (at least as many cells as pieces)
        self.cells, m = None, 1 << (self.edges.size - 2).bit_length()
        inner = (self.edges[1:-1] - self.lo) / (self.hi - self.lo)
        while m <= CELLS:
            if np.all(np.abs(inner * m - np.round(inner * m)) <= 1e-9):
                mid = self.lo + (self.hi - self.lo) * (np.arange(m) + 0.5) / m
                self.cells = m / (self.hi - self.lo), np.searchsorted(self.edges[1:-1], mid)
                break
            m *= 2

    def eta(self, v):
        """The function (``eta``) at ``v`` (Horner's rule on each point's piece).

        Parameters
        ----------
        v : numpy.ndarray
            Coordinates in ``[lo, hi]``. [-]

        Returns
        -------
        numpy.ndarray
            ``eta``. [-]
        """
        if self.cells is None:
            k = np.clip(np.searchsorted(self.edges, v, side="right") - 1, 0,
                        self.coef.shape[0] - 1)
        else:   # (NaN: cell 0)
            scale, piece = self.cells
            k = piece.take(np.fmin(np.fmax((v - self.lo) * scale, 0.0),
                                   piece.size - 1.0).astype(np.intp))
        t = self.table   # (gathers row by row: one array of all rows would leave the cache)
        y = v - t[0].take(k)
        y *= t[1].take(k)
        y -= 1.0    # the local variable in [-1, 1]
        out = t[2].take(k)
        for col in t[3:]:
            out *= y
            out += col.take(k)
        return out


@functools.lru_cache(maxsize=4)
def _nodes(n):
    """The ``n`` Chebyshev points of the first kind on [-1, 1] (descending) and the matrix from
    values there to Chebyshev coefficients."""
    xk = np.cos((2 * np.arange(n) + 1) * np.pi / (2 * n))
    return xk, np.linalg.inv(_cheb.chebvander(xk, n - 1))


def _clenshaw(x, c):
    """The Chebyshev series of the columns of ``c`` at ``x`` (1-D): one row each; Clenshaw's
    recurrence as numpy's ``chebval``, operation for operation, in place."""
    if c.shape[0] < 3:
        return _cheb.chebval(x, c)
    x2 = 2.0 * x
    c0, c1, buf = (np.empty((c.shape[1], x.size)) for _ in range(3))
    c0[:], c1[:] = c[-2][:, None], c[-1][:, None]
    for ci in c[-3::-1, :, None]:
        np.multiply(c1, x2, out=buf)
        buf += c0                       # c0 + c1 x2
        np.subtract(ci, c1, out=c0)     # c_i - c1
        c1, buf = buf, c1
    c1 *= x
    c1 += c0
    return c1


@functools.lru_cache(maxsize=4)
def _monomials(n):
    """Row ``k``: the monomial coefficients of the Chebyshev polynomial ``T_k`` (``n`` rows)."""
    mono = np.zeros((n, n))
    for row in range(n):
        mono[row, :row + 1] = _cheb.cheb2poly(np.eye(n)[row])[:row + 1]
    return mono


def piecewise(f, lo, hi, start, tol):
    """The :class:`Branch` of ``f`` on ``[lo, hi]``: pieces of degree ``BRANCH_DEGREE`` from
    ``start`` equal ones, halved until their last two Chebyshev coefficients are within ``tol``;
    None if ``f`` returns None or that needs pieces narrower than 2^-32 of the first ones.

    Parameters
    ----------
    f : callable
        Values at an array of points, or None.
    lo, hi : float
        The interval. [-]
    start : int
        Pieces at the start. [-]
    tol : float
        Tolerance of the last two Chebyshev coefficients. [-]

    Returns
    -------
    Branch or None
    """
    n = BRANCH_DEGREE + 1
    xk, V = _nodes(n)
    a = np.linspace(lo, hi, start + 1)
    a, b = a[:-1], a[1:]
    done = []   # (starts, ends, Chebyshev coefficients) of each round's converged pieces
    for _ in range(32):
        v = 0.5 * (a + b)[:, None] + 0.5 * (b - a)[:, None] * xk
        e = f(v.ravel())
        if e is None:
            return None
        coef = e.reshape(a.size, n) @ V.T
        good = np.all(np.isfinite(coef), axis=1) & (np.max(np.abs(coef[:, -2:]), axis=1) <= tol)
        done.append((a[good], b[good], coef[good]))
        if good.all():
            starts, ends, coef = (np.concatenate(v) for v in zip(*done, strict=True))
            order = np.argsort(starts)
            edges = np.append(starts[order], ends[order[-1]])
            # monomials, highest first, for Horner's rule (degree 8: at most 2^7 times the
            # Chebyshev coefficients)
            mono = coef[order] @ _monomials(n)
            return Branch(mono[:, ::-1], edges)
        m = 0.5 * (a + b)
        a, b = np.concatenate([a[~good], m[~good]]), np.concatenate([m[~good], b[~good]])
    return None


def branch(fl, sgn, lo, hi, start=32):
    """The :class:`Branch` of ``eta`` of the coordinate of flow ``fl`` on the side ``sgn``
    (``eta`` in ``[lo, hi]``): pieces of degree ``BRANCH_DEGREE`` from ``start`` equal ones,
    halved until their last two Chebyshev coefficients are below 1e-14; None if that fails.

    Parameters
    ----------
    fl : Flow
        :class:`psarc.solvers.lineflow.Flow`.
    sgn : float
        The side of the zero. [-]
    lo, hi : float
        The range of ``eta`` of the side. [-]
    start : int, optional
        Pieces at the start. [-]

    Returns
    -------
    Branch or None
    """
    v_ends = fl.coord(np.array([lo, hi]), sgn)
    v_lo, v_hi = float(np.min(v_ends)), float(np.max(v_ends))
    return piecewise(lambda v: _invert(fl, v, sgn, lo, hi), v_lo, v_hi, start, 1e-14)


def time_pieces(fl):
    """``H`` and the fit of flow ``fl`` (their domain [0, 1]) on ``TIME_PIECES`` or, if more, as
    many as the fit's degree (doubled up to eight times) equal pieces of degree ``TIME_DEGREE``,
    or their Chebyshev series in one array where the pieces' last two Chebyshev coefficients do
    not fall within ``TIME_TOL`` of each function's largest value (on the first pieces' points).

    Parameters
    ----------
    fl : Flow
        :class:`psarc.solvers.lineflow.Flow`.

    Returns
    -------
    callable
        ``eta -> (H, fit)``: one array, ``H`` and the fit in turn, each of the shape of
        ``eta``.
    """
    both = np.zeros((fl.H.coef.size, 2))
    both[:, 0], both[:fl.fit.coef.size, 1] = fl.H.coef, fl.fit.coef

    def series(e):
        return _clenshaw(2.0 * e - 1.0, both)
    n = TIME_DEGREE + 1
    xk, V = _nodes(n)
    m, size = max(TIME_PIECES, fl.fit.coef.size - 1), None
    for _ in range(4):
        a = np.arange(m) / m
        vals = series((a[:, None] + (0.5 + 0.5 * xk) / m).ravel())    # (2, m n)
        if size is None:    # each function's largest value, on the first pieces' points
            size = np.max(np.abs(vals), axis=1)
        coef = vals.reshape(2, m, n) @ V.T      # (2, m, n) Chebyshev coefficients
        if np.all(np.isfinite(coef)) and np.all(
                np.max(np.abs(coef[..., -2:]), axis=(1, 2)) <= TIME_TOL * size):
            break
        m *= 2
    else:
        return series
    # monomials, highest first: table j holds the two functions' j-th, a column per piece
    mono = np.ascontiguousarray(np.transpose((coef @ _monomials(n))[..., ::-1], (2, 0, 1)))

    def pieces(e):
        x = e * m
        k = np.fmin(np.fmax(np.floor(x), 0.0), m - 1.0).astype(np.intp)   # (NaN: piece 0)
        y = x - k
        y *= 2.0
        y -= 1.0
        r = mono[0].take(k, axis=1)
        for c in mono[1:]:
            r *= y
            r += c.take(k, axis=1)
        return r
    return pieces


def _invert(fl, v, sgn, lo, hi):
    """``eta`` in ``[lo, hi]`` with ``coord(eta) = v`` (monotone): Newton-Raphson kept in the
    bracket (bisection where a step leaves it)."""
    both = fl.time()
    if fl.zero is None:
        def f(e):
            H, fit = both(e)
            return H - v, fit
    else:
        with np.errstate(divide="ignore"):
            lv = np.log(v)

        def f(e):
            dz = e - fl.zero
            H, fit = both(e)
            with np.errstate(divide="ignore", invalid="ignore"):
                return np.log(np.abs(dz)) + fl.slope * H - lv, 1.0 / dz + fl.slope * fit
    # the start: cubic Hermite interpolation in a table of the coordinate and its derivative
    # (monotone in eta; one per side)
    if (lo, hi) not in fl.tables:
        grid = lo + (hi - lo) * 0.5 * (1.0 - np.cos(np.linspace(0.0, np.pi, START_TABLE)[1:-1]))
        H, fit = both(grid)
        if fl.zero is None:
            key, dkey = H, fit
        else:
            dz = grid - fl.zero
            with np.errstate(divide="ignore", invalid="ignore"):
                key = np.abs(dz) * np.exp(fl.slope * H)
                dkey = key * (1.0 / dz + fl.slope * fit)
        rise = 1.0 if key[-1] > key[0] else -1.0
        with np.errstate(divide="ignore"):
            fl.tables[(lo, hi)] = grid, key, 1.0 / dkey, rise, rise * key
    grid, key, de, rise, ascending = fl.tables[(lo, hi)]
    # (np.minimum/np.maximum: np.clip's, without its wrapper)
    i = np.minimum(np.maximum(np.searchsorted(ascending, rise * v) - 1, 0), key.size - 2)
    w = key[i + 1] - key[i]
    with np.errstate(divide="ignore", invalid="ignore"):
        x = np.minimum(np.maximum((v - key[i]) / w, 0.0), 1.0)
    r = 1.0 - x
    e = (grid[i] * (1.0 + 2.0 * x) + (w * de[i]) * x) * (r * r) + (
        grid[i + 1] * (3.0 - 2.0 * x) - (w * de[i + 1]) * r) * (x * x)
    finite = np.isfinite(e)
    if not finite.all():
        e = np.where(finite, e, np.interp(rise * v, ascending, grid))
    e = np.minimum(np.maximum(e, lo), hi)
    a, b = np.full(v.shape, lo), np.full(v.shape, hi)
    for _ in range(60):
        val, der = f(e)
        val *= rise
        a, b = np.where(val < 0.0, e, a), np.where(val > 0.0, e, b)
        with np.errstate(divide="ignore", invalid="ignore"):
            step = e - val / (rise * der)
        # converged: a step within 1e-15, or within the round-off of the coordinate's log
        if np.all(np.abs(step - e) <= 1e-15 * (1.0 + 1.0 / np.abs(der))):
            return step
        e = np.where((step >= a) & (step <= b), step, 0.5 * (a + b))
    return None
