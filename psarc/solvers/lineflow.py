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
``T = ln|eta - z| / F'(z) + int h``, ``h = 1/F - 1/(F'(z)(eta - z))`` analytic), and ``ln G``
and ``J`` along it are quadratures of known functions,

.. math:: \ln G_1 = \ln G_0 + \int p\,du,\qquad
    J_1 = e^{-L_1} J_0 + \int q\, e^{L(u) - L_1}\,du,

``p = (t - t_R) P``, ``q = (t - t_R) Q``, ``L`` the running integral of ``p``
(:func:`psarc.solvers.tracing.rates`), taken in ``zeta = eta`` (or ``ln|eta - z|`` towards a
zero, where ``eta`` tends to ``z`` exponentially in ``u``) with ``du = d zeta / F`` times
``d zeta / d eta``. :func:`flow` fits ``T``; :func:`trace` finds each characteristic's end
(``T(eta_1) = T(eta_0) + u_1 - u_0`` by safeguarded Newton-Raphson, or ``eta_1 = 0`` at the
inner end) and integrates on adaptive Chebyshev-Lobatto panels in ``zeta`` (17 points, halved
where the last two Chebyshev coefficients of an integrand exceed the tolerance), all panels of
all characteristics in one rate evaluation a round. Where the flow's assumptions fail
(``r_b = 0``, more than one zero, a repelling zero or one near an end of the arcs, a
characteristic leaving the arcs or on the zero itself, non-finite values) the characteristics
are flagged, and the tracer integrates them with DOP853 instead.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from numpy.polynomial import Chebyshev
from numpy.polynomial import chebyshev as _cheb
from scipy.optimize import brentq

#: Chebyshev-Lobatto points of a panel. [-]
PANEL_POINTS = 17
#: Rounds of panel halving before a characteristic is handed to DOP853. [-]
MAX_ROUNDS = 30
#: Samples of ``F`` on [0, 1] for its zeros. [-]
SAMPLES = 129
#: Degrees of the Chebyshev fits of ``1/F`` (or ``h``) tried, lowest first. [-]
FIT_DEGREES = (48, 96, 192)
#: ``|eta - z|`` below which ``(eta - z)/F`` is taken from ``h``'s Taylor series at ``z``. [-]
NEAR = 1e-3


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


def _given(values):
    """A stand-in for ``numpy.sin`` or ``cos`` returning values already computed."""
    return lambda _: values


@dataclass
class Flow:
    """The time function of a line piece traced in direction ``d`` (``u`` increasing if
    ``d = 1``; ``G = d F``, ``tau = d u``).

    Attributes: ``t_R`` [m]; ``side`` the sign of ``t - t_R`` on the piece; ``zero`` the
    attracting zero of ``G`` (None: ``G`` of one sign, the characteristics reach the end
    ``sink`` of the arcs), ``slope = G'(zero)``; ``T`` the Chebyshev series of ``int 1/G``
    (or of ``int h``), ``h3`` the Taylor coefficients of ``h`` at the zero, ``T_low`` a lower
    bound of ``T`` on [0, 1]; ``line``, ``line_rates`` as given to :func:`flow`.
    """
    t_R: float
    side: float
    d: float
    zero: float | None
    slope: float
    sink: float
    T: Chebyshev
    h3: tuple
    T_low: float
    line: tuple
    line_rates: object

    def speed(self, eta, st, ct):
        """``G`` at ``eta`` with ``sin, cos`` of its angle ``st, ct`` given. [-]"""
        (za, zb), (_, rb), c = self.line
        return self.d * self.line_rates(za, rb, eta, c, _given(st), _given(ct))[0]

    def phi(self, zeta, sgn=1.0):
        """The time function at ``zeta`` (``sgn`` the side of the zero). [-]"""
        if self.zero is None:
            return self.T(zeta)
        return zeta / self.slope + self.T(self.zero + sgn * np.exp(zeta))

    def kappa(self, eta, G):
        """``d tau / d zeta``: ``1/G``, or ``(eta - z)/G`` towards a zero. [-]"""
        if self.zero is None:
            return 1.0 / G
        dz = eta - self.zero
        h0, h1, h2 = self.h3
        near = 1.0 / self.slope + dz * (h0 + dz * (h1 + dz * h2))
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(np.abs(dz) < NEAR, near, dz / G)


def flow(line, line_rates, d, rtol, count):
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
    rtol : float
        The tracer's relative tolerance (unused by the fits, which are converged to round-off).
        [-]
    count : callable
        Called once per rate evaluation (the tracer's budget).

    Returns
    -------
    Flow or None
    """
    (za, zb), (ra, rb), c = line
    za, zb, ra, rb = float(za), float(zb), float(ra), float(rb)
    if rb == 0.0 or not all(math.isfinite(v) for v in (za, zb, ra, rb)):
        return None
    t_R = -ra / rb
    base = ((za + zb * t_R, zb), (ra, rb), c)

    def G(eta):   # d F(eta), at t - t_R = 1 (any label: F is autonomous)
        count()
        return d * line_rates(za, rb, eta, c)[0]

    e = np.linspace(0.0, 1.0, SAMPLES)
    g = G(np.maximum(e, 1e-12))
    if not np.all(np.isfinite(g)) or not np.any(g):
        return None
    sgn = np.sign(g)
    if np.any(sgn == 0.0) or np.count_nonzero(sgn[1:] != sgn[:-1]) > 1:
        return None   # a zero on a sample, or more than one zero
    zero, slope, h3 = None, 0.0, (0.0, 0.0, 0.0)
    if sgn[0] != sgn[-1]:
        if sgn[0] < 0:
            return None   # G < 0 left of the zero, > 0 right: repelling
        k = int(np.nonzero(sgn[1:] != sgn[:-1])[0][0])
        zero = brentq(lambda x: float(G(np.array([x]))[0]), e[k], e[k + 1], xtol=1e-16,
                      rtol=1e-15)
        if not 0.02 < zero < 0.98:
            return None
        count()
        slope = float(np.imag(d * line_rates(za, rb, np.array([zero + 1e-20j]), c)[0])[0]) / 1e-20
        if not slope < 0.0:
            return None
    for deg in FIT_DEGREES:
        n = deg + 1
        if zero is not None:   # the number of nodes whose nearest to the zero is farthest
            n = max(range(n, n + 8), key=lambda m: float(np.min(np.abs(
                0.5 - 0.5 * np.cos((2 * np.arange(m) + 1) * np.pi / (2 * m)) - zero))))
        x = 0.5 - 0.5 * np.cos((2 * np.arange(n) + 1) * np.pi / (2 * n))
        vals = 1.0 / G(x)
        if zero is not None:
            vals -= 1.0 / (slope * (x - zero))
        fit = Chebyshev.fit(x, vals, n - 1, domain=[0.0, 1.0])
        coef = np.abs(fit.coef)
        if np.all(np.isfinite(coef)) and np.max(coef[-4:]) <= 1e-14 * np.max(coef):
            break
    else:
        return None
    T = fit.integ(lbnd=0.0)
    if zero is not None:
        dh = fit.deriv()
        h3 = (float(fit(zero)), float(dh(zero)), 0.5 * float(dh.deriv()(zero)))
        sink = zero
    else:
        sink = 1.0 if sgn[0] > 0 else 0.0
    T_low = float(np.min(T(np.linspace(0.0, 1.0, 257)))) - 1e-3 * (1.0 + float(np.max(coef)))
    return Flow(t_R, 1.0 if rb > 0.0 else -1.0, d, zero, slope, sink, T, h3, T_low, base,
                line_rates)


def _end(fl, zeta0, sgn, dtau):
    """``zeta`` after the time ``dtau`` from ``zeta0``: ``phi(zeta) = phi(zeta0) + dtau`` by
    Newton-Raphson kept in a bracket (bisection where a step leaves it); NaN where the
    characteristic would leave the arcs."""
    target = fl.phi(zeta0, sgn) + dtau
    if fl.zero is None:   # phi monotone between zeta0 and the sink
        lo, hi = np.minimum(zeta0, fl.sink), np.maximum(zeta0, fl.sink)
        rise = 1.0 if fl.sink > 0.5 else -1.0    # phi increases towards the sink
        leave = dtau > (fl.phi(np.full(zeta0.shape, fl.sink)) - fl.phi(zeta0)) * (1.0 + 1e-12)
        x = zeta0.copy()
    else:   # phi decreasing in zeta, below zeta0: f(lo) >= 0 >= f(zeta0)
        rise = -1.0
        lo = np.minimum(zeta0, fl.slope * (target - fl.T_low)) - 1.0
        hi = zeta0.copy()
        leave = np.zeros(zeta0.shape, dtype=bool)
        x = np.clip(fl.slope * (target - fl.T(fl.zero)), lo, hi)
    scale = 1.0 + np.abs(target)
    for _ in range(80):
        f = rise * (fl.phi(x, sgn) - target)     # increasing in x
        lo = np.where(f < 0.0, x, lo)
        hi = np.where(f > 0.0, x, hi)
        if fl.zero is None:
            dphi = fl.T.deriv()(x)
        else:
            eta = fl.zero + sgn * np.exp(x)
            dz = eta - fl.zero
            dphi = 1.0 / fl.slope + dz * fl.T.deriv()(eta)
        with np.errstate(divide="ignore", invalid="ignore"):
            step = x - f / (rise * dphi)
        inside = (step > lo) & (step < hi) & np.isfinite(step)
        new = np.where(inside, step, 0.5 * (lo + hi))
        done = np.abs(new - x) <= 1e-15 * (1.0 + np.abs(x))
        x = new
        if np.all(done | (np.abs(f) <= 1e-15 * scale)):
            break
    return np.where(leave, np.nan, x)

def trace(fl, x0, eta0, lnG0, J0, rtol, j_scale, count, x1=None):
    """``eta, ln G, J`` at the end of the characteristics from ``(t0, eta0)`` to the labels
    ``t1`` (``x1`` given), or ``t - t_R, ln G, J`` where they reach the inner end ``eta = 0``
    (``x1`` None), and which were traced (the rest are left to DOP853).

    Parameters
    ----------
    fl : Flow
        From :func:`flow`.
    x0 : numpy.ndarray
        ``t0 - t_R`` at the start. [m]
    eta0, lnG0, J0 : numpy.ndarray
        Start values: [-], [-], [Pa].
    rtol : float
        Tolerance of ``ln G`` and ``u`` (absolute) and of ``J`` (relative to
        ``j_scale + |J|``). [-]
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
    n = eta0.size
    with np.errstate(divide="ignore", invalid="ignore"):
        u0 = np.log(np.abs(x0))
        ok = (np.sign(x0) == fl.side) & np.isfinite(u0)
        if fl.zero is None:
            sgn, zeta0 = np.ones(n), eta0.astype(float)
        else:
            sgn = np.where(eta0 > fl.zero, 1.0, -1.0)
            zeta0 = np.log(np.abs(eta0 - fl.zero))
        ok &= np.isfinite(zeta0)
        zeta0 = np.where(ok, zeta0, 0.5)
        if x1 is None:    # to the inner end: G < 0 on the arcs
            if fl.zero is not None or fl.sink != 0.0:
                ok[:] = False
            zeta1 = np.zeros(n)
            dtau = fl.phi(zeta1) - fl.phi(zeta0)
        else:
            ok &= np.sign(x1) == fl.side
            dtau = fl.d * (np.log(np.abs(x1)) - u0)
            ok &= np.isfinite(dtau) & (dtau >= 0.0)
            dtau = np.where(ok, dtau, 0.0)
            zeta1 = _end(fl, zeta0, sgn, dtau)
            zeta1 = np.where(dtau == 0.0, zeta0, zeta1)
        ok &= np.isfinite(zeta1)
    L, Jend = _quadrature(fl, np.nonzero(ok)[0], u0, zeta0, zeta1, sgn, rtol, j_scale, count,
                          ok)
    lnG = np.where(ok, lnG0 + L, np.nan)
    with np.errstate(over="ignore", invalid="ignore"):
        J = np.where(ok, J0 * np.exp(-L) + Jend, np.nan)
        if x1 is not None:
            end = zeta1 if fl.zero is None else fl.zero + sgn * np.exp(zeta1)
            end = np.where(dtau == 0.0, eta0, end)
        else:
            end = fl.side * np.exp(u0 + fl.d * dtau)
    ok &= np.isfinite(lnG) & np.isfinite(J) & np.isfinite(end)
    return end, lnG, J, ok


def _quadrature(fl, idx, u0, zeta0, zeta1, sgn, rtol, j_scale, count, ok):
    """``L_1 = int p du`` and ``int q exp(L - L_1) du`` of the characteristics ``idx`` on
    adaptive panels in ``zeta`` (the unconverged ones cleared in ``ok``)."""
    n = u0.size
    L, Jend = np.zeros(n), np.zeros(n)
    x, C, w, T = panel_rule()
    (za, zb), (_, rb), c = fl.line
    tha, turn = c[0], c[1]
    rows = []   # (characteristic, panel start, dL, b)
    ch, a, b, ua = idx, zeta0[idx], zeta1[idx], u0[idx]
    for _ in range(MAX_ROUNDS):
        if ch.size == 0:
            break
        count()
        hw = 0.5 * (b - a)
        z = (a + hw)[:, None] + hw[:, None] * x[None, :]
        eta = z if fl.zero is None else fl.zero + sgn[ch, None] * np.exp(z)
        ec = np.minimum(np.maximum(eta, 1e-12), 1.0)
        th = ec * turn + tha
        st, ct = np.sin(th), np.cos(th)
        kap = fl.kappa(ec, fl.speed(ec, st, ct))
        u = ua[:, None] + (fl.d * hw)[:, None] * (kap @ C.T)
        xs = fl.side * np.exp(u)
        _, P, Q = fl.line_rates(za + zb * xs, rb * xs, ec, c, _given(st), _given(ct))
        dk = fl.d * kap * xs
        p, q = dk * P, dk * Q
        Lloc = (p @ C.T) * hw[:, None]
        dL = Lloc[:, -1]
        with np.errstate(over="ignore", invalid="ignore"):
            gq = q * np.exp(Lloc - dL[:, None])
        bJ = (gq @ w) * hw
        ah = np.abs(hw)
        eL = np.abs(p @ T).sum(axis=1) * ah
        eJ = np.abs(gq @ T).sum(axis=1) * ah
        eu = np.abs(kap @ T).sum(axis=1) * ah
        good = (eL <= 0.1 * rtol) & (eu <= 0.1 * rtol) & (
            eJ <= 0.1 * rtol * (j_scale + np.abs(bJ)))
        bad = ~np.isfinite(dL) | ~np.isfinite(bJ) | ~np.isfinite(u[:, -1])
        if bad.any():
            ok[ch[bad]] = False
            good &= ~bad
        rows.append((ch[good], a[good] * np.sign(hw[good] + 0.0), dL[good], bJ[good]))
        split = ~good & ~bad
        zm = a + hw
        # the right halves start where the time function puts them (the parent's own
        # running integral is not converged)
        cs = ch[split]
        u_mid = u0[cs] + fl.d * (fl.phi(zm[split], sgn[cs]) - fl.phi(zeta0[cs], sgn[cs]))
        ua = np.concatenate([ua[split], u_mid])
        ch = np.concatenate([cs, cs])
        a, b = np.concatenate([a[split], zm[split]]), np.concatenate([zm[split], b[split]])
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
        flows[key] = flow(line, line_rates, d, rtol, count) if d else None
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
