"""The Derived sheet of the annular spreadsheet models (insert3d, rathole3d): the scalars, the
face table and the piece table of the inner boundary, and the label rule of the Arcs sheet
(docs/theory-insert.md I-3 to I-5; spreadsheets/README.md).
"""
from __future__ import annotations

import math

import numpy as np
from openpyxl import Workbook

from ..scene import Scene
from .centred import (
    contact_scalars,
    derived_scalars_sheet,
    grid_scalars,
)
from .layout import (
    _A,
    _BOLD,
    COURANT_SAMPLES,
    MARCH_ROW0,
    PIECE_COLUMNS,
    PIECE_UNITS,
    SAMPLE_ROW0,
    Layout,
    _a,
    _num,
)


def annular_labels(family, steps, t_sing) -> np.ndarray:
    """March labels of an annular spreadsheet model (the ``Arcs!C`` formulas), top down.

    Piece ``p`` gets ``steps[p]`` steps from ``t_hi`` to ``t_lo``, geometric towards
    ``t_sing[p]``: ``t_k = t_s + (t_hi - t_s) ((t_lo - t_s)/(t_hi - t_s))^(k/n)``; piece ends
    exact. [m]
    """
    out = []
    for p, (piece, n, ts) in enumerate(zip(family.pieces, steps, t_sing, strict=True)):
        t = (
            [piece.t_hi]
            + [
                ts + (piece.t_hi - ts) * ((piece.t_lo - ts) / (piece.t_hi - ts)) ** (k / n)
                for k in range(1, n)
            ]
            + [piece.t_lo]
        )
        out += t if p == 0 else t[1:]
    return np.array(out, dtype=float)


def _line_constants(family, piece):
    """Cramer's-rule constants of a line piece (docs/theory-insert.md I-3c), as the sheet has
    them."""
    sa, ca = math.sin(family.alpha), math.cos(family.alpha)
    nwz, nwx = math.sin(family.theta_w), math.cos(family.theta_w)
    dz, dx = piece.direction
    qz, qx = piece.origin
    dnz, dnx = nwz - math.sin(piece.theta_c), nwx - math.cos(piece.theta_c)
    det = dz * dnx - dnz * dx
    l_t = (sa * dnx - dnz * ca) / det
    R_t = (dz * ca - sa * dx) / det
    R_0 = (dz * (0.0 - qx) - (0.0 - qz) * dx) / det
    return dnz, dnx, det, l_t, R_t, R_0


def annular_t_sing(family):
    """Singular label of each piece: where a line piece's arc radius vanishes; 0 for a pencil.
    [m]"""
    out = []
    for piece in family.pieces:
        if piece.kind == "line":
            _, _, _, _, R_t, R_0 = _line_constants(family, piece)
            out.append(piece.shift - R_0 / R_t)
        else:
            out.append(0.0)
    return out


# ---- Derived sheet of the annular models ------------------------------------------------------
def _annular_scalars(lay: Layout, scene: Scene | None):
    sc = scene
    fam = sc.family if sc is not None else None
    ins = lay.case == "insert3d"
    v = (lambda f: f()) if sc is not None else (lambda f: None)
    p = sc.inputs if sc is not None else {}

    def delta(phi_w):
        from ..material import mohr_angle_delta
        return mohr_angle_delta(p["phi_deg"], phi_w)

    rows = (
        contact_scalars(sc)
        + [
            ("alpha_rad", "rad", "=RADIANS(alpha_deg)", v(lambda: fam.alpha), "hopper half-angle"),
            ("sin_alpha", "-", "=SIN(alpha_rad)", v(lambda: math.sin(fam.alpha)),
             "sin alpha (e_w z)"),
            ("cos_alpha", "-", "=COS(alpha_rad)", v(lambda: math.cos(fam.alpha)),
             "cos alpha (e_w x)"),
            ("psi_rad", "rad", '=IF(state="passive",alpha_rad+beta_rad,alpha_rad-beta_rad)',
             v(lambda: fam.theta_w),
             "turning angle at the wall: alpha+beta passive, alpha-beta active"),
            ("theta_w", "rad", "=psi_rad", v(lambda: fam.theta_w),
             "arc normal angle at the wall (concave-down arcs)"),
            ("n_wz", "-", "=SIN(theta_w)", v(lambda: math.sin(fam.theta_w)),
             "wall arc normal n(theta_w), z"),
            ("n_wx", "-", "=COS(theta_w)", v(lambda: math.cos(fam.theta_w)),
             "wall arc normal n(theta_w), x"),
            ("r_top_m", "m", "=height_m/cos_alpha", v(lambda: p["height_m"] / math.cos(fam.alpha)),
             "wall label of the top arc (distance from the apex along the wall)"),
        ]
    )
    if ins:
        def piece(k):
            return fam.pieces[k]

        def r_a():
            return fam.pieces[1].shift

        def l_0():
            return fam.pieces[0].shift

        def edge():
            a_i = math.radians(p["insert_half_angle_deg"])
            sl = p["insert_base_radius_m"] / math.sin(a_i)
            return sl * math.sin(a_i), p["insert_apex_height_m"] + sl * -math.cos(a_i)

        rows += [
            ("phi_wi_rad", "rad", "=RADIANS(phi_wi_deg)", v(lambda: math.radians(p["phi_wi_deg"])),
             "insert wall friction angle"),
            ("Delta_i_rad", "rad", "=IF(phi_wi_deg=0,0,ASIN(MIN(1,SIN(phi_wi_rad)/SIN(phi_rad))))",
             v(lambda: delta(p["phi_wi_deg"])), "Delta_i = asin(sin phi_wi / sin phi)"),
            ("beta_i_rad", "rad",
             '=IF(state="passive",0.5*(phi_wi_rad+Delta_i_rad),0.5*(Delta_i_rad-phi_wi_rad))',
             v(lambda: fam.beta_inner), "insert contact angle beta_i"),
            ("a_i_rad", "rad", "=RADIANS(insert_half_angle_deg)",
             v(lambda: math.radians(p["insert_half_angle_deg"])), "insert half-angle a_i"),
            ("theta_c_rad", "rad",
             '=IF(state="passive",-(a_i_rad+beta_i_rad),-(a_i_rad-beta_i_rad))',
             v(lambda: piece(2).theta_c), "arc normal angle at the insert (I-2)"),
            ("d_iz", "-", "=SIN(a_i_rad)", v(lambda: piece(2).direction[0]),
             "insert down-slope direction d, z"),
            ("d_ix", "-", "=-COS(a_i_rad)", v(lambda: piece(2).direction[1]),
             "insert down-slope direction d, x"),
            (
                "slant_m",
                "m",
                "=insert_base_radius_m/SIN(a_i_rad)",
                v(
                    lambda: (p["insert_base_radius_m"]
                             / math.sin(math.radians(p["insert_half_angle_deg"])))
                ),
                "slant length of the insert",
            ),
            ("edge_z_m", "m", "=slant_m*d_iz", v(lambda: edge()[0]), "insert base edge, z"),
            ("edge_x_m", "m", "=insert_apex_height_m+slant_m*d_ix", v(lambda: edge()[1]),
             "insert base edge, x"),
            ("r_a_m", "m", "=(n_wz*insert_apex_height_m)/(-sin_alpha*(n_wx-1)+n_wz*cos_alpha)",
             v(r_a), "wall label of the arc whose crown is the insert apex (I-1)"),
            ("dn_cz", "-", "=n_wz-SIN(theta_c_rad)",
             v(lambda: math.sin(fam.theta_w) - math.sin(piece(2).theta_c)),
             "n(theta_w) - n(theta_c), z"),
            ("dn_cx", "-", "=n_wx-COS(theta_c_rad)",
             v(lambda: math.cos(fam.theta_w) - math.cos(piece(2).theta_c)),
             "n(theta_w) - n(theta_c), x"),
            ("l_0_m", "m",
             "=((r_a_m*sin_alpha-0)*dn_cx-dn_cz*(r_a_m*cos_alpha-insert_apex_height_m))"
             "/(d_iz*dn_cx-dn_cz*d_ix)", v(l_0),
             "where the insert-contact arc through W(r_a) meets the insert (apex zone length)"),
            ("r_e_m", "m", "=(edge_z_m*(-dn_cx)+dn_cz*edge_x_m)/(-sin_alpha*dn_cx+dn_cz*cos_alpha)",
             v(lambda: piece(2).t_lo),
             "wall label of the arc through the insert base edge (end of the march)"),
            ("R_e_m", "m",
             "=(sin_alpha*edge_x_m-edge_z_m*cos_alpha)/(-sin_alpha*dn_cx+dn_cz*cos_alpha)",
             v(lambda: float(fam.arc(piece(2).t_lo)[0][2])), "radius of the last arc"),
        ]
    else:
        def a_r():
            from ..cases.rathole3d import rathole_half_angle
            return rathole_half_angle(p)

        rows += [
            ("x_o_m", "m", "=outlet_half_width_m/TAN(alpha_rad)",
             v(lambda: fam.pieces[0].origin[1]), "height of the outlet edge O above the apex"),
            ("r_o_m", "m", "=outlet_half_width_m/sin_alpha",
             v(lambda: p["outlet_half_width_m"] / math.sin(fam.alpha)),
             "wall label of the outlet edge"),
            ("r_end_m", "m", "=r_o_m+apex_cutoff*(r_top_m-r_o_m)", v(lambda: float(sc.r[-1])),
             "wall label of the last arc (cut-off above the outlet edge)"),
            ("a_r_rad", "rad", "=IF(AND(ISNUMBER(rathole_half_angle_deg),rathole_half_angle_deg>0),"
             "RADIANS(rathole_half_angle_deg),ATAN((0.5*rathole_top_diameter_m-outlet_half_width_m)"
             "/(height_m-x_o_m)))", v(a_r),
             "rat-hole half-angle a_r (from the angle, else from the top diameter)"),
            ("sigma_b_eff_Pa", "Pa", "=T_Pa/k_ratio", v(lambda: sc.T / sc.k_ratio),
             "free-surface value sigma_R' = T/k (sigma_theta = 0, I-6): the flux "
             "B_0 sigma_b' enters cell 0"),
        ] + _rathole_grid_scalars(lay, v)
    rows += grid_scalars(lay, sc, ("=2*PI()", "from one radian to the whole vessel"),
                         "march steps in this layout (fixed; sum over the pieces)")
    if not ins:
        rows = _rathole_courant_scalars(lay, sc, rows)
    if ins:
        rows += [
            ("check_friction", "-", '=IF(AND(phi_w_deg<=phi_deg,phi_wi_deg<=phi_deg),"OK",'
             '"phi_w_deg and phi_wi_deg must not exceed phi_deg")', v(lambda: "OK"),
             "wall and insert friction at most internal friction?"),
            ("check_geometry", "-",
             "=IF(AND(psi_rad>=0,theta_w<PI()/2,theta_c_rad<0,theta_c_rad>-PI()/2+0.001,"
             "insert_apex_height_m<height_m,edge_x_m>0,edge_z_m<edge_x_m*TAN(alpha_rad),"
             'r_a_m<r_top_m,l_0_m>0,slant_m>l_0_m,r_e_m>0,r_e_m<r_a_m,R_e_m>0),"OK",'
             '"no three-piece annulus family for these inputs (psarc.solve gives the reason)")',
             v(lambda: "OK"), "axis, apex zone and insert pieces exist?"),
        ]
    else:
        rows += [
            ("check_friction", "-",
             '=IF(phi_w_deg<=phi_deg,"OK","phi_w_deg must not exceed phi_deg")', v(lambda: "OK"),
             "wall friction at most internal friction?"),
            ("check_geometry", "-",
             "=IF(AND(cohesion_Pa>0,psi_rad-a_r_rad>=0.001,a_r_rad>0,a_r_rad<alpha_rad,"
             'r_o_m<r_top_m),"OK","needs c > 0, 0 < a_r < alpha and concave-down arcs '
             '(alpha - beta above a_r)")', v(lambda: "OK"), "rat hole valid?"),
            ("check_free_surface", "-", f"=IF(MAX(March!{_A(lay.col_B0, MARCH_ROW0)}:"
             f'{_A(lay.col_B0, lay.last_row - 1)})<=0,"OK",'
             '"B_0 > 0 on the free surface: the prescribed stress needs an ' 'inflow face")',
             v(lambda: "OK"), "free surface an inflow face on every step (I-6)?"),
            ("check_flux_direction", "-", f"=IF(MAX(March!{_A(lay.col_B0, MARCH_ROW0)}:"
             f'{_A(lay.col_B0 + lay.n_cells, lay.last_row - 1)})<=0,"OK",'
             '"B > 0 on a face: the locally implicit update needs every face to carry flux '
             'towards the wall")', v(lambda: "OK"),
             "every face carries flux towards the wall on every step (B <= 0, I-11)?"),
        ]
    return rows


def _rathole_grid_scalars(lay: Layout, v) -> list:
    """The rat hole's grid rule (docs/theory-insert.md I-11): the sample counts, the steps below
    the arrival arc and the checks that the rule applies."""
    from ..cases.rathole3d import FACE_SAMPLES
    from .rathole import _col

    b_hat = (f"Faces!{_A(_col('b_hat'), SAMPLE_ROW0)}:"
             f"{_A(_col('b_hat'), SAMPLE_ROW0 + FACE_SAMPLES)}")
    return [
        ("face_samples", "-", FACE_SAMPLES, float(FACE_SAMPLES),
         "sub-intervals of the crossing-time integral on the top arc (Faces sheet; fixed)"),
        ("courant_samples", "-", COURANT_SAMPLES, float(COURANT_SAMPLES),
         "sample arcs of the Courant integral below the arrival arc (Courant sheet; fixed)"),
        ("n_below_layout", "-", lay.n_below, float(lay.n_below),
         "steps below the arrival arc of the corner's jump, n_arcs - n_cells (fixed)"),
        ("check_faces", "-", f'=IF(MAX({b_hat})<0,"OK","b_hat >= 0 on the top arc: a '
         'characteristic does not move towards the wall")', v(lambda: "OK"),
         "every characteristic of the top arc moves towards the wall (b_hat < 0)?"),
        ("check_arrival", "-", f"=IF(Arcs!{_A(3, MARCH_ROW0 + lay.n_cells)}>r_end_m,\"OK\","
         '"the jump from the top corner reaches the last arc before the wall: no arrival arc, '
         "which this layout cannot show (psarc.solve('rathole3d') can)\")", v(lambda: "OK"),
         "the corner's jump reaches the wall above the last arc (arrival arc N)?"),
    ]


def _rathole_courant_scalars(lay: Layout, sc, rows) -> list:
    """``rows`` with the rat hole's Courant numbers: the largest below the arrival arc (the
    stability check reads it) and, after it, the largest above (locally implicit there)."""
    from .rathole import jump_courant, sheet_max_courant

    col = lay.col_summary0 + 6
    first_below = MARCH_ROW0 + lay.n_cells
    below = ("max_courant", "-", f"=MAX(March!{_A(col, first_below)}:"
             f"{_A(col, lay.last_row - 1)})",
             None if sc is None else sheet_max_courant(sc),
             "largest Courant number below the arrival arc (explicit there: stable below 1)")
    above = ("max_courant_jump", "-", f"=MAX(March!{_A(col, MARCH_ROW0)}:"
             f"{_A(col, first_below - 1)})", None if sc is None else jump_courant(sc),
             "largest Courant number above the arrival arc (1 in the jump cell; the update is "
             "locally implicit where it exceeds 1)")
    out = []
    for row in rows:
        out += [below, above] if row[0] == "max_courant" else [row]
    return out


def _annular_piece_rows(lay: Layout):
    """Formulas of the Derived piece table (one row per piece)."""
    ins = lay.case == "insert3d"
    if ins:
        base = [
            dict(kind=1, Q0_z_m=0.0, Q0_x_m=0.0, d_z=0.0, d_x=1.0, theta_c_rad=0.0,
                 t_hi_m="=r_top_m+l_0_m", t_lo_m="=r_a_m+l_0_m", shift_m="=l_0_m"),
            dict(kind=2, Q0_z_m=0.0, Q0_x_m="=insert_apex_height_m", d_z="=d_iz", d_x="=d_ix",
                 theta_c_rad="=theta_c_rad", t_hi_m="=r_a_m+l_0_m",
                 t_lo_m="=r_a_m+l_0_m-MIN(slant_m,l_0_m)", shift_m="=r_a_m"),
            dict(kind=1, Q0_z_m=0.0, Q0_x_m="=insert_apex_height_m", d_z="=d_iz", d_x="=d_ix",
                 theta_c_rad="=theta_c_rad", t_hi_m="=r_a_m", t_lo_m="=r_e_m", shift_m=0.0),
        ]
    else:
        base = [
            dict(kind=1, Q0_z_m="=outlet_half_width_m", Q0_x_m="=x_o_m", d_z="=SIN(a_r_rad)",
                 d_x="=COS(a_r_rad)", theta_c_rad="=a_r_rad", t_hi_m="=r_top_m", t_lo_m="=r_end_m",
                 shift_m=0.0)
        ]
    rows = []
    first = 0
    for k, b in enumerate(base):
        row = lay.piece_row0 + k
        ref = {n: _a(PIECE_COLUMNS.index(n) + 1, row) for n in PIECE_COLUMNS}
        out = dict(b)
        out["piece"] = k + 1
        out["dn_z"] = f"=n_wz-SIN({ref['theta_c_rad']})"
        out["dn_x"] = f"=n_wx-COS({ref['theta_c_rad']})"
        out["det"] = f"={ref['d_z']}*{ref['dn_x']}-{ref['dn_z']}*{ref['d_x']}"
        out["l_t"] = f"=(sin_alpha*{ref['dn_x']}-{ref['dn_z']}*cos_alpha)/{ref['det']}"
        out["R_t"] = f"=({ref['d_z']}*cos_alpha-sin_alpha*{ref['d_x']})/{ref['det']}"
        out["R_at_0_m"] = (f"=({ref['d_z']}*(0-{ref['Q0_x_m']})-(0-{ref['Q0_z_m']})*{ref['d_x']})"
                           f"/{ref['det']}")
        out["t_sing_m"] = (
            f"={ref['shift_m']}-{ref['R_at_0_m']}/{ref['R_t']}" if out["kind"] == 1 else 0.0
        )
        out["n_steps"] = lay.steps[k]
        out["first_row"] = MARCH_ROW0 + first
        first += lay.steps[k]
        rows.append([out[n] for n in PIECE_COLUMNS])
    return rows


def _annular_piece_values(lay: Layout, scene: Scene):
    fam = scene.family
    sing = annular_t_sing(fam)
    rows, first = [], 0
    for k, piece in enumerate(fam.pieces):
        dnz, dnx, det, l_t, R_t, R_0 = _line_constants(fam, piece)
        rows.append(
            [k + 1, 1 if piece.kind == "line" else 2, piece.origin[0], piece.origin[1],
             piece.direction[0], piece.direction[1], piece.theta_c, dnz, dnx, det, l_t, R_t, R_0,
             piece.t_hi, piece.t_lo, piece.shift, sing[k], lay.steps[k], MARCH_ROW0 + first]
        )
        first += lay.steps[k]
    return rows


def _annular_derived_sheet(wb: Workbook, lay: Layout, scene: Scene, formulas: bool):
    ws = derived_scalars_sheet(wb, _annular_scalars(lay, scene), formulas)
    rat = lay.case == "rathole3d"
    ws.cell(lay.face_row0 - 2, 1, "Faces (f = 0 free surface ... N wall): eta of equal crossing "
            "time on the top arc (Faces sheet, I-11)" if rat else
            "Faces (f = 0 inner end ... N wall): eta = f/N").font = _BOLD
    ws.cell(lay.face_row0 - 1, 1, "f [-]").font = _BOLD
    ws.cell(lay.face_row0 - 1, 2, "eta [-]").font = _BOLD
    for f in range(lay.n_cells + 1):
        ws.cell(lay.face_row0 + f, 1, f)
        if formulas and rat:
            eta = f"=Faces!{_A(4, SAMPLE_ROW0 + f)}"
        elif formulas:
            eta = f"={_a(1, lay.face_row0 + f)}*(1/n_cells_layout)" if f < lay.n_cells else 1.0
        else:
            eta = float(scene.eta_faces[f])
        ws.cell(lay.face_row0 + f, 2, eta)
    ws.cell(
        lay.piece_row0 - 2,
        1,
        "Pieces of the inner boundary, top first (I-1): line pieces by "
        "Cramer's rule (I-3c), the apex-zone pencil in closed form; labels geometric "
        "towards t_sing",
    ).font = _BOLD
    for col, (head, unit) in enumerate(zip(PIECE_COLUMNS, PIECE_UNITS, strict=True), start=1):
        ws.cell(lay.piece_row0 - 1, col, f"{head} [{unit}]").font = _BOLD
    rows = _annular_piece_rows(lay) if formulas else _annular_piece_values(lay, scene)
    for k, vals in enumerate(rows):
        for col, val in enumerate(vals, start=1):
            ws.cell(lay.piece_row0 + k, col, _num(val))
    ws.column_dimensions["A"].width = 20
    ws.column_dimensions["B"].width = 22
    ws.column_dimensions["D"].width = 60


# ---- Arcs sheet -------------------------------------------------------------------------------
def _eta_ref(lay, f):
    return "Derived!" + _A(2, lay.face_row0 + f)
