"""Tracing the characteristics of an annular family (docs/theory-insert.md I-12).

Along ``d eta / dt = b / a`` the conservation law of an annular family is the ordinary
differential equation ``d sigma / dt = -P sigma - Q`` (:func:`rates`); :class:`Tracer`
integrates it with scipy's DOP853 on all characteristics of a piece at once and carries
``ln G`` and ``J = I / G``. :class:`ArcTable` holds the arc parameters and their
t-derivatives of every inner-boundary piece, :class:`ConeTop` the plain cone's spectral
solution above an insert's apex, :class:`Corner` the characteristic from a rat hole's top
corner. The adaptive regions that use them are in :mod:`psarc.solvers.characteristics`.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from ..annular_arcs import LINE, solve_arcs, unit_normal
from ..geometry import HOPPER, centred_family
from .chebyshev import interpolate_even
from .spectral import solve_nodes

RTOL = 1e-9          # DOP853 relative tolerance along the characteristics
#: Budget of rate evaluations of one solve (the defaults use about 500, an insert nearly
#: touching the wall 4,100): a field too steep to resolve is refused in seconds instead of
#: integrating for minutes (docs/robustness.md).
MAX_EVALS = 6000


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
                if _is_axis(piece):  # crown exactly on the axis: z_c = 0 (round-off would be 1e-17)
                    p0[0], dp[0] = 0.0, 0.0
                self.tables.append((LINE, piece.t_lo, p0, dp))
            else:
                W = float(piece.shift) * e_w
                q0, d = np.asarray(piece.origin, float), np.asarray(piece.direction, float)
                n_w = self.n_w
                self.tables.append((piece.kind, W, q0 - W, d, piece.t_hi,
                                    -float(d[0] * n_w[0] + d[1] * n_w[1])))

    def __call__(self, j: int, t):
        """``p, dp`` of piece ``j`` at the labels ``t``: two 4-tuples of arrays (or of scalars
        where they are constant along the piece: ``theta_a`` and ``dp`` on a line)."""
        tab = self.tables[j]
        t = np.asarray(t, dtype=float)
        if tab[0] == LINE:
            _, t0, p0, dp = tab
            dt = t - t0
            p = (p0[0] + dp[0] * dt, p0[1] + dp[1] * dt, p0[2] + dp[2] * dt, float(p0[3]))
            return p, tuple(float(x) for x in dp)
        _, W, a0, d, t_hi, Dn_t = tab     # a0 = Q_0 - W; Dn_t = dD/dt . n_w = -d . n_w
        s = self.family.s
        (n0, n1), (d0, d1) = (float(x) for x in self.n_w), (float(x) for x in d)
        l = t_hi - t
        Dz, Dx = float(a0[0]) + l * d0, float(a0[1]) + l * d1
        DD, Dn = Dz * Dz + Dx * Dx, Dz * n0 + Dx * n1
        R = -DD / (2.0 * Dn)
        # d/dt: D_t = -d, so DD_t = -2 D.d and R_t = -(DD_t Dn - DD Dn_t) / (2 Dn^2)
        R_t = ((Dz * d0 + Dx * d1) - R * Dn_t) / Dn
        inv = 1.0 / R
        uz, ux = Dz * inv + n0, Dx * inv + n1          # n(theta_a) = (sin, s cos)
        Rr = R_t * inv
        uz_t, ux_t = -(d0 + Dz * Rr) * inv, -(d1 + Dx * Rr) * inv
        tha = np.arctan2(uz, s * ux)
        tha_t = s * (ux * uz_t - uz * ux_t)
        return (W[0] - R * n0, W[1] - R * n1, R, tha), (-R_t * n0, -R_t * n1, R_t, tha_t)


def rates(p, dp, eta, s: int, theta_w: float, k_ratio: float, gamma: float, line: bool = False):
    r"""Characteristic speed ``b/a`` [1/m], decay rate ``P`` [1/m] and source ``Q`` [Pa/m].

    .. math:: \frac{d\eta}{dt} = \frac{b}{a},\qquad \frac{d\sigma}{dt} = -P\sigma - Q,\qquad
        P = \frac{a_t + b_\eta}{a},\quad Q = \frac{q}{a}

    with ``a, b, q`` of the conservation law (eq. I-4): ``a = z R Dtheta cos(theta)``,
    ``b = z b_hat``, ``b_hat = -(s h sin(theta) k + m cos(theta))``, ``q = gamma z R Dtheta h``,
    ``h = cos(theta) x_t + s sin(theta) z_t``, ``m = cos(theta) z_t - s sin(theta) x_t``;
    ``b_eta`` differentiated analytically (``theta_eta = Dtheta``, ``(theta_t)_eta = -theta_a'``;
    checked against differences of the family's own flux coefficient in the tests).

    Parameters
    ----------
    p, dp : tuple of 4 float or numpy.ndarray
        Arc parameters ``(z_c, x_c, R, theta_a)`` [m, m, m, rad] and their t-derivatives
        [-, -, -, rad/m] (:class:`ArcTable`).
    eta : array_like
        Position along the arc, 0 at the inner end, 1 at the wall. [-]
    s : {1, -1}
        Orientation of the arcs: +1 concave down, -1 concave up.
    theta_w : float
        Angle of the arc normal to the vertical at the wall. [rad]
    k_ratio : float
        ``sigma_theta' / sigma_R'``. [-]
    gamma : float
        Unit weight ``rho g``. [N/m3]
    line : bool, optional
        A line piece, ``theta_a' = 0`` (the vanishing terms left out, for speed).

    Returns
    -------
    vel, P, Q : numpy.ndarray
        ``b/a`` [1/m], ``P`` [1/m], ``Q`` [Pa/m].
    """
    zc, _, R, tha = p
    zc_t, xc_t, R_t, tha_t = dp
    turn = theta_w - tha
    th = tha + np.asarray(eta, dtype=float) * turn
    st, ct = np.sin(th), np.cos(th)
    # h = cos x_t + s sin z_t = s (w1 + R_t) and m = m0 + R theta_t (the theta_t terms of h and
    # the R_t terms of m cancel), w1 = sin zc_t + s cos xc_t, m0 = cos zc_t - s sin xc_t;
    # h_eta = s Dtheta m0 and m_eta = -Dtheta w1 - R theta_a'
    w1 = st * zc_t + ct * (s * xc_t)
    g = w1 + R_t                                 # h = s g
    m0 = ct * zc_t - st * (s * xc_t)
    k = k_ratio
    Rct = R * ct
    a_over_z = Rct * turn                        # a = z R Dtheta cos(theta)
    z = zc + R * st
    if line:
        m = m0
        z_t = zc_t + R_t * st
        b_hat_e = -turn * ((k - 1.0) * st * m0 + ct * (k * g - w1))
        a_t_rel = z_t / z + R_t / R               # a_t / a
    else:
        th_t = tha_t * (1.0 - np.asarray(eta, dtype=float))
        m = m0 + R * th_t
        z_t = zc_t + R_t * st + Rct * th_t
        b_hat_e = -(turn * (k * (st * m0 + ct * g) - ct * w1 - st * m) - Rct * tha_t)
        a_t_rel = z_t / z + R_t / R - tha_t / turn - st * th_t / ct
    b_hat = -(k * st * g + ct * m)
    vel = b_hat / a_over_z                       # b / a, z cancelled
    # P = a_t / a + (z_eta b_hat + z b_hat_eta) / a, z_eta = R cos(theta) Dtheta
    P = a_t_rel + b_hat / z + b_hat_e / a_over_z
    Q = (gamma * s) * g / ct                     # q / a = gamma h / cos(theta)
    return vel, P, Q


def _derivative(n, dt_dtau, vel, P, Q, J):
    """``dt/dtau (vel, P, Q - P J)`` in one new array (scipy keeps each one)."""
    out = np.empty(3 * n)
    np.multiply(dt_dtau, vel, out=out[:n])
    np.multiply(dt_dtau, P, out=out[n:2 * n])
    q = out[2 * n:]
    np.multiply(P, J, out=q)
    np.subtract(Q, q, out=q)
    q *= dt_dtau
    return out


class ConeTop:
    """Above an insert's apex (the ``axis`` piece) the arcs are the plain cone's (centred, similar
    about the hopper apex): its spectral solver (:mod:`psarc.accurate`, error ~1e-14) gives the
    stress there, and on the piece's lowest arc, where the characteristics traced up from
    below stop (docs/theory-insert.md I-11)."""

    def __init__(self, scene, m: int = 24):
        import dataclasses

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
        """Stress at ``eta`` on the scene's arcs of the axis piece.

        Parameters
        ----------
        eta : array_like
            Positions along the arcs. [-]
        fine : bool, optional
            The finer of the two resolutions (default), else the coarser.

        Returns
        -------
        numpy.ndarray
            Shape ``(rows, eta)``. [Pa]
        """
        nodes, m = (self.fine, self.m2) if fine else (self.coarse, self.m1)
        return self._interp(nodes[:-1], m, np.asarray(eta, dtype=float))

    def bottom(self, eta):
        """Stress on the lowest arc of the axis piece at ``eta``.

        Parameters
        ----------
        eta : array_like
            Positions along the arc. [-]

        Returns
        -------
        numpy.ndarray
            The stress (finer resolution). [Pa]
        """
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
        self.t_sing = {}  # piece -> label about which its arcs are similar (power laws there)
        self.stress_scale = (
            abs(scene.sigma_top_eff) + scene.gamma * self.fam.pieces[0].t_hi + abs(scene.T)
        )
        self.n_evals = 0

    def _rates(self, j, t, eta):
        p, dp = self.table(j, t)
        self.n_evals += 1
        if self.n_evals > MAX_EVALS:
            raise ValueError(
                f"the method of characteristics exceeded its budget of {MAX_EVALS} rate "
                "evaluations (a stress field too steep to resolve): use method='explicit', a "
                "larger apex_cutoff or outlet, or a less extreme material")
        return rates(
            p, dp, np.clip(eta, 1e-12, 1.0), *self.args, line=self.fam.pieces[j].kind == LINE
        )

    def _integrate(self, fun, y0, n):
        atol = np.concatenate(
            [
                np.full(n, self.rtol),
                np.full(n, self.rtol),
                np.full(n, self.rtol * self.stress_scale),
            ]
        )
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
        the stress ``sigma = G (sigma_start + J)`` itself does not.

        Parameters
        ----------
        j : int
            Piece index.
        t0, t1 : numpy.ndarray
            Start and end labels. [m]
        eta0 : numpy.ndarray
            Start positions along the arcs. [-]
        lnG0, J0 : numpy.ndarray
            ``ln G`` [-] and ``J`` [Pa] at ``t0``.

        Returns
        -------
        eta, lnG, J : numpy.ndarray
            At ``t1``: [-], [-], [Pa].
        """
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
            t, dt_dtau = label(tau)
            vel, P, Q = self._rates(j, t, y[:n])
            return _derivative(n, dt_dtau, vel, P, Q, y[2 * n:])

        y = self._integrate(fun, np.concatenate([eta0, lnG0, J0]), n)
        return y[:n], y[n:2 * n], y[2 * n:]

    def to_inner_in_eta(self, j, t0, eta0):
        """Trace characteristics on piece ``j`` from ``(t0, eta0)`` back to the inner end
        ``eta = 0``, with ``eta`` as the variable (needs ``b < 0``, as on a rat hole), and
        ``u = ln(t - t_sing)`` as the unknown for the label: returns ``t, ln G, J`` there.

        Parameters
        ----------
        j : int
            Piece index.
        t0 : numpy.ndarray
            Start labels. [m]
        eta0 : numpy.ndarray
            Start positions along the arcs. [-]

        Returns
        -------
        t, lnG, J : numpy.ndarray
            At ``eta = 0``: [m], [-], [Pa].
        """
        n = t0.size
        ts = self.t_sing.get(j)
        ts = float(np.min(t0)) - 1.0 if ts is None else ts

        def fun(tau, y):
            u, J = y[:n], y[2 * n:]
            d = np.exp(u)
            eta = eta0 * (1.0 - tau)
            vel, P, Q = self._rates(j, ts + d, eta)
            dt_dtau = -eta0 / vel
            out = _derivative(n, dt_dtau, d, P, Q, J)
            np.divide(dt_dtau, d, out=out[:n])
            return out

        y = self._integrate(fun, np.concatenate([np.log(t0 - ts), np.zeros(n), np.zeros(n)]), n)
        return ts + np.exp(y[:n]), y[n:2 * n], y[2 * n:]

    def piece_index(self, t):
        """Piece of every label (the lower piece at a shared end, as
        :meth:`AnnularFamily.piece_of`).

        Parameters
        ----------
        t : array_like
            March labels. [m]

        Returns
        -------
        numpy.ndarray of int
            Piece indices, -1 outside every piece.
        """
        t = np.asarray(t, dtype=float)
        idx = np.full(t.shape, -1)
        for j, p in enumerate(self.fam.pieces):
            tol = 1e-12 * max(1.0, abs(p.t_hi))
            idx[(t >= p.t_lo - tol) & (t <= p.t_hi + tol)] = j
        return idx

    def to_top(self, t, eta):
        """``eta, ln G, J`` of the characteristics through ``(t, eta)`` traced up to the top arc
        (with a :class:`ConeTop`: to the axis piece's lowest arc).

        Parameters
        ----------
        t : array_like
            March labels. [m]
        eta : array_like
            Positions along the arcs. [-]

        Returns
        -------
        eta, lnG, J : numpy.ndarray
            At the top: [-], [-], [Pa].
        """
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

        Parameters
        ----------
        t : array_like
            March labels. [m]
        eta : array_like
            Positions along the arcs. [-]
        inner_sigma : float, optional
            Stress on an inflow inner end [Pa]; a point is then traced to the top arc if it
            lies above the corner characteristic (``t >= t_c(eta)``), else to the inner end.
        from_top : array_like of bool, optional
            Which points to trace to the top (instead of the corner test).

        Returns
        -------
        numpy.ndarray
            The stress. [Pa]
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

        def fun(e, y):   # one equation: scalars (numpy's per-call cost exceeds the arithmetic)
            d = math.exp(float(y[0]))
            vel, _, _ = tracer._rates(0, ts + d, min(max(float(e), 1e-12), 1.0))
            return np.array([1.0 / (float(vel) * d)])

        def bottom(e, y):   # the last arc reached
            return y[0] - math.log(piece.t_lo - ts)
        bottom.terminal, bottom.direction = True, -1
        u_top = math.log(piece.t_hi - ts)
        sol = solve_ivp(fun, (0.0, 1.0), np.array([u_top]), method="DOP853", rtol=tracer.rtol,
                        atol=tracer.rtol * max(1.0, abs(u_top)), dense_output=True, events=bottom)
        if not sol.success:
            raise ValueError(
                f"the characteristic solver failed on the corner characteristic: {sol.message}"
            )
        self.eta_end = float(sol.t[-1])
        self._sol = DenseOutput(sol.sol)
        self._memo = {}
        self._e = np.linspace(0.0, self.eta_end, 257)
        self._t = self.t_of_eta(self._e)

    def t_of_eta(self, eta):
        """``t_c(eta)``; ``-inf`` beyond the point where it leaves through the last arc.

        Parameters
        ----------
        eta : array_like
            Positions along the arcs. [-]

        Returns
        -------
        numpy.ndarray
            Labels. [m]
        """
        eta = np.asarray(eta, dtype=float)
        if eta.size == 0:   # scipy's dense output refuses an empty array
            return np.empty(eta.shape)
        t = self.ts + np.exp(self._sol(np.minimum(eta, self.eta_end)))
        return np.where(eta <= self.eta_end, t, -np.inf)

    def eta_of_t(self, t):
        """``eta_c(t)`` (``eta_end`` below the corner characteristic's lowest label).

        Parameters
        ----------
        t : array_like
            March labels. [m]

        Returns
        -------
        numpy.ndarray
            Positions along the arcs. [-]
        """
        t = np.asarray(t, dtype=float)
        key = (t.shape, t.tobytes())     # the regions ask for the same labels several times
        if key not in self._memo:
            self._memo[key] = self._eta_of_t(t)
        return self._memo[key].copy()

    def _eta_of_t(self, t):
        e = np.interp(t, self._t[::-1], self._e[::-1])
        inside = t > self._t[-1]
        for _ in range(4):   # Newton: d t_c / d eta = a / b
            vel, _, _ = self.tracer._rates(0, t, np.clip(e, 1e-12, 1.0))
            e = np.where(inside, np.clip(e - (self.t_of_eta(e) - t) * vel, 0.0, self.eta_end),
                         self.eta_end)
        return e


class DenseOutput:
    """scipy's DOP853 dense output of a one-equation solution (``OdeSolution``), evaluated on
    all segments at once: the same segment choice and the same operations as scipy's
    ``Dop853DenseOutput`` (so the same values), without a Python call per segment.

    Parameters
    ----------
    sol : scipy.integrate.OdeSolution
        ``solve_ivp(..., method="DOP853", dense_output=True).sol`` of one equation.
    """

    def __init__(self, sol):
        ip = sol.interpolants
        self.ts_sorted, self.side, self.ascending = sol.ts_sorted, sol.side, sol.ascending
        self.n = len(ip)
        self.t_old = np.array([q.t_old for q in ip], dtype=float)
        self.h = np.array([q.h for q in ip], dtype=float)
        self.F = np.stack([np.asarray(q.F)[:, 0] for q in ip], axis=1)   # (power, segments)
        self.y_old = np.array([q.y_old[0] for q in ip], dtype=float)

    def __call__(self, t):
        """The solution at ``t`` (any shape). [units of the solution]"""
        t = np.asarray(t, dtype=float)
        flat = t.reshape(-1)
        seg = np.clip(np.searchsorted(self.ts_sorted, flat, side=self.side) - 1, 0, self.n - 1)
        if not self.ascending:
            seg = self.n - 1 - seg
        x = (flat - self.t_old[seg]) / self.h[seg]
        y = np.zeros(flat.shape)
        for i, f in enumerate(self.F[::-1]):
            y += f[seg]
            y *= x if i % 2 == 0 else 1 - x
        y += self.y_old[seg]
        return y.reshape(t.shape)
