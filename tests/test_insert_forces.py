"""Insert loads of the accurate solver: integrated on the method of characteristics'
interpolants to 1e-8 relative, with their own error estimate (psarc.loads.insert_forces_accurate),
and the Newton-Raphson of the contact conditions converging to rounding (psarc.solvers.newton)."""
import dataclasses

import numpy as np
import pytest

import psarc
from psarc.annular_arcs import closed_form_line_arc, solve_arc, solve_arcs
from psarc.solve import build_scene
from psarc.spreadsheets.layout import SPREADSHEET_GRID

STATES = ("passive", "active")


@pytest.fixture(scope="module", params=STATES)
def default_and_refined(request):
    st = request.param
    default = psarc.solve("insert3d", method="accurate", state=st)
    # more points per region (n_modes 60: 60/94), finer cells and arcs
    refined = psarc.solve("insert3d", method="accurate", state=st, n_modes=60, n_cells=80)
    return default, refined


def test_forces_agree_with_a_refined_solution_within_their_estimate(default_and_refined):
    default, refined = default_and_refined
    est = default.meta["insert_force_error_estimate"]
    assert 0.0 < est <= 1e-8
    for key in ("insert_vertical_force_N", "insert_horizontal_force_half_N"):
        rel = abs(default.meta[key] - refined.meta[key]) / abs(refined.meta[key])
        assert rel <= est, (key, rel, est)


@pytest.mark.parametrize("state", STATES)
def test_short_sub_intervals_integrate_to_rounding_with_fewer_points(state, monkeypatch):
    # Between two arcs a sub-interval is short: Gauss's error falls as its length to the power
    # 2 m, so FORCE_GAUSS_POINTS_SHORT points there give what the long ones' rule gives.
    from psarc import loads
    from psarc.solvers.characteristics import solve_characteristics

    scene = build_scene("insert3d", state=state)
    regions = solve_characteristics(scene, field=False)["inner_regions"]
    fewer = loads.insert_forces_accurate(scene, regions)
    monkeypatch.setattr(loads, "FORCE_GAUSS_POINTS_SHORT", loads.FORCE_GAUSS_POINTS)
    full = loads.insert_forces_accurate(scene, regions)
    for key in ("vertical_force_N", "horizontal_force_half_N"):
        assert abs(fewer[key] - full[key]) <= 1e-14 * abs(full[key]), key
    scale = np.max(np.abs(full["cumulative_N"]))
    np.testing.assert_allclose(fewer["cumulative_N"], full["cumulative_N"], rtol=0.0,
                               atol=1e-14 * scale)


def test_trapezoid_on_the_arcs_is_the_coarse_check(default_and_refined):
    # the old figure (trapezoid on the default arcs) is 1e-4 off; the new one is not
    default, refined = default_and_refined
    m = default.meta
    trap = abs(m["insert_vertical_force_trapz_N"] - refined.meta["insert_vertical_force_N"])
    assert trap / refined.meta["insert_vertical_force_N"] > 1e-5
    table = default.tables["insert"]
    assert table["vertical_force_N"].iloc[0] == 0.0  # from the apex
    assert table["vertical_force_N"].iloc[-1] == pytest.approx(m["insert_vertical_force_N"],
                                                               rel=1e-14)


def test_cumulative_force_equals_the_explicit_march_as_it_converges():
    # the explicit march's force (exact slice balance, first order) approaches the accurate one
    acc = psarc.solve("insert3d", method="accurate")
    errs = []
    for n in (20, 40):
        ex = psarc.solve("insert3d", n_cells=n)
        errs.append(abs(ex.meta["insert_vertical_force_N"] / acc.meta["insert_vertical_force_N"]
                        - 1.0))
    assert errs[1] < 0.7 * errs[0]


def test_accurate_accepts_finer_grids():
    ref = psarc.solve("insert3d", method="accurate", state="active")
    fine = psarc.solve("insert3d", method="accurate", state="active", n_cells=160)
    assert fine.field["cell"].max() == 159
    rel = abs(fine.meta["insert_vertical_force_N"] / ref.meta["insert_vertical_force_N"] - 1.0)
    assert rel <= 1e-8


def test_newton_converges_to_rounding_when_the_line_origin_is_far():
    # the insert's line origin moved 1e5 m back along the line: the terms of the contact
    # conditions are 1e5 times the arc, their rounding above the relative step test
    sc = build_scene("insert3d")
    fam = sc.family
    ins = [p for p in fam.pieces if p.name == "insert"][0]
    far = dataclasses.replace(ins, origin=tuple(np.asarray(ins.origin)
                                                - 1e5 * np.asarray(ins.direction)))
    ts = np.linspace(ins.t_lo, ins.t_hi, 5)
    u_batch, _ = solve_arcs(ts, far, fam.alpha, fam.theta_w)
    for t, ub in zip(ts, u_batch, strict=True):
        u, _, its = solve_arc(float(t), far, fam.alpha, fam.theta_w)
        l, R = closed_form_line_arc(t - far.shift, fam.alpha, fam.theta_w, far.origin,
                                    far.direction, far.theta_c)
        assert its < 10
        assert u[0] == pytest.approx(l, rel=1e-13) and u[1] == pytest.approx(R, rel=1e-9)
        np.testing.assert_allclose(ub, u, rtol=1e-9, atol=1e-12)


@pytest.mark.parametrize("method", ["explicit", "accurate"])
def test_workbook_inputs_with_insert_friction_27_deg_solve(method):
    res = psarc.solve("insert3d", method=method, state="active", phi_wi_deg=27.0,
                      **SPREADSHEET_GRID["insert3d"])
    assert np.isfinite(res.meta["insert_vertical_force_N"])
    assert res.meta["insert_vertical_force_N"] > 0.0


@pytest.mark.parametrize("state", STATES)
def test_contact_points_of_many_label_sets_at_once_equal_each_set_alone(state):
    """The force quadrature evaluates the contact points of all its sets in one call: on the
    insert's pieces (a line and a pencil) the values are element-wise, so those of each set
    alone, bit for bit (sets of two to many labels, one with a shared piece end)."""
    from psarc.loads import _contacts
    scene = build_scene("insert3d", state=state)
    pieces = [p for p in scene.family.pieces if p.name in ("apex zone", "insert")]
    rng = np.random.default_rng(7)
    sets = [rng.uniform(p.t_lo, p.t_hi, n) for p in pieces for n in (3, 28, 96)]
    sets.append(np.array([pieces[0].t_lo, 0.5 * (pieces[1].t_lo + pieces[1].t_hi)]))
    every = _contacts(scene, np.concatenate(sets))
    start = 0
    for labels in sets:
        alone = _contacts(scene, labels)
        for key in ("l_m", "z_m", "x_m", "psi_rad"):
            assert np.array_equal(every[key][start:start + labels.size], alone[key])
        start += labels.size
