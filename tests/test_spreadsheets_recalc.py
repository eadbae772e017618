"""A real spreadsheet engine (LibreOffice headless) computes what psarc computes.

The committed formula workbooks ``spreadsheets/<case>.xlsx`` are recalculated by LibreOffice
(once per session, tests/spreadsheets_fixtures.py); their March sheets must equal psarc's
explicit march (psarc.solve.march_scene) on the same inputs and grid, cell by cell, and the
psarc export of the same result must diff clean against them with xlsx_diff.
"""
from __future__ import annotations

import numpy as np
import pytest
from spreadsheets_fixtures import (
    ATOL,
    CASES,
    RTOL,
    VARIANTS,
    changed_input,
    read_block,
    read_inputs,
    read_march,
)

import psarc
from psarc.solve import build_scene, march_scene
from psarc.solvers.march import face_fluxes
from psarc.spreadsheets.diff import compare_workbooks, format_report
from psarc.spreadsheets.diff import main as xlsx_diff_main
from psarc.spreadsheets.layout import ANNULAR_CASES
from psarc.spreadsheets.recalc import RecalcError, recalculate
from psarc.spreadsheets.workbooks import to_workbook

ANNULAR_DIFF_ATOL = 1e-10

WALL_COLUMNS = ("sigma_R_Pa", "sigma_theta_Pa", "sigma_w_Pa", "tau_w_Pa", "sigma_R_axis_Pa",
                "vertical_force_N")


def assert_cells(actual, expected, what: str, col0: int, row0: int = 3, row_floor: bool = False):
    """Cell-by-cell |a - e| <= ATOL + RTOL |e|; the message names the first failing address.

    ``row_floor``: the relative tolerance also applies to the row's largest magnitude (for
    quantities that vanish in exact arithmetic on some faces and are computed as differences
    of terms of the row's size: B and the fluxes at the apex-zone wall point, annular cases).
    """
    from openpyxl.utils import get_column_letter
    actual = np.atleast_2d(np.asarray(actual, dtype=float).T).T if np.ndim(actual) == 1 else actual
    expected = (
        np.atleast_2d(np.asarray(expected, dtype=float).T).T if np.ndim(expected) == 1 else expected
    )
    assert actual.shape == expected.shape, (what, actual.shape, expected.shape)
    scale = np.abs(expected)
    if row_floor:
        scale = scale + np.max(np.abs(expected), axis=1, keepdims=True)
    bad = ~(np.abs(actual - expected) <= ATOL + RTOL * scale)
    if bad.any():
        i, j = np.argwhere(bad)[0]
        raise AssertionError(f"{what}: {bad.sum()} cell(s) differ; first March!"
                             f"{get_column_letter(col0 + j)}{row0 + i}: engine {actual[i, j]!r} "
                             f"vs psarc {expected[i, j]!r}")


def assert_weights(actual, expected, scale, what: str, col0: int, row0: int = 3):
    """Cell weights: |a - e| <= ATOL + RTOL (|e| + scale), ``scale`` the conditioning floor."""
    from openpyxl.utils import get_column_letter
    bad = ~(np.abs(actual - expected) <= ATOL + RTOL * (np.abs(expected) + scale))
    if bad.any():
        i, j = np.argwhere(bad)[0]
        raise AssertionError(f"{what}: {bad.sum()} cell(s) differ; first March!"
                             f"{get_column_letter(col0 + j)}{row0 + i}: engine {actual[i, j]!r} "
                             f"vs psarc {expected[i, j]!r} (floor {RTOL * scale[i, j]:.3g})")


def shoelace_scale(scene):
    """Conditioning floor of the annular cell weights W_ij [N/rad]: gamma times the sum of the
    magnitudes of the products in the shoelace sum (docs/theory-insert.md I-5) and of the two
    segment moments.

    The quadrilateral moment is a sum of products of absolute co-ordinates, of size
    z |p|^2 (|p| the distance from the hopper apex), while a thin cell's moment is z L h (L, h
    its length and thickness): the face points, computed with a rounding of eps |p| by psarc
    (Newton-Raphson, numpy) and by the engine (closed forms, its own sin/cos), give weights that
    agree only to about eps |p|^2 / (L h) relative: perturbing psarc's face points by one ulp
    changes W by up to 5e-11 (insert) and 5e-10 (rat hole) relative. Measured engine against
    psarc: up to 8e-11 relative in the last rat-hole cells and the apex-zone wall cells (every
    pencil arc passes through W(r_a): slivers), but at most 9e-14 of this scale, so 1e-12 of it
    keeps a margin of 10. The stresses do not inherit it: they divide W by A, which is not thin
    (they agree to 1e-13).
    """
    fam, t, ef = scene.family, scene.r, scene.eta_faces
    z, x = fam.points(t, ef)
    zl, xl, zu, xu = z[1:], x[1:], z[:-1], x[:-1]
    verts = [
        (zl[:, :-1], xl[:, :-1]),
        (zl[:, 1:], xl[:, 1:]),
        (zu[:, 1:], xu[:, 1:]),
        (zu[:, :-1], xu[:, :-1]),
    ]
    quad = (
        sum(
            np.abs(verts[k][0] + verts[(k + 1) % 4][0])
            * (
                np.abs(verts[k][0] * verts[(k + 1) % 4][1])
                + np.abs(verts[(k + 1) % 4][0] * verts[k][1])
            )
            for k in range(4)
        )
        / 6.0
    )
    seg = np.abs(fam._segment_moments(t, ef))
    return scene.gamma * (quad + seg[:-1] + seg[1:])


def annular_matches_psarc(path, case):
    """Annular models: every Arcs and March column against psarc on the sheet's grid."""
    from psarc.solve import march_annular
    from psarc.spreadsheets.annular import _arcs_values, annular_fluxes, spreadsheet_result
    from psarc.spreadsheets.rathole import update_values
    lay, data = read_march(path, case)
    _, arcs = read_march(path, case, "Arcs")
    inputs = read_inputs(path)
    res = spreadsheet_result(case, steps=lay.steps, **inputs)
    scene = res.scene
    sb = scene.T / scene.k_ratio if case == "rathole3d" else None
    sigma, _, _, A, B, W, dr = march_annular(scene, sb)
    n = lay.n_cells
    assert scene.r.size == lay.n_rows and scene.n_cells == n
    # the arcs: closed forms in the sheet, Newton-Raphson in psarc (lengths in m, angles in rad)
    expected_arcs = _arcs_values(lay, scene)
    assert_cells(arcs, expected_arcs, "Arcs", 1)
    assert_cells(data[:, 1], scene.r, "t", 2)
    assert_cells(data[:-1, 2], dr, "dt", 3)
    assert_cells(data[:, 3], scene.family.wall_height(scene.r), "x_w", 4)
    # stresses: sigma' and the columns sigma' - T scale with sigma' (floor RTOL T)
    T = scene.T
    got = data[:, lay.col_sigma0 - 1: lay.col_sigma0 - 1 + n]
    assert_cells(got, sigma, "sigma_R'", lay.col_sigma0)
    for k, name in enumerate(WALL_COLUMNS):
        col = lay.col_summary0 + k
        exp = res.wall[name].to_numpy()
        floor = T if name.endswith("_Pa") else 0.0
        assert np.all(np.abs(data[:, col - 1] - exp) <= ATOL + RTOL * (np.abs(exp) + floor)), name
    assert_cells(data[:, lay.col_A0 - 1: lay.col_A0 - 1 + n], A, "A", lay.col_A0)
    # B = 0 exactly at the apex zone's fixed wall point (dz/dt = dx/dt = 0) and on the axis; the
    # computed values there are rounding residues of terms of the row's size, either sign
    assert_cells(data[:-1, lay.col_B0 - 1: lay.col_B0 + n], B, "B", lay.col_B0, row_floor=True)
    if case == "rathole3d":   # the locally implicit update: Phi, then keep, out, imp
        phi, coef = update_values(scene, sigma)
        # keep and imp are rounding residues of either sign in the jump cell (Courant number
        # 1): relative to the row's largest value, as B
        assert_cells(data[:-1, lay.col_flux0 - 1: lay.col_flux0 + n], phi, "Phi", lay.col_flux0,
                     row_floor=True)
        assert_cells(data[:-1, lay.col_keep0 - 1: lay.col_imp0 + n - 1], coef, "keep/out/imp",
                     lay.col_keep0, row_floor=True)
        rathole_grid_matches_psarc(path, lay, scene)
    else:
        assert_cells(
            data[:-1, lay.col_flux0 - 1 : lay.col_flux0 + n],
            annular_fluxes(scene, B, sigma),
            "flux",
            lay.col_flux0,
            row_floor=True,
        )
    assert_weights(
        data[:-1, lay.col_W0 - 1 : lay.col_W0 - 1 + n], W, shoelace_scale(scene), "W", lay.col_W0
    )
    return res, data, lay


def rathole_grid_matches_psarc(path, lay, scene):
    """The rat hole's Faces and Courant sheets against psarc's grid rule (I-11): the samples,
    their integrals, the bracketing sample of every face and label (MATCH: the same integer)
    and the faces and labels themselves."""
    from psarc.cases.rathole3d import FACE_SAMPLES
    from psarc.spreadsheets.layout import COURANT_SAMPLES
    from psarc.spreadsheets.rathole import (
        FACE_HEADS,
        FACE_SAMPLE_COL0,
        FACE_SAMPLE_HEADS,
        LABEL_COL0,
        LABEL_HEADS,
        courant_values,
        faces_values,
    )
    n = lay.n_cells
    faces, samples = faces_values(lay, scene)
    got_faces = read_block(path, "Faces", n + 1, 1, len(FACE_HEADS))
    got_samples = read_block(path, "Faces", FACE_SAMPLES + 1, FACE_SAMPLE_COL0,
                             len(FACE_SAMPLE_HEADS))
    assert_cells(got_samples, samples, "Faces samples", FACE_SAMPLE_COL0, row_floor=True)
    np.testing.assert_array_equal(got_faces[:, 2], faces[:, 2])   # the bracketing samples
    assert_cells(got_faces, faces, "Faces", 1)
    csamples, labels = courant_values(lay, scene)
    got = read_block(path, "Courant", COURANT_SAMPLES, 1, csamples.shape[1])
    keep = ~np.isnan(csamples[0])            # the blank columns between the tables
    assert_cells(got[:, keep], csamples[:, keep], "Courant samples", 1, row_floor=True)
    got_labels = read_block(path, "Courant", lay.n_below + 1, LABEL_COL0, len(LABEL_HEADS))
    np.testing.assert_array_equal(got_labels[:, 2], labels[:, 2])
    assert_cells(got_labels, labels, "Courant labels", LABEL_COL0)


def march_matches_psarc(path, case):
    """Compare every March column of a recalculated workbook with psarc on its own inputs."""
    if case in ANNULAR_CASES:
        return annular_matches_psarc(path, case)
    lay, data = read_march(path, case)
    inputs = read_inputs(path)
    scene = build_scene(case, **inputs)
    sigma, _, A, B, W, dr = march_scene(scene)
    res = psarc.solve(case, **inputs)
    n = lay.n_cells
    assert scene.r.size == lay.n_rows and scene.n_cells == n
    assert_cells(data[:, 1], scene.r, "r", 2)
    assert_cells(data[:-1, 2], dr, "dr", 3)
    assert_cells(data[:, 3], scene.family.wall_height(scene.r), "x_w", 4)
    assert_cells(
        data[:, lay.col_sigma0 - 1 : lay.col_sigma0 - 1 + n], sigma, "sigma_R'", lay.col_sigma0
    )
    for k, name in enumerate(WALL_COLUMNS):
        col = lay.col_summary0 + k
        assert_cells(data[:, col - 1], res.wall[name].to_numpy(), name, col)
    assert_cells(data[:, lay.col_A0 - 1: lay.col_A0 - 1 + n], A, "A", lay.col_A0)
    assert_cells(data[:-1, lay.col_B0 - 1: lay.col_B0 + n], B, "B", lay.col_B0)
    flux = np.array([face_fluxes(B[i], sigma[i]) for i in range(dr.size)])
    assert_cells(data[:-1, lay.col_flux0 - 1: lay.col_flux0 + n], flux, "flux", lay.col_flux0)
    assert_cells(data[:-1, lay.col_W0 - 1: lay.col_W0 - 1 + n], W, "W", lay.col_W0)
    return res, data, lay


@pytest.mark.parametrize("case", CASES)
def test_engine_march_equals_psarc_explicit_march(recalculated, case):
    res, data, lay = march_matches_psarc(recalculated["base"][case], case)
    # not vacuous: the stresses are developed (bottom wall stress well above zero)
    assert res.wall["sigma_w_Pa"].iloc[-1] > 100.0 or res.wall["sigma_w_Pa"].max() > 100.0
    # the sheet's own checks pass at its default inputs
    from openpyxl import load_workbook
    wb = load_workbook(recalculated["base"][case], read_only=True, data_only=True)
    checks = {r[0]: r[1] for r in wb["Derived"].iter_rows(min_row=2, max_col=2, values_only=True)
              if isinstance(r[0], str) and r[0].startswith("check_")}
    wb.close()
    assert len(checks) >= (4 if case in ANNULAR_CASES else 3) and set(checks.values()) == {"OK"}, (
        checks
    )


@pytest.mark.parametrize("name", VARIANTS)
def test_engine_march_equals_psarc_on_other_formula_branches(recalculated, name):
    case, kw = VARIANTS[name]
    path = recalculated["variants"][name]
    given = {k: v for k, v in kw.items() if v is not None and k != "steps"}
    assert {k: read_inputs(path)[k] for k in given} == given
    assert all(k not in read_inputs(path) for k, v in kw.items() if v is None)
    res, _, lay = march_matches_psarc(path, case)
    if "steps" in kw:
        assert lay.steps == kw["steps"]
    assert np.all(np.isfinite(res.wall["sigma_w_Pa"]))


@pytest.mark.parametrize("case", CASES)
def test_export_of_psarc_result_diffs_clean_against_engine(recalculated, case, tmp_path):
    path = recalculated["base"][case]
    if (
        case in ANNULAR_CASES
    ):  # psarc on the sheet's grid (psarc.spreadsheets.annular.spreadsheet_scene)
        from psarc.spreadsheets.annular import spreadsheet_result
        res = spreadsheet_result(case, **read_inputs(path))
    else:
        res = psarc.solve(case, **read_inputs(path))
    exported = to_workbook(res, tmp_path / f"{case}_psarc.xlsx")
    # annular cases: the thin cells' weights agree only to their conditioning floor (see
    # shoelace_scale; measured |dW| <= 7e-13 N/rad), and B and the fluxes at the apex zone's
    # wall point are rounding residues of either sign (|flux| <= 1e-11 N/m/rad measured):
    # a floor of 1e-10 (SI) keeps a margin of 10 and is 1e-6 of the smallest cell weight
    atol = ANNULAR_DIFF_ATOL if case in ANNULAR_CASES else ATOL
    rep = compare_workbooks(path, exported, rtol=RTOL, atol=atol)
    assert rep.identical, format_report(rep)
    by_name = {s.name: s for s in rep.sheets}
    assert set(by_name) >= {"Inputs", "Derived", "March", "metadata"}
    lay = read_march(path, case)[0]
    assert by_name["March"].compared >= lay.n_rows * (2 * lay.n_cells + 12)
    assert by_name["Derived"].compared > 3 * lay.n_cells
    if case == CASES[0]:  # the command line agrees (once: it reads both workbooks again)
        assert (
            xlsx_diff_main([str(path), str(exported), "--rtol", str(RTOL), "--atol", str(ATOL)])
            == 0
        )


@pytest.mark.parametrize("case", ANNULAR_CASES)
def test_command_line_exports_on_the_sheets_grid(recalculated, case, tmp_path):
    """``psarc run CASE --sheet-grid --xlsx`` writes a workbook that diffs clean against the
    recalculated model (psarc's own grid for the annular cases is another layout)."""
    from psarc.cli import main

    path = recalculated["base"][case]
    flags = {"rathole3d": ["--state", "active", "--cohesion-Pa", "2000",
                           "--rathole-half-angle-deg", "5"]}.get(case, [])
    out = tmp_path / "out"
    assert main(["run", case, "--defaults", *flags, "--sheet-grid", "--xlsx", "--no-plots",
                 "--out", str(out)]) == 0
    rep = compare_workbooks(path, out / f"{case}.xlsx", rtol=RTOL, atol=ANNULAR_DIFF_ATOL)
    assert rep.identical and not rep.layout, format_report(rep)
    assert main(["run", case, "--defaults", *flags, "--sheet-grid", "--method", "accurate",
                 "--out", str(tmp_path / "x")]) == 2


@pytest.mark.parametrize("case", CASES)
def test_changed_friction_angle_follows_psarc(recalculated, case):
    name, value = changed_input(case)
    path = recalculated["changed"][case]
    assert read_inputs(path)[name] == value
    res, data, lay = march_matches_psarc(path, case)   # engine == psarc at the changed input
    if case in ANNULAR_CASES:   # the same rows (arc i) of the sheet's grid before and after
        from psarc.spreadsheets.annular import spreadsheet_result
        base = spreadsheet_result(case, **read_inputs(recalculated["base"][case]))
    else:
        base = psarc.solve(case, **read_inputs(recalculated["base"][case]))
    col = lay.col_summary0 + WALL_COLUMNS.index("sigma_w_Pa") - 1
    engine_change = data[:, col] - base.wall["sigma_w_Pa"].to_numpy()
    psarc_change = res.wall["sigma_w_Pa"].to_numpy() - base.wall["sigma_w_Pa"].to_numpy()
    # the change is real (several per cent of the largest wall stress) and the engine follows
    # psarc's change to the comparison tolerance (relative to the stress scale)
    scale = base.wall["sigma_w_Pa"].abs().max()
    assert np.max(np.abs(psarc_change)) > 0.02 * scale
    np.testing.assert_allclose(engine_change, psarc_change, rtol=0, atol=RTOL * scale * 10)
    # the layout's grid stays stable at the changed friction angle
    from openpyxl import load_workbook
    wb = load_workbook(path, read_only=True, data_only=True)
    derived = {r[0]: r[1] for r in wb["Derived"].iter_rows(min_row=2, max_col=2, values_only=True)}
    wb.close()
    assert derived["check_stability"] == "OK" and derived["max_courant"] <= 1.0


# --- the recalculation helper's guards (no engine needed) -----------------------------------
def test_recalc_refuses_output_in_input_folder(tmp_path):
    (tmp_path / "a.xlsx").write_bytes(b"x")
    with pytest.raises(ValueError, match="outdir must differ from the folder"):
        recalculate([tmp_path / "a.xlsx"], tmp_path, engine="/bin/true")


def test_recalc_input_errors(tmp_path):
    (tmp_path / "in").mkdir()
    (tmp_path / "in" / "a.csv").write_text("1")
    with pytest.raises(ValueError, match="must be .xlsx"):
        recalculate([tmp_path / "in" / "a.csv"], tmp_path / "out", engine="/bin/true")
    with pytest.raises(FileNotFoundError, match="not found"):
        recalculate([tmp_path / "in" / "b.xlsx"], tmp_path / "out", engine="/bin/true")
    with pytest.raises(ValueError, match="at least one"):
        recalculate([], tmp_path / "out", engine="/bin/true")
    (tmp_path / "in2").mkdir()
    for d in ("in", "in2"):
        (tmp_path / d / "a.xlsx").write_bytes(b"x")
    with pytest.raises(ValueError, match="distinct file names"):
        recalculate([tmp_path / "in" / "a.xlsx", tmp_path / "in2" / "a.xlsx"], tmp_path / "out",
                    engine="/bin/true")


def test_recalc_detects_missing_output_despite_exit_status_0(tmp_path):
    # soffice --convert-to exits 0 when it fails to load a file; /bin/true does the same
    (tmp_path / "in").mkdir()
    (tmp_path / "in" / "a.xlsx").write_bytes(b"x")
    with pytest.raises(RecalcError, match="missing outputs"):
        recalculate([tmp_path / "in" / "a.xlsx"], tmp_path / "out", engine="/bin/true")


def test_insert_sheet_above_the_apex_arc_is_the_plain_cone(recalculated):
    """Reduction between cases: above the arc through the insert apex (the axis piece) the
    insert model's arcs are the plain cone's, on the plain cone's geometric grid, so the engine's
    wall stresses there equal psarc's cone3d with its outlet at that arc (docs/theory-insert.md
    I-9). The two evaluate the same physics by different formulas (the annular closed forms
    against the centred family's product forms): measured 8e-15 of the peak stress, tolerance
    the spreadsheet's 1e-12 of the peak (near the top the stresses start from 0)."""
    path = recalculated["base"]["insert3d"]
    lay, data = read_march(path, "insert3d")
    inputs = read_inputs(path)
    n_axis = lay.steps[0]
    from psarc.spreadsheets.annular import spreadsheet_scene
    scene = spreadsheet_scene("insert3d", **inputs)
    r_a = scene.family.pieces[1].shift
    cone = {
        k: inputs[k]
        for k in (
            "phi_deg",
            "phi_w_deg",
            "rho_kg_m3",
            "g",
            "alpha_deg",
            "height_m",
            "surcharge_Pa",
            "state",
            "n_cells",
        )
    }
    res = psarc.solve("cone3d", outlet_half_width_m=r_a * np.sin(np.radians(inputs["alpha_deg"])),
                      n_arcs=n_axis, spacing="geometric", **cone)
    col = lay.col_summary0 + WALL_COLUMNS.index("sigma_w_Pa")
    got = data[: n_axis + 1, col - 1]
    exp = res.wall["sigma_w_Pa"].to_numpy()
    np.testing.assert_allclose(data[: n_axis + 1, 3], res.wall["x_m"].to_numpy(), rtol=1e-12)
    np.testing.assert_allclose(got, exp, rtol=0, atol=RTOL * np.abs(exp).max())
    assert exp.max() > 1000.0
