"""Annular spreadsheet models (insert3d, rathole3d): closed-form arcs, grid, export
(spreadsheets/README.md).

The Arcs sheet computes every arc in closed form instead of unrolling Newton-Raphson
iterations: on a line piece the contact conditions are affine (docs/theory-insert.md I-3c,
Cramer's rule), and on the apex-zone pencil the circle through the wall point ``W(r_a)`` with
the wall normal ``n_w`` and through the inner point ``Q`` has ``R = |g|^2 / (2 n_w . g)``,
``g = W(r_a) - Q``, ``n(theta_a) = n_w - g / R``. These tests check the sheet's formulas,
replicated here line by line, against psarc's Newton-Raphson (``psarc.annular.solve_arc``)
over a sweep of inputs wider than the tested spreadsheets', so no iteration count has to be
trusted. The engine itself is compared in tests/test_spreadsheets_recalc.py.
"""
from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from openpyxl import load_workbook

import psarc
from psarc import material as mat
from psarc.annular import insert_family, rathole_family
from psarc.annular_arcs import LINE, inner_contact_angle, solve_arc
from psarc.geometry import turning_angle
from psarc.spreadsheets.annular import spreadsheet_result, spreadsheet_scene
from psarc.spreadsheets.annular_derived import annular_labels, annular_t_sing
from psarc.spreadsheets.layout import ANNULAR_STEPS, MARCH_ROW0, PIECE_COLUMNS, annular_sheets
from psarc.spreadsheets.rathole import sheet_max_courant
from psarc.spreadsheets.workbooks import formula_workbook, layout_for, to_workbook

#: Closed form against Newton-Raphson: both are exact to round-off; the arcs' condition numbers
#: are modest (turning angles above 0.1 rad in the sweep), observed differences <= 2e-14
#: relative; 1e-12 is the spreadsheet tolerance (tests/spreadsheets_fixtures.py RTOL).
RTOL = 1e-12


def sheet_line_arc(r, alpha, theta_w, piece):
    """Arcs!E..L on a line piece, as the sheet computes them (Cramer's rule, I-3c)."""
    sa, ca = math.sin(alpha), math.cos(alpha)
    nwz, nwx = math.sin(theta_w), math.cos(theta_w)
    dz, dx = piece.direction
    dnz, dnx = nwz - math.sin(piece.theta_c), nwx - math.cos(piece.theta_c)
    det = dz * dnx - dnz * dx
    bz, bx = r * sa - piece.origin[0], r * ca - piece.origin[1]
    l = (bz * dnx - dnz * bx) / det
    R = (dz * bx - bz * dx) / det
    return np.array([l, R, piece.theta_c]), np.array(
        [(sa * dnx - dnz * ca) / det, (dz * ca - sa * dx) / det, 0.0]
    )


def sheet_pencil_arc(t, alpha, theta_w, piece):
    """Arcs!E..L on the apex-zone pencil, as the sheet computes them (closed form)."""
    sa, ca = math.sin(alpha), math.cos(alpha)
    nwz, nwx = math.sin(theta_w), math.cos(theta_w)
    dz, dx = piece.direction
    l = piece.t_hi - t
    gz = piece.shift * sa - piece.origin[0] - l * dz
    gx = piece.shift * ca - piece.origin[1] - l * dx
    ng, gg = nwz * gz + nwx * gx, gz * gz + gx * gx
    R = gg / (2 * ng)
    th = math.atan2(nwz - gz / R, nwx - gx / R)
    R_t = (2 * (gz * dz + gx * dx) * ng - gg * (nwz * dz + nwx * dx)) / (2 * ng ** 2)
    th_t = (math.cos(th) * (-dz + gz * R_t / R) - math.sin(th) * (-dx + gx * R_t / R)) / R
    return np.array([l, R, th]), np.array([-1.0, R_t, th_t])


def assert_arcs_agree(fam, n_per_piece=6):
    for piece in fam.pieces:
        for t in np.linspace(piece.t_hi, piece.t_lo, n_per_piece):
            u, du, _ = solve_arc(float(t), piece, fam.alpha, fam.theta_w, s=fam.s)
            if piece.kind == LINE:
                v, dv = sheet_line_arc(float(piece.wall_label(t)), fam.alpha, fam.theta_w, piece)
            else:
                v, dv = sheet_pencil_arc(float(t), fam.alpha, fam.theta_w, piece)
            scale = np.array([max(1.0, abs(u[1])), abs(u[1]), 1.0])  # l may vanish: length scale R
            np.testing.assert_array_less(
                np.abs(v - u), RTOL * scale + 1e-15, err_msg=f"{piece.name} t={t}"
            )
            dscale = np.array([1.0, max(1.0, abs(du[1])), max(1.0, abs(du[2]))])
            np.testing.assert_array_less(
                np.abs(dv - du), RTOL * dscale, err_msg=f"{piece.name} t={t} d/dt"
            )


def insert_families():
    """Insert families over a sweep: both states, wall and insert friction, insert shapes."""
    out = []
    for state, phi_w, phi_wi, a_deg, apex in itertools.product(
        ("passive", "active"),
        (10.0, 20.0, 25.0),
        (10.0, 20.0, 29.0),
        (20.0, 30.0, 45.0),
        (1.2, 1.5, 2.0),
    ):
        beta = mat.contact_angle(30.0, phi_w, state)
        beta_i = mat.contact_angle(30.0, phi_wi, state)
        alpha, a_i = math.radians(20.0), math.radians(a_deg)
        psi = turning_angle(alpha, beta, state)
        try:
            fam = insert_family(alpha, psi, apex, a_i, 0.3, inner_contact_angle(a_i, beta_i, state),
                                3.0 / math.cos(alpha), beta_inner=beta_i)
        except ValueError:
            continue   # no annulus family for this geometry (psarc refuses it; so does the sheet)
        out.append(fam)
    return out


def test_closed_form_arcs_equal_newton_raphson_over_a_sweep_of_inserts():
    fams = insert_families()
    assert len(fams) > 60 and sum(len(f.pieces) == 3 for f in fams) > 60   # not vacuous
    for fam in fams:
        assert_arcs_agree(fam)


def test_closed_form_arcs_equal_newton_raphson_over_a_sweep_of_rat_holes():
    n = 0
    for phi, phi_w, a_r, b_o in itertools.product(
        (30.0, 40.0), (5.0, 10.0, 20.0), (2.0, 5.0, 10.0), (0.1, 0.2, 0.4)
    ):
        beta = mat.contact_angle(phi, phi_w, "active")
        alpha = math.radians(20.0)
        r_top, r_o = 3.0 / math.cos(alpha), b_o / math.sin(alpha)
        try:
            fam = rathole_family(
                alpha,
                turning_angle(alpha, beta, "active"),
                b_o,
                math.radians(a_r),
                r_top,
                r_o + 1e-3 * (r_top - r_o),
            )
        except ValueError:
            continue
        assert_arcs_agree(fam)
        n += 1
    assert n > 30


def test_grid_rule_ends_on_every_piece_end_and_is_geometric_towards_t_sing():
    scene = spreadsheet_scene("insert3d")
    fam, t = scene.family, scene.r
    assert t.size == sum(ANNULAR_STEPS["insert3d"]) + 1 and np.all(np.diff(t) < 0)
    ends = np.cumsum((0,) + ANNULAR_STEPS["insert3d"])
    np.testing.assert_array_equal(t[ends], [fam.pieces[0].t_hi] + [p.t_lo for p in fam.pieces])
    sing = annular_t_sing(fam)
    # the axis piece is the plain cone's geometric grid shifted by l_0 (t_sing = l_0: R = 0 at r =
    # 0)
    np.testing.assert_allclose(sing[0], fam.pieces[0].shift, rtol=0, atol=1e-14)
    # on the insert piece t_sing is where the insert-contact arc's radius vanishes
    piece = fam.pieces[2]
    _, R = sheet_line_arc(sing[2], fam.alpha, fam.theta_w, piece)[0][:2]
    assert abs(R) < 1e-12 and sing[2] < piece.t_lo
    k = slice(ends[2], ends[3] + 1)
    ratios = (t[k][1:] - sing[2]) / (t[k][:-1] - sing[2])
    np.testing.assert_allclose(ratios, ratios[0], rtol=1e-12)
    np.testing.assert_array_equal(annular_labels(fam, ANNULAR_STEPS["insert3d"], sing), t)


def test_spreadsheet_grid_is_stable_and_psarc_result_is_the_explicit_march():
    for case in ("insert3d", "rathole3d"):
        res = spreadsheet_result(case)
        assert sheet_max_courant(res.scene) <= 1.0
        assert res.meta["n_arcs"] == sum(ANNULAR_STEPS[case])
        if case == "insert3d":
            assert res.meta["max_courant"] == sheet_max_courant(res.scene)
        assert res.wall["sigma_w_Pa"].max() > 1000.0                    # developed stresses
        # the slice balance of psarc (I-7) holds on the sheet's grid
        s = res.slices
        inner = "insert_support_N" if case == "insert3d" else "free_surface_support_N"
        np.testing.assert_allclose(
            s["force_bottom_N"],
            s["force_top_N"] + s["weight_N"] - s["wall_support_N"] - s[inner],
            rtol=1e-10,
            atol=1e-9 * s["force_top_N"].abs().max(),
        )


def test_rathole_sheet_grid_is_psarc_own_grid_rule():
    """The rat hole's sheet follows psarc's grid rule (docs/theory-insert.md I-11): at the
    default inputs its 8 x 28 grid is psarc's own automatic grid; the first N steps give the
    jump cell (cell i in step i) the Courant number 1, the rest at most 1; and the faces are of
    equal crossing time on the top arc."""
    from psarc.cases.rathole3d import jump_arc
    from psarc.scene import coefficients
    from psarc.solve import build_scene
    from psarc.solvers.march import courant_numbers

    scene = spreadsheet_scene("rathole3d")
    n = scene.n_cells
    own = build_scene("rathole3d", **{k: v for k, v in scene.inputs.items() if k != "n_arcs"})
    np.testing.assert_array_equal(scene.r, own.r)
    np.testing.assert_array_equal(scene.eta_faces, own.eta_faces)
    A, B, _, dr = coefficients(scene)
    nu = courant_numbers(A[:-1], B, dr[:, None])
    np.testing.assert_allclose(nu[np.arange(n), np.arange(n)], 1.0, rtol=0, atol=1e-12)
    assert 1.0 < nu[:n].max() < 1.1 and nu[n:].max() <= 0.8      # implicit above, explicit below
    res = spreadsheet_result("rathole3d")
    assert jump_arc(res.scene) == n and res.meta["max_courant"] == nu.max()
    # another input: the same rule with n_arcs - n_cells steps below the arrival arc
    other = spreadsheet_scene("rathole3d", phi_w_deg=15.0)
    assert other.r.size == scene.r.size and sheet_max_courant(other) <= 1.0


def test_export_of_psarc_own_grid_uses_the_annular_layout(tmp_path):
    res = psarc.solve("rathole3d", cohesion_Pa=2000.0, rathole_half_angle_deg=5.0, n_cells=6)
    wb = load_workbook(to_workbook(res, tmp_path / "r.xlsx"), data_only=True)
    assert wb.sheetnames == list(annular_sheets("rathole3d"))
    n, rows = 6, res.scene.r.size
    lay = layout_for("rathole3d", n, rows - 1, steps=(rows - 1,))
    block = np.array(
        [
            [c.value for c in r]
            for r in wb["March"].iter_rows(
                min_row=MARCH_ROW0,
                max_row=lay.last_row,
                min_col=lay.col_sigma0,
                max_col=lay.col_sigma0 + n - 1,
            )
        ],
        dtype=float,
    )
    # openpyxl stores 16 significant digits
    np.testing.assert_allclose(
        block - res.scene.T,
        res.field["sigma_R_Pa"].to_numpy().reshape(rows, n),
        rtol=1e-15,
        atol=1e-15 * res.scene.T,
    )
    derived = list(wb["Derived"].iter_rows(min_row=lay.piece_row0, max_row=lay.piece_row0,
                                           max_col=len(PIECE_COLUMNS), values_only=True))[0]
    assert derived[PIECE_COLUMNS.index("n_steps")] == rows - 1
    t = [
        r[0]
        for r in wb["Arcs"].iter_rows(
            min_row=MARCH_ROW0, max_row=lay.last_row, min_col=3, max_col=3, values_only=True
        )
    ]
    np.testing.assert_allclose(
        t, res.scene.r, rtol=1e-15, atol=0
    )  # openpyxl: 16 significant digits


def test_annular_errors():
    with pytest.raises(ValueError, match="case must be one of insert3d, rathole3d"):
        spreadsheet_scene("cone3d")
    with pytest.raises(
        ValueError, match=r"n_arcs must equal the sum of the steps per piece \(70, 32, 65\)"
    ):
        spreadsheet_scene("insert3d", n_arcs=100)
    with pytest.raises(
        ValueError, match="steps must give at least 1 step for each of the 3 arc pieces"
    ):
        spreadsheet_scene("insert3d", steps=(50, 50))
    with pytest.raises(
        ValueError,
        match=r"steps=\(10, 5, 10\) make the explicit march of the spreadsheet "
        r"unstable.*give more steps",
    ):
        formula_workbook("insert3d", steps=(10, 5, 10))
    with pytest.raises(
        ValueError, match=r"n_arcs must equal the sum of the steps per piece \(28,\)"
    ):
        layout_for("rathole3d", 8, 10)
    with pytest.raises(ValueError, match=r"steps must give the one piece of the rat hole"):
        spreadsheet_scene("rathole3d", steps=(20, 8))
    # the rat hole's grid is psarc's rule: its refusal of too few steps below the arrival arc
    with pytest.raises(ValueError, match=r"n_arcs=12 makes the explicit march unstable.*"
                                         r"use n_arcs=28"):
        formula_workbook("rathole3d", steps=(12,))
    with pytest.raises(ValueError, match="cohesion_Pa is required"):
        formula_workbook("rathole3d", cohesion_Pa=None)
    with pytest.raises(ValueError, match="give exactly one of rathole_half_angle_deg"):
        formula_workbook("rathole3d", rathole_top_diameter_m=0.9, rathole_half_angle_deg=5.0)
