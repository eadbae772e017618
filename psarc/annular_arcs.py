"""The arcs of an annular family: the inner-boundary pieces and the contact conditions, solved
in closed form and by Newton-Raphson (docs/theory-insert.md I-1 to I-3).

Co-ordinates and notation as in :mod:`psarc.annular`: ``z`` horizontal distance from the axis,
``x`` vertical, upward, origin at the hopper apex; an arc with wall label ``r`` meets the inner
piece ``Q0 + l d`` at ``Q`` with inner angle ``theta_a`` and the wall at ``W(r) = r e_w`` with the
wall contact angle ``theta_w``; ``n(theta) = (sin theta, s cos theta)``. The unknowns
``u = (l, R, theta_a)`` solve::

    F1,2(u; r) = W(r) - Q0 - l d - R (n(theta_w) - n(theta_a)) = 0      (arc closes on Q)
    F3(u)      = theta_a - theta_c   (line)   or   l   (point)

by Newton-Raphson with the analytic Jacobian (:func:`solve_arc`, :func:`solve_arcs`); the
r-derivatives of ``u`` follow from the same Jacobian (implicit function theorem),
``du/dr = -J^-1 dF/dr``. Both kinds of piece have a closed form (:func:`arc_parameters`: on a
line the conditions are affine in ``u`` and in ``r``, :func:`closed_form_line_arc`; a pencil's
arc is the circle through two points with the wall's tangent): the family's arcs
(:class:`ArcCache`) are the closed form, the Newton-Raphson its independent check (tests).
The contact angle ``theta_c`` at an insert is :func:`inner_contact_angle` (I-2).
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .solvers.newton import converged

LINE = "line"
PENCIL = "pencil"
NEWTON_TOL = 1e-12  # relative step; quadratic convergence leaves round-off after it
NEWTON_MAXITER = 50
MIN_TURN = 1e-3  # smallest theta_w - theta_a supported [rad]; flatter arcs are refused


def unit_normal(theta, s: int = 1):
    r"""Unit normal of an arc at the angle ``theta`` from the vertical.

    .. math:: n(\theta) = (\sin\theta,\ s \cos\theta)

    Parameters
    ----------
    theta : float
        Angle :math:`\theta` of the arc normal to the vertical. [rad]
    s : {1, -1}, default 1
        Orientation :math:`s`: +1 concave down (centre below), -1 concave up (centre above).

    Returns
    -------
    numpy.ndarray
        ``(n_z, n_x)``, shape ``(2,)``, from the centre to the arc. [-]

    References
    ----------
    docs/theory-insert.md I-1, eq. (I-1).
    """
    return np.array([math.sin(theta), s * math.cos(theta)])


@dataclass(frozen=True)
class InnerPiece:
    """One piece of the inner boundary, for march labels ``t_lo <= t <= t_hi``.

    Attributes
    ----------
    name : str
        "axis", "apex zone", "insert", "rat hole".
    kind : {"line", "pencil"}
        ``line``: the arc meets the line ``Q0 + l d`` at the fixed angle ``theta_c``; its wall
        label is ``r = t - shift``. ``pencil``: every arc passes through the fixed wall point of
        label ``shift`` with the wall angle, and meets the line at ``l = t_hi - t`` with a free
        inner angle (the insert's apex zone).
    origin : tuple
        ``Q0 = (z0, x0)``, where ``l = 0``. [m]
    direction : tuple
        Unit direction ``d`` of the line. [-]
    theta_c : float
        Contact angle of the arc normal to the vertical (line pieces). [rad]
    t_lo, t_hi : float
        Range of march labels of the piece. [m]
    shift : float
        ``line``: ``t - r``; ``pencil``: the fixed wall label. [m]
    """

    name: str
    kind: str
    origin: tuple
    direction: tuple
    theta_c: float
    t_lo: float
    t_hi: float
    shift: float = 0.0

    def wall_label(self, t):
        """Wall label ``r`` (distance of the wall contact from the apex) of the arc ``t``.

        ``r = t - shift`` on a line piece; the fixed label ``shift`` on a pencil.

        Parameters
        ----------
        t : float or array_like
            March label(s) of arcs of this piece. [m]

        Returns
        -------
        numpy.ndarray
            Wall label :math:`r` of each arc, shape of ``t``. [m]

        References
        ----------
        docs/theory-insert.md I-1 (the table of pieces).
        """
        t = np.asarray(t, dtype=float)
        return t - self.shift if self.kind == LINE else np.full_like(t, self.shift)


def closed_form_line_arc(r, alpha, theta_w, origin, direction, theta_c, s=1):
    r"""Closed form of the contact conditions on a line: ``(l, R)`` of the arc with wall label
    ``r``.

    .. math:: r e_w - l d - R (n(\theta_w) - n(\theta_c)) = Q_0

    a 2x2 linear system (``e_w = (sin alpha, cos alpha)``), so ``l`` and ``R`` are affine in ``r``.

    Parameters
    ----------
    r : float
        Wall label :math:`r`: distance of the wall contact from the hopper apex along the
        wall. [m]
    alpha : float
        Hopper half-angle :math:`\alpha` from the vertical. [rad]
    theta_w : float
        Angle :math:`\theta_w` of the arc normal to the vertical at the wall. [rad]
    origin : sequence of 2 floats
        Point :math:`Q_0 = (z_0, x_0)` of the line, where ``l = 0``. [m]
    direction : sequence of 2 floats
        Unit direction :math:`d` of the line. [-]
    theta_c : float
        Contact angle :math:`\theta_c` of the arc normal to the vertical at the line. [rad]
    s : {1, -1}, default 1
        Orientation: +1 concave down (centre below), -1 concave up.

    Returns
    -------
    l : float
        Position of the inner end ``Q = Q0 + l d`` along the line. [m]
    R : float
        Radius of the arc (not checked for sign). [m]

    Raises
    ------
    numpy.linalg.LinAlgError
        The arc is tangent to the line (singular system).

    References
    ----------
    docs/theory-insert.md I-3, eq. (I-3c).
    """
    e_w = np.array([math.sin(alpha), math.cos(alpha)])
    dn = unit_normal(theta_w, s) - unit_normal(theta_c, s)
    M = np.column_stack([np.asarray(direction, float), dn])
    l, R = np.linalg.solve(M, r * e_w - np.asarray(origin, float))
    return float(l), float(R)


def label_through(point, theta_a, alpha, theta_w, s=1):
    r"""Wall label ``r`` and radius ``R`` of the arc through ``point`` with inner angle ``theta_a``.

    .. math:: r e_w - R (n(\theta_w) - n(\theta_a)) = P, \qquad e_w = (\sin\alpha, \cos\alpha)

    (2x2 linear), used for the transition arcs of the insert family (``r_a`` through the insert
    apex with ``theta_a = 0``, ``r_e`` through the base edge with ``theta_c``).

    Parameters
    ----------
    point : sequence of 2 floats
        Point :math:`P = (z, x)` the arc passes through at its inner end. [m]
    theta_a : float
        Angle :math:`\theta_a` of the arc normal to the vertical at ``point``. [rad]
    alpha : float
        Hopper half-angle :math:`\alpha` from the vertical. [rad]
    theta_w : float
        Angle :math:`\theta_w` of the arc normal to the vertical at the wall. [rad]
    s : {1, -1}, default 1
        Orientation: +1 concave down (centre below), -1 concave up.

    Returns
    -------
    r : float
        Wall label of the arc (distance of its wall contact from the apex along the wall). [m]
    R : float
        Radius of the arc (not checked for sign). [m]

    References
    ----------
    docs/theory-insert.md I-1 (labels of the transition arcs).
    """
    e_w = np.array([math.sin(alpha), math.cos(alpha)])
    dn = unit_normal(theta_w, s) - unit_normal(theta_a, s)
    M = np.column_stack([e_w, -dn])
    r, R = np.linalg.solve(M, np.asarray(point, float))
    return float(r), float(R)


def _residual_and_jacobian(u, t, piece: InnerPiece, alpha, theta_w, s=1):
    """Contact conditions ``F(u; t)``, their Jacobian ``dF/du`` and ``dF/dt`` (in floats: one arc
    at a time, numpy's per-call cost would exceed the arithmetic)."""
    l, R, th = (float(x) for x in u)
    ez, ex = math.sin(alpha), math.cos(alpha)
    (q0z, q0x), (dz, dx) = (float(x) for x in piece.origin), (float(x) for x in piece.direction)
    st, ct = math.sin(th), math.cos(th)
    dnz, dnx = math.sin(theta_w) - st, s * math.cos(theta_w) - s * ct   # n(theta_w) - n(theta)
    r = float(piece.wall_label(t))
    F = [r * ez - q0z - l * dz - R * dnz, r * ex - q0x - l * dx - R * dnx]
    Jm = [[-dz, -dnz, R * ct], [-dx, -dnx, R * (-s * st)]]
    if piece.kind == LINE:
        F.append(th - piece.theta_c)
        Jm.append([0.0, 0.0, 1.0])
        F_t = [ez, ex, 0.0]
    else:
        F.append(l - (piece.t_hi - t))
        Jm.append([1.0, 0.0, 0.0])
        F_t = [0.0, 0.0, 1.0]
    return np.array(F), np.array(Jm), np.array(F_t)


def _residual_terms(u, r, t, piece: InnerPiece):
    """Magnitudes of the terms of the contact conditions (their rounding: ``converged``)."""
    a, m = np.abs(u), np.empty_like(u)
    m[:, :2] = (np.abs(r) + float(np.abs(piece.origin).sum()) + a[:, 0] + 2.0 * a[:, 1])[:, None]
    m[:, 2] = a[:, 2] + abs(piece.theta_c) if piece.kind == LINE else a[:, 0] + np.abs(t)
    return m


def _singular(t, piece: InnerPiece) -> ValueError:
    """The refusal of the arc ``t`` whose contact conditions are singular."""
    return ValueError(f"no arc with label t={t:.6g} m on the {piece.name}: the contact "
                      "conditions are singular (arc tangent to the surface or degenerate)")


def _check_annulus(ts, piece: InnerPiece, R, th_a, theta_w):
    """Refuse the first arc of the labels ``ts`` with ``R <= 0`` or a turning angle
    ``theta_w - theta_a`` below ``MIN_TURN``."""
    invalid = ~((R > 0.0) & (theta_w - th_a >= MIN_TURN))
    if np.any(invalid):
        i = int(np.argmax(invalid))
        raise ValueError(
            f"no annulus arc with label t={ts[i]:.6g} m on the {piece.name}: radius "
            f"{R[i]:.4g} m, turning angle {math.degrees(theta_w - th_a[i]):.4g} deg "
            f"(needs R > 0 and a turning angle of at least {math.degrees(MIN_TURN):.3g} deg)"
        )


def solve_arc(t, piece: InnerPiece, alpha, theta_w, guess=None, s=1):
    """Newton-Raphson solution of the contact conditions of the arc with march label ``t``.

    Parameters
    ----------
    t : float
        March label (the wall label ``r`` plus the piece's shift). [m]
    piece : InnerPiece
        The inner-boundary piece the arc ends on (line or pencil).
    alpha, theta_w : float
        Hopper half-angle and wall contact angle of the arc normal. [rad]
    guess : sequence of 3 floats, optional
        Starting ``(l, R, theta_a)``; default: the centred arc of the same wall label,
        i.e. ``(0, r sin(alpha)/sin(theta_w), 0)`` (deliberately not the solution, so that the
        iteration is exercised).
    s : {1, -1}
        Orientation: +1 concave down (centre below), -1 concave up.

    Returns
    -------
    u : ndarray
        ``(l, R, theta_a)`` [m, m, rad].
    du_dt : ndarray
        Their derivatives along the march label (implicit function theorem) [-, -, rad/m].
    iterations : int
        Newton-Raphson iterations taken. [-]

    Raises
    ------
    ValueError
        No convergence in 50 iterations (:func:`psarc.solvers.newton.converged`), a singular
        Jacobian, or no valid arc (``R <= 0`` or a turning angle below ``MIN_TURN``).

    References
    ----------
    docs/theory-insert.md I-3, eq. (I-3); O'Neill (2012), section 3.5.3.
    """
    r = float(piece.wall_label(t))
    if guess is None and piece.kind == PENCIL:
        # inner angle interpolated between the pencil's ends (0 at the top, theta_c at the bottom)
        frac = (piece.t_hi - t) / (piece.t_hi - piece.t_lo) if piece.t_hi > piece.t_lo else 0.0
        l0 = piece.t_hi - t
        th0 = frac * piece.theta_c
        gap = (r * np.array([math.sin(alpha), math.cos(alpha)]) - np.asarray(piece.origin, float)
               - l0 * np.asarray(piece.direction, float))
        dn0 = unit_normal(theta_w, s) - unit_normal(th0, s)
        guess = (l0, float(np.linalg.norm(gap) / np.linalg.norm(dn0)), th0)
    elif guess is None:
        guess = (0.0, max(r, 1e-12) * math.sin(alpha) / math.sin(theta_w), 0.0)
    u = np.array(guess, dtype=float)
    scale = max(abs(r), abs(t), 1e-300)
    for it in range(1, NEWTON_MAXITER + 1):  # noqa: B007 (the count is returned)
        F, Jm, _ = _residual_and_jacobian(u, t, piece, alpha, theta_w, s)
        if not np.all(np.isfinite(Jm)) or abs(np.linalg.det(Jm)) < 1e-14 * max(1.0, abs(u[1])):
            raise _singular(t, piece)
        du = np.linalg.solve(Jm, -F)
        du[2] = min(max(du[2], -0.5), 0.5)  # damp the angle step: stay on the branch near the guess
        u = u + du
        ok = abs(du[0]) + abs(du[1]) <= NEWTON_TOL * scale and abs(du[2]) <= NEWTON_TOL
        if converged(du[None], Jm[None], _residual_terms(u[None], r, t, piece), ok)[0]:
            break
    else:
        raise ValueError(
            f"Newton-Raphson did not converge for the arc t={t:.6g} m on the {piece.name} "
            f"in {NEWTON_MAXITER} iterations (last step {np.abs(du).max():.3g})"
        )
    _, Jm, F_t = _residual_and_jacobian(u, t, piece, alpha, theta_w, s)
    du_dt = np.linalg.solve(Jm, -F_t)
    _check_annulus(np.array([t]), piece, u[1:2], u[2:3], theta_w)
    return u, du_dt, it


def solve_arcs(ts, piece: InnerPiece, alpha, theta_w, s=1):
    """:func:`solve_arc` for many labels of one piece at once, for speed.

    Same guesses, same iteration, each arc frozen once its own step test passes.

    Parameters
    ----------
    ts : array_like
        March labels of arcs on ``piece`` (the wall label plus the piece's shift). [m]
    piece : InnerPiece
        The inner-boundary piece the arcs end on (line or pencil).
    alpha : float
        Hopper half-angle from the vertical. [rad]
    theta_w : float
        Angle of the arc normal to the vertical at the wall. [rad]
    s : {1, -1}, default 1
        Orientation: +1 concave down (centre below), -1 concave up.

    Returns
    -------
    u : numpy.ndarray
        ``(l, R, theta_a)`` of each arc, shape ``(n, 3)``. [m, m, rad]
    du_dt : numpy.ndarray
        Their derivatives along the march label, shape ``(n, 3)``. [-, -, rad/m]

    Raises
    ------
    ValueError
        The one :func:`solve_arc` would raise, for the first failing label.

    References
    ----------
    docs/theory-insert.md I-3.
    """
    ts = np.asarray(ts, dtype=float)
    n = ts.size
    r = np.asarray(piece.wall_label(ts), dtype=float) * np.ones(n)
    e_w = np.array([math.sin(alpha), math.cos(alpha)])
    q0 = np.asarray(piece.origin, float)
    d = np.asarray(piece.direction, float)
    n_w = unit_normal(theta_w, s)
    if piece.kind == PENCIL:
        frac = ((piece.t_hi - ts) / (piece.t_hi - piece.t_lo) if piece.t_hi > piece.t_lo
                else np.zeros(n))
        l0 = piece.t_hi - ts
        th0 = frac * piece.theta_c
        gap = r[:, None] * e_w - q0 - l0[:, None] * d
        dn0 = n_w - np.column_stack([np.sin(th0), s * np.cos(th0)])
        u = np.column_stack([l0, np.linalg.norm(gap, axis=1) / np.linalg.norm(dn0, axis=1), th0])
    else:
        R0 = np.maximum(r, 1e-12) * math.sin(alpha) / math.sin(theta_w)
        u = np.column_stack([np.zeros(n), R0, np.zeros(n)])
    scale = np.maximum(np.maximum(np.abs(r), np.abs(ts)), 1e-300)

    def system(u):
        l, R, th = u[:, 0], u[:, 1], u[:, 2]
        dn = n_w - np.column_stack([np.sin(th), s * np.cos(th)])
        F = np.empty((u.shape[0], 3))
        F[:, :2] = r_act[:, None] * e_w - q0 - l[:, None] * d - R[:, None] * dn
        Jm = np.zeros((u.shape[0], 3, 3))
        Jm[:, :2, 0] = -d
        Jm[:, :2, 1] = -dn
        Jm[:, :2, 2] = R[:, None] * np.column_stack([np.cos(th), -s * np.sin(th)])
        F_t = np.zeros((u.shape[0], 3))
        if piece.kind == LINE:
            F[:, 2] = th - piece.theta_c
            Jm[:, 2, 2] = 1.0
            F_t[:, :2] = e_w
        else:
            F[:, 2] = l - (piece.t_hi - t_act)
            Jm[:, 2, 0] = 1.0
            F_t[:, 2] = 1.0
        return F, Jm, F_t

    active = np.ones(n, dtype=bool)
    du = np.zeros((n, 3))
    for _ in range(NEWTON_MAXITER):
        idx = np.nonzero(active)[0]
        if idx.size == 0:
            break
        r_act, t_act = r[idx], ts[idx]
        F, Jm, _ = system(u[idx])
        det = np.linalg.det(Jm)
        bad = ~np.all(np.isfinite(Jm), axis=(1, 2)) | (
            np.abs(det) < 1e-14 * np.maximum(1.0, np.abs(u[idx, 1]))
        )
        if np.any(bad):
            raise _singular(ts[idx[np.argmax(bad)]], piece)
        step = np.linalg.solve(Jm, -F[..., None])[..., 0]
        step[:, 2] = np.clip(step[:, 2], -0.5, 0.5)
        u[idx] += step
        du[idx] = step
        done = converged(step, Jm, _residual_terms(u[idx], r_act, t_act, piece),
                         (np.abs(step[:, 0]) + np.abs(step[:, 1]) <= NEWTON_TOL * scale[idx])
                         & (np.abs(step[:, 2]) <= NEWTON_TOL))
        active[idx[done]] = False
    if np.any(active):
        t_bad = ts[np.argmax(active)]
        raise ValueError(f"Newton-Raphson did not converge for the arc t={t_bad:.6g} m on the "
                         f"{piece.name} in {NEWTON_MAXITER} iterations (last step "
                         f"{np.abs(du[np.argmax(active)]).max():.3g})")
    r_act, t_act = r, ts
    _, Jm, F_t = system(u)
    du_dt = np.linalg.solve(Jm, -F_t[..., None])[..., 0]
    _check_annulus(ts, piece, u[:, 1], u[:, 2], theta_w)
    return u, du_dt


def line_radius(t, piece: InnerPiece, alpha, theta_w, s=1):
    r"""Wall label, radius and its t-derivative of arcs on a line piece: the 2x2 linear system
    (I-3c) of :func:`closed_form_line_arc` by Cramer's rule,

    .. math:: R = \frac{d_z b_x - d_x b_z}{\det M},\qquad R' = \frac{d_z e_x - d_x e_z}{\det M},
        \qquad b = r\,e_w - Q_0,\quad \det M = d_z \Delta n_x - d_x \Delta n_z

    (``Delta n = n(theta_w) - n(theta_c)``; the centre is ``C = r e_w - R n_w``), in the same
    arithmetic for a Python float as for an array (the rat hole's jump grid asks for one arc a
    step; :func:`arc_parameters` for many).

    Parameters
    ----------
    t : float or numpy.ndarray
        March labels of arcs on ``piece``. [m]
    piece : InnerPiece
        A line piece (its ``origin`` [m], ``direction`` [-], ``shift`` [m], ``theta_c`` [rad]).
    alpha : float
        Hopper half-angle from the vertical. [rad]
    theta_w : float
        Angle of the arc normal to the vertical at the wall. [rad]
    s : {1, -1}, default 1
        Orientation: +1 concave down (centre below), -1 concave up.

    Returns
    -------
    r, R, R_t, det : float or numpy.ndarray
        Wall label ``t - shift`` [m], radius [m], ``dR/dt`` [-] and ``det M`` [-] (``inf`` or
        NaN radii where it vanishes: the caller refuses them).

    References
    ----------
    docs/theory-insert.md I-3, eq. (I-3c).
    """
    ez, ex = math.sin(alpha), math.cos(alpha)
    (q0z, q0x), (dz, dx) = (float(x) for x in piece.origin), (float(x) for x in piece.direction)
    nwz, nwx = math.sin(theta_w), s * math.cos(theta_w)
    th = piece.theta_c
    dnz, dnx = nwz - math.sin(th), nwx - s * math.cos(th)   # n(theta_w) - n(theta_c)
    r = t - piece.shift
    bz, bx = r * ez - q0z, r * ex - q0x
    det = np.float64(dz * dnx - dx * dnz)   # divides to inf, not ZeroDivisionError
    return r, (dz * bx - dx * bz) / det, (dz * ex - dx * ez) / det, det


def arc_parameters(ts, piece: InnerPiece, alpha, theta_w, s=1):
    r"""Centre, radius and inner angle of many arcs of one piece, and their t-derivatives, in
    closed form.

    .. math:: C = W(r) - R\, n(\theta_w),\qquad W(r) = r\,(\sin\alpha, \cos\alpha)

    On a line ``theta_a = theta_c`` and ``(l, R)`` solve the 2x2 linear system (I-3c) of
    :func:`closed_form_line_arc` (Cramer's rule), ``(l', R') = M^-1 e_w``; on a pencil (every
    arc through the wall point ``W`` with the wall angle, inner end ``Q = Q_0 + l d``,
    ``l = t_hi - t``), with ``D = Q - W``, ``|Q - C| = R`` gives

    .. math:: R = -\frac{|D|^2}{2\, D \cdot n_w}, \qquad n(\theta_a) = n_w + D / R,
        \qquad R' = \frac{D \cdot d - R\, D' \cdot n_w}{D \cdot n_w},\quad D' = -d

    the solution of the contact conditions that :func:`solve_arcs` finds by Newton-Raphson (to
    round-off), with its refusals: a singular Jacobian (its determinant below
    ``1e-14 max(1, R)``), ``R <= 0`` or a turning angle below ``MIN_TURN``.

    Parameters
    ----------
    ts : numpy.ndarray
        March labels of arcs on ``piece``, 1-D. [m]
    piece : InnerPiece
        The inner-boundary piece the arcs end on (line or pencil).
    alpha : float
        Hopper half-angle from the vertical. [rad]
    theta_w : float
        Angle of the arc normal to the vertical at the wall. [rad]
    s : {1, -1}, default 1
        Orientation: +1 concave down (centre below), -1 concave up.

    Returns
    -------
    p, dp : numpy.ndarray
        ``(z_c, x_c, R, theta_a)`` [m, m, m, rad] and their derivatives along the march label
        [-, -, -, rad/m], shape ``(n, 4)`` each.

    Raises
    ------
    ValueError
        The one :func:`solve_arcs` raises, for the first failing label.

    References
    ----------
    docs/theory-insert.md I-3, eqs. (I-3) and (I-3c).
    """
    ts = np.asarray(ts, dtype=float)
    ez, ex = math.sin(alpha), math.cos(alpha)
    (q0z, q0x), (dz, dx) = (float(x) for x in piece.origin), (float(x) for x in piece.direction)
    nwz, nwx = math.sin(theta_w), s * math.cos(theta_w)
    p, dp = np.empty((ts.size, 4)), np.empty((ts.size, 4))
    t = float(ts[0]) if ts.size == 1 else ts   # one label in scalars (the same arithmetic)
    with np.errstate(all="ignore"):
        if piece.kind == LINE:
            th = piece.theta_c
            r, R, R_t, det = line_radius(t, piece, alpha, theta_w, s)
            p[:, 0], p[:, 1] = r * ez - R * nwz, r * ex - R * nwx
            p[:, 3] = th
            dp[:, 0], dp[:, 1], dp[:, 3] = ez - R_t * nwz, ex - R_t * nwx, 0.0
        else:
            l = piece.t_hi - t
            wz, wx = piece.shift * ez, piece.shift * ex
            Dz, Dx = q0z + l * dz - wz, q0x + l * dx - wx
            Dn = Dz * nwz + Dx * nwx
            R = -(Dz * Dz + Dx * Dx) / (2.0 * Dn)
            R_t = ((Dz * dz + Dx * dx) + R * (dz * nwz + dx * nwx)) / Dn
            nz, nx = Dz / R + nwz, Dx / R + nwx                        # n(theta_a)
            nz_t, nx_t = -(dz + Dz * R_t / R) / R, -(dx + Dx * R_t / R) / R
            th = np.arctan2(nz, s * nx)
            p[:, 0], p[:, 1], p[:, 3] = wz - R * nwz, wx - R * nwx, th
            dp[:, 0], dp[:, 1], dp[:, 3] = -R_t * nwz, -R_t * nwx, s * (nx * nz_t - nz * nx_t)
            # det of the Newton-Raphson Jacobian: R (s dn_z sin(theta_a) + dn_x cos(theta_a))
            det = R * (s * (nwz - nz) * np.sin(th) + (nwx - nx) * np.cos(th))
        p[:, 2], dp[:, 2] = R, R_t
        bad = ~(np.all(np.isfinite(p), axis=1) & np.all(np.isfinite(dp), axis=1)
                & (np.abs(det) >= 1e-14 * np.maximum(1.0, np.abs(R))))
    if np.any(bad):
        raise _singular(ts[np.argmax(bad)], piece)
    _check_annulus(ts, piece, p[:, 2], p[:, 3], theta_w)
    return p, dp


def _by_runs(p, eta, theta, *funcs):
    """``f(theta)`` for each ``f`` of ``funcs``, ``theta`` the angles at the positions ``eta``
    (one set for all) along arcs ``p`` (rows ``(z_c, x_c, R, theta_a)``): once per run of arcs
    with one inner angle (bit for bit: a line piece's) where that saves work. The same values."""
    th_a = p[..., 3]
    if th_a.ndim == 1 and np.ndim(eta) == 1 and np.ndim(theta) == 2 and np.size(theta) >= 2048:
        new = np.empty(th_a.size, dtype=bool)
        new[0] = True
        np.not_equal(th_a[1:].view(np.int64), th_a[:-1].view(np.int64), out=new[1:])
        starts = np.flatnonzero(new)
        if 4 * starts.size <= 3 * th_a.size:
            runs = np.diff(np.concatenate((starts, [th_a.size])))
            return tuple(np.repeat(f(theta[starts]), runs, axis=0) for f in funcs)
    return tuple(f(theta) for f in funcs)


class ArcCache:
    """The solved arcs of a family, cached on it: sorted labels with their ``p, dp`` rows (the
    closed form, :func:`arc_parameters`) and a dict of the arcs solved one at a time (by
    Newton-Raphson, :func:`solve_arc`, as the legacy ports solve them, in :meth:`one`; in closed
    form, a lone new label of :meth:`many`); an arc once solved keeps its values."""

    def __init__(self, family):
        self.family = family
        self.keys, self.p, self.dp = np.empty(0), np.empty((0, 4)), np.empty((0, 4))
        self.single = {}

    def _find(self, flat):
        if self.keys.size == 0:
            return np.zeros(flat.shape, dtype=int), np.zeros(flat.shape, dtype=bool)
        i = np.minimum(np.searchsorted(self.keys, flat), self.keys.size - 1)
        return i, self.keys[i] == flat

    def one(self, key: float):
        """``p, dp`` of the arc ``key`` (``(z_c, x_c, R, theta_a)`` [m, m, m, rad] and their
        t-derivatives), by :func:`solve_arc` if not cached.

        Parameters
        ----------
        key : float
            March label. [m]

        Returns
        -------
        p, dp : numpy.ndarray
            Shape ``(4,)`` each.
        """
        i, hit = self._find(np.array([key]))
        if hit[0]:
            return self.p[i[0]].copy(), self.dp[i[0]].copy()
        if key not in self.single:
            fam = self.family
            piece = fam.piece_of(key)
            (_, R, th), (_, dR, dth), _ = solve_arc(key, piece, fam.alpha, fam.theta_w, s=fam.s)
            n_w = unit_normal(fam.theta_w, fam.s)
            e_w = np.array([math.sin(fam.alpha), math.cos(fam.alpha)])
            c = float(piece.wall_label(key)) * e_w - R * n_w
            dc = (e_w if piece.kind == LINE else 0.0 * e_w) - dR * n_w
            self.single[key] = (np.array([c[0], c[1], R, th]), np.array([dc[0], dc[1], dR, dth]))
        return self.single[key]

    def many(self, flat):
        """``p, dp`` of the arcs ``flat``: the uncached labels solved together, piece by piece
        (the lower piece at a shared end), by :func:`arc_parameters`.

        Parameters
        ----------
        flat : numpy.ndarray
            March labels, 1-D. [m]

        Returns
        -------
        p, dp : numpy.ndarray
            Shape ``(n, 4)`` each (new arrays).
        """
        fam = self.family
        if flat.size == 1:   # one arc (a sequential grid's next label): no re-sorting of the cache
            key = float(flat[0])
            if key not in self.single:
                i, hit = self._find(flat)
                if hit[0]:
                    return self.p[i], self.dp[i]
                p, dp = arc_parameters(flat, fam.piece_of(key), fam.alpha, fam.theta_w, s=fam.s)
                self.single[key] = (p[0], dp[0])
            return self.single[key][0][None].copy(), self.single[key][1][None].copy()
        todo = np.unique(flat[~self._find(flat)[1]])
        if self.single:
            todo = todo[np.array([x not in self.single for x in todo.tolist()], dtype=bool)]
        if todo.size:
            owner = np.full(todo.size, -1)
            for j, piece in enumerate(fam.pieces):  # later pieces take precedence (piece_of)
                tol = 1e-12 * max(1.0, abs(piece.t_hi))
                owner[(todo >= piece.t_lo - tol) & (todo <= piece.t_hi + tol)] = j
            if np.any(owner < 0):
                fam.piece_of(float(todo[np.argmax(owner < 0)]))  # raises the ValueError
            keys, rows, drows = [self.keys], [self.p], [self.dp]
            for j in np.unique(owner).tolist():
                ts = todo[owner == j]
                p, dp = arc_parameters(ts, fam.pieces[j], fam.alpha, fam.theta_w, s=fam.s)
                keys.append(ts), rows.append(p), drows.append(dp)
            keys = np.concatenate(keys)
            order = np.argsort(keys, kind="stable")
            self.keys = keys[order]
            self.p, self.dp = np.concatenate(rows)[order], np.concatenate(drows)[order]
        i, hit = self._find(flat)
        p = self.p[i] if self.keys.size else np.empty((flat.size, 4))
        dp = self.dp[i] if self.keys.size else np.empty((flat.size, 4))
        for k in np.nonzero(~hit)[0].tolist():
            p[k], dp[k] = self.one(float(flat[k]))
        return p, dp


def inner_contact_angle(a_rad: float, beta_rad: float, state: str) -> float:
    r"""Angle of the arc normal to the vertical where an arc meets an inverted-cone insert. [rad]

    .. math:: \theta_c = -(a_i + \beta_i)\ \text{(passive)},\qquad \theta_c = -(a_i - \beta_{ia})\
    \text{(active)}

    The insert surface of half-angle ``a_i`` (apex up) is the mirror image of a hopper wall of
    half-angle ``a_i``, with the material on the other side: the rule of
    :func:`psarc.geometry.turning_angle` mirrored (docs/theory-insert.md eq. I-2).

    Parameters
    ----------
    a_rad : float
        Half-angle :math:`a_i` of the insert from the vertical (apex up). [rad]
    beta_rad : float
        Contact angle at the insert surface: :math:`\beta_i` passive, :math:`\beta_{ia}`
        active (:func:`psarc.material.contact_angle` with ``phi_wi``). [rad]
    state : {"passive", "active"}
        Stress state; anything but "passive" is taken as active.

    Returns
    -------
    float
        :math:`\theta_c`; valid for an insert family in (-pi/2, 0). [rad]
    """
    return -(a_rad + beta_rad) if state == "passive" else -(a_rad - beta_rad)
