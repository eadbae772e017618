"""Sheets of the spreadsheet models of the annular cases (insert3d, rathole3d).

docs/theory-insert.md section I-5 is the per-cell recipe. The sheets: Inputs, Derived (scalars,
then the face table and the piece table), Arcs (one row per arc: the arc's geometry in closed
form, face points, fixed-eta derivatives, segment moments), March (the layout of the hopper
models, reading its coefficients from Arcs), Chart, metadata. Both inner pieces have closed
forms: on a line piece the contact conditions are affine (I-3c); on the apex-zone pencil the
circle through the wall point W(r_a) with the wall angle and through the inner point Q has
R = |g|^2 / (2 n_w.g), g = W(r_a) - Q, and n(theta_a) = n_w - g/R (no Newton iteration).
"""
from __future__ import annotations

import dataclasses
import math

import numpy as np
from openpyxl import Workbook

from ..cases import get_case
from ..scene import Scene, coefficients
from ..solve import solve_scene
from ..solvers.march import face_fluxes
from .annular_derived import (
    _annular_derived_sheet,
    _annular_scalars,
    _eta_ref,
    annular_labels,
    annular_t_sing,
)
from .centred import (
    _chart_sheet,
    _inputs_sheet,
    _march_headers,
    _march_values,
    _metadata_sheet,
    _series_d_minus_sin,
    derived_checks,
    march_sheet,
    march_stress_formulas,
)
from .layout import (
    _BOLD,
    ANNULAR_CASES,
    ANNULAR_STEPS,
    ARC_CELL_BLOCKS,
    ARC_FACE_BLOCKS,
    ARC_SCALAR_HEADS,
    ARC_SCALARS,
    MARCH_ROW0,
    Layout,
    _a,
    _arc_col,
    _arc_width,
    _label_piece,
    _piece_ref,
    _row_pieces,
    spreadsheet_inputs,
    write_arc_rows,
)
from .presentation import fit_widths, number_formats, print_setup
from .rathole import (
    courant_sheet,
    faces_sheet,
    label_formula,
    march_heads,
    update_formulas,
    update_values,
)


def spreadsheet_scene(case: str, **inputs) -> Scene:
    """psarc's scene of an annular spreadsheet model: the case's family on the sheet's labels.

    ``steps`` (keyword, default :data:`ANNULAR_STEPS`) gives the steps per piece; ``n_arcs``, if
    given, must equal their sum. The insert's labels follow :func:`annular_labels` (the rule of
    the ``Arcs`` sheet), not psarc's own Courant-equidistributing grid, so that the sheet needs
    no sampled Courant table; the march on them is :func:`psarc.solve.march_annular`. The rat
    hole's sheet has psarc's own rule (faces of equal crossing time, labels that carry the
    corner's jump, then the Courant integral equidistributed over ``n_arcs - n_cells`` steps:
    :func:`psarc.cases.rathole3d.jump_grid`), so its scene is the case's own with ``n_arcs``.
    """
    if case not in ANNULAR_CASES:
        raise ValueError(
            f"case must be one of {', '.join(ANNULAR_CASES)} for spreadsheet_scene; got {case!r}"
        )
    steps = tuple(int(n) for n in inputs.pop("steps", ANNULAR_STEPS[case]))
    inputs.setdefault("n_arcs", sum(steps))
    p = spreadsheet_inputs(case, **inputs)
    if p["n_arcs"] is not None and p["n_arcs"] != sum(steps):
        raise ValueError(
            f"n_arcs must equal the sum of the steps per piece {steps} ({sum(steps)}) in a "
            f"spreadsheet model of {case!r}; got {p['n_arcs']}"
        )
    if case == "rathole3d":
        if len(steps) != 1:
            raise ValueError(f"steps must give the one piece of the rat hole its steps, e.g. "
                             f"(28,); got {steps}")
        return get_case(case).build_scene(p)
    base = get_case(case).build_scene({**p, "n_arcs": None})
    fam = base.family
    if len(steps) != len(fam.pieces) or min(steps) < 1:
        raise ValueError(
            f"steps must give at least 1 step for each of the {len(fam.pieces)} arc pieces "
            f"({', '.join(q.name for q in fam.pieces)}); got {steps}"
        )
    r = annular_labels(fam, steps, annular_t_sing(fam))
    return dataclasses.replace(base, r=r, inputs={**p, "n_arcs": sum(steps)})


def spreadsheet_result(case: str, **inputs):
    """psarc's explicit result on the grid of the annular spreadsheet model (see
    :func:`spreadsheet_scene`)."""
    scene = spreadsheet_scene(case, **inputs)
    return solve_scene(scene, "explicit")


def _annular_steps_of(scene: Scene) -> tuple:
    """Steps per piece of a scene's labels (row pieces as the layout assigns them)."""
    fam = scene.family
    idx = [fam.pieces.index(fam.piece_of(float(t))) for t in scene.r[:-1]]
    return tuple(idx.count(k) for k in range(len(fam.pieces)))


def _arcs_headers(lay):
    n = lay.n_cells
    heads = list(ARC_SCALAR_HEADS)
    for _, h in ARC_FACE_BLOCKS:
        heads += [h.format(f) for f in range(n + 1)]
    for _, h in ARC_CELL_BLOCKS:
        heads += [h.format(j) for j in range(n)]
    return heads


def _arcs_formulas(lay: Layout, i: int):
    """Formulas of Arcs row ``i`` (arc i): geometry of the arc in closed form (I-3, I-4b, I-5)."""
    n, row = lay.n_cells, lay.march_row(i)
    p = _row_pieces(lay)[i]
    P = lambda name: _piece_ref(lay, p, name)  # noqa: E731
    c = {name: _a(_arc_col(lay, name), row) for name in ARC_SCALARS}
    lp, k = _label_piece(lay, i)
    L = lambda name: _piece_ref(lay, lp, name)  # noqa: E731
    if lay.case == "rathole3d":
        t_f = label_formula(lay, i)
    elif k == 0:
        t_f = f"={L('t_hi_m')}"
    elif k == lay.steps[lp - 1]:
        t_f = f"={L('t_lo_m')}"
    else:
        t_f = (f"={L('t_sing_m')}+({L('t_hi_m')}-{L('t_sing_m')})*(({L('t_lo_m')}-{L('t_sing_m')})/"
               f"({L('t_hi_m')}-{L('t_sing_m')}))^({k}/{L('n_steps')})")
    line = lay.case == "rathole3d" or p != 2
    out = {"arc": i, "piece": p, "t_m": t_f}
    if line:   # a line piece: the contact conditions are affine in t (I-3c)
        out.update({
            "r_m": f"={c['t_m']}-{P('shift_m')}",
            "rhs_z_m": f"={c['r_m']}*sin_alpha-{P('Q0_z_m')}",
            "rhs_x_m": f"={c['r_m']}*cos_alpha-{P('Q0_x_m')}",
            "l_m": f"=({c['rhs_z_m']}*{P('dn_x')}-{P('dn_z')}*{c['rhs_x_m']})/{P('det')}",
            "R_m": f"=({P('d_z')}*{c['rhs_x_m']}-{c['rhs_z_m']}*{P('d_x')})/{P('det')}",
            "theta_a_rad": f"={P('theta_c_rad')}", "l_t": f"={P('l_t')}", "R_t": f"={P('R_t')}",
            "theta_a_t": 0.0,
            "C_z_t": f"=sin_alpha-{c['R_t']}*n_wz", "C_x_t": f"=cos_alpha-{c['R_t']}*n_wx",
        })
    else:   # apex-zone pencil through W(r_a): closed form
        gz, gx, R = c["rhs_z_m"], c["rhs_x_m"], c["R_m"]
        ng = f"(n_wz*{gz}+n_wx*{gx})"
        gg = f"({gz}*{gz}+{gx}*{gx})"
        out["r_m"] = f"={P('shift_m')}"
        out["l_m"] = f"={P('t_hi_m')}-{c['t_m']}"
        out["rhs_z_m"] = f"={c['r_m']}*sin_alpha-{P('Q0_z_m')}-{c['l_m']}*{P('d_z')}"
        out["rhs_x_m"] = f"={c['r_m']}*cos_alpha-{P('Q0_x_m')}-{c['l_m']}*{P('d_x')}"
        out["R_m"] = f"={gg}/(2*{ng})"
        out["theta_a_rad"] = f"=ATAN2(n_wx-{gx}/{R},n_wz-{gz}/{R})"
        out["l_t"] = -1.0
        out["R_t"] = (
            f"=(2*({gz}*{P('d_z')}+{gx}*{P('d_x')})*{ng}-{gg}*(n_wz*{P('d_z')}+n_wx*{P('d_x')}))"
            f"/(2*{ng}^2)"
        )
        th = c["theta_a_rad"]
        out["theta_a_t"] = (
            f"=(COS({th})*(-{P('d_z')}+{gz}*{c['R_t']}/{R})-SIN({th})*(-{P('d_x')}+{gx}*"
            f"{c['R_t']}/{R}))/{R}"
        )
        out["C_z_t"] = f"=0-{c['R_t']}*n_wz"
        out["C_x_t"] = f"=0-{c['R_t']}*n_wx"
    out["C_z_m"] = f"={c['r_m']}*sin_alpha-{c['R_m']}*n_wz"
    out["C_x_m"] = f"={c['r_m']}*cos_alpha-{c['R_m']}*n_wx"
    vals = [out[name] for name in ARC_SCALARS]
    F = lambda block, f: _a(_arc_col(lay, block, f), row)  # noqa: E731
    th_a, R = c["theta_a_rad"], c["R_m"]
    for f in range(n + 1):   # theta
        vals.append(f"={th_a}+{_eta_ref(lay, f)}*(theta_w-{th_a})")
    for f in range(n + 1):   # z
        vals.append(f"={c['C_z_m']}+{R}*SIN({F('theta', f)})")
    for f in range(n + 1):   # x
        vals.append(f"={c['C_x_m']}+{R}*COS({F('theta', f)})")
    for f in range(n + 1):   # dz/dt at fixed eta (I-4b)
        vals.append(f"={c['C_z_t']}+{c['R_t']}*SIN({F('theta', f)})+{R}*COS({F('theta', f)})*"
                    f"({c['theta_a_t']}*(1-{_eta_ref(lay, f)}))")
    for f in range(n + 1):   # dx/dt
        vals.append(f"={c['C_x_t']}+({c['R_t']}*COS({F('theta', f)})-{R}*SIN({F('theta', f)})*"
                    f"({c['theta_a_t']}*(1-{_eta_ref(lay, f)})))")
    for j in range(n):       # D
        vals.append(f"={F('theta', j + 1)}-{F('theta', j)}")
    for j in range(n):       # chord
        vals.append(f"=SQRT(({F('z', j + 1)}-{F('z', j)})^2+({F('x', j + 1)}-{F('x', j)})^2)")
    for j in range(n):       # D - sin D
        d = F("D", j)
        vals.append(f"=IF(ABS({d})<0.5,{_series_d_minus_sin(d)},{d}-SIN({d}))")
    for j in range(n):       # segment first moment (I-5)
        d, ch, dms = F("D", j), F("chord", j), F("dms", j)
        rs = f"({ch}/(2*SIN(0.5*{d})))"
        vals.append(f"=IF({d}=0,0,0.5*{rs}*{rs}*{dms}*(0.5*({F('z', j + 1)}+{F('z', j)}))+{rs}^3*"
                    f"(2/3*SIN(0.5*{d})^3-COS(0.5*{d})*0.5*{dms})"
                    f"*SIN(0.5*({F('theta', j + 1)}+{F('theta', j)})))")
    return vals


def _arcs_values(lay: Layout, scene: Scene) -> np.ndarray:
    """Numbers of the Arcs sheet computed by psarc (Newton-Raphson arcs of psarc.annular)."""
    from ..annular_arcs import solve_arc
    from ..geometry import one_minus_sinc_cubed
    fam, t, ef = scene.family, scene.r, scene.eta_faces
    n = lay.n_cells
    out = np.full((t.size, _arc_width(lay)), np.nan)
    pieces = _row_pieces(lay)
    sa, ca = math.sin(fam.alpha), math.cos(fam.alpha)
    for i, ti in enumerate(t):
        piece = fam.piece_of(float(ti))
        (l, R, th), (dl, dR, dth), _ = solve_arc(float(ti), piece, fam.alpha, fam.theta_w, s=fam.s)
        (zc, xc, _, _), (dzc, dxc, _, _) = fam.arc(float(ti))
        r = float(piece.wall_label(ti))
        if piece.kind == "line":
            rz, rx = r * sa - piece.origin[0], r * ca - piece.origin[1]
        else:
            rz = r * sa - piece.origin[0] - l * piece.direction[0]
            rx = r * ca - piece.origin[1] - l * piece.direction[1]
        out[i, : len(ARC_SCALARS)] = [
            i,
            pieces[i],
            ti,
            r,
            rz,
            rx,
            l,
            R,
            th,
            dl,
            dR,
            dth,
            zc,
            xc,
            dzc,
            dxc,
        ]
    th = fam.theta(ef, t)
    z, x = fam.points(t, ef)
    zt, xt = fam.r_derivatives(t, ef)
    c0 = len(ARC_SCALARS)
    for k, block in enumerate((th, z, x, zt, xt)):
        out[:, c0 + k * (n + 1): c0 + (k + 1) * (n + 1)] = block
    c0 += len(ARC_FACE_BLOCKS) * (n + 1)
    D = np.diff(th, axis=-1)
    chord = np.hypot(np.diff(z, axis=-1), np.diff(x, axis=-1))
    dms = one_minus_sinc_cubed(D.ravel()).reshape(D.shape)
    mseg = fam._segment_moments(t, ef)
    for k, block in enumerate((D, chord, dms, mseg)):
        out[:, c0 + k * n: c0 + (k + 1) * n] = block
    return out


def _arcs_sheet(wb: Workbook, lay: Layout, values: np.ndarray | None):
    ws = wb.create_sheet("Arcs")
    ws.cell(
        1,
        1,
        "One row per arc (same rows as March): the arc P = C + R n(theta), theta = theta_a + "
        "eta (theta_w - theta_a), its t-derivatives, face points and segment moments "
        "(docs/theory-insert.md I-3 to I-5)",
    ).font = _BOLD
    for col, head in enumerate(_arcs_headers(lay), start=1):
        ws.cell(2, col, head).font = _BOLD
    write_arc_rows(ws, lay, (_arcs_formulas(lay, i) for i in range(lay.n_rows))
                   if values is None else values)
    ws.freeze_panes = ws.cell(MARCH_ROW0, 4)
    heads = _arcs_headers(lay)
    fit_widths(ws, heads, 2)
    number_formats(ws, heads, MARCH_ROW0, lay.last_row)
    print_setup(ws, landscape=True, title_rows="1:2")


# ---- March sheet of the annular models ----------------------------------------------------------
def _annular_march_formulas(lay: Layout, i: int):
    n, row = lay.n_cells, lay.march_row(i)
    last = i == lay.n_arcs
    rat = lay.case == "rathole3d"
    AR = lambda name, k=None: "Arcs!" + _a(_arc_col(lay, name, k), row)  # noqa: E731
    AR1 = lambda name, k=None: "Arcs!" + _a(_arc_col(lay, name, k), row + 1)  # noqa: E731
    t = _a(2, row)
    S = [_a(lay.col_sigma0 + j, row) for j in range(n)]
    Bcol = [_a(lay.col_B0 + f, row) for f in range(n + 1)]
    out = [i, f"={AR('t_m')}", None if last else f"={t}-{_a(2, row + 1)}",
           f"={AR('r_m')}*cos_alpha", f"={AR('r_m')}*sin_alpha"]
    out += march_stress_formulas(lay, i)
    if rat:   # the locally implicit update (I-11)
        sigma, phi, coef = update_formulas(lay, i)
        out[lay.col_sigma0 - 1: lay.col_sigma0 - 1 + n] = sigma
    out += [
        f"=0.5*{AR('z', j + 1)}*{AR('z', j + 1)}-0.5*{AR('z', j)}*{AR('z', j)}" for j in range(n)
    ]
    if last:
        out += [None] * (3 * n + 2)
        return out + ([None] * (3 * n) if rat else [])
    for f in range(n + 1):   # B = -z (h sin theta k + m cos theta), h, m of I-4a
        th, zt, xt = AR("theta", f), AR("zt", f), AR("xt", f)
        h = f"(COS({th})*{xt}+SIN({th})*{zt})"
        m = f"(COS({th})*{zt}-SIN({th})*{xt})"
        out.append(f"={AR('z', f)}*(-({h}*SIN({th})*k_ratio+{m}*COS({th})))")
    if rat:
        out += phi
    for f in range(0 if rat else n + 1):
        left = "0" if f == 0 else S[f - 1]
        right = "0" if f == n else S[f]
        out.append(f"={Bcol[f]}*IF({Bcol[f]}<=0,{left},{right})")
    for j in range(n):       # W = gamma (quadrilateral moment + upper segment - lower segment)
        z0, x0, z1, x1 = AR1("z", j), AR1("x", j), AR1("z", j + 1), AR1("x", j + 1)
        z2, x2, z3, x3 = AR("z", j + 1), AR("x", j + 1), AR("z", j), AR("x", j)
        quad = (f"(({z0}+{z1})*({z0}*{x1}-{z1}*{x0})+({z1}+{z2})*({z1}*{x2}-{z2}*{x1})+"
                f"({z2}+{z3})*({z2}*{x3}-{z3}*{x2})+({z3}+{z0})*({z3}*{x0}-{z0}*{x3}))/6")
        out.append(f"=gamma_N_m3*({quad}+({AR('mseg', j)}-{AR1('mseg', j)}))")
    return out + (coef if rat else [])


def _annular_march_values(lay: Layout, scene: Scene, sigma_eff: np.ndarray, wall) -> np.ndarray:
    _, B, _, _ = coefficients(scene)
    if lay.case != "rathole3d":
        return _march_values(lay, scene, sigma_eff, wall, annular_fluxes(scene, B, sigma_eff))
    phi, coef = update_values(scene, sigma_eff)
    out = _march_values(lay, scene, sigma_eff, wall, phi)
    extra = np.full((out.shape[0], coef.shape[1]), np.nan)
    extra[:-1] = coef
    return np.hstack([out, extra])


def annular_fluxes(scene: Scene, B, sigma_eff) -> np.ndarray:
    """Face fluxes of every step of an annular march, as the March sheet shows them: the upwind
    fluxes of :func:`psarc.solvers.march.face_fluxes`, and at a rat hole's free surface (face 0, an
    inflow face) the prescribed ``B_0 T/k`` (docs/theory-insert.md I-5, I-6). [N/m/rad]"""
    flux = np.array([face_fluxes(B[i], sigma_eff[i]) for i in range(B.shape[0])])
    if scene.case == "rathole3d":
        flux[:, 0] = B[:, 0] * (scene.T / scene.k_ratio)
    return flux


RATHOLE_GRID_RULE = (
    "psarc's own (docs/theory-insert.md I-11, psarc.cases.rathole3d.jump_grid): faces of equal "
    "crossing time on the top arc (Faces sheet); the first n_cells steps carry the jump from the "
    "top corner one cell each (Arcs!C from the previous row's A and B: Courant number 1 in the "
    "jump cell), the other n_arcs - n_cells equidistribute the Courant number (Courant sheet); "
    "psarc: psarc.spreadsheets.annular.spreadsheet_scene / spreadsheet_result")
RATHOLE_SCHEME = (
    "locally implicit upwind march, docs/theory-insert.md I-11 "
    "(psarc.solvers.march.locally_implicit_march): the explicit upwind update where the Courant "
    "number is at most 1, the theta-scheme with theta = 1 - 1/nu above; one March row per arc, "
    "top first, swept from the free surface to the wall")


def _annular_march_sheet(wb: Workbook, lay: Layout, values: np.ndarray | None):
    heads, groups = _march_headers(lay)
    heads[1] = "t (march label) [m]"
    heads[2] = "dt [m]"
    groups[lay.col_B0] = "side-flux coefficients B (upper arc of the step; from Arcs)"
    groups[lay.col_flux0] = ("side fluxes B sigma_upwind (face 0: the free-surface value T/k)"
                             if lay.case == "rathole3d" else "side fluxes B sigma_upwind")
    groups[lay.col_A0] = "projected cell areas A = (z_j+1^2 - z_j^2)/2"
    groups[lay.col_W0] = "cell weights over the step (I-5)"
    if lay.case == "rathole3d":
        march_heads(lay, heads, groups)
    march_sheet(wb, lay, heads, groups, (_annular_march_formulas(lay, i) for i in range(lay.n_rows))
                if values is None else values)


def _assemble_annular(lay: Layout, scene: Scene, inputs: dict, values, extra_meta,
                      accuracy: str | None = None) -> Workbook:
    wb = Workbook()
    formulas = values is None
    _inputs_sheet(wb, lay, inputs, formulas=formulas,
                  checks=derived_checks(_annular_scalars(lay, None)), accuracy=accuracy)
    _annular_derived_sheet(wb, lay, scene, formulas=formulas)
    rat = lay.case == "rathole3d"
    if rat:
        faces_sheet(wb, lay, None if formulas else values[2])
        courant_sheet(wb, lay, None if formulas else values[3])
    _arcs_sheet(wb, lay, None if formulas else values[0])
    _annular_march_sheet(wb, lay, None if formulas else values[1])
    _chart_sheet(wb, lay)
    extra = [
        ("steps_per_piece",
         ", ".join(f"{q.name} {k}" for q, k in zip(scene.family.pieces, lay.steps, strict=True))),
        ("grid_rule", RATHOLE_GRID_RULE if rat else "labels geometric towards t_sing per piece "
         "(Derived piece table); psarc: psarc.spreadsheets.annular.spreadsheet_scene / "
         "spreadsheet_result"),
    ] + extra_meta
    _metadata_sheet(wb, lay, extra, scheme=RATHOLE_SCHEME if rat else None)
    wb.calculation.fullCalcOnLoad = True
    return wb
