"""The spreadsheet generator and the Excel export: current, deterministic, live, safe."""
from __future__ import annotations

import importlib.util
import io
import os
import re
import zipfile

import numpy as np
import pytest
from openpyxl import load_workbook
from spreadsheets_fixtures import CASES, ROOT, SHEETS_DIR

import psarc
from psarc.spreadsheets.layout import (
    ANNULAR_CASES,
    FIXED_DATE,
    MARCH_ROW0,
    SHEETS,
    SPREADSHEET_GRID,
    annular_sheets,
    input_params,
)
from psarc.spreadsheets.workbooks import formula_workbook, layout_for, to_workbook, workbook_bytes


def _tool(name):
    spec = importlib.util.spec_from_file_location(name, ROOT / "tools" / f"{name}.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def cells(wb) -> dict:
    """Every non-empty cell of every sheet (formulas as text), keyed by (sheet, address)."""
    out = {}
    for ws in wb.worksheets:
        for row in ws.iter_rows():
            for c in row:
                if c.value is not None:
                    out[(ws.title, c.coordinate)] = c.value
    return out


#: One centred and one annular layout in the default run, every case with ``-m slow`` (a
#: workbook's generation takes about a second).
COMMITTED = [c if c in ("silo2d", "rathole3d") else pytest.param(c, marks=pytest.mark.slow)
             for c in CASES]


@pytest.mark.parametrize("case", COMMITTED)
def test_committed_workbook_is_what_the_generator_produces(case):
    fresh_bytes = workbook_bytes(formula_workbook(case, accuracy=True))
    committed = load_workbook(SHEETS_DIR / f"{case}.xlsx")
    assert committed.sheetnames == list(annular_sheets(case) if case in ANNULAR_CASES else SHEETS)
    if (SHEETS_DIR / f"{case}.xlsx").read_bytes() != fresh_bytes:
        # the output is deterministic, so equal bytes settle it; otherwise name the first cells
        fresh = load_workbook(io.BytesIO(fresh_bytes))
        a, b = cells(committed), cells(fresh)
        diff = sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
        assert not diff, (
            f"{case}: regenerate with tools/build_spreadsheets.py; first differences {diff[:5]}"
        )
        names = lambda wb: {n: d.attr_text for n, d in wb.defined_names.items()}  # noqa: E731
        assert names(committed) == names(fresh)
        assert committed.sheetnames == fresh.sheetnames
    with zipfile.ZipFile(SHEETS_DIR / f"{case}.xlsx") as z:
        assert any(n.startswith("xl/charts/chart") for n in z.namelist())   # the wall-stress chart


def test_generator_is_deterministic():
    one, two = (
        workbook_bytes(formula_workbook("cone3d")),
        workbook_bytes(formula_workbook("cone3d")),
    )
    assert one == two
    with zipfile.ZipFile(io.BytesIO(one)) as z:
        core = z.read("docProps/core.xml").decode()
        assert {i.date_time for i in z.infolist()} == {(1980, 1, 1, 0, 0, 0)}
    assert re.findall(r"<dcterms:(?:created|modified)[^>]*>([^<]*)<", core) == [FIXED_DATE] * 2


@pytest.mark.parametrize("case", CASES)
def test_march_is_live_formulas_of_the_inputs(case):
    wb = load_workbook(SHEETS_DIR / f"{case}.xlsx")
    g = SPREADSHEET_GRID[case]
    lay = layout_for(case, g["n_cells"], g["n_arcs"])
    ws = wb["March"]
    for row in ws.iter_rows(min_row=MARCH_ROW0, max_row=lay.last_row, min_col=2):
        for c in row:
            assert c.value is None or (isinstance(c.value, str) and c.value.startswith("=")), \
                f"March!{c.coordinate} is a constant {c.value!r}: it would not follow the inputs"
    # a stress cell is computed from the row above (the explicit march)
    f = ws.cell(MARCH_ROW0 + 5, lay.col_sigma0 + 2).value
    assert re.search(rf"[A-Z]+{MARCH_ROW0 + 4}\b", f) and "/" in f
    if case in ANNULAR_CASES:
        # the labels and the arcs are formulas of the Derived piece table, itself of the inputs
        arcs = wb["Arcs"]
        assert ws.cell(MARCH_ROW0 + 1, 2).value == f"=Arcs!C{MARCH_ROW0 + 1}"
        assert "t_sing_m" not in arcs.cell(MARCH_ROW0 + 1, 3).value   # by address: Derived!$Q$..
        if case == "rathole3d":   # the jump-following steps: from the previous row's A and B
            f1 = arcs.cell(MARCH_ROW0 + 1, 3).value
            assert f1.startswith("=MAX(Derived!$") and re.search(
                rf"C{MARCH_ROW0}-March!U{MARCH_ROW0}/\(-March!AD{MARCH_ROW0}\)", f1), f1
            below = arcs.cell(MARCH_ROW0 + lay.n_cells + 1, 3).value
            assert below.startswith("=Courant!$I$"), below
            rathole_sample_sheets_are_live(wb, lay)
        else:
            assert arcs.cell(MARCH_ROW0 + 1, 3).value.startswith("=Derived!$")
        for row in arcs.iter_rows(min_row=MARCH_ROW0, max_row=lay.last_row, min_col=3):
            for c in row:
                # constants only where the layout fixes them: dtheta_a/dt = 0 (line), dl/dt = -1
                # (pencil)
                assert isinstance(c.value, (int, float)) or (
                    isinstance(c.value, str) and c.value.startswith("=")
                ), f"Arcs!{c.coordinate} holds {c.value!r}"
        derived = {
            r[0]: r[1] for r in wb["Derived"].iter_rows(min_row=2, max_col=2, values_only=True)
        }
        assert "alpha_deg" in derived["alpha_rad"] and "height_m" in derived["r_top_m"]
        # the apex-zone pencil rows use the closed form (ATAN2), the line rows Cramer's rule
        pencil = [c.value for c in arcs[f"I{MARCH_ROW0}:I{lay.last_row}"] for c in c]
        assert sum("ATAN2" in str(v) for v in pencil) == (lay.steps[1] if case == "insert3d" else 0)
    else:
        assert ws.cell(MARCH_ROW0 + 1, 2).value.count("r_top_m") >= 1   # r from the inputs
    assert wb["Inputs"].max_row == 1 + len(input_params(case))


def rathole_sample_sheets_are_live(wb, lay):
    """The Faces and Courant sheets: formulas of the Arcs sheet's top and arrival arcs (so of
    the inputs), constants only where the rule fixes them (indices, C_0 = 0, the last sample's
    eta = 1 and the end faces)."""
    from psarc.cases.rathole3d import FACE_SAMPLES
    from psarc.spreadsheets.layout import COURANT_SAMPLES, SAMPLE_ROW0
    faces, courant = wb["Faces"], wb["Courant"]
    for ws, rows in ((faces, FACE_SAMPLES + 1), (courant, COURANT_SAMPLES)):
        for row in ws.iter_rows(min_row=SAMPLE_ROW0, max_row=SAMPLE_ROW0 + rows - 1):
            for c in row:
                v = c.value
                if v is None or isinstance(v, str) and v.startswith("="):
                    continue
                idx = c.column in (1, 6)            # f, k, s: the index columns
                fixed = (v == 0.0 and c.row == SAMPLE_ROW0 and c.column in (4, 15)) or (
                    ws is faces and c.column == 4 and c.row == SAMPLE_ROW0 + lay.n_cells) or (
                    ws is faces and c.column == 7 and c.row == SAMPLE_ROW0 + FACE_SAMPLES)
                assert idx or fixed, f"{ws.title}!{c.coordinate} holds {v!r}"
    assert "Arcs!$I$3" in faces.cell(SAMPLE_ROW0 + 5, 8).value      # theta from the top arc
    assert faces.cell(SAMPLE_ROW0 + 1, 3).value.startswith("=MATCH(")
    assert "INDEX(" in faces.cell(SAMPLE_ROW0 + 1, 4).value
    assert f"Arcs!$C${MARCH_ROW0 + lay.n_cells}" in courant.cell(SAMPLE_ROW0 + 5, 2).value
    assert courant.cell(SAMPLE_ROW0 + 1, 8).value.startswith("=MATCH(")


@pytest.mark.parametrize("case", CASES)
def test_inputs_sheet_has_prompt_order_units_and_defined_names(case):
    wb = load_workbook(SHEETS_DIR / f"{case}.xlsx")
    ws = wb["Inputs"]
    specs = input_params(case)
    for k, p in enumerate(specs, start=2):
        assert (ws.cell(k, 1).value, ws.cell(k, 3).value) == (p.name, p.unit)
        assert wb.defined_names[p.name].attr_text == f"Inputs!$B${k}"
    assert set(psarc.CASES[case].PARAMS) == set(specs)


def test_build_tool_check_and_errors(tmp_path, capsys):
    tool = _tool("build_spreadsheets")
    # every committed workbook is checked by test_committed_workbook_is_what_the_generator_produces;
    # the tool's own --check on one of them keeps this test short
    assert tool.main(["--check", "silo2d"]) == 0
    out = tmp_path / "ss"
    assert tool.main(["--out", str(out), "silo2d"]) == 0
    assert tool.main(["--out", str(out), "--check", "silo2d"]) == 0
    assert tool.main(["--out", str(out), "--check", "silo3d"]) == 1          # missing: stale
    (out / "silo2d.xlsx").write_bytes((out / "silo2d.xlsx").read_bytes()[:-10])
    assert tool.main(["--out", str(out), "--check", "silo2d"]) == 1
    assert tool.main(["nocase"]) == 2
    assert "unknown case" in capsys.readouterr().err


# --- export -----------------------------------------------------------------------------
@pytest.fixture(scope="module")
def result():
    return psarc.solve("wedge2d", phi_deg=35, phi_w_deg=22, outlet_half_width_m=0.3, n_cells=6,
                       cohesion_Pa=500.0)


def test_export_holds_the_result_numbers(result, tmp_path):
    path = to_workbook(result, tmp_path / "r.xlsx")
    wb = load_workbook(path, data_only=True)
    n, rows = result.scene.n_cells, result.scene.r.size
    lay = layout_for("wedge2d", n, rows - 1)
    block = np.array([[c.value for c in r] for r in wb["March"].iter_rows(
        min_row=MARCH_ROW0, max_row=lay.last_row, min_col=lay.col_sigma0,
        max_col=lay.col_sigma0 + n - 1)], dtype=float)
    sigma = result.field["sigma_R_Pa"].to_numpy().reshape(rows, n) + result.scene.T
    # openpyxl stores numbers with 16 significant digits: relative rounding <= 5e-16
    np.testing.assert_allclose(block, sigma, rtol=1e-15, atol=0)
    sw = [wb["March"].cell(MARCH_ROW0 + i, lay.col_summary0 + 2).value for i in range(rows)]
    np.testing.assert_allclose(sw, result.wall["sigma_w_Pa"].to_numpy(), rtol=1e-15, atol=0)
    inputs = {r[0]: r[1] for r in wb["Inputs"].iter_rows(min_row=2, max_col=2, values_only=True)}
    assert inputs["cohesion_Pa"] == 500.0 and inputs["n_arcs"] == rows - 1
    meta = {r[0]: r[1] for r in wb["metadata"].iter_rows(min_row=2, max_col=2, values_only=True)}
    assert meta["program"] == "psarc" and meta["case"] == "wedge2d" and meta["method"] == "explicit"
    assert meta["n_cells"] == n and meta["version"] == psarc.__version__


def test_export_refuses_to_overwrite_and_is_atomic(result, tmp_path):
    path = to_workbook(result, tmp_path / "r.xlsx")
    before = path.read_bytes()
    with pytest.raises(FileExistsError, match="exists; pass force=True"):
        to_workbook(result, path)
    assert path.read_bytes() == before
    to_workbook(result, path, force=True)
    assert sorted(os.listdir(tmp_path)) == ["r.xlsx"]     # no temporary file left behind
    with pytest.raises(ValueError, match=r"path must end in \.xlsx"):
        to_workbook(result, tmp_path / "r.csv")
    assert sorted(os.listdir(tmp_path)) == ["r.xlsx"]
    # the one atomic writer of psarc.output.files: a missing folder is created, as for the CSVs
    to_workbook(result, tmp_path / "new_dir" / "r.xlsx")
    assert os.listdir(tmp_path / "new_dir") == ["r.xlsx"]


def test_export_of_a_case_without_spreadsheet_model_writes_its_tables(tmp_path):
    # silo above a cone hopper: no formula model, so one sheet per result table
    if "silo_cone3d" not in psarc.CASES:
        pytest.skip("case silo_cone3d not registered in this tree")
    res = psarc.solve("silo_cone3d", n_cells=6)
    wb = load_workbook(to_workbook(res, tmp_path / "v.xlsx"), data_only=True)
    assert wb.sheetnames[:3] == ["Inputs", "wall", "field"] and wb.sheetnames[-1] == "metadata"
    ws = wb["wall"]
    header = [c.value for c in ws[1]]
    assert header == list(res.wall.columns)
    col = header.index("sigma_w_Pa")
    got = [r[col] for r in ws.iter_rows(min_row=2, values_only=True)]
    np.testing.assert_allclose(got, res.wall["sigma_w_Pa"].to_numpy(), rtol=1e-15)  # 16 digits
    assert ws.max_row == len(res.wall) + 1
    meta = {r[0]: r[1] for r in wb["metadata"].iter_rows(min_row=2, max_col=2, values_only=True)}
    assert meta["case"] == "silo_cone3d" and "no spreadsheet model" in meta["workbook"]
    with pytest.raises(ValueError, match="'silo_cone3d' has no spreadsheet layout"):
        formula_workbook("silo_cone3d")


def test_export_accurate_result_keeps_layout(tmp_path):
    res = psarc.solve("silo3d", method="accurate", n_cells=6, height_m=3.0)
    wb = load_workbook(to_workbook(res, tmp_path / "a.xlsx"), data_only=True)
    meta = {r[0]: r[1] for r in wb["metadata"].iter_rows(min_row=2, max_col=2, values_only=True)}
    assert meta["method"] == "accurate"
    assert wb.sheetnames == list(SHEETS)


def test_formula_workbook_errors():
    with pytest.raises(ValueError, match="'nocase' has no spreadsheet layout.*silo2d, silo3d"):
        formula_workbook("nocase")
    with pytest.raises(
        ValueError, match=r"n_arcs=10 makes the explicit march .*unstable.*n_arcs >= 87"
    ):
        formula_workbook("silo2d", n_arcs=10)
    with pytest.raises(ValueError, match="n_arcs must be given"):
        formula_workbook("silo2d", n_arcs=None)
    with pytest.raises(ValueError, match="phi_w_deg must not exceed phi_deg"):
        formula_workbook("silo2d", phi_w_deg=40)
