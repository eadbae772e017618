"""Robustness report: tries psarc the way an adversarial user or a failing machine would, and
writes the counts tried and passed per category to docs/robustness.md.

Categories (each case, both methods where they apply):

* ``random valid draws``: seeded random inputs inside the declared ranges through
  :func:`psarc.solve`; passed = finite stresses, compressive effective stresses
  (``sigma_R + T >= 0``) and a finite error estimate, or a one-line ValueError.
* ``invalid values``: NaN, infinities, out-of-range values, 400-digit integers, arrays, lists,
  booleans and strings for every parameter, and bad ``n_modes`` and methods; passed = a
  one-line ValueError naming the parameter.
* ``malformed files``: measurement CSV files read by :func:`psarc.output.files.read_measurements`
  and significance levels of :func:`psarc.compare.compare_with_measurements`; passed = a
  one-line ValueError (or OSError).
* ``size limits``: grids above the caps refused in under 2 s with under 50 MB allocated, and the
  stability advice re-run with the suggested ``n_arcs``; passed = refused as stated, the
  advice accepted.
* ``faults``: output sets written by :func:`psarc.output.files.write_set` with a full disk or a
  failing writer at every file, an interruption (KeyboardInterrupt) at every file, a read-only
  folder; passed = an error naming the file (or the interruption), no file of the set and no
  hidden temporary file left.

``python tools/robustness_report.py`` writes docs/robustness.md (the full run, a few minutes);
``--quick`` runs a small sample and prints the table (the test suite runs it, and checks that
the committed page lists the library's current limits and every category).
"""
from __future__ import annotations

import argparse
import errno
import math
import os
import sys
import tempfile
import time
import tracemalloc
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import psarc  # noqa: E402
from psarc import grid, params  # noqa: E402
from psarc.cases import CASES  # noqa: E402
from psarc.solve import MAX_ERROR_ESTIMATE  # noqa: E402
from psarc.solvers import tracing  # noqa: E402

DOC = ROOT / "docs" / "robustness.md"
CATEGORIES = ("random valid draws", "invalid values", "malformed files", "size limits", "faults")
#: Draws per case and method of the full run and of the quick run.
DRAWS = {"full": 40, "quick": 2}
#: Cases whose accurate solver costs about a second per draw: fewer draws.
COSTLY = {"insert3d", "rathole3d"}
SEED = 20261217


# ---- random valid draws ------------------------------------------------------------------------
#: Scales of the parameters without an upper bound, drawn log-uniformly (SI units); the
#: lengths are drawn over their physical bounds (params.MIN_LENGTH to params.MAX_LENGTH) but
#: the insert and rat-hole sizes and the outlet, which must lie inside the hopper.
SCALES = {"rho_kg_m3": (1e-3, 1e5), "g": (1e-2, 1e3), "surcharge_Pa": (1e-3, 1e9),
          "cohesion_Pa": (1e-3, 1e7), "J": (1.0, 1e4),
          "insert_base_radius_m": (params.MIN_LENGTH, 1e2),
          "rathole_top_diameter_m": (params.MIN_LENGTH, 1e2),
          "outlet_half_width_m": (params.MIN_LENGTH, 1e2)}


def valid_draw(rng: np.random.Generator, case: str) -> dict:
    """Random inputs of ``case`` inside every declared range and cross rule."""
    out = {}
    for p in CASES[case].PARAMS:
        if p.name in ("n_arcs", "n_arcs_silo", "n_arcs_hopper"):
            continue                                  # automatic stable grids
        if p.kind == "choice":
            out[p.name] = str(rng.choice(p.choices))
        elif p.name == "n_cells":
            out[p.name] = int(rng.integers(max(4, p.lo), 13))
        elif p.name in ("rathole_half_angle_deg", "rathole_top_diameter_m"):
            continue
        elif p.lo is not None and p.hi is not None:
            out[p.name] = float(rng.uniform(p.lo, p.hi))
        else:
            lo, hi = SCALES.get(p.name, (params.MIN_LENGTH, params.MAX_LENGTH))
            out[p.name] = min(max(float(math.exp(rng.uniform(math.log(lo), math.log(hi)))), lo),
                              hi)                     # exp(log(lo)) may round below lo
        if p.name == "J" and rng.random() < 0.7:
            out[p.name] = None                         # Mohr-Coulomb
        if p.name in ("surcharge_Pa", "cohesion_Pa") and case != "rathole3d" \
                and rng.random() < 0.5:
            out[p.name] = 0.0
        if p.name == "outlet_half_width_m" and case != "rathole3d" and rng.random() < 0.5:
            out[p.name] = 0.0
        if p.name == "apex_cutoff":
            out[p.name] = float(10 ** rng.uniform(-12, -0.5))
    for name in ("phi_w_deg", "phi_wi_deg"):
        if name in out:
            out[name] = float(rng.uniform(0.0, out["phi_deg"]))
    if out.get("cohesion_Pa", 0.0) > 0.0:
        out["phi_deg"] = max(out["phi_deg"], 1e-3)
    if "insert_apex_height_m" in out:
        out["insert_apex_height_m"] = float(rng.uniform(0.05, 0.95)) * out["height_m"]
    if case == "rathole3d":
        out["rathole_half_angle_deg"] = float(rng.uniform(0.1, 0.9)) * out["alpha_deg"]
    return out


#: Largest grid of a random draw (steps x cells, all sections): the fuzz stays within about
#: a minute; the grids above are the "size limits" category's.
DRAW_MAX_CELLS = 2 * 10**5


def bounded_draw(rng: np.random.Generator, case: str) -> dict:
    """:func:`valid_draw` redrawn (up to 20 times) until its automatic grid has at most
    :data:`DRAW_MAX_CELLS` cells or it is refused."""
    for _ in range(20):
        draw = valid_draw(rng, case)
        try:
            scene = psarc.build_scene(case, **draw)
        except ValueError:
            return draw
        parts = [scene.silo, scene.hopper] if scene.kind == "vessel" else [scene]
        if sum((p.r.size - 1) * p.n_cells for p in parts) <= DRAW_MAX_CELLS:
            return draw
    return draw


def _one_line(exc: BaseException) -> bool:
    return "\n" not in str(exc) and bool(str(exc))


def check_result(res) -> str | None:
    """None if the result is finite and compressive with a finite error estimate; else why."""
    wall = res.wall
    T = res.scene.T
    values = wall.select_dtypes("number").to_numpy(dtype=float)
    if not np.all(np.isfinite(values)):
        return "non-finite wall value"
    for col in ("sigma_R_Pa", "sigma_R_axis_Pa"):
        eff = wall[col].to_numpy() + T
        if np.min(eff) < -1e-9 * max(float(np.max(np.abs(eff))), 1.0):
            return f"tension in {col}"
    err = res.meta.get("error_estimate")
    if err is not None and not err <= MAX_ERROR_ESTIMATE:
        return f"error estimate {err}"
    field = res.field.select_dtypes("number").to_numpy(dtype=float)
    if not np.all(np.isfinite(field)):
        return "non-finite field value"
    return None


def run_valid(mode: str, log) -> tuple[int, int]:
    rng = np.random.default_rng(SEED)
    tried = passed = 0
    for case in CASES:
        for method in psarc.METHODS:
            n = DRAWS[mode] if case not in COSTLY or method == "explicit" \
                else max(1, DRAWS[mode] // 4)
            for _ in range(n):
                draw = bounded_draw(rng, case)
                tried += 1
                try:
                    res = psarc.solve(case, method=method, **draw)
                except ValueError as exc:
                    ok, why = _one_line(exc), f"ValueError: {exc}"
                except Exception as exc:  # noqa: BLE001 - the report counts every failure
                    ok, why = False, f"{type(exc).__name__}: {exc}"
                else:
                    why = check_result(res)
                    ok = why is None
                passed += ok
                if not ok:
                    log(f"valid {case} {method} {draw}: {why}")
    return tried, passed


# ---- invalid values ----------------------------------------------------------------------------
BAD_COMMON = [math.nan, math.inf, -math.inf, 10**400, -(10**400), np.array([1.0, 2.0]),
              [1.0], True, "x", np.array(["a"])]


def invalid_values(case: str):
    """``(params, name)`` pairs: one bad value of parameter ``name`` on the defaults."""
    base = {"cohesion_Pa": 2000.0, "rathole_half_angle_deg": 5.0} if case == "rathole3d" else {}
    for p in CASES[case].PARAMS:
        bad = list(BAD_COMMON)
        if p.kind == "choice":
            bad = [np.array(list(p.choices)), list(p.choices), "none", 3, None if not
                   p.optional else "x"]
        else:
            if p.lo is not None:
                bad.append(p.lo - 1.0 if p.kind == "int" else p.lo - abs(p.lo) * 1e-3 - 1e-9)
            if p.hi is not None:
                bad.append(p.hi + 1 if p.kind == "int" else p.hi + 1.0)
            if p.bound is not None:
                bad.append(p.bound * 10.0)
            if p.bound_lo is not None:
                bad.append(p.bound_lo / 10.0)
            if p.kind == "int":
                bad.append(2.5)
        for v in bad:
            yield {**base, p.name: v}, p.name


def run_invalid(mode: str, log) -> tuple[int, int]:
    tried = passed = 0
    cases = list(CASES) if mode == "full" else ["silo2d", "insert3d"]
    for case in cases:
        for kw, name in invalid_values(case):
            if kw[name] is None:
                continue
            tried += 1
            try:
                psarc.build_scene(case, **kw)
                ok, why = False, "accepted"
            except ValueError as exc:
                ok, why = _one_line(exc) and name in str(exc), str(exc)
            except Exception as exc:  # noqa: BLE001
                ok, why = False, f"{type(exc).__name__}: {exc}"
            passed += ok
            if not ok:
                log(f"invalid {case} {name}={kw[name]!r}: {why}")
    for method, n_modes in [("accurate", v) for v in
                            (math.inf, 24.7, 3000, 20000, 2, "x", [24], math.nan, -5)] \
            + [("explicit", 24.7), ("exact", None), (["explicit"], None)]:
        tried += 1
        try:
            psarc.solve("silo2d", method=method, n_modes=n_modes, n_cells=4)
            ok, why = False, "accepted"
        except ValueError as exc:
            ok, why = _one_line(exc) and ("n_modes" in str(exc) or "method" in str(exc)), exc
        except Exception as exc:  # noqa: BLE001
            ok, why = False, f"{type(exc).__name__}: {exc}"
        passed += ok
        if not ok:
            log(f"invalid method={method!r} n_modes={n_modes!r}: {why}")
    return tried, passed


# ---- malformed files ---------------------------------------------------------------------------
MALFORMED = {
    "empty": "",
    "header only": "x [m],sigma_w [Pa]\n",
    "no height column": "depth [m],sigma_w [Pa]\n1,2\n2,3\n",
    "no stress column": "x [m],foo [Pa]\n1,2\n2,3\n",
    "text value": "x [m],sigma_w [Pa]\n1,abc\n2,3\n",
    "NaN value": "x [m],sigma_w [Pa]\n1,nan\n2,3\n",
    "infinite value": "x [m],sigma_w [Pa]\n1,inf\n2,3\n",
    "unknown unit": "x [furlong],sigma_w [Pa]\n1,2\n2,3\n",
    "binary": "\x00\x01\x02\xff",
    "one row": "x [m],sigma_w [Pa]\n1,2\n",
    "ragged": "x [m],sigma_w [Pa]\n1,2,3,4\n2\n",
}


def run_files(mode: str, log) -> tuple[int, int]:
    from psarc.compare import compare_with_measurements
    from psarc.output.files import read_measurements

    tried = passed = 0
    res = psarc.solve("silo2d", n_cells=4)
    with tempfile.TemporaryDirectory() as tmp:
        for label, text in MALFORMED.items():
            path = Path(tmp) / "data.csv"
            path.write_bytes(text.encode("latin-1"))
            tried += 1
            try:
                data = read_measurements(path)
                compare_with_measurements(res, data, where=str(path))
                ok, why = False, "accepted"
            except (ValueError, OSError) as exc:
                ok, why = _one_line(exc), exc
            except Exception as exc:  # noqa: BLE001
                ok, why = False, f"{type(exc).__name__}: {exc}"
            passed += ok
            if not ok:
                log(f"file {label!r}: {why}")
        good = Path(tmp) / "good.csv"
        good.write_text("x [m],sigma_w [Pa]\n1,2000\n3,5000\n5,8000\n")
        data = read_measurements(good)
        for alpha in (math.nan, -1.0, 0.0, 1.0, 5.0, math.inf, "x", [0.05]):
            tried += 1
            try:
                compare_with_measurements(res, data, alpha=alpha)
                ok, why = False, "accepted"
            except ValueError as exc:
                ok, why = _one_line(exc) and "alpha" in str(exc), exc
            passed += ok
            if not ok:
                log(f"alpha={alpha!r}: {why}")
    return tried, passed


# ---- size limits -------------------------------------------------------------------------------
OVERSIZE = [
    ("insert3d", dict(n_cells=1000, n_arcs=10**6)),
    ("rathole3d", dict(n_cells=1000, n_arcs=10**6, cohesion_Pa=2000.0,
                       rathole_half_angle_deg=5.0)),
    ("silo2d", dict(n_cells=5000, n_arcs=10**4)),
    ("cone3d", dict(spacing="uniform", apex_cutoff=1e-9)),
    ("silo_wedge2d", dict(n_cells=5000, n_arcs_silo=1999, n_arcs_hopper=1999)),
    ("silo_cone3d", dict(n_cells=3000, n_arcs_silo=2000, n_arcs_hopper=2000)),
]


def run_sizes(mode: str, log) -> tuple[int, int]:
    import re

    tried = passed = 0
    for case, kw in OVERSIZE:
        tried += 1
        tracemalloc.start()
        t0 = time.perf_counter()
        try:
            psarc.solve(case, **kw)
            ok, why = False, "accepted"
        except ValueError as exc:
            ok, why = _one_line(exc) and "above the limit" in str(exc), exc
        dt = time.perf_counter() - t0
        peak = tracemalloc.get_traced_memory()[1]
        tracemalloc.stop()
        ok = ok and dt < 2.0 and peak < 50e6
        passed += ok
        if not ok:
            log(f"size {case} {kw}: {why} ({dt:.2f} s, {peak / 1e6:.0f} MB)")
    # the stability advice: a refused given grid, re-run with the suggested count
    rng = np.random.default_rng(SEED + 1)
    n = 30 if mode == "full" else 4
    for i in range(n):
        case = ("silo2d", "silo3d", "wedge2d", "cone3d", "silo_wedge2d", "silo_cone3d",
                "insert3d", "rathole3d")[i % 8]
        draw = valid_draw(rng, case)
        try:
            psarc.solve(case, **draw)
        except ValueError:
            continue                                  # no stable automatic result to compare
        option = "n_arcs" if "n_arcs" in {p.name for p in CASES[case].PARAMS} else \
            str(rng.choice(["n_arcs_silo", "n_arcs_hopper"]))
        try:
            psarc.solve(case, **{**draw, option: 3})
            continue                                  # stable already
        except ValueError as exc:
            m = re.search(rf"use {option}(?: >=|=) ?(\d+)", str(exc))
        tried += 1
        if not m:
            log(f"advice {case} {option}: no suggestion")
            continue
        try:
            psarc.solve(case, **{**draw, option: int(m.group(1))})
            passed += 1
        except ValueError as exc:
            log(f"advice {case} {option}={m.group(1)} refused: {exc}")
    return tried, passed


# ---- faults ------------------------------------------------------------------------------------
def _leftovers(folder: Path) -> list[str]:
    roots = [folder, folder.parent] if folder.parent.exists() else [folder]
    return [p.name for r in roots if r.exists() for p in r.iterdir()
            if p.name.startswith(".")]


def run_faults(mode: str, log) -> tuple[int, int]:
    from psarc.output.files import write_set

    tried = passed = 0
    n_files = 6
    for kind in ("full disk", "failing writer", "interrupt"):
        for k in range(n_files):
            with tempfile.TemporaryDirectory() as tmp:
                for existing in (False, True):
                    out = Path(tmp) / f"out{int(existing)}"
                    if existing:
                        out.mkdir()

                    def make(i, k=k, kind=kind):
                        def f():
                            if i == k:
                                if kind == "full disk":
                                    raise OSError(errno.ENOSPC, "No space left on device")
                                if kind == "interrupt":
                                    raise KeyboardInterrupt
                                raise RuntimeError("writer failed")
                            return f"file {i}\n" * 1000
                        return f

                    files = [(out / f"f{i}.csv", make(i)) for i in range(n_files)]
                    tried += 1
                    try:
                        write_set(files)
                        ok, why = False, "no error"
                    except OSError as exc:
                        ok, why = f"f{k}.csv" in str(exc) and _one_line(exc), exc
                    except (KeyboardInterrupt, RuntimeError) as exc:
                        ok, why = True, exc
                    left = [p.name for p in out.iterdir()] if out.exists() else []
                    hidden = _leftovers(out)
                    ok = ok and not left and not hidden
                    passed += ok
                    if not ok:
                        log(f"fault {kind} at file {k} (existing={existing}): {why}; "
                            f"left {left + hidden}")
    if os.geteuid() != 0:    # root ignores permissions: a read-only folder cannot be made
        with tempfile.TemporaryDirectory() as tmp:
            out = Path(tmp) / "ro"
            out.mkdir()
            out.chmod(0o555)
            tried += 1
            try:
                write_set([(out / "a.csv", lambda: "a\n")])
                ok = False
            except OSError:
                ok = not any(out.iterdir())
            out.chmod(0o755)
            passed += ok
    return tried, passed


LARGEST = ("silo2d", dict(half_width_m=100.0, height_m=10.0, n_cells=5000, n_arcs=2000))


def largest_job() -> tuple[int, float, float]:
    """``(cells, peak resident memory [GB], seconds)`` of the largest accepted grid (explicit
    march and its field table), solved in a fresh process."""
    import subprocess

    case, kw = LARGEST
    code = ("import resource, time, psarc\n"
            "t = time.perf_counter()\n"
            f"r = psarc.solve({case!r}, **{kw!r})\n"
            "n = len(r.field)\n"
            "print(n, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss,"
            " time.perf_counter() - t)\n")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True, env=dict(os.environ, PYTHONPATH=str(ROOT)))
    rows, peak_kb, seconds = out.stdout.split()
    return int(rows), int(peak_kb) * 1024 / 1e9, float(seconds)


RUNNERS = {"random valid draws": run_valid, "invalid values": run_invalid,
           "malformed files": run_files, "size limits": run_sizes, "faults": run_faults}


def table(mode: str, log=lambda msg: None) -> list[tuple[str, int, int]]:
    """``[(category, tried, passed), ...]`` in :data:`CATEGORIES` order."""
    return [(c, *RUNNERS[c](mode, log)) for c in CATEGORIES]


def limits_text() -> str:
    """The documented budgets, from the library's constants."""
    rows = [
        ("march steps of a grid", f"{grid.MAX_ARCS}", "psarc.grid.MAX_ARCS"),
        ("grid cells (steps x cells, both sections of a vessel)", f"{grid.MAX_GRID_CELLS}",
         "psarc.grid.MAX_GRID_CELLS"),
        ("estimated memory of the largest grid", f"{grid.MEMORY_BUDGET_GB:g} GB",
         "psarc.grid.MEMORY_BUDGET_GB"),
        ("Chebyshev values of an accurate solve (arcs x points)", f"{grid.MAX_MODE_VALUES}",
         "psarc.grid.MAX_MODE_VALUES"),
        ("n_modes", f"4 to {params.MAX_MODES}", "psarc.params.MAX_MODES"),
        ("rate evaluations of the method of characteristics", f"{tracing.MAX_EVALS}",
         "psarc.solvers.tracing.MAX_EVALS"),
        ("error estimate of an accepted accurate result", f"{MAX_ERROR_ESTIMATE:g}",
         "psarc.solve.MAX_ERROR_ESTIMATE"),
        ("bulk density rho_kg_m3", f"{params.MAX_DENSITY:g} kg/m3", "psarc.params.MAX_DENSITY"),
        ("gravity g", f"{params.MAX_GRAVITY:g} m/s2", "psarc.params.MAX_GRAVITY"),
        ("surcharge_Pa, cohesion_Pa, T = c / tan(phi)", f"{params.MAX_STRESS:g} Pa",
         "psarc.params.MAX_STRESS"),
        ("material ratio J", f"{params.MAX_J:g}", "psarc.params.MAX_J"),
        ("lengths (heights, half-widths, radii, the outlet unless 0, the insert, the rat hole)",
         f"{params.MIN_LENGTH:g} m to {params.MAX_LENGTH:g} m",
         "psarc.params.MIN_LENGTH, MAX_LENGTH"),
    ]
    lines = ["| limit | value | constant |", "| --- | --- | --- |"]
    lines += [f"| {a} | {b} | `{c}` |" for a, b, c in rows]
    return "\n".join(lines)


def counts_text(rows) -> str:
    lines = ["| category | tried | passed |", "| --- | ---: | ---: |"]
    lines += [f"| {c} | {t} | {p} |" for c, t, p in rows]
    return "\n".join(lines)


def document(rows, largest=None) -> str:
    if largest is None:
        largest = "The largest accepted grid is measured by the full run only.\n"
    else:
        n, gb, sec = largest
        case, kw = LARGEST
        largest = (f"The largest accepted grid ({case}, {kw['n_cells']} cells x {kw['n_arcs']} "
                   f"steps, the explicit march and its field table of {n} rows) peaked at "
                   f"{gb:.2f} GB of resident memory and took {sec:.1f} s on the machine that "
                   "generated this page.\n")
    return f"""# Robustness: bad input, size limits and faults

Generated by `python tools/robustness_report.py` (do not edit by hand; seed {SEED}).

Every accepted input gives finite stresses with compressive effective stresses
(`sigma_R + T >= 0`), or a one-line `ValueError` naming the parameter, the rule and the value.
The checks, each in one place:

- the parameters (`psarc/params.py`): ranges, cross rules and physical bounds far beyond any
  bulk solid or test rig that keep every product of the inputs inside double precision (the
  reason is in each message); integers of any size, arrays and sequences refused in one line;
  `n_modes` a whole number from 4 to `MAX_MODES` (`params.check_n_modes`);
- the lengths (`params.MIN_LENGTH`, `params.MAX_LENGTH`): from a 1 mm laboratory model (a
  hopper outlet a few grains of a fine sand wide) to a 1 km structure (the tallest silos are
  about 100 m high).
  Inside these bounds, and the grid's size caps, every cell area and volume is a normal double
  and every stress (up to `rho g H` at the density and gravity bounds) is far from overflow; a
  cell still underflows only towards an apex cut off at a tiny `apex_cutoff` or in a hopper of
  a vanishing wall angle, which `psarc.grid.check_normal_cells` refuses by name;
- the cost of a job (`psarc.grid.check_cost`), before anything is allocated: steps, cells (the
  total of a vessel's two sections; the annular grids of insert3d and rathole3d included) and,
  for an accurate solve, Chebyshev values; the refusal gives advice;
- the stability advice of a given grid (`psarc.grid.check_courant`, `family_grid`): the
  suggested `n_arcs` is confirmed stable on its own grid before it is given;
- the result (`psarc.solve.check_result`, `psarc.scene.check_stresses`): error estimates
  (global and, for the method of characteristics, local: each end stress against itself) finite
  and at most `MAX_ERROR_ESTIMATE`, stresses finite and compressive; the method of
  characteristics has a budget of rate evaluations;
- output sets (`psarc.output.files.write_set`): written into a hidden temporary folder and moved
  into place, removed on any failure or interruption; SIGTERM is handled like Ctrl-C.

## Limits

{limits_text()}

{largest}
The slow test `tests/test_faults.py::test_largest_accepted_grid_fits` checks that the largest
accepted grid stays within the budget.

## Counts

{counts_text(rows)}
"""


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="a small sample; print the table")
    ap.add_argument("--verbose", action="store_true", help="print every failure")
    args = ap.parse_args(argv)
    log = (lambda msg: print(msg, file=sys.stderr)) if args.verbose else (lambda msg: None)
    mode = "quick" if args.quick else "full"
    import warnings

    warnings.simplefilter("ignore")
    rows = table(mode, log)
    text = document(rows, None if args.quick else largest_job())
    if args.quick:
        print(counts_text(rows))
        return 0 if all(t == p for _, t, p in rows) else 1
    tmp = DOC.with_name(f".{DOC.name}.tmp")
    tmp.write_text(text)
    os.replace(tmp, DOC)
    print(counts_text(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
