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
* DOP853 (explicit Runge-Kutta of order 8, adaptive; scipy's method) on all characteristics
  of a piece at once, each with its own step size and error norm, in a normalised variable
  ``tau in [0, 1]``; a piece end restarts it because the t-derivatives of the family jump
  there;
* above an insert's apex, the plain cone's spectral solution (:class:`ConeTop`);
* smooth regions (pieces, and the two sides of a rat hole's corner characteristic), halved
  until their wall and inner-end stresses, traced at Chebyshev points in ``t`` (or in
  ``ln(t - t_s)`` towards a similarity point) and interpolated, agree at two resolutions;
* the field: traced on a tensor grid of points per region and interpolated to the cells.
"""
from __future__ import annotations

import math

import numpy as np

from ..annular_arcs import LINE, PENCIL
from ..geometry import HOPPER, centred_family
from ..params import resolutions
from .chebyshev import barycentric, barycentric_rows, interpolate_even, second_kind, unit_first_kind
from .spectral import solve_nodes
from .tracing import RTOL, ArcTable, Corner, Tracer, _is_axis, rates

__all__ = ["solve_characteristics", "field_values", "regions", "Region", "Nodes", "ArcTable",
           "ConeTop", "Corner", "Tracer", "rates", "RTOL"]

DEFAULT_NODES = 40   # Chebyshev points per smooth interval (checked against 60: docs/numerics.md)
SPLIT_TOL = 1e-8  # a region whose n-point wall interpolant misses its finer one by more is halved
MAX_SPLITS = 6       # at most 6 halvings (1/64 of a region)
FIELD_NODES = (32, 32)  # field: at most 32 (t) x 32 (eta) points per region (its own estimate)
APEX_FIELD_NODES = (22, 32)  # a pencil's field on its graded map (Region.var, Region.field_map)
APEX_GRADE = (0.1, 0.3, 3.0)  # that map's (w, eps0, c) (docs/theory-insert.md I-11); None: plain
ODE_ERROR_FACTOR = 2.0  # integration error <= 2 RTOL of the largest wall stress (measured 1.7)
AXIS_ETA = 1e-7      # inner end of an axis piece (z = 0 is singular; sigma is even in z: O(eta^2))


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
        rows = t[self.rows]
        self._n_rows = rows.size
        # the piece's lowest arc, unless the grid ends on it (a piece end is on the grid): a
        # repeated label would break the equal steps of the plain cone's own (geometric) grid,
        # which the spectral march takes with one matrix exponential and its powers
        labels = (rows if rows.size and rows[-1] == axis.t_lo
                  else np.concatenate([rows, [axis.t_lo]])) - axis.shift
        sc = dataclasses.replace(scene, case="cone3d", family=cone, r=labels)
        self._interp, self.fine = interpolate_even, None
        while True:   # more modes until the two resolutions agree (steep cones need them)
            self.m1, self.m2 = m, m + max(4, m // 2)   # the coarser: the last round's finer
            self.coarse = solve_nodes(sc, self.m1) if self.fine is None else self.fine
            self.fine = solve_nodes(sc, self.m2)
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
        return self._interp(nodes[:self._n_rows], m, np.asarray(eta, dtype=float))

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


class Region:
    """Labels ``[lo, hi]`` of piece ``j`` and arc positions ``eta_lo(t) <= eta <= eta_hi(t)`` on
    which the stress is smooth, all traced to one source (``from_top``: the top arc, else the
    inflow inner end)."""

    def __init__(self, j, lo, hi, from_top, eta_lo=None, eta_hi=None, t_sing=None, apex=None):
        self.j, self.lo, self.hi, self.from_top = j, lo, hi, from_top
        self.t_sing = t_sing
        self.apex = apex   # (t_a, L): an insert apex at the top of the region's piece, its length
        self.graded = apex is not None and APEX_GRADE is not None   # field: Region.field_map
        self._args = (eta_lo, eta_hi, t_sing, apex)
        self.eta_lo = eta_lo or (lambda t: np.zeros_like(t))
        self.eta_hi = eta_hi or (lambda t: np.ones_like(t))
        self.wall = eta_hi is None
        self.inner = eta_lo is None

    def var(self, t, field=False):
        """Interpolation variable: ``t``, or ``ln(t - t_sing)`` towards a singular label (the
        outlet edge of a rat hole, about which its arcs are similar: power laws there); with
        ``field`` in a pencil (``graded``) ``-asinh((t_a - t) / (w L))``, its Chebyshev points
        clustered towards the insert apex ``t_a`` (``L`` the piece's length; :data:`APEX_GRADE`).

        Parameters
        ----------
        t : float or array_like
            March labels. [m]
        field : bool, optional
            The field's variable (default False: the wall's and inner end's).

        Returns
        -------
        numpy.ndarray
            ``t`` [m], ``ln(t - t_sing)`` [ln m] or the asinh [-].
        """
        t = np.asarray(t, dtype=float)
        if field and self.graded:
            return -np.arcsinh((self.apex[0] - t) / (APEX_GRADE[0] * self.apex[1]))
        return t if self.t_sing is None else np.log(np.maximum(t - self.t_sing, 1e-300))

    def nodes(self, n, field=False):
        """``n`` Chebyshev points (second kind) of the interval in :meth:`var`: labels, their
        variable values and barycentric weights.

        Parameters
        ----------
        n : int
            Number of points. [-]
        field : bool, optional
            In the field's variable (default False).

        Returns
        -------
        t, x, w : numpy.ndarray
            Labels [m], variable values (as :meth:`var`) and barycentric weights [-].
        """
        x, w = second_kind(n, float(self.var(self.lo, field)), float(self.var(self.hi, field)))
        t = self.label(x, field)
        t[0], t[-1] = self.lo, self.hi
        return t, x, w

    def label(self, x, field=False):
        """The label of the variable value ``x`` (inverse of :meth:`var`).

        Parameters
        ----------
        x : float or array_like
            Variable values (as :meth:`var`).
        field : bool, optional
            ``x`` in the field's variable (default False).

        Returns
        -------
        numpy.ndarray
            March labels. [m]
        """
        x = np.asarray(x, dtype=float)
        if field and self.graded:
            return self.apex[0] + APEX_GRADE[0] * self.apex[1] * np.sinh(x)
        return x if self.t_sing is None else self.t_sing + np.exp(x)

    def field_map(self, t, u, inverse=False):
        """Arc positions of the field's variable ``u`` in [0, 1] across the arcs ``t``:
        ``eta = eta_lo + s (eta_hi - eta_lo)``, ``s = u``, or in a pencil (``graded``)
        ``s = eps sinh(u asinh(1 / eps))``, ``eps = eps0 + c (t_a - t) / L``: Gauss points in
        ``u`` cluster at the insert surface, the more the nearer the apex, where the stress is
        nearly a function of ``eta / (t_a - t)`` (:data:`APEX_GRADE`).

        Parameters
        ----------
        t : array_like
            March labels, one per point. [m]
        u : array_like
            ``u`` (``inverse``: ``s``), broadcast to ``t``. [-]
        inverse : bool, optional
            From the scaled positions ``s`` to ``u`` (default False: ``u`` to ``eta``).

        Returns
        -------
        numpy.ndarray
            Arc positions ``eta`` (``inverse``: ``u``). [-]
        """
        t, u = np.asarray(t, dtype=float), np.asarray(u, dtype=float)
        if self.graded:
            eps = APEX_GRADE[1] + APEX_GRADE[2] * (self.apex[0] - t) / self.apex[1]
            a = np.arcsinh(1.0 / eps)
            u = np.arcsinh(u / eps) / a if inverse else eps * np.sinh(u * a)
        lo, hi = (0.0, 1.0) if inverse else self.bounds(t)
        return lo + u * (hi - lo)

    def split(self):
        """The two halves (in :meth:`var`)."""
        mid = 0.5 * (float(self.var(self.lo)) + float(self.var(self.hi)))
        mid = mid if self.t_sing is None else self.t_sing + math.exp(mid)
        return [Region(self.j, self.lo, mid, self.from_top, *self._args),
                Region(self.j, mid, self.hi, self.from_top, *self._args)]

    def bounds(self, t):
        """``eta_lo(t), eta_hi(t)`` (on the distinct labels only: a field repeats each arc's label
        once per cell, and the corner characteristic's inverse costs a Newton-Raphson solve).

        Parameters
        ----------
        t : array_like
            March labels, clipped to ``[lo, hi]``. [m]

        Returns
        -------
        eta_lo, eta_hi : numpy.ndarray
            Arc positions bounding the region at ``t``. [-]
        """
        u, inv = np.unique(
            np.clip(np.asarray(t, dtype=float), self.lo, self.hi), return_inverse=True
        )
        return self.eta_lo(u)[inv], self.eta_hi(u)[inv]

    def contains(self, t, eta):
        """Whether the points ``(t, eta)`` lie in the region (within round-off).

        Parameters
        ----------
        t : array_like
            March labels. [m]
        eta : array_like
            Arc positions, 0 at the inner end, 1 at the wall. [-]

        Returns
        -------
        numpy.ndarray of bool
            One per point.
        """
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
    ``ln(t - t_X)``. None otherwise (far away, the plain label resolves the piece better).

    Parameters
    ----------
    fam : psarc.annular.AnnularFamily
        The arc family (its half-angle ``alpha`` [rad]).
    piece : inner-boundary piece of ``fam``
        Its ``origin`` [m], ``direction`` [-], ``shift``, ``t_lo``, ``t_hi`` [m].
    near : float, optional
        Largest gap below the piece, as a fraction of its length (default 0.1). [-]

    Returns
    -------
    float or None
        The march label ``t_X`` of the similarity point [m], or None.
    """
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
    free surface left of the characteristic, from the top arc right of it).

    Parameters
    ----------
    tracer : psarc.solvers.tracing.Tracer
        The tracer of the family (its ``t_sing`` is set here).
    inner_sigma : float or None
        Stress prescribed on the inner surface (a rat hole's free surface, ``T / k``) [Pa], or
        None (an insert).

    Returns
    -------
    list of Region
    """
    fam = tracer.fam
    if inner_sigma is None:
        out = []
        for j, p in enumerate(fam.pieces):
            ts = similarity_label(fam, p)
            if ts is not None:
                tracer.t_sing[j] = ts
            apex = (p.t_hi, p.t_hi - p.t_lo) if p.kind == PENCIL else None
            out.append(Region(j, p.t_lo, p.t_hi, True, t_sing=ts, apex=apex))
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
        """Add a node set; its index in :attr:`values` after :meth:`trace`.

        Parameters
        ----------
        t : array_like
            March labels. [m]
        eta : array_like
            Arc positions, broadcast to ``t``. [-]
        from_top : bool
            Trace to the top arc (else to the inner inflow surface).

        Returns
        -------
        int
            Index of the node set.
        """
        t = np.asarray(t, dtype=float).ravel()
        self.t.append(t)
        self.eta.append(np.broadcast_to(np.asarray(eta, dtype=float), t.shape).ravel())
        self.top.append(np.full(t.size, bool(from_top)))
        self.sizes.append(t.size)
        return len(self.sizes) - 1

    def trace(self, tracer, inner_sigma):
        """Trace every node in one batch; sets ``values`` (one array a node set, [Pa]).

        Parameters
        ----------
        tracer : psarc.solvers.tracing.Tracer
            The tracer of the family.
        inner_sigma : float or None
            Stress prescribed on the inner surface [Pa], or None.
        """
        # each distinct point once (node sets share points: region ends, the two resolutions'
        # end points, a piece's top arc and the next piece's bottom arc)
        t, eta, top = (np.concatenate(v) for v in (self.t, self.eta, self.top))
        first, inv = _distinct(t, eta, top)
        vals = tracer.stress(t[first], eta[first], inner_sigma, from_top=top[first])[inv]
        self.values = np.split(vals, np.cumsum(self.sizes)[:-1])


def _distinct(*keys):
    """Indices of the distinct points of the arrays ``keys`` (one point per position), in the
    lexicographic order of the keys (that of ``numpy.unique(..., axis=1)``, by a lexsort), and
    the index of every point's distinct one."""
    order = np.lexsort(keys[::-1])
    new = np.zeros(order.size, dtype=bool)
    new[:1] = True
    for key in keys:
        k = key[order]
        new[1:] |= k[1:] != k[:-1]
    inv = np.empty(order.size, dtype=np.intp)
    inv[order] = np.cumsum(new) - 1
    return order[new], inv


def _inner_eta(tracer, j):
    return AXIS_ETA if _is_axis(tracer.fam.pieces[j]) else 0.0


def solve_characteristics(scene, n_modes: int | None = None, inner_sigma=None, eta_out=None,
                          field: bool = True, n_field=None):
    """Stresses of an annular scene by the method of characteristics, at two resolutions.

    Parameters
    ----------
    scene : psarc.scene.Scene
        An ``insert3d`` or ``rathole3d`` scene.
    n_modes : int, optional
        Chebyshev points in ``t`` per smooth region for the wall and inner-end stresses
        (default 40); the wall is also traced with ``n + max(4, n // 2)`` points and the finer
        solution returned, their difference being the error estimate.
    inner_sigma : float, optional
        Prescribed effective radial stress on an inflow inner end (rat hole, ``T/k``). [Pa]
    eta_out : array, optional
        Arc positions of the field (default: the cell centres).
    field : bool
        Also the field at ``(scene.r, eta_out)``: traced on a tensor grid of every region
        (Chebyshev points in :meth:`Region.var`, Gauss points in the variable of
        :meth:`Region.field_map`: graded towards the apex in a pencil), interpolated.
    n_field : int or (int, int), optional
        Points of the field's tensor grid in each region, per direction or as ``(in t, in
        eta)`` (default :data:`FIELD_NODES`, a pencil's graded grid :data:`APEX_FIELD_NODES`,
        each at most ``n_modes``). [-]

    Returns
    -------
    dict with ``wall``, ``axis`` (inner end), ``sigma`` (field, or None), ``n_modes`` (points of
    the returned solution), ``error_estimate`` (largest difference of the wall and inner-end
    stresses between the two resolutions, relative to the largest wall stress, and at least
    ``2 RTOL``, the integration error, which the two resolutions share),
    ``local_error_estimate`` (the same difference at each label relative to that label's own
    stress, or the scene's stress scale where it is smaller), ``field_error_estimate`` (the
    field interpolant against characteristics traced midway between its nodes, on both diagonals of
    each region, within the range of ``eta_out``: where it errs most; relative to the largest
    wall stress), ``n_evals``, ``n_regions`` (smooth regions after the adaptive halving) and
    ``inner_regions``: ``(region, coarse, fine)`` per region with traced inner-end stresses
    (no prescribed ``inner_sigma``), lowest labels first, ``coarse``/``fine`` the ``(x, w,
    values)`` of its Chebyshev interpolants in :meth:`Region.var` at the two resolutions (the
    insert loads integrate them, :func:`psarc.loads.insert_forces_accurate`).
    """
    n1, n2 = resolutions(n_modes, DEFAULT_NODES)
    nf = n_field if n_field is not None else (lambda reg: tuple(   # each region its own
        min(n1, c) for c in (APEX_FIELD_NODES if reg.graded else FIELD_NODES)))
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
            scale = max(
                [float(np.max(np.abs(e["wall2"][2]))) for e in entries if "wall2" in e] + [1e-300]
            )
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
    # error, hence a floor of 2 rtol, above it (tests/test_characteristics_dop853.py)
    err = max(err, ODE_ERROR_FACTOR * tracer.rtol)
    # local: each end stress against itself (floor: the scene's own stress scale), where the
    # field spans decades and the largest wall stress would hide an error near the top
    local = max(float(np.max(np.abs(v - c) / np.maximum(np.abs(v), tracer.stress_scale)))
                for v, c in ((wall, coarse), (axis, axis_coarse)))
    n_regions = len(plan)
    sigma, field_err = None, None
    if field:
        sigma = field_values(plan, labels, eta_out, grid=True)
        if cone is not None:
            sigma[cone.rows] = cone.at_rows(eta_out)
        # the interpolant against characteristics traced midway between its nodes
        field_err = max(max(_probe_error(e) for e in plan) / scale, ODE_ERROR_FACTOR * tracer.rtol)
    inner_regions = sorted(((e["reg"], e["inner1"], e["inner"]) for e in plan if "inner" in e),
                           key=lambda item: item[0].lo)
    return {"wall": wall, "axis": axis, "sigma": sigma, "n_modes": n2, "error_estimate": err,
            "local_error_estimate": local, "field_error_estimate": field_err,
            "n_evals": tracer.n_evals, "n_regions": n_regions, "inner_regions": inner_regions}


def _probe_error(entry):
    """Largest difference between the field interpolant and the traced probes of a region. [Pa]"""
    if "probe" not in entry:
        return 0.0
    tp, ep, vals = entry["probe"]
    return float(np.max(np.abs(field_values([entry], tp, ep) - vals), initial=0.0))


def _trace_regions(tracer, regs, n1, n2, nf, inner_sigma, eta_range=(0.0, 1.0)):
    """Trace, in one batch, the wall nodes (``n1`` and ``n2`` Chebyshev points), the inner-end
    nodes (``n2``) and the field nodes (``nf`` x ``nf``, the pair ``nf`` or ``nf(region)``,
    none if 0) of the regions; returns one entry per region with the interpolation data and
    the traced values."""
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
            nt, ne = nf(reg) if callable(nf) else (nf, nf) if np.ndim(nf) == 0 else nf
            t, x, w = reg.nodes(nt, field=True)
            xi, wi = unit_first_kind(ne)
            tt = np.repeat(t, ne)
            entry["field"] = (x, w, xi, wi,
                              nodes.add(tt, reg.field_map(tt, np.tile(xi, nt)), reg.from_top))
            # probes midway between nodes (where interpolation errs most), on both diagonals
            tm = reg.label(0.5 * (x[1:] + x[:-1]), field=True)
            sm = 0.5 * (xi[1:] + xi[:-1])
            sm = sm[np.round(np.linspace(0, sm.size - 1, tm.size)).astype(int)]
            tp, sp = np.concatenate([tm, tm]), np.concatenate([sm, sm[::-1]])
            ep = reg.field_map(tp, sp)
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


def field_values(plan, t, eta, grid: bool = False):
    """The field interpolant (Chebyshev in ``t``, then in the region's scaled ``eta``) at the
    points ``(t, eta)``, or on the tensor grid of the labels ``t`` and positions ``eta``.

    Parameters
    ----------
    plan : list of dict
        The traced regions (each ``reg`` and, if it has one, its ``field`` nodes and values).
    t : array_like
        March labels of the points (with ``grid``: of the grid's arcs, distinct). [m]
    eta : array_like
        Arc positions of the points (with ``grid``: the positions on every arc). [-]
    grid : bool, optional
        ``t`` and ``eta`` are the axes of a tensor grid (the field at the cells): the result
        has shape ``(t.size, eta.size)``, and on a region spanning whole arcs the positions
        are interpolated once for all its arcs (one matrix product). Default False.

    Returns
    -------
    numpy.ndarray
        The stress ``sigma`` at each point (NaN outside every region). [Pa]
    """
    t = np.asarray(t, dtype=float).ravel()
    eta = np.asarray(eta, dtype=float).ravel()
    if grid:   # the points of the grid, each arc's positions in turn
        positions, shape = eta, (t.size, eta.size)
        labels, inv = t, np.repeat(np.arange(t.size), eta.size)
        pos, eta = np.tile(np.arange(eta.size), t.size), np.tile(eta, t.size)
    else:
        # a field repeats each arc's label once per cell: the interpolation in t, and the
        # region's bounds (a Newton-Raphson solve at a corner characteristic), on the distinct
        # labels only
        labels, inv = np.unique(t, return_inverse=True)
    out = np.full(eta.size, np.nan)
    done = np.zeros(eta.size, dtype=bool)
    for entry in plan:
        reg = entry["reg"]
        if "field" not in entry:
            continue
        x, w, xi, wi, vals = entry["field"]
        tol = 1e-12 * max(1.0, abs(reg.hi))
        in_t = (labels >= reg.lo - tol) & (labels <= reg.hi + tol)
        if not np.any(in_t):
            continue
        ul = labels[in_t]
        lo_u, hi_u = reg.bounds(ul)
        index = np.full(labels.size, -1)
        index[in_t] = np.arange(ul.size)
        at = index[inv]                               # each point's distinct label, or -1
        cand = np.nonzero((at >= 0) & ~done)[0]
        at = at[cand]
        e = eta[cand]
        inside = (e >= lo_u[at] - 1e-12) & (e <= hi_u[at] + 1e-12)
        sel, at = cand[inside], at[inside]
        if sel.size == 0:
            continue
        V = vals.reshape(x.size, xi.size)
        Vt = barycentric(V.T, x, w, reg.var(ul, field=True)).T    # (n_labels, n_xi)
        if grid and reg.wall and reg.inner:   # whole arcs: the same positions on every arc
            on_arcs = (barycentric_rows(Vt, xi, wi, reg.field_map(ul[:, None], positions, True))
                       if reg.graded else barycentric(Vt, xi, wi, positions))  # (u = eta)
            out[sel] = on_arcs[at, pos[sel]]
            done[sel] = True
            continue
        width = np.maximum(hi_u - lo_u, 1e-300)
        s = reg.field_map(ul[at], (eta[sel] - lo_u[at]) / width[at], inverse=True)
        val = np.empty(sel.size)
        # a point on a node (within 1e-15) takes its value: its nearest node, found by bisection
        # (xi ascending), instead of a (points x nodes) comparison
        k = np.clip(np.searchsorted(xi, s), 1, xi.size - 1)
        near = np.where(s - xi[k - 1] < xi[k] - s, k - 1, k)
        on_node = np.abs(s - xi[near]) < 1e-15
        for a in range(0, sel.size, _FIELD_CHUNK):    # bounded temporaries: (chunk x n_xi)
            b = min(a + _FIELD_CHUNK, sel.size)
            c = np.subtract.outer(s[a:b], xi)
            hit = on_node[a:b]
            c[hit, near[a:b][hit]] = 1.0
            np.divide(wi, c, out=c)                    # the barycentric weights w_k / (s - x_k)
            rows = Vt[at[a:b]]
            num = np.sum(np.multiply(c, rows, out=rows), axis=1)
            v = num / np.sum(c, axis=1)
            v[hit] = Vt[at[a:b][hit], near[a:b][hit]]
            val[a:b] = v
        out[sel] = val
        done[sel] = True
    return out.reshape(shape) if grid else out


#: Points of :func:`field_values` interpolated across the arcs at a time.
_FIELD_CHUNK = 2048
