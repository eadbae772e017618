"""Method-of-characteristics solver of the annular families (psarc.solvers.characteristics,
docs/theory-insert.md I-11): its coefficients, its convergence, and its agreement with the
plain cone's spectral solver and with the explicit march."""
import numpy as np
import pytest

import psarc
from psarc.solvers import characteristics as C

INSERT = dict(phi_deg=40.0, phi_w_deg=20.0, phi_wi_deg=15.0, alpha_deg=20.0, height_m=3.0)
# insert base radius at which the base edge touches the wall (default apex height 1.5 m, insert
# half-angle 30 deg, alpha 20 deg): r = h tan(alpha) / (1 + tan(alpha) / tan(a_i))
TOUCH = 1.5 * np.tan(np.radians(20.0)) / (1.0 + np.tan(np.radians(20.0)) / np.tan(np.radians(30.0)))
RATHOLE = dict(phi_deg=40.0, phi_w_deg=20.0, alpha_deg=20.0, height_m=3.0, cohesion_Pa=2000.0,
               outlet_half_width_m=0.2, rathole_half_angle_deg=5.0)


def _law(fam, t, eta, k, gamma):
    """``a, b, q`` of the conservation law from the family's own geometry (not from
    psarc.solvers.characteristics): a = z z_eta, b = flux coefficient, q = gamma z (x_t z_eta - z_t
    x_eta)."""
    z, _ = fam.points(t, eta)
    z_e, x_e = fam.eta_derivatives(t, eta)
    z_t, x_t = fam.r_derivatives(t, eta)
    return z * z_e, fam.flux_coefficient(t, eta, k), gamma * z * (x_t * z_e - z_t * x_e)


@pytest.mark.parametrize("case,params", [("insert3d", INSERT), ("rathole3d", RATHOLE)])
def test_rates_match_the_conservation_law(case, params):
    # speed b/a, P = (a_t + b_eta)/a and Q = q/a against central differences (h = 1e-6:
    # truncation ~1e-11, round-off ~1e-10 relative)
    sc = psarc.build_scene(case, **params)
    fam, tr = sc.family, C.Tracer(sc)
    eta = np.linspace(0.05, 0.95, 7)
    h = 1e-6
    for j, p in enumerate(fam.pieces):
        t = 0.3 * p.t_lo + 0.7 * p.t_hi
        a, b, q = _law(fam, t, eta, sc.k_ratio, sc.gamma)
        a_t = (
            _law(fam, t + h, eta, sc.k_ratio, sc.gamma)[0]
            - _law(fam, t - h, eta, sc.k_ratio, sc.gamma)[0]
        ) / (2 * h)
        b_e = (
            fam.flux_coefficient(t, eta + h, sc.k_ratio)
            - fam.flux_coefficient(t, eta - h, sc.k_ratio)
        ) / (2 * h)
        vel, P, Q = tr._rates(j, np.full(eta.size, t), eta)
        np.testing.assert_allclose(vel, b / a, rtol=1e-12, atol=1e-12 * np.abs(b / a).max())
        np.testing.assert_allclose(P, (a_t + b_e) / a, rtol=0, atol=1e-7 * np.abs(P).max())
        np.testing.assert_allclose(Q, q / a, rtol=1e-12, atol=1e-12 * np.abs(Q).max())


def test_line_rates_equal_the_general_rates():
    # the line-piece specialisation leaves out terms that vanish with theta_a' = 0: same values
    sc = psarc.build_scene("insert3d", **INSERT)
    tr = C.Tracer(sc)
    for j in (0, 2):   # axis and insert: line pieces
        p = sc.family.pieces[j]
        t, eta = np.linspace(p.t_lo, p.t_hi, 25), np.linspace(0.01, 1.0, 25)
        P, D = tr.table(j, t)
        for a, b in zip(
            C.rates(P, D, eta, *tr.args), C.rates(P, D, eta, *tr.args, line=True), strict=True
        ):
            np.testing.assert_allclose(b, a, rtol=1e-13, atol=1e-13 * np.max(np.abs(a)))


def test_arc_table_reproduces_the_family():
    # closed forms: affine on the line pieces, the pencil's circle through W and Q: round-off
    sc = psarc.build_scene("insert3d", **INSERT)
    fam, tab = sc.family, C.ArcTable(sc.family)
    for j, p in enumerate(fam.pieces):
        t = np.linspace(p.t_lo, p.t_hi, 9)[1:-1]
        P, D = (np.stack([np.broadcast_to(v, t.shape) for v in x]) for x in tab(j, t))
        ref_p, ref_d = fam.arcs(t)
        np.testing.assert_allclose(P.T, ref_p, rtol=0, atol=1e-12)
        np.testing.assert_allclose(D.T, ref_d, rtol=0, atol=1e-11)


def test_axis_piece_equals_the_plain_cone_spectral_solution():
    # Above the insert apex the arcs are the plain cone's: on the same wall labels, the traced
    # characteristics must give the cone3d spectral solver's wall stress (error 1e-14) to the
    # characteristic solver's own error (measured 1e-10; asserted 1e-8, the target of
    # docs/numerics.md section 4).
    import dataclasses

    from psarc.solvers.spectral import solve_accurate
    acc = psarc.solve("insert3d", method="accurate", **INSERT)
    rows = acc.wall.t_m.to_numpy() >= acc.scene.family.pieces[0].t_lo
    cone = psarc.build_scene("cone3d", **{k: v for k, v in INSERT.items() if k != "phi_wi_deg"})
    cone = dataclasses.replace(cone, r=acc.wall.r_m.to_numpy()[rows])
    ref = solve_accurate(cone)["wall"]
    got = acc.wall.sigma_R_Pa.to_numpy()[rows] + acc.scene.T
    assert rows.sum() > 20
    assert np.max(np.abs(got - ref)) / np.max(ref) < 1e-8


@pytest.mark.parametrize("case,params", [("insert3d", INSERT), ("rathole3d", RATHOLE)])
def test_spectral_convergence_and_estimate(case, params, monkeypatch):
    # Chebyshev points in t per piece: the two-resolution estimate falls geometrically (by at
    # least 3 per 4 points; measured 5.5 and 14 insert, 110 and 130 rat hole) and bounds the
    # error of the returned solution against a finer one (n = 48, i.e. 72 points).
    sc = psarc.build_scene(case, **params)
    inner = sc.T / sc.k_ratio if case == "rathole3d" else None
    ref = C.solve_characteristics(sc, 48, inner_sigma=inner, field=False)
    monkeypatch.setattr(C, "MAX_SPLITS", 0)   # the fixed-region convergence
    est, err = [], []
    for n in (8, 12, 16):
        s = C.solve_characteristics(sc, n, inner_sigma=inner, field=False)
        est.append(s["error_estimate"])
        err.append(np.max(np.abs(s["wall"] - ref["wall"])) / np.max(ref["wall"]))
    assert est[0] > 3 * est[1] > 9 * est[2]
    assert all(e <= s for e, s in zip(err, est, strict=True))
    assert ref["error_estimate"] < 1e-8


@pytest.mark.parametrize(
    "case,params",
    [
        ("insert3d", INSERT),
        ("rathole3d", RATHOLE),
        ("insert3d", dict(INSERT, insert_base_radius_m=0.999 * TOUCH)),
    ],
)
def test_adaptive_regions_meet_the_tolerance(case, params, monkeypatch):
    # With few points per region (12) the regions are halved until the coarse wall interpolant
    # meets SPLIT_TOL: the estimate is then below it, and the error against a fine, fixed
    # solution below 1e-8 (docs/numerics.md section 4); an insert whose base nearly touches the wall
    # (the base radius at 0.999 of the wall radius there) included.
    sc = psarc.build_scene(case, **params)
    inner = sc.T / sc.k_ratio if case == "rathole3d" else None
    ref = C.solve_characteristics(sc, 64, inner_sigma=inner, field=False)
    s = C.solve_characteristics(sc, 12, inner_sigma=inner, field=False)
    monkeypatch.setattr(C, "MAX_SPLITS", 0)
    fixed = C.solve_characteristics(sc, 12, inner_sigma=inner, field=False)
    assert s["n_regions"] > fixed["n_regions"] and fixed["error_estimate"] > C.SPLIT_TOL
    assert s["error_estimate"] < C.SPLIT_TOL * 10
    assert np.max(np.abs(s["wall"] - ref["wall"])) / np.max(ref["wall"]) < 1e-8


@pytest.mark.parametrize("case,params", [("insert3d", INSERT), ("rathole3d", RATHOLE)])
def test_explicit_march_converges_to_it_at_first_order(case, params):
    # Agreement between implementations: the explicit march (first order) approaches the
    # characteristics. Insert: the mean wall error halves with the cells (ratio 0.5, order 1).
    # Rat hole: its wall stress jumps where the corner characteristic arrives, and an upwind
    # scheme smears a jump over ~sqrt(cells) in L1 (order 1/2 there, ratio 0.71): measured
    # ratios 0.59 and 0.60, so asserted between 0.4 and 0.71.
    errs = []
    for n in (20, 40, 80):
        e = psarc.solve(case, n_cells=n, **params)
        inner = e.scene.T / e.scene.k_ratio if case == "rathole3d" else None
        s = C.solve_characteristics(e.scene, inner_sigma=inner, field=False)
        w = e.wall.sigma_R_Pa.to_numpy() + e.scene.T
        errs.append(np.mean(np.abs(w - s["wall"])) / np.max(s["wall"]))
    ratios = np.array(errs[1:]) / np.array(errs[:-1])
    hi = 0.6 if case == "insert3d" else 0.71
    assert np.all((ratios > 0.4) & (ratios < hi)), ratios


@pytest.mark.parametrize("case,params", [("insert3d", INSERT), ("rathole3d", RATHOLE)])
def test_field_on_the_grid_equals_the_field_at_its_points(case, params, monkeypatch):
    # The cells' field interpolates a region spanning whole arcs once for all its arcs (one
    # matrix product); the point-by-point interpolant at the same points is the reference.
    seen = []
    plain = C.field_values

    def spy(plan, t, eta, grid=False):
        seen.append((plan, t, eta, grid))
        return plain(plan, t, eta, grid)
    monkeypatch.setattr(C, "field_values", spy)
    psarc.solve(case, method="accurate", **params)
    plan, t, eta, _ = next(call for call in seen if call[3])
    T, E = np.meshgrid(t, eta, indexing="ij")
    at_points = plain(plan, T.ravel(), E.ravel()).reshape(T.shape)
    on_grid = plain(plan, t, eta, grid=True)
    assert on_grid.shape == (t.size, eta.size)
    np.testing.assert_array_equal(np.isnan(on_grid), np.isnan(at_points))
    np.testing.assert_allclose(on_grid, at_points, rtol=1e-13, atol=0.0, equal_nan=True)


def test_rathole_free_surface_and_corner_jump():
    # The inner end carries T/k exactly; the field next to the surface, below the corner
    # characteristic, tends to it; the wall stress jumps where the corner characteristic
    # arrives (sigma_top differs from T/k), and its two sides bracket the jump.
    res = psarc.solve("rathole3d", method="accurate", **RATHOLE)
    sc = res.scene
    sb = sc.T / sc.k_ratio
    np.testing.assert_allclose(res.wall.sigma_R_axis_Pa + sc.T, sb, rtol=1e-15)
    tr = C.Tracer(sc)
    corner = C.Corner(tr)
    t_c1 = float(corner.t_of_eta(1.0))
    p = sc.family.pieces[0]
    assert p.t_lo < t_c1 < p.t_hi
    t_mid = 0.5 * (p.t_lo + t_c1)
    near = tr.stress(np.array([t_mid]), np.array([1e-6]), sb)[0]
    assert abs(near - sb) < 1e-3 * sb
    eps = 1e-9 * t_c1
    above = tr.stress(np.array([t_c1 + eps]), np.array([1.0]), sb, from_top=[True])[0]
    below = tr.stress(np.array([t_c1 - eps]), np.array([1.0]), sb, from_top=[False])[0]
    assert abs(above - below) > 1e-3 * max(above, below)
    assert np.all(np.isfinite(res.field.sigma_R_Pa)) and res.meta["field_error_estimate"] < 1e-5


def test_errors():
    with pytest.raises(ValueError, match="n_modes must be at least 4"):
        psarc.solve("insert3d", method="accurate", n_modes=2, **INSERT)
    with pytest.raises(ValueError, match="method must be one of"):
        psarc.solve("insert3d", method="spectral", **INSERT)


def test_cone_top_adds_modes_until_its_two_resolutions_agree():
    # Started from 4 modes, the plain cone's spectral solution above the insert apex takes more
    # until the wall stresses of its two resolutions agree to 1e-11; each round's coarser is the
    # previous round's finer, which must be the plain cone's own solution at that resolution.
    import dataclasses

    from psarc.geometry import HOPPER, centred_family
    from psarc.solvers.spectral import solve_nodes

    scene = psarc.build_scene("insert3d")
    top = C.ConeTop(scene, m=4)
    assert top.m1 > 4 and top.m2 == top.m1 + max(4, top.m1 // 2)
    w1, w2 = top.at_rows(np.array([1.0]), fine=False), top.at_rows(np.array([1.0]))
    assert np.max(np.abs(w1 - w2)) <= 1e-11 * np.max(np.abs(w2))
    fam, axis = scene.family, scene.family.pieces[0]
    cone = centred_family(HOPPER, alpha_rad=fam.alpha, beta_rad=scene.beta, state=scene.state,
                          axisymmetric=True)
    sc = dataclasses.replace(scene, case="cone3d", family=cone,
                             r=scene.r[top.rows] - axis.shift)
    for nodes, m in ((top.coarse, top.m1), (top.fine, top.m2)):
        assert np.array_equal(nodes, solve_nodes(sc, m))
