"""DOP853 along many characteristics at once, and the dense output of one equation.

The method of characteristics of the annular families (:mod:`psarc.solvers.tracing`,
docs/theory-insert.md I-11) integrates its characteristics with :func:`dop853`: scipy's DOP853
(Hairer, Norsett and Wanner 1993, sec. II.5; its tableau, initial step, error norm and step
control, with Gustafsson's predictive factor of Hairer's RADAU5 where it is smaller) applied to
many independent systems at once, each with its own step size. :class:`DenseOutput` evaluates
scipy's dense output of a one-equation DOP853 solution on all its segments at once (the rat
hole's corner characteristic).

References
----------
.. [1] E. Hairer, S. P. Norsett and G. Wanner, "Solving Ordinary Differential Equations I:
   Nonstiff Problems", 2nd ed., Springer (1993).
.. [2] E. Hairer and G. Wanner, "Solving Ordinary Differential Equations II: Stiff and
   Differential-Algebraic Problems", 2nd ed., Springer (1996).
"""
from __future__ import annotations

import numpy as np
from scipy.integrate._ivp import dop853_coefficients as _DOP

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
