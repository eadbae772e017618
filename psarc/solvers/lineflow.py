r"""The characteristics of an annular family on a line piece, as one autonomous flow
(docs/theory-insert.md I-11, I-12).

On a line piece the contact angle is fixed and ``z_c = z_a + z_b t``, ``R = r_b (t - t_R)``
are affine in the label (:class:`psarc.solvers.tracing.ArcTable`), with ``t_R = -r_a / r_b``
the label where ``R`` vanishes: the arcs are similar about it. In ``u = ln|t - t_R|`` the
speed of the characteristics is a function of ``eta`` alone,

.. math:: \frac{d\eta}{du} = F(\eta) = (t - t_R)\,\frac{b}{a}
    = -\frac{\hat n_b(\eta)}{r_b \cos\theta\,\Delta\theta},

so every characteristic is a shift in ``u`` of one master solution (one per interval between
the zeros of ``F``), and ``ln G`` and ``J`` along it are quadratures of known functions,

.. math:: \ln G_1 = \ln G_0 + \int p\,du,\qquad
    J_1 = e^{-L_1} J_0 + \int q\, e^{L(u) - L_1}\,du,

``p = (t - t_R) P``, ``q = (t - t_R) Q``, ``L`` the running integral of ``p``
(:func:`psarc.solvers.tracing.rates`). :func:`flow` builds the master solutions (scipy's
DOP853 with dense output, at a tolerance far below the tracer's; towards an attracting zero
``z`` of ``F`` the linear tail ``eta - z ~ exp(F'(z) u)``), :func:`trace` inverts them at each
characteristic's start, and integrates on adaptive Chebyshev-Lobatto panels in ``u`` (17
points, split where the embedded 9-point rule differs by more than the tolerance), every panel
of every characteristic in one rate evaluation. Where the flow's assumptions fail (``r_b = 0``,
more than one zero, a repelling zero, a characteristic leaving the arcs, non-finite values)
the characteristics are flagged, and the tracer integrates them with DOP853 instead.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np
from numpy.polynomial import chebyshev as _cheb
from scipy.integrate import solve_ivp
from scipy.optimize import brentq

from .dop853 import DenseOutput

#: Chebyshev-Lobatto points of a panel (the embedded rule uses every other one). [-]
PANEL_POINTS = 17
#: Rounds of panel halving before a characteristic is handed to DOP853. [-]
MAX_ROUNDS = 30
#: Samples of ``F`` on [0, 1] for its zeros. [-]
SAMPLES = 129
#: Distance from an attracting zero where the master solution hands over to its linear tail. [-]
TAIL = 1e-8


@functools.lru_cache(maxsize=4)
def panel_rule(n: int = PANEL_POINTS):
    """Chebyshev-Lobatto points on [-1, 1], the cumulative integration matrix and the
    Clenshaw-Curtis weights of the ``n`` points and of every other one.

    Parameters
    ----------
    n : int
        Number of points, odd, at least 3. [-]

    Returns
    -------
    x, C, w, T : numpy.ndarray
        Points (ascending), ``(C f)_k = int_{-1}^{x_k} f``, the Clenshaw-Curtis weights, and
        the last two rows of the map from values to Chebyshev coefficients (their sum of
        magnitudes estimates the error of a panel). [-]
    """
    def rule(m):
        x = -np.cos(np.pi * np.arange(m) / (m - 1))
        V = _cheb.chebvander(x, m - 1)
        integ = np.stack([_cheb.chebint(np.eye(m)[i], lbnd=-1.0) for i in range(m)], axis=1)
        C = _cheb.chebvander(x, m) @ integ @ np.linalg.inv(V)
        return x, C
    x, C = rule(n)
    T = np.linalg.inv(_cheb.chebvander(x, n - 1))[-2:]
    return x, C, C[-1].copy(), T.T.copy()


@dataclass
class Interval:
    """One master solution of ``d eta / d tau = G(eta)`` (``G = d F``, ``tau = d u``).

    Attributes: ``lo, hi`` its range of ``eta``; ``sol`` (:class:`DenseOutput`), ``knots``
    (``tau`` and ``eta`` of its steps) and ``tau_end`` (where it stops); ``zero`` the
    attracting zero it tends to (or None: it ends on the arcs' end ``eta_end`` at ``tau_end``)
    and ``slope = G'(zero)``.
    """
    lo: float
    hi: float
    sol: DenseOutput
    knots: tuple
    tau_end: float
    eta_end: float
    zero: float | None
    slope: float

    def eta(self, tau):
        """``eta`` at ``tau`` (the linear tail beyond ``tau_end`` towards a zero)."""
        tau = np.asarray(tau, dtype=float)
        inside = np.minimum(tau, self.tau_end)
        e = self.sol(inside)
        if self.zero is not None:
            with np.errstate(invalid="ignore", over="ignore"):
                tail = self.zero + (self.eta_end - self.zero) * np.exp(
                    self.slope * (tau - self.tau_end))
            e = np.where(tau > self.tau_end, tail, e)
        return e


@dataclass
class Flow:
    """The master solutions of a line piece traced in direction ``d`` (``u`` increasing if
    ``d = 1``): ``intervals`` (one or two :class:`Interval`), ``t_R`` [m], ``side`` the sign of
    ``t - t_R`` on the piece, ``G`` and ``rates`` the functions of :func:`flow`."""
    intervals: list
    t_R: float
    side: float
    d: float
    G: object
    rates: object


def flow(line, line_rates, d, rtol, count):
    """Master solutions of the characteristics of a line piece, or None where the flow does not
    apply (``r_b = 0``, ``F`` not finite, more than one zero of ``F``, a repelling one).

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
        The tracer's relative tolerance; the master solutions use a thousandth of it (at least
        1e-13). [-]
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

    def rates(x, eta):   # x = t - t_R: vel * x, P * x, Q * x
        vel, P, Q = line_rates(za + zb * t_R + zb * x, rb * x, eta, c)
        return vel * x, P * x, Q * x

    def G(eta):   # d F(eta), at t - t_R = 1 (any label: F is autonomous)
        return d * line_rates(za + zb * (t_R + 1.0), rb, eta, c)[0]

    def g_scalar(e):
        count()
        v = line_rates(za + zb * (t_R + 1.0), rb, min(max(e, 1e-12), 1.0), c, math.sin,
                       math.cos)[0]
        return d * v

    count()
    e = np.linspace(0.0, 1.0, SAMPLES)
    g = G(np.maximum(e, 1e-12))
    if not np.all(np.isfinite(g)):
        return None
    scale = float(np.max(np.abs(g)))
    if scale == 0.0:
        return None
    small = np.abs(g) <= 1e-12 * scale
    if small[1:-1].any():
        return None   # a zero of a sample inside: degenerate, left to DOP853
    sgn = np.sign(g)
    inner = sgn[~small]
    if np.count_nonzero(inner[1:] != inner[:-1]) > 1:
        return None   # more than one zero
    zero = None
    if small[0] or small[-1]:
        if small[0] and small[-1]:
            return None
        zero = 0.0 if small[0] else 1.0
        if (zero == 0.0 and inner[0] > 0) or (zero == 1.0 and inner[0] < 0):
            return None   # repelling
    elif inner[0] != inner[-1]:
        if inner[0] < 0:
            return None   # G < 0 left of the zero, > 0 right: repelling
        k = int(np.nonzero(sgn[1:] != sgn[:-1])[0][0])
        zero = brentq(lambda x: g_scalar(x), e[k], e[k + 1], xtol=1e-16, rtol=1e-15)
    mtol = max(1e-3 * rtol, 1e-13)
    if zero is None:
        src, sink = (1.0, 0.0) if inner[0] < 0 else (0.0, 1.0)
        ivs = [_master(g_scalar, src, sink, None, 0.0, mtol)]
    else:
        count()
        h = 1e-20   # the slope by a complex step (exact to round-off)
        slope = float(np.imag(G(np.array([zero + 1j * h]))[0]) / h)
        if not slope < 0.0:
            return None
        ivs = [_master(g_scalar, src, zero, zero, slope, mtol)
               for src in (0.0, 1.0) if src != zero]
    if any(iv is None for iv in ivs):
        return None
    return Flow(ivs, t_R, 1.0 if rb > 0.0 else -1.0, d, G, rates)


def _master(g, src, sink, zero, slope, mtol):
    """One master solution from the arcs' end ``src`` to ``sink`` (an end, or within ``TAIL`` of
    the attracting zero ``zero``); None if DOP853 fails."""
    if zero is None:
        def ev(tau, y):
            return y[0] - sink
    else:
        delta = min(TAIL, 0.5 * abs(zero - src))
        stop = zero - delta if src < zero else zero + delta

        def ev(tau, y):
            return y[0] - stop
    ev.terminal = True
    sol = solve_ivp(lambda tau, y: np.array([g(float(y[0]))]), (0.0, 1e6), np.array([src]),
                    method="DOP853", rtol=mtol, atol=mtol, dense_output=True, events=ev)
    if sol.status != 1 or not np.all(np.isfinite(sol.y)):
        return None
    tau_end = float(sol.t_events[0][0])
    eta_end = float(sol.y_events[0][0][0]) if zero is not None else float(sink)
    lo, hi = min(src, sink), max(src, sink)
    return Interval(lo, hi, DenseOutput(sol.sol), (sol.t, sol.y[0]), tau_end, eta_end, zero,
                    slope)


def _start(fl, iv, eta0, count):
    """``tau`` of the characteristics starting at ``eta0`` on the master solution ``iv``:
    inverted by Newton-Raphson (``d tau / d eta = 1 / G``; in ``ln|eta - z|`` towards a zero),
    the linear tail beyond its end; ``inf`` on the zero itself."""
    kt, ke = iv.knots
    z = iv.zero
    if z is None:
        order = np.argsort(ke)
        tau = np.interp(eta0, ke[order], kt[order])
        for _ in range(8):
            count()
            e = iv.sol(tau)
            step = (eta0 - e) / fl.G(np.maximum(e, 1e-12))
            tau = np.clip(tau + step, 0.0, iv.tau_end)
            if np.all(np.abs(eta0 - iv.sol(tau)) <= 1e-15):
                break
        return tau
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = (eta0 - z) / (iv.eta_end - z)
        lr = np.log(ratio)
        tail = np.where(ratio > 0.0, iv.tau_end + lr / iv.slope, np.inf)
    body = ratio > 1.0    # farther from the zero than the master's end
    if not body.any():
        return tail
    e0 = eta0[body]
    psi0 = np.log(np.abs(e0 - z))
    kp = np.log(np.maximum(np.abs(ke - z), 1e-300))     # decreasing along the knots
    tau = np.interp(-psi0, -kp, kt)
    for _ in range(8):
        count()
        e = iv.sol(tau)
        de = e - z
        step = (psi0 - np.log(np.abs(de))) * de / fl.G(np.maximum(e, 1e-12))
        tau = np.clip(tau + step, 0.0, iv.tau_end)
        if np.all(np.abs(e0 - iv.sol(tau)) <= 1e-15):
            break
    tail[body] = tau
    return tail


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
    n = eta0.size
    u0 = np.log(np.abs(x0)) if n else np.empty(0)
    ok = (np.sign(x0) == fl.side) & np.isfinite(u0)
    k_iv = np.zeros(n, dtype=int)
    if len(fl.intervals) == 2:    # which side of the zero
        k_iv[eta0 > fl.intervals[0].zero] = 1
    tau0 = np.zeros(n)
    span = np.zeros(n)
    for k, iv in enumerate(fl.intervals):
        sel = np.nonzero(k_iv == k)[0]
        if sel.size:
            tau0[sel] = _start(fl, iv, eta0[sel], count)
            if x1 is None:   # to the inner end: the master must end there
                span[sel] = iv.tau_end - tau0[sel] if iv.zero is None and iv.eta_end == 0.0 \
                    else np.nan
    if x1 is not None:
        with np.errstate(divide="ignore", invalid="ignore"):
            span = fl.d * (np.log(np.abs(x1)) - u0)
        ok &= (np.sign(x1) == fl.side)
        ends = np.array([iv.tau_end if iv.zero is None else np.inf for iv in fl.intervals])
        ok &= tau0 + span <= ends[k_iv] * (1.0 + 1e-12) + 1e-12   # not off the arcs
    ok &= np.isfinite(span) & (span >= 0.0) & (np.isfinite(tau0) | (x1 is not None))
    L, Jend = _quadrature(fl, np.nonzero(ok)[0], u0, tau0, span, k_iv, rtol, j_scale, count, ok)
    lnG = np.where(ok, lnG0 + L, np.nan)
    with np.errstate(over="ignore", invalid="ignore"):
        J = np.where(ok, J0 * np.exp(-L) + Jend, np.nan)
    if x1 is not None:
        end = np.full(n, np.nan)
        for k, iv in enumerate(fl.intervals):
            sel = np.nonzero(ok & (k_iv == k))[0]
            end[sel] = iv.eta(tau0[sel] + span[sel])
        zero_span = ok & (span == 0.0)
        end[zero_span] = eta0[zero_span]
    else:
        end = fl.side * np.exp(u0 + fl.d * span)
    ok &= np.isfinite(lnG) & np.isfinite(J) & np.isfinite(end)
    return end, lnG, J, ok


def _quadrature(fl, idx, u0, tau0, span, k_iv, rtol, j_scale, count, ok):
    """``L_1 = int p du`` and ``int q exp(L - L_1) du`` of the characteristics ``idx`` on
    adaptive panels (the unconverged ones cleared in ``ok``)."""
    n = u0.size
    L, Jend = np.zeros(n), np.zeros(n)
    x, C, w, T = panel_rule()
    rows = []   # (characteristic, panel start, dL, b)
    ch, a, b = idx, np.zeros(idx.size), span[idx]
    for _ in range(MAX_ROUNDS):
        if ch.size == 0:
            break
        count()
        hw = 0.5 * (b - a)
        s = (a + hw)[:, None] + hw[:, None] * x[None, :]     # offsets in tau from the start
        eta = np.empty(s.shape)
        for k, iv in enumerate(fl.intervals):
            m = k_iv[ch] == k
            if m.any():
                eta[m] = iv.eta(tau0[ch[m], None] + s[m])
        xs = fl.side * np.exp(u0[ch, None] + fl.d * s)
        _, p, q = fl.rates(xs, np.minimum(np.maximum(eta, 1e-12), 1.0))
        p *= fl.d
        q *= fl.d
        Lloc = (p @ C.T) * hw[:, None]
        dL = Lloc[:, -1]
        with np.errstate(over="ignore", invalid="ignore"):
            gq = q * np.exp(Lloc - dL[:, None])
        bJ = (gq @ w) * hw
        eL = np.abs(p @ T).sum(axis=1) * np.abs(hw)
        eJ = np.abs(gq @ T).sum(axis=1) * np.abs(hw)
        good = (eL <= 0.1 * rtol) & (eJ <= 0.1 * rtol * (j_scale + np.abs(bJ)))
        bad_value = ~np.isfinite(dL) | ~np.isfinite(bJ)
        if bad_value.any():
            ok[ch[bad_value]] = False
            good &= ~bad_value
        rows.append((ch[good], a[good], dL[good], bJ[good]))
        split = ~good & ~bad_value
        mid = a + hw
        ch = np.concatenate([ch[split], ch[split]])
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
