"""Off-centre (annular) arc families: arcs between an inner surface and a cone hopper wall.

Used by the cases ``insert3d`` (cone hopper with a conical insert) and ``rathole3d`` (cone
hopper with a conical rat hole); the derivation is in docs/theory-insert.md.

Co-ordinates as in :mod:`psarc.geometry`: ``z`` horizontal distance from the axis, ``x``
vertical, upward, origin at the hopper apex. Every arc is labelled by ``r``, the distance of
its wall contact ``W(r) = r (sin(alpha), cos(alpha))`` from the apex along the wall (the
label of :class:`psarc.geometry.CentredFamily`), so the wall table is the same as for
``cone3d``. All arcs of a family have one orientation ``s`` (+1 concave downward, centre
below: every insert family; -1 concave upward, centre above: a rat hole whose arcs turn
upward from the hole to the wall)::

    P(r, eta) = C(r) + R(r) (sin(theta), s cos(theta)),
    theta = theta_a(r) + eta (theta_w - theta_a(r)),   eta in [0, 1]

``theta_w`` is the wall contact angle (same as the plain cone, ``alpha + beta`` passive,
``alpha - beta_a`` active); ``theta_a(r)`` the angle of the arc normal at the inner end
``Q(r) = P(r, 0)``. The inner boundary is a chain of pieces, each either

* a *line* (the axis, the insert surface, the rat-hole surface) through ``Q0`` with unit
  direction ``d``; the arc meets it at the contact angle ``theta_a = theta_c`` fixed by the
  surface (crown on the axis ``0``; insert ``-(a_i +/- beta_i)``; free surface ``a_r``), or
* a *point* (the apex of an insert: a corner), through which passes a fan of arcs whose
  inner angle ``theta_a`` is free.

The pieces, the contact conditions of one arc (``u = (l, R, theta_a)``: closed forms and
Newton-Raphson, thesis section 3.5.3) and the insert's contact angle: :mod:`psarc.annular_arcs`.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from .annular_arcs import (
    LINE,
    MIN_TURN,
    PENCIL,
    ArcCache,
    InnerPiece,
    _by_runs,
    closed_form_line_arc,
    label_through,
)
from .geometry import polygon_moment, segment_area_and_moment

ANNULAR = "annular"


def _along(r, a):   # per-arc values with a trailing axis for eta if r is an array of labels
    return a[..., None] if np.ndim(r) else a


@dataclass(frozen=True, eq=False)
class AnnularFamily:
    """Arcs from a chain of inner-boundary pieces to a cone hopper wall (3D, axisymmetric).

    Method names and shapes follow :class:`psarc.geometry.CentredFamily`, so that
    :func:`psarc.scene.coefficients` and :func:`psarc.solvers.march.explicit_march` apply unchanged.

    Attributes
    ----------
    alpha : float
        Hopper half-angle from the vertical. [rad]
    theta_w : float
        Angle of the arc normal to the vertical at the wall. [rad]
    pieces : tuple of InnerPiece
        Top (largest r) first; consecutive pieces share their end labels.
    beta_inner : float
        Contact angle at the inner surface of the state (insert), 0 at a free surface. [rad]
    s : {1, -1}
        Orientation: +1 concave down (centre below), -1 concave up (the arc of each label is
        cached on the immutable family).
    """

    alpha: float
    theta_w: float
    pieces: tuple
    beta_inner: float = 0.0
    axisymmetric: bool = True
    kind: str = ANNULAR
    s: int = 1

    self_similar = False

    # ---- one arc ------------------------------------------------------------------------
    def piece_of(self, r: float) -> InnerPiece:
        """The inner-boundary piece of the arc ``r`` (at a shared end the lower piece, whose
        r-derivatives serve the march step that starts on that arc).

        Parameters
        ----------
        r : float
            March label of the arc (docs/theory-insert.md I-1). [m]

        Returns
        -------
        InnerPiece

        Raises
        ------
        ValueError
            ``r`` is outside the family's range of labels.
        """
        for p in reversed(self.pieces):
            tol = 1e-12 * max(1.0, abs(p.t_hi))
            if p.t_lo - tol <= r <= p.t_hi + tol:
                return p
        raise ValueError(f"arc label t={r:.6g} m is outside the family "
                         f"[{self.pieces[-1].t_lo:.6g}, {self.pieces[0].t_hi:.6g}] m")

    def _cache(self) -> ArcCache:
        return self.__dict__.setdefault("_arc_cache", ArcCache(self))

    def arc(self, r: float):
        """Centre, radius and inner angle of one arc, and their derivatives along the march.

        Solved by :func:`psarc.annular_arcs.arc_parameters` and cached on the family;
        ``C = W(r) - R n(theta_w)`` (docs/theory-insert.md I-3).

        Parameters
        ----------
        r : float
            March label of the arc. [m]

        Returns
        -------
        p : numpy.ndarray
            ``(z_c, x_c, R, theta_a)``, shape ``(4,)``. [m, m, m, rad]
        dp : numpy.ndarray
            Their derivatives along the march label. [-, -, -, rad/m]
        """
        return self._cache().one(float(r))

    def arcs(self, r):
        """Arc parameters for an array of labels (:meth:`arc`, batched by piece).

        Parameters
        ----------
        r : float or array_like
            March labels of the arcs. [m]

        Returns
        -------
        p : numpy.ndarray
            ``(z_c, x_c, R, theta_a)`` of each arc, shape ``r.shape + (4,)``, read-only.
            [m, m, m, rad]
        dp : numpy.ndarray
            Their derivatives along the march label, same shape, read-only. [-, -, -, rad/m]
        """
        r = np.asarray(r, dtype=float)
        memo = self.__dict__.setdefault("_arrays", {})   # whole label arrays: the march asks for
        key = (r.shape, r.tobytes())                      # the same arcs many times
        if key in memo:
            return memo[key]
        p, dp = self._cache().many(r.ravel())
        p, dp = p.reshape(r.shape + (4,)), dp.reshape(r.shape + (4,))
        p.flags.writeable = dp.flags.writeable = False
        if len(memo) < 64:
            memo[key] = (p, dp)
        return p, dp

    # ---- positions --------------------------------------------------------------------
    def wall_label(self, t):
        """Wall label of arcs, from their march labels (``InnerPiece.wall_label`` of each piece).

        Parameters
        ----------
        t : float or array_like
            March labels of the arcs. [m]

        Returns
        -------
        numpy.ndarray
            Wall label ``r``: distance of the wall contact from the apex along the wall, shape of
            ``t``. [m]

        Raises
        ------
        ValueError
            A label outside the family.
        """
        t = np.asarray(t, dtype=float)
        flat = t.ravel()
        out = np.full(flat.shape, np.nan)
        for p in self.pieces:  # later pieces take precedence at shared ends, as in piece_of
            tol = 1e-12 * max(1.0, abs(p.t_hi))
            inside = (flat >= p.t_lo - tol) & (flat <= p.t_hi + tol)
            out[inside] = p.wall_label(flat[inside])
        if np.any(np.isnan(out)):
            self.piece_of(float(flat[np.argmax(np.isnan(out))]))  # raises the ValueError
        return out.reshape(t.shape)

    def scale(self, t):
        """Distance of the wall contact from the axis, ``r sin(alpha)``.

        Parameters
        ----------
        t : float or array_like
            March labels of the arcs. [m]

        Returns
        -------
        numpy.ndarray
            Radius of the wall contact, shape of ``t``. [m]
        """
        return self.wall_label(t) * math.sin(self.alpha)

    def wall_height(self, t):
        """Height of the wall contact above the hopper apex, ``r cos(alpha)``.

        Parameters
        ----------
        t : float or array_like
            March labels of the arcs. [m]

        Returns
        -------
        numpy.ndarray
            Height ``x`` of the wall contact, shape of ``t``. [m]
        """
        return self.wall_label(t) * math.cos(self.alpha)

    def _theta(self, p, eta):
        th_a = p[..., 3]
        if np.ndim(th_a):
            th_a = th_a[..., None]
        return th_a + np.asarray(eta, dtype=float) * (self.theta_w - th_a)

    def theta(self, eta, r):
        r"""Angle of the arc normal to the vertical along arcs.

        ``theta = theta_a(r) + eta (theta_w - theta_a(r))`` (docs/theory-insert.md eq. I-1).

        Parameters
        ----------
        eta : float or array_like
            Position along the arc, 0 at the inner end, 1 at the wall. [-]
        r : float or array_like
            March labels of the arcs; an array adds a trailing axis for ``eta``. [m]

        Returns
        -------
        numpy.ndarray
            :math:`\theta`, shape ``r.shape + eta.shape`` (broadcast). [rad]
        """
        p, _ = self.arcs(r)
        return self._theta(p, eta)

    def points(self, r, eta):
        """Cartesian position of points along arcs, ``P = C + R (sin theta, s cos theta)``.

        Parameters
        ----------
        r : float or array_like
            March labels of the arcs; an array adds a trailing axis for ``eta``. [m]
        eta : float or array_like
            Position along the arc, 0 at the inner end, 1 at the wall. [-]

        Returns
        -------
        z, x : numpy.ndarray
            Horizontal distance from the axis and height above the apex (broadcast). [m]

        References
        ----------
        docs/theory-insert.md I-1, eq. (I-1).
        """
        p, _, st, ct = self._trig(r, eta)
        zc, xc, R = (_along(r, p[..., k]) for k in range(3))
        return zc + R * st, xc + self.s * R * ct

    def _trig(self, r, eta):   # the arcs of r, and sin, cos of theta at eta
        p, dp = self.arcs(r)
        return p, dp, *_by_runs(p, eta, self._theta(p, eta), np.sin, np.cos)

    def r_derivatives(self, r, eta):
        """Derivatives of the position along the march label at fixed ``eta``.

        Parameters
        ----------
        r : float or array_like
            March labels of the arcs. [m]
        eta : float or array_like
            Position along the arc, 0 at the inner end, 1 at the wall. [-]

        Returns
        -------
        z_r, x_r : numpy.ndarray
            ``dz/dr`` and ``dx/dr`` (broadcast as :meth:`points`). [-]
        """
        p, dp, st, ct = self._trig(r, eta)
        return self._r_derivatives(r, p, dp, st, ct, eta)

    def _r_derivatives(self, r, p, dp, st, ct, eta):
        zc_r, xc_r, R_r, tha_r = (_along(r, dp[..., k]) for k in range(4))
        R = _along(r, p[..., 2])
        th_r = tha_r * (1.0 - np.asarray(eta, dtype=float))
        return zc_r + R_r * st + R * ct * th_r, xc_r + self.s * (R_r * ct - R * st * th_r)

    def eta_derivatives(self, r, eta):
        """Derivatives of the position along the arcs, at fixed march label.

        Parameters
        ----------
        r : float or array_like
            March labels of the arcs. [m]
        eta : float or array_like
            Position along the arc, 0 at the inner end, 1 at the wall. [-]

        Returns
        -------
        z_eta, x_eta : numpy.ndarray
            ``dz/deta`` and ``dx/deta`` (broadcast as :meth:`points`). [m]
        """
        p, _, st, ct = self._trig(r, eta)
        R, turn = _along(r, p[..., 2]), _along(r, self.theta_w - p[..., 3])
        return R * ct * turn, -self.s * R * st * turn

    # ---- coefficients of the conservation law ---------------------------------------------
    def flux_coefficient_2d(self, r, eta, k_ratio: float):
        r"""Side-flux coefficient per unit ``w``, ``r`` and ``sigma_R'``. [-]

        .. math:: \hat b = -\left(s\, h \sin\theta\, k + m \cos\theta\right),\quad
            h = \cos\theta\, x_r + s \sin\theta\, z_r,\quad m = \cos\theta\, z_r - s \sin\theta\,
            x_r

        with ``(z_r, x_r)`` at fixed ``eta`` (docs/theory-insert.md eq. I-4).

        Parameters
        ----------
        r : float or array_like
            March labels of the arcs. [m]
        eta : float or array_like
            Position along the arc, 0 at the inner end, 1 at the wall. [-]
        k_ratio : float
            :math:`k = \sigma_\theta' / \sigma_R'`: ``J`` passive, ``1/J`` active. [-]

        Returns
        -------
        numpy.ndarray
            :math:`\hat b` (broadcast as :meth:`points`). [-]
        """
        p, dp, st, ct = self._trig(r, eta)
        return self._flux_2d(r, p, dp, st, ct, eta, k_ratio)

    def _flux_2d(self, r, p, dp, st, ct, eta, k_ratio):
        z_r, x_r = self._r_derivatives(r, p, dp, st, ct, eta)
        h = ct * x_r + self.s * st * z_r
        m = ct * z_r - self.s * st * x_r
        return -(self.s * h * st * k_ratio + m * ct)

    def flux_coefficient(self, r, eta, k_ratio: float):
        r"""Side-flux coefficient ``B = z b_hat`` at the faces ``eta`` of arcs ``r``.

        Parameters
        ----------
        r : float or array_like
            March labels of the arcs. [m]
        eta : float or array_like
            Positions of the cell faces along the arc, 0 (inner end) to 1 (wall). [-]
        k_ratio : float
            :math:`k = \sigma_\theta' / \sigma_R'`: ``J`` passive, ``1/J`` active. [-]

        Returns
        -------
        numpy.ndarray
            :math:`B = z \hat b` (:meth:`flux_coefficient_2d`). [m]

        References
        ----------
        docs/theory-insert.md I-4.
        """
        p, dp, st, ct = self._trig(r, eta)
        z = _along(r, p[..., 0]) + _along(r, p[..., 2]) * st
        return z * self._flux_2d(r, p, dp, st, ct, eta, k_ratio)

    def projected_area(self, r, eta_faces):
        """``Delta(z^2)/2`` of each cell of arc(s) ``r``: the cell's vertical-force coefficient.

        Parameters
        ----------
        r : float or array_like
            March labels of the arcs. [m]
        eta_faces : array_like
            Positions of the cell faces along the arc, increasing from 0 to 1. [-]

        Returns
        -------
        numpy.ndarray
            One value per cell (last axis one shorter than ``eta_faces``). [m2/rad]

        References
        ----------
        docs/theory-insert.md I-5.
        """
        p, _ = self.arcs(r)
        (st,) = _by_runs(p, eta_faces, self._theta(p, eta_faces), np.sin)
        z = _along(r, p[..., 0]) + _along(r, p[..., 2]) * st
        return np.diff(0.5 * z * z, axis=-1)

    def coefficients(self, r, eta_faces, k_ratio: float):
        r""":meth:`projected_area` ``A`` and :meth:`flux_coefficient` ``B`` of arcs ``r`` at once
        (their angles evaluated once; the same values; docs/theory-insert.md I-4, I-5).

        Parameters
        ----------
        r : float or array_like
            March labels of the arcs. [m]
        eta_faces : array_like
            Positions of the cell faces along the arc, increasing from 0 to 1. [-]
        k_ratio : float
            :math:`k = \sigma_\theta' / \sigma_R'`. [-]

        Returns
        -------
        A, B : numpy.ndarray
            Per cell [m2/rad] and per face [m].
        """
        p, dp, st, ct = self._trig(r, eta_faces)
        z = _along(r, p[..., 0]) + _along(r, p[..., 2]) * st
        return (np.diff(0.5 * z * z, axis=-1),
                z * self._flux_2d(r, p, dp, st, ct, eta_faces, k_ratio))

    def cell_volume(self, r_lo, r_hi, eta_faces):
        """Exact volume per radian of azimuth of the cells between arcs ``r_hi`` (upper) and
        ``r_lo``.

        Each cell is the quadrilateral of its four face points plus ``s`` times (the circular
        segment of the upper arc minus that of the lower arc): concave-down arcs bulge upward,
        concave-up arcs downward; the volume per radian is the
        first moment of that area about the axis (Pappus). The cells of one step tile the slice
        between the two arcs, the wall and the inner boundary exactly (docs/theory-insert.md I-5).

        Parameters
        ----------
        r_lo, r_hi : float or array_like
            March labels of the lower and the upper arc of each step. [m]
        eta_faces : array_like
            Positions of the cell faces along the arcs, increasing from 0 to 1. [-]

        Returns
        -------
        numpy.ndarray
            Volume per radian of each cell (last axis one shorter than ``eta_faces``). [m3/rad]
        """
        ef = np.asarray(eta_faces, dtype=float)
        lo, hi = np.asarray(r_lo, dtype=float), np.asarray(r_hi, dtype=float)
        if lo.ndim == 1 and lo.size > 1 and lo.shape == hi.shape and np.array_equal(lo[:-1],
                                                                                    hi[1:]):
            # the steps of one grid (a lower arc is the next step's upper arc): each arc once
            both = self._segment_moments(np.concatenate([hi[:1], lo]), ef, True)
            (zu, xu, su), (zl, xl, sl) = [v[:-1] for v in both], [v[1:] for v in both]
        else:
            (zu, xu, su), (zl, xl, sl) = (self._segment_moments(r, ef, True) for r in (hi, lo))
        quad = polygon_moment([zl[..., :-1], zl[..., 1:], zu[..., 1:], zu[..., :-1]],
                               [xl[..., :-1], xl[..., 1:], xu[..., 1:], xu[..., :-1]])
        return quad + self.s * (su - sl)

    def _segment_moments(self, r, ef, faces=False):   # first moments (and face points z, x)
        th = self._theta(self.arcs(r)[0], ef)
        z, x = self.points(r, ef)
        chord = np.hypot(np.diff(z, axis=-1), np.diff(x, axis=-1))
        dth = np.diff(th, axis=-1)
        th_mid = 0.5 * (th[..., 1:] + th[..., :-1])
        _, mom = segment_area_and_moment((chord * chord).ravel(), dth.ravel(),
                                         (0.5 * (z[..., 1:] + z[..., :-1])).ravel(),
                                         np.sin(th_mid).ravel(), chord.ravel())
        mom = mom.reshape(dth.shape)
        return (z, x, mom) if faces else mom

    def slice_volume(self, r_lo, r_hi):
        """Volume per radian between two arcs, as one region.

        An independent check of :meth:`cell_volume`: quadrilateral of the four end points plus
        the upper arc's whole circular segment minus the lower one's (docs/theory-insert.md I-5).

        Parameters
        ----------
        r_lo, r_hi : float
            March labels of the lower and the upper arc. [m]

        Returns
        -------
        float
            Volume per radian of azimuth of the slice. [m3/rad]
        """
        ends = np.array([0.0, 1.0])
        zu, xu = self.points(float(r_hi), ends)
        zl, xl = self.points(float(r_lo), ends)
        out = polygon_moment([zl[0], zl[1], zu[1], zu[0]], [xl[0], xl[1], xu[1], xu[0]])
        for r, z, x, sign in ((r_hi, zu, xu, 1.0), (r_lo, zl, xl, -1.0)):
            th_a = self.arc(float(r))[0][3]
            chord = math.hypot(z[1] - z[0], x[1] - x[0])
            _, mom = segment_area_and_moment(
                np.array([chord * chord]),
                np.array([self.theta_w - th_a]),
                np.array([0.5 * (z[0] + z[1])]),
                np.array([math.sin(0.5 * (th_a + self.theta_w))]),
                np.array([chord]),
            )
            out += self.s * sign * float(mom[0])
        return float(out)

    def inner_contact(self, r):
        """Inner end ``Q(r)`` of the arcs (``eta = 0``).

        Parameters
        ----------
        r : float or array_like
            March labels of the arcs. [m]

        Returns
        -------
        z, x : numpy.ndarray
            Position of the inner end, with a trailing axis of length 1. [m]
        """
        return self.points(r, np.array([0.0]))

    def wall_support_direction(self):
        """Unit vector along the wall, ``(sin alpha, cos alpha)``, as for the plain cone.

        Returns
        -------
        tuple of float
            ``(e_z, e_x)``. [-]
        """
        return math.sin(self.alpha), math.cos(self.alpha)


def insert_family(alpha, theta_w, apex_height_m, insert_alpha, base_radius_m, theta_c, r_top,
                  beta_inner=0.0) -> AnnularFamily:
    r"""Arc family of a cone hopper with a coaxial inverted-cone insert (apex up).

    Pieces from the top (docs/theory-insert.md section I-1):

    * ``axis``: centred arcs (crown on the axis), wall labels ``r >= r_a``, down to the arc
      whose crown is the insert apex ``Q_a = (0, apex_height_m)``;
    * ``apex zone``: a pencil of arcs through the fixed wall point ``W(r_a)`` (wall angle kept),
      whose inner end runs down the insert from the apex to ``l_0``, the point where the arc
      that meets the insert at ``theta_c`` reaches the wall at ``W(r_a)``. The inner angle turns
      from 0 to ``theta_c``: insert friction is only partly mobilised there;
    * ``insert``: arcs meeting the insert surface at ``theta_c`` and the wall at ``theta_w``,
      down to the arc through the insert's base edge.

    March label ``t``: ``t = r + l_0`` on the axis piece, ``t = r_a + l_0 - l`` in the apex zone,
    ``t = r`` on the insert piece (continuous, decreasing downward). If the insert's slant length
    is below ``l_0`` the family ends inside the apex zone.

    Parameters
    ----------
    alpha : float
        Hopper half-angle :math:`\alpha` from the vertical. [rad]
    theta_w : float
        Angle :math:`\theta_w` of the arc normal to the vertical at the wall (``alpha + beta``
        passive, ``alpha - beta_a`` active). [rad]
    apex_height_m : float
        Height :math:`x_a` of the insert apex above the hopper apex. [m]
    insert_alpha : float
        Half-angle :math:`a_i` of the insert from the vertical. [rad]
    base_radius_m : float
        Base radius :math:`b_i` of the insert. [m]
    theta_c : float
        Contact angle :math:`\theta_c` of the arcs at the insert, in (-pi/2, 0)
        (:func:`psarc.annular_arcs.inner_contact_angle`). [rad]
    r_top : float
        Wall label of the top arc (distance of its wall contact from the apex). [m]
    beta_inner : float, default 0.0
        Contact angle at the insert surface, kept on the family for the loads. [rad]

    Returns
    -------
    AnnularFamily
        Pieces ``axis``, ``apex zone`` and (if the insert is long enough) ``insert``.

    Raises
    ------
    ValueError
        If the insert does not fit in the hopper, its contact angle is out of range, or no
        ordered annulus family exists.
    """
    if not (-0.5 * math.pi + MIN_TURN < theta_c < 0.0):
        raise ValueError(
            f"insert contact angle theta_c = {math.degrees(theta_c):.4g} deg must be in "
            "(-90, 0) deg: the arcs must rise from the insert to a crown (needs "
            "insert_half_angle + beta_insert below 90 deg, and above beta_insert when active)"
        )
    q_a = (0.0, apex_height_m)
    d = (math.sin(insert_alpha), -math.cos(insert_alpha))
    if not (d[0] > 0.0 and math.isfinite(base_radius_m / d[0])):  # d[0] = sin(half-angle)
        raise ValueError(
            f"the insert slant length base_radius / sin(half-angle) would underflow to 0 or "
            f"overflow in double precision (half-angle {math.degrees(insert_alpha)!r} deg): use "
            "a larger insert_half_angle_deg"
        )
    slant = base_radius_m / math.sin(insert_alpha)
    edge = (q_a[0] + slant * d[0], q_a[1] + slant * d[1])
    if edge[1] <= 0.0 or edge[0] >= edge[1] * math.tan(alpha):
        raise ValueError(
            f"the insert base edge (z={edge[0]:.4g} m, x={edge[1]:.4g} m) must lie inside the "
            f"hopper (above the apex, z < x tan(alpha)); reduce insert_base_radius_m or raise "
            "insert_apex_height_m"
        )
    r_a, _ = label_through(q_a, 0.0, alpha, theta_w)
    if r_a >= r_top:
        raise ValueError(
            f"the insert apex (height {apex_height_m:.4g} m) must lie below the crown of the top "
            f"arc (wall label {r_top:.4g} m; the arc through the apex has label {r_a:.4g} m)"
        )
    l_0, _ = closed_form_line_arc(r_a, alpha, theta_w, q_a, d, theta_c)
    if not l_0 > 0.0:
        raise ValueError(
            f"no apex zone: the insert arc through the wall point of label {r_a:.4g} m meets the "
            f"insert at l={l_0:.4g} m, above its apex"
        )
    pieces = [
        InnerPiece("axis", LINE, (0.0, 0.0), (0.0, 1.0), 0.0, r_a + l_0, r_top + l_0, shift=l_0)
    ]
    t_zone_lo = r_a + l_0 - min(slant, l_0)
    pieces.append(InnerPiece("apex zone", PENCIL, q_a, d, theta_c, t_zone_lo, r_a + l_0, shift=r_a))
    if slant > l_0:
        r_e, R_e = label_through(edge, theta_c, alpha, theta_w)
        if not (0.0 < r_e < r_a and R_e > 0.0):
            raise ValueError(
                f"no annulus arc family: the arc through the insert base edge has wall label "
                f"{r_e:.4g} m and radius {R_e:.4g} m (needs 0 < label < {r_a:.4g} m, radius > 0)"
            )
        pieces.append(InnerPiece("insert", LINE, q_a, d, theta_c, r_e, r_a, shift=0.0))
    return AnnularFamily(alpha=alpha, theta_w=theta_w, pieces=tuple(pieces), beta_inner=beta_inner)


def rathole_family(alpha, psi_w, outlet_radius_m, rathole_alpha, r_top, r_end,
                   allow_concave_up: bool = False) -> AnnularFamily:
    r"""Arc family of a cone hopper with a conical rat hole from the outlet edge, widening upward.

    The rat-hole surface runs from the outlet edge ``O = (b_o, b_o / tan(alpha))`` upward at the
    half-angle ``rathole_alpha`` (0 < rathole_alpha < alpha); the arcs meet it at right angles
    (free-surface condition, docs/theory-insert.md I-6) and are similar about ``O``. ``psi_w`` is
    the signed turning angle of the plain cone at the wall (``alpha + beta`` passive,
    ``alpha - beta_a`` active). The arcs turn by ``psi_w - rathole_alpha`` from the hole to the
    wall: concave down (``s = +1``, ``theta_a = a_r``, ``theta_w = psi_w``) if positive, concave
    up (``s = -1``, ``theta_a = -a_r``, ``theta_w = -psi_w``) if negative. One line piece, march
    label = wall label, from ``r_top`` down to ``r_end`` (above ``O``'s label).

    Parameters
    ----------
    alpha : float
        Hopper half-angle :math:`\alpha` from the vertical. [rad]
    psi_w : float
        Signed turning angle of the plain cone at the wall (``alpha + beta`` passive,
        ``alpha - beta_a`` active). [rad]
    outlet_radius_m : float
        Outlet radius :math:`b_o`; the hole starts at the outlet edge. [m]
    rathole_alpha : float
        Half-angle :math:`a_r` of the hole from the vertical, in (0, alpha). [rad]
    r_top, r_end : float
        Wall labels of the top and the bottom arc (march label = wall label). [m]
    allow_concave_up : bool, default False
        ``False`` (used by the case ``rathole3d`` so that the QBasic and spreadsheet ports
        agree) refuses the concave-up family (``psi_w < rathole_alpha + MIN_TURN``).

    Returns
    -------
    AnnularFamily
        One ``rat hole`` line piece, orientation ``s`` as above.

    Raises
    ------
    ValueError
        Half-angle out of (0, alpha); concave-up arcs when not allowed; flat arcs (``MIN_TURN``).

    References
    ----------
    docs/theory-insert.md I-0, I-1 and I-6.
    """
    if not 0.0 < rathole_alpha < alpha:
        raise ValueError(
            f"rat-hole half-angle must be in (0, alpha = {math.degrees(alpha):.4g}) deg; got "
            f"{math.degrees(rathole_alpha):.4g} deg"
        )
    turn = psi_w - rathole_alpha
    if not allow_concave_up and turn < MIN_TURN:
        raise ValueError(
            f"no concave-down arc from the rat hole to the wall: wall contact angle "
            f"{math.degrees(psi_w):.4g} deg must exceed the rat-hole half-angle "
            f"{math.degrees(rathole_alpha):.4g} deg by {math.degrees(MIN_TURN):.3g} deg"
        )
    if abs(turn) < MIN_TURN:
        raise ValueError(
            f"flat arcs from the rat hole to the wall are not supported: the wall turning angle "
            f"{math.degrees(psi_w):.4g} deg equals the rat-hole half-angle "
            f"{math.degrees(rathole_alpha):.4g} deg to within {math.degrees(MIN_TURN):.3g} deg"
        )
    s = 1 if turn > 0.0 else -1
    origin = (outlet_radius_m, outlet_radius_m / math.tan(alpha))
    piece = InnerPiece("rat hole", LINE, origin, (math.sin(rathole_alpha), math.cos(rathole_alpha)),
                       s * rathole_alpha, r_end, r_top)
    return AnnularFamily(alpha=alpha, theta_w=s * psi_w, pieces=(piece,), beta_inner=0.0, s=s)
