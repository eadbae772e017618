"""The rat hole's grid rule and update in its spreadsheet model (docs/theory-insert.md I-11).

- ``Faces`` sheet: the crossing-time density ``w(eta) = R (theta_w - theta_a) cos theta /
  (-b_hat)`` of the characteristics on the top arc at ``M + 1`` samples, its cumulative
  trapezoid ``C`` and the cell faces ``eta_j`` of equal crossing time (the inverse of ``C`` by
  linear interpolation, MATCH and INDEX): :func:`psarc.cases.rathole3d.equal_time_faces`;
- ``Arcs!C``: the first N labels carry the jump from the top corner one cell per step
  (``t_i+1 = t_i - A_i / (-B_i+1)`` from the previous row's A and B, Courant number 1 in the
  jump cell), the rest follow the ``Courant`` sheet: 120 sample arcs between the arrival arc and
  the last arc, the largest Courant number per unit step on each, its cumulative trapezoid and
  the labels of equal Courant integral (:func:`psarc.cases.rathole3d.jump_grid`,
  :func:`psarc.grid.piece_grid`);
- ``March``: the locally implicit upwind update, one row per arc: ``sigma_j'`` from the force
  ``Phi_j`` entering the cell (the same row's column to the left), ``Phi_j+1`` from
  ``sigma_j'`` (:func:`psarc.solvers.march.locally_implicit_march`), no circular reference.

Formulas when building the model, a result's numbers for the export (same cells).
"""
from __future__ import annotations

import numpy as np
from openpyxl.styles import Alignment

from ..cases.rathole3d import FACE_SAMPLES, jump_arc
from ..grid import unit_courant
from ..scene import Scene, coefficients
from ..solvers.march import courant_numbers
from .layout import (
    _A,
    _BOLD,
    COURANT_SAMPLES,
    MARCH_ROW0,
    SAMPLE_ROW0,
    Layout,
    _a,
    _arc_col,
    _num,
    _piece_ref,
)
from .presentation import fit_widths, number_formats, print_setup

FACE_HEADS = ("f", "X = f C_M / N [m]", "sample p (C_p <= X)", "eta [-]")
FACE_SAMPLE_HEADS = ("k", "eta_k [-]", "theta [rad]", "dz/dt [-]", "dx/dt [-]", "h [-]",
                     "m [-]", "b_hat [-]", "w [m]", "C [m]")
FACE_SAMPLE_COL0 = len(FACE_HEADS) + 2          # F: one blank column between the two tables

COURANT_HEADS = ("s", "t_s [m]", "c(t_s) [1/m]", "integral of c [-]")
LABEL_HEADS = ("k", "X_k = k I / n_below [-]", "sample p (I_p <= X)", "t [m]")
LABEL_COL0 = len(COURANT_HEADS) + 2             # F
ARC_SCALAR_HEADS = ("r [m]", "rhs_z [m]", "rhs_x [m]", "R [m]", "C_z [m]", "dR/dt [-]",
                    "dC_z/dt [-]", "dC_x/dt [-]")
HELPER_COL0 = LABEL_COL0 + len(LABEL_HEADS) + 1  # K: the sample arcs (on screen, not printed)


def _title(ws, text: str, width: int, lines: int) -> None:
    """Row 1: ``text`` across the printed columns, wrapped on ``lines`` lines."""
    c = ws.cell(1, 1, text)
    c.font = _BOLD
    c.alignment = Alignment(wrap_text=True, vertical="top")
    ws.merge_cells(start_row=1, start_column=1, end_row=1, end_column=width)
    ws.row_dimensions[1].height = 13.0 * lines + 2.0


def _col(name: str) -> int:
    """Faces sheet column (1-based) of a sample quantity."""
    return FACE_SAMPLE_COL0 + [h.split(" [")[0] for h in FACE_SAMPLE_HEADS].index(name)


def _top(lay: Layout, name: str) -> str:
    """A scalar of the top arc (Arcs row of arc 0), absolute."""
    return "Arcs!" + _A(_arc_col(lay, name), MARCH_ROW0)


# ---- Faces sheet: equal crossing time on the top arc ----------------------------------------
def _face_sample_formulas(lay: Layout, k: int) -> list:
    row = SAMPLE_ROW0 + k
    c = {n: _a(_col(n), row) for n in ("k", "eta_k", "theta", "dz/dt", "dx/dt", "h", "m",
                                        "b_hat", "w", "C")}
    th_a, R = _top(lay, "theta_a_rad"), _top(lay, "R_m")
    R_t, th_t = _top(lay, "R_t"), _top(lay, "theta_a_t")
    th = c["theta"]
    out = [
        k,
        f"={c['k']}*(1/face_samples)" if k < FACE_SAMPLES else 1.0,
        f"={th_a}+{c['eta_k']}*(theta_w-{th_a})",
        f"={_top(lay, 'C_z_t')}+{R_t}*SIN({th})+{R}*COS({th})*({th_t}*(1-{c['eta_k']}))",
        f"={_top(lay, 'C_x_t')}+({R_t}*COS({th})-{R}*SIN({th})*({th_t}*(1-{c['eta_k']})))",
        f"=COS({th})*{c['dx/dt']}+SIN({th})*{c['dz/dt']}",
        f"=COS({th})*{c['dz/dt']}-SIN({th})*{c['dx/dt']}",
        f"=-({c['h']}*SIN({th})*k_ratio+{c['m']}*COS({th}))",
        f"={R}*(theta_w-{th_a})*COS({th})/(-{c['b_hat']})",
    ]
    if k == 0:
        out.append(0.0)
    else:
        prev = _a(_col("C"), row - 1)
        out.append(f"={prev}+0.5*({c['w']}+{_a(_col('w'), row - 1)})/face_samples")
    return out


def _interp(x: str, xs: str, ys: str, p: str) -> str:
    """``numpy.interp`` between positions ``p`` and ``p + 1`` of the ranges ``xs`` (increasing),
    ``ys``: ``slope (x - xs_p) + ys_p``."""
    return (f"=(INDEX({ys},{p}+1)-INDEX({ys},{p}))/(INDEX({xs},{p}+1)-INDEX({xs},{p}))*"
            f"({x}-INDEX({xs},{p}))+INDEX({ys},{p})")


def _face_formulas(lay: Layout, f: int) -> list:
    row = SAMPLE_ROW0 + f
    last = SAMPLE_ROW0 + FACE_SAMPLES
    C = _A(_col("C"), SAMPLE_ROW0) + ":" + _A(_col("C"), last)
    eta = _A(_col("eta_k"), SAMPLE_ROW0) + ":" + _A(_col("eta_k"), last)
    x, p = _a(2, row), _a(3, row)
    out = [f, f"={_a(1, row)}*({_A(_col('C'), last)}/n_cells_layout)", f"=MATCH({x},{C},1)"]
    out.append(0.0 if f == 0 else 1.0 if f == lay.n_cells else _interp(x, C, eta, p))
    return out


def faces_values(lay: Layout, scene: Scene):
    """Numbers of the Faces sheet computed by psarc: ``(face table, sample table)``."""
    fam, t0 = scene.family, scene.r[:1]
    eta = np.linspace(0.0, 1.0, FACE_SAMPLES + 1)
    p, dp = fam.arcs(t0)
    R, th_a = float(p[0, 2]), float(p[0, 3])
    th = fam.theta(eta, t0)[0]
    zt, xt = (a[0] for a in fam.r_derivatives(t0, eta))
    h = np.cos(th) * xt + np.sin(th) * zt
    m = np.cos(th) * zt - np.sin(th) * xt
    b_hat = fam.flux_coefficient_2d(t0, eta, scene.k_ratio)[0]
    w = R * (fam.theta_w - th_a) * np.cos(th) / -b_hat
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (w[1:] + w[:-1]) / FACE_SAMPLES)])
    n = scene.n_cells
    x = np.arange(n + 1) * (cum[-1] / n)
    faces = np.column_stack([np.arange(n + 1), x, np.searchsorted(cum, x, side="right"),
                             scene.eta_faces])
    samples = np.column_stack([np.arange(eta.size), eta, th, zt, xt, h, m, b_hat, w, cum])
    return faces, samples


def _sample_sheet(wb, name: str, title: tuple, heads: list, blocks: list, last: int):
    """A sheet of sample tables: ``title`` (text, width, lines) in row 1, bold ``heads`` in row 2
    (``None``: a gap column), then each ``(rows, first_column)`` of ``blocks`` from
    :data:`SAMPLE_ROW0`; widths and number formats down to row ``last``."""
    ws = wb.create_sheet(name)
    _title(ws, *title)
    for col, head in enumerate(heads, start=1):
        if head:
            ws.cell(2, col, head).font = _BOLD
    for rows, col0 in blocks:
        for i, vals in enumerate(rows):
            for col, v in enumerate(vals, start=col0):
                ws.cell(SAMPLE_ROW0 + i, col, _num(v))
    ws.freeze_panes = ws.cell(SAMPLE_ROW0, 1)
    fit_widths(ws, [h or "" for h in heads], 2)
    number_formats(ws, [h or "" for h in heads], SAMPLE_ROW0, last)
    return ws


def faces_sheet(wb, lay: Layout, values=None) -> None:
    """The Faces sheet (formulas, or ``values`` from :func:`faces_values`)."""
    title = ("Cell faces of equal crossing time of the characteristics on the top arc "
             "(docs/theory-insert.md I-11): w = R (theta_w - theta_a) cos theta / (-b_hat) at "
             "M + 1 = face_samples + 1 samples (columns F-O, on screen), its cumulative "
             "trapezoid C, and the faces eta_f where C = f C_M / N (linear interpolation between "
             "the samples p and p + 1: MATCH, INDEX); the Derived face table reads eta.",
             len(FACE_HEADS), 8)
    heads = list(FACE_HEADS) + [None] + list(FACE_SAMPLE_HEADS)
    faces = (_face_formulas(lay, f) for f in range(lay.n_cells + 1)) if values is None \
        else values[0]
    samples = (_face_sample_formulas(lay, k) for k in range(FACE_SAMPLES + 1)) if values is None \
        else values[1]
    ws = _sample_sheet(wb, "Faces", title, heads, [(faces, 1), (samples, FACE_SAMPLE_COL0)],
                       SAMPLE_ROW0 + FACE_SAMPLES)
    # printed: the faces (the samples stay on screen)
    print_setup(ws, landscape=False, title_rows="1:2",
                area=f"A1:{_a(len(FACE_HEADS), SAMPLE_ROW0 + lay.n_cells)}")


def _helper_heads(n: int) -> list:
    heads = list(ARC_SCALAR_HEADS)
    for block in ("theta face {} [rad]", "z face {} [m]", "dz/dt face {} [-]",
                  "dx/dt face {} [-]", "B face {} [m]"):
        heads += [block.format(f) for f in range(n + 1)]
    return heads + [f"A cell {j} [m2/rad]" for j in range(n)]


def _hcol(n: int, block: str, k: int = 0) -> int:
    """Courant sheet column of a sample arc's quantity (``block`` a scalar or a face/cell
    block)."""
    scalars = [h.split(" [")[0] for h in ARC_SCALAR_HEADS]
    if block in scalars:
        return HELPER_COL0 + scalars.index(block)
    col = HELPER_COL0 + len(scalars)
    for name in ("theta", "z", "dz/dt", "dx/dt", "B"):
        if name == block:
            return col + k
        col += n + 1
    return col + k   # "A"


def _arrival(lay: Layout) -> str:
    return "Arcs!" + _A(3, MARCH_ROW0 + lay.n_cells)


def _courant_sample_formulas(lay: Layout, s: int) -> list:
    n, row = lay.n_cells, SAMPLE_ROW0 + s
    P = lambda name: _piece_ref(lay, 1, name)  # noqa: E731
    H = lambda block, k=0: _a(_hcol(n, block, k), row)  # noqa: E731
    t_n, t_lo = _arrival(lay), P("t_lo_m")
    u = f"({_a(1, row)}*(1/(courant_samples-1)))" if s < COURANT_SAMPLES - 1 else "1"
    vals = [s, f"=r_o_m+({t_n}-r_o_m)*(({t_lo}-r_o_m)/({t_n}-r_o_m))^{u}"]
    nu = [f"(MAX(0,-{H('B', j + 1)})+MAX(0,{H('B', j)}))/{H('A', j)}" for j in range(n)]
    vals.append(f"=MAX({','.join(nu)})")
    if s == 0:
        vals.append(0.0)
    else:
        c, t = _a(3, row), _a(2, row)
        vals.append(f"={_a(4, row - 1)}+0.5*({c}+{_a(3, row - 1)})*({_a(2, row - 1)}-{t})")
    vals += [None] * (HELPER_COL0 - len(vals) - 1)
    R = H("R")
    vals += [f"={_a(2, row)}-{P('shift_m')}", f"={H('r')}*sin_alpha-{P('Q0_z_m')}",
             f"={H('r')}*cos_alpha-{P('Q0_x_m')}",
             f"=({P('d_z')}*{H('rhs_x')}-{H('rhs_z')}*{P('d_x')})/{P('det')}",
             f"={H('r')}*sin_alpha-{R}*n_wz", f"={P('R_t')}", f"=sin_alpha-{H('dR/dt')}*n_wz",
             f"=cos_alpha-{H('dR/dt')}*n_wx"]
    th_a = P("theta_c_rad")
    eta = lambda f: "Derived!" + _A(2, lay.face_row0 + f)  # noqa: E731
    vals += [f"={th_a}+{eta(f)}*(theta_w-{th_a})" for f in range(n + 1)]
    vals += [f"={H('C_z')}+{R}*SIN({H('theta', f)})" for f in range(n + 1)]
    vals += [f"={H('dC_z/dt')}+{H('dR/dt')}*SIN({H('theta', f)})" for f in range(n + 1)]
    vals += [f"={H('dC_x/dt')}+{H('dR/dt')}*COS({H('theta', f)})" for f in range(n + 1)]
    for f in range(n + 1):
        th, zt, xt = H("theta", f), H("dz/dt", f), H("dx/dt", f)
        h = f"(COS({th})*{xt}+SIN({th})*{zt})"
        m = f"(COS({th})*{zt}-SIN({th})*{xt})"
        vals.append(f"={H('z', f)}*(-({h}*SIN({th})*k_ratio+{m}*COS({th})))")
    vals += [f"=0.5*{H('z', j + 1)}*{H('z', j + 1)}-0.5*{H('z', j)}*{H('z', j)}"
             for j in range(n)]
    return vals


def _label_formulas(lay: Layout, k: int) -> list:
    row, last = SAMPLE_ROW0 + k, SAMPLE_ROW0 + COURANT_SAMPLES - 1
    integral = _A(4, SAMPLE_ROW0) + ":" + _A(4, last)
    ts = _A(2, SAMPLE_ROW0) + ":" + _A(2, last)
    c0 = LABEL_COL0
    x, p = _a(c0 + 1, row), _a(c0 + 2, row)
    x_k = f"={_A(4, last)}" if k == lay.n_below else \
        f"={_a(c0, row)}*({_A(4, last)}/n_below_layout)"   # numpy.linspace: the end exact
    out = [k, x_k, f"=MATCH({x},{integral},1)"]
    if k == 0:
        out.append(f"={_arrival(lay)}")
    elif k == lay.n_below:
        out.append(f"={_piece_ref(lay, 1, 't_lo_m')}")
    else:
        out.append(_interp(x, integral, ts, p))
    return out


def courant_values(lay: Layout, scene: Scene):
    """Numbers of the Courant sheet computed by psarc: ``(sample table, label table)``."""
    fam, ef, k_ratio, n = scene.family, scene.eta_faces, scene.k_ratio, scene.n_cells
    piece = fam.pieces[0]
    r_o = scene.inputs["outlet_half_width_m"] / np.sin(fam.alpha)
    t_n, t_lo = float(scene.r[n]), float(piece.t_lo)
    u = np.linspace(0.0, 1.0, COURANT_SAMPLES)
    ts = r_o + (t_n - r_o) * ((t_lo - r_o) / (t_n - r_o)) ** u
    c = unit_courant(fam, ts, ef, k_ratio)
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (c[1:] + c[:-1]) * (ts[:-1] - ts[1:]))])
    p, dp = fam.arcs(ts)
    r = fam.wall_label(ts)
    sa, ca = np.sin(fam.alpha), np.cos(fam.alpha)
    rz, rx = r * sa - piece.origin[0], r * ca - piece.origin[1]
    z, _ = fam.points(ts, ef)
    zt, xt = fam.r_derivatives(ts, ef)
    helper = np.column_stack([r, rz, rx, p[:, 2], p[:, 0], dp[:, 2], dp[:, 0], dp[:, 1],
                              fam.theta(ef, ts), z, zt, xt, fam.flux_coefficient(ts, ef, k_ratio),
                              fam.projected_area(ts, ef)])
    blank = np.full((ts.size, HELPER_COL0 - len(COURANT_HEADS) - 1), np.nan)
    samples = np.column_stack([np.arange(ts.size), ts, c, cum, blank, helper])
    x = np.linspace(0.0, cum[-1], lay.n_below + 1)
    labels = np.column_stack([np.arange(x.size), x, np.searchsorted(cum, x, side="right"),
                              scene.r[n:]])
    return samples, labels


def courant_sheet(wb, lay: Layout, values=None) -> None:
    """The Courant sheet (formulas, or ``values`` from :func:`courant_values`)."""
    n = lay.n_cells
    title = ("Labels below the arrival arc N of the jump from the top corner "
             "(docs/theory-insert.md I-11, psarc.grid.piece_grid): the largest Courant number "
             "per unit step c on 120 sample arcs t_s from the arrival arc to the last arc "
             "(geometric towards the outlet edge r_o; the arcs themselves in columns K on, on "
             "screen), its integral I by the trapezoidal rule, and the n_below labels of equal "
             "integral (linear interpolation: MATCH, INDEX), which Arcs!C reads.",
             LABEL_COL0 + len(LABEL_HEADS) - 1, 3)
    heads = (list(COURANT_HEADS) + [None] + list(LABEL_HEADS) + [None] + _helper_heads(n))
    samples = (_courant_sample_formulas(lay, s) for s in range(COURANT_SAMPLES)) \
        if values is None else values[0]
    labels = (_label_formulas(lay, k) for k in range(lay.n_below + 1)) if values is None \
        else values[1]
    last = SAMPLE_ROW0 + max(COURANT_SAMPLES - 1, lay.n_below)
    ws = _sample_sheet(wb, "Courant", title, heads, [(samples, 1), (labels, LABEL_COL0)], last)
    print_setup(ws, landscape=False, title_rows="1:2",
                area=f"A1:{_a(LABEL_COL0 + len(LABEL_HEADS) - 1, last)}")


def label_formula(lay: Layout, i: int) -> str:
    """``Arcs!C`` of arc ``i``: the top arc, N jump-following steps (the previous row's A of
    the jump cell and B of its outflow face, from March), the Courant sheet's labels, the last
    arc."""
    n, row = lay.n_cells, lay.march_row(i)
    P = lambda name: _piece_ref(lay, 1, name)  # noqa: E731
    if i == 0:
        return f"={P('t_hi_m')}"
    if i == lay.n_arcs:
        return f"={P('t_lo_m')}"
    if i <= n:
        a = "March!" + _a(lay.col_A0 + i - 1, row - 1)
        b = "March!" + _a(lay.col_B0 + i, row - 1)
        return f"=MAX({P('t_lo_m')},{_a(3, row - 1)}-{a}/(-{b}))"
    return "=Courant!" + _A(LABEL_COL0 + 3, SAMPLE_ROW0 + i - n)


# ---- March: the locally implicit upwind update --------------------------------------------
def update_formulas(lay: Layout, i: int):
    """March row ``i`` of the rat hole: ``(sigma', Phi, keep + out + imp)`` formulas (the last
    two blank on the last row)."""
    n, row = lay.n_cells, lay.march_row(i)
    at = lambda col, r=row: _a(col, r)  # noqa: E731
    S = [at(lay.col_sigma0 + j) for j in range(n)]
    if i == 0:
        sigma = ["=sigma_top_eff_Pa"] * n
    else:
        p = row - 1
        sigma = [f"=(({at(lay.col_keep0 + j, p)}*{at(lay.col_sigma0 + j, p)}+"
                 f"{at(lay.col_W0 + j, p)})+{at(lay.col_flux0 + j, p)})/"
                 f"({at(lay.col_A0 + j)}+{at(lay.col_imp0 + j, p)})" for j in range(n)]
    if i == lay.n_arcs:
        return sigma, [None] * (n + 1), [None] * (3 * n)
    dt = at(3)
    D = [f"{dt}*(-{at(lay.col_B0 + j + 1)})" for j in range(n)]
    A = [at(lay.col_A0 + j) for j in range(n)]
    phi = [f"={dt}*(-{at(lay.col_B0)})*sigma_b_eff_Pa"]
    phi += [f"={at(lay.col_out0 + j)}*{S[j]}+{at(lay.col_imp0 + j)}*"
            f"{at(lay.col_sigma0 + j, row + 1)}" for j in range(n)]
    coef = [f"=MAX(0,{A[j]}-{D[j]})" for j in range(n)]
    coef += [f"=MIN({D[j]},{A[j]})" for j in range(n)]
    coef += [f"=MAX(0,{D[j]}-{A[j]})" for j in range(n)]
    return sigma, phi, coef


def update_values(scene: Scene, sigma_eff: np.ndarray):
    """psarc's ``Phi`` (shape ``(n_arcs, N + 1)``) and ``keep, out, imp`` (``(n_arcs, 3N)``) of
    every step, as the March sheet shows them, from the march's stresses."""
    A, B, _, dr = coefficients(scene)
    D = dr[:, None] * -B[:, 1:]
    keep = np.maximum(0.0, A[:-1] - D)
    out = np.minimum(D, A[:-1])
    imp = np.maximum(0.0, D - A[:-1])
    phi0 = dr * -B[:, 0] * (scene.T / scene.k_ratio)
    phi = np.column_stack([phi0, out * sigma_eff[:-1] + imp * sigma_eff[1:]])
    return phi, np.hstack([keep, out, imp])


def march_heads(lay: Layout, heads: list, groups: dict) -> None:
    """The rat hole's March headers: ``Phi`` in the flux columns, then keep, out, imp."""
    n = lay.n_cells
    for f in range(n + 1):
        heads[lay.col_flux0 - 1 + f] = f"Phi face {f} [N/rad]"
    heads += [f"{name} cell {j} [m2/rad]" for name in ("keep", "out", "imp") for j in range(n)]
    groups[lay.col_flux0] = ("force through the face over the step Phi (face 0: the free "
                             "surface, dt (-B_0) T/k; face j+1: out_j sigma_j + imp_j sigma_j')")
    groups[lay.col_keep0] = "keep = max(0, A - D), D = dt (-B_j+1): content that stays"
    groups[lay.col_out0] = "out = min(D, A): old content leaving through face j+1"
    groups[lay.col_imp0] = "imp = max(0, D - A): outflow taken from the new value (nu > 1)"
    groups[lay.col_sigma0] = ("effective radial stress per cell (free surface to wall; locally "
                              "implicit update, I-11)")


def sheet_max_courant(scene: Scene) -> float:
    """Largest Courant number of the steps that the workbook's check_stability reads: the
    rat hole's steps below the arrival arc of the corner's jump (above it the update is
    locally implicit), every step otherwise. [-]"""
    A, B, _, dr = coefficients(scene)
    nu = np.max(courant_numbers(A[:-1], B, dr[:, None]), axis=1)
    arrival = jump_arc(scene) if scene.case == "rathole3d" else None
    return float(np.max(nu if arrival is None else nu[arrival:]))


def jump_courant(scene: Scene) -> float:
    """The rat hole's largest Courant number above the arrival arc. [-]"""
    A, B, _, dr = coefficients(scene)
    n = min(scene.n_cells, dr.size)
    return float(np.max(courant_numbers(A[:n], B[:n], dr[:n, None])))
