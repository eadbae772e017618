"""The rat hole's explicit march on its former and its adopted grid, against the characteristics.

The rat hole's wall stress jumps where the characteristic from the top corner (top arc meets the
free surface) reaches the wall. Two grids:

* ``uniform`` (the former grid): uniform cells in eta, steps equidistributing the Courant number
  (0.8 each, :func:`psarc.grid.family_grid`): the upwind march smears the jump and its largest
  wall error hardly converges;
* ``jump-following`` (adopted, ``psarc.build_scene("rathole3d")``): faces of equal crossing time
  on the top arc (:func:`psarc.cases.rathole3d.equal_time_faces`), the cell the jump crosses at
  Courant number 1 in each step (:func:`psarc.cases.rathole3d.jump_grid`), the locally implicit
  update where other cells exceed 1 (:func:`psarc.solvers.march.locally_implicit_march`). At the
  arrival arc the march's wall value is the one below the jump and is compared with the
  characteristics just below the corner characteristic's arrival
  (``bench_accuracy.explicit_reference``); docs/theory-insert.md I-11.

Usage::

    python tools/rathole_corner_grid_study.py [--cells 20 40 80]

Prints one line per grid and cell count: steps, largest Courant number, largest and mean wall
error (relative to the largest wall stress), and the observed order of the largest error.
Nothing is written.
"""
from __future__ import annotations

import argparse
import dataclasses
import pathlib
import sys

import numpy as np

ROOT = pathlib.Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tools"))

from bench_accuracy import explicit_reference  # noqa: E402

from psarc.grid import family_grid  # noqa: E402
from psarc.result import annular_wall_table  # noqa: E402
from psarc.solve import build_scene, march_annular  # noqa: E402
from psarc.solvers.characteristics import solve_characteristics  # noqa: E402
from psarc.solvers.march import courant_numbers  # noqa: E402

BASE = dict(cohesion_Pa=1000.0, rathole_half_angle_deg=5.0)   # as tools/bench_accuracy.py


def former_grid(sc):
    """The scene on the former grid: uniform cells, equidistributed steps."""
    ef = np.linspace(0.0, 1.0, sc.n_cells + 1)
    r_o = sc.inputs["outlet_half_width_m"] / np.sin(np.radians(sc.inputs["alpha_deg"]))
    return dataclasses.replace(sc, eta_faces=ef,
                               r=family_grid(sc.family, ef, sc.k_ratio, singular_labels=[r_o]))


def measure(n, grid):
    """``(steps, largest Courant number, largest and mean wall error)`` of one grid."""
    sc = build_scene("rathole3d", n_cells=n, **BASE)
    if grid == "uniform":
        sc = former_grid(sc)
    sig, _, _, A, B, _, dr = march_annular(sc, sc.inner_sigma_eff)
    nu = float(np.max(courant_numbers(A[:-1], B, dr[:, None])))
    sol = solve_characteristics(sc, inner_sigma=sc.inner_sigma_eff, field=False)
    zero = np.zeros(sc.r.size)
    ex = annular_wall_table(sc, sig[:, -1], sig[:, 0], zero)["sigma_w_Pa"].to_numpy()
    ref = annular_wall_table(sc, sol["wall"], sol["axis"], zero)["sigma_w_Pa"].to_numpy()
    if grid != "uniform":
        ref = explicit_reference("rathole3d", dict(BASE, n_cells=n), ref)
    err = np.abs(ex - ref) / np.max(np.abs(ref))
    return sc.r.size - 1, nu, float(err.max()), float(err.mean())


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cells", type=int, nargs="+", default=[20, 40, 80])
    args = ap.parse_args(argv)
    print("grid | cells | steps | largest Courant | largest wall error | mean wall error")
    for grid in ("uniform", "jump-following"):
        rows = [(n, *measure(n, grid)) for n in args.cells]
        for n, steps, nu, big, mean in rows:
            print(f"{grid} | {n} | {steps} | {nu:.4f} | {big:.3e} | {mean:.3e}")
        if len(rows) > 1:
            big = [r[3] for r in rows]
            order = np.log(big[-2] / big[-1]) / np.log(rows[-1][0] / rows[-2][0])
            print(f"{grid}: observed order of the largest wall error (last two) {order:.2f}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
