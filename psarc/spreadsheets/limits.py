"""What a spreadsheet model's grid can do: its accuracy and its stability limits.

- :func:`sheet_grid_result`: psarc's result on a sheet's own grid (for the export that diffs
  against the recalculated workbook: ``psarc run CASE --sheet-grid --xlsx``);
- :func:`sheet_accuracy`: the largest wall-stress difference of a sheet (its explicit march on
  its own grid, which the sheet equals to 1e-12) from psarc's accurate solver, written into
  each committed workbook by ``tools/build_spreadsheets.py``;
- :func:`stability_limit`: the largest value of an input (e.g. the insert's wall friction
  angle) for which the sheet's march stays stable (largest Courant number at most 1), by
  bisection; the numbers of spreadsheets/README.md come from here.
"""
from __future__ import annotations

import numpy as np

from .layout import ANNULAR_CASES, spreadsheet_inputs


def sheet_grid_result(case: str, **inputs):
    """psarc's explicit result on the grid of the case's spreadsheet model.

    The centred cases on the committed workbook's ``n_cells`` x ``n_arcs``; insert3d and
    rathole3d on its labels per piece (:func:`psarc.spreadsheets.annular.spreadsheet_result`).
    Its export (:func:`psarc.spreadsheets.to_workbook`) has the workbook's layout, so it can be
    compared with the recalculated model cell by cell.

    Parameters
    ----------
    case : str
        A case with a spreadsheet model.
    **inputs
        The case's inputs; ``n_cells`` and ``n_arcs`` are the sheet's (given ones are ignored),
        the others default to the committed workbook's.

    Returns
    -------
    psarc.Result
        Solved with ``method="explicit"``.
    """
    from ..solve import solve
    from .annular import spreadsheet_result

    inputs = {k: v for k, v in inputs.items() if k not in ("n_cells", "n_arcs")}
    if case in ANNULAR_CASES:
        return spreadsheet_result(case, **inputs)
    return solve(case, method="explicit", **spreadsheet_inputs(case, **inputs))


def _first_of_each_height(wall, skip=None):
    """Wall heights and normal stresses, the first arc of each height (``skip``: an arc
    left out)."""
    if skip is not None:
        wall = wall.drop(index=wall.index[skip])
    x = wall["x_m"].to_numpy()
    _, first = np.unique(x, return_index=True)
    return x[first], wall["sigma_w_Pa"].to_numpy()[first]


def sheet_accuracy(case: str, **inputs) -> float:
    """Largest difference of the sheet's wall normal stress from the accurate solution.

    .. math:: e = \\max_i |\\sigma_w^{sheet}(x_i) - \\sigma_w^{acc}(x_i)| / \\max |\\sigma_w^{acc}|

    over the sheet's wall contacts ``x_i`` (the accurate wall stress interpolated linearly in
    height; where many arcs meet the wall at one point, the first of them). The rat hole's
    arrival arc of the jump from the top corner is left out: its wall stress is two-valued
    there (docs/theory-insert.md I-11, :func:`psarc.cases.rathole3d.jump_arc`).

    Parameters
    ----------
    case : str
        A case with a spreadsheet model.
    **inputs
        The sheet's inputs (default: the committed workbook's).

    Returns
    -------
    float
        ``e`` [-], a fraction of the peak accurate wall normal stress.
    """
    from ..solve import solve

    sheet = sheet_grid_result(case, **inputs)
    params = dict(sheet.inputs)
    for name in ("n_cells", "n_arcs"):
        params.pop(name, None)
    accurate = solve(case, method="accurate", **params)
    skip = None
    if case == "rathole3d":
        from ..cases.rathole3d import jump_arc
        skip = jump_arc(sheet.scene)
    xs, ss = _first_of_each_height(sheet.wall, skip)
    xa, sa = _first_of_each_height(accurate.wall)
    inside = (xs >= xa.min()) & (xs <= xa.max())
    diff = np.abs(ss[inside] - np.interp(xs[inside], xa, sa))
    return float(np.max(diff) / np.max(np.abs(sa)))


def accuracy_text(case: str, error: float, n_cells: int, n_arcs: int) -> str:
    """The accuracy statement of a workbook, e.g. ``"sigma_w within 1.9 % of ..."``.

    Parameters
    ----------
    case : str
        The case.
    error : float
        :func:`sheet_accuracy`. [-]
    n_cells, n_arcs : int
        The sheet's grid.

    Returns
    -------
    str
        One sentence.
    """
    jump = (" (the arrival arc of the jump from the top corner left out: the wall stress is "
            "two-valued there)") if case == "rathole3d" else ""
    return (f"the wall normal stress of this {n_cells}-cell x {n_arcs}-step grid differs from "
            f"psarc's accurate solver (psarc.solve('{case}', method='accurate')) by up to "
            f"{100.0 * error:.2g} % of its peak{jump} (computed when the workbook was built); a "
            "finer grid (formula_workbook with more n_cells and n_arcs) is closer")


def stability_limit(case: str, name: str, lo: float, hi: float, tol: float = 0.01,
                    **inputs) -> float:
    """The largest value of input ``name`` in ``[lo, hi]`` for which the sheet is stable.

    Parameters
    ----------
    case : str
        A case with a spreadsheet model.
    name : str
        The input varied, e.g. ``"phi_wi_deg"``.
    lo, hi : float
        The bracket: the sheet must be stable at ``lo``. [unit of ``name``]
    tol : float
        Width of the final bracket. [unit of ``name``]
    **inputs
        The other inputs (default: the committed workbook's).

    Returns
    -------
    float
        ``hi`` if the sheet is stable there, else the lower end of the final bracket.
    """
    from ..grid import check_courant  # noqa: F401  (the owner of the rule: Courant <= 1)
    from .annular import spreadsheet_scene
    from .rathole import sheet_max_courant

    def stable(v):
        kw = {**inputs, name: v}
        if case in ANNULAR_CASES:
            scene = spreadsheet_scene(case, **kw)
        else:
            from ..cases import get_case

            scene = get_case(case).build_scene(spreadsheet_inputs(case, **kw))
        return sheet_max_courant(scene) <= 1.0

    if not stable(lo):
        raise ValueError(f"{name}={lo} must give a stable sheet for {case!r} (the lower end of "
                         "the bracket)")
    if stable(hi):
        return float(hi)
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if stable(mid) else (lo, mid)
    return float(lo)
