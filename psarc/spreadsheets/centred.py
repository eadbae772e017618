"""Sheets of the spreadsheet models of the centred cases (silo2d, silo3d, wedge2d, cone3d).

Inputs are values; everything else is a live formula of them: contact angle, material ratio,
geometry constants (the ``Derived`` sheet's scalars, face and cell tables) and the ``March``
sheet, one row per arc, each row computed from the row above with the explicit upwind scheme
of docs/theory.md section 5 (:func:`psarc.solvers.march.explicit_march`). The same builders
write a result's numbers as values (``formulas=False``).
"""
from __future__ import annotations

import math

import numpy as np
from openpyxl import Workbook
from openpyxl.chart import Reference, ScatterChart, Series
from openpyxl.styles import Alignment, Font
from openpyxl.utils import get_column_letter
from openpyxl.workbook.defined_name import DefinedName

from .._version import __version__
from ..geometry import HOPPER, SILO, _cos_ratio, _sin_ratio, segment_area_and_moment
from ..material import mohr_angle_delta
from ..scene import Scene, coefficients
from ..solvers.march import courant_numbers, face_fluxes
from .layout import (
    _A,
    _BOLD,
    DERIVED_ROW0,
    FACE_COLUMNS,
    FACE_UNITS,
    MARCH_ROW0,
    SUMMARY_COLUMNS,
    Layout,
    _a,
    _ccol,
    _cell_columns,
    _fcol,
    _num,
    write_arc_rows,
    write_key_values,
)
from .presentation import (
    _inputs_sheet,
    fit_widths,
    flag_cells,
    flag_formula_cells,
    number_formats,
    print_setup,
)


def _derived_scalars(lay: Layout, scene: Scene | None):
    """Rows of the Derived sheet's scalar block; values only when a scene is given."""
    sc = scene
    fam = sc.family if sc is not None else None
    hop = lay.kind == HOPPER

    def v(f):
        return None if sc is None else f()

    def psi():
        return fam.s * fam.theta_w

    rows = contact_scalars(sc) + [
        ("alpha_rad", "rad", "=RADIANS(alpha_deg)" if hop else 0.0,
         v(lambda: fam.alpha), "hopper half-angle (0 for a silo)"),
        ("psi_rad", "rad", '=IF(state="passive",alpha_rad+beta_rad,alpha_rad-beta_rad)', v(psi),
         "turning angle of the arc: alpha+beta passive, alpha-beta active"),
        ("s_sign", "-", "=IF(psi_rad>=0,1,-1)", v(lambda: float(fam.s)),
         "+1 arcs concave downward (centre below), -1 concave upward"),
        ("theta_w", "rad", "=ABS(psi_rad)", v(lambda: fam.theta_w), "arc angle at the wall"),
        ("sin_theta_w", "-", "=SIN(theta_w)", v(lambda: math.sin(fam.theta_w)), "sin theta_w"),
    ]
    if hop:
        rows += [
            ("sin_alpha", "-", "=SIN(alpha_rad)", v(lambda: math.sin(fam.alpha)), "sin alpha"),
            ("cos_alpha", "-", "=COS(alpha_rad)", v(lambda: math.cos(fam.alpha)), "cos alpha"),
            ("r_top_m", "m", "=height_m/COS(alpha_rad)", v(lambda: float(sc.r[0])),
             "wall length from the apex to the top of the wall"),
            ("r_end_m", "m",
             "=IF(outlet_half_width_m>0,outlet_half_width_m/SIN(alpha_rad),apex_cutoff*r_top_m)",
             v(lambda: float(sc.r[-1])),
             "wall length from the apex to the last arc (outlet or cut-off)"),
            ("ratio_total", "-", "=r_end_m/r_top_m", v(lambda: float(sc.r[-1] / sc.r[0])),
             "r_end / r_top (geometric spacing ratio over the march)"),
        ]
    else:
        rows += [
            ("r_top_m", "m", "=height_m", v(lambda: float(sc.r[0])),
             "height of the first arc's wall contact"),
            ("r_end_m", "m", 0.0, v(lambda: float(sc.r[-1])), "the base"),
        ]
    rows += grid_scalars(lay, sc, ("=2*PI()" if lay.axisymmetric else 2.0,
                                   "from one radian (3D) or one half (2D) to the whole vessel"))
    rows += [
        ("check_friction", "-", '=IF(phi_w_deg<=phi_deg,"OK","phi_w_deg must not exceed phi_deg")',
         v(lambda: "OK"), "wall friction at most internal friction?"),
    ]
    if hop:
        rows.append(("check_geometry", "-",
                     '=IF(AND(theta_w<PI()/2,outlet_half_width_m<height_m*TAN(alpha_rad)),"OK",'
                     '"alpha+beta must be below 90 deg and the outlet below the top half-width")',
                     v(lambda: "OK"), "hopper geometry valid?"))
    return rows


def contact_scalars(sc: Scene | None) -> list:
    """Derived rows of the friction angles, the material ratio, the wall contact angle, the
    tensile parameter, the unit weight and the top stress (docs/theory.md section 2), shared by
    the centred and the annular models."""
    def v(f):
        return None if sc is None else f()

    def delta():
        return mohr_angle_delta(sc.inputs["phi_deg"], sc.inputs["phi_w_deg"])

    return [
        ("phi_rad", "rad", "=RADIANS(phi_deg)", v(lambda: math.radians(sc.inputs["phi_deg"])),
         "internal friction angle"),
        ("phi_w_rad", "rad", "=RADIANS(phi_w_deg)",
         v(lambda: math.radians(sc.inputs["phi_w_deg"])), "wall friction angle"),
        ("J_ratio", "-", "=IF(AND(ISNUMBER(J),J<>0),J,(1+SIN(phi_rad))/(1-SIN(phi_rad)))",
         v(lambda: sc.J), "material ratio J: input J, else (empty or 0, as the QBasic prompt) "
                          "Mohr-Coulomb (1+sin phi)/(1-sin phi)"),
        ("k_ratio", "-", '=IF(state="passive",J_ratio,1/J_ratio)', v(lambda: sc.k_ratio),
         "sigma_theta'/sigma_R': J passive, 1/J active"),
        ("Delta_rad", "rad", "=IF(phi_w_deg=0,0,ASIN(MIN(1,SIN(phi_w_rad)/SIN(phi_rad))))",
         v(delta), "Delta = asin(sin phi_w / sin phi)"),
        ("beta_rad", "rad",
         '=IF(state="passive",0.5*(phi_w_rad+Delta_rad),0.5*(Delta_rad-phi_w_rad))',
         v(lambda: sc.beta),
         "wall contact angle beta: (phi_w+Delta)/2 passive, (Delta-phi_w)/2 active"),
        ("beta_deg", "deg", "=DEGREES(beta_rad)", v(lambda: math.degrees(sc.beta)),
         "beta in degrees"),
        ("cos_beta", "-", "=COS(beta_rad)", v(lambda: math.cos(sc.beta)), "cos beta"),
        ("sin_beta", "-", "=SIN(beta_rad)", v(lambda: math.sin(sc.beta)), "sin beta"),
        ("T_Pa", "Pa", "=IF(cohesion_Pa=0,0,cohesion_Pa/TAN(phi_rad))", v(lambda: sc.T),
         "tensile parameter T = c / tan phi"),
        ("gamma_N_m3", "N/m3", "=rho_kg_m3*g", v(lambda: sc.gamma), "unit weight rho g"),
        ("sigma_top_eff_Pa", "Pa", "=surcharge_Pa+T_Pa", v(lambda: sc.sigma_top_eff),
         "effective radial stress on the first arc: surcharge + T"),
    ]


def grid_scalars(lay: Layout, sc: Scene | None, vessel_factor: tuple,
                 n_arcs_note: str = "march steps in this layout (fixed)") -> list:
    """Derived rows of the grid and its checks, shared by the centred and the annular models:
    the vessel factor (``(formula, meaning)``), the layout's grid, the largest Courant number
    and the stability and grid checks."""
    def v(f):
        return None if sc is None else f()

    return [
        ("vessel_factor", "-", vessel_factor[0], v(lambda: sc.vessel_factor), vessel_factor[1]),
        ("n_cells_layout", "-", lay.n_cells, float(lay.n_cells),
         "cells per arc in this layout (fixed)"),
        ("n_arcs_layout", "-", lay.n_arcs, float(lay.n_arcs), n_arcs_note),
        ("max_courant", "-", f"=MAX(March!{_A(lay.col_summary0 + 6, MARCH_ROW0)}:"
         f"{_A(lay.col_summary0 + 6, lay.last_row - 1)})", v(lambda: _max_courant(sc)),
         "largest Courant number of the march (stable below 1)"),
        ("check_stability", "-", '=IF(max_courant<=1,"OK","UNSTABLE: regenerate with more arcs")',
         v(lambda: "OK" if _max_courant(sc) <= 1.0 else "UNSTABLE: regenerate with more arcs"),
         "explicit march stable?"),
        ("check_grid", "-", '=IF(AND(n_cells=n_cells_layout,n_arcs=n_arcs_layout),"OK",'
         '"n_cells/n_arcs differ from the layout: regenerate")', v(lambda: "OK"),
         "grid inputs match the layout?"),
    ]


def _max_courant(scene: Scene) -> float:
    """Largest Courant number of the explicit march on the scene's grid. [-]"""
    A, B, _, dr = coefficients(scene)
    return max(float(np.max(courant_numbers(A[i], B[i], dr[i]))) for i in range(dr.size))


def _face_formulas(lay: Layout, f: int):
    row = lay.face_row0 + f
    ref = {n: _a(_fcol(n), row) for n in FACE_COLUMNS}
    hop = lay.kind == HOPPER
    L = "sin_alpha" if hop else "half_width_m"
    out = {
        "f": f,
        "eta": f"={ref['f']}*(1/n_cells_layout)" if f < lay.n_cells else 1.0,
        "theta_rad": f"={ref['eta']}*theta_w",
        "q": f"=IF(theta_w=0,{ref['eta']},SIN({ref['eta']}*theta_w)/sin_theta_w)",
        "c": f"=IF(theta_w=0,0,2*SIN(0.5*theta_w*(1+{ref['eta']}))"
        f"*SIN(0.5*theta_w*(1-{ref['eta']}))"
        f"/sin_theta_w)",
        "z_r": f"=sin_alpha*{ref['q']}" if hop else 0.0,
        "x_r": f"=cos_alpha+s_sign*sin_alpha*{ref['c']}" if hop else 1.0,
        "h": f"=COS({ref['theta_rad']})*{ref['x_r']}+s_sign*SIN({ref['theta_rad']})*{ref['z_r']}",
        "m": f"=COS({ref['theta_rad']})*{ref['z_r']}-s_sign*SIN({ref['theta_rad']})*{ref['x_r']}",
        "b_hat": f"=-(s_sign*{ref['h']}*SIN({ref['theta_rad']})*k_ratio"
        f"+{ref['m']}*COS({ref['theta_rad']}))",
        "z_face_m": f"={L}*{ref['q']}",
        "x_face_m": f"=cos_alpha+s_sign*sin_alpha*{ref['c']}" if hop else 0.0,
        "b_unit": f"={ref['z_face_m']}*{ref['b_hat']}" if lay.axisymmetric else f"={ref['b_hat']}",
    }
    return [out[n] for n in FACE_COLUMNS]


def _series_d_minus_sin(d: str) -> str:
    """``d - sin d`` by its Taylor series (12 terms, as psarc.geometry.one_minus_sinc_cubed)."""
    terms = []
    for n in range(12):
        p = 2 * n + 3
        terms.append(f"{'-' if n % 2 else '+' if n else ''}{d}^{p}/FACT({p})")
    return "".join(terms)


def _cell_formulas(lay: Layout, j: int):
    row = lay.cell_row0 + j
    fa, fb = lay.face_row0 + j, lay.face_row0 + j + 1
    F = {n: (_A(_fcol(n), fa), _A(_fcol(n), fb)) for n in FACE_COLUMNS}
    ref = {n: _a(_ccol(lay, n), row) for n in _cell_columns(lay)}
    za, zb = F["z_face_m"]
    out = {
        "j": j,
        "eta_mid": f"=0.5*({F['eta'][0]}+{F['eta'][1]})",
        "a_unit": (f"=0.5*{zb}*{zb}-0.5*{za}*{za}" if lay.axisymmetric else f"={zb}-{za}"),
    }
    if lay.kind == HOPPER:
        xa, xb = F["x_face_m"]
        ta, tb = F["theta_rad"]
        d = ref["dtheta"]
        out.update({
            "tri": f"=0.5*({xa}*{zb}-{za}*{xb})",
            "tri_moment": f"={ref['tri']}*({za}+{zb})/3",
            "dtheta": f"={tb}-{ta}",
            "chord": f"=SQRT(({zb}-{za})^2+({xb}-{xa})^2)",
            "z_mid": f"=0.5*({za}+{zb})",
            "n_z": f"=SIN({ref['eta_mid']}*theta_w)",
            "sin_half": f"=SIN(0.5*{d})",
            "R_seg": f"=IF({d}=0,0,{ref['chord']}/(2*{ref['sin_half']}))",
            "d_minus_sin": f"=IF(ABS({d})<0.5,{_series_d_minus_sin(d)},{d}-SIN({d}))",
            "seg_area": f"=IF({d}=0,0,0.5*{ref['R_seg']}*{ref['R_seg']}*{ref['d_minus_sin']})",
            "seg_moment": (f"=IF({d}=0,0,{ref['seg_area']}*{ref['z_mid']}+{ref['R_seg']}^3*"
                           f"(2/3*{ref['sin_half']}^3-COS(0.5*{d})*0.5*{ref['d_minus_sin']})*{ref['n_z']})"),
            "fan_area": f"={ref['tri']}+s_sign*{ref['seg_area']}",
            "fan_moment": f"={ref['tri_moment']}+s_sign*{ref['seg_moment']}",
            "v_unit": f"={ref['fan_moment']}" if lay.axisymmetric else f"={ref['fan_area']}",
        })
    else:
        out["v_unit"] = f"={ref['a_unit']}"
    return [out[n] for n in _cell_columns(lay)]


def _face_values(scene: Scene) -> np.ndarray:
    """Values of the face table, shape (N+1, len(FACE_COLUMNS)), computed as psarc does."""
    fam, ef = scene.family, scene.eta_faces
    tw = fam.theta_w
    th = fam.theta(ef)
    q, c = _sin_ratio(ef, tw), _cos_ratio(ef, tw)
    z_r, x_r = fam.r_derivatives(ef)
    st, ct = np.sin(th), np.cos(th)
    h = ct * x_r + fam.s * st * z_r
    m = ct * z_r - fam.s * st * x_r
    b_hat = fam.flux_coefficient_2d(ef, scene.k_ratio)
    z1, x1 = fam.points(1.0, ef)
    if fam.kind == SILO:
        x1 = np.zeros_like(ef)
    b_unit = fam.flux_coefficient(1.0, ef, scene.k_ratio)
    cols = [np.arange(ef.size, dtype=float), ef, th, q, c, z_r, x_r, h, m, b_hat, z1, x1, b_unit]
    return np.column_stack(cols)


def _cell_values(scene: Scene) -> np.ndarray:
    """Values of the cell table (same columns as the formulas), computed as psarc does."""
    fam, ef = scene.family, scene.eta_faces
    a_unit = fam.projected_area(1.0, ef)
    cols = [np.arange(ef.size - 1, dtype=float), scene.eta_centres, a_unit]
    if fam.kind == HOPPER:
        z, x = fam.points(1.0, ef)
        za, xa, zb, xb = z[:-1], x[:-1], z[1:], x[1:]
        tri = 0.5 * (xa * zb - za * xb)
        dth = np.diff(fam.theta(ef))
        chord = np.hypot(zb - za, xb - xa)
        n_z = np.sin(fam.theta(scene.eta_centres))
        z_mid = 0.5 * (za + zb)
        sh = np.sin(0.5 * dth)
        with np.errstate(divide="ignore", invalid="ignore"):
            R = np.where(dth != 0.0, chord / (2.0 * sh), 0.0)
        from ..geometry import one_minus_sinc_cubed
        dms = one_minus_sinc_cubed(dth)
        seg, seg_moment = segment_area_and_moment(chord * chord, dth, z_mid, n_z, chord)
        area, moment = fam._unit_fan(ef)
        cols += [tri, tri * (za + zb) / 3.0, dth, chord, z_mid, n_z, sh, R, dms, seg, seg_moment,
                 area, moment, moment if fam.axisymmetric else area]
    else:
        cols.append(a_unit)
    return np.column_stack(cols)


# ---------------------------------------------------------------------------------------------
# March sheet
# ---------------------------------------------------------------------------------------------
def _march_headers(lay: Layout):
    n = lay.n_cells
    heads = ["arc", "r [m]", "dr [m]", "x_w [m]", "z_w [m]"]
    heads += [f"sigma_R' cell {j} [Pa]" for j in range(n)]
    force_unit = "[N]" if lay.axisymmetric else "[N/m]"
    heads += [h.replace("[N]", force_unit) for _, h in SUMMARY_COLUMNS]
    a_unit = "[m2/rad]" if lay.axisymmetric else "[m]"
    b_unit = "[m]" if lay.axisymmetric else "[-]"
    w_unit = "[N/rad]" if lay.axisymmetric else "[N/m]"
    f_unit = "[N/m/rad]" if lay.axisymmetric else "[N/m2]"
    heads += [f"A cell {j} {a_unit}" for j in range(n)]
    heads += [f"B face {f} {b_unit}" for f in range(n + 1)]
    heads += [f"flux face {f} {f_unit}" for f in range(n + 1)]
    heads += [f"W cell {j} {w_unit}" for j in range(n)]
    groups = {
        1: "grid and wall contact",
        lay.col_sigma0: "effective radial stress per cell (crown to wall)",
        lay.col_summary0: "wall and axis stresses",
        lay.col_A0: "projected cell areas A = a_unit r^p",
        lay.col_B0: "side-flux coefficients B (upper arc of the step)",
        lay.col_flux0: "side fluxes B sigma_upwind",
        lay.col_W0: "cell weights over the step",
    }
    return heads, groups


def march_stress_formulas(lay: Layout, i: int) -> list:
    """March row ``i`` from the first stress column to the Courant number: the explicit step
    (docs/theory.md 5.2) cell by cell, the wall and axis stresses, the vertical force and the
    step's largest Courant number (shared by the centred and the annular models)."""
    n, row = lay.n_cells, lay.march_row(i)
    S = [_a(lay.col_sigma0 + j, row) for j in range(n)]
    Acol = [_a(lay.col_A0 + j, row) for j in range(n)]
    Bcol = [_a(lay.col_B0 + f, row) for f in range(n + 1)]
    if i == 0:
        out = ["=sigma_top_eff_Pa"] * n
    else:
        def pr(col):
            return _a(col, row - 1)
        out = [f"=({pr(lay.col_A0 + j)}*{pr(lay.col_sigma0 + j)}+{pr(3)}*"
               f"({pr(lay.col_flux0 + j + 1)}-{pr(lay.col_flux0 + j)})+{pr(lay.col_W0 + j)})"
               f"/{Acol[j]}" for j in range(n)]
    sw = S[-1]
    out += [f"={sw}-T_Pa", f"=k_ratio*{sw}-T_Pa",
            f"=k_ratio*{sw}*cos_beta*cos_beta+{sw}*sin_beta*sin_beta-T_Pa",
            f"=ABS(k_ratio*{sw}-{sw})*sin_beta*cos_beta",
            f"={S[0]}-T_Pa",
            f"=vessel_factor*SUMPRODUCT({Acol[0]}:{Acol[-1]},{S[0]}:{S[-1]})"]
    if i == lay.n_arcs:
        out.append(None)
    else:
        terms = [f"{_a(3, row)}*(MAX(0,-{Bcol[j + 1]})+MAX(0,{Bcol[j]}))/{Acol[j]}"
                 for j in range(n)]
        out.append(f"=MAX({','.join(terms)})")
    return out


def _march_formulas(lay: Layout, i: int):
    """Formulas of March row ``i`` (arc i), as a list over all columns."""
    n, row = lay.n_cells, lay.march_row(i)
    last = i == lay.n_arcs
    hop = lay.kind == HOPPER
    r = _a(2, row)
    r_next = _a(2, row + 1)
    S = [_a(lay.col_sigma0 + j, row) for j in range(n)]
    Bcol = [_a(lay.col_B0 + f, row) for f in range(n + 1)]
    cell = lambda name, j: "Derived!" + _A(_ccol(lay, name), lay.cell_row0 + j)  # noqa: E731
    face = lambda name, f: "Derived!" + _A(_fcol(name), lay.face_row0 + f)  # noqa: E731

    if last:
        r_f = "=r_end_m"
    elif i == 0:
        r_f = "=r_top_m"
    else:
        lin = f"r_top_m+A{row}*((r_end_m-r_top_m)/n_arcs_layout)"
        r_f = (f'=IF(spacing="uniform",{lin},r_top_m*ratio_total^(A{row}/n_arcs_layout))'
               if hop else f"={lin}")
    out = [i, r_f, None if last else f"={r}-{r_next}",
           f"={r}*cos_alpha" if hop else f"={r}", f"={r}*sin_alpha" if hop else "=half_width_m"]
    out += march_stress_formulas(lay, i)
    # projected areas
    power = {
        (SILO, False): "",
        (SILO, True): "",
        (HOPPER, False): f"*{r}",
        (HOPPER, True): f"*{r}^2",
    }
    out += [f"={cell('a_unit', j)}{power[(lay.kind, lay.axisymmetric)]}" for j in range(n)]
    if last:
        out += [None] * (3 * n + 2)
        return out
    bpow = f"*{r}" if (hop and lay.axisymmetric) else ""
    out += [f"={face('b_unit', f)}{bpow}" for f in range(n + 1)]
    for f in range(n + 1):
        left = "0" if f == 0 else S[f - 1]
        right = "0" if f == n else S[f]
        out.append(f"={Bcol[f]}*IF({Bcol[f]}<=0,{left},{right})")
    if not hop:
        wf = [f"=gamma_N_m3*({cell('v_unit', j)}*({r}-{r_next}))" for j in range(n)]
    else:
        p = 3 if lay.axisymmetric else 2
        wf = [f"=gamma_N_m3*({cell('v_unit', j)}*({r}^{p}-{r_next}^{p}))" for j in range(n)]
    out += wf
    return out


def _march_values(lay: Layout, scene: Scene, sigma_eff: np.ndarray, wall,
                  fluxes=None) -> np.ndarray:
    """Numbers of the March sheet for a result (NaN where the formula model leaves a blank).

    ``fluxes``: the face fluxes of every step (default: the upwind fluxes of
    :func:`psarc.solvers.march.face_fluxes`; the annular models pass theirs)."""
    n, rows = lay.n_cells, lay.n_rows
    A, B, W, dr = coefficients(scene)
    fam = scene.family
    width = lay.col_W0 + n - 1
    out = np.full((rows, width), np.nan)
    r = scene.r
    out[:, 0] = np.arange(rows)
    out[:, 1] = r
    out[:-1, 2] = dr
    out[:, 3] = fam.wall_height(r)
    out[:, 4] = fam.scale(r)
    out[:, lay.col_sigma0 - 1: lay.col_sigma0 - 1 + n] = sigma_eff
    s0 = lay.col_summary0 - 1
    for k, name in enumerate(("sigma_R_Pa", "sigma_theta_Pa", "sigma_w_Pa", "tau_w_Pa",
                              "sigma_R_axis_Pa", "vertical_force_N")):
        out[:, s0 + k] = wall[name].to_numpy()
    out[:-1, s0 + 6] = [np.max(courant_numbers(A[i], B[i], dr[i])) for i in range(dr.size)]
    out[:, lay.col_A0 - 1: lay.col_A0 - 1 + n] = A
    out[:-1, lay.col_B0 - 1: lay.col_B0 + n] = B
    if fluxes is None:
        fluxes = [face_fluxes(B[i], sigma_eff[i]) for i in range(dr.size)]
    out[:-1, lay.col_flux0 - 1: lay.col_flux0 + n] = fluxes
    out[:-1, lay.col_W0 - 1: lay.col_W0 - 1 + n] = W
    return out


# ---------------------------------------------------------------------------------------------
# Workbook assembly (one code path for formulas and values: the same addresses by construction)
# ---------------------------------------------------------------------------------------------
def derived_scalars_sheet(wb: Workbook, scalars, formulas: bool):
    """The Derived sheet with its scalar block: one named cell per ``(name, unit, formula,
    value, meaning)`` row, the formula (formula model) or the value (export)."""
    ws = wb.create_sheet("Derived")
    for col, head in enumerate(("name", "value", "unit", "meaning"), start=1):
        ws.cell(1, col, head).font = _BOLD
    for k, (name, unit, formula, value, meaning) in enumerate(scalars):
        row = DERIVED_ROW0 + k
        ws.cell(row, 1, name)
        if formulas or isinstance(formula, (int, float)):
            ws.cell(row, 2, formula)
        elif value is not None:
            ws.cell(row, 2, value if isinstance(value, str) else float(value))
        ws.cell(row, 3, unit)
        ws.cell(row, 4, meaning)
        if not str(name).startswith("check_"):
            ws.cell(row, 2).number_format = "0.0#######"
        wb.defined_names[name] = DefinedName(name, attr_text=f"Derived!{_A(2, row)}")
        if str(name).startswith("check_"):
            flag_cells(ws, _a(2, row))
    print_setup(ws, landscape=True, title_rows="1:1")
    return ws


def _derived_sheet(wb: Workbook, lay: Layout, scene: Scene, formulas: bool):
    ws = derived_scalars_sheet(wb, _derived_scalars(lay, scene), formulas)
    # face table
    ws.cell(lay.face_row0 - 2, 1, "Faces between cells (f = 0 crown ... N wall); arc r = 1 for a "
            "hopper. B = b_unit (2D, silo 3D) or b_unit r (cone 3D).").font = _BOLD
    for col, (head, unit) in enumerate(zip(FACE_COLUMNS, FACE_UNITS, strict=True), start=1):
        ws.cell(lay.face_row0 - 1, col, f"{head} [{unit}]").font = _BOLD
    fvals = None if formulas else _face_values(scene)
    for f in range(lay.n_cells + 1):
        row_vals = _face_formulas(lay, f) if formulas else fvals[f]
        for col, val in enumerate(row_vals, start=1):
            ws.cell(lay.face_row0 + f, col, _num(val))
    ws.cell(lay.cell_row0 - 2, 1, "Cells (j = 0 crown ... N-1 wall). A = a_unit r^p (p = 0 silo, "
            "1 wedge, 2 cone); W = gamma v_unit (r_i - r_i+1) silo, (r_i^2 - r_i+1^2) wedge, "
            "(r_i^3 - r_i+1^3) cone.").font = _BOLD
    for col, head in enumerate(_cell_columns(lay), start=1):
        ws.cell(lay.cell_row0 - 1, col, head).font = _BOLD
    cvals = None if formulas else _cell_values(scene)
    for j in range(lay.n_cells):
        row_vals = _cell_formulas(lay, j) if formulas else cvals[j]
        for col, val in enumerate(row_vals, start=1):
            ws.cell(lay.cell_row0 + j, col, _num(val))
    ws.column_dimensions["A"].width = 20
    ws.column_dimensions["B"].width = 22
    ws.column_dimensions["D"].width = 60


def march_sheet(wb: Workbook, lay: Layout, heads, groups: dict, rows) -> None:
    """The March sheet: group titles in row 1, column headers in row 2, one row per arc."""
    ws = wb.create_sheet("March")
    for col, text in groups.items():
        ws.cell(1, col, text).font = _BOLD
    for col, head in enumerate(heads, start=1):
        ws.cell(2, col, head).font = _BOLD
    write_arc_rows(ws, lay, rows)
    ws.freeze_panes = ws.cell(MARCH_ROW0, lay.col_sigma0)
    fit_widths(ws, heads, 2)
    number_formats(ws, heads, MARCH_ROW0, lay.last_row)
    # printed: the grid, the stresses and the wall summary (the helper columns A, B, flux
    # and W stay on screen); A4 landscape, fit to width, the two header rows on every page
    print_setup(ws, landscape=True, title_rows="1:2",
                area=f"A1:{get_column_letter(lay.col_A0 - 1)}{lay.last_row}")


def _march_sheet(wb: Workbook, lay: Layout, values: np.ndarray | None):
    heads, groups = _march_headers(lay)
    march_sheet(wb, lay, heads, groups, (_march_formulas(lay, i) for i in range(lay.n_rows))
                if values is None else values)


def _chart_sheet(wb: Workbook, lay: Layout):
    """The wall-stress chart (fits A4 landscape) under the workbook's status cell."""
    ws = wb.create_sheet("Chart")
    ws["A1"] = "Wall normal and shear stress against the height of the wall contact (March sheet)."
    ws["A1"].font = _BOLD
    ws["A2"] = '="status: "&input_status'
    ws["A2"].font = Font(bold=True, size=14)
    ws.merge_cells("A2:P2")  # the whole width of the chart: the status is never clipped
    ws.row_dimensions[2].height = 22.0
    flag_formula_cells(ws, "A2", "MID(A2,9,2)")
    march = wb["March"]
    chart = ScatterChart()
    # a title from a cell (=input_status) is not drawn by LibreOffice 7.4: the status is the
    # large cell A2 right above the chart, red unless OK
    chart.title = f"{lay.case}: wall stresses (status: cell A2 above)"
    chart.style = 13
    chart.x_axis.title = "wall stress [Pa] (compressive positive)"
    chart.y_axis.title = "height of the wall contact x_w [m]"
    chart.x_axis.delete = False
    chart.y_axis.delete = False
    chart.legend.position = "b"
    chart.x_axis.number_format = "#,##0"
    chart.y_axis.number_format = "0.00"
    chart.x_axis.majorGridlines = None
    y = Reference(march, min_col=4, min_row=MARCH_ROW0, max_row=lay.last_row)
    for k, title, colour, dash in ((2, "sigma_w [Pa]", "1F4E79", "solid"),
                                   (3, "tau_w [Pa]", "C55A11", "dash")):
        x = Reference(march, min_col=lay.col_summary0 + k, min_row=MARCH_ROW0, max_row=lay.last_row)
        s = Series(y, x, title=title)
        s.marker.symbol = "none"
        s.graphicalProperties.line.solidFill = colour
        s.graphicalProperties.line.width = 28575  # 2.25 pt
        s.graphicalProperties.line.dashStyle = dash
        s.smooth = False
        chart.series.append(s)
    chart.height, chart.width = 15, 24  # cm: inside A4 landscape's 27.7 x 19 cm print area
    ws.add_chart(chart, "A4")
    print_setup(ws, landscape=True, title_rows=None, area="A1:P34")
    ws.print_options.gridLines = False


def _metadata_sheet(wb: Workbook, lay: Layout, extra: list, scheme: str | None = None):
    from ..cases import get_case as _gc
    ws = wb.create_sheet("metadata")
    rows = [
        ("program", "psarc"),
        ("version", __version__),
        ("case", lay.case),
        ("title", _gc(lay.case).TITLE),
        ("n_cells", lay.n_cells),
        ("n_arcs", lay.n_arcs),
        ("march_rows", lay.n_rows),
        ("scheme", scheme or "explicit conservative upwind march, docs/theory.md section 5 "
                   "(psarc.solvers.march.explicit_march); one March row per arc, top first"),
        ("physics", "reconstruction of the principal stress arc method of O'Neill (2012) from "
                    "its published description (docs/theory.md); not a copy of the thesis "
                    "spreadsheets"),
        ("units", "SI: m, Pa, N (2D per metre of depth); stresses compressive-positive; "
                  "sigma_R' = sigma_R + T is the effective radial stress"),
        ("layout", "spreadsheets/README.md"),
    ] + extra
    write_key_values(ws, rows)
    for row in ws.iter_rows(min_row=2, max_col=2):
        row[1].alignment = Alignment(wrap_text=True, vertical="top")
    print_setup(ws, landscape=False, title_rows="1:1")


def derived_checks(scalars) -> list:
    """The names of the text checks among the Derived scalars (``check_stability``, ...)."""
    return [row[0] for row in scalars if str(row[0]).startswith("check_")]


def _assemble(lay: Layout, scene: Scene, inputs: dict, march_values, extra_meta,
              accuracy: str | None = None) -> Workbook:
    wb = Workbook()
    _inputs_sheet(wb, lay, inputs, formulas=march_values is None,
                  checks=derived_checks(_derived_scalars(lay, None)), accuracy=accuracy)
    _derived_sheet(wb, lay, scene, formulas=march_values is None)
    _march_sheet(wb, lay, march_values)
    _chart_sheet(wb, lay)
    _metadata_sheet(wb, lay, extra_meta)
    wb.calculation.fullCalcOnLoad = True
    return wb
