"""The rat hole's explicit march: the jump-following grid and the locally implicit upwind update
(docs/theory-insert.md I-11, psarc.cases.rathole3d.jump_grid,
psarc.solvers.march.locally_implicit_march).

The wall stress jumps where the characteristic from the top corner (top arc against the free
surface) reaches the wall. The grid keeps that jump on a cell face (cell ``i`` of step ``i`` at
Courant number 1), so the first-order march converges at first order in its largest wall error;
at the arrival arc, where the wall value is two-valued, the march gives the value below the jump
and is compared with the characteristics' value just below the corner characteristic's own
arrival.
"""
from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from scipy.integrate import quad

import psarc
from psarc.cases.rathole3d import FACE_SAMPLES, equal_time_faces, jump_arc
from psarc.result import annular_wall_table
from psarc.scene import coefficients
from psarc.solve import build_scene, march_annular
from psarc.solvers.characteristics import solve_characteristics
from psarc.solvers.march import explicit_march_inner, locally_implicit_march
from psarc.solvers.tracing import Corner, Tracer

BASE = dict(cohesion_Pa=1000.0, rathole_half_angle_deg=5.0)   # as tools/bench_accuracy.py


def wall_errors(n_cells, **extra):
    """Wall normal stress of the explicit march against the method of characteristics, relative
    to the largest wall stress; the arrival arc against the value just below the corner
    characteristic's arrival. Returns ``(errors, scene, arrival arc, its offset in steps)``."""
    sc = build_scene("rathole3d", n_cells=n_cells, **BASE, **extra)
    sigma, *_ = march_annular(sc, sc.inner_sigma_eff)
    ja = jump_arc(sc)
    t_arrival = float(Corner(Tracer(sc)).t_of_eta(np.array([1.0]))[0])
    r_ref = sc.r.copy()
    r_ref[ja] = t_arrival - 1e-9 * (t_arrival - sc.r[-1])
    ref_sc = dataclasses.replace(sc, r=r_ref)
    sol = solve_characteristics(ref_sc, inner_sigma=sc.inner_sigma_eff, field=False)
    zero = np.zeros(sc.r.size)
    ex = annular_wall_table(sc, sigma[:, -1], sigma[:, 0], zero)["sigma_w_Pa"].to_numpy()
    ref = annular_wall_table(ref_sc, sol["wall"], sol["axis"], zero)["sigma_w_Pa"].to_numpy()
    offset = (sc.r[ja] - t_arrival) / (sc.r[ja - 1] - sc.r[ja])
    return np.abs(ex - ref) / np.max(np.abs(ref)), sc, ja, offset


@pytest.fixture(scope="module")
def default():
    return wall_errors(psarc.CASES["rathole3d"].PARAMS[-2].default)


def test_default_grid_wall_error_within_2_percent_of_the_characteristics(default):
    err, sc, ja, offset = default
    assert sc.n_cells == 40
    assert err.max() <= 2e-2
    # the jump reaches the wall face at arc N, within a small part of a step of the corner
    # characteristic's arrival: every other arc lies on the same side of the jump in both
    assert ja == sc.n_cells and abs(offset) < 0.1


def test_largest_wall_error_converges_at_first_order():
    big = [wall_errors(n)[0].max() for n in (20, 40, 80)]
    orders = np.log2(np.array(big[:-1]) / np.array(big[1:]))
    assert np.all(orders >= 0.9), (big, orders)


def test_the_jump_crosses_one_cell_per_step_at_courant_number_one(default):
    _, sc, ja, _ = default
    A, B, _, dr = coefficients(sc)
    i = np.arange(ja)
    nu = dr[i] * -B[i, i + 1] / A[i, i]
    np.testing.assert_allclose(nu, 1.0, rtol=0, atol=1e-12)
    # the march leaves no stress of the top arc behind the jump: at arc N every cell holds the
    # free-surface side, which differs from the march with the jump cell's old content kept
    sigma, *_ = march_annular(sc, sc.inner_sigma_eff)
    assert np.all(np.isfinite(sigma)) and sigma.min() > 0.0


def test_faces_have_equal_crossing_times_on_the_top_arc(default):
    """The faces split the crossing time ``int a / (-b) d eta`` of the top arc into equal parts
    (checked by adaptive quadrature of the family's own coefficients)."""
    _, sc, _, _ = default
    fam, r0 = sc.family, np.array([sc.r[0]])

    def density(eta):
        e = np.array([eta - 5e-7, eta + 5e-7])
        a = fam.projected_area(r0, e)[0, 0] / 1e-6      # d A / d eta, central difference
        return a / -fam.flux_coefficient(r0, np.array([eta]), sc.k_ratio)[0, 0]

    times = [quad(density, lo, hi, epsabs=0, epsrel=1e-9)[0]
             for lo, hi in zip(sc.eta_faces[:-1], sc.eta_faces[1:], strict=True)]
    # to the trapezoids' accuracy (FACE_SAMPLES sub-intervals; largest 2.7e-5, in the first
    # cell, where the density varies fastest)
    np.testing.assert_allclose(times, np.mean(times), rtol=1e-4)
    assert np.array_equal(sc.eta_faces, equal_time_faces(fam, sc.k_ratio, sc.r[0], sc.n_cells,
                                                         FACE_SAMPLES))


def test_locally_implicit_march_is_monotone_where_the_explicit_one_is_not(default):
    """A positive scheme bounds the response to any top data by the response to its modulus:
    |L(d)| <= L(|d|) for the linear march without weight. The locally implicit march keeps
    every coefficient non-negative at Courant numbers above 1 (here up to 1.013); the explicit
    update on the same grid does not, and a sawtooth on the top arc shows it."""
    _, sc, _, _ = default
    A, B, W, dr = coefficients(sc)
    nu = dr[:, None] * -B[:, 1:] / A[:-1]
    assert 1.0 < nu.max() < 1.05
    saw = 1e3 * (-1.0) ** np.arange(sc.n_cells)
    zero = np.zeros_like(W)

    def response(march, top):
        return march(A, B, zero, dr, top, 0.0)[0]

    lim = response(locally_implicit_march, np.abs(saw))
    assert np.all(np.abs(response(locally_implicit_march, saw)) <= lim * (1 + 1e-12))
    bad = np.abs(response(explicit_march_inner, saw)) - response(explicit_march_inner,
                                                                 np.abs(saw))
    assert bad.max() > 0.0


def test_locally_implicit_march_equals_the_explicit_one_below_courant_number_one():
    """Where every Courant number is at most 1 it is the explicit upwind update (the cells of
    the grid below the arrival arc, and any grid with such steps)."""
    sc = build_scene("rathole3d", n_cells=12, **BASE)
    A, B, W, dr = coefficients(sc)
    below = slice(jump_arc(sc), None)
    A, B, W, dr = A[below], B[below], W[below], dr[below]
    assert np.max(dr[:, None] * -B[:, 1:] / A[:-1]) <= 1.0
    top = np.linspace(1e4, 2e4, sc.n_cells)
    s1, w1, i1 = locally_implicit_march(A, B, W, dr, top, sc.inner_sigma_eff)
    s2, w2, i2 = explicit_march_inner(A, B, W, dr, top, sc.inner_sigma_eff)
    np.testing.assert_allclose(s1, s2, rtol=1e-13)
    np.testing.assert_allclose(w1, w2, rtol=1e-13)
    np.testing.assert_allclose(i1, i2, rtol=1e-13)


def test_given_n_arcs_is_the_total_and_must_leave_stable_steps_below_the_arrival(default):
    _, sc, ja, _ = default
    n = sc.r.size - 1
    again = build_scene("rathole3d", n_cells=sc.n_cells, n_arcs=n, **BASE)
    np.testing.assert_array_equal(again.r, sc.r)
    with pytest.raises(ValueError, match=rf"n_arcs={ja} makes the explicit march unstable .*"
                                         rf"use n_arcs={n} or n_arcs=None"):
        build_scene("rathole3d", n_cells=sc.n_cells, n_arcs=ja, **BASE)
    with pytest.raises(ValueError, match=r"n_arcs=45 makes the explicit march unstable"):
        build_scene("rathole3d", n_cells=sc.n_cells, n_arcs=45, **BASE)


def test_no_arrival_when_the_last_arc_comes_first():
    """A high last arc: the corner characteristic leaves through it before the wall, the wall
    sees no jump, and the steps are the equidistributed ones from the top (at least 12)."""
    sc = build_scene("rathole3d", n_cells=10, apex_cutoff=0.9, **BASE)
    assert jump_arc(sc) is None and sc.r.size - 1 >= 12
    res = psarc.solve("rathole3d", n_cells=10, apex_cutoff=0.9, **BASE)
    assert res.meta["max_courant"] <= 0.9 + 1e-9
