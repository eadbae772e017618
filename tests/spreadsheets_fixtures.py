"""Shared helpers and fixtures of the spreadsheet tests .

Imported by tests/test_spreadsheets_*.py. The LibreOffice recalculation of every committed
workbook, and of a copy with a changed wall friction angle, runs once per session (one
``soffice`` call for all of them).
"""
from __future__ import annotations

import functools
import io
import os
import re
import shutil
import time
import zipfile
from pathlib import Path

import numpy as np
import pytest
from openpyxl import load_workbook

from psarc.spreadsheets.layout import (
    ANNULAR_CASES,
    MARCH_ROW0,
    PIECE_COLUMNS,
    SAMPLE_ROW0,
    SPREADSHEET_GRID,
    _arc_width,
)
from psarc.spreadsheets.recalc import find_engine, recalculate
from psarc.spreadsheets.workbooks import formula_workbook, layout_for, save_workbook

ROOT = Path(__file__).resolve().parent.parent
SHEETS_DIR = ROOT / "spreadsheets"
CASES = tuple(SPREADSHEET_GRID)

#: The changed input of the "change an input cell" tests: wall friction 20 -> 25 deg (at phi =
#: 30 deg), inside the range for which the committed grids stay stable (psarc.spreadsheets.layout).
CHANGED_INPUT = ("phi_w_deg", 25.0)
#: Per case, where it differs: the rat hole (active only) needs alpha - beta_a above the hole's
#: 5 deg half-angle, which phi_w = 25 deg breaks (beta_a = 16.3 deg); it gets 20 -> 15 deg.
CHANGED_INPUTS = {"rathole3d": ("phi_w_deg", 15.0)}


def changed_input(case: str) -> tuple:
    """``(name, value)`` of the changed-input test of ``case``."""
    return CHANGED_INPUTS.get(case, CHANGED_INPUT)

#: Tolerances of engine-versus-psarc comparisons. LibreOffice writes values with 15
#: significant digits (relative rounding <= 5e-16) and evaluates the same formulas in a
#: slightly different order (r^p for products, pow for the geometric spacing), observed
#: differences <= 3e-14 relative; 1e-12 leaves a margin of 30 for a longer march.
RTOL = 1e-12
#: Absolute floor in the cell's own SI unit (Pa, N, m): far below any physical value in the
#: sheets (the smallest, a cell weight next to the apex cut-off, is about 1e-6 N/rad); it only
#: matters where a quantity is zero and the engine may return a rounding residue or 0.
ATOL = 1e-12

#: Further formula models, generated in the session, that take the other branches of the
#: formulas: active state (concave-up silo arcs, s = -1), cohesion and surcharge, a user J,
# : uniform hopper spacing, another layout (5 cells), a frictionless wall (flat silo arcs, theta_w =
# 0).
#: name -> (case, inputs).
VARIANTS = {
    "wedge2d_uniform_J4_5cells": (
        "wedge2d",
        dict(spacing="uniform", J=4.0, outlet_half_width_m=0.3, n_cells=5, n_arcs=150),
    ),
    "silo2d_active_cohesive": (
        "silo2d",
        dict(state="active", cohesion_Pa=2000.0, surcharge_Pa=5000.0, n_cells=8, n_arcs=30),
    ),
    "cone3d_active_surcharge": (
        "cone3d",
        dict(state="active", outlet_half_width_m=0.2, surcharge_Pa=1000.0, n_cells=8, n_arcs=30),
    ),
    "silo3d_frictionless": ("silo3d", dict(phi_w_deg=0.0, n_cells=8, n_arcs=20)),
    # annular models: the active insert (pencil turning the other way, small stresses at the top),
    # another layout (6 cells, 10/6/10 steps); a rat hole given by its top diameter, with a
    # surcharge, a user J and 6 cells
    "insert3d_active_6cells": (
        "insert3d",
        dict(state="active", n_cells=6, steps=(10, 6, 10), phi_wi_deg=15.0, surcharge_Pa=500.0),
    ),
    "rathole3d_diameter_J": (
        "rathole3d",
        dict(
            rathole_top_diameter_m=0.9,
            rathole_half_angle_deg=None,
            surcharge_Pa=1000.0,
            J=2.5,
            n_cells=6,
            steps=(50,),
        ),
    ),
}

_CACHE: dict = {}


@functools.cache
def _read_inputs(path) -> tuple:
    return tuple(read_inputs_uncached(path).items())


def read_inputs(path) -> dict:
    """The Inputs sheet as ``{name: value}`` (cached per path)."""
    return dict(_read_inputs(str(path)))


def read_inputs_uncached(path) -> dict:
    """The Inputs sheet as ``{name: value}`` (empty cells omitted: psarc then uses its default)."""
    wb = load_workbook(path, read_only=True, data_only=True)
    try:
        out = {}
        for name, value, *_ in wb["Inputs"].iter_rows(min_row=2, values_only=True):
            if name is not None and value is not None:
                out[name] = value
        return out
    finally:
        wb.close()


def read_march(path, case: str, sheet: str = "March"):
    """The March (or Arcs) sheet's data block as a float array (NaN for empty cells), rows =
    arcs."""
    lay, data = _read_march(str(path), case, sheet)
    return lay, data.copy()


def read_layout(path, case: str):
    """The layout of a workbook (annular cases: steps per piece from the Derived piece table)."""
    grid = read_inputs(path)
    steps = None
    if case in ANNULAR_CASES:
        wb = load_workbook(path, read_only=True, data_only=True)
        try:
            rows = list(
                wb["Derived"].iter_rows(min_row=1, max_col=len(PIECE_COLUMNS), values_only=True)
            )
        finally:
            wb.close()
        head = next(k for k, r in enumerate(rows) if r[0] == "piece [-]")
        col = PIECE_COLUMNS.index("n_steps")
        steps = tuple(int(r[col]) for r in rows[head + 1:] if isinstance(r[0], (int, float)))
    return layout_for(case, grid["n_cells"], grid["n_arcs"], steps=steps)


@functools.cache
def _read_march(path, case: str, sheet: str = "March"):
    lay = read_layout(path, case)
    width = _arc_width(lay) if sheet == "Arcs" else lay.march_width
    wb = load_workbook(path, read_only=True, data_only=True)
    try:
        rows = wb[sheet].iter_rows(min_row=MARCH_ROW0, max_row=lay.last_row,
                                   max_col=width, values_only=True)
        data = np.array([[np.nan if v is None else v for v in row] for row in rows], dtype=object)
    finally:
        wb.close()
    bad = [v for v in data.ravel() if not isinstance(v, (int, float))]
    assert not bad, f"{path}: non-numeric March values (formula errors?): {bad[:5]}"
    return lay, data.astype(float)


def read_block(path, sheet: str, rows: int, col0: int, cols: int) -> np.ndarray:
    """``rows`` x ``cols`` numbers of a sheet from row SAMPLE_ROW0, column ``col0`` (the Faces
    and Courant sheets of the rat hole), as floats (NaN for empty cells); text (a formula
    error) fails."""
    wb = load_workbook(path, read_only=True, data_only=True)
    try:
        data = [list(r) for r in wb[sheet].iter_rows(
            min_row=SAMPLE_ROW0, max_row=SAMPLE_ROW0 + rows - 1, min_col=col0,
            max_col=col0 + cols - 1, values_only=True)]
    finally:
        wb.close()
    bad = [v for r in data for v in r if not isinstance(v, (int, float)) and v is not None]
    assert not bad, f"{path}: non-numeric {sheet} values (formula errors?): {bad[:5]}"
    return np.array([[np.nan if v is None else v for v in r] for r in data], dtype=float)


def set_input(src, dst, name: str, value: float) -> Path:
    """Copy a workbook with the numeric Inputs cell of ``name`` changed, as an engineer would.

    The cell is edited in the sheet XML, so everything else (formulas, names, chart) is kept
    byte for byte (openpyxl would drop the chart on loading).
    """
    with zipfile.ZipFile(src) as zin:
        items = [(info, zin.read(info.filename)) for info in zin.infolist()]
    sheet = "xl/worksheets/sheet1.xml"   # Inputs is the first sheet
    out = io.BytesIO()
    with zipfile.ZipFile(out, "w", zipfile.ZIP_DEFLATED) as zout:
        for info, data in items:
            if info.filename == sheet:
                text = data.decode("utf-8")
                m = re.search(rf'<c r="A(\d+)"[^>]*t="inlineStr"><is><t>{re.escape(name)}</t>',
                              text)
                if m is None:
                    raise KeyError(name)
                text, n = re.subn(rf'(<c r="B{m.group(1)}"[^>]*>)<v>[^<]*</v>',
                                  rf"\g<1><v>{float(value)!r}</v>", text)
                if n == 0:  # an empty cell (J): give it the value
                    text, n = re.subn(rf'<c r="B{m.group(1)}"([^>]*?)/>',
                                      rf'<c r="B{m.group(1)}"\g<1>><v>{float(value)!r}</v></c>',
                                      text)
                assert n == 1, f"Inputs!B{m.group(1)} is not a numeric cell"
                data = text.encode("utf-8")
            zout.writestr(info, data)
    Path(dst).write_bytes(out.getvalue())
    return Path(dst)


def engine_or_skip() -> str:
    """The soffice path; skip without it, but fail under CI=true (the engine is required there)."""
    engine = find_engine()
    if engine is None:
        msg = ("LibreOffice (soffice) not installed: apt-get install -y "
               "--no-install-recommends libreoffice-calc-nogui")
        if os.environ.get("CI", "").lower() == "true":
            pytest.fail("CI=true but " + msg)
        pytest.skip(msg)
    return engine


def recalculated_set(tmp_root: Path) -> dict:
    """Recalculate all committed workbooks and their changed copies once; returns paths.

    ``{"base": {case: path}, "changed": {case: path}, "variants": {name: path},
    "seconds": float}``.
    """
    if "set" in _CACHE:
        return _CACHE["set"]
    engine = engine_or_skip()
    src = tmp_root / "in"
    src.mkdir(parents=True, exist_ok=True)
    inputs = []
    for case in CASES:
        base = src / f"{case}.xlsx"
        shutil.copyfile(SHEETS_DIR / f"{case}.xlsx", base)
        inputs.append(base)
        inputs.append(set_input(base, src / f"{case}_changed.xlsx", *changed_input(case)))
    for name, (case, kw) in VARIANTS.items():
        inputs.append(save_workbook(formula_workbook(case, **kw), src / f"{name}.xlsx"))
    t0 = time.perf_counter()
    outs = recalculate(inputs, tmp_root / "out", engine=engine)
    seconds = time.perf_counter() - t0
    by_name = {p.stem: p for p in outs}
    _CACHE["set"] = {"base": {c: by_name[c] for c in CASES},
                     "changed": {c: by_name[f"{c}_changed"] for c in CASES},
                     "variants": {v: by_name[v] for v in VARIANTS},
                     "seconds": seconds}
    return _CACHE["set"]
