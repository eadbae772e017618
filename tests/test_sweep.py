"""Design studies (psarc.sweep) and lazy results (psarc.result.Lazy).

The sweep's rows are checked against psarc.solve's own tables (bit for bit where the same
arithmetic is done, to round-off where the spectral march groups its products differently),
against themselves with worker processes, and through an interrupted run in a subprocess.
"""
from __future__ import annotations

import math
import os
import pickle
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import psarc
from psarc import io as pio
from psarc.admissibility import META_KEYS
from psarc.sweep import (
    CENTRED_CASES,
    default_quantities,
    height_column,
    quantities_of,
    sweep,
)

REPO = Path(__file__).resolve().parents[1]
#: Small grids: every case in well under a second.
SMALL = {"silo2d": {}, "wedge2d": {}, "silo3d": {}, "cone3d": {}, "silo_wedge2d": {},
         "silo_cone3d": {}, "insert3d": {},
         "rathole3d": {"cohesion_Pa": 2000.0, "rathole_half_angle_deg": 5.0}}
METHODS = ("explicit", "accurate")
ALL = [(c, m) for c in SMALL for m in METHODS]


def solve(case, method, **kw):
    return psarc.solve(case, method=method, **{**SMALL[case], "n_cells": 10, **kw})


# ---- lazy results ------------------------------------------------------------------------------
def frames_equal(a, b):
    if isinstance(a, pd.DataFrame):
        pd.testing.assert_frame_equal(a, b, check_exact=True)
    else:
        assert (a is None and b is None) or np.array_equal(a, b)


@pytest.mark.parametrize("case,method", ALL)
def test_lazy_tables_are_the_same_whichever_is_read_first(case, method):
    eager = solve(case, method)
    first = {"field": eager.field, "slices": eager.slices, "wall": eager.wall}
    lazy = solve(case, method)
    assert "field" not in lazy.__dict__          # not made by the solver ...
    wall, meta, tables = lazy.wall, lazy.meta, lazy.tables
    assert "field" not in lazy.__dict__          # ... nor by reading the wall, meta, tables
    frames_equal(first["wall"], wall)
    frames_equal(first["slices"], lazy.slices)
    frames_equal(first["field"], lazy.field)
    assert lazy.field is lazy.field              # made once
    assert meta.keys() == eager.meta.keys()
    for name in tables:
        frames_equal(eager.tables[name], tables[name])
    if case in ("silo3d", "cone3d", "silo_cone3d", "insert3d", "rathole3d"):
        assert np.isfinite(lazy.field["sigma_phi_Pa"]).any()   # the hoop stress is in it


@pytest.mark.parametrize("case", ["cone3d", "insert3d"])
def test_a_field_table_owns_its_columns(case):
    # the columns are filled in place in one block (psarc.result): none shares memory with
    # another, with the scene or with a later result, so writing into the table changes nothing
    # else
    res = solve(case, "accurate")
    fld, r = res.field, res.scene.r.copy()
    columns = [fld[c].to_numpy() for c in fld.columns]
    assert not any(np.shares_memory(a, b) for i, a in enumerate(columns) for b in columns[i + 1:])
    assert not any(np.shares_memory(a, res.scene.r) for a in columns)
    fld.loc[:, ["r_m", "eta", "sigma_R_Pa"]] = -1.0
    assert np.array_equal(res.scene.r, r)
    frames_equal(solve(case, "accurate").field.drop(columns=["r_m", "eta", "sigma_R_Pa"]),
                 fld.drop(columns=["r_m", "eta", "sigma_R_Pa"]))


def test_a_lazy_result_pickles_with_its_tables():
    res = solve("cone3d", "accurate")
    back = pickle.loads(pickle.dumps(res))
    pd.testing.assert_frame_equal(back.field, solve("cone3d", "accurate").field, check_exact=True)
    assert back.slices is None


# ---- the rows against psarc.solve ---------------------------------------------------------------
def summary(res) -> dict:
    w = res.wall
    k = int(np.argmax(w["sigma_w_Pa"].to_numpy()))
    out = {"sigma_w_max_Pa": w["sigma_w_Pa"].iloc[k], "x_at_sigma_w_max_m": w["x_m"].iloc[k],
           "tau_w_max_Pa": w["tau_w_Pa"].max(), "x_last_m": w["x_m"].iloc[-1],
           "sigma_w_last_Pa": w["sigma_w_Pa"].iloc[-1],
           "sigma_R_axis_last_Pa": w["sigma_R_axis_Pa"].iloc[-1],
           "vertical_force_last_N": w["vertical_force_N"].iloc[-1]}
    out.update({k: (math.nan if v is None else v) for k, v in res.meta.items()
                if v is None or (isinstance(v, (int, float)) and not isinstance(v, bool))})
    return out


@pytest.mark.parametrize("case,method", ALL)
def test_rows_are_the_summaries_of_psarc_solve(case, method):
    phis = [35.0, 40.0]
    table = sweep(case, {"phi_deg": phis}, method=method, quantities="all",
                  **{**SMALL[case], "n_cells": 10})
    assert list(table["phi_deg"]) == phis and (table["refusal"] == "").all()
    assert set(quantities_of(case, method)) <= set(table.columns)
    for i, phi in enumerate(phis):
        ref = summary(solve(case, method, phi_deg=phi))
        # every number of the solver's meta can be requested (the list is not stale)
        # (not the field's admissibility summary: it needs the field, which a sweep does not make)
        assert set(ref) - {"apex_f0"} - set(META_KEYS) <= set(quantities_of(case, method))
        for q in quantities_of(case, method):
            got, want = table[q].iloc[i], ref.get(q, math.nan)
            if case in CENTRED_CASES and method == "accurate":
                # the same spectral solution, its products grouped differently: round-off
                if q == "error_estimate":
                    assert got == pytest.approx(want, abs=1e-13)
                else:
                    assert got == pytest.approx(want, rel=1e-12, abs=1e-12 * abs(want) + 1e-300), q
            else:  # the same arithmetic: bit for bit
                assert got == want or (math.isnan(got) and math.isnan(want)), q


def test_default_quantities_carry_the_error_estimate_and_the_insert_force():
    assert "error_estimate" in default_quantities("cone3d", "accurate")
    assert "error_estimate" not in default_quantities("cone3d", "explicit")
    t = sweep("insert3d", {"insert_base_radius_m": [0.25, 0.3]}, n_cells=10)
    assert t["insert_vertical_force_N"].gt(0).all()
    t = sweep("cone3d", {"alpha_deg": [15.0]}, method="accurate")
    assert 0 <= t["error_estimate"].iloc[0] < 1e-8


def test_wall_stress_at_chosen_heights():
    res = solve("cone3d", "accurate")
    w = res.wall
    x_arc = float(w["x_m"].iloc[300])                          # a height on an arc
    t = sweep("cone3d", {"phi_deg": [30.0]}, method="accurate", n_cells=10,
              wall_heights_m=[x_arc, 1.5, 99.0])
    # accurate, centred: the spectral solution itself at that height
    assert t[height_column(x_arc)].iloc[0] == pytest.approx(w["sigma_w_Pa"].iloc[300], rel=1e-12)
    assert math.isnan(t[height_column(99.0)].iloc[0])        # above the wall
    lin = np.interp(1.5, w["x_m"][::-1], w["sigma_w_Pa"][::-1])
    assert t[height_column(1.5)].iloc[0] == pytest.approx(lin, rel=1e-4)   # arcs ~0.3% apart
    # explicit: linear interpolation between the arcs
    ex = solve("silo2d", "explicit")
    t = sweep("silo2d", {"phi_deg": [30.0]}, n_cells=10, wall_heights_m=[2.5])
    xs, sw = ex.wall["x_m"].to_numpy(), ex.wall["sigma_w_Pa"].to_numpy()
    assert t[height_column(2.5)].iloc[0] == np.interp(2.5, xs[::-1], sw[::-1])


# ---- refusals and validation ---------------------------------------------------------------------
def test_a_refused_design_is_a_row_with_its_reason():
    t = sweep("silo2d", {"phi_w_deg": [10.0, 35.0, 20.0]}, phi_deg=30.0, n_cells=8)
    assert list(t["phi_w_deg"]) == [10.0, 35.0, 20.0]
    assert t["refusal"].iloc[1].startswith("phi_w_deg must not exceed phi_deg (30.0); got 35.0")
    assert t.drop(columns=["phi_w_deg", "refusal"]).iloc[1].isna().all()
    assert (t["refusal"].iloc[[0, 2]] == "").all() and t["sigma_w_max_Pa"].iloc[[0, 2]].gt(0).all()
    # a physics refusal of the solver: an unstable requested grid
    t = sweep("silo2d", {"n_arcs": [3, 400]}, n_cells=8)
    assert "unstable" in t["refusal"].iloc[0] and t["refusal"].iloc[1] == ""


@pytest.mark.parametrize("kwargs,match", [
    (dict(case="silo9d", grid={"phi_deg": [30]}), "unknown case 'silo9d'; valid: silo2d"),
    (dict(method="exact"), "method must be one of explicit, accurate; got 'exact'"),
    (dict(grid={"phi": [30]}), "grid: unknown parameter 'phi' for case 'silo2d'; valid:"),
    (dict(grid={"phi_deg": [30, 95]}),
     r"grid phi_deg\[1\]: phi_deg must be in \[0, 89\] \[deg\], got 95"),
    (dict(grid={"phi_deg": []}), "grid phi_deg: needs at least one value"),
    (dict(grid={"phi_deg": [30]}, phi_deg=30), "phi_deg is both swept and given as a fixed"),
    (dict(grid="phi_deg=30"), "grid must be a dict of parameter lists"),
    (dict(grid=[{"phi_deg": 30}, {"rho_kg_m3": 1}]), r"grid\[0\]: every design needs the same"),
    (dict(quantities=["sigma_max"]), "unknown quantity 'sigma_max' for case 'silo2d' by method"),
    (dict(quantities=["apex_f0"]), "unknown quantity 'apex_f0'"),
    (dict(jobs=0), "jobs must be a whole number of at least 1, got 0"),
    (dict(wall_heights_m=[-1.0]), r"wall_heights_m must be finite heights >= 0 \[m\], got -1.0"),
    (dict(grid={"phi_deg": list(range(20, 40)), "phi_w_deg": [5, 10]}, max_designs=30),
     "the grid has 40 designs, more than max_designs=30; stream them to a file"),
    (dict(n_modes=2), "n_modes must be a whole number of at least 4, got 2"),
    (dict(rho_kg_m3=-1.0), r"rho_kg_m3 must be in \(0, inf\)"),
])
def test_bad_inputs_are_refused_before_anything_is_solved(kwargs, match):
    kw = {"case": "silo2d", "grid": {"phi_deg": [30.0]}, **kwargs}
    with pytest.raises(ValueError, match=match):
        sweep(kw.pop("case"), kw.pop("grid"), **kw)


def test_explicit_tables_of_designs():
    designs = [{"phi_deg": 30.0, "phi_w_deg": 20.0}, {"phi_deg": 40.0, "phi_w_deg": 15.0}]
    a = sweep("silo2d", designs, n_cells=8)
    b = sweep("silo2d", pd.DataFrame(designs), n_cells=8)
    pd.testing.assert_frame_equal(a, b, check_exact=True)
    c = sweep("silo2d", {"phi_deg": [30.0], "phi_w_deg": [20.0]}, n_cells=8)
    pd.testing.assert_frame_equal(a.iloc[:1], c, check_exact=True)


# ---- workers -------------------------------------------------------------------------------------
@pytest.mark.parametrize("case,method", [("cone3d", "accurate"), ("silo_cone3d", "explicit"),
                                         ("insert3d", "explicit")])
def test_two_workers_give_the_rows_of_one_bit_for_bit(case, method):
    grid = {"phi_deg": [25.0, 30.0, 35.0, 40.0], "phi_w_deg": [15.0, 32.0]}   # refusals among them
    kw = dict(method=method, quantities="all", chunk_size=3, **{**SMALL[case], "n_cells": 8})
    one = sweep(case, grid, jobs=1, **kw)
    two = sweep(case, grid, jobs=2, **kw)
    assert (one["refusal"] != "").any() and (one["refusal"] == "").any()
    pd.testing.assert_frame_equal(one, two, check_exact=True)


def test_two_workers_keep_every_design_over_many_chunks():
    # more chunks than the 4 jobs kept in flight: the iterator of designs must survive the
    # result rows coming back (a rebinding of one name once fed result rows in as designs)
    grid = {"phi_deg": [20.0 + i for i in range(20)]}
    one = sweep("silo2d", grid, jobs=1, chunk_size=1, n_cells=5)
    two = sweep("silo2d", grid, jobs=2, chunk_size=1, n_cells=5)
    assert len(two) == 20 and (two["refusal"] == "").all()
    pd.testing.assert_frame_equal(one, two, check_exact=True)


# ---- streaming and interruption ------------------------------------------------------------------
def test_a_streamed_sweep_equals_the_table_in_memory(tmp_path):
    grid = {"phi_deg": [30.0, 35.0], "phi_w_deg": [10.0, 20.0, 33.0],
            "state": ["passive", "active"]}
    path = tmp_path / "s.csv"
    done = sweep("wedge2d", grid, method="accurate", out=path, jobs=2, chunk_size=5,
                 wall_heights_m=[1.0], n_cells=8)
    mem = sweep("wedge2d", grid, method="accurate", wall_heights_m=[1.0], n_cells=8)
    assert (done.designs, done.refused) == (12, int((mem["refusal"] != "").sum())) and done.refused
    header, table = pio.read_csv(path)
    assert header[-1] == "status: complete, 12 designs (2 refused)"
    assert "input: n_cells = 8 [-]" in header and "swept: phi_deg, phi_w_deg, state" in header
    table.columns = [pio.library_column(c) for c in table.columns]
    table["refusal"] = table["refusal"].fillna("")
    assert list(table.columns) == list(mem.columns)
    pd.testing.assert_frame_equal(table, mem, check_exact=True, check_dtype=False)
    assert [p.name for p in tmp_path.iterdir()] == ["s.csv"]   # no temporary file left
    with pytest.raises(FileExistsError, match="exists; pass force=True"):
        sweep("wedge2d", grid, out=path)


SLOW_SWEEP = ["sweep", "silo2d", "--param", "height_m=1:30:3000", "--n-cells", "4"]


@pytest.mark.parametrize("signum,jobs", [(signal.SIGINT, 1), (signal.SIGTERM, 1),
                                         (signal.SIGINT, 2), (signal.SIGTERM, 2)])
def test_an_interrupted_sweep_leaves_a_valid_partial_file(tmp_path, signum, jobs):
    path = tmp_path / "s.csv"
    env = dict(os.environ, PYTHONPATH=str(REPO))
    # Ctrl-C as at a terminal: a suite started in the background (nohup, `&`) hands its
    # children SIGINT ignored, and Python then keeps it ignored
    proc = subprocess.Popen([sys.executable, "-m", "psarc", *SLOW_SWEEP, "--jobs", str(jobs),
                             "-o", str(path)], env=env, stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True,
                            preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.monotonic() + 60
    while time.monotonic() < deadline:   # wait for some rows in the temporary file
        parts = list(tmp_path.glob(".s.csv.*.partial"))
        if parts and parts[0].read_text().count("\n") > 60:
            break
        assert proc.poll() is None, proc.communicate()
        time.sleep(0.05)
    proc.send_signal(signum)
    out, err = proc.communicate(timeout=60)
    assert proc.returncode == 130, err
    assert f"interrupted by {signal.Signals(signum).name}" in err
    header, table = pio.read_csv(path)
    n = len(table)
    assert 0 < n < 3000 and header[-1].startswith("status: interrupted by ")
    assert f"after {n} of 3000 designs" in header[-1]
    assert [p.name for p in tmp_path.iterdir()] == ["s.csv"]
    # the rows done are the first rows of the study, whole and exact
    heights = list(np.linspace(1.0, 30.0, 3000))[:n]
    ref = sweep("silo2d", {"height_m": heights}, quantities="all", n_cells=4)
    got = table.rename(columns=pio.library_column)
    for col in ("height_m", "sigma_w_max_Pa", "vertical_force_last_N"):
        assert got[col].tolist() == ref[col].tolist()


def test_the_command_line_sweep_with_workers_and_a_refused_point(tmp_path):
    from psarc import cli

    paths = [tmp_path / f"s{j}.csv" for j in (1, 2)]
    for j, p in zip((1, 2), paths, strict=True):
        assert cli.main(["sweep", "silo2d", "--param", "phi_w_deg=10:40:4", "--n-cells", "8",
                         "--jobs", str(j), "-o", str(p)]) == 0
    assert paths[0].read_text() == paths[1].read_text()
    _, t = pio.read_csv(paths[0])
    assert t["refusal"].iloc[3].startswith("phi_w_deg must not exceed phi_deg")


def test_progress_shows_the_rate_and_the_time_left():
    import io

    from psarc.sweep import ProgressBar

    class Tty(io.StringIO):
        def isatty(self):
            return True

    tty, pipe = Tty(), io.StringIO()
    for stream in (tty, pipe):
        bar = ProgressBar(10, stream=stream)
        bar.start -= 2.0           # two seconds in
        bar.update(4)
        bar.close(10)
    assert pipe.getvalue() == ""
    text = tty.getvalue()
    assert "4/10 designs 2/s 3 s left" in text and text.endswith("\n")


def test_the_benchmark_section_is_replaced_in_place_and_kept_by_bench_accuracy(tmp_path):
    import importlib.util

    spec = importlib.util.spec_from_file_location("bench_sweep", REPO / "tools" / "bench_sweep.py")
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    md = tmp_path / "numerics.md"
    md.write_text("# Numerics\n\n## 8. Reproduce\n")
    bench.write_section(md, f"{bench.BEGIN}\none\n{bench.END}\n")
    bench.write_section(md, f"{bench.BEGIN}\ntwo\n{bench.END}\n")
    text = md.read_text()
    assert text == f"# Numerics\n\n## 8. Reproduce\n\n{bench.BEGIN}\ntwo\n{bench.END}\n"
    src = (REPO / "tools" / "bench_accuracy.py").read_text()
    assert bench.BEGIN in src   # bench_accuracy keeps the section when it rewrites the file


@pytest.mark.parametrize("case,kw", [
    ("silo2d", dict(phi_w_deg=0.0)),        # g I - M singular: the augmented march
    ("silo2d", dict(phi_w_deg=0.001)),      # the split would cancel digits: the whole state decides
    ("wedge2d", dict(spacing="uniform", outlet_half_width_m=0.1)),   # non-uniform steps in ln r
    ("cone3d", dict(state="active", cohesion_Pa=500.0, surcharge_Pa=2000.0)),
])
def test_the_projected_spectral_march_on_every_path(case, kw):
    t = sweep(case, {"phi_deg": [30.0]}, method="accurate", n_cells=8, **kw)
    w = psarc.solve(case, method="accurate", phi_deg=30.0, n_cells=8, **kw).wall
    assert t["refusal"].iloc[0] == ""
    for q, col in (("sigma_w_max_Pa", "sigma_w_Pa"), ("sigma_w_last_Pa", "sigma_w_Pa"),
                   ("sigma_R_axis_last_Pa", "sigma_R_axis_Pa"),
                   ("vertical_force_last_N", "vertical_force_N")):
        want = w[col].max() if q.endswith("max_Pa") else w[col].iloc[-1]
        assert t[q].iloc[0] == pytest.approx(want, rel=1e-12), q


def test_the_shared_squares_give_numpys_matrix_powers_bit_for_bit():
    """The projected march's powers from the shared squares of E are numpy's matrix_power (the
    same products in the same order) for every exponent it takes, whichever squares exist."""
    from psarc.solvers.spectral import _doubling, _matrix_power

    E = np.random.default_rng(5).standard_normal((9, 9)) / 3.0
    for k in range(70):
        for squares in ([E], [E, E @ E], _grown_squares(E, 7)):
            assert np.array_equal(_matrix_power(squares, k), np.linalg.matrix_power(E, k)), k
    R0 = np.random.default_rng(6).standard_normal((2, 9))
    for count in (1, 2, 5, 16, 17):
        out = _doubling(R0, [E], count)
        for k in range(count):
            np.testing.assert_allclose(out[2 * k:2 * k + 2], R0 @ np.linalg.matrix_power(E, k),
                                       rtol=1e-12, atol=1e-12 * np.max(np.abs(out)))


def _grown_squares(E, n):
    squares = [E]
    while len(squares) < n:
        squares.append(squares[-1] @ squares[-1])
    return squares


# ---- the fast paths against the reference implementations -------------------------------------
@pytest.mark.parametrize("case,kw", [("cone3d", {}), ("cone3d", {"state": "active"}),
                                     ("silo3d", {}), ("wedge2d", {}), ("silo2d", {})])
def test_the_hoop_stress_matrices_are_the_chain_rule_of_the_horizontal_balance(case, kw):
    from psarc.azimuthal import (
        horizontal_divergence,
        horizontal_residual_spectral,
        sigma_phi_equilibrium,
        sigma_phi_spectral,
        spectral_derivatives,
    )
    from psarc.solve import build_scene
    from psarc.solvers.spectral import solve_nodes

    scene = build_scene(case, **kw)
    m = 36
    nodes = solve_nodes(scene, m)
    eta = np.concatenate([scene.eta_centres, [1.0]])
    sig, d_dr, d_deta = spectral_derivatives(scene.family, scene.k_ratio, scene.gamma, scene.r,
                                             nodes, eta)
    hoop = sigma_phi_equilibrium(scene.family, scene.k_ratio, scene.r, eta, sig, d_dr, d_deta)
    div = horizontal_divergence(scene.family, scene.k_ratio, scene.r, eta, sig, d_dr, d_deta)
    # the same derivatives grouped differently: the round-off of spectral differentiation
    # (m^2 eps ~ 3e-13) is all that separates them
    got = sigma_phi_spectral(scene, eta, m, nodes=nodes)
    assert np.max(np.abs(got - hoop)) <= 1e-11 * np.max(np.abs(hoop))
    got = horizontal_residual_spectral(scene, eta, m, nodes=nodes)
    assert np.max(np.abs(got - div)) <= 1e-10 * np.max(np.abs(div))


def test_the_insert_contacts_in_closed_form_are_the_family_arcs():
    from psarc.loads import INSERT_PIECES, _inner_ends
    from psarc.solve import build_scene

    for kw in ({}, {"state": "active"}, {"insert_base_radius_m": 0.25}, {"alpha_deg": 30.0}):
        fam = build_scene("insert3d", **kw).family
        for p in fam.pieces:
            if p.name not in INSERT_PIECES:
                continue
            t = np.linspace(p.t_lo, p.t_hi, 9)
            z, x, th = _inner_ends(fam, t)
            z_ref, x_ref = fam.points(t, np.array([0.0]))
            th_ref = fam.theta(np.array([0.0]), t)[:, 0]
            assert np.allclose(z, z_ref[:, 0], rtol=0, atol=1e-14)
            assert np.allclose(x, x_ref[:, 0], rtol=0, atol=1e-14)
            assert np.allclose(th, th_ref, rtol=0, atol=1e-13)
