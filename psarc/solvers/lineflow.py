r"""The characteristics of an annular family on a line piece, as one autonomous flow
(docs/theory-insert.md I-11, I-12).

On a line piece the contact angle is fixed and ``z_c = z_a + z_b t``, ``R = r_b (t - t_R)``
are affine in the label (:class:`psarc.solvers.tracing.ArcTable`), with ``t_R = -r_a / r_b``
the label where ``R`` vanishes: the arcs are similar about it. In ``u = ln|t - t_R|`` the
speed of the characteristics is a function of ``eta`` alone,

.. math:: \frac{d\eta}{du} = F(\eta) = (t - t_R)\,\frac{b}{a}
    = -\frac{\hat n_b(\eta)}{r_b \cos\theta\,\Delta\theta},

so the time a characteristic takes from ``eta_0`` to ``eta`` is ``T(eta) - T(eta_0)``,
``T = int d eta / F`` (a Chebyshev series; with an attracting zero ``z`` of ``F``,
``T = ln|eta - z| / F'(z) + H``, ``H = int h``, ``h = 1/F - 1/(F'(z)(eta - z))`` analytic, from
``F``'s Taylor series at ``z`` where the difference cancels), and ``ln G`` and ``J`` along it
are quadratures of known functions,

.. math:: \ln G_1 = \ln G_0 + \int p\,du,\qquad
    J_1 = e^{-L_1} J_0 + \int q\, e^{L(u) - L_1}\,du,

``p = (t - t_R) P``, ``q = (t - t_R) Q``, ``L`` the running integral of ``p``
(:func:`psarc.solvers.tracing.rates`). Along a characteristic ``eta`` is a function of the
coordinate ``v = T(eta)``, which advances by the time travelled, or, towards a zero,
``v = |eta - z| exp(F'(z) H(eta))``, which the time multiplies by ``exp(F'(z) du)`` and which
reaches the zero analytically: :func:`flow` fits ``T`` and the inverse
(:class:`~psarc.solvers.piecewise.Branch`, piecewise polynomials), :func:`trace` takes each
characteristic's end from them (or ``eta = 0`` at the inner end) and integrates in ``u`` on
adaptive Chebyshev-Lobatto panels (17 points, halved, a characteristic's first panel at a
quarter, where the last two Chebyshev coefficients of an integrand exceed the tolerance; with a
zero inside the arcs, the first panel ends where the characteristic comes within ``NEAR`` of it
and the rest starts in panels of ``FIRST_TIME / |G'(z)|``), all panels of all characteristics
in one rate evaluation a round. Where the flow's assumptions fail
(``r_b = 0``, more than one zero, a repelling zero or one within 0.02 of an end of the arcs, a
characteristic leaving the arcs or not converged, non-finite values) the characteristics are
flagged, and the tracer integrates them with DOP853 instead
(:func:`merge`). :func:`autonomous` and :func:`trace_u` are the flow's machinery for any label
variable ``u`` (the pencil's, :mod:`psarc.solvers.pencilflow`, has its zero at the end of the
arcs, ``eta = 1``).
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field

import numpy as np
from numpy.polynomial import Chebyshev
from numpy.polynomial import chebyshev as _cheb
from scipy.fft import dct
from scipy.optimize import brentq

from .piecewise import branch, time_pieces

#: Chebyshev-Lobatto points of a panel. [-]
PANEL_POINTS = 17
#: Tolerance of a panel's error estimate (its last two Chebyshev coefficients), relative to the
#: tracer's. [-]
SAFETY = 1.0
#: Where a characteristic's first panel is split (the rest are halved), a fraction of it. [-]
FIRST_SPLIT = 0.25
#: The first panels of a flow with a zero inside the arcs: ``FIRST_TIME / |G'(z)|`` long, at
#: most ``FIRST_MAX`` of them. [-]
FIRST_TIME, FIRST_MAX = 4.0, 4
#: There, a characteristic's first panel ends where it comes within ``NEAR`` of the zero (where
#: it sweeps across the arcs fastest, the rest split as above). [-]
NEAR = 0.1
#: Panels evaluated at once (their arrays stay in the processor's cache). [-]
BLOCK = 640
#: Rounds of panel halving before a characteristic is handed to DOP853. [-]
MAX_ROUNDS = 30
#: Samples of ``F`` on [0, 1] for its zeros. [-]
SAMPLES = 129
#: Degrees of the Chebyshev fits of ``1/F`` (or ``h``) tried, lowest first. [-]
FIT_DEGREES = (32, 64, 128, 256)
#: Radius of the circle about a zero of ``F`` on which its Taylor series is taken. [-]
RING = 0.02


@functools.lru_cache(maxsize=4)
def panel_rule(n: int = PANEL_POINTS):
    """Chebyshev-Lobatto points on [-1, 1], the cumulative integration matrix, the
    Clenshaw-Curtis weights, and the map to the last two Chebyshev coefficients.

    Parameters
    ----------
    n : int
        Number of points, odd, at least 3. [-]

    Returns
    -------
    x, C, w, T : numpy.ndarray
        Points (ascending), ``(C f)_k = int_{-1}^{x_k} f``, the weights ``C[-1]``, and ``T``
        (``n x 2``) with ``f @ T`` the last two Chebyshev coefficients of ``f`` (their
        magnitudes estimate the error of a panel). [-]
    """
    x = -np.cos(np.pi * np.arange(n) / (n - 1))
    Vinv = np.linalg.inv(_cheb.chebvander(x, n - 1))
    integ = np.stack([_cheb.chebint(np.eye(n)[i], lbnd=-1.0) for i in range(n)], axis=1)
    C = _cheb.chebvander(x, n) @ integ @ Vinv
    return x, C, C[-1].copy(), Vinv[-2:].T.copy()


@dataclass
class Flow:
    """The time function of a flow traced in direction ``d`` of its label variable ``u``
    (``u = ln|t - t_R|`` on a line piece, increasing if ``d = 1``; ``G = d F``, ``tau = d u``).

    Attributes: ``t_R`` [m]; ``side`` the sign of ``t - t_R`` on a line piece; ``zero`` the
    attracting zero of ``G`` (None: ``G`` of one sign, the characteristics reach the end
    ``sink`` of the arcs), ``slope = G'(zero)``; ``fit`` the Chebyshev series of ``1/G`` (or
    of ``h``) in ``eta``, ``H`` its integral from 0; ``branches``
    the :class:`~psarc.solvers.piecewise.Branch` of each side (``-1``, ``1``; one, ``1``, without
    a zero; one, ``-1``, with the zero at ``eta = 1``);
    ``integrands`` ``(u, eta) -> (p, q)`` (:func:`autonomous`).
    """
    t_R: float
    side: float
    d: float
    zero: float | None
    slope: float
    sink: float
    fit: Chebyshev
    H: Chebyshev
    branches: dict
    integrands: object
    tables: dict = field(default_factory=dict)
    first: float = math.inf

    def coord(self, eta, sgn):
        """The coordinate ``v`` of :class:`~psarc.solvers.piecewise.Branch` at ``eta``.

        Parameters
        ----------
        eta : numpy.ndarray
            Positions along the arcs. [-]
        sgn : float or numpy.ndarray
            The side of the zero (unused: ``|eta - z|`` carries it). [-]

        Returns
        -------
        numpy.ndarray
            ``T(eta)``, or ``|eta - z| exp(G'(z) H(eta))``. [-]
        """
        H = self.time()(eta)[0]
        if self.zero is None:
            return H
        return np.abs(eta - self.zero) * np.exp(self.slope * H)

    def time(self):
        """``H`` and the fit in piecewise form (:func:`psarc.solvers.piecewise.time_pieces`).

        Returns
        -------
        callable
            ``eta -> (H, fit)``. [-]
        """
        if "time" not in self.tables:
            self.tables["time"] = time_pieces(self)
        return self.tables["time"]

    def advance(self, v0, s):
        """The coordinate after the time ``s`` from ``v0``.

        Parameters
        ----------
        v0 : numpy.ndarray
            Coordinates at the start. [-]
        s : numpy.ndarray
            Time travelled, ``d (u - u0)``. [-]

        Returns
        -------
        numpy.ndarray
            ``v0 + s``, or ``v0 exp(G'(z) s)``. [-]
        """
        return v0 + s if self.zero is None else v0 * np.exp(self.slope * s)


def _fit(f, lo, hi, degrees, scale=0.0):
    """Chebyshev series of ``f`` on ``[lo, hi]`` at first-kind points, the lowest degree of
    ``degrees`` whose last four coefficients are below 1e-13 of the largest (or of ``scale``,
    the size of what ``f`` is part of); None if none."""
    for deg in degrees:
        n = deg + 1
        x = 0.5 * (lo + hi) - 0.5 * (hi - lo) * np.cos((2 * np.arange(n) + 1) * np.pi / (2 * n))
        vals = f(x)
        if not np.all(np.isfinite(vals)):
            return None
        # interpolation at the points (Chebyshev.fit's, in a DCT-II): T_k(-cos a) = (-1)^k cos(k a)
        c = dct(vals, type=2) / n
        c[0] *= 0.5
        c[1::2] *= -1.0
        coef = np.abs(c)
        if np.max(coef[-4:]) <= 1e-13 * max(float(np.max(coef)), scale):
            return Chebyshev(c, domain=[lo, hi])
    return None


def flow(line, line_rates, d, count):
    """The time function of the characteristics of a line piece, or None where the flow does not
    apply (``r_b = 0``, ``F`` not finite, more than one zero of ``F``, a repelling one, one within
    0.02 of an end of the arcs, a fit that does not converge).

    Parameters
    ----------
    line : tuple
        ``((z_a, z_b), (r_a, r_b), c)``: ``z_c = z_a + z_b t`` and ``R = r_a + r_b t`` [m, -]
        and the constants ``c`` of ``line_rates`` (:meth:`psarc.solvers.tracing.Tracer._line`
        at 0).
    line_rates : callable
        :func:`psarc.solvers.tracing.line_rates`.
    d : {1.0, -1.0}
        Direction of travel in ``u = ln|t - t_R|``. [-]
    count : callable
        Called once per rate evaluation (the tracer's budget).

    Returns
    -------
    Flow or None
        (its fits converged to round-off, whatever the tracer's tolerance)
    """
    (za, zb), (ra, rb), c = line
    za, zb, ra, rb = float(za), float(zb), float(ra), float(rb)
    if rb == 0.0 or not all(math.isfinite(v) for v in (za, zb, ra, rb)):
        return None
    t_R = -ra / rb
    base = ((za + zb * t_R, zb), (ra, rb), c)
    side = 1.0 if rb > 0.0 else -1.0

    def G(eta):   # d F(eta), at t - t_R = 1 (any label: F is autonomous)
        count()
        return d * line_rates(za, rb, eta, c)[0]

    def integrands(u, eta):   # p, q at u = ln|t - t_R| (per unit time d u)
        xs = side * np.exp(u)
        _, P, Q = line_rates(base[0][0] + zb * xs, rb * xs, np.minimum(np.maximum(eta, 1e-12),
                                                                         1.0), c)
        dx = d * xs
        return dx * P, dx * Q
    return autonomous(G, d, integrands, t_R=t_R, side=side)


def autonomous(G, d, integrands, end_zero=False, t_R=0.0, side=1.0):
    """The time function of an autonomous flow ``d eta / dtau = G(eta)`` on [0, 1] (one
    attracting zero at most, not within 0.02 of an end; or, ``end_zero``, one at ``eta = 1``,
    where the arcs end, and ``G > 0`` below it), or None where it does not apply.

    Parameters
    ----------
    G : callable
        The speed at an array of ``eta`` (real, or complex about the zero: analytic). [-]
    d : {1.0, -1.0}
        The direction of travel, ``tau = d u`` in the label variable ``u``. [-]
    integrands : callable
        ``(u, eta) -> (p, q)``: ``P dt/dtau`` [-] and ``Q dt/dtau`` [Pa] at the label variable
        ``u`` and ``eta``.
    end_zero : bool, optional
        The zero is at ``eta = 1`` (``G(1) = 0`` to round-off).
    t_R : float, optional
        The label about which a line piece's arcs are similar. [m]
    side : float, optional
        The sign of ``t - t_R`` on a line piece. [-]

    Returns
    -------
    Flow or None
        Its fits converged to round-off.
    """
    e = np.linspace(0.0, 1.0, SAMPLES)
    g = G(np.maximum(e, 1e-12))
    if not np.all(np.isfinite(g)) or not np.any(g):
        return None
    if end_zero:
        if not (np.all(g[:-1] > 0.0) and abs(g[-1]) <= 1e-10 * np.max(g)):
            return None
        change, sgn = np.zeros(1, int), np.ones(1)
    else:
        nz = np.nonzero(g)[0]     # a zero exactly on a sample is bracketed by its neighbours
        if nz[0] != 0 or nz[-1] != e.size - 1:
            return None   # a zero at an end of the arcs
        sgn = np.sign(g[nz])
        change = np.nonzero(sgn[1:] != sgn[:-1])[0]
    if change.size > 1:
        return None   # more than one zero
    zero, slope = None, 0.0
    if change.size:
        if sgn[0] < 0:
            return None   # G < 0 left of the zero, > 0 right: repelling
        if end_zero:
            zero = 1.0
        else:
            lo, hi = e[nz[change[0]]], e[nz[change[0] + 1]]
            zero = brentq(lambda x: float(G(np.array([x]))[0]), lo, hi, xtol=1e-16, rtol=1e-15)
            if not 0.02 < zero < 0.98:
                return None
        # the slope by a complex step, and the Taylor coefficients of G at the zero from a
        # circle of radius RING (G is analytic), in one evaluation: near the zero
        # h = -(sum_k>=2 a_k d^(k-2)) / (a_1 (a_1 + sum_k>=2 a_k d^(k-1))) with no cancellation
        m = 32
        ring = RING * np.exp(2j * np.pi * np.arange(m) / m)
        g = G(np.concatenate([[zero + 1e-20j], zero + ring]))
        slope = float(np.imag(g[0])) / 1e-20
        if not slope < 0.0:
            return None
        a = np.fft.fft(g[1:]) / m / RING ** np.arange(m)
        a = np.real(a[:m // 2])

        def h(x):   # 1/G - 1/(G'(x - z))
            dz = x - zero
            with np.errstate(divide="ignore", invalid="ignore"):
                v = 1.0 / G(x) - 1.0 / (slope * dz)
            near = np.abs(dz) < 0.5 * RING
            if near.any():
                dn = dz[near]
                hi = np.polyval(a[:1:-1], dn)           # sum_k>=2 a_k d^(k-2)
                v[near] = -hi / (slope * (slope + dn * hi))
            return v
        fit = _fit(h, 0.0, 1.0, FIT_DEGREES, 1.0 / abs(slope))
    else:
        fit = _fit(lambda x: 1.0 / G(x), 0.0, 1.0, FIT_DEGREES)
    if fit is None:
        return None
    fl = Flow(t_R, side, d, zero, slope, zero if zero is not None else
              (1.0 if sgn[0] > 0 else 0.0), fit,
              # (Chebyshev.integ(lbnd=0.0) on [0, 1]: in the window, from -1, scaled by 1/2)
              Chebyshev(_cheb.chebint(fit.coef, lbnd=-1.0, scl=0.5), domain=[0.0, 1.0]), {},
              integrands)
    if zero is not None and not end_zero:
        fl.first = FIRST_TIME / abs(slope)
    sides = (((1.0, zero, 1.0),) * (zero < 1.0) + ((-1.0, 0.0, zero),) if zero is not None
             else ((1.0, 0.0, 1.0),))
    for sg, lo, hi in sides:
        # (a pencil's, to its zero at the end, needs about 120 pieces: from 128)
        fl.branches[sg] = branch(fl, sg, lo, hi, 128 if end_zero else 32)
        if fl.branches[sg] is None:
            return None
    return fl


def trace(fl, x0, eta0, lnG0, J0, rtol, j_scale, count, x1=None):
    """:func:`trace_u` on a line piece, in ``x = t - t_R``: ``eta, ln G, J`` at the end of the
    characteristics from ``(t0, eta0)`` to the labels ``t1`` (``x1`` given), or ``t - t_R, ln G,
    J`` where they reach the inner end ``eta = 0`` (``x1`` None), and which were traced (the rest
    are left to DOP853).

    Parameters
    ----------
    fl : Flow
        From :func:`flow`.
    x0 : numpy.ndarray
        ``t0 - t_R`` at the start. [m]
    eta0, lnG0, J0 : numpy.ndarray
        Start values: [-], [-], [Pa].
    rtol : float
        Tolerance of ``ln G`` (absolute) and of ``J`` (relative to ``j_scale + |J|``). [-]
    j_scale : float
        The stress scale of the tolerance on ``J``. [Pa]
    count : callable
        Called once per rate evaluation.
    x1 : numpy.ndarray, optional
        ``t1 - t_R`` at the end. [m]

    Returns
    -------
    end, lnG, J : numpy.ndarray
        ``eta`` [-] at ``t1``, or ``t - t_R`` [m] at ``eta = 0``; ``ln G`` [-], ``J`` [Pa].
    ok : numpy.ndarray of bool
        Traced here.
    """
    with np.errstate(divide="ignore", invalid="ignore"):
        u0, u1 = (None if x is None else np.where(np.sign(x) == fl.side, np.log(np.abs(x)),
                                                  np.nan) for x in (x0, x1))
    end, lnG, J, ok = trace_u(fl, u0, eta0, lnG0, J0, rtol, j_scale, count, u1)
    return (end if x1 is not None else fl.side * np.exp(end)), lnG, J, ok


def trace_u(fl, u0, eta0, lnG0, J0, rtol, j_scale, count, u1=None):
    """``eta, ln G, J`` at the end of the characteristics from ``(u0, eta0)`` to the label
    variable ``u1`` (given), or ``u, ln G, J`` where they reach the inner end ``eta = 0``
    (``u1`` None), and which were traced (the rest are left to DOP853).

    Parameters
    ----------
    fl : Flow
        From :func:`autonomous`.
    u0 : numpy.ndarray
        The label variable at the start (NaN: not traced). [-]
    eta0, lnG0, J0 : numpy.ndarray
        Start values: [-], [-], [Pa].
    rtol : float
        Tolerance of ``ln G`` (absolute) and of ``J`` (relative to ``j_scale + |J|``). [-]
    j_scale : float
        The stress scale of the tolerance on ``J``. [Pa]
    count : callable
        Called once per rate evaluation.
    u1 : numpy.ndarray, optional
        The label variable at the end. [-]

    Returns
    -------
    end, lnG, J : numpy.ndarray
        ``eta`` [-] at ``u1``, or ``u`` [-] at ``eta = 0``; ``ln G`` [-], ``J`` [Pa].
    ok : numpy.ndarray of bool
        Traced here.
    """
    n = eta0.size
    sgn = (np.where(eta0 < fl.zero, -1.0, 1.0) if len(fl.branches) == 2
           else np.full(n, next(iter(fl.branches))))
    with np.errstate(divide="ignore", invalid="ignore"):
        ok = np.isfinite(u0) & (eta0 >= 0.0) & (eta0 <= 1.0)
        v0 = fl.coord(np.clip(eta0, 0.0, 1.0), sgn)
        if u1 is None:    # to the inner end: G < 0 on the arcs
            if fl.zero is not None or fl.sink != 0.0:
                ok[:] = False
            span = -v0
        else:
            span = fl.d * (u1 - u0)
            if fl.zero is None:   # not beyond the end of the arcs
                b = fl.branches[1.0]
                v1 = v0 + span
                tol = 10.0 * rtol * (1.0 + max(abs(b.lo), abs(b.hi)))
                ok &= (v1 >= b.lo - tol) & (v1 <= b.hi + tol)   # (to the corner: its error)
        ok &= np.isfinite(span) & (span >= 0.0) & np.isfinite(v0)
    span = np.where(ok, span, 0.0)
    L, Jend = _quadrature(fl, np.nonzero(ok)[0], u0, v0, span, sgn, rtol, j_scale, count, ok)
    lnG = np.where(ok, lnG0 + L, np.nan)
    with np.errstate(over="ignore", invalid="ignore"):
        J = np.where(ok, J0 * np.exp(-L) + Jend, np.nan)
        if u1 is not None:
            end = _eta(fl, fl.advance(v0, span), sgn)
            end = np.where(span == 0.0, eta0, end)
        else:
            end = u0 + fl.d * span
    ok &= np.isfinite(lnG) & np.isfinite(J) & np.isfinite(end)
    return end, lnG, J, ok


def _eta(fl, v, sgn):
    """``eta`` at the coordinates ``v`` (of ``sgn``'s sides, or, ``v`` of two dimensions, of
    its rows', ascending). [-]"""
    if len(fl.branches) == 1:
        b = next(iter(fl.branches.values()))
        return b.eta(np.clip(v, b.lo, b.hi))
    out = np.empty(v.shape)
    if v.ndim == 2:   # the rows of the side below the zero, then those above
        r = np.searchsorted(sgn, 0.0)
        for sg, m in ((-1.0, slice(0, r)), (1.0, slice(r, None))):
            b = fl.branches[sg]
            out[m] = b.eta(np.clip(v[m], b.lo, b.hi))
        return out
    for sg, b in fl.branches.items():
        m = sgn == sg
        if m.any():
            out[m] = b.eta(np.clip(v[m], b.lo, b.hi))
    return out


def _panels(fl, x, C, w, T, ch, a, b, u0, v0, sgn):
    """``dL``, the panels' ``J`` sums and the error estimates of ``L`` and ``J`` of the panels
    ``[a, b]`` of the characteristics ``ch`` (one block of :func:`_quadrature`'s)."""
    hw = 0.5 * (b - a)
    s = (a + hw)[:, None] + hw[:, None] * x[None, :]     # time from the start
    eta = _eta(fl, fl.advance(v0[ch, None], s), sgn[ch])
    p, q = fl.integrands(u0[ch, None] + fl.d * s, eta)
    Lloc = (p @ C.T) * hw[:, None]
    dL = Lloc[:, -1]
    with np.errstate(over="ignore", invalid="ignore"):
        gq = q * np.exp(Lloc - dL[:, None])
    bJ = (gq @ w) * hw
    eL = np.abs(p @ T).sum(axis=1) * hw
    eJ = np.abs(gq @ T).sum(axis=1) * hw
    return dL, bJ, eL, eJ


def _quadrature(fl, idx, u0, v0, span, sgn, rtol, j_scale, count, ok):
    """``L_1 = int p du`` and ``int q exp(L - L_1) du`` of the characteristics ``idx`` on
    adaptive panels in the time (the unconverged ones cleared in ``ok``)."""
    n = u0.size
    L, Jend = np.zeros(n), np.zeros(n)
    x, C, w, T = panel_rule(PANEL_POINTS)
    rows = []   # (characteristic, panel start, dL, b)
    idx = idx[span[idx] > 0.0]     # (no time travelled: L = 0, J_end = 0)
    ch, a, b = idx, np.zeros(idx.size), span[idx]
    if fl.first < np.inf and idx.size and NEAR > 0.0:
        # the first panel ends where the characteristic comes within NEAR of the zero
        sg = sgn[idx]
        vd = fl.coord(np.clip(fl.zero + sg * NEAR, 0.0, 1.0), sg)
        with np.errstate(divide="ignore", invalid="ignore"):
            td = np.log(vd / v0[idx]) / fl.slope
        pre = (td > 0.0) & (td < b)
        a = np.where(pre, td, 0.0)
        first_rows = (idx[pre], np.zeros(pre.sum()), td[pre])
    else:
        first_rows = None
    if fl.first < np.inf and idx.size:   # long spans split up front into panels of ~ first
        k = np.minimum(np.ceil((b - a) / fl.first), FIRST_MAX).astype(np.intp)
        ch = np.repeat(idx, k)
        j = np.arange(ch.size) - np.repeat(np.cumsum(k) - k, k)
        kk, a0 = np.repeat(k, k), np.repeat(a, k)
        a, b = a0 + (span[ch] - a0) * (j / kk), a0 + (span[ch] - a0) * ((j + 1) / kk)
    if first_rows is not None:
        ch, a, b = (np.concatenate([x, y]) for x, y in zip(first_rows, (ch, a, b), strict=True))
    for _ in range(MAX_ROUNDS):
        if ch.size == 0:
            break
        count()
        if len(fl.branches) == 2:    # each block's rows by side (for :func:`_eta`)
            order = np.argsort(sgn[ch], kind="stable")
            ch, a, b = ch[order], a[order], b[order]
        dL, bJ, eL, eJ = (np.concatenate(v) for v in zip(*(
            _panels(fl, x, C, w, T, ch[k:k + BLOCK], a[k:k + BLOCK], b[k:k + BLOCK], u0, v0, sgn)
            for k in range(0, ch.size, BLOCK)), strict=True))
        good = (eL <= SAFETY * rtol) & (eJ <= SAFETY * rtol * (j_scale + np.abs(bJ)))
        bad = ~np.isfinite(dL) | ~np.isfinite(bJ)
        if bad.any():
            ok[ch[bad]] = False
            good &= ~bad
        rows.append((ch[good], a[good], dL[good], bJ[good]))
        split = ~good & ~bad
        # halved; a characteristic's first panel at a quarter (its sweep across the arcs, where
        # the integrands vary fastest, is at its start)
        mid = a + np.where(a == 0.0, FIRST_SPLIT, 0.5) * (b - a)
        cs = ch[split]
        ch = np.concatenate([cs, cs])
        a, b = np.concatenate([a[split], mid[split]]), np.concatenate([mid[split], b[split]])
    if ch.size:
        ok[ch] = False
    if not rows:
        return L, Jend
    c_all, a_all, dl_all, b_all = (np.concatenate(v) for v in zip(*rows, strict=True))
    order = np.lexsort((a_all, c_all))
    c_all, dl_all, b_all = c_all[order], dl_all[order], b_all[order]
    np.add.at(L, c_all, dl_all)
    # J_end = sum_k b_k exp(-(L_1 - C_k)), C_k the running sum of dL to panel k's end
    run = np.cumsum(dl_all)
    first = np.r_[True, c_all[1:] != c_all[:-1]]
    start = np.maximum.accumulate(np.where(first, np.arange(c_all.size), 0))
    before = run[start] - dl_all[start]
    after = L[c_all] - (run - before)
    with np.errstate(over="ignore", invalid="ignore"):
        np.add.at(Jend, c_all, b_all * np.exp(-after))
    return L, Jend


def trace_part(flows, j, line, line_rates, ts, args, rtol, j_scale, count):
    """Characteristics of line piece ``j`` traced up to labels ``t1`` (``args = (t0, t1, eta0,
    lnG0, J0)``) or to the inner end (``args = (t0, eta0)``) by the flow: the tracer's
    unknowns at the end (``eta, ln G, J``, or ``ln(t - ts), ln G, J`` at the inner end), and the
    indices of the characteristics not traced (left to DOP853).

    Parameters
    ----------
    flows : dict
        The flows built so far, by piece and direction (:func:`flow`; updated here).
    j : int
        Piece index. [-]
    line : tuple
        ``((z_a, z_b), (r_a, r_b), c)`` of :func:`flow`.
    line_rates : callable
        :func:`psarc.solvers.tracing.line_rates`.
    ts : float or None
        The label of the unknown ``ln(t - ts)`` at the inner end. [m]
    args : tuple of numpy.ndarray
        ``(t0, t1, eta0, lnG0, J0)`` [m, m, -, -, Pa] or ``(t0, eta0)`` [m, -].
    rtol : float
        The tracer's tolerance. [-]
    j_scale : float
        Its stress scale. [Pa]
    count : callable
        Called once per rate evaluation.

    Returns
    -------
    y : numpy.ndarray
        Shape ``(3, n)``, NaN where not traced.
    rest : numpy.ndarray of int
        The characteristics not traced.
    """
    inner = len(args) == 2
    t0, eta0 = args[0], args[1 if inner else 2]
    n = t0.size
    y = np.full((3, n), np.nan)
    (_, _), (ra, rb), c = line
    if n == 0 or rb == 0.0:
        return y, np.arange(n)
    if inner:   # towards eta = 0: the direction in which F(0) carries eta down
        f0 = line_rates(0.0, float(rb), 1e-12, c, math.sin, math.cos)[0]
        d = -math.copysign(1.0, f0) if f0 != 0.0 else 0.0
    else:
        d = 1.0 if rb > 0.0 else -1.0
    key = (j, d)
    if key not in flows:
        flows[key] = flow(line, line_rates, d, count) if d else None
    fl = flows[key]
    if fl is None:
        return y, np.arange(n)
    lnG0, J0 = (np.zeros(n), np.zeros(n)) if inner else args[3:]
    x1 = None if inner else args[1] - fl.t_R
    end, lnG, J, ok = trace(fl, t0 - fl.t_R, eta0, lnG0, J0, rtol, j_scale, count, x1)
    if inner:
        with np.errstate(invalid="ignore", divide="ignore"):
            end = np.log(fl.t_R + end - ts)
        ok &= np.isfinite(end)
    y[0], y[1], y[2] = end, lnG, J
    return y, np.nonzero(~ok)[0]


def merge(got, parts, remake, rerun):
    """The unknowns of the parts of :meth:`psarc.solvers.tracing.Tracer._line_batch`: those
    :func:`trace_part` traced, the rest (its ``rest``) integrated again by DOP853.

    Parameters
    ----------
    got : list of tuple
        ``(y, rest)`` of :func:`trace_part` for each part.
    parts : list of tuple
        The parts ``(ts, y0, part, args)``.
    remake : callable
        ``remake(ts, args)``: the part of a subset of the characteristics.
    rerun : callable
        ``rerun(parts)``: their unknowns by DOP853, in one batch.

    Returns
    -------
    numpy.ndarray
        The unknowns at the end, the parts' in turn.
    """
    redo = [remake(p[0], [a[r] for a in p[3]]) for p, (_, r) in zip(parts, got, strict=True)
            if r.size]
    if redo:
        y = rerun(redo)
        k = 0
        for y_part, r in got:
            if r.size:
                y_part[:, r] = y[:, k:k + r.size]
                k += r.size
    return np.concatenate([y_part for y_part, _ in got], axis=1)
