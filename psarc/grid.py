"""Arc grids and the stability of the explicit march: the one owner of both rules.

The explicit march (:mod:`psarc.solvers.march`) is stable while every Courant number is at
most 1 (docs/theory.md 5.6). The automatic grids aim at 0.9 (:data:`COURANT_TARGET`):
:func:`arc_grid` for the centred families (uniform silo steps, geometric or uniform hopper
steps), :func:`family_grid` for the annular families (steps equidistributing the Courant
number over each piece of the inner boundary). :func:`check_courant` refuses a given grid
above 1 and :func:`minimum_stable_n_arcs` says which ``n_arcs`` would do.
"""
from __future__ import annotations

import math

import numpy as np

from .geometry import SILO, CentredFamily
from .solvers.march import courant_numbers

#: Largest Courant number the automatic centred grids aim at.
COURANT_TARGET = 0.9


def _unit_courant(family: CentredFamily, eta_faces, k_ratio) -> float:
    """Largest Courant number per unit step (silo) or per unit relative step dr/r (hopper)."""
    A = family.projected_area(np.array([1.0]), eta_faces)[0]
    B = family.flux_coefficient(np.array([1.0]), eta_faces, k_ratio)[0]
    return float(np.max(courant_numbers(A, B, 1.0)))


#: Largest number of march steps and of grid cells (steps x cells) a scene may have: a stable
#: uniform grid towards a tiny outlet, or thousands of cells in a hopper, would otherwise ask
#: for more memory than the machine has (docs/numerics.md, stability study).
MAX_ARCS = 10**6
MAX_GRID_CELLS = 10**7
#: Most Chebyshev values of a high-accuracy solve (arcs x the finer resolution's points, both
#: sections of a vessel together): the nodes, their interpolation and the field tables stay
#: below a few GB (docs/robustness.md).
MAX_MODE_VALUES = 2 * 10**7
#: Bytes per grid cell of a solve with its field table (coefficient arrays, stresses, the
#: table's columns and pandas' copies; measured peak 172 bytes per cell for 10^7 cells,
#: docs/robustness.md): the budget below is what the largest accepted grid may use.
BYTES_PER_CELL = 300
MEMORY_BUDGET_GB = MAX_GRID_CELLS * BYTES_PER_CELL / 1e9

ADVICE = ("use spacing='geometric' for a hopper, fewer n_cells, a larger outlet_half_width_m or "
          "apex_cutoff, or a lower wall")


def check_cost(n_arcs: int, n_cells: int, n_values: int = 0, what: str = "the grid has",
               detail: str = "", advice: str | None = None) -> None:
    """The one cost check, before anything is allocated: a ValueError with advice unless the
    grid has at most :data:`MAX_ARCS` steps, :data:`MAX_GRID_CELLS` cells (every section of a
    vessel together; about :data:`MEMORY_BUDGET_GB` GB) and, for a high-accuracy solve, at
    most :data:`MAX_MODE_VALUES` Chebyshev values.

    Parameters
    ----------
    n_arcs : int
        March steps (all sections). [-]
    n_cells : int
        Cells across each arc. [-]
    n_values : int
        Arcs x Chebyshev points of the finer resolution (0: the explicit march). [-]
    what : str
        What is checked, with its verb, opening the message (``"the grid has"``).
    detail : str
        Said after the cell count (e.g. the spacing).
    advice : str, optional
        What to change, fitted to the grid (default :data:`ADVICE`).
    """
    cells = n_arcs * n_cells
    if n_arcs > MAX_ARCS or cells > MAX_GRID_CELLS:
        raise ValueError(
            f"{what} n_arcs={n_arcs} steps x n_cells={n_cells}{detail} = {cells} cells (about "
            f"{cells * BYTES_PER_CELL / 1e9:.3g} GB), above the limit of {MAX_ARCS} steps and "
            f"{MAX_GRID_CELLS} cells: {advice or ADVICE} (the limit keeps a solve within "
            f"{MEMORY_BUDGET_GB:g} GB)")
    if n_values > MAX_MODE_VALUES:
        raise ValueError(
            f"{what} {n_values} Chebyshev values (arcs x points of the finer resolution), "
            f"above the limit of {MAX_MODE_VALUES}: use a smaller n_modes or fewer arcs")


def arc_grid(family: CentredFamily, r_top: float, r_end: float, n_arcs, spacing: str,
             eta_faces, k_ratio) -> np.ndarray:
    """Arc labels from ``r_top`` down to ``r_end`` keeping the explicit march stable.

    With ``n_arcs=None`` the number of steps is chosen for a largest Courant number of 0.9.
    A grid of more than ``MAX_ARCS`` steps or ``MAX_GRID_CELLS`` cells is refused with a
    ValueError before anything is allocated (it would not fit in memory). A given ``n_arcs``
    is used as it is: the explicit march refuses it if it is unstable
    (:func:`psarc.solve.solve_explicit`); the accurate solver only reports on those arcs.

    Parameters
    ----------
    family : psarc.geometry.CentredFamily
        The arc family.
    r_top, r_end : float
        Labels of the first and the last arc. [m]
    n_arcs : int or None
        Number of steps; None for the automatic stable grid.
    spacing : {"geometric", "uniform"}
        Step rule of a hopper (a silo's steps are uniform).
    eta_faces : ndarray
        Cell faces across the arc, 0 to 1. [-]
    k_ratio : float
        ``sigma_theta' / sigma_R'``. [-]

    Returns
    -------
    ndarray, shape (n_arcs + 1,)
        Arc labels from ``r_top`` down to ``r_end``. [m]
    """
    def check_size(n):
        """Refuse ``n`` arcs (with this grid's advice) if the grid would cost too much."""
        what = ("the stable grid (largest Courant number 0.9) needs" if n_arcs is None
                else "the grid has")
        advice = ("" if n_arcs is None else "fewer n_arcs, ") + (
                  "fewer n_cells, a lower wall" if family.kind == "silo" else
                  ("spacing='geometric', " if spacing != "geometric" else "")
                  + "fewer n_cells, a larger outlet_half_width_m or apex_cutoff, a lower wall")
        check_cost(n, eta_faces.size - 1, what=what, detail=f" ({spacing} spacing)",
                   advice=f"use {advice}, or a given n_arcs with method='accurate' (no step limit)")

    probe = [r_top, 1.0] + ([r_end] if r_end > 0.0 else [])
    check_normal_cells(family, eta_faces, probe, [0.5 * (r_top + r_end)], [r_top], r_top, r_end)
    with np.errstate(all="ignore"):
        c = _unit_courant(family, eta_faces, k_ratio)
    if not math.isfinite(c):
        raise _abnormal_cells(family, r_top, r_end)
    if family.kind == SILO or spacing == "uniform":
        if family.kind == SILO:
            need = (r_top - r_end) * c / COURANT_TARGET
        else:
            # Courant number dr c / r is largest on the last step, whose upper arc is r_end + dr.
            if r_end <= 0.0:
                raise ValueError("spacing='uniform' needs an outlet (outlet_half_width_m > 0) or "
                                 "apex_cutoff > 0: the Courant number grows like 1/r at the apex")
            dr_max = COURANT_TARGET * r_end / max(c - COURANT_TARGET, 1e-300)
            need = (r_top - r_end) / dr_max
        n_auto = max(1, math.ceil(min(need, 1e18)))
        n = n_auto if n_arcs is None else n_arcs
        check_size(n)
        r = np.linspace(r_top, r_end, n + 1)
    else:
        ratio_total = r_end / r_top
        # For a very large Courant number per unit dr/r (hopper angle -> 0) the step ratio
        # 1 - 0.9/c rounds to 1 and log() would give 0: log1p there (the legacy programs'
        # LOG(1 - 0.9/c) is kept wherever it is accurate, so the grids stay identical).
        step = -COURANT_TARGET / c if c > COURANT_TARGET else 0.0
        log_q = math.log(1.0 + step) if step < -1e-8 else math.log1p(step)
        need = math.log(ratio_total) / log_q if c > COURANT_TARGET else 1.0
        n_auto = max(1, math.ceil(min(need, 1e18)))
        n = n_auto if n_arcs is None else n_arcs
        check_size(n)
        r = r_top * ratio_total ** (np.arange(n + 1) / n)
        r[-1] = r_end
    check_normal_cells(family, eta_faces, r[[0, -1]], r[[1, -1]], r[[0, -2]], r_top, r_end)
    return r


def check_normal_cells(family: CentredFamily, eta_faces, labels, r_lo, r_hi, r_top: float,
                       r_end: float) -> None:
    """The rule of normal cells: every cell area and volume of a grid is a normal double.

    A subnormal area (2D: ~ r) makes the march's ``F / A`` overflow. With the lengths inside
    their physical bounds (:data:`psarc.params.MIN_LENGTH`, :data:`psarc.params.MAX_LENGTH`)
    nothing overflows; a cell underflows only towards an apex cut off at a tiny fraction of the
    wall (3D volumes ~ r^3) or in a hopper of a vanishing wall angle ``theta_w`` (a hopper
    angle near 0 with a smooth wall).

    Parameters
    ----------
    family : psarc.geometry.CentredFamily
        The arc family.
    eta_faces : ndarray
        Cell faces across the arc, 0 to 1. [-]
    labels : array_like
        Arcs whose cell areas are checked. [m]
    r_lo, r_hi : array_like
        Lower and upper labels of the slices whose cell volumes are checked. [m]
    r_top, r_end : float
        Labels of the grid's first and last arc, named in the message. [m]

    Raises
    ------
    ValueError
        Naming the rule, the labels and the wall angle, with the inputs to change.
    """
    with np.errstate(all="ignore"):
        areas = family.projected_area(np.asarray(labels, dtype=float), eta_faces)
        volumes = family.cell_volume(np.asarray(r_lo, dtype=float),
                                     np.asarray(r_hi, dtype=float), eta_faces)
    tiny, huge = np.finfo(float).tiny, np.finfo(float).max
    if not (np.all((areas > tiny) & (areas < huge))
            and np.all((volumes > tiny) & (volumes < huge))):
        raise _abnormal_cells(family, r_top, r_end)


def _abnormal_cells(family: CentredFamily, r_top: float, r_end: float) -> ValueError:
    """The refusal of :func:`check_normal_cells`."""
    return ValueError(
        f"cell areas and volumes must be normal doubles (from {np.finfo(float).tiny:.3g}): the "
        f"cells between r = {r_top:.6g} m and r = {r_end:.6g} m (wall angle theta_w = "
        f"{math.degrees(family.theta_w):.3g} deg) underflow; use a larger apex_cutoff or alpha_deg")


def unit_courant(family, r, eta_faces, k_ratio):
    """Largest Courant number per unit step ``dr`` on the arcs ``r``. [1/m]

    Parameters
    ----------
    family : psarc.annular.AnnularFamily
        An annular arc family.
    r : array_like
        Arc labels. [m]
    eta_faces : ndarray
        Cell faces across the arc. [-]
    k_ratio : float
        ``sigma_theta' / sigma_R'``. [-]

    Returns
    -------
    ndarray
        The largest Courant number of each arc per metre of step. [1/m]
    """
    r = np.atleast_1d(np.asarray(r, dtype=float))
    A, B = family.coefficients(r, eta_faces, k_ratio)
    return np.max(courant_numbers(A, B, 1.0), axis=1)


MIN_PIECE_STEPS = 12  # fewest steps on a piece other than the axis (resolves short pieces)


def piece_grid(family, r_hi, r_lo, r_singular, eta_faces, k_ratio, n_steps=None,
               courant=0.8, n_samples=120):
    """Arc labels from ``r_hi`` down to ``r_lo`` with steps equidistributing the Courant number.

    ``int c(r) dr`` (``c`` from :func:`unit_courant`, sampled geometrically towards
    ``r_singular``, where ``c`` grows like ``1/(r - r_singular)``: :func:`courant_integral`) is
    split into ``n_steps`` equal parts, ``n_steps = ceil(integral / courant)`` by default
    (:func:`split_integral`).

    Parameters
    ----------
    family : psarc.annular.AnnularFamily
        An annular arc family.
    r_hi, r_lo : float
        Labels of the piece's upper and lower end. [m]
    r_singular : float
        Label where the Courant number per unit step grows without bound. [m]
    eta_faces : ndarray
        Cell faces across the arc. [-]
    k_ratio : float
        ``sigma_theta' / sigma_R'``. [-]
    n_steps : int, optional
        Number of steps; default from ``courant``.
    courant : float
        Target Courant number of each step. [-]
    n_samples : int
        Samples of the Courant number per unit step along the piece. [-]

    Returns
    -------
    labels : ndarray
        From ``r_hi`` to ``r_lo``. [m]
    integral : float
        ``int c(r) dr`` over the piece: the number of unit-Courant steps. [-]
    """
    samples, cum = courant_integral(family, r_hi, r_lo, r_singular, eta_faces, k_ratio,
                                    n_samples)
    return split_integral(samples, cum, r_hi, r_lo, n_steps, courant), float(cum[-1])


def courant_integral(family, r_hi, r_lo, r_singular, eta_faces, k_ratio, n_samples=120):
    """The Courant number per unit step sampled along a piece, and its running integral.

    Samples ``r_singular + (r_hi - r_singular) q^u``, ``q = (r_lo - r_singular)/(r_hi -
    r_singular)``, ``u`` uniform on [0, 1]; the integral ``int c(r) dr`` from ``r_hi`` by the
    trapezoidal rule.

    Parameters
    ----------
    family : psarc.annular.AnnularFamily
        An annular arc family.
    r_hi, r_lo : float
        Labels of the piece's upper and lower end. [m]
    r_singular : float
        Label where the Courant number per unit step grows without bound. [m]
    eta_faces : ndarray
        Cell faces across the arc. [-]
    k_ratio : float
        ``sigma_theta' / sigma_R'``. [-]
    n_samples : int
        Samples of the Courant number per unit step along the piece. [-]

    Returns
    -------
    samples : ndarray
        Labels from ``r_hi`` to ``r_lo``. [m]
    cum : ndarray
        ``int c(r) dr`` from ``r_hi`` to each sample. [-]
    """
    return courant_integrals(family, [(r_hi, r_lo, r_singular)], eta_faces, k_ratio, n_samples)[0]


def courant_integrals(family, spans, eta_faces, k_ratio, n_samples=120):
    """:func:`courant_integral` of several pieces at once: their samples in one evaluation of
    the family's coefficients (row by row: the same values as one piece at a time).

    Parameters
    ----------
    family : psarc.annular.AnnularFamily
        An annular arc family.
    spans : sequence of tuple
        ``(r_hi, r_lo, r_singular)`` of each piece (:func:`courant_integral`). [m]
    eta_faces : ndarray
        Cell faces across the arc. [-]
    k_ratio : float
        ``sigma_theta' / sigma_R'``. [-]
    n_samples : int
        Samples of the Courant number per unit step along each piece. [-]

    Returns
    -------
    list of tuple
        ``(samples, cum)`` of each piece, as :func:`courant_integral` returns them.
    """
    t = np.linspace(0.0, 1.0, n_samples)
    every = []
    for r_hi, r_lo, r_singular in spans:
        d_hi, d_lo = r_hi - r_singular, r_lo - r_singular
        every.append(r_singular + d_hi * (d_lo / d_hi) ** t)
    if not every:
        return []
    c_all = unit_courant(family, np.concatenate(every), eta_faces, k_ratio)
    out = []
    for i, samples in enumerate(every):
        c = c_all[i * n_samples:(i + 1) * n_samples]
        out.append((samples, np.concatenate(
            [[0.0], np.cumsum(0.5 * (c[1:] + c[:-1]) * (samples[:-1] - samples[1:]))])))
    return out


def split_integral(samples, cum, r_hi, r_lo, n_steps=None, courant=0.8):
    """Labels splitting the running integral ``cum`` of :func:`courant_integral` into equal parts.

    Parameters
    ----------
    samples : ndarray
        Labels from ``r_hi`` to ``r_lo``. [m]
    cum : ndarray
        ``int c(r) dr`` from ``r_hi`` to each sample. [-]
    r_hi, r_lo : float
        Labels of the piece's upper and lower end, the first and the last label. [m]
    n_steps : int, optional
        Number of steps; default ``max(MIN_PIECE_STEPS, ceil(cum[-1] / courant))``.
    courant : float
        Target Courant number of each step. [-]

    Returns
    -------
    ndarray
        ``n_steps + 1`` labels from ``r_hi`` to ``r_lo``, linear in the integral between the
        samples. [m]
    """
    n = max(MIN_PIECE_STEPS, math.ceil(cum[-1] / courant)) if n_steps is None else int(n_steps)
    r = np.interp(np.linspace(0.0, cum[-1], n + 1), cum, samples)
    r[0], r[-1] = r_hi, r_lo
    return r


def _step_courant(family, t, eta_faces, k_ratio):
    """Largest Courant number of every step of the labels ``t`` (top down). [-]"""
    if hasattr(family, "coefficients"):   # an annular family: both in one evaluation
        A, B = family.coefficients(t, eta_faces, k_ratio)
        B = B[:-1]
    else:
        A = family.projected_area(t, eta_faces)
        B = family.flux_coefficient(t[:-1], eta_faces, k_ratio)
    return np.max(courant_numbers(A[:-1], B, (t[:-1] - t[1:])[:, None]), axis=1)


def family_grid(family, eta_faces, k_ratio, n_arcs=None, axis_grid=None,
                singular_labels=None):
    """March labels of all pieces, top down, with every piece end on the grid.

    ``axis_grid``: labels to use on the first piece where ``n_arcs`` is unset (e.g. the plain
    cone's own grid, shifted; its steps count as they are, the piece's Courant integral is not
    sampled);
    ``singular_labels``: per piece, the label towards which the Courant number grows like
    ``1/(t - t_s)`` (default 0). With ``n_arcs`` given, the steps are shared among the pieces in
    proportion to their automatic counts, and an unstable result (largest Courant number > 1)
    is refused with the automatic count.

    Parameters
    ----------
    family : psarc.annular.AnnularFamily
        An annular arc family.
    eta_faces : ndarray
        Cell faces across the arc. [-]
    k_ratio : float
        ``sigma_theta' / sigma_R'``. [-]
    n_arcs : int, optional
        Total number of steps; default automatic.
    axis_grid : array_like, optional
        Labels of the first piece (the plain cone's grid, shifted). [m]
    singular_labels : sequence of float, optional
        Per piece, the singular label (default 0). [m]

    Returns
    -------
    ndarray
        March labels of every piece, top down. [m]
    """
    pieces = family.pieces
    sing = singular_labels or [0.0] * len(pieces)
    given = axis_grid is not None and n_arcs is None   # the first piece's labels, its steps
    sampled = iter(courant_integrals(family, [(p.t_hi, p.t_lo, ts) for i, (p, ts) in enumerate(
        zip(pieces, sing, strict=True)) if not (i == 0 and given)], eta_faces, k_ratio))
    integrals = [None if i == 0 and given else next(sampled) for i in range(len(pieces))]
    auto = [len(axis_grid) - 1 if item is None else
            max(MIN_PIECE_STEPS, math.ceil(item[1][-1] / 0.8)) for item in integrals]
    n_cells = eta_faces.size - 1
    check_cost(sum(auto) if n_arcs is None else n_arcs, n_cells,
               what="the stable grid needs" if n_arcs is None else "the grid has")
    if n_arcs is None:
        counts = [None] * len(pieces)
    else:
        if n_arcs < len(pieces):
            raise ValueError(
                f"n_arcs must be at least the number of arc pieces ({len(pieces)}); got {n_arcs}"
            )
        counts = _shares(n_arcs, auto)
    t = _labels(family, integrals, counts, axis_grid)
    if n_arcs is None:
        # The sampled Courant integral can miss a sharp peak (an insert nearly touching the
        # wall): split every step whose measured Courant number exceeds 0.9 (docs/numerics.md).
        for _ in range(8):
            nu = _step_courant(family, t, eta_faces, k_ratio)
            if np.max(nu) <= 0.9:
                break
            counts = np.maximum(1, np.ceil(nu / 0.8)).astype(int)
            check_cost(int(counts.sum()), n_cells, what="the stable grid needs")
            pieces_t = [np.linspace(a, b, c + 1)[:-1]
                        for a, b, c in zip(t[:-1], t[1:], counts, strict=True)]
            t = np.concatenate(pieces_t + [t[-1:]])
    else:
        nu = _step_courant(family, t, eta_faces, k_ratio)
        if np.max(nu) > 1.0 + 1e-12:
            # the advice is a count confirmed stable on its own grid (it must be accepted)
            n_ok = max(sum(auto), math.ceil(n_arcs * float(np.max(nu))))
            for _ in range(40):
                if n_ok > MAX_ARCS or n_ok * n_cells > MAX_GRID_CELLS:
                    break
                t_ok = _labels(family, integrals, _shares(n_ok, auto), None)
                if np.max(_step_courant(family, t_ok, eta_faces, k_ratio)) <= 1.0 + 1e-12:
                    break
                n_ok = math.ceil(n_ok * 1.1)
            raise ValueError(
                f"n_arcs={n_arcs} makes the explicit march unstable (largest Courant number "
                f"{np.max(nu):.3g} > 1); use n_arcs={n_ok} or n_arcs=None (automatic: about "
                f"{sum(auto)} steps)"
            )
    return t


def _shares(n_arcs, auto):
    """``n_arcs`` steps shared among the pieces in proportion to their automatic counts."""
    total = sum(auto)
    counts = [max(1, round(n_arcs * a / total)) for a in auto]
    counts[int(np.argmax(counts))] += n_arcs - sum(counts)
    return counts


def _labels(family, integrals, counts, axis_grid):
    """March labels of every piece with ``counts`` steps (None: automatic), top down, from the
    pieces' Courant integrals (:func:`courant_integral`)."""
    parts = []
    for i, (p, item, n) in enumerate(zip(family.pieces, integrals, counts, strict=True)):
        if i == 0 and axis_grid is not None and n is None:
            g = np.asarray(axis_grid, dtype=float)
        else:
            g = split_integral(*item, p.t_hi, p.t_lo, n_steps=n)
        parts.append(g if i == 0 else g[1:])
    return np.concatenate(parts)


def minimum_stable_n_arcs(scene, nu_per_step) -> int:
    """Smallest ``n_arcs`` of the scene's kind of grid whose largest Courant number is at most 1.

    The Courant number of a centred family is ``c dr`` (silo) or ``c dr/r`` (hopper) with one
    constant ``c`` (docs/theory.md 5.6), so ``c`` follows from the measured numbers and the limit
    from the grid rule: uniform silo ``(r_top - r_end) c``; geometric hopper
    ``ln(r_end/r_top) / ln(1 - 1/c)``; uniform hopper ``(r_top - r_end)(c - 1) / r_end``.

    Parameters
    ----------
    scene : psarc.scene.Scene
        A centred scene (or a section of a vessel).
    nu_per_step : ndarray
        The largest Courant number of each step of the scene's grid. [-]

    Returns
    -------
    int
        The smallest stable number of steps.
    """
    r = scene.r
    dr = r[:-1] - r[1:]
    rel = dr if scene.family.kind == "silo" else dr / r[:-1]
    c = float(np.max(nu_per_step / rel))
    r_top, r_end = r[0], r[-1]
    spacing = "uniform" if scene.family.kind == SILO else scene.inputs.get("spacing", "geometric")
    if scene.family.kind == SILO:
        need = (r_top - r_end) * c
    elif c <= 1.0:
        need = 1.0
    elif spacing == "uniform":
        need = (r_top - r_end) * (c - 1.0) / r_end
    else:
        need = math.log(r_end / r_top) / math.log1p(-1.0 / c)
    n = max(1, math.ceil(min(need, 1e18) - 1e-9))
    # The rule is exact up to rounding; confirm it on the grid itself (the advice must be
    # accepted) and step up where rounding left a Courant number just above 1.
    for _ in range(60):
        if n > MAX_ARCS or n * scene.n_cells > MAX_GRID_CELLS:
            return n
        grid = arc_grid(scene.family, r_top, r_end, n, spacing, scene.eta_faces, scene.k_ratio)
        nu = float(np.max(_step_courant(scene.family, grid, scene.eta_faces, scene.k_ratio)))
        if nu <= 1.0:
            return n
        n = max(n + 1, math.ceil(n * min(nu, 2.0)))
    return n


def check_courant(scene, A, B, dr, option: str = "n_arcs", section: str | None = None) -> float:
    """Largest Courant number of the march; a ValueError with the stable ``n_arcs`` if above 1.

    Parameters
    ----------
    scene : psarc.scene.Scene
        A centred scene (or one section of a vessel).
    A, B, dr : ndarray
        Its march coefficients (:func:`psarc.scene.coefficients`).
    option : str
        The parameter that sets the number of steps, named in the message (``n_arcs``;
        ``n_arcs_silo``, ``n_arcs_hopper`` for the sections of a vessel).
    section : str, optional
        The section of a vessel, named in the message.

    Returns
    -------
    float
        The largest Courant number, at most 1. [-]
    """
    nu = np.max(courant_numbers(A[:-1], B, dr[:, None]), axis=1)
    if nu.max() > 1.0 + 1e-12:
        need = minimum_stable_n_arcs(scene, nu)
        of = "" if section is None else f" of the {section}"
        if need > MAX_ARCS or need * scene.n_cells > MAX_GRID_CELLS:
            raise ValueError(
                f"{option}={dr.size} makes the explicit march{of} unstable (largest Courant "
                f"number {nu.max():.3g} > 1), and a stable grid ({option} >= {need}) is above "
                f"the limit of {MAX_ARCS} steps and {MAX_GRID_CELLS} cells: {ADVICE}, or use "
                "method='accurate'")
        raise ValueError(
            f"{option}={dr.size} makes the explicit march{of} unstable (largest Courant number "
            f"{nu.max():.3g} > 1); use {option} >= {need} for n_cells={scene.n_cells} "
            f"(or leave {option} unset for an automatic stable grid, or use method='accurate')")
    return float(nu.max())
