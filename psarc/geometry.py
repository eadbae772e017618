"""Geometry of the centred arc families: parallel-sided silo and wedge/cone hopper.

One family serves the 2D and the axisymmetric 3D cases: the meridian section is the same,
only the weight ``w`` of the conservation law (1 in plane strain, the radius of rotation
``z`` in 3D) differs (docs/theory.md, sections 3 and 4).

Co-ordinates: ``z`` horizontal distance from the axis, ``x`` vertical, upward. An arc is
labelled by ``r`` (silo: height of its wall contact above the base; hopper: distance of its
wall contact from the apex, along the wall). Along an arc the position is the normalised
angle ``eta = theta / theta_w`` in [0, 1] (0 on the axis, 1 at the wall), which stays
well defined in the flat-arc limit ``theta_w -> 0`` where ``theta`` itself degenerates.

Every arc is ``P(r, eta) = (z_c + R sin(theta), x_c + s R cos(theta))`` with ``s = +1`` for
arcs concave downward (centre below) and ``s = -1`` for arcs concave upward. All formulas
below are written with the bounded ratios ``q = sin(theta)/sin(theta_w)`` and
``c = (cos(theta) - cos(theta_w))/sin(theta_w)`` so that no radius ``R`` (unbounded for
flat arcs) is ever formed.
"""
from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

SILO = "silo"
HOPPER = "hopper"
#: Unit fan cells (:meth:`CentredFamily._unit_fan`) by family and faces (bytes), kept for reuse.
_FANS = functools.lru_cache(maxsize=8)(lambda fam, faces: fam._unit_fan(np.frombuffer(faces)))


def turning_angle(alpha_rad: float, beta_rad: float, state: str) -> float:
    r"""Signed angle through which the arc turns between the axis and the wall. [rad]

    .. math:: \psi_{passive} = \alpha + \beta, \qquad \psi_{active} = \alpha - \beta_a

    ``psi > 0``: concave downward (centre below), wall contact at ``theta_w = psi``;
    ``psi < 0``: concave upward (centre above), ``theta_w = -psi``; ``psi = 0``: flat arcs.
    A silo has ``alpha = 0`` (docs/theory.md section 3.1).

    Parameters
    ----------
    alpha_rad : float
        Hopper half-angle (0 for a silo). [rad]
    beta_rad : float
        Wall contact angle of the state. [rad]
    state : {"passive", "active"}
        Flow state.

    Returns
    -------
    float
        Turning angle :math:`\psi`; its sign gives the orientation ``s`` and its magnitude the
        wall angle ``theta_w`` (:func:`centred_family`). [rad]

    Notes
    -----
    Any ``state`` other than ``"passive"`` is taken as active; the states are checked by the
    callers (``psarc.params``).

    Examples
    --------
    >>> round(turning_angle(0.5, 0.3, "passive"), 12), round(turning_angle(0.5, 0.3, "active"), 12)
    (0.8, 0.2)

    References
    ----------
    .. [1] docs/theory.md, section 3.1 (the orientation of the arcs after Matchett 2006).
    """
    return alpha_rad + beta_rad if state == "passive" else alpha_rad - beta_rad


def _sin_ratio(eta, theta_w):
    """q = sin(eta theta_w) / sin(theta_w), with the limit eta at theta_w = 0."""
    eta = np.asarray(eta, dtype=float)
    if theta_w == 0.0:
        return eta.copy()
    return np.sin(eta * theta_w) / math.sin(theta_w)


def _cos_ratio(eta, theta_w):
    """c = (cos(eta theta_w) - cos(theta_w)) / sin(theta_w), written without cancellation."""
    eta = np.asarray(eta, dtype=float)
    if theta_w == 0.0:
        return np.zeros_like(eta)
    return (2.0 * np.sin(0.5 * theta_w * (1.0 + eta)) * np.sin(0.5 * theta_w * (1.0 - eta))
            / math.sin(theta_w))


def _theta_over_sin(theta_w):
    """theta_w / sin(theta_w) (1 at 0)."""
    return 1.0 if theta_w == 0.0 else theta_w / math.sin(theta_w)


def one_minus_sinc_cubed(d):
    r"""``d - sin(d)`` without cancellation for small ``d`` (Taylor series below 0.5). [rad]

    Parameters
    ----------
    d : array_like
        Angle. [rad]

    Returns
    -------
    ndarray
        ``d - sin(d)``. [rad]

    Notes
    -----
    Below ``|d| = 0.5`` the 12-term series :math:`\sum_{n \ge 1} (-1)^{n+1} d^{2n+1}/(2n+1)!`
    is summed (its truncation is far below round-off), the series of the QBasic programs and
    the workbooks; above it, ``d - sin(d)`` directly.

    Examples
    --------
    >>> [float(f"{v:.6e}") for v in one_minus_sinc_cubed([1e-3, 1.0])]
    [1.666667e-10, 0.158529]

    References
    ----------
    .. [1] docs/theory.md, section 5.2 (the fan cells of the hopper) and 5.7.
    """
    d = np.asarray(d, dtype=float)
    out = d - np.sin(d)
    small = np.abs(d) < 0.5
    if np.any(small):
        x = d[small]
        term = x ** 3 / 6.0
        acc = term.copy()
        for n in range(1, 12):
            term = -term * x * x / ((2 * n + 2) * (2 * n + 3))
            acc += term
        out[small] = acc
    return out


def segment_area_and_moment(chord_sq, dtheta, z_mid, n_z, chord_len):
    r"""Area of a circular segment and its first moment about the axis ``z = 0``.

    .. math::
        A_{seg} = R^2 (\Delta - \sin\Delta)/2,\qquad
        A_{seg} e = R^3 \left[\tfrac{2}{3}\sin^3(\Delta/2) - \cos(\Delta/2)(\Delta -
        \sin\Delta)/2\right]

    with ``R = L / (2 sin(Delta/2))`` from the chord ``L``; ``e`` is the distance of the
    segment's centroid from the chord, measured along the chord normal ``n`` (pointing to
    the bulge), so the first moment is ``A_seg z_mid + A_seg e n_z``. A zero angle (flat
    arc) gives zero. Units: [m2] and [m3].

    Parameters
    ----------
    chord_sq : array_like
        Squared chord of the segment. [m2]
    dtheta : array_like
        Angle ``Delta`` the chord subtends at the arc centre. [rad]
    z_mid : array_like
        Distance of the chord's midpoint from the axis. [m]
    n_z : array_like
        Horizontal component of the chord normal ``n`` pointing to the bulge. [-]
    chord_len : array_like
        Chord length. [m]

    Returns
    -------
    area, moment : ndarray
        The segment's area [m2] and first moment about the axis [m3].

    Examples
    --------
    A half disc of radius 1 on a vertical chord through the axis (``n`` points along ``z``):
    area ``pi/2``, first moment ``2/3``.

    >>> area, moment = segment_area_and_moment([4.0], [np.pi], [0.0], [1.0], [2.0])
    >>> round(float(area[0]), 12), round(float(moment[0]), 12)
    (1.570796326795, 0.666666666667)

    References
    ----------
    .. [1] docs/theory.md, section 5.2.
    """
    dtheta = np.asarray(dtheta, dtype=float)
    area = np.zeros_like(dtheta)
    moment_offset = np.zeros_like(dtheta)
    nz = dtheta != 0.0
    if np.any(nz):
        d = dtheta[nz]
        half = 0.5 * d
        sh = np.sin(half)
        R = np.asarray(chord_len, dtype=float)[nz] / (2.0 * sh)
        dms = one_minus_sinc_cubed(d)
        area[nz] = 0.5 * R * R * dms
        moment_offset[nz] = R ** 3 * (2.0 / 3.0 * sh ** 3 - np.cos(half) * 0.5 * dms)
    return area, area * z_mid + moment_offset * n_z


def polygon_moment(zs, xs):
    r"""First moment ``\int z dA`` of polygons with vertices ``(zs[k], xs[k])`` (counter-clockwise).

    .. math:: \int z\,dA = \tfrac16 \sum_k (z_k + z_{k+1})(z_k x_{k+1} - z_{k+1} x_k)

    Parameters
    ----------
    zs, xs : sequence of array_like
        Horizontal and vertical co-ordinates of the vertices, counter-clockwise. [m]

    Returns
    -------
    ndarray
        ``int z dA``; negative for clockwise vertices. [m3]

    Examples
    --------
    >>> float(polygon_moment([0.0, 1.0, 1.0, 0.0], [0.0, 0.0, 1.0, 1.0]))  # unit square
    0.5

    References
    ----------
    .. [1] docs/theory.md, section 5.2 (the first moment that is the 3D cell volume per radian).
    """
    n, out = len(zs), 0.0
    for k in range(n):
        za, xa, zb, xb = zs[k], xs[k], zs[(k + 1) % n], xs[(k + 1) % n]
        out = out + (za + zb) * (za * xb - zb * xa)
    return out / 6.0


# ---- families of the two case studies ----------------------------------------------------


@dataclass(frozen=True)
class CentredFamily:
    r"""A family of arcs centred on the axis: silo (vertical translates) or hopper (similar arcs).

    The point ``eta`` of arc ``r`` is, in the bounded form of docs/theory.md section 3.3,

    .. math::

        z = L\,q(\eta), \qquad x = x_w + s L\,c(\eta), \qquad
        q = \frac{\sin\eta\theta_w}{\sin\theta_w}, \qquad
        c = \frac{\cos\eta\theta_w - \cos\theta_w}{\sin\theta_w},

    with ``L`` the distance of the wall contact from the axis (:meth:`scale`) and ``x_w`` its
    height (:meth:`wall_height`). Build one with :func:`centred_family`.

    Parameters
    ----------
    kind : {"silo", "hopper"}
        The section: a parallel-sided silo (``r`` is the height of the wall contact above the
        base) or a wedge (2D) or cone (3D) hopper (``r`` is the distance of the wall contact
        from the apex, along the wall).
    s : {+1, -1}
        Orientation ``s``: +1 concave downward (centre below the arc), -1 concave upward.
    theta_w : float
        Angle :math:`\theta_w` of the arc normal to the vertical at the wall contact, >= 0;
        0 gives flat arcs. [rad]
    half_width_m : float
        Silo half-width (2D) or radius (3D) ``b``; unused for a hopper. [m]
    alpha : float
        Hopper half-angle :math:`\alpha` from the vertical; 0 for a silo. [rad]
    axisymmetric : bool
        True for the 3D (rotationally symmetric) cases: the weight of the conservation law is
        ``w = z``; False for plane strain, ``w = 1``.

    Notes
    -----
    No arc radius ``R`` is formed (it is unbounded as :math:`\theta_w \to 0`), so the flat-arc
    limit ``phi_w = 0`` is computed exactly. The methods broadcast: ``r`` of shape ``(n,)`` and
    ``eta`` of shape ``(k,)`` give ``(n, k)`` arrays; a scalar ``r`` gives the shape of ``eta``.

    Examples
    --------
    >>> fam = centred_family("silo", alpha_rad=0.0, beta_rad=0.3, state="passive",
    ...                      half_width_m=1.5)
    >>> z, x = fam.points(2.0, [0.0, 1.0])   # crown on the axis, and the wall contact
    >>> [round(float(v), 6) for v in (*z, *x)]
    [0.0, 1.5, 2.226703, 2.0]

    References
    ----------
    .. [1] docs/theory.md, sections 3.2 and 3.3.
    """

    kind: str
    s: int
    theta_w: float
    half_width_m: float = 0.0
    alpha: float = 0.0
    axisymmetric: bool = False

    @property
    def self_similar(self) -> bool:
        """Whether the arcs are similar about the apex (hopper: ``R`` and ``x_c`` proportional
        to ``r``); False for the silo's vertical translates."""
        return self.kind == HOPPER

    # ---- positions -------------------------------------------------------------------
    def scale(self, r):
        r"""Horizontal distance of the wall contact of arc ``r`` from the axis, ``L = z_w(r)``.

        .. math:: L = b \ \text{(silo)}, \qquad L = r \sin\alpha \ \text{(hopper)}

        (docs/theory.md section 3.3).

        Parameters
        ----------
        r : float or array_like
            Arc label: height of the wall contact above the base (silo) or its distance from
            the apex along the wall (hopper). [m]

        Returns
        -------
        numpy.ndarray
            ``L``, of the shape of ``r``. [m]

        Examples
        --------
        >>> fam = centred_family("hopper", alpha_rad=np.pi / 6, beta_rad=0.3, state="passive")
        >>> fam.scale([1.0, 2.0]).round(12).tolist()
        [0.5, 1.0]
        """
        if self.kind == SILO:
            return np.full_like(np.asarray(r, dtype=float), self.half_width_m)
        return np.asarray(r, dtype=float) * math.sin(self.alpha)

    def wall_height(self, r):
        r"""Height ``x_w`` of the wall contact of arc ``r`` above the base (silo) or apex (hopper).

        .. math:: x_w = r \ \text{(silo)}, \qquad x_w = r \cos\alpha \ \text{(hopper)}

        (docs/theory.md section 3.3).

        Parameters
        ----------
        r : float or array_like
            Arc label (see :meth:`scale`). [m]

        Returns
        -------
        numpy.ndarray
            ``x_w``, of the shape of ``r`` (a copy). [m]

        Examples
        --------
        >>> fam = centred_family("hopper", alpha_rad=np.pi / 3, beta_rad=0.3, state="passive")
        >>> round(float(fam.wall_height(2.0)), 12)
        1.0
        """
        r = np.asarray(r, dtype=float)
        return r.copy() if self.kind == SILO else r * math.cos(self.alpha)

    def points(self, r, eta, out=None):
        r"""Cartesian position ``(z, x)`` of the point ``eta`` of arc ``r``.

        .. math:: z = L\,q(\eta), \qquad x = x_w + s L\,c(\eta)

        with ``q`` and ``c`` the bounded ratios of the class docstring, ``L`` from
        :meth:`scale` and ``x_w`` from :meth:`wall_height` (docs/theory.md sections 3.1, 3.3).

        Parameters
        ----------
        r : float or array_like
            Arc label(s), shape ``(n,)`` or scalar (see :meth:`scale`). [m]
        eta : float or array_like
            Normalised position along the arc, :math:`\eta = \theta/\theta_w` in [0, 1]:
            0 on the axis, 1 at the wall. [-]
        out : tuple of two ndarray, optional
            Arrays of the shape of the result to write ``z`` and ``x`` into. [m]

        Returns
        -------
        z, x : numpy.ndarray
            Horizontal distance from the axis and height above the base (silo) or apex
            (hopper), shape ``(n, k)`` for ``r`` of shape ``(n,)`` and ``eta`` of shape
            ``(k,)``, the shape of ``eta`` for a scalar ``r`` (``out`` if given). [m]

        Examples
        --------
        >>> fam = centred_family("hopper", alpha_rad=np.pi / 6, beta_rad=0.3, state="passive")
        >>> z, x = fam.points(np.array([1.0, 2.0]), [0.0, 1.0])
        >>> z.shape, [round(float(v), 6) for v in x[1]]
        ((2, 2), [2.168823, 1.732051])
        """
        z, x = (None, None) if out is None else out
        z = self._z(r, eta, z)
        r = np.asarray(r, dtype=float)[..., None] if np.ndim(r) else float(r)
        x = np.multiply(self.s * self.scale(r), _cos_ratio(eta, self.theta_w), out=x)
        return z, np.add(self.wall_height(r), x, out=None if out is None else x)

    def _z(self, r, eta, out=None):
        """``z`` of :meth:`points` alone."""
        r = np.asarray(r, dtype=float)[..., None] if np.ndim(r) else float(r)
        return np.multiply(self.scale(r), _sin_ratio(eta, self.theta_w), out=out)

    def theta(self, eta):
        r"""Angle of the arc normal to the vertical at the point ``eta``.

        .. math:: \theta = \eta\,\theta_w

        (docs/theory.md section 3.3).

        Parameters
        ----------
        eta : float or array_like
            Normalised position along the arc, in [0, 1] (0 on the axis, 1 at the wall). [-]

        Returns
        -------
        numpy.ndarray
            :math:`\theta`, of the shape of ``eta``. [rad]
        """
        return np.asarray(eta, dtype=float) * self.theta_w

    # ---- derivatives along the theta-lines and along the arcs ---------------------------
    def r_derivatives(self, eta):
        r"""``(dz/dr, dx/dr)`` at fixed ``eta``: the direction of the straight theta-lines.

        .. math::

            (z_r, x_r) = (0, 1) \ \text{(silo)}, \qquad
            (z_r, x_r) = (\sin\alpha\, q, \ \cos\alpha + s \sin\alpha\, c) \
            \text{(hopper)}

        Independent of ``r``: the silo's arcs are translates, the hopper's similar about the
        apex (docs/theory.md section 3.3).

        Parameters
        ----------
        eta : float or array_like
            Normalised position along the arc, in [0, 1]. [-]

        Returns
        -------
        z_r, x_r : numpy.ndarray
            The derivatives, of the shape of ``eta``. [-]

        Examples
        --------
        >>> fam = centred_family("hopper", alpha_rad=np.pi / 6, beta_rad=0.3, state="passive")
        >>> [round(float(v), 6) for v in np.ravel(fam.r_derivatives([1.0]))]  # along the wall
        [0.5, 0.866025]
        """
        q = _sin_ratio(eta, self.theta_w)
        if self.kind == SILO:
            return np.zeros_like(q), np.ones_like(q)
        sa, ca = math.sin(self.alpha), math.cos(self.alpha)
        return sa * q, ca + self.s * sa * _cos_ratio(eta, self.theta_w)

    def eta_derivatives(self, r, eta):
        r"""``(dz/deta, dx/deta)`` along arc ``r``.

        .. math::

            z_\eta = L \frac{\theta_w}{\sin\theta_w} \cos\theta, \qquad
            x_\eta = -s L\, \theta_w\, q(\eta)

        (:math:`\theta_w/\sin\theta_w = 1` at :math:`\theta_w = 0`; docs/theory.md section 3.3).

        Parameters
        ----------
        r : float or array_like
            Arc label(s), shape ``(n,)`` or scalar (see :meth:`scale`). [m]
        eta : float or array_like
            Normalised position along the arc, in [0, 1]. [-]

        Returns
        -------
        z_eta, x_eta : numpy.ndarray
            The derivatives, shaped as in :meth:`points`. [m]
        """
        r = np.asarray(r, dtype=float)[..., None] if np.ndim(r) else float(r)
        L = self.scale(r)
        q = _sin_ratio(eta, self.theta_w)
        k = _theta_over_sin(self.theta_w)
        z_eta = L * k * np.cos(self.theta(eta))
        return z_eta, -self.s * L * self.theta_w * q

    # ---- coefficients of the conservation law --------------------------------------------
    def flux_coefficient_2d(self, eta, k_ratio: float):
        r"""Side-flux coefficient of plane strain, per unit ``r`` and unit ``sigma_R'``.

        .. math:: \hat b = -\left(s\, h \sin\theta\, k + m \cos\theta\right),\quad
            h = \cos\theta\, x_r + s \sin\theta\, z_r,\quad m = \cos\theta\, z_r - s \sin\theta\,
            x_r

        The vertical force that crosses a theta-line per unit ``r`` is ``w b_hat sigma_R'``
        (docs/theory.md eq. 4.6); ``h`` is the normal distance between neighbouring arcs per unit
        ``r``.

        Parameters
        ----------
        eta : float or array_like
            Normalised position along the arc, in [0, 1]. [-]
        k_ratio : float
            ``k = sigma_theta'/sigma_R'``: the material ratio ``J`` in the passive state,
            ``1/J`` in the active one. [-]

        Returns
        -------
        numpy.ndarray
            :math:`\hat b`, of the shape of ``eta``; 0 on the axis. [-]

        Notes
        -----
        For a silo it reduces to :math:`\hat b = s \sin\theta\cos\theta\,(1 - k)`, negative
        inside the arc in both states: information moves from the crown to the wall going down
        (docs/theory.md section 4.4).

        Examples
        --------
        >>> fam = centred_family("silo", alpha_rad=0.0, beta_rad=0.3, state="passive",
        ...                      half_width_m=1.5)
        >>> round(float(fam.flux_coefficient_2d(1.0, 2.5)), 6)   # = sin(0.3) cos(0.3) (1 - 2.5)
        -0.423482

        References
        ----------
        .. [1] docs/theory.md, sections 4.3 and 5.2.
        """
        th = self.theta(eta)
        st, ct = np.sin(th), np.cos(th)
        z_r, x_r = self.r_derivatives(eta)
        h = ct * x_r + self.s * st * z_r
        m = ct * z_r - self.s * st * x_r
        return -(self.s * h * st * k_ratio + m * ct)

    def flux_coefficient(self, r, eta, k_ratio: float):
        r"""Side-flux coefficient of the conservation law, ``B / sigma_R' = w b_hat``.

        .. math:: B/\sigma_R' = w\,\hat b, \qquad w = 1 \ \text{(plane strain)}, \quad
            w = z \ \text{(axisymmetric)}

        with :math:`\hat b` from :meth:`flux_coefficient_2d` (docs/theory.md eq. 4.6, section 5.2).

        Parameters
        ----------
        r : float or array_like
            Arc label(s), shape ``(n,)`` or scalar (see :meth:`scale`). [m]
        eta : float or array_like
            Normalised position along the arc, in [0, 1]. [-]
        k_ratio : float
            ``k = sigma_theta'/sigma_R'`` (``J`` passive, ``1/J`` active). [-]

        Returns
        -------
        numpy.ndarray
            ``w b_hat``, shaped as in :meth:`points`. [-] in 2D, [m] in 3D (per radian of
            azimuth).
        """
        z, b2 = self._z(r, eta), self.flux_coefficient_2d(eta, k_ratio)
        return (z if self.axisymmetric else np.ones_like(z)) * b2

    def projected_area(self, r, eta_faces):
        r"""Horizontal projection of each cell of arc ``r`` between faces ``eta_faces``.

        .. math:: A_j = z_{j+1} - z_j \ \text{(2D)}, \qquad
            A_j = (z_{j+1}^2 - z_j^2)/2 \ \text{(3D)}

        Multiplied by the cell's ``sigma_R'`` it is the vertical force that the cell carries
        across the arc (docs/theory.md section 5.2).

        Parameters
        ----------
        r : float or array_like
            Arc label(s), shape ``(n,)`` or scalar (see :meth:`scale`). [m]
        eta_faces : array_like
            Cell faces in ``eta``, increasing from 0 (axis) to 1 (wall), shape ``(N + 1,)``. [-]

        Returns
        -------
        numpy.ndarray
            ``A``, shape ``(n, N)`` (or ``(N,)`` for a scalar ``r``). [m per m depth] in 2D,
            [m2 per radian of azimuth] in 3D.

        Examples
        --------
        >>> fam = centred_family("silo", alpha_rad=0.0, beta_rad=0.3, state="passive",
        ...                      half_width_m=1.5)
        >>> round(float(fam.projected_area(2.0, np.linspace(0.0, 1.0, 5)).sum()), 12)   # = b
        1.5
        """
        z = self._z(r, eta_faces)
        return np.diff(np.multiply(0.5 * z, z, out=z) if self.axisymmetric else z, axis=-1)

    def _unit_fan(self, eta_faces):
        """Area and first moment of the fan cells from the apex to the arc ``r = 1`` (hopper)."""
        z, x = self.points(1.0, eta_faces)
        za, xa, zb, xb = z[:-1], x[:-1], z[1:], x[1:]
        tri = 0.5 * (xa * zb - za * xb)
        tri_moment = tri * (za + zb) / 3.0
        dth = np.diff(self.theta(eta_faces))
        chord = np.hypot(zb - za, xb - xa)
        th_mid = self.theta(0.5 * (eta_faces[:-1] + eta_faces[1:]))
        seg, seg_moment = segment_area_and_moment(chord * chord, dth, 0.5 * (za + zb),
                                                  np.sin(th_mid), chord)
        return tri + self.s * seg, tri_moment + self.s * seg_moment

    def cell_volume(self, r_lo, r_hi, eta_faces):
        r"""Exact area (2D) or volume per radian (3D) of the cells between two arcs.

        .. math::

            V_j = A_j (r_{hi} - r_{lo}) \ \text{(silo)}, \qquad
            V_j = a_j (r_{hi}^2 - r_{lo}^2) \ \text{(2D hopper)}, \qquad
            V_j = m_j (r_{hi}^3 - r_{lo}^3) \ \text{(3D hopper)}

        Silo: arcs are vertical translates, so the cell is its projection ``A_j`` times the
        height. Hopper: cells are differences of similar fan cells from the apex to the arc
        ``r = 1`` (triangle plus ``s`` times a circular segment), of area ``a_j`` and first
        moment ``m_j`` (:func:`segment_area_and_moment`).

        Parameters
        ----------
        r_lo, r_hi : float or array_like
            Labels of the lower and upper arcs, of one shape ``(n,)``. [m]
        eta_faces : array_like
            Cell faces in ``eta``, increasing from 0 to 1, shape ``(N + 1,)``. [-]

        Returns
        -------
        numpy.ndarray
            ``V``, shape ``(n, N)`` (``(1, N)`` for scalar labels). [m2 per m depth] in 2D,
            [m3 per radian of azimuth] in 3D.

        Examples
        --------
        >>> fam = centred_family("silo", alpha_rad=0.0, beta_rad=0.3, state="passive",
        ...                      half_width_m=1.5)
        >>> round(float(fam.cell_volume(1.0, 2.0, [0.0, 0.5, 1.0]).sum()), 12)   # b x 1 m
        1.5

        References
        ----------
        .. [1] docs/theory.md, section 5.2 (tested against a 4000-point polygon).
        """
        r_lo = np.asarray(r_lo, dtype=float)[..., None]
        r_hi = np.asarray(r_hi, dtype=float)[..., None]
        if self.kind == SILO:
            return self.projected_area(1.0, eta_faces) * (r_hi - r_lo)
        area, moment = _FANS(self, np.asarray(eta_faces, dtype=float).tobytes())   # read only
        if self.axisymmetric:
            return moment * (r_hi ** 3 - r_lo ** 3)
        return area * (r_hi ** 2 - r_lo ** 2)

    def wall_support_direction(self):
        r"""``(sin alpha, cos alpha)``: vertical components of the wall's inward normal and of
        its up-slope tangent.

        .. math:: -B_{wall} = w \left(\sin\alpha\,\sigma_w' + \cos\alpha\,\tau_w\right)

        is the vertical support of the wall per unit wall length (docs/theory.md section 4.4).

        Returns
        -------
        tuple of float
            ``(sin alpha, cos alpha)``; ``(0, 1)`` for a silo. [-]
        """
        return math.sin(self.alpha), math.cos(self.alpha)


def centred_family(kind: str, *, alpha_rad: float, beta_rad: float, state: str,
                   half_width_m: float = 0.0, axisymmetric: bool = False) -> CentredFamily:
    r"""Build the centred arc family of a silo (``alpha = 0``) or a hopper for a flow state.

    Parameters
    ----------
    kind : {"silo", "hopper"}
        The vessel section.
    alpha_rad : float
        Hopper half-angle :math:`\alpha` from the vertical; pass 0 for a silo (it enters the
        turning angle). [rad]
    beta_rad : float
        Wall contact angle of the state. [rad]
    state : {"passive", "active"}
        Flow state.
    half_width_m : float
        Silo half-width or radius ``b`` (silo only). [m]
    axisymmetric : bool
        3D (True) or plane strain (False).

    Returns
    -------
    CentredFamily
        ``s = +1`` and ``theta_w = psi`` for ``psi >= 0``, ``s = -1`` and ``theta_w = -psi``
        otherwise (:func:`turning_angle`); ``alpha = alpha_rad``.

    Examples
    --------
    >>> fam = centred_family("silo", alpha_rad=0.0, beta_rad=0.3, state="active",
    ...                      half_width_m=1.5)
    >>> fam.s, fam.theta_w                    # a silo's active arcs are concave upward
    (-1, 0.3)

    References
    ----------
    .. [1] docs/theory.md, sections 3.1 and 3.2.
    """
    psi = turning_angle(alpha_rad, beta_rad, state)
    return CentredFamily(kind=kind, s=1 if psi >= 0.0 else -1, theta_w=abs(psi),
                         half_width_m=half_width_m, alpha=alpha_rad, axisymmetric=axisymmetric)
