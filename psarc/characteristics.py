"""High-accuracy solver of the annular families (insert, rat hole) by the method of characteristics.

The conservation law of an annular family (docs/theory-insert.md eq. I-4)::

    (a sigma)_t + (b sigma)_eta = -q,    a = z R Dtheta cos(theta),   b = B / sigma',
    q = rho g z R Dtheta h

is linear and hyperbolic with one family of characteristics. Along ``d eta / dt = b / a`` it
is the ordinary differential equation (docs/theory-insert.md I-12)::

    d sigma / dt = -P sigma - Q,      P = (a_t + b_eta) / a,     Q = q / a

so the stress at a point ``(t_i, eta_i)`` follows from tracing its characteristic back (up) to
where it starts: the top arc (``sigma = sigma_top``) or, for a rat hole, the traction-free
surface ``eta = 0`` (``sigma = T / k``, an inflow face). With ``G = exp(int P)`` and
``I = int Q G`` integrated along the way, ``sigma(t_i) = G sigma_start + I`` (carried as
``ln G`` and ``J = I / G``: ``G`` can overflow where ``sigma`` does not).

Why characteristics and not collocation across the arcs: the insert's apex zone (a pencil of
arcs through one wall point) has characteristics that converge and diverge inside the arc,
and a rat hole's corner between the top arc and the free surface sends a jump of the stress
(``sigma_top`` against ``T/k``) along one characteristic. Both defeat polynomial
interpolation across the arc; a traced characteristic needs neither (docs/theory-insert.md
I-11, docs/numerics.md).

Ingredients:

* the arc parameters ``(z_c, x_c, R, theta_a)`` and their t-derivatives in closed form on
  every inner-boundary piece (affine on a line; a pencil through one wall point);
* ``b_eta`` differentiated analytically;
* scipy's DOP853 (explicit Runge-Kutta of order 8, adaptive) on all characteristics of a
  piece at once, in a normalised variable ``tau in [0, 1]``; a piece end restarts it because
  the t-derivatives of the family jump there;
* above an insert's apex, the plain cone's spectral solution (:class:`ConeTop`);
* smooth regions (pieces, and the two sides of a rat hole's corner characteristic), halved
  until their wall and inner-end stresses, traced at Chebyshev points in ``t`` (or in
  ``ln(t - t_s)`` towards a similarity point) and interpolated, agree at two resolutions;
* the field: traced on a tensor grid of points per region and interpolated to the cells.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from .accurate import barycentric
from .annular import LINE, solve_arcs, unit_normal

DEFAULT_NODES = 40   # Chebyshev points per smooth interval (checked against 60: docs/numerics.md)
SPLIT_TOL = 1e-8     # a region whose n-point wall interpolant misses its finer one by more is halved
MAX_SPLITS = 6       # at most 6 halvings (1/64 of a region)
FIELD_NODES = 32     # field: at most 32 x 32 points per region (its own estimate in the result)
RTOL = 1e-9          # DOP853 relative tolerance along the characteristics
ODE_ERROR_FACTOR = 2.0  # integration error <= 2 RTOL of the largest wall stress (measured 1.7)
AXIS_ETA = 1e-7      # inner end of an axis piece (z = 0 is singular; sigma is even in z: O(eta^2))


def lobatto(n: int, lo: float, hi: float):
    """Chebyshev points of the second kind on ``[lo, hi]`` (ascending, ends included) and their
    barycentric weights."""
    j = np.arange(n)
    x = 0.5 * (lo + hi) - 0.5 * (hi - lo) * np.cos(np.pi * j / (n - 1))
    w = (-1.0) ** j
    w[0] *= 0.5
    w[-1] *= 0.5
    return x, w


def _is_axis(piece) -> bool:
    return (piece.kind == LINE and piece.origin[0] == 0.0 and piece.direction == (0.0, 1.0)
            and piece.theta_c == 0.0)


class ArcTable:
    """Arc parameters ``p = (z_c, x_c, R, theta_a)`` and ``dp = dp/dt`` of an annular family
    on each piece, in closed form (the contact conditions of docs/theory-insert.md I-3 solved
    by hand; checked against the family's Newton-Raphson solution in the tests):

    * a line piece: ``theta_a = theta_c`` fixed, ``(l, R)`` affine in ``t``
      (:func:`psarc.annular.closed_form_line_arc`), so ``p(t) = p(t_lo) + (t - t_lo) dp``;
    * a pencil (every arc through the wall point ``W`` with the wall angle, inner end
      ``Q = Q_0 + l d`` with ``l = t_hi - t``): with ``D = Q - W``, the centre is
      ``C = W - R n_w`` and ``|Q - C| = R`` gives ``R = -|D|^2 / (2 D.n_w)``; ``theta_a`` is the
      angle of ``(Q - C)/R``.
    """

    def __init__(self, family):
        self.family = family
        self.tables = []
        self.n_w = unit_normal(family.theta_w, family.s)
        e_w = np.array([math.sin(family.alpha), math.cos(family.alpha)])
        for piece in family.pieces:
            if piece.kind == LINE:
                t = np.array([piece.t_lo, piece.t_hi])
                u, du = solve_arcs(t, piece, family.alpha, family.theta_w, s=family.s)
                wl = np.asarray(piece.wall_label(t), dtype=float) * np.ones(2)
                c = wl[0] * e_w - u[0, 1] * self.n_w
                dc = e_w - du[0, 1] * self.n_w
                p0 = np.array([c[0], c[1], u[0, 1], u[0, 2]])
                dp = np.array([dc[0], dc[1], du[0, 1], 0.0])
                if _is_axis(piece):   # crown exactly on the axis: z_c = 0 (round-off would be 1e-17)
                    p0[0], dp[0] = 0.0, 0.0
                self.tables.append((LINE, piece.t_lo, p0, dp))
            else:
                W = float(piece.shift) * e_w
                self.tables.append((piece.kind, W, np.asarray(piece.origin, float),
                                    np.asarray(piece.direction, float), piece.t_hi))

    def __call__(self, j: int, t):
        """``p, dp`` of piece ``j`` at the labels ``t``: two 4-tuples of arrays (or of scalars
        where they are constant along the piece: ``dp`` on a line)."""
        tab = self.tables[j]
        t = np.asarray(t, dtype=float)
        if tab[0] == LINE:
            _, t0, p0, dp = tab
            dt = t - t0
            return tuple(p0[k] + dp[k] * dt for k in range(4)), tuple(float(x) for x in dp)
        _, W, q0, d, t_hi = tab
        s, n_w = self.family.s, self.n_w
        l = t_hi - t
        Dz, Dx = q0[0] + l * d[0] - W[0], q0[1] + l * d[1] - W[1]
        DD, Dn = Dz * Dz + Dx * Dx, Dz * n_w[0] + Dx * n_w[1]
        R = -DD / (2.0 * Dn)
        # d/dt: D_t = -d
        DD_t, Dn_t = -2.0 * (Dz * d[0] + Dx * d[1]), -(d[0] * n_w[0] + d[1] * n_w[1])
        R_t = -(DD_t * Dn - DD * Dn_t) / (2.0 * Dn * Dn)
        uz, ux = Dz / R + n_w[0], Dx / R + n_w[1]          # n(theta_a) = (sin, s cos)
        uz_t = -d[0] / R - Dz * R_t / (R * R)
        ux_t = -d[1] / R - Dx * R_t / (R * R)
        tha = np.arctan2(uz, s * ux)
        tha_t = s * (ux * uz_t - uz * ux_t)
        return (W[0] - R * n_w[0], W[1] - R * n_w[1], R, tha), (-R_t * n_w[0], -R_t * n_w[1], R_t, tha_t)


def rates(p, dp, eta, s: int, theta_w: float, k_ratio: float, gamma: float, line: bool = False):
    r"""Characteristic speed ``b/a`` [1/m], decay rate ``P`` [1/m] and source ``Q`` [Pa/m].

    .. math:: \frac{d\eta}{dt} = \frac{b}{a},\qquad \frac{d\sigma}{dt} = -P\sigma - Q,\qquad
        P = \frac{a_t + b_\eta}{a},\quad Q = \frac{q}{a}

    with ``a, b, q`` of the conservation law (eq. I-4): ``a = z R Dtheta cos(theta)``,
    ``b = z b_hat``, ``b_hat = -(s h sin(theta) k + m cos(theta))``, ``q = gamma z R Dtheta h``,
    ``h = cos(theta) x_t + s sin(theta) z_t``, ``m = cos(theta) z_t - s sin(theta) x_t``;
    ``b_eta`` differentiated analytically (``theta_eta = Dtheta``, ``(theta_t)_eta = -theta_a'``;
    checked against differences of the family's own flux coefficient in the tests).
    ``p, dp``: arc parameters, 4-tuples of arrays or scalars (:class:`ArcTable`); ``line``: a line piece, ``theta_a' = 0``
    (the same formulas with the vanishing terms left out, for speed).
    """
    if line:
        return _rates_line(p, dp, eta, s, theta_w, k_ratio, gamma)
    zc, xc, R, tha = p
    zc_t, xc_t, R_t, tha_t = dp
    turn = theta_w - tha
    eta = np.asarray(eta, dtype=float)
    th = tha + eta * turn
    st, ct = np.sin(th), np.cos(th)
    th_t = tha_t * (1.0 - eta)
    z = zc + R * st
    z_e = R * ct * turn
    Rst, Rct = R * st, R * ct
    z_t = zc_t + R_t * st + Rct * th_t
    x_t = xc_t + s * (R_t * ct - Rst * th_t)
    z_te = R_t * ct * turn - Rst * turn * th_t - Rct * tha_t
    x_te = s * (-R_t * st * turn - Rct * turn * th_t + Rst * tha_t)
    h = ct * x_t + s * st * z_t
    m = ct * z_t - s * st * x_t
    h_e = turn * (s * ct * z_t - st * x_t) + ct * x_te + s * st * z_te
    m_e = -turn * (st * z_t + s * ct * x_t) + ct * z_te - s * st * x_te
    skst = s * k_ratio * st
    b_hat = -(skst * h + m * ct)
    b_hat_e = -(skst * h_e + s * k_ratio * ct * turn * h + m_e * ct - m * st * turn)
    a_over_z = Rct * turn                       # a = z R Dtheta cos(theta)
    a = z * a_over_z
    a_t = a_over_z * z_t + z * turn * (R_t * ct - Rst * th_t) - z * Rct * tha_t
    vel = b_hat / a_over_z                      # b / a, z cancelled
    P = (a_t + z_e * b_hat + z * b_hat_e) / a
    Q = gamma * h / ct                          # q / a = gamma h / cos(theta)
    return vel, P, Q


def _rates_line(p, dp, eta, s, theta_w, k_ratio, gamma):
    """:func:`rates` with ``theta_a' = 0`` (so ``theta_t = 0``)."""
    zc, _, R, tha = p
    zc_t, xc_t, R_t, _ = dp
    turn = theta_w - tha
    th = tha + np.asarray(eta, dtype=float) * turn
    st, ct = np.sin(th), np.cos(th)
    z = zc + R * st
    z_t = zc_t + R_t * st
    x_t = xc_t + s * R_t * ct
    Rtt = R_t * turn
    h = ct * x_t + s * st * z_t
    m = ct * z_t - s * st * x_t
    # z_te = R_t ct turn, x_te = -s R_t st turn
    h_e = turn * (s * ct * z_t - st * x_t)
    m_e = -turn * (st * z_t + s * ct * x_t) + Rtt * (ct * ct + st * st)
    sk = s * k_ratio
    b_hat = -(sk * st * h + m * ct)
    b_hat_e = -(sk * (st * h_e + ct * turn * h) + m_e * ct - m * st * turn)
    a_over_z = R * ct * turn
    a = z * a_over_z
    a_t = a_over_z * z_t + z * Rtt * ct
    return b_hat / a_over_z, (a_t + R * ct * turn * b_hat + z * b_hat_e) / a, gamma * h / ct


class ConeTop:
    """Above an insert's apex (the ``axis`` piece) the arcs are the plain cone's (centred, similar
    about the hopper apex): its spectral solver (:mod:`psarc.accurate`, error ~1e-14) gives the
    stress there, and on the piece's lowest arc, where the characteristics traced up from
    below stop (docs/theory-insert.md I-11)."""

    def __init__(self, scene, m: int = 24):
        import dataclasses

        from .accurate import interpolate_even, solve_nodes
        from .geometry import HOPPER, centred_family
        fam = scene.family
        self.piece = axis = fam.pieces[0]
        cone = centred_family(HOPPER, alpha_rad=fam.alpha, beta_rad=scene.beta, state=scene.state,
                              axisymmetric=True)
        if abs(cone.theta_w - fam.theta_w) > 1e-12:
            raise ValueError("the axis piece of the insert family is not the plain cone's arcs")
        t = np.asarray(scene.r, dtype=float)
        self.rows = t >= axis.t_lo - 1e-12 * max(1.0, abs(axis.t_lo))
        labels = np.concatenate([t[self.rows], [axis.t_lo]]) - axis.shift
        sc = dataclasses.replace(scene, case="cone3d", family=cone, r=labels)
        self._interp = interpolate_even
        while True:   # more modes until the two resolutions agree (steep cones need them)
            self.m1, self.m2 = m, m + max(4, m // 2)
            self.coarse, self.fine = solve_nodes(sc, self.m1), solve_nodes(sc, self.m2)
            w1, w2 = self.at_rows(np.array([1.0]), fine=False), self.at_rows(np.array([1.0]))
            if np.max(np.abs(w1 - w2)) <= 1e-11 * np.max(np.abs(w2)) or m >= 96:
                break
            m = self.m2

    def at_rows(self, eta, fine=True):
        """Stress at ``eta`` (array) on the scene's arcs of the axis piece: shape ``(rows, eta)``."""
        nodes, m = (self.fine, self.m2) if fine else (self.coarse, self.m1)
        return self._interp(nodes[:-1], m, np.asarray(eta, dtype=float))

    def bottom(self, eta):
        """Stress on the lowest arc of the axis piece at ``eta`` (array). [Pa]"""
        return self._interp(self.fine[-1], self.m2, np.asarray(eta, dtype=float))


class Tracer:
    """Traces characteristics of one annular scene back to where their stress is known."""

    def __init__(self, scene, rtol: float | None = None):
        self.scene = scene
        self.fam = scene.family
        self.table = ArcTable(self.fam)
        self.rtol = RTOL if rtol is None else float(rtol)
        self.args = (self.fam.s, self.fam.theta_w, scene.k_ratio, scene.gamma)
        self.cone = None     # a ConeTop: the stress on the axis piece's lowest arc
        self.t_sing = {}     # piece -> label about which its arcs are similar (power laws there)
        self.stress_scale = abs(scene.sigma_top_eff) + scene.gamma * self.fam.pieces[0].t_hi + abs(scene.T)
        self.n_evals = 0

    def _rates(self, j, t, eta):
        p, dp = self.table(j, t)
        self.n_evals += 1
        return rates(p, dp, np.clip(eta, 1e-12, 1.0), *self.args, line=self.fam.pieces[j].kind == LINE)

    def _integrate(self, fun, y0, n):
        atol = np.concatenate([np.full(n, self.rtol), np.full(n, self.rtol), np.full(n, self.rtol * self.stress_scale)])
        sol = solve_ivp(fun, (0.0, 1.0), y0, method="DOP853", rtol=self.rtol, atol=atol)
        if not sol.success:
            raise ValueError(f"the characteristic solver failed: {sol.message}")
        return sol.y[:, -1]

    def up_in_t(self, j, t0, t1, eta0, lnG0, J0):
        """Trace characteristics on piece ``j`` from labels ``t0`` up to ``t1`` (arrays), with
        ``t`` as the variable (``ln(t - t_sing)`` towards a singular label, where the arcs are
        similar and the paths follow power laws): returns ``eta, ln G, J`` at ``t1``.

        ``ln G`` and ``J = I / G`` (``d ln G = P dt``, ``dJ = (Q - P J) dt``) instead of ``G``
        and ``I``: the amplification ``G`` can overflow on stiff inputs (phi near 90 deg) where
        the stress ``sigma = G (sigma_start + J)`` itself does not."""
        n = t0.size
        ts = self.t_sing.get(j)
        if ts is None:
            dt = t1 - t0

            def label(tau):
                return t0 + tau * dt, dt
        else:
            u0, du = np.log(t0 - ts), np.log(t1 - ts) - np.log(t0 - ts)

            def label(tau):
                d = np.exp(u0 + tau * du)
                return ts + d, d * du

        def fun(tau, y):
            eta, J = y[:n], y[2 * n:]
            t, dt_dtau = label(tau)
            vel, P, Q = self._rates(j, t, eta)
            return np.concatenate([dt_dtau * vel, dt_dtau * P, dt_dtau * (Q - P * J)])

        y = self._integrate(fun, np.concatenate([eta0, lnG0, J0]), n)
        return y[:n], y[n:2 * n], y[2 * n:]

    def to_inner_in_eta(self, j, t0, eta0):
        """Trace characteristics on piece ``j`` from ``(t0, eta0)`` back to the inner end
        ``eta = 0``, with ``eta`` as the variable (needs ``b < 0``, as on a rat hole), and
        ``u = ln(t - t_sing)`` as the unknown for the label: returns ``t, ln G, J`` there."""
        n = t0.size
        ts = self.t_sing.get(j)
        ts = float(np.min(t0)) - 1.0 if ts is None else ts

        def fun(tau, y):
            u, J = y[:n], y[2 * n:]
            d = np.exp(u)
            eta = eta0 * (1.0 - tau)
            vel, P, Q = self._rates(j, ts + d, eta)
            dt_dtau = -eta0 / vel
            return np.concatenate([dt_dtau / d, dt_dtau * P, dt_dtau * (Q - P * J)])

        y = self._integrate(fun, np.concatenate([np.log(t0 - ts), np.zeros(n), np.zeros(n)]), n)
        return ts + np.exp(y[:n]), y[n:2 * n], y[2 * n:]

    def piece_index(self, t):
        """Piece of every label (the lower piece at a shared end, as :meth:`AnnularFamily.piece_of`)."""
        t = np.asarray(t, dtype=float)
        idx = np.full(t.shape, -1)
        for j, p in enumerate(self.fam.pieces):
            tol = 1e-12 * max(1.0, abs(p.t_hi))
            idx[(t >= p.t_lo - tol) & (t <= p.t_hi + tol)] = j
        return idx

    def to_top(self, t, eta):
        """``eta, ln G, J`` of the characteristics through ``(t, eta)`` traced up to the top arc
        (with a :class:`ConeTop`: to the axis piece's lowest arc)."""
        t = np.asarray(t, dtype=float).copy()
        eta = np.asarray(eta, dtype=float).copy()
        lnG, J = np.zeros(t.size), np.zeros(t.size)
        piece = self.piece_index(t)
        last = 0 if self.cone is None else 1
        if self.cone is not None and np.any(piece < 1):
            raise ValueError("points on the axis piece are given by the plain cone's solution")
        for j in range(len(self.fam.pieces) - 1, last - 1, -1):
            sel = np.nonzero(piece == j)[0]
            if sel.size == 0:
                continue
            t_hi = self.fam.pieces[j].t_hi
            eta[sel], lnG[sel], J[sel] = self.up_in_t(j, t[sel], np.full(sel.size, t_hi), eta[sel],
                                                      lnG[sel], J[sel])
            t[sel] = t_hi
            piece[sel] = j - 1
        return eta, lnG, J

    def stress(self, t, eta, inner_sigma=None, from_top=None):
        """Effective radial stress at the points ``(t, eta)`` (1-D arrays).

        ``inner_sigma``: the stress on an inflow inner end; a point is then traced to the top
        arc if it lies above the corner characteristic (``t >= t_c(eta)``), else to the inner
        end, unless ``from_top`` (boolean array) says which.
        """
        t = np.asarray(t, dtype=float)
        eta = np.asarray(eta, dtype=float)
        out = np.empty(t.size)
        top = np.ones(t.size, dtype=bool)
        if inner_sigma is not None:
            top = (t >= Corner(self).t_of_eta(eta) if from_top is None
                   else np.asarray(from_top, dtype=bool))
            below = np.nonzero(~top & (eta > 0.0))[0]
            if below.size:
                _, lnG, J = self.to_inner_in_eta(0, t[below], eta[below])
                out[below] = np.exp(lnG) * (inner_sigma + J)
            out[~top & (eta <= 0.0)] = inner_sigma
        sel = np.nonzero(top)[0]
        if sel.size:
            eta_top, lnG, J = self.to_top(t[sel], eta[sel])
            start = self.scene.sigma_top_eff if self.cone is None else self.cone.bottom(eta_top)
            out[sel] = np.exp(lnG) * (start + J)
        return out


def gauss(m: int):
    """First-kind Chebyshev points on ``(0, 1)`` (ascending, ends excluded) and their
    barycentric weights."""
    k = np.arange(m)
    x = 0.5 * (1.0 - np.cos((2 * k + 1) * np.pi / (2 * m)))
    w = (-1.0) ** k * np.sin((2 * k + 1) * np.pi / (2 * m))
    return x, w


class Corner:
    """The characteristic from the top corner of a rat hole (top arc meets the free surface):
    ``t_c(eta)`` from DOP853's dense output (in ``u = ln(t - t_O)``), and its inverse
    ``eta_c(t)`` by Newton-Raphson. If it leaves through the last arc before reaching the wall
    (at ``eta_end < 1``), ``t_c`` is ``-inf`` beyond: every point there comes from the top."""

    def __init__(self, tracer):
        self.tracer = tracer
        piece = tracer.fam.pieces[0]
        ts = tracer.t_sing.get(0, piece.t_lo - (piece.t_hi - piece.t_lo))
        self.ts = ts

        def fun(e, y):
            t = ts + np.exp(y)
            vel, _, _ = tracer._rates(0, t, np.array([e]))
            return 1.0 / (vel * (t - ts))

        def bottom(e, y):   # the last arc reached
            return y[0] - math.log(piece.t_lo - ts)
        bottom.terminal, bottom.direction = True, -1
        u_top = math.log(piece.t_hi - ts)
        sol = solve_ivp(fun, (0.0, 1.0), np.array([u_top]), method="DOP853", rtol=tracer.rtol,
                        atol=tracer.rtol * max(1.0, abs(u_top)), dense_output=True, events=bottom)
        if not sol.success:
            raise ValueError(f"the characteristic solver failed on the corner characteristic: {sol.message}")
        self.eta_end = float(sol.t[-1])
        self._sol = sol.sol
        self._e = np.linspace(0.0, self.eta_end, 257)
        self._t = self.t_of_eta(self._e)

    def t_of_eta(self, eta):
        """``t_c(eta)``; ``-inf`` beyond the point where it leaves through the last arc."""
        eta = np.asarray(eta, dtype=float)
        if eta.size == 0:   # scipy's dense output refuses an empty array
            return np.empty(eta.shape)
        t = self.ts + np.exp(self._sol(np.minimum(eta, self.eta_end))[0])
        return np.where(eta <= self.eta_end, t, -np.inf)

    def eta_of_t(self, t):
        """``eta_c(t)`` (``eta_end`` below the corner characteristic's lowest label)."""
        t = np.asarray(t, dtype=float)
        e = np.interp(t, self._t[::-1], self._e[::-1])
        inside = t > self._t[-1]
        for _ in range(4):   # Newton: d t_c / d eta = a / b
            vel, _, _ = self.tracer._rates(0, t, np.clip(e, 1e-12, 1.0))
            e = np.where(inside, np.clip(e - (self.t_of_eta(e) - t) * vel, 0.0, self.eta_end),
                         self.eta_end)
        return e


class Region:
    """Labels ``[lo, hi]`` of piece ``j`` and arc positions ``eta_lo(t) <= eta <= eta_hi(t)`` on
    which the stress is smooth, all traced to one source (``from_top``: the top arc, else the
    inflow inner end)."""

    def __init__(self, j, lo, hi, from_top, eta_lo=None, eta_hi=None, t_sing=None):
        self.j, self.lo, self.hi, self.from_top = j, lo, hi, from_top
        self.t_sing = t_sing
        self._args = (eta_lo, eta_hi, t_sing)
        self.eta_lo = eta_lo or (lambda t: np.zeros_like(t))
        self.eta_hi = eta_hi or (lambda t: np.ones_like(t))
        self.wall = eta_hi is None
        self.inner = eta_lo is None

    def var(self, t):
        """Interpolation variable: ``t``, or ``ln(t - t_sing)`` towards a singular label (the
        outlet edge of a rat hole, about which its arcs are similar: power laws there)."""
        t = np.asarray(t, dtype=float)
        return t if self.t_sing is None else np.log(np.maximum(t - self.t_sing, 1e-300))

    def nodes(self, n):
        """``n`` Chebyshev points (second kind) of the interval in :meth:`var`: labels, their
        variable values and barycentric weights."""
        x, w = lobatto(n, float(self.var(self.lo)), float(self.var(self.hi)))
        t = self.label(x)
        t[0], t[-1] = self.lo, self.hi
        return t, x, w

    def label(self, x):
        """The label of the variable value ``x`` (inverse of :meth:`var`)."""
        x = np.asarray(x, dtype=float)
        return x if self.t_sing is None else self.t_sing + np.exp(x)

    def split(self):
        """The two halves (in :meth:`var`)."""
        mid = 0.5 * (float(self.var(self.lo)) + float(self.var(self.hi)))
        mid = mid if self.t_sing is None else self.t_sing + math.exp(mid)
        return [Region(self.j, self.lo, mid, self.from_top, *self._args),
                Region(self.j, mid, self.hi, self.from_top, *self._args)]

    def bounds(self, t):
        """``eta_lo(t), eta_hi(t)`` (on the distinct labels only: a field repeats each arc's label
        once per cell, and the corner characteristic's inverse costs a Newton-Raphson solve)."""
        u, inv = np.unique(np.clip(np.asarray(t, dtype=float), self.lo, self.hi), return_inverse=True)
        return self.eta_lo(u)[inv], self.eta_hi(u)[inv]

    def contains(self, t, eta):
        tol = 1e-12 * max(1.0, abs(self.hi))
        t = np.asarray(t, dtype=float)
        inside = (t >= self.lo - tol) & (t <= self.hi + tol)
        lo_e, hi_e = self.bounds(t)
        return inside & (eta >= lo_e - 1e-12) & (eta <= hi_e + 1e-12)


def similarity_label(fam, piece, near: float = 0.1):
    """March label of the wall point where a line piece (not the axis) meets the wall line, if
    it lies below the piece within ``near`` of the piece's length: the piece's arcs (fixed
    contact angles on two lines) are similar about that point, so the stresses follow power
    laws of the distance to it (an insert whose base nearly touches the wall), resolved in
    ``ln(t - t_X)``. None otherwise (far away, the plain label resolves the piece better)."""
    if piece.kind != LINE or _is_axis(piece):
        return None
    e_w = np.array([math.sin(fam.alpha), math.cos(fam.alpha)])
    M = np.column_stack([e_w, -np.asarray(piece.direction, dtype=float)])
    if abs(np.linalg.det(M)) < 1e-12:
        return None
    r, _ = np.linalg.solve(M, np.asarray(piece.origin, dtype=float))
    t_x = float(r) + piece.shift
    gap = piece.t_lo - t_x
    return t_x if 0.0 < gap < near * (piece.t_hi - piece.t_lo) else None


def regions(tracer, inner_sigma):
    """The smooth regions of a scene: one per piece; a rat hole's piece split by its corner
    characteristic (below its wall arrival: all from the free surface; above it: from the
    free surface left of the characteristic, from the top arc right of it)."""
    fam = tracer.fam
    if inner_sigma is None:
        out = []
        for j, p in enumerate(fam.pieces):
            ts = similarity_label(fam, p)
            if ts is not None:
                tracer.t_sing[j] = ts
            out.append(Region(j, p.t_lo, p.t_hi, True, t_sing=ts))
        return out
    if len(fam.pieces) != 1:
        raise ValueError("a prescribed inner stress needs a one-piece family (the rat hole)")
    p = fam.pieces[0]
    t_o = float(np.hypot(*p.origin))   # wall label of the outlet edge O (on the wall), t = r
    tracer.t_sing[0] = t_o
    corner = Corner(tracer)
    t_c1 = float(corner.t_of_eta(1.0))   # -inf if it leaves through the last arc
    out = []
    if t_c1 > p.t_lo:
        out.append(Region(0, p.t_lo, t_c1, False, t_sing=t_o))
    lo = max(t_c1, p.t_lo)
    out.append(Region(0, lo, p.t_hi, False, eta_hi=corner.eta_of_t, t_sing=t_o))
    out.append(Region(0, lo, p.t_hi, True, eta_lo=corner.eta_of_t, t_sing=t_o))
    return out


class Nodes:
    """Points to trace, collected from several node sets, traced in one batch."""

    def __init__(self):
        self.t, self.eta, self.top, self.sizes = [], [], [], []

    def add(self, t, eta, from_top):
        t = np.asarray(t, dtype=float).ravel()
        self.t.append(t)
        self.eta.append(np.broadcast_to(np.asarray(eta, dtype=float), t.shape).ravel())
        self.top.append(np.full(t.size, bool(from_top)))
        self.sizes.append(t.size)
        return len(self.sizes) - 1

    def trace(self, tracer, inner_sigma):
        vals = tracer.stress(np.concatenate(self.t), np.concatenate(self.eta), inner_sigma,
                             from_top=np.concatenate(self.top))
        self.values = np.split(vals, np.cumsum(self.sizes)[:-1])


def _inner_eta(tracer, j):
    return AXIS_ETA if _is_axis(tracer.fam.pieces[j]) else 0.0


def solve_characteristics(scene, n_nodes: int | None = None, inner_sigma=None, eta_out=None,
                          field: bool = True, n_field=None):
    """Stresses of an annular scene by the method of characteristics, at two resolutions.

    Parameters
    ----------
    scene : psarc.scene.Scene
        An ``insert3d`` or ``rathole3d`` scene.
    n_nodes : int, optional
        Chebyshev points in ``t`` per smooth region for the wall and inner-end stresses
        (default 40); the wall is also traced with ``n + max(4, n // 2)`` points and the finer
        solution returned, their difference being the error estimate.
    inner_sigma : float, optional
        Prescribed effective radial stress on an inflow inner end (rat hole, ``T/k``). [Pa]
    eta_out : array, optional
        Arc positions of the field (default: the cell centres).
    field : bool
        Also the field at ``(scene.r, eta_out)``: traced at ``n_field`` x ``n_field`` Chebyshev
        points (default ``min(n_nodes, 32)``) of every region, interpolated.

    Returns
    -------
    dict with ``wall``, ``axis`` (inner end), ``sigma`` (field, or None), ``n_modes`` (points of
    the returned solution), ``error_estimate`` (largest difference of the wall and inner-end
    stresses between the two resolutions, relative to the largest wall stress, and at least
    ``2 RTOL``, the integration error, which the two resolutions share), ``field_error_estimate`` (the field
    interpolant against characteristics traced midway between its nodes, on both diagonals of
    each region, within the range of ``eta_out``: where it errs most; relative to the largest
    wall stress), ``n_evals`` and
    ``n_regions`` (smooth regions after the adaptive halving).
    """
    n1 = DEFAULT_NODES if n_nodes is None else int(n_nodes)
    if n1 < 4:
        raise ValueError(f"n_modes must be at least 4, got {n1}")
    n2 = n1 + max(4, n1 // 2)
    nf = min(n1, FIELD_NODES) if n_field is None else n_field
    eta_out = scene.eta_centres if eta_out is None else np.asarray(eta_out, dtype=float)
    tracer = Tracer(scene)
    regs = regions(tracer, inner_sigma)
    if inner_sigma is None and _is_axis(scene.family.pieces[0]) and len(scene.family.pieces) > 1:
        tracer.cone = ConeTop(scene)
        regs = [r for r in regs if r.j > 0]
    plan, pending, scale = [], regs, None
    for depth in range(MAX_SPLITS + 1):
        entries = _trace_regions(tracer, pending, n1, n2, nf if field else 0, inner_sigma,
                                 (float(np.min(eta_out)), float(np.max(eta_out))))
        if scale is None:
            scale = max([float(np.max(np.abs(e["wall2"][2]))) for e in entries if "wall2" in e] + [1e-300])
        pending = []
        for e in entries:
            if depth < MAX_SPLITS:
                miss = 0.0
                for k1, k2 in (("wall1", "wall2"), ("inner1", "inner")):
                    if k2 in e:
                        (x1, w1, v1), (x2, _, v2) = e[k1], e[k2]
                        miss = max(miss, float(np.max(np.abs(barycentric(v1, x1, w1, x2) - v2))))
                if miss > SPLIT_TOL * scale:
                    pending += e["reg"].split()   # not yet resolved: halve the interval
                    continue
            plan.append(e)
        if not pending:
            break

    def end_values(key, labels):
        out = np.full(labels.size, np.nan)
        done = np.zeros(labels.size, dtype=bool)
        for entry in plan:
            if key not in entry:
                continue
            reg = entry["reg"]
            x, w, vals = entry[key]
            tol = 1e-12 * max(1.0, abs(reg.hi))
            sel = (labels >= reg.lo - tol) & (labels <= reg.hi + tol) & ~done
            if np.any(sel):
                out[sel] = barycentric(vals, x, w, reg.var(labels[sel]))
                done |= sel
        return out

    labels = np.asarray(scene.r, dtype=float)
    wall = end_values("wall2", labels)
    coarse = end_values("wall1", labels)
    if inner_sigma is None:
        axis = end_values("inner", labels)
        axis_coarse = end_values("inner1", labels)
    else:
        axis = axis_coarse = np.full(labels.size, float(inner_sigma))
    cone = tracer.cone
    if cone is not None:
        ends = cone.at_rows(np.array([1.0, 0.0]))
        wall[cone.rows], axis[cone.rows] = ends[:, 0], ends[:, 1]
        ends = cone.at_rows(np.array([1.0, 0.0]), fine=False)
        coarse[cone.rows], axis_coarse[cone.rows] = ends[:, 0], ends[:, 1]
    scale = max(float(np.max(np.abs(wall))), 1e-300)
    err = float(max(np.max(np.abs(wall - coarse)), np.max(np.abs(axis - axis_coarse))) / scale)
    # the two resolutions share the integrator's tolerance, so their difference misses its
    # error: measured up to 1.7 rtol (docs/theory-insert.md I-11), hence a floor of 2 rtol
    err = max(err, ODE_ERROR_FACTOR * tracer.rtol)
    n_regions = len(plan)
    sigma, field_err = None, None
    if field:
        T, E = np.meshgrid(labels, eta_out, indexing="ij")
        tt, ee = T.ravel(), E.ravel()
        chunk = 100_000   # bounded memory: the interpolation matrices are (points x nodes)
        sigma = np.concatenate([field_values(plan, tt[i:i + chunk], ee[i:i + chunk])
                                for i in range(0, tt.size, chunk)]).reshape(T.shape)
        if cone is not None:
            sigma[cone.rows] = cone.at_rows(eta_out)
        # the interpolant against characteristics traced midway between its nodes
        field_err = max(max(_probe_error(e) for e in plan) / scale, ODE_ERROR_FACTOR * tracer.rtol)
    return {"wall": wall, "axis": axis, "sigma": sigma, "n_modes": n2, "error_estimate": err,
            "field_error_estimate": field_err, "n_evals": tracer.n_evals, "n_regions": n_regions}


def _probe_error(entry):
    """Largest difference between the field interpolant and the traced probes of a region. [Pa]"""
    if "probe" not in entry:
        return 0.0
    tp, ep, vals = entry["probe"]
    return float(np.max(np.abs(field_values([entry], tp, ep) - vals), initial=0.0))


def _trace_regions(tracer, regs, n1, n2, nf, inner_sigma, eta_range=(0.0, 1.0)):
    """Trace, in one batch, the wall nodes (``n1`` and ``n2`` Chebyshev points), the inner-end
    nodes (``n2``) and the field nodes (``nf`` x ``nf``, none if 0) of the regions; returns one
    entry per region with the interpolation data and the traced values."""
    nodes, entries = Nodes(), []
    for reg in regs:
        entry = {"reg": reg}
        if reg.wall:
            for key, n in (("wall1", n1), ("wall2", n2)):
                t, x, w = reg.nodes(n)
                entry[key] = (x, w, nodes.add(t, 1.0, reg.from_top))
        if reg.inner and inner_sigma is None:
            for key, n in (("inner1", n1), ("inner", n2)):
                t, x, w = reg.nodes(n)
                entry[key] = (x, w, nodes.add(t, _inner_eta(tracer, reg.j), True))
        if nf:
            nt, ne = (nf, nf) if np.ndim(nf) == 0 else nf
            t, x, w = reg.nodes(nt)
            xi, wi = gauss(ne)
            lo_e, hi_e = reg.eta_lo(t), reg.eta_hi(t)
            E = lo_e[:, None] + xi[None, :] * (hi_e - lo_e)[:, None]
            entry["field"] = (x, w, xi, wi, nodes.add(np.repeat(t, ne), E.ravel(), reg.from_top))
            # probes midway between nodes (where interpolation errs most), on both diagonals
            tm = reg.label(0.5 * (x[1:] + x[:-1]))
            sm = 0.5 * (xi[1:] + xi[:-1])
            sm = sm[np.round(np.linspace(0, sm.size - 1, tm.size)).astype(int)]
            tp, sp = np.concatenate([tm, tm]), np.concatenate([sm, sm[::-1]])
            ep = reg.eta_lo(tp) + sp * (reg.eta_hi(tp) - reg.eta_lo(tp))
            keep = (ep >= eta_range[0]) & (ep <= eta_range[1])   # where the field is wanted
            tp, ep = tp[keep], ep[keep]
            entry["probe"] = (tp, ep, nodes.add(tp, ep, reg.from_top))
        entries.append(entry)
    nodes.trace(tracer, inner_sigma)
    for entry in entries:   # node-set indices -> traced values
        for key in ("wall1", "wall2", "inner1", "inner", "field", "probe"):
            if key in entry:
                entry[key] = entry[key][:-1] + (nodes.values[entry[key][-1]],)
    return entries


def field_values(plan, t, eta):
    """The field interpolant (Chebyshev in ``t``, then in the region's scaled ``eta``) at the
    points ``(t, eta)``."""
    t = np.asarray(t, dtype=float)
    eta = np.asarray(eta, dtype=float)
    out = np.full(t.size, np.nan)
    done = np.zeros(t.size, dtype=bool)
    for entry in plan:
        reg = entry["reg"]
        if "field" not in entry:
            continue
        x, w, xi, wi, vals = entry["field"]
        sel = np.nonzero(reg.contains(t, eta) & ~done)[0]
        if sel.size == 0:
            continue
        V = vals.reshape(x.size, xi.size)
        Vt = barycentric(V.T, x, w, reg.var(t[sel]))    # (n_xi, n_sel)
        lo_e, hi_e = reg.bounds(t[sel])
        width = np.maximum(hi_e - lo_e, 1e-300)
        s = (eta[sel] - lo_e) / width
        diff = s[:, None] - xi[None, :]
        exact = np.abs(diff) < 1e-15
        diff[exact] = 1.0
        c = wi[None, :] / diff
        val = np.sum(c * Vt.T, axis=1) / np.sum(c, axis=1)
        hit = exact.any(axis=1)
        val[hit] = Vt.T[hit][exact[hit]]
        out[sel] = val
        done[sel] = True
    return out
