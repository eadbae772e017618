"""What an engineer sees of the workbooks: strict validation, checks that flag a bad input
after a real recalculation, A4 print set-up (rendered by LibreOffice), formats, accuracy."""
from __future__ import annotations

import io
import re
import shutil
import subprocess
import zipfile
from pathlib import Path

import pytest
from openpyxl import load_workbook
from spreadsheets_fixtures import SHEETS_DIR, engine_or_skip, set_input

from psarc.cases import get_case
from psarc.spreadsheets.layout import ANNULAR_CASES, INPUT_ROW0, SPREADSHEET_GRID, input_params
from psarc.spreadsheets.presentation import (
    input_check_formula,
    input_validation,
    number_format_for,
    rule_text,
)
from psarc.spreadsheets.recalc import recalculate
from psarc.spreadsheets.workbooks import formula_workbook, save_workbook

CASES = tuple(SPREADSHEET_GRID)


def _validations(ws) -> dict:
    out = {}
    for dv in ws.data_validations.dataValidation:
        for rng in dv.sqref.ranges:
            out[rng.coord] = dv
    return out


@pytest.mark.parametrize("case", CASES)
def test_every_input_cell_has_strict_validation_with_its_range(case):
    wb = load_workbook(SHEETS_DIR / f"{case}.xlsx")
    ws = wb["Inputs"]
    dvs = _validations(ws)
    specs = input_params(case)
    for k, p in enumerate(specs):
        ref = f"B{INPUT_ROW0 + k}"
        assert ws.cell(INPUT_ROW0 + k, 1).value == p.name
        dv = dvs[ref]
        assert dv.showErrorMessage and dv.errorStyle == "stop", p.name
        assert p.name in dv.error
        if p.name in ("n_cells", "n_arcs"):  # derived from the layout: only its value
            assert dv.type == "whole" and dv.operator == "equal"
            assert int(dv.formula1) == ws[ref].value
            assert ws[ref].protection.locked and ws[ref].fill.fgColor.rgb.endswith("D9D9D9")
            continue
        assert not ws[ref].protection.locked  # the yellow cells are the editable ones
        if p.kind == "choice":
            assert dv.type == "list" and not dv.allow_blank
            assert dv.formula1 == '"' + ",".join(p.choices) + '"'
        else:
            assert dv.type == "custom"
            for bound in (p.lo, p.hi):
                if bound is not None:
                    assert f"{bound:.15g}" in dv.formula1, (p.name, dv.formula1)
    assert ws.protection.sheet  # locked cells cannot be typed over


def test_validation_formulas_follow_the_params_rules():
    spec = {p.name: p for p in get_case("cone3d").PARAMS}
    assert input_validation(spec["rho_kg_m3"], "B4").formula1 == "AND(ISNUMBER(B4),NOT(B4<=0))"
    assert input_validation(spec["alpha_deg"], "B8").formula1 == \
        "AND(ISNUMBER(B8),NOT(OR(B8<=0,B8>=90)))"
    assert input_validation(spec["J"], "B6").formula1 == "OR(B6=0,AND(ISNUMBER(B6),NOT(B6<1)))"
    assert input_validation(spec["J"], "B6").allow_blank
    assert rule_text(spec["rho_kg_m3"]) == "rho_kg_m3 must be in (0, inf) kg/m3"
    assert rule_text(spec["state"]) == "state must be exactly one of: passive, active"
    f = input_check_formula(spec["state"], "B14")
    assert 'EXACT(B14,"passive")' in f and 'EXACT(B14,"active")' in f
    assert "phi_w_deg>phi_deg" in input_check_formula(spec["phi_w_deg"], "B3")
    assert number_format_for("sigma_w [Pa]") == "#,##0.00"
    assert number_format_for("x_w [m]") == "0.00000"
    assert number_format_for("A cell 0 [m2/rad]") == "0.00000E+00"
    assert number_format_for("arc") == "General"


@pytest.mark.parametrize("case", CASES)
def test_print_setup_formats_and_accuracy(case):
    wb = load_workbook(SHEETS_DIR / f"{case}.xlsx")
    for ws in wb.worksheets:
        assert int(ws.page_setup.paperSize) == 9, ws.title  # 9: A4
        assert ws.sheet_properties.pageSetUpPr.fitToPage
        assert ws.page_setup.fitToWidth == 1 and ws.page_setup.fitToHeight == 0
    assert wb["March"].print_title_rows == "$1:$2"
    assert wb["Inputs"].page_setup.orientation == "landscape"
    march = wb["March"]
    assert march["P3"].number_format == "#,##0.00"  # sigma_w: read in Pa to 0.01
    assert march["D3"].number_format == "0.00000"
    for col in range(1, march.max_column + 1):  # headers not clipped
        head = str(march.cell(2, col).value)
        width = march.column_dimensions[march.cell(2, col).column_letter].width
        assert width * 2 >= len(head) or width >= len(head), head
    meta = {r[0]: r[1] for r in wb["metadata"].iter_rows(min_row=2, max_col=2, values_only=True)}
    m = re.search(r"by up to ([0-9.]+) % of its peak", meta["accuracy"])
    assert m and 0.0 < float(m.group(1)) < 50.0
    assert "sigma_w of this" in wb["Inputs"]["H4"].value
    assert wb["Inputs"]["H2"].value.startswith("=IFERROR(")
    (chart,) = wb["Chart"]._charts
    assert len(chart.series) == 2
    lines = [s.graphicalProperties.line for s in chart.series]
    colours = {str(getattr(ln.solidFill.srgbClr, "val", ln.solidFill.srgbClr)) for ln in lines}
    dashes = {str(ln.prstDash) for ln in lines}
    assert len(colours) == 2 and len(dashes) == 2  # sigma_w and tau_w: colour and dash differ
    # A4 landscape prints 29.7 - 2 x 1.27 = 27.2 cm by 21 - 2 x 1.52 = 18 cm (margins 0.5/0.6 in)
    assert chart.width <= 27.2 and chart.height + 2.0 <= 18.0


def _set_text(src: Path, dst: Path, name: str, text: str) -> Path:
    """A copy with the text Inputs cell of ``name`` changed, in the sheet XML."""
    with zipfile.ZipFile(src) as zin:
        items = [(info, zin.read(info.filename)) for info in zin.infolist()]
    out = io.BytesIO()
    with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as zout:
        for info, data in items:
            if info.filename == "xl/worksheets/sheet1.xml":
                s = data.decode("utf-8")
                m = re.search(rf'<c r="A(\d+)" [^>]*t="inlineStr"><is><t>{re.escape(name)}</t>', s)
                s, n = re.subn(rf'(<c r="B{m.group(1)}"[^>]*t="inlineStr"><is><t>)[^<]*(</t>)',
                               rf"\g<1>{text}\g<2>", s)
                assert n == 1
                data = s.encode("utf-8")
            zout.writestr(info, data)
    dst.write_bytes(out.getvalue())
    return dst


def _inputs_values(path) -> dict:
    wb = load_workbook(path, data_only=True)
    ws = wb["Inputs"]
    rows = {r[0]: r for r in ws.iter_rows(min_row=2, max_col=7, values_only=True) if r[0]}
    return {"check": {k: v[6] for k, v in rows.items()}, "status": ws["H2"].value,
            "chart": wb["Chart"]["A2"].value}


@pytest.mark.slow
def test_bad_inputs_are_flagged_after_a_libreoffice_recalculation(tmp_path):
    engine_or_skip()
    src = tmp_path / "in"
    src.mkdir()
    base = shutil.copyfile(SHEETS_DIR / "cone3d.xlsx", src / "cone3d.xlsx")
    cases = {
        "pasive": _set_text(base, src / "pasive.xlsx", "state", "pasive"),
        "trailing": _set_text(base, src / "trailing.xlsx", "state", "passive "),
        "spacing": _set_text(base, src / "spacing.xlsx", "spacing", "Geometric"),
        "rho": set_input(base, src / "rho.xlsx", "rho_kg_m3", -1000.0),
        "phi_w": set_input(base, src / "phi_w.xlsx", "phi_w_deg", 35.0),
        "J": set_input(base, src / "J.xlsx", "J", 0.5),
        "unstable": set_input(base, src / "unstable.xlsx", "phi_deg", 60.0),  # Courant 2.9
    }
    insert = shutil.copyfile(SHEETS_DIR / "insert3d.xlsx", src / "insert3d.xlsx")
    cases["insert_unstable"] = set_input(insert, src / "insert_unstable.xlsx", "phi_wi_deg",
                                         29.0)
    # the rat hole: a cut-off closer to the outlet edge needs more steps below the arrival arc
    # (psarc's automatic count 49 for the 28 of the sheet: Courant number above 1 there)
    rathole = shutil.copyfile(SHEETS_DIR / "rathole3d.xlsx", src / "rathole3d.xlsx")
    cases["rathole_unstable"] = set_input(rathole, src / "rathole_unstable.xlsx", "apex_cutoff",
                                          1e-5)
    outs = recalculate([base, insert, rathole, *cases.values()], tmp_path / "out")
    ok = _inputs_values(outs[0])
    assert ok["status"] == "OK" and set(ok["check"].values()) == {"OK"}
    assert ok["chart"] == "status: OK"
    assert _inputs_values(outs[1])["status"] == "OK"
    assert _inputs_values(outs[2])["status"] == "OK"
    got = {name: _inputs_values(p) for name, p in zip(cases, outs[3:], strict=True)}
    expect = {"pasive": "state", "trailing": "state", "spacing": "spacing", "rho": "rho_kg_m3",
              "phi_w": "phi_w_deg", "J": "J"}
    for name, param in expect.items():
        g = got[name]
        assert g["check"][param].startswith("INVALID: "), (name, g["check"][param])
        assert sum(v != "OK" for v in g["check"].values()) == 1, (name, g["check"])
        assert g["status"].startswith("INVALID INPUT"), (name, g["status"])
        assert g["chart"] == "status: " + g["status"]
    assert "must be in (0, inf) kg/m3" in got["rho"]["check"]["rho_kg_m3"]
    assert "must not exceed phi_deg" in got["phi_w"]["check"]["phi_w_deg"]
    for name in ("unstable", "insert_unstable", "rathole_unstable"):  # valid, unstable march
        g = got[name]
        assert set(g["check"].values()) == {"OK"}, g["check"]
        assert g["status"].startswith("CHECK FAILED: UNSTABLE"), g["status"]


def _pdf_pages(pdf: Path) -> list[str]:
    n = int(re.search(r"Pages:\s+(\d+)", subprocess.run(
        ["pdfinfo", str(pdf)], capture_output=True, text=True, check=True).stdout).group(1))
    return [subprocess.run(["pdftotext", "-layout", "-f", str(k), "-l", str(k), str(pdf), "-"],
                           capture_output=True, text=True, check=True).stdout
            for k in range(1, n + 1)]


@pytest.mark.slow
def test_each_workbook_prints_on_a4_inputs_on_one_page_and_the_chart_fits(tmp_path):
    engine_or_skip()
    if shutil.which("pdftotext") is None:
        pytest.skip("pdftotext (poppler-utils) not installed")
    src = tmp_path / "in"
    src.mkdir()
    paths = [shutil.copyfile(SHEETS_DIR / f"{c}.xlsx", src / f"{c}.xlsx") for c in CASES]
    pdfs = recalculate(paths, tmp_path / "pdf", convert_to="pdf")
    for case, pdf in zip(CASES, pdfs, strict=True):
        pages = _pdf_pages(pdf)
        sheet_of = [re.search(r"(\w+), page \d+ of \d+", p).group(1) for p in pages]
        assert sheet_of.count("Inputs") == 1, (case, sheet_of)
        assert sheet_of.count("Chart") == 1, (case, sheet_of)
        assert sheet_of.count("Derived") <= 2, (case, sheet_of)
        # the March sheet: one row per arc on A4, header rows repeated on every page
        march = [p for p, s in zip(pages, sheet_of, strict=True) if s == "March"]
        assert 1 <= len(march) <= 6, (case, len(march))
        assert all("sigma_w [Pa]" in p for p in march)
        assert len(pages) <= 12 if case not in ANNULAR_CASES else len(pages) <= 20
        chart = pages[sheet_of.index("Chart")]
        # the whole chart on its page: title, both axis titles and the legend (not cut off)
        for text in ("wall stresses", "height of the wall contact", "wall stress [Pa]",
                     "sigma_w [Pa]", "tau_w [Pa]", "status: OK"):
            assert text in chart, (case, text)
        inputs = pages[sheet_of.index("Inputs")]
        for p in input_params(case):
            assert p.name in inputs, (case, p.name)
    # A4 landscape: 842 x 595 pt
    info = subprocess.run(["pdfinfo", str(pdfs[0])], capture_output=True, text=True).stdout
    w, h = map(float, re.search(r"Page size:\s+([\d.]+) x ([\d.]+)", info).groups())
    assert {round(w), round(h)} == {842, 595}


def test_a_workbook_built_on_other_inputs_is_not_stale_in_its_statement(tmp_path):
    wb = formula_workbook("silo2d", accuracy=True, phi_w_deg=25.0)
    meta = {r[0]: r[1] for r in wb["metadata"].iter_rows(min_row=2, max_col=2, values_only=True)}
    assert "8-cell x 120-step grid" in meta["accuracy"]
    save_workbook(wb, tmp_path / "x.xlsx")
    assert "accuracy" not in {r[0] for r in formula_workbook("silo2d")["metadata"].iter_rows(
        min_row=2, max_col=1, values_only=True)}
