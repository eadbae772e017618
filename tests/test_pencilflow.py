"""The characteristics of an insert's pencil as one autonomous flow (psarc.solvers.pencilflow,
docs/theory-insert.md I-11): the arcs are similar about the wall point, so in ln R and the
absolute arc angle the speed depends on the angle alone, vanishing at the wall; the traced eta,
ln G and J agree with DOP853 run at a far tighter tolerance, below the solver's integration
error floor; where the flow does not apply the characteristics are left to DOP853."""
import numpy as np
import pytest

import psarc
from psarc.solvers import characteristics as C
from psarc.solvers import lineflow, pencilflow, tracing
from psarc.solvers.tracing import Tracer, pencil_arcs, rates

FLOOR = C.ODE_ERROR_FACTOR * tracing.RTOL    # the solver's integration error floor
PHI_40 = dict(phi_deg=40.0)
ACTIVE = dict(state="active")
STEEP = dict(phi_deg=55.0, phi_w_deg=25.0)   # the speed nearly vanishes inside the arcs
CASES = [{}, PHI_40, ACTIVE, STEEP]


def _tracer(params, rtol=None):
    sc = psarc.build_scene("insert3d", **params)
    return Tracer(sc, rtol=rtol)


def _pencil(tr):
    j = [p.kind for p in tr.fam.pieces].index("pencil")
    return j, tr.fam.pieces[j]


@pytest.mark.parametrize("params", CASES)
def test_the_speed_in_ln_r_is_a_function_of_the_arc_angle_alone(params):
    # d theta / du at the same absolute angle theta on five arcs of the pencil
    tr = _tracer(params)
    j, piece = _pencil(tr)
    t = np.linspace(piece.t_lo, piece.t_hi, 7)[1:-1]
    (_, _, R, tha), (_, _, R_t, tha_t) = tr.table(j, t)
    theta_w = tr.fam.theta_w
    theta = np.linspace(np.max(tha) + 0.01, theta_w, 9)
    G = []
    for k in range(t.size):
        p, dp = tr.table(j, t[k:k + 1])
        eta = (theta - tha[k]) / (theta_w - tha[k])
        vel = rates(p, dp, np.minimum(eta, 1.0), *tr.args)[0]
        G.append((tha_t[k] * (1.0 - eta) + vel * (theta_w - tha[k])) * R[k] / R_t[k])
    G = np.array(G)
    assert np.max(np.abs(G - G[0])) <= 1e-12 * np.max(np.abs(G))
    assert np.all(G[:, :-1] > 0.0)       # towards the wall
    assert np.max(np.abs(G[:, -1])) <= 1e-12 * np.max(np.abs(G))   # which it reaches


@pytest.mark.parametrize("params", CASES)
def test_the_label_of_a_radius_inverts_the_radius_of_a_label(params):
    tr = _tracer(params)
    j, piece = _pencil(tr)
    fl, pm = pencilflow.pencil_flow(tr.table, j, (pencil_arcs, rates), tr.args, lambda: None)
    t = np.linspace(piece.t_lo, piece.t_hi, 41)
    R = tr.table(j, t)[0][2]
    assert np.all(np.diff(R) > 0.0)
    np.testing.assert_allclose(pm.t_hi - pm.l_of_R(R), t, rtol=1e-13)
    assert fl.zero == 1.0 and fl.slope < 0.0 and list(fl.branches) == [-1.0]


def _nodes(piece, n=24, m=17):
    t = piece.t_lo + (piece.t_hi - piece.t_lo) * 0.5 * (1 - np.cos(np.linspace(0, np.pi, n)))
    eta = 0.5 * (1 - np.cos(np.linspace(0, np.pi, m)))
    T, E = np.meshgrid(t[:-1], eta, indexing="ij")
    return T.ravel(), E.ravel()


@pytest.mark.parametrize("params", CASES)
def test_the_pencil_traced_up_agrees_with_tight_dop853(params, monkeypatch):
    # every node of a 23 x 17 grid (the lowest arc, the wall and the inner end among them) to
    # the pencil's top arc, with start values of ln G and J
    tr = _tracer(params)
    ref = _tracer(params, rtol=1e-12)
    j, piece = _pencil(tr)
    t, eta = _nodes(piece)
    top = np.full(t.size, piece.t_hi)
    lnG0, J0 = 0.1 * eta, 1e3 * (1.0 - eta)
    got = tr.up_in_t(j, t, top, eta, lnG0, J0)
    assert tr._flows[(j, "pencil")] is not None
    monkeypatch.setattr(tracing, "PENCIL_FLOW", False)
    fine = ref.up_in_t(j, t, top, eta, lnG0, J0)
    scale = np.max(np.abs(fine[2]))
    assert np.max(np.abs(got[0] - fine[0])) < 0.05 * FLOOR
    assert np.max(np.abs(got[1] - fine[1])) < 0.05 * FLOOR
    assert np.max(np.abs(got[2] - fine[2])) / scale < 0.05 * FLOOR
    assert tr.n_evals < ref.n_evals


@pytest.mark.parametrize("params", [{}, PHI_40, ACTIVE,
                                    pytest.param(STEEP, marks=pytest.mark.slow)])
def test_an_insert_solution_agrees_with_tight_dop853_below_the_error_floor(params,
                                                                           monkeypatch):
    sc = psarc.build_scene("insert3d", **params)
    s = C.solve_characteristics(sc)
    monkeypatch.setattr(tracing, "PENCIL_FLOW", False)
    monkeypatch.setattr(tracing, "RTOL", 1e-12)
    fine = C.solve_characteristics(sc)
    scale = np.max(np.abs(fine["wall"]))
    assert np.max(np.abs(s["wall"] - fine["wall"])) / scale < 0.05 * FLOOR
    assert np.nanmax(np.abs(s["sigma"] - fine["sigma"])) / scale < 0.5 * FLOOR
    assert s["n_evals"] < fine["n_evals"]


def test_without_the_flow_the_pencil_is_dop853s(monkeypatch):
    # the fallback: pencil_flow() not applicable gives DOP853's solution exactly
    sc = psarc.build_scene("insert3d")
    monkeypatch.setattr(pencilflow, "pencil_flow", lambda *args: None)
    none = C.solve_characteristics(sc)
    monkeypatch.setattr(tracing, "PENCIL_FLOW", False)
    dop = C.solve_characteristics(sc)
    for key in ("wall", "sigma"):
        np.testing.assert_array_equal(none[key], dop[key])
    assert none["n_evals"] == dop["n_evals"]


def test_characteristics_leaving_the_pencil_inwards_are_left_to_dop853(monkeypatch):
    # traced down the pencil (t1 < t0) a characteristic is outside the flow's direction: the
    # flow flags it, DOP853 traces it, the others stay with the flow
    tr = _tracer({})
    j, piece = _pencil(tr)
    mid = 0.5 * (piece.t_lo + piece.t_hi)
    t0, t1 = np.array([mid, mid, piece.t_lo]), np.array([piece.t_hi, piece.t_lo, piece.t_hi])
    eta0, zero = np.array([0.3, 0.3, 0.6]), np.zeros(3)
    y, rest = pencilflow.trace_pencil(tr, j, (t0, t1, eta0, zero, zero), (pencil_arcs, rates))
    np.testing.assert_array_equal(rest, [1])
    got = tr.up_in_t(j, t0, t1, eta0, zero, zero)
    monkeypatch.setattr(tracing, "PENCIL_FLOW", False)
    dop = tr.up_in_t(j, t0, t1, eta0, zero, zero)
    for g, d in zip(got, dop, strict=True):
        assert g[1] == pytest.approx(d[1], rel=1e-12)   # DOP853's
        assert g[0] == pytest.approx(d[0], rel=1e-8, abs=1e-8)   # the flow's, within DOP853's


def _zero(n):
    return np.zeros(n)


@pytest.mark.parametrize("G,applies", [
    (lambda e: 1.0 - e, True),                       # an attracting zero at the end
    (lambda e: e - 1.0, False),                      # a repelling one
    (lambda e: 1.2 - e, False),                      # no zero at the end
    (lambda e: (1.0 - e) * (e - 0.5), False),        # another zero inside
])
def test_the_flow_with_its_zero_at_the_end_of_the_arcs(G, applies):
    fl = lineflow.autonomous(G, 1.0, lambda u, e: (0.0 * e, 0.0 * e), end_zero=True)
    assert (fl is not None) == applies


def test_a_zero_at_the_end_inverts_to_the_exact_trajectory():
    # d e / du = 1 - e: e = 1 - (1 - e0) exp(-(u - u0)), ln G = J = 0 (p = q = 0)
    fl = lineflow.autonomous(lambda e: 1.0 - e, 1.0, lambda u, e: (0.0 * e, 0.0 * e),
                             end_zero=True)
    e0 = np.array([0.0, 0.2, 0.5, 0.9, 1.0])
    du = np.array([0.0, 1.0, 2.0, 5.0, 30.0])
    end, lnG, J, ok = lineflow.trace_u(fl, _zero(5), e0, _zero(5), _zero(5), 1e-9, 1.0,
                                       lambda: None, du)
    assert ok.all()
    np.testing.assert_allclose(end, 1.0 - (1.0 - e0) * np.exp(-du), rtol=0, atol=1e-14)
    np.testing.assert_array_equal(lnG, 0.0)
