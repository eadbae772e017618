r"""The characteristics of an annular family on a pencil, as one autonomous flow
(docs/theory-insert.md I-11, I-12).

A pencil's arcs (:class:`psarc.solvers.tracing.ArcTable`) all pass through the wall point
``W`` with the wall's normal there: they are circles tangent to one another at ``W``, similar
about it. In ``u = ln R(t)`` and the absolute arc angle ``theta = theta_a + eta (theta_w -
theta_a)`` the speed of the characteristics is a function of ``theta`` alone,

.. math:: \frac{d\theta}{du} = \left(\theta_a'(1 - \eta) + \frac{b}{a}(\theta_w - \theta_a)
    \right)\frac{R}{R_t},

which vanishes at the wall, ``theta = theta_w``, an attracting zero at the end of the arcs. In
``e = (theta - theta_a(t_lo)) / (theta_w - theta_a(t_lo))`` (``eta`` on the lowest arc) it is
the flow of :func:`psarc.solvers.lineflow.autonomous` with its zero at ``e = 1``; the labels
follow from ``R`` in closed form: with ``D = a_0 + l d`` (``a_0 = Q_0 - W``, ``l = t_hi - t``),
``R = -|D|^2 / (2 D.n_w)`` is ``l^2 + 2 b l + c = 0``, ``b = a_0.d + R d.n_w``,
``c = |a_0|^2 + 2 R a_0.n_w``, one of whose roots is the piece's (:func:`pencil_flow` takes the
one that holds at both ends). Where ``R`` is not monotone on the piece, the flow does not apply
or a characteristic leaves the arcs through their inner end, the tracer integrates with DOP853.
"""
from __future__ import annotations

import numpy as np

from .lineflow import autonomous, trace_u

#: Labels at which ``R_t`` is checked for one sign, and the two roots of ``t(R)``. [-]
CHECKS = 33


class PencilMap:
    """The label variable ``u = ln R`` and the flow's ``e`` of pencil ``j`` of ``table``
    (:class:`psarc.solvers.tracing.ArcTable`), and their inverses, in ``l = t_hi - t``.

    Parameters
    ----------
    table : ArcTable
        The family's arcs.
    j : int
        Piece index (a pencil).
    theta_w : float
        The wall angle of the arcs. [rad]
    pencil_arcs : callable
        :func:`psarc.solvers.tracing.pencil_arcs`.
    """

    def __init__(self, table, j, theta_w, pencil_arcs):
        _, W, a0, d, t_hi, _ = table.tables[j]
        self.t_hi, self.theta_w, self.pencil_arcs = float(t_hi), float(theta_w), pencil_arcs
        n_w = table.n_w
        self.ab, self.c = table.pencil_d(j, 0.0, 1.0), table.pencil_c(j)   # D's rows in l
        self.k = (float(a0 @ d), float(d @ n_w), float(a0 @ a0), float(a0 @ n_w))
        self.root, self.far = 1.0, None
        self.l_lo = self.t_hi - float(table.family.pieces[j].t_lo)
        self.th_lo = float(self.arcs(np.array([self.l_lo]))[0][3][0])

    def arcs(self, l):
        """:func:`psarc.solvers.tracing.pencil_arcs` at ``l``.

        Parameters
        ----------
        l : numpy.ndarray
            ``t_hi - t``. [m]

        Returns
        -------
        p, dp : tuple of 4
            The arc parameters and their t-derivatives.
        """
        return self.pencil_arcs(*(a + b * l for a, b in self.ab), self.c)

    def l_of_R(self, R):
        """``l = t_hi - t`` of the arc of radius ``R`` [m]: ``l = -b - root sqrt(b^2 - c)``.

        Parameters
        ----------
        R : numpy.ndarray
            Radii. [m]

        Returns
        -------
        numpy.ndarray
            ``l``. [m]
        """
        ad, dn, aa, an = self.k
        b = ad + R * dn
        c = aa + 2.0 * R * an
        # the root without cancellation, the other from the product of the roots c
        far = np.copysign(np.sqrt(np.maximum(b * b - c, 0.0)), b)
        far += b
        far *= -1.0
        if self.far is not None:     # b of one sign on the piece: the root known
            return far if self.far else c / far
        same = (np.sign(b) >= 0.0) == (self.root > 0.0)    # far is -b - root sqrt
        return np.where(same, far, c / far)

    def eta_of(self, tha, e):
        """``eta`` of the points ``e`` on the arcs of inner-end angle ``tha``.

        Parameters
        ----------
        tha : numpy.ndarray
            ``theta_a`` of the arcs. [rad]
        e : numpy.ndarray
            The flow's coordinate. [-]

        Returns
        -------
        numpy.ndarray
            ``eta``. [-]
        """
        return ((self.th_lo - tha) + e * (self.theta_w - self.th_lo)) / (self.theta_w - tha)


def pencil_flow(table, j, kernels, args, count):
    """The flow of the characteristics of pencil ``j`` traced up (``t`` increasing), or None
    where it does not apply (``R_t`` not of one sign on the piece, ``t(R)`` not matching at its
    ends, the speed not positive below the wall or not vanishing there, a fit that does not
    converge).

    Parameters
    ----------
    table : ArcTable
        The family's arcs.
    j : int
        Piece index (a pencil).
    kernels : tuple
        :func:`psarc.solvers.tracing.pencil_arcs` and :func:`~psarc.solvers.tracing.rates`.
    args : tuple
        ``(s, theta_w, k_ratio, gamma)`` of :func:`psarc.solvers.tracing.rates` [-, rad, -,
        N/m3].
    count : callable
        Called once per rate evaluation.

    Returns
    -------
    tuple (Flow, PencilMap) or None
    """
    pencil_arcs, rates = kernels
    pm = PencilMap(table, j, args[1], pencil_arcs)
    ls = np.linspace(0.0, pm.l_lo, CHECKS)
    (_, _, R, _), (_, _, R_t, _) = pm.arcs(ls)
    if not (np.all(R_t > 0.0) or np.all(R_t < 0.0)) or not np.all(np.isfinite(R)):
        return None
    d = 1.0 if R_t[0] > 0.0 else -1.0
    for root in (1.0, -1.0):
        pm.root = root
        if np.max(np.abs(pm.l_of_R(R) - ls)) <= 1e-10 * pm.l_lo:
            break
    else:
        return None
    b = pm.k[0] + R * pm.k[1]
    if np.all(b > 0.0) or np.all(b < 0.0):
        pm.far = (b[0] > 0.0) == (root > 0.0)
    p_lo, dp_lo = pm.arcs(np.array([pm.l_lo]))
    p_lo = tuple(None if v is None else v[0] for v in p_lo)
    dp_lo = tuple(v[0] for v in dp_lo)
    tha_t, turn = dp_lo[3], pm.theta_w - p_lo[3]
    scale = d * p_lo[2] / dp_lo[2]     # d u/dt = R_t / R, du = d tau

    def G(e):   # d e / d tau on the lowest arc, where eta = e (any label: autonomous)
        count()
        return scale * (rates(p_lo, dp_lo, e, *args)[0] + (tha_t / turn) * (1.0 - e))

    def integrands(u, e):
        R = np.exp(u)
        p, dp = pm.arcs(pm.l_of_R(R))
        eta = pm.eta_of(p[3], e)
        _, P, Q = rates(p, dp, np.minimum(np.maximum(eta, 1e-12), 1.0), *args)
        dt = d * R / dp[2]
        return dt * P, dt * Q

    fl = autonomous(G, d, integrands, end_zero=True)
    return None if fl is None else (fl, pm)


def trace_pencil(tracer, j, args, kernels):
    """Characteristics of pencil ``j`` traced up to labels ``t1`` (``args = (t0, t1, eta0,
    lnG0, J0)``) by the flow: ``eta, ln G, J`` at the end, and the indices of the
    characteristics not traced (left to DOP853).

    Parameters
    ----------
    tracer : Tracer
        The :class:`psarc.solvers.tracing.Tracer` (its arcs, tolerance, stress scale, budget;
        the flow kept in its ``_flows`` by ``(j, "pencil")``).
    j : int
        Piece index (a pencil).
    args : tuple of numpy.ndarray
        ``(t0, t1, eta0, lnG0, J0)`` [m, m, -, -, Pa].
    kernels : tuple
        :func:`psarc.solvers.tracing.pencil_arcs` and :func:`~psarc.solvers.tracing.rates`.

    Returns
    -------
    y : numpy.ndarray
        Shape ``(3, n)``, NaN where not traced.
    rest : numpy.ndarray of int
        The characteristics not traced.
    """
    t0, t1, eta0, lnG0, J0 = args
    y = np.full((3, t0.size), np.nan)
    flows, key = tracer.__dict__.setdefault("_flows", {}), (j, "pencil")
    if key not in flows:
        flows[key] = (pencil_flow(tracer.table, j, kernels, tracer.args, tracer._count)
                      if t0.size else None)
    if flows[key] is None:
        return y, np.arange(t0.size)
    fl, pm = flows[key]
    (_, _, R0, tha0), _ = pm.arcs(pm.t_hi - t0)
    (_, _, R1, tha1), _ = pm.arcs(pm.t_hi - t1)
    e0 = ((tha0 - pm.th_lo) + eta0 * (pm.theta_w - tha0)) / (pm.theta_w - pm.th_lo)
    e0 = np.where(eta0 <= 1.0, np.minimum(e0, 1.0), e0)    # the wall's round-off
    with np.errstate(divide="ignore", invalid="ignore"):
        end, lnG, J, ok = trace_u(fl, np.log(R0), e0, lnG0, J0, tracer.rtol,
                                  tracer.stress_scale, tracer._count, np.log(R1))
    eta1 = np.where(t1 == t0, eta0, pm.eta_of(tha1, end))
    ok &= (eta1 >= 0.0) & (eta1 <= 1.0 + 1e-12)
    y[0], y[1], y[2] = eta1, lnG, J
    return y, np.nonzero(~ok)[0]
