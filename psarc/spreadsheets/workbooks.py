"""Whole workbooks: the formula models, a result's export in their layout, deterministic saving.

- :func:`formula_workbook` (written by ``tools/build_spreadsheets.py`` to
  ``spreadsheets/<case>.xlsx``): inputs as values, everything else live formulas;
- :func:`to_workbook`: a psarc result's numbers in the same cells, so that the two can be
  compared cell by cell (:mod:`psarc.spreadsheets.diff`); a case without a model (the silo
  above a hopper) gets one sheet per result table (:func:`tables_workbook`);
- :func:`workbook_bytes`, :func:`save_workbook`: fixed zip and document dates (no timestamps
  in regression files) and atomic writing.
"""
from __future__ import annotations

import dataclasses
import io
import math
import re
import zipfile
from pathlib import Path

import numpy as np
from openpyxl import Workbook
from openpyxl.utils import get_column_letter

from .._version import __version__
from ..annular import ANNULAR
from ..cases import get_case
from ..output.files import atomic_write_bytes, check_new_files
from .annular import (
    _annular_march_values,
    _annular_steps_of,
    _arcs_values,
    _assemble_annular,
    spreadsheet_scene,
)
from .annular_derived import _annular_scalars
from .centred import _assemble, _derived_scalars, _march_values, _max_courant
from .layout import (
    _BOLD,
    ANNULAR_CASES,
    ANNULAR_STEPS,
    FIXED_DATE,
    SPREADSHEET_GRID,
    Layout,
    _case_kind,
    _num,
    has_spreadsheet_model,
    spreadsheet_inputs,
    write_key_values,
)
from .presentation import print_setup
from .rathole import courant_values, faces_values, sheet_max_courant


def layout_for(case: str, n_cells: int, n_arcs: int, steps=None) -> Layout:
    """The layout of ``case`` on a grid of ``n_cells`` cells and ``n_arcs`` steps (annular
    cases: ``steps`` per piece, default :data:`ANNULAR_STEPS` when they sum to ``n_arcs``)."""
    kind, axi = _case_kind(case)
    if kind == ANNULAR:
        steps = tuple(int(k) for k in (steps if steps is not None else ANNULAR_STEPS[case]))
        if sum(steps) != int(n_arcs):
            raise ValueError(
                f"n_arcs must equal the sum of the steps per piece {steps} for {case!r}; "
                f"got {n_arcs}"
            )
    else:
        steps = ()
    lay = Layout(case=case, kind=kind, axisymmetric=axi, n_cells=int(n_cells), n_arcs=int(n_arcs),
                 steps=steps)
    return dataclasses.replace(lay, n_scalars=len(_derived_scalar_names(lay)))


# ---------------------------------------------------------------------------------------------
# Derived scalars: (name, unit, formula, value-from-scene, meaning)
# ---------------------------------------------------------------------------------------------
def _derived_scalar_names(lay: Layout):
    if lay.kind == ANNULAR:
        return [s[0] for s in _annular_scalars(lay, None)]
    return [s[0] for s in _derived_scalars(lay, None)]


def formula_workbook(case: str, accuracy: bool = False, **inputs) -> Workbook:
    """The live-formula spreadsheet model of ``case`` (inputs: the case's parameters).

    ``n_cells`` and ``n_arcs`` fix the layout (default :data:`SPREADSHEET_GRID`); the grid must
    be stable for the inputs (else psarc's ValueError with the needed ``n_arcs``). With
    ``accuracy`` the workbook states its own accuracy against psarc's accurate solver
    (:func:`psarc.spreadsheets.limits.sheet_accuracy`, a solve at build time).
    """
    text = None
    if accuracy:
        from .limits import accuracy_text, sheet_accuracy

        err = sheet_accuracy(case, **inputs)
        grid = {**SPREADSHEET_GRID.get(case, {}), **inputs}
        text = accuracy_text(case, err, grid["n_cells"],
                             sum(inputs["steps"]) if "steps" in inputs else grid["n_arcs"])
    if case in ANNULAR_CASES:
        return _annular_formula_workbook(case, inputs, text)
    p = spreadsheet_inputs(case, **inputs)
    if p["n_arcs"] is None:
        raise ValueError(f"n_arcs must be given for a spreadsheet model of {case!r} (it fixes the "
                         "number of rows); got None")
    scene = get_case(case).build_scene(p)
    nu = _max_courant(scene)
    if nu > 1.0 + 1e-12:
        need = get_case(case).build_scene({**p, "n_arcs": None}).r.size - 1
        raise ValueError(
            f"n_arcs={p['n_arcs']} makes the explicit march of the spreadsheet unstable "
            f"(largest Courant number {nu:.3g} > 1); use n_arcs >= {need} "
            f"(Courant number 0.9) for n_cells={p['n_cells']}"
        )
    lay = layout_for(case, p["n_cells"], p["n_arcs"])
    extra = _formula_notes(text)
    return _assemble(lay, scene, p, None, extra, accuracy=text)


def result_workbook(result) -> Workbook:
    """A psarc result's numbers as values, in the layout of the formula model."""
    if result.case in ANNULAR_CASES:
        return _annular_result_workbook(result)
    scene = result.scene
    n_cells = scene.n_cells
    n_arcs = scene.r.size - 1
    lay = layout_for(result.case, n_cells, n_arcs)
    field = result.field
    sigma_eff = (field["sigma_R_Pa"].to_numpy() + scene.T).reshape(n_arcs + 1, n_cells)
    values = _march_values(lay, scene, sigma_eff, result.wall)
    inputs = dict(result.inputs)
    inputs["n_arcs"] = n_arcs
    extra = _export_notes(result)
    return _assemble(lay, scene, inputs, values, extra)


# ---------------------------------------------------------------------------------------------
# Deterministic, atomic saving
# ---------------------------------------------------------------------------------------------
def workbook_bytes(wb: Workbook) -> bytes:
    """The .xlsx bytes of ``wb`` with fixed zip and document dates (reproducible output)."""
    buf = io.BytesIO()
    wb.save(buf)
    out = io.BytesIO()
    with zipfile.ZipFile(io.BytesIO(buf.getvalue())) as zin, \
            zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as zout:
        for info in zin.infolist():
            data = zin.read(info.filename)
            if info.filename == "docProps/core.xml":
                data = re.sub(rb"(<dcterms:(created|modified)[^>]*>)[^<]*(</dcterms:)",
                              rb"\g<1>" + FIXED_DATE.encode() + rb"\g<3>", data)
            zi = zipfile.ZipInfo(info.filename, date_time=(1980, 1, 1, 0, 0, 0))
            zi.compress_type = zipfile.ZIP_DEFLATED
            zi.external_attr = 0o644 << 16
            zout.writestr(zi, data)
    return out.getvalue()


def save_workbook(wb: Workbook, path, force: bool = False) -> Path:
    """Write ``wb`` to ``path`` atomically (temporary file + os.replace).

    Raises
    ------
    ValueError
        If ``path`` does not end in .xlsx.
    FileExistsError
        If ``path`` exists and ``force`` is False.
    """
    path = Path(path)
    if path.suffix.lower() != ".xlsx":
        raise ValueError(f"path must end in .xlsx; got {str(path)!r}")
    return atomic_write_bytes(path, workbook_bytes(wb), force=force)


def _table_sheet(wb: Workbook, title: str, df):
    """One sheet per table: unit-bearing column names in row 1, numbers stored as numbers."""
    ws = wb.create_sheet(title[:31])
    for col, name in enumerate(df.columns, start=1):
        ws.cell(1, col, str(name)).font = _BOLD
        ws.column_dimensions[get_column_letter(col)].width = 16
    for r, row in enumerate(df.itertuples(index=False), start=2):
        for col, v in enumerate(row, start=1):
            if isinstance(v, (np.bool_, bool)):
                v = bool(v)
            elif isinstance(v, (np.integer,)):
                v = int(v)
            v = _num(v)
            if v is not None and not isinstance(v, (int, float, str, bool)):
                v = str(v)
            ws.cell(r, col, v)
    ws.freeze_panes = "A2"
    print_setup(ws, landscape=len(df.columns) > 8, title_rows="1:1")


def tables_workbook(result) -> Workbook:
    """A result of a case without a spreadsheet model (the silo above a hopper): the
    inputs, one sheet per result table (``wall``, ``field``, ``slices``, ``Result.tables``)
    and ``metadata``, numbers as values."""
    wb = Workbook()
    ws = wb.active
    ws.title = "Inputs"
    for col, head in enumerate(("name", "value", "unit", "description", "allowed"), start=1):
        ws.cell(1, col, head).font = _BOLD
    inputs = dict(result.inputs)
    try:
        specs = tuple(get_case(result.case).PARAMS)
    except ValueError:
        specs = ()
    known = {p.name for p in specs}
    for k, p in enumerate(specs, start=2):
        v = inputs.get(p.name)
        ws.cell(k, 1, p.name)
        ws.cell(k, 2, v if isinstance(v, (int, float, str)) or v is None else str(v))
        ws.cell(k, 3, p.unit)
        ws.cell(k, 4, p.description)
        ws.cell(k, 5, p.range_text())
    for k, name in enumerate(sorted(set(inputs) - known), start=2 + len(specs)):
        ws.cell(k, 1, name)
        ws.cell(k, 2, str(inputs[name]))
    ws.column_dimensions["A"].width = 22
    ws.column_dimensions["D"].width = 70
    _table_sheet(wb, "wall", result.wall)
    _table_sheet(wb, "field", result.field)
    if result.slices is not None:
        _table_sheet(wb, "slices", result.slices)
    for name, df in sorted((result.tables or {}).items()):
        _table_sheet(wb, name, df)
    meta = wb.create_sheet("metadata")
    rows = [("program", "psarc"), ("version", __version__), ("case", result.case),
            ("workbook", "psarc export (tables): this case has no spreadsheet model, so the "
                         "result's tables are written one per sheet"),
            ("generator", "psarc.spreadsheets.to_workbook"),
            ("method", str(result.meta.get("method", ""))),
            ("units", "SI units in the column names (_m, _Pa, _N; 2D forces per metre of depth); "
                      "stresses compressive-positive")]
    rows += [(f"meta.{k}", str(v)) for k, v in sorted(result.meta.items()) if k != "method"]
    write_key_values(meta, rows, key_width=24)
    print_setup(ws, landscape=True, title_rows="1:1")
    print_setup(meta, landscape=False, title_rows="1:1")
    return wb


#: Rows of one Excel worksheet (Excel 2007 and later), less a margin for the header rows.
EXCEL_MAX_ROWS = 1_048_576 - 64
#: Cells one export may write: openpyxl holds every cell in memory (a few hundred bytes each),
#: so this keeps an export within about 2 GB.
MAX_EXPORT_CELLS = 5_000_000


def check_export_size(result) -> None:
    """Refuse, before any sheet is built, an export whose largest table would not fit an Excel
    worksheet or whose cells would not fit the memory budget.

    Parameters
    ----------
    result : psarc.Result
        The result to export; only its wall table and grid are read.

    Raises
    ------
    ValueError
        Above :data:`EXCEL_MAX_ROWS` rows or :data:`MAX_EXPORT_CELLS` cells, with advice.
    """
    arcs = len(result.wall)
    n_cells = int(result.meta.get("n_cells") or getattr(result.scene, "n_cells", 1) or 1)
    per_arc = 1 if has_spreadsheet_model(result.case) else n_cells   # field rows per arc
    rows = arcs * per_arc
    cells = arcs * (8 * n_cells + 40)     # the March sheet's columns, or the field's rows x 12
    if rows > EXCEL_MAX_ROWS or cells > MAX_EXPORT_CELLS:
        raise ValueError(
            f"--xlsx: a workbook of this grid needs {rows} rows and about {cells} cells, above "
            f"Excel's {EXCEL_MAX_ROWS + 64} rows a sheet or the {MAX_EXPORT_CELLS} cells an "
            f"export may hold in memory: use fewer n_arcs or n_cells (the CSV tables have no "
            f"such limit)")


def to_workbook(result, path, force: bool = False) -> Path:
    """Write a psarc result to an .xlsx workbook in the layout of the spreadsheet models.

    Cases with a spreadsheet model (silo2d, silo3d, wedge2d, cone3d; insert3d and rathole3d
    with an extra ``Arcs`` sheet) get the model's sheets and cell addresses (Inputs, Derived,
    [Arcs,] March, Chart, metadata), so that the export and the recalculated model can be
    compared with :mod:`psarc.spreadsheets.diff`; the silo above a hopper gets
    :func:`tables_workbook`
    (inputs, one sheet per result table, metadata). An annular result on psarc's own grid is
    written in the annular layout with that grid's steps per piece; to compare it with a
    recalculated model, solve on the model's grid (:func:`spreadsheet_result`).

    Parameters
    ----------
    result : psarc.Result
        From :func:`psarc.solve` (any method; the ``March`` helper columns A, B, W and the
        fluxes are those of the explicit scheme on the result's grid).
    path : path-like
        Destination, ending in .xlsx.
    force : bool
        Overwrite an existing file (default False: refuse).

    Returns
    -------
    pathlib.Path
        The written file.

    Raises
    ------
    FileExistsError
        ``path`` exists and ``force`` is False.
    ValueError
        ``path`` is not .xlsx, or the workbook would be too large (:func:`check_export_size`).
    """
    path = Path(path)
    if path.suffix.lower() != ".xlsx":   # checked before any work
        raise ValueError(f"path must end in .xlsx; got {str(path)!r}")
    check_new_files([path], force)
    check_export_size(result)
    wb = result_workbook(result) if has_spreadsheet_model(result.case) else tables_workbook(result)
    return save_workbook(wb, path, force=force)


def _annular_formula_workbook(case: str, inputs: dict, text: str | None = None) -> Workbook:
    inputs = dict(inputs)
    steps = tuple(inputs.pop("steps", ANNULAR_STEPS[case]))
    scene = spreadsheet_scene(case, steps=steps, **inputs)
    nu = sheet_max_courant(scene)
    if nu > 1.0 + 1e-12:
        raise ValueError(
            f"steps={steps} make the explicit march of the spreadsheet unstable (largest "
            f"Courant number {nu:.3g} > 1); give more steps per piece (about "
            f"{tuple(math.ceil(k * nu) for k in steps)})"
        )
    lay = layout_for(case, scene.n_cells, sum(steps), steps=steps)
    extra = _formula_notes(text)
    return _assemble_annular(lay, scene, scene.inputs, None, extra, accuracy=text)


def _annular_result_workbook(result) -> Workbook:
    scene = result.scene
    steps = _annular_steps_of(scene)
    lay = layout_for(result.case, scene.n_cells, scene.r.size - 1, steps=steps)
    n = scene.n_cells
    sigma_eff = (result.field["sigma_R_Pa"].to_numpy() + scene.T).reshape(scene.r.size, n)
    values = (_arcs_values(lay, scene), _annular_march_values(lay, scene, sigma_eff, result.wall))
    if result.case == "rathole3d":
        values += (faces_values(lay, scene), courant_values(lay, scene))
    inputs = dict(result.inputs)
    inputs["n_arcs"] = scene.r.size - 1
    extra = _export_notes(result)
    return _assemble_annular(lay, scene, inputs, values, extra)


def _formula_notes(accuracy: str | None) -> list:
    """The metadata notes of a formula workbook (how it computes, who made it, its accuracy)."""
    notes = [("workbook", "formula model: live formulas of the Inputs sheet; values appear when a "
                          "spreadsheet engine recalculates (Excel on opening; LibreOffice with "
                          "Tools > Options > Calc > Formula > Recalculation on file load: Always)"),
             ("generator", "tools/build_spreadsheets.py (psarc.spreadsheets.formula_workbook)")]
    if accuracy:
        notes.append(("accuracy", accuracy))
    return notes


def _export_notes(result) -> list:
    """The metadata notes of a result exported as values: the method and every ``meta`` entry."""
    notes = [("workbook", "psarc export: a result's numbers as values"),
             ("generator", "psarc.spreadsheets.to_workbook"),
             ("method", str(result.meta.get("method", "")))]
    return notes + [(f"meta.{k}", str(v)) for k, v in sorted(result.meta.items()) if k != "method"]
