"""The characteristics of a line piece as one autonomous flow (psarc.solvers.lineflow,
docs/theory-insert.md I-11): the speed in ln|t - t_R| depends on eta alone, and the traced
eta, ln G and J agree with DOP853 run at a far tighter tolerance, below the solver's integration
error floor; where the flow does not apply the characteristics are left to DOP853."""
import numpy as np
import pytest

import psarc
from psarc.solvers import characteristics as C
from psarc.solvers import lineflow, tracing
from psarc.solvers.tracing import Tracer, line_rates

RATHOLE = dict(cohesion_Pa=2000.0, rathole_half_angle_deg=5.0)
STEEP = dict(phi_deg=40.0, phi_w_deg=20.0, alpha_deg=20.0, height_m=3.0, cohesion_Pa=2000.0,
             outlet_half_width_m=0.2, rathole_half_angle_deg=5.0)
HIGH_PHI = dict(phi_deg=60.0, cohesion_Pa=5000.0, rathole_half_angle_deg=10.0)
WEAK = dict(phi_deg=30.0, cohesion_Pa=500.0, rathole_half_angle_deg=2.0)
INSERT = dict(phi_deg=40.0, phi_w_deg=20.0, phi_wi_deg=15.0, alpha_deg=20.0, height_m=3.0)
WALL_FRICTION = dict(phi_deg=34.8, phi_w_deg=33.3, alpha_deg=22.1)   # F steepest at the wall
FLOOR = C.ODE_ERROR_FACTOR * tracing.RTOL    # the solver's integration error floor


def _tracer(case, params, rtol=None):
    sc = psarc.build_scene(case, **params)
    tr = Tracer(sc, rtol=rtol)
    C.regions(tr, sc.T / sc.k_ratio if case == "rathole3d" else None)
    return sc, tr


def _lowest_line(tr):
    j = len(tr.fam.pieces) - 1
    assert tr.table.tables[j][0] == psarc.annular_arcs.LINE
    return j


@pytest.mark.parametrize("case,params", [("rathole3d", RATHOLE), ("insert3d", {}),
                                         ("insert3d", INSERT)])
def test_the_speed_in_ln_t_is_a_function_of_eta_alone(case, params):
    _, tr = _tracer(case, params)
    j = 0 if case == "rathole3d" else _lowest_line(tr)
    (za, zb), (ra, rb), c = tr._line(j, 0.0)
    t_R = -ra / rb
    piece = tr.fam.pieces[j]
    eta = np.linspace(0.0, 1.0, 41)
    F = [(t - t_R) * line_rates(za + zb * t, ra + rb * t, eta, c)[0]
         for t in (piece.t_lo, piece.t_hi)]
    assert np.max(np.abs(F[0] - F[1])) <= 1e-14 * np.max(np.abs(F[0]))
    if case == "rathole3d":   # the arcs are similar about the outlet edge
        assert t_R == pytest.approx(tr.t_sing[0], rel=1e-14)


def _nodes(piece, n=24, m=17):
    t = piece.t_lo + (piece.t_hi - piece.t_lo) * 0.5 * (1 - np.cos(np.linspace(0, np.pi, n)))
    eta = 0.5 * (1 - np.cos(np.linspace(0, np.pi, m)))
    T, E = np.meshgrid(t, eta, indexing="ij")
    return T.ravel(), E.ravel()


@pytest.mark.parametrize("params", [{}, INSERT, WALL_FRICTION])
def test_an_insert_line_piece_traced_up_agrees_with_tight_dop853(params, monkeypatch):
    # the lowest piece: an attracting zero of F inside the arcs (the characteristics swept
    # across and into it exponentially); every node of a 24 x 17 grid to the piece's top arc
    _, tr = _tracer("insert3d", params)
    _, ref = _tracer("insert3d", params, rtol=1e-12)
    j = _lowest_line(tr)
    t, eta = _nodes(tr.fam.pieces[j])
    top = np.full(t.size, tr.fam.pieces[j].t_hi)
    zero = np.zeros(t.size)
    got = tr.up_in_t(j, t, top, eta, zero, zero)
    assert tr._flows[(j, 1.0)].zero is not None
    monkeypatch.setattr(tracing, "LINE_FLOW", False)
    fine = ref.up_in_t(j, t, top, eta, zero, zero)
    scale = np.max(np.abs(fine[2]))
    assert np.max(np.abs(got[0] - fine[0])) < 0.05 * FLOOR
    assert np.max(np.abs(got[1] - fine[1])) < 0.05 * FLOOR
    assert np.max(np.abs(got[2] - fine[2])) / scale < 0.05 * FLOOR


@pytest.mark.parametrize("params", [RATHOLE, STEEP, HIGH_PHI, WEAK])
def test_a_rat_hole_solution_agrees_with_tight_dop853_below_the_error_floor(params,
                                                                             monkeypatch):
    # the whole solution (the free-surface characteristics to eta = 0, the rest to the top arc,
    # in one batch): against DOP853 at rtol 1e-12, far below the floor that DOP853 at the
    # solver's own tolerance only just meets
    sc = psarc.build_scene("rathole3d", **params)
    inner = sc.T / sc.k_ratio
    s = C.solve_characteristics(sc, inner_sigma=inner)
    monkeypatch.setattr(tracing, "LINE_FLOW", False)
    monkeypatch.setattr(tracing, "RTOL", 1e-12)
    fine = C.solve_characteristics(sc, inner_sigma=inner)
    scale = np.max(np.abs(fine["wall"]))
    assert np.max(np.abs(s["wall"] - fine["wall"])) / scale < 0.05 * FLOOR
    assert np.max(np.abs(s["sigma"] - fine["sigma"])) / scale < 0.5 * FLOOR
    assert s["n_evals"] < fine["n_evals"]


def test_without_the_flow_the_solution_is_dop853s(monkeypatch):
    # the fallback: flow() not applicable on every piece gives DOP853's solution exactly
    sc = psarc.build_scene("rathole3d", **RATHOLE)
    inner = sc.T / sc.k_ratio
    monkeypatch.setattr(lineflow, "flow", lambda *args: None)
    none = C.solve_characteristics(sc, inner_sigma=inner)
    monkeypatch.setattr(tracing, "LINE_FLOW", False)
    dop = C.solve_characteristics(sc, inner_sigma=inner)
    for key in ("wall", "sigma"):
        np.testing.assert_array_equal(none[key], dop[key])
    assert none["n_evals"] == dop["n_evals"]


def test_characteristics_leaving_the_arcs_are_left_to_dop853(monkeypatch):
    # from low on the rat hole's arcs near the free surface a characteristic reaches eta = 0
    # long before the top arc: the flow flags it, DOP853 traces it (its rates at eta clipped
    # to 1e-12, as everywhere), the rest stay with the flow
    _, tr = _tracer("rathole3d", RATHOLE)
    piece, ts = tr.fam.pieces[0], tr.t_sing[0]
    t0 = np.array([piece.t_lo + 0.01, 0.5 * (piece.t_lo + piece.t_hi)])
    eta0 = np.array([0.05, 0.9])
    t1 = np.full(2, piece.t_hi)
    zero = np.zeros(2)
    y, rest = tr._flow(0, ts, (t0, t1, eta0, zero, zero))
    np.testing.assert_array_equal(rest, [0])
    got = tr.up_in_t(0, t0, t1, eta0, zero, zero)
    monkeypatch.setattr(tracing, "LINE_FLOW", False)
    dop = tr.up_in_t(0, t0, t1, eta0, zero, zero)
    for g, d in zip(got, dop, strict=True):
        assert g[0] == pytest.approx(d[0], rel=1e-12)   # DOP853's (alone: its own steps)
        assert g[1] == pytest.approx(d[1], rel=1e-8, abs=1e-8)   # the flow's, within DOP853's


def _fake(vel):
    """A ``line_rates`` whose speed is ``vel(eta)`` (P = Q = 0)."""
    def rates(zc, R, eta, c, sin=np.sin, cos=np.cos):
        v = vel(np.asarray(eta)) / R
        return v, 0.0 * v, 0.0 * v
    return rates


@pytest.mark.parametrize("vel,applies", [
    (lambda e: -0.2 - e, True),                       # one sign: to the inner end
    (lambda e: 0.5 - e, True),                        # an attracting zero inside
    (lambda e: e - 0.5, False),                       # a repelling zero
    (lambda e: (e - 0.3) * (e - 0.7), False),         # two zeros
    (lambda e: 0.99 - e, False),                      # a zero at an end of the arcs
    (lambda e: np.where(e > 0.5, np.nan, 1.0 + e), False),   # not finite
])
def test_the_flow_applies_to_one_attracting_zero_at_most(vel, applies):
    line = ((0.1, 0.5), (-0.5, 1.0), (0.0, 0.5, 0.0, 0.0, 1.0, 1.0, 1.0))
    fl = lineflow.flow(line, _fake(vel), 1.0, lambda: None)
    assert (fl is not None) == applies
    assert lineflow.flow(((0.1, 0.5), (0.5, 0.0), line[2]), _fake(vel), 1.0,
                         lambda: None) is None      # r_b = 0: no similarity label


def test_the_time_function_inverts_to_the_exact_trajectory():
    # d eta / du = 0.5 - eta: eta = 0.5 + (eta0 - 0.5) exp(-(u - u0)), ln G = J = 0 (P = Q = 0)
    line = ((0.1, 0.5), (-0.5, 1.0), (0.0, 0.5, 0.0, 0.0, 1.0, 1.0, 1.0))
    fl = lineflow.flow(line, _fake(lambda e: 0.5 - e), 1.0, lambda: None)
    eta0 = np.array([0.0, 0.2, 0.5, 0.7, 1.0])
    x0 = np.full(5, 0.3)
    x1 = x0 * np.exp(np.array([0.0, 1.0, 2.0, 5.0, 30.0]))
    end, lnG, J, ok = lineflow.trace(fl, x0, eta0, np.zeros(5), np.zeros(5), 1e-9, 1.0,
                                     lambda: None, x1)
    assert ok.all()
    np.testing.assert_allclose(end, 0.5 + (eta0 - 0.5) * x0 / x1, rtol=0, atol=1e-14)
    np.testing.assert_array_equal(lnG, 0.0)


def test_the_quadratures_of_ln_g_and_j_are_exact_on_closed_forms():
    # d eta/du = 0.5 - eta, p = (t - t_R) P = 1 + eta: ln G = du + 0.5 du + (eta0 - 0.5)(1 - e^-du);
    # p = 2, q = 3: J = J0 e^(-2 du) + 1.5 (1 - e^(-2 du))
    line = ((0.1, 0.5), (-0.5, 1.0), (0.0, 0.5, 0.0, 0.0, 1.0, 1.0, 1.0))
    eta0 = np.array([0.0, 0.2, 0.7, 1.0])
    x0 = np.full(4, 0.3)
    du = np.array([0.5, 1.0, 3.0, 8.0])
    for P, Q, lnG, J in (
            (lambda e: 1.0 + e, lambda e: 0.0 * e,
             1.5 * du + (eta0 - 0.5) * (1.0 - np.exp(-du)), np.exp(-(1.5 * du + (eta0 - 0.5)
                                                                     * (1.0 - np.exp(-du))))),
            (lambda e: 2.0 + 0.0 * e, lambda e: 3.0 + 0.0 * e,
             2.0 * du, np.exp(-2.0 * du) + 1.5 * (1.0 - np.exp(-2.0 * du)))):
        def rates(zc, R, eta, c, sin=np.sin, cos=np.cos, P=P, Q=Q):
            eta = np.asarray(eta)
            return (0.5 - eta) / R, P(eta) / R, Q(eta) / R
        fl = lineflow.flow(line, rates, 1.0, lambda: None)
        got = lineflow.trace(fl, x0, eta0, np.zeros(4), np.ones(4), 1e-9, 1.0, lambda: None,
                             x0 * np.exp(du))
        assert got[3].all()
        np.testing.assert_allclose(got[1], lnG, rtol=0, atol=1e-12)
        np.testing.assert_allclose(got[2], J, rtol=0, atol=1e-12)
