"""Tracing the characteristics of an annular family (docs/theory-insert.md I-12).

Along ``d eta / dt = b / a`` the conservation law of an annular family is the ordinary
differential equation ``d sigma / dt = -P sigma - Q`` (:func:`rates`; :func:`line_rates` and
:func:`pencil_arcs` on the two kinds of piece); :class:`Tracer` integrates it on all
characteristics of a piece at once, each with its own step size (:func:`dop853`: scipy's DOP853
applied to every characteristic on its own), and carries ``ln G`` and ``J = I / G``.
:class:`ArcTable` holds the arc parameters and their t-derivatives of every inner-boundary
piece, :class:`Corner` the characteristic from a rat hole's top corner. The adaptive regions
that use them, and the plain cone's solution above an insert's apex, are in
:mod:`psarc.solvers.characteristics`.
"""
from __future__ import annotations

import math

import numpy as np
from scipy.integrate import solve_ivp

from ..annular_arcs import LINE, arc_parameters, unit_normal
from .dop853 import DenseOutput, dop853
from .lineflow import merge, trace_part
from .pencilflow import trace_pencil

RTOL = 1e-9          # DOP853 relative tolerance along the characteristics
#: Budget of rate evaluations of one solve, each an evaluation on all the characteristics still
#: being traced (the defaults use about 350-550, an insert at 0.9999 of touching the wall
#: 3,700): a field too steep to resolve is refused in seconds instead of integrating for
#: minutes (docs/robustness.md).
MAX_EVALS = 6000
#: ``delta |b/a|`` at the start of a characteristic on a pencil, traced in ``ln(t - t0 + delta)``:
#: the ``eta`` it first sweeps across the arcs in (docs/theory-insert.md I-11). [-]
GRADING = 0.3
#: Line pieces and pencils by the flows of :mod:`psarc.solvers.lineflow` and
#: :mod:`~psarc.solvers.pencilflow` (False: by DOP853, the tests' reference)
LINE_FLOW = PENCIL_FLOW = True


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
                # the lowest arc in closed form (I-3c, the family's own: refused as it refuses)
                p0, dp = (x[0].copy() for x in arc_parameters(
                    np.array([piece.t_lo]), piece, family.alpha, family.theta_w, s=family.s))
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
        (zc, _, R, tha), dp = pencil_arcs(*self.pencil_d(j, tab[4] - t, 0.0), self.pencil_c(j))
        return (zc, tab[1][1] - R * float(self.n_w[1]), R, tha), dp

    def pencil_d(self, j, l0, l1):
        """``D = Q - W`` and its products ``D.n_w``, ``D.d``, ``n_w x D`` on pencil ``j`` at
        ``l = t_hi - t = l0 + l1 u`` (``u`` a variable): each as the pair ``(A, B)`` of
        ``A + B u`` (all affine in ``l``), or as values if ``l1`` is 0.

        Parameters
        ----------
        j : int
            Piece index (a pencil).
        l0, l1 : float or numpy.ndarray
            ``l = t_hi - t`` at ``u = 0`` and its rate. [m]

        Returns
        -------
        tuple of 5 (A, B) pairs or 5 arrays
            ``D_z, D_x, D.n_w, D.d, n_w1 D_z - n_w0 D_x``. [m]
        """
        _, W, a0, d, t_hi, Dn_t = self.tables[j]
        (n0, n1), (d0, d1) = self.n_w, d
        out = []
        for cz, cx in ((1.0, 0.0), (0.0, 1.0), (n0, n1), (d0, d1), (n1, -n0)):
            base, rate = cz * a0[0] + cx * a0[1], cz * d0 + cx * d1
            out.append((base + l0 * rate, l1 * rate) if np.ndim(l1) or l1 else base + l0 * rate)
        return out

    def pencil_c(self, j):
        """Constants of :func:`pencil_arcs` on pencil ``j``.

        Parameters
        ----------
        j : int
            Piece index (a pencil).

        Returns
        -------
        tuple of 7 float
            The argument ``c`` of :func:`pencil_arcs`.
        """
        _, W, a0, d, t_hi, Dn_t = self.tables[j]
        (n0, n1), (d0, d1) = (float(x) for x in self.n_w), (float(x) for x in d)
        return (n0, n1, self.family.s, float(W[0]), Dn_t, float(a0[1] * d0 - a0[0] * d1),
                n1 * d0 - n0 * d1)


def pencil_arcs(Dz, Dx, Dn, Dd, E, c):
    r"""Arc parameters and their t-derivatives on a pencil (:class:`ArcTable`) from
    ``D = Q - W``: ``R = -|D|^2 / (2 D.n_w)``, ``R_t = (D.d - R D_t.n_w) / (D.n_w)``,
    ``theta_a`` the angle of ``u = D / R + n_w``, and (``u_t = -(d + D R_t / R) / R``; the terms
    of ``u x D`` in ``D / R`` cancel, and ``D x d`` is constant along the pencil)
    ``theta_a' = -s ((D_x d_z - D_z d_x) / R + n_w x d + (R_t / R) (n_w x D)) / R``.

    Parameters
    ----------
    Dz, Dx, Dn, Dd, E : float or numpy.ndarray
        ``D_z``, ``D_x``, ``D.n_w``, ``D.d`` and ``n_w1 D_z - n_w0 D_x`` (``d`` the direction
        of the inner line). [m]
    c : tuple of 7 float
        ``(n_w0, n_w1, s, W_z, D_t.n_w, D_x d_z - D_z d_x, n_w1 d_z - n_w0 d_x)`` [-, -, -, m,
        -, m, -].

    Returns
    -------
    p, dp : tuple of 4
        ``(z_c, None, R, theta_a)`` [m, -, m, rad] and ``(z_c', x_c', R', theta_a')`` [-, -,
        -, rad/m] (``x_c`` is not needed by :func:`rates`).
    """
    n0, n1, s, W0, Dn_t, c1, c2 = c
    iDn = 1.0 / Dn
    R = (Dz * Dz + Dx * Dx) * (-0.5 * iDn)
    R_t = (Dd - R * Dn_t) * iDn
    inv = 1.0 / R
    uz, cos_a = Dz * inv + n0, (Dx * inv + n1) * s    # u = (sin theta_a, s cos theta_a)
    # arctan where cos(theta_a) > 0 (every arc of a silo), a third of arctan2's cost
    tha = np.arctan(uz / cos_a) if (cos_a > 0.0).all() else np.arctan2(uz, cos_a)
    tha_t = ((inv * c1 + c2) + (R_t * inv) * E) * (-s * inv)
    nR_t = -R_t
    return (W0 - R * n0, None, R, tha), (nR_t * n0, nR_t * n1, R_t, tha_t)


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
    if line:
        return line_rates(zc, R, eta, (tha, turn, zc_t, s * xc_t, R_t, k_ratio, gamma * s))
    eta = np.asarray(eta, dtype=np.result_type(eta, float))   # (complex: the pencil's flow)
    th = eta * turn + tha
    st, ct = np.sin(th), np.cos(th)
    # h = cos x_t + s sin z_t = s (w1 + R_t) and m = m0 + R theta_t (the theta_t terms of h and
    # the R_t terms of m cancel), w1 = sin zc_t + s cos xc_t, m0 = cos zc_t - s sin xc_t;
    # h_eta = s Dtheta m0 and m_eta = -Dtheta w1 - R theta_a'
    sx = s * xc_t
    w1 = st * zc_t + ct * sx
    g = w1 + R_t                                 # h = s g
    m0 = ct * zc_t - st * sx
    k = k_ratio
    Rct = R * ct
    th_t = tha_t - tha_t * eta
    m = m0 + R * th_t
    z_t = (zc_t + R_t * st) + Rct * th_t
    kst = k * st
    # b_hat = -nb, b_hat_eta = Rct theta_a' - Dtheta (k (st m0 + ct g) - ct w1 - st m)
    nb = kst * g + ct * m
    b_hat_e = Rct * tha_t - turn * ((kst * m0 + ct * (k * g - w1)) - st * m)
    inv_a = 1.0 / (Rct * turn)                   # z / a, a = z R Dtheta cos(theta)
    vel = -nb * inv_a                            # b / a, z cancelled
    # P = a_t / a + (z_eta b_hat + z b_hat_eta) / a, z_eta = R cos(theta) Dtheta
    P = ((z_t - nb) / (zc + R * st) + R_t / R) - (tha_t / turn + st * th_t / ct) + b_hat_e * inv_a
    Q = ((gamma * s) / ct) * g                   # q / a = gamma h / cos(theta)
    return vel, P, Q


def line_rates(zc, R, eta, c, sin=np.sin, cos=np.cos):
    """:func:`rates` on a line piece (``theta_a`` fixed, ``dp`` constant), in fewer operations:
    ``b_hat = -nb`` with ``nb = k sin(theta) g + cos(theta) m0``, ``b_hat_eta = -Dtheta X`` with
    ``X = (k - 1) sin(theta) m0 + cos(theta) (k g - w1)``, so that ``Dtheta`` cancels in
    ``b_eta / a`` and ``P = (z_t - nb) / z + R_t / R - X / (R cos(theta))``.

    Parameters
    ----------
    zc, R : float or numpy.ndarray
        Arc parameters ``z_c`` and ``R``. [m]
    eta : float or numpy.ndarray
        Position along the arc (not clipped here). [-]
    c : tuple of 7 float
        ``(theta_a, Dtheta, z_c', s x_c', R', k, gamma s)``: [rad], [rad], [-], [-], [-], [-],
        [N/m3].
    sin, cos : callable, optional
        The sine and cosine: numpy's (default), or :mod:`math`'s for Python floats (one
        characteristic's scalars, where numpy's per-call cost exceeds the arithmetic).

    Returns
    -------
    vel, P, Q : numpy.ndarray
        ``b/a`` [1/m], ``P`` [1/m], ``Q`` [Pa/m].
    """
    tha, turn, zc_t, sx, R_t, k, gs = c
    th = eta * turn + tha
    st, ct = sin(th), cos(th)
    w1 = zc_t * st + sx * ct
    m0 = zc_t * ct - sx * st
    g = w1 + R_t
    kg = k * g
    nb = st * kg + ct * m0
    X = (kg - w1) * ct + ((k - 1.0) * st) * m0
    inv = 1.0 / (R * ct)
    vel = (nb * inv) * (-1.0 / turn)
    P = (R_t * st + (zc_t - nb)) / (R * st + zc) + (R_t / R - X * inv)
    return vel, P, (gs / ct) * g


def _derivative(dt_dtau, vel, P, Q, J, out=None):
    """``dt/dtau (vel, P, Q - P J)`` as one ``(3, n)`` array (new, or ``out``)."""
    out = np.empty((3, J.size)) if out is None else out
    np.multiply(dt_dtau, vel, out=out[0])
    np.multiply(dt_dtau, P, out=out[1])
    q = np.multiply(P, J, out=out[2])
    np.subtract(Q, q, out=q)
    q *= dt_dtau
    return out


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
            abs(scene.sigma_top_eff) + scene.gamma * self.fam.pieces[0].t_hi + abs(scene.T))
        self.atol = np.array([self.rtol, self.rtol, self.rtol * self.stress_scale])
        self.n_evals = 0

    def _count(self):
        self.n_evals += 1
        if self.n_evals > MAX_EVALS:
            raise ValueError(
                f"the method of characteristics exceeded its budget of {MAX_EVALS} rate "
                "evaluations (a stress field too steep to resolve): use method='explicit', a "
                "larger apex_cutoff or outlet, or a less extreme material")

    def _rates(self, j, t, eta):
        self._count()
        p, dp = self.table(j, t)
        return rates(p, dp, np.minimum(np.maximum(eta, 1e-12), 1.0), *self.args,
                     line=self.fam.pieces[j].kind == LINE)

    def _line(self, j, ts):
        """``z_c`` and ``R`` of line piece ``j`` as ``A + B u`` with ``u = t - ts``, and the
        constants of :func:`line_rates`; None on a pencil."""
        tab = self.table.tables[j]
        if tab[0] != LINE:
            return None
        _, t_lo, p0, dp = tab
        s, theta_w, k, gamma = self.args
        c = (float(p0[3]), theta_w - float(p0[3]), float(dp[0]), s * float(dp[1]), float(dp[2]),
             k, gamma * s)
        return (p0[0] + dp[0] * (ts - t_lo), dp[0]), (p0[2] + dp[2] * (ts - t_lo), dp[2]), c

    def up_in_t(self, j, t0, t1, eta0, lnG0, J0, flow: bool = True):
        """Trace characteristics on piece ``j`` from labels ``t0`` up to ``t1`` (arrays), with
        ``t`` as the variable (``ln(t - t_sing)`` towards a singular label, where the arcs are
        similar; ``ln(t - t0 + delta)`` on a pencil, I-11): returns ``eta, ln G, J`` at ``t1``.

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
        flow : bool, optional
            The flows (:mod:`psarc.solvers.lineflow`, ``pencilflow``) where they apply.

        Returns
        -------
        eta, lnG, J : numpy.ndarray
            At ``t1``: [-], [-], [Pa].
        """
        ts = self.t_sing.get(j)
        if ts is not None:    # similar arcs (a line piece): in ln(t - ts)
            return tuple(self._line_batch(j, [self._up_part(ts, t0, t1, eta0, lnG0, J0)], flow))
        line = self.table.tables[j][0] == LINE
        if flow and (LINE_FLOW if line else PENCIL_FLOW):   # DOP853 in t where it fails
            args = (t0, t1, eta0, lnG0, J0)
            y, rest = self._flow(j, None, args) if line else trace_pencil(
                self, j, args, (pencil_arcs, rates))
            if rest.size:
                y[:, rest] = self.up_in_t(j, *(a[rest] for a in args), flow=False)
            return tuple(y)
        span, delta = t1 - t0, None
        if not line:   # a pencil: each in ln(t - t0 + delta) (GRADING)
            vel0 = np.maximum(np.abs(self._rates(j, t0, eta0)[0]), 1e-300)
            delta = np.where(span > 0.0, np.minimum(GRADING / vel0, 10.0 * span), 1.0)

        def make(idx):
            at = self._along(j, t0[idx], span[idx], None if delta is None else delta[idx])

            def fun(tau, y):
                dt_dtau, (vel, P, Q) = at(tau, np.minimum(np.maximum(y[0], 1e-12), 1.0))
                return _derivative(dt_dtau, vel, P, Q, y[2])
            return fun

        return tuple(dop853(make, np.stack([eta0, lnG0, J0]), self.rtol, self.atol))

    def _along(self, j, t0, span, delta=None):
        """``(tau, eta) -> (dt/dtau, rates)`` on piece ``j`` at ``t = t0 + tau span`` (a line) or
        ``t0 - delta + delta (1 + span / delta)^tau`` (a pencil), its constants prepared once."""
        line = self._line(j, 0.0)
        if line is not None:    # rows z_c, R: A + tau B
            (za, zb), (ra, rb), c = line
            A, B = np.stack([za + zb * t0, ra + rb * t0]), np.stack([zb * span, rb * span])

            def at(tau, eta):
                self._count()
                zc, R = A + tau * B
                return span, line_rates(zc, R, eta, c)
        else:    # a pencil: l = t_hi - t = (t_hi - t0 + delta) - d, d = exp(b0 + tau b1)
            b0, b1 = np.log(delta), np.log1p(span / delta)
            ab = self.table.pencil_d(j, self.table.tables[j][4] - t0 + delta, -1.0)
            A, B = np.stack([a for a, _ in ab]), np.array([[b] for _, b in ab])
            c = self.table.pencil_c(j)

            def at(tau, eta):
                self._count()
                d = np.exp(b0 + tau * b1)
                return d * b1, rates(*pencil_arcs(*(A + d * B), c), eta, *self.args)
        return at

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
        ts = self.t_sing.get(j)
        ts = float(np.min(t0)) - 1.0 if ts is None else ts
        if self.table.tables[j][0] != LINE:
            raise ValueError("tracing to the inner end with eta as the variable needs a line piece")
        y = self._line_batch(j, [self._inner_part(ts, t0, eta0)])
        return ts + np.exp(y[0]), y[1], y[2]

    def _inner_part(self, ts, t0, eta0):
        """Characteristics from ``(t0, eta0)`` to ``eta = 0`` for :meth:`_line_batch`: the
        unknowns ``u = ln(t - ts)``, ``ln G``, ``J``; ``eta = eta0 (1 - tau)``."""
        def part(idx):
            e0 = eta0[idx]
            ne0 = -e0

            def ins(tau, y):
                return np.exp(y[0]), np.maximum(e0 * (1.0 - tau), 1e-12)

            def fin(d, vel, P, Q, y, out):
                dt_dtau = ne0 / vel
                _derivative(dt_dtau, vel, P, Q, y[2], out)
                np.divide(dt_dtau, d, out=out[0])
            return ins, fin
        zero = np.zeros(t0.size)
        return ts, np.stack([np.log(t0 - ts), zero, zero]), part, (t0, eta0)

    def _up_part(self, ts, t0, t1, eta0, lnG0, J0):
        """Characteristics from ``t0`` up to ``t1`` for :meth:`_line_batch`, in ``ln(t - ts)``:
        the unknowns ``eta``, ``ln G``, ``J``."""
        u0 = np.log(t0 - ts)
        du = np.log(t1 - ts) - u0

        def part(idx):
            b0, b1 = u0[idx], du[idx]

            def ins(tau, y):
                return np.exp(b0 + tau * b1), np.minimum(np.maximum(y[0], 1e-12), 1.0)

            def fin(d, vel, P, Q, y, out):
                _derivative(d * b1, vel, P, Q, y[2], out)
            return ins, fin
        return ts, np.stack([eta0, lnG0, J0]), part, (t0, t1, eta0, lnG0, J0)

    def _flow(self, j, ts, args):
        """:func:`psarc.solvers.lineflow.trace_part` on line piece ``j`` (flows kept per piece)."""
        return trace_part(self.__dict__.setdefault("_flows", {}), j, self._line(j, 0.0),
                                   line_rates, ts, args, self.rtol, self.stress_scale, self._count)

    def _line_batch(self, j, parts, flow: bool = True):
        """Integrate sets of characteristics of line piece ``j`` (:meth:`_inner_part`,
        :meth:`_up_part`, the same ``ts``) by the line flow where it applies (``flow``), the rest
        in one batch, one rate evaluation for all: each part gives ``t - ts`` and ``eta`` of its
        characteristics and turns the rates into its derivative. Returns the unknowns at
        ``tau = 1``, the parts' in turn."""
        if flow and LINE_FLOW:
            return merge([self._flow(j, p[0], p[3]) for p in parts], parts, lambda ts, a: (
                self._inner_part if len(a) == 2 else self._up_part)(ts, *a),
                lambda redo: self._line_batch(j, redo, flow=False))
        (za, zb), (ra, rb), c = self._line(j, parts[0][0])
        ends = np.cumsum([0] + [y0.shape[1] for _, y0, _, _ in parts])

        def make(idx):
            cut = np.searchsorted(idx, ends)
            subs = [(cut[i], cut[i + 1], part(idx[cut[i]:cut[i + 1]] - ends[i]))
                    for i, (_, _, part, _) in enumerate(parts) if cut[i + 1] > cut[i]]

            def fun(tau, y):
                self._count()
                got = [ins(tau[a:b], y[:, a:b]) for a, b, (ins, _) in subs]
                d, eta = (np.concatenate(v) for v in zip(*got, strict=True))
                vel, P, Q = line_rates(zb * d + za, rb * d + ra, eta, c)
                out = np.empty(y.shape)
                for a, b, (_, fin) in subs:
                    fin(d[a:b], vel[a:b], P[a:b], Q[a:b], y[:, a:b], out[:, a:b])
                return out
            return fun
        return dop853(make, np.concatenate([y0 for _, y0, _, _ in parts], axis=1), self.rtol,
                      self.atol)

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
            out[~top & (eta <= 0.0)] = inner_sigma
            sel = np.nonzero(top)[0]
            ts, piece = self.t_sing.get(0), self.fam.pieces[0]
            if below.size and sel.size and ts is not None and len(self.fam.pieces) == 1 \
                    and piece.kind == LINE and self.cone is None:
                # both sets on the one piece in one batch (a rat hole): one rate evaluation
                zero = np.zeros(sel.size)
                y = self._line_batch(0, [self._inner_part(ts, t[below], eta[below]),
                                         self._up_part(ts, t[sel], np.full(sel.size, piece.t_hi),
                                                       eta[sel], zero, zero)])
                k = below.size
                out[below] = np.exp(y[1, :k]) * (inner_sigma + y[2, :k])
                out[sel] = np.exp(y[1, k:]) * (self.scene.sigma_top_eff + y[2, k:])
                return out
            if below.size:
                _, lnG, J = self.to_inner_in_eta(0, t[below], eta[below])
                out[below] = np.exp(lnG) * (inner_sigma + J)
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

        line = tracer._line(0, ts)
        if line is None:
            def fun(e, y):   # one equation: scalars (numpy's per-call cost exceeds the arithmetic)
                d = math.exp(float(y[0]))
                vel, _, _ = tracer._rates(0, ts + d, min(max(float(e), 1e-12), 1.0))
                return np.array([1.0 / (float(vel) * d)])
        else:
            (za, zb), (ra, rb), c = line
            za, zb, ra, rb = float(za), float(zb), float(ra), float(rb)

            def fun(e, y):   # line_rates in math's scalars (one equation)
                tracer._count()
                d = math.exp(float(y[0]))
                vel, _, _ = line_rates(zb * d + za, rb * d + ra, min(max(float(e), 1e-12), 1.0),
                                       c, math.sin, math.cos)
                return np.array([1.0 / (vel * d)])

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
