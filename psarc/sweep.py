"""Design studies: :func:`sweep` solves a case over a grid of designs, one row of quantities each.

A design study needs a few numbers per design (the peak wall stress and its height, the wall
stress at chosen heights, the outlet force, the insert force, the error estimate), not the
whole field, so :func:`sweep` computes only those:

* centred cases (``silo2d``, ``wedge2d``, ``silo3d``, ``cone3d``): straight from the march
  (explicit) or, accurate, from the spectral solution projected on the wall and the axis as it
  is marched (:func:`spectral_wall_axis`: the powers of one matrix exponential applied to two
  row vectors instead of the whole state), with no table built;
* the other cases: :func:`psarc.solve` with its lazy tables (:class:`psarc.result.Lazy`), of
  which only ``Result.wall`` and ``Result.meta`` are read.

The explicit rows equal ``psarc.solve``'s wall table bit for bit; the accurate rows of the
centred cases agree with it to round-off (1e-13 relative: the matrix products are grouped
differently, tests/test_sweep.py).

Every design gives a row, in the order of the grid: a design the model refuses (a
``ValueError`` from the solver, e.g. ``phi_w_deg > phi_deg``, an unstable requested grid, a
tensile transition) is a row with NaN quantities and its reason in the ``refusal`` column, and
the study goes on. The sweep's own inputs are checked before anything is solved (one-line
``ValueError`` naming the input, the rule and the value).

``jobs=N`` solves chunks of designs in N worker processes; the rows are the same, bit for bit
and in the same order, as with ``jobs=1`` (the same code on the same inputs). With ``out=`` the
rows are streamed to a CSV file: it is written to a temporary file beside the target, one chunk
at a time, and moved into place at the end, so memory stays flat for any number of designs. An
interrupted study (Ctrl-C, SIGTERM, an I/O error) still moves the rows done so far into place,
with a last line ``# status: interrupted ...`` instead of ``# status: complete ...``, and raises
:class:`SweepInterrupted`.
"""
from __future__ import annotations

import itertools
import math
import signal
import threading
from collections import deque
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from .cases import CASES, get_case
from .output import files as pio
from .output.files import ProgressBar  # re-exported (psarc.sweep.ProgressBar)
from .solvers.projected import (
    centred_wall_accurate,
    centred_wall_explicit,
    spectral_wall_at_heights,
)

#: Quantities of every case, computed from the wall of the solution (top arc first).
WALL_QUANTITIES = {
    "sigma_w_max_Pa": "peak wall normal stress [Pa]",
    "x_at_sigma_w_max_m": "height of the peak wall normal stress (first arc from the top) [m]",
    "tau_w_max_Pa": "peak wall shear stress [Pa]",
    "x_last_m": "height of the last arc's wall contact (outlet, apex cut-off, insert base) [m]",
    "sigma_w_last_Pa": "wall normal stress on the last arc [Pa]",
    "sigma_R_axis_last_Pa": "radial stress at the axis (innermost cell) on the last arc [Pa]",
    "vertical_force_last_N": "vertical force on the last arc, the outlet force (whole vessel) "
                             "[N; N/m in 2D]",
}
#: Solver facts (``Result.meta``) of a case that may be requested besides the grid and the error
#: estimate (:func:`quantities_of`); NaN where a design has none (``apex_f0`` in the active state).
_META_CASE = {
    "wedge2d": ("apex_f0",), "cone3d": ("apex_f0",),
    "silo_wedge2d": ("hopper_height_m", "transition_force_silo_N", "transition_lens_weight_N",
                     "transition_force_hopper_N", "transition_residual", "apex_f0"),
    "insert3d": ("insert_vertical_force_N", "insert_vertical_force_trapz_N",
                 "insert_horizontal_force_net_N", "insert_horizontal_force_half_N",
                 "insert_apex_zone_end_l_m"),
    "rathole3d": ("sigma_c_Pa", "max_stability_index", "rathole_half_angle_deg"),
}
_META_CASE["silo_cone3d"] = _META_CASE["silo_wedge2d"]
#: Case-specific quantities included by default.
_DEFAULT_CASE = {"insert3d": ("insert_vertical_force_N", "insert_horizontal_force_half_N"),
                 "rathole3d": ("max_stability_index",)}
#: Cases solved without building a Result (see the module docstring).
CENTRED_CASES = ("silo2d", "wedge2d", "silo3d", "cone3d")
METHODS = ("explicit", "accurate")
#: Designs a sweep holds in memory (``out=None``) unless ``max_designs`` says otherwise.
MAX_DESIGNS_IN_MEMORY = 10**6
#: Designs a streamed sweep (``out=FILE``) runs unless ``max_designs`` says otherwise.
MAX_DESIGNS_STREAMED = 10**9
REFUSAL = "refusal"


def quantities_of(case: str, method: str = "explicit") -> tuple[str, ...]:
    """Names of the quantities :func:`sweep` can compute for ``case`` by ``method``.

    Parameters
    ----------
    case : str
        One of ``psarc.CASES``.
    method : {"explicit", "accurate"}
        The solver, as :func:`psarc.solve`.

    Returns
    -------
    tuple of str
        :data:`WALL_QUANTITIES`, the solver's facts (explicit: ``n_cells``, the arcs, the
        largest Courant number ``max_courant``; accurate: ``n_modes``, ``error_estimate``) and
        the case's own (``Result.meta``). The unit is the suffix of the name.

    Examples
    --------
    >>> quantities_of("silo2d")[-3:]
    ('n_cells', 'n_arcs', 'max_courant')
    """
    if method == "explicit":
        grid = (("n_arcs_silo", "n_arcs_hopper") if case in ("silo_wedge2d", "silo_cone3d")
                else ("n_arcs",))
        meta = ("n_cells",) + grid + ("max_courant",)
    else:
        meta = ("n_modes", "error_estimate") + (
            ("field_error_estimate",) if case in ("insert3d", "rathole3d") else ()) + (
            ("insert_force_error_estimate",) if case == "insert3d" else ())
    return tuple(WALL_QUANTITIES) + meta + _META_CASE.get(case, ())


def default_quantities(case: str, method: str = "explicit") -> tuple[str, ...]:
    """The quantities of :func:`sweep` by default: the wall quantities, the error estimate
    (accurate) and the case's own loads.

    Parameters
    ----------
    case : str
        One of ``psarc.CASES``.
    method : {"explicit", "accurate"}
        The solver, as :func:`psarc.solve`.

    Returns
    -------
    tuple of str
        :data:`WALL_QUANTITIES`, ``error_estimate`` (accurate), the insert forces (insert3d) or
        ``max_stability_index`` (rathole3d); a subset of :func:`quantities_of`.

    Examples
    --------
    >>> default_quantities("insert3d", "accurate")[-3:]
    ('error_estimate', 'insert_vertical_force_N', 'insert_horizontal_force_half_N')
    """
    return (tuple(WALL_QUANTITIES) + (("error_estimate",) if method == "accurate" else ())
            + _DEFAULT_CASE.get(case, ()))


def height_column(x_m: float) -> str:
    """Column of the wall normal stress at height ``x_m``: ``sigma_w_at_1.5m_Pa``.

    Parameters
    ----------
    x_m : float
        Height above the base (silo) or apex (hopper), as in ``wall_heights_m``. [m]

    Returns
    -------
    str
        The column name; the height as in the provenance lines (``2.0`` gives ``2``).

    Examples
    --------
    >>> height_column(1.5), height_column(2.0)
    ('sigma_w_at_1.5m_Pa', 'sigma_w_at_2m_Pa')
    """
    return f"sigma_w_at_{pio.format_value(float(x_m))}m_Pa"


# ---- the designs -------------------------------------------------------------------------------
@dataclass(frozen=True)
class _Designs:
    names: tuple
    count: int
    rows: object            # callable -> iterator of value tuples, in the order of the names


def _is_sequence(v) -> bool:
    return isinstance(v, (list, tuple, range, np.ndarray, pd.Series, pd.Index))


def _designs(case: str, grid, spec: dict, fixed: dict) -> _Designs:
    """The designs of ``grid`` (dict: Cartesian product; DataFrame or list of dicts: as given),
    every value checked against its parameter's rule (cross-parameter rules are the solver's:
    a design that breaks one is a refused row)."""
    def check_name(name):
        if not isinstance(name, str) or name not in spec:
            raise ValueError(f"grid: unknown parameter {name!r} for case {case!r}; "
                             f"valid: {', '.join(spec)}")
        if name in fixed:
            raise ValueError(f"grid: {name} is both swept and given as a fixed parameter "
                             f"({name}={fixed[name]!r})")

    def check_values(name, values):
        for i, v in enumerate(values):
            try:
                spec[name].check(v)
            except ValueError as exc:
                raise ValueError(f"grid {name}[{i}]: {exc}") from None

    if isinstance(grid, dict):
        names = tuple(grid)
        lists = []
        for name in names:
            check_name(name)
            values = list(grid[name]) if _is_sequence(grid[name]) else [grid[name]]
            if not values:
                raise ValueError(f"grid {name}: needs at least one value, got an empty list")
            values = [v.item() if isinstance(v, np.generic) else v for v in values]
            check_values(name, values)
            lists.append(values)
        if not names:
            raise ValueError("grid: needs at least one parameter, got an empty dict")
        count = math.prod(len(v) for v in lists)
        return _Designs(names, count, lambda: itertools.product(*lists))
    if isinstance(grid, pd.DataFrame):
        names = tuple(grid.columns)
        for name in names:
            check_name(name)
            check_values(name, [v.item() if isinstance(v, np.generic) else v
                                for v in pd.unique(grid[name])])
        if not names or len(grid) == 0:
            raise ValueError(f"grid: a table of designs needs at least one row and one column, "
                             f"got {len(grid)} rows x {len(names)} columns")
        return _Designs(names, len(grid), lambda: (
            tuple(v.item() if isinstance(v, np.generic) else v for v in row)
            for row in grid.itertuples(index=False, name=None)))
    if isinstance(grid, (list, tuple)) and all(isinstance(d, dict) for d in grid):
        if not grid:
            raise ValueError("grid: a list of designs needs at least one design, got []")
        names = tuple(dict.fromkeys(k for d in grid for k in d))
        for name in names:
            check_name(name)
        missing = next(((i, n) for i, d in enumerate(grid) for n in names if n not in d), None)
        if missing is not None:
            raise ValueError(f"grid[{missing[0]}]: every design needs the same parameters; "
                             f"{missing[1]} is missing")
        for name in names:
            check_values(name, [d[name] for d in grid])
        return _Designs(names, len(grid), lambda: (tuple(d[n] for n in names) for d in grid))
    raise ValueError(f"grid must be a dict of parameter lists, a DataFrame or a list of dicts of "
                     f"designs; got {type(grid).__name__}")


# ---- one design ------------------------------------------------------------------------------
@dataclass(frozen=True)
class _Config:
    case: str
    method: str
    n_modes: int | None
    fixed: dict
    names: tuple
    quantities: tuple
    heights: tuple

    @property
    def columns(self) -> tuple:
        return self.quantities + tuple(height_column(x) for x in self.heights)


def _wall_summary(x, sigma_w, tau_w, axis_last, force_last, heights) -> dict:
    """The wall quantities from the wall arrays of a solution (top arc first)."""
    k = int(np.argmax(sigma_w))
    out = {"sigma_w_max_Pa": float(sigma_w[k]), "x_at_sigma_w_max_m": float(x[k]),
           "tau_w_max_Pa": float(np.max(tau_w)), "x_last_m": float(x[-1]),
           "sigma_w_last_Pa": float(sigma_w[-1]), "sigma_R_axis_last_Pa": float(axis_last),
           "vertical_force_last_N": float(force_last)}
    if heights:
        up = x[::-1]   # increasing heights for np.interp
        lo, hi = float(np.min(x)), float(np.max(x))
        for h in heights:
            out[height_column(h)] = (float(np.interp(h, up, sigma_w[::-1])) if lo <= h <= hi
                                     else math.nan)
    return out


def _centred(scene, method, n_modes, heights) -> dict:
    """The quantities of a centred design without its tables (:mod:`psarc.solvers.projected`)."""
    if method == "explicit":
        w = centred_wall_explicit(scene)
        out = _wall_summary(w.x, w.sigma_w, w.tau_w, w.axis_last, w.force_last, heights)
    else:
        w = centred_wall_accurate(scene, n_modes)
        out = _wall_summary(w.x, w.sigma_w, w.tau_w, w.axis_last, w.force_last, ())
        if heights:   # the spectral solution at the heights, not an interpolation of the arcs
            at = spectral_wall_at_heights(scene, w.meta["n_modes"], heights)
            out.update({height_column(h): float(v) for h, v in zip(heights, at, strict=True)})
    out.update(w.meta)
    return out


def _from_result(res, heights) -> dict:
    """The quantities of a :class:`psarc.result.Result` (only ``wall`` and ``meta`` are read)."""
    w = res.wall
    out = _wall_summary(w["x_m"].to_numpy(), w["sigma_w_Pa"].to_numpy(), w["tau_w_Pa"].to_numpy(),
                        w["sigma_R_axis_Pa"].iloc[-1], w["vertical_force_N"].iloc[-1], heights)
    # the entries known now: not the field summary of a LazyMeta (it would build the field)
    for key, v in dict.items(res.meta):
        if v is None or (isinstance(v, (int, float)) and not isinstance(v, bool)):
            out.setdefault(key, math.nan if v is None else v)
    return out


def design_quantities(case: str, method: str, params: dict, quantities, heights=(),
                      n_modes=None) -> dict:
    """The quantities of one design, as one row of :func:`sweep` computes them.

    Parameters
    ----------
    case : str
        One of ``psarc.CASES``.
    method : {"explicit", "accurate"}
        The solver, as :func:`psarc.solve`.
    params : dict
        The design's parameters, in the case's units (``psarc cases``); not checked here (the
        solver checks them, :func:`sweep` checks its grid first).
    quantities : sequence of str
        Names from :func:`quantities_of`.
    heights : sequence of float
        Heights of the extra columns :func:`height_column` (NaN outside the wall). [m]
    n_modes : int, optional
        As :func:`psarc.solve` (accurate only).

    Returns
    -------
    dict
        Name -> value, the quantities then the height columns; NaN for a quantity the design
        does not have. The unit is the suffix of each name.

    Raises
    ------
    ValueError
        The solver's, if it refuses the design (:func:`sweep` makes it a refused row).
    """
    from .solve import build_scene, solve

    if case in CENTRED_CASES:
        scene = build_scene(case, **params)
        got = _centred(scene, method, n_modes, heights)
    else:
        got = _from_result(solve(case, method=method, n_modes=n_modes, **params), heights)
    return {q: got.get(q, math.nan) for q in list(quantities) + [height_column(h) for h in heights]}


def _one_line(exc: BaseException) -> str:
    text = " ".join(str(exc).split()) or type(exc).__name__
    return text if isinstance(exc, ValueError) else f"internal error ({type(exc).__name__}): {text}"


def _row(cfg: _Config, values) -> tuple:
    params = dict(cfg.fixed, **dict(zip(cfg.names, values, strict=True)))
    try:
        with np.errstate(all="ignore"):
            q = design_quantities(cfg.case, cfg.method, params, cfg.quantities, cfg.heights,
                                  cfg.n_modes)
    except Exception as exc:  # a refused design is a row with its reason, never an abort
        return tuple(values) + (math.nan,) * len(cfg.columns) + (_one_line(exc),)
    return tuple(values) + tuple(q[c] for c in cfg.columns) + ("",)


def _chunk_rows(cfg: _Config, chunk) -> list:
    return [_row(cfg, values) for values in chunk]


_WORKER_CONFIG: _Config | None = None


def _init_worker(cfg: _Config) -> None:
    global _WORKER_CONFIG
    _WORKER_CONFIG = cfg
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles Ctrl-C and stops us
    signal.signal(signal.SIGTERM, signal.SIG_DFL)  # not the parent's handler (forked)


def _worker_chunk(chunk) -> list:
    return _chunk_rows(_WORKER_CONFIG, chunk)


class SweepInterrupted(KeyboardInterrupt):
    """A sweep stopped before its last design (Ctrl-C, SIGTERM); the rows done so far are kept.

    Attributes
    ----------
    done, total : int
        Designs finished, and designs of the study.
    reason : str
        What stopped it (``"interrupted by SIGINT (Ctrl-C)"``, ``"interrupted by SIGTERM"``).
    path : pathlib.Path or None
        The partial file, its last line ``# status: interrupted ...`` (``out=``).
    table : pandas.DataFrame or None
        The rows done, in the order of the grid (in memory).
    """

    def __init__(self, done: int, total: int, reason: str, path=None, table=None):
        super().__init__(f"sweep interrupted ({reason}) after {done} of {total} designs")
        self.done, self.total, self.reason, self.path, self.table = done, total, reason, path, table


@dataclass(frozen=True)
class SweepFile:
    """What a streamed sweep wrote: ``path``, ``designs`` (rows) and ``refused`` (of them)."""

    path: Path
    designs: int
    refused: int


class _Terminated(BaseException):  # not an Exception: no design catches it
    pass


class _Stops:
    """The sweep's SIGINT and SIGTERM handler: raises ``KeyboardInterrupt`` or
    :class:`_Terminated`, but while ``held`` (a chunk of rows being written and counted) keeps
    the exception until :meth:`release`. Blocking the signals cannot do this: another thread of
    the process (the worker pool's) may take a process-directed signal, and Python then raises
    it in the main thread wherever that thread is."""

    def __init__(self):
        self.held, self.pending = False, None

    def __call__(self, signum, frame):
        exc = (KeyboardInterrupt() if signum == signal.SIGINT
               else _Terminated(signal.Signals(signum).name))
        if self.held:
            self.pending = self.pending or exc
        else:
            raise exc

    def release(self):
        """End the hold; raise the signal that came during it, if any."""
        self.held, exc, self.pending = False, self.pending, None
        if exc is not None:
            raise exc


# ---- the sweep -------------------------------------------------------------------------------
def sweep(case: str, grid, *, method: str = "explicit", quantities=None, wall_heights_m=(),
          jobs: int = 1, out=None, force: bool = False, max_designs: int | None = None,
          progress=None, n_modes: int | None = None, chunk_size: int | None = None,
          header: dict | None = None, **params):
    """Solve ``case`` for every design of ``grid``; one row of quantities per design.

    Parameters
    ----------
    case : str
        One of ``psarc.CASES``.
    grid : dict, pandas.DataFrame or list of dict
        A dict of parameter lists (``{"alpha_deg": [10, 20, 30], "state": ["passive",
        "active"]}``): their Cartesian product, the last parameter varying fastest; a scalar is a
        one-value list. Or a table of designs (a DataFrame, or a list of dicts with the same
        keys), one design per row. Values in the case's units (``psarc cases``).
    method : {"explicit", "accurate"}
        As :func:`psarc.solve`.
    quantities : sequence of str or "all", optional
        Columns to compute (:func:`quantities_of`); default :func:`default_quantities`: peak
        wall normal stress ``sigma_w_max_Pa`` and its height ``x_at_sigma_w_max_m``, peak wall
        shear stress, the last arc's height, wall stress, axis stress and vertical force (the
        outlet force) ``vertical_force_last_N``, the error estimate of the accurate solver, and
        the insert forces (insert3d) or the stability index (rathole3d).
    wall_heights_m : sequence of float
        Heights above the base (silo) or apex (hopper) at which to report the wall normal
        stress, as columns ``sigma_w_at_<x>m_Pa`` (NaN outside a design's wall). Accurate solver
        of a centred case: the spectral solution at that height; otherwise linear interpolation
        between the arcs. [m]
    jobs : int
        Worker processes (1: in this process). The rows do not depend on it.
    out : str or path, optional
        Stream the rows to this CSV file (provenance header, units in the column headers) and
        return a :class:`SweepFile` instead of a DataFrame; memory stays flat. An existing file
        is refused unless ``force``.
    force : bool, optional
        Overwrite an existing ``out`` (default False).
    max_designs : int, optional
        Refuse a grid of more designs (default 10**6 in memory, 10**9 streamed).
    progress : bool, optional
        A progress bar with the rate and the time left on stderr; default: if stderr is a
        terminal.
    n_modes : int, optional
        As :func:`psarc.solve`.
    chunk_size : int, optional
        Designs per task of a worker (default: about 64 tasks per worker, at most 256 designs;
        the workers then finish within a short task of each other).
    header : dict, optional
        Further ``key: value`` provenance lines of the file.
    **params
        Parameters fixed for every design (as :func:`psarc.solve`).

    Returns
    -------
    pandas.DataFrame or SweepFile
        One row per design in the order of the grid: the swept parameters, the quantities,
        and ``refusal`` (empty, or the reason the design was refused; its quantities are NaN).

    Raises
    ------
    ValueError
        For a bad input of the sweep itself (unknown case, method, parameter or quantity, a
        value outside its parameter's range, too many designs), before anything is solved.
    SweepInterrupted
        On Ctrl-C or SIGTERM, after the rows done so far are written (``out``) or kept.

    Examples
    --------
    >>> import psarc
    >>> t = psarc.sweep("silo2d", {"phi_w_deg": [10.0, 25.0, 35.0]}, phi_deg=30.0, n_cells=8)
    >>> t[["phi_w_deg", "sigma_w_max_Pa"]].round(1).values.tolist()[:2]
    [[10.0, 55413.8], [25.0, 21037.6]]
    >>> t["refusal"].iloc[2][:40]
    'phi_w_deg must not exceed phi_deg (30.0)'
    """
    if case not in CASES:
        raise ValueError(f"unknown case {case!r}; valid: {', '.join(CASES)}")
    if method not in METHODS:
        raise ValueError(f"method must be one of {', '.join(METHODS)}; got {method!r}")
    spec = {p.name: p for p in get_case(case).PARAMS}
    for name, value in params.items():
        if name not in spec:
            raise ValueError(f"unknown parameter {name!r} for case {case!r}; valid: "
                             f"{', '.join(spec)}")
        spec[name].check(value)
    if n_modes is not None and (isinstance(n_modes, bool)
                                or not isinstance(n_modes, (int, np.integer)) or n_modes < 4):
        raise ValueError(f"n_modes must be a whole number of at least 4, got {n_modes!r}")
    valid = quantities_of(case, method)
    if quantities is None:
        quantities = default_quantities(case, method)
    elif isinstance(quantities, str):
        if quantities != "all":
            raise ValueError(f"quantities must be a list of names or 'all', got {quantities!r}")
        quantities = valid
    quantities = tuple(quantities)
    for q in quantities:
        if q not in valid:
            raise ValueError(f"unknown quantity {q!r} for case {case!r} by method {method!r}; "
                             f"valid: {', '.join(valid)}")
    if len(set(quantities)) != len(quantities):
        raise ValueError(f"quantities: a name is given twice ({', '.join(quantities)})")
    heights = tuple(wall_heights_m)
    for h in heights:
        if isinstance(h, bool) or not isinstance(h, (int, float, np.integer, np.floating)) \
                or not (math.isfinite(h) and h >= 0.0):
            raise ValueError(f"wall_heights_m must be finite heights >= 0 [m], got {h!r}")
    heights = tuple(float(h) for h in heights)
    if len(set(heights)) != len(heights):
        raise ValueError(f"wall_heights_m: a height is given twice ({heights})")
    if isinstance(jobs, bool) or not isinstance(jobs, (int, np.integer)) or jobs < 1:
        raise ValueError(f"jobs must be a whole number of at least 1, got {jobs!r}")
    designs = _designs(case, grid, spec, params)
    cap = max_designs if max_designs is not None else (
        MAX_DESIGNS_IN_MEMORY if out is None else MAX_DESIGNS_STREAMED)
    if designs.count > cap:
        raise ValueError(f"the grid has {designs.count} designs, more than max_designs={cap}"
                         + ("; stream them to a file (out=...) or raise max_designs"
                            if out is None else "; raise max_designs"))
    if chunk_size is None:
        chunk_size = max(1, min(256, -(-designs.count // (64 * int(jobs)))))
    elif isinstance(chunk_size, bool) or not isinstance(chunk_size, int) or chunk_size < 1:
        raise ValueError(f"chunk_size must be a whole number of at least 1, got {chunk_size!r}")

    cfg = _Config(case, method, n_modes, dict(params), designs.names, quantities, heights)
    columns = list(designs.names) + list(cfg.columns) + [REFUSAL]
    text_columns = {n for n in designs.names if spec[n].kind == "choice"} | {REFUSAL}
    sink = None
    if out is not None:
        force_unit = "N" if case.endswith("3d") else "N/m"
        lines = sweep_header(case, method, params, designs.names, n_modes, header)
        sink = pio.CsvStream(out, lines, columns, text_columns, force_unit, force)
    kept = [] if sink is None else None
    bar = pio.ProgressBar(designs.count, enabled=progress)
    done = refused = 0
    reason = None
    stops, old = _Stops(), {}
    if threading.current_thread() is threading.main_thread():
        old[signal.SIGTERM] = signal.signal(signal.SIGTERM, stops)
        if signal.getsignal(signal.SIGINT) is signal.default_int_handler:   # not if ignored
            old[signal.SIGINT] = signal.signal(signal.SIGINT, stops)
    chunks = _run(cfg, designs, int(jobs), chunk_size)
    try:
        for rows in chunks:
            # a signal waits until the rows are written and counted: the status line's count is
            # that of the rows in the file
            stops.held = True
            if sink is not None:
                sink.write(rows)
            else:
                kept.extend(rows)
            done += len(rows)
            refused += sum(1 for r in rows if r[-1])
            stops.release()
            bar.update(done)
    except KeyboardInterrupt:
        reason = "interrupted by SIGINT (Ctrl-C)"
    except _Terminated as exc:
        reason = f"interrupted by {exc}"
    except BaseException as exc:
        reason = f"stopped by an error: {_one_line(exc)}"
        if sink is not None:
            sink.finish(f"{reason}, after {done} of {designs.count} designs ({refused} refused)")
        raise
    finally:
        stops.held = False   # (an error while a chunk was written)
        chunks.close()   # stops the workers
        for signum, handler in old.items():
            signal.signal(signum, handler)
        bar.close(done)
    if reason is not None:
        if sink is not None:
            path = sink.finish(f"{reason}, after {done} of {designs.count} designs "
                               f"({refused} refused)")
            raise SweepInterrupted(done, designs.count, reason, path=path)
        raise SweepInterrupted(done, designs.count, reason, table=_table(kept, columns))
    if sink is not None:
        path = sink.finish(f"complete, {done} designs ({refused} refused)")
        return SweepFile(path=path, designs=done, refused=refused)
    return _table(kept, columns)


def _table(rows, columns) -> pd.DataFrame:
    return pd.DataFrame.from_records(rows, columns=columns)


def _run(cfg: _Config, designs: _Designs, jobs: int, chunk_size: int):
    """Chunks of rows in the order of the designs, from this process or ``jobs`` workers, with
    at most ``4 jobs`` chunks in flight (memory stays flat)."""
    designs_left = designs.rows()   # a name of its own: the closure reads it at every call
    chunks = iter(lambda: list(itertools.islice(designs_left, chunk_size)), [])
    if jobs == 1:
        for chunk in chunks:
            yield _chunk_rows(cfg, chunk)
        return
    import multiprocessing
    from concurrent.futures import ProcessPoolExecutor

    ctx = multiprocessing.get_context("fork" if "fork" in multiprocessing.get_all_start_methods()
                                      else "spawn")
    pool = ProcessPoolExecutor(max_workers=jobs, mp_context=ctx, initializer=_init_worker,
                               initargs=(cfg,))
    pending = deque()
    try:
        for chunk in itertools.chain(chunks, [None]):
            if chunk is not None:
                pending.append(pool.submit(_worker_chunk, chunk))
            while pending and (len(pending) >= 4 * jobs or chunk is None):
                fut = pending.popleft()
                while True:   # short waits, so that a signal is handled at once
                    try:
                        rows = fut.result(timeout=0.5)
                        break
                    except TimeoutError:
                        continue
                yield rows
    finally:
        for fut in pending:
            fut.cancel()
        pool.shutdown(wait=True, cancel_futures=True)


def sweep_header(case: str, method: str, fixed: dict, swept, n_modes=None, extra=None) -> list:
    """Provenance lines of a sweep file: program, case, method, fixed inputs, swept names.

    Parameters
    ----------
    case : str
        One of ``psarc.CASES``.
    method : {"explicit", "accurate"}
        The solver.
    fixed : dict
        The parameters fixed for every design; the other unswept ones get their defaults.
    swept : sequence of str
        Names of the swept parameters (listed, not given a value).
    n_modes : int, optional
        Stated when given.
    extra : dict, optional
        Further ``key: value`` lines (``header=`` of :func:`sweep`).

    Returns
    -------
    list of str
        Lines without the ``#`` (:func:`psarc.output.files.provenance_lines`); inputs with
        their units in brackets.

    Examples
    --------
    >>> sweep_header("silo2d", "explicit", {"phi_deg": 30.0}, ["phi_w_deg"])[1:4]
    ['case: silo2d (2D parallel-sided silo)', 'method: explicit', 'input: phi_deg = 30 [deg]']
    """
    mod = get_case(case)
    units = {p.name: p.unit for p in mod.PARAMS}
    inputs = {p.name: fixed.get(p.name, p.default) for p in mod.PARAMS if p.name not in swept}
    ex = {"swept": ", ".join(swept), "table": "sweep, one row per design"}
    if n_modes is not None:
        ex["n_modes"] = n_modes
    ex.update(extra or {})
    return pio.provenance_lines(program="psarc.sweep", case=case, title=getattr(mod, "TITLE", None),
                                method=method, inputs=inputs, units=units, extra=ex)


__all__ = ["sweep", "design_quantities", "quantities_of", "default_quantities", "height_column",
           "SweepFile", "SweepInterrupted", "ProgressBar", "WALL_QUANTITIES", "CENTRED_CASES"]
